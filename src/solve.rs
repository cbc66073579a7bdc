//! Value iteration on a world where nothing moves: `Q*` from the model (the moves, the rewards),
//! the table a learner's `Q` should tend to, and its greedy policy (`qmaze solve`).
//!
//! Each sweep backs up every free cell once from the values of the sweep before (synchronous,
//! as the textbooks number sweeps): `Q(s, a) = r(s, a) + γ V(s′)` with `V(s′) = 0` at the
//! target, where the episode ends; `V(s) = max_a Q(s, a)`.

pub mod ordered;

use crate::learn::QTable;
use crate::maze::Pos;
use crate::world::World;

/// What value iteration found.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// `Q*` (each row a state; the target's row and walls' rows stay 0).
    pub q: QTable,
    /// Sweeps made, the last one the sweep that changed no value by more than the tolerance.
    pub sweeps: u32,
    /// The values settled within the sweep budget.
    pub converged: bool,
    /// The discount it was solved at.
    pub gamma: f64,
    /// Found by ordered backups ([`ordered::solve`]) and checked by one sweep, not swept to.
    pub ordered: bool,
}

/// Why a world cannot be solved here.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("value iteration needs a world where nothing moves: {0} has moving obstacles or a moving target")]
pub struct Dynamic(pub String);

/// What move `m` from `cell` does where nothing moves: its reward as the world pays it, the cell
/// it leads to, and whether the episode ends there.
#[must_use]
pub fn outcome(world: &World, cell: u32, m: usize) -> (f64, u32, bool) {
    outcome_to(world, cell, world.next(cell, m))
}

/// What a move from `cell` that entered `to` does: its reward, where the robot is after it, and
/// whether the episode ends there.
#[must_use]
pub fn outcome_to(world: &World, cell: u32, to: u32) -> (f64, u32, bool) {
    let reached = to == world.target_start();
    let (kind, ends) = world.entered(cell, to);
    let reward = world.rewards().of(to == cell, false, reached) + world.rewards().entering(kind);
    (reward, world.landing(cell, to), reached || ends)
}

/// The greedy path of `q` from the start of `world` (a static one), if it reaches the target
/// within as many moves as there are cells.
#[must_use]
pub fn greedy_path(world: &World, q: &QTable) -> Option<Vec<Pos>> {
    let mut path = vec![world.pos(world.start())];
    crate::train::greedy_static(world, q, world.cells(), |c| path.push(world.pos(c))).map(|_| path)
}

/// Whether `cell` has no value to work out: a wall, the target, or a cell that ends the episode.
fn settled(world: &World, cell: u32) -> bool {
    world.maze().is_wall(world.pos(cell)) || cell == world.target_start() || world.kind_of(cell).1
}

/// The Bellman backup of move `m` from `cell` against values `v`: the reward and the discounted
/// value of where it leads, averaged over where it can lead (the move itself, or with the slip's
/// chance either perpendicular, half each; and each over the wind's pushes where they vary).
#[must_use]
pub fn expected_backup(world: &World, cell: u32, m: usize, gamma: f64, v: &[f64]) -> f64 {
    let of = |m: usize| {
        let (cells, n) = world.landings(cell, m);
        let sum: f64 = cells[..n]
            .iter()
            .map(|&to| {
                let (reward, to, done) = outcome_to(world, cell, to);
                reward + if done { 0.0 } else { gamma * v[to as usize] }
            })
            .sum();
        if n == 1 { sum } else { sum / n as f64 }
    };
    let slip = world.slip();
    if slip == 0.0 {
        return of(m);
    }
    (1.0 - slip) * of(m) + slip / 2.0 * (of(crate::world::perpendicular(m, 0)) + of(crate::world::perpendicular(m, 1)))
}

/// Runs value iteration at discount `gamma` until no value changes by more than `tolerance`, or
/// `max_sweeps` sweeps.
///
/// # Errors
/// A world where something moves.
pub fn value_iteration(world: &World, gamma: f64, tolerance: f64, max_sweeps: u32) -> Result<Solution, Dynamic> {
    value_iteration_each(world, gamma, tolerance, max_sweeps, |_, _| {})
}

/// `Q*` to the last bit: value iteration until no value changes at all (as `qmaze solve` does
/// by default), what the live screen's `Q*` view, its "against Q*" line and the lessons read. A
/// tolerance stops before the far cells' values part at a low γ, and their arrows are then noise.
///
/// # Errors
/// A world where something moves.
pub fn exact(world: &World, gamma: f64) -> Result<Solution, Dynamic> {
    value_iteration(world, gamma, 0.0, 100_000)
}

/// [`value_iteration`], telling `each` after every sweep how many sweeps are done and the
/// largest change of that sweep (for a progress line on a large maze).
///
/// # Errors
/// A world where something moves.
pub fn value_iteration_each(
    world: &World,
    gamma: f64,
    tolerance: f64,
    max_sweeps: u32,
    mut each: impl FnMut(u32, f64),
) -> Result<Solution, Dynamic> {
    if world.is_dynamic() {
        return Err(Dynamic(world.maze().name.clone()));
    }
    let cells = world.cells();
    let free: Vec<u32> = (0..cells).map(crate::maze::to_u32).filter(|&c| !settled(world, c)).collect();
    let mut v = vec![0.0; cells];
    let mut rows = vec![[0.0; 4]; cells];
    let mut sweeps = 0;
    let mut converged = false;
    while sweeps < max_sweeps {
        sweeps += 1;
        let mut change = 0.0f64;
        let mut next = v.clone();
        for &c in &free {
            let row = &mut rows[c as usize];
            for (m, q) in row.iter_mut().enumerate() {
                *q = expected_backup(world, c, m, gamma, &v);
            }
            let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            change = change.max((best - v[c as usize]).abs());
            next[c as usize] = best;
        }
        v = next;
        each(sweeps, change);
        if change <= tolerance {
            converged = true;
            break;
        }
    }
    Ok(Solution { q: QTable::from_rows(rows), sweeps, converged, gamma, ordered: false })
}

/// How a learner's table stands against `Q*`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Against {
    /// The share of the free cells (the target's aside) whose greedy move is an optimal one.
    pub optimal_moves: f64,
    /// The largest |Q(s, a) − Q*(s, a)| over those cells.
    pub max_error: f64,
}

impl Solution {
    /// `q` (a table of the same world) against `Q*`.
    #[must_use]
    pub fn against(&self, world: &World, q: &QTable) -> Against {
        let (mut optimal, mut cells, mut max_error) = (0usize, 0usize, 0.0f64);
        for c in 0..crate::maze::to_u32(world.cells()) {
            if settled(world, c) {
                continue;
            }
            let (star, ours) = (self.q.row(c as usize), q.row(c as usize));
            let best = self.q.max(c as usize);
            cells += 1;
            optimal += usize::from((star[q.best(c as usize)] - best).abs() <= 1e-9 * best.abs().max(1.0));
            for a in 0..4 {
                max_error = max_error.max((ours[a] - star[a]).abs());
            }
        }
        Against { optimal_moves: optimal as f64 / cells.max(1) as f64, max_error }
    }

    /// The free cells (the target's aside) whose best moves tie exactly: two or more moves of
    /// the same value to the last bit. Far from the target at a low γ the moves' values differ
    /// by less than an `f64` can hold (γ^d below 2⁻⁵² of the step cost's sum), so they tie
    /// where the true values do not, and no path can be read from them there.
    #[must_use]
    pub fn tied_cells(&self, world: &World) -> usize {
        (0..crate::maze::to_u32(world.cells()))
            .filter(|&c| !settled(world, c))
            .filter(|&c| {
                let (row, best) = (self.q.row(c as usize), self.q.max(c as usize));
                row.iter().filter(|&&v| v == best).count() > 1
            })
            .count()
    }

    /// Whether no move of `cell` can be read from the values: its best moves tie and its value
    /// is, to the last bits, the value of never getting anywhere (`step / (1 − γ)`, γ < 1):
    /// what the goal adds there is below what an `f64` holds beside the step cost's sum, so
    /// the tie is the number's, not the world's (a true tie, two ways as short, keeps its
    /// arrow).
    #[must_use]
    pub fn unresolved(&self, world: &World, cell: u32) -> bool {
        if self.gamma >= 1.0 || settled(world, cell) {
            return false;
        }
        let (row, best) = (self.q.row(cell as usize), self.q.max(cell as usize));
        let nowhere = world.rewards().step / (1.0 - self.gamma);
        row.iter().filter(|&&v| v == best).count() > 1 && (best - nowhere).abs() <= 16.0 * f64::EPSILON * nowhere.abs()
    }

    /// The cells no move can be read from ([`Solution::unresolved`]): `ties` in `solve --json`.
    #[must_use]
    pub fn ties(&self, world: &World) -> usize {
        (0..crate::maze::to_u32(world.cells())).filter(|&c| self.unresolved(world, c)).count()
    }

    /// `V*` of the start.
    #[must_use]
    pub fn value_start(&self, world: &World) -> f64 {
        self.q.max(world.start() as usize)
    }

    /// The greedy path of `Q*` from the start (cells, start first), if it reaches the target
    /// within as many moves as the grid has cells.
    #[must_use]
    pub fn greedy_path(&self, world: &World) -> Option<Vec<Pos>> {
        greedy_path(world, &self.q)
    }

    /// The policy as rows of text: an arrow per free cell, `·` where no move can be read from
    /// the values ([`Solution::unresolved`]), `#` for a wall, `G` for the target.
    #[must_use]
    pub fn policy(&self, world: &World) -> Vec<String> {
        let m = world.maze();
        (0..m.height())
            .map(|y| {
                (0..m.width())
                    .map(|x| {
                        let p = Pos { x: crate::maze::to_u32(x), y: crate::maze::to_u32(y) };
                        let cell = crate::maze::to_u32(y * m.width() + x);
                        if m.is_wall(p) {
                            '#'
                        } else if cell == world.target_start() {
                            'G'
                        } else if world.kind_of(cell).1 {
                            if m.kind(p) == crate::maze::CellKind::Exit { 'E' } else { 'X' }
                        } else if self.unresolved(world, cell) {
                            '·'
                        } else {
                            ['↑', '↓', '←', '→'][self.q.best(cell as usize)]
                        }
                    })
                    .collect()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corridor() -> World {
        let maze = crate::maze::format::parse("map = '''\nS...G\n'''", "t", "t").expect("valid");
        World::new(&maze).expect("world")
    }

    /// Ordered backups against value iteration to the last bit: the same `Q*`, or no answer.
    fn ordered_agrees(world: &World, gamma: f64, what: &str) -> bool {
        match ordered::solve(world, gamma) {
            Some(o) => {
                let swept = exact(world, gamma).expect("static");
                let same =
                    o.q.rows()
                        .iter()
                        .flatten()
                        .zip(swept.q.rows().iter().flatten())
                        .all(|(a, b)| a.to_bits() == b.to_bits());
                assert!(same, "{what} at γ {gamma}: ordered backups differ from value iteration");
                true
            }
            None => false,
        }
    }

    #[test]
    fn ordered_backups_give_value_iterations_q_star_to_the_last_bit() {
        use rand::SeedableRng as _;
        let gammas = [0.1, 0.5, 0.9, 0.99, 1.0];
        let (mut answered, mut tried) = (0, 0);
        let mut worlds: Vec<(String, World)> = crate::maze::presets::names()
            .filter_map(|n| World::new(&crate::maze::presets::named(n)).ok().map(|w| (n.to_owned(), w)))
            .filter(|(_, w)| !w.is_dynamic())
            .collect();
        for seed in 1..=3 {
            let m = crate::maze::generate::random_obstacles(24, 18, 90, seed).expect("a maze");
            worlds.push((format!("random seed {seed}"), World::new(&m).expect("world")));
            let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
            let m = crate::maze::generate::perfect(21, 15, &mut rng);
            worlds.push((format!("perfect seed {seed}"), World::new(&m).expect("world")));
        }
        for (name, w) in &worlds {
            for &g in &gammas {
                tried += 1;
                answered += usize::from(ordered_agrees(w, g, name));
            }
        }
        // it answers on the deterministic worlds (not aima-4x3's slip), and where it answers it
        // is value iteration's answer
        assert!(answered * 10 >= tried * 8, "{answered} of {tried} answered");
        assert!(ordered::solve(&World::new(&crate::maze::presets::named("aima-4x3")).expect("w"), 0.9).is_none());
    }

    #[test]
    fn a_corridor_gives_the_hand_computed_values_in_five_sweeps() {
        let w = corridor();
        let s = value_iteration(&w, 0.5, 1e-12, 100).expect("static");
        // into the target: −1 + 100; then each cell back: −1 + 0.5 × the next
        let v: Vec<f64> = (0..4).map(|c| s.q.max(c)).collect();
        assert_eq!(v, vec![10.625, 23.25, 48.5, 99.0]);
        assert_eq!(s.sweeps, 5, "four sweeps carry the target's value to the start, a fifth changes nothing");
        assert!(s.converged);
        assert_eq!(s.q.row(3)[2], -1.0 + 0.5 * 48.5, "moving back left from the last cell");
        assert_eq!(s.q.row(0)[0], -2.0 + 0.5 * 10.625, "a bump costs the step and the bump");
        assert_eq!(s.policy(&w), vec!["→→→→G".to_owned()]);
        assert_eq!(s.greedy_path(&w).map(|p| p.len() - 1), Some(4));
        assert_eq!(s.value_start(&w), 10.625);
    }

    #[test]
    fn the_optimal_policy_follows_a_shortest_path_on_every_paper_maze() {
        for name in crate::maze::presets::PAPER {
            let maze = crate::maze::presets::named(name);
            let w = World::new(&maze).expect("world");
            let s = value_iteration(&w, 0.99, 1e-9, 10_000).expect("static");
            assert!(s.converged, "{name}");
            let len = s.greedy_path(&w).map(|p| p.len() - 1);
            assert_eq!(len, crate::plan::shortest_length(&maze), "{name}");
        }
    }

    #[test]
    fn with_slip_a_move_is_worth_the_average_of_where_it_can_lead_by_hand() {
        let maze = crate::maze::format::parse("slip = 0.2\nmap = '''\nS.G\n'''", "t", "t").expect("valid");
        let w = World::new(&maze).expect("world");
        let s = value_iteration(&w, 0.5, 1e-12, 1000).expect("static");
        // next to the target, → reaches it 8 times in 10 (−1 + 100); else it slips up or down
        // into the edge (−2) and stays: V = 0.8 × 99 + 0.2 × (−2 + 0.5 V), V = 78.8 / 0.9
        let v1 = 78.8 / 0.9;
        assert!((s.q.max(1) - v1).abs() < 1e-9, "{}", s.q.max(1));
        assert!(s.converged && s.sweeps > 5, "the self-loops take more sweeps than the 3 of a sure world");
    }

    #[test]
    fn q_learning_with_slip_learns_the_values_of_value_iteration_with_the_same_slip() {
        use crate::learn::{Epsilon, Params, Until};
        let src = "slip = 0.2\nmap = '''\nS...\n.#..\n...G\n'''";
        let maze = crate::maze::format::parse(src, "t", "t").expect("valid");
        let w = World::new(&maze).expect("world");
        let star = value_iteration(&w, 0.9, 1e-12, 10_000).expect("static");
        let params = Params {
            alpha: 0.02,
            gamma: 0.9,
            epsilon: Epsilon::fixed(0.3),
            until: Until::Stable,
            stable_episodes: 10_000,
            max_episodes: 6_000,
            ..Params::default()
        };
        let mut t = crate::train::Trainer::new(&maze, params, 5).expect("world");
        let r = t.train();
        assert_eq!(r.episodes, 6_000, "it learns on to its budget");
        for c in 0..crate::maze::to_u32(w.cells()) {
            if maze.is_wall(w.pos(c)) || c == w.target_start() {
                continue;
            }
            let (ours, best) = (t.q().max(c as usize), star.q.max(c as usize));
            assert!((ours - best).abs() <= 0.05 * best.abs(), "cell {c}: {ours} against V* {best}");
        }
    }

    #[test]
    fn the_near_exit_wins_at_a_low_gamma_and_the_far_target_at_a_high_one() {
        let maze = crate::maze::presets::named("exits");
        let w = World::new(&maze).expect("world");
        let near = value_iteration(&w, 0.3, 1e-12, 1000).expect("static");
        assert_eq!(near.greedy_path(&w), None, "γ 0.3: the optimal policy leaves at the +10 exit");
        assert!(near.policy(&w)[2].contains('E'));
        let far = value_iteration(&w, 0.9, 1e-12, 1000).expect("static");
        assert_eq!(far.greedy_path(&w).map(|p| p.len() - 1), Some(8), "γ 0.9: the +100 target, 8 moves away");
        // exits and hazards are worth nothing after them: the value of a move into the exit
        // from beside it is its reward alone, −1 + 10
        let beside = w.maze().index(crate::maze::Pos::new(2, 3));
        assert_eq!(far.q.row(beside)[0], 9.0);
    }

    #[test]
    fn with_slip_the_optimal_path_keeps_away_from_the_cliff() {
        // the cliff with a hazard that ends the episode (the built-in sends the robot back)
        let mut maze = crate::maze::presets::named("cliff");
        maze.on_hazard = crate::maze::OnHazard::End;
        maze.rewards = crate::maze::Rewards::default();
        let w = World::new(&maze).expect("world");
        let sure = value_iteration(&w, 0.99, 1e-12, 10_000).expect("static");
        assert_eq!(sure.greedy_path(&w).map(|p| p.len() - 1), Some(13), "along the edge");
        maze.slip = 0.2;
        let w = World::new(&maze).expect("world");
        let noisy = value_iteration(&w, 0.99, 1e-12, 10_000).expect("static");
        let path = noisy.greedy_path(&w).expect("it reaches the target");
        assert_eq!(path.len() - 1, 15, "two rows up, out of the slips' reach");
        // up from S and down into G, and between them never on the row beside the cliff
        assert!(path[2..path.len() - 2].iter().all(|p| p.y <= 1), "{path:?}");
    }

    #[test]
    fn q_learning_comes_within_a_millionth_of_q_star_on_open_given_enough_episodes() {
        use crate::learn::{Epsilon, Params, Until};
        let maze = crate::maze::presets::named("open");
        let w = World::new(&maze).expect("world");
        let star = value_iteration(&w, 0.9, 1e-12, 10_000).expect("static");
        // every pair tried again and again: a random walk (ε 1), learning at α 0.5
        let params = Params {
            alpha: 0.5,
            gamma: 0.9,
            epsilon: Epsilon::fixed(1.0),
            until: Until::Stable,
            stable_episodes: 10_000,
            max_episodes: 400,
            ..Params::default()
        };
        let mut t = crate::train::Trainer::new(&maze, params, 7).expect("world");
        t.train();
        let a = star.against(&w, t.q());
        assert!(a.max_error < 1e-6, "max |Q − Q*| = {}", a.max_error);
        assert_eq!(a.optimal_moves, 1.0);
    }

    #[test]
    fn at_gamma_1_v_star_is_the_goal_less_the_moves_to_it_exactly_on_every_paper_maze() {
        for name in crate::maze::presets::PAPER {
            let maze = crate::maze::presets::named(name);
            let w = World::new(&maze).expect("world");
            let to_goal = crate::plan::distances(&maze, maze.target.start());
            let far = to_goal.iter().filter(|&&d| d != crate::plan::UNREACHABLE).max().copied().unwrap_or(0);
            // as many sweeps as the farthest cell is moves away settle every cell that can reach
            // the target (a walled-in cell cannot: at γ 1 its value falls without end)
            let s = value_iteration(&w, 1.0, 0.0, far).expect("static");
            for c in 0..crate::maze::to_u32(w.cells()) {
                let d = to_goal[c as usize];
                if d == crate::plan::UNREACHABLE || d == 0 {
                    continue;
                }
                // each move costs 1, the last one pays 100: V* = 100 − d, to the last bit
                assert_eq!(s.q.max(c as usize), 100.0 - f64::from(d), "{name}, cell {c}");
            }
        }
    }

    #[test]
    fn a_table_stands_against_q_star_cell_by_cell() {
        let w = corridor();
        let s = value_iteration(&w, 0.5, 1e-12, 100).expect("static");
        assert_eq!(s.against(&w, &s.q), Against { optimal_moves: 1.0, max_error: 0.0 });
        let empty = QTable::new(w.states());
        let a = s.against(&w, &empty);
        // an empty table's first move, up, is a bump: optimal nowhere; the error is Q*'s largest
        assert_eq!(a, Against { optimal_moves: 0.0, max_error: 99.0 });
    }

    #[test]
    fn a_moving_world_is_refused_by_name() {
        let maze = crate::maze::presets::named("moving-obstacles");
        let err = value_iteration(&World::new(&maze).expect("world"), 0.9, 1e-9, 10).expect_err("dynamic");
        assert!(err.to_string().contains("moving-obstacles"), "{err}");
    }
}
