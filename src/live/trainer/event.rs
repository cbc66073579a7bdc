//! What happens once on the trainer, beside the snapshots: a snapshot holds the run's state and
//! may be dropped (the screen draws the latest), an event is a fact that happened once and
//! reaches the screen in the order it was made, never dropped. The screen finds out what
//! happened from events alone, never by comparing one snapshot's counters with the last.

use std::sync::Arc;

use crate::learn::Params;

use super::ExportJob;

/// What the trainer has to say, and what may follow it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Notice {
    /// What happened: a file written, a change refused, the run paused and why.
    pub text: String,
    /// What the user may do next: the screen names the key for it in the keys in force.
    pub then: Option<Then>,
}

/// What may follow a notice that paused the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Then {
    /// Running on (after convergence).
    GoOn,
    /// Starting again (after a budget is spent).
    StartAgain,
    /// Learning first (the operational stage was asked for with nothing learned).
    LearnFirst,
}

/// Why the run paused by itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pause {
    /// Its stopping rule held, or a budget was spent (a notice says which).
    Stop,
    /// A lesson's cue asked for a pause.
    Cue,
    /// An agent broke the protocol: the run is over (a notice says how).
    AgentFailed,
}

/// One thing that happened on the trainer.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// Something to tell, with the run's parameters then (a change it refused is not in force).
    Notice(Notice, Params),
    /// The run paused by itself.
    Paused(Pause),
    /// A lesson's cue set the rates (α, γ, ε).
    Rates {
        /// α.
        alpha: f64,
        /// γ.
        gamma: f64,
        /// ε.
        epsilon: f64,
    },
    /// An export asked for, for the screen to write (off its drawing thread).
    Export(Arc<ExportJob>),
    /// Side by side in the operational stage: two copies of the run, ready for a thread of
    /// their own (the screen starts it).
    SideBySide(Arc<SideBySide>),
}

/// Two copies of the run in the operational stage, the learned policy's and a planner's, as a
/// [`crate::live::pair::Pair`] for the screen to run (taken once).
pub struct SideBySide {
    /// The planner beside the learned policy.
    pub rival: crate::operate::Driver,
    pair: std::sync::Mutex<Option<Box<crate::live::pair::Pair>>>,
}

impl SideBySide {
    /// `pair`, the learned policy beside `rival`.
    #[must_use]
    pub fn new(rival: crate::operate::Driver, pair: crate::live::pair::Pair) -> Self {
        Self { rival, pair: std::sync::Mutex::new(Some(Box::new(pair))) }
    }

    /// The pair, the first time it is asked for.
    pub fn take(&self) -> Option<Box<crate::live::pair::Pair>> {
        self.pair.lock().ok()?.take()
    }
}

impl std::fmt::Debug for SideBySide {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SideBySide({:?})", self.rival)
    }
}

/// Two are the same when they set the same planner beside the learned policy.
impl PartialEq for SideBySide {
    fn eq(&self, other: &Self) -> bool {
        self.rival == other.rival
    }
}

impl Event {
    /// The notice this is, if it is one.
    #[must_use]
    pub const fn notice(&self) -> Option<&Notice> {
        match self {
            Self::Notice(n, _) => Some(n),
            _ => None,
        }
    }
}

/// The events made and not yet sent, oldest first.
#[derive(Debug, Default)]
pub struct Outbox {
    events: Vec<Event>,
}

impl Outbox {
    /// Adds one.
    pub fn push(&mut self, e: Event) {
        self.events.push(e);
    }

    /// Takes them all, oldest first (no allocation while there are none).
    pub fn take(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }
}
