//! The textbooks' figures rerun on their built-in worlds (`qmaze textbook`), each number beside
//! the book's: Sutton and Barto's Figure 6.4 (the cliff), Figure 6.3 (the windy grid world) and
//! Figure 8.2 (the Dyna maze), and Russell and Norvig's Figure 17.3 (the 4 × 3 world).
//!
//! Each figure is a typed result (the tests read its numbers) and a [`Figure`] for the report:
//! its settings, a row per quantity with the book's number, qmaze's and whether it holds within
//! the tolerance stated beside it, and its chart.

use crate::learn::{Algorithm, Epsilon, Improvements, Params};
use crate::maze::presets;
use crate::train::Trainer;

mod report;

pub use report::{Figure, Row, dyna_figure, report};

/// Why a figure cannot be rerun: a built-in world that does not compile (never, for the
/// shipped mazes; a test holds every built-in's world).
#[derive(Debug, thiserror::Error)]
pub enum TextbookError {
    /// The world.
    #[error(transparent)]
    World(#[from] crate::world::WorldError),
    /// Value iteration's world moves.
    #[error(transparent)]
    Dynamic(#[from] crate::solve::Dynamic),
}

/// A mean over seeds and its standard error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The mean.
    pub mean: f64,
    /// Its standard error (the seeds' standard deviation over √seeds).
    pub se: f64,
}

impl Estimate {
    /// The estimate of `xs` (0 ± 0 for none; the error 0 for one).
    #[must_use]
    pub fn of(xs: &[f64]) -> Self {
        let n = xs.len() as f64;
        if xs.is_empty() {
            return Self { mean: 0.0, se: 0.0 };
        }
        let mean = xs.iter().sum::<f64>() / n;
        let var = if xs.len() > 1 { xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
        Self { mean, se: (var / n).sqrt() }
    }
}

impl std::fmt::Display for Estimate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.2} ± {:.2}", self.mean, self.se)
    }
}

/// The book's settings on one of its worlds: fixed α, γ and ε, episodes run to their end (the
/// step cap at the most a world allows), a budget that is never what stops a run.
fn book_params(algorithm: Algorithm, alpha: f64, gamma: f64, planning: u32) -> Params {
    Params {
        algorithm,
        alpha,
        gamma,
        epsilon: Epsilon::fixed(0.1),
        max_episodes: u64::MAX,
        step_cap: Some(1_000_000),
        improved: Improvements { planning, ..Improvements::default() },
        ..Params::default()
    }
}

/// A built-in world (every shipped maze is built in: a test holds it).
fn world(name: &str) -> crate::maze::Maze {
    presets::named(name)
}

/// Figure 6.4 rerun: SARSA and Q-learning on the cliff, α 0.5, ε 0.1, γ 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Cliff {
    /// Seeds run.
    pub seeds: u64,
    /// Q-learning's online return over episodes 100–500 (a mean per seed, then over seeds).
    pub q: Estimate,
    /// SARSA's.
    pub sarsa: Estimate,
    /// Each episode's return, the mean over seeds: Q-learning's, then SARSA's.
    pub curves: [Vec<f64>; 2],
    /// The greedy path's length after the 500 episodes, per seed: Q-learning's, then SARSA's.
    pub paths: [Vec<Option<usize>>; 2],
}

/// The episodes of Figure 6.4, and the first one its mean return counts.
pub const CLIFF_EPISODES: (u64, u64) = (100, 500);

/// Reruns Figure 6.4 over seeds `1..=seeds`.
///
/// # Errors
/// The built-in world does not compile.
pub fn cliff(seeds: u64) -> Result<Cliff, TextbookError> {
    let maze = world("cliff");
    let (from, to) = CLIFF_EPISODES;
    let run = |algorithm| {
        let mut means = Vec::new();
        let mut curve = vec![0.0; to as usize];
        let mut paths = Vec::new();
        for seed in 1..=seeds {
            let mut t = Trainer::new(&maze, book_params(algorithm, 0.5, 1.0, 0), seed)?;
            let mut counted = Vec::new();
            for k in 1..=to {
                let s = t.run_episode();
                curve[k as usize - 1] += s.ret / seeds as f64;
                if k >= from {
                    counted.push(s.ret);
                }
            }
            means.push(counted.iter().sum::<f64>() / counted.len() as f64);
            paths.push(t.greedy_path().map(|p| p.len() - 1));
        }
        Ok::<_, TextbookError>((Estimate::of(&means), curve, paths))
    };
    let (q, q_curve, q_paths) = run(Algorithm::Q)?;
    let (sarsa, s_curve, s_paths) = run(Algorithm::Sarsa)?;
    Ok(Cliff { seeds, q, sarsa, curves: [q_curve, s_curve], paths: [q_paths, s_paths] })
}

/// Figure 6.3 rerun: SARSA on the windy grid world, α 0.5, ε 0.1, γ 1, 8 000 time steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Windy {
    /// Seeds run.
    pub seeds: u64,
    /// Episodes completed in the time steps, per seed.
    pub completed: Vec<u64>,
    /// Episodes completed by each time step (every [`WINDY_EVERY`]), the mean over seeds.
    pub curve: Vec<f64>,
    /// The greedy path's length at the end, per seed.
    pub paths: Vec<Option<usize>>,
    /// The shortest path's length.
    pub shortest: Option<usize>,
}

/// Figure 6.3's time steps.
pub const WINDY_STEPS: u64 = 8000;
/// The curve's points are this many time steps apart.
pub const WINDY_EVERY: u64 = 100;

/// Reruns Figure 6.3 over seeds `1..=seeds`.
///
/// # Errors
/// The built-in world does not compile.
pub fn windy(seeds: u64) -> Result<Windy, TextbookError> {
    let maze = world("windy");
    let points = (WINDY_STEPS / WINDY_EVERY) as usize + 1;
    let mut curve = vec![0.0; points];
    let (mut completed, mut paths) = (Vec::new(), Vec::new());
    for seed in 1..=seeds {
        let params = Params { max_steps: WINDY_STEPS, ..book_params(Algorithm::Sarsa, 0.5, 1.0, 0) };
        let mut t = Trainer::new(&maze, params, seed)?;
        // the time step each episode ended at: the curve counts those ended by each point
        let mut ends = Vec::new();
        while t.counters().steps < WINDY_STEPS {
            let s = t.run_episode();
            if s.reached {
                ends.push(t.counters().steps);
            }
        }
        for (k, c) in curve.iter_mut().enumerate() {
            let by = k as u64 * WINDY_EVERY;
            *c += ends.iter().filter(|&&e| e <= by).count() as f64 / seeds as f64;
        }
        completed.push(ends.len() as u64);
        paths.push(t.greedy_path().map(|p| p.len() - 1));
    }
    Ok(Windy { seeds, completed, curve, paths, shortest: crate::plan::shortest_length(&maze) })
}

/// Figure 8.2 rerun: Dyna-Q on the Dyna maze with `n` planning steps, α 0.1, ε 0.1, γ 0.95.
#[derive(Debug, Clone, PartialEq)]
pub struct Dyna {
    /// Planning updates per real step.
    pub n: u32,
    /// Seeds run.
    pub seeds: u64,
    /// Steps per episode, the mean over seeds, episodes 1 to [`DYNA_EPISODES`].
    pub steps: Vec<f64>,
    /// The first episode whose mean is at most [`DYNA_SHORT`] steps.
    pub short_at: Option<usize>,
    /// Episodes cut off (none should be: the book's run to the goal).
    pub cut: u64,
}

/// Figure 8.2's episodes.
pub const DYNA_EPISODES: u64 = 50;
/// A mean episode this short counts as learned (the book's shortest path is 14).
pub const DYNA_SHORT: f64 = 20.0;
/// The planning steps of the book's three curves.
pub const DYNA_PLANNING: [u32; 3] = [0, 5, 50];

/// Reruns one curve of Figure 8.2 over seeds `1..=seeds`.
///
/// # Errors
/// The built-in world does not compile.
pub fn dyna(n: u32, seeds: u64) -> Result<Dyna, TextbookError> {
    let maze = world("dyna-maze");
    let mut steps = vec![0.0; DYNA_EPISODES as usize];
    let mut cut = 0;
    for seed in 1..=seeds {
        let mut t = Trainer::new(&maze, book_params(Algorithm::DynaQ, 0.1, 0.95, n), seed)?;
        for s in &mut steps {
            let e = t.run_episode();
            *s += e.steps as f64 / seeds as f64;
            cut += u64::from(e.cut_off);
        }
    }
    let short_at = steps.iter().position(|&s| s <= DYNA_SHORT).map(|k| k + 1);
    Ok(Dyna { n, seeds, steps, short_at, cut })
}

/// Figure 17.3 rerun: value iteration on the 4 × 3 world at γ 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Aima {
    /// Each free cell's utility beside the book's: `(x, y)`, the book's, qmaze's.
    pub utilities: Vec<((u32, u32), f64, f64)>,
    /// The optimal policy as rows of arrows.
    pub policy: Vec<String>,
    /// Sweeps value iteration made.
    pub sweeps: u32,
}

/// The book's Figure 17.3, row by row from the top (`None`: the wall, or a terminal, whose own
/// utility, +1 or −1, is here the reward of entering it).
pub const AIMA_UTILITIES: [[Option<f64>; 4]; 3] = [
    [Some(0.812), Some(0.868), Some(0.918), None],
    [Some(0.762), None, Some(0.660), None],
    [Some(0.705), Some(0.655), Some(0.611), Some(0.388)],
];

/// The book's Figure 17.2 policy, as [`crate::solve::Solution::policy`] writes it.
pub const AIMA_POLICY: [&str; 3] = ["→→→G", "↑#↑X", "↑←←←"];

/// Reruns Figure 17.3.
///
/// # Errors
/// The built-in world does not compile.
pub fn aima() -> Result<Aima, TextbookError> {
    let maze = world("aima-4x3");
    let w = crate::world::World::new(&maze)?;
    let solved = crate::solve::value_iteration(&w, 1.0, 0.0, 100_000)?;
    let mut utilities = Vec::new();
    for (y, row) in AIMA_UTILITIES.iter().enumerate() {
        for (x, book) in row.iter().enumerate() {
            if let Some(book) = *book {
                let p = crate::maze::Pos::new(x as u32, y as u32);
                let v = solved.q.row(maze.index(p)).iter().copied().fold(f64::NEG_INFINITY, f64::max);
                utilities.push(((x as u32, y as u32), book, v));
            }
        }
    }
    Ok(Aima { utilities, policy: solved.policy(&w), sweeps: solved.sweeps })
}

/// The tags of the figures drawn as charts (`figure-6-4`), each a file beside a report.
pub const CHARTS: [&str; 3] = ["figure-6-4", "figure-6-3", "figure-8-2"];

/// Every figure over seeds `1..=seeds` (the 4 × 3 world's needs none), the figures run side by
/// side on the machine's cores.
///
/// # Errors
/// A built-in world does not compile.
pub fn figures(seeds: u64) -> Result<Vec<Figure>, TextbookError> {
    let ((cliff, windy), dyna) = rayon::join(
        || rayon::join(|| cliff(seeds).map(|c| c.figure()), || windy(seeds).map(|w| w.figure())),
        || {
            use rayon::prelude::*;
            DYNA_PLANNING.par_iter().map(|&n| dyna(n, seeds)).collect::<Result<Vec<_>, _>>()
        },
    );
    Ok(vec![cliff?, windy?, dyna_figure(&dyna?), aima()?.figure()])
}
