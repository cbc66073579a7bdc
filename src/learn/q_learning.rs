//! Q-learning, the paper's Algorithm 1 with its eq. (3):
//! `Q(s,a) ← Q(s,a) + α (r + γ max_a′ Q(s′,a′) − Q(s,a))`, ε-greedy.

use rand::Rng;

use super::{Algorithm, Ctx, Learner, QTable, Transition, Update, backup};

/// Plain Q-learning: off-policy, it bootstraps from the best next move whatever it does next.
#[derive(Debug, Clone, Copy, Default)]
pub struct QLearning;

impl Learner for QLearning {
    fn algorithm(&self) -> Algorithm {
        Algorithm::Q
    }

    #[inline(always)]
    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, _rng: &mut R) -> Update {
        let next = if t.done { 0.0 } else { q.max(t.s2) };
        backup(q, t.s, t.a, t.reward, next, ctx.alpha, ctx.gamma)
    }
}
