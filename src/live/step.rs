//! One update, as the step panel shows it: the state, the choice and why, the reward and its
//! parts, the backup with its numbers, and for improved Q-learning the planning backups made
//! from memory in that step. Made by the trainer from a [`StepTaken`].

use crate::learn::{AnyLearner, Update};
use crate::maze::{Move, Pos, Rewards};
use crate::train::{StepTaken, Trainer};

/// A planning backup from memory, on the maze.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanningBackup {
    /// The robot's cell of the state replayed.
    pub cell: Pos,
    /// The move replayed.
    pub action: Move,
    /// `Q(s, a)` before.
    pub old: f64,
    /// `Q(s, a)` after.
    pub new: f64,
    /// Its |TD error| when it left the queue (prioritized planning).
    pub priority: Option<f64>,
}

/// Prioritized planning's queue after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Queued {
    /// Pairs queued.
    pub len: usize,
    /// The one that leaves next: its cell, move and |TD error|.
    pub next: Option<(Pos, usize, f64)>,
}

/// Where a learner's bootstrapped value comes from, with what its update did besides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bootstrap {
    /// `max Q(s′, ·)` (Q-learning, improved).
    Max,
    /// `Q(s′, a′)`, the move taken next (SARSA).
    NextMove,
    /// The ε-greedy expectation of `Q(s′, ·)` (expected SARSA).
    Expected {
        /// ε of the policy.
        epsilon: f64,
    },
    /// One table chooses, the other values (double Q-learning).
    Double {
        /// The half updated: "A" or "B".
        half: &'static str,
        /// The other.
        other: &'static str,
        /// The mean the Q-table shows now.
        mean: f64,
    },
    /// Eligibility traces (Q(λ), SARSA(λ)).
    Traces {
        /// `max Q(s′, ·)` (Q(λ)) rather than `Q(s′, a′)`.
        greedy: bool,
        /// The TD error δ.
        delta: f64,
        /// The traces' decay γλ.
        decay: f64,
        /// Q(λ): the traces were cut (the next move explores).
        cut: bool,
    },
}

/// Improved Q-learning's own rates in an update: α′ and γ′ from the rates set and the pair's
/// visits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adapted {
    /// α as set.
    pub alpha: f64,
    /// γ as set.
    pub gamma: f64,
    /// Real visits of the pair before this one.
    pub visits: u32,
}

/// One update with every number that went into it.
#[derive(Debug, Clone, PartialEq)]
pub struct StepView {
    /// The step's number in its episode, from 1.
    pub number: u64,
    /// The robot's cell before and after.
    pub from: Pos,
    /// After.
    pub to: Pos,
    /// The target's cell in the state, when the target moves.
    pub target: Option<Pos>,
    /// The move.
    pub action: Move,
    /// Taken at random.
    pub explored: bool,
    /// Chosen by hand (driving the robot).
    pub by_hand: bool,
    /// The ε-draw, in [0, 1).
    pub draw: f64,
    /// ε.
    pub epsilon: f64,
    /// `Q(s, ·)` before.
    pub row: [f64; 4],
    /// The reward's parts that applied: name and value.
    pub parts: Vec<(&'static str, f64)>,
    /// The backup.
    pub update: Update,
    /// Where the learner's bootstrapped value comes from, and what else its update did.
    pub bootstrap: Bootstrap,
    /// Improved Q-learning's α′ and γ′, where they adapt.
    pub adapted: Option<Adapted>,
    /// The planning backups of this step.
    pub replayed: Vec<PlanningBackup>,
    /// Prioritized planning's queue after it (`None`: uniform planning, or none).
    pub queue: Option<Queued>,
    /// The step ended the episode: `true` where it ends (the target, an exit, a hazard), `false`
    /// cut off at the step cap.
    pub ended: Option<bool>,
    /// The kind of cell the robot entered (a hazard, an exit).
    pub entered: crate::maze::CellKind,
    /// The cells the wind pushed the robot up after its move (0 without wind; not worked out
    /// where moves slip).
    pub pushed: u32,
    /// An agent's update (`--agent`), beside qmaze's own from the same values: the equation
    /// is then qmaze's.
    pub agent: Option<crate::agent::Checked>,
}

/// A move (or a Q-table column's move) as an arrow.
#[must_use]
pub fn arrow(m: impl Into<Move>) -> &'static str {
    ["↑", "↓", "←", "→"][m.into().index()]
}

/// The reward's parts: the step's, and a bump's, a collision's, the goal's, a hazard's or an
/// exit's where the step had one.
fn reward_parts(
    o: &crate::world::Outcome,
    rewards: &Rewards,
    on_hazard: crate::maze::OnHazard,
) -> Vec<(&'static str, f64)> {
    let mut parts = vec![("step", rewards.step)];
    if o.bumped {
        parts.push(("bump", rewards.bump));
    }
    if o.collided {
        parts.push(("collision", rewards.collision));
    }
    if o.reached {
        parts.push(("goal", rewards.goal));
    }
    match o.entered {
        crate::maze::CellKind::Plain => {}
        crate::maze::CellKind::Hazard if on_hazard == crate::maze::OnHazard::Restart => {
            parts.push(("hazard (back to the start)", rewards.hazard));
        }
        crate::maze::CellKind::Hazard => parts.push(("hazard", rewards.hazard)),
        crate::maze::CellKind::Exit => parts.push(("exit", rewards.exit)),
    }
    parts
}

/// Improved's planning after the step: the backups it replayed, and its priority queue.
fn planning_of(trainer: &Trainer) -> (Vec<PlanningBackup>, Option<Queued>) {
    let world = trainer.world();
    let cell = |s: usize| world.pos(world.cells_of(s).0);
    match trainer.learner() {
        AnyLearner::Improved(l) => (
            l.replayed()
                .iter()
                .map(|r| PlanningBackup {
                    cell: cell(r.s),
                    action: Move::from_index(r.a),
                    old: r.old,
                    new: r.new,
                    priority: r.priority,
                })
                .collect(),
            l.queue().map(|q| Queued { len: q.len, next: q.next.map(|(s, a, p)| (cell(s), a, p)) }),
        ),
        _ => (Vec::new(), None),
    }
}

/// How many cells the wind pushed the robot up after move `m`: from where the move alone would
/// have left it to where it is (0 without wind, where moves slip, or where a hazard sent it back).
fn pushed_by_wind(world: &crate::world::World, o: &crate::world::Outcome, m: Move) -> u32 {
    let maze = world.maze();
    if !maze.windy() || world.slips() || o.entered != crate::maze::CellKind::Plain {
        return 0;
    }
    let (from, to) = (world.pos(o.from), world.pos(o.to));
    let calm = maze.moved_by(from, m, 0);
    if to.x == calm.x && to.y <= calm.y { calm.y - to.y } else { 0 }
}

impl StepView {
    /// The view of `tick`, just made by `trainer` (its episode's `number`th step).
    #[must_use]
    pub fn of(tick: &StepTaken, trainer: &Trainer, rewards: &Rewards, number: u64) -> Self {
        let world = trainer.world();
        let o = &tick.outcome;
        let parts = reward_parts(o, rewards, world.maze().on_hazard);
        let (replayed, queue) = planning_of(trainer);
        // ε of this step's episode (a step that ended it has already counted it)
        let epsilon = trainer.params().epsilon.at(trainer.counters().episodes - u64::from(tick.episode_end.is_some()));
        let bootstrap = bootstrap_of(trainer, epsilon);
        let (_, target) = world.cells_of(tick.s);
        let adapted = match trainer.learner() {
            AnyLearner::Improved(l) if l.adaptive() => {
                let p = trainer.params();
                Some(Adapted {
                    alpha: p.alpha,
                    gamma: p.gamma,
                    visits: l.visits(tick.s, tick.choice.action).saturating_sub(1),
                })
            }
            _ => None,
        };
        // an agent: its value beside qmaze's learner's, whose update the equation shows
        let agent = trainer.agent().filter(|a| a.failure().is_none()).and_then(|a| a.last_check().copied());
        let mut update = tick.update;
        if let Some(c) = agent {
            update.new = c.reference;
        }
        Self {
            agent,
            number,
            from: world.pos(o.from),
            to: world.pos(o.to),
            target: world.target_moves().then(|| world.pos(target)),
            action: Move::from_index(tick.choice.action),
            explored: tick.choice.explored,
            by_hand: tick.by_hand,
            draw: tick.choice.draw_fraction(),
            epsilon,
            row: tick.row_before,
            parts,
            update,
            bootstrap,
            adapted,
            replayed,
            queue,
            ended: tick.episode_end.map(|_| o.ended),
            entered: o.entered,
            pushed: pushed_by_wind(world, o, Move::from_index(tick.choice.action)),
        }
    }

    /// The backup as an equation with its numbers, for example
    /// `Q((3, 4), →) ← 0.52 + 0.30 × (−1.00 + 0.80 × 0.71 − 0.52) = 0.53`.
    #[must_use]
    pub fn equation(&self) -> String {
        let u = &self.update;
        let reward: f64 = self.parts.iter().map(|p| p.1).sum();
        if let Bootstrap::Traces { delta, .. } = self.bootstrap {
            return format!(
                "δ = {} + {} × {} − {} = {}; Q({}, {}) ← {} + {} × δ = {}",
                num(reward),
                num(u.gamma),
                factor(u.next_value),
                factor(u.old),
                num(delta),
                self.from,
                arrow(self.action),
                num(u.old),
                num(u.alpha),
                num(u.new)
            );
        }
        let shaping =
            if u.shaping == 0.0 { String::new() } else { format!(" {} {}", sign(u.shaping), num(u.shaping.abs())) };
        let table = if let Bootstrap::Double { half, .. } = self.bootstrap { format!("Q_{half}") } else { "Q".into() };
        format!(
            "{table}({}, {}) ← {} + {} × ({}{shaping} + {} × {} − {}) = {}",
            self.from,
            arrow(self.action),
            num(u.old),
            num(u.alpha),
            num(reward),
            num(u.gamma),
            factor(u.next_value),
            factor(u.old),
            num(u.new)
        )
    }

    /// An agent's update beside qmaze's: `agent: Q((3, 4), →) = −1.37 · Q-learning: −1.37 ✓`.
    #[must_use]
    pub fn agent_line(&self) -> Option<String> {
        let c = self.agent?;
        let (cell, a, own) = (self.from, arrow(self.action), c.learner.title());
        Some(match c.agent {
            None => format!("agent: keeps no table (it answered {{}}) · {own}: {}", num(c.reference)),
            Some(v) if c.agrees() => format!("agent: Q({cell}, {a}) = {} · {own}: {} ✓", num(v), num(c.reference)),
            Some(v) => format!(
                "agent: Q({cell}, {a}) = {} · {own}: {} ✗ (off by {})",
                num(v),
                num(c.reference),
                num(v - c.reference)
            ),
        })
    }

    /// Improved Q-learning's rates named: `α′ 1.00 = α + (1 − α)/(1 + 0 visits before), γ′ 0.70
    /// = max(γ, 1 − α), α 0.30 γ 0.50`, where they adapt.
    #[must_use]
    pub fn rates_line(&self) -> Option<String> {
        let a = self.adapted?;
        let n = a.visits;
        let visits = if n == 1 { "visit" } else { "visits" };
        Some(format!(
            "α′ {} = α + (1 − α)/(1 + {n} {visits} before), γ′ {} = max(γ, 1 − α), α {} γ {}",
            num(self.update.alpha),
            num(self.update.gamma),
            num(a.alpha),
            num(a.gamma),
        ))
    }

    /// Why this move: the ε-draw against ε, and the greedy move.
    #[must_use]
    pub fn why(&self) -> String {
        let best = crate::learn::qtable::best_of(&self.row);
        if self.by_hand {
            let (mine, q) = (arrow(self.action), num(self.row[best]));
            return if self.action.index() == best {
                format!("by hand: you chose {mine}, the greedy move (Q {q})")
            } else {
                format!("by hand: you chose {mine}; the greedy move is {} (Q {q})", arrow(best))
            };
        }
        if self.agent.is_some() {
            let q = num(self.row[best]);
            return if self.action.index() == best {
                format!("the agent chose {}, its greedy move by its values (Q {q})", arrow(self.action))
            } else {
                format!(
                    "the agent chose {}, not its greedy move {} (Q {q}): it explored",
                    arrow(self.action),
                    arrow(best)
                )
            };
        }
        if self.explored {
            format!(
                "explore: draw {:.3} < ε {:.2}, a random move {} (greedy was {})",
                self.draw,
                self.epsilon,
                arrow(self.action),
                arrow(best)
            )
        } else {
            format!(
                "exploit: draw {:.3} ≥ ε {:.2}, the greedy move {} (Q {})",
                self.draw,
                self.epsilon,
                arrow(self.action),
                num(self.row[self.action.index()])
            )
        }
    }

    /// Where the bootstrapped value came from.
    #[must_use]
    pub fn next_line(&self) -> String {
        let (to, v) = (self.to, num(self.update.next_value));
        let traced = |greedy: bool, decay: f64, cut: bool| {
            let moved = self.update.backups;
            let pairs = if moved == 1 { "pair" } else { "pairs" };
            let then = if cut {
                String::from("then cut to 0: the next move explores")
            } else {
                format!("then × γλ = {}", num(decay))
            };
            let from = if greedy { format!("max Q({to}, ·)") } else { format!("Q({to}, a′), the move taken next,") };
            format!("next: {from} = {v}; α·δ·e moved {moved} traced {pairs}, {then}")
        };
        match (self.ended, self.bootstrap) {
            (Some(true), Bootstrap::Traces { .. }) => {
                format!(
                    "{}: nothing to bootstrap (0); α·δ·e moved {} traced pairs",
                    self.end_place(),
                    self.update.backups
                )
            }
            (Some(true), _) => format!("{}: the episode ends, nothing to bootstrap (0)", self.end_place()),
            (_, Bootstrap::NextMove) => format!("next: Q({to}, a′) = {v} for the move SARSA takes next"),
            (_, Bootstrap::Expected { epsilon }) => {
                format!("next: (1 − ε)·max Q({to}, ·) + ε·mean Q({to}, ·) = {v}, ε {epsilon:.2}")
            }
            (_, Bootstrap::Double { half, other, mean }) => format!(
                "next: Q_{other}({to}, the best move of Q_{half}) = {v}; the table shows (Q_A + Q_B)/2 = {}",
                num(mean)
            ),
            (_, Bootstrap::Traces { greedy, decay, cut, .. }) => traced(greedy, decay, cut),
            (_, Bootstrap::Max) => format!("next: max Q({to}, ·) = {v}"),
        }
    }

    /// Where the episode ended: `at the target`, `in a hazard`, `at an exit`.
    #[must_use]
    pub const fn end_place(&self) -> &'static str {
        match self.entered {
            crate::maze::CellKind::Hazard => "in a hazard",
            crate::maze::CellKind::Exit => "at an exit",
            crate::maze::CellKind::Plain => "at the target",
        }
    }

    /// The move's name, for the panel.
    #[must_use]
    pub fn move_name(&self) -> &'static str {
        match self.action {
            Move::Up => "up",
            Move::Down => "down",
            Move::Left => "left",
            Move::Right => "right",
        }
    }
}

/// How `trainer`'s learner bootstrapped its last update.
fn bootstrap_of(trainer: &Trainer, epsilon: f64) -> Bootstrap {
    use crate::learn::Learner;
    match trainer.learner() {
        AnyLearner::Q(_) | AnyLearner::Improved(_) => Bootstrap::Max,
        AnyLearner::Sarsa(_) => Bootstrap::NextMove,
        AnyLearner::ExpectedSarsa(_) => Bootstrap::Expected { epsilon },
        AnyLearner::DoubleQ(l) => {
            let (half, mean) = l.last().unwrap_or((crate::learn::double_q::Half::A, 0.0));
            Bootstrap::Double { half: half.name(), other: half.other().name(), mean }
        }
        AnyLearner::Lambda(l) => {
            let (delta, cut) = l.last().unwrap_or((0.0, false));
            let greedy = l.algorithm() == crate::learn::Algorithm::QLambda;
            Bootstrap::Traces { greedy, delta, decay: trainer.params().gamma * l.lambda(), cut }
        }
        AnyLearner::Agent(l) => match l.check() {
            crate::learn::Algorithm::Sarsa => Bootstrap::NextMove,
            crate::learn::Algorithm::ExpectedSarsa => Bootstrap::Expected { epsilon },
            _ => Bootstrap::Max,
        },
    }
}

/// A number with two decimals and a real minus sign.
#[must_use]
pub fn num(v: f64) -> String {
    fixed(v, 2)
}

/// A number with `decimals` decimals and a real minus sign (none when it rounds to zero).
#[must_use]
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    s.strip_prefix('-').map_or(s.clone(), |rest| {
        if rest.chars().all(|c| c == '0' || c == '.') { rest.to_owned() } else { format!("−{rest}") }
    })
}

/// A number as a factor or subtrahend: negatives in parentheses.
fn factor(v: f64) -> String {
    let s = num(v);
    if s.starts_with('−') { format!("({s})") } else { s }
}

fn sign(v: f64) -> char {
    if v < 0.0 { '−' } else { '+' }
}
