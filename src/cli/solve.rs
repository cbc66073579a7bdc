//! `qmaze solve`: value iteration on the maze's model — `V*`, the optimal policy and the
//! sweeps it took, the answer a learner's table is measured against.

use std::process::ExitCode;

use clap::Args;
use serde::Serialize;

use qmaze::learn::params;
use qmaze::maze::presets;
use qmaze::maze::reading::Reading;
use qmaze::world::World;

/// Options of `solve`.
#[derive(Debug, Args)]
pub struct SolveArgs {
    /// A maze file, or a built-in maze's name (nothing in it may move).
    #[arg(long, short, default_value = presets::DEFAULT, value_parser = super::utf8_name())]
    pub maze: String,
    /// Discount γ, in [0, 1].
    #[arg(long, default_value_t = params::DEFAULT_GAMMA, value_parser = super::parse_gamma_one, allow_negative_numbers = true)]
    pub gamma: f64,
    /// The reward reading, step-cost or sparse [default: the maze file's rewards].
    #[arg(long)]
    pub rewards: Option<Reading>,
    /// Noisy moves: the chance, in [0, 1], that a move goes to a perpendicular cell instead
    /// [default: the maze file's slip].
    #[arg(long, value_parser = super::parse_slip, allow_negative_numbers = true)]
    pub slip: Option<f64>,
    /// Stop when no value changes by more than this (0: until no value changes at all, the
    /// values as exact as an f64 holds them; 1e-9 stopped before the far cells' values parted at
    /// a low γ).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Sweeps at most, 1 to 1 000 000.
    #[arg(long, default_value_t = 100_000, value_parser = super::whole::<u32>(1, 1_000_000), allow_negative_numbers = true)]
    pub max_sweeps: u32,
    /// Print one JSON object instead of the policy.
    #[arg(long)]
    pub json: bool,
}

/// The fields of `solve --json`.
#[derive(Debug, Serialize)]
struct Solved {
    maze: String,
    gamma: f64,
    rewards: String,
    slip: f64,
    sweeps: u32,
    converged: bool,
    /// `value-iteration` (swept to no change), or `ordered` (from the target outwards, best
    /// first, checked by one sweep that changes no value: a large deterministic world).
    method: &'static str,
    value_start: f64,
    path_length: Option<usize>,
    shortest_length: Option<usize>,
    tied_cells: usize,
    /// The cells no move can be read from (drawn `·`): their moves tie below f64's resolution.
    ties: usize,
    policy: Vec<String>,
}

/// Cells from which `solve` answers a deterministic world by ordered backups
/// ([`qmaze::solve::ordered`]) rather than by sweeps: 256 × 256.
pub const ORDERED_FROM: usize = 1 << 16;

/// Solves and prints.
///
/// # Errors
/// A bad maze, or one where something moves.
pub fn run(args: &SolveArgs) -> anyhow::Result<ExitCode> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        anyhow::bail!("--tolerance must be a number ≥ 0, got {}", qmaze::shown::number(args.tolerance));
    }
    let (maze, _) = presets::load_usable(&args.maze)?;
    let maze = super::with_slip(super::with_reading(maze, args.rewards), args.slip);
    let world = World::new(&maze)?;
    // a large maze takes a while: a line on standard error (a terminal's only) says how far
    let bar = indicatif::ProgressBar::new_spinner().with_style(
        indicatif::ProgressStyle::with_template("value iteration: {msg} ({elapsed})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    );
    // a large deterministic world: its values in one ordered pass (value iteration took 404 s
    // on 1024 × 1024), the same to the last bit
    let ordered = (args.tolerance == 0.0 && world.cells() >= ORDERED_FROM)
        .then(|| qmaze::solve::ordered::solve(&world, args.gamma))
        .flatten();
    let s = match ordered {
        Some(s) => s,
        None => {
            qmaze::solve::value_iteration_each(&world, args.gamma, args.tolerance, args.max_sweeps, |k, change| {
                if k % 16 == 0 {
                    bar.set_message(format!("sweep {k} of at most {}, largest change {change:.3e}", args.max_sweeps));
                }
            })?
        }
    };
    bar.finish_and_clear();
    let solved = Solved {
        maze: maze.name.clone(),
        gamma: args.gamma,
        rewards: Reading::describe(&maze.rewards),
        slip: maze.slip,
        sweeps: s.sweeps,
        converged: s.converged,
        method: if s.ordered { "ordered" } else { "value-iteration" },
        value_start: s.value_start(&world),
        path_length: s.greedy_path(&world).map(|p| p.len() - 1),
        shortest_length: qmaze::plan::shortest_length(&maze),
        tied_cells: s.tied_cells(&world),
        ties: s.ties(&world),
        policy: s.policy(&world),
    };
    if args.json {
        out!("{}\n", serde_json::to_string(&solved)?);
    } else {
        let path = match (solved.path_length, solved.shortest_length) {
            (Some(l), _) => format!("{l} moves"),
            // the values are as exact as they can be: what is missing is below f64's resolution
            (None, Some(_)) if solved.converged && solved.ties > 0 => format!(
                "does not reach the target: at γ {} the values far from the target differ by less than a 64-bit \
                 number holds ({} cells' best moves tie to the last bit), so no path can be read from them there; \
                 a larger γ keeps them apart",
                solved.gamma, solved.ties
            ),
            _ => "does not reach the target".to_owned(),
        };
        let how = if s.ordered {
            String::from("found from the target outwards, best first, and checked by a sweep that changed no value")
        } else {
            format!("{} in {} sweeps", if solved.converged { "settled" } else { "did not settle" }, solved.sweeps)
        };
        out!(
            "{}: value iteration at γ {} ({}{}) {how}; V*(start) = {:.3}; the optimal policy's path: {path} (shortest {})\n{}\n",
            solved.maze,
            solved.gamma,
            solved.rewards,
            if solved.slip > 0.0 { format!(", moves slip {}", solved.slip) } else { String::new() },
            solved.value_start,
            solved.shortest_length.map_or_else(|| "–".to_owned(), |l| l.to_string()),
            solved.policy.join("\n")
        );
        if solved.ties > 0 {
            out!(
                "ties: {} cells (·) have no best move: their moves' values tie to the last bit, what the target adds \
                 there being below an f64's resolution beside the step cost's sum\n",
                solved.ties
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
