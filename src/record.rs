//! Every episode's trajectory, kept in bounded memory for replay: the moves (one byte each) of
//! the last [`RECENT`] episodes in a ring of [`RING`] moves, and a copy of every
//! [`EVERY`]th episode (up to [`KEPT_BYTES`] in all). An episode longer than the ring is not
//! kept. Replaying recomputes the episode from the seed ([`crate::train`]); the record is what
//! the recomputation is checked against.

use std::collections::VecDeque;

/// Moves kept in the ring (16 MiB).
pub const RING: usize = 1 << 24;
/// The most recent episodes kept.
pub const RECENT: usize = 1000;
/// Every this many episodes one is kept for good.
pub const EVERY: u64 = 100;
/// Bytes of moves kept for good, all those episodes together (16 MiB).
pub const KEPT_BYTES: usize = 1 << 24;

#[derive(Debug, Clone, Copy)]
struct Span {
    episode: u64,
    start: u64,
    len: u64,
}

/// The recorder.
#[derive(Debug, Clone)]
pub struct Recorder {
    ring: Box<[u8; RING]>,
    head: u64,
    start: u64,
    recent: VecDeque<Span>,
    kept: Vec<(u64, Box<[u8]>)>,
    kept_bytes: usize,
}

impl Default for Recorder {
    fn default() -> Self {
        Self::new()
    }
}

impl Recorder {
    /// An empty recorder.
    #[must_use]
    pub fn new() -> Self {
        let ring: Box<[u8; RING]> = vec![0u8; RING].into_boxed_slice().try_into().unwrap_or_else(|_| unreachable!());
        Self { ring, head: 0, start: 0, recent: VecDeque::with_capacity(RECENT + 1), kept: Vec::new(), kept_bytes: 0 }
    }

    /// One move of the episode under way.
    #[inline(always)]
    pub fn push(&mut self, action: usize) {
        self.ring[(self.head as usize) & (RING - 1)] = action as u8;
        self.head += 1;
    }

    /// The episode under way ended as episode number `episode`.
    pub fn end_episode(&mut self, episode: u64) {
        let len = self.head - self.start;
        let span = Span { episode, start: self.start, len };
        self.start = self.head;
        if len as usize > RING {
            return;
        }
        if episode.is_multiple_of(EVERY) && self.kept_bytes + len as usize <= KEPT_BYTES {
            let moves = self.copy(span).into_boxed_slice();
            self.kept_bytes += moves.len();
            self.kept.push((episode, moves));
        }
        self.recent.push_back(span);
        if self.recent.len() > RECENT {
            self.recent.pop_front();
        }
    }

    /// The moves of the episode under way so far are dropped (a reset mid-episode).
    pub fn clear(&mut self) {
        self.start = self.head;
        self.recent.clear();
        self.kept.clear();
        self.kept_bytes = 0;
    }

    fn copy(&self, s: Span) -> Vec<u8> {
        (s.start..s.start + s.len).map(|i| self.ring[(i as usize) & (RING - 1)]).collect()
    }

    /// The moves of episode `episode`, if still kept.
    #[must_use]
    pub fn get(&self, episode: u64) -> Option<Vec<u8>> {
        if let Some(&s) = self.recent.iter().find(|s| s.episode == episode)
            && s.start + RING as u64 >= self.head
        {
            return Some(self.copy(s));
        }
        self.kept.iter().find(|k| k.0 == episode).map(|k| k.1.to_vec())
    }

    /// The episodes that can be replayed, oldest first.
    #[must_use]
    pub fn episodes(&self) -> Vec<u64> {
        let mut all: Vec<u64> = self.kept.iter().map(|k| k.0).collect();
        all.extend(self.recent.iter().filter(|s| s.start + RING as u64 >= self.head).map(|s| s.episode));
        all.sort_unstable();
        all.dedup();
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_last_thousand_and_every_hundredth() {
        let mut r = Recorder::new();
        for e in 1..=2500u64 {
            for k in 0..=(e % 7) {
                r.push(((e + k) % 4) as usize);
            }
            r.end_episode(e);
        }
        let eps = r.episodes();
        assert_eq!(eps.len(), 1000 + 15, "1501..=2500 and 100, 200, ..., 1500");
        assert_eq!(r.get(2500), Some((0..=1).map(|k| ((2500 + k) % 4) as u8).collect()));
        assert_eq!(r.get(300).map(|m| m.len()), Some(300 % 7 + 1));
        assert_eq!(r.get(301), None);
        r.clear();
        assert!(r.episodes().is_empty());
    }
}
