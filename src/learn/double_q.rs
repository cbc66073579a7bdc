//! Double Q-learning (van Hasselt, 2010): two tables `Q_A` and `Q_B`; each step a coin picks
//! the one updated, and the other values the move it thinks best:
//! `Q_A(s,a) ← Q_A(s,a) + α (r + γ Q_B(s′, argmax_a′ Q_A(s′,a′)) − Q_A(s,a))` (or the same
//! with A and B swapped). Max over noisy estimates is biased upwards; choosing with one table
//! and valuing with the other is not. The Q-table the robot acts on, and the screen shows, is
//! their mean `(Q_A + Q_B)/2` (acting on it is acting on their sum).

use rand::Rng;

use super::{Algorithm, Ctx, Learner, QTable, Transition, Update, backup, qtable::best_of};

/// Which of the two tables a step updated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Half {
    /// `Q_A`.
    A,
    /// `Q_B`.
    B,
}

impl Half {
    /// `A` or `B`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::A => "A",
            Self::B => "B",
        }
    }

    /// The other one.
    #[must_use]
    pub const fn other(self) -> Self {
        match self {
            Self::A => Self::B,
            Self::B => Self::A,
        }
    }
}

/// Double Q-learning's two tables, and what its last step did.
#[derive(Debug, Clone, Default)]
pub struct DoubleQ {
    a: QTable,
    b: QTable,
    /// The two start from the Q-table at the first step (after a reset or a switch).
    synced: bool,
    last: Option<(Half, f64)>,
}

impl DoubleQ {
    /// The two tables for `states` states, their memory reserved first (the first step copies
    /// the Q-table into them without allocating).
    ///
    /// # Errors
    /// The machine cannot give the memory.
    pub fn new(states: usize) -> Result<Self, crate::budget::NoMemory> {
        Ok(Self { a: QTable::try_new(states)?, b: QTable::try_new(states)?, synced: false, last: None })
    }

    /// The table `half`.
    #[must_use]
    pub const fn table(&self, half: Half) -> &QTable {
        match half {
            Half::A => &self.a,
            Half::B => &self.b,
        }
    }

    /// The half the last step updated and the mean it left in the Q-table.
    #[must_use]
    pub const fn last(&self) -> Option<(Half, f64)> {
        self.last
    }
}

impl Learner for DoubleQ {
    fn algorithm(&self) -> Algorithm {
        Algorithm::DoubleQ
    }

    #[inline]
    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, rng: &mut R) -> Update {
        if !self.synced {
            self.a.copy_from(q);
            self.b.copy_from(q);
            self.synced = true;
        }
        let half = if rng.next_u64() & 1 == 0 { Half::A } else { Half::B };
        let (updated, other) = match half {
            Half::A => (&mut self.a, &self.b),
            Half::B => (&mut self.b, &self.a),
        };
        let next = if t.done { 0.0 } else { other.get(t.s2, best_of(updated.row(t.s2))) };
        let u = backup(updated, t.s, t.a, t.reward, next, ctx.alpha, ctx.gamma);
        let mean = f64::midpoint(self.a.get(t.s, t.a), self.b.get(t.s, t.a));
        q.set(t.s, t.a, mean);
        self.last = Some((half, mean));
        u
    }

    fn forget(&mut self) {
        self.synced = false;
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::Explore;
    use rand::SeedableRng;

    #[test]
    fn one_table_chooses_the_other_values_checked_by_hand() {
        let maze = crate::maze::format::parse("map = '''\nS.G\n'''", "t", "t").expect("valid");
        let w = crate::world::World::new(&maze).expect("world");
        let mut q = QTable::new(w.states());
        let mut l = DoubleQ::new(w.states()).expect("memory");
        let ctx = Ctx { world: &w, alpha: 0.5, gamma: 0.9, explore: Explore::new(0.0) };
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
        // the first step copies the Q-table into both halves
        l.learn(&mut q, &Transition { s: 0, a: 0, reward: 0.0, s2: 0, done: false }, &ctx, &mut rng);
        l.a.set(1, 3, 10.0); // A thinks → best at the middle cell, and B values it at 2
        l.a.set(1, 2, 6.0);
        l.b.set(1, 3, 2.0);
        l.b.set(1, 2, 20.0); // B thinks ← best, and A values it at 6
        let t = Transition { s: 0, a: 3, reward: -1.0, s2: 1, done: false };
        let (mut seen_a, mut seen_b) = (false, false);
        for _ in 0..64 {
            let (qa, qb) = (l.a.get(0, 3), l.b.get(0, 3));
            let u = l.learn(&mut q, &t, &ctx, &mut rng);
            let (half, mean) = l.last().expect("a step");
            match half {
                // A chooses → (its best), B values it: 2
                Half::A => {
                    assert_eq!(u.next_value, 2.0);
                    assert!((l.a.get(0, 3) - (qa + 0.5 * (-1.0 + 0.9 * 2.0 - qa))).abs() < 1e-12);
                    assert_eq!(l.b.get(0, 3), qb, "the other half is left alone");
                    seen_a = true;
                }
                // B chooses ← (its best), A values it: 6
                Half::B => {
                    assert_eq!(u.next_value, 6.0);
                    assert!((l.b.get(0, 3) - (qb + 0.5 * (-1.0 + 0.9 * 6.0 - qb))).abs() < 1e-12);
                    assert_eq!(l.a.get(0, 3), qa);
                    seen_b = true;
                }
            }
            assert_eq!(mean, f64::midpoint(l.a.get(0, 3), l.b.get(0, 3)));
            assert_eq!(q.get(0, 3), mean, "the Q-table shows their mean");
        }
        assert!(seen_a && seen_b, "the coin picks both");
        l.forget();
        assert!(l.last().is_none());
    }
}
