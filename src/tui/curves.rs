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
}

impl Mark {
    /// As the curves label it: `α 0.30→0.40`.
    #[must_use]
    pub fn label(&self) -> String {
        format!("{} {:.2}→{:.2}", self.rate.symbol(), self.from, self.to)
    }
}

/// Every change of a rate in the run, from its start and its log of changes.
#[must_use]
pub fn marks(s: &Snapshot) -> Vec<Mark> {
    let mut now = (s.start.alpha, s.start.gamma, s.start.epsilon.start);
    let mut out = Vec::new();
    for &(episode, alpha, gamma, epsilon) in &s.changes {
        for (rate, from, to) in
            [(Rate::Alpha, now.0, alpha), (Rate::Gamma, now.1, gamma), (Rate::Epsilon, now.2, epsilon)]
        {
            if (from - to).abs() > 1e-12 {
                out.push(Mark { episode, rate, from, to });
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
    let first_recent = s.recent.first().map_or(u64::MAX, |p| p.episode);
    let from = window_start(s, window);
    let mut out: Vec<EpisodePoint> =
        s.history.iter().filter(|p| p.episode >= from && p.episode < first_recent).copied().collect();
    out.extend(s.recent.iter().filter(|p| p.episode >= from).copied());
    out
}

/// The table's error against `Q*` in `window`, as points whose `max_dq` is `max |Q − Q*|`.
#[must_use]
pub fn optimal_points(s: &Snapshot, window: Window) -> Vec<EpisodePoint> {
    let from = window_start(s, window);
    s.optimal_curve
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
        Window::Last => s.episodes.saturating_sub(LAST) + 1,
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

    fn run(episodes: u64, change_at: u64) -> Snapshot {
        let maze = presets::builtin("close").expect("built in").expect("valid");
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
    fn the_log_scale_maps_episodes_both_ways() {
        let s = run(100, u64::MAX);
        let x = XScale::of(&points(&s, Window::All), true);
        assert_eq!(x.bounds(), [0.0, 2.0]);
        assert!((x.episode(x.at(37.0)) - 37.0).abs() < 1e-9);
    }
}
