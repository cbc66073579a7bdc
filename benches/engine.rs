//! Engine benchmarks: step throughput and time to convergence.
//!
//! `cargo bench --bench engine` — figures quoted in the README and the issue notes.

#[path = "support/config.rs"]
mod common;

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use qmaze::learn::{Algorithm, Epsilon, Params};
use qmaze::maze::presets;
use qmaze::train::Trainer;

fn maze(name: &str) -> qmaze::maze::Maze {
    presets::builtin(name).expect("built in").expect("valid")
}

/// Environment steps per second of Q-learning on `open` at ε = 0.1: 200 episodes from an empty
/// table (convergence checks included, as in a real run).
fn steps_per_second(c: &mut Criterion) {
    let mut g = c.benchmark_group("steps");
    for algorithm in Algorithm::ALL {
        let params = Params {
            algorithm,
            alpha: 0.3,
            gamma: 0.8,
            epsilon: Epsilon::fixed(0.1),
            max_episodes: u64::MAX,
            ..Params::default()
        };
        let fresh = Trainer::new(&maze("open"), params, 1).expect("world");
        let mut probe = fresh.clone();
        for _ in 0..200 {
            probe.run_episode();
        }
        g.throughput(Throughput::Elements(probe.counters().steps));
        g.bench_function(format!("{algorithm}_open_200_episodes"), |b| {
            b.iter_batched(
                || fresh.clone(),
                |mut t| {
                    black_box(t.run_episodes(200, false));
                    t
                },
                BatchSize::SmallInput,
            );
        });
    }
    // The same run later on: 1000 episodes after the first 200, the policy mostly settled.
    let params =
        Params { alpha: 0.3, gamma: 0.8, epsilon: Epsilon::fixed(0.1), max_episodes: u64::MAX, ..Params::default() };
    let mut warm = Trainer::new(&maze("open"), params, 1).expect("world");
    for _ in 0..200 {
        warm.run_episode();
    }
    let mut probe = warm.clone();
    let before = probe.counters().steps;
    for _ in 0..1000 {
        probe.run_episode();
    }
    g.throughput(Throughput::Elements(probe.counters().steps - before));
    g.bench_function("q_open_episodes_201_to_1200", |b| {
        b.iter_batched(
            || warm.clone(),
            |mut t| {
                black_box(t.run_episodes(1000, false));
                t
            },
            BatchSize::SmallInput,
        );
    });
    g.finish();
}

/// Time to convergence at α = 0.3, γ = 0.8 on each of the paper's five mazes.
fn to_convergence(c: &mut Criterion) {
    let mut g = c.benchmark_group("converge");
    for name in presets::PAPER {
        let params = Params { alpha: 0.3, gamma: 0.8, ..Params::default() };
        let fresh = Trainer::new(&maze(name), params, 1).expect("world");
        g.bench_function(format!("q_{name}_a0.3_g0.8"), |b| {
            b.iter_batched(|| fresh.clone(), |mut t| black_box(t.train()), BatchSize::SmallInput);
        });
    }
    g.finish();
}

/// Opening the replay of an episode late in a run: it is recomputed from the run's start (here
/// 20 000 episodes of Q-learning on `open`, ~600 000 steps, with a change of rates midway).
fn replay_open(c: &mut Criterion) {
    let mut g = c.benchmark_group("replay");
    let params = Params { alpha: 0.3, gamma: 0.8, max_episodes: u64::MAX, ..Params::default() };
    let mut live = Trainer::new(&maze("open"), params, 1).expect("world");
    live.record_episodes();
    let mut log = qmaze::replay::Log::new(live.clone_bare());
    live.run_episodes(10_000, false);
    log.push(live.counters().steps, qmaze::replay::Event::Rates { alpha: 0.5, gamma: 0.9, epsilon: 0.1 });
    live.set_rates(0.5, 0.9, 0.1);
    live.run_episodes(10_000, false);
    let last = live.counters().episodes;
    g.throughput(Throughput::Elements(live.counters().steps));
    g.bench_function("open_episode_20000", |b| b.iter(|| black_box(log.replay(last, last).expect("replayable"))));
    g.finish();
}

/// The editor's check after each edit (write the maze, parse it back, reachability), on the
/// paper's 16 × 16 `open` and on a 1024 × 1024 maze with 20% walls.
fn editor_check(c: &mut Criterion) {
    let mut g = c.benchmark_group("edit_check");
    let big = qmaze::maze::generate::random_obstacles(1024, 1024, 209_715, 1).expect("a maze");
    for (name, m) in [("open_16x16", maze("open")), ("random_1024x1024", big)] {
        g.bench_function(name, |b| b.iter(|| black_box(qmaze::maze::edit::check(&m))));
    }
    g.finish();
}

criterion_group! { name = benches; config = common::config(); targets = steps_per_second, to_convergence, replay_open, editor_check }
criterion_main!(benches);
