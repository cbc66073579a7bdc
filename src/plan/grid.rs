//! What a planner believes of the grid: each cell blocked or free (the walls of the map it was
//! given, the walls and moving obstacles it has sensed since), and the moves between cells.

use crate::maze::{Maze, Move};

/// A grid of blocked and free cells, row by row; a move costs 1 between free neighbours.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Belief {
    width: usize,
    height: usize,
    blocked: Vec<bool>,
}

impl Belief {
    /// The walls of `maze` (cells that end an episode or send the robot back count as walls:
    /// no path goes through them).
    #[must_use]
    pub fn of(maze: &Maze) -> Self {
        let blocked = (0..maze.cells()).map(|i| maze.blocks_paths(maze.pos(i))).collect();
        Self { width: maze.width(), height: maze.height(), blocked }
    }

    /// Cells.
    #[must_use]
    pub const fn cells(&self) -> usize {
        self.width * self.height
    }

    /// Whether `cell` is blocked.
    #[must_use]
    pub fn blocked(&self, cell: u32) -> bool {
        self.blocked[cell as usize]
    }

    /// Marks `cell` blocked or free; whether that changed what was believed.
    pub fn set(&mut self, cell: u32, blocked: bool) -> bool {
        let was = std::mem::replace(&mut self.blocked[cell as usize], blocked);
        was != blocked
    }

    /// The neighbour of `cell` in move `m` (0 up, 1 down, 2 left, 3 right), if on the grid.
    #[inline]
    #[must_use]
    pub fn neighbour(&self, cell: u32, m: usize) -> Option<u32> {
        let (w, c) = (self.width as u32, cell);
        let (x, y) = (c % w, c / w);
        match Move::from_index(m) {
            Move::Up => (y > 0).then(|| c - w),
            Move::Down => ((y as usize) + 1 < self.height).then(|| c + w),
            Move::Left => (x > 0).then(|| c - 1),
            Move::Right => (x + 1 < w).then(|| c + 1),
        }
    }

    /// The free neighbours of `cell`, with their moves, in move order.
    pub fn free_neighbours(&self, cell: u32) -> impl Iterator<Item = (usize, u32)> + '_ {
        (0..4).filter_map(move |m| self.neighbour(cell, m).filter(|&n| !self.blocked(n)).map(|n| (m, n)))
    }

    /// Moves between `a` and `b` ignoring what blocks (the planners' heuristic).
    #[inline]
    #[must_use]
    pub fn manhattan(&self, a: u32, b: u32) -> u32 {
        let w = self.width as u32;
        (a % w).abs_diff(b % w) + (a / w).abs_diff(b / w)
    }
}
