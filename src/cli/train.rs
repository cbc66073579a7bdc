//! `qmaze train`

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use clap::Args;

use qmaze::maze::presets;
use qmaze::metrics::Report;
use qmaze::train::Trainer;
use qmaze::{files, qfile};

use super::LearnArgs;

/// Options of `train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    #[command(flatten)]
    pub learn: LearnArgs,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// Write the learning curve to this file as CSV, one row per episode: episode, steps,
    /// return, max |ΔQ|, ε, α, γ.
    #[arg(long, visible_alias = "export", value_name = "FILE", value_parser = super::utf8_path())]
    pub curve_csv: Option<PathBuf>,
    /// Save the learned Q-table to this file (for `qmaze operate`).
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub save_q: Option<PathBuf>,
    /// Draw the learned policy as an SVG figure in this file (as `qmaze render`).
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub render: Option<PathBuf>,
    /// Draw the learning curves (steps, return, max |ΔQ| per episode, the same rows as the CSV)
    /// as an SVG figure in this file.
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub plot: Option<PathBuf>,
    /// With --render: CS188's four values a cell instead of the arrows.
    #[arg(long, requires = "render")]
    pub four_values: bool,
}

/// The exit code of a run interrupted by a signal (as a shell reports SIGINT).
const INTERRUPTED: u8 = 130;

/// Trains and reports.
///
/// # Errors
/// A bad maze or parameter, or a Q-table that cannot be saved.
pub fn run(args: &TrainArgs) -> anyhow::Result<ExitCode> {
    args.learn.one_side()?;
    let (maze, _) = presets::load_usable(&args.learn.maze)?;
    let maze = args.learn.rewarded(maze);
    let params = args.learn.params();
    params.validate()?;
    check_outputs(args)?;
    let mut trainer = Trainer::new(&maze, params, args.learn.seed)?;
    // the rows of the curves, kept for the figure when one is asked for
    let mut rows: Vec<qmaze::curve::Row> = Vec::new();
    let keep = args.plot.is_some();
    let report = match &args.curve_csv {
        None if keep => trainer.train_each(|s, p| {
            rows.push(qmaze::curve::Row::of(s, p));
            true
        }),
        None => trainer.train(),
        Some(path) => match streamed(&mut trainer, path, keep.then_some(&mut rows))? {
            Some(report) => report,
            None => return Ok(ExitCode::from(INTERRUPTED)),
        },
    };
    // an agent's whole table, asked at the end (one that keeps no table has sent none yet)
    let report = match trainer.refresh_agent() {
        Ok(()) if trainer.agent().is_some() => trainer.report(),
        Ok(()) => report,
        Err(e) => {
            eprintln!("qmaze: {e}");
            return Ok(ExitCode::from(qmaze::agent::AgentError::EXIT_CODE));
        }
    };
    let q_was_there = args.save_q.as_deref().is_some_and(super::was_there);
    if let Some(path) = &args.save_q {
        qfile::save(path, trainer.world(), trainer.q()).context("cannot save the Q-table")?;
    }
    let mut figure = String::new();
    // the figures' title: the run, its learner and rates, its length
    let p = trainer.params();
    let title = format!(
        "{} · {} · α {} γ {} ε {} · seed {} · {} episodes",
        trainer.world().maze().name,
        p.algorithm.title(),
        p.alpha,
        p.gamma,
        p.epsilon.start,
        args.learn.seed,
        report.episodes
    );
    if let Some(path) = &args.plot {
        figure.push_str(&super::render::write_svg(path, "curves", &qmaze::svg::curves::svg(&title, &rows))?);
    }
    if let Some(path) = &args.render {
        figure.push_str(&super::render::write_figure(path, &title, trainer.world(), trainer.q(), args.four_values)?);
    }
    if args.json {
        out!("{}\n", serde_json::to_string(&report)?);
    } else {
        out!("{}", readable(&report));
        if let Some(path) = &args.save_q {
            out!("Q-table saved to {}{}\n", path.display(), super::replaced(q_was_there));
        }
        out!("{figure}");
    }
    Ok(ExitCode::SUCCESS)
}

/// The output files, checked before the training rather than found bad after it: each a file of
/// its own, none the maze read, each writable.
fn check_outputs(args: &TrainArgs) -> anyhow::Result<()> {
    let maze_file = std::path::Path::new(&args.learn.maze);
    let mut files: Vec<(&str, &std::path::Path)> = Vec::new();
    if maze_file.is_file() {
        files.push(("--maze", maze_file));
    }
    let inputs = files.len();
    for (flag, path) in [
        ("--curve-csv", &args.curve_csv),
        ("--save-q", &args.save_q),
        ("--render", &args.render),
        ("--plot", &args.plot),
    ] {
        if let Some(p) = path {
            files.push((flag, p));
        }
    }
    files::check_distinct(&files, inputs).map_err(anyhow::Error::msg)?;
    if let Some(path) = &args.save_q {
        files::check_writable(path).with_context(|| format!("cannot save the Q-table to {}", path.display()))?;
    }
    for path in [&args.curve_csv, &args.render, &args.plot].into_iter().flatten() {
        files::check_writable(path).with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// The signals that interrupt a headless run: Ctrl-C, SIGTERM and, where there is one (Unix),
/// SIGHUP.
#[cfg(unix)]
const INTERRUPTING: [std::ffi::c_int; 3] =
    [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM, signal_hook::consts::SIGHUP];
#[cfg(not(unix))]
const INTERRUPTING: [std::ffi::c_int; 2] = [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM];

/// Trains with the curves streamed to `path` as the episodes run, into a file aside renamed at
/// the end (each row kept in `rows` too, when given); an interrupt (Ctrl-C, SIGTERM, SIGHUP)
/// stops it there, removes the file aside and gives `None`.
fn streamed(
    trainer: &mut Trainer,
    path: &std::path::Path,
    mut rows: Option<&mut Vec<qmaze::curve::Row>>,
) -> anyhow::Result<Option<qmaze::metrics::Report>> {
    let interrupted = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for sig in INTERRUPTING {
        signal_hook::flag::register(sig, std::sync::Arc::clone(&interrupted))?;
    }
    let mut report = None;
    let result = files::write_atomic_with(path, |f| {
        qmaze::curve::write_header(f)?;
        let mut written = Ok(());
        report = Some(trainer.train_each(|s, p| {
            if interrupted.load(std::sync::atomic::Ordering::Relaxed) {
                written = Err(std::io::Error::from(std::io::ErrorKind::Interrupted));
            } else if written.is_ok() {
                let row = qmaze::curve::Row::of(s, p);
                written = qmaze::curve::write_row(f, &row);
                if let Some(rows) = rows.as_mut() {
                    rows.push(row);
                }
            }
            written.is_ok()
        }));
        written
    });
    if interrupted.load(std::sync::atomic::Ordering::Relaxed) {
        say!("interrupted: {} was not written", path.display());
        return Ok(None);
    }
    result.with_context(|| format!("cannot write {}", path.display()))?;
    Ok(Some(report.unwrap_or_else(|| trainer.report())))
}

fn opt(v: Option<usize>) -> String {
    v.map_or_else(|| "-".to_owned(), |v| v.to_string())
}

/// The summary printed without `--json`.
#[must_use]
pub fn readable(r: &Report) -> String {
    use std::fmt::Write as _;
    let verdict = if r.converged {
        format!("converged after {}", qmaze::live::count(r.episodes, "episode"))
    } else if r.stable {
        format!(
            "stable after {} (the catch it settled on is not the shortest)",
            qmaze::live::count(r.episodes, "episode")
        )
    } else {
        format!("did not converge in {}", qmaze::live::count(r.episodes, "episode"))
    };
    let mut out = format!(
        "{} on {}: {verdict}\n  α {} γ {} ε {} (decay {}), seed {}\n  steps {}, backups {}, {:.3} ms\n  greedy path {} moves, {} turns; shortest {} moves, fewest turns {}\n  smoothness: {}\n  Q-table: {} states, {} bytes\n",
        r.algorithm,
        r.maze,
        r.alpha,
        r.gamma,
        r.epsilon,
        r.epsilon_decay,
        r.seed,
        r.steps,
        r.backups,
        r.wall_ms,
        opt(r.path_length),
        opt(r.turns),
        opt(r.shortest_length),
        opt(r.fewest_turns),
        r.smoothness,
        r.states,
        r.q_bytes,
    );
    if let Some(rule) = &r.improved {
        let _ = writeln!(out, "  improved: {rule}");
    }
    if r.cut_off_episodes > 0 {
        let _ = writeln!(
            out,
            "  cut off at the step cap ({} steps): {}",
            qmaze::live::grouped(r.step_cap),
            qmaze::live::count(r.cut_off_episodes, "episode")
        );
    }
    out
}
