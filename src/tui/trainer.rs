//! The trainer thread: it alone owns the [`Trainer`] (Q-table, world, RNG). Commands come in on
//! a channel; snapshots go out at a steady rate through a one-slot channel, and a snapshot the
//! UI has not taken yet is simply dropped, so training never waits for drawing.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, SyncSender, TryRecvError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use qmaze::learn::{Algorithm, Params, QTable};
use qmaze::maze::{Maze, Pos};
use qmaze::metrics::Smoothness;
use qmaze::operate::{self, Operator};
use qmaze::plan;
use qmaze::train::Trainer;

/// How often a snapshot is published.
pub const PUBLISH_EVERY: Duration = Duration::from_millis(30);

/// Steps per second along the speed ladder; the last is turbo (as fast as the engine runs).
pub const SPEEDS: [Option<u32>; 11] = [
    Some(1),
    Some(2),
    Some(5),
    Some(10),
    Some(30),
    Some(100),
    Some(300),
    Some(1000),
    Some(10_000),
    Some(100_000),
    None,
];

/// Speeds (steps per second) up to which the step panel follows each update.
const SLOW: u32 = 30;

/// Points kept per learning curve; older episodes are thinned out, never dropped at random.
const HISTORY: usize = 4000;

/// What the UI asks of the trainer.
#[derive(Debug, Clone, PartialEq)]
pub enum TrainerCmd {
    /// Pause or run.
    SetPaused(bool),
    /// One step (while paused).
    Step,
    /// To the end of the episode (while paused).
    Episode,
    /// Index into [`SPEEDS`].
    Speed(usize),
    /// New α, γ, ε, used from the next update.
    Rates { alpha: f64, gamma: f64, epsilon: f64 },
    /// Another learner; the Q-table starts afresh.
    Algorithm(Algorithm),
    /// Other parts of improved Q-learning; the Q-table starts afresh.
    Improvements(qmaze::learn::Improvements),
    /// Zero the Q-table.
    Reset,
    /// Start again with a new seed.
    Seed(u64),
    /// Switch between the learning and the operational stage.
    Stage(Stage),
    /// Play a lesson's timeline from the run's start (its cues apply at their episodes).
    Lesson(Vec<qmaze::lesson::Cue>),
    /// Replay an episode, or move through it.
    Replay(super::replay::ReplayCmd),
    /// Learn on another maze: from scratch, or keeping the Q-table when `keep_q` and the new
    /// maze has as many states (an edited maze of the same shape).
    Maze { maze: Box<Maze>, keep_q: bool },
}

/// The two stages of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Episodes of learning.
    Learning,
    /// The learned greedy policy drives the robot (ε = 0), run after run.
    Operational,
}

/// The operational stage's results so far.
#[derive(Debug, Clone, PartialEq)]
pub struct Operation {
    /// Runs finished.
    pub runs: u64,
    /// Of which reached the target.
    pub reached: u64,
    /// The run under way.
    pub current: operate::Run,
    /// The last finished run.
    pub last: Option<operate::Run>,
}

/// The operational stage, owned by the worker.
struct Operating {
    op: Operator,
    q: QTable,
    rng: Xoshiro256PlusPlus,
    runs: u64,
    reached: u64,
    last: Option<operate::Run>,
}

/// One point of the learning curves: an episode's row of the CSV export.
pub type EpisodePoint = qmaze::curve::Row;

/// What the UI draws: a copy of everything it shows, made by the trainer.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The parameters now.
    pub params: Params,
    /// The seed.
    pub seed: u64,
    /// Episodes finished, steps, backups.
    pub episodes: u64,
    /// Environment steps so far.
    pub steps: u64,
    /// Backups so far.
    pub backups: u64,
    /// Steps of the episode under way.
    pub episode_steps: u64,
    /// Episode at which the run converged.
    pub converged_at: Option<u64>,
    /// The robot, the target and the moving obstacles.
    pub robot: Pos,
    /// The target's cell.
    pub target: Pos,
    /// Moving obstacles' cells.
    pub obstacles: Vec<Pos>,
    /// The robot's cells in this episode (kept at slow speeds only).
    pub trail: Vec<Pos>,
    /// Q-values of each cell, for the target's current cell when the state includes it.
    pub values: Vec<[f64; 4]>,
    /// The greedy path from the start, when it reaches the target.
    pub greedy: Option<Vec<Pos>>,
    /// Shortest length and fewest turns on the static map.
    pub baseline: Option<plan::Baseline>,
    /// The greedy path's class.
    pub smoothness: Smoothness,
    /// Q-table rows.
    pub states: usize,
    /// The learning curves, thinned to at most `HISTORY` points.
    pub history: Vec<EpisodePoint>,
    /// Episodes at which α, γ or ε was changed.
    pub marks: Vec<u64>,
    /// Measured environment steps per second.
    pub steps_per_sec: f64,
    /// The operational stage, when it is on.
    pub operation: Option<Operation>,
    /// Real visits of each action in each cell of the slice shown.
    pub visits: Vec<[u32; 4]>,
    /// The last update, while stepping or running slowly.
    pub step: Option<super::step::StepView>,
    /// The replay on screen, if any: then the maze, values and step are the replay's.
    pub replay: Option<super::replay::ReplayInfo>,
    /// The first episode that can be replayed.
    pub replay_from: u64,
    /// The lesson's note now, if a lesson is playing.
    pub note: Option<String>,
    /// Cues of the lesson applied so far.
    pub cues_applied: usize,
    /// The cue that last paused training (its index + 1; 0 for none).
    pub cue_paused: usize,
    /// The parameters the run started with (after a new seed, learner, maze or reset).
    pub start: Params,
    /// Each change of α, γ, ε since: (episodes finished, α, γ, ε).
    pub changes: Vec<(u64, f64, f64, f64)>,
}

/// Adds an episode to the learning curves, thinning them to at most `HISTORY` points.
fn record(history: &mut Vec<EpisodePoint>, stride: &mut u64, s: &qmaze::train::EpisodeStats, params: &Params) {
    if s.episode.is_multiple_of(*stride) {
        history.push(EpisodePoint::of(s, params));
    }
    if history.len() >= HISTORY {
        // keep every other point and take half as many from now on
        let mut k = 0;
        history.retain(|_| {
            k += 1;
            k % 2 == 1
        });
        *stride *= 2;
    }
}

/// The trainer's end of things, owned by its thread.
pub(crate) struct Worker {
    maze: Maze,
    trainer: Trainer,
    pub(crate) paused: bool,
    pub(crate) speed: usize,
    history: Vec<EpisodePoint>,
    stride: u64,
    marks: Vec<u64>,
    trail: Vec<Pos>,
    rate: (Instant, u64, f64),
    operating: Option<Operating>,
    last_step: Option<super::step::StepView>,
    /// Where the run started and the rate changes since, for replays.
    log: qmaze::replay::Log,
    replay: Option<super::replay::Replaying>,
    /// Replay steps due at a slow speed, carried between periods.
    replay_credit: f64,
    /// A lesson's timeline, and how much of it has been applied.
    cues: Vec<qmaze::lesson::Cue>,
    next_cue: usize,
    note: Option<String>,
    /// The cue that last paused training (its index + 1).
    cue_paused: usize,
    /// The parameters the run started with, and each change of rates since (at an episode).
    start: Params,
    changes: Vec<(u64, f64, f64, f64)>,
}

impl Worker {
    pub(crate) fn new(maze: Maze, params: Params, seed: u64) -> anyhow::Result<Self> {
        let mut trainer = Trainer::new(&maze, params, seed)?;
        trainer.record_episodes();
        Ok(Self {
            log: qmaze::replay::Log::new(trainer.clone_bare()),
            replay: None,
            replay_credit: 0.0,
            cues: Vec::new(),
            next_cue: 0,
            note: None,
            cue_paused: 0,
            start: params,
            changes: Vec::new(),
            maze,
            trainer,
            paused: true,
            speed: 5,
            history: Vec::new(),
            stride: 1,
            marks: Vec::new(),
            trail: Vec::new(),
            rate: (Instant::now(), 0, 0.0),
            operating: None,
            last_step: None,
        })
    }

    fn restart(&mut self, params: Params, seed: u64) {
        if let Ok(mut t) = Trainer::new(&self.maze, params, seed) {
            t.record_episodes();
            self.trainer = t;
            self.new_log();
            self.history.clear();
            self.marks.clear();
            self.trail.clear();
            self.stride = 1;
        }
    }

    /// Episodes until the next cue, if one is pending.
    fn until_cue(&self) -> Option<u64> {
        self.cues.get(self.next_cue).map(|c| c.episode.saturating_sub(self.trainer.counters().episodes))
    }

    /// Applies the cues due now (between episodes): their rates, note and pause.
    fn apply_cues(&mut self) {
        while !self.trainer.mid_episode()
            && let Some(c) = self.cues.get(self.next_cue).filter(|c| c.episode <= self.trainer.counters().episodes)
        {
            let c = c.clone();
            self.next_cue += 1;
            if c.alpha.is_some() || c.gamma.is_some() || c.epsilon.is_some() {
                let p = *self.trainer.params();
                self.apply(TrainerCmd::Rates {
                    alpha: c.alpha.unwrap_or(p.alpha),
                    gamma: c.gamma.unwrap_or(p.gamma),
                    epsilon: c.epsilon.unwrap_or(p.epsilon.start),
                });
            }
            if c.note.is_some() {
                self.note = c.note;
            }
            if c.pause {
                self.paused = true;
                self.cue_paused = self.next_cue;
            }
        }
    }

    /// The run starts here as far as replays go.
    fn new_log(&mut self) {
        self.log = qmaze::replay::Log::new(self.trainer.clone_bare());
        self.start = *self.trainer.params();
        self.changes.clear();
        self.replay = None;
        // a lesson's timeline starts again with the run
        self.next_cue = 0;
        self.note = None;
        self.apply_cues();
    }

    fn replay(&mut self, cmd: super::replay::ReplayCmd) {
        use super::replay::{ReplayCmd, Replaying};
        match cmd {
            ReplayCmd::Open(episode) => {
                self.replay = Replaying::open(&self.log, &self.trainer, episode).ok();
            }
            ReplayCmd::Close => self.replay = None,
            other => {
                if let Some(r) = self.replay.as_mut() {
                    r.apply(other, &self.maze.rewards);
                }
            }
        }
    }

    pub(crate) fn apply(&mut self, cmd: TrainerCmd) {
        if !matches!(cmd, TrainerCmd::Step | TrainerCmd::SetPaused(_) | TrainerCmd::Speed(_) | TrainerCmd::Rates { .. })
        {
            self.last_step = None;
        }
        match cmd {
            TrainerCmd::SetPaused(p) => self.paused = p,
            TrainerCmd::Replay(r) => self.replay(r),
            TrainerCmd::Lesson(cues) => {
                self.cues = cues;
                self.next_cue = 0;
                self.note = None;
                self.apply_cues();
            }
            TrainerCmd::Step if self.replay.is_some() => self.replay(super::replay::ReplayCmd::Forward),
            TrainerCmd::Step => self.step(),
            TrainerCmd::Episode if self.operating.is_some() => {
                let runs = self.operating.as_ref().map_or(0, |o| o.runs);
                while self.operating.as_ref().is_some_and(|o| o.runs == runs) {
                    self.step();
                }
            }
            TrainerCmd::Episode => {
                let stats = self.trainer.run_episode();
                self.record(stats);
                self.trail.clear();
                self.apply_cues();
            }
            TrainerCmd::Maze { maze, keep_q } => {
                self.maze = *maze;
                self.operating = None;
                let q = keep_q.then(|| self.trainer.q().clone());
                self.restart(*self.trainer.params(), self.trainer.seed());
                if let Some(q) = q {
                    self.trainer.adopt_q(q);
                    self.new_log();
                }
            }
            TrainerCmd::Stage(Stage::Learning) => self.operating = None,
            TrainerCmd::Stage(Stage::Operational) => {
                let world = self.trainer.world();
                self.operating = Some(Operating {
                    op: Operator::new(world, operate::Options::default()),
                    q: self.trainer.q().clone(),
                    rng: Xoshiro256PlusPlus::seed_from_u64(self.trainer.seed()),
                    runs: 0,
                    reached: 0,
                    last: None,
                });
            }
            TrainerCmd::Speed(i) => self.speed = i.min(SPEEDS.len() - 1),
            TrainerCmd::Rates { alpha, gamma, epsilon } => {
                self.trainer.set_rates(alpha, gamma, epsilon);
                let p = self.trainer.params();
                let event = qmaze::replay::Event::Rates { alpha: p.alpha, gamma: p.gamma, epsilon: p.epsilon.start };
                self.changes.push((self.trainer.counters().episodes, p.alpha, p.gamma, p.epsilon.start));
                self.log.push(self.trainer.counters().steps, event);
                self.marks.push(self.trainer.counters().episodes);
            }
            TrainerCmd::Algorithm(algorithm) => {
                let params = Params { algorithm, ..*self.trainer.params() };
                self.restart(params, self.trainer.seed());
            }
            TrainerCmd::Improvements(improved) => {
                let params = Params { improved, ..*self.trainer.params() };
                self.restart(params, self.trainer.seed());
            }
            TrainerCmd::Reset => {
                self.trainer.reset_learning();
                self.new_log();
                self.history.clear();
                self.marks.clear();
                self.trail.clear();
            }
            TrainerCmd::Seed(seed) => self.restart(*self.trainer.params(), seed),
        }
    }

    /// Up to `n` whole episodes of learning, timed as one batch, into the curves; a batch stops
    /// at a lesson's cue. `false` when a cue paused training.
    pub(crate) fn run_batch(&mut self, n: u64) -> bool {
        self.trail.clear();
        self.last_step = None;
        let n = self.until_cue().map_or(n, |k| n.min(k.max(1)));
        let (history, stride, params) = (&mut self.history, &mut self.stride, *self.trainer.params());
        self.trainer.run_episodes_each(n, |s| record(history, stride, s, &params));
        self.apply_cues();
        !self.paused
    }

    /// Steps per publishing period at `per_sec`, and the pause after each.
    pub(crate) fn pace(per_sec: u32) -> (u64, f64) {
        let due = (PUBLISH_EVERY.as_secs_f64() * f64::from(per_sec)).round() as u64;
        let steps = due.max(1);
        (steps, PUBLISH_EVERY.as_secs_f64() / steps as f64)
    }

    /// One step (of learning, or of the operational stage).
    pub(crate) fn step(&mut self) {
        if let Some(o) = &mut self.operating {
            let world = self.trainer.world();
            if o.op.step(world, &mut o.q, &mut o.rng).is_none() || o.op.finished() {
                o.runs += 1;
                o.reached += u64::from(o.op.run().reached);
                o.last = Some(o.op.run().clone());
                o.op = Operator::new(world, operate::Options::default());
            }
            return;
        }
        let tick = self.trainer.step();
        // the step panel's numbers, when someone can read them
        self.last_step = (self.paused || SPEEDS[self.speed].is_some_and(|s| s <= SLOW))
            .then(|| super::step::StepView::of(&tick, &self.trainer, &self.maze.rewards, self.trainer.episode_steps()));
        self.trail.push(self.trainer.world().pos(tick.outcome.to));
        if let Some(stats) = tick.episode_end {
            self.record(stats);
            self.trail.clear();
            self.apply_cues();
        }
    }

    fn record(&mut self, s: qmaze::train::EpisodeStats) {
        record(&mut self.history, &mut self.stride, &s, self.trainer.params());
    }

    /// Works for about one publishing period at the current speed.
    fn work(&mut self, started: Instant) {
        if let Some(r) = self.replay.as_mut() {
            // a replay plays at the chosen speed (turbo: to the end at once), live training waits
            let forward = super::replay::ReplayCmd::Forward;
            match SPEEDS[self.speed] {
                None => {
                    while !r.ended() && started.elapsed() < PUBLISH_EVERY {
                        r.apply(forward, &self.maze.rewards);
                    }
                }
                Some(per_sec) => {
                    self.replay_credit += PUBLISH_EVERY.as_secs_f64() * f64::from(per_sec);
                    while self.replay_credit >= 1.0 && !r.ended() {
                        r.apply(forward, &self.maze.rewards);
                        self.replay_credit -= 1.0;
                    }
                    std::thread::sleep(PUBLISH_EVERY.saturating_sub(started.elapsed()));
                }
            }
            return;
        }
        match SPEEDS[self.speed] {
            None if self.operating.is_some() => {
                while started.elapsed() < PUBLISH_EVERY {
                    for _ in 0..1000 {
                        self.step();
                    }
                }
            }
            None => turbo(started, |batch| self.run_batch(batch)),
            Some(per_sec) => {
                let (steps, pause) = Self::pace(per_sec);
                for _ in 0..steps {
                    if self.paused {
                        break;
                    }
                    self.step();
                    if self.trail.len() > 4 * self.maze.cells() {
                        self.trail.clear();
                    }
                    if pause > 0.002 {
                        std::thread::sleep(Duration::from_secs_f64(pause));
                    }
                }
            }
        }
    }

    pub(crate) fn snapshot(&mut self) -> Snapshot {
        let live = &self.trainer;
        let t = self.replay.as_ref().map_or(live, |r| r.trainer());
        let world = t.world();
        let st = match (&self.replay, &self.operating) {
            (None, Some(o)) => o.op.state(),
            _ => t.state(),
        };
        let (at, steps, _) = self.rate;
        let dt = at.elapsed().as_secs_f64();
        if dt > 0.25 {
            // saturating: a reset or a new seed sets the counters back to zero
            let now = live.counters().steps;
            self.rate = (Instant::now(), now, now.saturating_sub(steps) as f64 / dt);
        }
        let cells = world.cells();
        let slice = world.state_of(0, st.target.cell);
        let values = t.q().rows()[slice..slice + cells].to_vec();
        // a replay's run does not count visits: none are shown then
        let visits = if self.replay.is_some() {
            Vec::new()
        } else {
            (slice..slice + cells).map(|s| t.visits(s).unwrap_or_default()).collect()
        };
        let greedy = t.greedy_path();
        let baseline = t.baseline();
        let fewest = baseline.map(|b| b.fewest_turns).filter(|&f| f != usize::MAX);
        let shape = greedy.as_ref().map(|p| (p.len() - 1, plan::turns(p)));
        let smoothness =
            Smoothness::classify(t.convergence().at.is_some(), shape, baseline.map(|b| b.shortest), fewest);
        Snapshot {
            params: *t.params(),
            seed: t.seed(),
            episodes: t.counters().episodes,
            steps: t.counters().steps,
            backups: t.counters().backups,
            episode_steps: t.episode_steps(),
            converged_at: t.convergence().at.map(|c| c.episodes),
            robot: world.pos(st.robot),
            target: world.pos(st.target.cell),
            obstacles: world.obstacle_positions(st),
            trail: match (&self.replay, &self.operating) {
                (Some(r), _) => r.trail.clone(),
                (None, Some(o)) => o.op.run().path.clone(),
                (None, None) => self.trail.clone(),
            },
            values,
            greedy,
            baseline,
            smoothness,
            states: world.states(),
            history: self.history.clone(),
            marks: self.marks.clone(),
            steps_per_sec: self.rate.2,
            visits,
            step: self.replay.as_ref().map_or_else(|| self.last_step.clone(), |r| r.step.clone()),
            replay: self.replay.as_ref().map(super::replay::Replaying::info),
            replay_from: self.log.first_episode(),
            note: self.note.clone(),
            cues_applied: self.next_cue,
            cue_paused: self.cue_paused,
            start: self.start,
            changes: self.changes.clone(),
            operation: self.operating.as_ref().map(|o| Operation {
                runs: o.runs,
                reached: o.reached,
                current: o.op.run().clone(),
                last: o.last.clone(),
            }),
        }
    }
}

/// Runs `batch(n)` in batches of episodes for one publishing period: doubled while a batch
/// takes under a millisecond, so the clock is read rarely but a publish is never late by much.
pub(crate) fn turbo(started: Instant, mut batch: impl FnMut(u64) -> bool) {
    let mut n = 1;
    while started.elapsed() < PUBLISH_EVERY {
        let t0 = Instant::now();
        if !batch(n) {
            return;
        }
        if t0.elapsed() < Duration::from_millis(1) {
            n = (n * 2).min(1 << 16);
        }
    }
}

/// What a trainer thread runs: one worker, or two side by side.
pub(crate) trait Runner {
    /// What it publishes.
    type Snap;
    /// Carries out a command.
    fn apply(&mut self, cmd: TrainerCmd);
    /// Whether it waits for commands.
    fn paused(&self) -> bool;
    /// Works for about one publishing period.
    fn work(&mut self, started: Instant);
    /// A copy of what the screen shows.
    fn snapshot(&mut self) -> Self::Snap;
}

impl Runner for Worker {
    type Snap = Snapshot;
    fn apply(&mut self, cmd: TrainerCmd) {
        Self::apply(self, cmd);
    }
    fn paused(&self) -> bool {
        self.paused
    }
    fn work(&mut self, started: Instant) {
        Self::work(self, started);
    }
    fn snapshot(&mut self) -> Snapshot {
        Self::snapshot(self)
    }
}

/// The UI's end: send commands, take the latest snapshot.
pub struct Handle<S = Snapshot> {
    /// Commands to the trainer.
    pub commands: Sender<TrainerCmd>,
    /// Snapshots from it.
    pub snapshots: Receiver<Box<S>>,
    thread: Option<JoinHandle<()>>,
}

impl<S> Handle<S> {
    /// Stops the trainer and waits for it.
    pub fn stop(mut self) {
        let (dead, _) = mpsc::channel();
        drop(std::mem::replace(&mut self.commands, dead));
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Starts a trainer thread; it starts paused and publishes a first snapshot at once.
///
/// # Errors
/// The maze cannot be trained on.
pub fn spawn(maze: Maze, params: Params, seed: u64) -> anyhow::Result<Handle> {
    spawn_runner(Worker::new(maze, params, seed)?)
}

/// Starts a thread running `runner`.
///
/// # Errors
/// The thread cannot be started.
pub(crate) fn spawn_runner<R: Runner + Send + 'static>(mut runner: R) -> anyhow::Result<Handle<R::Snap>>
where
    R::Snap: Send,
{
    let (commands, inbox) = mpsc::channel();
    let (outbox, snapshots) = mpsc::sync_channel(1);
    let thread = std::thread::Builder::new().name("trainer".into()).spawn(move || run(&mut runner, &inbox, &outbox))?;
    Ok(Handle { commands, snapshots, thread: Some(thread) })
}

fn run<R: Runner>(w: &mut R, inbox: &Receiver<TrainerCmd>, outbox: &SyncSender<Box<R::Snap>>) {
    let mut unsent = true;
    loop {
        let started = Instant::now();
        // commands: wait for one while paused (with a timeout, to retry an unsent snapshot)
        if w.paused() {
            match inbox.recv_timeout(PUBLISH_EVERY) {
                Ok(cmd) => {
                    w.apply(cmd);
                    unsent = true;
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => return,
            }
        }
        loop {
            match inbox.try_recv() {
                Ok(cmd) => {
                    w.apply(cmd);
                    unsent = true;
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return,
            }
        }
        if !w.paused() {
            w.work(started);
            unsent = true;
        }
        if unsent {
            unsent = outbox.try_send(Box::new(w.snapshot())).is_err();
        }
    }
}
