//! Learning: the defaults converge to the shortest path on every paper maze and on solvable
//! mazes up to 64 x 64; the world's invariants hold; Q-values stay finite.

use proptest::prelude::*;
use qmaze::learn::{Algorithm, Params};
use qmaze::maze::{Maze, generate, presets};
use qmaze::metrics::Smoothness;
use qmaze::train::Trainer;
use qmaze::world::World;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

#[test]
fn every_paper_maze_converges_to_the_shortest_path_with_the_defaults() {
    for name in presets::PAPER {
        for algorithm in Algorithm::OWN {
            let r = Trainer::new(&presets::named(name), Params { algorithm, ..Params::default() }, 1)
                .expect("world")
                .train();
            assert!(r.converged, "{name} {algorithm}: {r:?}");
            assert_eq!(r.path_length, r.shortest_length, "{name} {algorithm}");
            assert_ne!(r.smoothness, Smoothness::Winding);
            let fewest = r.fewest_turns.expect("a static maze has a path of fewest turns");
            let turns = r.turns.expect("a converged run's path has its turns counted");
            assert!(turns >= fewest, "no path has fewer turns than the fewest");
        }
    }
}

#[test]
fn defaults_converge_on_solvable_64_by_64_mazes() {
    let mut mazes: Vec<Maze> =
        [0, 800, 1200].iter().filter_map(|&walls| generate::random_obstacles(64, 64, walls, walls as u64)).collect();
    mazes.push(generate::perfect(64, 64, &mut Xoshiro256PlusPlus::seed_from_u64(3)));
    assert_eq!(mazes.len(), 4);
    for maze in &mazes {
        let r = Trainer::new(maze, Params::default(), 1).expect("world").train();
        assert!(r.converged, "{} walls: {r:?}", maze.wall_count());
        assert_eq!(r.path_length, r.shortest_length);
    }
}

#[test]
fn improved_q_learning_converges_in_fewer_steps_on_the_paper_mazes() {
    let mut fewer = 0;
    for name in presets::PAPER {
        let run = |algorithm| {
            Trainer::new(&presets::named(name), Params { algorithm, ..Params::default() }, 4).expect("world").train()
        };
        if run(Algorithm::Improved).steps < run(Algorithm::Q).steps {
            fewer += 1;
        }
    }
    assert!(fewer >= 4, "improved took fewer real steps on {fewer} of 5 mazes");
}

#[test]
fn moving_targets_are_learned_and_reported() {
    for name in ["moving-target", "evading-target", "wandering-target"] {
        let r = Trainer::new(&presets::named(name), Params::default(), 1).expect("world").train();
        assert!(r.stable, "{name}: {r:?}");
        assert!(r.states > 256, "{name}: the state includes the target's cell");
        assert!(r.fewest_turns.is_none(), "turns are not classed for a moving target");
        assert_ne!(r.smoothness, Smoothness::Smooth, "{name}: turns are not classed, so never smooth");
        if let (Some(len), Some(best)) = (r.path_length, r.shortest_length) {
            assert!(len >= best, "{name}: no path beats the fewest moves to catch it");
            assert_eq!(r.converged, len == best, "{name}: converged means the shortest catch");
        }
    }
}

#[test]
fn a_catch_longer_than_the_shortest_is_stable_not_converged() {
    // seed 1 on moving-target settles on a 47-move catch where 26 moves can do
    let r = Trainer::new(&presets::named("moving-target"), Params::default(), 1).expect("world").train();
    assert_eq!((r.path_length, r.shortest_length), (Some(47), Some(26)));
    assert!(r.stable && !r.converged);
    assert_eq!(r.smoothness, Smoothness::Winding);
}

#[test]
fn a_budget_that_runs_out_is_reported_not_looped_on() {
    let p = Params { max_steps: 10_000, ..Params::default() };
    let r = Trainer::new(&presets::named("zigzag-close"), p, 1).expect("world").train();
    assert!(!r.converged);
    assert!(r.steps <= 10_000 + r.steps / r.episodes.max(1) + 20 * 256, "stops within an episode of the budget");
    assert_eq!(r.smoothness, Smoothness::NoConvergence);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Whatever it does, the robot is never in a wall, and Q stays finite, at any α and γ.
    #[test]
    fn the_world_never_puts_the_robot_in_a_wall(
        seed in any::<u64>(),
        name in prop::sample::select(presets::names().collect::<Vec<_>>()),
        alpha in 0.01f64..=1.0,
        gamma in 0.0f64..=1.0,
        algorithm in prop::sample::select(Algorithm::OWN.to_vec()),
    ) {
        let maze = presets::named(name);
        let p = Params { algorithm, alpha, gamma, max_episodes: 3, step_cap: Some(400), ..Params::default() };
        let mut t = Trainer::new(&maze, p, seed).expect("world");
        for _ in 0..1200 {
            let tick = t.step();
            let st = t.state();
            prop_assert!(!maze.is_wall(t.world().pos(st.robot)));
            prop_assert!(!maze.is_wall(t.world().pos(st.target.cell)));
            for o in &st.obstacles {
                prop_assert!(!maze.is_wall(t.world().pos(o.cell)));
            }
            prop_assert!(tick.update.new.is_finite());
        }
        prop_assert!(t.q().all_finite());
    }

    #[test]
    fn the_same_seed_gives_the_same_episodes(seed in any::<u64>(), name in prop::sample::select(vec!["moving-obstacles", "wandering-target", "open"])) {
        let maze = presets::named(name);
        let p = Params { max_episodes: 5, ..Params::default() };
        let run = || {
            let mut t = Trainer::new(&maze, p, seed).expect("world");
            let stats: Vec<_> = (0..5).map(|_| t.run_episode()).collect();
            (stats, t.q().clone())
        };
        prop_assert_eq!(run(), run());
    }
}

#[test]
fn worlds_build_for_every_built_in_maze() {
    for name in presets::names() {
        assert!(World::new(&presets::named(name)).is_ok(), "{name}");
    }
}

/// `maze` with the rewards of `reading`.
fn read_as(name: &str, reading: qmaze::maze::reading::Reading) -> Maze {
    let mut m = presets::named(name);
    m.rewards = reading.rewards();
    m
}

#[test]
fn under_the_stable_rule_a_winding_path_can_be_the_result_and_is_classed_winding() {
    use qmaze::learn::Until;
    use qmaze::maze::reading::Reading;
    let maze = read_as("open", Reading::Sparse);
    let params = Params { alpha: 0.5, gamma: 0.8, until: Until::Stable, max_episodes: 2000, ..Params::default() };
    // seed 2 settles on a 32-move path where 30 moves can do
    let r = Trainer::new(&maze, params, 2).expect("world").train();
    assert!(r.stable, "{r:?}");
    assert_eq!(r.smoothness, Smoothness::Winding, "{r:?}");
    assert!(r.path_length > r.shortest_length, "{r:?}");
    assert!(!r.converged, "a winding path is stable, not converged");
    assert_eq!((r.until.as_str(), r.rewards.as_str()), ("stable", "sparse"));
    // the same run under the shortest rule does not stop there: it goes on to its budget
    let shortest = Trainer::new(&maze, Params { until: Until::Shortest, ..params }, 2).expect("world").train();
    assert!(shortest.episodes > r.episodes, "{shortest:?}");
    assert!(
        shortest.converged && shortest.path_length == shortest.shortest_length
            || !shortest.stable && shortest.episodes == 2000,
        "it stops at a shortest path or not at all: {shortest:?}"
    );
}

#[test]
fn the_sparse_reading_converges_at_a_low_gamma_where_the_step_cost_never_does() {
    use qmaze::maze::reading::Reading;
    // at γ 0.3 the step cost's values far from the target differ below f64's resolution
    // (−1/(1 − γ) plus 100·γ^d); without a step cost 100·γ^d alone still ranks the cells
    let params = Params { gamma: 0.3, max_episodes: 400, ..Params::default() };
    let converged = |reading| {
        (1..=6)
            .filter(|&seed| Trainer::new(&read_as("close", reading), params, seed).expect("world").train().converged)
            .count()
    };
    assert_eq!(converged(Reading::StepCost), 0);
    assert!(converged(Reading::Sparse) >= 3, "sparse converges in most seeds");
}

#[test]
fn under_the_sparse_reading_gamma_1_loses_the_path_it_found_while_gamma_099_keeps_it() {
    use qmaze::learn::Until;
    use qmaze::maze::reading::Reading;
    // γ = 1 without a step cost: every state's value tends to the same 100, so the
    // gradient that led the greedy path to the target flattens out and the path is lost
    // after some 1 500 episodes (the paper's hours at γ = 1); at γ 0.99 it holds
    let maze = read_as("open", Reading::Sparse);
    let params =
        Params { alpha: 0.5, until: Until::Stable, stable_episodes: 2000, max_episodes: 3000, ..Params::default() };
    for seed in 1..=3 {
        let flat = Trainer::new(&maze, Params { gamma: 1.0, ..params }, seed).expect("world").train();
        assert!(!flat.stable && flat.episodes == 3000, "γ 1, seed {seed}: {flat:?}");
        assert!(flat.steps > 3 * 3000 * 30, "its episodes wander, 3× the 30-move path and more: {flat:?}");
        let discounted = Trainer::new(&maze, Params { gamma: 0.99, ..params }, seed).expect("world").train();
        assert!(discounted.stable, "γ 0.99, seed {seed}: {discounted:?}");
    }
}

#[test]
fn on_the_cliff_q_learning_walks_the_edge_and_sarsa_keeps_away() {
    use qmaze::learn::Until;
    let cliff = presets::named("cliff");
    let q = Trainer::new(&cliff, Params::default(), 1).expect("world").train();
    assert!(q.converged && q.path_length == Some(13), "the 13-move path along the edge: {q:?}");
    let sarsa = Params { algorithm: Algorithm::Sarsa, until: Until::Stable, ..Params::default() };
    let s = Trainer::new(&cliff, sarsa, 1).expect("world").train();
    assert!(s.stable && !s.converged, "{s:?}");
    assert!(s.path_length.is_some_and(|l| l > 13), "SARSA learns the value of its own slips off the edge: {s:?}");
}
