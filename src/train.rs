//! The learning stage: episodes from the start until convergence or the budget.
//!
//! A [`Trainer`] alone owns the world's state, the Q-table, the learner and the RNG. It can run
//! one step ([`Trainer::step`], for the step-through view), one episode, or a whole run; all
//! three go through the same step function, compiled once per learner.

use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use crate::learn::{AnyLearner, Choice, Ctx, Explore, Learner, Params, QTable, Transition, Update};
use crate::maze::{Maze, Pos};
use crate::metrics::{Convergence, Counters, Report, Smoothness};
use crate::plan::{self, Baseline};
use crate::with_learner;
use crate::world::{Outcome, World, WorldError, WorldState};

/// What one episode did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeStats {
    /// Its number, from 1.
    pub episode: u64,
    /// Steps it took.
    pub steps: u64,
    /// The sum of its rewards.
    pub ret: f64,
    /// The largest |ΔQ| of its real updates.
    pub max_dq: f64,
    /// It reached the target (rather than hitting the step cap).
    pub reached: bool,
    /// ε during it.
    pub epsilon: f64,
    /// The greedy path's length after it, if it is a shortest path (static target) or reaches
    /// the target (moving target).
    pub greedy_length: Option<usize>,
    /// The run has converged (now or before).
    pub converged: bool,
}

/// What one step did, with every number of the update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// The state before.
    pub s: usize,
    /// `Q(s, ·)` before the step.
    pub row_before: [f64; 4],
    /// The move and why.
    pub choice: Choice,
    /// What the world did.
    pub outcome: Outcome,
    /// The state after.
    pub s2: usize,
    /// The backup.
    pub update: Update,
    /// Set when this step ended the episode.
    pub episode_end: Option<EpisodeStats>,
}

#[derive(Debug, Clone, Copy, Default)]
struct EpisodeRun {
    active: bool,
    s: usize,
    steps: u64,
    ret: f64,
    max_dq: f64,
}

/// Everything of a run but the learner (so the learner can be borrowed beside it).
#[derive(Debug, Clone)]
struct Core {
    world: World,
    /// The world without moving obstacles, for greedy checks when the target moves.
    eval: Option<World>,
    st: WorldState,
    q: QTable,
    rng: Xoshiro256PlusPlus,
    params: Params,
    seed: u64,
    explore: Explore,
    counters: Counters,
    ep: EpisodeRun,
    conv: Convergence,
    baseline: Option<Baseline>,
    step_cap: u64,
    wall: Duration,
    /// Moves from each cell to the target on the static map (static target only).
    to_goal: Vec<u32>,
    /// Real visits of each `(s, a)`, when counted (the screen's inspector); empty otherwise.
    visits: Vec<[u32; 4]>,
    /// Every episode's moves, when recorded (the screen's replay).
    recorder: Option<Box<crate::record::Recorder>>,
}

/// A learning run.
#[derive(Debug, Clone)]
pub struct Trainer {
    core: Core,
    learner: AnyLearner,
}

/// Seed of the evaluation world's RNG (random targets), derived from the run's seed.
const EVAL_SALT: u64 = 0x9E37_79B9_7F4A_7C15;

impl Trainer {
    /// A run on `maze` with `params` and `seed`.
    ///
    /// # Errors
    /// The maze cannot become a world (target unreachable, table too large).
    pub fn new(maze: &Maze, params: Params, seed: u64) -> Result<Self, WorldError> {
        let world = World::new(maze)?;
        let eval = if world.target_moves() {
            let mut still = maze.clone();
            still.obstacles.clear();
            Some(World::new(&still)?)
        } else {
            None
        };
        let baseline = match &eval {
            None => plan::baseline(maze),
            Some(e) => e.fewest_moves_to_catch(1 << 21).map(|shortest| Baseline { shortest, fewest_turns: usize::MAX }),
        };
        let states = world.states();
        let step_cap = params.step_cap.unwrap_or_else(|| (20 * world.cells() as u64).max(1000));
        let st = world.initial();
        let core = Core {
            eval,
            st,
            q: QTable::new(states),
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            explore: Explore::new(params.epsilon.start),
            params,
            seed,
            counters: Counters::default(),
            ep: EpisodeRun::default(),
            conv: Convergence::default(),
            baseline,
            step_cap,
            wall: Duration::ZERO,
            visits: Vec::new(),
            recorder: None,
            to_goal: if world.target_moves() { Vec::new() } else { plan::distances(maze, maze.target.start()) },
            world,
        };
        Ok(Self { learner: AnyLearner::new(&params, &core.world), core })
    }

    /// The world.
    #[must_use]
    pub const fn world(&self) -> &World {
        &self.core.world
    }

    /// The world's state now.
    #[must_use]
    pub const fn state(&self) -> &WorldState {
        &self.core.st
    }

    /// The Q-table.
    #[must_use]
    pub const fn q(&self) -> &QTable {
        &self.core.q
    }

    /// The parameters.
    #[must_use]
    pub const fn params(&self) -> &Params {
        &self.core.params
    }

    /// The learner.
    #[must_use]
    pub const fn learner(&self) -> &AnyLearner {
        &self.learner
    }

    /// The seed.
    #[must_use]
    pub const fn seed(&self) -> u64 {
        self.core.seed
    }

    /// Totals so far.
    #[must_use]
    pub const fn counters(&self) -> Counters {
        self.core.counters
    }

    /// Convergence so far.
    #[must_use]
    pub const fn convergence(&self) -> &Convergence {
        &self.core.conv
    }

    /// The static map's best path, or for a moving target the fewest moves to catch it.
    #[must_use]
    pub const fn baseline(&self) -> Option<Baseline> {
        self.core.baseline
    }

    /// Steps after which an episode is cut off.
    #[must_use]
    pub const fn step_cap(&self) -> u64 {
        self.core.step_cap
    }

    /// Steps taken in the episode under way.
    #[must_use]
    pub const fn episode_steps(&self) -> u64 {
        self.core.ep.steps
    }

    /// Counts the real visits of every `(s, a)` from now on (off by default: headless runs do
    /// not pay for it).
    pub fn count_visits(&mut self) {
        if self.core.visits.is_empty() {
            self.core.visits = vec![[0; 4]; self.core.q.states()];
        }
    }

    /// Whether an episode is under way (stepped into and not finished).
    #[must_use]
    pub const fn mid_episode(&self) -> bool {
        self.core.ep.active
    }

    /// A copy without the visit counts and the recorded episodes: the state a replay starts
    /// from (it learns the same from here).
    #[must_use]
    pub fn clone_bare(&self) -> Self {
        let c = &self.core;
        let core = Core {
            world: c.world.clone(),
            eval: c.eval.clone(),
            st: c.st.clone(),
            q: c.q.clone(),
            rng: c.rng.clone(),
            params: c.params,
            seed: c.seed,
            explore: c.explore,
            counters: c.counters,
            ep: c.ep,
            conv: c.conv.clone(),
            baseline: c.baseline,
            step_cap: c.step_cap,
            wall: c.wall,
            to_goal: c.to_goal.clone(),
            visits: Vec::new(),
            recorder: None,
        };
        Self { core, learner: self.learner.clone() }
    }

    /// Records every episode's moves from now on (and counts visits), for replay.
    pub fn record_episodes(&mut self) {
        self.count_visits();
        if self.core.recorder.is_none() {
            self.core.recorder = Some(Box::default());
        }
    }

    /// The recorded episodes, if recorded.
    #[must_use]
    pub fn recorder(&self) -> Option<&crate::record::Recorder> {
        self.core.recorder.as_deref()
    }

    /// Real visits of `(s, a)` since [`Trainer::count_visits`], if counted.
    #[must_use]
    pub fn visits(&self, s: usize) -> Option<[u32; 4]> {
        self.core.visits.get(s).copied()
    }

    /// Changes α, γ or ε from the next update on (values are clamped to their ranges).
    pub fn set_rates(&mut self, alpha: f64, gamma: f64, epsilon: f64) {
        let p = &mut self.core.params;
        p.alpha = alpha.clamp(f64::MIN_POSITIVE, 1.0);
        p.gamma = gamma.clamp(0.0, 1.0);
        p.epsilon.start = epsilon.clamp(0.0, 1.0);
        self.core.explore = Explore::new(p.epsilon.at(self.core.counters.episodes));
    }

    /// One step of the learning stage (starting an episode if none is under way).
    pub fn step(&mut self) -> Tick {
        let core = &mut self.core;
        let start = Instant::now();
        let tick = with_learner!(&mut self.learner, l => {
            let mut t = step_with(core, l);
            if t.episode_end.is_some() {
                t.episode_end = Some(finish_episode(core));
            }
            t
        });
        core.wall += start.elapsed();
        tick
    }

    /// Runs to the end of the episode under way (or one whole new episode).
    pub fn run_episode(&mut self) -> EpisodeStats {
        let core = &mut self.core;
        let start = Instant::now();
        let stats = with_learner!(&mut self.learner, l => run_episode_with(core, l));
        core.wall += start.elapsed();
        stats
    }

    /// Runs up to `n` episodes (the first finishing the one under way), timed as one batch;
    /// stops early at convergence when `until_converged`. The last episode's stats.
    pub fn run_episodes(&mut self, n: u64, until_converged: bool) -> Option<EpisodeStats> {
        let core = &mut self.core;
        let start = Instant::now();
        let mut last = None;
        with_learner!(&mut self.learner, l => {
            for _ in 0..n {
                if until_converged && (core.conv.at.is_some() || core.counters.steps >= core.params.max_steps) {
                    break;
                }
                last = Some(run_episode_with(core, l));
            }
        });
        core.wall += start.elapsed();
        last
    }

    /// Runs `n` episodes timed as one batch, handing each episode's stats to `each` (the
    /// screen's learning curves) without a clock read per episode.
    pub fn run_episodes_each(&mut self, n: u64, mut each: impl FnMut(&EpisodeStats)) {
        let core = &mut self.core;
        let start = Instant::now();
        with_learner!(&mut self.learner, l => {
            for _ in 0..n {
                each(&run_episode_with(core, l));
            }
        });
        core.wall += start.elapsed();
    }

    /// Runs episodes until convergence or the episode budget, and reports.
    pub fn train(&mut self) -> Report {
        let left = self.core.params.max_episodes.saturating_sub(self.core.counters.episodes);
        self.run_episodes(left, true);
        self.report()
    }

    /// Like [`Trainer::train`], handing each episode's stats to `each` (a learning curve).
    pub fn train_each(&mut self, mut each: impl FnMut(&EpisodeStats, &Params)) -> Report {
        let core = &mut self.core;
        let start = Instant::now();
        with_learner!(&mut self.learner, l => {
            while core.counters.episodes < core.params.max_episodes
                && core.conv.at.is_none()
                && core.counters.steps < core.params.max_steps
            {
                let stats = run_episode_with(core, l);
                each(&stats, &core.params);
            }
        });
        core.wall += start.elapsed();
        self.report()
    }

    /// The greedy path from the start: on the static map, or for a moving target in the world
    /// without moving obstacles. `None` when it does not reach the target.
    #[must_use]
    pub fn greedy_path(&self) -> Option<Vec<Pos>> {
        let c = &self.core;
        let mut path = vec![c.world.pos(c.world.start())];
        let reached = match &c.eval {
            None => greedy_static(&c.world, &c.q, c.world.cells(), |cell| path.push(c.world.pos(cell))).is_some(),
            Some(eval) => greedy_moving(eval, &c.q, c.seed, c.step_cap, |cell| path.push(eval.pos(cell))).is_some(),
        };
        reached.then_some(path)
    }

    /// The report of the run so far.
    #[must_use]
    pub fn report(&self) -> Report {
        let c = &self.core;
        let converged = c.conv.at.is_some();
        let at = c.conv.at.unwrap_or(c.counters);
        let path = self.greedy_path();
        let shape = path.as_ref().map(|p| (p.len() - 1, plan::turns(p)));
        let shortest = c.baseline.map(|b| b.shortest);
        let fewest = c.baseline.map(|b| b.fewest_turns).filter(|&f| f != usize::MAX);
        let p = &c.params;
        Report {
            maze: c.world.maze().name.clone(),
            algorithm: p.algorithm.name().to_owned(),
            converged,
            episodes: at.episodes,
            steps: at.steps,
            backups: at.backups,
            wall_ms: c.wall.as_secs_f64() * 1000.0,
            path_length: shape.map(|s| s.0),
            shortest_length: shortest,
            turns: shape.map(|s| s.1),
            fewest_turns: fewest,
            smoothness: Smoothness::classify(converged, shape, shortest, fewest),
            alpha: p.alpha,
            gamma: p.gamma,
            epsilon: p.epsilon.start,
            epsilon_decay: p.epsilon.decay,
            seed: c.seed,
            max_episodes: p.max_episodes,
            max_steps: p.max_steps,
            states: c.q.states(),
            q_bytes: c.q.states() * 32,
            improved: (p.algorithm == crate::learn::Algorithm::Improved).then(|| p.improved_rule()),
        }
    }

    /// Takes over a Q-table learned elsewhere (on a maze of the same shape, after an edit):
    /// `false`, and nothing changes, when its number of states differs.
    pub fn adopt_q(&mut self, q: QTable) -> bool {
        if q.states() != self.core.q.states() {
            return false;
        }
        self.core.q = q;
        true
    }

    /// Starts learning afresh: a zero Q-table, no memory, the counters at zero; the RNG goes on.
    pub fn reset_learning(&mut self) {
        let c = &mut self.core;
        c.q.clear();
        c.counters = Counters::default();
        c.conv = Convergence::default();
        c.ep = EpisodeRun::default();
        c.wall = Duration::ZERO;
        c.visits.fill([0; 4]);
        if let Some(r) = c.recorder.as_mut() {
            r.clear();
        }
        c.explore = Explore::new(c.params.epsilon.start);
        with_learner!(&mut self.learner, l => l.forget());
    }
}

/// One step: choose, act, learn. `episode_end` is `Some` (with placeholder stats) when the
/// episode ended here; the caller finishes it.
#[inline]
fn step_with<L: Learner>(c: &mut Core, l: &mut L) -> Tick {
    if !c.ep.active {
        c.world.reset(&mut c.st);
        l.begin_episode();
        c.explore = Explore::new(c.params.epsilon.at(c.counters.episodes));
        c.ep = EpisodeRun { active: true, s: c.world.state(&c.st), ..EpisodeRun::default() };
    }
    let ctx = Ctx { world: &c.world, alpha: c.params.alpha, gamma: c.params.gamma, explore: c.explore };
    let s = c.ep.s;
    let row_before = *c.q.row(s);
    let choice = l.act(&c.q, s, &ctx, &mut c.rng);
    let outcome = c.world.step(&mut c.st, choice.action, &mut c.rng);
    let s2 = c.world.state(&c.st);
    let t = Transition { s, a: choice.action, reward: outcome.reward, s2, done: outcome.reached };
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
    let ended = outcome.reached || c.ep.steps >= c.step_cap;
    let placeholder = EpisodeStats {
        episode: 0,
        steps: 0,
        ret: 0.0,
        max_dq: 0.0,
        reached: false,
        epsilon: 0.0,
        greedy_length: None,
        converged: false,
    };
    Tick { s, row_before, choice, outcome, s2, update, episode_end: ended.then_some(placeholder) }
}

fn run_episode_with<L: Learner>(c: &mut Core, l: &mut L) -> EpisodeStats {
    if c.world.is_dynamic() || c.ep.active {
        while step_with(c, l).episode_end.is_none() {}
    } else {
        if c.visits.is_empty() && c.recorder.is_none() {
            run_static_episode::<L, false>(c, l);
        } else {
            run_static_episode::<L, true>(c, l);
        }
    }
    finish_episode(c)
}

/// A whole episode in a world where nothing moves: the same steps as [`step_with`] (a test
/// holds them equal), without the moving parts' bookkeeping, so the loop-carried chain is only
/// `Q row → move → next cell`.
/// `TRACK` counts the real visits of each pair and records the moves; a constant, so headless
/// runs pay nothing.
fn run_static_episode<L: Learner, const TRACK: bool>(c: &mut Core, l: &mut L) {
    c.world.reset(&mut c.st);
    l.begin_episode();
    c.explore = Explore::new(c.params.epsilon.at(c.counters.episodes));
    let ctx = Ctx { world: &c.world, alpha: c.params.alpha, gamma: c.params.gamma, explore: c.explore };
    let r = *c.world.rewards();
    // indexed by bumped | reached << 1: no branch on either
    let table = [r.step, r.step + r.bump, r.step + r.goal, r.step + r.bump + r.goal];
    let goal = c.st.target.cell as usize;
    let (mut s, mut steps, mut ret, mut max_dq, mut backups) = (c.world.start() as usize, 0u64, 0.0f64, 0.0f64, 0u64);
    // The table and the RNG move into locals for the loop: behind `c` the compiler would reload
    // their headers and state after every store into the table.
    let mut q = std::mem::take(&mut c.q);
    let mut rng = c.rng.clone();
    let (next, cap) = (c.world.transitions(), c.step_cap);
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
fn finish_episode(c: &mut Core) -> EpisodeStats {
    c.ep.active = false;
    c.counters.episodes += 1;
    if let Some(r) = c.recorder.as_mut() {
        r.end_episode(c.counters.episodes);
    }
    let (good, length) = match (&c.eval, c.baseline) {
        // Convergence is final: no need to follow the path again.
        _ if c.conv.at.is_some() => (true, c.conv.last_length()),
        (None, Some(b)) => {
            let good = on_shortest_path(&c.world, &c.q, &c.to_goal);
            (good, good.then_some(b.shortest))
        }
        (Some(eval), _) => {
            let len = greedy_moving(eval, &c.q, c.seed, c.step_cap.min(4 * c.world.cells() as u64), |_| {});
            (len.is_some() && len == c.conv.last_length(), len)
        }
        (None, None) => (false, None),
    };
    let converged = c.conv.record(good, length, c.counters);
    EpisodeStats {
        episode: c.counters.episodes,
        steps: c.ep.steps,
        ret: c.ep.ret,
        max_dq: c.ep.max_dq,
        reached: c.ep.steps < c.step_cap || c.st.robot == c.st.target.cell,
        epsilon: c.explore.epsilon(),
        greedy_length: length,
        converged,
    }
}

/// Whether the greedy path from the start is a shortest path: every move must take it one step
/// closer to the target (`to_goal`), so the check stops at the first move that does not.
fn on_shortest_path(world: &World, q: &QTable, to_goal: &[u32]) -> bool {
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
fn greedy_static(world: &World, q: &QTable, limit: usize, mut visit: impl FnMut(u32)) -> Option<usize> {
    let goal = world.target_start();
    let mut cell = world.start();
    for n in 1..=limit {
        cell = world.next(cell, q.best(cell as usize));
        visit(cell);
        if cell == goal {
            return Some(n);
        }
    }
    None
}

/// Follows the greedy policy in `eval` (a world without moving obstacles) for at most `limit`
/// moves, the RNG of random targets seeded from `seed` so every check sees the same target.
fn greedy_moving(eval: &World, q: &QTable, seed: u64, limit: u64, mut visit: impl FnMut(u32)) -> Option<usize> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ EVAL_SALT);
    let mut st = eval.initial();
    for n in 1..=limit {
        let m = q.best(eval.state(&st));
        let o = eval.step(&mut st, m, &mut rng);
        visit(o.to);
        if o.reached {
            return usize::try_from(n).ok();
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::Algorithm;
    use crate::maze::presets;

    #[test]
    fn q_learning_finds_the_shortest_path_on_a_small_maze() {
        let maze = crate::maze::format::parse("map = '''\nS...#\n.##.#\n....G\n'''", "t", "t").expect("valid");
        let mut t = Trainer::new(&maze, Params::default(), 1).expect("world");
        let r = t.train();
        assert!(r.converged, "{r:?}");
        assert_eq!(r.path_length, Some(6));
        assert_eq!(r.shortest_length, Some(6));
        assert!(t.q().all_finite());
    }

    #[test]
    fn same_seed_same_run() {
        let maze = presets::builtin("open").expect("built in").expect("valid");
        for algorithm in Algorithm::ALL {
            let p = Params { algorithm, ..Params::default() };
            let a = Trainer::new(&maze, p, 9).expect("world").train();
            let b = Trainer::new(&maze, p, 9).expect("world").train();
            assert_eq!(
                (a.episodes, a.steps, a.backups, a.path_length),
                (b.episodes, b.steps, b.backups, b.path_length)
            );
        }
    }

    #[test]
    fn stepping_and_running_episodes_agree() {
        let maze = presets::builtin("close").expect("built in").expect("valid");
        let mut by_step = Trainer::new(&maze, Params::default(), 3).expect("world");
        let mut by_episode = by_step.clone();
        for _ in 0..5 {
            while by_step.step().episode_end.is_none() {}
            by_episode.run_episode();
        }
        assert_eq!(by_step.q(), by_episode.q());
        assert_eq!(by_step.counters(), by_episode.counters());
    }

    #[test]
    fn visits_are_counted_alike_by_step_and_by_episode() {
        let maze = presets::builtin("open").expect("built in").expect("valid");
        let mut a = Trainer::new(&maze, Params::default(), 3).expect("world");
        assert_eq!(a.visits(0), None, "not counted unless asked");
        a.count_visits();
        let mut b = a.clone();
        for _ in 0..4 {
            while a.step().episode_end.is_none() {}
            b.run_episode();
        }
        let total: u64 =
            (0..a.q().states()).map(|s| a.visits(s).expect("counted").iter().map(|&v| u64::from(v)).sum::<u64>()).sum();
        assert_eq!(total, a.counters().steps);
        assert_eq!(
            (0..256).map(|s| a.visits(s)).collect::<Vec<_>>(),
            (0..256).map(|s| b.visits(s)).collect::<Vec<_>>()
        );
    }

    #[test]
    fn extreme_rates_stay_finite() {
        let maze = presets::builtin("open").expect("built in").expect("valid");
        for algorithm in Algorithm::ALL {
            for (alpha, gamma) in [(1.0, 1.0), (1.0, 0.0), (0.01, 1.0)] {
                let p = Params { algorithm, alpha, gamma, max_episodes: 200, ..Params::default() };
                let mut t = Trainer::new(&maze, p, 5).expect("world");
                t.train();
                assert!(t.q().all_finite(), "{algorithm} α={alpha} γ={gamma}");
            }
        }
    }

    #[test]
    fn budget_is_reported_when_it_runs_out() {
        let maze = presets::builtin("zigzag-close").expect("built in").expect("valid");
        let p = Params { max_episodes: 2, ..Params::default() };
        let r = Trainer::new(&maze, p, 1).expect("world").train();
        assert!(!r.converged);
        assert_eq!(r.episodes, 2);
        assert_eq!(r.smoothness, Smoothness::NoConvergence);
    }
}
