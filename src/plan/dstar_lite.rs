//! D* Lite (Koenig and Likhachev 2002, the basic version of their Figure 3): a search back from
//! the target whose values (`g`, and the one-step lookahead `rhs`) are kept from tick to tick.
//! When the robot senses that a cell changed (a wall it did not know, an obstacle come or
//! gone), only the values that change are repaired; the robot's own moves shift the keys by
//! `k_m` instead of re-sorting the queue. Moves cost 1 between free neighbours; the heuristic is
//! the Manhattan distance from the robot. Where the world is as believed it gives the paths'
//! lengths A* gives (a test holds them equal on every built-in maze and 100 random ones).

use std::collections::BTreeSet;

use super::grid::Belief;

/// No way (as `g` and `rhs`).
const INF: u32 = u32::MAX;

/// A queue key: `[min(g, rhs) + h + k_m; min(g, rhs)]`, compared in order.
type Key = (u64, u64);

/// The planner's state between ticks.
#[derive(Debug, Clone)]
pub struct DStarLite {
    belief: Belief,
    g: Vec<u32>,
    rhs: Vec<u32>,
    /// Each cell's key while it is queued.
    queued: Vec<Option<Key>>,
    queue: BTreeSet<(Key, u32)>,
    k_m: u64,
    start: u32,
    last: u32,
    goal: u32,
    /// Keys popped since the counts were last taken.
    pub popped: u64,
    /// Cells whose `rhs` was worked out again since the counts were last taken.
    pub updated: u64,
}

impl DStarLite {
    /// A planner from `start` to `goal` on `belief`, its first plan made.
    #[must_use]
    pub fn new(belief: Belief, start: u32, goal: u32) -> Self {
        let n = belief.cells();
        let mut d = Self {
            belief,
            g: vec![INF; n],
            rhs: vec![INF; n],
            queued: vec![None; n],
            queue: BTreeSet::new(),
            k_m: 0,
            start,
            last: start,
            goal,
            popped: 0,
            updated: 0,
        };
        d.rhs[goal as usize] = 0;
        let key = d.key(goal);
        d.push(goal, key);
        d.compute();
        d
    }

    /// What the planner believes of the grid.
    #[must_use]
    pub const fn belief(&self) -> &Belief {
        &self.belief
    }

    /// The target it plans to.
    #[must_use]
    pub const fn goal(&self) -> u32 {
        self.goal
    }

    /// Moves from the robot to the target as planned (`None`: no way).
    #[must_use]
    pub fn length(&self) -> Option<u32> {
        let g = self.g[self.start as usize];
        (g != INF).then_some(g)
    }

    /// The robot is on `cell` now.
    pub fn moved_to(&mut self, cell: u32) {
        self.start = cell;
    }

    /// The robot sensed `cells` blocked or free: the values they change are repaired.
    /// Returns whether anything changed.
    pub fn sensed(&mut self, cells: &[(u32, bool)]) -> bool {
        let changed: Vec<u32> = cells.iter().filter(|&&(c, b)| self.belief.set(c, b)).map(|&(c, _)| c).collect();
        if changed.is_empty() {
            return false;
        }
        self.k_m += u64::from(self.belief.heuristic(self.last, self.start));
        self.last = self.start;
        for c in changed {
            // a cell's own edges and its neighbours' edges into it change
            self.update(c);
            self.update_neighbours(c);
        }
        self.compute();
        true
    }

    /// The next move from the robot's cell: to the free neighbour of least `1 + g` (the first in
    /// move order on a tie); `None` where no way is known.
    #[must_use]
    pub fn next_move(&self) -> Option<usize> {
        if self.length().is_none() || self.start == self.goal {
            return None;
        }
        self.belief
            .successors(self.start)
            .filter(|&(_, n)| self.g[n as usize] != INF)
            .min_by_key(|&(m, n)| (self.g[n as usize], m))
            .map(|(m, _)| m)
    }

    /// The plan's cells from the robot to the target: each step to the neighbour of least
    /// `1 + g`, as [`DStarLite::next_move`] chooses (`None`: no way known).
    #[must_use]
    pub fn path(&self) -> Option<Vec<u32>> {
        self.length()?;
        let mut cells = vec![self.start];
        let mut at = self.start;
        while at != self.goal && cells.len() <= self.belief.cells() {
            let (_, n) = self
                .belief
                .successors(at)
                .filter(|&(_, n)| self.g[n as usize] < self.g[at as usize])
                .min_by_key(|&(m, n)| (self.g[n as usize], m))?;
            cells.push(n);
            at = n;
        }
        (at == self.goal).then_some(cells)
    }

    fn key(&self, s: u32) -> Key {
        let best = self.g[s as usize].min(self.rhs[s as usize]);
        if best == INF {
            return (u64::MAX, u64::MAX);
        }
        let best = u64::from(best);
        (best + u64::from(self.belief.heuristic(self.start, s)) + self.k_m, best)
    }

    fn push(&mut self, s: u32, key: Key) {
        if let Some(old) = self.queued[s as usize].take() {
            self.queue.remove(&(old, s));
        }
        self.queue.insert((key, s));
        self.queued[s as usize] = Some(key);
    }

    fn remove(&mut self, s: u32) {
        if let Some(old) = self.queued[s as usize].take() {
            self.queue.remove(&(old, s));
        }
    }

    /// `UpdateVertex`: `rhs(u)` from its neighbours, and `u` queued where it is inconsistent.
    fn update(&mut self, u: u32) {
        self.updated += 1;
        if u != self.goal {
            self.rhs[u as usize] = if self.belief.blocked(u) {
                INF
            } else {
                self.belief.successors(u).map(|(_, n)| self.g[n as usize].saturating_add(1)).min().unwrap_or(INF)
            };
        }
        self.remove(u);
        if self.g[u as usize] != self.rhs[u as usize] {
            let key = self.key(u);
            self.push(u, key);
        }
    }

    /// `ComputeShortestPath`: pops keys until the robot's cell is consistent and no key below
    /// its own is queued.
    fn compute(&mut self) {
        while let Some(&(k_old, u)) = self.queue.first() {
            let start = self.start as usize;
            if k_old >= self.key(self.start) && self.rhs[start] == self.g[start] {
                break;
            }
            self.popped += 1;
            self.queue.pop_first();
            self.queued[u as usize] = None;
            let k_new = self.key(u);
            if k_old < k_new {
                self.push(u, k_new);
            } else if self.g[u as usize] > self.rhs[u as usize] {
                self.g[u as usize] = self.rhs[u as usize];
                self.update_neighbours(u);
            } else {
                self.g[u as usize] = INF;
                self.update(u);
                self.update_neighbours(u);
            }
        }
    }

    /// Updates the cells whose values can depend on `u`'s: its four neighbours, or on a windy
    /// map every cell a move and a push can carry through it ([`Belief::around`]).
    fn update_neighbours(&mut self, u: u32) {
        if self.belief.max_wind() == 0 {
            for m in 0..4 {
                if let Some(n) = self.belief.neighbour(u, m) {
                    self.update(n);
                }
            }
        } else {
            for n in self.belief.around(u) {
                self.update(n);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::{Maze, Pos, format, generate, presets};

    fn planners_on(maze: &Maze) -> (Option<u32>, Option<u32>, Option<u32>) {
        let b = Belief::of(maze);
        let (from, to) = (maze.index(maze.start) as u32, maze.index(maze.target.start()) as u32);
        let bfs = crate::plan::shortest_length(maze).map(|n| n as u32);
        let a = crate::plan::astar::search(&b, from, to).length;
        let d = DStarLite::new(b, from, to).length();
        (bfs, a, d)
    }

    #[test]
    fn a_star_and_d_star_lite_give_the_breadth_first_length_on_every_built_in_and_100_random_mazes() {
        for name in presets::names() {
            let maze = presets::named(name);
            if maze.windy() {
                continue; // the planners plan on the map; the wind is the world's
            }
            let (bfs, a, d) = planners_on(&maze);
            assert_eq!((a, d), (bfs, bfs), "{name}");
        }
        for seed in 1..=100 {
            let maze = generate::random_obstacles(20, 20, 120, seed).expect("a maze");
            let (bfs, a, d) = planners_on(&maze);
            assert_eq!((a, d), (bfs, bfs), "random seed {seed}");
        }
    }

    /// The one tie-break, worked out apart from both planners: breadth-first moves to the target
    /// over the belief's own moves, then from the robot each step the first move in move order
    /// one nearer.
    fn first_shortest_in_move_order(b: &Belief, from: u32, to: u32) -> Option<Vec<u32>> {
        let mut d = vec![u32::MAX; b.cells()];
        d[to as usize] = 0;
        let mut queue = std::collections::VecDeque::from([to]);
        while let Some(v) = queue.pop_front() {
            for u in b.predecessors(v) {
                if d[u as usize] == u32::MAX {
                    d[u as usize] = d[v as usize] + 1;
                    queue.push_back(u);
                }
            }
        }
        let mut cells = vec![from];
        while *cells.last()? != to {
            let at = *cells.last()?;
            let want = d[at as usize].checked_sub(1)?;
            cells.push(b.successors(at).find(|&(_, n)| d[n as usize] == want)?.1);
        }
        Some(cells)
    }

    #[test]
    fn d_star_lite_takes_the_first_shortest_way_in_move_order() {
        // on every built-in (windy too) and 100 random mazes, from the start and from other
        // cells: its path is the reference's (A*'s is as long, its tie-break its search's own)
        let mut mazes: Vec<(String, Maze)> = presets::names().map(|n| (n.to_owned(), presets::named(n))).collect();
        mazes
            .extend((1..=100).map(|seed| {
                (format!("random {seed}"), generate::random_obstacles(20, 20, 120, seed).expect("a maze"))
            }));
        let mut compared = 0;
        for (name, maze) in &mazes {
            let b = Belief::of(maze);
            let to = maze.index(maze.target.start()) as u32;
            let starts = [maze.index(maze.start) as u32].into_iter().chain((0..b.cells() as u32).step_by(37));
            for from in starts.filter(|&c| !b.blocked(c)) {
                let want = first_shortest_in_move_order(&b, from, to);
                let a = crate::plan::astar::path(&b, from, to);
                let d = DStarLite::new(b.clone(), from, to);
                assert_eq!(d.path(), want, "{name}: D* Lite from {from}");
                assert_eq!(a.map(|p| p.len()), want.as_ref().map(Vec::len), "{name}: A* from {from}");
                assert_eq!(
                    d.next_move(),
                    want.as_ref().and_then(|p| p.get(1)).and_then(|&n| (0..4).find(|&m| b.moved(from, m) == Some(n))),
                    "{name}: D* Lite's first move from {from}"
                );
                compared += usize::from(want.is_some());
            }
        }
        assert!(compared > 500, "paths compared: {compared}");
    }

    #[test]
    fn d_star_lite_repairs_to_a_fresh_a_star_after_each_of_a_series_of_changes() {
        let maze = format::parse("map = '''\nS.......\n........\n........\n.......G\n'''", "t", "t").expect("valid");
        let b = Belief::of(&maze);
        let (mut robot, goal) = (0u32, maze.index(maze.target.start()) as u32);
        let mut d = DStarLite::new(b.clone(), robot, goal);
        let mut fresh = b;
        // walls appear and go, the robot moving along its plan between them
        let changes: [&[(u32, u32, bool)]; 5] = [
            &[(1, 0, true), (1, 1, true)],
            &[(1, 2, true)],
            &[(1, 1, false)],
            &[(4, 0, true), (4, 1, true), (4, 2, true)],
            &[(4, 3, true)],
        ];
        for change in changes {
            let cells: Vec<(u32, bool)> =
                change.iter().map(|&(x, y, b)| (maze.index(Pos::new(x, y)) as u32, b)).collect();
            for &(c, blocked) in &cells {
                fresh.set(c, blocked);
            }
            d.sensed(&cells);
            let a = crate::plan::astar::search(&fresh, robot, goal);
            assert_eq!(d.length(), a.length, "after {change:?}");
            if let Some(m) = d.next_move() {
                robot = fresh.neighbour(robot, m).expect("on the grid");
                d.moved_to(robot);
            }
        }
        assert_eq!(d.length(), None, "the last wall closes column 4: no way");
    }

    #[test]
    fn on_a_4x4_grid_g_and_rhs_are_the_hand_computed_distances() {
        // S . . .
        // . # # .     start (0, 0), goal (3, 3); the two walls make (1, 1) and (2, 1) blocked
        // . . . .
        // . . . G
        let maze = format::parse("map = '''\nS...\n.##.\n....\n...G\n'''", "t", "t").expect("valid");
        let b = Belief::of(&maze);
        let mut d = DStarLite::new(b, 0, 15);
        let at = |x: u32, y: u32| (y * 4 + x) as usize;
        // by hand: moves to G; the robot's cell and the cells on its way are consistent
        assert_eq!(d.length(), Some(6));
        assert_eq!((d.g[at(0, 0)], d.rhs[at(0, 0)]), (6, 6));
        assert_eq!((d.g[at(3, 3)], d.rhs[at(3, 3)]), (0, 0));
        assert_eq!(d.g[at(1, 1)], INF, "a wall never gets a value");
        // a wall at (0, 2) and (3, 1): the way left is (0,1)? blocked below; the right one too
        let (w1, w2) = (at(0, 2) as u32, at(3, 1) as u32);
        d.sensed(&[(w1, true), (w2, true)]);
        assert_eq!(d.length(), None, "both ways down are closed");
        assert_eq!(d.rhs[at(0, 0)], INF);
        // (2, 1) opens: down through it, then along row 2: 1 + 1 + 1 + 1 + 1 + 1 = 6 again
        d.sensed(&[(at(2, 1) as u32, false)]);
        assert_eq!(d.length(), Some(6));
        assert_eq!((d.g[at(2, 1)], d.rhs[at(2, 1)]), (3, 3), "(2, 1) is 3 moves from G: (2,2) (3,2) (3,3)");
        assert_eq!(d.next_move(), Some(3), "right, toward (2, 1) along the top");
    }
}
