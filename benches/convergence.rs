//! Time, backups and real steps to convergence, side by side in one run: plain Q-learning,
//! improved with uniform planning and improved with prioritized planning, on the paper's five
//! mazes at α = 0.3, γ = 0.8 and on random 64 × 64 and 256 × 256 mazes at the defaults
//! (α = 0.5, γ = 0.99: at γ = 0.8 the far values of a 256 × 256 maze vanish below the step cost's
//! resolution and no run converges). Medians over seeds.
//!
//! `cargo bench --bench convergence` (21 seeds on the paper mazes, 11 on the random ones; each
//! paper-maze run timed 5 times and the fastest kept, as timer noise only adds). `cargo test
//! --benches` runs it with 2 seeds and without the 256 × 256 maze.

use std::time::Instant;

use qmaze::learn::{Algorithm, Params, PlanningOrder};
use qmaze::maze::{Maze, presets};
use qmaze::train::Trainer;

fn median<T: Copy + PartialOrd>(mut v: Vec<T>) -> T {
    v.sort_by(|a, b| a.partial_cmp(b).expect("comparable"));
    v[v.len() / 2]
}

/// The learners compared.
fn learners(alpha: f64, gamma: f64) -> [(&'static str, Params); 3] {
    let base = Params { alpha, gamma, ..Params::default() };
    let improved = |order| {
        let mut p = Params { algorithm: Algorithm::Improved, ..base };
        p.improved.planning_order = order;
        p
    };
    [("q", base), ("improved", improved(PlanningOrder::Random)), ("prioritized", improved(PlanningOrder::Priority))]
}

fn measure(name: &str, maze: &Maze, (alpha, gamma): (f64, f64), seeds: u64, repeats: usize) {
    for (learner, params) in learners(alpha, gamma) {
        let (mut ms, mut steps, mut backups, mut converged) = (Vec::new(), Vec::new(), Vec::new(), 0);
        for seed in 1..=seeds {
            let fresh = Trainer::new(maze, params, seed).expect("world");
            let mut best = f64::INFINITY;
            for _ in 0..repeats {
                let mut t = fresh.clone();
                let start = Instant::now();
                let r = t.train();
                best = best.min(start.elapsed().as_secs_f64() * 1e3);
                converged += usize::from(r.converged);
                steps.push(r.steps);
                backups.push(r.backups);
            }
            ms.push(best);
        }
        println!(
            "{name:15} {learner:12} {:10.3} {:>10} {:>10}  {}/{seeds}",
            median(ms),
            median(steps),
            median(backups),
            converged / repeats
        );
    }
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` passes nothing and wants it quick
    let full = std::env::args().any(|a| a == "--bench");
    let seeds = if full { 21 } else { 2 };
    println!("maze            learner       median ms      steps    backups  converged");
    for name in presets::PAPER {
        let maze = presets::named(name);
        measure(name, &maze, (0.3, 0.8), seeds, 5);
    }
    let big = [(64, 800), (256, 13_000)];
    for (size, walls) in big.into_iter().take(if full { 2 } else { 1 }) {
        let maze = qmaze::maze::generate::random_obstacles(size, size, walls, 1).expect("a maze");
        measure(&format!("random {size}x{size}"), &maze, (0.5, 0.99), if full { 11 } else { 2 }, 1);
    }
}
