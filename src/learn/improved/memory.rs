//! Improved Q-learning's memory: the model of every `(s, a)` the robot has tried, laid out for
//! planning. Each entry holds what a planning backup reads — the pair, where it led, and the
//! backup's reward `r + F` and rate `α′` worked out for the rates in force — in 24 bytes, in the
//! order the pairs were first tried, so that a draw is one index and one read. The rates and
//! shaping are worked out again only when α or γ change.

use rand::{Rng, RngExt};

/// No slot, no state.
pub const NONE: u32 = u32::MAX;
/// The bit of [`Entry::next`] that marks the end of an episode.
const DONE: u32 = 1 << 31;

/// One remembered pair, as a planning backup reads it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Entry {
    /// The backup's reward: `r + F` (the shaping for the rates in force).
    pub target: f64,
    /// The backup's rate `α′` for the rates in force and the pair's visits.
    pub alpha: f64,
    /// The pair, as `4s + a`.
    pub pair: u32,
    /// The state it led to, with its top bit (`DONE`) set if that ended the episode.
    pub next: u32,
}

impl Entry {
    /// The state.
    #[must_use]
    pub const fn s(&self) -> usize {
        (self.pair / 4) as usize
    }

    /// The move.
    #[must_use]
    pub const fn a(&self) -> usize {
        (self.pair % 4) as usize
    }

    /// The state it led to.
    #[must_use]
    pub const fn s2(&self) -> usize {
        (self.next & !DONE) as usize
    }

    /// It ended the episode.
    #[must_use]
    pub const fn done(&self) -> bool {
        self.next & DONE != 0
    }
}

/// What an entry's backup numbers are worked out from.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Seen {
    /// The reward the world paid.
    pub reward: f64,
    /// Real visits of the pair before its last one.
    pub visits: u32,
}

/// The model, packed.
#[derive(Debug, Clone, Default)]
pub struct Memory {
    entries: Vec<Entry>,
    seen: Vec<Seen>,
    /// Per pair `4s + a`: its slot in `entries`, or [`NONE`].
    slot: Vec<u32>,
    /// The bits of the (α, γ) the entries were worked out for.
    rates: Option<(u64, u64)>,
}

impl Memory {
    /// Bytes a memory for `states` states takes (reserved in full at the start).
    #[must_use]
    pub const fn bytes(states: usize) -> u64 {
        crate::budget::per_state(states, 4 * (size_of::<Entry>() + size_of::<Seen>() + size_of::<u32>()))
    }

    /// A memory for `states` states, reserved in full: recording never allocates.
    ///
    /// # Errors
    /// The machine cannot give the memory.
    pub fn new(states: usize) -> Result<Self, crate::budget::NoMemory> {
        Ok(Self {
            entries: crate::budget::reserved(states * 4)?,
            seen: crate::budget::reserved(states * 4)?,
            slot: crate::budget::filled(states * 4, NONE)?,
            rates: None,
        })
    }

    /// Pairs remembered.
    #[must_use]
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Nothing remembered yet.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The entry in `slot`.
    #[must_use]
    pub fn entry(&self, slot: usize) -> &Entry {
        &self.entries[slot]
    }

    /// Remembers that `(s, a)` led to `s2` with `reward` after `visits` earlier visits, with
    /// the backup's numbers `(r + F, α′)`; returns its slot. A new pair takes the next slot.
    pub fn record(&mut self, s: usize, a: usize, s2: usize, done: bool, seen: Seen, numbers: (f64, f64)) -> usize {
        let pair = s * 4 + a;
        let next = crate::maze::to_u32(s2) | if done { DONE } else { 0 };
        let entry = Entry { target: numbers.0, alpha: numbers.1, pair: crate::maze::to_u32(pair), next };
        match self.slot[pair] {
            NONE => {
                self.slot[pair] = crate::maze::to_u32(self.entries.len());
                self.entries.push(entry);
                self.seen.push(seen);
                self.entries.len() - 1
            }
            k => {
                let k = k as usize;
                self.entries[k] = entry;
                self.seen[k] = seen;
                k
            }
        }
    }

    /// A slot drawn uniformly at random (the memory must not be empty).
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> usize {
        rng.random_range(0..self.entries.len())
    }

    /// The entries' numbers are worked out for the rates `(alpha, gamma)`.
    #[must_use]
    pub fn is_for(&self, alpha: f64, gamma: f64) -> bool {
        self.rates == Some((alpha.to_bits(), gamma.to_bits()))
    }

    /// Works every entry's numbers out again if the rates are not `(alpha, gamma)`: `numbers`
    /// gives `(r + F, α′)` of an entry from what it was worked out from.
    pub fn keep_up(&mut self, alpha: f64, gamma: f64, numbers: impl Fn(&Entry, &Seen) -> (f64, f64)) {
        let key = (alpha.to_bits(), gamma.to_bits());
        if self.rates == Some(key) {
            return;
        }
        self.rates = Some(key);
        for (e, seen) in self.entries.iter_mut().zip(&self.seen) {
            (e.target, e.alpha) = numbers(e, seen);
        }
    }

    /// Forgets everything.
    pub fn clear(&mut self) {
        self.entries.clear();
        self.seen.clear();
        self.slot.fill(NONE);
        self.rates = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pair_keeps_its_slot_and_its_latest_outcome() {
        let mut m = Memory::new(4).expect("memory");
        let seen = Seen { reward: -1.0, visits: 0 };
        assert_eq!(m.record(2, 3, 1, false, seen, (-1.0, 1.0)), 0);
        assert_eq!(m.record(0, 1, 3, true, seen, (100.0, 1.0)), 1);
        assert_eq!(m.record(2, 3, 0, false, Seen { reward: -1.0, visits: 1 }, (-1.0, 0.75)), 0, "the same slot");
        let e = m.entry(0);
        assert_eq!((e.s(), e.a(), e.s2(), e.done(), e.alpha), (2, 3, 0, false, 0.75));
        let e = m.entry(1);
        assert_eq!((e.s(), e.a(), e.s2(), e.done()), (0, 1, 3, true));
        assert_eq!(m.len(), 2);
    }

    #[test]
    fn the_numbers_are_worked_out_again_only_when_the_rates_change() {
        let mut m = Memory::new(2).expect("memory");
        m.record(0, 0, 1, false, Seen { reward: -1.0, visits: 3 }, (0.0, 0.0));
        let calls = std::cell::Cell::new(0);
        let numbers = |_: &Entry, s: &Seen| {
            calls.set(calls.get() + 1);
            (s.reward * 2.0, f64::from(s.visits))
        };
        m.keep_up(0.5, 0.9, numbers);
        m.keep_up(0.5, 0.9, numbers);
        assert_eq!(calls.get(), 1);
        assert_eq!((m.entry(0).target, m.entry(0).alpha), (-2.0, 3.0));
        m.keep_up(0.4, 0.9, numbers);
        assert_eq!(calls.get(), 2);
        m.clear();
        assert!(m.is_empty());
    }
}
