//! A* on what the planner believes of the grid, from scratch: the shortest way from the robot
//! to the target, Manhattan distance as the heuristic (exact on an empty grid, never above the
//! truth). Ties are broken toward the deeper node (the larger cost so far: the search runs
//! along one of the equal paths instead of widening over all of them), then the lower cell
//! index; the move is then the first of that path.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::grid::Belief;

/// What one search found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Found {
    /// The first move of the path (`None`: no way, or already there).
    pub first: Option<usize>,
    /// Moves on the path (`None`: no way).
    pub length: Option<u32>,
    /// Nodes taken off the open list and expanded.
    pub expanded: u32,
}

/// Searches from `from` to `to`.
#[must_use]
pub fn search(b: &Belief, from: u32, to: u32) -> Found {
    searched(b, from, to).0
}

/// The path [`search`] finds, its cells from `from` to `to` (`None`: no way).
#[must_use]
pub fn path(b: &Belief, from: u32, to: u32) -> Option<Vec<u32>> {
    let (found, came) = searched(b, from, to);
    found.length?;
    let mut cells = vec![to];
    while *cells.last()? != from {
        cells.push(came[*cells.last()? as usize]);
    }
    cells.reverse();
    Some(cells)
}

/// The search, with each reached cell's predecessor.
fn searched(b: &Belief, from: u32, to: u32) -> (Found, Vec<u32>) {
    const NONE: u32 = u32::MAX;
    if from == to {
        return (Found { first: None, length: Some(0), expanded: 0 }, Vec::new());
    }
    let mut g = vec![NONE; b.cells()];
    let mut came = vec![NONE; b.cells()];
    let mut open = BinaryHeap::new();
    g[from as usize] = 0;
    open.push(Reverse((b.heuristic(from, to), Reverse(0u32), from)));
    let mut expanded = 0;
    while let Some(Reverse((_, Reverse(cost), cell))) = open.pop() {
        if cost > g[cell as usize] {
            continue; // a stale entry: the cell was reached more cheaply since
        }
        expanded += 1;
        if cell == to {
            return (Found { first: first_move(b, &came, from, to), length: Some(cost), expanded }, came);
        }
        for (_, n) in b.successors(cell) {
            let c = cost + 1;
            if c < g[n as usize] {
                g[n as usize] = c;
                came[n as usize] = cell;
                open.push(Reverse((c + b.heuristic(n, to), Reverse(c), n)));
            }
        }
    }
    (Found { first: None, length: None, expanded }, came)
}

/// The first move of the path to `to` that `came` (each cell's predecessor) holds.
fn first_move(b: &Belief, came: &[u32], from: u32, to: u32) -> Option<usize> {
    let mut cell = to;
    while came[cell as usize] != from {
        cell = came[cell as usize];
        if cell == u32::MAX {
            return None;
        }
    }
    (0..4).find(|&m| b.moved(from, m) == Some(cell))
}
