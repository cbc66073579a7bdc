//! Improved Q-learning after the paper's eq. (4):
//! `Q(s,a) ← Q(s,a) + α′ (r + F + γ′ max_a′ Q(s′,a′) − Q(s,a))`, with three parts, each
//! switchable on its own:
//!
//! - (a) **dynamic reward** `F`: potential-based shaping `F = γ′Φ(s′) − Φ(s)`,
//!   `Φ(s) = −w·manhattan(robot, target)` (`Φ = 0` at the target), which keeps the optimal
//!   policy; or the paper's literal bonus inside a radius of the target. Each step of it pays
//!   `(1 − γ′)·w·d` more for being `d` cells away, so far from the target, on a big grid, it
//!   would pay for going round in circles (measured: every episode at the step cap on a 64 × 64
//!   maze); `w` is therefore capped at `|step| / (2 (1 − γ′) d_max)`, `d_max` = width + height.
//!   Read again (issue 14): the cap leaves `F` small below γ′ = 1 (0.06–0.56 a step at γ′ 0.8
//!   on 16 × 16). The literal "high reward around the target" as a potential,
//!   `Φ = w·(d_max − d)` uncapped (no loop pays, `(γ′ − 1)Φ ≤ 0`), was measured against it:
//!   more episodes on 6 of 7 mazes (open α 0.5 γ 0.99: 31 against 11; close α 0.8 γ 0.3 no
//!   longer converges), because an optimistic start explores every cell. The cap stays.
//! - (b) **memory**: a Dyna-Q model of the transitions seen; after every real step, `n`
//!   remembered `(s, a)` pairs drawn at random are backed up again from the model.
//! - (c) **α′ and γ′**: `α′ = α + (1 − α)/(1 + n(s,a))` with `n(s,a)` the real visits of
//!   `(s, a)` before this one (the first visit learns fully, later ones tend to α), and
//!   `γ′ = max(γ, 1 − α)`: the paper's smooth paths came where α + γ ≈ 1. γ′ is one number for
//!   the run (it depends on α, not on α′), so that shaping and backups discount alike and the
//!   shaping stays potential-based (a γ′ varying per pair made the learned policy loop).

pub mod memory;
pub mod sweeping;

use rand::Rng;

use super::{Algorithm, Ctx, Improvements, Learner, PlanningOrder, QTable, Shaping, Transition, Update, backup};
use crate::world::World;
use memory::{Entry, Memory, NONE, Seen};
use sweeping::Sweeping;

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
    /// Its |TD error| when it left the queue (prioritized planning).
    pub priority: Option<f64>,
}

/// Prioritized planning's queue, as the step panel shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Queue {
    /// Pairs queued.
    pub len: usize,
    /// The pair that leaves it next: its state, move and |TD error|.
    pub next: Option<(usize, usize, f64)>,
}

/// Improved Q-learning. Its tables have one entry per `(s, a)`, like the Q-table.
#[derive(Debug, Clone)]
pub struct Improved {
    /// The learner it is: improved, or Dyna-Q (its memory part alone).
    named: Algorithm,
    parts: Improvements,
    visits: Vec<[u32; 4]>,
    /// The model of what each pair tried led to (empty without memory).
    memory: Memory,
    /// Prioritized planning's queue (`None`: uniform, or no memory).
    sweeping: Option<Sweeping>,
    replayed: Vec<Replayed>,
    /// Manhattan distance from the robot to the target in each state (for shaping).
    distance: Vec<u32>,
    /// `|step| / (2 d_max)`: the shaping weight's cap is this over `1 − γ′`.
    weight_cap: f64,
    /// The bits of the last γ′ and the shaping weight at it (a division a step saved).
    weight: (u64, f64),
}

impl Improved {
    /// Bytes the learner with `parts` takes beside the Q-table for `states` states: its visit
    /// counts, the distances shaping reads, the memory planning replays and its queue.
    #[must_use]
    pub const fn bytes(parts: Improvements, states: usize) -> u64 {
        let mut bytes = crate::budget::per_state(states, size_of::<[u32; 4]>());
        if !matches!(parts.shaping, Shaping::Off) {
            bytes += crate::budget::per_state(states, size_of::<u32>());
        }
        if parts.planning > 0 {
            bytes += Memory::bytes(states);
            if matches!(parts.planning_order, PlanningOrder::Priority) {
                bytes += Sweeping::bytes(states);
            }
        }
        bytes
    }

    /// Dyna-Q (Sutton and Barto §8.2) with `parts`' planning updates: this learner with its
    /// memory alone ([`Improvements::dyna_q`]).
    ///
    /// # Errors
    /// The machine cannot give the memory.
    pub fn dyna_q(parts: Improvements, world: &World) -> Result<Self, crate::budget::NoMemory> {
        Ok(Self { named: Algorithm::DynaQ, ..Self::new(parts.dyna_q(), world)? })
    }

    /// Improved Q-learning with `parts`, for `world`'s Q-table, its memory reserved first.
    ///
    /// # Errors
    /// The machine cannot give the memory.
    pub fn new(parts: Improvements, world: &World) -> Result<Self, crate::budget::NoMemory> {
        let states = world.states();
        let memory = parts.planning > 0;
        let mut distance = Vec::new();
        if parts.shaping != Shaping::Off {
            distance = crate::budget::reserved(states)?;
            distance.extend((0..states).map(|s| {
                let (robot, target) = world.cells_of(s);
                world.manhattan(robot, target)
            }));
        }
        let d_max = (world.width() + world.maze().height()) as f64;
        let prioritized = memory && parts.planning_order == PlanningOrder::Priority;
        Ok(Self {
            named: Algorithm::Improved,
            weight_cap: world.rewards().step.abs() / (2.0 * d_max),
            distance,
            parts,
            visits: crate::budget::filled(states, [0; 4])?,
            memory: if memory { Memory::new(states)? } else { Memory::default() },
            sweeping: if prioritized { Some(Sweeping::new(states, parts.planning_threshold)?) } else { None },
            replayed: crate::budget::reserved(parts.planning as usize)?,
            weight: (u64::MAX, 0.0),
        })
    }

    /// Whether the rates adapt (α′ and γ′, part c).
    #[must_use]
    pub const fn adaptive(&self) -> bool {
        self.parts.adaptive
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

    /// Prioritized planning's queue after the last step (`None` for uniform planning).
    #[must_use]
    pub fn queue(&self) -> Option<Queue> {
        let sw = self.sweeping.as_ref()?;
        let next = sw.top().map(|(slot, p)| {
            let e = self.memory.entry(slot);
            (e.s(), e.a(), p)
        });
        Some(Queue { len: sw.len(), next })
    }

    /// `(α′, γ′)` for a pair visited `n` times before.
    #[must_use]
    pub fn rates(&self, n: u32, alpha: f64, gamma: f64) -> (f64, f64) {
        if !self.parts.adaptive {
            return (alpha, gamma);
        }
        (alpha + (1.0 - alpha) / (1.0 + f64::from(n)), gamma.max(1.0 - alpha))
    }

    /// The potential's weight `w` at discount `gamma`, after the cap.
    #[must_use]
    pub fn shaping_weight(&self, gamma: f64) -> f64 {
        let w = self.parts.shaping_weight;
        if gamma < 1.0 { w.min(self.weight_cap / (1.0 - gamma)) } else { w }
    }

    /// The shaping term `F` for `s → s2`.
    fn shaping(&self, s: usize, s2: usize, done: bool, gamma: f64) -> f64 {
        match self.parts.shaping {
            Shaping::Off => 0.0,
            Shaping::Potential => {
                let w = if self.weight.0 == gamma.to_bits() { self.weight.1 } else { self.shaping_weight(gamma) };
                let next = if done { 0.0 } else { -w * f64::from(self.distance[s2]) };
                gamma * next + w * f64::from(self.distance[s])
            }
            Shaping::Radius => {
                if !done && self.distance[s2] <= self.parts.radius {
                    self.parts.radius_bonus
                } else {
                    0.0
                }
            }
        }
    }

    /// A backup's `(r + F, α′)` for `s → s2` after `seen.visits` visits, at the rates `(alpha, gamma)`.
    fn numbers(&self, s: usize, s2: usize, done: bool, seen: &Seen, alpha: f64, gamma: f64) -> (f64, f64) {
        let (a2, g2) = self.rates(seen.visits, alpha, gamma);
        (seen.reward + self.shaping(s, s2, done, g2), a2)
    }

    /// Works the memory's numbers out again if α or γ changed since.
    fn keep_up(&mut self, ctx: &Ctx<'_>) {
        if self.memory.is_for(ctx.alpha, ctx.gamma) {
            return;
        }
        let mut memory = std::mem::take(&mut self.memory);
        memory.keep_up(ctx.alpha, ctx.gamma, |e: &Entry, seen: &Seen| {
            self.numbers(e.s(), e.s2(), e.done(), seen, ctx.alpha, ctx.gamma)
        });
        self.memory = memory;
    }

    /// The planning part of a step: backups replayed from memory, uniformly at random or by
    /// priority; returns how many were made.
    pub fn plan<R: Rng + ?Sized>(&mut self, q: &mut QTable, ctx: &Ctx<'_>, rng: &mut R) -> u32 {
        self.replayed.clear();
        if self.memory.is_empty() {
            return 0;
        }
        self.keep_up(ctx);
        let gamma = self.rates(0, ctx.alpha, ctx.gamma).1;
        if self.sweeping.is_some() {
            return self.sweep(q, gamma);
        }
        for _ in 0..self.parts.planning {
            let e = *self.memory.entry(self.memory.draw(rng));
            let (old, new) = replay(q, &e, gamma);
            self.replayed.push(Replayed { s: e.s(), a: e.a(), old, new, priority: None });
        }
        self.parts.planning
    }

    /// Prioritized sweeping: up to `planning` backups, the largest |TD error| first.
    fn sweep(&mut self, q: &mut QTable, gamma: f64) -> u32 {
        let Some(sw) = self.sweeping.as_mut() else { return 0 };
        let mut made = 0;
        while made < self.parts.planning {
            let Some((slot, p)) = sw.pop() else { break };
            let e = *self.memory.entry(slot);
            let before = q.max(e.s());
            let (old, new) = replay(q, &e, gamma);
            made += 1;
            self.replayed.push(Replayed { s: e.s(), a: e.a(), old, new, priority: Some(p) });
            // the pairs before it, if its value moved enough to matter to them (a change of
            // V(s) moves their TD errors by γ times it); not the pair itself, as in Sutton and
            // Barto (re-queueing its remainder (1 − α′)|δ| spent the budget on one pair)
            if gamma * (q.max(e.s()) - before).abs() > sw.theta() {
                queue_into(sw, &self.memory, q, e.s(), gamma);
            }
        }
        made
    }
}

/// The value entry `e` bootstraps from: `max Q(s′, ·)`, 0 where the episode ended.
#[inline(always)]
fn next_value(q: &QTable, e: &Entry) -> f64 {
    if e.done() { 0.0 } else { q.max(e.s2()) }
}

/// A planning backup of entry `e` at discount `gamma`: `Q(s, a)` before and after.
#[inline(always)]
fn replay(q: &mut QTable, e: &Entry, gamma: f64) -> (f64, f64) {
    let u = backup(q, e.s(), e.a(), e.target, next_value(q, e), e.alpha, gamma);
    (u.old, u.new)
}

/// Queues `slot` by its |TD error| now (or takes it out, below θ).
fn queue(sw: &mut Sweeping, memory: &Memory, q: &QTable, slot: usize, gamma: f64) {
    let e = memory.entry(slot);
    sw.set(slot, (e.target + gamma * next_value(q, e) - q.get(e.s(), e.a())).abs());
}

/// Queues every remembered pair that leads into `state` (its value changed).
fn queue_into(sw: &mut Sweeping, memory: &Memory, q: &QTable, state: usize, gamma: f64) {
    // every one of them leads into `state` and not to the episode's end
    let next = gamma * q.max(state);
    let mut k = sw.first_into(state);
    while k != NONE {
        let e = memory.entry(k as usize);
        let p = (e.target + next - q.get(e.s(), e.a())).abs();
        let after = sw.after(k);
        sw.set(k as usize, p);
        k = after;
    }
}

impl Learner for Improved {
    fn algorithm(&self) -> Algorithm {
        self.named
    }

    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, rng: &mut R) -> Update {
        let n = self.visits[t.s][t.a];
        self.visits[t.s][t.a] = n.saturating_add(1);
        let rates = self.rates(n, ctx.alpha, ctx.gamma);
        if self.weight.0 != rates.1.to_bits() {
            self.weight = (rates.1.to_bits(), self.shaping_weight(rates.1));
        }
        let f = self.shaping(t.s, t.s2, t.done, rates.1);
        let before = q.max(t.s);
        let next = if t.done { 0.0 } else { q.max(t.s2) };
        let mut u = backup(q, t.s, t.a, t.reward + f, next, rates.0, rates.1);
        u.shaping = f;
        self.replayed.clear();
        if self.parts.planning == 0 {
            return u;
        }
        self.keep_up(ctx);
        let seen = Seen { reward: t.reward, visits: n };
        let slot = self.memory.record(t.s, t.a, t.s2, t.done, seen, (t.reward + f, rates.0));
        if let Some(sw) = self.sweeping.as_mut() {
            sw.link(slot, (!t.done).then_some(t.s2));
            queue(sw, &self.memory, q, slot, rates.1);
            if rates.1 * (q.max(t.s) - before).abs() > sw.theta() {
                queue_into(sw, &self.memory, q, t.s, rates.1);
            }
        }
        u.backups += self.plan(q, ctx, rng);
        u
    }

    fn forget(&mut self) {
        self.visits.fill([0; 4]);
        self.memory.clear();
        if let Some(sw) = self.sweeping.as_mut() {
            sw.clear();
        }
        self.replayed.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world() -> World {
        let maze = crate::maze::format::parse("map = '''\nS..\n..G\n'''", "t", "t").expect("valid");
        World::new(&maze).expect("world")
    }

    #[test]
    fn first_visit_learns_fully_then_tends_to_alpha() {
        let l = Improved::new(Improvements::default(), &world()).expect("memory");
        assert_eq!(l.rates(0, 0.3, 0.5), (1.0, 0.7), "γ′ = 1 − α when γ is below it");
        let (a, g) = l.rates(1, 0.3, 0.5);
        assert!((a - 0.65).abs() < 1e-12 && (g - 0.7).abs() < 1e-12);
        let (a, g) = l.rates(1_000_000, 0.3, 0.9);
        assert!((a - 0.3).abs() < 1e-5 && (g - 0.9).abs() < 1e-12, "γ′ = γ when γ is above 1 − α");
        let off = Improved::new(Improvements { adaptive: false, ..Improvements::default() }, &world()).expect("memory");
        assert_eq!(off.rates(7, 0.3, 0.5), (0.3, 0.5));
    }

    #[test]
    fn potential_shaping_pays_for_getting_closer() {
        let w = world();
        let l = Improved::new(Improvements::default(), &w).expect("memory");
        // (0,0) is 3 from the target at (2,1); (1,0) is 2
        let toward = l.shaping(0, 1, false, 1.0);
        let away = l.shaping(1, 0, false, 1.0);
        assert_eq!((toward, away), (1.0, -1.0));
        assert_eq!(l.shaping(4, 5, true, 1.0), 1.0, "Φ = 0 at the target");
        // on this 3 x 2 grid the cap is 1 / (2 · 5 · (1 − γ′)): below 1 once γ′ < 0.9
        assert_eq!(l.shaping_weight(0.95), 1.0);
        assert!((l.shaping_weight(0.5) - 0.2).abs() < 1e-12);
        // far from the target, standing still never pays more than half a step's cost
        let still = l.shaping(0, 0, false, 0.5);
        assert!(still <= 0.5 * w.rewards().step.abs(), "{still}");
        let radius =
            Improved::new(Improvements { shaping: Shaping::Radius, ..Improvements::default() }, &w).expect("memory");
        assert_eq!(radius.shaping(0, 1, false, 1.0), 0.5, "within 2 cells of the target");
        assert_eq!(radius.shaping(1, 0, false, 1.0), 0.0);
    }

    /// A corridor `S...G`: states 0 to 4 are its cells (the target does not move).
    fn corridor() -> World {
        let maze = crate::maze::format::parse("map = '''\nS...G\n'''", "t", "t").expect("valid");
        World::new(&maze).expect("world")
    }

    #[test]
    fn prioritized_sweeping_backs_up_in_the_hand_computed_order() {
        use rand::SeedableRng;
        let w = corridor();
        let parts = Improvements {
            shaping: Shaping::Off,
            adaptive: false,
            planning_order: PlanningOrder::Priority,
            planning_threshold: 0.01,
            ..Improvements::default()
        };
        let mut l = Improved::new(parts, &w).expect("memory");
        let mut q = QTable::new(w.states());
        let ctx = Ctx { world: &w, alpha: 1.0, gamma: 0.5, explore: crate::learn::Explore::new(0.0) };
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(1);
        let (left, right) = (2, 3);
        // right, right, right, back left, right again, then right onto the target
        let walk = [(0, right, 1), (1, right, 2), (2, right, 3), (3, left, 2), (2, right, 3)];
        for (s, a, s2) in walk {
            let t = Transition { s, a, reward: -1.0, s2, done: false };
            let u = l.learn(&mut q, &t, &ctx, &mut rng);
            assert_eq!(u.backups, 1, "nothing to sweep before the target: every value is -1 + 0.5 · 0");
        }
        let t = Transition { s: 3, a: right, reward: 100.0, s2: 4, done: true };
        let u = l.learn(&mut q, &t, &ctx, &mut rng);
        // V(3) goes 0 → 100, so (2, →) is queued with |δ| = −1 + 0.5 · 100 + 1 = 50; backed up
        // to 49, V(2) queues the two pairs into 2, (3, ←) and (1, →), both 24.5 (the one linked
        // last first); (1, →) to 23.5 queues (0, →) at 11.75; (3, ←) to 23.5 leaves V(3) at 100.
        let order: Vec<(usize, usize, f64, f64)> =
            l.replayed().iter().map(|r| (r.s, r.a, r.new, r.priority.expect("by priority"))).collect();
        assert_eq!(
            order,
            vec![(2, right, 49.0, 50.0), (1, right, 23.5, 24.5), (3, left, 23.5, 24.5), (0, right, 10.75, 11.75)]
        );
        assert_eq!(u.backups, 1 + 4, "the queue ran dry before the 5 allowed");
        assert_eq!(l.queue(), Some(Queue { len: 0, next: None }));
    }

    fn train_with(order: PlanningOrder, maze: &str, seed: u64) -> crate::metrics::Report {
        let maze = crate::maze::presets::named(maze);
        let mut p =
            crate::learn::Params { algorithm: Algorithm::Improved, alpha: 0.3, gamma: 0.8, ..Default::default() };
        p.improved.planning_order = order;
        let mut t = crate::train::Trainer::new(&maze, p, seed).expect("world");
        let r = t.train();
        assert!(t.q().all_finite(), "{maze:?} {order:?}");
        r
    }

    #[test]
    fn each_order_gives_the_same_run_for_the_same_seed_and_converges_on_every_paper_maze() {
        for order in PlanningOrder::ALL {
            for maze in crate::maze::presets::PAPER {
                let a = train_with(order, maze, 3);
                assert!(a.converged, "{maze} {order:?}");
                let b = train_with(order, maze, 3);
                assert_eq!((a.episodes, a.steps, a.backups), (b.episodes, b.steps, b.backups), "{maze} {order:?}");
            }
        }
        let (uniform, priority) =
            (train_with(PlanningOrder::Random, "open", 3), train_with(PlanningOrder::Priority, "open", 3));
        assert_ne!(uniform.steps, priority.steps, "the order changes the run");
        assert!(priority.backups < uniform.backups, "sweeping spends fewer backups: {priority:?} {uniform:?}");
    }

    #[test]
    fn a_change_of_rates_reworks_what_memory_replays() {
        use rand::SeedableRng;
        let w = corridor();
        let mut l =
            Improved::new(Improvements { shaping: Shaping::Off, ..Improvements::default() }, &w).expect("memory");
        let mut q = QTable::new(w.states());
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(1);
        let at = |alpha| Ctx { world: &w, alpha, gamma: 0.9, explore: crate::learn::Explore::new(0.0) };
        let t = Transition { s: 0, a: 3, reward: -1.0, s2: 1, done: false };
        l.learn(&mut q, &t, &at(0.5), &mut rng);
        l.learn(&mut q, &t, &at(0.5), &mut rng);
        // the pair's second visit: α′ = 0.5 + 0.5 / 2 at α 0.5, 0.2 + 0.8 / 2 at α 0.2
        assert_eq!(l.memory.entry(0).alpha, 0.75);
        l.plan(&mut q, &at(0.2), &mut rng);
        assert!((l.memory.entry(0).alpha - 0.6).abs() < 1e-12);
    }
}
