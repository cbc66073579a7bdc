//! Where a learning run stands, in words: the convergence line, the greedy-path line and the
//! class, derived together from one snapshot so they cannot disagree. A run whose path was lost
//! after its rule held says so on all three (`converged at 133 · lost at 141 (γ 0.09)`, `greedy
//! path: no longer reaches the target`, `no class (path lost)`), never `converged`
//! beside a lost path.

use super::trainer::{Drift, Snapshot};
use super::{count, grouped};

/// The three lines' words, each line in forms from the longest to the shortest (the screen
/// takes the longest that fits).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Standing {
    /// `converged: at episode 133`, `converged at 133 · lost at 141 (γ 0.09)`, `converged: not yet`.
    pub convergence: Vec<String>,
    /// `greedy path: 30 moves, 2 turns`, `greedy path: no longer reaches the target`.
    pub greedy: Vec<String>,
    /// The greedy path's class: a smoothness class, or why there is none.
    pub class: String,
}

impl Standing {
    /// The words of snapshot `s`.
    #[must_use]
    pub fn of(s: &Snapshot) -> Self {
        let word = s.settled.word();
        let drift = s.drift.as_ref().filter(|_| s.converged_at.is_some());
        let convergence = match (s.converged_at, drift) {
            (None, _) => vec!["converged: not yet".to_owned()],
            (Some(at), None) => vec![format!("{word}: at episode {}", grouped(at))],
            (Some(at), Some(d)) => drifted(word, at, d),
        };
        let lost = drift.is_some_and(|d| d.now.is_none());
        let shape = |p: &Vec<crate::maze::Pos>| {
            format!("{}, {}", count((p.len() - 1) as u64, "move"), count(crate::plan::turns(p) as u64, "turn"))
        };
        let star = s.shown == super::trainer::Shown::Optimal;
        let greedy = match (&s.greedy, drift) {
            // the maze draws Q*'s path: said as Q*'s, beside the learned run's convergence
            (Some(p), _) if star => vec![format!("Q*'s path: {}", shape(p)), format!("Q*: {}", shape(p))],
            (None, _) if star => vec!["Q*'s path: does not reach the target".to_owned(), "Q*: none".to_owned()],
            _ if lost => vec!["greedy path: no longer reaches the target".to_owned(), "greedy: lost".to_owned()],
            (None, _) => vec!["greedy path: does not reach the target".to_owned(), "greedy: none".to_owned()],
            (Some(p), Some(Drift { held: Some(held), .. })) => vec![
                format!("greedy path: {} ({held} when {word})", shape(p)),
                format!("greedy path: {}", shape(p)),
                format!("greedy: {}", shape(p)),
            ],
            (Some(p), _) => vec![format!("greedy path: {}", shape(p)), format!("greedy: {}", shape(p))],
        };
        let class = match (star, lost) {
            (true, _) if s.greedy.is_none() => "Q*: no path".to_owned(),
            (true, _) => format!("Q*'s {}", s.smoothness),
            (false, true) => "no class (path lost)".to_owned(),
            (false, false) => s.smoothness.to_string(),
        };
        Self { convergence, greedy, class }
    }
}

/// The convergence line of a run whose path differs from the one its rule held on.
fn drifted(word: &str, at: u64, d: &Drift) -> Vec<String> {
    let how = match (d.now, d.held) {
        (None, _) => "lost at",
        (Some(now), Some(held)) if now < held => "shorter since",
        _ => "longer since",
    };
    let (at, since) = (grouped(at), grouped(d.episode));
    let mut forms = Vec::new();
    if !d.changed.is_empty() {
        forms.push(format!("{word} at episode {at} · {how} {since} ({})", d.changed));
        forms.push(format!("{word} at {at} · {how} {since} ({})", d.changed));
    }
    forms.push(format!("{word} at {at} · {how} {since}"));
    forms
}
