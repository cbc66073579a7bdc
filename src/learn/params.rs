//! Learning parameters, their valid ranges and their defaults.

use serde::{Deserialize, Serialize};

crate::named_enum! {
    /// Which learner.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub enum Algorithm ("algorithm") {
        /// Plain Q-learning, the paper's Algorithm 1 with its eq. (3).
        #[default]
        Q = "q",
        /// Improved Q-learning after the paper's eq. (4).
        Improved = "improved",
        /// SARSA, on-policy.
        Sarsa = "sarsa",
        /// Expected SARSA: bootstraps from the ε-greedy policy's expected value of the next state.
        ExpectedSarsa = "expected-sarsa",
        /// Double Q-learning: two tables, one chooses the next move and the other values it.
        DoubleQ = "double-q",
        /// Watkins's Q(λ): Q-learning with eligibility traces, cut after an exploring move.
        QLambda = "q-lambda",
        /// SARSA(λ): SARSA with eligibility traces.
        SarsaLambda = "sarsa-lambda",
        /// Dyna-Q as Sutton and Barto define it (§8.2): Q-learning and, after each real step,
        /// `planning` updates replayed from a model of what it has seen, in random order; α and γ
        /// fixed, no shaping (improved Q-learning's memory part alone).
        DynaQ = "dyna-q",
        /// A learner of the student's own: a program qmaze talks to in JSON Lines
        /// (`--agent CMD`, [`crate::agent`]).
        Agent = "agent",
    }
}

impl Algorithm {
    /// qmaze's own learners: every one but [`Algorithm::Agent`] (a program of the student's,
    /// which needs its command).
    pub const OWN: [Self; 8] = [
        Self::Q,
        Self::Improved,
        Self::Sarsa,
        Self::ExpectedSarsa,
        Self::DoubleQ,
        Self::QLambda,
        Self::SarsaLambda,
        Self::DynaQ,
    ];

    /// The learner's name in prose and titles: `Q-learning`, `improved Q-learning`, `SARSA`.
    #[must_use]
    pub const fn title(self) -> &'static str {
        match self {
            Self::Q => "Q-learning",
            Self::Improved => "improved Q-learning",
            Self::Sarsa => "SARSA",
            Self::ExpectedSarsa => "expected SARSA",
            Self::DoubleQ => "double Q-learning",
            Self::QLambda => "Q(λ)",
            Self::SarsaLambda => "SARSA(λ)",
            Self::DynaQ => "Dyna-Q",
            Self::Agent => "your agent",
        }
    }

    /// Its short name where room is scarce: `Q`, `improved`, `SARSA`.
    #[must_use]
    pub const fn short(self) -> &'static str {
        match self {
            Self::Q => "Q",
            Self::Improved => "improved",
            Self::Sarsa => "SARSA",
            Self::ExpectedSarsa => "exp. SARSA",
            Self::DoubleQ => "double Q",
            Self::QLambda => "Q(λ)",
            Self::SarsaLambda => "SARSA(λ)",
            Self::DynaQ => "Dyna-Q",
            Self::Agent => "agent",
        }
    }

    /// Whether it learns with eligibility traces (and so reads λ).
    #[must_use]
    pub const fn traces(self) -> bool {
        matches!(self, Self::QLambda | Self::SarsaLambda)
    }
}

crate::named_enum! {
    /// The order in which improved Q-learning's memory replays what it remembers.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub enum PlanningOrder ("planning order") {
        /// Remembered pairs drawn uniformly at random (Dyna-Q).
        #[default]
        Random = "random",
        /// Prioritized sweeping: the pair with the largest |TD error| first, and the pairs leading
        /// into a state whose value changed queued after it.
        Priority = "priority",
    }
}

crate::named_enum! {
    /// The dynamic-reward part of improved Q-learning.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub enum Shaping ("shaping") {
        /// No shaping.
        Off = "off",
        /// Potential-based: `F = γ′·Φ(s′) − Φ(s)` with `Φ = −w·(Manhattan distance to the target)`;
        /// keeps the optimal policy.
        #[default]
        Potential = "potential",
        /// The paper's literal reading: a bonus on every cell within a radius of the target (can
        /// change the optimal policy).
        Radius = "radius",
    }
}

/// The parts of improved Q-learning, each switchable on its own.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Improvements {
    /// (a) dynamic reward.
    pub shaping: Shaping,
    /// Potential weight `w` (reward units per cell of distance).
    pub shaping_weight: f64,
    /// Radius of the bonus area for [`Shaping::Radius`], in cells.
    pub radius: u32,
    /// Bonus per step inside the radius.
    pub radius_bonus: f64,
    /// (b) memory: planning updates replayed from the model per real step (0 = off).
    pub planning: u32,
    /// (c) α′ and γ′: `α′ = α + (1 − α)/(1 + n(s,a))`, `γ′ = max(γ, 1 − α)`.
    pub adaptive: bool,
    /// The order of the planning backups.
    #[serde(default)]
    pub planning_order: PlanningOrder,
    /// Prioritized planning queues a pair only when its |TD error| is above this (θ).
    #[serde(default = "default_planning_threshold")]
    pub planning_threshold: f64,
}

/// Default θ of prioritized planning.
pub const DEFAULT_PLANNING_THRESHOLD: f64 = 1e-3;

const fn default_planning_threshold() -> f64 {
    DEFAULT_PLANNING_THRESHOLD
}

impl Improvements {
    /// Dyna-Q's parts: this memory's planning updates, drawn in random order, and nothing else
    /// (no shaping, α and γ fixed).
    #[must_use]
    pub const fn dyna_q(self) -> Self {
        Self { shaping: Shaping::Off, adaptive: false, planning_order: PlanningOrder::Random, ..self }
    }
}

impl Default for Improvements {
    fn default() -> Self {
        Self {
            shaping: Shaping::Potential,
            shaping_weight: 1.0,
            radius: 2,
            radius_bonus: 0.5,
            planning: 5,
            adaptive: true,
            planning_order: PlanningOrder::Random,
            planning_threshold: DEFAULT_PLANNING_THRESHOLD,
        }
    }
}

/// The exploration rate per episode: `max(min, start · decay^episode)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Epsilon {
    /// ε of the first episode.
    pub start: f64,
    /// Factor per episode (1 = fixed).
    pub decay: f64,
    /// The floor.
    pub min: f64,
}

impl Epsilon {
    /// A fixed ε.
    #[must_use]
    pub const fn fixed(e: f64) -> Self {
        Self { start: e, decay: 1.0, min: 0.0 }
    }

    /// ε of episode `k` (from 0).
    #[must_use]
    pub fn at(&self, k: u64) -> f64 {
        if self.decay >= 1.0 {
            return self.start;
        }
        let k = i32::try_from(k).unwrap_or(i32::MAX);
        (self.start * self.decay.powi(k)).max(self.min).min(self.start)
    }
}

crate::named_enum! {
    /// When the learning stage stops (`--until`).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub enum Until ("stopping rule") {
        /// The greedy path from the start is a shortest path for K episodes running.
        #[default]
        Shortest = "shortest",
        /// The greedy path reaches the target in the same number of moves for K episodes running,
        /// whatever that number (so a winding path can be the result).
        Stable = "stable",
    }
}

/// Everything a learning run is set by.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Which learner.
    pub algorithm: Algorithm,
    /// Learning rate α, in (0, 1].
    pub alpha: f64,
    /// Discount γ, in [0, 1].
    pub gamma: f64,
    /// Exploration.
    pub epsilon: Epsilon,
    /// The episode budget of the learning stage.
    pub max_episodes: u64,
    /// The step budget of the learning stage: it stops at whichever budget runs out first.
    pub max_steps: u64,
    /// Steps per episode before it is cut off; `None`: 200 × the states, at least 10 000
    /// ([`crate::train::default_step_cap`]).
    pub step_cap: Option<u64>,
    /// The parts of improved Q-learning.
    pub improved: Improvements,
    /// When learning stops.
    #[serde(default)]
    pub until: Until,
    /// Episodes running the greedy path must pass the stopping rule's check (K).
    #[serde(default = "default_stable_episodes")]
    pub stable_episodes: u32,
    /// The traces' decay λ, in [0, 1] (Q(λ) and SARSA(λ)).
    #[serde(default = "default_lambda")]
    pub lambda: f64,
    /// The agent that learns, for [`Algorithm::Agent`] (a command registered with
    /// [`crate::agent::register`]); not written to files.
    #[serde(skip)]
    pub agent: Option<crate::agent::AgentId>,
}

const fn default_lambda() -> f64 {
    DEFAULT_LAMBDA
}

/// Default λ.
pub const DEFAULT_LAMBDA: f64 = 0.5;

const fn default_stable_episodes() -> u32 {
    crate::metrics::CONVERGED_AFTER
}

/// Default α.
pub const DEFAULT_ALPHA: f64 = 0.5;
/// Default γ.
pub const DEFAULT_GAMMA: f64 = 0.99;
/// Default ε.
pub const DEFAULT_EPSILON: f64 = 0.1;
/// Default episode budget.
pub const DEFAULT_MAX_EPISODES: u64 = 20_000;
/// Default budget of environment steps over the whole learning stage.
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000_000;

impl Default for Params {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::Q,
            alpha: DEFAULT_ALPHA,
            gamma: DEFAULT_GAMMA,
            epsilon: Epsilon::fixed(DEFAULT_EPSILON),
            max_episodes: DEFAULT_MAX_EPISODES,
            max_steps: DEFAULT_MAX_STEPS,
            step_cap: None,
            improved: Improvements::default(),
            until: Until::Shortest,
            stable_episodes: crate::metrics::CONVERGED_AFTER,
            lambda: DEFAULT_LAMBDA,
            agent: None,
        }
    }
}

/// A parameter out of its range.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ParamError(pub String);

impl From<crate::names::UnknownName> for ParamError {
    fn from(e: crate::names::UnknownName) -> Self {
        Self(e.to_string())
    }
}

/// Checks that `alpha` is in (0, 1].
///
/// # Errors
/// Out of range or not a number.
pub fn check_alpha(v: f64) -> Result<f64, ParamError> {
    if v > 0.0 && v <= 1.0 {
        Ok(v)
    } else {
        Err(ParamError(format!("alpha must be in (0, 1], got {}", crate::shown::number(v))))
    }
}

/// Checks that prioritized planning's threshold θ is in [0, 1000].
///
/// # Errors
/// Out of range or not a number.
pub fn check_threshold(v: f64) -> Result<f64, ParamError> {
    if (0.0..=1000.0).contains(&v) {
        Ok(v)
    } else {
        Err(ParamError(format!("planning threshold must be in [0, 1000], got {}", crate::shown::number(v))))
    }
}

/// Checks that a rate named `name` is in [0, 1].
///
/// # Errors
/// Out of range or not a number.
pub fn check_unit(name: &str, v: f64) -> Result<f64, ParamError> {
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(ParamError(format!("{name} must be in [0, 1], got {}", crate::shown::number(v))))
    }
}

impl Params {
    /// Checks every range.
    ///
    /// # Errors
    /// The first parameter out of its range.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_alpha(self.alpha)?;
        check_unit("gamma", self.gamma)?;
        check_unit("epsilon", self.epsilon.start)?;
        check_unit("epsilon decay", self.epsilon.decay)?;
        check_unit("epsilon minimum", self.epsilon.min)?;
        check_unit("lambda", self.lambda)?;
        if self.max_episodes == 0 || self.max_steps == 0 {
            return Err(ParamError("max-episodes and max-steps must be at least 1".into()));
        }
        if self.step_cap == Some(0) {
            return Err(ParamError("the step cap must be at least 1".into()));
        }
        let w = self.improved.shaping_weight;
        if !(w.is_finite() && (0.0..=100.0).contains(&w)) {
            return Err(ParamError(format!("shaping weight must be in [0, 100], got {}", crate::shown::number(w))));
        }
        if self.improved.planning > 1000 {
            return Err(ParamError(format!("planning steps must be in [0, 1000], got {}", self.improved.planning)));
        }
        check_threshold(self.improved.planning_threshold)?;
        if !(1..=10_000).contains(&self.stable_episodes) {
            return Err(ParamError(format!("stable episodes must be in [1, 10000], got {}", self.stable_episodes)));
        }
        if self.algorithm == Algorithm::Agent && self.agent.is_none() {
            return Err(ParamError(
                "the learner agent is a program of your own: give its command with --agent CMD".into(),
            ));
        }
        Ok(())
    }

    /// The parts the learner runs with: improved's as set, Dyna-Q's ([`Improvements::dyna_q`]).
    #[must_use]
    pub const fn parts(&self) -> Improvements {
        match self.algorithm {
            Algorithm::DynaQ => self.improved.dyna_q(),
            _ => self.improved,
        }
    }

    /// Whether the learner keeps improved Q-learning's machinery (improved, Dyna-Q).
    #[must_use]
    pub const fn improves(&self) -> bool {
        matches!(self.algorithm, Algorithm::Improved | Algorithm::DynaQ)
    }

    /// The rule improved Q-learning (or Dyna-Q) uses for each part, in words.
    #[must_use]
    pub fn improved_rule(&self) -> String {
        let i = &self.parts();
        let shaping = match i.shaping {
            Shaping::Off => "off".to_owned(),
            Shaping::Potential => format!(
                "potential, F = γ′Φ(s′) − Φ(s), Φ = −w·manhattan(robot, target), w = min({}, |step| / (2(1 − γ′)(width + height)))",
                i.shaping_weight
            ),
            Shaping::Radius => format!("radius, +{} within {} cells of the target", i.radius_bonus, i.radius),
        };
        let memory = match (i.planning, i.planning_order) {
            (0, _) => "off".to_owned(),
            (n, PlanningOrder::Random) => format!("{n} planning updates per step, drawn at random"),
            (n, PlanningOrder::Priority) => format!(
                "up to {n} planning updates per step, by priority (|TD error| above θ = {}, the pairs before a changed state queued)",
                i.planning_threshold
            ),
        };
        let adaptive = if i.adaptive {
            "α′ = α + (1 − α)/(1 + n(s,a)), γ′ = max(γ, 1 − α)"
        } else {
            "off (α′ = α, γ′ = γ)"
        };
        format!("shaping: {shaping}; memory: {memory}; rates: {adaptive}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_checked_and_named() {
        assert!(check_alpha(1.0).is_ok());
        assert_eq!(check_alpha(0.0).unwrap_err().0, "alpha must be in (0, 1], got 0");
        assert!(check_alpha(f64::NAN).is_err());
        assert!(check_unit("gamma", 1.0).is_ok() && check_unit("gamma", 0.0).is_ok());
        assert_eq!(check_unit("gamma", 1.5).unwrap_err().0, "gamma must be in [0, 1], got 1.5");
        let p = Params { max_episodes: 0, ..Params::default() };
        assert!(p.validate().is_err());
        assert!(Params::default().validate().is_ok());
    }

    #[test]
    fn epsilon_decays_to_its_floor() {
        let e = Epsilon { start: 0.5, decay: 0.5, min: 0.1 };
        assert_eq!(e.at(0), 0.5);
        assert_eq!(e.at(1), 0.25);
        assert_eq!(e.at(10), 0.1);
        assert_eq!(Epsilon::fixed(0.2).at(1000), 0.2);
    }

    #[test]
    fn names_parse_back() {
        for a in Algorithm::ALL {
            assert_eq!(a.name().parse::<Algorithm>(), Ok(a));
        }
        let own: Vec<Algorithm> = Algorithm::ALL.into_iter().filter(|&a| a != Algorithm::Agent).collect();
        assert_eq!(own, Algorithm::OWN, "OWN is every learner but the agent");
        assert!("dqn".parse::<Algorithm>().is_err());
    }
}
