//! The operational stage's keys: who drives (`b`), and side by side (`c`): the learned policy
//! beside a planner on the same world and seed.

use crate::live::trainer::TrainerCmd;
use crate::operate::Driver;
use crate::tui::effect::Effect;

use super::App;

impl App {
    /// The next driver: the learned policy, A*, D* Lite, the potential field, and round again;
    /// side by side, the next one beside the learned policy.
    pub(super) fn switch_driver(&mut self) -> Vec<Effect> {
        if let Some(rival) = self.run.rival {
            let next = rival.next_rival();
            self.run.rival = Some(next);
            self.message = Some(format!("side by side: the learned policy and {}, from the start", next.title()));
            return vec![Effect::Live(TrainerCmd::Rival(Some(next)))];
        }
        self.run.driver = self.run.driver.next();
        self.message = Some(String::from(match self.run.driver {
            Driver::Potential => "the potential field drives: down to the target, a random walk out of a local minimum",
            Driver::Astar => "A* drives: the shortest way on the map it was given, searched again every tick",
            Driver::DstarLite => "D* Lite drives: its plan kept, repaired where it senses a change",
            Driver::Learned => "the learned policy drives again",
        }));
        vec![Effect::Live(TrainerCmd::Driver(self.run.driver))]
    }

    /// Side by side on or off: the learned policy on the left, on the right the planner that
    /// drove (A* when the learned policy did); both start again on the same world and seed.
    pub(super) fn toggle_rival(&mut self) -> Vec<Effect> {
        if self.run.rival.take().is_some() {
            self.message = Some(String::from("the learned policy drives alone again"));
            return vec![Effect::Live(TrainerCmd::Rival(None))];
        }
        let rival = if self.run.driver == Driver::Learned { Driver::Astar } else { self.run.driver };
        self.run.driver = Driver::Learned;
        self.run.rival = Some(rival);
        // short enough for one line at 80 columns: a longer one would cover the mazes' titles
        // (the legend under the mazes says the keys: another planner, alone)
        self.message = Some(format!("side by side with {}: the same world and seed, run for run", rival.title()));
        vec![Effect::Live(TrainerCmd::Rival(Some(rival)))]
    }
}
