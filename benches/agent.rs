//! Steps a second through the agent protocol (`--agent`): Q-learning on `open` by the Rust
//! example agent (`examples/agents/agent.rs`, built here in release) and by the Python one
//! (`examples/agents/q_learning.py`), each for 200 000 steps, three runs, the median.
//!
//! Each step is one round trip (the update and the next move go in one write), so beside them
//! the bench measures a line to `cat` and back: one round trip between two processes that
//! each sleep in their read. qmaze (and the Rust example) ask their pipe for a few microseconds
//! before they sleep (`qmaze::agent::spin`), so a step can take less than that.
//!
//! `cargo bench --bench agent` measures; `cargo test --benches` runs a short check that the
//! protocol runs (2 000 steps by the Python agent), without building anything.

use std::time::{Duration, Instant};

use qmaze::agent::{self, AgentSpec};
use qmaze::learn::{Algorithm, Params, Until};
use qmaze::maze::presets;
use qmaze::train::Trainer;

/// Steps a second of `command` over `steps` steps on `open` (the stopping rule out of reach, so
/// that the run takes every step of its budget).
fn rate(command: &str, steps: u64) -> f64 {
    let spec = AgentSpec {
        command: command.into(),
        timeout: agent::DEFAULT_TIMEOUT,
        check: Algorithm::Q,
        deadline: None,
        memory: None,
    };
    let params = Params {
        algorithm: Algorithm::Agent,
        agent: Some(agent::register(spec)),
        max_steps: steps,
        until: Until::Stable,
        stable_episodes: 10_000,
        ..Params::default()
    };
    let mut t = Trainer::new(&presets::named("open"), params, 1).expect("open");
    let start = Instant::now();
    let r = t.train();
    let wall = start.elapsed();
    assert!(t.agent().and_then(|a| a.failure()).is_none(), "{:?}", t.agent().and_then(|a| a.failure()));
    assert_eq!(r.steps, steps, "every step of the budget");
    steps as f64 / wall.max(Duration::from_nanos(1)).as_secs_f64()
}

/// Lines sent to `cat` and read back, one at a time, both ends sleeping in their reads (round
/// trips a second).
fn pipe_round_trips(n: u32) -> f64 {
    use std::io::{BufRead, BufReader, Write};
    let mut cat = std::process::Command::new("cat")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("cat");
    let (mut to, mut from) = (cat.stdin.take().expect("in"), BufReader::new(cat.stdout.take().expect("out")));
    let mut line = String::new();
    let start = Instant::now();
    for _ in 0..n {
        to.write_all(b"{\"type\":\"act\",\"state\":17}\n").expect("write");
        to.flush().expect("flush");
        line.clear();
        from.read_line(&mut line).expect("read");
    }
    let rate = f64::from(n) / start.elapsed().as_secs_f64();
    drop(to);
    let _ = cat.wait();
    rate
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let python = "python3 examples/agents/q_learning.py";
    if !std::env::args().any(|a| a == "--bench") {
        let r = rate(python, 2_000);
        println!("agent protocol (test mode): the Python agent ran 2 000 steps, {r:.0} steps/s");
        return;
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| String::from("cargo"));
    let built = std::process::Command::new(cargo)
        .args(["build", "--release", "--example", "agent", "--quiet"])
        .status()
        .expect("cargo runs");
    assert!(built.success(), "the Rust example agent builds");
    let target = std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| String::from("target"));
    let rust = format!("{target}/release/examples/agent");
    let to_cat = median((0..3).map(|_| pipe_round_trips(100_000)).collect());
    println!(
        "{:<15} {to_cat:>9.0} round trips/s (a line to cat and back, both sleeping in their reads)",
        "pipe to cat"
    );
    for (name, cmd, goal) in [("Rust example", rust.as_str(), 100_000.0), ("Python example", python, 20_000.0)] {
        let runs: Vec<f64> = (0..3).map(|_| rate(cmd, 200_000)).collect();
        let m = median(runs.clone());
        let all: Vec<String> = runs.iter().map(|r| format!("{r:.0}")).collect();
        println!(
            "{name:<15} {m:>9.0} steps/s (median of {}; {:.2}× the pipe to cat; goal {goal:.0})",
            all.join(", "),
            m / to_cat
        );
    }
}
