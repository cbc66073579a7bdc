//! A detour round what blocks the robot: the fewest moves on the map, past every cell a moving
//! obstacle holds now and the cell it could not enter, to the nearest cell from which the
//! learned policy takes it to the target again. For a static target that means the greedy path
//! from there reaches the target on the map without entering the blocked cell or bumping into
//! a wall; for a moving target (whose path cannot be followed ahead) a cell the table values at
//! least as much as the blocked one (or, round a wall, more than where it stands).

use crate::learn::QTable;
use crate::maze::Pos;
use crate::world::{World, WorldState};

/// Where a detour may end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Goal {
    /// At a cell whose greedy path reaches the static target without entering cell `0`.
    Reaches(u32),
    /// At a cell other than `0` whose value is at least `1` (round an obstacle in cell `0`).
    AtLeast(u32, f64),
    /// At a cell whose value is above this (round a wall it did not learn of).
    Above(f64),
}

/// A detour being followed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Detour {
    moves: Vec<usize>,
    done: usize,
    rejoin: u32,
    rejoin_at: Pos,
}

/// The detour's next move and where it stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Step {
    /// The move.
    pub m: usize,
    /// Which move of the detour it is (from 1).
    pub k: usize,
    /// Moves of the detour.
    pub moves: usize,
    /// Where it rejoins the learned policy.
    pub rejoin: Pos,
}

impl Detour {
    /// The next move, if any are left.
    pub fn next(&self) -> Option<Step> {
        let m = *self.moves.get(self.done)?;
        Some(Step { m, k: self.done + 1, moves: self.moves.len(), rejoin: self.rejoin_at })
    }

    /// The first move.
    pub fn first(&self) -> usize {
        self.moves[0]
    }

    /// One move made.
    pub fn advance(&mut self) {
        self.done += 1;
    }

    /// Every move made.
    pub fn done(&self) -> bool {
        self.done >= self.moves.len()
    }

    /// Its moves.
    pub fn len(&self) -> usize {
        self.moves.len()
    }

    /// Where it rejoins the learned policy.
    pub const fn rejoin(&self) -> u32 {
        self.rejoin
    }
}

/// The longest detour the robot plans, in moves: round an obstacle or a new wall, not a route
/// of its own across the map (the table is what knows the way).
pub const MAX_DETOUR: u32 = 12;

/// The shortest detour from the robot's cell to a cell that meets `goal` (or the target),
/// never through `blocked` nor a cell held now, of at most [`MAX_DETOUR`] moves; `None` when
/// there is none.
pub(super) fn plan(world: &World, q: &QTable, st: &WorldState, blocked: u32, goal: Goal) -> Option<Detour> {
    const NONE: u32 = u32::MAX;
    let value = |c: u32| q.max(world.state_of(c, st.target.cell));
    let meets = |c: u32| {
        c == st.target.cell
            || match goal {
                Goal::Reaches(b) => greedy_reaches(world, q, c, st.target.cell, b),
                Goal::AtLeast(b, v) => c != b && value(c) >= v,
                Goal::Above(v) => value(c) > v,
            }
    };
    // parent cell and the move from it, for every cell reached
    let mut from = vec![(NONE, 0u8); world.cells()];
    from[st.robot as usize] = (st.robot, 0);
    let mut queue = std::collections::VecDeque::from([(st.robot, 0u32)]);
    while let Some((c, depth)) = queue.pop_front() {
        if depth == MAX_DETOUR {
            continue;
        }
        for m in 0..4 {
            let n = world.next(c, m);
            if n == c || n == blocked || from[n as usize].0 != NONE || world.blocked(st, n) {
                continue;
            }
            from[n as usize] = (c, m as u8);
            if meets(n) {
                let mut moves = Vec::new();
                let mut at = n;
                while at != st.robot {
                    let (p, m) = from[at as usize];
                    moves.push(usize::from(m));
                    at = p;
                }
                moves.reverse();
                return Some(Detour { moves, done: 0, rejoin: n, rejoin_at: world.pos(n) });
            }
            queue.push_back((n, depth + 1));
        }
    }
    None
}

/// Whether the greedy path from `cell` reaches `target` (static) on the map without entering
/// `blocked`, bumping, or going round in circles.
fn greedy_reaches(world: &World, q: &QTable, cell: u32, target: u32, blocked: u32) -> bool {
    let mut at = cell;
    for _ in 0..world.cells() {
        if at == target {
            return true;
        }
        let next = world.next(at, q.best(world.state_of(at, target)));
        if next == at || next == blocked {
            return false;
        }
        at = next;
    }
    false
}
