//! The textbooks' worlds, exactly as the books define them, and their figures rerun.

use qmaze::learn::{Algorithm, Epsilon, Params};
use qmaze::maze::presets;
use qmaze::textbook;
use qmaze::train::Trainer;

#[test]
fn the_cliff_is_the_books_and_gives_its_figure_6_4() {
    // the world: a step into the cliff costs 100 and sends the robot back; every other step 1
    let maze = presets::named("cliff");
    let world = qmaze::world::World::new(&maze).expect("world");
    let mut st = world.initial();
    let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(1);
    let right = 3; // from S, right is the first cliff cell
    let o = world.step(&mut st, right, &mut rng);
    assert_eq!((o.reward, o.ended, o.to), (-100.0, false, world.start()), "into the cliff: -100, back to S");
    let up = 0;
    let o = world.step(&mut st, up, &mut rng);
    assert_eq!((o.reward, o.ended), (-1.0, false));
    let o = world.step(&mut st, 2, &mut rng); // left, into the edge: stays, -1 only
    assert_eq!((o.reward, o.bumped), (-1.0, true));
    // Figure 6.4: online return over episodes 100-500, 100 seeds; an independent implementation
    // of the book's world gives -50.0 (Q-learning) and -27.8 (SARSA); the book's plot reads
    // about -50 and -25
    let fig = textbook::cliff(100).expect("the built-in world");
    let (q, sarsa) = (fig.q, fig.sarsa);
    eprintln!("Figure 6.4, 100 seeds: Q-learning {q}, SARSA {sarsa}");
    assert!((q.mean - -50.0).abs() <= 2.0 + 2.0 * q.se, "Q-learning {q}");
    assert!((sarsa.mean - -28.0).abs() <= 2.0 + 2.0 * sarsa.se, "SARSA {sarsa}");
    assert!(sarsa.mean > q.mean + 10.0, "SARSA's safe path pays more while exploring");
    assert!(fig.paths[0].iter().all(|&p| p == Some(13)), "Q-learning's greedy path is the edge on every seed");
    let report = fig.figure();
    assert!(report.rows.iter().all(|r| r.holds), "{:?}", report.rows);
}

#[test]
fn the_windy_grid_world_gives_its_figure_6_3() {
    // SARSA, α 0.5, ε 0.1, γ 1, Q₀ = 0: episodes completed in 8 000 time steps; an independent
    // implementation of the book's world gives 161 (143 to 175) over 50 seeds, the book's one
    // run about 170
    let fig = textbook::windy(60).expect("the built-in world");
    let done: Vec<f64> = fig.completed.iter().map(|&c| c as f64).collect();
    let e = textbook::Estimate::of(&done);
    eprintln!("Figure 6.3, 60 seeds: {e} episodes");
    assert!((150.0 - 2.0 * e.se..=175.0 + 2.0 * e.se).contains(&e.mean), "{e}");
    assert_eq!(fig.shortest, Some(15));
    let last = fig.curve.last().copied().unwrap_or(0.0);
    assert!((last - e.mean).abs() < 1e-9, "the curve ends at the episodes completed");
    assert!(fig.curve.windows(2).all(|w| w[0] <= w[1]), "episodes completed only grow");
    // the slope grows: more episodes in the last 2 000 steps than in the first 2 000
    let k = fig.curve.len() / 4;
    assert!(fig.curve[fig.curve.len() - 1] - fig.curve[fig.curve.len() - 1 - k] > 3.0 * fig.curve[k]);
}

#[test]
fn dyna_q_on_the_dyna_maze_gives_its_figure_8_2() {
    // the first episode whose mean over seeds is 20 steps or fewer: the book's figure reads
    // about 25, 5 and 3 for n = 0, 5 and 50
    for (n, book) in [(0, 25.0), (5, 5.0), (50, 3.0)] {
        let fig = textbook::dyna(n, 30).expect("the built-in world");
        assert_eq!(fig.cut, 0, "n = {n}: the book's episodes run to the goal");
        let at = fig.short_at.expect("learned within 50 episodes") as f64;
        eprintln!("Figure 8.2, 30 seeds: n = {n}, episode {at}");
        assert!((at - book).abs() <= 0.3 * book, "n = {n}: episode {at}, the book about {book}");
    }
}

#[test]
fn on_the_books_cliff_q_learning_walks_the_edge_and_sarsa_keeps_away() {
    let maze = presets::named("cliff");
    let params = |algorithm| Params {
        algorithm,
        alpha: 0.5,
        gamma: 1.0,
        epsilon: Epsilon::fixed(0.1),
        max_episodes: 500,
        until: qmaze::learn::Until::Stable,
        ..Params::default()
    };
    let mut sarsa_safe = 0;
    for seed in 1..=10 {
        let q = Trainer::new(&maze, params(Algorithm::Q), seed).expect("world").train();
        assert_eq!(q.path_length, Some(13), "seed {seed}: Q-learning's path along the edge");
        let s = Trainer::new(&maze, params(Algorithm::Sarsa), seed).expect("world").train();
        sarsa_safe += usize::from(s.path_length.is_some_and(|l| l > 13));
    }
    assert!(sarsa_safe >= 7, "SARSA keeps away from the edge on {sarsa_safe} of 10 seeds");
}

#[test]
fn on_hazard_reads_writes_and_is_refused_at_its_place_when_unknown() {
    use qmaze::maze::{OnHazard, format};
    let src = "on_hazard = \"restart\"\nmap = '''\nSXG\n...\n'''\n";
    let m = format::parse(src, "m.toml", "m").expect("a maze");
    assert_eq!(m.on_hazard, OnHazard::Restart);
    assert_eq!(format::parse(&format::write(&m), "again", "m").expect("round trip").on_hazard, OnHazard::Restart);
    let old = format::parse("hazard_ends = false\nmap = '''\nSXG\n'''\n", "m.toml", "m").expect("a maze");
    assert_eq!(old.on_hazard, OnHazard::Stay, "the older spelling still reads");
    let e = format::parse("on_hazard = \"fly\"\nmap = '''\nSXG\n'''\n", "m.toml", "m").unwrap_err().to_string();
    assert!(e.starts_with("m.toml:1:13: on_hazard is end, restart or stay"), "{e}");
    // restart on a hand-made world: S X G over a free row; into X costs its reward, back to S
    let w = qmaze::world::World::new(&m).expect("world");
    let mut st = w.initial();
    let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(1);
    let o = w.step(&mut st, 3, &mut rng);
    assert_eq!((o.to, o.ended, o.reward), (w.start(), false, -1.0 - 100.0));
    // value iteration: the move into X is worth its reward and the start's value after it
    let s = qmaze::solve::value_iteration(&w, 0.9, 1e-12, 10_000).expect("static");
    let v_start = s.q.max(w.start() as usize);
    assert!((s.q.get(w.start() as usize, 3) - (-101.0 + 0.9 * v_start)).abs() < 1e-9);
    assert_eq!(s.greedy_path(&w).map(|p| p.len() - 1), Some(4), "round by the free row, not through X");
}

/// Russell and Norvig's 4 × 3 world (AIMA, Figures 17.1–17.3): value iteration at γ 1 gives the
/// book's utilities to three decimals and its optimal policy.
#[test]
fn the_aima_4x3_world_gives_the_books_utilities_and_policy() {
    // the book's Figure 17.3 (textbook::AIMA_UTILITIES), every free cell, to three decimals
    let fig = textbook::aima().expect("the built-in world");
    assert_eq!(fig.utilities.len(), 9);
    for &((x, y), book, v) in &fig.utilities {
        assert!((v - book).abs() < 0.0005, "({x}, {y}): {v:.4}, the book {book}");
    }
    // Figure 17.2: right along the top, up the left side, left along the bottom (the long way
    // round the -1 from the bottom-right corner)
    assert_eq!(fig.policy, ["→→→G", "↑#↑X", "↑←←←"]);
    assert!(fig.figure().rows.iter().all(|r| r.holds));
}

#[test]
fn the_dyna_maze_is_the_books() {
    // Sutton and Barto's Example 8.1: 9 x 6, seven wall cells, 0 a step and +1 at the goal
    let maze = presets::named("dyna-maze");
    assert_eq!((maze.width(), maze.height(), maze.wall_count()), (9, 6, 7));
    assert_eq!((maze.rewards.step, maze.rewards.bump, maze.rewards.goal), (0.0, 0.0, 1.0));
    assert_eq!(qmaze::plan::shortest_length(&maze), Some(14), "the book's 14-step path");
    let world = qmaze::world::World::new(&maze).expect("a world");
    let s = qmaze::solve::value_iteration(&world, 0.95, 0.0, 1000).expect("static");
    assert!((s.value_start(&world) - 0.95f64.powi(13)).abs() < 1e-12, "V*(start) = γ^13");
    assert_eq!(s.greedy_path(&world).map(|p| p.len() - 1), Some(14));
}

#[test]
fn dyna_q_is_improved_q_learning_with_its_memory_alone() {
    use qmaze::learn::{Improvements, PlanningOrder, Shaping};
    let maze = presets::named("dyna-maze");
    let book = |algorithm, improved| Params {
        algorithm,
        alpha: 0.1,
        gamma: 0.95,
        epsilon: Epsilon::fixed(0.1),
        max_episodes: 30,
        improved,
        ..Params::default()
    };
    // whatever improved's other parts are set to, dyna-q runs without them
    let set = Improvements { planning: 5, planning_order: PlanningOrder::Priority, ..Improvements::default() };
    let memory_alone =
        Improvements { shaping: Shaping::Off, adaptive: false, planning_order: PlanningOrder::Random, ..set };
    for seed in 1..=3 {
        let mut dyna = Trainer::new(&maze, book(Algorithm::DynaQ, set), seed).expect("world");
        let mut improved = Trainer::new(&maze, book(Algorithm::Improved, memory_alone), seed).expect("world");
        let (a, b) = (dyna.train(), improved.train());
        assert_eq!(dyna.q(), improved.q(), "seed {seed}: the same table");
        assert_eq!((a.steps, a.backups), (b.steps, b.backups));
        assert!(a.backups > 5 * a.steps, "five planning updates a step beside the real one");
        assert_eq!(a.algorithm, "dyna-q");
        assert!(a.improved.as_deref().is_some_and(|r| r.contains("5 planning updates per step, drawn at random")));
    }
    assert_eq!(Algorithm::DynaQ.title(), "Dyna-Q");
}

/// A cell as `(x, y)`.
type Cell = (u32, u32);

/// A 3 x 3 world with wind 0, 1, 2 by column, the goal at the top right.
const WINDY_3X3: &str =
    "wind = [0, 1, 2]\nmap = '''\n..G\n...\nS..\n'''\n[rewards]\nstep = -1.0\nbump = -5.0\ngoal = 10.0\n";

#[test]
fn wind_pushes_up_by_the_column_the_move_starts_from_on_a_hand_computed_world() {
    use qmaze::maze::Pos;
    let maze = qmaze::maze::format::parse(WINDY_3X3, "w.toml", "w").expect("valid");
    let world = qmaze::world::World::new(&maze).expect("world");
    // by hand: the move (stopped by the edge), then the push of the column it started from,
    // stopped by the edge; each cell's moves up, down, left, right
    let hand: [(Cell, [Cell; 4]); 9] = [
        ((0, 0), [(0, 0), (0, 1), (0, 0), (1, 0)]),
        ((0, 1), [(0, 0), (0, 2), (0, 1), (1, 1)]),
        ((0, 2), [(0, 1), (0, 2), (0, 2), (1, 2)]),
        ((1, 0), [(1, 0), (1, 0), (0, 0), (2, 0)]),
        ((1, 1), [(1, 0), (1, 1), (0, 0), (2, 0)]),
        ((1, 2), [(1, 0), (1, 1), (0, 1), (2, 1)]),
        ((2, 0), [(2, 0), (2, 0), (1, 0), (2, 0)]),
        ((2, 1), [(2, 0), (2, 0), (1, 0), (2, 0)]),
        ((2, 2), [(2, 0), (2, 0), (1, 0), (2, 0)]),
    ];
    let goal = Pos::new(2, 0);
    for ((x, y), moves) in hand {
        let from = maze.index(Pos::new(x, y)) as u32;
        for (m, (tx, ty)) in moves.into_iter().enumerate() {
            let to = Pos::new(tx, ty);
            assert_eq!(world.pos(world.next(from, m)), to, "({x}, {y}) move {m}");
            // the reward: the step, a bump where the robot stayed, the goal where it got there
            let (reward, _, done) = qmaze::solve::outcome(&world, from, m);
            let want = -1.0 + if to == Pos::new(x, y) { -5.0 } else { 0.0 } + if to == goal { 10.0 } else { 0.0 };
            assert_eq!((reward, done), (want, to == goal), "({x}, {y}) move {m}");
        }
    }
    // the shortest way is with the wind: S (0, 2) right to (1, 2), right (pushed) to (2, 1),
    // then up (pushed) to the goal: 3 moves, where the calm map needs 4
    assert_eq!(qmaze::plan::shortest_length(&maze), Some(3));
    let to_goal = qmaze::plan::distances_to(&maze, goal);
    assert_eq!(to_goal[maze.index(Pos::new(1, 2))], 2, "(1, 2) right is pushed to (2, 1), one move from G");
    assert_eq!(to_goal[maze.index(Pos::new(1, 1))], 1, "(1, 1) right is pushed straight into G");
    let solved = qmaze::solve::value_iteration(&world, 1.0, 0.0, 100).expect("static");
    assert_eq!(solved.value_start(&world), -1.0 - 1.0 + 9.0, "V*(S) = two steps, then the goal's");
}

#[test]
fn noisy_wind_varies_the_push_by_one_with_equal_chance() {
    use qmaze::maze::Pos;
    let src = WINDY_3X3.replace("wind = [0, 1, 2]", "wind = [0, 1, 2]\nwind_noise = true");
    let maze = qmaze::maze::format::parse(&src, "w.toml", "w").expect("valid");
    let world = qmaze::world::World::new(&maze).expect("world");
    assert!(world.gusty() && !world.plain());
    let cell = |x, y| maze.index(Pos::new(x, y)) as u32;
    // from (1, 2) moving right to (2, 2): a push of 0, 1 or 2 up
    let (to, n) = world.landings(cell(1, 2), 3);
    assert_eq!((to, n), ([cell(2, 2), cell(2, 1), cell(2, 0)], 3));
    // no wind in column 0: no noise
    assert_eq!(world.landings(cell(0, 2), 3).1, 1);
    // a step draws one of the three, each about a third of the time
    let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(1);
    let mut seen = [0u32; 3];
    for _ in 0..30_000 {
        let mut st = world.initial();
        st.robot = cell(1, 2);
        let o = world.step(&mut st, 3, &mut rng);
        seen[to.iter().position(|&c| c == o.to).expect("one of the three")] += 1;
    }
    assert!(seen.iter().all(|&k| (9_000..11_000).contains(&k)), "{seen:?}");
    // value iteration averages the three
    let solved = qmaze::solve::value_iteration(&world, 0.9, 0.0, 10_000).expect("static");
    let v = |c: u32| solved.q.row(c as usize).iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let right = qmaze::solve::expected_backup(&world, cell(1, 2), 3, 0.9, &(0..9).map(&v).collect::<Vec<_>>());
    let by_hand = ((-1.0 + 0.9 * v(cell(2, 2))) + (-1.0 + 0.9 * v(cell(2, 1))) + (-1.0 + 10.0)) / 3.0;
    assert!((right - by_hand).abs() < 1e-12, "{right} against {by_hand}");
}

#[test]
fn bad_wind_is_refused_at_its_line_and_column() {
    let bad = [
        ("wind = [0, 1]\nmap = '''\nS.G\n'''\n", "1:8", "wind has 2 columns, the map 3"),
        ("wind = [0, 7, 0]\nmap = '''\nS.G\n'''\n", "1:12", "a column's wind is from 0 to 1 (the map's height), not 7"),
        ("wind = [0, -1, 0]\nmap = '''\nS.G\n'''\n", "1:12", "not -1"),
        ("wind_noise = true\nmap = '''\nS.G\n'''\n", "1:14", "wind_noise needs a wind"),
    ];
    for (src, at, says) in bad {
        let e = qmaze::maze::format::parse(src, "w.toml", "w").expect_err(src).to_string();
        assert!(e.contains(&format!("w.toml:{at}")) && e.contains(says), "{src}: {e}");
    }
}

#[test]
fn wind_is_written_back_and_read_the_same() {
    let src = WINDY_3X3.replace("wind = [0, 1, 2]", "wind = [0, 1, 2]\nwind_noise = true");
    let maze = qmaze::maze::format::parse(&src, "w.toml", "w").expect("valid");
    let again = qmaze::maze::format::parse(&qmaze::maze::format::write(&maze), "w.toml", "w").expect("valid");
    assert_eq!((again.wind.clone(), again.wind_noise), (vec![0, 1, 2], true));
    assert_eq!(again, maze);
}

#[test]
fn the_windy_grid_world_is_the_books() {
    // Sutton and Barto's Example 6.5: 7 x 10, S and G on the fourth row, seven columns apart
    let maze = presets::named("windy");
    assert_eq!((maze.width(), maze.height(), maze.wall_count()), (10, 7, 0));
    assert_eq!(maze.wind, [0, 0, 0, 1, 1, 1, 2, 2, 1, 0]);
    assert_eq!((maze.start, maze.target.start()), (qmaze::maze::Pos::new(0, 3), qmaze::maze::Pos::new(7, 3)));
    assert_eq!((maze.rewards.step, maze.rewards.bump, maze.rewards.goal), (-1.0, 0.0, 0.0));
    assert_eq!(qmaze::plan::shortest_length(&maze), Some(15), "the book's 15-move path");
    let world = qmaze::world::World::new(&maze).expect("a world");
    let s = qmaze::solve::value_iteration(&world, 1.0, 0.0, 1000).expect("static");
    assert_eq!(s.value_start(&world), -15.0, "-1 for each of the 15 steps");
    assert_eq!(s.greedy_path(&world).map(|p| p.len() - 1), Some(15));
}

#[test]
fn on_hazard_on_a_hand_computed_3x3_world_every_move_of_every_cell() {
    use qmaze::maze::{OnHazard, Pos};
    // S . .
    // . X .   the hazard in the middle, the default rewards: step -1, bump -1 more,
    // . . G   hazard -100 more, goal +100 more
    let src = "map = '''\nS..\n.X.\n..G\n'''\n";
    // by hand: where each cell's moves up, down, left, right lead (the edge keeps the robot)
    let hand: [(Cell, [Cell; 4]); 9] = [
        ((0, 0), [(0, 0), (0, 1), (0, 0), (1, 0)]),
        ((1, 0), [(1, 0), (1, 1), (0, 0), (2, 0)]),
        ((2, 0), [(2, 0), (2, 1), (1, 0), (2, 0)]),
        ((0, 1), [(0, 0), (0, 2), (0, 1), (1, 1)]),
        ((1, 1), [(1, 0), (1, 2), (0, 1), (2, 1)]),
        ((2, 1), [(2, 0), (2, 2), (1, 1), (2, 1)]),
        ((0, 2), [(0, 1), (0, 2), (0, 2), (1, 2)]),
        ((1, 2), [(1, 1), (1, 2), (0, 2), (2, 2)]),
        ((2, 2), [(2, 1), (2, 2), (1, 2), (2, 2)]),
    ];
    let (hazard, goal, start) = (Pos::new(1, 1), Pos::new(2, 2), Pos::new(0, 0));
    for (mode, name) in [(OnHazard::End, "end"), (OnHazard::Restart, "restart"), (OnHazard::Stay, "stay")] {
        let src = format!("on_hazard = \"{name}\"\n{src}");
        let maze = qmaze::maze::format::parse(&src, "h.toml", "h").expect("valid");
        assert_eq!(maze.on_hazard, mode);
        let world = qmaze::world::World::new(&maze).expect("world");
        let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(1);
        for ((x, y), moves) in hand {
            let from = Pos::new(x, y);
            // the robot never acts from the goal, nor from a hazard that ends or sends it back
            if from == goal || from == hazard && mode != OnHazard::Stay {
                continue;
            }
            for (m, (tx, ty)) in moves.into_iter().enumerate() {
                let to = Pos::new(tx, ty);
                let (reward, landing, done) = if to == from {
                    (-2.0, to, false)
                } else if to == goal {
                    (99.0, to, true)
                } else if to == hazard {
                    match mode {
                        OnHazard::End => (-101.0, to, true),
                        OnHazard::Restart => (-101.0, start, false),
                        OnHazard::Stay => (-101.0, to, false),
                    }
                } else {
                    (-1.0, to, false)
                };
                let cell = maze.index(from) as u32;
                // the model value iteration reads
                let (r, l, d) = qmaze::solve::outcome(&world, cell, m);
                assert_eq!((r, world.pos(l), d), (reward, landing, done), "{name}: {from} move {m}");
                // and the world's own tick, from a robot put on that cell
                let mut st = world.initial();
                st.robot = cell;
                let o = world.step(&mut st, m, &mut rng);
                assert_eq!((o.reward, world.pos(o.to), o.ended), (reward, landing, done), "{name}: {from} move {m}");
            }
        }
    }
}
