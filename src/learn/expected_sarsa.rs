//! Expected SARSA: `Q(s,a) ← Q(s,a) + α (r + γ Σ_a′ π(a′|s′) Q(s′,a′) − Q(s,a))`, the value of
//! the next state under the ε-greedy policy itself: `(1 − ε)·max Q(s′,·) + ε·mean Q(s′,·)` (an
//! exploring move is any of the four). SARSA's target without the luck of the draw.

use rand::Rng;

use super::{Algorithm, Ctx, Learner, QTable, Transition, Update, backup};

/// The ε-greedy policy's expected value of a row.
#[inline(always)]
#[must_use]
pub fn expected_value(row: &[f64; 4], max: f64, epsilon: f64) -> f64 {
    (1.0 - epsilon) * max + epsilon * (row[0] + row[1] + row[2] + row[3]) / 4.0
}

/// Expected SARSA: ε-greedy, like the others.
#[derive(Debug, Clone, Copy, Default)]
pub struct ExpectedSarsa;

impl Learner for ExpectedSarsa {
    fn algorithm(&self) -> Algorithm {
        Algorithm::ExpectedSarsa
    }

    #[inline(always)]
    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, _rng: &mut R) -> Update {
        let next = if t.done { 0.0 } else { expected_value(q.row(t.s2), q.max(t.s2), ctx.explore.epsilon()) };
        backup(q, t.s, t.a, t.reward, next, ctx.alpha, ctx.gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::Explore;
    use rand::SeedableRng;

    #[test]
    fn the_target_is_the_epsilon_greedy_expectation_checked_by_hand() {
        let maze = crate::maze::format::parse("map = '''\nSG\n'''", "t", "t").expect("valid");
        let w = crate::world::World::new(&maze).expect("world");
        let mut q = QTable::new(w.states());
        q.set(1, 0, 8.0);
        q.set(1, 3, 4.0);
        let ctx = Ctx { world: &w, alpha: 0.5, gamma: 0.9, explore: Explore::new(0.2) };
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(1);
        let t = Transition { s: 0, a: 3, reward: -1.0, s2: 1, done: false };
        let u = ExpectedSarsa.learn(&mut q, &t, &ctx, &mut rng);
        // next = 0.8 × max 8 + 0.2 × mean (8 + 0 + 0 + 4)/4 = 6.4 + 0.6 = 7.0
        assert!((u.next_value - 7.0).abs() < 1e-12, "{u:?}");
        // Q(0, →) = 0 + 0.5 × (−1 + 0.9 × 7.0 − 0) = 2.65
        assert!((q.get(0, 3) - 2.65).abs() < 1e-12);
        let end =
            ExpectedSarsa.learn(&mut q, &Transition { s: 1, a: 3, reward: 100.0, s2: 1, done: true }, &ctx, &mut rng);
        assert_eq!(end.next_value, 0.0, "nothing to bootstrap at the end");
        assert!((q.get(1, 3) - 52.0).abs() < 1e-12, "4 + 0.5 × (100 − 4)");
    }
}
