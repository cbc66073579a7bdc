//! What the screen draws, copied out of the worker: everything it shows of the run (or of the
//! replay on screen).

use std::time::Instant;

use crate::learn::Params;
use crate::maze::Pos;
use crate::metrics::Smoothness;
use crate::operate;
use crate::plan;

use super::{EpisodePoint, Worker};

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
    /// The run under way has finished (its totals shown) and the next starts at the next tick.
    pub finished: bool,
    /// The other drivers' last finished runs, one each, the latest first (`b` switches them).
    pub others: Vec<operate::Run>,
    /// The last tick: what the robot sensed and did.
    pub tick: Option<operate::Tick>,
    /// Ticks over a perfect run to where the robot is (static target only).
    pub extra: Option<u64>,
    /// What the last tick added to them: 0 for a move one nearer the target, 1 for a tick
    /// without a move, 2 for a move away from it (static target only).
    pub extra_added: Option<u64>,
    /// The target's cell, when it moves.
    pub target: Option<Pos>,
    /// Who drives.
    pub driver: operate::Driver,
    /// The world it runs in.
    pub world: String,
    /// Ticks it waits for an obstacle before a detour.
    pub patience: u32,
    /// The last tick's move: the robot's cell before and after.
    pub moved: Option<(Pos, Pos)>,
    /// The cell the last tick sensed held by a moving obstacle (it waited, or set off round
    /// it), when the obstacle moved on in that same tick: the picture, drawn after the tick,
    /// shows it free, and the tick's line says so.
    pub moved_on: Option<Pos>,
    /// What is random in the world's moves, as the screen says it (`moves slip 20 %`, `the
    /// wind gusts`), where something is: a planner plans on the most likely outcome.
    pub random_moves: Option<String>,
}

/// Where things are on the maze at this moment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Scene {
    /// The robot's cell.
    pub robot: Pos,
    /// The target's cell.
    pub target: Pos,
    /// Moving obstacles' cells.
    pub obstacles: Vec<Pos>,
    /// The robot's cells in this episode (kept at slow speeds only).
    pub trail: Vec<Pos>,
}

/// How far the run has come, and how fast it goes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Counts {
    /// Episodes finished.
    pub episodes: u64,
    /// Environment steps so far.
    pub steps: u64,
    /// Backups so far.
    pub backups: u64,
    /// Steps of the episode under way (or of the last one, between episodes).
    pub episode_steps: u64,
    /// An episode is under way (else the last one has just finished).
    pub mid_episode: bool,
    /// Environment steps per second, measured over the last second or two of running; `None`
    /// while paused, and after a reset or a start until a quarter second has been measured.
    pub steps_per_sec: Option<f64>,
}

/// What the curves plot: the episodes' points and the changes marked on them.
#[derive(Debug, Clone, PartialEq)]
pub struct Plotted {
    /// The learning curves, thinned to at most `HISTORY` points.
    pub history: Vec<EpisodePoint>,
    /// The last [`super::RECENT`] episodes, every one.
    pub recent: Vec<EpisodePoint>,
    /// The last episode finished.
    pub last_episode: Option<crate::train::EpisodeStats>,
    /// The parameters the run started with (after a new seed, learner, maze or reset).
    pub start: Params,
    /// Each change of α, γ, ε since: (episodes finished, α, γ, ε).
    pub changes: Vec<(u64, f64, f64, f64)>,
    /// `max |Q − Q*|` over the run, one point per snapshot that found a new episode finished
    /// (every episode at a slow pace, a few a second in turbo): (episodes, the error).
    pub optimal_curve: Vec<(u64, f64)>,
}

/// Where a lesson being played stands.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LessonState {
    /// The lesson's note now, if a lesson is playing.
    pub note: Option<String>,
    /// Cues of the lesson applied so far.
    pub cues_applied: usize,
    /// Where the lesson's notes stand: the note shown (from 1), of how many, and the episode
    /// of the next one (none after the last).
    pub notes: Option<(usize, usize, Option<u64>)>,
    /// The cue that last paused training (its index + 1; 0 for none).
    pub cue_paused: usize,
}

/// What the UI draws: a copy of everything it shows, made by the trainer.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The parameters now.
    pub params: Params,
    /// The seed.
    pub seed: u64,
    /// Episodes, steps, backups, the pauses made and the rate.
    pub counts: Counts,
    /// Episode at which the run's stopping rule held.
    pub converged_at: Option<u64>,
    /// What that is called: converged (a shortest path), stable, or not yet.
    pub settled: crate::metrics::Settled,
    /// Since the rule held, the greedy path differs from the one it held on (the live run
    /// learns on): from which episode, and the rates changed since.
    pub drift: Option<super::Drift>,
    /// The robot, the target, the moving obstacles and the trail.
    pub scene: Scene,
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
    /// The curves' points and marks.
    pub curves: Plotted,
    /// It pauses once at convergence.
    pub pause_at_convergence: bool,
    /// The operational stage, when it is on.
    pub operation: Option<Operation>,
    /// Real visits of each action in each cell of the slice shown.
    pub visits: Vec<[u32; 4]>,
    /// While `Q*` is shown: each cell whose best move cannot be read from it (its moves' values
    /// tie to the last bit; `qmaze solve` draws `·` there). Empty otherwise.
    pub no_move: Vec<bool>,
    /// The last update, while stepping or running slowly.
    pub step: Option<crate::live::step::StepView>,
    /// The replay on screen, if any: then the maze, values and step are the replay's.
    pub replay: Option<crate::live::replaying::ReplayInfo>,
    /// The first episode that can be replayed.
    pub replay_from: u64,
    /// The lesson being played, if one is.
    pub lesson: LessonState,
    /// Q-learning's or SARSA's table against `Q*` (a world where nothing moves, of at most
    /// [`OPTIMAL_CELLS`] cells).
    pub optimal: Option<crate::solve::Against>,
    /// What `values` are: the learned table's, `Q*`'s (and `greedy` too), or the traces.
    pub shown: super::Shown,
}

impl Snapshot {
    /// The move the maze's arrow shows in cell `i` of the slice: its best move, none before it
    /// has values (all zero) or where `Q*` cannot tell one ([`Snapshot::no_move`]).
    #[must_use]
    pub fn arrow(&self, i: usize) -> Option<usize> {
        let row = self.values.get(i)?;
        let blank = !row.iter().any(|&v| v != 0.0) || self.no_move.get(i).copied().unwrap_or(false);
        (!blank).then(|| crate::learn::qtable::best_of(row))
    }

    /// This snapshot as a planner's side of side by side: no values or visits (grey floor, no
    /// arrows: a planner keeps none) and no learning step.
    #[must_use]
    pub fn without_values(mut self) -> Self {
        self.values.fill([0.0; 4]);
        self.visits.fill([0; 4]);
        self.step = None;
        self
    }
}

/// The largest grid whose `Q*` the live screen works out (value iteration on the worker).
pub const OPTIMAL_CELLS: usize = 16_384;

impl Worker {
    /// The table against `Q*`, solving again when γ changed (a new maze drops the solution).
    fn against_optimal(&mut self) -> Option<crate::solve::Against> {
        let t = self.replay.as_ref().map_or(&self.trainer, |r| r.trainer());
        let p = t.params();
        // improved learns shaped values at γ′: not Q* at γ
        let plain = p.algorithm != crate::learn::Algorithm::Improved;
        if !plain || t.world().is_dynamic() || t.world().cells() > OPTIMAL_CELLS || self.operational.operating.is_some()
        {
            return None;
        }
        let key = p.gamma.to_bits();
        if self.q_star.solved.as_ref().is_none_or(|(k, ..)| *k != key) {
            let w = t.world();
            let solved = crate::solve::exact(w, p.gamma).ok()?;
            let no_move = (0..w.cells()).map(|c| solved.unresolved(w, c as u32)).collect();
            self.q_star.solved = Some((key, solved, no_move));
        }
        let t = self.replay.as_ref().map_or(&self.trainer, |r| r.trainer());
        self.q_star.solved.as_ref().map(|(_, s, _)| s.against(t.world(), t.q()))
    }
}

impl Worker {
    /// Adds the table's error against `Q*` now to its curve, once per episode count; thins the
    /// curve to at most [`super::HISTORY`] points.
    fn sample_error(&mut self, against: Option<crate::solve::Against>) {
        let episodes = self.trainer.counters().episodes;
        let Some(a) = against.filter(|_| episodes > 0 && self.replay.is_none()) else { return };
        if self.q_star.curve.last().is_some_and(|&(e, _)| e >= episodes) {
            return;
        }
        self.q_star.curve.push((episodes, a.max_error));
        if self.q_star.curve.len() >= super::HISTORY {
            let mut k = 0;
            self.q_star.curve.retain(|_| {
                k += 1;
                k % 2 == 1
            });
        }
    }

    /// The lesson's notes: the one shown (from 1), their number, and the next one's episode.
    fn notes(&self) -> Option<(usize, usize, Option<u64>)> {
        let noted = |c: &&crate::lesson::Cue| c.note.is_some();
        let total = self.lesson.cues.iter().filter(noted).count();
        let shown = self.lesson.cues[..self.lesson.next_cue.min(self.lesson.cues.len())].iter().filter(noted).count();
        let next = self.lesson.cues.iter().skip(self.lesson.next_cue).find(noted).map(|c| c.episode);
        (total > 0).then_some((shown, total, next))
    }

    pub fn snapshot(&mut self) -> Snapshot {
        self.refresh_agent();
        self.watch_drift();
        self.measure_rate();
        let optimal = self.against_optimal();
        self.sample_error(optimal);
        let live = &self.trainer;
        let t = self.replay.as_ref().map_or(live, |r| r.trainer());
        // a replay at its step 0 draws the episode's start, not where the episode before ended
        let at_start = self.replay.as_ref().filter(|r| r.info().pos == 0).map(|r| r.trainer().state_before_step());
        let (world, st) = match (&self.replay, &self.operational.operating) {
            (None, Some(o)) => (&o.world, o.op.state()),
            _ => (t.world(), at_start.as_ref().unwrap_or_else(|| t.state())),
        };
        // Q* in place of the learned values when asked and known (a static world: one slice)
        let star = self.q_star.solved.as_ref().filter(|_| self.shown == super::Shown::Optimal && optimal.is_some());
        let no_move = star.map_or_else(Vec::new, |(.., no_move)| no_move.clone());
        let star = star.map(|(_, s, _)| s);
        let (values, visits, shown) = self.table_shown(t, world.cells(), world.state_of(0, st.target.cell), star);
        let (mut greedy, smoothness, settled) = path_shown(t, world, star);
        // a planner drives: its plan is the path shown, not the table's
        if let Some(o) = self.operational.operating.as_ref().filter(|o| o.op.options().driver.plans()) {
            greedy = o.op.planned_path(&o.world);
        }
        let baseline = t.baseline();
        Snapshot {
            params: *t.params(),
            seed: t.seed(),
            counts: self.counts(t),
            converged_at: t.convergence().at.map(|c| c.episodes),
            settled,
            drift: if self.replay.is_some() { None } else { self.drift.clone() },
            scene: Scene {
                robot: world.pos(st.robot),
                target: world.pos(st.target.cell),
                obstacles: world.obstacle_positions(st),
                trail: self.shown_trail(),
            },
            values,
            greedy,
            baseline,
            smoothness,
            states: world.states(),
            curves: self.plotted(),
            pause_at_convergence: self.stops.at_convergence,
            visits,
            no_move,
            step: self.replay.as_ref().map_or_else(|| self.last_step.clone(), |r| r.step.clone()),
            replay: self.replay.as_ref().map(crate::live::replaying::Replaying::info),
            replay_from: self.log.first_episode(),
            lesson: self.lesson_state(),
            optimal,
            shown,
            operation: self.operational.operating.as_ref().map(operation_of),
        }
    }

    /// How far the run shown (`t`: the live one or the replay's) has come.
    fn counts(&self, t: &super::Trainer) -> Counts {
        Counts {
            episodes: t.counters().episodes,
            steps: t.counters().steps,
            backups: t.counters().backups,
            episode_steps: t.episode_steps(),
            mid_episode: t.mid_episode(),
            steps_per_sec: self.rate.2,
        }
    }

    /// The curves' points and marks.
    fn plotted(&self) -> Plotted {
        Plotted {
            history: self.curves.history.clone(),
            recent: self.curves.recent.iter().copied().collect(),
            last_episode: self.curves.last,
            start: self.run_start.params,
            changes: self.run_start.changes.clone(),
            optimal_curve: self.q_star.curve.clone(),
        }
    }

    /// Where the lesson being played stands.
    fn lesson_state(&self) -> LessonState {
        LessonState {
            note: self.lesson.note.clone(),
            cues_applied: self.lesson.next_cue,
            notes: self.notes(),
            cue_paused: self.lesson.cue_paused,
        }
    }

    /// The values the maze shows for the `cells` states from `slice` (the target's cell's
    /// slice): the traces or `star` (`Q*`) when asked for and known, else the learned table;
    /// the visits (none in a replay, whose run does not count them); and which they are.
    fn table_shown(
        &self,
        t: &super::Trainer,
        cells: usize,
        slice: usize,
        star: Option<&crate::solve::Solution>,
    ) -> (Vec<[f64; 4]>, Vec<[u32; 4]>, super::Shown) {
        let traces = match t.learner() {
            crate::learn::AnyLearner::Lambda(l) if self.shown == super::Shown::Traces => Some(l.traces().rows()),
            _ => None,
        };
        let values = traces.or(star.map(|s| s.q.rows())).unwrap_or(t.q().rows())[slice..slice + cells].to_vec();
        let visits = if self.replay.is_some() {
            Vec::new()
        } else {
            (slice..slice + cells).map(|s| t.visits(s).unwrap_or_default()).collect()
        };
        let shown = match (star, traces) {
            (Some(_), _) => super::Shown::Optimal,
            (None, Some(_)) => super::Shown::Traces,
            (None, None) => super::Shown::Learned,
        };
        (values, visits, shown)
    }

    /// The measured rate, every step the worker made (learning, operating or replaying): over a
    /// quarter second at speed; at a slow rung, long enough to hold a few steps (a quarter
    /// second holds 0 or 1 step at 1 step/s, which reads 0 or 4).
    fn measure_rate(&mut self) {
        let (at, steps, _) = self.rate;
        let dt = at.elapsed().as_secs_f64();
        let now = self.ticks;
        if self.paused {
            self.restart_rate();
        } else if dt > 2.0 || (dt > 0.25 && now.saturating_sub(steps) >= 4) {
            self.rate = (Instant::now(), now, Some(now.saturating_sub(steps) as f64 / dt));
        }
    }

    /// No rate until one has been measured from now (paused, reset, running again).
    pub(super) fn restart_rate(&mut self) {
        self.rate = (Instant::now(), self.ticks, None);
    }

    /// The robot's cells shown: the replay's, the operational run's, or this episode's.
    fn shown_trail(&self) -> Vec<Pos> {
        match (&self.replay, &self.operational.operating) {
            (Some(r), _) => r.trail.clone(),
            (None, Some(o)) => o.op.run().path.clone(),
            (None, None) => self.trail.clone(),
        }
    }
}

/// The greedy path shown (`Q*`'s when `star`, else the table's), its class, and the stopping
/// word, the learned run's at the episode its rule held, whatever the maze shows (Progress
/// names the path `Q*'s` then: [`crate::live::standing::Standing`]).
fn path_shown(
    t: &super::Trainer,
    world: &crate::world::World,
    star: Option<&crate::solve::Solution>,
) -> (Option<Vec<Pos>>, Smoothness, crate::metrics::Settled) {
    // Q*'s path is classed as what it is, a solved table's, whatever the run has come to
    let (greedy, smoothness) = if let Some(s) = star {
        let path = s.greedy_path(world);
        let class = t.class_of(true, path.as_deref());
        (path, class)
    } else {
        let path = t.greedy_path();
        let class = t.smoothness_of(path.as_deref());
        (path, class)
    };
    (greedy, smoothness, t.settled())
}

/// What the screen shows of the operational stage.
fn operation_of(o: &super::operational::Operating) -> Operation {
    Operation {
        runs: o.runs,
        reached: o.reached,
        current: o.op.run().clone(),
        last: o.last.clone(),
        finished: o.op.finished(),
        others: o.others.clone(),
        tick: o.tick,
        extra: o.op.extra_so_far(),
        extra_added: o.tick.and_then(|t| {
            let (before, after) = (o.op.moves_left(t.outcome.from as usize), o.op.moves_left(t.outcome.to as usize));
            Some((1 + i64::from(after?) - i64::from(before?)).max(0) as u64)
        }),
        target: o.world.target_moves().then(|| o.world.pos(o.op.state().target.cell)),
        driver: o.op.options().driver,
        world: o.world.maze().name.clone(),
        patience: o.op.options().patience,
        moved: o.tick.map(|t| (o.world.pos(t.outcome.from), o.world.pos(t.outcome.to))),
        moved_on: o
            .tick
            .and_then(|t| crate::live::operating::sensed_obstacle(&t.decision))
            .filter(|&c| !o.world.blocked(o.op.state(), o.world.maze().index(c) as u32)),
        random_moves: random_moves(&o.world),
    }
}

/// What is random in `world`'s moves, in the screen's words.
fn random_moves(world: &crate::world::World) -> Option<String> {
    let slip = (world.slip() > 0.0).then(|| format!("moves slip {:.0} %", 100.0 * world.slip()));
    let gusts = world.gusty().then(|| String::from("the wind gusts"));
    match (slip, gusts) {
        (Some(s), Some(g)) => Some(format!("{s} and {g}")),
        (s, g) => s.or(g),
    }
}
