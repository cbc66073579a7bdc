//! The planners a robot would otherwise run, as drivers of the operational stage: A* from
//! scratch each tick and D* Lite repairing its plan, both on what the robot believes of the
//! grid (the map it was given, and what it has sensed since). Each tick the robot senses its
//! four neighbours: a wall it did not know stays known; a moving obstacle blocks its cell while
//! the robot senses it there, and the cell is free again once out of its sensing (a cell held
//! for ever would block a corridor for ever); but an obstacle sensed again in a cell it was
//! sensed in before has not moved on (a parked cart), and its cell stays blocked for
//! [`REMEMBERED`] ticks after: a planner that forgot it as soon as it stepped away would go
//! straight back to it, a live-lock between two cells. A planner's move is the first of its
//! path to the target, and where no way is known it waits.

use super::{Decision, Work};
use crate::plan::astar;
use crate::plan::dstar_lite::DStarLite;
use crate::plan::grid::Belief;
use crate::world::{World, WorldState};

/// A planner's state between ticks.
#[derive(Debug, Clone)]
pub(super) struct Planner {
    how: How,
    /// The cells a moving obstacle holds in the belief, each with the last tick it is kept
    /// blocked (the tick it was sensed, or later when remembered).
    held: Vec<(u32, u64)>,
    /// The cells freed again once out of sensing, with the tick they were freed.
    freed: Vec<(u32, u64)>,
    /// Ticks on which what it believes changed (a cell sensed blocked or freed, the target
    /// moved), so its plan was searched again (A*) or repaired (D* Lite): [`super::Run::replans`].
    pub(super) replans: u64,
}

/// Ticks a cell stays blocked after an obstacle was sensed in it a second time: long enough to
/// plan round an obstacle that stays (a parked cart), short enough that one that moves on never
/// blocks a corridor for long.
pub const REMEMBERED: u64 = 12;

#[derive(Debug, Clone)]
enum How {
    /// A*: the belief it searches from scratch.
    AStar(Belief),
    /// D* Lite: its values kept.
    DStar(Box<DStarLite>),
}

impl Planner {
    /// A planner of `driver`'s kind, on the map `given`.
    pub(super) fn new(driver: super::Driver, given: Belief, st: &WorldState) -> Self {
        let how = if driver == super::Driver::DstarLite {
            How::DStar(Box::new(DStarLite::new(given, st.robot, st.target.cell)))
        } else {
            How::AStar(given)
        };
        Self { how, held: Vec::new(), freed: Vec::new(), replans: 0 }
    }

    /// The tick's decision: what the robot senses round it updates the belief, then the plan's
    /// first move (`None`: no way known, it waits).
    pub(super) fn decide(&mut self, world: &World, st: &WorldState) -> (Decision, Option<usize>) {
        let sensed = self.sense(world, st);
        match &mut self.how {
            How::AStar(belief) => {
                let mut changed = false;
                for &(c, blocked) in &sensed {
                    changed |= belief.set(c, blocked);
                }
                self.replans += u64::from(changed);
                let found = astar::search(belief, st.robot, st.target.cell);
                match (found.first, found.length) {
                    (Some(m), Some(length)) => {
                        (Decision::Planned { m, length, work: Work::Expanded(found.expanded) }, Some(m))
                    }
                    _ => (Decision::NoWay { work: Work::Expanded(found.expanded) }, None),
                }
            }
            How::DStar(d) => {
                let moved = d.goal() != st.target.cell;
                if moved {
                    // the target moved: D* Lite searches back from it, so it starts again there
                    **d = DStarLite::new(d.belief().clone(), st.robot, st.target.cell);
                }
                d.moved_to(st.robot);
                let changed = d.sensed(&sensed);
                self.replans += u64::from(moved || changed);
                let work = Work::Repaired {
                    updated: std::mem::take(&mut d.updated) as u32,
                    popped: std::mem::take(&mut d.popped) as u32,
                };
                match (d.next_move(), d.length()) {
                    (Some(m), Some(length)) => (Decision::Planned { m, length, work }, Some(m)),
                    _ => (Decision::NoWay { work }, None),
                }
            }
        }
    }
}

impl Planner {
    /// The plan's cells from `robot` to `target`, as the planner knows the grid now.
    pub(super) fn path(&self, robot: u32, target: u32) -> Option<Vec<u32>> {
        match &self.how {
            How::AStar(belief) => astar::path(belief, robot, target),
            How::DStar(d) => d.path(),
        }
    }

    /// What the robot senses this tick: each neighbour on the grid, blocked (a wall, a cell
    /// that ends the run or sends it back, a moving obstacle there now) or free; and the cells
    /// an obstacle held when last sensed, now out of sensing, free again.
    fn sense(&mut self, world: &World, st: &WorldState) -> Vec<(u32, bool)> {
        let maze = world.maze();
        let p = world.pos(st.robot);
        let mut sensed: Vec<(u32, bool)> = crate::maze::Move::ALL
            .iter()
            .filter_map(|m| m.apply(p).filter(|&n| maze.contains(n)))
            .map(|n| {
                let c = maze.index(n) as u32;
                (c, maze.blocks_paths(n) || world.blocked(st, c))
            })
            .collect();
        let now = st.tick;
        // an obstacle sensed again where it was sensed before, and freed since, stays
        self.freed.retain(|&(_, at)| now.saturating_sub(at) <= 2 * REMEMBERED);
        let mut held: Vec<(u32, u64)> = sensed
            .iter()
            .filter(|&&(c, _)| world.blocked(st, c))
            .map(|&(c, _)| {
                let again = self.freed.iter().any(|&(f, _)| f == c);
                let kept = self.held.iter().find(|&&(h, _)| h == c).map_or(now, |&(_, until)| until);
                (c, kept.max(if again { now + REMEMBERED } else { now }))
            })
            .collect();
        for &(c, until) in &self.held {
            if sensed.iter().any(|&(n, _)| n == c) {
                continue;
            }
            // out of sensing: free again, unless remembered
            if until > now {
                held.push((c, until));
            } else {
                sensed.push((c, false));
                self.freed.push((c, now));
            }
        }
        self.held = held;
        sensed
    }
}
