//! The learners, behind one trait, over one dense Q-table.
//!
//! A learner chooses the robot's move ([`Learner::act`]) and learns from the transition that
//! followed ([`Learner::learn`]). The episode loop that calls them is in [`crate::train`].

pub mod double_q;
pub mod expected_sarsa;
pub mod improved;
pub mod lambda;
pub mod params;
pub mod q_learning;
pub mod qtable;
pub mod sarsa;

use rand::Rng;

pub use double_q::DoubleQ;
pub use expected_sarsa::ExpectedSarsa;
pub use improved::Improved;
pub use lambda::Lambda;
pub use params::{Algorithm, Epsilon, Improvements, ParamError, Params, PlanningOrder, Shaping, Until};
pub use q_learning::QLearning;
pub use qtable::QTable;
pub use sarsa::Sarsa;

use crate::world::World;

/// ε-greedy exploration with ε fixed for the episode. One random draw decides both whether to
/// explore and, if so, which move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Explore {
    epsilon: f64,
    threshold: u64,
    /// Equal best moves are drawn at random (else the first is taken).
    random_ties: bool,
}

impl Explore {
    /// Explore with probability `epsilon`.
    #[must_use]
    pub fn new(epsilon: f64) -> Self {
        let e = epsilon.clamp(0.0, 1.0);
        // u64::MAX as f64 rounds to 2^64; the cast saturates, which is what ε = 1 needs
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss, clippy::cast_precision_loss)]
        let threshold = (e * u64::MAX as f64) as u64;
        Self { epsilon: e, threshold, random_ties: false }
    }

    /// The same, with equal best moves drawn at random when `on`: where a step costs nothing, a
    /// fresh state's moves are all 0 and taking the first of them sends the robot up and down
    /// between two cells forever (measured: the sparse reading never reached the target in
    /// 3 000 episodes); with a step cost a tried move falls below the untried ones, so the
    /// first of equals is enough and keeps every earlier run as it was.
    #[must_use]
    pub const fn with_random_ties(mut self, on: bool) -> Self {
        self.random_ties = on;
        self
    }

    /// ε.
    #[must_use]
    pub const fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Whether equal best moves are drawn at random.
    #[must_use]
    pub const fn random_ties(&self) -> bool {
        self.random_ties
    }

    /// The ε-greedy move in state `s`.
    #[inline(always)]
    pub fn choose<R: Rng + ?Sized>(&self, q: &QTable, s: usize, rng: &mut R) -> Choice {
        let draw = rng.next_u64();
        if draw < self.threshold {
            Choice { action: (draw & 3) as usize, explored: true, draw }
        } else if self.random_ties {
            Choice { action: q.best_drawn(s, draw), explored: false, draw }
        } else {
            Choice { action: q.best(s), explored: false, draw }
        }
    }
}

/// A move chosen by the behaviour policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Choice {
    /// The move, 0 up, 1 down, 2 left, 3 right.
    pub action: usize,
    /// Taken at random (explore) rather than greedily (exploit).
    pub explored: bool,
    /// The random draw that decided it: it explores when `draw / 2⁶⁴ < ε`.
    pub draw: u64,
}

impl Choice {
    /// The draw as a number in [0, 1), to compare with ε.
    #[must_use]
    #[allow(clippy::cast_precision_loss)]
    pub fn draw_fraction(&self) -> f64 {
        self.draw as f64 / 18_446_744_073_709_551_616.0
    }
}

/// What the learner sees of the world while it learns.
#[derive(Debug, Clone, Copy)]
pub struct Ctx<'a> {
    /// The world (for geometry: shaping needs distances).
    pub world: &'a World,
    /// α now.
    pub alpha: f64,
    /// γ now.
    pub gamma: f64,
    /// ε now.
    pub explore: Explore,
}

/// One real step: `(s, a) → r, s′`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// State before.
    pub s: usize,
    /// Move taken.
    pub a: usize,
    /// Reward from the world.
    pub reward: f64,
    /// State after.
    pub s2: usize,
    /// The episode ended at the target: no bootstrap from `s2`.
    pub done: bool,
}

/// One backup of `Q(s, a)`, with the numbers that went into it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Update {
    /// `Q(s, a)` before.
    pub old: f64,
    /// `Q(s, a)` after.
    pub new: f64,
    /// The value bootstrapped from `s′` (`max Q(s′,·)`, or `Q(s′, a′)` for SARSA; 0 at the end).
    pub next_value: f64,
    /// The rate used (α or α′).
    pub alpha: f64,
    /// The discount used (γ or γ′).
    pub gamma: f64,
    /// The shaping added to the reward.
    pub shaping: f64,
    /// Backups made in this step, planning included.
    pub backups: u32,
}

/// The temporal-difference backup every learner shares:
/// `Q(s,a) ← Q(s,a) + α (r + γ·next − Q(s,a))`.
#[inline(always)]
pub fn backup(q: &mut QTable, s: usize, a: usize, reward: f64, next_value: f64, alpha: f64, gamma: f64) -> Update {
    let old = q.get(s, a);
    let new = old + alpha * (reward + gamma * next_value - old);
    q.set(s, a, new);
    Update { old, new, next_value, alpha, gamma, shaping: 0.0, backups: 1 }
}

/// A learner: a behaviour policy and an update rule.
pub trait Learner {
    /// Which algorithm this is.
    fn algorithm(&self) -> Algorithm;

    /// Called before the first step of every episode.
    fn begin_episode(&mut self) {}

    /// The move to take in state `s`.
    fn act<R: Rng + ?Sized>(&mut self, q: &QTable, s: usize, ctx: &Ctx<'_>, rng: &mut R) -> Choice {
        ctx.explore.choose(q, s, rng)
    }

    /// Learns from one real step.
    fn learn<R: Rng + ?Sized>(&mut self, q: &mut QTable, t: &Transition, ctx: &Ctx<'_>, rng: &mut R) -> Update;

    /// Forgets everything learned besides the Q-table (visit counts, memory).
    fn forget(&mut self) {}

    /// It can learn no more (an agent that broke the protocol): the run ends.
    fn failed(&self) -> bool {
        false
    }
}

/// Any of the learners, chosen at run time.
#[derive(Debug, Clone)]
pub enum AnyLearner {
    /// Q-learning.
    Q(QLearning),
    /// Improved Q-learning.
    Improved(Box<Improved>),
    /// SARSA.
    Sarsa(Sarsa),
    /// Expected SARSA.
    ExpectedSarsa(ExpectedSarsa),
    /// Double Q-learning.
    DoubleQ(Box<DoubleQ>),
    /// Q(λ) or SARSA(λ).
    Lambda(Box<Lambda>),
    /// A program of the student's own.
    Agent(Box<crate::agent::AgentLearner>),
}

impl AnyLearner {
    /// Bytes the learner `params` names takes beside the Q-table for `states` states, and what
    /// for (0 for the learners that keep nothing per state).
    #[must_use]
    pub fn bytes(params: &Params, states: usize) -> (&'static str, u64) {
        match params.algorithm {
            Algorithm::Q | Algorithm::Sarsa | Algorithm::ExpectedSarsa | Algorithm::Agent => ("", 0),
            Algorithm::Improved => ("improved's counts, model and queue", Improved::bytes(params.improved, states)),
            Algorithm::DynaQ => ("Dyna-Q's counts and model", Improved::bytes(params.parts(), states)),
            Algorithm::DoubleQ => {
                ("double Q's two tables", 2 * crate::budget::per_state(states, QTable::BYTES_PER_STATE))
            }
            Algorithm::QLambda | Algorithm::SarsaLambda => ("the eligibility traces", lambda::Traces::bytes(states)),
        }
    }

    /// The learner `params` names, for `world`'s Q-table (an agent is told `seed`), all its
    /// memory reserved first.
    ///
    /// # Errors
    /// The machine cannot give the memory its tables, traces or model take.
    pub fn new(params: &Params, world: &World, seed: u64) -> Result<Self, crate::budget::NoMemory> {
        Ok(match params.algorithm {
            Algorithm::Agent => {
                let spec = params.agent.and_then(crate::agent::spec);
                Self::Agent(Box::new(crate::agent::AgentLearner::new(spec, params, world, seed)))
            }
            Algorithm::Q => Self::Q(QLearning),
            Algorithm::Improved => Self::Improved(Box::new(Improved::new(params.improved, world)?)),
            Algorithm::DynaQ => Self::Improved(Box::new(Improved::dyna_q(params.improved, world)?)),
            Algorithm::Sarsa => Self::Sarsa(Sarsa::default()),
            Algorithm::ExpectedSarsa => Self::ExpectedSarsa(ExpectedSarsa),
            Algorithm::DoubleQ => Self::DoubleQ(Box::new(DoubleQ::new(world.states())?)),
            Algorithm::QLambda | Algorithm::SarsaLambda => {
                Self::Lambda(Box::new(Lambda::new(params.algorithm, params.lambda, world.states())?))
            }
        })
    }
}

/// Calls `$body` with `$l` bound to the concrete learner inside an [`AnyLearner`], so that the
/// step loop is compiled once per learner with no dispatch inside it.
#[macro_export]
macro_rules! with_learner {
    ($any:expr, $l:ident => $body:expr) => {
        match $any {
            $crate::learn::AnyLearner::Q($l) => $body,
            $crate::learn::AnyLearner::Improved($l) => {
                let $l = &mut **$l;
                $body
            }
            $crate::learn::AnyLearner::Sarsa($l) => $body,
            $crate::learn::AnyLearner::ExpectedSarsa($l) => $body,
            $crate::learn::AnyLearner::DoubleQ($l) => {
                let $l = &mut **$l;
                $body
            }
            $crate::learn::AnyLearner::Lambda($l) => {
                let $l = &mut **$l;
                $body
            }
            $crate::learn::AnyLearner::Agent($l) => {
                let $l = &mut **$l;
                $body
            }
        }
    };
}
