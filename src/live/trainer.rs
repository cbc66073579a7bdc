//! The trainer thread: it alone owns the [`Trainer`] (Q-table, world, RNG). Commands come in on
//! a channel; snapshots go out at a steady rate through a one-slot channel, and a snapshot the
//! UI has not taken yet is simply dropped, so training never waits for drawing. What happens
//! once (a notice, a pause, an export) goes out beside them as an [`Event`], in order and never
//! dropped.

mod drift;
pub mod event;
mod export;
mod operational;
use operational::Operational;
pub mod snapshot;
mod stops;
mod thread;

pub use drift::Drift;
pub use event::{Event, Notice, Pause, Then};
pub use export::{EXPORT_EVERY_EPISODE, ExportJob, figure_path};
pub use snapshot::{Counts, LessonState, Plotted, Scene, Snapshot};
pub use stops::Stops;
pub use thread::{Handle, spawn};
pub use thread::{Runner, spawn_runner};

use std::time::Instant;

use crate::learn::{Algorithm, Params};
use crate::maze::{Maze, Pos};
use crate::operate;
use crate::train::Trainer;

pub use super::pace::{PUBLISH_EVERY, SPEEDS};
use super::pace::{Pace, turbo};

/// How often an agent is asked for its whole table while it learns.
const AGENT_VALUES_EVERY: std::time::Duration = std::time::Duration::from_millis(250);

/// Speeds (steps per second) up to which the step panel follows each update.
const SLOW: u32 = 30;

/// What the maze's cells show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shown {
    /// The learned Q-table.
    #[default]
    Learned,
    /// `Q*`, value iteration's values on the maze's model (a learner other than improved, in a
    /// maze where nothing moves).
    Optimal,
    /// The eligibility traces `e(s, a)` of Q(λ) and SARSA(λ) (the greedy path is still Q's).
    Traces,
}

impl Shown {
    /// `other`, or the learned Q again when `other` is what is shown: what its key does.
    #[must_use]
    pub fn toggled(self, other: Self) -> Self {
        if self == other { Self::Learned } else { other }
    }
}

/// A trainer for the live screen, which counts visits and records every episode for replay;
/// refused when that, with the copy a replay starts from, is over the memory budget.
/// Why a live run cannot start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The maze cannot be trained on.
    #[error(transparent)]
    World(#[from] crate::world::WorldError),
    /// Its learner would need more memory than the budget allows.
    #[error(transparent)]
    Memory(#[from] crate::budget::OverBudget),
    /// The trainer's thread cannot be started.
    #[error("cannot start the trainer's thread: {0}")]
    Thread(#[from] std::io::Error),
}

fn live_trainer(maze: &Maze, params: Params, seed: u64) -> Result<Trainer, StartError> {
    let mut trainer = Trainer::new(maze, params, seed)?;
    let world = trainer.world();
    crate::train::memory_need(world, &params, true).check(
        &format!("the live screen's {params_algorithm} on {}", maze.name, params_algorithm = params.algorithm),
        &world.states_reason(),
    )?;
    trainer.record_episodes();
    Ok(trainer)
}

/// The longest step cap at which turbo runs whole episodes (about 0.1 s in the fast loop).
const LONGEST_WHOLE_EPISODE: u64 = 1 << 22;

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
    Improvements(crate::learn::Improvements),
    /// Zero the Q-table.
    Reset,
    /// Start again with a new seed.
    Seed(u64),
    /// Switch between the learning and the operational stage.
    Stage(Stage),
    /// Write the episode log as CSV to this file.
    Export {
        /// Where.
        path: std::path::PathBuf,
        /// The name is the default one: the first free pair of names after it is taken (an
        /// existing file is never replaced); else the named file is replaced.
        free: bool,
    },
    /// Play a lesson's timeline from the run's start (its cues apply at their episodes).
    Lesson(Vec<crate::lesson::Cue>),
    /// Replay an episode, or move through it.
    Replay(super::replaying::ReplayCmd),
    /// Pause once when the run converges (on by default), or not.
    PauseAtConvergence(bool),
    /// What the maze's cells show: the learned Q, `Q*` (value iteration) or the traces.
    Show(Shown),
    /// One learning step with this move chosen by hand (0 up, 1 down, 2 left, 3 right).
    Drive(crate::maze::Move),
    /// Moves slip sideways with this chance from now on (the table learned so far stays).
    Slip(f64),
    /// Learn on another maze: from scratch, or keeping the Q-table when `keep_q` and the new
    /// maze has as many states (an edited maze of the same shape).
    Maze { maze: Box<Maze>, keep_q: bool },
    /// The operational stage runs in this world (a harder maze of the same size and target
    /// cells), not in the maze learned on.
    OperateIn(Box<Maze>),
    /// Who drives in the operational stage: the learned policy, a planner or the potential field.
    Driver(operate::Driver),
    /// Side by side in the operational stage: the learned policy and this planner on the same
    /// world and seed, run for run. To the live run: two copies of it are made, as an
    /// [`Event::SideBySide`]; to the pair: the right side's planner changes, both start again.
    /// `None`: nothing (leaving side by side stops the pair).
    Rival(Option<operate::Driver>),
}

impl TrainerCmd {
    /// What only changes the view, the pace or the rates (or takes the next step) keeps the
    /// step panel's last update.
    #[must_use]
    pub const fn keeps_step(&self) -> bool {
        matches!(
            self,
            Self::Step
                | Self::SetPaused(_)
                | Self::Speed(_)
                | Self::Rates { .. }
                | Self::Show(_)
                | Self::Slip(_)
                | Self::Drive(_)
        )
    }
}

/// The two stages of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Episodes of learning.
    Learning,
    /// The learned greedy policy drives the robot (ε = 0), run after run.
    Operational,
}

/// One point of the learning curves: an episode's row of the CSV export.
pub type EpisodePoint = crate::curve::Row;

/// Episodes kept whole at the end of the curves, for a window on the last ones.
pub const RECENT: usize = 1000;

/// The learning curves as kept for the screen: at most `HISTORY` points, older episodes thinned
/// out evenly (never dropped at random); the last [`RECENT`] episodes whole; and the last
/// episode finished.
#[derive(Debug, Clone, Default)]
struct Curves {
    history: Vec<EpisodePoint>,
    stride: u64,
    recent: std::collections::VecDeque<EpisodePoint>,
    last: Option<crate::train::EpisodeStats>,
}

impl Curves {
    /// Adds an episode, thinning the curves to at most `HISTORY` points.
    fn add(&mut self, s: &crate::train::EpisodeStats, params: &Params) {
        self.last = Some(*s);
        if self.recent.len() == RECENT {
            self.recent.pop_front();
        }
        self.recent.push_back(EpisodePoint::of(s, params));
        if s.episode.is_multiple_of(self.stride.max(1)) {
            self.history.push(EpisodePoint::of(s, params));
        }
        if self.history.len() >= HISTORY {
            // keep every other point and take half as many from now on
            let mut k = 0;
            self.history.retain(|_| {
                k += 1;
                k % 2 == 1
            });
            self.stride = self.stride.max(1) * 2;
        }
    }
}

/// The trainer's end of things, owned by its thread.
pub struct Worker {
    maze: Maze,
    trainer: Trainer,
    /// `Q*` and the error against it.
    q_star: QStar,
    /// What the maze is asked to show.
    shown: Shown,
    pub paused: bool,
    pub speed: usize,
    curves: Curves,
    trail: Vec<Pos>,
    /// The measured rate: since when, the ticks then, and the steps a second (none yet).
    rate: (Instant, u64, Option<f64>),
    /// The operational stage: running, where, and who drives.
    operational: Operational,
    last_step: Option<super::step::StepView>,
    /// Where the run started and the rate changes since, for replays.
    log: crate::replay::Log,
    replay: Option<super::replaying::Replaying>,
    /// The pace of every rung below turbo (learning, operating, a replay playing).
    pace: Pace,
    /// Every step made (learning, operating, replaying): the measured rate counts these.
    pub ticks: u64,
    /// A lesson's timeline, and how much of it has been applied.
    lesson: Timeline,
    /// The parameters the run started with, and each change of rates since.
    run_start: RunStart,
    /// What happened once and is still to be sent to the screen.
    events: event::Outbox,
    /// The greedy path differs from the one the stopping rule held on, since then.
    drift: Option<Drift>,
    /// When the run pauses by itself (convergence, budgets).
    pub stops: Stops,
    /// An agent's whole table was last asked for then (the heatmap shows it a few times a
    /// second); its failure has been said.
    agent: (Instant, bool),
}

/// `Q*` of the maze learned in, and the table's error against it over the run.
#[derive(Default)]
struct QStar {
    /// The solution, with the bits of the γ it was solved for and the cells it gives no move
    /// ([`Snapshot::no_move`]), found once a solution (dropped with the maze).
    solved: Option<(u64, crate::solve::Solution, Vec<bool>)>,
    /// `max |Q − Q*|` as the snapshots found it: (episodes finished, the error), thinned.
    curve: Vec<(u64, f64)>,
}

/// A lesson's timeline, and how much of it has been applied.
#[derive(Default)]
struct Timeline {
    cues: Vec<crate::lesson::Cue>,
    next_cue: usize,
    note: Option<String>,
    /// The cue that last paused training (its index + 1).
    cue_paused: usize,
}

/// The parameters the run started with, and each change of rates since (at an episode).
struct RunStart {
    params: Params,
    changes: Vec<(u64, f64, f64, f64)>,
}

impl Worker {
    /// A paused run on `maze` with `params` and `seed`.
    ///
    /// # Errors
    /// The maze cannot be learned on, or the run would be over the memory budget.
    pub fn new(maze: Maze, params: Params, seed: u64) -> Result<Self, StartError> {
        let trainer = live_trainer(&maze, params, seed)?;
        Ok(Self::of(maze, trainer, params))
    }

    /// A paused run of `trainer` on `maze`, which started with `params`.
    fn of(maze: Maze, trainer: Trainer, params: Params) -> Self {
        Self {
            log: crate::replay::Log::new(trainer.clone_bare()),
            replay: None,
            pace: Pace::default(),
            ticks: 0,
            lesson: Timeline::default(),
            run_start: RunStart { params, changes: Vec::new() },
            events: event::Outbox::default(),
            drift: None,
            stops: Stops::default(),
            agent: (Instant::now(), false),
            maze,
            trainer,
            paused: true,
            speed: 5,
            curves: Curves::default(),
            trail: Vec::new(),
            rate: (Instant::now(), 0, None),
            q_star: QStar::default(),
            shown: Shown::Learned,
            operational: Operational::default(),
            last_step: None,
        }
    }

    /// A copy of this run (its table, curves, stops, speed and world) in the operational stage
    /// with `driver` at the wheel, from the start of a run: one side of side by side.
    fn fork(&self, driver: operate::Driver) -> Self {
        let mut w = Self::of(self.maze.clone(), self.trainer.clone_bare(), self.run_start.params);
        w.speed = self.speed;
        w.stops = self.stops;
        w.shown = self.shown;
        w.curves = self.curves.clone();
        w.operational.operate_in.clone_from(&self.operational.operate_in);
        w.operational.driver = driver;
        w.operate();
        w
    }

    /// The name a side goes by side by side: its driver's in the operational stage, else its
    /// learner's.
    #[must_use]
    pub fn side_name(&self) -> &'static str {
        match &self.operational.operating {
            Some(o) => o.op.options().driver.title(),
            None => self.trainer.params().algorithm.title(),
        }
    }

    /// A new run with `params` and `seed`; one that cannot be had (over the memory budget)
    /// leaves the run as it was and says why.
    fn restart(&mut self, params: Params, seed: u64) {
        match live_trainer(&self.maze, params, seed) {
            Ok(t) => {
                self.trainer = t;
                self.agent.1 = false;
                self.new_log();
                self.clear_curves();
            }
            Err(e) => self.say(format!("{e}; the run goes on as it was"), None),
        }
    }

    /// The run's curves start again: no points, no trail, every episode kept.
    fn clear_curves(&mut self) {
        self.curves = Curves::default();
        self.q_star.curve.clear();
        self.trail.clear();
    }

    /// Episodes until the next cue, if one is pending.
    fn until_cue(&self) -> Option<u64> {
        self.lesson.cues.get(self.lesson.next_cue).map(|c| c.episode.saturating_sub(self.trainer.counters().episodes))
    }

    /// Applies the cues due now (between episodes): their rates, note and pause.
    fn apply_cues(&mut self) {
        while !self.trainer.mid_episode()
            && let Some(c) =
                self.lesson.cues.get(self.lesson.next_cue).filter(|c| c.episode <= self.trainer.counters().episodes)
        {
            let c = c.clone();
            self.lesson.next_cue += 1;
            if c.alpha.is_some() || c.gamma.is_some() || c.epsilon.is_some() {
                let p = *self.trainer.params();
                self.apply(TrainerCmd::Rates {
                    alpha: c.alpha.unwrap_or(p.alpha),
                    gamma: c.gamma.unwrap_or(p.gamma),
                    epsilon: c.epsilon.unwrap_or(p.epsilon.start),
                });
                let p = self.trainer.params();
                self.events.push(Event::Rates { alpha: p.alpha, gamma: p.gamma, epsilon: p.epsilon.start });
            }
            if c.note.is_some() {
                self.lesson.note = c.note;
            }
            if c.pause {
                self.paused = true;
                self.lesson.cue_paused = self.lesson.next_cue;
                self.events.push(Event::Paused(Pause::Cue));
            }
        }
    }

    /// The export of the curves to `path`, for the screen to write: every episode of the run,
    /// recomputed from its log (runs of up to [`EXPORT_EVERY_EPISODE`] episodes), else the
    /// curves as drawn; and the curves as a figure beside it (the same name, `.svg`).
    fn export(&mut self, path: std::path::PathBuf) {
        let episodes = self.trainer.counters().episodes;
        let title =
            format!("{} · {} · seed {}", self.maze.name, self.trainer.params().algorithm.title(), self.trainer.seed());
        let job = ExportJob::new(path, title, &self.log, episodes, &self.curves.history);
        self.events.push(Event::Export(std::sync::Arc::new(job)));
    }

    /// Says `text` (what may follow: `then`) to the screen, once.
    fn say(&mut self, text: String, then: Option<Then>) {
        self.events.push(Event::Notice(Notice { text, then }, *self.trainer.params()));
    }

    /// The run's parameters now.
    #[must_use]
    pub fn params(&self) -> &Params {
        self.trainer.params()
    }

    /// What happened since this was last asked, oldest first, for the screen.
    pub fn take_events(&mut self) -> Vec<Event> {
        self.events.take()
    }

    /// Where the replay under way is, if one is.
    #[must_use]
    pub fn replay_info(&self) -> Option<super::replaying::ReplayInfo> {
        self.replay.as_ref().map(super::replaying::Replaying::info)
    }

    /// The run starts here as far as replays go.
    fn new_log(&mut self) {
        self.log = crate::replay::Log::new(self.trainer.clone_bare());
        self.run_start.params = *self.trainer.params();
        self.run_start.changes.clear();
        self.drift = None;
        self.restart_rate();
        self.replay = None;
        self.stops.new_run();
        // a lesson's timeline starts again with the run
        self.lesson.next_cue = 0;
        self.lesson.note = None;
        self.apply_cues();
    }

    fn replay(&mut self, cmd: super::replaying::ReplayCmd) {
        use super::replaying::{ReplayCmd, Replaying};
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

    pub fn apply(&mut self, cmd: TrainerCmd) {
        if !cmd.keeps_step() {
            self.last_step = None;
        }
        match cmd {
            TrainerCmd::SetPaused(p) => self.set_paused(p),
            TrainerCmd::PauseAtConvergence(on) => self.stops.at_convergence = on,
            TrainerCmd::Show(shown) => self.shown = shown,
            TrainerCmd::Replay(r) => self.replay(r),
            TrainerCmd::Export { path, free } => {
                let path = if free { crate::files::free_name_beside(&path, figure_path) } else { path };
                self.export(path);
            }
            TrainerCmd::Lesson(cues) => self.start_lesson(cues),
            TrainerCmd::Step if self.replay.is_some() => self.replay(super::replaying::ReplayCmd::Forward),
            TrainerCmd::Step => {
                if !self.refuse_past_budget() {
                    self.step();
                }
            }
            TrainerCmd::Episode if self.operational.operating.is_some() => self.operating_run(),
            TrainerCmd::Episode => self.episode(),
            TrainerCmd::Maze { maze, keep_q } => self.new_maze(*maze, keep_q),
            TrainerCmd::Drive(m) if self.operational.operating.is_none() && self.replay.is_none() => {
                self.log.push(self.trainer.counters().steps, crate::replay::Event::Hand { m });
                self.step_as(Some(m));
            }
            // leaving side by side stops the pair: nothing for the live run
            TrainerCmd::Drive(_) | TrainerCmd::Rival(None) => {}
            TrainerCmd::Slip(slip) => self.set_slip(slip),
            TrainerCmd::Stage(Stage::Learning) => self.operational.stop(),
            TrainerCmd::Stage(Stage::Operational) => self.operate(),
            TrainerCmd::OperateIn(maze) => self.set_operate_in(*maze),
            TrainerCmd::Driver(driver) => self.set_driver(driver),
            TrainerCmd::Rival(Some(rival)) => self.side_by_side(rival),
            TrainerCmd::Speed(i) => {
                self.speed = i.min(SPEEDS.len() - 1);
                self.pace.restart();
            }
            TrainerCmd::Rates { alpha, gamma, epsilon } => self.set_rates(alpha, gamma, epsilon),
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
                self.clear_curves();
            }
            TrainerCmd::Seed(seed) => self.restart(*self.trainer.params(), seed),
        }
    }

    /// Paused or running; the pace counts afresh, and a run past its budget is refused.
    fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
        self.pace.restart();
        self.restart_rate();
        if !paused && self.replay.is_none() {
            self.refuse_past_budget();
        }
    }

    /// A lesson's cues: its timeline makes its own pauses.
    fn start_lesson(&mut self, cues: Vec<crate::lesson::Cue>) {
        self.stops.at_convergence = false;
        self.lesson.cues = cues;
        self.lesson.next_cue = 0;
        self.lesson.note = None;
        self.apply_cues();
    }

    /// A whole episode of learning, unless a budget is spent.
    fn episode(&mut self) {
        if self.refuse_past_budget() {
            return;
        }
        let stats = self.trainer.run_episode();
        self.record(stats);
        self.watch_drift();
        self.trail.clear();
        self.apply_cues();
        self.stop_if_due();
    }

    /// Learning on another maze, keeping the Q-table when `keep_q` (the same shape).
    fn new_maze(&mut self, maze: Maze, keep_q: bool) {
        self.maze = maze;
        self.q_star.solved = None;
        self.operational.stop();
        let q = keep_q.then(|| self.trainer.q().clone());
        self.restart(*self.trainer.params(), self.trainer.seed());
        if let Some(q) = q {
            self.trainer.adopt_q(q);
            self.new_log();
        }
    }

    /// The slip of every world the robot is in; `Q*` is solved again with the new noise.
    fn set_slip(&mut self, slip: f64) {
        self.maze.slip = slip;
        self.trainer.set_slip(slip);
        self.operational.set_slip(slip);
        self.q_star.solved = None;
    }

    /// New rates from the next update: marked on the curves and logged, or, after a budget
    /// ended the run, said instead (no episode runs at them).
    fn set_rates(&mut self, alpha: f64, gamma: f64, epsilon: f64) {
        self.trainer.set_rates(alpha, gamma, epsilon);
        let p = self.trainer.params();
        let event = crate::replay::Event::Rates { alpha: p.alpha, gamma: p.gamma, epsilon: p.epsilon.start };
        if let Some(spent) = self.budget_spent() {
            let said = format!("the run has ended ({spent}): the new rates apply to the next run");
            self.say(said, Some(Then::StartAgain));
        } else {
            self.run_start.changes.push((self.trainer.counters().episodes, p.alpha, p.gamma, p.epsilon.start));
            self.log.push(self.trainer.counters().steps, event);
        }
    }

    /// Up to `n` whole episodes of learning, timed as one batch, into the curves; a batch stops
    /// at a lesson's cue. `false` when a cue paused training.
    pub fn run_batch(&mut self, n: u64) -> bool {
        self.trail.clear();
        self.last_step = None;
        let n = self.until_cue().map_or(n, |k| n.min(k.max(1)));
        let before = self.trainer.counters().steps;
        let mut done = 0;
        while done < n {
            // once the rule has held, the path is checked after every episode until it differs
            let watching = self.trainer.convergence().at.is_some() && self.drift.is_none();
            let (ran, stopped) = self.learn_episodes(if watching { 1 } else { n - done });
            done += ran;
            if ran == 0 || stopped {
                break;
            }
        }
        self.ticks += self.trainer.counters().steps.saturating_sub(before);
        self.apply_cues();
        self.stop_if_due();
        self.stop_if_agent_failed();
        !self.paused
    }

    /// Up to `n` episodes into the curves, ending at the episode the run converges in (a stop,
    /// or where watching its path begins); the path watched after them. The episodes run, and
    /// whether convergence stops the run.
    fn learn_episodes(&mut self, n: u64) -> (u64, bool) {
        let (curves, params, stops) = (&mut self.curves, *self.trainer.params(), self.stops);
        let was = self.trainer.convergence().at.is_some();
        let (mut ran, mut stopped) = (0, false);
        self.trainer.run_episodes_each(n, |s| {
            curves.add(s, &params);
            ran += 1;
            stopped = stops.stops_for(s.converged);
            !stopped && (was || !s.converged)
        });
        self.watch_drift();
        (ran, stopped)
    }

    /// An agent that broke the protocol ends the run: paused, its error said once.
    fn stop_if_agent_failed(&mut self) {
        if self.agent.1 {
            return;
        }
        if let Some(e) = self.trainer.agent().and_then(|a| a.failure()) {
            self.agent.1 = true;
            self.paused = true;
            self.say(format!("the run has ended: {e}"), None);
            self.events.push(Event::Paused(Pause::AgentFailed));
        }
    }

    /// An agent's whole table, asked for a few times a second (for the heatmap, where it keeps
    /// values its answers did not send).
    fn refresh_agent(&mut self) {
        // operating, the table does not change: nothing to ask (a copy's agent is not started)
        let learning = self.operational.operating.is_none();
        if learning
            && self.trainer.agent().is_some_and(|a| a.failure().is_none())
            && self.agent.0.elapsed() >= AGENT_VALUES_EVERY
        {
            self.agent.0 = Instant::now();
            let _ = self.trainer.refresh_agent();
            self.stop_if_agent_failed();
        }
    }

    /// One step (of learning, or of the operational stage).
    pub fn step(&mut self) {
        self.step_as(None);
    }

    /// One step; a learning step's move chosen by hand if `hand` says so.
    fn step_as(&mut self, hand: Option<crate::maze::Move>) {
        self.ticks += 1;
        if self.operational.operating.is_some() {
            self.operational.tick();
            return;
        }
        let tick = match hand {
            Some(m) => self.trainer.step_by_hand(m),
            None => self.trainer.step(),
        };
        self.stop_if_agent_failed();
        // the step panel's numbers, when someone can read them
        self.last_step = (self.paused || SPEEDS[self.speed].is_some_and(|s| s <= SLOW))
            .then(|| super::step::StepView::of(&tick, &self.trainer, &self.maze.rewards, self.trainer.episode_steps()));
        self.trail.push(self.trainer.world().pos(tick.outcome.to));
        if let Some(stats) = tick.episode_end {
            self.record(stats);
            self.watch_drift();
            self.trail.clear();
            self.apply_cues();
            self.stop_if_due();
        }
    }

    fn record(&mut self, s: crate::train::EpisodeStats) {
        self.curves.add(&s, self.trainer.params());
    }

    /// Works for about one publishing period at the current speed.
    fn work(&mut self, started: Instant) {
        if self.replay.is_some() {
            self.play_replay(started);
            return;
        }
        match SPEEDS[self.speed] {
            None if self.operational.operating.is_some() || self.episodes_may_outlast_a_period() => {
                self.step_for_a_period(started);
            }
            None => turbo(started, |batch| self.run_batch(batch)),
            Some(per_sec) => {
                let mut pace = std::mem::take(&mut self.pace);
                pace.period(per_sec, started, || {
                    if self.paused {
                        return false;
                    }
                    self.step();
                    if self.trail.len() > 4 * self.maze.cells() {
                        self.trail.clear();
                    }
                    !self.paused
                });
                self.pace = pace;
            }
        }
    }

    /// Whether one episode may take longer than a publishing period, so that turbo steps with
    /// the clock in view instead of running whole episodes: where things move (each step ticks
    /// every mover) or an episode may be very long (the fast loop makes ~40 M steps/s).
    fn episodes_may_outlast_a_period(&self) -> bool {
        // an agent answers at tens of thousands of steps a second, not millions
        !self.trainer.world().plain()
            || self.trainer.step_cap() > LONGEST_WHOLE_EPISODE
            || self.trainer.agent().is_some()
    }

    /// Turbo one step at a time until the period is over or the run pauses, the clock read
    /// between batches of steps that take about a millisecond (as whole episodes are batched):
    /// commands, pause and quit are answered within a period whatever an episode's length.
    fn step_for_a_period(&mut self, started: Instant) {
        turbo(started, |steps| {
            for _ in 0..steps {
                self.step();
                if self.paused {
                    return false;
                }
            }
            if self.trail.len() > 4 * self.maze.cells() {
                self.trail.clear();
            }
            true
        });
    }

    /// A replay playing at the chosen speed (turbo: to the end at once); live training waits.
    fn play_replay(&mut self, started: Instant) {
        let Some(r) = self.replay.as_mut() else { return };
        let forward = super::replaying::ReplayCmd::Forward;
        let rewards = &self.maze.rewards;
        let ticks = &mut self.ticks;
        match SPEEDS[self.speed] {
            None => {
                while !r.ended() && started.elapsed() < PUBLISH_EVERY {
                    r.apply(forward, rewards);
                    *ticks += 1;
                }
            }
            Some(per_sec) => self.pace.period(per_sec, started, || {
                if r.ended() {
                    return false;
                }
                r.apply(forward, rewards);
                *ticks += 1;
                !r.ended()
            }),
        }
    }
}
