//! Eligibility traces: Watkins's Q(λ) and SARSA(λ) (Sutton & Barto, §12.7 and §12.10). Each
//! step's TD error `δ` moves every pair by `α·δ·e(s,a)`, where the trace `e` is 1 for the pair
//! just taken (replacing traces) and decays by `γλ` a step after, so one step's news reaches
//! the pairs that led to it at once:
//!
//! - SARSA(λ): `δ = r + γ Q(s′,a′) − Q(s,a)`, `a′` the move taken next;
//! - Q(λ): `δ = r + γ max Q(s′,·) − Q(s,a)`, and every trace is cut to 0 after an exploring
//!   move (the greedy policy it learns would not have taken it).
//!
//! Traces below [`CUTOFF`] are dropped, so a step costs the pairs still traced, not the table.

use rand::Rng;

use super::sarsa::NextMove;
use super::{Algorithm, Choice, Ctx, Learner, QTable, Transition, Update};

/// A trace below this is dropped.
pub const CUTOFF: f64 = 1e-3;

/// The traces: one per pair, and the pairs whose trace is not 0.
#[derive(Debug, Clone, Default)]
pub struct Traces {
    e: Vec<[f64; 4]>,
    live: Vec<u32>,
}

impl Traces {
    /// Bytes the traces of `states` states take: a row each, and room for every pair traced.
    #[must_use]
    pub const fn bytes(states: usize) -> u64 {
        crate::budget::per_state(states, size_of::<[f64; 4]>() + 4 * size_of::<u32>())
    }

    fn new(states: usize) -> Result<Self, crate::budget::NoMemory> {
        Ok(Self { e: crate::budget::filled(states, [0.0; 4])?, live: crate::budget::reserved(states * 4)? })
    }

    /// `e(s, a)`.
    #[must_use]
    pub fn get(&self, s: usize, a: usize) -> f64 {
        self.e.get(s).map_or(0.0, |r| r[a & 3])
    }

    /// Every row, as the heatmap reads them.
    #[must_use]
    pub fn rows(&self) -> &[[f64; 4]] {
        &self.e
    }

    /// Pairs traced now.
    #[must_use]
    pub fn len(&self) -> usize {
        self.live.len()
    }

    /// Whether none is.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.live.is_empty()
    }

    /// `e(s, a) ← 1`.
    fn mark(&mut self, s: usize, a: usize) {
        let e = &mut self.e[s][a & 3];
        if *e == 0.0 {
            // at most one entry per pair: the capacity is every pair, so this never allocates
            self.live.push(crate::maze::to_u32(s * 4 + (a & 3)));
        }
        *e = 1.0;
    }

    /// `Q ← Q + step·e` for every traced pair, then `e ← decay·e`; returns the pairs moved.
    fn apply(&mut self, q: &mut QTable, step: f64, decay: f64) -> u32 {
        let moved = crate::maze::to_u32(self.live.len());
        let mut i = 0;
        while i < self.live.len() {
            let slot = self.live[i] as usize;
            let (s, a) = (slot / 4, slot % 4);
            let e = self.e[s][a];
            q.set(s, a, q.get(s, a) + step * e);
            let after = e * decay;
            if after < CUTOFF {
                self.e[s][a] = 0.0;
                self.live.swap_remove(i);
            } else {
                self.e[s][a] = after;
                i += 1;
            }
        }
        moved
    }

    fn clear(&mut self) {
        for &slot in &self.live {
            self.e[slot as usize / 4][slot as usize % 4] = 0.0;
        }
        self.live.clear();
    }
}

/// Which of the two the learner is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Q,
    Sarsa,
}

/// Q(λ) or SARSA(λ): both choose `a′` before they update, like SARSA.
#[derive(Debug, Clone)]
pub struct Lambda {
    kind: Kind,
    #[allow(clippy::struct_field_names, reason = "λ is the method's own name for its decay")]
    lambda: f64,
    traces: Traces,
    next: NextMove,
    /// The last step's TD error δ and whether Q(λ) cut the traces after it.
    last: Option<(f64, bool)>,
}

impl Lambda {
    /// Q(λ) (`algorithm` is [`Algorithm::QLambda`]) or SARSA(λ) for `states` states, the
    /// traces' memory reserved first.
    ///
    /// # Errors
    /// The machine cannot give the memory.
    pub fn new(algorithm: Algorithm, lambda: f64, states: usize) -> Result<Self, crate::budget::NoMemory> {
        let kind = if algorithm == Algorithm::QLambda { Kind::Q } else { Kind::Sarsa };
        Ok(Self { kind, lambda, traces: Traces::new(states)?, next: NextMove::default(), last: None })
    }

    /// λ.
    #[must_use]
    pub const fn lambda(&self) -> f64 {
        self.lambda
    }

    /// The traces now.
    #[must_use]
    pub const fn traces(&self) -> &Traces {
        &self.traces
    }

    /// The last step's TD error δ, and whether the traces were cut after it (Q(λ) after an
    /// exploring move).
    #[must_use]
    pub const fn last(&self) -> Option<(f64, bool)> {
        self.last
    }

    /// The bootstrapped value and whether the traces survive the move `next` from `s2`.
    fn target(&self, q: &QTable, t: &Transition, next: Option<Choice>) -> (f64, bool) {
        match (next, self.kind) {
            (None, _) => (0.0, false),
            (Some(c), Kind::Sarsa) => (q.get(t.s2, c.action), true),
            // a′ is greedy if it is one of the best, however the tie was broken
            (Some(c), Kind::Q) => (q.max(t.s2), q.get(t.s2, c.action) == q.max(t.s2)),
        }
    }
}

impl Learner for Lambda {
    fn algorithm(&self) -> Algorithm {
        match self.kind {
            Kind::Q => Algorithm::QLambda,
            Kind::Sarsa => Algorithm::SarsaLambda,
        }
    }

    fn begin_episode(&mut self) {
        self.next.clear();
        self.traces.clear();
    }

    #[inline(always)]
    fn act<R: Rng + ?Sized>(&mut self, q: &QTable, s: usize, ctx: &Ctx<'_>, rng: &mut R) -> Choice {
        self.next.take(q, s, ctx, rng)
    }

    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, rng: &mut R) -> Update {
        let chosen = self.next.choose(q, t, ctx, rng);
        let (next_value, keep) = self.target(q, t, chosen);
        let old = q.get(t.s, t.a);
        let delta = t.reward + ctx.gamma * next_value - old;
        self.traces.mark(t.s, t.a);
        let decay = if keep { ctx.gamma * self.lambda } else { 0.0 };
        let backups = self.traces.apply(q, ctx.alpha * delta, decay);
        self.last = Some((delta, !keep && !t.done));
        let new = q.get(t.s, t.a);
        Update { old, new, next_value, alpha: ctx.alpha, gamma: ctx.gamma, shaping: 0.0, backups }
    }

    fn forget(&mut self) {
        self.next.clear();
        self.traces.clear();
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::Explore;
    use rand::SeedableRng;

    fn corridor() -> crate::world::World {
        let maze = crate::maze::format::parse("map = '''\nS.G\n'''", "t", "t").expect("valid");
        crate::world::World::new(&maze).expect("world")
    }

    #[test]
    fn sarsa_lambda_sends_the_td_error_back_along_the_trace_checked_by_hand() {
        let w = corridor();
        let mut q = QTable::new(w.states());
        q.set(1, 3, 10.0); // → is greedy at the middle cell
        let mut l = Lambda::new(Algorithm::SarsaLambda, 0.8, w.states()).expect("memory");
        let ctx = Ctx { world: &w, alpha: 0.5, gamma: 0.9, explore: Explore::new(0.0) };
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(1);
        l.begin_episode();
        let u = l.learn(&mut q, &Transition { s: 0, a: 3, reward: -1.0, s2: 1, done: false }, &ctx, &mut rng);
        // δ = −1 + 0.9 × Q(1, →) 10 − 0 = 8; Q(0, →) = 0 + 0.5 × 8 × 1 = 4; e(0, →) = 0.9 × 0.8
        assert_eq!(l.last(), Some((8.0, false)));
        assert_eq!((u.old, u.new, u.backups), (0.0, 4.0, 1));
        assert!((l.traces().get(0, 3) - 0.72).abs() < 1e-12);
        let u = l.learn(&mut q, &Transition { s: 1, a: 3, reward: 100.0, s2: 2, done: true }, &ctx, &mut rng);
        // δ = 100 − 10 = 90: Q(1, →) = 10 + 45, and Q(0, →) = 4 + 0.5 × 90 × 0.72 = 36.4
        assert_eq!(u.backups, 2, "both traced pairs moved");
        assert!((q.get(1, 3) - 55.0).abs() < 1e-12);
        assert!((q.get(0, 3) - 36.4).abs() < 1e-12);
        assert!(l.traces().is_empty(), "the episode's end clears the traces");
    }

    #[test]
    fn q_lambda_cuts_the_traces_after_an_exploring_move() {
        let w = corridor();
        let ctx = Ctx { world: &w, alpha: 0.5, gamma: 0.9, explore: Explore::new(1.0) };
        let t = Transition { s: 0, a: 3, reward: -1.0, s2: 1, done: false };
        let (mut cut, mut kept) = (false, false);
        for seed in 0..32 {
            let mut q = QTable::new(w.states());
            q.set(1, 3, 10.0);
            let mut l = Lambda::new(Algorithm::QLambda, 0.8, w.states()).expect("memory");
            let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
            l.learn(&mut q, &t, &ctx, &mut rng);
            // Q(λ) bootstraps from max Q(1, ·) whatever it does next: δ = −1 + 9 = 8
            assert!((q.get(0, 3) - 4.0).abs() < 1e-12);
            let next = l.act(&q, 1, &ctx, &mut rng).action;
            if next == 3 {
                assert_eq!(l.last(), Some((8.0, false)));
                assert!((l.traces().get(0, 3) - 0.72).abs() < 1e-12, "a greedy move keeps the trace");
                kept = true;
            } else {
                assert_eq!(l.last(), Some((8.0, true)));
                assert!(l.traces().is_empty(), "an exploring move {next} cuts it");
                cut = true;
            }
        }
        assert!(cut && kept);
    }
}
