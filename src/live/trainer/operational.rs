//! The operational stage on the worker: the learned table (or a planner) driving the robot run
//! after run. Side by side, two copies of the worker run as a [`crate::live::pair::Pair`].

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use crate::learn::QTable;
use crate::maze::Maze;
use crate::operate::{self, Operator};

use super::Worker;

/// One driver's runs, owned by the worker.
pub(super) struct Operating {
    pub(super) op: Operator,
    /// The world it runs in: the maze's own operational world, or the `OperateIn` one.
    pub(super) world: crate::world::World,
    pub(super) q: QTable,
    rng: Xoshiro256PlusPlus,
    pub(super) runs: u64,
    pub(super) reached: u64,
    pub(super) last: Option<operate::Run>,
    /// The last finished run of each other driver, the latest first, to set beside this one's.
    pub(super) others: Vec<operate::Run>,
    pub(super) tick: Option<operate::Tick>,
}

/// The operational stage.
#[derive(Default)]
pub(super) struct Operational {
    /// The stage under way, when it is on.
    pub(super) operating: Option<Operating>,
    /// The world the operational stage runs in, when it is not the maze learned on.
    pub(super) operate_in: Option<Maze>,
    /// Who drives in the operational stage.
    pub(super) driver: operate::Driver,
}

impl Operating {
    /// `driver`'s runs in `world` with the table `q` (a planner is given the map `learned_on`
    /// and senses what differs), from `seed`.
    fn new(world: crate::world::World, learned_on: &Maze, q: QTable, driver: operate::Driver, seed: u64) -> Self {
        let opts = operate::Options { driver, ..operate::Options::default() };
        Self {
            op: Operator::new(&world, opts).given(learned_on),
            world,
            q,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            runs: 0,
            reached: 0,
            last: None,
            others: Vec::new(),
            tick: None,
        }
    }

    /// One tick of the run under way, counted at the tick it finishes in (its totals stay on
    /// screen until [`Operating::next_run`]); a finished run waits.
    fn advance(&mut self) {
        if self.op.finished() {
            return;
        }
        self.tick = self.op.step(&self.world, &mut self.q, &mut self.rng);
        if self.op.finished() {
            self.runs += 1;
            self.reached += u64::from(self.op.run().reached);
            self.last = Some(self.op.run().clone());
        }
    }

    /// The next run starts, the robot at the start (no tick of it made yet).
    fn next_run(&mut self) {
        self.op.restart(&self.world);
        self.tick = None;
    }
}

impl Operational {
    /// One tick of the driver's run; the tick after it has finished starts the next run.
    pub(super) fn tick(&mut self) {
        if let Some(o) = self.operating.as_mut() {
            if o.op.finished() {
                o.next_run();
            } else {
                o.advance();
            }
        }
    }

    /// Whether the run under way has finished and waits for the next.
    pub(super) fn finished(&self) -> bool {
        self.operating.as_ref().is_some_and(|o| o.op.finished())
    }

    /// Back to learning: no run under way.
    pub(super) fn stop(&mut self) {
        self.operating = None;
    }

    /// Every world the robot runs in slips with this chance.
    pub(super) fn set_slip(&mut self, slip: f64) {
        if let Some(m) = self.operate_in.as_mut() {
            m.slip = slip;
        }
        if let Some(o) = self.operating.as_mut() {
            o.world.set_slip(slip);
        }
    }
}

impl Worker {
    /// The operational stage's run under way, to its end, tick by tick.
    pub(super) fn operating_run(&mut self) {
        // a finished run's first tick starts the next one
        self.step();
        while self.operational.operating.is_some() && !self.operational.finished() {
            self.step();
        }
    }

    /// The world the robot operates in; the operational stage, if on, starts again there.
    pub(super) fn set_operate_in(&mut self, maze: Maze) {
        self.operational.operate_in = Some(maze);
        if self.operational.operating.is_some() {
            self.operate();
        }
    }

    /// Another driver for the operational stage, which starts again (every other driver's last
    /// run kept, the latest first).
    pub(super) fn set_driver(&mut self, driver: operate::Driver) {
        self.operational.driver = driver;
        if let Some(before) = self.operational.operating.as_ref() {
            let mut others: Vec<operate::Run> = before.last.iter().chain(&before.others).cloned().collect();
            let mut seen = Vec::new();
            others.retain(|r| {
                r.driver != driver && !seen.contains(&r.driver) && {
                    seen.push(r.driver);
                    true
                }
            });
            self.operate();
            if let Some(o) = self.operational.operating.as_mut() {
                o.others = others;
            }
        }
    }

    /// Side by side with `rival`: two copies of this run from the start of a run, the learned
    /// policy's and `rival`'s, on the same world and seed, sent to the screen to run as a pair
    /// (this run waits, paused). Outside the operational stage, nothing.
    pub(super) fn side_by_side(&mut self, rival: operate::Driver) {
        if self.operational.operating.is_none() {
            return;
        }
        let sides = [operate::Driver::Learned, rival].map(|d| self.fork(d));
        self.paused = true;
        let pair = crate::live::pair::Pair::rivals(sides);
        self.events.push(super::Event::SideBySide(std::sync::Arc::new(super::event::SideBySide::new(rival, pair))));
    }

    /// Whether a run of the operational stage is under way and has finished (it waits for the
    /// next).
    #[must_use]
    pub fn run_finished(&self) -> bool {
        self.operational.finished()
    }

    /// Whether the operational stage is on.
    #[must_use]
    pub const fn operating(&self) -> bool {
        self.operational.operating.is_some()
    }

    /// Starts the operational stage afresh: the table learned so far, in the world it runs in.
    pub(super) fn operate(&mut self) {
        self.operational.operating = self.operating_for(self.operational.driver);
        if self.operational.driver == operate::Driver::Learned && self.trainer.q().is_blank() {
            let said = "nothing learned yet: every value of the table is 0, so every move ties and the robot waits";
            self.say(said.to_owned(), Some(super::Then::LearnFirst));
        }
    }

    /// `driver`'s runs in the world the stage runs in, from the run's seed; a planner keeps no
    /// table.
    fn operating_for(&self, driver: operate::Driver) -> Option<Operating> {
        let maze = self.operational.operate_in.as_ref().unwrap_or(&self.maze);
        let world = crate::world::World::operational(maze).ok()?;
        let q = if driver == operate::Driver::Learned { self.trainer.q().clone() } else { QTable::new(0) };
        Some(Operating::new(world, &self.maze, q, driver, self.trainer.seed()))
    }
}
