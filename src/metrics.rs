//! What a run is measured by: convergence, the greedy path's length and turns, and the
//! smoothness class that makes the paper's labels exact.

use serde::{Deserialize, Serialize};

crate::named_enum! {
    /// How smooth the learned path is, after the paper's labels.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
    pub enum Smoothness ("smoothness class") {
        /// Shortest, and as few turns as any shortest path (the paper's "smoothing").
        Smooth = "smooth",
        /// Shortest, at most two turns more than the fewest ("less smoothing").
        LessSmooth = "less-smooth",
        /// Shortest, more turns than that ("without smoothing").
        WithoutSmoothing = "without-smoothing",
        /// Longer than the shortest ("winding path").
        Winding = "winding",
        /// The shortest catch of a moving target: its turns are not classed (no fewest-turns
        /// baseline exists for a target that moves).
        Shortest = "shortest",
        /// The budget ran out first (the paper's "long time").
        NoConvergence = "no-convergence",
    }
}

impl Smoothness {
    /// Classifies a run: `path` is the greedy path's (length, turns), `shortest` the best
    /// length, `fewest` the fewest turns of a shortest path (unknown for a moving target).
    #[must_use]
    pub fn classify(
        converged: bool,
        path: Option<(usize, usize)>,
        shortest: Option<usize>,
        fewest: Option<usize>,
    ) -> Self {
        let (Some((len, turns)), true) = (path, converged) else { return Self::NoConvergence };
        match shortest {
            Some(best) if len > best => Self::Winding,
            _ => match fewest {
                None => Self::Shortest,
                Some(f) if turns <= f => Self::Smooth,
                Some(f) if turns <= f + 2 => Self::LessSmooth,
                Some(_) => Self::WithoutSmoothing,
            },
        }
    }
}

/// What a run's learning has come to, in the one vocabulary of the screen, the reports and
/// the lessons: *converged* only when the greedy path is a shortest path (a shortest catch for
/// a moving target), *stable* when it has stopped changing but is not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Settled {
    /// The stopping rule has not held yet.
    NotYet,
    /// The greedy path has stopped changing, longer than the shortest.
    Stable,
    /// The greedy path is a shortest path.
    Converged,
}

impl Settled {
    /// A run that has held its stopping rule (`stable`), its greedy path `length` moves long
    /// against the `shortest`; `shortest_rule` when the rule itself is "a shortest path".
    #[must_use]
    pub fn of(stable: bool, shortest_rule: bool, length: Option<usize>, shortest: Option<usize>) -> Self {
        match stable {
            false => Self::NotYet,
            true if shortest_rule || is_shortest(length, shortest) => Self::Converged,
            true => Self::Stable,
        }
    }

    /// Its word: `converged`, `stable`, or `not yet`.
    #[must_use]
    pub const fn word(self) -> &'static str {
        match self {
            Self::NotYet => "not yet",
            Self::Stable => "stable",
            Self::Converged => "converged",
        }
    }

    /// What the word means, said after it.
    #[must_use]
    pub const fn meaning(self) -> &'static str {
        match self {
            Self::NotYet => "the stopping rule has not held yet",
            Self::Stable => "the greedy path has stopped changing, but it is not a shortest path",
            Self::Converged => "the greedy path is a shortest path",
        }
    }
}

/// Whether a path of `length` moves is as short as any can be (both known).
#[must_use]
pub fn is_shortest(length: Option<usize>, shortest: Option<usize>) -> bool {
    matches!((length, shortest), (Some(l), Some(s)) if l <= s)
}

/// Consecutive episodes the greedy path must stay right for a run to have converged.
pub const CONVERGED_AFTER: u32 = 10;

/// Tracks convergence episode by episode: the greedy path from the start must be right (the
/// shortest; for a moving target, reaching it with the same length as before) for
/// [`CONVERGED_AFTER`] episodes in a row.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Convergence {
    streak: u32,
    last_length: Option<usize>,
    /// When it converged: the counters at that episode.
    pub at: Option<Counters>,
}

/// Running totals of a learning run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    /// Episodes finished.
    pub episodes: u64,
    /// Environment steps.
    pub steps: u64,
    /// Q-value backups (planning included).
    pub backups: u64,
    /// Episodes cut off at the step cap (not counting one the step budget ended).
    #[serde(default)]
    pub cut_off: u64,
}

impl Convergence {
    /// Records one episode's check; `good` is whether the greedy path was right, `length` its
    /// length when it reached the target. Returns whether the run has now converged.
    pub fn record(&mut self, good: bool, length: Option<usize>, now: Counters, after: u32) -> bool {
        if self.at.is_some() {
            return true;
        }
        self.streak = if good { self.streak + 1 } else { 0 };
        self.last_length = length;
        if self.streak >= after {
            self.at = Some(now);
        }
        self.at.is_some()
    }

    /// The greedy path's length at the last check.
    #[must_use]
    pub const fn last_length(&self) -> Option<usize> {
        self.last_length
    }

    /// Episodes in a row the path has been right.
    #[must_use]
    pub const fn streak(&self) -> u32 {
        self.streak
    }
}

/// The summary of a learning run: the fields of `qmaze train --json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The maze's name.
    pub maze: String,
    /// The algorithm.
    pub algorithm: String,
    /// Converged within the budget: the greedy path is a shortest path (for a moving target:
    /// the shortest catch) and stayed so for [`CONVERGED_AFTER`] episodes.
    pub converged: bool,
    /// The greedy path stayed the same for [`CONVERGED_AFTER`] episodes (learning stops there):
    /// the same as `converged` for a static target; for a moving target a catch that is not
    /// the shortest is `stable` but not `converged`.
    pub stable: bool,
    /// Episodes until convergence (or all that ran).
    pub episodes: u64,
    /// Environment steps until convergence (or all).
    pub steps: u64,
    /// Backups until convergence (or all).
    pub backups: u64,
    /// Wall-clock time of the learning, in milliseconds.
    pub wall_ms: f64,
    /// Moves on the greedy path from the start, if it reaches the target.
    pub path_length: Option<usize>,
    /// Moves on a shortest path (for a moving target: the fewest moves to catch it).
    pub shortest_length: Option<usize>,
    /// Turns on the greedy path.
    pub turns: Option<usize>,
    /// The fewest turns of any shortest path (static target only).
    pub fewest_turns: Option<usize>,
    /// The smoothness class.
    pub smoothness: Smoothness,
    /// α.
    pub alpha: f64,
    /// γ.
    pub gamma: f64,
    /// ε at the start.
    pub epsilon: f64,
    /// ε's decay per episode (1 = fixed).
    pub epsilon_decay: f64,
    /// The seed.
    pub seed: u64,
    /// The episode budget.
    pub max_episodes: u64,
    /// The step budget.
    pub max_steps: u64,
    /// Rows of the Q-table.
    pub states: usize,
    /// Bytes of the Q-table.
    pub q_bytes: usize,
    /// For improved Q-learning: the rule of each part.
    pub improved: Option<String>,
    /// The reward reading (`step-cost`, `sparse`, or `custom (…)`).
    #[serde(default)]
    pub rewards: String,
    /// The chance a move slips sideways (noisy moves; 0: none).
    #[serde(default)]
    pub slip: f64,
    /// The stopping rule: `shortest` or `stable`.
    #[serde(default)]
    pub until: String,
    /// Episodes running the stopping rule's check must pass.
    #[serde(default)]
    pub stable_episodes: u32,
    /// Steps after which an episode is cut off.
    #[serde(default)]
    pub step_cap: u64,
    /// Episodes cut off at the step cap (until convergence, or all that ran).
    #[serde(default)]
    pub cut_off_episodes: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_follow_length_then_turns() {
        let c = Smoothness::classify;
        assert_eq!(c(true, Some((10, 2)), Some(10), Some(2)), Smoothness::Smooth);
        assert_eq!(c(true, Some((10, 4)), Some(10), Some(2)), Smoothness::LessSmooth);
        assert_eq!(c(true, Some((10, 5)), Some(10), Some(2)), Smoothness::WithoutSmoothing);
        assert_eq!(c(true, Some((12, 2)), Some(10), Some(2)), Smoothness::Winding);
        assert_eq!(c(false, Some((10, 2)), Some(10), Some(2)), Smoothness::NoConvergence);
        assert_eq!(c(true, None, Some(10), Some(2)), Smoothness::NoConvergence);
        assert_eq!(
            c(true, Some((10, 7)), Some(10), None),
            Smoothness::Shortest,
            "a moving target's turns are not classed"
        );
        assert_eq!(c(true, Some((12, 2)), Some(10), None), Smoothness::Winding);
    }

    #[test]
    fn convergence_needs_ten_in_a_row() {
        let mut conv = Convergence::default();
        let now = |e| Counters { episodes: e, steps: e * 10, backups: e * 10, cut_off: 0 };
        for e in 1..=9 {
            assert!(!conv.record(true, Some(5), now(e), CONVERGED_AFTER));
        }
        assert!(!conv.record(false, None, now(10), CONVERGED_AFTER), "a miss resets the streak");
        for e in 11..=19 {
            assert!(!conv.record(true, Some(5), now(e), CONVERGED_AFTER));
        }
        assert!(conv.record(true, Some(5), now(20), CONVERGED_AFTER));
        assert_eq!(conv.at, Some(now(20)));
    }
}
