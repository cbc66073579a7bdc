//! The operational stage: ε = 0, the learned greedy policy drives the robot, possibly in a
//! harder world than it learned in (more walls, moving obstacles, a moving target).
//!
//! The robot senses only the cell it is about to enter:
//! - a moving obstacle there: it waits up to `patience` ticks for it to pass;
//! - still held after that, or a wall there that it did not learn of: it *detours*. Off its
//!   learned path the table knows little (those cells were seldom visited), so the robot does
//!   not just take its next-best move and dither: it plans the fewest moves on the map, round
//!   what blocks it, to the nearest cell the table values at least as much as the cell it
//!   could not enter, and follows the learned policy again from there (`detour`).
//!
//! It may keep learning online (plain Q-learning backups with ε = 0). Beside it runs a baseline
//! that knows no values: the potential field ([`Driver::Potential`]), which steps to the free
//! neighbour nearest the target and is stuck where none is nearer.

mod detour;
pub use detour::MAX_DETOUR;
pub mod experiment;
mod planning;
mod potential;

use rand::{Rng, RngExt};
use serde::Serialize;

use crate::learn::QTable;
use crate::maze::Pos;
use crate::world::{Outcome, World, WorldState};

crate::named_enum! {
    /// Who picks the robot's moves.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    pub enum Driver ("driver") {
        /// The learned Q-table's greedy policy.
        #[default]
        Learned = "learned",
        /// A potential field: attraction to the target, repulsion from what blocks, and a
        /// random-walk escape from a local minimum ([`Options::escape`]).
        Potential = "potential",
        /// A* on the map it was given and what it has sensed, from scratch each tick.
        Astar = "astar",
        /// D* Lite on the same, its plan repaired where a sensed cell changed.
        DstarLite = "dstar-lite",
    }
}

impl Driver {
    /// Whether it plans on the map (A*, D* Lite).
    #[must_use]
    pub const fn plans(self) -> bool {
        matches!(self, Self::Astar | Self::DstarLite)
    }

    /// The driver beside the learned policy that `b` gives next, side by side (every driver
    /// but the learned one).
    #[must_use]
    pub const fn next_rival(self) -> Self {
        match self.next() {
            Self::Learned => Self::Astar,
            d => d,
        }
    }

    /// Its name on screen: `learned policy`, `A*`, `D* Lite`, `potential field`.
    #[must_use]
    pub const fn title(self) -> &'static str {
        match self {
            Self::Learned => "learned policy",
            Self::Astar => "A*",
            Self::DstarLite => "D* Lite",
            Self::Potential => "potential field",
        }
    }

    /// The next driver `b` gives on the live screen.
    #[must_use]
    pub const fn next(self) -> Self {
        match self {
            Self::Learned => Self::Astar,
            Self::Astar => Self::DstarLite,
            Self::DstarLite => Self::Potential,
            Self::Potential => Self::Learned,
        }
    }
}

/// A planner's work in one tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Work {
    /// A*: nodes expanded.
    Expanded(u32),
    /// D* Lite: cells whose one-step lookahead was worked out again, and keys popped.
    Repaired {
        /// Cells updated.
        updated: u32,
        /// Keys popped.
        popped: u32,
    },
}

impl Work {
    /// The number the experiment counts: nodes expanded, or cells updated.
    #[must_use]
    pub const fn count(self) -> u32 {
        match self {
            Self::Expanded(n) | Self::Repaired { updated: n, .. } => n,
        }
    }
}

/// How the operational stage runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Ticks before it gives up; `None`: 4 × the grid's cells (at least 100).
    pub max_steps: Option<u64>,
    /// Ticks to wait for a moving obstacle before taking the next-best move.
    pub patience: u32,
    /// Keep learning online with these `(α, γ)`.
    pub learn: Option<(f64, f64)>,
    /// Who picks the moves.
    pub driver: Driver,
    /// The potential field escapes a local minimum by a random walk (off: it stays there).
    pub escape: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self { max_steps: None, patience: 2, learn: None, driver: Driver::Learned, escape: true }
    }
}

/// What a run of the operational stage did: the fields of `qmaze operate --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// The maze's name.
    pub maze: String,
    /// Who drove: `learned` or `potential`.
    pub driver: Driver,
    /// The robot reached the target.
    pub reached: bool,
    /// Ticks taken.
    pub steps: u64,
    /// Collisions with moving obstacles.
    pub collisions: u64,
    /// Ticks spent waiting for an obstacle to pass.
    pub waits: u64,
    /// Times it took a next-best move around a block (an obstacle, or a wall it had not learned).
    pub detours: u64,
    /// Moves into a wall.
    pub bumps: u64,
    /// Ticks it could not move on: the potential field in a local minimum (no free neighbour
    /// nearer the target), or the learned policy with no way round a block within
    /// [`MAX_DETOUR`] moves.
    pub stuck: u64,
    /// Ticks the learned policy waited with a table that holds no values (every move ties):
    /// not a blockage, nothing learned.
    pub no_values: u64,
    /// The fewest ticks any robot needs to reach the target in this world, moving obstacles
    /// ignored (for a moving target: the shortest catch; unknown for a random one).
    pub shortest: Option<u64>,
    /// Ticks over that shortest, once reached.
    pub extra_steps: Option<u64>,
    /// A planner's work over the run: nodes expanded (A*) or cells updated (D* Lite); 0 for
    /// the learned policy and the potential field, which plan nothing.
    pub planning_work: u64,
    /// Time the driver spent choosing moves over the run, in microseconds.
    pub planning_us: f64,
    /// A planner's replans: ticks on which what it believes of the grid changed (a cell sensed
    /// blocked or freed again, or the target moved), so its plan was searched again (A*) or
    /// repaired (D* Lite); 0 for the learned table and the potential field.
    #[serde(default)]
    pub replans: u64,
    /// Why a finished run did not reach the target (none while under way or when it did): a
    /// target that flees a planner, the tick limit, an exit or a hazard.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why_not: Option<String>,
    /// The cells it was in, tick by tick, from the start: the first [`MAX_PATH`] of them.
    pub path: Vec<Pos>,
    /// The path holds every tick (a run longer than [`MAX_PATH`] keeps its first ones only).
    pub path_complete: bool,
}

/// The most ticks of a run's path kept: the run goes on past them, its path does not grow.
pub const MAX_PATH: usize = 1 << 20;

/// What the robot sensed and chose in one tick: the step panel's first line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Decision {
    /// The greedy move, free.
    Greedy {
        /// The move.
        m: usize,
        /// Its value.
        q: f64,
    },
    /// The move it wants is held by a moving obstacle: it waits.
    Wait {
        /// The move it wants.
        m: usize,
        /// The cell held.
        cell: Pos,
        /// Ticks waited for it so far, this one included.
        waited: u32,
        /// Ticks it waits at most (0: the potential field, which waits as long as it takes).
        patience: u32,
    },
    /// The move it wants is blocked: it sets off on a detour.
    Detour {
        /// The move it wanted.
        blocked: usize,
        /// The cell in the way (`None`: the grid's edge).
        cell: Option<Pos>,
        /// A wall it had not learned of (else a moving obstacle it waited for).
        wall: bool,
        /// The detour's first move.
        took: usize,
        /// The value of the move it wanted.
        q_blocked: f64,
        /// The value of the move it takes.
        q_took: f64,
        /// Moves of the detour.
        moves: usize,
        /// Where it rejoins the learned policy.
        rejoin: Pos,
    },
    /// A move of a detour under way.
    Detouring {
        /// The move.
        m: usize,
        /// Which move of the detour this is (from 1).
        k: usize,
        /// Moves of the detour.
        moves: usize,
        /// Where it rejoins the learned policy.
        rejoin: Pos,
    },
    /// Nothing can be done now (no way round, every move blocked): it waits.
    Boxed,
    /// The learned table holds no values (nothing was learned: every move ties): there is
    /// nothing to follow, so it waits.
    NoValues,
    /// The potential field's move, to a cell nearer the target.
    Descend {
        /// The move.
        m: usize,
        /// Moves to the target (Manhattan) from the new cell: the attraction's part.
        distance: u32,
        /// Walls and obstacles round the new cell: the repulsion's part, 0.2 each.
        repelled_by: u32,
    },
    /// The potential field is in a local minimum: no free neighbour is nearer the target.
    Stuck {
        /// Moves to the target (Manhattan) from here.
        distance: u32,
    },
    /// The potential field escapes a local minimum: a random free move, `k` of `of`.
    Escape {
        /// The move.
        m: usize,
        /// Which move of the escape (from 1).
        k: u32,
        /// Moves of the escape.
        of: u32,
    },
    /// A planner's move: the first of its path to the target.
    Planned {
        /// The move.
        m: usize,
        /// Moves on the path.
        length: u32,
        /// The tick's planning.
        work: Work,
    },
    /// A planner knows no way to the target: it waits.
    NoWay {
        /// The tick's planning.
        work: Work,
    },
}

/// One tick of the operational stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// What the robot sensed and chose.
    pub decision: Decision,
    /// What the world did.
    pub outcome: Outcome,
}

/// The operational stage one tick at a time (the screen animates it; [`run`] loops it).
#[derive(Debug, Clone)]
pub struct Operator {
    st: WorldState,
    run: Run,
    waited: u32,
    opts: Options,
    max_steps: u64,
    /// Moves to the target from every cell (static target only), for the extra steps so far.
    to_goal: Vec<u32>,
    /// The detour under way: its moves left (the next last), its length, where it rejoins.
    detour: Option<detour::Detour>,
    /// It entered an exit or a hazard that ends the run short of the target.
    ended: bool,
    /// The map a planner was given (`None`: the world's own walls).
    given: Option<crate::plan::grid::Belief>,
    /// A planner's state, from its first tick.
    planner: Option<planning::Planner>,
    /// The potential field's escape under way.
    escaping: Option<potential::Escape>,
    /// Escapes made this run: each walks twice as far as the one before.
    escapes: u32,
    /// Ticks ended in each cell this run (the potential field's escape only).
    visits: Vec<u32>,
    /// The learned table holds no value at all (found at the first tie; a table that learns
    /// online is never taken for one).
    blank: Option<bool>,
}

impl Operator {
    /// A run from the start of `world`.
    #[must_use]
    pub fn new(world: &World, opts: Options) -> Self {
        let shortest = shortest_catch(world);
        let to_goal = if world.target_moves() {
            Vec::new()
        } else {
            crate::plan::distances_to(world.maze(), world.pos(world.target_start()))
        };
        let max_steps = opts.max_steps.unwrap_or_else(|| (4 * world.cells() as u64).max(100));
        let mut op = Self {
            st: world.initial(),
            run: blank_run(world, opts.driver, shortest),
            waited: 0,
            opts,
            max_steps,
            to_goal,
            detour: None,
            ended: false,
            given: None,
            planner: None,
            escaping: None,
            escapes: 0,
            visits: Vec::new(),
            blank: None,
        };
        op.restart(world);
        op
    }

    /// A planner is given the map `maze` (the one learned on) instead of the world's own: it
    /// finds what differs by sensing it.
    #[must_use]
    pub fn given(mut self, maze: &crate::maze::Maze) -> Self {
        self.given = Some(crate::plan::grid::Belief::of(maze));
        self.planner = None;
        self
    }

    /// The next run from the start, with what this one worked out about the world (its
    /// shortest catch).
    pub fn restart(&mut self, world: &World) {
        self.st = world.initial();
        self.run = blank_run(world, self.opts.driver, self.run.shortest);
        self.run.path.push(world.pos(self.st.robot));
        self.waited = 0;
        self.detour = None;
        self.ended = false;
        self.planner = None;
        self.escaping = None;
        self.escapes = 0;
        self.visits.clear();
        if self.opts.driver == Driver::Potential {
            self.visits.resize(world.cells(), 0);
        }
    }

    /// The world's state now.
    #[must_use]
    pub const fn state(&self) -> &WorldState {
        &self.st
    }

    /// What the run has done so far.
    #[must_use]
    pub const fn run(&self) -> &Run {
        &self.run
    }

    /// How the run goes.
    #[must_use]
    pub const fn options(&self) -> &Options {
        &self.opts
    }

    /// Ticks so far over a perfect run to where the robot is now: the ticks taken less the
    /// progress made toward the target (`steps + left − shortest`, never below 0: no path
    /// reaches a cell sooner). Known for a static target only.
    #[must_use]
    pub fn extra_so_far(&self) -> Option<u64> {
        let left = self.moves_left(self.st.robot as usize)?;
        Some((self.run.steps + u64::from(left)).saturating_sub(self.run.shortest?))
    }

    /// Moves from `cell` to the (static) target, walls only; `None` for a moving target or a
    /// cell that cannot reach it.
    #[must_use]
    pub fn moves_left(&self, cell: usize) -> Option<u32> {
        self.to_goal.get(cell).copied().filter(|&d| d != crate::plan::UNREACHABLE)
    }

    /// A planner's path from the robot to the target as it knows the grid now (`None`: no
    /// planner drives, it has not planned yet, or it knows no way).
    #[must_use]
    pub fn planned_path(&self, world: &World) -> Option<Vec<Pos>> {
        let cells = self.planner.as_ref()?.path(self.st.robot, self.st.target.cell)?;
        Some(cells.into_iter().map(|c| world.pos(c)).collect())
    }

    /// The run is over: the target reached, an exit or a hazard entered, or the tick limit.
    #[must_use]
    pub const fn finished(&self) -> bool {
        self.run.reached || self.ended || self.run.steps >= self.max_steps
    }

    /// One tick; `None` once the run is over.
    pub fn step<R: Rng + ?Sized>(&mut self, world: &World, q: &mut QTable, rng: &mut R) -> Option<Tick> {
        if self.finished() {
            return None;
        }
        let s = world.state(&self.st);
        let clock = std::time::Instant::now();
        let (decision, action) = match self.opts.driver {
            Driver::Learned => self.decide(world, &*q, s),
            Driver::Potential => self.descend(world, rng),
            Driver::Astar | Driver::DstarLite => {
                // the map is copied once, on the run's first tick
                let planner = match &mut self.planner {
                    Some(p) => p,
                    slot @ None => {
                        let given = self.given.clone().unwrap_or_else(|| crate::plan::grid::Belief::of(world.maze()));
                        slot.insert(planning::Planner::new(self.opts.driver, given, &self.st))
                    }
                };
                let decided = planner.decide(world, &self.st);
                self.run.replans = planner.replans;
                decided
            }
        };
        self.run.planning_us += clock.elapsed().as_secs_f64() * 1e6;
        if let Decision::Planned { work, .. } | Decision::NoWay { work } = decision {
            self.run.planning_work += u64::from(work.count());
        }
        let outcome = if let Some(m) = action {
            self.waited = 0;
            let o = world.step(&mut self.st, m, rng);
            if let Some((alpha, gamma)) = self.opts.learn.filter(|_| self.opts.driver == Driver::Learned) {
                let next = if o.ended { 0.0 } else { q.max(world.state(&self.st)) };
                crate::learn::backup(q, s, m, o.reward, next, alpha, gamma);
            }
            o
        } else {
            if matches!(decision, Decision::Wait { .. }) {
                self.waited += 1;
                self.run.waits += 1;
            }
            world.wait(&mut self.st, rng)
        };
        if outcome.collided {
            // knocked off its plan: it looks again next tick
            self.detour = None;
        }
        self.count(world, decision, &outcome);
        Some(Tick { decision, outcome })
    }

    /// The potential field's choice: down the field, or out of a local minimum by a random walk
    /// (where escape is on).
    fn descend<R: Rng + ?Sized>(&mut self, world: &World, rng: &mut R) -> (Decision, Option<usize>) {
        let here = world.manhattan(self.st.robot, self.st.target.cell);
        // an escape ends below the minimum it left (the field takes over there), or at its length
        if let Some(e) = self.escaping.filter(|e| e.k < e.of && here >= e.below) {
            let moves = potential::free_moves(world, &self.st);
            // a walk that prefers the cells it has been in least: it spreads instead of dithering
            let least = moves.iter().map(|&m| self.visited(world.next(self.st.robot, m))).min();
            let moves: Vec<usize> =
                moves.into_iter().filter(|&m| Some(self.visited(world.next(self.st.robot, m))) == least).collect();
            if !moves.is_empty() {
                let m = moves[rng.random_range(0..moves.len())];
                self.escaping = Some(potential::Escape { k: e.k + 1, ..e });
                return (Decision::Escape { m, k: e.k + 1, of: e.of }, Some(m));
            }
        }
        self.escaping = None;
        let (decision, action) = potential::decide(world, &self.st);
        match decision {
            Decision::Stuck { distance } if self.opts.escape && !potential::free_moves(world, &self.st).is_empty() => {
                // the classic remedy: a random walk, until below the minimum or as long as
                // the grid is wide and high, twice as long each time it falls back into one
                let of = ((world.width() + world.maze().height()) as u32) << self.escapes.min(4);
                self.escapes += 1;
                self.escaping = Some(potential::Escape { k: 0, of, below: distance });
                self.descend(world, rng)
            }
            _ => (decision, action),
        }
    }

    /// Ticks this run has ended in `cell`.
    fn visited(&self, cell: u32) -> u32 {
        self.visits.get(cell as usize).copied().unwrap_or(0)
    }

    /// Whether `q` holds no value at all (a table nothing was learned in), found once.
    fn is_blank(&mut self, q: &QTable) -> bool {
        let learns = self.opts.learn.is_some();
        *self.blank.get_or_insert_with(|| !learns && q.is_blank())
    }

    /// The learned policy's choice in state `s`, with what it sensed.
    fn decide(&mut self, world: &World, q: &QTable, s: usize) -> (Decision, Option<usize>) {
        let robot = self.st.robot;
        let row = *q.row(s);
        let (want, detouring) = match self.detour.as_ref().and_then(detour::Detour::next) {
            Some(step) => (step.m, Some(step)),
            // nothing learned here: no move is better than another, and none is pretended
            None if row.iter().all(|&v| v == row[0]) && self.is_blank(q) => return (Decision::NoValues, None),
            None => (q.best(s), None),
        };
        let to = world.next(robot, want);
        let wall = to == robot;
        if !wall && !world.blocked(&self.st, to) {
            return match detouring {
                Some(step) => {
                    self.detour.as_mut().map(detour::Detour::advance);
                    if self.detour.as_ref().is_some_and(detour::Detour::done) {
                        self.detour = None;
                    }
                    (Decision::Detouring { m: want, k: step.k, moves: step.moves, rejoin: step.rejoin }, Some(want))
                }
                None => (Decision::Greedy { m: want, q: row[want] }, Some(want)),
            };
        }
        if !wall && self.waited < self.opts.patience {
            let d =
                Decision::Wait { m: want, cell: world.pos(to), waited: self.waited + 1, patience: self.opts.patience };
            return (d, None);
        }
        // a wall it did not learn of, or an obstacle that stays: round it
        let goal = if !world.target_moves() {
            detour::Goal::Reaches(to)
        } else if wall {
            detour::Goal::Above(q.max(s))
        } else {
            detour::Goal::AtLeast(to, q.max(world.state_of(to, self.st.target.cell)))
        };
        let Some(plan) = detour::plan(world, q, &self.st, to, goal) else {
            self.detour = None;
            return (Decision::Boxed, None);
        };
        let took = plan.first();
        let d = Decision::Detour {
            blocked: want,
            cell: crate::maze::Move::from_index(want).apply(world.pos(robot)).filter(|&p| world.maze().contains(p)),
            wall,
            took,
            q_blocked: row[want],
            q_took: row[took],
            moves: plan.len(),
            rejoin: world.pos(plan.rejoin()),
        };
        let mut plan = plan;
        plan.advance();
        self.detour = (!plan.done()).then_some(plan);
        (d, Some(took))
    }

    fn count(&mut self, world: &World, decision: Decision, outcome: &Outcome) {
        let r = &mut self.run;
        r.steps += 1;
        r.collisions += u64::from(outcome.collided);
        r.bumps += u64::from(outcome.bumped);
        r.detours += u64::from(matches!(decision, Decision::Detour { .. }));
        r.stuck += u64::from(matches!(decision, Decision::Stuck { .. } | Decision::Boxed | Decision::NoWay { .. }));
        r.no_values += u64::from(decision == Decision::NoValues);
        r.reached = outcome.reached;
        self.ended = outcome.ended;
        if r.reached {
            r.extra_steps = r.shortest.map(|best| r.steps.saturating_sub(best));
        }
        let (ended, limit) = (self.ended, self.max_steps);
        if !r.reached && (ended || r.steps >= limit) {
            r.why_not = Some(why_not(world, self.opts.driver, ended, limit));
        }
        if let Some(v) = self.visits.get_mut(outcome.to as usize) {
            *v += 1;
        }
        if r.path.len() < MAX_PATH {
            r.path.push(world.pos(outcome.to));
        } else {
            r.path_complete = false;
        }
    }
}

/// Why a run that has ended short of the target did.
fn why_not(world: &World, driver: Driver, ended: bool, limit: u64) -> String {
    let flees = world.maze().target.motion == crate::maze::Motion::Evade;
    match (ended, driver.plans() && flees) {
        (true, _) => String::from("it entered an exit or a hazard that ends the run"),
        (false, true) => format!(
            "the target moves away as fast as the robot: planning to the cell it is in never catches it ({limit} ticks)"
        ),
        (false, false) => format!("the tick limit of {limit} came first"),
    }
}

fn blank_run(world: &World, driver: Driver, shortest: Option<u64>) -> Run {
    Run {
        maze: world.maze().name.clone(),
        driver,
        reached: false,
        steps: 0,
        collisions: 0,
        waits: 0,
        detours: 0,
        bumps: 0,
        stuck: 0,
        no_values: 0,
        shortest,
        extra_steps: None,
        planning_work: 0,
        planning_us: 0.0,
        replans: 0,
        why_not: None,
        path: Vec::new(),
        path_complete: true,
    }
}

/// The fewest ticks to the target in `world`, moving obstacles ignored: the static map's
/// shortest path, or for a moving target the shortest catch (`None` for a random one).
#[must_use]
pub fn shortest_catch(world: &World) -> Option<u64> {
    if world.target_moves() {
        return world.fewest_moves_to_catch(1 << 21).map(|n| n as u64);
    }
    let maze = world.maze();
    crate::plan::shortest_length(maze).map(|n| n as u64)
}

/// Runs `opts.driver` in `world` once, from the start (a planner given the world's own map).
pub fn run<R: Rng + ?Sized>(world: &World, q: &mut QTable, opts: &Options, rng: &mut R) -> Run {
    let mut op = Operator::new(world, *opts);
    while op.step(world, q, rng).is_some() {}
    op.run
}

/// [`run`], a planner given the map of `given` (the maze learned on) instead of the world's.
pub fn run_given<R: Rng + ?Sized>(
    world: &World,
    given: &crate::maze::Maze,
    q: &mut QTable,
    opts: &Options,
    rng: &mut R,
) -> Run {
    let mut op = Operator::new(world, *opts).given(given);
    while op.step(world, q, rng).is_some() {}
    op.run
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand::rngs::Xoshiro256PlusPlus;

    use super::*;
    use crate::learn::Params;
    use crate::maze::presets;
    use crate::train::Trainer;

    #[test]
    fn a_long_run_keeps_a_bounded_path() {
        let world = World::new(&presets::named("trap")).expect("world");
        // the potential field is stuck in the trap: it runs to its budget
        let mut q = crate::learn::QTable::new(world.states());
        let opts = Options {
            max_steps: Some(MAX_PATH as u64 + 500),
            driver: Driver::Potential,
            escape: false,
            ..Options::default()
        };
        let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(1);
        let r = run(&world, &mut q, &opts, &mut rng);
        assert!(!r.reached, "stuck inside the U for ever");
        assert_eq!(r.stuck, r.steps - 7, "seven moves down into the U, then stuck");
        assert_eq!(r.steps, MAX_PATH as u64 + 500);
        assert_eq!(r.path.len(), MAX_PATH, "the path stops growing");
        assert!(!r.path_complete);
    }

    #[test]
    fn learned_policy_reaches_the_target_on_the_shortest_path() {
        let maze = presets::named("open");
        let mut t = Trainer::new(&maze, Params::default(), 2).expect("world");
        let report = t.train();
        let mut q = t.q().clone();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
        let run = run(t.world(), &mut q, &Options::default(), &mut rng);
        assert!(run.reached);
        assert_eq!(Some(run.steps as usize), report.shortest_length);
        assert_eq!(run.collisions, 0);
    }

    #[test]
    fn a_robot_that_cannot_get_there_gives_up_at_the_cap() {
        // the target is behind a cart that parks in the only way there
        let src = "map = '''\nS.#G\n....\n'''\n[[obstacle]]\nmotion = 'park'\npath = [[3, 1], [2, 1]]\n";
        let world = World::new(&crate::maze::format::parse(src, "t", "t").expect("valid")).expect("world");
        let mut q = QTable::new(world.states());
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
        let opts = Options { max_steps: Some(50), ..Options::default() };
        let run = run(&world, &mut q, &opts, &mut rng);
        assert!(!run.reached);
        assert_eq!(run.steps, 50);
        assert_eq!(run.path.len(), 51);
        assert_eq!(run.collisions, 0, "it never drives into the parked cart");
    }

    #[test]
    fn the_robot_waits_for_an_obstacle_in_its_way() {
        // The obstacle sits in the corridor for 3 ticks of every 6, then moves aside.
        let src = "map = '''\nS..G\n.#.#\n'''\n[[obstacle]]\nmotion = 'patrol'\npath = [[2, 0], [2, 1]]\nperiod = 3\n";
        let maze = crate::maze::format::parse(src, "t", "t").expect("valid");
        let mut t = Trainer::new(&maze, Params::default(), 4).expect("world");
        t.train();
        let mut q = t.q().clone();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
        let run = run(t.world(), &mut q, &Options { patience: 10, ..Options::default() }, &mut rng);
        assert!(run.reached, "{run:?}");
        assert!(run.waits > 0);
        assert_eq!(run.collisions, 0);
    }
}
