//! Improved Q-learning after the paper's eq. (4):
//! `Q(s,a) ← Q(s,a) + α′ (r + F + γ′ max_a′ Q(s′,a′) − Q(s,a))`, with three parts, each
//! switchable on its own:
//!
//! - (a) **dynamic reward** `F`: potential-based shaping `F = γ′Φ(s′) − Φ(s)`,
//!   `Φ(s) = −w·manhattan(robot, target)` (`Φ = 0` at the target), which keeps the optimal
//!   policy; or the paper's literal bonus inside a radius of the target.
//! - (b) **memory**: a Dyna-Q model of the transitions seen; after every real step, `n`
//!   remembered `(s, a)` pairs drawn at random are backed up again from the model.
//! - (c) **α′ and γ′**: `α′ = α + (1 − α)/(1 + n(s,a))` with `n(s,a)` the real visits of
//!   `(s, a)` before this one (the first visit learns fully, later ones tend to α), and
//!   `γ′ = max(γ, 1 − α′)`: the paper's smooth paths came where α + γ ≈ 1.

use rand::{Rng, RngExt};

use super::{Algorithm, Ctx, Improvements, Learner, QTable, Shaping, Transition, Update, backup};
use crate::world::World;

#[derive(Debug, Clone, Copy, Default)]
struct Remembered {
    reward: f64,
    s2: u32,
    done: bool,
}

/// One planning backup made from memory, for the step-through view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Replayed {
    /// The state replayed.
    pub s: usize,
    /// The move replayed.
    pub a: usize,
    /// `Q(s, a)` before.
    pub old: f64,
    /// `Q(s, a)` after.
    pub new: f64,
}

/// Improved Q-learning. Its tables have one entry per `(s, a)`, like the Q-table.
#[derive(Debug, Clone)]
pub struct Improved {
    parts: Improvements,
    visits: Vec<[u32; 4]>,
    model: Vec<[Remembered; 4]>,
    /// `(s, a)` pairs in the model, as `4s + a`; reserved in full, so pushing never allocates.
    seen: Vec<u32>,
    replayed: Vec<Replayed>,
}

impl Improved {
    /// A learner for a table of `states` rows.
    #[must_use]
    pub fn new(parts: Improvements, states: usize) -> Self {
        let memory = parts.planning > 0;
        Self {
            parts,
            visits: vec![[0; 4]; states],
            model: if memory { vec![[Remembered::default(); 4]; states] } else { Vec::new() },
            seen: Vec::with_capacity(if memory { states * 4 } else { 0 }),
            replayed: Vec::with_capacity(parts.planning as usize),
        }
    }

    /// The parts switched on.
    #[must_use]
    pub const fn parts(&self) -> &Improvements {
        &self.parts
    }

    /// Real visits of `(s, a)` so far.
    #[must_use]
    pub fn visits(&self, s: usize, a: usize) -> u32 {
        self.visits.get(s).map_or(0, |v| v[a & 3])
    }

    /// The planning backups of the last step.
    #[must_use]
    pub fn replayed(&self) -> &[Replayed] {
        &self.replayed
    }

    /// Pairs in memory.
    #[must_use]
    pub fn remembered(&self) -> usize {
        self.seen.len()
    }

    /// `(α′, γ′)` for a pair visited `n` times before.
    #[must_use]
    pub fn rates(&self, n: u32, alpha: f64, gamma: f64) -> (f64, f64) {
        if !self.parts.adaptive {
            return (alpha, gamma);
        }
        let a = alpha + (1.0 - alpha) / (1.0 + f64::from(n));
        (a, gamma.max(1.0 - a))
    }

    fn potential(&self, world: &World, s: usize) -> f64 {
        let (robot, target) = world.cells_of(s);
        -self.parts.shaping_weight * f64::from(world.manhattan(robot, target))
    }

    /// The shaping term `F` for `s → s2`.
    fn shaping(&self, world: &World, s: usize, s2: usize, done: bool, gamma: f64) -> f64 {
        match self.parts.shaping {
            Shaping::Off => 0.0,
            Shaping::Potential => {
                let next = if done { 0.0 } else { self.potential(world, s2) };
                gamma * next - self.potential(world, s)
            }
            Shaping::Radius => {
                let (robot, target) = world.cells_of(s2);
                if !done && world.manhattan(robot, target) <= self.parts.radius { self.parts.radius_bonus } else { 0.0 }
            }
        }
    }

    fn backup_one(&self, q: &mut QTable, world: &World, s: usize, a: usize, r: Remembered, rates: (f64, f64)) -> Update {
        let (alpha, gamma) = rates;
        let s2 = r.s2 as usize;
        let f = self.shaping(world, s, s2, r.done, gamma);
        let next = if r.done { 0.0 } else { q.max(s2) };
        let mut u = backup(q, s, a, r.reward + f, next, alpha, gamma);
        u.shaping = f;
        u
    }
}

impl Learner for Improved {
    fn algorithm(&self) -> Algorithm {
        Algorithm::Improved
    }

    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, rng: &mut R) -> Update {
        let n = self.visits[t.s][t.a];
        self.visits[t.s][t.a] = n.saturating_add(1);
        let seen = Remembered { reward: t.reward, s2: crate::maze::to_u32(t.s2), done: t.done };
        let mut u = self.backup_one(q, ctx.world, t.s, t.a, seen, self.rates(n, ctx.alpha, ctx.gamma));
        self.replayed.clear();
        if self.parts.planning == 0 {
            return u;
        }
        if self.visits[t.s][t.a] == 1 {
            self.seen.push(crate::maze::to_u32(t.s * 4 + t.a));
        }
        self.model[t.s][t.a] = seen;
        for _ in 0..self.parts.planning {
            let pair = self.seen[rng.random_range(0..self.seen.len())] as usize;
            let (s, a) = (pair / 4, pair % 4);
            let rates = self.rates(self.visits[s][a].saturating_sub(1), ctx.alpha, ctx.gamma);
            let p = self.backup_one(q, ctx.world, s, a, self.model[s][a], rates);
            self.replayed.push(Replayed { s, a, old: p.old, new: p.new });
        }
        u.backups += self.parts.planning;
        u
    }

    fn forget(&mut self) {
        self.visits.fill([0; 4]);
        self.model.fill([Remembered::default(); 4]);
        self.seen.clear();
        self.replayed.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_visit_learns_fully_then_tends_to_alpha() {
        let l = Improved::new(Improvements::default(), 1);
        assert_eq!(l.rates(0, 0.3, 0.5), (1.0, 0.5));
        let (a, g) = l.rates(1, 0.3, 0.5);
        assert!((a - 0.65).abs() < 1e-12 && (g - 0.5).abs() < 1e-12);
        let (a, g) = l.rates(1_000_000, 0.3, 0.5);
        assert!((a - 0.3).abs() < 1e-5 && (g - 0.7).abs() < 1e-5, "γ′ = 1 − α′ when γ is below it");
        let off = Improved::new(Improvements { adaptive: false, ..Improvements::default() }, 1);
        assert_eq!(off.rates(7, 0.3, 0.5), (0.3, 0.5));
    }
}
