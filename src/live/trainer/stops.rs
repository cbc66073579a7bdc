//! When the live run pauses by itself, so a teacher can rely on it: once when it converges
//! (if asked, as by default), and when a budget (`--max-episodes`, `--max-steps`) is spent;
//! each time it says why on the message line.

use super::Worker;

/// The live run's own stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stops {
    /// Pause once when the run converges.
    pub at_convergence: bool,
    /// Any stops at all: off for the side-by-side pair, whose sides run on in lockstep.
    pub on: bool,
    /// The convergence pause of this run has been made.
    converged_seen: bool,
}

impl Default for Stops {
    fn default() -> Self {
        Self { at_convergence: true, on: true, converged_seen: false }
    }
}

impl Stops {
    /// A new run: its convergence is still to come.
    pub fn new_run(&mut self) {
        self.converged_seen = false;
    }

    /// Whether a run that has `converged` should stop for it now.
    #[must_use]
    pub const fn stops_for(&self, converged: bool) -> bool {
        self.on && self.at_convergence && converged && !self.converged_seen
    }
}

impl Worker {
    /// The budget that is spent, if one is: what to say.
    pub(super) fn budget_spent(&self) -> Option<String> {
        if !self.stops.on || self.operational.operating.is_some() {
            return None;
        }
        let (p, c) = (self.trainer.params(), self.trainer.counters());
        let n = crate::live::grouped;
        if c.episodes >= p.max_episodes {
            return Some(format!("the episode budget is spent: {} episodes (--max-episodes)", n(p.max_episodes)));
        }
        (c.steps >= p.max_steps && !self.trainer.mid_episode())
            .then(|| format!("the step budget is spent: {} steps (--max-steps)", n(p.max_steps)))
    }

    /// After an episode has ended: pauses, and says why, at convergence (once) or a budget.
    /// Whether it paused.
    pub(super) fn stop_if_due(&mut self) -> bool {
        let converged = self.trainer.convergence().at.map(|a| a.episodes);
        let why = match converged {
            Some(at) if self.stops.stops_for(true) => {
                self.stops.converged_seen = true;
                let settled = self.trainer.settled();
                Some((
                    format!("{} at episode {}: {}", settled.word(), crate::live::grouped(at), settled.meaning()),
                    super::Then::GoOn,
                ))
            }
            _ => self.budget_spent().map(|spent| (spent, super::Then::StartAgain)),
        };
        self.pause_saying(why)
    }

    /// Refuses to run on past a spent budget: says so and stays paused. Whether it refused.
    pub(super) fn refuse_past_budget(&mut self) -> bool {
        let why = self.budget_spent().map(|spent| (spent, super::Then::StartAgain));
        self.pause_saying(why)
    }

    /// Pauses by itself and says why, if there is a why. Whether it paused.
    fn pause_saying(&mut self, why: Option<(String, super::Then)>) -> bool {
        let Some((why, then)) = why else { return false };
        self.paused = true;
        self.say(why, Some(then));
        self.events.push(super::Event::Paused(super::Pause::Stop));
        true
    }
}
