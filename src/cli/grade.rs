//! `qmaze grade`: the autograder for an agent of the student's own.

use std::fmt::Write as _;
use std::process::ExitCode;

use clap::Args;

use qmaze::agent::{self, AgentSpec, grade::Grade};
use qmaze::maze::presets;

/// Options of `grade`.
#[derive(Debug, Args)]
pub struct GradeArgs {
    /// The agent's command (as `python3 my_agent.py`), started by `sh -c`.
    #[arg(long, value_name = "CMD", value_parser = super::utf8_name())]
    pub agent: String,
    /// What the agent is graded as: q, sarsa or expected-sarsa.
    #[arg(long, default_value = "q", value_parser = super::parse_check)]
    pub learner: qmaze::learn::Algorithm,
    /// The maze of part (c), learning: a maze file or a built-in maze's name.
    #[arg(long, short, default_value = presets::DEFAULT, value_parser = super::utf8_name())]
    pub maze: String,
    /// The longest wait for one answer, in seconds (0.01 to 3600).
    #[arg(long, default_value_t = 5.0, value_parser = super::parse_timeout, value_name = "SECONDS")]
    pub agent_timeout: f64,
    /// Print one JSON object (the parts, their scores and details) instead of the report.
    #[arg(long)]
    pub json: bool,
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
    let spec = AgentSpec {
        command: args.agent.clone(),
        timeout: std::time::Duration::from_secs_f64(args.agent_timeout),
        check: args.learner,
    };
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
