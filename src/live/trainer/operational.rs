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
    /// The last finished run of the other driver, to set beside this one's.
    pub(super) other: Option<operate::Run>,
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
            other: None,
            tick: None,
        }
    }

    /// One tick of the run under way; `true` once it has finished (then it waits for
    /// [`Operating::next_run`]).
    fn advance(&mut self) -> bool {
        if !self.op.finished() {
            self.tick = self.op.step(&self.world, &mut self.q, &mut self.rng);
        }
        self.op.finished()
    }

    /// The run just finished counted, and the next one started.
    fn next_run(&mut self) {
        self.runs += 1;
        self.reached += u64::from(self.op.run().reached);
        self.last = Some(self.op.run().clone());
        self.op.restart(&self.world);
    }
}

impl Operational {
    /// One tick: of the driver's run, and side by side of both runs (the one that has finished
    /// waits at its end for the other).
    pub(super) fn tick(&mut self) {
        let Some(o) = self.operating.as_mut() else { return };
        let done = o.advance();
        // the rival ticks whether or not this run has ended
        let both_done = self.rival.as_mut().map_or(done, |r| r.advance() && done);
        if both_done {
            o.next_run();
            if let Some(r) = self.rival.as_mut() {
                r.next_run();
            }
        }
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
        let runs = self.operational.operating.as_ref().map_or(0, |o| o.runs);
        while self.operational.operating.as_ref().is_some_and(|o| o.runs == runs) {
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

    /// Another driver for the operational stage, which starts again (the other's last run kept).
    pub(super) fn set_driver(&mut self, driver: operate::Driver) {
        self.operational.driver = driver;
        if self.operational.operating.is_some() {
            let other = self.operational.operating.as_ref().and_then(|o| o.last.clone());
            self.operate();
            if let Some(o) = self.operational.operating.as_mut() {
                o.other = other;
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
