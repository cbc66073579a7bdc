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
    /// The side-by-side view it was asked over (drawn behind it, and gone back to); `None`:
    /// the live screen's.
    pub over: Option<Box<crate::live::pair::Compare>>,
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
        let question = self.question(&pending, self.trained())?;
        self.mode = Mode::Confirm(Box::new(Confirm { question, pending, over: None }));
        Some(vec![])
    }

    /// Side by side, `r` or a new seed starts both runs afresh: asked first once they have
    /// trained an episode, as on the live screen. `None` when it loses nothing.
    pub(super) fn ask_first_over(&mut self, action: Action) -> Option<Vec<Effect>> {
        let Mode::Compare(c) = &self.mode else { return None };
        let episodes = c.snap.as_ref().map_or(0, |s| s.sides[0].counts.episodes);
        let question = self.question(&Pending::Action(action), episodes)?;
        let Mode::Compare(c) = std::mem::replace(&mut self.mode, Mode::Live) else { return None };
        self.mode = Mode::Confirm(Box::new(Confirm { question, pending: Pending::Action(action), over: Some(c) }));
        Some(vec![])
    }

    /// What `pending` throws away of a run of `episodes`, as a question; `None` when it loses
    /// nothing.
    fn question(&self, pending: &Pending, episodes: u64) -> Option<String> {
        if episodes == 0 {
            return None;
        }
        let what = match pending {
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
        let (whose, afresh) = if matches!(self.mode, Mode::Compare(_)) {
            ("Both Q-tables", "start afresh, and the summary with them")
        } else {
            ("The Q-table", "starts afresh")
        };
        Some(format!("{what} {whose} of {} {afresh}.", crate::live::count(episodes, "episode")))
    }

    /// An answer to the question: yes does it (and says what was reset), no keeps the run.
    pub(super) fn confirm_update(&mut self, action: Action) -> Vec<Effect> {
        let Mode::Confirm(c) = &self.mode else { return vec![] };
        let pending = c.pending.clone();
        if c.over.is_some() {
            return self.confirm_over_update(action);
        }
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

    /// An answer to a question asked over the side-by-side view: yes starts both runs afresh
    /// (a new pair, its summary trained again), no keeps them; either way back to the view.
    fn confirm_over_update(&mut self, action: Action) -> Vec<Effect> {
        let Mode::Confirm(c) = std::mem::replace(&mut self.mode, Mode::Live) else { return vec![] };
        let (Pending::Action(a), Some(mut compare)) = (c.pending.clone(), c.over.clone()) else { return vec![] };
        match action {
            Action::Yes => {
                if a == Action::NewSeed {
                    self.run.seed = self.run.seed.wrapping_add(1);
                }
                self.message = Some(match a {
                    Action::NewSeed => format!("reset: both sides start again with seed {}", self.run.seed),
                    _ => String::from("reset: both Q-tables start afresh, the summary is worked out again"),
                });
                compare.snap = None;
                let params = compare.params;
                self.mode = Mode::Compare(compare);
                vec![Effect::StopPair, Effect::StartPair(params)]
            }
            Action::No | Action::Cancel | Action::Discard => {
                self.mode = Mode::Compare(compare);
                self.message = Some(String::from("kept both runs"));
                vec![]
            }
            Action::Quit => {
                self.mode = Mode::Compare(compare);
                self.quit_asked()
            }
            _ => {
                self.mode = Mode::Confirm(c);
                vec![]
            }
        }
    }
}
