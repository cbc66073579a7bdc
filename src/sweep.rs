//! α × γ sweeps: every cell of a grid of rates, trained over several seeds, in parallel.
//!
//! Each run is seeded by its seed number alone, so a cell's results do not depend on how many
//! threads ran the sweep, nor in which order.

use serde::{Deserialize, Serialize};

use crate::learn::Params;
use crate::maze::Maze;
use crate::metrics::{Report, Smoothness};
use crate::train::Trainer;
use crate::world::WorldError;

/// One cell of a sweep: all its runs, summarised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// α.
    pub alpha: f64,
    /// γ.
    pub gamma: f64,
    /// Seeds run.
    pub seeds: u64,
    /// Share of the seeds that converged, 0 to 1.
    pub converged: f64,
    /// Median episodes to convergence (over all runs; a run that did not converge counts its
    /// whole budget).
    pub episodes: u64,
    /// Smallest and largest episodes.
    pub episodes_range: (u64, u64),
    /// Median environment steps.
    pub steps: u64,
    /// Smallest and largest steps.
    pub steps_range: (u64, u64),
    /// Median backups.
    pub backups: u64,
    /// Median wall time, in milliseconds.
    pub wall_ms: f64,
    /// The class most seeds fall in (a tie goes to the median run's class, by episodes).
    pub smoothness: Smoothness,
    /// The share of the seeds in each class, 0 to 1, by the class's name (every class listed).
    pub classes: std::collections::BTreeMap<String, f64>,
    /// Turns over the fewest, mean over the runs that ended on a shortest path (`None`: none did).
    pub extra_turns: Option<f64>,
    /// Each run's episodes, seed 1 first (for a bootstrap over the seeds; not written out).
    #[serde(skip)]
    pub runs: Vec<u64>,
}

/// A whole sweep: rows γ, columns α (the paper's layout).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    /// The maze's name.
    pub maze: String,
    /// The algorithm.
    pub algorithm: String,
    /// The α of each column.
    pub alphas: Vec<f64>,
    /// The γ of each row.
    pub gammas: Vec<f64>,
    /// Cells, row by row: `cells[row * alphas.len() + column]` (a shard: its cells only, in
    /// the same order).
    pub cells: Vec<Cell>,
    /// Seeds per cell.
    #[serde(default)]
    pub seeds: u64,
    /// A shard's place: `(I, N)`, the I-th of N (`None`: the whole sweep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<(u64, u64)>,
    /// Every other setting its runs had (budgets, ε, the stopping rule, the rewards, slip,
    /// improved's parts, λ, the step cap) and the version of qmaze that ran them: shards whose
    /// settings differ are not one sweep.
    #[serde(default)]
    pub settings: std::collections::BTreeMap<String, String>,
}

/// The settings of a sweep's runs besides the maze, the learner, the rates and the seeds.
fn settings_of(maze: &Maze, base: &Params) -> std::collections::BTreeMap<String, String> {
    [
        ("epsilon", format!("{:?}", base.epsilon)),
        ("max_episodes", base.max_episodes.to_string()),
        ("max_steps", base.max_steps.to_string()),
        ("step_cap", format!("{:?}", base.step_cap)),
        ("until", base.until.name().to_owned()),
        ("stable_episodes", base.stable_episodes.to_string()),
        ("improved", format!("{:?}", base.improved)),
        ("lambda", base.lambda.to_string()),
        ("rewards", format!("{:?}", maze.rewards)),
        ("slip", maze.slip.to_string()),
        ("version", env!("CARGO_PKG_VERSION").to_owned()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect()
}

impl Cell {
    /// The share of the seeds in the cell's class, 0 to 1.
    #[must_use]
    pub fn class_share(&self) -> f64 {
        self.classes.get(self.smoothness.name()).copied().unwrap_or(0.0)
    }
}

impl Sweep {
    /// The cell at γ row `row`, α column `col`.
    #[must_use]
    pub fn cell(&self, row: usize, col: usize) -> &Cell {
        &self.cells[row * self.alphas.len() + col]
    }
}

fn median<T: Copy + PartialOrd>(v: &mut [T]) -> T {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    v[v.len() / 2]
}

/// Summarises one cell's runs (at least one).
#[must_use]
pub fn summarise(alpha: f64, gamma: f64, runs: &[Report]) -> Cell {
    let mut episodes: Vec<u64> = runs.iter().map(|r| r.episodes).collect();
    let mut steps: Vec<u64> = runs.iter().map(|r| r.steps).collect();
    let mut backups: Vec<u64> = runs.iter().map(|r| r.backups).collect();
    let mut wall: Vec<f64> = runs.iter().map(|r| r.wall_ms).collect();
    let mut by_episodes: Vec<&Report> = runs.iter().collect();
    by_episodes.sort_by_key(|r| (r.episodes, r.seed));
    let range = |v: &[u64]| (v.iter().copied().min().unwrap_or(0), v.iter().copied().max().unwrap_or(0));
    Cell {
        alpha,
        gamma,
        seeds: runs.len() as u64,
        converged: runs.iter().filter(|r| r.converged).count() as f64 / runs.len().max(1) as f64,
        episodes_range: range(&episodes),
        steps_range: range(&steps),
        episodes: median(&mut episodes),
        steps: median(&mut steps),
        backups: median(&mut backups),
        wall_ms: median(&mut wall),
        smoothness: modal_class(runs, by_episodes[by_episodes.len() / 2].smoothness),
        classes: Smoothness::ALL
            .iter()
            .map(|c| {
                let n = runs.iter().filter(|r| r.smoothness == *c).count();
                (c.name().to_owned(), n as f64 / runs.len().max(1) as f64)
            })
            .collect(),
        extra_turns: mean_extra_turns(runs),
        runs: {
            let mut by_seed: Vec<&Report> = runs.iter().collect();
            by_seed.sort_by_key(|r| r.seed);
            by_seed.iter().map(|r| r.episodes).collect()
        },
    }
}

/// The class most runs fall in; `median` (the median run's) when it is one of the most.
fn modal_class(runs: &[Report], median: Smoothness) -> Smoothness {
    let count = |c: Smoothness| runs.iter().filter(|r| r.smoothness == c).count();
    let most = Smoothness::ALL.iter().map(|&c| count(c)).max().unwrap_or(0);
    if count(median) == most {
        return median;
    }
    Smoothness::ALL.into_iter().find(|&c| count(c) == most).unwrap_or(median)
}

/// Turns over the fewest, mean over the runs whose path is a shortest one.
fn mean_extra_turns(runs: &[Report]) -> Option<f64> {
    let extra: Vec<f64> = runs
        .iter()
        .filter(|r| r.stable && r.path_length.is_some() && r.path_length == r.shortest_length)
        .filter_map(|r| Some(r.turns?.checked_sub(r.fewest_turns?)? as f64))
        .collect();
    (!extra.is_empty()).then(|| extra.iter().sum::<f64>() / extra.len() as f64)
}

/// The threads a sweep of `runs` runs uses for `jobs` asked (0: all cores): never more than
/// the runs, nor more than the cores (more would only wait).
#[must_use]
pub fn jobs_for(jobs: usize, runs: u64) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let asked = if jobs == 0 { cores } else { jobs };
    asked.min(cores).min(usize::try_from(runs).unwrap_or(usize::MAX)).max(1)
}

/// `run(k)` for every `k` in `0..runs`, on [`jobs_for`]`(jobs, runs)` threads, the results in
/// the order of `k` (so they do not depend on the threads); the first error, if any. The outer
/// error: the threads could not start.
///
/// # Errors
/// The thread pool cannot start.
pub fn in_order<T: Send, E: Send>(
    jobs: usize,
    runs: u64,
    run: impl Fn(u64) -> Result<T, E> + Sync,
) -> Result<Result<Vec<T>, E>, String> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs_for(jobs, runs)).build().map_err(|e| e.to_string())?;
    Ok(pool.install(|| (0..runs).into_par_iter().map(&run).collect()))
}

/// Runs the sweep: every (α, γ) over seeds `1..=seeds`, on `jobs` threads (0: all cores), at
/// most one a core and one a run ([`jobs_for`]).
///
/// # Errors
/// The maze cannot be trained on, or the thread pool cannot start.
pub fn run(
    maze: &Maze,
    base: Params,
    alphas: &[f64],
    gammas: &[f64],
    seeds: u64,
    jobs: usize,
) -> Result<Sweep, SweepError> {
    run_grid(maze, base, &Grid { alphas, gammas, seeds, jobs, shard: None }, &|| {})
}

/// What a sweep runs: the rates of its columns and rows, the seeds of each cell, the threads,
/// and which share of the cells (`shard`: `(I, N)`, the cells whose place `k` in the table,
/// row by row from 0, has `k % N == I − 1`; `None`: all).
#[derive(Debug, Clone, Copy)]
pub struct Grid<'a> {
    /// The α of each column.
    pub alphas: &'a [f64],
    /// The γ of each row.
    pub gammas: &'a [f64],
    /// Seeds per cell (1 to N).
    pub seeds: u64,
    /// Threads (0: all cores).
    pub jobs: usize,
    /// The share of the cells to run.
    pub shard: Option<(u64, u64)>,
}

/// [`run`] over `grid`, calling `done` after each run (from the worker threads), for a
/// progress bar.
///
/// # Errors
/// As [`run`].
pub fn run_grid(maze: &Maze, base: Params, grid: &Grid<'_>, done: &(dyn Fn() + Sync)) -> Result<Sweep, SweepError> {
    let Grid { alphas, gammas, seeds, jobs, shard } = *grid;
    crate::world::World::new(maze)?;
    let all = gammas.iter().flat_map(|&g| alphas.iter().map(move |&a| (a, g)));
    let cells: Vec<(f64, f64)> = match shard {
        None => all.collect(),
        Some((i, n)) => all.enumerate().filter(|(k, _)| *k as u64 % n == i - 1).map(|(_, c)| c).collect(),
    };
    let seeds = seeds.max(1);
    let runs: Vec<Report> = in_order(jobs, cells.len() as u64 * seeds, |k| {
        let (alpha, gamma) = cells[(k / seeds) as usize];
        let params = Params { alpha, gamma, ..base };
        let report = Trainer::new(maze, params, k % seeds + 1).map(|mut t| t.train());
        done();
        report
    })
    .map_err(SweepError::Pool)??;
    let cells = cells.iter().zip(runs.chunks(seeds as usize)).map(|(&(a, g), r)| summarise(a, g, r)).collect();
    Ok(Sweep {
        maze: maze.name.clone(),
        algorithm: base.algorithm.name().to_owned(),
        alphas: alphas.to_vec(),
        gammas: gammas.to_vec(),
        cells,
        seeds,
        shard,
        settings: settings_of(maze, &base),
    })
}

/// The cells one sweep of `alphas × gammas` shard `(i, n)` runs.
#[must_use]
pub fn shard_size(alphas: usize, gammas: usize, (i, n): (u64, u64)) -> u64 {
    (0..(alphas * gammas) as u64).filter(|k| k % n == i - 1).count() as u64
}

/// Why shards cannot be merged.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct MergeError(pub String);

/// The first setting two shards differ in: its name and the two values.
fn differing(
    first: &std::collections::BTreeMap<String, String>,
    other: &std::collections::BTreeMap<String, String>,
) -> Option<(String, String, String)> {
    let none = String::from("(not recorded)");
    first.keys().chain(other.keys()).find_map(|k| {
        let (a, b) = (other.get(k).unwrap_or(&none), first.get(k).unwrap_or(&none));
        (a != b).then(|| (k.clone(), a.clone(), b.clone()))
    })
}

/// Refuses a shard whose numbers cannot be: a place I/N outside 1 ≤ I ≤ N, shares outside
/// [0, 1], ranges that run backwards, a cell with more seeds than the sweep.
fn check_shard(name: &str, s: &Sweep) -> Result<(), MergeError> {
    let bad = |what: String| Err(MergeError(format!("{name}: {what}: not a shard qmaze wrote")));
    if let Some((i, n)) = s.shard
        && !(1 <= i && i <= n)
    {
        return bad(format!("its place [{i}, {n}] is not I/N with 1 ≤ I ≤ N"));
    }
    if s.seeds == 0 || s.alphas.is_empty() || s.gammas.is_empty() {
        return bad(String::from("no seeds, α or γ"));
    }
    let budget = s.settings.get("max_episodes").and_then(|b| b.parse::<u64>().ok()).unwrap_or(u64::MAX);
    for c in &s.cells {
        let share = |v: f64| v.is_finite() && (0.0..=1.0).contains(&v);
        let at = format!("the cell α {}, γ {}", c.alpha, c.gamma);
        if !share(c.converged) || !c.classes.values().all(|&v| share(v)) {
            return bad(format!("{at} has a share outside [0, 1]"));
        }
        if c.seeds != s.seeds {
            return bad(format!("{at} ran {} seeds where the sweep ran {}", c.seeds, s.seeds));
        }
        let backwards = |(lo, hi): (u64, u64), median: u64| lo > hi || median < lo || median > hi;
        if backwards(c.episodes_range, c.episodes) || backwards(c.steps_range, c.steps) {
            return bad(format!("{at} has a range that runs backwards or misses its median"));
        }
        if c.steps_range.0 < c.episodes_range.0 {
            return bad(format!("{at} took fewer steps than episodes (each episode takes a step at least)"));
        }
        let classes: f64 = c.classes.values().sum();
        if !c.classes.is_empty() && (classes - 1.0).abs() > 1e-6 {
            return bad(format!("{at} has class shares that add up to {}, not 1", crate::shown::number(classes)));
        }
        if c.episodes_range.1 > budget {
            return bad(format!("{at} took {} episodes, past the budget of {budget}", c.episodes_range.1));
        }
        if !c.wall_ms.is_finite() || c.wall_ms < 0.0 {
            return bad(format!("{at} has a wall time that cannot be"));
        }
    }
    Ok(())
}

/// Joins the shards of one sweep (in any order) into the sweep one machine would have made.
///
/// Each shard's cells are placed by their order (the `j`-th cell of shard `I/N` is the table's
/// cell `I − 1 + j·N`, as [`run_grid`] writes them), so an α or γ given twice is no trouble;
/// each cell's rates are checked against its place. What a shard claims is checked against the
/// cells it holds before anything is allocated for the table: a small file cannot ask for a
/// table larger than what it holds.
///
/// # Errors
/// No shards, or shards that cannot be joined (another maze, grid or setting, a cell run twice
/// or missing).
pub fn merge(shards: &[(String, Sweep)]) -> Result<Sweep, MergeError> {
    let Some((first_name, first)) = shards.first() else { return Err(MergeError("no shards given".into())) };
    let width = first.alphas.len() as u64;
    let grid = width.saturating_mul(first.gammas.len() as u64);
    let held: u64 = shards.iter().map(|(_, s)| s.cells.len() as u64).sum();
    // every cell placed is one a shard holds: the table is never larger than what was read
    let mut placed = std::collections::BTreeMap::new();
    let mut seen = std::collections::BTreeSet::new();
    for (name, s) in shards {
        check_shard(name, s)?;
        if let Some((key, here, there)) = differing(&first.settings, &s.settings) {
            return Err(MergeError(format!(
                "{name} was run with {key} {here}, {first_name} with {there}: shards of one sweep share every setting"
            )));
        }
        let same = s.maze == first.maze
            && s.algorithm == first.algorithm
            && s.alphas == first.alphas
            && s.gammas == first.gammas
            && s.seeds == first.seeds;
        if !same {
            return Err(MergeError(format!(
                "{name} is a shard of another sweep than {first_name} (maze, learner, rates or seeds differ)"
            )));
        }
        let (i, n) = s.shard.unwrap_or((1, 1));
        if !seen.insert((i, n)) {
            return Err(MergeError(format!("{name}: shard {i}/{n} is given twice")));
        }
        let holds = if grid >= i { (grid - i) / n + 1 } else { 0 };
        if s.cells.len() as u64 != holds {
            return Err(MergeError(format!(
                "{name}: shard {i}/{n} of a {} × {} table holds {holds} cells, not {}: not a shard qmaze wrote",
                first.gammas.len(),
                width,
                s.cells.len()
            )));
        }
        for (j, c) in s.cells.iter().enumerate() {
            let k = (i - 1) + j as u64 * n;
            let (alpha, gamma) = (first.alphas[(k % width) as usize], first.gammas[(k / width) as usize]);
            if (c.alpha, c.gamma) != (alpha, gamma) {
                return Err(MergeError(format!(
                    "{name}: its cell {} is at α {}, γ {} where its place in the table is α {alpha}, γ {gamma}: not a shard qmaze wrote",
                    j + 1,
                    c.alpha,
                    c.gamma
                )));
            }
            if placed.insert(k, c).is_some() {
                return Err(MergeError(format!("{name}: the cell α {alpha}, γ {gamma} is in two shards")));
            }
        }
    }
    if held < grid || placed.len() as u64 != grid {
        let missing: Vec<String> = (0..grid)
            .filter(|k| !placed.contains_key(k))
            .take(6)
            .map(|k| format!("(α {}, γ {})", first.alphas[(k % width) as usize], first.gammas[(k / width) as usize]))
            .collect();
        return Err(MergeError(format!(
            "{} of {grid} cells missing, a shard not given: {}",
            grid - placed.len() as u64,
            missing.join(", ")
        )));
    }
    Ok(Sweep { cells: placed.into_values().cloned().collect(), shard: None, ..first.clone() })
}

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The maze.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The threads.
    #[error("cannot start the sweep's threads: {0}")]
    Pool(String),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::presets;

    #[test]
    fn cells_do_not_depend_on_the_number_of_threads() {
        let maze = presets::named("close");
        let p = Params { max_episodes: 400, ..Params::default() };
        let strip = |mut s: Sweep| {
            s.cells.iter_mut().for_each(|c| c.wall_ms = 0.0);
            s
        };
        let one = strip(run(&maze, p, &[0.3, 1.0], &[0.5, 0.9], 3, 1).expect("sweep"));
        let two = strip(run(&maze, p, &[0.3, 1.0], &[0.5, 0.9], 3, 2).expect("sweep"));
        assert_eq!(one, two);
        assert_eq!(one.cells.len(), 4);
        assert_eq!(one.cell(1, 0).alpha, 0.3);
        assert_eq!(one.cell(1, 0).gamma, 0.9, "rows are γ, columns α");
        assert!(one.cells.iter().all(|c| c.seeds == 3 && (0.0..=1.0).contains(&c.converged)));
    }

    #[test]
    fn a_cell_gives_the_share_of_its_seeds_in_each_class() {
        let maze = presets::named("open");
        let p = Params { max_episodes: 2000, ..Params::default() };
        let s = run(&maze, p, &[0.7], &[0.99], 5, 1).expect("sweep");
        let c = s.cell(0, 0);
        assert_eq!(c.classes.len(), Smoothness::ALL.len(), "every class listed");
        assert!((c.classes.values().sum::<f64>() - 1.0).abs() < 1e-12);
        // each seed's own class, counted again
        let reports: Vec<Report> = (1..=5)
            .map(|seed| Trainer::new(&maze, Params { alpha: 0.7, gamma: 0.99, ..p }, seed).expect("world").train())
            .collect();
        for class in Smoothness::ALL {
            let n = reports.iter().filter(|r| r.smoothness == class).count();
            assert_eq!(c.classes[class.name()], n as f64 / 5.0, "{class}");
        }
        let most = c.classes.values().copied().fold(0.0, f64::max);
        assert_eq!(c.class_share(), most, "the cell's class is the most common one");
        assert!(c.class_share() < 1.0, "these seeds do not all agree: {:?}", c.classes);
        let extra: Vec<f64> = reports
            .iter()
            .filter(|r| r.converged)
            .map(|r| (r.turns.expect("turns") - r.fewest_turns.expect("fewest")) as f64)
            .collect();
        assert_eq!(c.extra_turns, Some(extra.iter().sum::<f64>() / extra.len() as f64));
    }

    /// Shards `1/n … n/n` of a sweep of `alphas × gammas` on `close`, named `shardI`.
    fn shards(alphas: &[f64], gammas: &[f64], n: u64) -> Vec<(String, Sweep)> {
        let maze = presets::named("close");
        let p = Params { max_episodes: 300, ..Params::default() };
        (1..=n)
            .map(|i| {
                let grid = Grid { alphas, gammas, seeds: 1, jobs: 1, shard: Some((i, n)) };
                (format!("shard{i}"), run_grid(&maze, p, &grid, &|| {}).expect("sweep"))
            })
            .collect()
    }

    #[test]
    fn shards_of_a_sweep_with_a_rate_given_twice_merge() {
        let parts = shards(&[0.5, 0.5, 1.0], &[0.9, 0.9], 2);
        let merged = merge(&parts).expect("shards sweep wrote merge");
        let whole = run(
            &presets::named("close"),
            Params { max_episodes: 300, ..Params::default() },
            &[0.5, 0.5, 1.0],
            &[0.9, 0.9],
            1,
            1,
        )
        .expect("sweep");
        let rates = |s: &Sweep| s.cells.iter().map(|c| (c.alpha, c.gamma, c.episodes)).collect::<Vec<_>>();
        assert_eq!(rates(&merged), rates(&whole));
    }

    #[test]
    fn a_shard_that_claims_a_vast_table_is_refused_before_anything_is_allocated() {
        let mut parts = shards(&[0.5, 1.0], &[0.9], 2);
        // a 100 000 × 100 000 table (10¹⁰ cells, terabytes as slots) claimed by two cells
        let alphas: Vec<f64> = (1..=100_000).map(|k| f64::from(k) / 100_000.0).collect();
        for (_, s) in &mut parts {
            s.alphas.clone_from(&alphas);
            s.gammas.clone_from(&alphas);
        }
        let start = std::time::Instant::now();
        let e = merge(&parts).expect_err("refused");
        assert!(e.0.contains("shard 1/2 of a 100000 × 100000 table holds 5000000000 cells, not 1"), "{e}");
        assert!(start.elapsed() < std::time::Duration::from_secs(5), "at once: {:?}", start.elapsed());
        // a cell out of its place is named too
        let mut parts = shards(&[0.5, 1.0], &[0.9], 2);
        parts[0].1.cells[0].alpha = 1.0;
        let e = merge(&parts).expect_err("refused");
        assert!(e.0.contains("its cell 1 is at α 1, γ 0.9 where its place in the table is α 0.5, γ 0.9"), "{e}");
    }

    #[test]
    fn a_shard_with_numbers_no_run_makes_is_refused() {
        let forged = |edit: &dyn Fn(&mut Cell)| {
            let mut parts = shards(&[0.5, 1.0], &[0.9], 2);
            edit(&mut parts[0].1.cells[0]);
            merge(&parts).expect_err("refused").0
        };
        let e = forged(&|c| {
            c.steps_range = (1, c.steps_range.1);
            c.steps = c.steps.max(1);
        });
        assert!(e.contains("took fewer steps than episodes"), "{e}");
        let e = forged(&|c| {
            for v in c.classes.values_mut() {
                *v = 0.9;
            }
        });
        assert!(e.contains("class shares that add up to"), "{e}");
        let e = forged(&|c| c.converged = 1.5);
        assert!(e.contains("a share outside [0, 1]"), "{e}");
        // the shards as written merge
        assert!(merge(&shards(&[0.5, 1.0], &[0.9], 2)).is_ok());
    }
}
