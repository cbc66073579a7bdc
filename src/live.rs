//! What the live screen runs but does not draw: the trainer thread and the snapshots it
//! publishes, one update as the step panel reads it, the replay of an episode, the pair of
//! learners of the side-by-side view, and the α × γ grid of the sweep view. No terminal code.

#[cfg(feature = "tui")]
pub(crate) mod bellman;
pub mod operating;
pub(crate) mod pace;
pub mod pair;
pub(crate) mod replaying;
pub mod standing;
pub(crate) mod step;
#[cfg(feature = "tui")]
pub(crate) mod sweep_grid;
pub mod trainer;

/// A count with its noun, singular for one: `1 episode`, `2 episodes`, `392 849 222 steps`.
#[must_use]
pub fn count(n: u64, noun: &str) -> String {
    if n == 1 { format!("1 {noun}") } else { format!("{} {noun}s", grouped(n)) }
}

/// A count with its thousands apart, as the screen shows counters: `392 849 222`.
#[must_use]
pub fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}
