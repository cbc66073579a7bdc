//! The agent as a [`Learner`]: qmaze's step loop asks it for each move and tells it each step;
//! its values for the state updated are copied into qmaze's own table (the heatmap, the arrows,
//! the greedy path and convergence read that), and each update is set beside what qmaze's own
//! learner of the same kind computes from the same values.

use rand::Rng;

use super::protocol::{self, Learn, Start};
use super::{AgentError, AgentProcess, AgentSpec};
use crate::learn::{Algorithm, Choice, Ctx, Learner, QTable, Transition, Update};
use crate::world::World;

/// One update of the agent's, and qmaze's own from the same values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checked {
    /// The state updated.
    pub state: usize,
    /// The action updated.
    pub action: usize,
    /// The agent's new `Q(s, a)`; `None` when it keeps no table (it answered `{}`).
    pub agent: Option<f64>,
    /// qmaze's learner's new `Q(s, a)` from the agent's values before the update.
    pub reference: f64,
    /// Which learner that is.
    pub learner: Algorithm,
}

impl Checked {
    /// The two agree to within 1e-6 (the grader's tolerance).
    #[must_use]
    pub fn agrees(&self) -> bool {
        self.agent.is_some_and(|a| (a - self.reference).abs() <= 1e-6)
    }
}

/// The learner behind `--agent CMD`. Cloned, it is a fresh agent that has seen nothing: its
/// process starts at its first question (a replay starts one and tells it the run again).
pub struct AgentLearner {
    spec: Option<AgentSpec>,
    start: Start,
    process: Option<AgentProcess>,
    failure: Option<AgentError>,
    episode: u64,
    step: u64,
    /// The next move, asked with the update (state, action): SARSA's before it, the others'
    /// right after it in the same write.
    ahead: Option<(usize, usize)>,
    last: Option<Checked>,
    line: String,
    next_line: String,
    /// Its `learn` answers carry the next move: no `act` is asked after an update.
    offers: bool,
}

impl std::fmt::Debug for AgentLearner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AgentLearner").field("spec", &self.spec).field("failure", &self.failure).finish_non_exhaustive()
    }
}

impl Clone for AgentLearner {
    fn clone(&self) -> Self {
        Self::fresh(self.spec.clone(), self.start.clone())
    }
}

impl AgentLearner {
    fn fresh(spec: Option<AgentSpec>, start: Start) -> Self {
        Self {
            spec,
            start,
            process: None,
            failure: None,
            episode: 0,
            step: 0,
            ahead: None,
            last: None,
            line: String::with_capacity(160),
            next_line: String::with_capacity(160),
            offers: false,
        }
    }

    /// The agent `spec` (none: every question fails, naming `--agent`) on `world`, told the
    /// run's rates and `seed` when it starts.
    #[must_use]
    pub fn new(spec: Option<AgentSpec>, params: &crate::learn::Params, world: &World, seed: u64) -> Self {
        let maze = world.maze();
        let start = Start {
            maze: maze.name.clone(),
            width: maze.width(),
            height: maze.height(),
            states: world.states(),
            alpha: params.alpha,
            gamma: params.gamma,
            epsilon: params.epsilon.start,
            seed,
        };
        Self::fresh(spec, start)
    }

    /// Why the run ended early, if it did: the first protocol error (the agent is not asked
    /// again after it).
    #[must_use]
    pub const fn failure(&self) -> Option<&AgentError> {
        self.failure.as_ref()
    }

    /// The last update, beside qmaze's own.
    #[must_use]
    pub const fn last_check(&self) -> Option<&Checked> {
        self.last.as_ref()
    }

    /// What it is checked against.
    #[must_use]
    pub fn check(&self) -> Algorithm {
        self.spec.as_ref().map_or(Algorithm::Q, |s| s.check)
    }

    /// The running process, started (and told `start`) at the first question.
    fn process(&mut self) -> Result<&mut AgentProcess, AgentError> {
        if self.process.is_none() {
            let spec = self.spec.as_ref().ok_or(AgentError::NoCommand)?;
            let mut p = AgentProcess::spawn(spec)?.until(spec.deadline);
            let line = self.start.line();
            p.ask(&line, protocol::LINE_LIMIT_SMALL)?;
            self.process = Some(p);
        }
        self.process.as_mut().ok_or(AgentError::NoCommand)
    }

    /// Asks `msg` (in `self.line`) and reads the answer with `read`.
    fn ask<T>(&mut self, limit: u64, read: impl Fn(&str) -> Result<T, protocol::Refused>) -> Result<T, AgentError> {
        let msg = std::mem::take(&mut self.line);
        let result = self.process().and_then(|p| {
            let answer = p.ask(&msg, limit)?;
            read(answer).map_err(|r| p.refused(r.0))
        });
        self.line = msg;
        result
    }

    fn fail(&mut self, e: AgentError) {
        if self.failure.is_none() {
            self.failure = Some(e);
        }
        // a failed agent is asked nothing more: its process goes
        self.process = None;
    }

    /// The agent's move in state `s` (`step` of the episode).
    fn ask_action(&mut self, s: usize, world: &World, step: u64, epsilon: f64) -> Result<usize, AgentError> {
        act_line(&mut self.line, world, s, self.episode, step, epsilon);
        self.ask(protocol::LINE_LIMIT_SMALL, protocol::action)
    }

    /// Sends `l` and, with `then_act`, the `act` of the next step; the agent's row, and its
    /// next move (asked, or offered with the answer: then no `act` is asked from now on).
    fn learn_and_act(
        &mut self,
        l: &Learn,
        then_act: bool,
        ctx: &Ctx<'_>,
    ) -> Result<(Option<[f64; 4]>, Option<usize>), AgentError> {
        protocol::learn(&mut self.line, l);
        if then_act {
            act_line(&mut self.next_line, ctx.world, l.next_state, self.episode, self.step + 1, ctx.explore.epsilon());
        }
        let (learn, act) = (std::mem::take(&mut self.line), std::mem::take(&mut self.next_line));
        let result = self.process().and_then(|p| {
            p.send(&learn);
            if then_act {
                p.send(&act);
            }
            let (row, offered) = protocol::row(p.answer(protocol::LINE_LIMIT_SMALL)?).map_err(|r| p.refused(r.0))?;
            if !then_act {
                return Ok((row, offered.filter(|_| !l.done && l.next_action.is_none()), offered.is_some()));
            }
            // asked anyway (the agent had not offered a move yet): its answer to act counts
            let a2 = protocol::action(p.answer(protocol::LINE_LIMIT_SMALL)?).map_err(|r| p.refused(r.0))?;
            Ok((row, Some(a2), offered.is_some()))
        });
        (self.line, self.next_line) = (learn, act);
        let (row, a2, offered) = result?;
        self.offers |= offered;
        Ok((row, a2))
    }

    /// The agent's whole table, copied into `q` (kept as it is where the agent keeps none).
    ///
    /// # Errors
    /// A protocol error (the run is then over).
    pub fn refresh(&mut self, q: &mut QTable) -> Result<(), AgentError> {
        if let Some(e) = &self.failure {
            return Err(e.clone());
        }
        let states = q.states();
        let limit = protocol::LINE_LIMIT_SMALL.max(states as u64 * 128);
        // read as it comes, each row into `q`: no line of it is kept (a row refused ends the run)
        let read = self.process().and_then(|p| {
            p.send(protocol::VALUES);
            p.answer_table(limit, states, |s, row| {
                for (a, &v) in row.iter().enumerate() {
                    q.set(s, a, v);
                }
            })
        });
        match read {
            Ok(_) => Ok(()),
            Err(e) => {
                self.fail(e.clone());
                Err(e)
            }
        }
    }
}

/// The `act` line for state `s` into `out`: its robot's cell from `world`.
fn act_line(out: &mut String, world: &World, s: usize, episode: u64, step: u64, epsilon: f64) {
    let p = world.pos(world.cells_of(s).0);
    protocol::act(out, s, (p.x, p.y), episode, step, epsilon);
}

/// The value qmaze's `learner` bootstraps from in `s2`, from the table `q`: SARSA's next move's
/// (`a2`, where it is known), expected SARSA's ε-greedy mean, Q-learning's max. The end of a run
/// bootstraps nothing: the caller's test.
pub(super) fn bootstrap(learner: Algorithm, q: &QTable, s2: usize, a2: Option<usize>, epsilon: f64) -> f64 {
    match (learner, a2) {
        (Algorithm::Sarsa, Some(a2)) => q.get(s2, a2),
        (Algorithm::ExpectedSarsa, _) => crate::learn::expected_sarsa::expected_value(q.row(s2), q.max(s2), epsilon),
        _ => q.max(s2),
    }
}

impl Learner for AgentLearner {
    fn algorithm(&self) -> Algorithm {
        Algorithm::Agent
    }

    fn begin_episode(&mut self) {
        self.episode += 1;
        self.step = 0;
        self.ahead = None;
    }

    fn act<R: Rng + ?Sized>(&mut self, q: &QTable, s: usize, ctx: &Ctx<'_>, _rng: &mut R) -> Choice {
        self.step += 1;
        if self.failure.is_some() {
            return Choice { action: 0, explored: false, draw: 0 };
        }
        let asked = match self.ahead.take() {
            Some((s0, a)) if s0 == s => Ok(a),
            _ => self.ask_action(s, ctx.world, self.step, ctx.explore.epsilon()),
        };
        match asked {
            // explored: not its own greedy move (as far as its values tell)
            Ok(a) => Choice { action: a, explored: q.get(s, a) < q.max(s), draw: 0 },
            Err(e) => {
                self.fail(e);
                Choice { action: 0, explored: false, draw: 0 }
            }
        }
    }

    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, _rng: &mut R) -> Update {
        let old = q.get(t.s, t.a);
        let unchanged =
            Update { old, new: old, next_value: 0.0, alpha: ctx.alpha, gamma: ctx.gamma, shaping: 0.0, backups: 0 };
        if self.failure.is_some() {
            return unchanged;
        }
        let learner = self.check();
        // SARSA learns from the move it takes next: asked first, sent with the step
        let next_action = if learner == Algorithm::Sarsa && !t.done {
            match self.ask_action(t.s2, ctx.world, self.step + 1, ctx.explore.epsilon()) {
                Ok(a2) => {
                    self.ahead = Some((t.s2, a2));
                    Some(a2)
                }
                Err(e) => {
                    self.fail(e);
                    return unchanged;
                }
            }
        } else {
            None
        };
        let next = if t.done { 0.0 } else { bootstrap(learner, q, t.s2, next_action, ctx.explore.epsilon()) };
        let reference = old + ctx.alpha * (t.reward + ctx.gamma * next - old);
        let l = Learn {
            state: t.s,
            action: t.a,
            reward: t.reward,
            next_state: t.s2,
            done: t.done,
            next_action,
            alpha: ctx.alpha,
            gamma: ctx.gamma,
            epsilon: ctx.explore.epsilon(),
        };
        // the next move asked in the same write, after the update (CS188's order): one wake-up
        // of the agent a step (a move asked where the episode is then cut goes unused)
        let then_act = next_action.is_none() && !t.done && !self.offers;
        let row = match self.learn_and_act(&l, then_act, ctx) {
            Ok((row, a2)) => {
                if let Some(a2) = a2 {
                    self.ahead = Some((t.s2, a2));
                }
                row
            }
            Err(e) => {
                self.fail(e);
                return unchanged;
            }
        };
        if let Some(row) = row {
            for (a, &v) in row.iter().enumerate() {
                q.set(t.s, a, v);
            }
        }
        self.last = Some(Checked { state: t.s, action: t.a, agent: row.map(|r| r[t.a]), reference, learner });
        let new = q.get(t.s, t.a);
        Update { old, new, next_value: next, alpha: ctx.alpha, gamma: ctx.gamma, shaping: 0.0, backups: 1 }
    }

    fn failed(&self) -> bool {
        self.failure.is_some()
    }
}
