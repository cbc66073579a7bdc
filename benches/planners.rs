//! The planners' cost a tick, A* from scratch against D* Lite repairing its plan: on
//! `close-dynamic` (given `close`'s map) and on a 256 × 256 random maze (20 % walls) with 40
//! wandering obstacles, given the map without them.
//!
//! `cargo bench --bench planners` prints, for each world and planner, the median and the most
//! work a tick (nodes expanded, or cells updated) and the median, mean and most microseconds a
//! tick over one whole run (the first tick apart: D* Lite's first search is a whole one), and
//! criterion times the whole run.

#[path = "support/config.rs"]
mod common;

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use qmaze::learn::QTable;
use qmaze::maze::{Maze, Motion, Mover, Pos, presets};
use qmaze::operate::{Decision, Driver, Operator, Options};
use qmaze::world::World;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

/// A 256 × 256 random maze with `n` obstacles wandering the whole grid, placed on free cells.
fn wandering(n: usize) -> Maze {
    let mut m = qmaze::maze::generate::random_obstacles(256, 256, 256 * 256 / 5, 7).expect("a maze");
    let free: Vec<Pos> = (0..m.cells()).map(|i| m.pos(i)).filter(|&p| !m.is_wall(p) && p != m.start).collect();
    for k in 0..n {
        let at = free[(k * 7919 + 13) % free.len()];
        m.obstacles.push(Mover {
            motion: Motion::Random,
            path: vec![at],
            area: None,
            period: 1,
            operational_only: false,
        });
    }
    m
}

/// One run of `driver` in `world` given `map`: each tick's work and microseconds.
fn run(world: &World, map: &Maze, driver: Driver) -> (bool, Vec<u32>, Vec<f64>) {
    let mut q = QTable::new(world.states());
    let mut op = Operator::new(world, Options { driver, max_steps: Some(4000), ..Options::default() }).given(map);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let (mut work, mut us) = (Vec::new(), Vec::new());
    loop {
        let clock = Instant::now();
        let Some(tick) = op.step(world, &mut q, &mut rng) else { break };
        us.push(clock.elapsed().as_secs_f64() * 1e6);
        if let Decision::Planned { work: w, .. } | Decision::NoWay { work: w } = tick.decision {
            work.push(w.count());
        }
    }
    (op.run().reached, work, us)
}

fn median<T: Copy + PartialOrd>(v: &[T]) -> T {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).expect("numbers"));
    s[s.len() / 2]
}

fn planners(c: &mut Criterion) {
    let close = presets::named("close");
    let big = wandering(40);
    let mut big_map = big.clone();
    big_map.obstacles.clear();
    let worlds = [
        ("close-dynamic", World::operational(&presets::named("close-dynamic")).expect("world"), close),
        ("random_256x256_40_wandering", World::operational(&big).expect("world"), big_map),
    ];
    let mut g = c.benchmark_group("planners");
    g.sample_size(10);
    for (name, world, map) in &worlds {
        for driver in [Driver::Astar, Driver::DstarLite] {
            let (reached, work, us) = run(world, map, driver);
            let mean = us.iter().sum::<f64>() / us.len() as f64;
            println!(
                "planners/{name}/{driver}: reached {reached} in {} ticks; work a tick median {} most {}; µs a tick median {:.1} mean {:.1}, the first tick {:.0}, the most of the others {:.0}",
                us.len(),
                median(&work),
                work.iter().max().copied().unwrap_or(0),
                median(&us),
                mean,
                us[0],
                us[1..].iter().copied().fold(0.0, f64::max)
            );
            g.bench_function(format!("{name}_{driver}_run"), |b| b.iter(|| black_box(run(world, map, driver).0)));
        }
    }
}

criterion_group! { name = benches; config = common::config(); targets = planners }
criterion_main!(benches);
