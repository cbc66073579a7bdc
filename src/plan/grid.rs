//! What a planner believes of the grid: each cell blocked or free (the walls of the map it was
//! given, the walls and moving obstacles it has sensed since), and the moves between cells.

use crate::maze::{Maze, Move};

/// A grid of blocked and free cells, row by row; a move costs 1. On a windy map a move is the
/// world's own: a step to the neighbour (or none, into a blocked cell or the edge), then the
/// wind of the column it started from pushes it up cell by cell, stopping at a blocked cell or
/// the edge (as [`Maze::moved`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Belief {
    width: usize,
    height: usize,
    blocked: Vec<bool>,
    /// Each column's push upward (empty: no wind).
    wind: Vec<u32>,
}

impl Belief {
    /// The walls of `maze` (cells that end an episode or send the robot back count as walls:
    /// no path goes through them).
    #[must_use]
    pub fn of(maze: &Maze) -> Self {
        let blocked = (0..maze.cells()).map(|i| maze.blocks_paths(maze.pos(i))).collect();
        let wind = if maze.windy() { (0..maze.width() as u32).map(|x| maze.wind_at(x)).collect() } else { Vec::new() };
        Self { width: maze.width(), height: maze.height(), blocked, wind }
    }

    /// The strongest push of any column (0 without wind).
    #[must_use]
    pub fn max_wind(&self) -> u32 {
        self.wind.iter().copied().max().unwrap_or(0)
    }

    /// Where move `m` from `cell` leads, the wind included; `None` where it goes nowhere (the
    /// move and the push both blocked) or into a blocked cell.
    #[must_use]
    #[inline]
    pub fn moved(&self, cell: u32, m: usize) -> Option<u32> {
        if self.wind.is_empty() {
            // no wind: the free neighbour, as the planners' searches on a plain map ask
            return self.neighbour(cell, m).filter(|&n| !self.blocked(n));
        }
        let push = self.wind.get(cell as usize % self.width).copied().unwrap_or(0);
        let mut to = self.neighbour(cell, m).filter(|&n| !self.blocked(n)).unwrap_or(cell);
        for _ in 0..push {
            match self.neighbour(to, 0).filter(|&n| !self.blocked(n)) {
                Some(n) => to = n,
                None => break,
            }
        }
        (to != cell && !self.blocked(to)).then_some(to)
    }

    /// The cells a move leads to from `cell`, with their moves, in move order (the free
    /// neighbours, on a map without wind).
    pub fn successors(&self, cell: u32) -> impl Iterator<Item = (usize, u32)> + '_ {
        (0..4).filter_map(move |m| self.moved(cell, m).map(|n| (m, n)))
    }

    /// The cells from which some move leads to `cell` (its free neighbours, without wind).
    #[must_use]
    pub fn predecessors(&self, cell: u32) -> Vec<u32> {
        self.around(cell).into_iter().filter(|&v| self.successors(v).any(|(_, n)| n == cell)).collect()
    }

    /// The cells whose moves can touch `cell` (a step and a push through it): the column beside
    /// it and its own, from a row above to the strongest push plus one below.
    #[must_use]
    pub fn around(&self, cell: u32) -> Vec<u32> {
        let (w, h) = (self.width as i64, self.height as i64);
        let (x, y) = (i64::from(cell) % w, i64::from(cell) / w);
        let below = 1 + i64::from(self.max_wind());
        let mut out = Vec::new();
        for vy in (y - 1).max(0)..=(y + below).min(h - 1) {
            for vx in (x - 1).max(0)..=(x + 1).min(w - 1) {
                if (vx, vy) != (x, y) {
                    out.push(u32::try_from(vy * w + vx).unwrap_or(0));
                }
            }
        }
        out
    }

    /// A lower bound on the moves between `a` and `b`, for the planners' searches: Manhattan
    /// distance, or without wind only the columns apart (a push can carry a move up several
    /// rows, never across).
    #[inline]
    #[must_use]
    pub fn heuristic(&self, a: u32, b: u32) -> u32 {
        if self.wind.is_empty() {
            self.manhattan(a, b)
        } else {
            (a % self.width as u32).abs_diff(b % self.width as u32)
        }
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

    /// Moves between `a` and `b` ignoring what blocks.
    #[inline]
    #[must_use]
    pub fn manhattan(&self, a: u32, b: u32) -> u32 {
        let w = self.width as u32;
        (a % w).abs_diff(b % w) + (a / w).abs_diff(b / w)
    }
}
