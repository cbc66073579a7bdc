//! The bound the engine is measured against: the smallest Q-learning loop that runs the same
//! maze, with none of qmaze's features — a flat `[f64; 4]` table, the world's precomputed
//! transitions, the same seeded RNG and ε-greedy draw, the first of equal values, and nothing
//! else (no greedy cache, no convergence check, no counters but the steps). With the same seed
//! it walks the same episodes as `qmaze train`, so the two do the same work.

use qmaze::world::World;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, SeedableRng};

/// A maze reduced to what the loop reads.
pub struct Bound {
    next: Vec<[u32; 4]>,
    start: usize,
    goal: usize,
    /// Indexed by `bumped | reached << 1`.
    rewards: [f64; 4],
    cap: u64,
}

impl Bound {
    /// The loop for `world` (a static target, nothing moving), episodes cut off at `cap`.
    pub fn of(world: &World, cap: u64) -> Self {
        let r = world.rewards();
        Self {
            next: world.transitions().to_vec(),
            start: world.start() as usize,
            goal: world.target_start() as usize,
            rewards: [
                r.of(false, false, false),
                r.of(true, false, false),
                r.of(false, false, true),
                r.of(true, false, true),
            ],
            cap,
        }
    }

    /// An empty table for it, every page touched (as qmaze's is when it is made).
    pub fn table(&self) -> Vec<[f64; 4]> {
        let mut q = Vec::with_capacity(self.next.len());
        q.resize(self.next.len(), [0.0f64; 4]);
        q
    }

    /// `episodes` episodes of Q-learning from an empty table: the steps made, and the table.
    pub fn run(&self, episodes: u64, alpha: f64, gamma: f64, epsilon: f64, seed: u64) -> (u64, Vec<[f64; 4]>) {
        let mut q = self.table();
        (self.run_on(&mut q, episodes, alpha, gamma, epsilon, seed), q)
    }

    /// The same on the table `q`: the steps made.
    pub fn run_on(&self, q: &mut [[f64; 4]], episodes: u64, alpha: f64, gamma: f64, epsilon: f64, seed: u64) -> u64 {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss, clippy::cast_precision_loss)]
        let threshold = (epsilon * u64::MAX as f64) as u64;
        let mut steps = 0;
        for _ in 0..episodes {
            let mut s = self.start;
            for _ in 0..self.cap {
                let draw = rng.next_u64();
                let a = if draw < threshold { (draw & 3) as usize } else { first_best(&q[s]) };
                let s2 = self.next[s][a] as usize;
                let done = s2 == self.goal;
                let reward = self.rewards[usize::from(s2 == s) | (usize::from(done) << 1)];
                let next = if done { 0.0 } else { q[s2].iter().copied().fold(f64::NEG_INFINITY, f64::max) };
                let old = q[s][a];
                q[s][a] = old + alpha * (reward + gamma * next - old);
                steps += 1;
                s = s2;
                if done {
                    break;
                }
            }
        }
        steps
    }
}

/// The first of the largest of four values.
fn first_best(r: &[f64; 4]) -> usize {
    let mut best = 0;
    for a in 1..4 {
        if r[a] > r[best] {
            best = a;
        }
    }
    best
}
