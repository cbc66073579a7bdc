//! The sweep view's actions: move the selection, load the selected cell's α and γ, close; and
//! its cells as they finish.

use super::App;
use crate::tui::effect::Effect;
use crate::tui::keymap::Action;
use crate::tui::mode::Mode;

impl App {
    /// An action while the sweep view is open: move, load the cell's α and γ, or close.
    pub(super) fn sweep_update(&mut self, action: Action) -> Vec<Effect> {
        let Mode::Sweep(view) = &mut self.mode else { return vec![] };
        match action {
            Action::CursorUp => view.select(-1, 0),
            Action::CursorDown => view.select(1, 0),
            Action::CursorLeft => view.select(0, -1),
            Action::CursorRight => view.select(0, 1),
            Action::Help => self.help = !self.help,
            Action::Quit => {
                self.mode = Mode::Live;
                let mut effects = vec![Effect::StopSweep];
                effects.extend(self.quit_asked());
                return effects;
            }
            Action::Close => {
                self.mode = Mode::Live;
                return vec![Effect::StopSweep];
            }
            Action::Choose => {
                let (alpha, gamma) = view.rates();
                self.mode = Mode::Live;
                self.run.params.alpha = alpha;
                self.run.params.gamma = gamma;
                return vec![Effect::StopSweep, Effect::Live(self.rates())];
            }
            _ => {}
        }
        vec![]
    }

    /// A finished cell of the sweep view.
    pub fn sweep_cell(&mut self, index: usize, cell: crate::sweep::Cell) {
        if let Mode::Sweep(view) = &mut self.mode
            && let Some(slot) = view.cells.get_mut(index)
        {
            *slot = Some(cell);
        }
    }
}
