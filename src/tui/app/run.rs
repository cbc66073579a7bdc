//! The actions of the run itself, shared by the live screen, the replay and the side-by-side
//! view: time, speed, rates, learners, resets and the view's switches.

use super::{App, Layers, PARTS, RATE_STEP};
use crate::learn::Algorithm;
use crate::live::trainer::{SPEEDS, Shown, Stage, TrainerCmd};
use crate::tui::keymap::Action;

impl App {
    /// The actions of the run itself, shared by the live screen, the replay and the
    /// side-by-side view: time, speed, rates, learners, resets and the view's switches.
    /// Returns the trainer's commands.
    pub(crate) fn run_action(&mut self, action: Action) -> Vec<TrainerCmd> {
        if action == Action::Help {
            self.help = !self.help;
            return vec![];
        }
        self.pace_action(action)
            .or_else(|| self.learner_action(action))
            .or_else(|| self.values_action(action))
            .or_else(|| self.view_action(action))
            .unwrap_or_default()
    }

    /// Time: pause, step, an episode or ten, the speed, the pause at convergence.
    pub(super) fn pace_action(&mut self, action: Action) -> Option<Vec<TrainerCmd>> {
        let cmds = match action {
            Action::TogglePause => {
                self.run.paused = !self.run.paused;
                vec![TrainerCmd::SetPaused(self.run.paused)]
            }
            Action::Step | Action::Episode | Action::TenEpisodes => {
                let (cmd, n) = match action {
                    Action::Step => (TrainerCmd::Step, 1),
                    Action::Episode => (TrainerCmd::Episode, 1),
                    _ => (TrainerCmd::Episode, 10),
                };
                let was = std::mem::replace(&mut self.run.paused, true);
                let pause = (!was).then_some(TrainerCmd::SetPaused(true));
                pause.into_iter().chain(std::iter::repeat_n(cmd, n)).collect()
            }
            Action::Slower | Action::Faster => {
                self.run.speed = if action == Action::Slower {
                    self.run.speed.saturating_sub(1)
                } else {
                    (self.run.speed + 1).min(SPEEDS.len() - 1)
                };
                vec![TrainerCmd::Speed(self.run.speed)]
            }
            Action::ToggleConvergencePause => {
                self.run.pause_at_convergence = !self.run.pause_at_convergence;
                let on = if self.run.pause_at_convergence { "on" } else { "off" };
                self.message = Some(format!("pause at convergence: {on}"));
                vec![TrainerCmd::PauseAtConvergence(self.run.pause_at_convergence)]
            }
            _ => return None,
        };
        Some(cmds)
    }

    /// What learns: the rates, the learner, the stage, improved's parts, a reset, a new seed, the slip.
    fn learner_action(&mut self, action: Action) -> Option<Vec<TrainerCmd>> {
        let p = &mut self.run.params;
        let cmds = match action {
            Action::AlphaDown
            | Action::AlphaUp
            | Action::GammaDown
            | Action::GammaUp
            | Action::EpsilonDown
            | Action::EpsilonUp => self.change_rate(action),
            a if a.algorithm().is_some() => {
                let algorithm = a.algorithm().unwrap_or(Algorithm::Q);
                if p.algorithm == algorithm {
                    return Some(vec![]);
                }
                p.algorithm = algorithm;
                vec![TrainerCmd::Algorithm(algorithm)]
            }
            Action::ToggleStage => {
                self.run.stage = if self.run.stage == Stage::Learning { Stage::Operational } else { Stage::Learning };
                if let Some(other) = self.run.operate_in.as_mut() {
                    // the screen draws the world the robot is in
                    std::mem::swap(&mut self.maze, other);
                }
                vec![TrainerCmd::Stage(self.run.stage)]
            }
            Action::CycleParts => self.cycle_parts(),
            Action::ResetQ => vec![TrainerCmd::Reset],
            Action::NewSeed => {
                self.run.seed = self.run.seed.wrapping_add(1);
                vec![TrainerCmd::Seed(self.run.seed)]
            }
            Action::SlipDown | Action::SlipUp => {
                let d = if action == Action::SlipUp { 0.1 } else { -0.1 };
                let slip = ((self.maze.slip + d) * 10.0).round().clamp(0.0, 10.0) / 10.0;
                self.maze.slip = slip;
                self.message = Some(if slip > 0.0 {
                    format!(
                        "slip {slip:.1}: a move goes to a perpendicular cell {} times in 100, half each way",
                        (slip * 100.0).round()
                    )
                } else {
                    String::from("slip 0: every move goes where it is meant to")
                });
                vec![TrainerCmd::Slip(slip)]
            }
            _ => return None,
        };
        Some(cmds)
    }

    /// What the maze shows: the heatmap, the arrows, the path, the four values, Q* or the traces.
    fn values_action(&mut self, action: Action) -> Option<Vec<TrainerCmd>> {
        let cmds = match action {
            Action::ToggleFourValues => {
                self.view.four_values = !self.view.four_values;
                self.message = Some(self.four_values_message());
                vec![]
            }
            Action::ToggleHeatmap => {
                self.view.heat = self.view.heat.next();
                self.message = Some(format!("heatmap: {}", self.view.heat.name()));
                vec![]
            }
            Action::ToggleArrows => self.flip(|l| &mut l.arrows),
            Action::ToggleOptimal => {
                self.view.shown = self.view.shown.toggled(Shown::Optimal);
                self.message = Some(String::from(if self.view.shown == Shown::Optimal {
                    "the maze shows Q*, the values of value iteration on the maze's model"
                } else {
                    "the maze shows the learned Q again"
                }));
                vec![TrainerCmd::Show(self.view.shown)]
            }
            Action::ToggleTraces => {
                self.view.shown = self.view.shown.toggled(Shown::Traces);
                let decay = self.run.params.gamma * self.run.params.lambda;
                self.message = Some(if self.view.shown == Shown::Traces {
                    format!(
                        "traces e(s, a) after the step: the pair just taken 1 × γλ = {decay:.2}, each older one × γλ a step"
                    )
                } else {
                    String::from("the maze shows the learned Q again")
                });
                vec![TrainerCmd::Show(self.view.shown)]
            }
            Action::TogglePath => self.flip(|l| &mut l.path),
            _ => return None,
        };
        Some(cmds)
    }

    /// How the screen shows it: the note, presentation, the curves, the zoom, the cursor.
    pub(super) fn view_action(&mut self, action: Action) -> Option<Vec<TrainerCmd>> {
        let cmds = match action {
            Action::ScrollNote => {
                // the view shows the lines from here, round to the top again after the last
                self.view.note_scroll = self.view.note_scroll.wrapping_add(1);
                vec![]
            }
            Action::TogglePresentation => {
                self.view.present = !self.view.present;
                vec![]
            }
            Action::CycleCurveWindow => {
                self.view.curve_window = self.view.curve_window.next();
                self.message = Some(format!("curves: {}", self.view.curve_window.name()));
                vec![]
            }
            Action::ToggleLogX => {
                self.view.log_x = !self.view.log_x;
                self.message = Some(String::from(if self.view.log_x {
                    "curves: episodes on a log scale"
                } else {
                    "curves: episodes on a linear scale"
                }));
                vec![]
            }
            Action::ToggleZoom => {
                self.view.zoom = !self.view.zoom;
                vec![]
            }
            Action::Follow => {
                self.view.follow = true;
                vec![]
            }
            Action::CursorUp | Action::CursorDown | Action::CursorLeft | Action::CursorRight => {
                let (dx, dy) = match action {
                    Action::CursorUp => (0, -1),
                    Action::CursorDown => (0, 1),
                    Action::CursorLeft => (-1, 0),
                    _ => (1, 0),
                };
                self.move_cursor(dx, dy);
                self.view.follow = false;
                vec![]
            }
            _ => return None,
        };
        Some(cmds)
    }

    /// α, γ or ε up or down by [`RATE_STEP`], clamped to its range, used from the next update.
    fn change_rate(&mut self, action: Action) -> Vec<TrainerCmd> {
        let round = |v: f64| (v * 100.0).round() / 100.0;
        let up = matches!(action, Action::AlphaUp | Action::GammaUp | Action::EpsilonUp);
        let d = if up { RATE_STEP } else { -RATE_STEP };
        let p = &mut self.run.params;
        match action {
            Action::AlphaDown | Action::AlphaUp => p.alpha = round(p.alpha + d).clamp(RATE_STEP, 1.0),
            Action::GammaDown | Action::GammaUp => p.gamma = round(p.gamma + d).clamp(0.0, 1.0),
            _ => p.epsilon.start = round(p.epsilon.start + d).clamp(0.0, 1.0),
        }
        vec![self.rates()]
    }

    /// The size of the maze's cells on the screen now.
    #[must_use]
    pub fn cell_size(&self) -> (u16, u16) {
        let screen = ratatui::layout::Rect::new(0, 0, self.screen.width, self.screen.height);
        let area = crate::tui::view::maze_area(self, screen);
        crate::tui::view::maze::cell_size(&self.maze, area)
    }

    /// What `Q` says: off, on, or the cell size the table's values need.
    fn four_values_message(&self) -> String {
        use crate::tui::view::maze::four;
        if !self.view.four_values {
            return String::from("four values per cell: off");
        }
        let screen = ratatui::layout::Rect::new(0, 0, self.screen.width, self.screen.height);
        let area = crate::tui::view::maze_area(self, screen);
        let (w, h) = crate::tui::view::maze::geometry(self, self.snap.as_deref(), area).smallest_cell();
        let needed = self
            .snap
            .as_ref()
            .map_or(four::MIN.0, |s| s.values.iter().map(four::width_needed).max().unwrap_or(four::MIN.0));
        let alone = if self.snap.is_some() { "" } else { " (before the first values)" };
        // presenting already: only a bigger terminal gives the cells more room
        let more = if self.view.present {
            String::from("a bigger terminal")
        } else {
            let key = self.keymap.of(crate::tui::keymap::KeyMode::Live).main_keys(Action::TogglePresentation);
            format!("{key} for presentation mode, or a bigger terminal")
        };
        if w >= needed && h >= four::MIN.1 {
            return String::from("four values per cell: up, down, left and right around the best move's arrow");
        }
        if four::Slots::of(w, h).is_some() {
            return format!(
                "four values per cell: some cells' values need cells {needed} wide (these are {w} × {h}) and show their arrow alone: {more}"
            );
        }
        format!(
            "the cells are too small for four values ({w} × {h}; they need {needed} × {}{alone}): {more}",
            four::MIN.1
        )
    }

    fn flip(&mut self, layer: impl FnOnce(&mut Layers) -> &mut bool) -> Vec<TrainerCmd> {
        let switch = layer(&mut self.view.layers);
        *switch = !*switch;
        vec![]
    }

    /// `p`: improved Q-learning with the next combination of its parts.
    fn cycle_parts(&mut self) -> Vec<TrainerCmd> {
        let p = &mut self.run.params;
        let defaults = crate::learn::Improvements::default();
        let i = &mut p.improved;
        let now = (i.shaping != crate::learn::Shaping::Off, (i.planning > 0).then_some(i.planning_order), i.adaptive);
        // from another learner, improved with all its parts first; then the next of the cycle
        let k = if p.algorithm == Algorithm::Improved {
            PARTS.iter().position(|&c| c == now).map_or(0, |k| (k + 1) % PARTS.len())
        } else {
            0
        };
        let (shaping, memory, adaptive) = PARTS[k];
        i.shaping = if shaping { defaults.shaping } else { crate::learn::Shaping::Off };
        i.planning = if memory.is_some() { defaults.planning } else { 0 };
        i.planning_order = memory.unwrap_or_default();
        i.adaptive = adaptive;
        p.algorithm = Algorithm::Improved;
        vec![TrainerCmd::Algorithm(Algorithm::Improved), TrainerCmd::Improvements(p.improved)]
    }
}
