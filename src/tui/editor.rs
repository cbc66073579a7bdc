//! The maze editor: its state, its edits with undo and redo, and saving. Keys and the mouse
//! arrive through [`keys`]; [`view`] draws it. It knows nothing of the trainer: leaving it
//! says what the app should do ([`Exit`]).

mod edits;
pub mod keys;
pub mod view;

use std::path::{Path, PathBuf};

use crate::maze::edit::{self, Check};
use crate::maze::{Maze, Pos, format};

/// Cells of history kept for undo, all levels together: at most [`MAX_UNDO`] levels, fewer on
/// big mazes (64 levels at 1024 × 1024).
pub const UNDO_CELLS: usize = 1 << 26;
/// The most undo levels kept.
pub const MAX_UNDO: usize = 10_000;
/// Mazes up to this many cells are re-checked at every cell of a mouse stroke.
const STROKE_CHECK_CELLS: usize = 64 * 64;

/// A save the editor asks for: the maze's text to `path`; `overwrite` when another file there
/// may be replaced (its own file, or confirmed).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SaveRequest {
    /// Where.
    pub path: PathBuf,
    /// The maze file's text.
    pub text: String,
    /// Replace a file that is there.
    pub overwrite: bool,
    /// How its own file looked when last read or written (a save refuses to write over
    /// changes made on disk meanwhile); `None` to write regardless.
    pub stamp: Option<crate::tui::effect::Stamp>,
}

/// Random obstacles the editor asks for: made off the screen's thread (a dense 1024 × 1024
/// takes seconds), then handed back ([`Editor::generated`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GenerateRequest {
    /// The maze's width.
    pub width: usize,
    /// Its height.
    pub height: usize,
    /// Walls to place.
    pub count: usize,
    /// The seed.
    pub seed: u64,
}

/// What the editor asks the app to do when it closes.
#[derive(Debug, Clone, PartialEq)]
pub enum Exit {
    /// Leave the editor (back to the live screen, or out of the app if it was opened alone).
    Close,
    /// Train on this maze, keeping the Q-table if `keep_q`.
    Train { maze: Box<Maze>, keep_q: bool },
}

/// A question or a line of input the editor waits on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Prompt {
    /// New size, as `WxH`.
    Size(String),
    /// Save as: a file path.
    SaveAs(String),
    /// Which maze to generate.
    Generate,
    /// Random obstacles: density in percent and seed, as `DENSITY SEED`.
    Random(String),
    /// Unsaved changes before leaving: save, discard or stay.
    Unsaved,
    /// The file had comments that saving drops: save anyway?
    DropComments(PathBuf),
    /// The file exists: overwrite it?
    Overwrite(PathBuf),
    /// The file changed on disk since it was read: overwrite those changes?
    ChangedOnDisk(PathBuf),
    /// Same shape as the maze being learned: keep its Q-table?
    KeepQ,
}

/// The recovery file of the maze file at `path` (or of an untitled maze).
fn recovery_path(path: Option<&Path>) -> PathBuf {
    let file = path.map_or_else(|| PathBuf::from("untitled.toml"), Path::to_path_buf);
    let mut name = file.file_name().map_or_else(|| "untitled.toml".into(), std::ffi::OsStr::to_os_string);
    name.push(".save");
    file.with_file_name(name)
}

/// What the editor says on opening `path` when a stopped session left its edits beside it.
fn recovered_note(path: &Path) -> Option<String> {
    let saved = recovery_path(Some(path));
    saved.is_file().then(|| {
        format!(
            "{} holds unsaved edits from a session that was stopped: open it to take them back, then remove it",
            saved.display()
        )
    })
}

/// What the editor asks of the app, returned by each of its actions: a save, random obstacles
/// to make off the screen's thread, or leaving.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// Save the maze.
    Save(SaveRequest),
    /// Make random obstacles.
    Generate(GenerateRequest),
    /// The editor has closed.
    Exit(Exit),
}

/// The editor's state.
#[derive(Debug, Clone)]
#[allow(clippy::struct_excessive_bools, reason = "independent facts, each its own switch")]
pub struct Editor {
    /// The maze being edited.
    pub maze: Maze,
    /// Where Ctrl-S saves; `None` until saved as.
    pub path: Option<PathBuf>,
    /// The maze as last saved (or opened): the edits are unsaved while they differ.
    saved: Maze,
    undo: Vec<Maze>,
    redo: Vec<Maze>,
    /// The cell under the cursor.
    pub cursor: Pos,
    /// The mover being edited: `Some(i)` obstacle `i`, or the target as `Some(obstacles.len())`.
    pub selected: Option<usize>,
    /// The first corner of a rectangle to fill.
    pub anchor: Option<Pos>,
    /// The question open, if any.
    pub prompt: Option<Prompt>,
    /// The help overlay is open.
    pub help: bool,
    /// The last thing done or gone wrong, until the next key.
    pub message: Option<String>,
    /// The status line's check of the maze.
    pub check: Check,
    /// The file on disk had comments, which a save would drop.
    comments: bool,
    /// How its file looked when last read or written.
    pub stamp: Option<crate::tui::effect::Stamp>,
    /// A mouse stroke under way: painting walls (`true`) or erasing.
    stroke: Option<bool>,
    /// The shape of the maze being learned, if any: (width, height, states).
    pub learning: Option<(usize, usize, usize)>,
    /// Leaving quits the app (opened by `qmaze edit`).
    pub alone: bool,
    /// The app is quitting once the editor closes (it asked about unsaved edits).
    pub quit_app: bool,
    /// The line of input holds a suggestion that the first character typed replaces (save as).
    pub fresh_input: bool,
    /// Leave once the save under way has succeeded (unsaved edits: `s`).
    pub close_after_save: bool,
    /// What the editor asks of the app since its last action (returned by the action).
    requests: Vec<Request>,
    /// The seed of the next perfect maze generated.
    pub seed: u64,
}

/// Rows of the Q-table a maze needs, if it can be trained on.
#[must_use]
pub fn states(maze: &Maze) -> Option<usize> {
    crate::world::World::new(maze).ok().map(|w| w.states())
}

impl Editor {
    /// An editor on `maze`, saving to `path`; `comments` when the file on disk has comments.
    #[must_use]
    pub fn new(maze: Maze, path: Option<PathBuf>, comments: bool) -> Self {
        let check = edit::check(&maze);
        Self {
            cursor: maze.start,
            saved: maze.clone(),
            maze,
            path,
            undo: Vec::new(),
            redo: Vec::new(),
            selected: None,
            anchor: None,
            prompt: None,
            help: false,
            message: None,
            check,
            comments,
            stamp: None,
            stroke: None,
            learning: None,
            alone: false,
            quit_app: false,
            close_after_save: false,
            fresh_input: false,
            requests: Vec::new(),
            seed: 1,
        }
    }

    /// Opens a maze file: an existing file is read (with its comments noted), a new one starts
    /// as an empty maze of `size`, or asks for a size when `size` is `None`.
    ///
    /// # Errors
    /// A file that exists but cannot be read or parsed, with its line and column.
    pub fn open(path: &Path, size: Option<(usize, usize)>) -> Result<Self, crate::files::FileError> {
        let name = path.display().to_string();
        let stem = path.file_stem().map_or_else(|| String::from("untitled"), |s| s.to_string_lossy().into_owned());
        if std::fs::symlink_metadata(path).is_ok() {
            let bytes = crate::files::read_bounded(path, crate::files::MAX_MAZE)
                .map_err(|e| crate::files::FileError::whole(&name, format!("cannot read: {e}")))?;
            let maze = format::parse_bytes(&bytes, &name, &stem)?;
            let comments = std::str::from_utf8(&bytes).is_ok_and(format::has_comments);
            let mut ed = Self::new(maze, Some(path.to_path_buf()), comments);
            ed.stamp = crate::tui::effect::Stamp::of(path);
            ed.message = recovered_note(path);
            return Ok(ed);
        }
        // a built-in maze's name: a copy, to save as a file of its own
        if path.extension().is_none()
            && let Some(Ok(maze)) = crate::maze::presets::builtin(&name)
        {
            let mut ed = Self::new(maze, None, false);
            ed.message = Some(format!("the built-in {name}: Ctrl-S saves a copy (as {name}.toml, asked)"));
            return Ok(ed);
        }
        let (w, h) = size.unwrap_or((16, 16));
        let mut maze = Maze::empty(w, h);
        maze.name = stem;
        let mut ed = Self::new(maze, Some(path.to_path_buf()), false);
        ed.message = recovered_note(path);
        if size.is_none() {
            ed.ask_line(Prompt::Size(crate::maze::format_size(w, h)));
        }
        Ok(ed)
    }

    /// Where the unsaved edits go when a stop signal ends the app (`FILE.toml.save`, as nano
    /// does; `untitled.toml.save` for a maze never saved).
    #[must_use]
    pub fn recovery_path(&self) -> PathBuf {
        recovery_path(self.path.as_deref())
    }

    /// Writes the unsaved edits to a recovery file of a free name (never replacing one); where.
    ///
    /// # Errors
    /// The file cannot be written.
    pub fn write_recovery(&self) -> std::io::Result<PathBuf> {
        crate::files::write_new(&self.recovery_path(), format::write(&self.maze).as_bytes())
    }

    /// Whether there are edits not saved.
    #[must_use]
    pub fn dirty(&self) -> bool {
        self.maze != self.saved
    }

    /// Undo levels kept for this maze's size.
    #[must_use]
    pub fn undo_levels(&self) -> usize {
        (UNDO_CELLS / self.maze.cells().max(1)).clamp(16, MAX_UNDO)
    }

    /// Undo levels available now.
    #[must_use]
    pub fn can_undo(&self) -> usize {
        self.undo.len()
    }

    fn remember(&mut self) {
        if self.undo.len() >= self.undo_levels() {
            self.undo.remove(0);
        }
        self.undo.push(self.maze.clone());
        self.redo.clear();
    }

    /// Applies one edit as one undo level; an edit that changes nothing leaves no level.
    pub fn edit(&mut self, f: impl FnOnce(&mut Maze)) {
        self.remember();
        f(&mut self.maze);
        if self.undo.last() == Some(&self.maze) {
            self.undo.pop();
        }
        self.changed();
    }

    /// Re-checks the maze after a change (and keeps the selection and cursor valid).
    fn changed(&mut self) {
        if self.selected.is_some_and(|i| i > self.maze.obstacles.len()) {
            self.selected = None;
        }
        if !self.maze.contains(self.cursor) {
            self.cursor = self.maze.start;
        }
        self.check = edit::check(&self.maze);
    }

    /// Back one edit.
    pub fn undo(&mut self) {
        match self.undo.pop() {
            Some(m) => {
                self.redo.push(std::mem::replace(&mut self.maze, m));
                self.changed();
            }
            None => self.message = Some(String::from("nothing to undo")),
        }
    }

    /// Forward one undone edit.
    pub fn redo(&mut self) {
        match self.redo.pop() {
            Some(m) => {
                self.undo.push(std::mem::replace(&mut self.maze, m));
                self.changed();
            }
            None => self.message = Some(String::from("nothing to redo")),
        }
    }

    /// Asks to save to `path`: a maze that would not load back (its target unreachable
    /// included) is not written, and the status line says why; a file whose comments would be
    /// lost is asked about first (`confirmed` skips that). The write itself is the app's to
    /// do ([`SaveRequest`]); [`Editor::saved`] takes how it went.
    #[must_use]
    pub fn save(&mut self, path: PathBuf, confirmed: bool) -> Option<SaveRequest> {
        if let Some(problem) = &self.check.problem {
            self.message = Some(format!("not saved: {problem}"));
            self.close_after_save = false;
            return None;
        }
        let same_file = self.path.as_deref() == Some(path.as_path());
        if !confirmed && same_file && self.comments {
            self.prompt = Some(Prompt::DropComments(path));
            return None;
        }
        let stamp = self.stamp.filter(|_| same_file && !confirmed);
        Some(SaveRequest { path, text: format::write(&self.maze), overwrite: same_file || confirmed, stamp })
    }

    /// Asks the app for `r` (returned with the action's other requests).
    pub(crate) fn request(&mut self, r: Request) {
        self.requests.push(r);
    }

    /// What the editor has asked of the app since this was last called.
    #[must_use]
    pub fn take_requests(&mut self) -> Vec<Request> {
        std::mem::take(&mut self.requests)
    }

    /// How a save went: saved (and left, if that was asked), another file in the way (asks
    /// whether to overwrite it), or failed with its reason. What it asks of the app then.
    pub fn saved(
        &mut self,
        path: PathBuf,
        result: Result<Option<crate::tui::effect::Stamp>, crate::tui::effect::SaveError>,
    ) -> Vec<Request> {
        use crate::tui::effect::SaveError;
        match result {
            Ok(stamp) => {
                self.stamp = stamp;
                self.saved = self.maze.clone();
                self.comments = false;
                self.message = Some(format!("saved {}", path.display()));
                self.path = Some(path);
                if std::mem::take(&mut self.close_after_save) {
                    self.close(true);
                }
            }
            Err(SaveError::Exists) => self.prompt = Some(Prompt::Overwrite(path)),
            Err(SaveError::Changed) => self.prompt = Some(Prompt::ChangedOnDisk(path)),
            Err(SaveError::Failed(e)) => {
                self.close_after_save = false;
                self.quit_app = false;
                self.message = Some(format!("could not save {}: {e}; nothing on disk was changed", path.display()));
            }
        }
        self.take_requests()
    }

    /// Opens a line of input holding a suggestion (a size, a file name, a density): the first
    /// character typed replaces it.
    pub(crate) fn ask_line(&mut self, prompt: Prompt) {
        self.prompt = Some(prompt);
        self.fresh_input = true;
    }

    /// Ctrl-S: save to the file, or ask where when there is none.
    #[must_use]
    pub fn save_here(&mut self) -> Option<SaveRequest> {
        if let Some(p) = self.path.clone() {
            self.save(p, false)
        } else {
            self.ask_line(Prompt::SaveAs(format!("{}.toml", self.maze.name)));
            None
        }
    }

    /// The random obstacles asked for, made: the maze they give, or `None` when no placement
    /// keeps the target reachable.
    pub fn generated(&mut self, request: GenerateRequest, maze: Option<Maze>) {
        let GenerateRequest { count, seed, .. } = request;
        match maze {
            Some(m) => {
                self.replace(m);
                self.message = Some(format!("{count} random obstacles, seed {seed}"));
            }
            None => {
                self.message =
                    Some(format!("no placement of {count} walls leaves the target reachable: try a lower density"));
            }
        }
    }

    /// Leave: asks first when there are unsaved edits.
    pub fn close(&mut self, confirmed: bool) {
        if self.dirty() && !confirmed {
            self.prompt = Some(Prompt::Unsaved);
        } else {
            self.requests.push(Request::Exit(Exit::Close));
        }
    }

    /// Train on this maze: asks whether to keep the Q-table when its shape is that of the maze
    /// being learned.
    pub fn train(&mut self, keep_q: Option<bool>) {
        if let Some(problem) = &self.check.problem {
            self.message = Some(format!("cannot train on this maze: {problem}"));
            return;
        }
        let same = self.learning.is_some_and(|(w, h, s)| {
            (w, h) == (self.maze.width(), self.maze.height()) && states(&self.maze) == Some(s)
        });
        match keep_q {
            None if same => self.prompt = Some(Prompt::KeepQ),
            keep => {
                let keep_q = same && keep == Some(true);
                self.requests.push(Request::Exit(Exit::Train { maze: Box::new(self.maze.clone()), keep_q }));
            }
        }
    }
}

#[cfg(test)]
mod tests;
