//! What the learning curves show, drawn nowhere here: the window on the episodes (all, the
//! last ones, since the last change of rates), the x scale (linear or log), and the marks where
//! α, γ or ε changed, each with what changed.

use crate::live::trainer::{EpisodePoint, Snapshot};

/// Episodes in the "last" window.
pub const LAST: u64 = 500;

/// Which episodes the curves show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// Every episode of the run (thinned evenly past 4000).
    #[default]
    All,
    /// The last [`LAST`] episodes, every one.
    Last,
    /// From the last change of α, γ or ε on.
    SinceChange,
}

impl Window {
    /// The next window of the cycle.
    #[must_use]
    pub const fn next(self) -> Self {
        match self {
            Self::All => Self::Last,
            Self::Last => Self::SinceChange,
            Self::SinceChange => Self::All,
        }
    }

    /// How the window is said.
    #[must_use]
    pub fn name(self) -> String {
        match self {
            Self::All => String::from("all episodes"),
            Self::Last => format!("the last {LAST} episodes"),
            Self::SinceChange => String::from("since the last change of rates"),
        }
    }

    /// How the window is said in a short title.
    #[must_use]
    pub fn short_name(self) -> String {
        match self {
            Self::All => String::from("all"),
            Self::Last => format!("last {LAST}"),
            Self::SinceChange => String::from("since the change"),
        }
    }
}

/// Which rate a mark is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rate {
    /// α.
    Alpha,
    /// γ.
    Gamma,
    /// ε.
    Epsilon,
}

impl Rate {
    /// Its letter.
    #[must_use]
    pub const fn symbol(self) -> &'static str {
        match self {
            Self::Alpha => "α",
            Self::Gamma => "γ",
            Self::Epsilon => "ε",
        }
    }
}

/// A change of one rate at an episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mark {
    /// Episodes finished when it changed (it applies from the next one).
    pub episode: u64,
    /// Which rate.
    pub rate: Rate,
    /// Before.
    pub from: f64,
    /// After.
    pub to: f64,
    /// Key presses it took: the presses of one rate before the same episode are one mark.
    pub presses: u32,
}

impl Mark {
    /// As the curves label it: `α 0.30→0.40`.
    #[must_use]
    pub fn label(&self) -> String {
        format!("{} {:.2}→{:.2}", self.rate.symbol(), self.from, self.to)
    }

    /// The presses it took, where more than one: ` (2 presses)`.
    #[must_use]
    pub fn presses_note(&self) -> String {
        if self.presses > 1 { format!(" ({} presses)", self.presses) } else { String::new() }
    }
}

/// The labels of `marks` at the chart's foot, each with its rate (for its colour), in at most
/// `room` characters: every mark (`α 0.50→0.55 at 21`) when they fit, else the marks of a rate
/// together (`α 0.50→0.55→0.60 at 21, 41`), else without the values before (`α→0.60 at 21,
/// 41`), else each rate's first and last value with its
/// episodes' range (`α 0.50→0.70 at 21–81 (4)`), else each rate's last value and count
/// (`α→0.70 ×4`), else the count alone (`α ×4`). A label's
/// episode is the first run with the new rate, as the CSV's rows and the figure say it.
#[must_use]
pub fn mark_labels(marks: &[Mark], room: usize) -> Vec<(String, Rate)> {
    let at = |m: &Mark| crate::live::grouped(m.episode + 1);
    let each = || {
        marks.iter().map(|m| (format!("{} at {}{}", m.label(), at(m), m.presses_note()), m.rate)).collect::<Vec<_>>()
    };
    let rates: Vec<(Rate, Vec<&Mark>)> = [Rate::Alpha, Rate::Gamma, Rate::Epsilon]
        .into_iter()
        .map(|r| (r, marks.iter().filter(|m| m.rate == r).collect::<Vec<_>>()))
        .filter(|(_, ms)| !ms.is_empty())
        .collect();
    let together = || {
        rates
            .iter()
            .map(|(r, ms)| {
                let values: Vec<String> =
                    std::iter::once(ms[0].from).chain(ms.iter().map(|m| m.to)).map(|v| format!("{v:.2}")).collect();
                let episodes: Vec<String> = ms.iter().map(|m| at(m)).collect();
                (format!("{} {} at {}", r.symbol(), values.join("→"), episodes.join(", ")), *r)
            })
            .collect::<Vec<_>>()
    };
    let arrive = || {
        rates
            .iter()
            .map(|(r, ms)| {
                let episodes: Vec<String> = ms.iter().map(|m| at(m)).collect();
                (format!("{}→{:.2} at {}", r.symbol(), ms[ms.len() - 1].to, episodes.join(", ")), *r)
            })
            .collect::<Vec<_>>()
    };
    let ranges = || {
        rates
            .iter()
            .map(|(r, ms)| {
                let (first, last) = (ms[0], ms[ms.len() - 1]);
                let span =
                    if ms.len() == 1 { at(first) } else { format!("{}–{} ({})", at(first), at(last), ms.len()) };
                (format!("{} {:.2}→{:.2} at {span}", r.symbol(), first.from, last.to), *r)
            })
            .collect::<Vec<_>>()
    };
    let last = || {
        rates
            .iter()
            .map(|(r, ms)| {
                let times = if ms.len() > 1 { format!(" ×{}", ms.len()) } else { String::new() };
                (format!("{}→{:.2}{times}", r.symbol(), ms[ms.len() - 1].to), *r)
            })
            .collect::<Vec<_>>()
    };
    let counts = || rates.iter().map(|(r, ms)| (format!("{} ×{}", r.symbol(), ms.len()), *r)).collect::<Vec<_>>();
    let width = |ls: &[(String, Rate)]| ls.iter().map(|(t, _)| t.chars().count() + 1).sum::<usize>();
    [each(), together(), arrive(), ranges(), last()].into_iter().find(|ls| width(ls) <= room).unwrap_or_else(counts)
}

/// Every change of a rate in the run, from its start and its log of changes.
#[must_use]
pub fn marks(s: &Snapshot) -> Vec<Mark> {
    let mut now = (s.curves.start.alpha, s.curves.start.gamma, s.curves.start.epsilon.start);
    let mut out = Vec::new();
    for &(episode, alpha, gamma, epsilon) in &s.curves.changes {
        for (rate, from, to) in
            [(Rate::Alpha, now.0, alpha), (Rate::Gamma, now.1, gamma), (Rate::Epsilon, now.2, epsilon)]
        {
            if (from - to).abs() > 1e-12 {
                // presses before the same episode: one change, from the first value to the last
                match out.iter_mut().rev().find(|m: &&mut Mark| m.rate == rate).filter(|m| m.episode == episode) {
                    Some(m) => {
                        m.to = to;
                        m.presses += 1;
                    }
                    None => out.push(Mark { episode, rate, from, to, presses: 1 }),
                }
            }
        }
        now = (alpha, gamma, epsilon);
    }
    out
}

/// The points of a run in `window`: whole episodes where the run still has them (the last
/// ones), the thinned curve before that.
#[must_use]
pub fn points(s: &Snapshot, window: Window) -> Vec<EpisodePoint> {
    let first_recent = s.curves.recent.first().map_or(u64::MAX, |p| p.episode);
    let from = window_start(s, window);
    let mut out: Vec<EpisodePoint> =
        s.curves.history.iter().filter(|p| p.episode >= from && p.episode < first_recent).copied().collect();
    out.extend(s.curves.recent.iter().filter(|p| p.episode >= from).copied());
    out
}

/// The table's error against `Q*` in `window`, as points whose `max_dq` is `max |Q − Q*|`.
#[must_use]
pub fn optimal_points(s: &Snapshot, window: Window) -> Vec<EpisodePoint> {
    let from = window_start(s, window);
    s.curves
        .optimal_curve
        .iter()
        .filter(|p| p.0 >= from)
        .map(|&(episode, error)| EpisodePoint {
            episode,
            steps: 0,
            ret: 0.0,
            max_dq: error,
            epsilon: 0.0,
            alpha: 0.0,
            gamma: 0.0,
        })
        .collect()
}

/// The first episode `window` shows.
fn window_start(s: &Snapshot, window: Window) -> u64 {
    match window {
        Window::All => 0,
        Window::Last => s.counts.episodes.saturating_sub(LAST) + 1,
        Window::SinceChange => marks(s).last().map_or(0, |m| m.episode + 1),
    }
}

/// The x axis: episodes from `lo` to `hi`, linear or log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct XScale {
    /// The first episode shown.
    pub lo: f64,
    /// The last.
    pub hi: f64,
    /// Log-scaled.
    pub log: bool,
}

impl XScale {
    /// The scale of `points` (of any run shown).
    #[must_use]
    pub fn of<'a>(points: impl IntoIterator<Item = &'a EpisodePoint>, log: bool) -> Self {
        let (lo, hi) = points.into_iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.episode as f64), hi.max(p.episode as f64))
        });
        let (lo, hi) = if lo.is_finite() { (lo, hi.max(lo + 1.0)) } else { (0.0, 1.0) };
        Self { lo: if log { lo.max(1.0) } else { lo }, hi, log }
    }

    /// An episode's place on the axis.
    #[must_use]
    pub fn at(&self, episode: f64) -> f64 {
        if self.log { episode.max(1.0).log10() } else { episode }
    }

    /// The axis's bounds.
    #[must_use]
    pub fn bounds(&self) -> [f64; 2] {
        [self.at(self.lo), self.at(self.hi)]
    }

    /// The episode at a place on the axis.
    #[must_use]
    pub fn episode(&self, x: f64) -> f64 {
        if self.log { 10f64.powf(x) } else { x }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::Params;
    use crate::live::trainer::{TrainerCmd, Worker};
    use crate::maze::presets;

    #[test]
    fn every_change_is_labelled_in_the_room_there_is() {
        let m = |episode, rate, from, to| Mark { episode, rate, from, to, presses: 1 };
        let marks = [
            m(20, Rate::Alpha, 0.5, 0.55),
            m(30, Rate::Gamma, 0.99, 0.94),
            m(40, Rate::Alpha, 0.55, 0.6),
            m(80, Rate::Alpha, 0.6, 0.65),
        ];
        let text = |room| mark_labels(&marks, room).into_iter().map(|l| l.0).collect::<Vec<_>>().join(" ");
        assert_eq!(text(200), "α 0.50→0.55 at 21 γ 0.99→0.94 at 31 α 0.55→0.60 at 41 α 0.60→0.65 at 81");
        assert_eq!(text(60), "α 0.50→0.55→0.60→0.65 at 21, 41, 81 γ 0.99→0.94 at 31");
        assert_eq!(text(50), "α→0.65 at 21, 41, 81 γ→0.94 at 31");
        assert_eq!(text(30), "α→0.65 ×3 γ→0.94");
        assert_eq!(text(20), "α→0.65 ×3 γ→0.94");
        assert_eq!(text(12), "α ×3 γ ×1");
        // many changes of one rate: its range
        let many: Vec<Mark> =
            (0..12).map(|k| m(10 * k, Rate::Alpha, 0.5 + 0.01 * k as f64, 0.51 + 0.01 * k as f64)).collect();
        assert_eq!(mark_labels(&many, 40)[0].0, "α 0.50→0.62 at 1–111 (12)");
        // each rate's changes in one label, every change counted, at every size
        for room in [10, 20, 40, 54, 80, 120] {
            let labels = mark_labels(&marks, room);
            assert!(
                labels.len() >= 2 && [Rate::Alpha, Rate::Gamma].iter().all(|r| labels.iter().any(|l| l.1 == *r)),
                "{room}"
            );
        }
    }

    fn run(episodes: u64, change_at: u64) -> Snapshot {
        let maze = presets::named("close");
        let mut w = Worker::new(maze, Params::default(), 1).expect("world");
        w.apply(TrainerCmd::PauseAtConvergence(false));
        for e in 0..episodes {
            if e == change_at {
                w.apply(TrainerCmd::Rates { alpha: 0.3, gamma: 0.99, epsilon: 0.2 });
            }
            w.apply(TrainerCmd::Episode);
        }
        w.snapshot()
    }

    #[test]
    fn windows_pick_their_episodes_and_marks_say_what_changed() {
        let s = run(5000, 4700);
        let all = points(&s, Window::All);
        assert!(all.len() <= 5000 && all.first().is_some_and(|p| p.episode <= 2), "from the start");
        assert_eq!(all.last().map(|p| p.episode), Some(5000));
        let last = points(&s, Window::Last);
        assert_eq!(last.len(), LAST as usize, "every one of the last {LAST}");
        assert_eq!(last.first().map(|p| p.episode), Some(5000 - LAST + 1));
        let since = points(&s, Window::SinceChange);
        assert_eq!(since.first().map(|p| p.episode), Some(4701), "from the change on");
        assert_eq!(since.len(), 300);
        let m = marks(&s);
        assert_eq!(m.len(), 2, "α and ε changed, γ did not: {m:?}");
        assert_eq!(m[0].label(), "α 0.50→0.30");
        assert_eq!(m[1].label(), "ε 0.10→0.20");
        assert_eq!(m[0].episode, 4700);
    }

    #[test]
    fn presses_of_a_rate_before_one_episode_are_one_mark() {
        // two presses of a at 134 were `α→0.40 at 134, 134`
        let maze = presets::named("open");
        let mut w = Worker::new(maze, Params::default(), 1).expect("world");
        w.apply(TrainerCmd::PauseAtConvergence(false));
        for _ in 0..3 {
            w.apply(TrainerCmd::Episode);
        }
        w.apply(TrainerCmd::Rates { alpha: 0.45, gamma: 0.99, epsilon: 0.1 });
        w.apply(TrainerCmd::Rates { alpha: 0.4, gamma: 0.99, epsilon: 0.1 });
        w.apply(TrainerCmd::Rates { alpha: 0.4, gamma: 0.94, epsilon: 0.1 });
        w.apply(TrainerCmd::Episode);
        w.apply(TrainerCmd::Rates { alpha: 0.35, gamma: 0.94, epsilon: 0.1 });
        w.apply(TrainerCmd::Episode);
        let m = marks(&w.snapshot());
        assert_eq!(m.len(), 3, "{m:?}");
        let text = |room| mark_labels(&m, room).into_iter().map(|l| l.0).collect::<Vec<_>>().join(" ");
        assert_eq!(text(200), "α 0.50→0.40 at 4 (2 presses) γ 0.99→0.94 at 4 α 0.40→0.35 at 5");
        assert_eq!(text(45), "α 0.50→0.40→0.35 at 4, 5 γ 0.99→0.94 at 4");
        assert_eq!(text(30), "α→0.35 at 4, 5 γ→0.94 at 4");
    }

    #[test]
    fn the_log_scale_maps_episodes_both_ways() {
        let s = run(100, u64::MAX);
        let x = XScale::of(&points(&s, Window::All), true);
        assert_eq!(x.bounds(), [0.0, 2.0]);
        assert!((x.episode(x.at(37.0)) - 37.0).abs() < 1e-9);
    }
}
