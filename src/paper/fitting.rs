//! `qmaze paper --fit`: which reading of the paper's vague parts reproduces its tables best.
//! Every reward reading × stopping rule is rerun; per table, Spearman's ρ of the paper's times
//! with our median episodes (machine-independent) and wall times, and how often our class is
//! the paper's label (Table 1's labels, and the prose labels under Tables 2–4). The reading
//! with the highest mean ρ of episodes is the one the main report then uses; each mean comes
//! with a 95 % bootstrap interval over the seeds, and the report says when readings cannot be
//! told apart or none fits.

use std::fmt::Write as _;

use crate::learn::Until;
use crate::maze::reading::Reading;
use crate::paper::fit::{fit, mean};

use super::report::Rerun;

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
    /// The mean over tables of ρ with our episodes (a table without one is left out: n/a);
    /// `None` when no table has one.
    pub mean_rho: Option<f64>,
    /// Its 95 % interval over the seeds: the 2.5th and 97.5th percentiles of the mean over
    /// [`RESAMPLES`] resamples of the seeds (the same resample for every cell).
    pub interval: Option<(f64, f64)>,
}

/// Bootstrap resamples of the seeds.
pub const RESAMPLES: usize = 1000;

/// A mean ρ "fits" the paper's times from here up (a strong rank agreement).
pub const FITS: f64 = 0.5;

/// The 95 % interval of the mean ρ of episodes over the tables of `runs` that have one
/// (`with`), resampling the seeds (seeded, so the report is the same each time; a resample
/// in which one of those tables has no spread is left out); `None` with fewer than 2 seeds.
fn interval(runs: &[Rerun], with: &[bool]) -> Option<(f64, f64)> {
    use rand::{RngExt, SeedableRng};
    let seeds = usize::try_from(runs.first()?.q.seeds).ok().filter(|&n| n >= 2)?;
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(1);
    let mut means: Vec<f64> = (0..RESAMPLES)
        .filter_map(|_| {
            let picks: Vec<usize> = (0..seeds).map(|_| rng.random_range(0..seeds)).collect();
            let rhos: Option<Vec<f64>> = runs
                .iter()
                .zip(with)
                .filter(|(_, w)| **w)
                .map(|(r, _)| crate::paper::fit::rho_episodes_resampled(&r.table, &r.q, &picks))
                .collect();
            mean(&rhos?)
        })
        .collect();
    means.sort_by(f64::total_cmp);
    let at = |q: f64| means[((means.len() - 1) as f64 * q).round() as usize];
    (!means.is_empty()).then(|| (at(0.025), at(0.975)))
}

/// How `runs` fit the paper.
#[must_use]
pub fn score(runs: &[Rerun]) -> Score {
    let (prose, paper_tables) = (crate::paper::prose_labels(), crate::paper::tables());
    let mut tables = Vec::new();
    let (mut matched, mut judged) = (0, 0);
    for r in runs {
        let f = fit(&r.table, &r.q);
        tables.push((r.table.name, f.rho_episodes, f.rho_time));
        let t = &r.table;
        if let Some(paths) = &t.paths {
            for (row, labels) in paths.iter().enumerate() {
                for (col, label) in labels.iter().enumerate() {
                    if let Some(want) = crate::paper::class_of(label) {
                        judged += 1;
                        matched += usize::from(r.q.cell(row, col).smoothness == want);
                    }
                }
            }
        } else {
            for label in prose.iter().filter(|l| l.table == t.name) {
                if crate::paper::left_out(label, &paper_tables, &prose).is_some() {
                    continue;
                }
                let (Some(col), Some(row), Some(want)) = (
                    t.alphas.iter().position(|&x| x == label.alpha),
                    t.gammas.iter().position(|&x| x == label.gamma),
                    crate::paper::class_of(label.label),
                ) else {
                    continue;
                };
                judged += 1;
                matched += usize::from(r.q.cell(row, col).smoothness == want);
            }
        }
    }
    let mean_rho = mean(&tables.iter().filter_map(|t| t.1).collect::<Vec<_>>());
    let with: Vec<bool> = tables.iter().map(|t| t.1.is_some()).collect();
    Score { tables, labels: (matched, judged), mean_rho, interval: interval(runs, &with) }
}

/// The index of the best of `scores` (the highest mean ρ, n/a lowest; the first of equals).
#[must_use]
pub fn best(scores: &[Score]) -> usize {
    let key = |s: &Score| s.mean_rho.unwrap_or(f64::NEG_INFINITY);
    let mut k = 0;
    for (i, s) in scores.iter().enumerate() {
        if key(s) > key(&scores[k]) {
            k = i;
        }
    }
    k
}

/// What the fit says in words: whether the best reading can be told apart from the others
/// (their intervals do not overlap its own) and whether any reading fits (a mean ρ of
/// [`FITS`] or more, its interval above 0).
#[must_use]
pub fn judgement(scores: &[Score]) -> String {
    let k = best(scores);
    let name = |i: usize| format!("`{} / {}`", READINGS[i].0.name(), READINGS[i].1.name());
    let others = || (0..scores.len()).filter(move |&i| i != k);
    // a reading with no interval (n/a) is not told apart, but it overlaps nothing
    let overlap: Vec<String> = others()
        .filter(|&i| match (scores[k].interval, scores[i].interval) {
            (Some((lo, hi)), Some((lo2, hi2))) => lo <= hi2 && lo2 <= hi,
            _ => false,
        })
        .map(name)
        .collect();
    let unknown: Vec<String> = others().filter(|&i| scores[i].interval.is_none()).map(name).collect();
    let apart = match (scores[k].interval, overlap.is_empty(), unknown.is_empty()) {
        (None, ..) => format!(
            "The readings cannot be told apart: {} has no 95 % interval over the seeds (n/a), so the choice among them is not the data's.",
            name(k)
        ),
        (Some(_), true, true) => format!(
            "{} is told apart from every other reading: its 95 % interval over the seeds overlaps none of theirs.",
            name(k)
        ),
        (Some(_), true, false) => format!(
            "{} is told apart from the readings with an interval (its 95 % interval over the seeds overlaps none of theirs); {} {} none (n/a).",
            name(k),
            unknown.join(", "),
            if unknown.len() == 1 { "has" } else { "have" }
        ),
        (Some(_), false, _) => {
            let na = if unknown.is_empty() {
                String::new()
            } else {
                format!(
                    " ({} {} no interval, n/a)",
                    unknown.join(", "),
                    if unknown.len() == 1 { "has" } else { "have" }
                )
            };
            format!(
                "The readings cannot be told apart: the 95 % interval over the seeds of {} overlaps that of {}{na}, so the choice among them is not the data's.",
                name(k),
                overlap.join(", ")
            )
        }
    };
    let best = &scores[k];
    let fits = match (best.mean_rho, best.interval) {
        (None, _) => String::from("No reading fits: no table has a correlation to judge (n/a)."),
        (Some(m), Some((lo, _))) if m >= FITS && lo > 0.0 => {
            format!("The best reading fits the paper's times in rank: mean ρ {m:+.2}, its interval above 0.")
        }
        (Some(m), i) => {
            let why = i.map_or_else(String::new, |(lo, hi)| format!(" (95 % interval {lo:+.2} to {hi:+.2})"));
            format!(
                "No reading fits the paper's times: the best mean ρ is {m:+.2}{why}, below {FITS:.1}{}.",
                if i.is_some_and(|(lo, _)| lo <= 0.0) {
                    " and not told apart from no relation at all (its interval includes 0)"
                } else {
                    ""
                }
            )
        }
    };
    format!("{apart} {fits}")
}

/// The fit section of the report.
#[must_use]
pub fn section(scores: &[Score]) -> String {
    let rho = |v: Option<f64>| v.map_or_else(|| "n/a".to_owned(), |r| format!("{r:+.2}"));
    let mut out = String::from("## Which reading fits the paper (`--fit`)\n\n");
    let names: Vec<&str> = scores.first().map(|s| s.tables.iter().map(|t| t.0).collect()).unwrap_or_default();
    let _ = writeln!(
        out,
        "Each reading reruns every table (Q-learning's medians). Per table: Spearman's ρ of the paper's times with our episodes / with our wall times; then how often our class is the paper's label (Table 1's labels, the prose labels under Tables 2–4), and the mean ρ of episodes, by which the best is chosen.\n"
    );
    let _ = writeln!(out, "| rewards | until | {} | labels | mean ρ | 95 % interval |", names.join(" | "));
    let _ = writeln!(out, "|---|---|{}---|---|---|", "---|".repeat(names.len()));
    for ((reading, until), s) in READINGS.iter().zip(scores) {
        let cells: Vec<String> = s.tables.iter().map(|t| format!("{} / {}", rho(t.1), rho(t.2))).collect();
        let interval = s.interval.map_or_else(|| "n/a".to_owned(), |(lo, hi)| format!("{lo:+.2} to {hi:+.2}"));
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} of {} | {} | {interval} |",
            reading.name(),
            until.name(),
            cells.join(" | "),
            s.labels.0,
            s.labels.1,
            rho(s.mean_rho)
        );
    }
    let k = best(scores);
    let (reading, until) = READINGS[k];
    let _ = writeln!(
        out,
        "\nA table without a correlation (n/a: too few cells, or no spread) is left out of the mean, not counted as 0.\n\n**Best reading: `--rewards {} --until {}`** (mean ρ {}); the report below is rerun with it. {}\n",
        reading.name(),
        until.name(),
        rho(scores[k].mean_rho),
        judgement(scores)
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(mean_rho: Option<f64>, interval: Option<(f64, f64)>) -> Score {
        Score { tables: Vec::new(), labels: (0, 0), mean_rho, interval }
    }

    #[test]
    fn the_fit_says_when_readings_cannot_be_told_apart_or_none_fits() {
        // the paper's case: means +0.04 and +0.0375 with overlapping intervals, all below 0.5
        let close = [
            score(Some(0.04), Some((-0.10, 0.18))),
            score(Some(0.0375), Some((-0.12, 0.17))),
            score(Some(-0.11), Some((-0.30, 0.05))),
            score(None, None),
        ];
        assert_eq!(best(&close), 0);
        let said = judgement(&close);
        assert!(said.contains("cannot be told apart") && said.contains("`step-cost / stable`"), "{said}");
        assert!(said.contains("No reading fits") && said.contains("includes 0"), "{said}");
        // one reading well above the others, and strong
        let clear = [
            score(Some(0.2), Some((0.1, 0.3))),
            score(Some(0.8), Some((0.7, 0.9))),
            score(Some(0.1), Some((0.0, 0.2))),
            score(Some(0.3), Some((0.2, 0.4))),
        ];
        assert_eq!(best(&clear), 1);
        let said = judgement(&clear);
        assert!(said.contains("is told apart from every other") && said.contains("fits the paper's times"), "{said}");
        // a reading with no correlation at all is never the best
        assert_eq!(best(&[score(None, None), score(Some(-0.5), Some((-0.6, -0.4)))]), 1);
        // an n/a interval is never said to overlap: it is named as having none
        let said = judgement(&close);
        let na = READINGS[3];
        let na = format!("`{} / {}`", na.0.name(), na.1.name());
        assert!(!said.contains(&format!("overlaps that of `step-cost / stable`, {na}")), "{said}");
        assert!(said.contains(&format!("{na} has no interval, n/a")), "{said}");
        let apart = [score(Some(0.8), Some((0.7, 0.9))), score(Some(0.1), Some((0.0, 0.2))), score(None, None)];
        let said = judgement(&apart[..]);
        assert!(
            said.contains("is told apart from the readings with an interval") && said.contains("none (n/a)"),
            "{said}"
        );
    }
}
