//! SARSA: `Q(s,a) ← Q(s,a) + α (r + γ Q(s′,a′) − Q(s,a))`, where `a′` is the move the
//! ε-greedy policy will really take next: on-policy, so it learns the value of exploring too.

use rand::Rng;

use super::{Algorithm, Choice, Ctx, Learner, QTable, Transition, Update, backup};

/// SARSA. It chooses `a′` while learning and takes it on the next step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sarsa {
    next: Option<Choice>,
}

impl Learner for Sarsa {
    fn algorithm(&self) -> Algorithm {
        Algorithm::Sarsa
    }

    fn begin_episode(&mut self) {
        self.next = None;
    }

    #[inline(always)]
    fn act<R: Rng + ?Sized>(&mut self, q: &QTable, s: usize, ctx: &Ctx<'_>, rng: &mut R) -> Choice {
        self.next.take().unwrap_or_else(|| ctx.explore.choose(q, s, rng))
    }

    #[inline(always)]
    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, rng: &mut R) -> Update {
        let next = if t.done {
            self.next = None;
            0.0
        } else {
            let c = ctx.explore.choose(q, t.s2, rng);
            self.next = Some(c);
            q.get(t.s2, c.action)
        };
        backup(q, t.s, t.a, t.reward, next, ctx.alpha, ctx.gamma)
    }

    fn forget(&mut self) {
        self.next = None;
    }
}
