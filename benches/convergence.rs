//! Time to convergence on the paper's five mazes at α = 0.3, γ = 0.8: the median over seeds.
//!
//! `cargo bench --bench convergence`. Each seed's run is timed 5 times and the fastest kept
//! (timer noise only adds); the median of those over 21 seeds is printed per maze, with the
//! median episodes and steps, which do not depend on the machine.

use std::time::Instant;

use qmaze::learn::Params;
use qmaze::maze::presets;
use qmaze::train::Trainer;

fn median<T: Copy + PartialOrd>(mut v: Vec<T>) -> T {
    v.sort_by(|a, b| a.partial_cmp(b).expect("comparable"));
    v[v.len() / 2]
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` passes nothing and wants it quick
    let seeds: u64 = if std::env::args().any(|a| a == "--bench") { 21 } else { 2 };
    println!("maze           median ms  episodes    steps  (α 0.3, γ 0.8, {seeds} seeds)");
    for name in presets::PAPER {
        let maze = presets::builtin(name).expect("built in").expect("valid");
        let params = Params { alpha: 0.3, gamma: 0.8, ..Params::default() };
        let mut ms = Vec::new();
        let mut episodes = Vec::new();
        let mut steps = Vec::new();
        for seed in 1..=seeds {
            let fresh = Trainer::new(&maze, params, seed).expect("world");
            let mut best = f64::INFINITY;
            for _ in 0..5 {
                let mut t = fresh.clone();
                let start = Instant::now();
                let r = t.train();
                best = best.min(start.elapsed().as_secs_f64() * 1e3);
                assert!(r.converged, "{name} seed {seed}");
                episodes.push(r.episodes);
                steps.push(r.steps);
            }
            ms.push(best);
        }
        println!("{name:14} {:9.3}  {:8}  {:7}", median(ms), median(episodes), median(steps));
    }
}
