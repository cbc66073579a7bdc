//! The maze picker: the built-in mazes and the files of `mazes/`, and its keys.

use super::{App, Stage, TrainerCmd};
use crate::tui::effect::{Effect, Loaded};
use crate::tui::keymap::Action;
use crate::tui::mode::Mode;

/// The maze picker: built-in mazes and the files of `mazes/`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Picker {
    /// What can be opened: a name to show and what to load.
    pub items: Vec<(String, String)>,
    /// The highlighted item.
    pub selected: usize,
}

impl Picker {
    /// The built-ins, then the `.toml` files of `dir` that are not built-in copies (read by the
    /// runner: [`crate::tui::effect::perform_io`]).
    #[must_use]
    pub fn new(dir: &std::path::Path) -> Self {
        let mut items: Vec<(String, String)> =
            crate::maze::presets::names().map(|n| (format!("{n} (built in)"), n.to_owned())).collect();
        let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
            .map(|d| {
                d.filter_map(Result::ok)
                    .map(|e| e.path())
                    .filter(|p| p.extension().is_some_and(|e| e == "toml"))
                    .collect()
            })
            .unwrap_or_default();
        files.sort();
        for f in files {
            let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            let same = crate::maze::presets::builtin(&stem).and_then(Result::ok);
            let file = crate::maze::presets::load(&f.to_string_lossy()).ok();
            if same.is_none() || same != file {
                items.push((f.display().to_string(), f.display().to_string()));
            }
        }
        Self { items, selected: 0 }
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
                let spec = picker.items.get(picker.selected).map(|i| i.1.clone()).unwrap_or_default();
                self.mode = Mode::Live;
                return self
                    .ask_first(super::Pending::Maze(spec.clone()))
                    .unwrap_or_else(|| vec![Effect::LoadMaze(spec)]);
            }
            _ => {}
        }
        vec![]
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
