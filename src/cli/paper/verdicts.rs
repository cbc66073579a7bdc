//! The report's judgement: per table, the paper's times set against ours (ratios and rank
//! correlations); then each of the paper's claims with a verdict — agree, disagree, not testable
//! — and the numbers behind it.

use std::fmt::Write as _;

use qmaze::metrics::Smoothness;
use qmaze::paper::fit::{Fit, fit};
use qmaze::sweep::{Cell, Sweep};

use super::Rerun;

/// A verdict's word.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Agree,
    Disagree,
    NotTestable,
    Stated,
}

impl Verdict {
    const fn word(self) -> &'static str {
        match self {
            Self::Agree => "agree",
            Self::Disagree => "disagree",
            Self::NotTestable => "not testable",
            Self::Stated => "stated",
        }
    }

    fn of(agree: bool) -> Self {
        if agree { Self::Agree } else { Self::Disagree }
    }
}

fn claim(out: &mut String, name: &str, paper: &str, verdict: Verdict, numbers: &str) {
    let _ = writeln!(out, "- **{name}** — verdict: **{}**. The paper: {paper}. Here: {numbers}", verdict.word());
}

fn rho(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_owned(), |r| format!("{r:+.2}"))
}

/// A table's times against ours, for one learner, in a line.
fn fit_line(name: &str, f: &Fit) -> String {
    let ratio = f.ratio.map_or_else(
        || "no cell to compare".to_owned(),
        |(m, lo, hi)| format!("paper seconds over our median wall time: median {m:.0}×, range {lo:.0}–{hi:.0}×"),
    );
    format!(
        "{name}, {} cells compared: {ratio}; Spearman ρ of the paper's times with our wall times {}, with our episodes {}; along α {}, along γ {}; the trend with α: the paper {}, ours {}{}",
        f.cells,
        rho(f.rho_time),
        rho(f.rho_episodes),
        rho(f.rho_alpha),
        rho(f.rho_gamma),
        rho(f.alpha_trend.0),
        rho(f.alpha_trend.1),
        failures(f)
    )
}

/// Why cells at a low γ never converge here: at γ 0 every value is the move's own reward, so
/// the moves tie exactly; below 0.5 the values differ below f64's resolution. Neither is the
/// paper's "long time".
fn failures(f: &Fit) -> String {
    let mut out = String::new();
    if f.tied_failures > 0 {
        let _ = write!(
            out,
            "; {} cells at γ 0 never converge here: each value is the move's own reward, so the moves tie exactly (no resolution involved)",
            f.tied_failures
        );
    }
    if f.numeric_failures > 0 {
        let _ = write!(
            out,
            "; {} cells at 0 < γ < 0.5 never converge here for a numeric reason (values that differ below f64's resolution)",
            f.numeric_failures
        );
    }
    if !out.is_empty() {
        out.push_str(", not the paper's \"long time\"");
    }
    out
}

/// The times paragraph of one table.
pub fn times(out: &mut String, r: &Rerun) {
    let _ = writeln!(out, "#### Times against the paper's\n");
    for (name, s) in [("Q-learning", &r.q), ("Improved", &r.improved)] {
        let _ = writeln!(out, "- {}", fit_line(name, &fit(&r.table, s)));
    }
    out.push('\n');
}

fn cell_at<'a>(r: &'a Rerun, s: &'a Sweep, alpha: f64, gamma: f64) -> Option<&'a Cell> {
    let col = r.table.alphas.iter().position(|&a| a == alpha)?;
    let row = r.table.gammas.iter().position(|&g| g == gamma)?;
    Some(s.cell(row, col))
}

fn converged_cells<'a>(cells: impl Iterator<Item = &'a Cell>) -> (usize, usize) {
    let v: Vec<&Cell> = cells.collect();
    (v.iter().filter(|c| c.converged >= 0.5).count(), v.len())
}

/// Every claim with its verdict.
pub fn claims(out: &mut String, runs: &[Rerun]) {
    let q_cells = |alpha: Option<f64>, gamma: Option<f64>| {
        runs.iter()
            .flat_map(|r| r.q.cells.iter())
            .filter(move |c| alpha.is_none_or(|a| c.alpha == a) && gamma.is_none_or(|g| c.gamma == g))
    };
    // α = 1
    let (n, of) = converged_cells(q_cells(Some(1.0), None));
    claim(
        out,
        "α = 1",
        "5–15 hours, or \"long time\"",
        Verdict::of(n * 2 < of),
        &format!(
            "Q-learning converges in {n} of {of} α = 1 cells (in most seeds); in a deterministic grid α = 1 takes each sample in full, which is exact."
        ),
    );
    // γ = 1
    // Table 2's row only: Table 1's "γ 1" row holds Table 2's γ 0.3 times
    let table2 = runs.iter().filter(|r| r.table.name == "Table 2").flat_map(|r| r.q.cells.iter());
    let (n, of) = converged_cells(table2.filter(|c| c.gamma == 1.0 && c.alpha < 1.0));
    claim(
        out,
        "γ = 1",
        "5–12.5 hours at every α < 1 (Table 2's γ 1 row)",
        if of == 0 { Verdict::NotTestable } else { Verdict::of(n * 2 < of) },
        &format!("Q-learning converges in {n} of {of} γ = 1 cells with α < 1."),
    );
    // γ = 0
    let (n, of) = converged_cells(q_cells(None, Some(0.0)));
    claim(
        out,
        "γ = 0",
        "\"long time\" at every α (Table 1's γ 0 row)",
        if of == 0 { Verdict::NotTestable } else { Verdict::of(n * 2 < of) },
        &format!(
            "Q-learning converges in {n} of {of} γ = 0 cells: with no discount to carry the target's value back, only the cells next to it learn."
        ),
    );
    near_one(out, runs);
    alpha_trend(out, runs);
    fastest(out, runs);
    smooth_pairs(out, runs);
    q_faster(out, runs);
    smoother(out, runs);
    claim(
        out,
        "Table 1 against Table 2",
        "Table 1's γ 1 and γ 0.95 rows are exactly Table 2's γ 0.3 and 0.4 rows, while Table 2's γ 1 row is 5–7 hours",
        Verdict::Stated,
        "both tables are run as labelled and reported as printed; the γ = 1 verdict reads Table 2's row only, so no time of the paper is counted twice.",
    );
}

fn near_one(out: &mut String, runs: &[Rerun]) {
    let mut parts = Vec::new();
    let mut agree = 0;
    for r in runs {
        let below_one: Vec<f64> = r.table.gammas.iter().copied().filter(|&g| g < 1.0).collect();
        let (Some(hi), Some(lo)) =
            (below_one.iter().copied().reduce(f64::max), below_one.iter().copied().reduce(f64::min))
        else {
            continue;
        };
        // a row's cells that converge (most seeds), and their median episodes
        let row = |g: f64| {
            let mut v: Vec<u64> =
                r.q.cells.iter().filter(|c| c.gamma == g && c.converged >= 0.5).map(|c| c.episodes).collect();
            v.sort_unstable();
            let cells = r.q.cells.iter().filter(|c| c.gamma == g).count();
            (v.len(), cells, v.get(v.len() / 2).copied())
        };
        let (h, l) = (row(hi), row(lo));
        let faster = h.0 > l.0 || (h.0 == l.0 && matches!((h.2, l.2), (Some(a), Some(b)) if a < b));
        agree += usize::from(faster);
        let said = |x: (usize, usize, Option<u64>)| match x.2 {
            Some(e) => format!("{} of {} cells converge, median {e} episodes", x.0, x.1),
            None => format!("0 of {} cells converge", x.1),
        };
        parts.push(format!("{}: at γ {hi} {}; at γ {lo} {}", r.table.name, said(h), said(l)));
    }
    claim(
        out,
        "γ near 1 learns faster",
        "γ near 1 learns to seek the reward",
        Verdict::of(agree * 2 > parts.len()),
        &format!("Q-learning's highest γ below 1 against its lowest, {}.", parts.join("; ")),
    );
}

fn alpha_trend(out: &mut String, runs: &[Rerun]) {
    let mut parts = Vec::new();
    let mut same = 0;
    let mut judged = 0;
    for r in runs {
        let f = fit(&r.table, &r.q);
        if let (Some(p), Some(o)) = f.alpha_trend {
            judged += 1;
            same += usize::from(p.signum() == o.signum());
            parts.push(format!("{}: paper {p:+.2}, ours {o:+.2}", r.table.name));
        }
    }
    let verdict = if judged == 0 { Verdict::NotTestable } else { Verdict::of(same * 2 > judged) };
    claim(
        out,
        "The α trend",
        "times change with α as its tables show (ρ of time with α, mean over rows)",
        verdict,
        &format!("the sign agrees in {same} of {judged} tables: {}.", parts.join("; ")),
    );
}

fn fastest(out: &mut String, runs: &[Rerun]) {
    let mut parts = Vec::new();
    let mut near = 0;
    for r in runs {
        let t = &r.table;
        let paper_best = (0..t.gammas.len())
            .flat_map(|row| (0..t.alphas.len()).map(move |c| (row, c)))
            .filter_map(|(row, c)| t.times[row][c].seconds().map(|s| (s, row, c)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let Some((_, row, c)) = paper_best else { continue };
        let ours = r.q.cell(row, c).wall_ms;
        let mut all: Vec<f64> = r.q.cells.iter().filter(|c| c.converged >= 0.5).map(|c| c.wall_ms).collect();
        all.sort_by(f64::total_cmp);
        let rank = all.iter().filter(|&&m| m < ours).count();
        let share = 100.0 * rank as f64 / all.len().max(1) as f64;
        near += usize::from(share <= 25.0);
        parts.push(format!(
            "{}: the paper's fastest (α {}, γ {}) is faster here than {:.0} % of our cells",
            t.name,
            t.alphas[c],
            t.gammas[row],
            100.0 - share
        ));
    }
    claim(
        out,
        "The fastest cells",
        "the fastest cells of each table",
        Verdict::of(near * 2 > parts.len()),
        &format!("{} (agree: in our fastest quarter).", parts.join("; ")),
    );
}

fn smooth_pairs(out: &mut String, runs: &[Rerun]) {
    let mut parts = Vec::new();
    let (mut smooth, mut pairs) = (0, 0);
    for r in runs.iter().filter(|r| r.table.name != "Table 1") {
        for &(a, g) in qmaze::paper::smooth_pairs(r.table.maze) {
            let Some(c) = cell_at(r, &r.q, a, g) else { continue };
            pairs += 1;
            let share = c.classes.get(Smoothness::Smooth.name()).copied().unwrap_or(0.0);
            smooth += usize::from(c.smoothness == Smoothness::Smooth);
            parts.push(format!(
                "{} (α {a}, γ {g}): smooth in {:.0} % of the seeds, most often {} ({:.0} %)",
                r.table.maze,
                100.0 * share,
                c.smoothness,
                100.0 * c.class_share()
            ));
        }
    }
    let never = runs.iter().filter(|r| r.table.name == "Table 2").find_map(|r| {
        let a = qmaze::paper::never_smooth_alpha(r.table.maze)?;
        let smooth_at = r.q.cells.iter().filter(|c| c.alpha == a && c.smoothness == Smoothness::Smooth).count();
        Some(format!(
            " On open α {a} is \"without smoothing\" at every γ in the paper; here {smooth_at} of its cells are smooth."
        ))
    });
    let verdict = if pairs == 0 { Verdict::NotTestable } else { Verdict::of(smooth * 2 > pairs) };
    claim(
        out,
        "Smooth pairs",
        "on open (α 0.1, γ 0.9), (0.2, 0.8), (0.4, 0.4), (0.5, 0.5); on close and random (0.2, 0.8), (0.4, 0.6), (0.5, 0.5), (0.6, 0.4), each on the maze it names them for",
        verdict,
        &format!(
            "{smooth} of {pairs} pairs are smooth in most seeds with Q-learning: {}.{}",
            parts.join("; "),
            never.unwrap_or_default()
        ),
    );
}

fn q_faster(out: &mut String, runs: &[Rerun]) {
    let (mut fewer_steps, mut faster, mut both) = (0, 0, 0);
    for r in runs {
        for (q, i) in r.q.cells.iter().zip(&r.improved.cells) {
            if q.converged > 0.5 && i.converged > 0.5 {
                both += 1;
                fewer_steps += usize::from(i.steps < q.steps);
                faster += usize::from(i.wall_ms < q.wall_ms);
            }
        }
    }
    claim(
        out,
        "Q faster in time",
        "plain Q-learning takes less time than improved, though improved needs fewer steps",
        Verdict::of(faster * 2 < both),
        &format!(
            "of the {both} cells where both converge, improved needs fewer environment steps in {fewer_steps} and less wall time in {faster} (each of its steps costs 1 + 5 backups)."
        ),
    );
}

fn smoother(out: &mut String, runs: &[Rerun]) {
    let share = |s: &Sweep| {
        let v: Vec<f64> =
            s.cells.iter().map(|c| c.classes.get(Smoothness::Smooth.name()).copied().unwrap_or(0.0)).collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let (q, i): (Vec<f64>, Vec<f64>) = runs.iter().map(|r| (share(&r.q), share(&r.improved))).unzip();
    let (q, i) = (q.iter().sum::<f64>() / q.len().max(1) as f64, i.iter().sum::<f64>() / i.len().max(1) as f64);
    claim(
        out,
        "Improved's path smoother and shorter",
        "improved Q-learning's paths are smoother and shorter",
        Verdict::of(i > q),
        &format!(
            "smooth in {:.0} % of improved's runs against {:.0} % of Q-learning's; shorter is not testable under the shortest rule, where both stop on a shortest path (use --until stable).",
            100.0 * i,
            100.0 * q
        ),
    );
}
