//! Planning backups per second of improved Q-learning's memory, on the paper's 16 × 16 `open`
//! and on a 256 × 256 random maze.
//!
//! `cargo bench --bench planning`.
//! - `planning/random_*`: uniform planning alone, on a memory filled by real episodes first
//!   (2 000 calls of 5 backups an iteration, the memory and the table carried on between them).
//! - `learning/*`: backups (real and planned) per second while learning, for each order: the
//!   same episodes from the same start each iteration. Prioritized planning does at most 5 a
//!   step, fewer when its queue runs dry, and each one also requeues the pairs before it.

#[path = "support/config.rs"]
mod common;

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use qmaze::learn::{Algorithm, AnyLearner, Ctx, Explore, Params, PlanningOrder};
use qmaze::maze::presets;
use qmaze::train::Trainer;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

const CALLS: u32 = 2_000;

/// The mazes, with the episodes that fill the memory first and those of a learning iteration.
fn mazes() -> Vec<(&'static str, qmaze::maze::Maze, u64, u64)> {
    let open = presets::named("open");
    let big = qmaze::maze::generate::random_obstacles(256, 256, 13_000, 1).expect("a maze");
    vec![("open_16x16", open, 20, 20), ("random_256x256", big, 3, 1)]
}

fn improved(order: PlanningOrder) -> Params {
    let mut params = Params { algorithm: Algorithm::Improved, ..Params::default() };
    params.improved.planning_order = order;
    params
}

fn planning(c: &mut Criterion) {
    let mut g = c.benchmark_group("planning");
    for (name, maze, fill, _) in mazes() {
        let params = improved(PlanningOrder::Random);
        let mut t = Trainer::new(&maze, params, 1).expect("world");
        t.run_episodes(fill, false);
        let AnyLearner::Improved(learner) = t.learner() else { unreachable!("improved") };
        let (mut l, mut q) = ((**learner).clone(), t.q().clone());
        let world = t.world().clone();
        let ctx = Ctx { world: &world, alpha: params.alpha, gamma: params.gamma, explore: Explore::new(0.1) };
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        g.throughput(Throughput::Elements(u64::from(CALLS) * u64::from(params.improved.planning)));
        g.bench_function(format!("random_{name}"), |b| {
            b.iter(|| {
                let mut n = 0;
                for _ in 0..CALLS {
                    n += l.plan(&mut q, &ctx, &mut rng);
                }
                black_box(n)
            });
        });
    }
    g.finish();
}

fn learning(c: &mut Criterion) {
    let mut g = c.benchmark_group("learning");
    for (name, maze, fill, episodes) in mazes() {
        for order in PlanningOrder::ALL {
            let mut start = Trainer::new(&maze, improved(order), 1).expect("world");
            start.run_episodes(fill, false);
            let mut probe = start.clone();
            let before = probe.counters().backups;
            probe.run_episodes(episodes, false);
            g.throughput(Throughput::Elements(probe.counters().backups - before));
            g.bench_function(format!("{}_{name}", order.name()), |b| {
                b.iter_batched(
                    || start.clone(),
                    |mut t| {
                        black_box(t.run_episodes(episodes, false));
                        t
                    },
                    BatchSize::LargeInput,
                );
            });
        }
    }
    g.finish();
}

criterion_group! { name = benches; config = common::config(); targets = planning, learning }
criterion_main!(benches);
