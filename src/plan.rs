//! Planning on the static map: breadth-first distances, the shortest path, and the fewest turns
//! any shortest path can have. The baseline that learned paths are measured against.

pub mod astar;
pub mod dstar_lite;
pub mod grid;

use std::collections::VecDeque;

use crate::maze::{Maze, Move, Pos};

/// Marks an unreachable cell in [`distances`].
pub const UNREACHABLE: u32 = u32::MAX;

/// Moves from `from` to every cell, on the static map; [`UNREACHABLE`] where there is no way.
/// No way goes through a wall or a cell that ends the episode (an exit, a hazard that ends it).
/// Where there is wind, a move is followed by its push ([`Maze::moved`], the mean push where
/// it varies), and the moves from a cell are not the moves to it: [`distances_to`].
#[must_use]
pub fn distances(maze: &Maze, from: Pos) -> Vec<u32> {
    let mut dist = vec![UNREACHABLE; maze.cells()];
    if maze.blocks_paths(from) {
        return dist;
    }
    let mut queue = VecDeque::new();
    dist[maze.index(from)] = 0;
    queue.push_back(from);
    while let Some(p) = queue.pop_front() {
        let d = dist[maze.index(p)];
        for m in Move::ALL {
            let n = if maze.windy() { Some(maze.moved(p, m)) } else { m.apply(p) };
            if let Some(n) = n.filter(|&n| !maze.blocks_paths(n))
                && dist[maze.index(n)] == UNREACHABLE
            {
                dist[maze.index(n)] = d + 1;
                queue.push_back(n);
            }
        }
    }
    dist
}

/// Moves from every cell to `to`, on the static map; [`UNREACHABLE`] where there is no way.
/// Without wind the same as [`distances`] from `to`; with wind a search back along the moves
/// (and their pushes) that lead into each cell.
#[must_use]
pub fn distances_to(maze: &Maze, to: Pos) -> Vec<u32> {
    if !maze.windy() {
        return distances(maze, to);
    }
    // the moves into each cell, from the cells a path can go on from
    let mut into: Vec<Vec<u32>> = vec![Vec::new(); maze.cells()];
    for i in 0..maze.cells() {
        let p = maze.pos(i);
        if maze.blocks_paths(p) {
            continue;
        }
        for m in Move::ALL {
            let n = maze.moved(p, m);
            if n != p {
                into[maze.index(n)].push(crate::maze::to_u32(i));
            }
        }
    }
    let mut dist = vec![UNREACHABLE; maze.cells()];
    if !maze.contains(to) || maze.is_wall(to) {
        return dist;
    }
    let mut queue = VecDeque::from([maze.index(to)]);
    dist[maze.index(to)] = 0;
    while let Some(i) = queue.pop_front() {
        for &j in &into[i] {
            if dist[j as usize] == UNREACHABLE {
                dist[j as usize] = dist[i] + 1;
                queue.push_back(j as usize);
            }
        }
    }
    dist
}

/// The number of moves on a shortest path from the start to the target's first cell, or `None`
/// when the target cannot be reached.
#[must_use]
pub fn shortest_length(maze: &Maze) -> Option<usize> {
    let d = distances(maze, maze.start)[maze.index(maze.target.start())];
    (d != UNREACHABLE).then_some(d as usize)
}

/// The turns (changes of heading) along a path of neighbouring cells.
#[must_use]
pub fn turns(path: &[Pos]) -> usize {
    let headings: Vec<Option<Move>> = path.windows(2).map(|w| Move::between(w[0], w[1])).collect();
    headings.windows(2).filter(|h| h[0] != h[1]).count()
}

/// The shortest path's length and the fewest turns any shortest path from the start to the
/// target can have: a search over cell × heading restricted to the cells on shortest paths.
#[must_use]
pub fn baseline(maze: &Maze) -> Option<Baseline> {
    const NONE: u32 = u32::MAX;
    let goal = maze.target.start();
    let from_start = distances(maze, maze.start);
    let length = from_start[maze.index(goal)];
    if length == UNREACHABLE {
        return None;
    }
    if maze.windy() {
        // a move and its push can be a jump: its turns are not a path's turns, so not classed
        return Some(Baseline { shortest: length as usize, fewest_turns: usize::MAX });
    }
    let from_goal = distances(maze, goal);
    // cells on some shortest path, in order of distance from the start
    let mut on_path: Vec<usize> = (0..maze.cells())
        .filter(|&i| {
            from_start[i] != UNREACHABLE && from_goal[i] != UNREACHABLE && from_start[i] + from_goal[i] == length
        })
        .collect();
    on_path.sort_by_key(|&i| from_start[i]);
    let mut best = vec![[NONE; 4]; maze.cells()];
    best[maze.index(maze.start)] = [0; 4];
    for &i in &on_path {
        let p = maze.pos(i);
        for m in Move::ALL {
            let Some(n) = m.apply(p).filter(|&n| maze.contains(n)) else { continue };
            let j = maze.index(n);
            if from_start[j] != from_start[i] + 1 || from_start[j] + from_goal[j] != length {
                continue;
            }
            let h = m.index();
            let from = best[i];
            for (hp, &t) in from.iter().enumerate() {
                if t != NONE {
                    let cost = t + u32::from(hp != h);
                    best[j][h] = best[j][h].min(cost);
                }
            }
        }
    }
    let fewest = best[maze.index(goal)].iter().copied().min().unwrap_or(0);
    let fewest = if length == 0 { 0 } else { fewest };
    Some(Baseline { shortest: length as usize, fewest_turns: fewest as usize })
}

/// What the best path on the static map achieves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Baseline {
    /// Moves on a shortest path.
    pub shortest: usize,
    /// The fewest turns any shortest path has.
    pub fewest_turns: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::format;

    fn maze(map: &str) -> Maze {
        format::parse(&format!("map = '''\n{map}'''"), "t", "t").expect("valid")
    }

    #[test]
    fn open_room_needs_one_turn() {
        let m = maze("S...\n....\n...G\n");
        assert_eq!(baseline(&m), Some(Baseline { shortest: 5, fewest_turns: 1 }));
    }

    #[test]
    fn straight_corridor_has_no_turn() {
        let m = maze("S..G\n");
        assert_eq!(baseline(&m), Some(Baseline { shortest: 3, fewest_turns: 0 }));
    }

    #[test]
    fn walls_force_turns() {
        // S . #
        // # . #
        // # . . G
        let m = maze("S.##\n#.##\n#..G\n");
        assert_eq!(baseline(&m), Some(Baseline { shortest: 5, fewest_turns: 2 }));
    }

    #[test]
    fn unreachable_has_no_baseline() {
        let m = maze("S#G\n");
        assert_eq!(baseline(&m), None);
        assert_eq!(shortest_length(&m), None);
    }

    #[test]
    fn turns_counts_heading_changes() {
        let p = |x, y| Pos::new(x, y);
        assert_eq!(turns(&[p(0, 0), p(1, 0), p(2, 0)]), 0);
        assert_eq!(turns(&[p(0, 0), p(1, 0), p(1, 1), p(2, 1)]), 2);
        assert_eq!(turns(&[p(0, 0)]), 0);
    }
}
