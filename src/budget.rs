//! The memory budget: what an input asks for (a Q-table, a learner's model, the live screen's
//! copies) is worked out before it is allocated and refused above the budget, with a message
//! that names the size and what drives it. The budget is the process's: the smaller of half the
//! machine's memory and 8 GiB, unless `--memory-limit` sets it.

use std::sync::atomic::{AtomicU64, Ordering};

/// The budget set by `--memory-limit`, in bytes; 0 while none is set.
static LIMIT: AtomicU64 = AtomicU64::new(0);

/// The most the default budget is, whatever the machine.
const DEFAULT_CAP: u64 = 8 << 30;

/// Sets the process's budget (`--memory-limit`).
pub fn set_limit(bytes: u64) {
    LIMIT.store(bytes.max(1), Ordering::Relaxed);
}

/// The process's budget in bytes.
#[must_use]
pub fn limit() -> u64 {
    match LIMIT.load(Ordering::Relaxed) {
        0 => machine_memory().map_or(DEFAULT_CAP, |m| (m / 2).min(DEFAULT_CAP)),
        set => set,
    }
}

/// The machine's memory (`MemTotal` of `/proc/meminfo`), where it can be read.
fn machine_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}

/// Memory that something would take, part by part.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Need {
    /// What the parts are for (`the Q-table`, `improved's model`), with their bytes.
    pub parts: Vec<(&'static str, u64)>,
}

impl Need {
    /// Adds a part (parts of 0 bytes are left out).
    #[must_use]
    pub fn with(mut self, what: &'static str, bytes: u64) -> Self {
        if bytes > 0 {
            self.parts.push((what, bytes));
        }
        self
    }

    /// Bytes in all.
    #[must_use]
    pub fn bytes(&self) -> u64 {
        self.parts.iter().fold(0, |a, &(_, b)| a.saturating_add(b))
    }

    /// Each part with its size, largest first: `improved's model 12.2 GiB, the Q-table 2.0 GiB`.
    #[must_use]
    pub fn describe(&self) -> String {
        let mut parts = self.parts.clone();
        parts.sort_by_key(|&(_, b)| std::cmp::Reverse(b));
        parts.iter().map(|&(what, b)| format!("{what} {}", size(b))).collect::<Vec<_>>().join(", ")
    }

    /// Refuses a need above the budget.
    ///
    /// # Errors
    /// [`OverBudget`], naming the size, its parts and `why` (what drives it).
    pub fn check(&self, what: &str, why: &str) -> Result<(), OverBudget> {
        let (need, limit) = (self.bytes(), limit());
        if need <= limit {
            return Ok(());
        }
        Err(OverBudget { what: what.to_owned(), need, parts: self.describe(), why: why.to_owned(), limit })
    }
}

/// A need above the budget.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what} would need {} of memory ({parts}; {why}), over the budget of {} (--memory-limit raises it)",
    size(*need),
    size(*limit)
)]
pub struct OverBudget {
    /// What would need it: `Q-learning on this maze`.
    pub what: String,
    /// Bytes needed.
    pub need: u64,
    /// The parts, with their sizes.
    pub parts: String,
    /// What drives the size: `67 076 100 states = 8 190 robot cells × 8 190 target cells`.
    pub why: String,
    /// The budget.
    pub limit: u64,
}

/// Bytes as a reader says them, in the units `--memory-limit` takes: `512 B`, `3.4 MiB`,
/// `2.0 GiB` (powers of 1024).
#[must_use]
pub fn size(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = bytes as f64;
    let mut unit = 0;
    while v >= 1024.0 && unit < UNITS.len() - 1 {
        v /= 1024.0;
        unit += 1;
    }
    if unit == 0 { format!("{bytes} B") } else { format!("{v:.1} {}", UNITS[unit]) }
}

/// Bytes a run of `states` rows of `per_state` bytes each takes.
#[must_use]
pub const fn per_state(states: usize, per_state: usize) -> u64 {
    (states as u64).saturating_mul(per_state as u64)
}

/// Parses a `--memory-limit`: bytes, or a number with `K`, `M`, `G` or `T` (powers of 1024;
/// `KB`, `MiB` and the like read the same), at least 1 MiB.
///
/// # Errors
/// Not such a size.
pub fn parse_size(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let digits = t.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(t.len());
    let (num, unit) = t.split_at(digits);
    let shift = match unit.trim().to_ascii_lowercase().trim_end_matches('b').trim_end_matches('i') {
        "" => 0,
        "k" => 10,
        "m" => 20,
        "g" => 30,
        "t" => 40,
        _ => return Err(format!("{s:?}: a size is bytes or a number with K, M, G or T, as 4G or 512M")),
    };
    let v: f64 = num.parse().map_err(|_| format!("{s:?}: a size is a number, as 4G or 512M"))?;
    let bytes = v * (1u64 << shift) as f64;
    if !bytes.is_finite() || bytes < f64::from(1u32 << 20) || bytes > 1e18 {
        return Err(format!("{s:?}: the memory limit is from 1M to 1000000T"));
    }
    Ok(bytes as u64)
}

/// A vector of `n` copies of `value`, its memory reserved first: a machine that cannot give it
/// is an error, never an abort.
///
/// # Errors
/// The memory cannot be had.
pub fn filled<T: Clone>(n: usize, value: T) -> Result<Vec<T>, std::collections::TryReserveError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)?;
    v.resize(n, value);
    Ok(v)
}

/// An empty vector with room for `n` elements reserved first, so that filling it never
/// allocates: a machine that cannot give it is an error, never an abort.
///
/// # Errors
/// The memory cannot be had.
pub fn reserved<T>(n: usize) -> Result<Vec<T>, std::collections::TryReserveError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)?;
    Ok(v)
}

/// The memory a learner's or a table's parts could not be given.
pub type NoMemory = std::collections::TryReserveError;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_and_print() {
        assert_eq!(parse_size("4G"), Ok(4 << 30));
        assert_eq!(parse_size("512MiB"), Ok(512 << 20));
        assert_eq!(parse_size("1.5g"), Ok(3 << 29));
        assert!(parse_size("12").is_err(), "below 1 MiB");
        assert!(parse_size("4Q").is_err());
        assert!(parse_size("-4G").is_err());
        assert_eq!(size(2_146_435_200), "2.0 GiB");
        assert_eq!(size(3 << 29), "1.5 GiB");
        assert_eq!(size(999), "999 B");
    }

    #[test]
    fn a_need_over_the_budget_names_its_size_and_parts() {
        let need = Need::default().with("Q-table", 3 << 40).with("visits", 1 << 40).with("nothing", 0);
        let e = need.check("Q-learning", "many states").expect_err("over any default budget");
        let text = e.to_string();
        assert!(
            text.starts_with("Q-learning would need 4.0 TiB of memory (Q-table 3.0 TiB, visits 1.0 TiB; many states)"),
            "{text}"
        );
        assert!(text.contains("over the budget of") && text.contains("--memory-limit"), "{text}");
        assert!(Need::default().with("Q-table", 1000).check("Q-learning", "").is_ok());
    }
}
