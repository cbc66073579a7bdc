//! The learning stage: episodes from the start until convergence or the budget.
//!
//! A [`Trainer`] alone owns the world's state, the Q-table, the learner and the RNG. It can run
//! one step ([`Trainer::step`], for the step-through view), one episode, or a whole run; all
//! three go through the same step function, compiled once per learner.

mod episode;

pub(crate) use episode::greedy_static;
use episode::{finish_episode, greedy_moving, run_episode_with, step_with};

use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use crate::learn::{AnyLearner, Choice, Explore, Learner, Params, QTable, Update};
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
    /// It reached the target (rather than hitting the step cap, or ending at an exit or in a
    /// hazard).
    pub reached: bool,
    /// It was cut off: the step cap, or the run's step budget.
    pub cut_off: bool,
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
pub struct StepTaken {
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
    /// The move was chosen by hand (driving), not by the behaviour policy.
    pub by_hand: bool,
}

#[derive(Debug, Clone, Copy, Default)]
struct EpisodeRun {
    active: bool,
    s: usize,
    steps: u64,
    ret: f64,
    max_dq: f64,
}

/// ε-greedy exploration in `world`: equal best moves drawn at random where a step costs
/// nothing ([`Explore::with_random_ties`]), else the first of them.
pub(crate) fn explore_in(world: &World, epsilon: f64) -> Explore {
    Explore::new(epsilon).with_random_ties(world.rewards().step == 0.0)
}

/// The step cap where none is given: 200 steps a state, at least 10 000, so that the first
/// episode, a random walk before anything is learned, finishes on every built-in maze (the
/// longest of 100 seeds, the default learner: 29 102 steps on wandering-target, 4 064 on the
/// Dyna maze; a test holds it); never above [`World::most_steps`].
#[must_use]
pub fn default_step_cap(world: &World) -> u64 {
    (world.states() as u64).saturating_mul(200).max(10_000).min(world.most_steps())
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

impl Core {
    /// The most moves a greedy walk after an episode follows a moving target: past that, the
    /// path is not a catch (the screen's path and the convergence check use the same).
    fn greedy_limit(&self) -> u64 {
        self.step_cap.min(4 * self.world.cells() as u64)
    }
}

/// A learning run.
#[derive(Debug, Clone)]
pub struct Trainer {
    core: Core,
    learner: AnyLearner,
}

/// Seed of the evaluation world's RNG (random targets), derived from the run's seed.
const EVAL_SALT: u64 = 0x9E37_79B9_7F4A_7C15;

/// Memory a run of `params` on `world` takes: its Q-table and its learner's own, and with
/// `counted`, what the live screen keeps beside them: the visit counts, the copy a replay starts
/// from, and the values and visits of the maze's cells copied for the screen (the worker's
/// snapshot, the one on its way, the screen's own).
#[must_use]
pub fn memory_need(world: &World, params: &Params, counted: bool) -> crate::budget::Need {
    let states = world.states();
    let q = crate::budget::per_state(states, QTable::BYTES_PER_STATE);
    let (learner, learner_bytes) = AnyLearner::bytes(params, states);
    let need = crate::budget::Need::default().with("the Q-table", q).with(learner, learner_bytes);
    if !counted {
        return need;
    }
    let copies = crate::budget::per_state(world.cells(), 3 * (size_of::<[f64; 4]>() + size_of::<[u32; 4]>()));
    need.with("the visit counts", crate::budget::per_state(states, size_of::<[u32; 4]>()))
        .with("the replay's starting copy", q + learner_bytes)
        .with("the screen's copies", copies)
}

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
        let need = memory_need(&world, &params, false);
        need.check(&format!("{} on {}", params.algorithm, maze.name), &world.states_reason())?;
        let q = QTable::try_new(states).map_err(|_| WorldError::OutOfMemory { bytes: need.bytes() })?;
        if let Some(cap) = params.step_cap.filter(|&c| c > world.most_steps()) {
            return Err(WorldError::StepCapTooLong { cap, most: world.most_steps() });
        }
        let step_cap = params.step_cap.unwrap_or_else(|| default_step_cap(&world));
        let st = world.initial();
        let core = Core {
            eval,
            st,
            q,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            explore: explore_in(&world, params.epsilon.start),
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
            to_goal: if world.target_moves() { Vec::new() } else { plan::distances_to(maze, maze.target.start()) },
            world,
        };
        let learner =
            AnyLearner::new(&params, &core.world, seed).map_err(|_| WorldError::OutOfMemory { bytes: need.bytes() })?;
        Ok(Self { core, learner })
    }

    /// The world.
    #[must_use]
    pub const fn world(&self) -> &World {
        &self.core.world
    }

    /// Moves slip sideways with chance `slip` from the next step on; what was learned stays.
    pub fn set_slip(&mut self, slip: f64) {
        self.core.world.set_slip(slip);
    }

    /// The world's state now.
    #[must_use]
    pub const fn state(&self) -> &WorldState {
        &self.core.st
    }

    /// The state the next step starts from: the state now, or between episodes the next
    /// episode's start (the robot at the start, the movers where they begin), what a replay at
    /// its step 0 draws.
    #[must_use]
    pub fn state_before_step(&self) -> WorldState {
        let mut st = self.core.st.clone();
        if !self.core.ep.active {
            self.core.world.reset(&mut st);
        }
        st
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

    /// The agent, when the learner is a program of the student's own.
    #[must_use]
    pub fn agent(&self) -> Option<&crate::agent::AgentLearner> {
        match &self.learner {
            AnyLearner::Agent(a) => Some(a),
            _ => None,
        }
    }

    /// Asks the agent for its whole table and copies it into the run's (nothing for qmaze's
    /// own learners).
    ///
    /// # Errors
    /// The agent broke the protocol (now or before).
    pub fn refresh_agent(&mut self) -> Result<(), crate::agent::AgentError> {
        match &mut self.learner {
            AnyLearner::Agent(a) => a.refresh(&mut self.core.q),
            _ => Ok(()),
        }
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
        self.core.explore = explore_in(&self.core.world, p.epsilon.at(self.core.counters.episodes));
    }

    /// One step of the learning stage (starting an episode if none is under way).
    pub fn step(&mut self) -> StepTaken {
        self.step_taking(None)
    }

    /// One step with the move `m` chosen by hand (driving the robot): a real step of the world
    /// and a real update of the learner, as any other. The behaviour policy still draws its
    /// choice (so the random stream is the same whatever the hand chooses) and is overruled.
    pub fn step_by_hand(&mut self, m: crate::maze::Move) -> StepTaken {
        self.step_taking(Some(m.index()))
    }

    fn step_taking(&mut self, by_hand: Option<usize>) -> StepTaken {
        let core = &mut self.core;
        let start = Instant::now();
        let tick = with_learner!(&mut self.learner, l => {
            let mut t = step_with(core, l, by_hand);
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
                if l.failed() || until_converged && (core.conv.at.is_some() || core.counters.steps >= core.params.max_steps) {
                    break;
                }
                last = Some(run_episode_with(core, l));
            }
        });
        core.wall += start.elapsed();
        last
    }

    /// Runs up to `n` episodes timed as one batch, handing each episode's stats to `each` (the
    /// screen's learning curves) without a clock read per episode. It stops early when `each`
    /// returns `false`, or once a budget (`max_episodes`, `max_steps`) is spent.
    pub fn run_episodes_each(&mut self, n: u64, mut each: impl FnMut(&EpisodeStats) -> bool) {
        let core = &mut self.core;
        let start = Instant::now();
        with_learner!(&mut self.learner, l => {
            for _ in 0..n {
                if core.counters.episodes >= core.params.max_episodes || core.counters.steps >= core.params.max_steps || l.failed() {
                    break;
                }
                if !each(&run_episode_with(core, l)) {
                    break;
                }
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
    pub fn train_each(&mut self, mut each: impl FnMut(&EpisodeStats, &Params) -> bool) -> Report {
        let core = &mut self.core;
        let start = Instant::now();
        with_learner!(&mut self.learner, l => {
            while core.counters.episodes < core.params.max_episodes
                && core.conv.at.is_none()
                && core.counters.steps < core.params.max_steps
                && !l.failed()
            {
                let stats = run_episode_with(core, l);
                if !each(&stats, &core.params) {
                    break;
                }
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
        let Some(eval) = &c.eval else { return crate::solve::greedy_path(&c.world, &c.q) };
        let mut path = vec![c.world.pos(c.world.start())];
        greedy_moving(eval, &c.q, c.seed, c.greedy_limit(), |cell| path.push(eval.pos(cell))).map(|_| path)
    }

    /// The greedy path's length now, as the stopping rule measures it (the moves of
    /// [`Trainer::greedy_path`]), without keeping its cells. `None` when it does not reach the
    /// target.
    #[must_use]
    pub fn greedy_length(&self) -> Option<usize> {
        let c = &self.core;
        match &c.eval {
            None => greedy_static(&c.world, &c.q, c.world.cells(), |_| {}),
            Some(eval) => greedy_moving(eval, &c.q, c.seed, c.greedy_limit(), |_| {}),
        }
    }

    /// The class of `greedy` (the greedy path now, from [`Trainer::greedy_path`]), as the
    /// screen shows it.
    #[must_use]
    pub fn smoothness_of(&self, greedy: Option<&[Pos]>) -> Smoothness {
        self.class_of(self.core.conv.at.is_some(), greedy)
    }

    /// The class of a `path` on this maze, `settled` saying whether what it came from has
    /// settled (`Q*`'s path always has: value iteration is solved).
    #[must_use]
    pub fn class_of(&self, settled: bool, path: Option<&[Pos]>) -> Smoothness {
        let b = self.core.baseline;
        let fewest = b.map(|b| b.fewest_turns).filter(|&f| f != usize::MAX);
        let shape = path.map(|p| (p.len() - 1, plan::turns(p)));
        Smoothness::classify(settled, shape, b.map(|b| b.shortest), fewest)
    }

    /// What the run's learning had come to when its stopping rule held: the word the screen,
    /// the reports and the lessons use. It is the greedy path of that episode that is measured
    /// against the shortest, not the one now: a run that learns on after it (on screen, or a
    /// moving target whose catch changes as the table does) keeps its word and its episode.
    #[must_use]
    pub fn settled(&self) -> crate::metrics::Settled {
        let c = &self.core;
        // the shortest rule stops a static target's run on a shortest path; a stable path, or a
        // moving target's catch, is converged only when it is the shortest
        let shortest_rule = c.eval.is_none() && c.params.until == crate::learn::Until::Shortest;
        let length = c.conv.last_length();
        crate::metrics::Settled::of(c.conv.at.is_some(), shortest_rule, length, c.baseline.map(|b| b.shortest))
    }

    /// The report of the run so far.
    #[must_use]
    pub fn report(&self) -> Report {
        let c = &self.core;
        let stable = c.conv.at.is_some();
        let at = c.conv.at.unwrap_or(c.counters);
        let path = self.greedy_path();
        let shape = path.as_ref().map(|p| (p.len() - 1, plan::turns(p)));
        let shortest = c.baseline.map(|b| b.shortest);
        let converged = self.settled() == crate::metrics::Settled::Converged;
        let fewest = c.baseline.map(|b| b.fewest_turns).filter(|&f| f != usize::MAX);
        let p = &c.params;
        Report {
            maze: c.world.maze().name.clone(),
            algorithm: p.algorithm.name().to_owned(),
            converged,
            stable,
            episodes: at.episodes,
            steps: at.steps,
            backups: at.backups,
            wall_ms: c.wall.as_secs_f64() * 1000.0,
            path_length: shape.map(|s| s.0),
            shortest_length: shortest,
            turns: shape.map(|s| s.1),
            fewest_turns: fewest,
            smoothness: Smoothness::classify(stable, shape, shortest, fewest),
            alpha: p.alpha,
            gamma: p.gamma,
            epsilon: p.epsilon.start,
            epsilon_decay: p.epsilon.decay,
            seed: c.seed,
            max_episodes: p.max_episodes,
            max_steps: p.max_steps,
            states: c.q.states(),
            q_bytes: c.q.states() * 32,
            improved: p.improves().then(|| p.improved_rule()),
            rewards: crate::maze::reading::Reading::describe(&c.world.maze().rewards),
            slip: c.world.slip(),
            until: p.until.name().to_owned(),
            stable_episodes: p.stable_episodes,
            step_cap: c.step_cap,
            cut_off_episodes: at.cut_off,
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
        c.explore = explore_in(&c.world, c.params.epsilon.start);
        with_learner!(&mut self.learner, l => l.forget());
    }
}

#[cfg(test)]
mod tests;
