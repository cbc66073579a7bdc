//! The terminal app: the live training screen, the replay, the side-by-side view, the picker,
//! the sweep view and the maze editor. One `Mode` says what the screen is in;
//! every key and mouse event goes through that mode's keymap to an
//! [`Action`](keymap::Action), `update` changes the state and returns
//! [`Effect`]s, and the `runner` carries them out.

pub mod app;
pub(crate) mod curves;
pub mod editor;
pub mod effect;
pub(crate) mod input;
pub mod keymap;
pub(crate) mod mode;
pub mod recording;
pub(crate) mod runner;
pub(crate) mod svg;
pub(crate) mod sweep_view;
pub(crate) mod term_input;
pub(crate) mod terminal;
pub(crate) mod view;

#[cfg(test)]
mod tests;

use ratatui::crossterm::event::{Event, KeyEventKind};
use ratatui::layout::Size;

use crate::learn::Params;
use crate::maze::Maze;

use app::App;
use effect::Effect;
use keymap::KeyMode;

pub use runner::{AppError, Ended, WorkerDied, run};

/// What the app opens on.
pub struct AppStart {
    /// The maze to learn.
    pub maze: Maze,
    /// Its file, if it came from one.
    pub file: Option<std::path::PathBuf>,
    /// That file has comments.
    pub comments: bool,
    /// The editor, open first (`qmaze edit`); leaving it quits.
    pub editor: Option<Box<editor::Editor>>,
    /// Where `x` writes the curves.
    pub export: Option<std::path::PathBuf>,
    /// Open the side-by-side view of these two first.
    pub compare: Option<[Params; 2]>,
    /// A lesson to play: its title and timeline.
    pub lesson: Option<(String, Vec<crate::lesson::Cue>)>,
    /// The lesson's file (the picker offers the lesson after it).
    pub lesson_file: Option<std::path::PathBuf>,
    /// The live run pauses once when it converges (`--no-pause-at-convergence` turns it off).
    pub pause_at_convergence: bool,
    /// The operational stage runs in this world (`--operate-in`), checked to fit the maze.
    pub operate_in: Option<Maze>,
}

/// Turns one terminal event into an action through the current mode's keymap and applies it;
/// returns the effects. A key press while a help overlay is open closes it; in the
/// side-by-side view a key of the live screen's says how to get back there.
pub fn handle_event(app: &mut App, ev: &Event, size: Size) -> Vec<Effect> {
    app.screen = size;
    match ev {
        Event::Key(k) if k.kind != KeyEventKind::Release => {
            let mode = app.key_mode();
            let action = keymap::key_action(&app.keymap, mode, k);
            // any key closes a help overlay; quit (q, Ctrl-C) goes on to quit as well
            if app.close_help() && action != Some(keymap::Action::Quit) {
                return vec![];
            }
            if let Some(action) = action {
                app.update(action)
            } else {
                if mode == KeyMode::Compare && keymap::key_action(&app.keymap, KeyMode::Live, k).is_some() {
                    let back = app.keymap.of(KeyMode::Compare).main_keys(keymap::Action::Compare);
                    app.message = Some(format!("side by side: {back} closes it first"));
                }
                vec![]
            }
        }
        Event::Mouse(m) if !app.help_open() => {
            keymap::mouse_action(app.key_mode(), m).map(|a| app.update(a)).unwrap_or_default()
        }
        _ => vec![],
    }
}
