//! Probe: do the defaults converge on 64 x 64 mazes? `cargo run --release --example probe64 -- ALPHA GAMMA EPISODES ALGO`
use qmaze::learn::{Algorithm, Params};
use qmaze::maze::generate;
use qmaze::train::Trainer;
use rand::SeedableRng;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let alpha: f64 = a.get(1).map_or(0.5, |s| s.parse().unwrap());
    let gamma: f64 = a.get(2).map_or(0.99, |s| s.parse().unwrap());
    let eps: u64 = a.get(3).map_or(5000, |s| s.parse().unwrap());
    let algorithm: Algorithm = a.get(4).map_or(Algorithm::Q, |s| s.parse().unwrap());
    let (mut fails, mut worst, mut total) = (0, 0, 0.0);
    for seed in 0..12u64 {
        let maze = if seed % 2 == 0 {
            let density = [0, 410, 820, 1230][(seed / 2 % 4) as usize];
            match generate::random_obstacles(64, 64, density, seed) { Some(m) => m, None => continue }
        } else {
            generate::perfect(64, 64, &mut rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed))
        };
        let p = Params { algorithm, alpha, gamma, max_episodes: eps, ..Params::default() };
        let t0 = std::time::Instant::now();
        let r = Trainer::new(&maze, p, seed).unwrap().train();
        total += t0.elapsed().as_secs_f64();
        if !r.converged { fails += 1; }
        worst = worst.max(r.episodes);
        println!("  seed {seed}: conv {} ep {} steps {} {:.2}s", r.converged, r.episodes, r.steps, t0.elapsed().as_secs_f64());
    }
    println!("{algorithm} α {alpha} γ {gamma} budget {eps}: fails {fails}, worst episodes {worst}, total {total:.2}s");
}
