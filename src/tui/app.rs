//! The app's state and its one `update`: an action changes the state and says what the trainer
//! must be told. Views only read the state.

mod confirm;
mod editing;
mod operating;
mod picker;
mod run;
mod sweep;
mod teaching;

pub use confirm::{Confirm, Pending};
pub use picker::{Item, Open, Picker};

use ratatui::layout::Size;

use crate::learn::{Params, PlanningOrder};
use crate::maze::{Maze, Pos};

use super::effect::{Effect, EffectOutcome};
use super::keymap::{Action, KeyMode};
use super::mode::Mode;
use crate::live::trainer::{SPEEDS, Shown, Snapshot, Stage, TrainerCmd};

/// How the screen is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Looks {
    /// Plain ASCII glyphs.
    pub ascii: bool,
    /// Colours (off with `NO_COLOR`).
    pub color: bool,
}

/// What the maze view draws over the maze.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layers {
    /// The policy arrows.
    pub arrows: bool,
    /// The greedy path from the start.
    pub path: bool,
}

/// The app's state: what every mode shares.
#[derive(Debug, Clone)]
pub struct App {
    /// What the screen is in.
    pub mode: Mode,
    /// The maze being learned.
    pub maze: Maze,
    /// The latest snapshot from the trainer.
    pub snap: Option<Box<Snapshot>>,
    /// The live run as the app knows it: pace, rates, seed, stage, lesson.
    pub run: LiveRun,
    /// How the maze and the charts are drawn, and where the cursor is.
    pub view: View,
    /// The files of the run: the maze's, the export's.
    pub files: Files,
    /// The help overlay of the mode's keys is open (any key closes it).
    pub help: bool,
    /// The episode being recorded from the replay (`w`), frame by frame.
    pub recording: Option<super::app::teaching::Recording>,
    /// Effects raised while receiving snapshots ([`App::take_effects`]).
    pub pending: Vec<Effect>,
    /// The maze editor: on screen in `Mode::Editor`; kept when closed for training on
    /// unsaved edits.
    pub editor: Option<super::editor::Editor>,
    /// A message for the user (an error), until the next key.
    pub message: Option<String>,
    /// Glyphs and colours.
    pub looks: Looks,
    /// The key bindings of every mode.
    pub keymap: super::keymap::Keymap,
    /// The terminal's size (the mouse's positions are read against it).
    pub screen: Size,
    /// The user asked to quit.
    pub quit: bool,
}

/// The live run as the app knows it (the parameters shown at once, before the trainer
/// confirms them).
#[derive(Debug, Clone)]
pub struct LiveRun {
    /// Training paused.
    pub paused: bool,
    /// Index into the speed ladder.
    pub speed: usize,
    /// The parameters as the user set them.
    pub params: Params,
    /// The seed.
    pub seed: u64,
    /// The live run pauses once when it converges.
    pub pause_at_convergence: bool,
    /// Learning or operational.
    pub stage: Stage,
    /// The world of the operational stage, when it is not the maze learned on: while
    /// operating it is swapped into `maze` (so the screen draws it) and the learned maze here.
    pub operate_in: Option<Maze>,
    /// Who drives in the operational stage (`b` switches).
    pub driver: crate::operate::Driver,
    /// The lesson being played: its title and timeline.
    pub lesson: Option<(String, Vec<crate::lesson::Cue>)>,
}

/// How the maze and the charts are drawn.
#[derive(Debug, Clone)]
#[allow(clippy::struct_excessive_bools, reason = "independent facts, each its own switch")]
pub struct View {
    /// The cell under the cursor.
    pub cursor: Pos,
    /// What is drawn over the maze.
    pub layers: Layers,
    /// The heatmap's scale (`H` cycles off, linear, diverging, rank).
    pub heat: super::view::heat::Scale,
    /// What the maze is asked to show (`O`: `Q*`, `T`: the traces, else the learned Q).
    pub shown: Shown,
    /// Each cell's four action values on the maze, where cells are large enough (`Q`).
    pub four_values: bool,
    /// Presentation mode: the maze takes the whole screen (`F`).
    pub present: bool,
    /// Zoomed out: the whole maze, several cells to a screen cell.
    pub zoom: bool,
    /// The view of a big maze follows the robot (else the cursor).
    pub follow: bool,
    /// The first line of the lesson's note shown (a long note scrolls).
    pub note_scroll: u16,
    /// Frames left of the flash of the cells the last update changed.
    pub flash: u8,
    /// The episodes the learning curves show.
    pub curve_window: super::curves::Window,
    /// The curves' episodes on a log scale.
    pub log_x: bool,
    /// The screen is drawn as a frame of a recording: the replay's header says so where it
    /// says paused or running and the pace.
    pub recorded: bool,
}

/// The run's files.
#[derive(Debug, Clone, Default)]
pub struct Files {
    /// Where `x` writes the curves; `None` for `qmaze-curves-MAZE-seedN.csv` here.
    pub export: Option<std::path::PathBuf>,
    /// The file the maze came from, if any (the editor saves there).
    pub maze: Option<std::path::PathBuf>,
    /// That file has comments (which an editor's save would drop).
    pub comments: bool,
    /// How that file looked when read (the editor refuses to write over changes made since).
    pub stamp: Option<super::effect::Stamp>,
    /// The lesson's file, when one is playing (the picker offers the next after it).
    pub lesson: Option<std::path::PathBuf>,
}

/// The combinations `p` steps through: (shaping, memory, adaptive rates), all on first, then
/// each part off alone, then each part on alone, then none.
pub const PARTS: [(bool, Option<PlanningOrder>, bool); 9] = [
    (true, Some(PlanningOrder::Random), true),
    (true, Some(PlanningOrder::Priority), true),
    (false, Some(PlanningOrder::Random), true),
    (true, None, true),
    (true, Some(PlanningOrder::Random), false),
    (true, None, false),
    (false, Some(PlanningOrder::Random), false),
    (false, None, true),
    (false, None, false),
];

/// Commands to the live run's trainer, as effects.
pub(crate) fn live(cmds: impl IntoIterator<Item = TrainerCmd>) -> Vec<Effect> {
    cmds.into_iter().map(Effect::Live).collect()
}

/// Frames the cells changed by an update flash for (about half a second).
pub const FLASH_FRAMES: u8 = 16;

/// Rates change by this much per key press.
pub const RATE_STEP: f64 = 0.05;

impl App {
    /// A paused app on `maze`.
    #[must_use]
    pub fn new(maze: Maze, params: Params, seed: u64, looks: Looks) -> Self {
        let cursor = maze.start;
        Self {
            mode: Mode::Live,
            maze,
            snap: None,
            run: LiveRun {
                paused: true,
                speed: 5,
                params,
                seed,
                pause_at_convergence: true,
                stage: Stage::Learning,
                operate_in: None,
                driver: crate::operate::Driver::Learned,
                lesson: None,
            },
            view: View {
                cursor,
                layers: Layers { arrows: true, path: true },
                heat: super::view::heat::Scale::Linear,
                shown: Shown::Learned,
                four_values: false,
                present: false,
                zoom: false,
                follow: true,
                note_scroll: 0,
                flash: 0,
                curve_window: super::curves::Window::All,
                log_x: false,
                recorded: false,
            },
            files: Files::default(),
            help: false,
            recording: None,
            pending: Vec::new(),
            editor: None,
            message: None,
            keymap: super::keymap::Keymap::default(),
            looks,
            screen: Size::new(120, 40),
            quit: false,
        }
    }

    /// Steps per second at the current speed, `None` for turbo.
    #[must_use]
    pub fn speed_per_sec(&self) -> Option<u32> {
        SPEEDS[self.run.speed]
    }

    fn rates(&self) -> TrainerCmd {
        TrainerCmd::Rates {
            alpha: self.run.params.alpha,
            gamma: self.run.params.gamma,
            epsilon: self.run.params.epsilon.start,
        }
    }

    fn move_cursor(&mut self, dx: i64, dy: i64) {
        let x = (i64::from(self.view.cursor.x) + dx).clamp(0, self.maze.width() as i64 - 1);
        let y = (i64::from(self.view.cursor.y) + dy).clamp(0, self.maze.height() as i64 - 1);
        self.view.cursor = Pos::new(x as u32, y as u32);
    }

    /// Whether a help overlay is open (the app's or the editor's).
    #[must_use]
    pub fn help_open(&self) -> bool {
        self.help || (self.mode == Mode::Editor && self.editor.as_ref().is_some_and(|e| e.help))
    }

    /// Closes an open help overlay; `false` if none was open.
    pub fn close_help(&mut self) -> bool {
        let open = self.help_open();
        self.help = false;
        if let Some(ed) = self.editor.as_mut() {
            ed.help = false;
        }
        open
    }

    /// The keymap in force.
    #[must_use]
    pub fn key_mode(&self) -> super::keymap::KeyMode {
        self.mode.keys(self.editor.as_ref())
    }

    /// Applies an action in the current mode; returns what must happen outside the app.
    pub fn update(&mut self, action: Action) -> Vec<Effect> {
        if action == Action::SaveScreen {
            // before the message line changes: the picture is the screen as it is
            return vec![self.save_screen()];
        }
        if !matches!(self.mode, Mode::Editor) && !matches!(action, Action::Click(..)) {
            self.message = None;
        }
        match self.mode {
            Mode::Live => self.update_live(action),
            Mode::ReplayPrompt(_) => self.replay_prompt_update(action),
            Mode::Replay => self.replay_update(action),
            Mode::Compare(ref c) if c.rival.is_some() => self.rivals_update(action),
            Mode::Compare(_) => self.compare_update(action),
            Mode::Picker(_) => self.picker_update(action),
            Mode::Sweep(_) => self.sweep_update(action),
            Mode::Editor => self.editor_update(action),
            Mode::Confirm(_) => self.confirm_update(action),
            Mode::Drive => self.drive_update(action),
        }
    }

    /// Takes what a file effect gave; returns what must happen next.
    pub fn outcome(&mut self, outcome: EffectOutcome) -> Vec<Effect> {
        match outcome {
            EffectOutcome::Mazes(picker) => {
                // during a lesson, the next one is offered first
                let picker = match &self.files.lesson {
                    Some(current) => picker.after_lesson(current),
                    None => picker,
                };
                self.mode = Mode::Picker(picker);
                vec![]
            }
            EffectOutcome::MazeLoaded(result) => self.maze_loaded(result),
            EffectOutcome::LessonLoaded(result) => self.lesson_loaded(result),
            EffectOutcome::MazeSaved { path, result } => {
                let requests = self.editor.as_mut().map(|ed| ed.saved(path, result)).unwrap_or_default();
                self.editor_requests(requests)
            }
            EffectOutcome::LessonSaved { path, taken, result } => {
                let taken = if taken { "; the first name was taken" } else { "" };
                self.message = Some(match result {
                    Ok(()) => format!("saved as a lesson: {} (qmaze tui --lesson {0}{taken})", path.display()),
                    Err(e) => format!("could not save the lesson to {}: {e}", path.display()),
                });
                vec![]
            }
            EffectOutcome::PictureSaved { path, taken, result } => {
                self.picture_saved(&path, taken, result);
                vec![]
            }
            EffectOutcome::Exported(said) => {
                self.message = Some(said);
                vec![]
            }
            EffectOutcome::Generated(request, maze) => {
                if let Some(ed) = self.editor.as_mut() {
                    ed.generated(request, maze.map(|m| *m));
                }
                vec![]
            }
            EffectOutcome::PairFailed(e) => {
                self.mode = Mode::Live;
                self.message = Some(e);
                vec![]
            }
        }
    }

    /// A picture written (or not): said, and a recording's files, which arrive one after the
    /// other, named together.
    fn picture_saved(&mut self, path: &std::path::Path, taken: bool, result: Result<(), String>) {
        let said = match result {
            Ok(()) if taken => format!("{} (the first name was taken)", path.display()),
            Ok(()) => path.display().to_string(),
            Err(e) => format!("could not write {}: {e}", path.display()),
        };
        self.message = Some(match self.message.take() {
            Some(m) if m.starts_with("written: ") && !said.starts_with("could not") => format!("{m} and {said}"),
            Some(m) if m.contains("frames recorded") && !said.starts_with("could not") => {
                format!("written: {said} ({m})")
            }
            _ if said.starts_with("could not") => said,
            _ => format!("written: {said}"),
        });
    }

    /// Driving by hand: the arrows make real steps; the view's own keys work; Esc leaves.
    fn drive_update(&mut self, action: Action) -> Vec<Effect> {
        let m = match action {
            Action::DriveUp => crate::maze::Move::Up,
            Action::DriveDown => crate::maze::Move::Down,
            Action::DriveLeft => crate::maze::Move::Left,
            Action::DriveRight => crate::maze::Move::Right,
            Action::Close => {
                self.mode = Mode::Live;
                let run = self.keymap.of(KeyMode::Live).main_keys(Action::TogglePause);
                self.message = Some(format!("back to the live screen: {run} runs the policy again"));
                return vec![];
            }
            Action::Step | Action::ToggleHeatmap | Action::ToggleArrows | Action::Help => {
                return self.update_live(action);
            }
            _ => return vec![],
        };
        vec![Effect::Live(TrainerCmd::Drive(m))]
    }

    fn update_live(&mut self, action: Action) -> Vec<Effect> {
        match action {
            Action::Quit => self.quit_asked(),
            Action::Drive => self.start_driving(),
            Action::Edit if self.run.stage == Stage::Operational => {
                let m = self.keymap.of(KeyMode::Live).main_keys(Action::ToggleStage);
                self.message = Some(format!("the editor edits the maze learned on: {m} goes back to it first"));
                vec![]
            }
            Action::Edit => {
                self.open_editor();
                vec![]
            }
            Action::CycleDriver if self.run.stage == Stage::Operational => self.switch_driver(),
            Action::Compare if self.run.stage == Stage::Operational => self.open_rivals(),
            Action::CycleDriver => {
                let m = self.keymap.of(KeyMode::Live).main_keys(Action::ToggleStage);
                self.message = Some(format!(
                    "the drivers (learned, A*, D* Lite, potential) run in the operational stage: {m} goes there"
                ));
                vec![]
            }
            Action::Compare => {
                let other = crate::live::pair::counterpart(self.run.params);
                self.open_compare([self.run.params, other])
            }
            Action::Replay => {
                self.ask_replay();
                vec![]
            }
            Action::SaveLesson => self.save_lesson(),
            Action::ExportCsv => self.export_csv(),
            Action::OpenSweep => {
                let p = &self.run.params;
                self.mode = Mode::Sweep(crate::live::sweep_grid::SweepView::near(p.alpha, p.gamma));
                vec![Effect::StartSweep]
            }
            Action::OpenPicker => vec![Effect::ListMazes],
            Action::Click(col, row) => self.click(col, row),
            Action::UseAgent if self.run.params.agent.is_none() => {
                self.message = Some(String::from("no agent in this run: start qmaze with --agent CMD to use your own"));
                vec![]
            }
            // each of these starts learning afresh: asked first
            a if matches!(a, Action::ResetQ | Action::NewSeed | Action::CycleParts) || a.algorithm().is_some() => {
                self.ask_first(confirm::Pending::Action(action)).unwrap_or_else(|| live(self.run_action(action)))
            }
            other => live(self.run_action(other)),
        }
    }

    /// Driving by hand, in the learning stage only (each move is an update).
    fn start_driving(&mut self) -> Vec<Effect> {
        if self.run.stage == Stage::Operational {
            let m = self.keymap.of(KeyMode::Live).main_keys(Action::ToggleStage);
            self.message = Some(format!("driving by hand is learning: {m} goes back to the learning stage first"));
            return vec![];
        }
        self.mode = Mode::Drive;
        self.run.paused = true;
        let leave = self.keymap.of(KeyMode::Drive).main_keys(Action::Close);
        self.message = Some(format!(
            "driving: the arrow keys move the robot, each move a real update (the step panel); {leave} leaves"
        ));
        vec![Effect::Live(TrainerCmd::SetPaused(true))]
    }

    /// Asks which episode to replay (the last one offered), once there is one.
    fn ask_replay(&mut self) {
        let last = self.snap.as_ref().map_or(0, |s| s.counts.episodes);
        if last == 0 {
            self.message = Some(String::from("no episode to replay yet"));
        } else {
            self.mode = Mode::ReplayPrompt(super::input::Input::suggest(last.to_string()));
        }
    }

    /// Quit: unless edits trained on were never saved, when the editor asks what to do with them.
    pub(crate) fn quit_asked(&mut self) -> Vec<Effect> {
        match self.editor.as_mut().filter(|e| e.dirty()) {
            Some(ed) => {
                ed.quit_app = true;
                ed.close(false);
                self.mode = Mode::Editor;
            }
            None => self.quit = true,
        }
        vec![]
    }

    /// A left click: the cell under it takes the cursor; on a learning curve it offers that
    /// episode's replay (on the live screen).
    pub(crate) fn click(&mut self, col: u16, row: u16) -> Vec<Effect> {
        let size = self.screen;
        if size.width < super::view::MIN_WIDTH || size.height < super::view::MIN_HEIGHT {
            return vec![];
        }
        let screen = ratatui::layout::Rect::new(0, 0, size.width, size.height);
        if let Some(p) = super::view::maze_cell_at(self, screen, col, row) {
            self.view.cursor = p;
        } else if self.mode == Mode::Live
            && let Some(e) = super::view::charts::episode_at(self, screen, col, row)
        {
            self.mode = Mode::ReplayPrompt(super::input::Input::suggest(e.to_string()));
        }
        vec![]
    }

    /// What receiving snapshots raised (the recording's next step, its files), for the
    /// runner to carry out.
    pub fn take_effects(&mut self) -> Vec<Effect> {
        std::mem::take(&mut self.pending)
    }

    /// Takes a snapshot from the trainer.
    pub fn receive(&mut self, snap: Box<Snapshot>) {
        // one published before a switch of maze is for the old grid: drop it
        if snap.values.len() == self.maze.cells() {
            let before = self.snap.as_ref().and_then(|s| s.step.as_ref()).map(|s| (s.number, s.from, s.update.new));
            let now = snap.step.as_ref().map(|s| (s.number, s.from, s.update.new));
            if self.snap.as_ref().map(|s| &s.lesson.note) != Some(&snap.lesson.note) {
                self.view.note_scroll = 0; // a new note starts at its top
            }
            if now.is_some() && now != before {
                self.view.flash = FLASH_FRAMES;
            }
            self.snap = Some(snap);
            self.record_frame();
        }
    }

    /// Whether the screen changes by itself from frame to frame (the changed cells' flash).
    #[must_use]
    pub const fn animating(&self) -> bool {
        self.view.flash > 0
    }

    /// One frame has been drawn: the flash fades.
    pub fn frame_drawn(&mut self) {
        self.view.flash = self.view.flash.saturating_sub(1);
    }

    /// Whether the changed cells are lit in this frame (on and off while the flash lasts).
    #[must_use]
    pub const fn flash_on(&self) -> bool {
        self.view.flash > 0 && (self.view.flash / 4) % 2 == 1
    }
}
