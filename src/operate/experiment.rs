//! The paper's claim put to the test: learn in a maze with plain and with improved Q-learning,
//! then operate in that maze and in a harder one of the same size, and count what happens
//! (`qmaze operate --experiment`, and a section of `qmaze paper`). Beside the learners run the
//! planners a robot would otherwise run, which learn nothing and plan every tick on the map
//! learned on: A*, D* Lite and the potential field.

use serde::Serialize;

use super::{Driver, Options, Run};
use crate::learn::{Algorithm, Params};
use crate::maze::{Maze, presets};
use crate::train::Trainer;
use crate::world::{World, WorldError};

/// Each paper maze and the harder world it is operated in (`mazes/<name>-dynamic.toml`: more
/// walls than in learning, and moving obstacles).
pub const WORLDS: &[(&str, &str)] =
    &[("open", "open-dynamic"), ("close", "close-dynamic"), ("random", "random-dynamic")];

/// Who drives in a row (a contender of the experiment): a learner's greedy policy, or a driver
/// that learns nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contender {
    /// Learned with this algorithm (default parameters otherwise).
    Learned(Algorithm),
    /// A planner (A*, D* Lite) or the potential field: no learning.
    Planner(Driver),
}

impl Contender {
    /// The rows of an experiment, in order.
    pub const ALL: [Self; 5] = [
        Self::Learned(Algorithm::Q),
        Self::Learned(Algorithm::Improved),
        Self::Planner(Driver::Astar),
        Self::Planner(Driver::DstarLite),
        Self::Planner(Driver::Potential),
    ];

    /// Its name in the table.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Learned(a) => a.name(),
            Self::Planner(d) => d.name(),
        }
    }
}

/// One row: a learner operated in one world over seeds `1..=N` (the fields of `--format json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExperimentRow {
    /// The maze learned in.
    pub maze: String,
    /// The world operated in.
    pub world: String,
    /// `q`, `improved` or `potential`.
    pub learner: String,
    /// Runs (one a seed).
    pub runs: u64,
    /// Runs that reached the target, in percent.
    pub reached: f64,
    /// Collisions with moving obstacles, mean a run.
    pub collisions: f64,
    /// Ticks waited for an obstacle, mean a run.
    pub waits: f64,
    /// Detours, mean a run.
    pub detours: f64,
    /// Ticks, mean a run (runs that did not reach count their whole budget).
    pub steps: f64,
    /// Ticks over the shortest catch, mean over the runs that reached (`null` if none did).
    pub extra_steps: Option<f64>,
    /// Planning work a tick: nodes expanded (A*) or cells updated (D* Lite), mean over every
    /// tick of the runs; 0 for the learned policies and the potential field.
    pub planning_per_tick: f64,
    /// Microseconds the driver took to choose a move, mean a tick (this machine's).
    pub us_per_tick: f64,
}

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A built-in maze is broken.
    #[error("built-in maze {0}: {1}")]
    Maze(String, String),
    /// A maze cannot be trained or operated on.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The worlds do not fit each other.
    #[error("{0}")]
    Mismatch(String),
    /// The threads.
    #[error("cannot start the experiment's threads: {0}")]
    Pool(String),
}

/// Checks that `op` can be driven by a table learned on `learned`: the same grid and the same
/// cells for the target, so the same states.
///
/// # Errors
/// A different size, or a target that can be in other cells.
pub fn check_fit(learned: &World, op: &World) -> Result<(), String> {
    let (a, b) = (learned.maze(), op.maze());
    if (a.width(), a.height()) != (b.width(), b.height()) {
        return Err(format!(
            "{} is {} x {} and {} is {} x {}: the operational world needs the size learned in",
            b.name,
            b.width(),
            b.height(),
            a.name,
            a.width(),
            a.height()
        ));
    }
    if learned.states() != op.states() || learned.target_start() != op.target_start() {
        return Err(format!(
            "the target of {} moves over other cells than in {}: a table learned there has no values for them",
            b.name, a.name
        ));
    }
    Ok(())
}

fn builtin(name: &str) -> Result<Maze, ExperimentError> {
    match presets::builtin(name) {
        Some(Ok(m)) => Ok(m),
        Some(Err(e)) => Err(ExperimentError::Maze(name.to_owned(), e.to_string())),
        None => Err(ExperimentError::Maze(name.to_owned(), "not built in".to_owned())),
    }
}

/// One run: learn with `seed` (unless the potential field drives), then operate once in `op`.
fn one(learned: &Maze, op: &World, learner: Contender, seed: u64) -> Result<Run, WorldError> {
    use rand::SeedableRng as _;
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
    let (mut q, opts) = match learner {
        Contender::Planner(driver) => {
            (crate::learn::QTable::new(op.states()), Options { driver, ..Options::default() })
        }
        Contender::Learned(algorithm) => {
            let params = Params { algorithm, ..Params::default() };
            let mut t = Trainer::new(learned, params, seed)?;
            t.train();
            (t.q().clone(), Options::default())
        }
    };
    Ok(super::run_given(op, learned, &mut q, &opts, &mut rng))
}

/// The row of `runs`.
fn summarise(maze: &str, world: &str, learner: Contender, runs: &[Run]) -> ExperimentRow {
    let n = runs.len().max(1) as f64;
    let mean = |f: fn(&Run) -> u64| runs.iter().map(|r| f(r) as f64).sum::<f64>() / n;
    let extra: Vec<f64> = runs.iter().filter_map(|r| r.extra_steps).map(|e| e as f64).collect();
    ExperimentRow {
        maze: maze.to_owned(),
        world: world.to_owned(),
        learner: learner.name().to_owned(),
        runs: runs.len() as u64,
        reached: 100.0 * runs.iter().filter(|r| r.reached).count() as f64 / n,
        collisions: mean(|r| r.collisions),
        waits: mean(|r| r.waits),
        detours: mean(|r| r.detours),
        steps: mean(|r| r.steps),
        extra_steps: (!extra.is_empty()).then(|| extra.iter().sum::<f64>() / extra.len() as f64),
        planning_per_tick: per_tick(runs, |r| r.planning_work as f64),
        us_per_tick: per_tick(runs, |r| r.planning_us),
    }
}

/// `f` summed over `runs`, over their ticks.
fn per_tick(runs: &[Run], f: fn(&Run) -> f64) -> f64 {
    let ticks: u64 = runs.iter().map(|r| r.steps).sum();
    runs.iter().map(f).sum::<f64>() / ticks.max(1) as f64
}

/// The runs an experiment over `seeds` seeds makes (the calls of `done`).
#[must_use]
pub fn runs(seeds: u64) -> u64 {
    (WORLDS.len() * 2 * Contender::ALL.len()) as u64 * seeds.max(1)
}

/// Runs the experiment over seeds `1..=seeds` on `jobs` threads (0: all cores); the rows do not
/// depend on `jobs`. `done` is called after each run.
///
/// # Errors
/// A broken built-in maze, or the threads cannot start.
pub fn run(seeds: u64, jobs: usize, done: &(dyn Fn() + Sync)) -> Result<Vec<ExperimentRow>, ExperimentError> {
    let seeds = seeds.max(1);
    let mut cases = Vec::new();
    for &(maze, dynamic) in WORLDS {
        let learned = builtin(maze)?;
        for world_name in [maze, dynamic] {
            let op = World::operational(&builtin(world_name)?)?;
            check_fit(&World::new(&learned)?, &op).map_err(ExperimentError::Mismatch)?;
            for learner in Contender::ALL {
                cases.push((learned.clone(), world_name, op.clone(), learner));
            }
        }
    }
    let runs: Vec<Run> = crate::sweep::in_order(jobs, cases.len() as u64 * seeds, |k| {
        let (learned, _, op, learner) = &cases[(k / seeds) as usize];
        let run = one(learned, op, *learner, k % seeds + 1);
        done();
        run
    })
    .map_err(ExperimentError::Pool)??;
    Ok(cases
        .iter()
        .zip(runs.chunks(seeds as usize))
        .map(|((learned, world, _, learner), r)| summarise(&learned.name, world, *learner, r))
        .collect())
}
