//! qmaze: Q-learning for robot path planning, after the paper digested in `PAPER.md`.
//!
//! Four parts, each using only the ones before it:
//!
//! 1. **The engine**, which knows nothing of terminals:
//!    - [`maze`]: the grid, the TOML format, the built-in mazes; [`world`]: one deterministic
//!      tick of robot, obstacles and target;
//!    - [`learn`]: the eight learners (Q-learning, improved Q-learning, SARSA, expected SARSA,
//!      double Q-learning, Q(λ), SARSA(λ), Dyna-Q) over one dense Q-table, and an agent's;
//!    - [`train`]: the learning stage; [`operate`]: the operational stage; [`solve`]: value
//!      iteration's `Q*`; [`plan`]: shortest paths and fewest turns; [`metrics`]: convergence
//!      and smoothness; [`sweep`]: α × γ sweeps over seeds;
//!    - [`agent`]: a learner of the student's own, a program spoken to in JSON Lines, and the
//!      autograder for it;
//!    - [`record`]: every episode's moves, in bounded memory; [`replay`]: an episode recomputed
//!      with the Q-table of each moment; [`lesson`]: lesson files (a timeline of changes and
//!      notes); [`paper`]: the paper's tables, their rerun and its report;
//!    - what they share: [`budget`] (the memory budget every input-sized structure is checked
//!      against), [`names`] (enums' names), [`files`] (safe saves and bounded reads), [`qfile`]
//!      (saved Q-tables), [`curve`] (the learning curves as CSV), [`svg`] (every figure) and
//!      [`palette`] (the colours of the screen and the figures).
//! 2. **The live worker** ([`live`]): what the live screen runs but does not draw (the trainer
//!    thread and its snapshots, the step panel's numbers, replays, the side-by-side pair; with
//!    the app, the sweep view's grid); still no terminal code. A worker talks to the screen in
//!    two ways: a snapshot (its state, one slot, dropped if the screen has not taken the last)
//!    and events (what happened once, in order, never dropped). Side by side is one mechanism
//!    for both of its views: a [`live::pair::Pair`], two workers in lockstep on a thread of
//!    their own — two learners started fresh, or, in the operational stage, two copies of the
//!    live run (the learned policy and a planner) that the live worker makes and sends as an
//!    event; the live run waits, paused, until the view closes.
//! 3. **The app** (`tui`, behind the default `tui` feature): modes, keymaps, views, the editor
//!    and the runner that owns the terminal.
//! 4. **The command line**: the binary (`src/main.rs`, `src/cli/`), a module per command, each
//!    parsing its flags and calling the parts above.
//!
//! ```
//! use qmaze::learn::{Algorithm, Params};
//! use qmaze::maze::presets;
//! use qmaze::train::Trainer;
//!
//! let maze = presets::named("open");
//! let params = Params { algorithm: Algorithm::Improved, alpha: 0.3, gamma: 0.8, ..Params::default() };
//! let report = Trainer::new(&maze, params, 1).expect("solvable").train();
//! assert!(report.converged);
//! assert_eq!(report.path_length, report.shortest_length); // 30 moves on `open`
//! println!("{} episodes, {} steps, {}", report.episodes, report.steps, report.smoothness);
//! ```

pub mod agent;
pub mod budget;
pub mod curve;
pub mod files;
pub mod learn;
pub mod lesson;
pub mod live;
pub mod maze;
pub mod metrics;
pub mod names;
pub mod operate;
pub mod palette;
pub mod paper;
pub mod plan;
pub mod qfile;
pub mod record;
pub mod replay;
pub mod shown;
pub mod solve;
pub mod svg;
pub mod sweep;
pub mod textbook;
pub mod train;
#[cfg(feature = "tui")]
pub mod tui;
pub mod world;
