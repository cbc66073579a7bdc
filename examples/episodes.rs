//! Prints each episode's steps: `cargo run --release --example episodes -- MAZE ALPHA GAMMA SEED`
use qmaze::learn::Params;
use qmaze::maze::presets;
use qmaze::train::Trainer;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let maze = presets::load(&a[1]).unwrap();
    let p = Params { alpha: a[2].parse().unwrap(), gamma: a[3].parse().unwrap(), ..Params::default() };
    let mut t = Trainer::new(&maze, p, a[4].parse().unwrap()).unwrap();
    let mut line = String::new();
    while t.convergence().at.is_none() {
        let e = t.run_episode();
        line.push_str(&format!("{} ", e.steps));
    }
    println!("{line}\n{:?}", t.counters());
}
