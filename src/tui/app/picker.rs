//! The maze picker: the built-in mazes and the files of `mazes/`, and its keys.

use super::{App, Stage, TrainerCmd};
use crate::tui::effect::{Effect, Loaded};
use crate::tui::keymap::Action;
use crate::tui::mode::Mode;

/// What a picker's line opens.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Open {
    /// A maze: a built-in's name or a file.
    Maze(String),
    /// A lesson file.
    Lesson(std::path::PathBuf),
}

/// A picker's line: what it is called, what it is about, what it opens.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Item {
    /// The name shown.
    pub label: String,
    /// Its description (a maze's) or title (a lesson's).
    pub about: String,
    /// What choosing it opens.
    pub open: Open,
}

impl Item {
    /// A maze's line.
    #[must_use]
    pub fn maze(label: impl Into<String>, about: impl Into<String>, spec: impl Into<String>) -> Self {
        Self { label: label.into(), about: about.into(), open: Open::Maze(spec.into()) }
    }
}

/// The picker: the built-in mazes, the files of `mazes/` and the lessons of `lessons/`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Picker {
    /// What can be opened.
    pub items: Vec<Item>,
    /// The highlighted item.
    pub selected: usize,
}

impl Picker {
    /// The built-ins, the `.toml` files of `mazes` that are not built-in copies, then the
    /// lessons of `lessons` by file name, each with its title (read by the runner:
    /// [`crate::tui::effect::perform_io`]).
    #[must_use]
    pub fn new(mazes: &std::path::Path, lessons: &std::path::Path) -> Self {
        let mut items: Vec<Item> = crate::maze::presets::names()
            .map(|n| {
                let about =
                    crate::maze::presets::builtin(n).and_then(Result::ok).map(|m| m.description).unwrap_or_default();
                Item::maze(n, format!("built in · {about}"), n)
            })
            .collect();
        for f in toml_files(mazes) {
            let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            let same = crate::maze::presets::builtin(&stem).and_then(Result::ok);
            let file = crate::maze::presets::load(&f.to_string_lossy());
            let about = match &file {
                Ok(m) => m.description.clone(),
                Err(e) => format!("(not valid: {e})"),
            };
            if same.is_none() || same != file.ok() {
                items.push(Item::maze(f.display().to_string(), about, f.display().to_string()));
            }
        }
        // the lessons (not the maze files kept beside them)
        for f in toml_files(lessons) {
            let Ok(src) = crate::files::read_text(&f, crate::files::MAX_LESSON) else { continue };
            if !crate::lesson::is_lesson_text(&src) {
                continue;
            }
            let about = crate::lesson::Lesson::parse(&src, &f.display().to_string())
                .map_or_else(|e| format!("(not valid: {e})"), |l| format!("lesson · {}", l.title));
            items.push(Item { label: f.display().to_string(), about, open: Open::Lesson(f) });
        }
        Self { items, selected: 0 }
    }

    /// The picker with the lesson after `current` (by file name) selected, when there is one.
    #[must_use]
    pub fn after_lesson(mut self, current: &std::path::Path) -> Self {
        let lessons: Vec<usize> =
            self.items.iter().enumerate().filter(|(_, i)| matches!(i.open, Open::Lesson(_))).map(|(k, _)| k).collect();
        let at = lessons.iter().position(|&k| matches!(&self.items[k].open, Open::Lesson(p) if p == current));
        if let Some(&next) = at.and_then(|a| lessons.get(a + 1)) {
            self.selected = next;
        }
        self
    }
}

/// The `.toml` files of `dir`, by name; a file whose name is not UTF-8 is left out, as every
/// command refuses it (`file names must be UTF-8 text`): listed, it could not be opened.
fn toml_files(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.to_str().is_some() && p.extension().is_some_and(|e| e == "toml"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

impl Open {
    /// The effect that opens it.
    #[must_use]
    pub fn effect(&self) -> Effect {
        match self {
            Self::Maze(spec) => Effect::LoadMaze(spec.clone()),
            Self::Lesson(path) => Effect::LoadLesson(path.clone()),
        }
    }

    /// Its name in a question or a message.
    #[must_use]
    pub fn name(&self) -> String {
        match self {
            Self::Maze(spec) => spec.clone(),
            Self::Lesson(path) => format!("the lesson {}", path.display()),
        }
    }
}

impl App {
    /// An action while the picker is open: move, open the highlighted maze, or close.
    pub(super) fn picker_update(&mut self, action: Action) -> Vec<Effect> {
        let Mode::Picker(picker) = &mut self.mode else { return vec![] };
        let n = picker.items.len().max(1);
        match action {
            Action::CursorUp => picker.selected = (picker.selected + n - 1) % n,
            Action::CursorDown => picker.selected = (picker.selected + 1) % n,
            Action::Help => self.help = !self.help,
            Action::Close => self.mode = Mode::Live,
            Action::Quit => {
                self.mode = Mode::Live;
                return self.quit_asked();
            }
            Action::Choose => {
                let Some(open) = picker.items.get(picker.selected).map(|i| i.open.clone()) else { return vec![] };
                self.mode = Mode::Live;
                return self.ask_first(super::Pending::Open(open.clone())).unwrap_or_else(|| vec![open.effect()]);
            }
            _ => {}
        }
        vec![]
    }

    /// A lesson loaded from the picker: the live run starts afresh on its maze, parameters and
    /// seed with its timeline (side by side when it compares); or what was wrong with it.
    pub(super) fn lesson_loaded(
        &mut self,
        result: Result<Box<crate::tui::effect::LessonStart>, String>,
    ) -> Vec<Effect> {
        let l = match result {
            Ok(l) => *l,
            Err(e) => {
                self.message = Some(e);
                return vec![];
            }
        };
        let Loaded { maze, file, comments, stamp } = l.maze;
        self.files = super::Files { maze: file, comments, stamp, lesson: Some(l.path), ..self.files.clone() };
        self.view.cursor = maze.start;
        self.maze = maze.clone();
        self.snap = None;
        self.run.params = l.params;
        self.run.seed = l.seed;
        self.run.stage = Stage::Learning;
        self.run.paused = true;
        // a lesson's timeline makes its own pauses
        self.run.pause_at_convergence = false;
        self.run.lesson = Some((l.title.clone(), l.cues.clone()));
        self.view.note_scroll = 0;
        let mut effects = vec![
            Effect::StartLive { maze: Box::new(maze), params: l.params, seed: l.seed },
            Effect::Live(TrainerCmd::Speed(self.run.speed)),
            Effect::Live(TrainerCmd::Lesson(l.cues)),
        ];
        self.run.operate_in.clone_from(&l.operate_in);
        if let Some(other) = l.operate_in {
            effects.push(Effect::Live(TrainerCmd::OperateIn(Box::new(other))));
        }
        if let Some(sides) = l.compare {
            effects.extend(self.open_compare(sides));
        }
        self.message = Some(format!("lesson: {}", l.title));
        effects
    }

    /// A maze loaded from the picker: learning starts on it afresh; or what was wrong with it.
    pub(super) fn maze_loaded(&mut self, result: Result<Box<Loaded>, String>) -> Vec<Effect> {
        match result {
            Ok(loaded) => {
                let Loaded { maze, file, comments, stamp } = *loaded;
                self.files.maze = file;
                self.files.comments = comments;
                self.files.stamp = stamp;
                self.view.cursor = maze.start;
                self.maze = maze.clone();
                self.run.stage = Stage::Learning;
                self.snap = None;
                vec![Effect::Live(TrainerCmd::Maze { maze: Box::new(maze), keep_q: false })]
            }
            Err(e) => {
                self.message = Some(e);
                vec![]
            }
        }
    }
}
