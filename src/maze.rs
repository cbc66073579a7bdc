//! The maze: a grid of walls and free cells, a start, a target, and the moving parts.
//!
//! A maze is data only. [`crate::world::World`] compiles it into precomputed transitions.
//! Files are TOML ([`format`](mod@format)); the paper's environments and the operational-stage mazes are
//! built in ([`presets`]).

pub mod edit;
pub mod format;
pub mod generate;
pub mod presets;
pub mod reading;

use serde::{Deserialize, Serialize};

/// The largest width or height a maze may have.
pub const MAX_SIDE: usize = 1024;

/// A maze size that breaks the rule every part of qmaze shares: each side from 1 to
/// [`MAX_SIDE`], and at least two cells (a start and a target).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct SizeError(pub String);

/// Checks a size by the one rule the file format, the editor and the command line share.
///
/// # Errors
/// A side of 0 or over [`MAX_SIDE`], or a single cell.
pub fn check_size(width: usize, height: usize) -> Result<(), SizeError> {
    if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) || width * height < 2 {
        return Err(SizeError(format!(
            "{width} x {height} cells: each side is 1 to {MAX_SIDE} (the limit is {MAX_SIDE} x {MAX_SIDE}), with at least 2 cells"
        )));
    }
    Ok(())
}

/// Parses a size written `WIDTHxHEIGHT` (also `W×H` or `W H`) and checks it ([`check_size`]).
///
/// # Errors
/// Not two whole numbers, or a size off the limits.
pub fn parse_size(text: &str) -> Result<(usize, usize), SizeError> {
    let bad = || SizeError(format!("{:?}: the size is WIDTHxHEIGHT, for example 16x16", text.trim()));
    let mut parts =
        text.split(|c: char| c == 'x' || c == 'X' || c == '×' || c.is_whitespace()).filter(|s| !s.is_empty());
    let (w, h) = (parts.next().ok_or_else(bad)?, parts.next().ok_or_else(bad)?);
    if parts.next().is_some() {
        return Err(bad());
    }
    let (w, h): (usize, usize) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    check_size(w, h)?;
    Ok((w, h))
}

/// A size as [`parse_size`] reads it.
#[must_use]
pub fn format_size(width: usize, height: usize) -> String {
    format!("{width}x{height}")
}

/// A cell position: `x` is the column, `y` the row, both from 0 at the top left.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Pos {
    /// Column, from 0 at the left.
    pub x: u32,
    /// Row, from 0 at the top.
    pub y: u32,
}

impl Pos {
    /// A position from column and row.
    #[must_use]
    pub const fn new(x: u32, y: u32) -> Self {
        Self { x, y }
    }
}

impl std::fmt::Display for Pos {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

crate::named_enum! {
    /// How a moving obstacle or the target moves.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub enum Motion ("motion") {
        /// Does not move (the target only).
        #[default]
        Static = "static",
        /// Along its path to the end, then back, and again.
        Patrol = "patrol",
        /// Along its path, from the last waypoint back to the first, and again.
        Loop = "loop",
        /// A random walk inside its area.
        Random = "random",
        /// Steps away from the robot, inside its area (the target only).
        Evade = "evade",
        /// Along its path once, then stays at its last waypoint (obstacles only): an obstacle that
        /// drives in and parks.
        Park = "park",
    }
}

/// An inclusive rectangle of cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Area {
    /// Top-left corner.
    pub min: Pos,
    /// Bottom-right corner (inclusive).
    pub max: Pos,
}

impl Area {
    /// The rectangle with corners `a` and `b`, any two opposite ones.
    #[must_use]
    pub fn spanning(a: Pos, b: Pos) -> Self {
        Self { min: Pos::new(a.x.min(b.x), a.y.min(b.y)), max: Pos::new(a.x.max(b.x), a.y.max(b.y)) }
    }

    /// Whether `p` lies inside.
    #[must_use]
    pub const fn contains(&self, p: Pos) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}

/// Something that moves on its own: a moving obstacle or the target.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Mover {
    /// How it moves.
    pub motion: Motion,
    /// Waypoints; the first is where it starts. Consecutive waypoints are joined by an
    /// L-shaped run of cells, along the row first, then along the column.
    pub path: Vec<Pos>,
    /// Where a `random` or `evade` mover may go; `None` is the whole grid.
    pub area: Option<Area>,
    /// Ticks per move: it moves once every `period` ticks (at least 1).
    pub period: u32,
    /// It is there in the operational stage only (`stage = "operational"` in the file): the
    /// world the robot learned in does not have it.
    pub operational_only: bool,
}

impl Mover {
    /// A mover that stays at `at`.
    #[must_use]
    pub fn fixed(at: Pos) -> Self {
        Self { motion: Motion::Static, path: vec![at], area: None, period: 1, operational_only: false }
    }

    /// Where it is at tick 0.
    #[must_use]
    pub fn start(&self) -> Pos {
        self.path[0]
    }

    /// Whether it follows its waypoints (patrol, loop, park).
    #[must_use]
    pub const fn follows_path(&self) -> bool {
        matches!(self.motion, Motion::Patrol | Motion::Loop | Motion::Park)
    }
}

/// Rewards of one tick; the reward of a tick is the sum of the parts that apply.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Rewards {
    /// Every tick: the cost of moving (or trying to).
    pub step: f64,
    /// Added when the robot runs into a wall or the grid's edge and stays put.
    pub bump: f64,
    /// Added when the robot and a moving obstacle meet.
    pub collision: f64,
    /// Added when the robot reaches the target.
    pub goal: f64,
    /// Added when the robot enters a hazard cell (`X` in the map).
    pub hazard: f64,
    /// Added when the robot enters an exit cell (`E` in the map), which ends the episode.
    pub exit: f64,
}

/// What a free cell is besides free: a hazard or an exit (CS188's −1 and +1 cells).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellKind {
    /// Nothing special.
    #[default]
    Plain,
    /// A reward of `rewards.hazard` on entering (−100 by default, added to the step's); what
    /// happens then is the maze's `on_hazard`.
    Hazard,
    /// A reward of `rewards.exit` on entering (+10 by default); the episode ends there.
    Exit,
}

crate::named_enum! {
    /// What entering a hazard cell does (`on_hazard` in a maze file).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub enum OnHazard ("on_hazard value") {
        /// The episode ends there (`"end"`, the default).
        #[default]
        End = "end",
        /// The robot is put back on the start and the episode goes on (`"restart"`: Sutton & Barto's
        /// cliff).
        Restart = "restart",
        /// The robot stays there and goes on (`"stay"`; `hazard_ends = false` says the same).
        Stay = "stay",
    }
}

impl Rewards {
    /// A tick's reward: the step, plus each part that applies (added in this order).
    #[inline]
    #[must_use]
    pub fn of(&self, bumped: bool, collided: bool, reached: bool) -> f64 {
        let mut reward = self.step;
        if bumped {
            reward += self.bump;
        }
        if collided {
            reward += self.collision;
        }
        if reached {
            reward += self.goal;
        }
        reward
    }

    /// What entering a cell of `kind` adds.
    #[inline]
    #[must_use]
    pub const fn entering(&self, kind: CellKind) -> f64 {
        match kind {
            CellKind::Plain => 0.0,
            CellKind::Hazard => self.hazard,
            CellKind::Exit => self.exit,
        }
    }
}

impl Default for Rewards {
    fn default() -> Self {
        Self { step: -1.0, bump: -1.0, collision: -10.0, goal: 100.0, hazard: -100.0, exit: 10.0 }
    }
}

/// A maze: the static grid, the start, the target and the moving obstacles.
#[derive(Debug, Clone, PartialEq)]
pub struct Maze {
    /// A short name (defaults to the file's stem).
    pub name: String,
    /// A line or two about the maze.
    pub description: String,
    width: usize,
    height: usize,
    walls: Vec<bool>,
    /// The robot's start cell.
    pub start: Pos,
    /// The target; its first waypoint is its cell at tick 0 (`G` in the map).
    pub target: Mover,
    /// Moving obstacles.
    pub obstacles: Vec<Mover>,
    /// The reward of each kind of event.
    pub rewards: Rewards,
    /// Each cell's kind (hazard, exit), one per cell like the walls.
    kinds: Vec<CellKind>,
    /// What entering a hazard cell does (an exit always ends the episode).
    pub on_hazard: OnHazard,
    /// Noisy moves: the chance, in [0, 1], that a move goes to one of the two perpendicular
    /// cells instead (half each), as in CS188's grid world (`slip = 0.2` in the file).
    pub slip: f64,
    /// Wind: each column's push upward, in cells, after the move (Sutton and Barto's windy grid
    /// world, Example 6.5); empty, or one entry per column (`wind = [0, 0, 1, …]` in the file).
    pub wind: Vec<u32>,
    /// The push of a windy column varies by −1, 0 or +1 with equal chance (Exercise 6.10).
    pub wind_noise: bool,
}

impl Maze {
    /// An empty maze of `width` × `height` free cells, start at the top left and target at the
    /// bottom right. Sizes are clamped to 1..=[`MAX_SIDE`], with at least two cells.
    #[must_use]
    pub fn empty(width: usize, height: usize) -> Self {
        let width = width.clamp(1, MAX_SIDE);
        let height = height.clamp(if width == 1 { 2 } else { 1 }, MAX_SIDE);
        Self {
            name: String::from("untitled"),
            description: String::new(),
            width,
            height,
            walls: vec![false; width * height],
            start: Pos::new(0, 0),
            target: Mover::fixed(Pos::new(to_u32(width - 1), to_u32(height - 1))),
            obstacles: Vec::new(),
            rewards: Rewards::default(),
            kinds: vec![CellKind::Plain; width * height],
            on_hazard: OnHazard::End,
            slip: 0.0,
            wind: Vec::new(),
            wind_noise: false,
        }
    }

    /// The wind's push upward in column `x` (0 where there is none).
    #[must_use]
    pub fn wind_at(&self, x: u32) -> u32 {
        self.wind.get(x as usize).copied().unwrap_or(0)
    }

    /// Where move `m` from `p` leads: the neighbour, or `p` where a wall or the edge is; then the
    /// wind of `p`'s column pushes it up (Sutton and Barto's windy grid world: the push of the
    /// column the move starts from).
    #[must_use]
    pub fn moved(&self, p: Pos, m: Move) -> Pos {
        self.moved_by(p, m, self.wind_at(p.x))
    }

    /// [`Maze::moved`] with a push of `push` cells upward, cell by cell, stopping at a wall or
    /// the edge.
    #[must_use]
    pub fn moved_by(&self, p: Pos, m: Move, push: u32) -> Pos {
        let step = |from: Pos, m: Move| m.apply(from).filter(|&n| !self.is_wall(n));
        let mut to = step(p, m).unwrap_or(p);
        for _ in 0..push {
            match step(to, Move::Up) {
                Some(n) => to = n,
                None => break,
            }
        }
        to
    }

    /// Whether some column has wind.
    #[must_use]
    pub fn windy(&self) -> bool {
        self.wind.iter().any(|&w| w > 0)
    }

    /// Columns.
    #[must_use]
    pub const fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    #[must_use]
    pub const fn height(&self) -> usize {
        self.height
    }

    /// Number of cells, walls included.
    #[must_use]
    pub const fn cells(&self) -> usize {
        self.width * self.height
    }

    /// Whether `p` is on the grid.
    #[must_use]
    pub const fn contains(&self, p: Pos) -> bool {
        (p.x as usize) < self.width && (p.y as usize) < self.height
    }

    /// The cell index of `p` (row-major).
    #[must_use]
    pub const fn index(&self, p: Pos) -> usize {
        p.y as usize * self.width + p.x as usize
    }

    /// The position of cell index `i`.
    #[must_use]
    pub fn pos(&self, i: usize) -> Pos {
        Pos::new(to_u32(i % self.width), to_u32(i / self.width))
    }

    /// Whether `p` is a wall; off the grid counts as a wall.
    #[must_use]
    pub fn is_wall(&self, p: Pos) -> bool {
        !self.contains(p) || self.walls[self.index(p)]
    }

    /// The kind of cell `p` (plain off the grid and on walls).
    #[must_use]
    pub fn kind(&self, p: Pos) -> CellKind {
        if self.contains(p) { self.kinds[self.index(p)] } else { CellKind::Plain }
    }

    /// Makes `p` a cell of `kind` (ignored off the grid).
    pub fn set_kind(&mut self, p: Pos, kind: CellKind) {
        if self.contains(p) {
            let i = self.index(p);
            self.kinds[i] = kind;
        }
    }

    /// Every cell's kind.
    #[must_use]
    pub fn kinds(&self) -> &[CellKind] {
        &self.kinds
    }

    /// Whether any cell is a hazard or an exit.
    #[must_use]
    pub fn has_kinds(&self) -> bool {
        self.kinds.iter().any(|&k| k != CellKind::Plain)
    }

    /// Whether entering `p` ends the episode (an exit, a hazard that ends it; the target aside).
    #[must_use]
    pub fn ends_at(&self, p: Pos) -> bool {
        match self.kind(p) {
            CellKind::Plain => false,
            CellKind::Hazard => self.on_hazard == OnHazard::End,
            CellKind::Exit => true,
        }
    }

    /// Whether a path cannot go through `p`: a wall, a cell that ends the episode, or a hazard
    /// that sends the robot back to the start.
    #[must_use]
    pub fn blocks_paths(&self, p: Pos) -> bool {
        self.is_wall(p) || self.ends_at(p) || self.restarts_at(p)
    }

    /// Whether entering `p` sends the robot back to the start (a hazard, `on_hazard = "restart"`).
    #[must_use]
    pub fn restarts_at(&self, p: Pos) -> bool {
        self.kind(p) == CellKind::Hazard && self.on_hazard == OnHazard::Restart
    }

    /// Makes `p` a wall or a free cell (ignored off the grid).
    pub fn set_wall(&mut self, p: Pos, wall: bool) {
        if self.contains(p) {
            let i = self.index(p);
            self.walls[i] = wall;
            if wall {
                // a wall is nothing else
                self.kinds[i] = CellKind::Plain;
            }
        }
    }

    /// The wall flags, row-major.
    #[must_use]
    pub fn walls(&self) -> &[bool] {
        &self.walls
    }

    /// Number of wall cells (the paper's "obstacles").
    #[must_use]
    pub fn wall_count(&self) -> usize {
        self.walls.iter().filter(|&&w| w).count()
    }

    /// Whether anything moves: obstacles or the target.
    #[must_use]
    pub fn is_dynamic(&self) -> bool {
        !self.obstacles.is_empty() || self.target.motion != Motion::Static
    }

    /// The map as text, one row per line: `#` wall, `.` free, `S` start, `G` target.
    #[must_use]
    pub fn map_text(&self) -> String {
        let mut out = String::with_capacity((self.width + 1) * self.height);
        for y in 0..self.height {
            for x in 0..self.width {
                let p = Pos::new(to_u32(x), to_u32(y));
                out.push(if p == self.start {
                    'S'
                } else if p == self.target.start() {
                    'G'
                } else if self.is_wall(p) {
                    '#'
                } else {
                    match self.kind(p) {
                        CellKind::Plain => '.',
                        CellKind::Hazard => 'X',
                        CellKind::Exit => 'E',
                    }
                });
            }
            out.push('\n');
        }
        out
    }

    /// Builds a maze from a grid of walls; `None` when the sizes are off the limits, the grid's
    /// length is not `width * height`, or start or target is a wall or off the grid.
    #[must_use]
    pub fn from_walls(width: usize, height: usize, walls: Vec<bool>, start: Pos, target: Pos) -> Option<Self> {
        let mut maze = Self::empty(width, height);
        if maze.width != width || maze.height != height || walls.len() != width * height {
            return None;
        }
        maze.walls = walls;
        maze.start = start;
        maze.target = Mover::fixed(target);
        (start != target && !maze.is_wall(start) && !maze.is_wall(target)).then_some(maze)
    }
}

/// Converts a grid coordinate (always under [`MAX_SIDE`]) to `u32`.
pub(crate) fn to_u32(v: usize) -> u32 {
    u32::try_from(v).unwrap_or(u32::MAX)
}

/// One of the robot's four moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Move {
    /// Row − 1.
    Up,
    /// Row + 1.
    Down,
    /// Column − 1.
    Left,
    /// Column + 1.
    Right,
}

impl From<usize> for Move {
    /// The move of a Q-table column (`i % 4`).
    fn from(i: usize) -> Self {
        Self::from_index(i)
    }
}

impl Move {
    /// All moves, in the order of the Q-table's columns.
    pub const ALL: [Self; 4] = [Self::Up, Self::Down, Self::Left, Self::Right];

    /// The move of Q-table column `i` (`i % 4`).
    #[must_use]
    pub const fn from_index(i: usize) -> Self {
        Self::ALL[i % 4]
    }

    /// This move's Q-table column.
    #[must_use]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The cell one move away from `p`, or `None` off the grid's top or left (the caller checks
    /// the right and bottom edges).
    #[must_use]
    pub const fn apply(self, p: Pos) -> Option<Pos> {
        match self {
            Self::Up if p.y > 0 => Some(Pos::new(p.x, p.y - 1)),
            Self::Down => Some(Pos::new(p.x, p.y + 1)),
            Self::Left if p.x > 0 => Some(Pos::new(p.x - 1, p.y)),
            Self::Right => Some(Pos::new(p.x + 1, p.y)),
            _ => None,
        }
    }

    /// The move from `a` to a neighbouring `b`, or `None` if they are not neighbours.
    #[must_use]
    pub fn between(a: Pos, b: Pos) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.apply(a) == Some(b))
    }
}
