//! qmaze: Q-learning for robot path planning, after the paper digested in `PAPER.md`.
//!
//! The engine, which knows nothing of terminals:
//! - [`maze`]: the grid, the TOML format, the built-in mazes;
//! - [`world`]: one deterministic tick of robot, obstacles and target;
//! - [`learn`]: Q-learning, improved Q-learning and SARSA over one dense Q-table;
//! - [`train`]: the learning stage; [`operate`]: the operational stage;
//! - [`plan`]: shortest paths and fewest turns; [`metrics`]: convergence and smoothness;
//! - [`qfile`]: saved Q-tables.

pub mod learn;
pub mod maze;
pub mod metrics;
pub mod operate;
pub mod plan;
pub mod qfile;
pub mod train;
pub mod world;
