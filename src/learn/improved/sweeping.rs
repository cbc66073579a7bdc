//! Prioritized sweeping (Sutton & Barto, §8.4) for improved Q-learning's memory: a queue of
//! remembered pairs keyed by |TD error| above a threshold θ, and for each state the pairs that
//! lead into it, so that when a state's value changes the pairs before it are queued.
//!
//! Everything is sized for every pair at the start: queueing, reordering and relinking never
//! allocate. The queue is a bucket queue: a pair goes in the bucket of its priority's power of
//! two (θ's power of two is the lowest, 63 powers above it the highest), each bucket a list, the
//! newest first; a bit per bucket finds the highest non-empty one. Every operation is a few
//! reads and writes whatever the length (a binary heap spent 60 % of the planning time
//! reordering itself), and the order is the largest |TD error| first to within a factor of 2.

use super::memory::NONE;

/// Buckets of the queue.
const BUCKETS: usize = 64;
/// No bucket.
const OUT: u8 = u8::MAX;

/// Intrusive doubly linked lists over slots, with a head per list.
#[derive(Debug, Clone)]
struct Lists {
    head: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
}

impl Lists {
    fn new(lists: usize, slots: usize) -> Result<Self, crate::budget::NoMemory> {
        use crate::budget::filled;
        Ok(Self { head: filled(lists, NONE)?, next: filled(slots, NONE)?, prev: filled(slots, NONE)? })
    }

    fn push_front(&mut self, list: usize, slot: usize) {
        let first = self.head[list];
        self.next[slot] = first;
        self.prev[slot] = NONE;
        if first != NONE {
            self.prev[first as usize] = crate::maze::to_u32(slot);
        }
        self.head[list] = crate::maze::to_u32(slot);
    }

    /// Takes `slot` out of `list`; says whether the list is empty after.
    fn remove(&mut self, list: usize, slot: usize) -> bool {
        let (p, n) = (self.prev[slot], self.next[slot]);
        if p == NONE {
            self.head[list] = n;
        } else {
            self.next[p as usize] = n;
        }
        if n != NONE {
            self.prev[n as usize] = p;
        }
        self.head[list] == NONE
    }

    fn clear(&mut self) {
        self.head.fill(NONE);
        self.next.fill(NONE);
        self.prev.fill(NONE);
    }
}

/// The queue and the predecessor lists, over the memory's slots.
#[derive(Debug, Clone)]
pub struct Sweeping {
    theta: f64,
    /// θ's power of two: the lowest bucket's.
    low: i32,
    /// Per state: the slots leading into it.
    into_lists: Lists,
    /// Per slot: the state its list is that of.
    into: Vec<u32>,
    /// Per bucket: the slots queued in it.
    buckets: Lists,
    /// A bit per non-empty bucket.
    full: u64,
    /// Per slot: its bucket ([`OUT`] if not queued) and its priority.
    bucket: Vec<u8>,
    priority: Vec<f64>,
    queued: usize,
}

/// The power of two of a positive finite `p` (its binary exponent).
fn exponent(p: f64) -> i32 {
    // the biased exponent is 11 bits: the cast cannot truncate
    #[allow(clippy::cast_possible_truncation, clippy::cast_possible_wrap)]
    let e = ((p.to_bits() >> 52) & 0x7ff) as i32;
    e - 1023
}

impl Sweeping {
    /// Bytes a queue for `states` states takes (sized for every pair at the start): per state,
    /// the lists into it and 4 slots, each in two lists with its bucket and priority.
    #[must_use]
    pub const fn bytes(states: usize) -> u64 {
        let per_slot = 2 * 2 * size_of::<u32>() + size_of::<u32>() + size_of::<u8>() + size_of::<f64>();
        crate::budget::per_state(states, size_of::<u32>() + 4 * per_slot)
    }

    /// For `states` states (and so `4 · states` slots at most), queueing above `theta`.
    ///
    /// # Errors
    /// The machine cannot give the memory.
    pub fn new(states: usize, theta: f64) -> Result<Self, crate::budget::NoMemory> {
        use crate::budget::filled;
        let slots = states * 4;
        Ok(Self {
            theta,
            low: if theta > 0.0 { exponent(theta) } else { -(BUCKETS as i32) / 2 },
            into_lists: Lists::new(states, slots)?,
            into: filled(slots, NONE)?,
            buckets: Lists::new(BUCKETS, slots)?,
            full: 0,
            bucket: filled(slots, OUT)?,
            priority: filled(slots, 0.0)?,
            queued: 0,
        })
    }

    /// The threshold θ.
    #[must_use]
    pub const fn theta(&self) -> f64 {
        self.theta
    }

    /// Records that `slot` leads into `state` (`None`: it ends the episode, so no value
    /// flows back through it).
    pub fn link(&mut self, slot: usize, state: Option<usize>) {
        let to = state.map_or(NONE, crate::maze::to_u32);
        if self.into[slot] == to {
            return;
        }
        if self.into[slot] != NONE {
            self.into_lists.remove(self.into[slot] as usize, slot);
        }
        if let Some(s) = state {
            self.into_lists.push_front(s, slot);
        }
        self.into[slot] = to;
    }

    /// The first slot leading into `state` ([`NONE`] if none).
    #[must_use]
    pub fn first_into(&self, state: usize) -> u32 {
        self.into_lists.head[state]
    }

    /// The slot after `slot` leading into the same state ([`NONE`] at the end).
    #[must_use]
    pub fn after(&self, slot: u32) -> u32 {
        self.into_lists.next[slot as usize]
    }

    fn bucket_of(&self, p: f64) -> usize {
        // p > θ: its exponent is at least θ's
        usize::try_from(exponent(p).saturating_sub(self.low)).unwrap_or(0).min(BUCKETS - 1)
    }

    /// Sets `slot`'s priority to `p`: queued (or moved) if `p` is above θ, else taken out.
    pub fn set(&mut self, slot: usize, p: f64) {
        if !p.is_finite() || p <= self.theta {
            self.take_out(slot);
            return;
        }
        self.priority[slot] = p;
        let b = self.bucket_of(p);
        if usize::from(self.bucket[slot]) == b {
            return;
        }
        self.take_out(slot);
        self.buckets.push_front(b, slot);
        self.full |= 1 << b;
        self.bucket[slot] = u8::try_from(b).unwrap_or(OUT - 1);
        self.queued += 1;
    }

    fn take_out(&mut self, slot: usize) {
        let b = self.bucket[slot];
        if b == OUT {
            return;
        }
        if self.buckets.remove(usize::from(b), slot) {
            self.full &= !(1 << b);
        }
        self.bucket[slot] = OUT;
        self.queued -= 1;
    }

    /// The slot that leaves the queue next and its priority, without taking it out.
    #[must_use]
    pub fn top(&self) -> Option<(usize, f64)> {
        if self.full == 0 {
            return None;
        }
        let b = 63 - self.full.leading_zeros() as usize;
        let slot = self.buckets.head[b] as usize;
        Some((slot, self.priority[slot]))
    }

    /// Takes out the slot that leaves next: the newest in the highest bucket.
    pub fn pop(&mut self) -> Option<(usize, f64)> {
        let top = self.top()?;
        self.take_out(top.0);
        Some(top)
    }

    /// Pairs queued.
    #[must_use]
    pub const fn len(&self) -> usize {
        self.queued
    }

    /// Nothing queued.
    #[must_use]
    pub const fn is_empty(&self) -> bool {
        self.queued == 0
    }

    /// Empties the queue and the lists.
    pub fn clear(&mut self) {
        self.into_lists.clear();
        self.into.fill(NONE);
        self.buckets.clear();
        self.full = 0;
        self.bucket.fill(OUT);
        self.queued = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn into(s: &Sweeping, state: usize) -> Vec<u32> {
        let mut out = Vec::new();
        let mut k = s.first_into(state);
        while k != NONE {
            out.push(k);
            k = s.after(k);
        }
        out
    }

    #[test]
    fn the_queue_gives_the_largest_power_of_two_first_the_newest_first_within_it() {
        let mut q = Sweeping::new(4, 0.1).expect("memory");
        for (slot, p) in [(0, 1.0), (1, 5.0), (2, 3.0), (3, 0.05), (4, 2.0), (5, 1.5)] {
            q.set(slot, p);
        }
        assert_eq!(q.len(), 5, "0.05 is below θ");
        assert_eq!(q.top(), Some((1, 5.0)), "5 is in [4, 8), the highest bucket");
        q.set(0, 6.0);
        q.set(1, 0.5);
        q.set(2, 0.0);
        assert_eq!(q.len(), 4, "3 was taken out at 0");
        let order: Vec<(usize, f64)> = std::iter::from_fn(|| q.pop()).collect();
        // 6 in [4, 8); 2 in [2, 4); 1.5 in [1, 2); 0.5 in [0.5, 1)
        assert_eq!(order, vec![(0, 6.0), (4, 2.0), (5, 1.5), (1, 0.5)]);
        assert!(q.is_empty());
        q.set(0, 1.0);
        q.set(1, 1.5);
        assert_eq!(q.pop(), Some((1, 1.5)), "the newest of a bucket first");
        q.set(2, f64::NAN);
        assert_eq!(q.len(), 1, "not a number is never queued");
    }

    #[test]
    fn a_slot_moves_between_the_lists_of_the_states_it_leads_into() {
        let mut q = Sweeping::new(3, 0.0).expect("memory");
        q.link(0, Some(2));
        q.link(1, Some(2));
        q.link(2, Some(1));
        assert_eq!(into(&q, 2), vec![1, 0]);
        q.link(1, Some(1));
        assert_eq!((into(&q, 2), into(&q, 1)), (vec![0], vec![1, 2]));
        q.link(0, None);
        assert!(into(&q, 2).is_empty());
        q.clear();
        assert!(into(&q, 1).is_empty());
    }
}
