//! The replay of one episode, owned by the trainer thread: commands from the UI, the state
//! (recomputed from the run's log, checked against the recorded moves), and what the screen is
//! told about it.

use crate::maze::{Pos, Rewards};
use crate::replay::{Log, Replay};
use crate::train::Trainer;

use super::step::StepView;

/// What the UI asks of a replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplayCmd {
    /// Open the replay of this episode.
    Open(u64),
    /// One step on.
    Forward,
    /// One step back.
    Back,
    /// To the episode's start.
    Start,
    /// To its end.
    End,
    /// Back to live training.
    Close,
}

/// What the screen shows of a replay.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReplayInfo {
    /// The episode.
    pub episode: u64,
    /// Steps replayed.
    pub pos: u64,
    /// The episode's length, as recorded (when still kept).
    pub len: Option<u64>,
    /// The moves replayed so far are the recorded ones (`None` when not recorded).
    pub matches: Option<bool>,
    /// The replay has reached the episode's end.
    pub ended: bool,
}

/// A replay under way.
#[derive(Debug, Clone)]
pub struct Replaying {
    replay: Replay,
    recorded: Option<Vec<u8>>,
    /// The robot's cells so far.
    pub trail: Vec<Pos>,
    /// The last step, for the step panel.
    pub step: Option<StepView>,
}

impl Replaying {
    /// Opens episode `episode` of the run `live` (logged in `log`).
    ///
    /// # Errors
    /// An episode that cannot be replayed, with the range that can.
    pub fn open(log: &Log, live: &Trainer, episode: u64) -> Result<Self, String> {
        let replay = log.replay(episode, live.counters().episodes)?;
        let recorded = live.recorder().and_then(|r| r.get(episode));
        let start = replay.trainer().world().pos(replay.trainer().world().start());
        Ok(Self { replay, recorded, trail: vec![start], step: None })
    }

    /// The run as it was at this point.
    #[must_use]
    pub const fn trainer(&self) -> &Trainer {
        self.replay.trainer()
    }

    /// Whether it has reached the episode's end.
    #[must_use]
    pub const fn ended(&self) -> bool {
        self.replay.ended
    }

    fn show(&mut self, tick: Option<crate::train::StepTaken>, rewards: &Rewards) {
        self.step = tick.map(|t| StepView::of(&t, self.replay.trainer(), rewards, self.replay.pos));
    }

    /// Carries out `cmd` (all but `Open` and `Close`, which the worker handles).
    pub fn apply(&mut self, cmd: ReplayCmd, rewards: &Rewards) {
        match cmd {
            ReplayCmd::Forward => {
                if let Some(t) = self.replay.forward() {
                    self.trail.push(self.replay.trainer().world().pos(t.outcome.to));
                    self.show(Some(t), rewards);
                }
            }
            ReplayCmd::Back | ReplayCmd::Start | ReplayCmd::End => {
                let to = match cmd {
                    ReplayCmd::Back => self.replay.pos.saturating_sub(1),
                    ReplayCmd::Start => 0,
                    _ => u64::MAX,
                };
                self.replay.seek(0);
                let world = self.replay.trainer().world();
                self.trail = vec![world.pos(world.start())];
                let mut last = None;
                while self.replay.pos < to {
                    let Some(t) = self.replay.forward() else { break };
                    self.trail.push(self.replay.trainer().world().pos(t.outcome.to));
                    last = Some(t);
                }
                self.show(last, rewards);
            }
            ReplayCmd::Open(_) | ReplayCmd::Close => {}
        }
    }

    /// What the screen is told.
    #[must_use]
    pub fn info(&self) -> ReplayInfo {
        let moves = &self.replay.moves;
        ReplayInfo {
            episode: self.replay.episode,
            pos: self.replay.pos,
            len: self.recorded.as_ref().map(|r| r.len() as u64),
            matches: self.recorded.as_ref().map(|r| r.get(..moves.len()) == Some(moves.as_slice())),
            ended: self.replay.ended,
        }
    }
}
