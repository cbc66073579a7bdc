//! Side by side: two workers on the same maze and seed, in lockstep on one thread. It is the
//! one mechanism of both side-by-side views:
//! - two learners (the learning stage): the same number of steps at a slow speed and the same
//!   number of episodes at turbo. Each side stops as the single view does (at its convergence,
//!   once, and at a budget, which it never passes), and a stop of either pauses both; on again,
//!   a side whose budget is spent stays where it is while the other runs on to its own. Who
//!   converged first (by episodes, steps, backups and wall time) comes from the same two runs
//!   trained headless, which learn exactly what the screen shows.
//! - the learned policy and a planner (the operational stage): two copies of the live run
//!   ([`Pair::rivals`]), tick for tick; a side whose run has finished waits at its end for the
//!   other, and the tick after both have finished starts the next run of each.

use std::sync::mpsc::Receiver;
use std::time::Instant;

use crate::learn::{Algorithm, Params, Until};
use crate::maze::Maze;
use crate::metrics::Report;
use crate::train::Trainer;

use super::pace::{Pace, turbo};
use super::trainer::{Runner, SPEEDS, Snapshot, TrainerCmd, Worker};

/// What the side-by-side view shows: both sides, and the summary once it is known.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSnapshot {
    /// Left and right.
    pub sides: [Snapshot; 2],
    /// Each side trained headless to the end: who converged first.
    pub reports: Option<[Report; 2]>,
}

/// The side-by-side view's state in the app.
#[derive(Debug, Clone, PartialEq)]
pub struct Compare {
    /// Each side's parameters.
    pub params: [Params; 2],
    /// The latest from the pair's thread.
    pub snap: Option<Box<PairSnapshot>>,
    /// The operational stage's side by side: the planner beside the learned policy (`None`:
    /// two learners).
    pub rival: Option<crate::operate::Driver>,
}

/// The two workers, owned by their thread.
pub struct Pair {
    sides: [Worker; 2],
    reports: Option<[Report; 2]>,
    /// The summary, when it is still to come (two learners).
    incoming: Option<Receiver<[Report; 2]>>,
    pace: Pace,
}

/// The other side for a comparison started from the live screen: plain against improved.
#[must_use]
pub fn counterpart(params: Params) -> Params {
    let algorithm = if params.algorithm == Algorithm::Q { Algorithm::Improved } else { Algorithm::Q };
    Params { algorithm, ..params }
}

/// Each side trained headless to the end, for the summary of who converged first; a side that
/// never finds the shortest path is trained again to the stable rule, so the summary can say
/// where it settled (SARSA's safe path beside a hazard). `None` if the maze cannot be learned on.
#[must_use]
pub fn summary(maze: &Maze, params: &[Params; 2], seed: u64) -> Option<[Report; 2]> {
    let train = |p: Params| -> Result<Report, crate::world::WorldError> {
        let r = Trainer::new(maze, p, seed)?.train();
        if r.converged || p.until == Until::Stable {
            return Ok(r);
        }
        Trainer::new(maze, Params { until: Until::Stable, ..p }, seed).map(|mut t| t.train())
    };
    Some([train(params[0]).ok()?, train(params[1]).ok()?])
}

impl Pair {
    /// Both sides on `maze` with `seed`; the [`summary`], made elsewhere (the runner trains it
    /// on a thread of its own), comes in on `summary`.
    ///
    /// # Errors
    /// The maze cannot be trained on.
    #[allow(clippy::large_stack_arrays, reason = "two workers, built once when the view opens")]
    pub fn new(
        maze: &Maze,
        params: &[Params; 2],
        seed: u64,
        summary: Receiver<[Report; 2]>,
    ) -> Result<Self, super::trainer::StartError> {
        let sides = [Worker::new(maze.clone(), params[0], seed)?, Worker::new(maze.clone(), params[1], seed)?];
        Ok(Self { sides, reports: None, incoming: Some(summary), pace: Pace::default() })
    }

    /// Two copies of a run in the operational stage, the learned policy's on the left and a
    /// planner's on the right ([`Worker`] makes them), paused.
    #[must_use]
    pub fn rivals(sides: [Worker; 2]) -> Self {
        Self { sides, reports: None, incoming: None, pace: Pace::default() }
    }

    /// Whether the sides are in the operational stage (the learned policy and a planner).
    #[must_use]
    pub fn operating(&self) -> bool {
        self.sides[0].operating()
    }

    /// One tick of two operational sides: a side whose run has finished waits for the other;
    /// once both have, the tick starts the next run of each.
    pub fn tick(&mut self) {
        let finished = self.sides.each_ref().map(Worker::run_finished);
        let all = finished.iter().all(|&f| f);
        for (side, done) in self.sides.iter_mut().zip(finished) {
            if all || !done {
                side.step();
            }
        }
    }

    /// Two operational sides to the end of the run under way (both finished: the next one).
    fn run_to_end(&mut self) {
        self.tick();
        while !self.sides.iter().all(Worker::run_finished) {
            self.tick();
        }
    }
}

#[cfg(test)]
impl Pair {
    /// Both sides, with their summary trained here first (for tests).
    ///
    /// # Errors
    /// The maze cannot be trained on.
    pub fn with_summary(maze: &Maze, params: &[Params; 2], seed: u64) -> Result<Self, super::trainer::StartError> {
        let (tx, rx) = std::sync::mpsc::channel();
        if let Some(reports) = summary(maze, params, seed) {
            let _ = tx.send(reports);
        }
        Self::new(maze, params, seed, rx)
    }
}

impl Runner for Pair {
    type Snap = PairSnapshot;

    fn apply(&mut self, cmd: TrainerCmd) {
        if matches!(cmd, TrainerCmd::SetPaused(_) | TrainerCmd::Speed(_)) {
            self.pace.restart();
        }
        if self.operating() {
            match cmd {
                TrainerCmd::Step => return self.tick(),
                TrainerCmd::Episode => return self.run_to_end(),
                // another planner on the right; both start again
                TrainerCmd::Rival(Some(rival)) => {
                    self.sides[0].apply(TrainerCmd::Driver(crate::operate::Driver::Learned));
                    return self.sides[1].apply(TrainerCmd::Driver(rival));
                }
                _ => {}
            }
        }
        for side in &mut self.sides {
            side.apply(cmd.clone());
        }
    }

    fn paused(&self) -> bool {
        self.sides.iter().all(|s| s.paused)
    }

    /// The sides still running, in lockstep ([`Pair::lockstep`]); operational sides tick for
    /// tick ([`Pair::tick`]), in turbo as many ticks as the period holds.
    fn work(&mut self, started: Instant) {
        let operating = self.operating();
        match SPEEDS[self.sides[0].speed] {
            None if operating => turbo(started, |n| {
                (0..n).for_each(|_| self.tick());
                !self.paused()
            }),
            // episode by episode: a stop of one side mid-batch leaves both at the same episode
            None => turbo(started, |n| {
                self.lockstep(n, |side| {
                    let _ = side.run_batch(1);
                })
            }),
            Some(per_sec) => {
                let mut pace = std::mem::take(&mut self.pace);
                pace.period(per_sec, started, || {
                    if operating {
                        self.tick();
                        !self.paused()
                    } else {
                        self.lockstep(1, Worker::step)
                    }
                });
                self.pace = pace;
            }
        }
    }

    /// The left side's events, and the right side's notices and pauses (the two share their
    /// commands: what both say is said once; what one side alone says, with its learner's name).
    fn take_events(&mut self) -> Vec<super::trainer::Event> {
        use super::trainer::Event;
        let [a, b] = &mut self.sides;
        let titles = [a.side_name(), b.side_name()];
        let sides = [a.take_events(), b.take_events()];
        let said = |side: usize, text: &str| sides[side].iter().any(|e| e.notice().is_some_and(|n| n.text == text));
        let mut events = Vec::new();
        for (side, mine) in sides.iter().enumerate() {
            for e in mine {
                let both = e.notice().is_some_and(|n| said(1 - side, &n.text));
                match e {
                    Event::Notice(n, p) if !both => {
                        let text = format!("{}: {}", titles[side], n.text);
                        events.push(Event::Notice(super::trainer::Notice { text, then: n.then }, *p));
                    }
                    Event::Notice(..) | Event::Paused(_) if side == 1 && both => {}
                    Event::Notice(..) | Event::Paused(_) => events.push(e.clone()),
                    other if side == 0 => events.push(other.clone()),
                    _ => {}
                }
            }
        }
        events
    }

    fn snapshot(&mut self) -> PairSnapshot {
        if self.reports.is_none() {
            self.reports = self.incoming.as_ref().and_then(|r| r.try_recv().ok());
        }
        let operating = self.operating();
        let [a, b] = &mut self.sides;
        let right = if operating { b.snapshot().without_values() } else { b.snapshot() };
        PairSnapshot { sides: [a.snapshot(), right], reports: self.reports.clone() }
    }
}

impl Pair {
    /// `n` times `each` on every side still running (learners), in lockstep; when one stops by
    /// itself (its convergence, its budget, a lesson's cue), the other pauses with it, at the
    /// same count. Whether both still run.
    pub fn lockstep(&mut self, n: u64, mut each: impl FnMut(&mut Worker)) -> bool {
        let running = self.sides.each_ref().map(|s| !s.paused);
        // a side that has stopped by itself since
        let stopped = |sides: &[Worker; 2]| (0..2).any(|i| running[i] && sides[i].paused);
        for _ in 0..n {
            for (side, on) in self.sides.iter_mut().zip(running) {
                if on {
                    each(side);
                }
            }
            if stopped(&self.sides) {
                for side in &mut self.sides {
                    side.paused = true;
                }
                return false;
            }
        }
        true
    }
}

/// Who did better on one measure: `Some(0)` the left, `Some(1)` the right, `None` a tie or
/// neither converged.
#[must_use]
pub fn first(a: Option<f64>, b: Option<f64>) -> Option<usize> {
    match (a, b) {
        (Some(x), Some(y)) if x < y => Some(0),
        (Some(x), Some(y)) if y < x => Some(1),
        (Some(_), None) => Some(0),
        (None, Some(_)) => Some(1),
        _ => None,
    }
}
