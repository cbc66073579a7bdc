//! The learning stage: shortest paths found, runs repeatable, stepping and whole episodes alike.

use super::*;
use crate::learn::Algorithm;
use crate::maze::presets;

#[test]
fn q_learning_finds_the_shortest_path_on_a_small_maze() {
    let maze = crate::maze::format::parse("map = '''\nS...#\n.##.#\n....G\n'''", "t", "t").expect("valid");
    let mut t = Trainer::new(&maze, Params::default(), 1).expect("world");
    let r = t.train();
    assert!(r.converged, "{r:?}");
    assert_eq!(r.path_length, Some(6));
    assert_eq!(r.shortest_length, Some(6));
    assert!(t.q().all_finite());
}

#[test]
fn same_seed_same_run() {
    let maze = presets::named("open");
    for algorithm in Algorithm::OWN {
        let p = Params { algorithm, ..Params::default() };
        let a = Trainer::new(&maze, p, 9).expect("world").train();
        let b = Trainer::new(&maze, p, 9).expect("world").train();
        assert_eq!((a.episodes, a.steps, a.backups, a.path_length), (b.episodes, b.steps, b.backups, b.path_length));
    }
}

#[test]
fn stepping_and_running_episodes_agree() {
    let maze = presets::named("close");
    let mut by_step = Trainer::new(&maze, Params::default(), 3).expect("world");
    let mut by_episode = by_step.clone();
    for _ in 0..5 {
        while by_step.step().episode_end.is_none() {}
        by_episode.run_episode();
    }
    assert_eq!(by_step.q(), by_episode.q());
    assert_eq!(by_step.counters(), by_episode.counters());
}

#[test]
fn visits_are_counted_alike_by_step_and_by_episode() {
    let maze = presets::named("open");
    let mut a = Trainer::new(&maze, Params::default(), 3).expect("world");
    assert_eq!(a.visits(0), None, "not counted unless asked");
    a.count_visits();
    let mut b = a.clone();
    for _ in 0..4 {
        while a.step().episode_end.is_none() {}
        b.run_episode();
    }
    let total: u64 =
        (0..a.q().states()).map(|s| a.visits(s).expect("counted").iter().map(|&v| u64::from(v)).sum::<u64>()).sum();
    assert_eq!(total, a.counters().steps);
    assert_eq!((0..256).map(|s| a.visits(s)).collect::<Vec<_>>(), (0..256).map(|s| b.visits(s)).collect::<Vec<_>>());
}

#[test]
fn extreme_rates_stay_finite() {
    let maze = presets::named("open");
    for algorithm in Algorithm::OWN {
        for (alpha, gamma) in [(1.0, 1.0), (1.0, 0.0), (0.01, 1.0)] {
            let p = Params { algorithm, alpha, gamma, max_episodes: 200, ..Params::default() };
            let mut t = Trainer::new(&maze, p, 5).expect("world");
            t.train();
            assert!(t.q().all_finite(), "{algorithm} α={alpha} γ={gamma}");
        }
    }
}

#[test]
fn budget_is_reported_when_it_runs_out() {
    let maze = presets::named("zigzag-close");
    let p = Params { max_episodes: 2, ..Params::default() };
    let r = Trainer::new(&maze, p, 1).expect("world").train();
    assert!(!r.converged);
    assert_eq!(r.episodes, 2);
    assert_eq!(r.smoothness, Smoothness::NoConvergence);
}

#[test]
fn the_live_screens_need_counts_its_copies_of_the_cells() {
    let world = crate::world::World::new(&presets::named("open")).expect("world");
    let need = memory_need(&world, &Params::default(), true);
    let copies = need.parts.iter().find(|(what, _)| *what == "the screen's copies").map(|p| p.1);
    // 256 cells, each four values and four visit counts, three times (worker, in flight, screen)
    assert_eq!(copies, Some(256 * 3 * (32 + 16)));
    let headless = memory_need(&world, &Params::default(), false);
    assert!(headless.parts.iter().all(|(what, _)| *what != "the screen's copies"), "a headless run keeps none");
}

#[test]
fn the_report_counts_the_episodes_cut_off_at_the_step_cap() {
    let maze = presets::named("dyna-maze");
    let p = Params { step_cap: Some(60), max_episodes: 40, ..Params::default() };
    let mut t = Trainer::new(&maze, p, 2).expect("world");
    let mut cut = 0;
    t.run_episodes_each(40, |s| {
        cut += u64::from(s.cut_off);
        true
    });
    let r = t.report();
    assert!(cut > 0, "a 60-step cap cuts some of the Dyna maze's episodes");
    assert_eq!((r.cut_off_episodes, r.step_cap), (cut, 60));
    let none = Trainer::new(&maze, Params { max_episodes: 40, ..Params::default() }, 2).expect("world").train();
    assert_eq!(none.cut_off_episodes, 0, "the default cap cuts none of these");
}

/// The greedy walk that stops where it finds a loop answers as the walk out to the limit did,
/// on every static built-in and tables from learned to random (most of them loop): the same length or none,
/// and the same cells when it reaches.
#[test]
fn the_greedy_walk_that_stops_at_a_loop_answers_as_the_whole_walk() {
    use rand::{RngExt, SeedableRng};
    let whole = |world: &crate::world::World, q: &crate::learn::QTable| {
        let (goal, mut cell, mut cells) = (world.target_start(), world.start(), Vec::new());
        for n in 1..=world.cells() {
            cell = world.next(cell, q.best(cell as usize));
            cells.push(cell);
            if cell == goal {
                return Some((n, cells));
            }
            if world.kind_of(cell).1 || world.maze().restarts_at(world.pos(cell)) {
                return None;
            }
        }
        None
    };
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
    let (mut loops, mut reaches) = (0, 0);
    for name in presets::names() {
        let Ok(world) = crate::world::World::new(&presets::named(name)) else { continue };
        if !world.plain() {
            continue;
        }
        // a learned table with a share of its rows (none to all) replaced by random ones
        let mut learned = Trainer::new(&presets::named(name), Params::default(), 1).expect("world");
        learned.run_episodes(400, false);
        for k in 0..200 {
            let mut q = learned.q().clone();
            for s in 0..world.states() {
                if rng.random_range(0..200) < k {
                    for a in 0..4 {
                        q.set(s, a, rng.random_range(-1.0..1.0));
                    }
                }
            }
            let mut cells = Vec::new();
            let ours = greedy_static(&world, &q, world.cells(), |c| cells.push(c));
            let theirs = whole(&world, &q);
            assert_eq!(ours, theirs.as_ref().map(|t| t.0), "{name}");
            if let Some((_, path)) = theirs {
                assert_eq!(cells, path, "{name}");
                reaches += 1;
            } else {
                // a loop is seen within a few lengths of the path and the loop, not at the limit
                let mut seen = cells.clone();
                seen.sort_unstable();
                seen.dedup();
                assert!(cells.len() <= 4 * seen.len() + 2, "{name}: {} moves over {} cells", cells.len(), seen.len());
                loops += 1;
            }
        }
    }
    assert!(loops > 100 && reaches > 0, "the tables tried both: {loops} loops, {reaches} reaching");
}

/// The same on worlds whose target moves: where the world is deterministic (a patrolling or an
/// evading target), the walk that stops at a repeated (robot, target, tick in its period)
/// answers as the walk out to the limit, with the same cells; a random target is walked out.
#[test]
fn the_moving_greedy_walk_that_stops_at_a_loop_answers_as_the_whole_walk() {
    use rand::{RngExt, SeedableRng};
    let whole = |eval: &crate::world::World, q: &crate::learn::QTable, seed: u64, limit: u64| {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ EVAL_SALT);
        let (mut st, mut cells) = (eval.initial(), Vec::new());
        for n in 1..=limit {
            let m = q.best(eval.state(&st));
            let o = eval.step(&mut st, m, &mut rng);
            cells.push(o.to);
            if o.reached {
                return (Some(n as usize), cells);
            }
            if o.ended {
                return (None, cells);
            }
        }
        (None, cells)
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    let (mut loops, mut reaches, mut cut_short) = (0, 0, 0);
    for name in ["moving-target", "evading-target", "wandering-target"] {
        let maze = presets::named(name);
        let mut learned = Trainer::new(&maze, Params::default(), 1).expect("world");
        learned.run_episodes(150, false);
        let eval = learned.core.eval.clone().expect("a moving target");
        let limit = learned.core.greedy_limit();
        for k in 0..60 {
            let mut q = learned.q().clone();
            for s in 0..eval.states() {
                if rng.random_range(0..60) < k {
                    for a in 0..4 {
                        q.set(s, a, rng.random_range(-1.0..1.0));
                    }
                }
            }
            let mut cells = Vec::new();
            let ours = episode::greedy_moving(&eval, &q, 1, limit, |c| cells.push(c));
            let (theirs, path) = whole(&eval, &q, 1, limit);
            assert_eq!(ours, theirs, "{name}, {k}");
            if theirs.is_some() {
                assert_eq!(cells, path, "{name}");
                reaches += 1;
            } else {
                loops += 1;
                cut_short += usize::from(cells.len() < path.len());
            }
        }
        assert_eq!(eval.deterministic_period().is_some(), name != "wandering-target", "{name}");
    }
    assert!(
        loops > 20 && reaches > 0 && cut_short > 10,
        "{loops} loops ({cut_short} stopped early), {reaches} reaching"
    );
}
