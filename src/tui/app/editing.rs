//! Into the editor and back: opening it on the maze being learned, its actions, and what it
//! asked for when it closed.

use super::{App, Stage, TrainerCmd, live};
use crate::tui::editor::{self, Exit};
use crate::tui::effect::Effect;
use crate::tui::keymap::Action;
use crate::tui::mode::Mode;

impl App {
    /// Opens the editor on the maze being learned: the one kept from before if it holds this
    /// maze (with its undo history), else a new one on the maze's file. With nothing learned
    /// yet, T in it trains at once (there is no Q-table to keep).
    pub fn open_editor(&mut self) {
        let learning = (self.trained() > 0)
            .then(|| editor::states(&self.maze).map(|s| (self.maze.width(), self.maze.height(), s)))
            .flatten();
        if self.editor.as_ref().is_none_or(|e| e.maze != self.maze) {
            let mut ed = editor::Editor::new(self.maze.clone(), self.files.maze.clone(), self.files.comments);
            ed.stamp = self.files.stamp;
            self.editor = Some(ed);
        }
        if let Some(ed) = self.editor.as_mut() {
            ed.learning = learning;
            ed.quit_app = false;
        }
        self.mode = Mode::Editor;
    }

    /// An action in the editor: its own, and a save it asks for as an effect.
    pub(super) fn editor_update(&mut self, action: Action) -> Vec<Effect> {
        let screen = self.screen;
        let Some(ed) = self.editor.as_mut() else {
            self.mode = Mode::Live;
            return vec![];
        };
        if ed.help {
            // any key closes the help
            ed.help = false;
            return vec![];
        }
        let requests = editor::keys::apply(ed, action, screen);
        self.editor_requests(requests)
    }

    /// What the editor asked for, as effects: saves and random obstacles for the runner, and
    /// what leaving asks for.
    pub(super) fn editor_requests(&mut self, requests: Vec<editor::Request>) -> Vec<Effect> {
        let mut effects = Vec::new();
        for r in requests {
            match r {
                editor::Request::Save(r) => {
                    effects.push(Effect::SaveMaze {
                        path: r.path,
                        text: r.text,
                        overwrite: r.overwrite,
                        stamp: r.stamp,
                    });
                }
                editor::Request::Generate(r) => effects.push(Effect::GenerateMaze(r)),
                editor::Request::Exit(exit) => effects.extend(self.editor_exit(exit)),
            }
        }
        effects
    }

    /// The editor has closed: back to the live screen, out of the app, or training on the
    /// edited maze.
    fn editor_exit(&mut self, exit: Exit) -> Vec<Effect> {
        let Some(ed) = self.editor.as_mut() else { return vec![] };
        self.mode = Mode::Live;
        match exit {
            Exit::Close => {
                self.quit = ed.alone || ed.quit_app;
                self.editor = None;
                vec![]
            }
            Exit::Train { maze, keep_q } => {
                // from now on leaving the editor goes back to training, even if `qmaze edit` opened it
                ed.alone = false;
                if !ed.dirty() {
                    self.files.maze.clone_from(&ed.path);
                    self.files.comments = false;
                    self.files.stamp = ed.stamp;
                }
                self.view.cursor = maze.start;
                self.maze = (*maze).clone();
                self.run.stage = Stage::Learning;
                self.snap = None;
                live([TrainerCmd::Maze { maze, keep_q }])
            }
        }
    }
}
