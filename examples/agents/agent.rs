//! A Q-learning agent for qmaze in Rust: the protocol of `examples/agents/q_learning.py`, one
//! JSON object a line each way. Built and run by
//!
//! ```sh
//! cargo build --release --example agent
//! qmaze train --agent target/release/examples/agent
//! ```
//! (`cargo run --example agent` starts it by hand: type `{"type":"start","states":4,…}` lines.)

use std::io::{BufRead, BufWriter, Write};

use serde::Deserialize;

/// A small seeded generator (xorshift64*), enough for ε-greedy.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Every field any message has; those a message lacks are `None`.
#[derive(Deserialize)]
struct Msg {
    #[serde(rename = "type")]
    kind: String,
    states: Option<usize>,
    state: Option<usize>,
    action: Option<usize>,
    reward: Option<f64>,
    next_state: Option<usize>,
    done: Option<bool>,
    alpha: Option<f64>,
    gamma: Option<f64>,
    epsilon: Option<f64>,
    seed: Option<u64>,
}

/// ε-greedy: a random move with chance ε, else the best one (ties broken at random).
fn choose(row: &[f64; 4], epsilon: f64, rng: &mut Rng) -> usize {
    if rng.unit() < epsilon {
        return (rng.next() % 4) as usize;
    }
    let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ties: Vec<usize> = (0..4).filter(|&a| row[a] == best).collect();
    ties[(rng.next() % ties.len() as u64) as usize]
}

fn main() -> std::io::Result<()> {
    let (mut q, mut alpha, mut gamma, mut epsilon) = (Vec::<[f64; 4]>::new(), 0.5, 0.99, 0.1);
    let mut rng = Rng(1);
    let mut out = BufWriter::new(std::io::stdout().lock());
    // for speed only (a student's agent needs none of it): when stdin is a pipe, the read asks
    // for the next line a few microseconds before it sleeps, as qmaze does for the answers
    // (`qmaze::agent::spin`): waking a sleeping process is most of a round trip's time
    let mut input = std::io::BufReader::new(qmaze::agent::spin::SpinReader::new(std::io::stdin().lock()));
    let mut line = String::new();
    loop {
        line.clear();
        if input.read_line(&mut line)? == 0 {
            return Ok(());
        }
        let Ok(msg) = serde_json::from_str::<Msg>(&line) else {
            writeln!(out, "{{}}")?;
            out.flush()?;
            continue;
        };
        let answer = match msg.kind.as_str() {
            "start" => {
                q = vec![[0.0; 4]; msg.states.unwrap_or(0)];
                (alpha, gamma, epsilon) =
                    (msg.alpha.unwrap_or(alpha), msg.gamma.unwrap_or(gamma), msg.epsilon.unwrap_or(epsilon));
                rng = Rng(msg.seed.unwrap_or(1).max(1));
                String::from("{}")
            }
            "act" => {
                epsilon = msg.epsilon.unwrap_or(epsilon);
                format!(r#"{{"action":{}}}"#, choose(&q[msg.state.unwrap_or(0)], epsilon, &mut rng))
            }
            "learn" => {
                let (s, a, s2) = (msg.state.unwrap_or(0), msg.action.unwrap_or(0), msg.next_state.unwrap_or(0));
                (alpha, gamma) = (msg.alpha.unwrap_or(alpha), msg.gamma.unwrap_or(gamma));
                // at the target there is nothing after it to bootstrap from
                let future =
                    if msg.done == Some(true) { 0.0 } else { q[s2].iter().copied().fold(f64::NEG_INFINITY, f64::max) };
                q[s][a] += alpha * (msg.reward.unwrap_or(0.0) + gamma * future - q[s][a]);
                let r = q[s];
                // the next move too, from the updated table: qmaze then asks no act for it
                let next = if msg.done == Some(true) {
                    String::new()
                } else {
                    format!(r#","action":{}"#, choose(&q[s2], msg.epsilon.unwrap_or(epsilon), &mut rng))
                };
                format!(r#"{{"q":[{:?},{:?},{:?},{:?}]{next}}}"#, r[0], r[1], r[2], r[3])
            }
            "values" => serde_json::to_string(&serde_json::json!({ "q": q })).unwrap_or_default(),
            "end" => return Ok(()),
            _ => String::from("{}"),
        };
        writeln!(out, "{answer}")?;
        // qmaze may send two questions at once (an update and the next move): the answers go
        // back together, flushed once nothing more is waiting to be read
        if input.buffer().is_empty() {
            out.flush()?;
        }
    }
}
