//! A learner of the student's own: a program qmaze starts and talks to in JSON Lines over its
//! standard input and output (`--agent CMD`), the way CS188's grid world takes a student's
//! `getAction` and `update`. qmaze is the environment, the screen and the grader.
//!
//! The protocol, one JSON object a line each way (see `lessons/homework-q-learning.md`):
//! - `{"type":"start","maze":…,"width":W,"height":H,"states":N,"actions":["up","down","left","right"],"alpha":A,"gamma":G,"epsilon":E,"seed":S}`
//!   once, answered by `{}` (or any object);
//! - `{"type":"act","state":S,"cell":[x,y],"episode":K,"step":T,"epsilon":E}` → `{"action":I}`
//!   (0–3 in the order of `actions`, or the name);
//! - `{"type":"learn","state":S,"action":I,"reward":R,"next_state":S2,"done":D,"alpha":A,"gamma":G,"epsilon":E}`
//!   (and `"next_action":I2` where it is known, for SARSA) → `{"q":[four numbers]}`, the agent's
//!   values for `state` after its update, or `{}` if it keeps no table; the answer may offer the
//!   move for `next_state` too (`"action":I`), and qmaze then asks no `act` after an update;
//! - `{"type":"values"}` → `{"q":[[four numbers] × N]}`;
//! - `{"type":"end"}`: the agent exits.
//!
//! A bad answer, a number that is not finite, an action out of range, an agent that exits or
//! does not answer within the timeout: each ends the run with an [`AgentError`] naming the line
//! received or the last lines of the agent's standard error.

pub mod grade;
pub mod learner;
mod process;
pub mod protocol;
pub mod reap;
pub mod spin;
pub mod values;

pub use learner::{AgentLearner, Checked};
pub use process::AgentProcess;

use std::sync::Mutex;
use std::time::Duration;

use crate::learn::Algorithm;

/// How long qmaze waits for an answer by default.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(5);

/// An agent to start: its command and what qmaze checks its updates against.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AgentSpec {
    /// The command line, run by `sh -c` (`python3 my_agent.py`).
    pub command: String,
    /// The longest wait for one answer.
    pub timeout: Duration,
    /// qmaze's own learner of the same kind (`q`, `sarsa`, `expected-sarsa`): the step panel
    /// sets its update beside the agent's, and for SARSA the next action is asked before the
    /// update and sent with it.
    pub check: Algorithm,
    /// When the whole run must have ended, and the limit it stands for (`qmaze
    /// grade --time-limit`): an answer is awaited until then at most, whatever the timeout;
    /// `None`, no such limit.
    pub deadline: Option<(std::time::Instant, Duration)>,
    /// The most memory each of the agent's processes may take, in bytes (`qmaze grade
    /// --agent-memory`: the shell's `ulimit -d`); `None`, no limit of qmaze's.
    pub memory: Option<u64>,
}

/// The learners an agent's updates can be checked against.
pub const CHECKS: [Algorithm; 3] = [Algorithm::Q, Algorithm::Sarsa, Algorithm::ExpectedSarsa];

/// An agent registered for runs: [`crate::learn::Params`] carry this (they are `Copy`), the
/// learner looks the command up when it starts the process.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct AgentId(std::num::NonZeroU32);

static AGENTS: Mutex<Vec<AgentSpec>> = Mutex::new(Vec::new());

/// Registers `spec` for runs (the same spec twice gets the same id).
///
/// # Panics
/// Never in practice: more than 4 294 967 295 different agents in one process.
#[must_use]
pub fn register(spec: AgentSpec) -> AgentId {
    let mut all = AGENTS.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let i = all.iter().position(|s| *s == spec).unwrap_or_else(|| {
        all.push(spec);
        all.len() - 1
    });
    AgentId(u32::try_from(i + 1).ok().and_then(std::num::NonZeroU32::new).expect("a few agents"))
}

/// The spec registered as `id`.
#[must_use]
pub fn spec(id: AgentId) -> Option<AgentSpec> {
    AGENTS.lock().unwrap_or_else(std::sync::PoisonError::into_inner).get(id.0.get() as usize - 1).cloned()
}

/// Why a run with an agent ended early: each names what was received (or the agent's last
/// words on its standard error).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AgentError {
    /// The command could not be started.
    #[error("cannot start the agent `{command}`: {reason}")]
    Spawn {
        /// The command.
        command: String,
        /// The system's reason.
        reason: String,
    },
    /// No agent command was given for a run that needs one.
    #[error("no agent to run: give its command with --agent CMD")]
    NoCommand,
    /// The agent exited (or closed its output) before answering.
    #[error("the agent exited before answering {asked}{status}{stderr}")]
    Exited {
        /// The message it was asked.
        asked: String,
        /// Its exit status, when known.
        status: String,
        /// The last lines of its standard error.
        stderr: String,
    },
    /// The run's time limit ran out while an answer was awaited: the agent was stopped.
    #[error(
        "the grade's time limit of {seconds} s (--time-limit) ran out while the agent answered {asked}: stopped{stderr}"
    )]
    OutOfTime {
        /// The message it was asked.
        asked: String,
        /// The limit.
        seconds: String,
        /// The last lines of its standard error.
        stderr: String,
    },
    /// No answer within the timeout: the agent was stopped.
    #[error("the agent did not answer {asked} within {seconds} s (--agent-timeout): stopped{stderr}")]
    Timeout {
        /// The message it was asked.
        asked: String,
        /// The timeout.
        seconds: String,
        /// The last lines of its standard error.
        stderr: String,
    },
    /// An answer that is not what was asked for.
    #[error("the agent's answer to {asked} is not {expected}: received `{line}`{stderr}")]
    BadAnswer {
        /// The message it was asked.
        asked: String,
        /// What was expected.
        expected: String,
        /// The line received (cut at 200 characters).
        line: String,
        /// The last lines of its standard error.
        stderr: String,
    },
}

impl AgentError {
    /// The process exit code of a run it ends: 2, a protocol error.
    pub const EXIT_CODE: u8 = 2;
}
