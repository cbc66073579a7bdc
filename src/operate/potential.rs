//! The baseline that knows no values: a potential field, attraction to the target (the
//! Manhattan distance) and repulsion from what blocks (0.2 for each wall, edge-free, or obstacle
//! round a cell: it keeps the robot off walls where two cells are as near, and never outweighs a
//! step toward the target). It steps to the free neighbour of the lowest potential below its
//! own (the first in move order on a tie; it waits when that one is held by a moving obstacle)
//! and never to one farther away, so in a dead end whose every way out leads away from the
//! target (a local minimum, such as the inside of a U) it is stuck; the operator then escapes
//! by a random walk ([`super::Options::escape`]), the classic remedy.

use super::Decision;
use crate::world::{World, WorldState};

/// The potential field's choice: a move to a nearer free cell, a wait for an obstacle in the
/// way down, or stuck in a local minimum.
pub(super) fn decide(world: &World, st: &WorldState) -> (Decision, Option<usize>) {
    let here = world.manhattan(st.robot, st.target.cell);
    // (held, potential in fifths, move): a free cell first, then the lowest, then move order
    let mut best: Option<(bool, u32, usize)> = None;
    for m in 0..4 {
        let n = world.next(st.robot, m);
        let d = world.manhattan(n, st.target.cell);
        let key = (world.blocked(st, n), 5 * d + repulsion(world, st, n), m);
        if n != st.robot && d < here && best.is_none_or(|b| key < b) {
            best = Some(key);
        }
    }
    match best {
        None => (Decision::Stuck { distance: here }, None),
        Some((true, _, m)) => {
            (Decision::Wait { m, cell: world.pos(world.next(st.robot, m)), waited: 1, patience: 0 }, None)
        }
        Some((false, _, m)) => {
            let n = world.next(st.robot, m);
            let distance = world.manhattan(n, st.target.cell);
            (Decision::Descend { m, distance, repelled_by: repulsion(world, st, n) }, Some(m))
        }
    }
}

/// A random walk out of a local minimum under way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Escape {
    /// Moves made.
    pub k: u32,
    /// Moves it takes at most.
    pub of: u32,
    /// It ends at a cell nearer the target than this (the minimum's distance).
    pub below: u32,
}

/// The moves from the robot's cell to a free cell (no wall, no obstacle there now).
pub(super) fn free_moves(world: &World, st: &WorldState) -> Vec<usize> {
    (0..4)
        .filter(|&m| {
            let n = world.next(st.robot, m);
            n != st.robot && !world.blocked(st, n)
        })
        .collect()
}

/// The repulsion at `cell`, in fifths of a step: one for each neighbour that is a wall or holds
/// a moving obstacle (the grid's edge repels nothing).
fn repulsion(world: &World, st: &WorldState, cell: u32) -> u32 {
    let maze = world.maze();
    let p = world.pos(cell);
    crate::maze::Move::ALL
        .iter()
        .filter_map(|m| m.apply(p).filter(|&n| maze.contains(n)))
        .filter(|&n| maze.is_wall(n) || world.blocked(st, maze.index(n) as u32))
        .count() as u32
}
