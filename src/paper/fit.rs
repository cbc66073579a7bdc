//! How well a rerun fits the paper's tables: rank correlations of the paper's times with ours,
//! overall, along α and along γ, and the ratio of its seconds to ours.

use super::Table;
use crate::sweep::Sweep;

/// Ranks of `v` from 1, ties sharing their mean rank.
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = mean;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation of `x` and `y` (the same length): `None` for fewer than 3
/// points or a side with no spread.
#[must_use]
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 3 {
        return None;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = x.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let cov: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - mx) * (b - my)).sum();
    let (vx, vy): (f64, f64) = (rx.iter().map(|a| (a - mx).powi(2)).sum(), ry.iter().map(|b| (b - my).powi(2)).sum());
    (vx > 0.0 && vy > 0.0).then(|| cov / (vx * vy).sqrt())
}

/// The paper's seconds against ours, for one table and one learner.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// Cells compared: the paper gives seconds and most of our seeds converged.
    pub cells: usize,
    /// The paper's seconds over our median wall time: median, smallest, largest.
    pub ratio: Option<(f64, f64, f64)>,
    /// Spearman ρ of the paper's times with our median wall times.
    pub rho_time: Option<f64>,
    /// With our median episodes.
    pub rho_episodes: Option<f64>,
    /// Along α: the mean over rows of ρ across a row's cells.
    pub rho_alpha: Option<f64>,
    /// Along γ: the mean over columns of ρ down a column's cells.
    pub rho_gamma: Option<f64>,
    /// The paper's trend along α (mean over rows of ρ of its time with α) and ours.
    pub alpha_trend: (Option<f64>, Option<f64>),
    /// Our trend along α in episodes (machine-independent), as `alpha_trend.1` is in wall time.
    pub alpha_trend_episodes: Option<f64>,
    /// Cells that never converged here at 0 < γ < 0.5, where the step cost's values fall
    /// below f64's resolution (numeric, not the paper's "long time").
    pub numeric_failures: usize,
    /// Cells that never converged here at γ = 0, where every value is the move's own reward
    /// and the moves tie exactly (no resolution involved).
    pub tied_failures: usize,
}

/// The mean of `v`, `None` when it is empty.
#[must_use]
pub fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// One comparable cell: its place, the paper's seconds, our median ms and episodes.
#[derive(Debug, Clone, Copy)]
struct Point {
    row: usize,
    col: usize,
    paper: f64,
    ms: f64,
    episodes: f64,
}

/// The mean over groups (rows or columns, by `group`) of ρ between `x` and `y` in a group.
fn along(
    pts: &[Point],
    groups: usize,
    group: impl Fn(&Point) -> usize,
    x: impl Fn(&Point) -> f64,
    y: impl Fn(&Point) -> f64,
) -> Option<f64> {
    let rhos: Vec<f64> = (0..groups)
        .filter_map(|g| {
            let of: Vec<&Point> = pts.iter().filter(|p| group(p) == g).collect();
            spearman(&of.iter().map(|p| x(p)).collect::<Vec<_>>(), &of.iter().map(|p| y(p)).collect::<Vec<_>>())
        })
        .collect();
    mean(&rhos)
}

/// The fit of `ours` (the sweep of `table`'s grid) to `table`.
#[must_use]
pub fn fit(table: &Table, ours: &Sweep) -> Fit {
    let pts = points(table, ours, None);
    let (mut numeric_failures, mut tied_failures) = (0, 0);
    for (row, g) in table.gammas.iter().enumerate() {
        for col in 0..table.alphas.len() {
            if ours.cell(row, col).converged == 0.0 {
                if *g == 0.0 {
                    tied_failures += 1;
                } else if *g < 0.5 {
                    numeric_failures += 1;
                }
            }
        }
    }
    let of = |f: fn(&Point) -> f64| pts.iter().map(f).collect::<Vec<f64>>();
    let mut ratios: Vec<f64> = pts.iter().filter(|p| p.ms > 0.0).map(|p| p.paper / (p.ms / 1000.0)).collect();
    ratios.sort_by(f64::total_cmp);
    let (rows, cols) = (table.gammas.len(), table.alphas.len());
    let alpha = |p: &Point| table.alphas[p.col];
    Fit {
        cells: pts.len(),
        ratio: (!ratios.is_empty()).then(|| (ratios[ratios.len() / 2], ratios[0], ratios[ratios.len() - 1])),
        rho_time: spearman(&of(|p| p.paper), &of(|p| p.ms)),
        rho_episodes: spearman(&of(|p| p.paper), &of(|p| p.episodes)),
        rho_alpha: along(&pts, rows, |p| p.row, |p| p.paper, |p| p.ms),
        rho_gamma: along(&pts, cols, |p| p.col, |p| p.paper, |p| p.ms),
        alpha_trend: (along(&pts, rows, |p| p.row, alpha, |p| p.paper), along(&pts, rows, |p| p.row, alpha, |p| p.ms)),
        alpha_trend_episodes: along(&pts, rows, |p| p.row, alpha, |p| p.episodes),
        numeric_failures,
        tied_failures,
    }
}

/// The cells to compare: where the paper gives seconds and most of our seeds converged; our
/// episodes the cell's median, or with `picks` (seed indices, repeats allowed: a bootstrap
/// resample, the same for every cell) the median of those runs.
fn points(table: &Table, ours: &Sweep, picks: Option<&[usize]>) -> Vec<Point> {
    let mut pts = Vec::new();
    for row in 0..table.gammas.len() {
        for col in 0..table.alphas.len() {
            let cell = ours.cell(row, col);
            let Some(paper) = table.times[row][col].seconds().filter(|_| cell.converged >= 0.5) else { continue };
            let episodes = match picks {
                Some(p) if !cell.runs.is_empty() => {
                    let mut v: Vec<u64> = p.iter().map(|&k| cell.runs[k % cell.runs.len()]).collect();
                    v.sort_unstable();
                    v[v.len() / 2] as f64
                }
                _ => cell.episodes as f64,
            };
            pts.push(Point { row, col, paper, ms: cell.wall_ms, episodes });
        }
    }
    pts
}

/// Spearman ρ of the paper's times with our median episodes over the seeds `picks` (indices,
/// repeats allowed), the cells compared being [`fit`]'s.
#[must_use]
pub fn rho_episodes_resampled(table: &Table, ours: &Sweep, picks: &[usize]) -> Option<f64> {
    let pts = points(table, ours, Some(picks));
    spearman(&pts.iter().map(|p| p.paper).collect::<Vec<_>>(), &pts.iter().map(|p| p.episodes).collect::<Vec<_>>())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper::Time;

    /// A 1 × 4 table of the paper's seconds, and our cells with each seed's episodes.
    fn table_and_sweep(runs: [[u64; 3]; 4]) -> (Table, Sweep) {
        let table = Table {
            name: "T",
            maze: "open",
            obstacles: 0,
            alphas: vec![0.1, 0.2, 0.3, 0.4],
            gammas: vec![0.9],
            times: vec![vec![Time::Seconds(1.0), Time::Seconds(2.0), Time::Seconds(3.0), Time::Seconds(4.0)]],
            paths: None,
        };
        let cells = runs
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let mut s = r.to_vec();
                s.sort_unstable();
                crate::sweep::Cell {
                    alpha: table.alphas[k],
                    gamma: 0.9,
                    seeds: 3,
                    converged: 1.0,
                    episodes: s[1],
                    episodes_range: (s[0], s[2]),
                    steps: 0,
                    steps_range: (0, 0),
                    backups: 0,
                    wall_ms: 1.0,
                    smoothness: crate::metrics::Smoothness::Smooth,
                    classes: std::collections::BTreeMap::new(),
                    extra_turns: None,
                    runs: r.to_vec(),
                }
            })
            .collect();
        let sweep = Sweep {
            maze: "open".into(),
            algorithm: "q".into(),
            alphas: table.alphas.clone(),
            gammas: table.gammas.clone(),
            cells,
            seeds: 3,
            shard: None,
            settings: std::collections::BTreeMap::new(),
        };
        (table, sweep)
    }

    #[test]
    fn a_resample_of_the_seeds_is_the_median_of_those_runs() {
        let (table, sweep) = table_and_sweep([[10, 20, 30], [25, 15, 35], [40, 5, 50], [60, 70, 1]]);
        // every seed once: the medians 20, 25, 40, 60 rise with the paper's seconds
        assert_eq!(rho_episodes_resampled(&table, &sweep, &[0, 1, 2]), fit(&table, &sweep).rho_episodes);
        assert_eq!(fit(&table, &sweep).rho_episodes, Some(1.0));
        // the second seed three times: 20, 15, 5, 70
        let rho = rho_episodes_resampled(&table, &sweep, &[1, 1, 1]).expect("spread");
        assert!((rho - 0.2).abs() < 1e-12, "ranks 3 2 1 4 against 1 2 3 4: {rho}");
    }

    #[test]
    fn spearman_ranks_with_ties_and_needs_spread() {
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[10.0, 20.0, 30.0]), Some(1.0));
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]), Some(-1.0));
        assert_eq!(spearman(&[1.0, 1.0, 1.0], &[3.0, 2.0, 1.0]), None, "no spread");
        assert_eq!(spearman(&[1.0, 2.0], &[1.0, 2.0]), None, "too few");
        assert_eq!(ranks(&[5.0, 1.0, 5.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
        let rho = spearman(&[1.0, 2.0, 3.0, 4.0], &[1.0, 3.0, 2.0, 4.0]).expect("spread");
        assert!((rho - 0.8).abs() < 1e-12, "{rho}");
    }
}
