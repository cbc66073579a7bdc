//! `qmaze operate`

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use qmaze::learn::{Algorithm, Params, QTable};
use qmaze::maze::presets;
use qmaze::operate::{self, Driver, experiment};
use qmaze::train::Trainer;
use qmaze::world::World;

use super::sweep::Format;

/// The baselines beside the learned policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BaselineArg {
    /// Greedy to the target: the free neighbour nearest it; stuck in local minima.
    Potential,
}

/// Options of `operate`.
#[derive(Debug, Args)]
pub struct OperateArgs {
    /// A maze file or built-in name: the one learned on (and operated in, without --operate-in).
    #[arg(long, short, default_value = presets::DEFAULT, value_parser = super::utf8_name())]
    pub maze: String,
    /// Operate in this world instead: a harder maze of the same size and target cells.
    #[arg(long, value_name = "MAZE", value_parser = super::utf8_name())]
    pub operate_in: Option<String>,
    /// The Q-table saved by `qmaze train --save-q`; without it, qmaze learns on --maze first
    /// (with --algorithm, --gamma and --seed).
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub q: Option<PathBuf>,
    /// The learner when there is no --q: q, improved or sarsa.
    #[arg(long, default_value = "q")]
    pub algorithm: Algorithm,
    /// Who drives: learned (the table's greedy policy), astar (A* on the map learned on,
    /// searched again every tick), dstar-lite (D* Lite, its plan repaired where a sensed cell
    /// changed) or potential (a potential field, escaping local minima by a random walk).
    #[arg(long, default_value = "learned", conflicts_with = "baseline")]
    pub driver: Driver,
    /// The older spelling of --driver potential.
    #[arg(long, value_enum)]
    pub baseline: Option<BaselineArg>,
    /// The potential field stays in a local minimum instead of escaping it.
    #[arg(long)]
    pub no_escape: bool,
    /// Seed of the moving parts' randomness (and of learning, without --q).
    #[arg(long, default_value_t = 1, value_parser = super::parse_seed, allow_negative_numbers = true)]
    pub seed: u64,
    /// Ticks before giving up [default: 4 × cells, at least 100].
    #[arg(long, value_parser = super::at_least(1), allow_negative_numbers = true)]
    pub max_steps: Option<u64>,
    /// Without --q: the episode budget of the learning first (as `train --max-episodes`).
    #[arg(long, default_value_t = qmaze::learn::params::DEFAULT_MAX_EPISODES, value_parser = super::at_least(1), allow_negative_numbers = true)]
    pub max_episodes: u64,
    /// Without --q: the step budget of the learning first (as `train --max-steps`; this
    /// command's --max-steps bounds the operation's ticks).
    #[arg(long, default_value_t = qmaze::learn::params::DEFAULT_MAX_STEPS, value_parser = super::at_least(1), allow_negative_numbers = true)]
    pub learn_steps: u64,
    /// Ticks to wait for a moving obstacle before taking the next-best move.
    #[arg(long, default_value_t = 2, value_parser = super::whole::<u32>(0, 1_000_000), allow_negative_numbers = true)]
    pub patience: u32,
    /// Keep learning online with this α (γ from --gamma).
    #[arg(long, value_parser = super::parse_alpha_one)]
    pub learn_alpha: Option<f64>,
    /// γ of learning (without --q) and of online learning.
    #[arg(long, default_value_t = qmaze::learn::params::DEFAULT_GAMMA, value_parser = super::parse_gamma_one)]
    pub gamma: f64,
    /// Noisy moves, learning and operating: the chance, in [0, 1], that a move goes to a
    /// perpendicular cell instead [default: the maze file's slip].
    #[arg(long, value_parser = super::parse_slip, allow_negative_numbers = true)]
    pub slip: Option<f64>,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// The experiment instead of one run: the paper's open, close and random mazes, each
    /// operated in itself and in its harder variant, by q, improved and the potential field.
    #[arg(long)]
    pub experiment: bool,
    /// Seeds of the experiment (1 to N): one learning and one run each.
    #[arg(long, default_value_t = 10, value_parser = super::whole::<u64>(1, 1000), allow_negative_numbers = true)]
    pub seeds: u64,
    /// Threads of the experiment (0: all cores). The results do not depend on it.
    #[arg(long, default_value_t = 0, value_parser = super::whole::<usize>(0, u64::MAX), allow_negative_numbers = true)]
    pub jobs: usize,
    /// Output format of the experiment.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// Runs the operational stage once, or the experiment, and reports.
///
/// # Errors
/// A bad maze or Q-table file, or worlds that do not fit each other.
pub fn run(args: &OperateArgs) -> anyhow::Result<ExitCode> {
    if args.experiment {
        let bar = super::sweep::progress(experiment::runs(args.seeds));
        let rows = experiment::run(args.seeds, args.jobs, &|| bar.inc(1))?;
        bar.finish_and_clear();
        out!("{}", render(&rows, args.format));
        return Ok(ExitCode::SUCCESS);
    }
    let (maze, _) = presets::load_usable(&args.maze)?;
    let maze = super::with_slip(maze, args.slip);
    let learned = World::new(&maze)?;
    let world = match &args.operate_in {
        None => World::operational(&maze)?,
        Some(spec) => operate_in(spec, &learned, args.slip)?.1,
    };
    // refused before any learning, not after it
    if let Some(n) = args.max_steps.filter(|&n| n > world.most_steps()) {
        anyhow::bail!(
            "--max-steps {n} is more than a run here can need: at most {} (1 000 a state, at least 1 000 000)",
            world.most_steps()
        );
    }
    let driver = if args.baseline.is_some() { Driver::Potential } else { args.driver };
    let mut q = match (&args.q, driver) {
        (_, d) if d != Driver::Learned => QTable::new(world.states()),
        (Some(path), _) => qmaze::qfile::load(path, &learned)?,
        (None, _) => learn_first(args, &maze)?,
    };
    let opts = operate::Options {
        max_steps: args.max_steps,
        patience: args.patience,
        learn: args.learn_alpha.map(|a| (a, args.gamma)),
        driver,
        escape: !args.no_escape,
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(args.seed);
    // a planner is given the map learned on, and senses what differs
    let run = operate::run_given(&world, &maze, &mut q, &opts, &mut rng);
    if args.json {
        out!("{}\n", serde_json::to_string(&run)?);
    } else {
        print_run(&run, &maze.name)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The table learned on `maze` before the run (no --q), within --max-episodes and
/// --learn-steps, its episodes shown on a terminal's standard error; a budget that ran out
/// before the stopping rule is said.
fn learn_first(args: &OperateArgs, maze: &qmaze::maze::Maze) -> anyhow::Result<QTable> {
    let params = Params {
        algorithm: args.algorithm,
        gamma: args.gamma,
        max_episodes: args.max_episodes,
        max_steps: args.learn_steps,
        ..Params::default()
    };
    let mut t = Trainer::new(maze, params, args.seed)?;
    let bar =
        indicatif::ProgressBar::with_draw_target(Some(args.max_episodes), indicatif::ProgressDrawTarget::stderr());
    bar.set_style(
        indicatif::ProgressStyle::with_template("learning first: {bar:40} episode {pos}/{len}, {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let r = t.train_each(|stats, _| {
        bar.inc(1);
        bar.set_message(format!("the last {} steps", stats.steps));
        true
    });
    bar.finish_and_clear();
    if !r.converged {
        say!(
            "learning first stopped at its budget before the stopping rule: {} episodes, {} steps (--max-episodes {}, --learn-steps {})",
            r.episodes,
            r.steps,
            args.max_episodes,
            args.learn_steps
        );
    }
    Ok(t.q().clone())
}

/// A run in words: where, who drove, whether it reached, its counts and its path.
fn print_run(run: &operate::Run, learned_on: &str) -> anyhow::Result<()> {
    let verdict = if run.reached { "reached the target" } else { "did not reach the target" };
    let place =
        if run.maze == learned_on { run.maze.clone() } else { format!("{} (learned on {learned_on})", run.maze) };
    out!("operational stage on {place}, {} driving: {verdict} in {} steps\n", run.driver.name(), run.steps);
    let extra = match (run.shortest, run.extra_steps) {
        (Some(s), Some(e)) => format!(", {e} over the shortest {s}"),
        (Some(s), None) => format!(", shortest {s}"),
        _ => String::new(),
    };
    let replans = if run.driver.plans() { format!(", replans {}", run.replans) } else { String::new() };
    out!(
        "  collisions {}, waits {}, detours {}, bumps {}, stuck {}{replans}{extra}\n",
        run.collisions,
        run.waits,
        run.detours,
        run.bumps,
        run.stuck
    );
    let path: Vec<String> = run.path.iter().map(|p| format!("{},{}", p.x, p.y)).collect();
    out!("  path: {}\n", path.join(" "));
    Ok(())
}

/// The harder world `spec` names (`--operate-in`), checked to fit the world learned in.
///
/// # Errors
/// A bad maze, or one of another size or other target cells.
pub fn operate_in(spec: &str, learned: &World, slip: Option<f64>) -> anyhow::Result<(qmaze::maze::Maze, World)> {
    let (other, _) = presets::load_usable(spec)?;
    let other = super::with_slip(other, slip);
    let world = World::operational(&other)?;
    experiment::check_fit(learned, &world).map_err(anyhow::Error::msg)?;
    Ok((other, world))
}

/// The experiment's rows as text in `format`.
#[must_use]
pub fn render(rows: &[experiment::ExperimentRow], format: Format) -> String {
    use std::fmt::Write as _;
    let opt = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.1}"));
    let mut out = String::new();
    match format {
        Format::Json => out = serde_json::to_string(rows).unwrap_or_default() + "\n",
        Format::Csv => {
            out.push_str(
                "maze,world,learner,runs,reached,collisions,waits,detours,steps,extra_steps,planning_per_tick,us_per_tick\n",
            );
            for r in rows {
                let extra = r.extra_steps.map_or_else(String::new, |v| v.to_string());
                let _ = writeln!(
                    out,
                    "{},{},{},{},{},{},{},{},{},{extra},{},{}",
                    r.maze,
                    r.world,
                    r.learner,
                    r.runs,
                    r.reached,
                    r.collisions,
                    r.waits,
                    r.detours,
                    r.steps,
                    r.planning_per_tick,
                    r.us_per_tick
                );
            }
        }
        Format::Table | Format::Markdown => {
            let head = [
                "maze",
                "world",
                "learner",
                "runs",
                "reached %",
                "collisions",
                "waits",
                "detours",
                "steps",
                "extra steps",
                "planning / tick",
                "µs / tick",
            ];
            let mut table: Vec<Vec<String>> = vec![head.iter().map(|h| (*h).to_owned()).collect()];
            for r in rows {
                table.push(vec![
                    r.maze.clone(),
                    r.world.clone(),
                    r.learner.clone(),
                    r.runs.to_string(),
                    format!("{:.0}", r.reached),
                    format!("{:.1}", r.collisions),
                    format!("{:.1}", r.waits),
                    format!("{:.1}", r.detours),
                    format!("{:.1}", r.steps),
                    opt(r.extra_steps),
                    format!("{:.1}", r.planning_per_tick),
                    format!("{:.2}", r.us_per_tick),
                ]);
            }
            out = super::sweep::layout(&table, matches!(format, Format::Markdown));
        }
    }
    out
}
