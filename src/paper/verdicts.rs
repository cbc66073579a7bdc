//! The report's judgement: per table, the paper's times set against ours (ratios and rank
//! correlations); then each of the paper's claims with a verdict — agree, disagree, not testable
//! — and the numbers behind it, under each reading of rewards and stopping rule that was run.
//! A verdict on time is judged on wall time only with at least [`MIN_TIMINGS`] timings a cell.

use std::fmt::Write as _;

use crate::metrics::Smoothness;
use crate::paper::fit::{Fit, fit};
use crate::sweep::{Cell, Sweep};

use crate::learn::Until;

use super::report::{Rerun, Setting};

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

/// The fewest timings a cell needs (one a seed) for a verdict on wall time; with fewer, a
/// verdict on time is judged on backups (machine-independent) instead.
pub const MIN_TIMINGS: u64 = 5;

/// What the claims are judged on: one reading's reruns.
pub struct Ctx<'a> {
    /// The tables, rerun.
    pub runs: &'a [Rerun],
    /// Seeds a cell: the timings behind each median wall time.
    pub seeds: u64,
    /// The stopping rule the runs used.
    pub until: Until,
}

impl Ctx<'_> {
    const fn timed(&self) -> bool {
        self.seeds >= MIN_TIMINGS
    }

    /// What a verdict on time is judged on, in words.
    fn time_basis(&self) -> String {
        if self.timed() {
            format!("judged on wall time, each cell's median of {} timings (one a seed)", self.seeds)
        } else {
            format!(
                "judged on backups (each cell's median), not wall time: {} timings a cell are fewer than {MIN_TIMINGS} (--seeds {MIN_TIMINGS} or more judges wall time)",
                self.seeds
            )
        }
    }

    /// A cell's cost in time: its median wall time, or its median backups.
    fn cost(&self, c: &Cell) -> f64 {
        if self.timed() { c.wall_ms } else { c.backups as f64 }
    }

    fn q_cells(&self) -> impl Iterator<Item = &Cell> {
        self.runs.iter().flat_map(|r| r.q.cells.iter())
    }
}

/// A reading of rewards and stopping rule, and its reruns to judge.
pub type JudgedReading<'a> = (Setting, Ctx<'a>);

/// A claim's verdict and the numbers behind it.
pub struct Judged {
    verdict: Verdict,
    numbers: String,
}

fn judged(verdict: Verdict, numbers: String) -> Judged {
    Judged { verdict, numbers }
}

/// One of the paper's claims: its name, what the paper says, and how it is judged.
struct Claim {
    name: &'static str,
    paper: &'static str,
    judge: fn(&Ctx<'_>) -> Judged,
}

const CLAIMS: &[Claim] = &[
    Claim { name: "α = 1", paper: "5–15 hours, or \"long time\"", judge: alpha_one },
    Claim {
        name: "γ = 1",
        paper: "5.21–7 hours at every α < 1, 15 hours at α 1 (Table 2's γ 1 row)",
        judge: gamma_one,
    },
    Claim { name: "γ = 0", paper: "\"long time\" at every α (Table 1's γ 0 row)", judge: gamma_zero },
    Claim { name: "γ near 1 learns faster", paper: "γ near 1 learns to seek the reward", judge: near_one },
    Claim {
        name: "The α trend",
        paper: "times change with α as its tables show (ρ of time with α, mean over rows)",
        judge: alpha_trend,
    },
    Claim { name: "The fastest cells", paper: "the fastest cells of each table", judge: fastest },
    Claim {
        name: "Smooth pairs",
        paper: "on open (α 0.1, γ 0.9), (0.2, 0.8), (0.4, 0.4), (0.5, 0.5); on close and random (0.2, 0.8), (0.4, 0.6), (0.5, 0.5), (0.6, 0.4), each on the maze it names them for",
        judge: smooth_pairs,
    },
    Claim {
        name: "Winding pairs",
        paper: "a winding path at the 15 pairs its prose names (open α 0.4 at γ 0.8, 0.9; close α 0.2, 0.4, 0.6 at γ 0.8, 0.9, 0.95; random α 0.2, 0.5 at γ 0.9, 0.95)",
        judge: winding_pairs,
    },
    Claim {
        name: "Pairs without smoothing",
        paper: "no smoothing at the 24 pairs its prose names (open α 0.6 at γ 0.1 to 0.9; close α 0.4, 0.5, 0.6 at γ 0.3, 0.1, α 0.5 at γ 0.8, 0.9, α 0.9 at γ 0.5, 0.4, 0.3, 0.1; random α 0.2 at γ 0.6, 0.5, 0.4)",
        judge: without_pairs,
    },
    Claim {
        name: "The prose labels",
        paper: "51 labels of (α, γ) pairs in the prose under Tables 2–4",
        judge: labels_left_out,
    },
    Claim {
        name: "Close (α 0.2, γ 0.8): winding and smooth",
        paper: "the prose under Table 3 names (0.2, 0.8) both among the winding pairs and among the smooth ones",
        judge: contradiction,
    },
    Claim {
        name: "Keep α and γ apart",
        paper: "keep the α and γ differences intact to prevent leaving the shortest path",
        judge: keep_apart,
    },
    Claim {
        name: "Smooth paths take less time",
        paper: "the algorithm takes less time for a smooth path than for one without smoothing or winding",
        judge: smooth_faster,
    },
    Claim {
        name: "Q faster in time",
        paper: "plain Q-learning takes less time than improved (its results; the steps each needs are ours to count)",
        judge: q_faster,
    },
    Claim {
        name: "Improved marginally faster",
        paper: "the conclusion: improved's path search time was marginally faster than Q-learning's (against its results' \"Q faster\")",
        judge: marginally_faster,
    },
    Claim { name: "Improved's path smoother", paper: "improved Q-learning's paths are smoother", judge: smoother },
    Claim { name: "Improved's path shorter", paper: "improved Q-learning's paths are shorter", judge: shorter },
    Claim {
        name: "Table 1 against Table 2",
        paper: "Table 1's γ 1 and γ 0.95 rows are exactly Table 2's γ 0.3 and 0.4 rows, while Table 2's γ 1 row is 5–7 hours",
        judge: tables_one_two,
    },
];

/// Every claim with its verdict under `readings[chosen]`, with the numbers; where more than one
/// reading was run, each verdict says whether it depends on the reading, and how.
pub fn claims(out: &mut String, readings: &[JudgedReading<'_>], chosen: usize) {
    let name = |s: &Setting| format!("{} / {}", s.0.name(), s.1.name());
    if readings.len() == 1 {
        let _ = writeln!(
            out,
            "Each verdict is under `{}` only; `--fit` gives each under every reading of rewards and stopping rule.\n",
            name(&readings[0].0)
        );
    }
    for c in CLAIMS {
        let j = (c.judge)(&readings[chosen].1);
        let _ = write!(
            out,
            "- **{}** — verdict: **{}**. The paper: {}. Here: {}",
            c.name,
            j.verdict.word(),
            c.paper,
            j.numbers
        );
        if readings.len() > 1 && j.verdict != Verdict::Stated {
            let mut by: Vec<(Verdict, Vec<String>)> = Vec::new();
            for (setting, ctx) in readings {
                let v = (c.judge)(ctx).verdict;
                match by.iter_mut().find(|(w, _)| *w == v) {
                    Some((_, names)) => names.push(name(setting)),
                    None => by.push((v, vec![name(setting)])),
                }
            }
            if by.len() == 1 {
                let _ = write!(out, " The same verdict under every reading.");
            } else {
                let parts: Vec<String> =
                    by.iter().map(|(v, names)| format!("{} under {}", v.word(), names.join(", "))).collect();
                let _ = write!(out, " The verdict depends on the reading: {}.", parts.join("; "));
            }
        }
        out.push('\n');
    }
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

/// "Most of these cells do not converge" as a verdict (none to judge: not testable).
fn mostly_not((n, of): (usize, usize)) -> Verdict {
    if of == 0 { Verdict::NotTestable } else { Verdict::of(n * 2 < of) }
}

fn alpha_one(ctx: &Ctx<'_>) -> Judged {
    let (n, of) = converged_cells(ctx.q_cells().filter(|c| c.alpha == 1.0));
    judged(
        mostly_not((n, of)),
        format!(
            "Q-learning converges in {n} of {of} α = 1 cells (in most seeds); in a deterministic grid α = 1 takes each sample in full, which is exact."
        ),
    )
}

fn gamma_one(ctx: &Ctx<'_>) -> Judged {
    // Table 2's row only: Table 1's "γ 1" row holds Table 2's γ 0.3 times
    let table2 = ctx.runs.iter().filter(|r| r.table.name == "Table 2").flat_map(|r| r.q.cells.iter());
    let (n, of) = converged_cells(table2.filter(|c| c.gamma == 1.0 && c.alpha < 1.0));
    judged(mostly_not((n, of)), format!("Q-learning converges in {n} of {of} γ = 1 cells with α < 1."))
}

fn gamma_zero(ctx: &Ctx<'_>) -> Judged {
    let (n, of) = converged_cells(ctx.q_cells().filter(|c| c.gamma == 0.0));
    judged(
        mostly_not((n, of)),
        format!(
            "Q-learning converges in {n} of {of} γ = 0 cells: with no discount to carry the target's value back, only the cells next to it learn."
        ),
    )
}

fn near_one(ctx: &Ctx<'_>) -> Judged {
    let mut parts = Vec::new();
    let mut agree = 0;
    for r in ctx.runs {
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
    judged(
        Verdict::of(agree * 2 > parts.len()),
        format!("Q-learning's highest γ below 1 against its lowest, {}.", parts.join("; ")),
    )
}

fn alpha_trend(ctx: &Ctx<'_>) -> Judged {
    let mut parts = Vec::new();
    let (mut same, mut judged_tables) = (0, 0);
    for r in ctx.runs {
        let f = fit(&r.table, &r.q);
        let ours = if ctx.timed() { f.alpha_trend.1 } else { f.alpha_trend_episodes };
        if let (Some(p), Some(o)) = (f.alpha_trend.0, ours) {
            judged_tables += 1;
            same += usize::from(p.signum() == o.signum());
            parts.push(format!("{}: paper {p:+.2}, ours {o:+.2}", r.table.name));
        }
    }
    let basis = if ctx.timed() {
        format!("ours in wall time, each cell's median of {} timings", ctx.seeds)
    } else {
        format!("ours in episodes: {} timings a cell are fewer than {MIN_TIMINGS}", ctx.seeds)
    };
    let verdict = if judged_tables == 0 { Verdict::NotTestable } else { Verdict::of(same * 2 > judged_tables) };
    judged(verdict, format!("the sign agrees in {same} of {judged_tables} tables ({basis}): {}.", parts.join("; ")))
}

fn fastest(ctx: &Ctx<'_>) -> Judged {
    let mut parts = Vec::new();
    let mut near = 0;
    for r in ctx.runs {
        let t = &r.table;
        let paper_best = (0..t.gammas.len())
            .flat_map(|row| (0..t.alphas.len()).map(move |c| (row, c)))
            .filter_map(|(row, c)| t.times[row][c].seconds().map(|s| (s, row, c)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let Some((_, row, c)) = paper_best else { continue };
        let ours = ctx.cost(r.q.cell(row, c));
        let all: Vec<f64> = r.q.cells.iter().filter(|c| c.converged >= 0.5).map(|c| ctx.cost(c)).collect();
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
    judged(
        Verdict::of(near * 2 > parts.len()),
        format!("{} (agree: in our fastest quarter; {}).", parts.join("; "), ctx.time_basis()),
    )
}

/// The paper's labels `label` that can be judged, each with its rerun cell (Q-learning's).
fn labelled<'a>(ctx: &Ctx<'a>, label: &str) -> Vec<(&'a Rerun, crate::paper::ProseLabel, &'a Cell)> {
    let (all, tables) = (crate::paper::prose_labels(), crate::paper::tables());
    all.iter()
        .filter(|l| l.label == label && crate::paper::left_out(l, &tables, &all).is_none())
        .filter_map(|l| {
            let r = ctx.runs.iter().find(|r| r.table.name == l.table)?;
            Some((r, *l, cell_at(r, &r.q, l.alpha, l.gamma)?))
        })
        .collect()
}

/// How the pairs the paper gives `label` come out here: how many are its class in most seeds,
/// and each pair's share.
fn pairs_verdict(ctx: &Ctx<'_>, label: &str) -> Judged {
    let Some(class) = crate::paper::class_of(label) else {
        return judged(Verdict::NotTestable, format!("\"{label}\" is no class of ours."));
    };
    let pairs = labelled(ctx, label);
    let hits = pairs.iter().filter(|(_, _, c)| c.smoothness == class).count();
    let each: Vec<String> = pairs
        .iter()
        .map(|(r, l, c)| {
            let share = c.classes.get(class.name()).copied().unwrap_or(0.0);
            format!(
                "{} (α {}, γ {}): {} {:.0} %, most often {} ({:.0} %)",
                r.table.maze,
                l.alpha,
                l.gamma,
                class.name(),
                100.0 * share,
                c.smoothness,
                100.0 * c.class_share()
            )
        })
        .collect();
    let verdict = if pairs.is_empty() { Verdict::NotTestable } else { Verdict::of(hits * 2 > pairs.len()) };
    judged(
        verdict,
        format!(
            "{hits} of {} pairs are {} in most seeds with Q-learning: {}.",
            pairs.len(),
            class.name(),
            each.join("; ")
        ),
    )
}

fn smooth_pairs(ctx: &Ctx<'_>) -> Judged {
    pairs_verdict(ctx, "smoothing")
}

fn winding_pairs(ctx: &Ctx<'_>) -> Judged {
    if ctx.until == Until::Shortest {
        return judged(
            Verdict::NotTestable,
            String::from(
                "under the shortest rule every run that converges stops on a shortest path, so none ends winding; judged under `--until stable` (`--fit` runs it).",
            ),
        );
    }
    pairs_verdict(ctx, "winding path")
}

fn without_pairs(ctx: &Ctx<'_>) -> Judged {
    pairs_verdict(ctx, "without smoothing")
}

fn labels_left_out(_: &Ctx<'_>) -> Judged {
    let (all, tables) = (crate::paper::prose_labels(), crate::paper::tables());
    let out: Vec<String> = all
        .iter()
        .filter_map(|l| {
            crate::paper::left_out(l, &tables, &all)
                .map(|why| format!("{} (α {}, γ {}) \"{}\": {why}", l.table, l.alpha, l.gamma, l.label))
        })
        .collect();
    judged(
        Verdict::Stated,
        format!(
            "{} of {} are judged above (smooth, winding, without smoothing); left out: {}.",
            all.len() - out.len(),
            all.len(),
            out.join("; ")
        ),
    )
}

fn contradiction(ctx: &Ctx<'_>) -> Judged {
    let Some(r) = ctx.runs.iter().find(|r| r.table.name == "Table 3") else {
        return judged(Verdict::NotTestable, String::from("Table 3 was not rerun."));
    };
    let Some(c) = cell_at(r, &r.q, 0.2, 0.8) else {
        return judged(Verdict::NotTestable, String::from("Table 3 has no such cell."));
    };
    let share = |k: Smoothness| 100.0 * c.classes.get(k.name()).copied().unwrap_or(0.0);
    judged(
        Verdict::Stated,
        format!(
            "left out of the judging above; Q-learning's path there is most often {} ({:.0} % of the seeds): smooth in {:.0} %, winding in {:.0} %.",
            c.smoothness,
            100.0 * c.class_share(),
            share(Smoothness::Smooth),
            share(Smoothness::Winding)
        ),
    )
}

/// The share of a cell's seeds whose final greedy path is a shortest one.
fn on_shortest(c: &Cell) -> f64 {
    [Smoothness::Smooth, Smoothness::LessSmooth, Smoothness::WithoutSmoothing, Smoothness::Shortest]
        .iter()
        .map(|k| c.classes.get(k.name()).copied().unwrap_or(0.0))
        .sum()
}

fn keep_apart(ctx: &Ctx<'_>) -> Judged {
    let cells: Vec<&Cell> = ctx.q_cells().collect();
    let gap: Vec<f64> = cells.iter().map(|c| (c.alpha - c.gamma).abs()).collect();
    let share: Vec<f64> = cells.iter().map(|c| on_shortest(c)).collect();
    let r = crate::paper::fit::spearman(&gap, &share);
    let verdict = r.map_or(Verdict::NotTestable, |r| Verdict::of(r >= 0.3));
    judged(
        verdict,
        format!(
            "over Q-learning's {} cells, Spearman ρ of |α − γ| with the share of seeds ending on a shortest path is {} (agree: +0.30 or more).",
            cells.len(),
            rho(r)
        ),
    )
}

/// The median of `v` (sorted here), `None` when empty.
fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

fn smooth_faster(ctx: &Ctx<'_>) -> Judged {
    let converged: Vec<&Cell> = ctx.q_cells().filter(|c| c.converged >= 0.5).collect();
    let of = |smooth: bool| -> Vec<&Cell> {
        converged.iter().copied().filter(|c| (c.smoothness == Smoothness::Smooth) == smooth).collect()
    };
    let (smooth, rest) = (of(true), of(false));
    let cost = |v: &[&Cell]| median(v.iter().map(|c| ctx.cost(c)).collect());
    let steps = |v: &[&Cell]| median(v.iter().map(|c| c.steps as f64).collect());
    let (Some(a), Some(b)) = (cost(&smooth), cost(&rest)) else {
        return judged(
            Verdict::NotTestable,
            format!("{} converged cells are smooth and {} are not: nothing to compare.", smooth.len(), rest.len()),
        );
    };
    let unit = if ctx.timed() { "ms" } else { "backups" };
    judged(
        Verdict::of(a < b),
        format!(
            "Q-learning's {} cells whose path is smooth in most seeds take a median {a:.2} {unit} ({} steps), the {} others {b:.2} {unit} ({} steps); {}.",
            smooth.len(),
            steps(&smooth).unwrap_or(0.0),
            rest.len(),
            steps(&rest).unwrap_or(0.0),
            ctx.time_basis()
        ),
    )
}

/// The cells where both learners converge in most seeds: (Q's, improved's).
fn both_converged<'a>(ctx: &Ctx<'a>) -> Vec<(&'a Cell, &'a Cell)> {
    ctx.runs
        .iter()
        .flat_map(|r| r.q.cells.iter().zip(&r.improved.cells))
        .filter(|(q, i)| q.converged > 0.5 && i.converged > 0.5)
        .collect()
}

fn q_faster(ctx: &Ctx<'_>) -> Judged {
    let both = both_converged(ctx);
    let fewer_steps = both.iter().filter(|(q, i)| i.steps < q.steps).count();
    let faster = both.iter().filter(|(q, i)| i.wall_ms < q.wall_ms).count();
    let cheaper = both.iter().filter(|(q, i)| ctx.cost(i) < ctx.cost(q)).count();
    judged(
        Verdict::of(cheaper * 2 < both.len()),
        format!(
            "of the {} cells where both converge, improved needs fewer environment steps in {fewer_steps}, fewer backups in {} and less wall time in {faster} (each of its steps costs 1 + 5 backups); {}.",
            both.len(),
            both.iter().filter(|(q, i)| i.backups < q.backups).count(),
            ctx.time_basis()
        ),
    )
}

fn marginally_faster(ctx: &Ctx<'_>) -> Judged {
    let both = both_converged(ctx);
    let ratios: Vec<f64> =
        both.iter().filter(|(q, _)| ctx.cost(q) > 0.0).map(|(q, i)| ctx.cost(i) / ctx.cost(q)).collect();
    let Some(m) = median(ratios.clone()) else {
        return judged(Verdict::NotTestable, String::from("no cell where both converge."));
    };
    let (lo, hi) = (ratios.iter().copied().fold(f64::INFINITY, f64::min), ratios.iter().copied().fold(0.0, f64::max));
    judged(
        Verdict::of((0.8..1.0).contains(&m)),
        format!(
            "improved's time over Q-learning's, median {m:.2} (range {lo:.2}–{hi:.2}) over {} cells where both converge (agree: from 0.80 to under 1, faster by less than a fifth); {}.",
            ratios.len(),
            ctx.time_basis()
        ),
    )
}

/// The mean over `runs`' cells of `f`, for Q-learning and for improved.
fn mean_share(ctx: &Ctx<'_>, f: impl Fn(&Cell) -> f64) -> (f64, f64) {
    let of = |s: &Sweep| s.cells.iter().map(&f).sum::<f64>() / s.cells.len().max(1) as f64;
    let (q, i): (Vec<f64>, Vec<f64>) = ctx.runs.iter().map(|r| (of(&r.q), of(&r.improved))).unzip();
    let avg = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    (avg(&q), avg(&i))
}

fn smoother(ctx: &Ctx<'_>) -> Judged {
    let (q, i) = mean_share(ctx, |c| c.classes.get(Smoothness::Smooth.name()).copied().unwrap_or(0.0));
    judged(
        Verdict::of(i > q),
        format!("smooth in {:.0} % of improved's runs against {:.0} % of Q-learning's.", 100.0 * i, 100.0 * q),
    )
}

fn shorter(ctx: &Ctx<'_>) -> Judged {
    if ctx.until == Until::Shortest {
        return judged(
            Verdict::NotTestable,
            String::from(
                "under the shortest rule both stop on a shortest path; judged under `--until stable` (`--fit` runs it).",
            ),
        );
    }
    let (q, i) = mean_share(ctx, on_shortest);
    judged(
        Verdict::of(i > q),
        format!(
            "a shortest final path in {:.0} % of improved's runs against {:.0} % of Q-learning's (each run stopped once its greedy path was stable).",
            100.0 * i,
            100.0 * q
        ),
    )
}

fn tables_one_two(_: &Ctx<'_>) -> Judged {
    judged(
        Verdict::Stated,
        String::from(
            "both tables are run as labelled and reported as printed; the γ = 1 verdict reads Table 2's row only, so no time of the paper is counted twice.",
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::reading::Reading as Rewards;

    /// A cell at (α, γ) that converged in every seed, with `wall_ms`, `backups` and one class.
    fn cell(alpha: f64, gamma: f64, wall_ms: f64, backups: u64, class: Smoothness) -> Cell {
        Cell {
            alpha,
            gamma,
            seeds: 3,
            converged: 1.0,
            episodes: 10,
            episodes_range: (10, 10),
            steps: backups,
            steps_range: (backups, backups),
            backups,
            wall_ms,
            smoothness: class,
            classes: std::iter::once((class.name().to_owned(), 1.0)).collect(),
            extra_turns: None,
            runs: vec![10; 3],
        }
    }

    /// The paper's tables rerun: every cell `q` for Q-learning and `improved` for improved.
    fn reruns(q: impl Fn(f64, f64) -> Cell, improved: impl Fn(f64, f64) -> Cell) -> Vec<Rerun> {
        crate::paper::tables()
            .into_iter()
            .map(|table| {
                let sweep = |f: &dyn Fn(f64, f64) -> Cell| Sweep {
                    maze: table.maze.into(),
                    algorithm: "q".into(),
                    alphas: table.alphas.clone(),
                    gammas: table.gammas.clone(),
                    cells: table.gammas.iter().flat_map(|&g| table.alphas.iter().map(move |&a| f(a, g))).collect(),
                    seeds: 3,
                    shard: None,
                    settings: std::collections::BTreeMap::new(),
                };
                let (q, improved) = (sweep(&q), sweep(&improved));
                Rerun { table, q, improved }
            })
            .collect()
    }

    fn verdict_of(text: &str, claim: &str) -> String {
        let line = text.lines().find(|l| l.starts_with(&format!("- **{claim}** — verdict: **"))).expect("the claim");
        line.split("verdict: **").nth(1).and_then(|r| r.split("**").next()).unwrap_or_default().to_owned()
    }

    #[test]
    fn a_verdict_on_time_needs_five_timings_a_cell_else_it_is_judged_on_backups() {
        // improved takes more wall time (5 ms against 1) but fewer backups (50 against 100)
        let runs =
            reruns(|a, g| cell(a, g, 1.0, 100, Smoothness::Smooth), |a, g| cell(a, g, 5.0, 50, Smoothness::Smooth));
        let judge = |seeds| {
            let mut out = String::new();
            let ctx = Ctx { runs: &runs, seeds, until: Until::Shortest };
            claims(&mut out, &[((Rewards::StepCost, Until::Shortest), ctx)], 0);
            out
        };
        let (few, five) = (judge(3), judge(5));
        assert_eq!(verdict_of(&few, "Q faster in time"), "disagree", "on backups improved is cheaper");
        assert!(few.contains("judged on backups") && few.contains("3 timings a cell are fewer than 5"), "{few}");
        assert_eq!(verdict_of(&five, "Q faster in time"), "agree", "on wall time Q is faster");
        assert!(five.contains("each cell's median of 5 timings"), "{five}");
        // improved's time over Q's: 0.5 in backups is more than marginal; 5 in wall time is slower
        assert_eq!(verdict_of(&few, "Improved marginally faster"), "disagree");
        assert!(few.contains("median 0.50"), "{few}");
    }

    #[test]
    fn a_verdict_that_depends_on_the_reading_says_so() {
        // one reading's paths are winding at every cell, the other's smooth
        let winding =
            reruns(|a, g| cell(a, g, 1.0, 100, Smoothness::Winding), |a, g| cell(a, g, 1.0, 100, Smoothness::Winding));
        let smooth =
            reruns(|a, g| cell(a, g, 1.0, 100, Smoothness::Smooth), |a, g| cell(a, g, 1.0, 100, Smoothness::Smooth));
        let readings = [
            ((Rewards::StepCost, Until::Stable), Ctx { runs: &winding, seeds: 5, until: Until::Stable }),
            ((Rewards::Sparse, Until::Stable), Ctx { runs: &smooth, seeds: 5, until: Until::Stable }),
            ((Rewards::Sparse, Until::Shortest), Ctx { runs: &smooth, seeds: 5, until: Until::Shortest }),
        ];
        let mut out = String::new();
        claims(&mut out, &readings, 0);
        let line = out.lines().find(|l| l.starts_with("- **Winding pairs**")).expect("winding");
        assert_eq!(verdict_of(&out, "Winding pairs"), "agree", "every winding pair winding here: {line}");
        assert!(
            line.contains(
                "The verdict depends on the reading: agree under step-cost / stable; disagree under sparse / stable; not testable under sparse / shortest."
            ),
            "{line}"
        );
        // 14 of the 15: close (0.2, 0.8) is also called smooth, and left out
        assert!(line.contains("14 of 14 pairs are winding"), "{line}");
        // the smooth pairs: 11 judged (close's (0.2, 0.8) is left out), none smooth when winding
        assert!(out.contains("0 of 11 pairs are smooth"), "{out}");
        let labels = out.lines().find(|l| l.starts_with("- **The prose labels**")).expect("labels");
        assert!(labels.contains("47 of 51") && !labels.contains("under every reading"), "{labels}");
    }
}
