//! The paper's Tables 1–4 rerun, written as a Markdown report: the reruns ([`rerun`]), the
//! report's text ([`report`]) and the files written beside it ([`write_files`]: heatmaps, the
//! drawn mazes and paths, each table's chart and CSV). `qmaze paper` runs these with a progress
//! bar and writes the report where asked.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::learn::{Algorithm, Params};
use crate::maze::presets;
use crate::operate::experiment;
use crate::sweep::{self, Sweep};

use super::{Table, Time, drawn, verdicts};

/// Why a rerun or its report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    /// A built-in paper maze is missing or does not read (a build fault).
    #[error("the paper maze {0} is not built in")]
    NoMaze(String),
    /// A built-in maze does not read.
    #[error(transparent)]
    Maze(#[from] crate::files::FileError),
    /// A maze cannot be learned on.
    #[error(transparent)]
    World(#[from] crate::world::WorldError),
    /// A sweep failed.
    #[error(transparent)]
    Sweep(#[from] sweep::SweepError),
    /// A file of the report cannot be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

/// What the report says it was run with.
#[derive(Debug, Clone, Copy)]
pub struct Budgets {
    /// Seeds per cell.
    pub seeds: u64,
    /// Threads (0: all cores).
    pub jobs: usize,
    /// The episode budget of each run.
    pub max_episodes: u64,
    /// The step budget of each run.
    pub max_steps: u64,
}

/// A built-in paper maze under a reward reading.
///
/// # Errors
/// The maze is not built in or does not read.
pub fn paper_maze(name: &str, reading: crate::maze::reading::Reading) -> Result<crate::maze::Maze, PaperError> {
    let mut maze = presets::builtin(name).ok_or_else(|| PaperError::NoMaze(name.to_owned()))??;
    maze.rewards = reading.rewards();
    Ok(maze)
}

/// Both learners' sweeps of one table.
pub struct Rerun {
    /// The paper's table.
    pub table: Table,
    /// Q-learning's sweep of it.
    pub q: Sweep,
    /// Improved Q-learning's sweep of it.
    pub improved: Sweep,
}

fn cell_text(paper: Time, c: &sweep::Cell) -> String {
    let ours = if c.converged == 0.0 {
        "no-convergence".to_owned()
    } else {
        format!(
            "{:.2} ms, {} ep, {} steps, {} backups, {:.0}%, {} {:.0}%",
            c.wall_ms,
            c.episodes,
            c.steps,
            c.backups,
            100.0 * c.converged,
            c.smoothness,
            100.0 * c.class_share()
        )
    };
    // the paper's seconds over our median wall time, where both are numbers
    let ratio = match paper.seconds() {
        Some(p) if c.converged > 0.0 && c.wall_ms > 0.0 => format!(", paper ÷ ours {:.0}×", p / (c.wall_ms / 1000.0)),
        _ => String::new(),
    };
    format!("{paper} / {ours}{ratio}")
}

fn grid(out: &mut String, table: &Table, s: &Sweep) {
    let head: Vec<String> = table.alphas.iter().map(|a| format!("α {a}")).collect();
    let _ = writeln!(out, "| γ \\ α | {} |", head.join(" | "));
    let _ = writeln!(out, "|---|{}|", vec!["---"; head.len()].join("|"));
    for (r, g) in table.gammas.iter().enumerate() {
        let cells: Vec<String> = (0..table.alphas.len()).map(|c| cell_text(table.times[r][c], s.cell(r, c))).collect();
        let _ = writeln!(out, "| γ {g} | {} |", cells.join(" | "));
    }
}

/// The SVG heatmap files written beside a report at `out`: (file, title, table, improved).
fn figures(out: &Path, runs: &[Rerun]) -> Vec<(PathBuf, String, usize, bool)> {
    let mut v = Vec::new();
    for (k, r) in runs.iter().enumerate() {
        for improved in [false, true] {
            let title = format!(
                "{}, {}: {}",
                r.table.name,
                r.table.maze,
                if improved { Algorithm::Improved.title() } else { Algorithm::Q.title() }
            );
            v.push((heatmap_file(out, &r.table, improved), title, k, improved));
        }
    }
    v
}

/// A table's heatmap beside a report at `out`, of one learner.
fn heatmap_file(out: &Path, table: &Table, improved: bool) -> PathBuf {
    let tag = if improved { "improved" } else { "q" };
    out.with_file_name(format!("{}-{}-{tag}.svg", stem(out), table.name.to_lowercase().replace(' ', "")))
}

/// Every file a report at `out` writes, itself last: known before the work (from the paper's
/// tables), so each can be checked before anything is run.
#[must_use]
pub fn planned_files(out: &Path) -> Vec<PathBuf> {
    let mut v = drawn::planned_files(out);
    for table in super::tables() {
        v.push(heatmap_file(out, &table, false));
        v.push(heatmap_file(out, &table, true));
        let (chart, csv) = side_files(out, &table);
        v.push(chart);
        v.push(csv);
    }
    v.push(out.to_owned());
    v
}

/// The stem of the report's file, which the files written beside it start with.
#[must_use]
pub fn stem(out: &Path) -> String {
    out.file_stem().map_or_else(|| "report".to_owned(), |s| s.to_string_lossy().into_owned())
}

/// The chart and the CSV of `table` written beside a report at `out`.
fn side_files(out: &Path, table: &Table) -> (PathBuf, PathBuf) {
    let stem = stem(out);
    let t = table.name.to_lowercase().replace(' ', "");
    (out.with_file_name(format!("{stem}-{t}-time.svg")), out.with_file_name(format!("{stem}-{t}-q.csv")))
}

/// Q-learning's cells of a rerun beside the paper's seconds, as CSV.
fn cells_csv(r: &Rerun) -> String {
    let mut out = String::from("alpha,gamma,paper_seconds,ours_ms,episodes,converged\n");
    for (row, g) in r.table.gammas.iter().enumerate() {
        for (col, a) in r.table.alphas.iter().enumerate() {
            let c = r.q.cell(row, col);
            let paper = r.table.times[row][col].seconds().map_or_else(String::new, |v| v.to_string());
            let _ = writeln!(out, "{a},{g},{paper},{},{},{}", c.wall_ms, c.episodes, c.converged);
        }
    }
    out
}

/// A title with its first letter up: `Improved Q-learning`.
fn capitalized(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// The reward reading and stopping rule of a rerun.
pub type Setting = (crate::maze::reading::Reading, crate::learn::Until);

/// What the report adds to the tables: the operational stage, the fit, the ablation.
pub struct Extras<'a> {
    /// The operational stage's rows.
    pub operating: &'a [experiment::ExperimentRow],
    /// The operational stage's table, as Markdown.
    pub operating_table: &'a str,
    /// The fit of the readings, when asked for.
    pub fit: Option<&'a str>,
    /// The ablation section.
    pub ablation: &'a str,
    /// The drawn mazes and paths section.
    pub drawn: &'a str,
    /// Every reading run, with its reruns (the chosen one's are the report's).
    pub readings: &'a [verdicts::JudgedReading<'a>],
    /// Which of them the report is of.
    pub chosen: usize,
}

/// The report's text, of the reruns `runs` under `setting`; `out` is where it will be written
/// (its side files are linked by name), if anywhere.
#[must_use]
pub fn report(
    runs: &[Rerun],
    extras: &Extras<'_>,
    budgets: Budgets,
    out_file: Option<&Path>,
    setting: Setting,
) -> String {
    let (operating, fit) = (extras.operating, extras.fit);
    let figs = out_file.map(|o| figures(o, runs)).unwrap_or_default();
    let mut out = settings_header(budgets, setting);
    if let Some(fit) = fit {
        out.push_str(fit);
    }
    for (k, r) in runs.iter().enumerate() {
        let t = &r.table;
        let _ = writeln!(out, "## {}: {} ({} obstacles)\n", t.name, t.maze, t.obstacles);
        for (name, s, improved) in
            [(Algorithm::Q.title(), &r.q, false), (Algorithm::Improved.title(), &r.improved, true)]
        {
            let _ = writeln!(out, "### {}\n", capitalized(name));
            grid(&mut out, t, s);
            out.push('\n');
            if let Some((file, title, _, _)) = figs.iter().find(|f| f.2 == k && f.3 == improved) {
                let file = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                let _ = writeln!(out, "![{title}]({file})\n");
            }
        }
        verdicts::times(&mut out, r);
        if let Some(o) = out_file {
            let (chart, csv) = side_files(o, &r.table);
            let name = |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let _ = writeln!(
                out,
                "![{}: time against γ, the paper's and ours]({})\n\nQ-learning's cells as CSV, from which the ratios and ρ above are computed: [{}]({})\n",
                t.name,
                name(&chart),
                name(&csv),
                name(&csv)
            );
        }
    }
    out.push_str(extras.ablation);
    out.push_str(extras.drawn);
    operational_stage(&mut out, operating, extras.operating_table);
    conclusions(&mut out, extras.readings, extras.chosen, operating);
    out
}

/// The report's title and its settings paragraphs.
fn settings_header(b: Budgets, setting: Setting) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# The paper's α × γ experiments, rerun by qmaze\n");
    let (reading, until) = setting;
    let r = reading.rewards();
    let _ = writeln!(
        out,
        "Settings: rewards `{}` (step {}, bump {}, collision {}, goal {}); stopping rule `{}` ({} episodes running); ε {}; planning {} backups a step for improved.\n",
        reading.name(),
        r.step,
        r.bump,
        r.collision,
        r.goal,
        until.name(),
        crate::metrics::CONVERGED_AFTER,
        crate::learn::params::DEFAULT_EPSILON,
        crate::learn::Improvements::default().planning
    );
    let _ = writeln!(
        out,
        "Each cell: the paper's time (MATLAB, its machine) / ours: median wall time, median episodes, environment steps and backups to convergence, the share of {} seeds that converged, the class most seeds fall in with its share of the seeds, and the paper's seconds over our median wall time. Budgets per run: {} episodes, {} steps (the paper's \"long time\" cells run to them). Rows γ, columns α, as in the paper.\n",
        b.seeds, b.max_episodes, b.max_steps
    );
    out
}

/// The paper's second stage: each learner operated in the maze it learned and in a harder one.
fn operational_stage(out: &mut String, rows: &[experiment::ExperimentRow], table: &str) {
    let _ = writeln!(out, "## The operational stage\n");
    let _ = writeln!(
        out,
        "Each learner learns in a paper maze (default parameters, seeds 1..{}), then drives its greedy policy there and in a harder world of the same size (`<maze>-dynamic`: more walls than in learning, and moving obstacles), waiting up to 2 ticks for an obstacle and then planning a detour of at most {} moves. The potential field learns nothing and heads for the free neighbour nearest the target. Rerun alone with `qmaze operate --experiment`.\n",
        rows.first().map_or(0, |r| r.runs),
        crate::operate::MAX_DETOUR
    );
    out.push_str(table);
    out.push('\n');
}

fn conclusions(
    out: &mut String,
    readings: &[verdicts::JudgedReading<'_>],
    chosen: usize,
    operating: &[experiment::ExperimentRow],
) {
    let _ = writeln!(out, "## The paper's conclusions, checked\n");
    verdicts::claims(out, readings, chosen);
    operational_conclusion(out, operating);
}

/// The paper's claim for the second stage: the learned robot copes with a harder world, and the
/// improved learner better than the plain one.
fn operational_conclusion(out: &mut String, rows: &[experiment::ExperimentRow]) {
    let dynamic: Vec<&experiment::ExperimentRow> = rows.iter().filter(|r| r.world != r.maze).collect();
    let reached = |learner: &str| {
        let of: Vec<f64> = dynamic.iter().filter(|r| r.learner == learner).map(|r| r.reached).collect();
        if of.is_empty() { 0.0 } else { of.iter().sum::<f64>() / of.len() as f64 }
    };
    let per_world: Vec<String> = dynamic
        .chunks(experiment::Contender::ALL.len())
        .map(|c| {
            let cells: Vec<String> = c.iter().map(|r| format!("{} {:.0} %", r.learner, r.reached)).collect();
            format!("{}: {}", c[0].world, cells.join(", "))
        })
        .collect();
    let (q, improved, potential) = (reached("q"), reached("improved"), reached("potential"));
    let verdict = if improved > q {
        "improved copes better than plain, as the paper says"
    } else if improved < q {
        "plain copes better than improved, against the paper"
    } else {
        "plain and improved cope alike"
    };
    let _ = writeln!(
        out,
        "- **The operational stage** (the paper: the learned robot avoids the new and moving obstacles): in the harder worlds the robot reaches the target in {q:.0} % of runs after plain Q-learning, {improved:.0} % after improved and {potential:.0} % with the potential field ({}); {verdict}.",
        per_world.join("; ")
    );
}

/// Every table rerun for both learners under `setting`.
///
/// # Errors
/// A paper maze that cannot be learned on, or a sweep that fails.
pub fn rerun(b: Budgets, setting: Setting, done: &(dyn Fn() + Sync)) -> Result<Vec<Rerun>, PaperError> {
    let mut runs = Vec::new();
    for table in super::tables() {
        let maze = paper_maze(table.maze, setting.0)?;
        let sweep_of = |algorithm| {
            let base = Params {
                algorithm,
                max_episodes: b.max_episodes,
                max_steps: b.max_steps,
                until: setting.1,
                ..Params::default()
            };
            let grid =
                sweep::Grid { alphas: &table.alphas, gammas: &table.gammas, seeds: b.seeds, jobs: b.jobs, shard: None };
            sweep::run_grid(&maze, base, &grid, done)
        };
        let (q, improved) = (sweep_of(Algorithm::Q)?, sweep_of(Algorithm::Improved)?);
        runs.push(Rerun { table, q, improved });
    }
    Ok(runs)
}

/// The report at `path`, its heatmaps, the drawn environments and paths, and each table's chart
/// and CSV beside it, each through the atomic writer.
///
/// # Errors
/// A file that cannot be written (the message names it).
pub fn write_files(path: &Path, runs: &[Rerun], chosen: &[drawn::Chosen], text: &str) -> Result<(), PaperError> {
    let write = |file: &Path, body: &str| {
        crate::files::write_atomic(file, body.as_bytes())
            .map_err(|source| PaperError::Write { path: file.to_owned(), source })
    };
    for (file, title, k, improved) in figures(path, runs) {
        let s = if improved { &runs[k].improved } else { &runs[k].q };
        write(&file, &crate::svg::sweep::heatmap(&title, s))?;
    }
    for (file, svg) in drawn::files(path, chosen) {
        write(&file, &svg)?;
    }
    for r in runs {
        let (chart, csv) = side_files(path, &r.table);
        let title = format!("{}, {}: seconds against γ, one line per α", r.table.name, r.table.maze);
        write(&chart, &crate::svg::chart::time_against_gamma(&title, &r.table, &r.q))?;
        write(&csv, &cells_csv(r))?;
    }
    write(path, text)
}

/// The mazes of the ablation (open, close, random) under the chosen reward reading.
///
/// # Errors
/// A paper maze that is not built in.
pub fn ablation_mazes(reading: crate::maze::reading::Reading) -> Result<Vec<crate::maze::Maze>, PaperError> {
    ["open", "close", "random"].iter().map(|m| paper_maze(m, reading)).collect()
}

/// The shaping weight improved Q-learning uses on each maze at γ 0.8, 0.9 and 0.99.
///
/// # Errors
/// A maze that cannot be learned on.
pub fn shaping_weights(mazes: &[crate::maze::Maze]) -> Result<Vec<(String, f64, f64)>, PaperError> {
    let mut weights = Vec::new();
    for m in mazes {
        let world = crate::world::World::new(m)?;
        let l = crate::learn::Improved::new(crate::learn::Improvements::default(), &world).map_err(|_| {
            crate::world::WorldError::OutOfMemory {
                bytes: crate::learn::Improved::bytes(crate::learn::Improvements::default(), world.states()),
            }
        })?;
        for g in [0.8, 0.9, 0.99] {
            weights.push((m.name.clone(), g, l.shaping_weight(g)));
        }
    }
    Ok(weights)
}
