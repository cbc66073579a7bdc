//! The figures as a report: each with its source, settings and chart, a row per quantity with
//! the book's number beside qmaze's and whether it holds within the stated tolerance.

use std::fmt::Write as _;

use super::{Aima, CLIFF_EPISODES, Cliff, DYNA_SHORT, Dyna, Estimate, WINDY_EVERY, WINDY_STEPS, Windy};
use crate::svg::lines::{Chart, chart};

/// One figure of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// A short name, also the chart file's tag: `figure-6-4`.
    pub tag: &'static str,
    /// Its heading: `Figure 6.4: the cliff (Sutton and Barto, Example 6.6)`.
    pub title: String,
    /// The run's settings, in words.
    pub settings: String,
    /// The quantities.
    pub rows: Vec<Row>,
    /// Its chart (SVG), if it has one.
    pub svg: Option<String>,
}

/// One quantity of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// What is measured.
    pub quantity: String,
    /// The book's number (and where else it comes from).
    pub book: String,
    /// qmaze's.
    pub qmaze: String,
    /// The tolerance it is judged by, in words (`None`: shown beside the book's, not judged).
    pub within: Option<String>,
    /// Whether it holds (true where it is not judged).
    pub holds: bool,
}

impl Row {
    fn new(quantity: &str, book: &str, qmaze: String, within: &str, holds: bool) -> Self {
        Self { quantity: quantity.to_owned(), book: book.to_owned(), qmaze, within: Some(within.to_owned()), holds }
    }

    /// A quantity shown beside the book's and not judged (the book shows one run of it).
    fn shown(quantity: &str, book: &str, qmaze: String) -> Self {
        Self { quantity: quantity.to_owned(), book: book.to_owned(), qmaze, within: None, holds: true }
    }
}

/// How many of `xs` are `want`, as `9 of 10`.
fn share<T: PartialEq>(xs: &[T], want: &T) -> (usize, String) {
    let k = xs.iter().filter(|x| *x == want).count();
    (k, format!("{k} of {}", xs.len()))
}

/// Points `(k + 1, v)` of a per-episode curve.
fn by_episode(values: &[f64]) -> Vec<(f64, f64)> {
    values.iter().enumerate().map(|(k, &v)| ((k + 1) as f64, v)).collect()
}

impl Cliff {
    /// The figure: the two mean returns, the greedy paths, the curves.
    #[must_use]
    pub fn figure(&self) -> Figure {
        let near = |e: Estimate, want: f64| (e.mean - want).abs() <= 2.0 + 2.0 * e.se;
        let (q13, q_paths) = share(&self.paths[0], &Some(13));
        let longer = self.paths[1].iter().filter(|p| p.is_some_and(|n| n > 13)).count();
        let (from, to) = CLIFF_EPISODES;
        let rows = vec![
            Row::new(
                "Q-learning's online return, episodes 100–500",
                "about −50 (an independent rerun of the book's world: −50.0)",
                self.q.to_string(),
                "−50 ± 2 (and 2 standard errors)",
                near(self.q, -50.0),
            ),
            Row::new(
                "SARSA's online return, episodes 100–500",
                "about −25 (an independent rerun: −27.8)",
                self.sarsa.to_string(),
                "−28 ± 2 (and 2 standard errors)",
                near(self.sarsa, -28.0),
            ),
            Row::new(
                "Q-learning's greedy path: the 13 moves along the edge",
                "13 moves",
                format!("13 moves on {q_paths} seeds"),
                "every seed",
                q13 == self.paths[0].len(),
            ),
            Row::new(
                "SARSA's greedy path: longer, away from the edge",
                "17 moves (the safer path)",
                format!("longer than 13 on {longer} of {} seeds", self.paths[1].len()),
                "most seeds",
                2 * longer > self.paths[1].len(),
            ),
        ];
        let lines = vec![
            ("Q-learning".to_owned(), by_episode(&self.curves[0])),
            ("SARSA".to_owned(), by_episode(&self.curves[1])),
        ];
        let title = format!("Figure 6.4: the sum of rewards per episode, mean of {} seeds", self.seeds);
        let axes =
            Chart { title: &title, x: "episode", y: "sum of rewards during the episode", y_range: Some((-100.0, 0.0)) };
        Figure {
            tag: "figure-6-4",
            title: "Figure 6.4: the cliff (Sutton and Barto, Example 6.6)".to_owned(),
            settings: format!(
                "`--maze cliff`, α 0.5, ε 0.1, γ 1, {to} episodes, the online return of episodes {from}–{to} averaged per seed, then over seeds 1–{} (± its standard error)",
                self.seeds
            ),
            rows,
            svg: Some(chart(&axes, &lines)),
        }
    }
}

impl Windy {
    /// The figure: episodes completed in 8 000 time steps, the path, the curve.
    #[must_use]
    pub fn figure(&self) -> Figure {
        let done: Vec<f64> = self.completed.iter().map(|&c| c as f64).collect();
        let e = Estimate::of(&done);
        let (lo, hi) =
            (self.completed.iter().min().copied().unwrap_or(0), self.completed.iter().max().copied().unwrap_or(0));
        let (k15, _) = share(&self.paths, &Some(15));
        let reach = self.paths.iter().filter(|p| p.is_some()).count();
        let rows = vec![
            Row::new(
                "SARSA's episodes completed in 8 000 time steps",
                "about 170 (an independent rerun: 161, from 143 to 175)",
                format!("{e} (from {lo} to {hi})"),
                "150–175",
                (150.0..=175.0).contains(&e.mean),
            ),
            Row::new(
                "the shortest path",
                "15 moves",
                self.shortest.map_or_else(|| "none".to_owned(), |n| format!("{n} moves")),
                "exactly",
                self.shortest == Some(15),
            ),
            Row::shown(
                "SARSA's greedy path after 8 000 time steps",
                "15 moves (the book's one run)",
                format!(
                    "reaches G on {reach} of {} seeds, in 15 moves on {k15}; elsewhere the walk goes round a loop, most often a move that leaves the robot where it was: a cell's values still lie within a step of each other and α 0.5 keeps them swinging",
                    self.paths.len()
                ),
            ),
        ];
        let points: Vec<(f64, f64)> =
            self.curve.iter().enumerate().map(|(k, &c)| ((k as u64 * WINDY_EVERY) as f64, c)).collect();
        let title = format!("Figure 6.3: SARSA's episodes against time steps, mean of {} seeds", self.seeds);
        let axes = Chart { title: &title, x: "time steps", y: "episodes", y_range: None };
        Figure {
            tag: "figure-6-3",
            title: "Figure 6.3: the windy grid world (Sutton and Barto, Example 6.5)".to_owned(),
            settings: format!(
                "`--maze windy --algorithm sarsa`, α 0.5, ε 0.1, γ 1, Q₀ = 0, {WINDY_STEPS} time steps (`--max-steps`), seeds 1–{}",
                self.seeds
            ),
            rows,
            svg: Some(chart(&axes, &[("SARSA".to_owned(), points)])),
        }
    }
}

/// The figure of Figure 8.2's three curves (`curves`, one per planning step count).
#[must_use]
pub fn dyna_figure(curves: &[Dyna]) -> Figure {
    let book = |n: u32| match n {
        0 => 25.0,
        5 => 5.0,
        _ => 3.0,
    };
    let seeds = curves.first().map_or(0, |c| c.seeds);
    let rows = curves
        .iter()
        .map(|c| {
            let want = book(c.n);
            let holds = c.cut == 0 && c.short_at.is_some_and(|k| (k as f64 - want).abs() <= 0.3 * want);
            Row::new(
                &format!("n = {}: the first episode of {DYNA_SHORT} steps or fewer (mean)", c.n),
                &format!("about {want}"),
                c.short_at.map_or_else(|| "none in 50".to_owned(), |k| format!("episode {k}")),
                "± 30 %",
                holds,
            )
        })
        .collect();
    // the book's figure starts at episode 2: the first is a walk, the same for every n
    let lines: Vec<(String, Vec<(f64, f64)>)> = curves
        .iter()
        .map(|c| (format!("{} planning steps", c.n), by_episode(&c.steps).into_iter().skip(1).collect()))
        .collect();
    let title = format!("Figure 8.2: steps per episode, mean of {seeds} seeds");
    let axes = Chart { title: &title, x: "episode", y: "steps per episode", y_range: Some((0.0, 800.0)) };
    Figure {
        tag: "figure-8-2",
        title: "Figure 8.2: the Dyna maze (Sutton and Barto, Example 8.1)".to_owned(),
        settings: format!(
            "`--maze dyna-maze --algorithm dyna-q --planning N`, α 0.1, ε 0.1, γ 0.95, 50 episodes run to the goal, seeds 1–{seeds}; episodes cut off: {}",
            curves.iter().map(|c| c.cut).sum::<u64>()
        ),
        rows,
        svg: Some(chart(&axes, &lines)),
    }
}

impl Aima {
    /// The figure: every utility beside the book's, and the policy.
    #[must_use]
    pub fn figure(&self) -> Figure {
        let mut rows: Vec<Row> = self
            .utilities
            .iter()
            .map(|&((x, y), book, v)| {
                Row::new(
                    &format!("U({x}, {y})"),
                    &format!("{book:.3}"),
                    format!("{v:.4}"),
                    "± 0.0005",
                    (v - book).abs() <= 0.0005,
                )
            })
            .collect();
        rows.push(Row::new(
            "the policy (Figure 17.2)",
            &super::AIMA_POLICY.join(" / "),
            self.policy.join(" / "),
            "exactly",
            self.policy == super::AIMA_POLICY,
        ));
        Figure {
            tag: "figure-17-3",
            title: "Figure 17.3: the 4 × 3 world (Russell and Norvig, Figure 17.1)".to_owned(),
            settings: format!(
                "`qmaze solve --maze aima-4x3 --gamma 1`: value iteration until no value changes ({} sweeps); cells as (x, y) from the top left",
                self.sweeps
            ),
            rows,
            svg: None,
        }
    }
}

/// The report of `figures`: a heading, then each figure's settings and table, its chart named
/// (`chart` gives a chart's file name, if charts are written).
#[must_use]
pub fn report(figures: &[Figure], chart: &dyn Fn(&Figure) -> Option<String>) -> String {
    let mut out = String::from("# The textbooks' figures, rerun by qmaze\n\n");
    let judged: Vec<&Row> = figures.iter().flat_map(|f| &f.rows).filter(|r| r.within.is_some()).collect();
    let held = judged.iter().filter(|r| r.holds).count();
    let _ = writeln!(out, "{held} of {} quantities within their tolerance.\n", judged.len());
    for f in figures {
        let _ = writeln!(out, "## {}\n\n{}.\n", f.title, f.settings);
        out.push_str("| quantity | the book | qmaze | within | holds |\n|---|---|---|---|---|\n");
        for r in &f.rows {
            let (within, mark) = match &r.within {
                None => ("not judged", "·"),
                Some(w) => (w.as_str(), if r.holds { "✓" } else { "✗" }),
            };
            let _ = writeln!(out, "| {} | {} | {} | {within} | {mark} |", r.quantity, r.book, r.qmaze);
        }
        if let Some(file) = chart(f) {
            let _ = writeln!(out, "\n![{}]({file})", f.title);
        }
        out.push('\n');
    }
    out
}
