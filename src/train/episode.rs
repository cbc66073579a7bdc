//! The step loop: one step of any world, a whole episode where nothing moves, the end of an
//! episode with its convergence check, and the greedy walks that check uses.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use super::{Core, EVAL_SALT, EpisodeRun, EpisodeStats, StepTaken};
use crate::learn::{Ctx, Learner, QTable, Transition};
use crate::world::World;

/// One step: choose, act, learn. `episode_end` is `Some` (with placeholder stats) when the
/// episode ended here; the caller finishes it. Inlined into the episode's loop, where the
/// fields of [`StepTaken`] it does not read are never made.
#[inline(always)]
pub(super) fn step_with<L: Learner>(c: &mut Core, l: &mut L, by_hand: Option<usize>) -> StepTaken {
    if !c.ep.active {
        c.world.reset(&mut c.st);
        l.begin_episode();
        c.explore = super::explore_in(&c.world, c.params.epsilon.at(c.counters.episodes));
        c.ep = EpisodeRun { active: true, s: c.world.state(&c.st), ..EpisodeRun::default() };
    }
    let ctx = Ctx { world: &c.world, alpha: c.params.alpha, gamma: c.params.gamma, explore: c.explore };
    let s = c.ep.s;
    let row_before = *c.q.row(s);
    let mut choice = l.act(&c.q, s, &ctx, &mut c.rng);
    if let Some(m) = by_hand {
        choice.action = m;
        choice.explored = false;
    }
    let outcome = c.world.step(&mut c.st, choice.action, &mut c.rng);
    let s2 = c.world.state(&c.st);
    let t = Transition { s, a: choice.action, reward: outcome.reward, s2, done: outcome.ended };
    if let Some(v) = c.visits.get_mut(s) {
        v[choice.action & 3] += 1;
    }
    if let Some(r) = c.recorder.as_mut() {
        r.push(choice.action & 3);
    }
    let update = l.learn(&mut c.q, &t, &ctx, &mut c.rng);
    c.ep.steps += 1;
    c.ep.ret += outcome.reward;
    c.ep.max_dq = c.ep.max_dq.max((update.new - update.old).abs());
    c.ep.s = s2;
    c.counters.steps += 1;
    c.counters.backups += u64::from(update.backups);
    // the step budget binds inside an episode too
    let ended = outcome.ended || c.ep.steps >= c.step_cap || c.counters.steps >= c.params.max_steps;
    let placeholder = EpisodeStats {
        episode: 0,
        steps: 0,
        ret: 0.0,
        max_dq: 0.0,
        reached: false,
        cut_off: false,
        epsilon: 0.0,
        greedy_length: None,
        converged: false,
    };
    StepTaken {
        s,
        row_before,
        choice,
        outcome,
        s2,
        update,
        episode_end: ended.then_some(placeholder),
        by_hand: by_hand.is_some(),
    }
}

pub(super) fn run_episode_with<L: Learner>(c: &mut Core, l: &mut L) -> EpisodeStats {
    // the fast loop below reads the moves' cells from a table and knows one end, the target:
    // not where things move, moves slip or cells end the episode
    if !c.world.plain() || c.ep.active {
        while step_with(c, l, None).episode_end.is_none() {}
    } else {
        // the tie rule is the loop's constant: a branch on it each step cost plain Q-learning
        // 17 % of its speed on a 64 x 64 maze (bench engine big/)
        let ties = super::explore_in(&c.world, 0.0).random_ties();
        match (c.visits.is_empty() && c.recorder.is_none(), ties) {
            (true, false) => run_static_episode::<L, false, false>(c, l),
            (true, true) => run_static_episode::<L, false, true>(c, l),
            (false, false) => run_static_episode::<L, true, false>(c, l),
            (false, true) => run_static_episode::<L, true, true>(c, l),
        }
    }
    finish_episode(c)
}

/// A whole episode in a world where nothing moves: the same steps as [`step_with`] (a test
/// holds them equal), without the moving parts' bookkeeping, so the loop-carried chain is only
/// `Q row → move → next cell`.
/// `TRACK` counts the real visits of each pair and records the moves; a constant, so headless
/// runs pay nothing. `TIES` is the world's tie rule ([`super::explore_in`]), a constant for the
/// same reason: the greedy choice is then one load.
pub(super) fn run_static_episode<L: Learner, const TRACK: bool, const TIES: bool>(c: &mut Core, l: &mut L) {
    c.world.reset(&mut c.st);
    l.begin_episode();
    let explore = crate::learn::Explore::new(c.params.epsilon.at(c.counters.episodes)).with_random_ties(TIES);
    c.explore = explore;
    let ctx = Ctx { world: &c.world, alpha: c.params.alpha, gamma: c.params.gamma, explore };
    let r = *c.world.rewards();
    // indexed by bumped | reached << 1: no branch on either
    let table =
        [r.of(false, false, false), r.of(true, false, false), r.of(false, false, true), r.of(true, false, true)];
    let goal = c.st.target.cell as usize;
    let (mut s, mut steps, mut ret, mut max_dq, mut backups) = (c.world.start() as usize, 0u64, 0.0f64, 0.0f64, 0u64);
    // The table and the RNG move into locals for the loop: behind `c` the compiler would reload
    // their headers and state after every store into the table.
    let mut q = std::mem::take(&mut c.q);
    let mut rng = c.rng.clone();
    // the step budget binds inside the episode too: the cap is what is left of it
    let left = c.params.max_steps.saturating_sub(c.counters.steps).max(1);
    let (next, cap) = (c.world.transitions(), c.step_cap.min(left));
    let mut recorder = c.recorder.take();
    loop {
        let a = l.act(&q, s, &ctx, &mut rng).action;
        if TRACK {
            c.visits[s][a & 3] += 1;
            if let Some(r) = recorder.as_mut() {
                r.push(a & 3);
            }
        }
        let s2 = next[s][a & 3] as usize;
        let done = s2 == goal;
        let reward = table[usize::from(s2 == s) | (usize::from(done) << 1)];
        let u = l.learn(&mut q, &Transition { s, a, reward, s2, done }, &ctx, &mut rng);
        steps += 1;
        ret += reward;
        let dq = (u.new - u.old).abs();
        if dq > max_dq {
            max_dq = dq;
        }
        backups += u64::from(u.backups);
        s = s2;
        if done || steps >= cap {
            break;
        }
    }
    c.q = q;
    c.rng = rng;
    c.recorder = recorder;
    c.st.robot = crate::maze::to_u32(s);
    c.st.tick = steps;
    c.ep = EpisodeRun { active: true, s, steps, ret, max_dq };
    c.counters.steps += steps;
    c.counters.backups += backups;
}

/// Closes the episode: counts it and checks the greedy path.
pub(super) fn finish_episode(c: &mut Core) -> EpisodeStats {
    c.ep.active = false;
    c.counters.episodes += 1;
    if let Some(r) = c.recorder.as_mut() {
        r.end_episode(c.counters.episodes);
    }
    let (good, length) = match (&c.eval, c.baseline) {
        // Convergence is final: no need to follow the path again.
        _ if c.conv.at.is_some() => (true, c.conv.last_length()),
        (None, Some(b)) if c.params.until == crate::learn::Until::Shortest => {
            let good = on_shortest_path(&c.world, &c.q, &c.to_goal);
            (good, good.then_some(b.shortest))
        }
        (None, Some(_)) => {
            // reaches the target in as many moves as at the last check (the cells may differ
            // between paths of one length: equal values trade places for long after)
            let len = greedy_static(&c.world, &c.q, c.world.cells(), |_| {});
            (len.is_some() && len == c.conv.last_length(), len)
        }
        (Some(eval), _) => {
            let len = greedy_moving(eval, &c.q, c.seed, c.greedy_limit(), |_| {});
            (len.is_some() && len == c.conv.last_length(), len)
        }
        (None, None) => (false, None),
    };
    let at_cap = c.ep.steps >= c.step_cap;
    c.counters.cut_off += u64::from(at_cap);
    let converged = c.conv.record(good, length, c.counters, c.params.stable_episodes);
    let cut_off = at_cap || c.counters.steps >= c.params.max_steps;
    EpisodeStats {
        episode: c.counters.episodes,
        steps: c.ep.steps,
        ret: c.ep.ret,
        max_dq: c.ep.max_dq,
        // ended before the cap and not in an exit or a hazard: at the target (which may have moved)
        reached: c.st.robot == c.st.target.cell || (!cut_off && !c.world.kind_of(c.st.robot).1),
        cut_off,
        epsilon: c.explore.epsilon(),
        greedy_length: length,
        converged,
    }
}

/// Whether the greedy path from the start is a shortest path: every move must take it one step
/// closer to the target (`to_goal`), so the check stops at the first move that does not.
pub(super) fn on_shortest_path(world: &World, q: &QTable, to_goal: &[u32]) -> bool {
    let mut cell = world.start();
    let mut left = to_goal[cell as usize];
    while left > 0 {
        cell = world.next(cell, q.best(cell as usize));
        if to_goal[cell as usize] != left - 1 {
            return false;
        }
        left -= 1;
    }
    true
}

/// Follows the greedy policy on the static map from the start for at most `limit` moves;
/// `visit` sees each cell entered. The number of moves if it reaches the target.
///
/// On a static world the walk is a function of the cell alone, so once it comes back to a cell
/// it goes round for ever: Brent's cycle finding (a marker cell moved to the walk's head at
/// every power of two) sees that within a few lengths of the path and its loop, so a looping
/// policy costs O(path + loop) moves, never the whole `limit`. The answer is the same as
/// walking out the limit.
pub(crate) fn greedy_static(world: &World, q: &QTable, limit: usize, mut visit: impl FnMut(u32)) -> Option<usize> {
    let goal = world.target_start();
    let mut cell = world.start();
    let mut brent = Brent::new(cell);
    for n in 1..=limit {
        cell = world.next(cell, q.best(cell as usize));
        visit(cell);
        if cell == goal {
            return Some(n);
        }
        if world.kind_of(cell).1 || world.maze().restarts_at(world.pos(cell)) || brent.looped(cell) {
            // an exit or a hazard ends it short of the target, or sends it back to the start
            // (where a greedy walk would go round again); back at the marker, it loops
            return None;
        }
    }
    None
}

/// Brent's cycle finding over the states of a deterministic walk: a marker moved to the walk's
/// head at every power of two of moves, so a walk that loops comes back to it within a few
/// lengths of its path and loop.
struct Brent<K> {
    marker: K,
    since: u64,
    power: u64,
}

impl<K: PartialEq + Copy> Brent<K> {
    const fn new(start: K) -> Self {
        Self { marker: start, since: 0, power: 1 }
    }

    /// Whether the walk, now in `state`, is back at the marker (it goes round for ever); the
    /// marker moves on to `state` at each power of two.
    fn looped(&mut self, state: K) -> bool {
        if state == self.marker {
            return true;
        }
        self.since += 1;
        if self.since == self.power {
            (self.marker, self.since, self.power) = (state, 0, self.power * 2);
        }
        false
    }
}

/// Follows the greedy policy in `eval` (a world without moving obstacles) for at most `limit`
/// moves, the RNG of random targets seeded from `seed` so every check sees the same target.
///
/// Where the world is deterministic ([`World::deterministic_period`]: a target that patrols,
/// loops or evades), what comes next is a function of the robot's cell, the target's state and
/// the tick in its period: Brent's cycle finding on that triple, as [`greedy_static`] does on
/// the cell, ends a looping walk within a few lengths of its path and loop. The answer is the
/// same as walking out the limit.
pub(super) fn greedy_moving(
    eval: &World,
    q: &QTable,
    seed: u64,
    limit: u64,
    mut visit: impl FnMut(u32),
) -> Option<usize> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ EVAL_SALT);
    let mut st = eval.initial();
    let period = eval.deterministic_period();
    let key = |st: &crate::world::WorldState, p: u64| (st.robot, st.target, st.tick % p);
    let mut brent = period.map(|p| Brent::new(key(&st, p)));
    for n in 1..=limit {
        let m = q.best(eval.state(&st));
        let o = eval.step(&mut st, m, &mut rng);
        visit(o.to);
        if o.reached {
            return usize::try_from(n).ok();
        }
        if o.ended {
            return None;
        }
        if let (Some(p), Some(b)) = (period, brent.as_mut())
            && b.looped(key(&st, p))
        {
            return None; // back in a state it was in: it goes round for ever
        }
    }
    None
}
