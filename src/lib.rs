//! qmaze: Q-learning for robot path planning, after the paper digested in `PAPER.md`.
//!
//! The engine, which knows nothing of terminals:
//! - [`maze`]: the grid, the TOML format, the built-in mazes;
//! - [`world`]: one deterministic tick of robot, obstacles and target;
//! - [`learn`]: the seven learners (Q-learning, improved Q-learning, SARSA, expected SARSA,
//!   double Q-learning, Q(λ), SARSA(λ)) over one dense Q-table;
//! - [`train`]: the learning stage; [`operate`]: the operational stage;
//! - [`plan`]: shortest paths and fewest turns; [`metrics`]: convergence and smoothness;
//! - [`budget`]: the memory budget every input-sized structure is checked against;
//! - [`qfile`]: saved Q-tables; [`sweep`]: α × γ sweeps over seeds;
//! - [`curve`]: the learning curves as CSV, one row per episode; [`record`]: every episode's
//!   moves, in bounded memory, for replay; [`replay`]: an episode recomputed with the Q-table
//!   of each moment; [`lesson`]: lesson files (a timeline of changes and notes).
//!
//! ```
//! use qmaze::learn::{Algorithm, Params};
//! use qmaze::maze::presets;
//! use qmaze::train::Trainer;
//!
//! let maze = presets::builtin("open").expect("built in").expect("valid");
//! let params = Params { algorithm: Algorithm::Improved, alpha: 0.3, gamma: 0.8, ..Params::default() };
//! let report = Trainer::new(&maze, params, 1).expect("solvable").train();
//! assert!(report.converged);
//! assert_eq!(report.path_length, report.shortest_length); // 30 moves on `open`
//! println!("{} episodes, {} steps, {}", report.episodes, report.steps, report.smoothness);
//! ```

pub mod budget;
pub mod curve;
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
pub mod solve;
pub mod svg;
pub mod sweep;
pub mod train;
#[cfg(feature = "tui")]
pub mod tui;
pub mod world;
