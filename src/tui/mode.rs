//! What the screen is in: one mode at a time, each with its keymap.

use crate::live::pair::Compare;
use crate::live::sweep_grid::SweepView;

use super::app::{Confirm, Picker};
use super::editor::{Editor, Prompt};
use super::input::Input;
use super::keymap::KeyMode;

/// What the screen is in.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Mode {
    /// The live training screen.
    #[default]
    Live,
    /// The replay's episode number being typed (over the live screen).
    ReplayPrompt(Input),
    /// A replay on screen.
    Replay,
    /// The side-by-side view.
    Compare(Box<Compare>),
    /// The maze picker (over the live screen).
    Picker(Picker),
    /// The α × γ sweep view (over the live screen).
    Sweep(SweepView),
    /// The maze editor (its own questions are its prompt).
    Editor,
    /// A question before the run is thrown away (over the live screen).
    Confirm(Box<Confirm>),
    /// Driving the robot by hand on the live screen: each move a real update.
    Drive,
}

impl Mode {
    /// The keymap in force: the mode's, or that of the editor's open question.
    #[must_use]
    pub fn keys(&self, editor: Option<&Editor>) -> KeyMode {
        match self {
            Self::Live => KeyMode::Live,
            Self::ReplayPrompt(_) => KeyMode::Prompt,
            Self::Replay => KeyMode::Replay,
            // the learned policy beside a planner: the operational stage's keys
            Self::Compare(c) if c.rival.is_some() => KeyMode::Live,
            Self::Compare(_) => KeyMode::Compare,
            Self::Picker(_) => KeyMode::Picker,
            Self::Sweep(_) => KeyMode::Sweep,
            Self::Confirm(_) => KeyMode::Confirm,
            Self::Drive => KeyMode::Drive,
            Self::Editor => match editor.and_then(|e| e.prompt.as_ref()) {
                None => KeyMode::Editor,
                Some(Prompt::Size(_) | Prompt::SaveAs(_) | Prompt::Random(_)) => KeyMode::Prompt,
                Some(Prompt::Generate) => KeyMode::Generate,
                Some(_) => KeyMode::Confirm,
            },
        }
    }
}
