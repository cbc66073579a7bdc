//! A sweep's speed-up with threads. `cargo bench --bench sweep`.
//!
//! The paper's open table (γ 0.5–1 × α 0.1–1, 10 seeds a cell, plain and improved) with 1 and
//! with 2 jobs; each timed 3 times, the fastest kept.

use std::time::Instant;

use qmaze::learn::{Algorithm, Params};
use qmaze::maze::presets;
use qmaze::sweep;

fn main() {
    let quick = !std::env::args().any(|a| a == "--bench");
    let maze = presets::named("open");
    let alphas: Vec<f64> = (1..=10).map(|i| f64::from(i) / 10.0).collect();
    let gammas = [0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0];
    let seeds = if quick { 1 } else { 10 };
    for algorithm in [Algorithm::Q, Algorithm::Improved] {
        let base = Params { algorithm, max_episodes: 2000, max_steps: 20_000_000, ..Params::default() };
        let time = |jobs| {
            (0..if quick { 1 } else { 3 })
                .map(|_| {
                    let start = Instant::now();
                    sweep::run(&maze, base, &alphas, &gammas, seeds, jobs).expect("sweep");
                    start.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let (one, two) = (time(1), time(2));
        println!(
            "{algorithm} on open, {} cells x {seeds} seeds: 1 job {:.3} s, 2 jobs {:.3} s, speed-up {:.2}x",
            alphas.len() * gammas.len(),
            one,
            two,
            one / two
        );
    }
}
