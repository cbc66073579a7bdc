//! SARSA: `Q(s,a) ← Q(s,a) + α (r + γ Q(s′,a′) − Q(s,a))`, where `a′` is the move the
//! ε-greedy policy will really take next: on-policy, so it learns the value of exploring too.

use rand::Rng;

use super::{Algorithm, Choice, Ctx, Learner, QTable, Transition, Update, backup};

/// The move chosen while learning from a step and taken on the next one (SARSA, Q(λ) and
/// SARSA(λ) need `a′` before they update).
#[derive(Debug, Clone, Copy, Default)]
pub struct NextMove(Option<Choice>);

impl NextMove {
    /// The move chosen for `s` already, or a fresh ε-greedy one.
    #[inline(always)]
    pub fn take<R: Rng + ?Sized>(&mut self, q: &QTable, s: usize, ctx: &Ctx<'_>, rng: &mut R) -> Choice {
        self.0.take().unwrap_or_else(|| ctx.explore.choose(q, s, rng))
    }

    /// Chooses the move from `t.s2` and keeps it for the next step (`None` where the episode
    /// ended).
    #[inline(always)]
    pub fn choose<R: Rng + ?Sized>(
        &mut self,
        q: &QTable,
        t: &Transition,
        ctx: &Ctx<'_>,
        rng: &mut R,
    ) -> Option<Choice> {
        self.0 = (!t.done).then(|| ctx.explore.choose(q, t.s2, rng));
        self.0
    }

    /// Forgets it.
    pub fn clear(&mut self) {
        self.0 = None;
    }
}

/// SARSA. It chooses `a′` while learning and takes it on the next step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sarsa {
    next: NextMove,
}

impl Learner for Sarsa {
    fn algorithm(&self) -> Algorithm {
        Algorithm::Sarsa
    }

    fn begin_episode(&mut self) {
        self.next.clear();
    }

    #[inline(always)]
    fn act<R: Rng + ?Sized>(&mut self, q: &QTable, s: usize, ctx: &Ctx<'_>, rng: &mut R) -> Choice {
        self.next.take(q, s, ctx, rng)
    }

    #[inline(always)]
    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, rng: &mut R) -> Update {
        let next = self.next.choose(q, t, ctx, rng).map_or(0.0, |c| q.get(t.s2, c.action));
        backup(q, t.s, t.a, t.reward, next, ctx.alpha, ctx.gamma)
    }

    fn forget(&mut self) {
        self.next.clear();
    }
}
