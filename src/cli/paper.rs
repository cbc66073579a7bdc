//! `qmaze paper`: the paper's Tables 1–4 rerun, as a Markdown report.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use qmaze::learn::Params;
use qmaze::operate::experiment;
use qmaze::paper::report::{self, Budgets, Extras, Setting};
use qmaze::paper::{self, ablation, drawn, fitting, verdicts};

/// Options of `paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Write the report here (written aside, then renamed) instead of to stdout.
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub out: Option<PathBuf>,
    /// Seeds per cell.
    #[arg(long, default_value_t = 10, value_parser = super::whole::<u64>(1, 1000), allow_negative_numbers = true)]
    pub seeds: u64,
    /// Threads (0: all cores).
    #[arg(long, default_value_t = 0, value_parser = super::whole::<usize>(0, u64::MAX), allow_negative_numbers = true)]
    pub jobs: usize,
    /// The episode budget of each run.
    #[arg(long, default_value_t = 3000, value_parser = super::at_least(1), allow_negative_numbers = true)]
    pub max_episodes: u64,
    /// The step budget of each run (the paper's "long time" cells run to it).
    #[arg(long, default_value_t = 300_000, value_parser = super::at_least(1), allow_negative_numbers = true)]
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
    /// Replace the charts and tables written beside --out where files of their names are there
    /// (without it, the run is refused and they are listed).
    #[arg(long, requires = "out")]
    pub replace: bool,
}

/// Runs every table for both learners and writes the report.
///
/// # Errors
/// A report that cannot be written.
pub fn run(args: &PaperArgs) -> anyhow::Result<ExitCode> {
    // every file of the report is checked before the work, not found bad after it
    if let Some(out) = args.out.as_deref() {
        qmaze::files::check_side_files(out, &report::planned_files(out), args.replace).map_err(anyhow::Error::msg)?;
    }
    let budgets =
        Budgets { seeds: args.seeds, jobs: args.jobs, max_episodes: args.max_episodes, max_steps: args.max_steps };
    let readings: Vec<Setting> = if args.fit {
        fitting::READINGS.to_vec()
    } else {
        vec![(args.rewards.unwrap_or(qmaze::maze::reading::Reading::StepCost), args.until)]
    };
    let cells: u64 = paper::tables().iter().map(|t| (t.alphas.len() * t.gammas.len()) as u64).sum();
    let bar = super::sweep::progress(
        cells * args.seeds * 2 * readings.len() as u64 + experiment::runs(args.seeds) + ablation::runs(3, args.seeds),
    );
    let mut reruns: Vec<Vec<report::Rerun>> = Vec::new();
    for &setting in &readings {
        reruns.push(report::rerun(budgets, setting, &|| bar.inc(1))?);
    }
    let scores: Vec<fitting::Score> = reruns.iter().map(|r| fitting::score(r)).collect();
    let k = if args.fit { fitting::best(&scores) } else { 0 };
    let fit = args.fit.then(|| fitting::section(&scores));
    let operating = experiment::run(args.seeds, args.jobs, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let mazes = report::ablation_mazes(readings[k].0)?;
    let base = Params {
        max_episodes: args.max_episodes,
        max_steps: args.max_steps,
        until: readings[k].1,
        ..Params::default()
    };
    let rows = ablation::run(&mazes, base, args.seeds, args.jobs, &|| bar.inc(1))?;
    let ablation = ablation::section(&rows, &report::shaping_weights(&mazes)?);
    let runs = &reruns[k];
    let chosen = drawn::chosen(runs, readings[k], base)?;
    let drawn_text = drawn::section(args.out.as_deref(), &chosen);
    let judged: Vec<verdicts::JudgedReading<'_>> = readings
        .iter()
        .zip(&reruns)
        .map(|(&setting, runs)| (setting, verdicts::Ctx { runs, seeds: args.seeds, until: setting.1 }))
        .collect();
    let operating_table = super::operate::render(&operating, super::sweep::Format::Markdown);
    let extras = Extras {
        operating: &operating,
        operating_table: &operating_table,
        fit: fit.as_deref(),
        ablation: &ablation,
        drawn: &drawn_text,
        readings: &judged,
        chosen: k,
    };
    let text = report::report(runs, &extras, budgets, args.out.as_deref(), readings[k]);
    match &args.out {
        None => out!("{text}"),
        Some(path) => {
            let existed = super::was_there(path);
            report::write_files(path, runs, &chosen, &text)?;
            say!(
                "report written to {}{}, with its heatmaps, charts and CSV beside it",
                path.display(),
                super::replaced(existed)
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
