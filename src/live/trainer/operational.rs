//! The operational stage on the worker: the learned table (or a planner) driving the robot run
//! after run, and, side by side, a planner on the same world and seed beside the learned policy.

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
    /// Side by side: a planner's runs on the same world and seed, in step with the learned
    /// policy's (each run starts when both have finished the last).
    pub(super) rival: Option<Operating>,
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
    /// One tick: of the driver's run, and side by side of both runs (the one that has finished
    /// waits at its end for the other). The tick after both have finished starts the next runs.
    pub(super) fn tick(&mut self) {
        let finished = self.finished();
        for o in self.operating.iter_mut().chain(self.rival.iter_mut()) {
            if finished {
                o.next_run();
            } else {
                o.advance();
            }
        }
    }

    /// Whether the run under way (side by side: both) has finished and waits for the next.
    pub(super) fn finished(&self) -> bool {
        self.operating.iter().chain(self.rival.iter()).all(|o| o.op.finished()) && self.operating.is_some()
    }

    /// Back to learning: no run under way.
    pub(super) fn stop(&mut self) {
        self.operating = None;
        self.rival = None;
    }

    /// Every world the robot runs in slips with this chance.
    pub(super) fn set_slip(&mut self, slip: f64) {
        if let Some(m) = self.operate_in.as_mut() {
            m.slip = slip;
        }
        for o in self.operating.iter_mut().chain(self.rival.iter_mut()) {
            o.world.set_slip(slip);
        }
    }
}

impl Worker {
    /// The operational stage's run under way, to its end, tick by tick (side by side: to the
    /// end of both).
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

    /// Side by side with `rival` (the learned policy drives beside it), or alone again; both
    /// start afresh on the same world and seed.
    pub(super) fn set_rival(&mut self, rival: Option<operate::Driver>) {
        self.operational.rival = None;
        if rival.is_some() {
            self.operational.driver = operate::Driver::Learned;
        }
        if self.operational.operating.is_none() {
            return;
        }
        self.operate();
        self.operational.rival = rival.and_then(|d| self.operating_for(d));
    }

    /// Starts the operational stage afresh: the table learned so far, in the world it runs in
    /// (side by side, the rival too).
    pub(super) fn operate(&mut self) {
        self.operational.operating = self.operating_for(self.operational.driver);
        if self.operational.driver == operate::Driver::Learned && self.trainer.q().is_blank() {
            let said = "nothing learned yet: every value of the table is 0, so every move ties and the robot waits";
            self.say(said.to_owned(), Some(super::Then::LearnFirst));
        }
        let rival = self.operational.rival.as_ref().map(|r| r.op.options().driver);
        self.operational.rival = rival.and_then(|d| self.operating_for(d));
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
