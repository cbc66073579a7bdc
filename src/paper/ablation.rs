//! Improved Q-learning's parts one at a time (each alone, each off), on the paper's mazes at
//! α 0.3, γ 0.8: steps, backups and wall time, so a reader sees which part does the work; and
//! what γ′ and the shaping weight come to in each table.

use std::fmt::Write as _;

use crate::learn::{Algorithm, Improvements, Params, Shaping};
use crate::maze::Maze;
use crate::sweep;

/// One row: a combination of the parts and its medians over the seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct AblationRow {
    pub maze: String,
    pub parts: &'static str,
    pub converged: f64,
    pub steps: u64,
    pub backups: u64,
    pub wall_ms: f64,
}

/// The combinations: (name, shaping on, memory on, adaptive rates on).
const COMBOS: [(&str, bool, bool, bool); 8] = [
    ("all three", true, true, true),
    ("no shaping", false, true, true),
    ("no memory", true, false, true),
    ("no adaptive rates", true, true, false),
    ("shaping alone", true, false, false),
    ("memory alone", false, true, false),
    ("adaptive rates alone", false, false, true),
    ("none (plain Q-learning's rule)", false, false, false),
];

/// The ablation on `mazes` over `seeds` seeds.
///
/// # Errors
/// A maze that cannot be trained on, or the threads.
pub fn run(
    mazes: &[Maze],
    base: Params,
    seeds: u64,
    jobs: usize,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<AblationRow>, sweep::SweepError> {
    let mut rows = Vec::new();
    for maze in mazes {
        for (parts, shaping, memory, adaptive) in COMBOS {
            let d = Improvements::default();
            let improved = Improvements {
                shaping: if shaping { d.shaping } else { Shaping::Off },
                planning: if memory { d.planning } else { 0 },
                adaptive,
                ..d
            };
            let p = Params { algorithm: Algorithm::Improved, alpha: 0.3, gamma: 0.8, improved, ..base };
            let grid = sweep::Grid { alphas: &[0.3], gammas: &[0.8], seeds, jobs, shard: None };
            let s = sweep::run_grid(maze, p, &grid, done)?;
            let c = &s.cells[0];
            rows.push(AblationRow {
                maze: maze.name.clone(),
                parts,
                converged: c.converged,
                steps: c.steps,
                backups: c.backups,
                wall_ms: c.wall_ms,
            });
        }
    }
    Ok(rows)
}

/// The runs [`run`] makes.
#[must_use]
pub fn runs(mazes: usize, seeds: u64) -> u64 {
    (mazes * COMBOS.len()) as u64 * seeds
}

/// The ablation's section, with what γ′ and the shaping weight come to.
#[must_use]
pub fn section(rows: &[AblationRow], weights: &[(String, f64, f64)]) -> String {
    let mut out = String::from("## Improved Q-learning's parts, one at a time\n\n");
    let _ = writeln!(
        out,
        "At α 0.3, γ 0.8 (γ′ = max(γ, 1 − α) = 0.8), medians over the seeds: which part does the work. Each improved step costs 1 + 5 backups with memory on.\n"
    );
    out.push_str("| maze | parts | converged | steps | backups | wall ms |\n|---|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {:.0} % | {} | {} | {:.3} |",
            r.maze,
            r.parts,
            100.0 * r.converged,
            r.steps,
            r.backups,
            r.wall_ms
        );
    }
    out.push('\n');
    let _ = writeln!(
        out,
        "γ′ overrides γ wherever γ < 1 − α, so improved's cells below that line repeat the cell at γ = 1 − α; the potential's weight is capped at |step| / (2 (1 − γ′)(width + height)), so below γ′ = 1 the shaping pays little:\n"
    );
    for (maze, gamma, w) in weights {
        let _ = writeln!(out, "- {maze}: at γ′ {gamma} the shaping weight is {w:.3} a cell (1 at γ′ = 1)");
    }
    out.push('\n');
    out
}
