//! The baseline that knows no values: a potential field with the target as its only
//! attraction. It steps to the free neighbour nearest the target (Manhattan distance, the first
//! in move order on a tie; it waits when every nearer one is held by a moving obstacle) and
//! never to one farther away, so in a dead end whose every way out
//! leads away from the target (a local minimum, such as the inside of a U) it stays for ever.

use super::Decision;
use crate::world::{World, WorldState};

/// The potential field's choice: a move to a nearer free cell, a wait for an obstacle in the
/// way down, or stuck in a local minimum.
pub(super) fn decide(world: &World, st: &WorldState) -> (Decision, Option<usize>) {
    let here = world.manhattan(st.robot, st.target.cell);
    // (held, distance, move): a free cell first, then the nearest, then move order
    let mut best: Option<(bool, u32, usize)> = None;
    for m in 0..4 {
        let n = world.next(st.robot, m);
        let d = world.manhattan(n, st.target.cell);
        let key = (world.blocked(st, n), d, m);
        if n != st.robot && d < here && best.is_none_or(|b| key < b) {
            best = Some(key);
        }
    }
    match best {
        None => (Decision::Stuck { distance: here }, None),
        Some((true, _, m)) => {
            (Decision::Wait { m, cell: world.pos(world.next(st.robot, m)), waited: 1, patience: 0 }, None)
        }
        Some((false, distance, m)) => (Decision::Descend { m, distance }, Some(m)),
    }
}
