//! One tick of the world: the robot's move, the moving obstacles, the moving target, the reward.
//!
//! A [`World`] is a [`Maze`] compiled for speed: every cell's four destinations are
//! precomputed, every patrol and loop is unrolled into its cycle of cells. The changing part,
//! [`WorldState`], is small and reset in place, so a tick allocates nothing.
//!
//! The order of a tick:
//! 1. The robot moves. Into a wall or off the grid it stays put (a *bump*). Into a cell held by
//!    a moving obstacle it stays put too, and that is a *collision*.
//! 2. If it reached the target, the tick ends here.
//! 3. Every mover whose period has come moves one cell. An obstacle that lands on the robot is a
//!    collision as well (obstacles may pass through each other and through the robot). A target
//!    that lands on the robot is reached.
//!
//! The reward is the sum of the parts that apply: `step` always, `bump`, `collision`, `goal`.

use rand::{Rng, RngExt, SeedableRng};

use crate::maze::format::segment;
use crate::maze::{Area, CellKind, Maze, Motion, Move, Pos, Rewards, to_u32};

/// The most states (robot cells × target cells) a Q-table may have: 64 Mi rows, 2 GiB.
pub const MAX_STATES: usize = 1 << 26;

/// A moving part, compiled.
#[derive(Debug, Clone)]
struct Plan {
    motion: Motion,
    /// Patrol and loop: the cells of one full cycle. Others: the start cell only.
    cycle: Vec<u32>,
    area: Area,
    period: u32,
}

/// A mover's changing part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MoverState {
    /// Its cell.
    pub cell: u32,
    phase: u32,
}

/// Why a maze cannot become a world.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WorldError {
    /// The target cannot be reached from the start.
    #[error("the target at {target} cannot be reached from the start at {start}")]
    Unreachable {
        /// The start.
        start: Pos,
        /// The target's first cell.
        target: Pos,
    },
    /// The Q-table would be too large.
    #[error(
        "the Q-table would have {states} states ({cells} cells x {targets} target cells), over the limit of {MAX_STATES}"
    )]
    TooManyStates {
        /// Rows needed.
        states: usize,
        /// Cells of the grid.
        cells: usize,
        /// Cells the target can be in.
        targets: usize,
    },
    /// A run on it would need more memory than the budget.
    #[error(transparent)]
    OverBudget(#[from] crate::budget::OverBudget),
    /// A step cap longer than any episode in this world can need.
    #[error(
        "a step cap of {cap} steps is more than an episode here can need: at most {most} (1 000 a state, at least 1 000 000)"
    )]
    StepCapTooLong {
        /// The cap asked for.
        cap: u64,
        /// The most allowed.
        most: u64,
    },
    /// The machine could not give the memory of a run on it.
    #[error("the machine could not give the {} a run on this maze needs", crate::budget::size(*bytes))]
    OutOfMemory {
        /// Bytes asked for.
        bytes: u64,
    },
}

/// A maze compiled for fast ticks.
#[derive(Debug, Clone)]
pub struct World {
    maze: Maze,
    width: usize,
    cells: usize,
    next: Vec<[u32; 4]>,
    start: u32,
    target: Plan,
    obstacles: Vec<Plan>,
    /// The cells the target can be in; its index here is the target's part of the state.
    target_cells: Vec<u32>,
    /// Cell → index in `target_cells`, or `u32::MAX`.
    target_slot: Vec<u32>,
    rewards: Rewards,
    /// A draw below this (of 2⁶⁴) slips the move sideways; 0: moves never slip.
    slip_below: u64,
    /// Per cell: its kind and whether entering it ends the episode (empty: every cell plain).
    kinds: Vec<(CellKind, bool)>,
    /// The wind's push varies (`wind_noise`): `next` holds the mean push, a step draws its own.
    gusty: bool,
}

/// The move `m` slips to: one of its two perpendiculars, by `bit`.
#[inline]
#[must_use]
pub const fn perpendicular(m: usize, bit: u64) -> usize {
    // up/down slip left or right (2, 3); left/right slip up or down (0, 1)
    let side = (bit & 1) as usize;
    if m & 3 < 2 { 2 + side } else { side }
}

/// The threshold of a u64 draw for `p` (saturating at 1).
#[must_use]
fn threshold(p: f64) -> u64 {
    // u64::MAX as f64 rounds to 2^64; the cast saturates, which is what p = 1 needs
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss, clippy::cast_precision_loss)]
    let t = (p.clamp(0.0, 1.0) * u64::MAX as f64) as u64;
    t
}

/// The changing part of a world.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WorldState {
    /// The robot's cell.
    pub robot: u32,
    /// The target's cell.
    pub target: MoverState,
    /// Each moving obstacle's cell.
    pub obstacles: Vec<MoverState>,
    /// Ticks since the reset.
    pub tick: u64,
}

/// What one tick did.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::struct_excessive_bools, reason = "independent facts, each its own switch")]
pub struct Outcome {
    /// The robot's cell before.
    pub from: u32,
    /// The robot's cell after.
    pub to: u32,
    /// It ran into a wall or the edge.
    pub bumped: bool,
    /// It met a moving obstacle.
    pub collided: bool,
    /// It reached the target: the episode ends.
    pub reached: bool,
    /// The kind of cell it entered (plain where it stayed).
    pub entered: CellKind,
    /// The episode ends here: the target, an exit, or a hazard that ends it.
    pub ended: bool,
    /// The reward (the sum of the parts that apply).
    pub reward: f64,
}

impl World {
    /// Compiles a maze for the learning stage: without the obstacles that are there in the
    /// operational stage only.
    ///
    /// # Errors
    /// The target cannot be reached from the start, or the Q-table would be too large.
    pub fn new(maze: &Maze) -> Result<Self, WorldError> {
        Self::compile(maze, false)
    }

    /// Compiles a maze for the operational stage: every moving obstacle.
    ///
    /// # Errors
    /// As [`World::new`].
    pub fn operational(maze: &Maze) -> Result<Self, WorldError> {
        Self::compile(maze, true)
    }

    fn compile(maze: &Maze, operational: bool) -> Result<Self, WorldError> {
        let (w, h) = (maze.width(), maze.height());
        let cells = w * h;
        let next = transitions(maze);
        let whole = Area { min: Pos::new(0, 0), max: Pos::new(to_u32(w - 1), to_u32(h - 1)) };
        let plan = |m: &crate::maze::Mover| plan_of(maze, m, whole);
        let target = plan(&maze.target);
        let obstacles = maze.obstacles.iter().filter(|o| operational || !o.operational_only).map(plan).collect();
        let reach = crate::plan::distances(maze, maze.start);
        let goal = maze.target.start();
        if reach[maze.index(goal)] == crate::plan::UNREACHABLE {
            return Err(WorldError::Unreachable { start: maze.start, target: goal });
        }
        let target_cells = cells_of_target(maze, &target);
        let states = cells.saturating_mul(target_cells.len());
        if states > MAX_STATES {
            return Err(WorldError::TooManyStates { states, cells, targets: target_cells.len() });
        }
        let mut target_slot = vec![u32::MAX; cells];
        for (k, &c) in target_cells.iter().enumerate() {
            target_slot[c as usize] = to_u32(k);
        }
        Ok(Self {
            maze: maze.clone(),
            width: w,
            cells,
            next,
            start: to_u32(maze.index(maze.start)),
            target,
            obstacles,
            target_cells,
            target_slot,
            rewards: maze.rewards,
            slip_below: threshold(maze.slip),
            kinds: if maze.has_kinds() {
                (0..cells).map(|i| (maze.kinds()[i], maze.ends_at(maze.pos(i)))).collect()
            } else {
                Vec::new()
            },
            gusty: maze.windy() && maze.wind_noise,
        })
    }

    /// The most steps an episode (or an operational run) in this world may be given: 1 000 a
    /// state, at least 1 000 000. A longer cap can only make a stuck run last longer.
    #[must_use]
    pub fn most_steps(&self) -> u64 {
        (self.states() as u64).saturating_mul(1000).max(1_000_000)
    }

    /// What makes the state count what it is: `67 076 100 states = 8 190 robot cells × 8 190
    /// target cells`, or `1 048 576 states, one a cell`.
    #[must_use]
    pub fn states_reason(&self) -> String {
        let n = |v: usize| crate::live::grouped(v as u64);
        if self.target_cells.len() > 1 {
            format!(
                "{} states = {} robot cells × {} target cells",
                n(self.states()),
                n(self.cells),
                n(self.target_cells.len())
            )
        } else {
            format!("{} states, one a cell", n(self.states()))
        }
    }

    /// Moves slip sideways with chance `slip` (clamped to [0, 1]) from the next tick on.
    pub fn set_slip(&mut self, slip: f64) {
        self.maze.slip = slip.clamp(0.0, 1.0);
        self.slip_below = threshold(self.maze.slip);
    }

    /// Whether some cell is a hazard or an exit.
    #[must_use]
    pub fn has_kinds(&self) -> bool {
        !self.kinds.is_empty()
    }

    /// Whether an episode can follow the fast loop of a world where nothing moves: no slip, no
    /// hazard or exit cells.
    #[must_use]
    pub fn plain(&self) -> bool {
        !self.slips() && self.kinds.is_empty() && !self.is_dynamic() && !self.gusty
    }

    /// Whether the wind's push varies from step to step (`wind_noise`).
    #[must_use]
    pub const fn gusty(&self) -> bool {
        self.gusty
    }

    /// Where move `m` (the move made) from `cell` can lead, each with the same chance: one cell,
    /// or where the wind's push varies and the column has wind, the cells of a push one less, the
    /// same and one more (`n` of the three are used).
    #[must_use]
    pub fn landings(&self, cell: u32, m: usize) -> ([u32; 3], usize) {
        let p = self.pos(cell);
        let w = self.maze.wind_at(p.x);
        if !self.gusty || w == 0 {
            return ([self.next(cell, m); 3], 1);
        }
        let to = |push: u32| to_u32(self.maze.index(self.maze.moved_by(p, Move::ALL[m & 3], push)));
        ([to(w - 1), to(w), to(w + 1)], 3)
    }

    /// Where move `m` (the move made) from `cell` leads this step: the table's cell, or where the
    /// wind's push varies, one of [`World::landings`] drawn at random.
    #[inline]
    fn moved<R: Rng + ?Sized>(&self, cell: u32, m: usize, rng: &mut R) -> u32 {
        if self.gusty { self.gust(cell, m, rng) } else { self.next(cell, m) }
    }

    /// One of [`World::landings`] drawn at random (out of the step's line: few worlds gust).
    #[cold]
    #[inline(never)]
    fn gust<R: Rng + ?Sized>(&self, cell: u32, m: usize, rng: &mut R) -> u32 {
        let (cells, n) = self.landings(cell, m);
        if n == 1 { cells[0] } else { cells[rng.random_range(0..3)] }
    }

    /// The kind of cell `cell` and whether entering it ends the episode (the target aside).
    #[inline]
    #[must_use]
    pub fn kind_of(&self, cell: u32) -> (CellKind, bool) {
        self.kinds.get(cell as usize).copied().unwrap_or((CellKind::Plain, false))
    }

    /// Where a move from `from` that entered `to` leaves the robot: `to`, or the start where `to`
    /// is a hazard that sends it back (`on_hazard = "restart"`).
    #[inline]
    #[must_use]
    pub fn landing(&self, from: u32, to: u32) -> u32 {
        if to != from && self.maze.on_hazard == crate::maze::OnHazard::Restart && self.kind_of(to).0 == CellKind::Hazard
        {
            self.start
        } else {
            to
        }
    }

    /// What a move from `from` to `to` entered: the kind of cell and whether the episode ends
    /// there (the target aside); plain where the robot stayed.
    #[inline]
    #[must_use]
    pub fn entered(&self, from: u32, to: u32) -> (CellKind, bool) {
        if to == from { (CellKind::Plain, false) } else { self.kind_of(to) }
    }

    /// The chance a move slips sideways.
    #[must_use]
    pub fn slip(&self) -> f64 {
        self.maze.slip
    }

    /// Whether moves can slip (then an episode is not a fixed function of the moves chosen).
    #[must_use]
    pub const fn slips(&self) -> bool {
        self.slip_below > 0
    }

    /// The move really made when `m` is chosen: `m`, or with the slip's chance one of its
    /// perpendiculars (one draw, only in a world that slips).
    #[inline]
    pub fn made<R: Rng + ?Sized>(&self, m: usize, rng: &mut R) -> usize {
        if self.slip_below == 0 {
            return m;
        }
        let draw = rng.next_u64();
        if draw < self.slip_below { perpendicular(m, draw & 1) } else { m }
    }

    /// The maze this world was compiled from.
    #[must_use]
    pub const fn maze(&self) -> &Maze {
        &self.maze
    }

    /// Cells of the grid (walls included).
    #[must_use]
    pub const fn cells(&self) -> usize {
        self.cells
    }

    /// The grid's width.
    #[must_use]
    pub const fn width(&self) -> usize {
        self.width
    }

    /// Rows of the Q-table: cells × the cells the target can be in.
    #[must_use]
    pub fn states(&self) -> usize {
        self.cells * self.target_cells.len()
    }

    /// How many cells the target can be in (1 when it does not move).
    #[must_use]
    pub fn target_cells(&self) -> usize {
        self.target_cells.len()
    }

    /// The robot's start cell.
    #[must_use]
    pub const fn start(&self) -> u32 {
        self.start
    }

    /// The target's cell at tick 0.
    #[must_use]
    pub fn target_start(&self) -> u32 {
        self.target.cycle[0]
    }

    /// The rewards.
    #[must_use]
    pub const fn rewards(&self) -> &Rewards {
        &self.rewards
    }

    /// Whether the target moves (then the state includes the target's cell).
    #[must_use]
    pub fn target_moves(&self) -> bool {
        self.target.motion != Motion::Static
    }

    /// The period after which a tick of this world is a function of the robot's cell, the
    /// target's state and the tick within that period alone: the target's period, where no
    /// obstacle moves, no move slips or gusts and the target does not walk at random (`None`
    /// otherwise: the random generator is part of what comes next).
    #[must_use]
    pub fn deterministic_period(&self) -> Option<u64> {
        let random = self.target.motion == Motion::Random;
        (self.obstacles.is_empty() && !self.slips() && !self.gusty && !random).then(|| u64::from(self.target.period))
    }

    /// Whether anything moves.
    #[must_use]
    pub fn is_dynamic(&self) -> bool {
        self.target_moves() || !self.obstacles.is_empty()
    }

    /// The cell one move from `cell` (itself when the move bumps).
    #[inline]
    #[must_use]
    pub fn next(&self, cell: u32, m: usize) -> u32 {
        self.next[cell as usize][m & 3]
    }

    /// Every cell's four destinations (a cell's own index where the move bumps).
    #[must_use]
    pub fn transitions(&self) -> &[[u32; 4]] {
        &self.next
    }

    /// The Q-table row of the robot at `robot` with the target at `target`.
    #[inline]
    #[must_use]
    pub fn state_of(&self, robot: u32, target: u32) -> usize {
        let slot = self.target_slot[target as usize];
        debug_assert!(slot != u32::MAX, "the target is never off its cells");
        slot as usize * self.cells + robot as usize
    }

    /// The Q-table row of a state.
    #[inline]
    #[must_use]
    pub fn state(&self, st: &WorldState) -> usize {
        self.state_of(st.robot, st.target.cell)
    }

    /// The robot's and the target's cells in Q-table row `s`.
    #[inline]
    #[must_use]
    pub fn cells_of(&self, s: usize) -> (u32, u32) {
        (to_u32(s % self.cells), self.target_cells[s / self.cells])
    }

    /// The position of a cell.
    #[must_use]
    pub fn pos(&self, cell: u32) -> Pos {
        self.maze.pos(cell as usize)
    }

    /// Manhattan distance between two cells.
    #[inline]
    #[must_use]
    pub fn manhattan(&self, a: u32, b: u32) -> u32 {
        let w = to_u32(self.width);
        (a % w).abs_diff(b % w) + (a / w).abs_diff(b / w)
    }

    /// The state at tick 0.
    #[must_use]
    pub fn initial(&self) -> WorldState {
        let mut st = WorldState {
            robot: self.start,
            target: MoverState { cell: 0, phase: 0 },
            obstacles: vec![MoverState { cell: 0, phase: 0 }; self.obstacles.len()],
            tick: 0,
        };
        self.reset(&mut st);
        st
    }

    /// Puts everything back where it starts, in place.
    pub fn reset(&self, st: &mut WorldState) {
        st.robot = self.start;
        st.tick = 0;
        st.target = MoverState { cell: self.target.cycle[0], phase: 0 };
        for (o, plan) in st.obstacles.iter_mut().zip(&self.obstacles) {
            *o = MoverState { cell: plan.cycle[0], phase: 0 };
        }
    }

    /// Whether a moving obstacle is in `cell` now.
    #[inline]
    #[must_use]
    pub fn blocked(&self, st: &WorldState, cell: u32) -> bool {
        st.obstacles.iter().any(|o| o.cell == cell)
    }

    /// One tick with the robot taking move `m` (0 up, 1 down, 2 left, 3 right). Inlined into the
    /// step loop: called, it cost a world that slips 28 % of its steps a second.
    #[inline(always)]
    pub fn step<R: Rng + ?Sized>(&self, st: &mut WorldState, m: usize, rng: &mut R) -> Outcome {
        let from = st.robot;
        let to = self.moved(from, self.made(m, rng), rng);
        self.finish_tick(st, to, to == from, rng)
    }

    /// One tick with the robot waiting where it is (no bump: it did not try to move).
    pub fn wait<R: Rng + ?Sized>(&self, st: &mut WorldState, rng: &mut R) -> Outcome {
        self.finish_tick(st, st.robot, false, rng)
    }

    #[inline(always)]
    fn finish_tick<R: Rng + ?Sized>(&self, st: &mut WorldState, mut to: u32, bumped: bool, rng: &mut R) -> Outcome {
        let from = st.robot;
        let mut collided = false;
        if to != from && !st.obstacles.is_empty() && self.blocked(st, to) {
            collided = true;
            to = from;
        }
        st.robot = to;
        st.tick += 1;
        let mut reached = to == st.target.cell;
        if !reached && self.is_dynamic() {
            for (o, plan) in st.obstacles.iter_mut().zip(&self.obstacles) {
                self.advance(plan, o, to, st.tick, rng);
                collided |= o.cell == to;
            }
            self.advance(&self.target, &mut st.target, to, st.tick, rng);
            reached = st.target.cell == to;
        }
        let mut reward = self.rewards.of(bumped, collided, reached);
        let (entered, ends) = self.entered(from, to);
        if entered != CellKind::Plain {
            reward += self.rewards.entering(entered);
            // a hazard that sends the robot back: it is on the start for the next step
            st.robot = self.landing(from, to);
        }
        Outcome { from, to: st.robot, bumped, collided, reached, entered, ended: reached || ends, reward }
    }

    fn advance<R: Rng + ?Sized>(&self, plan: &Plan, m: &mut MoverState, robot: u32, tick: u64, rng: &mut R) {
        if !tick.is_multiple_of(u64::from(plan.period)) {
            return;
        }
        match plan.motion {
            Motion::Static => {}
            Motion::Patrol | Motion::Loop => {
                m.phase = (m.phase + 1) % to_u32(plan.cycle.len());
                m.cell = plan.cycle[m.phase as usize];
            }
            Motion::Park => {
                m.phase = (m.phase + 1).min(to_u32(plan.cycle.len() - 1));
                m.cell = plan.cycle[m.phase as usize];
            }
            Motion::Random => {
                let n = self.next(m.cell, rng.random_range(0..4usize));
                if plan.area.contains(self.pos(n)) {
                    m.cell = n;
                }
            }
            Motion::Evade => {
                // Stay, or the neighbour farthest from the robot (stay wins ties, then the
                // move order): deterministic, so an evading target is caught in corners.
                let mut best = (self.manhattan(m.cell, robot), m.cell);
                for k in 0..4 {
                    let n = self.next(m.cell, k);
                    let d = self.manhattan(n, robot);
                    if d > best.0 && n != robot && plan.area.contains(self.pos(n)) {
                        best = (d, n);
                    }
                }
                m.cell = best.1;
            }
        }
    }

    /// The fewest moves any robot needs to catch a moving target, obstacles ignored: a
    /// breadth-first search over robot cell × target cell × target phase × tick in its period.
    /// `None` for a random target (it has no fixed answer), when it cannot be caught, or when
    /// the search passes `max_states`.
    #[must_use]
    pub fn fewest_moves_to_catch(&self, max_states: usize) -> Option<usize> {
        use std::collections::{HashSet, VecDeque};
        if self.target.motion == Motion::Random {
            return None;
        }
        let period = u64::from(self.target.period);
        let mut rng = rand::rngs::Xoshiro256PlusPlus::from_seed([0; 32]);
        let init = self.initial();
        let mut seen = HashSet::new();
        let mut queue = VecDeque::new();
        seen.insert((init.robot, init.target, 0));
        queue.push_back((init.robot, init.target, 0u64, 0usize));
        while let Some((robot, target, tick, depth)) = queue.pop_front() {
            for m in 0..4 {
                let mut st = WorldState { robot, target, obstacles: Vec::new(), tick };
                if self.step(&mut st, m, &mut rng).reached {
                    return Some(depth + 1);
                }
                let key = (st.robot, st.target, st.tick % period);
                if seen.insert(key) {
                    if seen.len() > max_states {
                        return None;
                    }
                    queue.push_back((key.0, key.1, key.2, depth + 1));
                }
            }
        }
        None
    }

    /// Where the moving obstacles are, as positions.
    #[must_use]
    pub fn obstacle_positions(&self, st: &WorldState) -> Vec<Pos> {
        st.obstacles.iter().map(|o| self.pos(o.cell)).collect()
    }
}

/// Each cell's neighbour in each move, the cell itself where a wall or the edge is, and then
/// the wind's push ([`Maze::moved`]; its mean where it varies).
fn transitions(maze: &Maze) -> Vec<[u32; 4]> {
    (0..maze.width() * maze.height())
        .map(|i| {
            let p = maze.pos(i);
            Move::ALL.map(|m| to_u32(maze.index(maze.moved(p, m))))
        })
        .collect()
}

/// How a mover moves, with its route walked out cell by cell (patrol there and back, loop
/// round, park once), or its one cell.
fn plan_of(maze: &Maze, m: &crate::maze::Mover, whole: Area) -> Plan {
    let cycle: Vec<u32> = match m.motion {
        Motion::Patrol | Motion::Loop | Motion::Park => {
            let mut run: Vec<Pos> = vec![m.path[0]];
            for pair in m.path.windows(2) {
                run.extend(segment(pair[0], pair[1]).into_iter().skip(1));
            }
            if m.motion == Motion::Loop {
                let back = segment(m.path[m.path.len() - 1], m.path[0]);
                run.extend(back.iter().skip(1).take(back.len().saturating_sub(2)));
            } else if m.motion == Motion::Patrol {
                let back: Vec<Pos> = run.iter().rev().skip(1).take(run.len().saturating_sub(2)).copied().collect();
                run.extend(back);
            }
            run.iter().map(|&p| to_u32(maze.index(p))).collect()
        }
        _ => vec![to_u32(maze.index(m.start()))],
    };
    Plan { motion: m.motion, cycle, area: m.area.unwrap_or(whole), period: m.period.max(1) }
}

/// The cells the target can be on, ascending: its one cell, its route's, or every free cell
/// of its area.
fn cells_of_target(maze: &Maze, target: &Plan) -> Vec<u32> {
    match target.motion {
        Motion::Static => vec![target.cycle[0]],
        Motion::Patrol | Motion::Loop | Motion::Park => {
            let mut c = target.cycle.clone();
            c.sort_unstable();
            c.dedup();
            c
        }
        Motion::Random | Motion::Evade => (0..maze.width() * maze.height())
            .filter(|&i| !maze.walls()[i] && target.area.contains(maze.pos(i)))
            .map(to_u32)
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand::rngs::Xoshiro256PlusPlus;

    use super::*;
    use crate::maze::format;

    fn world(src: &str) -> World {
        World::new(&format::parse(src, "t", "t").expect("valid")).expect("world")
    }

    #[test]
    fn a_move_slips_to_each_perpendicular_at_half_the_slip() {
        let w = world("slip = 0.2\nmap = '''\nS..\n...\n..G\n'''");
        assert!(w.slips() && (w.slip() - 0.2).abs() < 1e-12);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(9);
        let mut st = w.initial();
        let centre = to_u32(4);
        let (mut up, mut left, mut right) = (0u32, 0u32, 0u32);
        let draws = 100_000;
        for _ in 0..draws {
            st.robot = centre;
            let o = w.step(&mut st, Move::Up.index(), &mut rng);
            match o.to {
                1 => up += 1,
                3 => left += 1,
                5 => right += 1,
                other => panic!("up from the centre never lands on {other}"),
            }
        }
        let share = |n: u32| f64::from(n) / f64::from(draws);
        assert!((share(up) - 0.8).abs() < 0.01, "{}", share(up));
        assert!((share(left) - 0.1).abs() < 0.01, "{}", share(left));
        assert!((share(right) - 0.1).abs() < 0.01, "{}", share(right));
        // without slip no draw is made: the stream of a world that does not slip is unchanged
        let still = world("map = '''\nS..\n...\n..G\n'''");
        let (mut a, mut b) = (Xoshiro256PlusPlus::seed_from_u64(9), Xoshiro256PlusPlus::seed_from_u64(9));
        assert_eq!(still.made(0, &mut a), 0);
        assert_eq!(a.next_u64(), b.next_u64());
    }

    #[test]
    fn a_hazard_costs_and_ends_the_episode_and_an_exit_pays_and_ends_it() {
        let w = world("map = '''\nSXG\n...\n.E.\n'''");
        assert!(w.has_kinds() && !w.plain(), "no fast loop where cells end episodes");
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let mut st = w.initial();
        let o = w.step(&mut st, Move::Right.index(), &mut rng);
        assert_eq!((o.entered, o.ended, o.reached), (CellKind::Hazard, true, false));
        assert_eq!(o.reward, -1.0 - 100.0, "the step and the hazard");
        let mut st = w.initial();
        w.step(&mut st, Move::Down.index(), &mut rng);
        w.step(&mut st, Move::Down.index(), &mut rng);
        let o = w.step(&mut st, Move::Right.index(), &mut rng);
        assert_eq!((o.entered, o.ended, o.reward), (CellKind::Exit, true, -1.0 + 10.0));
        // a hazard that does not end the episode is crossed, at its cost
        let crossed = world("hazard_ends = false\nmap = '''\nSXG\n'''");
        // (a path may go through it: the target is reachable, and 2 moves away)
        assert_eq!(crate::plan::shortest_length(crossed.maze()), Some(2));
        assert_eq!(crate::plan::shortest_length(w.maze()), Some(4), "round the hazard, not through it");
        let mut st = crossed.initial();
        let o = crossed.step(&mut st, Move::Right.index(), &mut rng);
        assert_eq!((o.entered, o.ended, o.reward), (CellKind::Hazard, false, -101.0));
        let o = crossed.step(&mut st, Move::Right.index(), &mut rng);
        assert!(o.reached && o.ended && o.reward == 99.0);
    }

    #[test]
    fn bumping_a_wall_stays_put_and_costs() {
        let w = world("map = '''\nS#G\n...\n'''");
        let mut st = w.initial();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let o = w.step(&mut st, Move::Right.index(), &mut rng);
        assert!(o.bumped && !o.reached);
        assert_eq!(st.robot, 0);
        assert_eq!(o.reward, -2.0);
        let o = w.step(&mut st, Move::Up.index(), &mut rng);
        assert!(o.bumped, "off the grid is a bump too");
    }

    #[test]
    fn reaching_the_target_pays_the_goal() {
        let w = world("map = '''\nS.G\n'''");
        let mut st = w.initial();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        assert!(!w.step(&mut st, 3, &mut rng).reached);
        let o = w.step(&mut st, 3, &mut rng);
        assert!(o.reached);
        assert_eq!(o.reward, -1.0 + 100.0);
    }

    #[test]
    fn patrol_goes_there_and_back() {
        let w = world("map = '''\nS...\n...G\n'''\n[[obstacle]]\nmotion = 'patrol'\npath = [[1, 1], [3, 1]]\n");
        let mut st = w.initial();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let mut seen = vec![st.obstacles[0].cell];
        for _ in 0..4 {
            w.step(&mut st, Move::Up.index(), &mut rng);
            seen.push(st.obstacles[0].cell);
        }
        assert_eq!(seen, vec![5, 6, 7, 6, 5]);
    }

    #[test]
    fn walking_into_an_obstacle_is_a_collision() {
        let w =
            world("map = '''\nS..\n..G\n'''\n[[obstacle]]\nmotion = 'patrol'\npath = [[1, 0], [1, 1]]\nperiod = 5\n");
        let mut st = w.initial();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let o = w.step(&mut st, Move::Right.index(), &mut rng);
        assert!(o.collided && !o.bumped);
        assert_eq!(st.robot, 0, "the robot stays put");
        assert_eq!(o.reward, -1.0 - 10.0);
    }

    #[test]
    fn moving_target_is_part_of_the_state() {
        let w = world("map = '''\nS...\n...G\n'''\n[target]\nmotion = 'loop'\npath = [[3, 1], [3, 0]]\n");
        assert!(w.target_moves());
        assert_eq!(w.target_cells(), 2);
        assert_eq!(w.states(), 16);
        let st = w.initial();
        let s = w.state(&st);
        assert_eq!(w.cells_of(s), (0, 7));
    }

    #[test]
    fn unreachable_target_is_an_error() {
        let m = format::parse("map = '''\nS#G\n'''", "t", "t").expect("parses");
        assert!(matches!(World::new(&m), Err(WorldError::Unreachable { .. })));
    }

    #[test]
    fn evading_target_moves_away() {
        let w = world("map = '''\nS....\n..G..\n'''\n[target]\nmotion = 'evade'\n");
        let mut st = w.initial();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let before = w.manhattan(st.robot, st.target.cell);
        w.step(&mut st, Move::Up.index(), &mut rng); // bump: robot stays
        assert!(w.manhattan(st.robot, st.target.cell) > before);
    }
}
