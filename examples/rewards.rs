//! Steps to convergence at α 0.3 γ 0.8 under reward settings: median over 21 seeds.
use qmaze::learn::Params;
use qmaze::maze::{Rewards, presets};
use qmaze::train::Trainer;
fn main() {
    for r in [Rewards { step: -1.0, bump: -1.0, collision: -10.0, goal: 10.0 }, Rewards { step: -1.0, bump: 0.0, collision: -10.0, goal: 10.0 }, Rewards { step: -1.0, bump: -1.0, collision: -10.0, goal: 100.0 }, Rewards { step: -0.1, bump: -0.1, collision: -1.0, goal: 1.0 }, Rewards { step: -1.0, bump: -5.0, collision: -10.0, goal: 0.0 }] {
        let mut line = format!("{r:?}:");
        for name in presets::PAPER {
            let mut maze = presets::builtin(name).unwrap().unwrap();
            maze.rewards = r;
            let mut v: Vec<(u64, bool)> = (1..=21).map(|seed| { let rep = Trainer::new(&maze, Params { alpha: 0.3, gamma: 0.8, ..Params::default() }, seed).unwrap().train(); (rep.steps, rep.converged) }).collect();
            v.sort();
            line.push_str(&format!(" {name} {} ({} ok)", v[10].0, v.iter().filter(|x| x.1).count()));
        }
        println!("{line}");
    }
}
