//! `qmaze grade`: the autograder for an agent of the student's own.

use std::fmt::Write as _;
use std::process::ExitCode;

use clap::Args;

use qmaze::agent::{self, grade::Grade};
use qmaze::maze::presets;

/// Options of `grade`.
#[derive(Debug, Args)]
pub struct GradeArgs {
    /// The agent's command (as `python3 my_agent.py`), started by `sh -c`.
    #[arg(long, value_name = "CMD", value_parser = super::utf8_name(), required_unless_present = "class", conflicts_with = "class")]
    pub agent: Option<String>,
    /// Grade a whole class: every entry of DIR is a student (NAME.py, run by python3; an
    /// executable file; or a folder with an agent.toml holding `command = "…"`, run there).
    #[arg(long, value_name = "DIR")]
    pub class: Option<std::path::PathBuf>,
    /// With --class: also write the table as CSV here (student, a, b, c, passed, first
    /// mismatch, hint).
    #[arg(long, value_name = "FILE", requires = "class")]
    pub out: Option<std::path::PathBuf>,
    /// With --class: the table's format on the terminal.
    #[arg(long, value_enum, default_value = "table", requires = "class")]
    pub format: ClassFormat,
    /// With --class: students graded at once (0: one a core).
    #[arg(long, default_value_t = 0, requires = "class", value_parser = super::whole::<usize>(0, u64::MAX), allow_negative_numbers = true)]
    pub jobs: usize,
    /// What the agent is graded as: q, sarsa or expected-sarsa.
    #[arg(long, default_value = "q", value_parser = super::parse_check)]
    pub learner: qmaze::learn::Algorithm,
    /// The maze of part (c), learning: a maze file or a built-in maze's name.
    #[arg(long, short, default_value = presets::DEFAULT, value_parser = super::utf8_name())]
    pub maze: String,
    /// The longest wait for one answer, in seconds (0.01 to 3600).
    #[arg(long, default_value_t = 5.0, value_parser = super::parse_timeout, value_name = "SECONDS")]
    pub agent_timeout: f64,
    /// The longest a grade takes, in seconds (0.01 to 3600): an agent still answering then is
    /// stopped and the grade says so (exit 2).
    #[arg(long, default_value_t = 60.0, value_parser = super::parse_timeout, value_name = "SECONDS")]
    pub time_limit: f64,
    /// The most memory each graded agent's processes may take, each (the shell's `ulimit -d`),
    /// as 1G or 512M: an agent that asks for more gets an allocation error, its own result.
    #[arg(long, default_value = "1G", value_name = "SIZE", value_parser = qmaze::budget::parse_size)]
    pub agent_memory: u64,
    /// Print one JSON object (the parts, their scores and details) instead of the report.
    #[arg(long)]
    pub json: bool,
}

/// How `--class` prints its table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ClassFormat {
    /// Aligned columns.
    Table,
    /// A Markdown table.
    Markdown,
    /// One JSON array: each student's grade or error.
    Json,
    /// CSV: student, a, b, c, passed, first mismatch, hint.
    Csv,
}

/// The waits `args` sets: for one answer and for a whole grade.
fn limits(args: &GradeArgs) -> super::grade_class::Limits {
    super::grade_class::Limits {
        timeout: std::time::Duration::from_secs_f64(args.agent_timeout),
        time_limit: args.time_limit,
        memory: args.agent_memory,
    }
}

/// The report: a line a part with its score and mark, its details under it.
fn report(g: &Grade) -> String {
    let mut out = format!("qmaze grade: {} ({}), learning on {}\n", g.learner.title(), g.learner, g.maze);
    for (k, p) in g.parts.iter().enumerate() {
        let mark = match (p.testable, p.passed) {
            (false, _) => "not testable",
            (true, true) => "pass",
            (true, false) => "FAIL",
        };
        let _ = writeln!(out, "({}) {:<15} {:>6}  {mark}", ['a', 'b', 'c'][k.min(2)], p.name, p.score);
        for d in &p.details {
            let _ = writeln!(out, "      {d}");
        }
    }
    let untested = g.parts.iter().filter(|p| !p.testable).count();
    out.push_str(match (g.passed, untested) {
        (true, 0) => "all parts pass\n",
        (true, _) => "every part tested passes (one could not be tested: see above)\n",
        (false, _) => "not all parts pass\n",
    });
    out
}

/// Grades: exit 0 when every part passes, 1 when one fails, 2 on a protocol error.
///
/// # Errors
/// A maze that cannot be read.
pub fn run(args: &GradeArgs) -> anyhow::Result<ExitCode> {
    let (maze, _) = presets::load_usable(&args.maze)?;
    if let Some(dir) = &args.class {
        return class(args, dir, &maze);
    }
    let spec = limits(args).spec(args.agent.clone().unwrap_or_default(), args.learner);
    match agent::grade::grade(&spec, &maze) {
        Ok(g) => {
            if args.json {
                out!("{}\n", serde_json::to_string(&g)?);
            } else {
                out!("{}", report(&g));
            }
            Ok(ExitCode::from(u8::from(!g.passed)))
        }
        Err(e) => {
            eprintln!("qmaze: {e}");
            Ok(ExitCode::from(agent::AgentError::EXIT_CODE))
        }
    }
}

/// `--class DIR`: every student graded, the table printed (and written as CSV with `--out`);
/// exit 0 when every student was graded, whatever the grades (a crash or a hang is a result).
fn class(args: &GradeArgs, dir: &std::path::Path, maze: &qmaze::maze::Maze) -> anyhow::Result<ExitCode> {
    use super::grade_class as gc;
    let out = args.out.as_deref().map(|o| gc::check_out(o, dir)).transpose()?;
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let jobs = if args.jobs == 0 { cores } else { args.jobs };
    let bar = indicatif::ProgressBar::with_draw_target(None, indicatif::ProgressDrawTarget::stderr());
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} students graded, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let rows = gc::grade_all(dir, args.learner, maze, limits(args), jobs, &|done, of| {
        bar.set_length(of as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    anyhow::ensure!(
        !rows.is_empty(),
        "{} holds no student (NAME.py, an executable, or a folder with agent.toml)",
        dir.display()
    );
    match args.format {
        ClassFormat::Table => out!("{}", gc::table(&rows)),
        ClassFormat::Markdown => out!("{}", gc::markdown(&rows)),
        ClassFormat::Json => out!("{}\n", gc::json(&rows)?),
        ClassFormat::Csv => out!("{}", gc::csv(&rows)),
    }
    if let Some(out) = out {
        let existed = super::was_there(&out);
        qmaze::files::write_atomic(&out, gc::csv(&rows).as_bytes())
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", out.display()))?;
        say!("grades written to {}{}", out.display(), super::replaced(existed));
    }
    Ok(ExitCode::SUCCESS)
}
