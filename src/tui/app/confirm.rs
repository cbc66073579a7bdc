//! No silent loss: the keys that throw the Q-table away (reset, a new seed, another learner or
//! combination of parts, another maze) ask first once the run has trained an episode, and the
//! message line then says what was reset.

use super::App;
use crate::tui::effect::Effect;
use crate::tui::keymap::Action;
use crate::tui::mode::Mode;

/// What waits for a yes.
#[derive(Debug, Clone, PartialEq)]
pub enum Pending {
    /// A live-screen action that starts the run afresh.
    Action(Action),
    /// Another maze or a lesson to open (from the picker).
    Open(super::picker::Open),
}

/// A question before the run is thrown away.
#[derive(Debug, Clone, PartialEq)]
pub struct Confirm {
    /// What is asked.
    pub question: String,
    /// What a yes does.
    pub pending: Pending,
}

impl App {
    /// Episodes the run has trained (what a reset would lose).
    pub(super) fn trained(&self) -> u64 {
        if self.run.stage == crate::live::trainer::Stage::Operational {
            return self.snap.as_ref().map_or(0, |s| s.counts.episodes.max(1));
        }
        self.snap.as_ref().map_or(0, |s| s.counts.episodes)
    }

    /// What `pending` throws away, as a question; `None` when it loses nothing (no episode
    /// trained yet, or an action that changes nothing).
    pub(super) fn ask_first(&mut self, pending: Pending) -> Option<Vec<Effect>> {
        let episodes = self.trained();
        if episodes == 0 {
            return None;
        }
        let what = match &pending {
            Pending::Action(Action::ResetQ) => String::from("Reset the Q-table?"),
            Pending::Action(Action::NewSeed) => format!("Start again with seed {}?", self.run.seed.wrapping_add(1)),
            Pending::Action(Action::CycleParts) if self.run.params.algorithm != crate::learn::Algorithm::Improved => {
                // p on another learner switches to improved: the question says so
                format!("Switch from {} to improved Q-learning, all its parts on?", self.run.params.algorithm.title())
            }
            Pending::Action(Action::CycleParts) => String::from("Switch improved Q-learning's parts?"),
            Pending::Action(a) if a.algorithm().is_some() => {
                let algorithm = a.algorithm()?;
                if algorithm == self.run.params.algorithm {
                    return None;
                }
                format!("Switch to {}?", algorithm.title())
            }
            Pending::Open(open) => format!("Open {}?", open.name()),
            Pending::Action(_) => return None,
        };
        let question = format!("{what} The Q-table of {} starts afresh.", crate::live::count(episodes, "episode"));
        self.mode = Mode::Confirm(Box::new(Confirm { question, pending }));
        Some(vec![])
    }

    /// An answer to the question: yes does it (and says what was reset), no keeps the run.
    pub(super) fn confirm_update(&mut self, action: Action) -> Vec<Effect> {
        let Mode::Confirm(c) = &self.mode else { return vec![] };
        let pending = c.pending.clone();
        match action {
            Action::Yes => {
                self.mode = Mode::Live;
                let effects = match &pending {
                    Pending::Action(a) => super::live(self.run_action(*a)),
                    Pending::Open(open) => vec![open.effect()],
                };
                self.message = Some(match pending {
                    Pending::Action(Action::ResetQ) => String::from("reset: the Q-table starts afresh"),
                    Pending::Action(Action::NewSeed) => format!("reset: a new seed, {}", self.run.seed),
                    Pending::Action(Action::CycleParts) => String::from("reset: improved Q-learning's parts changed"),
                    Pending::Open(open) => format!("reset: learning starts on {}", open.name()),
                    Pending::Action(_) => format!("reset: {} starts afresh", self.run.params.algorithm.title()),
                });
                effects
            }
            Action::No | Action::Cancel | Action::Discard => {
                self.mode = Mode::Live;
                self.message = Some(String::from("kept the run"));
                vec![]
            }
            Action::Quit => {
                self.mode = Mode::Live;
                self.quit_asked()
            }
            _ => vec![],
        }
    }
}
