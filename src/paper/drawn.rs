//! The environments drawn, and the greedy path of one chosen cell per table drawn on its maze
//! (the first of the paper's smooth pairs for that maze, seed 1), so a reader sees what the
//! classes mean.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::learn::Params;
use crate::maze::{Maze, Pos, presets};
use crate::metrics::Report;
use crate::train::Trainer;

use super::report::{Rerun, Setting};

/// One chosen cell's run.
pub struct Chosen {
    table: &'static str,
    maze: Maze,
    alpha: f64,
    gamma: f64,
    report: Report,
    path: Option<Vec<Pos>>,
}

/// The chosen cell of each table, learned with seed 1 under `setting` and `base`'s budgets.
///
/// # Errors
/// A maze that cannot be trained on.
pub fn chosen(runs: &[Rerun], setting: Setting, base: Params) -> Result<Vec<Chosen>, super::report::PaperError> {
    let mut out = Vec::new();
    for r in runs {
        let t = &r.table;
        let Some((alpha, gamma)) = drawn_pair(t) else {
            continue;
        };
        let maze = super::report::paper_maze(t.maze, setting.0)?;
        let mut trainer = Trainer::new(&maze, Params { alpha, gamma, until: setting.1, ..base }, 1)?;
        let report = trainer.train();
        let path = trainer.greedy_path();
        out.push(Chosen { table: t.name, maze, alpha, gamma, report, path });
    }
    Ok(out)
}

/// The files drawn beside a report at `out`: (file, SVG).
#[must_use]
pub fn files(out: &Path, chosen: &[Chosen]) -> Vec<(PathBuf, String)> {
    let mut v = Vec::new();
    for name in presets::PAPER {
        if let Some(Ok(m)) = presets::builtin(name) {
            v.push((env_file(out, name), crate::svg::maze::maze(&format!("{name}: {}", m.description), &m, None)));
        }
    }
    for c in chosen {
        v.push((path_file(out, c.table), crate::svg::maze::maze(&title(c), &c.maze, c.path.as_deref())));
    }
    v
}

/// A paper maze drawn beside a report at `out`.
fn env_file(out: &Path, maze: &str) -> PathBuf {
    out.with_file_name(format!("{}-env-{maze}.svg", super::report::stem(out)))
}

/// A table's chosen path drawn beside a report at `out`.
fn path_file(out: &Path, table: &str) -> PathBuf {
    out.with_file_name(format!("{}-path-{}.svg", super::report::stem(out), table.to_lowercase().replace(' ', "")))
}

/// The smooth pair of a table that is drawn, if the table has one in its grid.
fn drawn_pair(t: &crate::paper::Table) -> Option<(f64, f64)> {
    crate::paper::smooth_pairs(t.maze).iter().copied().find(|(a, g)| t.alphas.contains(a) && t.gammas.contains(g))
}

/// The files [`files`] will write beside a report at `out`, known before the work.
#[must_use]
pub fn planned_files(out: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = presets::PAPER.iter().map(|name| env_file(out, name)).collect();
    v.extend(crate::paper::tables().iter().filter(|t| drawn_pair(t).is_some()).map(|t| path_file(out, t.name)));
    v
}

fn title(c: &Chosen) -> String {
    let r = &c.report;
    let path = match (r.path_length, r.turns) {
        (Some(l), Some(t)) => format!(
            "{l} moves, {t} turns (fewest {})",
            r.fewest_turns.map_or_else(|| "–".to_owned(), |f| f.to_string())
        ),
        _ => "no path to the target".to_owned(),
    };
    format!("{}, {}, α {} γ {}, seed 1: {path}, {}", c.table, c.maze.name, c.alpha, c.gamma, r.smoothness)
}

/// The section: the environments and the chosen paths, linked when drawn beside `out`.
#[must_use]
pub fn section(out: Option<&Path>, chosen: &[Chosen]) -> String {
    let mut s = String::from("## The environments, and a path of each table\n\n");
    let file = |name: String| out.map(|o| format!("{}-{name}.svg", super::report::stem(o)));
    for name in presets::PAPER {
        if let Some(f) = file(format!("env-{name}")) {
            let _ = write!(s, "![{name}]({f}) ");
        }
    }
    s.push_str("\n\nThe greedy path of the first of the paper's smooth pairs for each maze, learned with seed 1:\n\n");
    for c in chosen {
        let _ = writeln!(s, "- {}", title(c));
        if let Some(f) = file(format!("path-{}", c.table.to_lowercase().replace(' ', ""))) {
            let _ = writeln!(s, "\n  ![{}]({f})\n", c.table);
        }
    }
    s.push('\n');
    s
}
