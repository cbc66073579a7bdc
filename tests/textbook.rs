//! The textbooks' worlds, exactly as the books define them, and their figures rerun.

use qmaze::learn::{Algorithm, Epsilon, Params};
use qmaze::maze::presets;
use qmaze::train::Trainer;

/// Mean online return over episodes `from..=to` of `algorithm` on the built-in cliff, over
/// `seeds` seeds (α 0.5, ε 0.1, γ 1, as the book's Figure 6.4), and its standard error.
fn cliff_return(algorithm: Algorithm, seeds: u64, from: u64, to: u64) -> (f64, f64) {
    let maze = presets::named("cliff");
    let params = Params {
        algorithm,
        alpha: 0.5,
        gamma: 1.0,
        epsilon: Epsilon::fixed(0.1),
        max_episodes: u64::MAX,
        // the book's episodes run to the goal, however long
        step_cap: Some(1_000_000),
        ..Params::default()
    };
    let means: Vec<f64> = (1..=seeds)
        .map(|seed| {
            let mut t = Trainer::new(&maze, params, seed).expect("world");
            let mut sum = 0.0;
            let mut n = 0.0;
            for k in 1..=to {
                let s = t.run_episode();
                assert!(!s.cut_off || k < from, "episode {k} of seed {seed} was cut off");
                if k >= from {
                    sum += s.ret;
                    n += 1.0;
                }
            }
            sum / n
        })
        .collect();
    let mean = means.iter().sum::<f64>() / means.len() as f64;
    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (means.len() as f64 - 1.0);
    (mean, (var / means.len() as f64).sqrt())
}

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
    let (q, q_err) = cliff_return(Algorithm::Q, 100, 100, 500);
    let (sarsa, s_err) = cliff_return(Algorithm::Sarsa, 100, 100, 500);
    eprintln!("Figure 6.4, 100 seeds: Q-learning {q:.2} ± {q_err:.2}, SARSA {sarsa:.2} ± {s_err:.2}");
    assert!((q - -50.0).abs() <= 2.0 + 2.0 * q_err, "Q-learning {q:.1} ± {q_err:.1}");
    assert!((sarsa - -28.0).abs() <= 2.0 + 2.0 * s_err, "SARSA {sarsa:.1} ± {s_err:.1}");
    assert!(sarsa > q + 10.0, "SARSA's safe path pays more while exploring");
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
    let maze = presets::named("aima-4x3");
    let world = qmaze::world::World::new(&maze).expect("world");
    let solved = qmaze::solve::value_iteration(&world, 1.0, 1e-12, 100_000).expect("static");
    assert!(solved.converged);
    // the book's Figure 17.3, row by row from the top (None: the wall; the terminals' own
    // utilities, +1 and -1, are the rewards of entering them here)
    let book: [[Option<f64>; 4]; 3] = [
        [Some(0.812), Some(0.868), Some(0.918), None],
        [Some(0.762), None, Some(0.660), None],
        [Some(0.705), Some(0.655), Some(0.611), Some(0.388)],
    ];
    for (y, row) in book.iter().enumerate() {
        for (x, want) in row.iter().enumerate() {
            let Some(want) = want else { continue };
            let p = qmaze::maze::Pos::new(x as u32, y as u32);
            let v = solved.q.row(maze.index(p)).iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert!((v - want).abs() < 0.0005, "({x}, {y}): {v:.4}, the book {want}");
        }
    }
    // Figure 17.2: right along the top, up the left side, left along the bottom (the long way
    // round the -1 from the bottom-right corner)
    assert_eq!(solved.policy(&world), ["→→→G", "↑#↑X", "↑←←←"]);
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
