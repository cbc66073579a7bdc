//! `Q*` of a deterministic world in one ordered pass: the cells' values found from the
//! target outwards, best first (Knuth's generalisation of Dijkstra's algorithm to backups of the
//! form `r + γ V(s′)`), then checked by one synchronous sweep of value iteration's own backup
//! that changes no value by a single bit. Value iteration takes a sweep for every cell of the
//! longest path and then some hundreds more at γ 0.99 (404 s on 1024 × 1024); this takes a
//! heap's work per cell.
//!
//! It applies where every move has one outcome (no slip, no gusts) and the values it finds are a
//! fixed point of the backup; anywhere else (a cell no path leaves, a reward that grows along a
//! loop) it gives `None` and value iteration answers instead.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::{Solution, expected_backup, outcome, settled};
use crate::learn::QTable;
use crate::world::World;

/// A value waiting in the heap, the largest first.
#[derive(Debug, Clone, Copy)]
struct Waiting(f64, u32);

impl PartialEq for Waiting {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Waiting {}
impl PartialOrd for Waiting {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Waiting {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then_with(|| other.1.cmp(&self.1))
    }
}

/// `Q*` at discount `gamma` by ordered backups, checked by a sweep ([`Solution::sweeps`] 1,
/// [`Solution::ordered`] true); `None` where the world is not deterministic or the values found
/// are not value iteration's fixed point.
#[must_use]
pub fn solve(world: &World, gamma: f64) -> Option<Solution> {
    if world.is_dynamic() || world.slip() > 0.0 {
        return None;
    }
    let cells = world.cells();
    // about 120 bytes a cell, every part reserved first: within the budget, or value iteration
    if (cells as u64).saturating_mul(128) > crate::budget::limit() {
        return None;
    }
    // each free cell's moves: the reward, where it leads and whether the episode ends there;
    // and for each cell the moves that lead into it (the predecessors, as one flat list)
    let mut moves = crate::budget::reserved(cells).ok()?;
    let mut into = crate::budget::filled(cells + 1, 0u32).ok()?;
    for c in 0..cells {
        let cell = crate::maze::to_u32(c);
        let row: [(f64, u32, bool); 4] = std::array::from_fn(|m| outcome(world, cell, m));
        if !settled(world, cell) {
            for (m, &(_, to, done)) in row.iter().enumerate() {
                if world.landings(cell, m).1 != 1 {
                    return None;
                }
                if !done && to != cell {
                    into[to as usize + 1] += 1;
                }
            }
        }
        moves.push(row);
    }
    for c in 0..cells {
        into[c + 1] += into[c];
    }
    let mut from = crate::budget::filled(into[cells] as usize, (0u32, 0u8)).ok()?;
    let mut next = into.clone();
    for c in (0..cells).filter(|&c| !settled(world, crate::maze::to_u32(c))) {
        for (m, &(_, to, done)) in moves[c].iter().enumerate() {
            if !done && to as usize != c {
                from[next[to as usize] as usize] = (crate::maze::to_u32(c), m as u8);
                next[to as usize] += 1;
            }
        }
    }
    // the values: settled cells 0; a free cell starts at its best move that ends the episode
    let mut v = crate::budget::filled(cells, 0.0f64).ok()?;
    let mut best = crate::budget::filled(cells, f64::NEG_INFINITY).ok()?;
    let mut done_cell = crate::budget::filled(cells, false).ok()?;
    let mut heap = BinaryHeap::new();
    for c in 0..cells {
        if settled(world, crate::maze::to_u32(c)) {
            done_cell[c] = true;
            continue;
        }
        for &(reward, _, done) in &moves[c] {
            if done && reward > best[c] {
                best[c] = reward;
            }
        }
        if best[c] > f64::NEG_INFINITY {
            heap.push(Waiting(best[c], crate::maze::to_u32(c)));
        }
    }
    while let Some(Waiting(value, cell)) = heap.pop() {
        let c = cell as usize;
        if done_cell[c] || value < best[c] {
            continue;
        }
        done_cell[c] = true;
        v[c] = value;
        for &(p, m) in &from[into[c] as usize..into[c + 1] as usize] {
            let p = p as usize;
            if done_cell[p] {
                continue;
            }
            let (reward, _, _) = moves[p][m as usize];
            let candidate = reward + gamma * value;
            if candidate > best[p] {
                best[p] = candidate;
                heap.push(Waiting(candidate, p as u32));
            }
        }
    }
    // cells from which no path ends the episode (walled in): their values are a loop's, and
    // depend on nothing outside them, so value iteration on them alone finds what it finds
    // on the whole grid
    let shut: Vec<u32> = (0..cells).filter(|&c| !done_cell[c]).map(crate::maze::to_u32).collect();
    if !shut.is_empty() && !sweep_alone(world, gamma, &shut, &mut v) {
        return None;
    }
    // the check: one sweep of value iteration's backup changes nothing
    let mut rows = crate::budget::filled(cells, [0.0; 4]).ok()?;
    for c in (0..cells).filter(|&c| !settled(world, crate::maze::to_u32(c))) {
        let cell = crate::maze::to_u32(c);
        let row = &mut rows[c];
        for (m, q) in row.iter_mut().enumerate() {
            *q = expected_backup(world, cell, m, gamma, &v);
        }
        let top = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if top.to_bits() != v[c].to_bits() {
            return None;
        }
    }
    Some(Solution { q: QTable::from_rows(rows), sweeps: 1, converged: true, gamma, ordered: true })
}

/// Synchronous value iteration on the cells `shut` alone (the rest of `v` held), to no change
/// at all, as [`super::exact`] sweeps; whether it settled within as many sweeps.
fn sweep_alone(world: &World, gamma: f64, shut: &[u32], v: &mut [f64]) -> bool {
    let mut next = vec![0.0; shut.len()];
    for _ in 0..100_000 {
        let mut changed = false;
        for (k, &c) in shut.iter().enumerate() {
            let top = (0..4).map(|m| expected_backup(world, c, m, gamma, v)).fold(f64::NEG_INFINITY, f64::max);
            changed |= top.to_bits() != v[c as usize].to_bits();
            next[k] = top;
        }
        for (k, &c) in shut.iter().enumerate() {
            v[c as usize] = next[k];
        }
        if !changed {
            return true;
        }
    }
    false
}
