//! Replaying an episode: it is recomputed from where the run last started (a new seed, maze or
//! learner, or a reset) with the same changes of rates at the same steps, so the Q-table shown
//! at each step of the replay is the one the run had at that moment. Nothing but the starting
//! point and the list of changes is stored; [`crate::record`] keeps the moves to check against.

use crate::learn::Params;
use crate::train::{EpisodeStats, StepTaken, Trainer};

/// A change made to a run while it learned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// New α, γ, ε ([`Trainer::set_rates`]).
    Rates {
        /// α.
        alpha: f64,
        /// γ.
        gamma: f64,
        /// ε.
        epsilon: f64,
    },
    /// The next step's move was chosen by hand ([`Trainer::step_by_hand`]).
    Hand {
        /// The move.
        m: crate::maze::Move,
    },
}

/// Where the run started and what was changed since, at which step.
#[derive(Debug, Clone)]
pub struct Log {
    base: Trainer,
    events: Vec<(u64, Event)>,
}

/// Applies the events due at the trainer's step count; the move of the next step if it was
/// chosen by hand.
fn apply_due(t: &mut Trainer, events: &[(u64, Event)], next: &mut usize) -> Option<crate::maze::Move> {
    while let Some(&(at, e)) = events.get(*next) {
        if at != t.counters().steps {
            break;
        }
        *next += 1;
        match e {
            Event::Rates { alpha, gamma, epsilon } => t.set_rates(alpha, gamma, epsilon),
            Event::Hand { m } => return Some(m),
        }
    }
    None
}

/// One step of `t`, by hand where the log says so.
fn step(t: &mut Trainer, hand: Option<crate::maze::Move>) -> StepTaken {
    match hand {
        Some(m) => t.step_by_hand(m),
        None => t.step(),
    }
}

impl Log {
    /// A log starting from `base` (a bare copy of the run: [`Trainer::clone_bare`]).
    #[must_use]
    pub const fn new(base: Trainer) -> Self {
        Self { base, events: Vec::new() }
    }

    /// The first episode that can be replayed.
    #[must_use]
    pub const fn first_episode(&self) -> u64 {
        self.base.counters().episodes + 1
    }

    /// `event` happened at step count `at` (the trainer's [`crate::metrics::Counters`]).
    pub fn push(&mut self, at: u64, event: Event) {
        self.events.push((at, event));
    }

    /// The run recomputed from the log's start until `episodes` episodes have finished, handing
    /// each episode's stats (and the parameters it ran with) to `each`; the trainer and the
    /// index of the next event.
    fn run_to(&self, episodes: u64, each: impl FnMut(&EpisodeStats, &Params)) -> (Trainer, usize) {
        run_to(&self.base, &self.events, episodes, each)
    }

    /// Every episode from the log's start to episode `last`, recomputed: the whole episode log
    /// without keeping it. `each` sees each episode's stats and the parameters it ran with.
    pub fn episodes(&self, last: u64, each: impl FnMut(&EpisodeStats, &Params)) {
        self.run_to(last, each);
    }

    /// A replay of episode `episode` (from 1), positioned before its first step.
    ///
    /// # Errors
    /// An episode the run has not finished yet, or one before the log's start.
    pub fn replay(&self, episode: u64, finished: u64) -> Result<Replay, String> {
        let first = self.base.counters().episodes + 1;
        if episode < first || episode > finished {
            return Err(format!("episodes {first} to {finished} can be replayed"));
        }
        let (t, next) = self.run_to(episode - 1, |_, _| {});
        // an agent is a process: a copy of the run is a fresh one that has seen nothing, so its
        // replay goes back by running the agent again from the log's start
        let agent = t.agent().is_some();
        Ok(Replay {
            episode,
            start: (!agent).then(|| (t.clone(), next)),
            base: agent.then(|| self.base.clone()),
            cur: t,
            next,
            pos: 0,
            moves: Vec::new(),
            ended: false,
            events: self.events.clone(),
        })
    }
}

/// `base` run to the end of episode `episodes` with `events` applied where they fall, handing
/// each episode's stats (and the parameters it ran with) to `each`; the trainer and the index
/// of the next event.
fn run_to(
    base: &Trainer,
    events: &[(u64, Event)],
    episodes: u64,
    mut each: impl FnMut(&EpisodeStats, &Params),
) -> (Trainer, usize) {
    let mut t = base.clone();
    let mut next = 0;
    // whole episodes while no change can fall inside one (an episode is at most the step cap)
    loop {
        let hand = apply_due(&mut t, events, &mut next);
        if t.counters().episodes >= episodes && !t.mid_episode() {
            // a move by hand belongs to the step not taken yet: it stays due
            return (t, next - usize::from(hand.is_some()));
        }
        let clear = events.get(next).is_none_or(|e| e.0 > t.counters().steps + t.step_cap());
        let params = *t.params();
        if clear && hand.is_none() && !t.mid_episode() {
            each(&t.run_episode(), &params);
        } else if let Some(stats) = step(&mut t, hand).episode_end {
            each(&stats, &params);
        }
    }
}

/// An episode being replayed, one step at a time either way.
#[derive(Debug, Clone)]
pub struct Replay {
    /// The episode.
    pub episode: u64,
    /// The run before the episode's first step, to go back to (none for an agent).
    start: Option<(Trainer, usize)>,
    /// An agent's: the log's start, to run again to the episode when going back.
    base: Option<Trainer>,
    cur: Trainer,
    next: usize,
    /// Steps replayed so far.
    pub pos: u64,
    /// The moves replayed so far.
    pub moves: Vec<u8>,
    /// The last step ended the episode.
    pub ended: bool,
    events: Vec<(u64, Event)>,
}

impl Replay {
    /// The run as it was at this point of the episode.
    #[must_use]
    pub const fn trainer(&self) -> &Trainer {
        &self.cur
    }

    /// One step on; `None` at the episode's end.
    pub fn forward(&mut self) -> Option<StepTaken> {
        if self.ended {
            return None;
        }
        let hand = apply_due(&mut self.cur, &self.events, &mut self.next);
        let tick = step(&mut self.cur, hand);
        self.pos += 1;
        self.moves.push(tick.choice.action as u8);
        self.ended = tick.episode_end.is_some();
        Some(tick)
    }

    /// Back to step `pos` (recomputed from the episode's start); the tick of that step.
    pub fn seek(&mut self, pos: u64) -> Option<StepTaken> {
        let (t, next) = match (&self.start, &self.base) {
            (Some((t, next)), _) => (t.clone(), *next),
            (None, Some(base)) => run_to(base, &self.events, self.episode - 1, |_, _| {}),
            (None, None) => return None,
        };
        (self.cur, self.next, self.pos, self.ended) = (t, next, 0, false);
        self.moves.clear();
        let mut last = None;
        while self.pos < pos {
            match self.forward() {
                Some(t) => last = Some(t),
                None => break,
            }
        }
        last
    }

    /// Runs to the episode's end; the moves.
    pub fn to_end(&mut self) -> &[u8] {
        while self.forward().is_some() {}
        &self.moves
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::{Algorithm, Params};
    use crate::maze::presets;

    #[test]
    fn a_replayed_episode_is_the_recorded_one_with_the_same_q_table() {
        for (maze, algorithm) in
            [("open", Algorithm::Q), ("moving-obstacles", Algorithm::Improved), ("close", Algorithm::Sarsa)]
        {
            let m = presets::named(maze);
            let mut live = Trainer::new(&m, Params { algorithm, ..Params::default() }, 7).expect("world");
            live.record_episodes();
            let mut log = Log::new(live.clone_bare());
            // some episodes whole, some step by step, rates changed mid-episode
            live.run_episodes(5, false);
            for _ in 0..17 {
                live.step();
            }
            log.push(live.counters().steps, Event::Rates { alpha: 0.2, gamma: 0.9, epsilon: 0.3 });
            live.set_rates(0.2, 0.9, 0.3);
            live.run_episodes(4, false);
            let q_after_9 = live.q().clone();
            live.run_episodes(3, false);
            let finished = live.counters().episodes;
            for episode in [1, 6, 7, 9, finished] {
                let mut r = log.replay(episode, finished).expect("replayable");
                let moves = r.to_end().to_vec();
                assert_eq!(Some(moves), live.recorder().and_then(|rec| rec.get(episode)), "{maze} episode {episode}");
                if episode == 9 {
                    assert_eq!(r.trainer().q(), &q_after_9, "{maze}: the Q-table of that moment");
                }
            }
            // back and forth give the same steps
            let mut r = log.replay(6, finished).expect("replayable");
            let third = (0..3).filter_map(|_| r.forward()).last();
            r.forward();
            assert_eq!(r.seek(3), third);
            assert!(log.replay(finished + 1, finished).is_err());
        }
    }

    #[test]
    fn the_episode_log_is_recomputed_exactly() {
        let m = presets::named("close");
        let mut live = Trainer::new(&m, Params::default(), 2).expect("world");
        let mut log = Log::new(live.clone_bare());
        let mut rows = Vec::new();
        live.run_episodes_each(7, |s| {
            rows.push(crate::curve::Row::of(s, &Params::default()));
            true
        });
        for _ in 0..5 {
            live.step();
        }
        log.push(live.counters().steps, Event::Rates { alpha: 0.9, gamma: 0.5, epsilon: 0.2 });
        live.set_rates(0.9, 0.5, 0.2);
        let changed = *live.params();
        live.run_episodes_each(6, |s| {
            rows.push(crate::curve::Row::of(s, &changed));
            true
        });
        let mut again = Vec::new();
        log.episodes(13, |s, p| again.push(crate::curve::Row::of(s, p)));
        assert_eq!(again, rows);
    }
}
