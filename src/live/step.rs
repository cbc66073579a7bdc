//! One update, as the step panel shows it: the state, the choice and why, the reward and its
//! parts, the backup with its numbers, and for improved Q-learning the planning backups made
//! from memory in that step. Made by the trainer from a [`Tick`].

use crate::learn::{AnyLearner, Update};
use crate::maze::{Move, Pos, Rewards};
use crate::train::{Tick, Trainer};

/// A planning backup from memory, on the maze.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Replay {
    /// The robot's cell of the state replayed.
    pub cell: Pos,
    /// The move replayed.
    pub action: usize,
    /// `Q(s, a)` before.
    pub old: f64,
    /// `Q(s, a)` after.
    pub new: f64,
    /// Its |TD error| when it left the queue (prioritized planning).
    pub priority: Option<f64>,
}

/// Prioritized planning's queue after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Queued {
    /// Pairs queued.
    pub len: usize,
    /// The one that leaves next: its cell, move and |TD error|.
    pub next: Option<(Pos, usize, f64)>,
}

/// One update with every number that went into it.
#[derive(Debug, Clone, PartialEq)]
pub struct StepView {
    /// The step's number in its episode, from 1.
    pub number: u64,
    /// The robot's cell before and after.
    pub from: Pos,
    /// After.
    pub to: Pos,
    /// The target's cell in the state, when the target moves.
    pub target: Option<Pos>,
    /// The move.
    pub action: usize,
    /// Taken at random.
    pub explored: bool,
    /// The ε-draw, in [0, 1).
    pub draw: f64,
    /// ε.
    pub epsilon: f64,
    /// `Q(s, ·)` before.
    pub row: [f64; 4],
    /// The reward's parts that applied: name and value.
    pub parts: Vec<(&'static str, f64)>,
    /// The backup.
    pub update: Update,
    /// The learner bootstraps from `Q(s′, a′)` (SARSA) rather than `max Q(s′, ·)`.
    pub on_policy: bool,
    /// The planning backups of this step.
    pub replayed: Vec<Replay>,
    /// Prioritized planning's queue after it (`None`: uniform planning, or none).
    pub queue: Option<Queued>,
    /// The step ended the episode: at the target, or cut off.
    pub ended: Option<bool>,
}

/// A Q-table column's move as an arrow.
#[must_use]
pub const fn arrow(a: usize) -> &'static str {
    ["↑", "↓", "←", "→"][a % 4]
}

impl StepView {
    /// The view of `tick`, just made by `trainer` (its episode's `number`th step).
    #[must_use]
    pub fn of(tick: &Tick, trainer: &Trainer, rewards: &Rewards, number: u64) -> Self {
        let world = trainer.world();
        let o = &tick.outcome;
        let mut parts = vec![("step", rewards.step)];
        if o.bumped {
            parts.push(("bump", rewards.bump));
        }
        if o.collided {
            parts.push(("collision", rewards.collision));
        }
        if o.reached {
            parts.push(("goal", rewards.goal));
        }
        let cell = |s: usize| world.pos(world.cells_of(s).0);
        let (replayed, queue) = match trainer.learner() {
            AnyLearner::Improved(l) => (
                l.replayed()
                    .iter()
                    .map(|r| Replay { cell: cell(r.s), action: r.a, old: r.old, new: r.new, priority: r.priority })
                    .collect(),
                l.queue().map(|q| Queued { len: q.len, next: q.next.map(|(s, a, p)| (cell(s), a, p)) }),
            ),
            _ => (Vec::new(), None),
        };
        let (_, target) = world.cells_of(tick.s);
        Self {
            number,
            from: world.pos(o.from),
            to: world.pos(o.to),
            target: world.target_moves().then(|| world.pos(target)),
            action: tick.choice.action,
            explored: tick.choice.explored,
            draw: tick.choice.draw_fraction(),
            // ε of this step's episode (a step that ended it has already counted it)
            epsilon: trainer.params().epsilon.at(trainer.counters().episodes - u64::from(tick.episode_end.is_some())),
            row: tick.row_before,
            parts,
            update: tick.update,
            on_policy: matches!(trainer.learner(), AnyLearner::Sarsa(_)),
            replayed,
            queue,
            ended: tick.episode_end.map(|_| o.reached),
        }
    }

    /// The backup as an equation with its numbers, for example
    /// `Q((3, 4), →) ← 0.52 + 0.30 × (−1.00 + 0.80 × 0.71 − 0.52) = 0.53`.
    #[must_use]
    pub fn equation(&self) -> String {
        let u = &self.update;
        let reward: f64 = self.parts.iter().map(|p| p.1).sum();
        let shaping =
            if u.shaping == 0.0 { String::new() } else { format!(" {} {}", sign(u.shaping), num(u.shaping.abs())) };
        format!(
            "Q({}, {}) ← {} + {} × ({}{shaping} + {} × {} − {}) = {}",
            self.from,
            arrow(self.action),
            num(u.old),
            num(u.alpha),
            num(reward),
            num(u.gamma),
            factor(u.next_value),
            factor(u.old),
            num(u.new)
        )
    }

    /// Why this move: the ε-draw against ε, and the greedy move.
    #[must_use]
    pub fn why(&self) -> String {
        let best = crate::learn::qtable::best_of(&self.row);
        if self.explored {
            format!(
                "explore: draw {:.3} < ε {:.2}, a random move {} (greedy was {})",
                self.draw,
                self.epsilon,
                arrow(self.action),
                arrow(best)
            )
        } else {
            format!(
                "exploit: draw {:.3} ≥ ε {:.2}, the greedy move {} (Q {})",
                self.draw,
                self.epsilon,
                arrow(self.action),
                num(self.row[self.action])
            )
        }
    }

    /// Where the bootstrapped value came from.
    #[must_use]
    pub fn next_line(&self) -> String {
        match self.ended {
            Some(true) => String::from("at the target: the episode ends, nothing to bootstrap (0)"),
            _ if self.on_policy => {
                format!("next: Q({}, a′) = {} for the move SARSA takes next", self.to, num(self.update.next_value))
            }
            _ => format!("next: max Q({}, ·) = {}", self.to, num(self.update.next_value)),
        }
    }

    /// The move's name, for the panel.
    #[must_use]
    pub fn move_name(&self) -> &'static str {
        match Move::from_index(self.action) {
            Move::Up => "up",
            Move::Down => "down",
            Move::Left => "left",
            Move::Right => "right",
        }
    }
}

/// A number with two decimals and a real minus sign.
#[must_use]
pub fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    s.strip_prefix('-').map_or(s.clone(), |rest| {
        if rest.chars().all(|c| c == '0' || c == '.') { rest.to_owned() } else { format!("−{rest}") }
    })
}

/// A number as a factor or subtrahend: negatives in parentheses.
fn factor(v: f64) -> String {
    let s = num(v);
    if s.starts_with('−') { format!("({s})") } else { s }
}

fn sign(v: f64) -> char {
    if v < 0.0 { '−' } else { '+' }
}
