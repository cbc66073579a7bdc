//! Engine benchmarks: step throughput and time to convergence.
//!
//! `cargo bench --bench engine` — figures quoted in the README and the issue notes.

#[path = "support/config.rs"]
mod common;

#[path = "support/bound.rs"]
mod bound;

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use qmaze::learn::{Algorithm, Epsilon, Params};
use qmaze::maze::presets;
use qmaze::train::Trainer;

fn maze(name: &str) -> qmaze::maze::Maze {
    presets::named(name)
}

/// Environment steps per second of Q-learning on `open` at ε = 0.1: 200 episodes from an empty
/// table (convergence checks included, as in a real run).
fn steps_per_second(c: &mut Criterion) {
    let mut g = c.benchmark_group("steps");
    for algorithm in Algorithm::OWN {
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

/// The big mazes, where the Q-table does not sit in the caches (a 256 × 256 table is 2 MiB, this
/// machine's L2 1 MiB a core): random walls at 20 %, the episodes of a fresh run, and the step
/// cap that the default would be but at most 1 M (a fresh 1024 × 1024 run's first episode is
/// otherwise 20 M steps). `cargo test --benches` runs one episode of each, to keep it alive.
const BIG: [(usize, u64, u64); 3] = [(64, 300, 81_920), (256, 10, 1_000_000), (1024, 2, 1_000_000)];

/// A random `n` × `n` maze, 20 % walls (the 64 × 64 one is `qmaze generate --kind random --size
/// 64x64 --obstacles 800 --seed 5`).
fn big_maze(n: usize) -> qmaze::maze::Maze {
    let walls = if n == 64 { 800 } else { n * n / 5 };
    qmaze::maze::generate::random_obstacles(n, n, walls, 5).expect("a maze")
}

/// Whether this is `cargo bench` (criterion is passed `--bench`) rather than the quick test run.
fn measuring() -> bool {
    std::env::args().any(|a| a == "--bench")
}

/// Steps per second of `run` on what `setup` made (untimed), `run` returning the steps it
/// made: the median of 5 runs.
fn rate<T>(mut setup: impl FnMut() -> T, mut run: impl FnMut(&mut T) -> u64) -> f64 {
    let mut rates: Vec<f64> = (0..5)
        .map(|_| {
            let mut fresh = setup();
            let t = std::time::Instant::now();
            let steps = run(&mut fresh);
            steps as f64 / t.elapsed().as_secs_f64()
        })
        .collect();
    rates.sort_by(f64::total_cmp);
    rates[2]
}

/// Every learner on 64 × 64, 256 × 256 and 1024 × 1024, and plain Q-learning against the bound
/// loop of `support/bound.rs` on each, in the same run: the share printed is qmaze's rate over
/// the bound's (the bench's own timing, the median of 5 runs each, alternated).
fn big_mazes(c: &mut Criterion) {
    let mut g = c.benchmark_group("big");
    g.sample_size(10);
    for (n, episodes, cap) in BIG {
        let episodes = if measuring() { episodes } else { 1 };
        let m = big_maze(n);
        let params = |algorithm| Params {
            algorithm,
            alpha: 0.3,
            gamma: 0.99,
            epsilon: Epsilon::fixed(0.1),
            max_episodes: u64::MAX,
            step_cap: Some(cap),
            ..Params::default()
        };
        let q = Trainer::new(&m, params(Algorithm::Q), 1).expect("world");
        let b = bound::Bound::of(q.world(), cap);
        let mut probe = q.clone();
        probe.run_episodes(episodes, false);
        let (bound_steps, bound_q) = b.run(episodes, 0.3, 0.99, 0.1, 1);
        assert_eq!(probe.counters().steps, bound_steps, "the bound walks qmaze's episodes");
        assert_eq!(probe.q().rows(), &bound_q[..], "and learns the same table");
        if measuring() {
            let (mut ours, mut theirs) = (Vec::new(), Vec::new());
            for _ in 0..3 {
                ours.push(rate(
                    || q.clone(),
                    |t| {
                        t.run_episodes(episodes, false);
                        t.counters().steps
                    },
                ));
                theirs.push(rate(|| b.table(), |table| b.run_on(table, episodes, 0.3, 0.99, 0.1, 1)));
            }
            let (o, t) = (ours.iter().sum::<f64>() / 3.0, theirs.iter().sum::<f64>() / 3.0);
            println!(
                "big/{n}x{n}: q {:.1} M steps/s, bound {:.1} M steps/s: {:.3} of the bound",
                o / 1e6,
                t / 1e6,
                o / t
            );
        }
        for algorithm in Algorithm::OWN {
            let fresh = Trainer::new(&m, params(algorithm), 1).expect("world");
            let mut probe = fresh.clone();
            probe.run_episodes(episodes, false);
            g.throughput(Throughput::Elements(probe.counters().steps));
            g.bench_function(format!("{algorithm}_{n}x{n}_{episodes}_episodes"), |bench| {
                bench.iter_batched(
                    || fresh.clone(),
                    |mut t| {
                        black_box(t.run_episodes(episodes, false));
                        t
                    },
                    BatchSize::LargeInput,
                );
            });
        }
        g.throughput(Throughput::Elements(bound_steps));
        g.bench_function(format!("bound_{n}x{n}_{episodes}_episodes"), |bench| {
            bench.iter_batched(
                || b.table(),
                |mut table| black_box(b.run_on(&mut table, episodes, 0.3, 0.99, 0.1, 1)),
                BatchSize::LargeInput,
            );
        });
    }
    g.finish();
}

/// The cost of each stopping rule's check after every episode, on the same run: 64², 256² and
/// 1024² from an empty table, the rule never met (`stable_episodes` out of reach), so both rows
/// make the same steps and differ only by the check (issue 49: `stable` at most 1.15× `shortest`).
const UNTIL: [(usize, u64, u64); 3] = [(64, 3_000, 81_920), (256, 300, 1_000_000), (1024, 2, 1_000_000)];

fn stopping_rules(c: &mut Criterion) {
    let mut g = c.benchmark_group("until");
    g.sample_size(10);
    for (n, episodes, cap) in UNTIL {
        let episodes = if measuring() { episodes } else { 1 };
        let m = big_maze(n);
        let mut steps = None;
        let mut times = Vec::new();
        for until in [qmaze::learn::Until::Shortest, qmaze::learn::Until::Stable] {
            let params = Params {
                alpha: 0.3,
                gamma: 0.99,
                epsilon: Epsilon::fixed(0.1),
                max_episodes: u64::MAX,
                step_cap: Some(cap),
                until,
                stable_episodes: u32::MAX,
                ..Params::default()
            };
            let fresh = Trainer::new(&m, params, 1).expect("world");
            let mut probe = fresh.clone();
            probe.run_episodes(episodes, false);
            let made = probe.counters().steps;
            assert_eq!(*steps.get_or_insert(made), made, "both rules make the same steps");
            times.push(fresh.clone());
            g.throughput(Throughput::Elements(made));
            g.bench_function(format!("{}_{n}x{n}_{episodes}_episodes", until.name()), |bench| {
                bench.iter_batched(
                    || fresh.clone(),
                    |mut t| {
                        black_box(t.run_episodes(episodes, false));
                        t
                    },
                    BatchSize::LargeInput,
                );
            });
        }
        if measuring() {
            // the two alternated, the median of 5 runs each, three times: stable's time over shortest's
            let (mut short, mut stable) = (0.0, 0.0);
            for _ in 0..3 {
                let mut each = times.iter().map(|t| {
                    rate(
                        || t.clone(),
                        |t| {
                            t.run_episodes(episodes, false);
                            t.counters().steps
                        },
                    )
                });
                short += each.next().unwrap_or(f64::NAN);
                stable += each.next().unwrap_or(f64::NAN);
            }
            println!("until/{n}x{n}: stable takes {:.3} of shortest's time", short / stable);
        }
    }
    g.finish();
}

/// `qmaze solve` on an open n × n maze: value iteration's sweeps against the ordered pass
/// (`solve::ordered`), the same `Q*` to the last bit. Value iteration on 1024² takes minutes:
/// it is measured up to 128² only.
fn solving(c: &mut Criterion) {
    let mut g = c.benchmark_group("solve");
    g.sample_size(10);
    // the quick test run (`cargo test --benches`, unoptimised) tries the smallest only
    let sizes: &[usize] = if measuring() { &[64, 128, 256, 1024] } else { &[64] };
    for &n in sizes {
        let world = qmaze::world::World::new(&big_maze(n)).expect("world");
        g.bench_function(format!("ordered_{n}x{n}"), |b| {
            b.iter(|| black_box(qmaze::solve::ordered::solve(&world, 0.99).expect("deterministic")));
        });
        if n <= 128 {
            g.bench_function(format!("value_iteration_{n}x{n}"), |b| {
                b.iter(|| black_box(qmaze::solve::exact(&world, 0.99).expect("static")));
            });
        }
    }
    g.finish();
}

criterion_group! { name = benches; config = common::config(); targets = steps_per_second, to_convergence, replay_open, editor_check, big_mazes, stopping_rules, solving }
criterion_main!(benches);
