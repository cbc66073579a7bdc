//! `qmaze paper`: the paper's Tables 1–4 rerun, as a Markdown report.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use clap::Args;

use qmaze::learn::{Algorithm, Params};
use qmaze::maze::presets;
use qmaze::operate::experiment;
use qmaze::paper::{self, Table, Time};

mod ablation;
mod drawn;
mod fitting;
mod verdicts;
use qmaze::sweep::{self, Sweep};

/// Options of `paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Write the report here (written aside, then renamed) instead of to stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Seeds per cell.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub seeds: u64,
    /// Threads (0: all cores).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// The episode budget of each run.
    #[arg(long, default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_episodes: u64,
    /// The step budget of each run (the paper's "long time" cells run to it).
    #[arg(long, default_value_t = 300_000, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_steps: u64,
    /// The reward reading, step-cost or sparse [default: the mazes' own, step-cost].
    #[arg(long)]
    pub rewards: Option<qmaze::maze::reading::Reading>,
    /// When each run stops: shortest or stable.
    #[arg(long, default_value = "shortest")]
    pub until: qmaze::learn::Until,
    /// Rerun every reward reading × stopping rule, say which fits the paper best, and write the
    /// report with that one (`--rewards` and `--until` are then chosen, not taken).
    #[arg(long, conflicts_with_all = ["rewards", "until"])]
    pub fit: bool,
}

/// Both learners' sweeps of one table.
struct Rerun {
    table: Table,
    q: Sweep,
    improved: Sweep,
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
fn figures(out: &std::path::Path, runs: &[Rerun]) -> Vec<(PathBuf, String, usize, bool)> {
    let stem = stem(out);
    let mut v = Vec::new();
    for (k, r) in runs.iter().enumerate() {
        for improved in [false, true] {
            let tag = if improved { "improved" } else { "q" };
            let name = format!("{stem}-{}-{tag}.svg", r.table.name.to_lowercase().replace(' ', ""));
            let title = format!(
                "{}, {}: {}",
                r.table.name,
                r.table.maze,
                if improved { Algorithm::Improved.title() } else { Algorithm::Q.title() }
            );
            v.push((out.with_file_name(name), title, k, improved));
        }
    }
    v
}

/// The stem of the report's file, which the files written beside it start with.
fn stem(out: &std::path::Path) -> String {
    out.file_stem().map_or_else(|| "report".to_owned(), |s| s.to_string_lossy().into_owned())
}

/// The chart and the CSV of `table` written beside a report at `out`.
fn side_files(out: &std::path::Path, table: &Table) -> (PathBuf, PathBuf) {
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

/// The report.
/// The reward reading and stopping rule of a rerun.
type Setting = (qmaze::maze::reading::Reading, qmaze::learn::Until);

/// What the report adds to the tables: the operational stage, the fit, the ablation.
struct Extras<'a> {
    operating: &'a [experiment::ExperimentRow],
    fit: Option<&'a str>,
    ablation: &'a str,
    drawn: &'a str,
    /// Every reading run, with its reruns (the chosen one's are the report's).
    readings: &'a [verdicts::JudgedReading<'a>],
    chosen: usize,
}

fn report(runs: &[Rerun], extras: &Extras<'_>, args: &PaperArgs, setting: Setting) -> String {
    let (operating, fit) = (extras.operating, extras.fit);
    let figs = args.out.as_deref().map(|o| figures(o, runs)).unwrap_or_default();
    let mut out = settings_header(args, setting);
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
        if let Some(o) = args.out.as_deref() {
            let (chart, csv) = side_files(o, &r.table);
            let name =
                |p: &std::path::Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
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
    operational_stage(&mut out, operating);
    conclusions(&mut out, extras.readings, extras.chosen, operating);
    out
}

/// The report's title and its settings paragraphs.
fn settings_header(args: &PaperArgs, setting: Setting) -> String {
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
        qmaze::metrics::CONVERGED_AFTER,
        qmaze::learn::params::DEFAULT_EPSILON,
        qmaze::learn::Improvements::default().planning
    );
    let _ = writeln!(
        out,
        "Each cell: the paper's time (MATLAB, its machine) / ours: median wall time, median episodes, environment steps and backups to convergence, the share of {} seeds that converged, the class most seeds fall in with its share of the seeds, and the paper's seconds over our median wall time. Budgets per run: {} episodes, {} steps (the paper's \"long time\" cells run to them). Rows γ, columns α, as in the paper.\n",
        args.seeds, args.max_episodes, args.max_steps
    );
    out
}

/// The paper's second stage: each learner operated in the maze it learned and in a harder one.
fn operational_stage(out: &mut String, rows: &[experiment::ExperimentRow]) {
    let _ = writeln!(out, "## The operational stage\n");
    let _ = writeln!(
        out,
        "Each learner learns in a paper maze (default parameters, seeds 1..{}), then drives its greedy policy there and in a harder world of the same size (`<maze>-dynamic`: more walls than in learning, and moving obstacles), waiting up to 2 ticks for an obstacle and then planning a detour of at most {} moves. The potential field learns nothing and heads for the free neighbour nearest the target. Rerun alone with `qmaze operate --experiment`.\n",
        rows.first().map_or(0, |r| r.runs),
        qmaze::operate::MAX_DETOUR
    );
    out.push_str(&super::operate::render(rows, super::sweep::Format::Markdown));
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
fn rerun(args: &PaperArgs, setting: Setting, done: &(dyn Fn() + Sync)) -> anyhow::Result<Vec<Rerun>> {
    let mut runs = Vec::new();
    for table in paper::tables() {
        let maze = presets::builtin(table.maze).context("a paper maze is built in")??;
        let maze = super::with_reading(maze, Some(setting.0));
        let sweep_of = |algorithm| {
            let base = Params {
                algorithm,
                max_episodes: args.max_episodes,
                max_steps: args.max_steps,
                until: setting.1,
                ..Params::default()
            };
            let grid = sweep::Grid {
                alphas: &table.alphas,
                gammas: &table.gammas,
                seeds: args.seeds,
                jobs: args.jobs,
                shard: None,
            };
            sweep::run_grid(&maze, base, &grid, done)
        };
        let (q, improved) = (sweep_of(Algorithm::Q)?, sweep_of(Algorithm::Improved)?);
        runs.push(Rerun { table, q, improved });
    }
    Ok(runs)
}

/// The report at `path`, its heatmaps, the drawn environments and paths, and each table's chart
/// and CSV beside it, each through the atomic writer.
fn write_files(path: &std::path::Path, runs: &[Rerun], chosen: &[drawn::Chosen], text: &str) -> anyhow::Result<()> {
    let write = |file: &std::path::Path, body: &str| {
        qmaze::qfile::write_atomic(file, body.as_bytes()).with_context(|| format!("cannot write {}", file.display()))
    };
    for (file, title, k, improved) in figures(path, runs) {
        let s = if improved { &runs[k].improved } else { &runs[k].q };
        write(&file, &super::svg::heatmap(&title, s))?;
    }
    for (file, svg) in drawn::files(path, chosen) {
        write(&file, &svg)?;
    }
    for r in runs {
        let (chart, csv) = side_files(path, &r.table);
        let title = format!("{}, {}: seconds against γ, one line per α", r.table.name, r.table.maze);
        write(&chart, &super::svg::chart::time_against_gamma(&title, &r.table, &r.q))?;
        write(&csv, &cells_csv(r))?;
    }
    write(path, text)
}

/// Runs every table for both learners and writes the report.
///
/// # Errors
/// A report that cannot be written.
pub fn run(args: &PaperArgs) -> anyhow::Result<ExitCode> {
    if let Some(path) = &args.out {
        qmaze::qfile::check_writable(path).with_context(|| format!("cannot write {}", path.display()))?;
    }
    let readings: Vec<Setting> = if args.fit {
        fitting::READINGS.to_vec()
    } else {
        vec![(args.rewards.unwrap_or(qmaze::maze::reading::Reading::StepCost), args.until)]
    };
    let cells: u64 = paper::tables().iter().map(|t| (t.alphas.len() * t.gammas.len()) as u64).sum();
    let bar = super::sweep::progress(
        cells * args.seeds * 2 * readings.len() as u64 + experiment::runs(args.seeds) + ablation::runs(3, args.seeds),
    );
    let mut reruns: Vec<Vec<Rerun>> = Vec::new();
    for &setting in &readings {
        reruns.push(rerun(args, setting, &|| bar.inc(1))?);
    }
    let scores: Vec<fitting::Score> = reruns.iter().map(|r| fitting::score(r)).collect();
    let k = if args.fit { fitting::best(&scores) } else { 0 };
    let fit = args.fit.then(|| fitting::section(&scores));
    let operating = experiment::run(args.seeds, args.jobs, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let mazes = ablation_mazes(readings[k].0)?;
    let base = Params {
        max_episodes: args.max_episodes,
        max_steps: args.max_steps,
        until: readings[k].1,
        ..Params::default()
    };
    let rows = ablation::run(&mazes, base, args.seeds, args.jobs, &|| bar.inc(1))?;
    let ablation = ablation::section(&rows, &shaping_weights(&mazes)?);
    let runs = &reruns[k];
    let chosen = drawn::chosen(runs, readings[k], base)?;
    let drawn_text = drawn::section(args.out.as_deref(), &chosen);
    let judged: Vec<verdicts::JudgedReading<'_>> = readings
        .iter()
        .zip(&reruns)
        .map(|(&setting, runs)| (setting, verdicts::Ctx { runs, seeds: args.seeds, until: setting.1 }))
        .collect();
    let extras = Extras {
        operating: &operating,
        fit: fit.as_deref(),
        ablation: &ablation,
        drawn: &drawn_text,
        readings: &judged,
        chosen: k,
    };
    let text = report(runs, &extras, args, readings[k]);
    match &args.out {
        None => out!("{text}"),
        Some(path) => {
            write_files(path, runs, &chosen, &text)?;
            eprintln!("report written to {}, with its heatmaps, charts and CSV beside it", path.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The mazes of the ablation (open, close, random) under the chosen reward reading.
fn ablation_mazes(reading: qmaze::maze::reading::Reading) -> anyhow::Result<Vec<qmaze::maze::Maze>> {
    ["open", "close", "random"]
        .iter()
        .map(|m| {
            presets::builtin(m)
                .context("a paper maze is built in")?
                .map(|m| super::with_reading(m, Some(reading)))
                .map_err(anyhow::Error::from)
        })
        .collect()
}

/// The shaping weight improved Q-learning uses on each maze at γ 0.8, 0.9 and 0.99.
fn shaping_weights(mazes: &[qmaze::maze::Maze]) -> anyhow::Result<Vec<(String, f64, f64)>> {
    let mut weights = Vec::new();
    for m in mazes {
        let l = qmaze::learn::Improved::new(qmaze::learn::Improvements::default(), &qmaze::world::World::new(m)?);
        for g in [0.8, 0.9, 0.99] {
            weights.push((m.name.clone(), g, l.shaping_weight(g)));
        }
    }
    Ok(weights)
}
