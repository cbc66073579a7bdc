//! Mazes made by a seeded generator: random obstacles at a given count, and perfect mazes.

use rand::{Rng, RngExt, SeedableRng, rngs::Xoshiro256PlusPlus};

use super::{Maze, Pos, to_u32};
use crate::plan;

/// A `width` × `height` maze with `count` walls placed at random (never on start or target),
/// start at the top left and target at the bottom right, the target reachable. Tries up to 1000
/// placements drawn from `seed`; `None` if none leaves the target reachable.
#[must_use]
pub fn random_obstacles(width: usize, height: usize, count: usize, seed: u64) -> Option<Maze> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let template = Maze::empty(width, height);
    let (w, h) = (template.width(), template.height());
    let start = Pos::new(0, 0);
    let target = Pos::new(to_u32(w - 1), to_u32(h - 1));
    let candidates: Vec<usize> =
        (0..w * h).filter(|&i| i != template.index(start) && i != template.index(target)).collect();
    if count > most_walls(w, h) {
        return None;
    }
    for _ in 0..random_tries(w * h) {
        let mut cells = candidates.clone();
        // partial Fisher-Yates: the first `count` cells become walls
        for i in 0..count {
            let j = rng.random_range(i..cells.len());
            cells.swap(i, j);
        }
        let mut walls = vec![false; w * h];
        for &c in &cells[..count] {
            walls[c] = true;
        }
        let maze = Maze::from_walls(w, h, walls, start, target)?;
        if plan::shortest_length(&maze).is_some() {
            return Some(maze);
        }
    }
    None
}

/// The most walls a `w` × `h` grid can hold with a path left from corner to corner: every cell
/// but the `w + h − 1` of the shortest such path.
#[must_use]
pub const fn most_walls(w: usize, h: usize) -> usize {
    (w * h).saturating_sub(w + h - 1)
}

/// Random placements tried before [`random_obstacles`] gives up: 1 000 on a small grid, fewer
/// on a large one (each try walks the whole grid), so a refusal comes within about a second
/// at any size. Above about 40 % walls a random placement almost never leaves a path on a
/// large grid (site percolation), so more tries would not help there.
#[must_use]
pub const fn random_tries(cells: usize) -> usize {
    let by_work = 20_000_000 / if cells == 0 { 1 } else { cells };
    if by_work < 5 {
        5
    } else if by_work > 1000 {
        1000
    } else {
        by_work
    }
}

/// A perfect maze (exactly one path between any two free cells) by a randomized depth-first
/// search on the odd cells; start at the top left, target at the bottom-right-most odd cell.
#[must_use]
pub fn perfect<R: Rng + ?Sized>(width: usize, height: usize, rng: &mut R) -> Maze {
    let template = Maze::empty(width.max(3), height.max(3));
    let (w, h) = (template.width(), template.height());
    let mut walls = vec![true; w * h];
    let (cw, ch) = ((w - 1) / 2, (h - 1) / 2); // rooms per row and column
    let room = |cx: usize, cy: usize| (2 * cy + 1) * w + 2 * cx + 1;
    let mut seen = vec![false; cw * ch];
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    walls[room(0, 0)] = false;
    while let Some(&(cx, cy)) = stack.last() {
        let mut next = [(0usize, 0usize); 4];
        let mut n = 0;
        for (dx, dy) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
            let (nx, ny) = (cx as i64 + dx, cy as i64 + dy);
            if nx >= 0 && ny >= 0 && (nx as usize) < cw && (ny as usize) < ch && !seen[ny as usize * cw + nx as usize] {
                next[n] = (nx as usize, ny as usize);
                n += 1;
            }
        }
        if n == 0 {
            stack.pop();
            continue;
        }
        let (nx, ny) = next[rng.random_range(0..n)];
        seen[ny * cw + nx] = true;
        walls[room(nx, ny)] = false;
        walls[usize::midpoint(room(cx, cy), room(nx, ny))] = false;
        stack.push((nx, ny));
    }
    let start = Pos::new(1, 1);
    let target = Pos::new(to_u32(2 * cw - 1), to_u32(2 * ch - 1));
    let mut maze = Maze::from_walls(w, h, walls, start, target).unwrap_or(template);
    maze.name = String::from("perfect");
    maze
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_obstacles_places_exactly_count_and_stays_solvable() {
        let m = random_obstacles(16, 16, 77, 7).expect("a placement");
        assert_eq!(m.wall_count(), 77);
        assert!(plan::shortest_length(&m).is_some());
        assert_eq!(random_obstacles(16, 16, 77, 7), Some(m), "same seed, same maze");
        assert!(random_obstacles(4, 4, 15, 1).is_none(), "more walls than cells");
        assert!(random_obstacles(4, 4, most_walls(4, 4) + 1, 1).is_none(), "no room left for a path");
        assert_eq!(most_walls(4, 4), 9);
        assert_eq!((random_tries(256), random_tries(1 << 20), random_tries(1 << 30)), (1000, 19, 5));
    }

    #[test]
    fn perfect_maze_connects_every_room() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let m = perfect(21, 15, &mut rng);
        let free = m.cells() - m.wall_count();
        // a spanning tree on 10 x 7 rooms: 70 rooms and 69 passages
        assert_eq!(free, 70 + 69);
        assert!(plan::shortest_length(&m).is_some());
    }
}
