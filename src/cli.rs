//! The command line: the app (`tui`, `edit`) and the headless commands, `check`, `train`,
//! `operate`, `paper`, `textbook`, `grade`, `sweep`, `generate`, `solve`, `render`, `replay` and
//! `mazes`, a module each.

/// Writes to standard output as `print!` does; a reader that has gone (`qmaze … | head`) ends
/// the command quietly ([`ClosedOutput`]) instead of panicking.
macro_rules! out {
    ($($t:tt)*) => {
        $crate::cli::write_out(format_args!($($t)*))?
    };
}

/// Writes a line to standard error as `eprintln!` does, but a standard error that cannot be
/// written (a full disk, a closed pipe) loses the line instead of panicking: the command's
/// results, on standard output or in files, are written all the same.
macro_rules! say {
    ($($t:tt)*) => {
        $crate::cli::write_err(format_args!($($t)*))
    };
}

pub mod check;
pub mod edit;
pub mod generate;
pub mod grade;
pub mod grade_class;
pub mod operate;
pub mod paper;
pub mod render;
pub mod replay;
pub mod solve;
pub mod sweep;
pub mod textbook;
pub mod train;
pub mod tui;

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use qmaze::learn::params::{self, check_alpha, check_unit};
use qmaze::learn::{Algorithm, Epsilon, Improvements, Params, PlanningOrder, Shaping, Until};
use qmaze::maze::presets;
use qmaze::maze::reading::Reading;

/// Q-learning for robot path planning, taught in the terminal.
#[derive(Debug, Parser)]
#[command(name = "qmaze", version, about, long_about = None, args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// Without a command: the live training screen, with these options.
    #[command(flatten)]
    pub tui: tui::TuiArgs,
    /// What to do.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The most memory a run may take (Q-tables, learners' models, recordings), as 4G or 512M;
    /// what would need more is refused before it starts [default: half the machine's memory,
    /// at most 8G].
    #[arg(long, global = true, value_name = "SIZE", value_parser = qmaze::budget::parse_size)]
    pub memory_limit: Option<u64>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the live training screen (what `qmaze` alone does, on the `open` maze).
    Tui(tui::TuiArgs),
    /// Edit a maze file in the terminal (a new maze when FILE does not exist).
    Edit(edit::EditArgs),
    /// Check maze files: valid with a summary, or the error with its line and column.
    Check(check::CheckArgs),
    /// Run the learning stage headless and report.
    Train(train::TrainArgs),
    /// Run the operational stage with a saved Q-table.
    Operate(operate::OperateArgs),
    /// Rerun the paper's Tables 1–4 (plain and improved) and write a Markdown report.
    Paper(paper::PaperArgs),
    /// Rerun the textbooks' figures (Sutton and Barto 6.3, 6.4, 8.2; Russell and Norvig 17.3),
    /// each number beside the book's, as a Markdown report.
    Textbook(textbook::TextbookArgs),
    /// Grade an agent of your own (--agent CMD) as CS188's autograder does: its update on a
    /// script of transitions, its ε-greedy choice, its learning.
    Grade(grade::GradeArgs),
    /// Run an α × γ sweep over seeds, in parallel, and print the table.
    Sweep(sweep::SweepArgs),
    /// Make a maze (random obstacles or a perfect maze) and print it as TOML.
    Generate(generate::GenerateArgs),
    /// Value iteration on the maze's model: V*, the optimal policy, the sweeps it took.
    Solve(solve::SolveArgs),
    /// A learned policy as an SVG figure: the heatmap with its colour bar, the arrows, the path.
    Render(render::RenderArgs),
    /// An episode of a run as a recording, a frame a step: asciicast (.cast) or animated SVG.
    Replay(replay::ReplayArgs),
    /// List the built-in mazes.
    Mazes,
}

/// The options of a learning run, shared by every command that learns.
#[derive(Debug, Clone, Args)]
pub struct LearnArgs {
    /// A maze file, or a built-in maze's name (see `qmaze mazes`).
    #[arg(long, short, default_value = presets::DEFAULT, value_parser = utf8_name())]
    pub maze: String,
    /// The learner: q, improved, sarsa, expected-sarsa, double-q, q-lambda, sarsa-lambda or dyna-q
    /// (agent: a program of your own, given by --agent CMD).
    #[arg(long, default_value = "q")]
    pub algorithm: Algorithm,
    /// Learning rate α, in (0, 1] (`tui --compare`: one value per side, as 0.3,0.5).
    #[arg(long, default_value_t = Sides(params::DEFAULT_ALPHA, None), value_parser = parse_alpha, allow_negative_numbers = true)]
    pub alpha: Sides,
    /// Discount γ, in [0, 1] (`tui --compare`: one per side).
    #[arg(long, default_value_t = Sides(params::DEFAULT_GAMMA, None), value_parser = parse_gamma, allow_negative_numbers = true)]
    pub gamma: Sides,
    /// Exploration rate ε, in [0, 1], of the first episode when it decays (`tui --compare`: one per side).
    #[arg(long, default_value_t = Sides(params::DEFAULT_EPSILON, None), value_parser = parse_epsilon_sides, allow_negative_numbers = true)]
    pub epsilon: Sides,
    /// ε's factor per episode, in [0, 1]; 1 keeps ε fixed.
    #[arg(long, default_value_t = 1.0, value_parser = parse_decay, allow_negative_numbers = true)]
    pub epsilon_decay: f64,
    /// The floor of a decaying ε, in [0, 1].
    #[arg(long, default_value_t = 0.0, value_parser = parse_epsilon, allow_negative_numbers = true)]
    pub epsilon_min: f64,
    /// The seed: the same seed and inputs give the same episodes.
    #[arg(long, default_value_t = 1, value_parser = parse_seed, allow_negative_numbers = true)]
    pub seed: u64,
    /// The episode budget of the learning stage.
    #[arg(long, default_value_t = params::DEFAULT_MAX_EPISODES, value_parser = at_least(1), allow_negative_numbers = true)]
    pub max_episodes: u64,
    /// The step budget of the learning stage (it stops at whichever budget runs out first).
    #[arg(long, default_value_t = params::DEFAULT_MAX_STEPS, value_parser = at_least(1), allow_negative_numbers = true)]
    pub max_steps: u64,
    /// Steps before an episode is cut off [default: 200 × states, at least 10 000].
    #[arg(long, value_parser = at_least(1), allow_negative_numbers = true)]
    pub step_cap: Option<u64>,
    /// Improved: the dynamic reward, off, potential or radius.
    #[arg(long, default_value = "potential")]
    pub shaping: Shaping,
    /// Improved and dyna-q: planning updates from memory per real step, 0 to 1000 (0 turns memory
    /// off).
    #[arg(long, default_value_t = Improvements::default().planning, value_parser = whole::<u32>(0, 1000), allow_negative_numbers = true)]
    pub planning: u32,
    /// Improved: the order of the planning updates, random (Dyna-Q) or priority (prioritized
    /// sweeping: the largest |TD error| first).
    #[arg(long, default_value = "random")]
    pub planning_order: PlanningOrder,
    /// Improved, priority order: queue a pair only when its |TD error| is above this, in [0, 1000].
    #[arg(long, default_value_t = params::DEFAULT_PLANNING_THRESHOLD, value_parser = parse_threshold, allow_negative_numbers = true)]
    pub planning_threshold: f64,
    /// Improved: keep α′ = α and γ′ = γ (no adaptive rates).
    #[arg(long)]
    pub no_adaptive: bool,
    /// The reward reading: step-cost (−1 a step, −1 a bump, +100 at the target) or sparse
    /// (0 a step, −1 a bump, +100 at the target) [default: the maze file's rewards].
    #[arg(long)]
    pub rewards: Option<Reading>,
    /// When learning stops: shortest (the greedy path is a shortest path) or stable (the greedy
    /// path reaches the target and stays the same, whatever its length).
    #[arg(long, default_value = "shortest")]
    pub until: Until,
    /// Episodes running the stopping rule must hold, 1 to 10 000.
    #[arg(long, default_value_t = qmaze::metrics::CONVERGED_AFTER, value_parser = whole::<u32>(1, 10_000), allow_negative_numbers = true)]
    pub stable_episodes: u32,
    /// Noisy moves: the chance, in [0, 1], that a move goes to a perpendicular cell instead
    /// [default: the maze file's slip, 0 without one].
    #[arg(long, value_parser = parse_slip, allow_negative_numbers = true)]
    pub slip: Option<f64>,
    /// q-lambda and sarsa-lambda: the traces' decay λ, in [0, 1].
    #[arg(long, default_value_t = params::DEFAULT_LAMBDA, value_parser = parse_lambda)]
    pub lambda: f64,
    /// A learner of your own: a command qmaze starts and talks to in JSON Lines (as
    /// `python3 examples/agents/q_learning.py`; see lessons/homework-q-learning.md); the
    /// learner is then `agent`.
    #[arg(long, value_name = "CMD", value_parser = utf8_name())]
    pub agent: Option<String>,
    /// The longest wait for one of the agent's answers, in seconds (0.01 to 3600).
    #[arg(long, default_value_t = 5.0, value_parser = parse_timeout, value_name = "SECONDS")]
    pub agent_timeout: f64,
    /// What the agent's updates are set beside on screen: qmaze's own q, sarsa or
    /// expected-sarsa (for sarsa, the next move is asked before each update and sent with it).
    #[arg(long, default_value = "q", value_parser = parse_check)]
    pub check_against: Algorithm,
}

/// A timeout in seconds, 0.01 to 3600.
pub(crate) fn parse_timeout(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (0.01..=3600.0).contains(&v) { Ok(v) } else { Err(format!("{v} is outside 0.01 to 3600 seconds")) }
}

/// A learner an agent can be checked against: q, sarsa or expected-sarsa.
pub(crate) fn parse_check(s: &str) -> Result<Algorithm, String> {
    let a: Algorithm = s.parse().map_err(|e| format!("{e}"))?;
    if qmaze::agent::CHECKS.contains(&a) {
        Ok(a)
    } else {
        Err(format!("{s}: an agent is checked against q, sarsa or expected-sarsa"))
    }
}

impl LearnArgs {
    /// Refuses a second value of α, γ or ε where there is one run.
    ///
    /// # Errors
    /// A rate given twice.
    pub fn one_side(&self) -> anyhow::Result<()> {
        for (name, v) in [("alpha", self.alpha), ("gamma", self.gamma), ("epsilon", self.epsilon)] {
            if v.1.is_some() {
                anyhow::bail!("--{name} {v}: two values are for the two sides of `qmaze tui --compare`");
            }
        }
        Ok(())
    }
}

/// A value, or one for each side of a comparison (`0.3,0.5`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sides(pub f64, pub Option<f64>);

impl Sides {
    /// The value of side 0 or 1.
    #[must_use]
    pub fn side(self, i: usize) -> f64 {
        if i == 0 { self.0 } else { self.1.unwrap_or(self.0) }
    }
}

impl std::fmt::Display for Sides {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.1 {
            None => write!(f, "{}", self.0),
            Some(b) => write!(f, "{},{b}", self.0),
        }
    }
}

/// One value checked by `check`, or two separated by a comma.
fn sides(s: &str, check: impl Fn(f64) -> Result<f64, String>) -> Result<Sides, String> {
    match s.split_once(',') {
        None => Ok(Sides(check(number(s)?)?, None)),
        Some((a, b)) => Ok(Sides(check(number(a)?)?, Some(check(number(b)?)?))),
    }
}

impl LearnArgs {
    /// The parameters these options set.
    #[must_use]
    pub fn params(&self) -> Params {
        self.params_of(0)
    }

    /// The parameters of side 0 or 1 of a comparison.
    #[must_use]
    pub fn params_of(&self, side: usize) -> Params {
        let agent = self.agent.as_ref().map(|command| {
            qmaze::agent::register(qmaze::agent::AgentSpec {
                command: command.clone(),
                timeout: std::time::Duration::from_secs_f64(self.agent_timeout),
                check: self.check_against,
                deadline: None,
                memory: None,
            })
        });
        Params {
            algorithm: if agent.is_some() { Algorithm::Agent } else { self.algorithm },
            agent,
            alpha: self.alpha.side(side),
            gamma: self.gamma.side(side),
            epsilon: Epsilon { start: self.epsilon.side(side), decay: self.epsilon_decay, min: self.epsilon_min },
            max_episodes: self.max_episodes,
            max_steps: self.max_steps,
            step_cap: self.step_cap,
            improved: Improvements {
                shaping: self.shaping,
                planning: self.planning,
                adaptive: !self.no_adaptive,
                planning_order: self.planning_order,
                planning_threshold: self.planning_threshold,
                ..Improvements::default()
            },
            until: self.until,
            stable_episodes: self.stable_episodes,
            lambda: self.lambda,
        }
    }

    /// `maze` with the rewards of `--rewards` and the slip of `--slip`, if given.
    #[must_use]
    pub fn rewarded(&self, maze: qmaze::maze::Maze) -> qmaze::maze::Maze {
        with_slip(with_reading(maze, self.rewards), self.slip)
    }
}

/// `maze` with moves slipping by `slip`, if given.
#[must_use]
pub fn with_slip(mut maze: qmaze::maze::Maze, slip: Option<f64>) -> qmaze::maze::Maze {
    if let Some(s) = slip {
        maze.slip = s;
    }
    maze
}

/// A file name or a built-in maze's name: any text, refused with one message when it is not
/// UTF-8 (every command takes and prints names as text, so a name that is not cannot be shown
/// or reopened the same way).
pub(crate) fn utf8_name() -> impl clap::builder::TypedValueParser<Value = String> {
    use clap::builder::TypedValueParser as _;
    clap::builder::OsStringValueParser::new().try_map(|name| {
        name.into_string().map_err(|name| format!("{}: file names must be UTF-8 text", name.to_string_lossy()))
    })
}

/// A file's path, refused as [`utf8_name`] refuses a name.
pub(crate) fn utf8_path() -> impl clap::builder::TypedValueParser<Value = std::path::PathBuf> {
    use clap::builder::TypedValueParser as _;
    utf8_name().map(std::path::PathBuf::from)
}

/// A seed: a whole number from 0 to 2⁶⁴ − 1 (a negative one gets this range, not clap's
/// "unexpected argument").
pub(crate) fn parse_seed(s: &str) -> Result<u64, String> {
    s.trim()
        .parse()
        .map_err(|_| format!("{:?}: the seed is a whole number from 0 to {}", qmaze::shown::text(s), u64::MAX))
}

/// A whole number of at least `lo` (`--max-episodes`): a negative number, a fraction or one
/// past the type are refused with the range, not the argument parser's generic message.
pub(crate) fn at_least(lo: u64) -> impl Fn(&str) -> Result<u64, String> + Clone + Send + Sync + 'static {
    whole::<u64>(lo, u64::MAX)
}

/// A whole number from `lo` to `hi` (`--seeds`), refused as [`at_least`] does with its range.
pub(crate) fn whole<T: TryFrom<u64> + Clone + Send + Sync + 'static>(
    lo: u64,
    hi: u64,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static {
    move |s: &str| {
        s.trim()
            .parse::<u64>()
            .ok()
            .filter(|n| (lo..=hi).contains(n))
            .and_then(|n| T::try_from(n).ok())
            .ok_or_else(|| format!("a whole number from {lo} to {hi} is wanted, got {}", qmaze::shown::text(s)))
    }
}

pub(crate) fn parse_slip(s: &str) -> Result<f64, String> {
    check_unit("slip", number(s)?).map_err(|e| e.0)
}

/// `maze` with the rewards of `reading`, if any.
#[must_use]
pub fn with_reading(mut maze: qmaze::maze::Maze, reading: Option<Reading>) -> qmaze::maze::Maze {
    if let Some(r) = reading {
        maze.rewards = r.rewards();
    }
    maze
}

fn parse_lambda(s: &str) -> Result<f64, String> {
    check_unit("lambda", number(s)?).map_err(|e| e.0)
}

fn parse_threshold(s: &str) -> Result<f64, String> {
    params::check_threshold(number(s)?).map_err(|e| e.0)
}

pub(crate) fn number(s: &str) -> Result<f64, String> {
    s.trim().parse::<f64>().map_err(|_| format!("{:?} is not a number", qmaze::shown::text(s)))
}

pub(crate) fn parse_alpha_one(s: &str) -> Result<f64, String> {
    check_alpha(number(s)?).map_err(|e| e.0)
}

pub(crate) fn parse_gamma_one(s: &str) -> Result<f64, String> {
    check_unit("gamma", number(s)?).map_err(|e| e.0)
}

fn parse_alpha(s: &str) -> Result<Sides, String> {
    sides(s, |v| check_alpha(v).map_err(|e| e.0))
}

fn parse_gamma(s: &str) -> Result<Sides, String> {
    sides(s, |v| check_unit("gamma", v).map_err(|e| e.0))
}

fn parse_epsilon_sides(s: &str) -> Result<Sides, String> {
    sides(s, parse_epsilon_value)
}

fn parse_epsilon_value(v: f64) -> Result<f64, String> {
    check_unit("epsilon", v).map_err(|e| e.0)
}

pub(crate) fn parse_epsilon(s: &str) -> Result<f64, String> {
    check_unit("epsilon", number(s)?).map_err(|e| e.0)
}

fn parse_decay(s: &str) -> Result<f64, String> {
    check_unit("epsilon decay", number(s)?).map_err(|e| e.0)
}

/// Standard output was closed by its reader.
#[derive(Debug, thiserror::Error)]
#[error("standard output was closed")]
pub struct ClosedOutput;

/// Writes to standard output and flushes it.
///
/// # Errors
/// [`ClosedOutput`] when the reader has gone; any other failure to write.
pub fn write_out(args: std::fmt::Arguments<'_>) -> anyhow::Result<()> {
    use std::io::Write as _;
    if stdout_closed_at_start() {
        anyhow::bail!("cannot write to standard output: it was closed (the results are not shown)");
    }
    let mut o = std::io::stdout().lock();
    o.write_fmt(args).and_then(|()| o.flush()).map_err(|e| {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            anyhow::Error::new(ClosedOutput)
        } else {
            anyhow::Error::new(e).context("cannot write to standard output")
        }
    })
}

/// Whether standard output was closed when qmaze started (`qmaze train --json >&-`): the Rust
/// runtime then opens `/dev/null` on it, read and write, and every write would be lost without
/// an error; a shell's `> /dev/null` opens it write-only. Linux only (read from `/proc`).
fn stdout_closed_at_start() -> bool {
    static CLOSED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *CLOSED.get_or_init(|| {
        if !cfg!(target_os = "linux") {
            return false;
        }
        let null = std::fs::read_link("/proc/self/fd/1").is_ok_and(|p| p == std::path::Path::new("/dev/null"));
        let read_write = std::fs::read_to_string("/proc/self/fdinfo/1").is_ok_and(|info| {
            info.lines()
                .find_map(|l| l.strip_prefix("flags:"))
                .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
                .is_some_and(|flags| flags & 0o3 == 0o2)
        });
        null && read_write
    })
}

/// A line on standard error; see [`say!`]. Never panics.
pub fn write_err(args: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    let mut e = std::io::stderr().lock();
    let _ = e.write_fmt(args).and_then(|()| e.write_all(b"\n"));
}

/// What a command says after writing a file the user named: ` (it replaced the file that was
/// there)` when `path` was there before (looked at with [`was_there`] before writing), else
/// nothing: one wording in every command.
#[must_use]
pub const fn replaced(was_there: bool) -> &'static str {
    if was_there { " (it replaced the file that was there)" } else { "" }
}

/// Whether something is at `path` (a file, a link), before a command writes there.
#[must_use]
pub fn was_there(path: &std::path::Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

/// The exit code of a command whose output was closed (as a shell reports SIGPIPE).
pub const CLOSED_OUTPUT: u8 = 141;

/// Exit code of bad input: a maze, a parameter, a file.
pub const BAD_INPUT: u8 = 2;

/// Parses the command line and runs it. `--help` and `--version` are written as any output is:
/// to a closed or full standard output they say so and exit 2 (141 when the reader has gone);
/// a usage error is clap's message and exit 2.
#[must_use]
pub fn main() -> ExitCode {
    match Cli::try_parse() {
        Ok(cli) => run(cli),
        Err(e) if e.use_stderr() => {
            // clap repeats the value given: a 309-digit one is cut
            write_err(format_args!("{}", long_runs_cut(e.render().to_string().trim_end())));
            ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(BAD_INPUT))
        }
        Err(e) => match write_out(format_args!("{}", e.render())) {
            Ok(()) => ExitCode::SUCCESS,
            Err(w) if w.is::<ClosedOutput>() => ExitCode::from(CLOSED_OUTPUT),
            Err(w) => {
                say!("cannot write the help: {w:#}");
                ExitCode::from(BAD_INPUT)
            }
        },
    }
}

/// `text` with every run of more than [`qmaze::shown::MAX_CHARS`] digits cut to that many and
/// `…` (a 309-digit number given is not repeated whole).
fn long_runs_cut(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut run = 0;
    for c in text.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        if run == qmaze::shown::MAX_CHARS + 1 {
            out.push('…');
        }
        if run <= qmaze::shown::MAX_CHARS {
            out.push(c);
        }
    }
    out
}

/// Runs a parsed command line.
#[must_use]
pub fn run(cli: Cli) -> ExitCode {
    if let Some(bytes) = cli.memory_limit {
        qmaze::budget::set_limit(bytes);
    }
    let result = match cli.command {
        None => tui::run(&cli.tui),
        Some(Command::Tui(a)) => tui::run(&a),
        Some(Command::Check(a)) => check::run(&a),
        Some(Command::Edit(a)) => edit::run(&a),
        Some(Command::Train(a)) => train::run(&a),
        Some(Command::Operate(a)) => operate::run(&a),
        Some(Command::Generate(a)) => generate::run(&a),
        Some(Command::Solve(a)) => solve::run(&a),
        Some(Command::Render(a)) => render::run(&a),
        Some(Command::Replay(a)) => replay::run(&a),
        Some(Command::Sweep(a)) => sweep::run(&a),
        Some(Command::Paper(a)) => paper::run(&a),
        Some(Command::Textbook(a)) => textbook::run(&a),
        Some(Command::Grade(a)) => grade::run(&a),
        Some(Command::Mazes) => {
            for (name, _) in presets::BUILTIN {
                let maze = presets::builtin(name).and_then(Result::ok);
                if let Err(e) =
                    write_out(format_args!("{name:18} {}\n", maze.map(|m| m.description).unwrap_or_default()))
                {
                    if e.is::<ClosedOutput>() {
                        return ExitCode::from(CLOSED_OUTPUT);
                    }
                    say!("cannot write the list: {e:#}");
                    return ExitCode::from(BAD_INPUT);
                }
            }
            Ok(ExitCode::SUCCESS)
        }
    };
    result.unwrap_or_else(|e| {
        if e.is::<ClosedOutput>() {
            return ExitCode::from(CLOSED_OUTPUT);
        }
        // with its causes: `cannot save the Q-table: run.q: Permission denied`
        say!("{e:#}");
        #[cfg(feature = "tui")]
        if matches!(e.downcast_ref::<qmaze::tui::AppError>(), Some(qmaze::tui::AppError::Worker(_))) {
            return ExitCode::FAILURE;
        }
        ExitCode::from(BAD_INPUT)
    })
}
