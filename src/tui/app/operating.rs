//! The operational stage's keys: who drives (`b`), and side by side (`c`): the learned policy
//! beside a planner on the same world and seed, two copies of the live run on a pair's thread
//! (the same mechanism as two learners side by side: [`crate::live::pair`]).

use crate::live::pair::Compare;
use crate::live::trainer::TrainerCmd;
use crate::operate::Driver;
use crate::tui::effect::Effect;
use crate::tui::keymap::{Action, KeyMode};
use crate::tui::mode::Mode;

use super::App;

impl App {
    /// The next driver: the learned policy, A*, D* Lite, the potential field, and round again.
    pub(super) fn switch_driver(&mut self) -> Vec<Effect> {
        self.run.driver = self.run.driver.next();
        self.message = Some(String::from(match self.run.driver {
            Driver::Potential => "the potential field drives: down to the target, a random walk out of a local minimum",
            Driver::Astar => "A* drives: the shortest way on the map it was given, searched again every tick",
            Driver::DstarLite => "D* Lite drives: its plan kept, repaired where it senses a change",
            Driver::Learned => "the learned policy drives again",
        }));
        vec![Effect::Live(TrainerCmd::Driver(self.run.driver))]
    }

    /// Side by side: the learned policy on the left, on the right the planner that drove (A*
    /// when the learned policy did); two copies of the live run, from the start of a run on the
    /// same world and seed. The live run waits, paused, as it was.
    pub(super) fn open_rivals(&mut self) -> Vec<Effect> {
        let rival = if self.run.driver == Driver::Learned { Driver::Astar } else { self.run.driver };
        let params = [self.run.params; 2];
        self.mode = Mode::Compare(Box::new(Compare { params, snap: None, rival: Some(rival) }));
        self.run.paused = true;
        // short enough for one line at 80 columns: a longer one would cover the mazes' titles
        // (the legend under the mazes says the keys: another planner, alone)
        self.message = Some(format!("side by side with {}: the same world and seed, run for run", rival.title()));
        vec![Effect::StopPair, Effect::Live(TrainerCmd::SetPaused(true)), Effect::Live(TrainerCmd::Rival(Some(rival)))]
    }

    /// The planner side by side with the learned policy, if that is the view.
    #[must_use]
    pub fn rival(&self) -> Option<Driver> {
        match &self.mode {
            Mode::Compare(c) => c.rival,
            Mode::Confirm(q) => q.over.as_ref().and_then(|c| c.rival),
            _ => None,
        }
    }

    /// An action side by side in the operational stage: time and the view's switches work on
    /// both sides, `b` sets the next planner beside the learned policy, `c` goes back to the live
    /// run and `m` to learning; what would change what was learned is for the live run.
    pub(super) fn rivals_update(&mut self, action: Action) -> Vec<Effect> {
        match action {
            Action::Compare => {
                let who = match self.run.driver {
                    Driver::Learned => "the learned policy",
                    d => d.title(),
                };
                self.message = Some(format!("side by side closed: {who} drives alone again"));
                self.close_side_by_side()
            }
            Action::ToggleStage => {
                let mut effects = self.close_side_by_side();
                effects.extend(self.update_live(action));
                effects
            }
            Action::CycleDriver => {
                let Mode::Compare(c) = &mut self.mode else { return vec![] };
                let next = c.rival.unwrap_or(Driver::Astar).next_rival();
                c.rival = Some(next);
                self.message = Some(format!("side by side: the learned policy and {}, from the start", next.title()));
                vec![Effect::Pair(TrainerCmd::Rival(Some(next)))]
            }
            Action::Quit => self.quit_asked(),
            Action::Help => super::live(self.run_action(action)),
            _ => {
                let cmds = self.pace_action(action).or_else(|| self.view_action(action).filter(Vec::is_empty));
                if let Some(cmds) = cmds {
                    return cmds.into_iter().map(Effect::Pair).collect();
                }
                if !matches!(action, Action::Click(..)) {
                    let key = self.keymap.of(KeyMode::Live).main_keys(Action::Compare);
                    self.message =
                        Some(format!("side by side runs what was learned: {key} goes back to the live run first"));
                }
                vec![]
            }
        }
    }

    /// Side by side closed (either view): back to the live run, which waited paused, told the
    /// speed chosen meanwhile.
    pub(super) fn close_side_by_side(&mut self) -> Vec<Effect> {
        self.mode = Mode::Live;
        self.run.paused = true;
        vec![
            Effect::StopPair,
            Effect::Live(TrainerCmd::SetPaused(true)),
            Effect::Live(TrainerCmd::Speed(self.run.speed)),
        ]
    }
}
