//! Planning backups per second of improved Q-learning's memory, apart from the real steps:
//! uniform and prioritized, on the paper's 16 × 16 `open` and on a 256 × 256 random maze.
//!
//! `cargo bench --bench planning`. The memory is filled by real episodes first (every pair the
//! robot has tried is in it), then each iteration makes 2 000 planning calls of 5 backups.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use qmaze::learn::{AnyLearner, Ctx, Explore, Params};
use qmaze::maze::presets;
use qmaze::train::Trainer;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

const CALLS: u32 = 2_000;

fn mazes() -> Vec<(&'static str, qmaze::maze::Maze, u64)> {
    let open = presets::builtin("open").expect("built in").expect("valid");
    let big = qmaze::maze::generate::random_obstacles(256, 256, 13_000, 1).expect("a maze");
    vec![("open_16x16", open, 20), ("random_256x256", big, 3)]
}

fn planning(c: &mut Criterion) {
    let mut g = c.benchmark_group("planning");
    for (name, maze, episodes) in mazes() {
        for order in qmaze::learn::PlanningOrder::ALL {
            let mut params = Params { algorithm: qmaze::learn::Algorithm::Improved, ..Params::default() };
            params.improved.planning_order = order;
            let mut t = Trainer::new(&maze, params, 1).expect("world");
            t.run_episodes(episodes, false);
            let AnyLearner::Improved(learner) = t.learner() else { unreachable!("improved") };
            let (learner, q) = ((**learner).clone(), t.q().clone());
            let world = t.world().clone();
            let ctx = Ctx { world: &world, alpha: 0.5, gamma: 0.99, explore: Explore::new(0.1) };
            let per_call = u64::from(params.improved.planning);
            g.throughput(Throughput::Elements(u64::from(CALLS) * per_call));
            g.bench_function(format!("{}_{name}", order.name()), |b| {
                b.iter_batched(
                    || (learner.clone(), q.clone(), Xoshiro256PlusPlus::seed_from_u64(1)),
                    |(mut l, mut q, mut rng)| {
                        let mut n = 0;
                        for _ in 0..CALLS {
                            n += l.plan(&mut q, &ctx, &mut rng);
                        }
                        black_box(n)
                    },
                    BatchSize::LargeInput,
                );
            });
        }
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(20)
}

criterion_group! { name = benches; config = config(); targets = planning }
criterion_main!(benches);
