//! `qmaze paper --fit`: which reading of the paper's vague parts reproduces its tables best.
//! Every reward reading × stopping rule is rerun; per table, Spearman's ρ of the paper's times
//! with our median episodes (machine-independent) and wall times, and how often our class is
//! the paper's label (Table 1's labels, and the prose labels under Tables 2–4). The reading
//! with the highest mean ρ of episodes is the one the main report then uses.

use std::fmt::Write as _;

use qmaze::learn::Until;
use qmaze::maze::reading::Reading;
use qmaze::metrics::Smoothness;
use qmaze::paper::fit::fit;

use super::Rerun;

/// The readings tried.
pub const READINGS: [(Reading, Until); 4] = [
    (Reading::StepCost, Until::Shortest),
    (Reading::StepCost, Until::Stable),
    (Reading::Sparse, Until::Shortest),
    (Reading::Sparse, Until::Stable),
];

/// One reading's fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Score {
    /// Per table: ρ with our episodes and with our wall times (Q-learning).
    pub tables: Vec<(&'static str, Option<f64>, Option<f64>)>,
    /// Our class is the paper's label: (cells that match, cells judged).
    pub labels: (usize, usize),
    /// The mean over tables of ρ with our episodes (a table without one counts 0).
    pub mean_rho: f64,
}

/// The paper's label in words, as our class (`None`: a label with no class, "critical
/// smoothing").
fn class_of(label: &str) -> Option<Smoothness> {
    match label {
        "smoothing" => Some(Smoothness::Smooth),
        "less smoothing" => Some(Smoothness::LessSmooth),
        "without smoothing" => Some(Smoothness::WithoutSmoothing),
        "winding path" => Some(Smoothness::Winding),
        _ => None,
    }
}

/// How `runs` fit the paper.
#[must_use]
pub fn score(runs: &[Rerun]) -> Score {
    let mut tables = Vec::new();
    let (mut matched, mut judged) = (0, 0);
    for r in runs {
        let f = fit(&r.table, &r.q);
        tables.push((r.table.name, f.rho_episodes, f.rho_time));
        let t = &r.table;
        if let Some(paths) = &t.paths {
            for (row, labels) in paths.iter().enumerate() {
                for (col, label) in labels.iter().enumerate() {
                    if let Some(want) = class_of(label) {
                        judged += 1;
                        matched += usize::from(r.q.cell(row, col).smoothness == want);
                    }
                }
            }
        } else {
            for &(a, g) in qmaze::paper::smooth_pairs(t.maze) {
                let (Some(col), Some(row)) =
                    (t.alphas.iter().position(|&x| x == a), t.gammas.iter().position(|&x| x == g))
                else {
                    continue;
                };
                judged += 1;
                matched += usize::from(r.q.cell(row, col).smoothness == Smoothness::Smooth);
            }
            if let Some(col) =
                qmaze::paper::never_smooth_alpha(t.maze).and_then(|a| t.alphas.iter().position(|&x| x == a))
            {
                for row in 0..t.gammas.len() {
                    judged += 1;
                    matched += usize::from(r.q.cell(row, col).smoothness == Smoothness::WithoutSmoothing);
                }
            }
        }
    }
    let mean_rho = tables.iter().map(|t| t.1.unwrap_or(0.0)).sum::<f64>() / tables.len().max(1) as f64;
    Score { tables, labels: (matched, judged), mean_rho }
}

/// The index of the best of `scores` (the highest mean ρ; the first of equals).
#[must_use]
pub fn best(scores: &[Score]) -> usize {
    let mut k = 0;
    for (i, s) in scores.iter().enumerate() {
        if s.mean_rho > scores[k].mean_rho {
            k = i;
        }
    }
    k
}

/// The fit section of the report.
#[must_use]
pub fn section(scores: &[Score]) -> String {
    let rho = |v: Option<f64>| v.map_or_else(|| "–".to_owned(), |r| format!("{r:+.2}"));
    let mut out = String::from("## Which reading fits the paper (`--fit`)\n\n");
    let names: Vec<&str> = scores.first().map(|s| s.tables.iter().map(|t| t.0).collect()).unwrap_or_default();
    let _ = writeln!(
        out,
        "Each reading reruns every table (Q-learning's medians). Per table: Spearman's ρ of the paper's times with our episodes / with our wall times; then how often our class is the paper's label (Table 1's labels, the prose labels under Tables 2–4), and the mean ρ of episodes, by which the best is chosen.\n"
    );
    let _ = writeln!(out, "| rewards | until | {} | labels | mean ρ |", names.join(" | "));
    let _ = writeln!(out, "|---|---|{}---|---|", "---|".repeat(names.len()));
    for ((reading, until), s) in READINGS.iter().zip(scores) {
        let cells: Vec<String> = s.tables.iter().map(|t| format!("{} / {}", rho(t.1), rho(t.2))).collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} of {} | {:+.2} |",
            reading.name(),
            until.name(),
            cells.join(" | "),
            s.labels.0,
            s.labels.1,
            s.mean_rho
        );
    }
    let k = best(scores);
    let (reading, until) = READINGS[k];
    let _ = writeln!(
        out,
        "\n**Best reading: `--rewards {} --until {}`** (mean ρ {:+.2}); the report below is rerun with it.\n",
        reading.name(),
        until.name(),
        scores[k].mean_rho
    );
    out
}
