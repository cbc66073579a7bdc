//! The maze editor: its state, its edits with undo and redo, and saving. Keys and the mouse
//! arrive through [`keys`]; [`view`] draws it. It knows nothing of the trainer: leaving it
//! says what the app should do ([`Exit`]).

#[path = "editor/keys.rs"]
pub mod keys;
#[path = "editor/view.rs"]
pub mod view;

use std::path::{Path, PathBuf};

use qmaze::maze::edit::{self, Check};
use qmaze::maze::{Maze, Motion, Mover, Pos, format};

/// Cells of history kept for undo, all levels together: at most [`MAX_UNDO`] levels, fewer on
/// big mazes (64 levels at 1024 × 1024).
pub const UNDO_CELLS: usize = 1 << 26;
/// The most undo levels kept.
pub const MAX_UNDO: usize = 10_000;
/// Mazes up to this many cells are re-checked at every cell of a mouse stroke.
const STROKE_CHECK_CELLS: usize = 64 * 64;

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
    /// Same shape as the maze being learned: keep its Q-table?
    KeepQ,
}

/// The editor's state.
#[derive(Debug, Clone)]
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
    /// A mouse stroke under way: painting walls (`true`) or erasing.
    stroke: Option<bool>,
    /// The shape of the maze being learned, if any: (width, height, states).
    pub learning: Option<(usize, usize, usize)>,
    /// Leaving quits the app (opened by `qmaze edit`).
    pub alone: bool,
    /// The app is quitting once the editor closes (it asked about unsaved edits).
    pub quit_app: bool,
    /// Set when the editor has closed; the app takes it.
    pub exit: Option<Exit>,
    /// The seed of the next perfect maze generated.
    pub seed: u64,
}

/// Rows of the Q-table a maze needs, if it can be trained on.
#[must_use]
pub fn states(maze: &Maze) -> Option<usize> {
    qmaze::world::World::new(maze).ok().map(|w| w.states())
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
            stroke: None,
            learning: None,
            alone: false,
            quit_app: false,
            exit: None,
            seed: 1,
        }
    }

    /// Opens a maze file: an existing file is read (with its comments noted), a new one starts
    /// as an empty maze of `size`, or asks for a size when `size` is `None`.
    ///
    /// # Errors
    /// A file that exists but cannot be read or parsed, with its line and column.
    pub fn open(path: &Path, size: Option<(usize, usize)>) -> Result<Self, qmaze::maze::MazeError> {
        let name = path.display().to_string();
        let stem = path.file_stem().map_or_else(|| String::from("untitled"), |s| s.to_string_lossy().into_owned());
        if path.exists() {
            let bytes =
                std::fs::read(path).map_err(|e| qmaze::maze::MazeError::whole(&name, format!("cannot read: {e}")))?;
            let maze = format::parse_bytes(&bytes, &name, &stem)?;
            let comments = std::str::from_utf8(&bytes).is_ok_and(format::has_comments);
            return Ok(Self::new(maze, Some(path.to_path_buf()), comments));
        }
        // a built-in maze's name: a copy, to save as a file of its own
        if path.extension().is_none()
            && let Some(Ok(maze)) = qmaze::maze::presets::builtin(&name)
        {
            let mut ed = Self::new(maze, None, false);
            ed.message = Some(format!("the built-in {name}: Ctrl-S saves a copy (as {name}.toml, asked)"));
            return Ok(ed);
        }
        let (w, h) = size.unwrap_or((16, 16));
        let mut maze = Maze::empty(w, h);
        maze.name = stem;
        let mut ed = Self::new(maze, Some(path.to_path_buf()), false);
        if size.is_none() {
            ed.prompt = Some(Prompt::Size(format!("{w}x{h}")));
        }
        Ok(ed)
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

    /// Makes `p` a wall or free; start and target stay free.
    fn paint(maze: &mut Maze, p: Pos, wall: bool) {
        if !wall || (p != maze.start && p != maze.target.start()) {
            maze.set_wall(p, wall);
        }
    }

    /// Toggles the wall at the cursor.
    pub fn toggle_wall(&mut self) {
        let p = self.cursor;
        self.edit(|m| {
            let wall = !m.is_wall(p);
            Self::paint(m, p, wall);
        });
    }

    /// Starts a mouse stroke at `p`: painting walls or erasing, one undo level for it all.
    pub fn stroke_begin(&mut self, p: Pos, wall: bool) {
        self.remember();
        self.stroke = Some(wall);
        self.cursor = p;
        Self::paint(&mut self.maze, p, wall);
        self.check = edit::check(&self.maze);
    }

    /// The stroke goes on to `p`.
    pub fn stroke_to(&mut self, p: Pos) {
        if let Some(wall) = self.stroke {
            self.cursor = p;
            if self.maze.is_wall(p) != wall {
                Self::paint(&mut self.maze, p, wall);
                // big mazes are checked once, when the stroke ends
                if self.maze.cells() <= STROKE_CHECK_CELLS {
                    self.check = edit::check(&self.maze);
                }
            }
        }
    }

    /// The stroke ends; one that changed nothing leaves no undo level.
    pub fn stroke_end(&mut self) {
        if self.stroke.take().is_some() {
            if self.undo.last() == Some(&self.maze) {
                self.undo.pop();
            }
            self.check = edit::check(&self.maze);
        }
    }

    /// Puts the start at the cursor (freeing the cell).
    pub fn place_start(&mut self) {
        let p = self.cursor;
        if p == self.maze.target.start() {
            self.message = Some(String::from("the target is there: the start goes on another cell"));
            return;
        }
        self.edit(|m| {
            m.set_wall(p, false);
            m.start = p;
        });
    }

    /// Puts the target at the cursor (freeing the cell); a moving target starts its path there.
    pub fn place_target(&mut self) {
        let p = self.cursor;
        if p == self.maze.start {
            self.message = Some(String::from("the start is there: the target goes on another cell"));
            return;
        }
        self.edit(|m| {
            m.set_wall(p, false);
            m.target.path[0] = p;
        });
    }

    /// Adds a moving obstacle at the cursor (patrolling; add a waypoint to give it a path) and
    /// selects it.
    pub fn add_obstacle(&mut self) {
        let p = self.cursor;
        if self.maze.is_wall(p) {
            self.message = Some(String::from("a moving obstacle starts on a free cell, not a wall"));
            return;
        }
        self.edit(|m| m.obstacles.push(Mover { motion: Motion::Patrol, path: vec![p], area: None, period: 1 }));
        self.selected = Some(self.maze.obstacles.len() - 1);
        self.message = Some(String::from("obstacle added: move the cursor and press + for each waypoint"));
    }

    /// The mover selected, if any.
    #[must_use]
    pub fn selected_mover(&self) -> Option<&Mover> {
        let i = self.selected?;
        self.maze.obstacles.get(i).or((i == self.maze.obstacles.len()).then_some(&self.maze.target))
    }

    fn with_selected(&mut self, f: impl FnOnce(&mut Mover, bool)) {
        let Some(i) = self.selected else {
            self.message = Some(String::from("select an obstacle or the target first (Tab)"));
            return;
        };
        self.edit(|m| {
            let n = m.obstacles.len();
            match m.obstacles.get_mut(i) {
                Some(o) => f(o, false),
                None if i == n => f(&mut m.target, true),
                None => {}
            }
        });
    }

    /// Selects the next mover: each obstacle, then the target, then none.
    pub fn select_next(&mut self) {
        let n = self.maze.obstacles.len();
        self.selected = match self.selected {
            None => Some(0).filter(|_| n > 0).or(Some(n)),
            Some(i) if i < n => Some(i + 1),
            Some(_) => None,
        };
    }

    /// Adds the cursor's cell as the selected mover's next waypoint.
    pub fn add_waypoint(&mut self) {
        let p = self.cursor;
        if self.maze.is_wall(p) {
            self.message = Some(String::from("a waypoint goes on a free cell, not a wall"));
            return;
        }
        self.with_selected(|m, target| {
            if target && m.motion == Motion::Static {
                m.motion = Motion::Patrol;
            }
            m.path.push(p);
        });
    }

    /// Removes the selected mover's last waypoint (never its first: where it starts).
    pub fn remove_waypoint(&mut self) {
        self.with_selected(|m, _| {
            if m.path.len() > 1 {
                m.path.pop();
            }
        });
    }

    /// The selected mover's next motion: obstacles patrol, loop or random; the target also
    /// stays still or evades. A still target keeps only its cell.
    pub fn cycle_motion(&mut self) {
        self.with_selected(|m, target| {
            let order: &[Motion] = if target {
                &[Motion::Static, Motion::Patrol, Motion::Loop, Motion::Random, Motion::Evade]
            } else {
                &[Motion::Patrol, Motion::Loop, Motion::Random]
            };
            let k = order.iter().position(|&o| o == m.motion).map_or(0, |k| (k + 1) % order.len());
            m.motion = order[k];
            if m.motion == Motion::Static {
                m.path.truncate(1);
                m.area = None;
                m.period = 1;
            }
        });
    }

    /// The selected mover's period (ticks per move) up or down by one.
    pub fn period(&mut self, up: bool) {
        self.with_selected(|m, target| {
            if !(target && m.motion == Motion::Static) {
                m.period = if up { m.period.saturating_add(1).min(1000) } else { m.period.saturating_sub(1).max(1) };
            }
        });
    }

    /// Deletes the selected obstacle (the target stays, still).
    pub fn delete_selected(&mut self) {
        match self.selected {
            Some(i) if i < self.maze.obstacles.len() => {
                self.edit(|m| {
                    m.obstacles.remove(i);
                });
                self.selected = None;
            }
            Some(_) => self.with_selected(|m, _| {
                m.motion = Motion::Static;
                m.path.truncate(1);
                m.area = None;
                m.period = 1;
            }),
            None => self.message = Some(String::from("select an obstacle first (Tab)")),
        }
    }

    /// Marks a rectangle's first corner, or fills the rectangle up to the cursor.
    pub fn rectangle(&mut self, wall: bool) {
        match self.anchor.take() {
            None => {
                self.anchor = Some(self.cursor);
                self.message = Some(String::from("corner marked: move to the opposite corner and press again"));
            }
            Some(a) => {
                let b = self.cursor;
                self.edit(|m| edit::fill(m, a, b, wall));
            }
        }
    }

    /// The selected mover's area (where a random or evading mover may go): marks a corner, or
    /// sets the rectangle up to the cursor; `clear` removes it (the whole grid).
    pub fn area(&mut self, clear: bool) {
        if self.selected.is_none() {
            self.message = Some(String::from("select an obstacle or the target first (Tab)"));
            return;
        }
        if clear {
            self.with_selected(|m, _| m.area = None);
            return;
        }
        match self.anchor.take() {
            None => {
                self.anchor = Some(self.cursor);
                self.message = Some(String::from("area corner marked: move to the opposite corner and press b again"));
            }
            Some(a) => {
                let b = self.cursor;
                let area = qmaze::maze::Area {
                    min: Pos::new(a.x.min(b.x), a.y.min(b.y)),
                    max: Pos::new(a.x.max(b.x), a.y.max(b.y)),
                };
                self.with_selected(|m, _| m.area = Some(area));
            }
        }
    }

    /// Removes every wall and moving obstacle; the target stops moving.
    pub fn clear(&mut self) {
        self.edit(|m| {
            edit::fill(m, Pos::new(0, 0), m.pos(m.cells() - 1), false);
            m.obstacles.clear();
            m.target = Mover::fixed(m.target.start());
        });
        self.selected = None;
    }

    /// Resizes to `width` × `height`.
    pub fn resize(&mut self, width: usize, height: usize) {
        self.edit(|m| *m = edit::resized(m, width, height));
    }

    /// Replaces the maze with a generated one (keeping its name and description).
    pub fn replace(&mut self, new: Maze) {
        self.edit(|m| {
            let (name, description) = (std::mem::take(&mut m.name), std::mem::take(&mut m.description));
            *m = new;
            m.name = name;
            m.description = description;
        });
        self.selected = None;
    }

    /// Saves to `path`. A maze that would not load back is not written; a file whose comments
    /// would be lost, or another existing file, is asked about first (`confirmed` skips that).
    /// The file is written aside and renamed, so a failed save leaves the old file whole.
    pub fn save(&mut self, path: PathBuf, confirmed: bool) {
        if let Some(problem) = self.check.problem.as_ref().filter(|_| !self.check.savable) {
            self.message = Some(format!("not saved: {problem}"));
            return;
        }
        let same_file = self.path.as_deref() == Some(path.as_path());
        if !confirmed {
            if same_file && self.comments {
                self.prompt = Some(Prompt::DropComments(path));
                return;
            }
            if !same_file && path.exists() {
                self.prompt = Some(Prompt::Overwrite(path));
                return;
            }
        }
        let text = format::write(&self.maze);
        match qmaze::qfile::write_atomic(&path, text.as_bytes()) {
            Ok(()) => {
                self.saved = self.maze.clone();
                self.comments = false;
                self.message = Some(format!("saved {}", path.display()));
                self.path = Some(path);
            }
            Err(e) => {
                self.message = Some(format!("could not save {}: {e}; nothing on disk was changed", path.display()));
            }
        }
    }

    /// Ctrl-S: save to the file, or ask where when there is none.
    pub fn save_here(&mut self) {
        match self.path.clone() {
            Some(p) => self.save(p, false),
            None => self.prompt = Some(Prompt::SaveAs(format!("{}.toml", self.maze.name))),
        }
    }

    /// Leave: asks first when there are unsaved edits.
    pub fn close(&mut self, confirmed: bool) {
        if self.dirty() && !confirmed {
            self.prompt = Some(Prompt::Unsaved);
        } else {
            self.exit = Some(Exit::Close);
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
                self.exit = Some(Exit::Train { maze: Box::new(self.maze.clone()), keep_q: same && keep == Some(true) })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn editor() -> Editor {
        Editor::new(Maze::empty(6, 4), None, false)
    }

    #[test]
    fn edits_undo_and_redo_level_by_level() {
        let mut ed = editor();
        assert!(!ed.dirty());
        ed.cursor = Pos::new(2, 1);
        ed.toggle_wall();
        ed.cursor = Pos::new(3, 1);
        ed.toggle_wall();
        assert_eq!(ed.maze.wall_count(), 2);
        assert!(ed.dirty());
        ed.undo();
        assert_eq!(ed.maze.wall_count(), 1);
        ed.undo();
        assert!(!ed.dirty(), "back where it started");
        ed.undo();
        assert_eq!(ed.message.as_deref(), Some("nothing to undo"));
        ed.redo();
        ed.redo();
        assert_eq!(ed.maze.wall_count(), 2);
        // a new edit drops what could be redone
        ed.undo();
        ed.cursor = Pos::new(0, 3);
        ed.toggle_wall();
        ed.redo();
        assert_eq!(ed.message.as_deref(), Some("nothing to redo"));
        assert!(ed.maze.is_wall(Pos::new(0, 3)) && !ed.maze.is_wall(Pos::new(3, 1)));
    }

    #[test]
    fn start_and_target_are_never_walls() {
        let mut ed = editor();
        ed.cursor = ed.maze.start;
        ed.toggle_wall();
        assert_eq!(ed.maze.wall_count(), 0);
        assert_eq!(ed.can_undo(), 0, "an edit that changed nothing leaves no level");
        ed.cursor = Pos::new(2, 2);
        ed.toggle_wall();
        ed.place_target();
        assert!(!ed.maze.is_wall(Pos::new(2, 2)));
        assert_eq!(ed.maze.target.start(), Pos::new(2, 2));
        ed.place_start();
        assert!(ed.message.as_deref().is_some_and(|m| m.contains("target is there")));
    }

    #[test]
    fn an_obstacle_gets_waypoints_motion_and_period() {
        let mut ed = editor();
        ed.cursor = Pos::new(1, 1);
        ed.add_obstacle();
        assert!(ed.check.problem.as_deref().is_some_and(|p| p.contains("two waypoints")), "{:?}", ed.check);
        ed.cursor = Pos::new(4, 1);
        ed.add_waypoint();
        assert_eq!(ed.check.problem, None);
        ed.cycle_motion();
        ed.period(true);
        ed.period(true);
        let o = &ed.maze.obstacles[0];
        assert_eq!((o.motion, o.period, o.path.clone()), (Motion::Loop, 3, vec![Pos::new(1, 1), Pos::new(4, 1)]));
        // Tab: the obstacle, the target, none
        ed.selected = None;
        ed.select_next();
        ed.select_next();
        assert_eq!(ed.selected, Some(1));
        ed.cursor = Pos::new(5, 0);
        ed.add_waypoint();
        assert_eq!(ed.maze.target.motion, Motion::Patrol);
        ed.delete_selected();
        assert_eq!(ed.maze.target, Mover::fixed(Pos::new(5, 3)));
    }

    #[test]
    fn a_random_obstacle_gets_an_area() {
        let mut ed = editor();
        ed.cursor = Pos::new(2, 1);
        ed.add_obstacle();
        ed.cycle_motion();
        ed.cycle_motion();
        assert_eq!(ed.maze.obstacles[0].motion, Motion::Random);
        ed.cursor = Pos::new(1, 1);
        ed.area(false);
        ed.cursor = Pos::new(4, 2);
        ed.area(false);
        let want = qmaze::maze::Area { min: Pos::new(1, 1), max: Pos::new(4, 2) };
        assert_eq!(ed.maze.obstacles[0].area, Some(want));
        assert_eq!(ed.check.problem, None);
        // an area that leaves out where it starts is refused by the status line
        ed.cursor = Pos::new(3, 3);
        ed.area(false);
        ed.cursor = Pos::new(5, 3);
        ed.area(false);
        assert!(ed.check.problem.as_deref().is_some_and(|p| p.contains("outside its area")), "{:?}", ed.check);
        ed.area(true);
        assert_eq!((ed.maze.obstacles[0].area, ed.check.problem.clone()), (None, None));
    }

    #[test]
    fn keeping_the_q_table_is_asked_only_for_the_same_shape() {
        let mut ed = editor();
        ed.learning = Some((6, 4, 24));
        ed.train(None);
        assert_eq!(ed.prompt, Some(Prompt::KeepQ));
        ed.prompt = None;
        ed.train(Some(true));
        assert!(matches!(ed.exit, Some(Exit::Train { keep_q: true, .. })));
        let mut ed = editor();
        ed.learning = Some((8, 8, 64));
        ed.train(None);
        assert!(matches!(ed.exit, Some(Exit::Train { keep_q: false, .. })), "another shape starts fresh");
    }
}
