//! The trainer's thread: commands in, snapshots out through a one-slot channel (a snapshot
//! the UI has not taken is dropped), and events out beside them through a channel that keeps
//! every one in order (sent before the snapshot made after them), for one worker or two side by
//! side.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, SyncSender, TryRecvError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::learn::Params;
use crate::maze::Maze;

use super::{Event, PUBLISH_EVERY, Snapshot, TrainerCmd, Worker};

/// How long [`Handle::stop`] waits for the trainer to end.
const STOP_WAIT: Duration = Duration::from_millis(50);

/// What a trainer thread runs: one worker, or two side by side.
pub trait Runner {
    /// What it publishes.
    type Snap;
    /// Carries out a command.
    fn apply(&mut self, cmd: TrainerCmd);
    /// Whether it waits for commands.
    fn paused(&self) -> bool;
    /// Works for about one publishing period.
    fn work(&mut self, started: Instant);
    /// A copy of what the screen shows.
    fn snapshot(&mut self) -> Self::Snap;
    /// What happened since this was last asked, oldest first.
    fn take_events(&mut self) -> Vec<Event>;
}

impl Runner for Worker {
    type Snap = Snapshot;
    fn apply(&mut self, cmd: TrainerCmd) {
        Self::apply(self, cmd);
    }
    fn paused(&self) -> bool {
        self.paused
    }
    fn work(&mut self, started: Instant) {
        Self::work(self, started);
    }
    fn snapshot(&mut self) -> Snapshot {
        Self::snapshot(self)
    }
    fn take_events(&mut self) -> Vec<Event> {
        Self::take_events(self)
    }
}

/// The UI's end: send commands, take the latest snapshot.
pub struct Handle<S = Snapshot> {
    /// Commands to the trainer.
    pub commands: Sender<TrainerCmd>,
    /// Snapshots from it.
    pub snapshots: Receiver<Box<S>>,
    /// What happened on it, every event in order.
    pub events: Receiver<Event>,
    thread: Option<JoinHandle<()>>,
}

impl<S> Handle<S> {
    /// Why the thread has stopped (it disconnected): its panic's message. Waits for it.
    pub fn stopped_because(&mut self) -> String {
        match self.thread.take().map(JoinHandle::join) {
            Some(Err(payload)) => {
                let text = payload
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_owned())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| String::from("no message"));
                format!("it panicked: {text}")
            }
            _ => String::from("it ended"),
        }
    }

    /// Stops the trainer: it ends when it next looks at its commands (within a publishing
    /// period). Waits for that a little while, then leaves it to end on its own, so that
    /// quitting never waits on the trainer (a process that exits takes it along).
    pub fn stop(mut self) {
        let (dead, _) = mpsc::channel();
        drop(std::mem::replace(&mut self.commands, dead));
        if let Some(t) = self.thread.take() {
            let deadline = Instant::now() + STOP_WAIT;
            while !t.is_finished() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(2));
            }
            if t.is_finished() {
                let _ = t.join();
            }
        }
    }
}

/// Starts a trainer thread; it starts paused and publishes a first snapshot at once.
///
/// # Errors
/// The maze cannot be trained on.
pub fn spawn(maze: Maze, params: Params, seed: u64) -> Result<Handle, super::StartError> {
    spawn_runner(Worker::new(maze, params, seed)?)
}

/// Starts a thread running `runner`.
///
/// # Errors
/// The thread cannot be started.
pub fn spawn_runner<R: Runner + Send + 'static>(mut runner: R) -> Result<Handle<R::Snap>, super::StartError>
where
    R::Snap: Send,
{
    let (commands, inbox) = mpsc::channel();
    let (outbox, snapshots) = mpsc::sync_channel(1);
    let (told, events) = mpsc::channel();
    let thread = std::thread::Builder::new()
        .name("trainer".into())
        .spawn(move || run(&mut runner, &inbox, &Outboxes { snapshots: outbox, events: told }))?;
    Ok(Handle { commands, snapshots, events, thread: Some(thread) })
}

/// Set, the trainer thread panics when it is first told to run: how the tests check that a
/// worker's death ends the app cleanly.
const TEST_PANIC: &str = "QMAZE_TEST_PANIC";

/// Where the trainer's thread sends what it makes.
struct Outboxes<S> {
    /// The latest state (one slot: one the screen has not taken is not sent).
    snapshots: SyncSender<Box<S>>,
    /// Every event, in order.
    events: Sender<Event>,
}

impl<S> Outboxes<S> {
    /// Sends the events made so far; `false` once the screen has gone.
    fn tell(&self, w: &mut impl Runner) -> bool {
        w.take_events().into_iter().all(|e| self.events.send(e).is_ok())
    }
}

fn run<R: Runner>(w: &mut R, inbox: &Receiver<TrainerCmd>, out: &Outboxes<R::Snap>) {
    let test_panic = std::env::var_os(TEST_PANIC).is_some();
    let mut unsent = true;
    loop {
        let started = Instant::now();
        // commands: wait for one while paused (with a timeout, to retry an unsent snapshot)
        if w.paused() {
            match inbox.recv_timeout(PUBLISH_EVERY) {
                Ok(cmd) => {
                    w.apply(cmd);
                    unsent = true;
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => return,
            }
        }
        loop {
            match inbox.try_recv() {
                Ok(cmd) => {
                    w.apply(cmd);
                    unsent = true;
                }
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return,
            }
        }
        if !w.paused() {
            assert!(!test_panic, "{TEST_PANIC} is set: the trainer thread panics as asked");
            w.work(started);
            unsent = true;
        }
        // the events first: a snapshot made after them never reaches the screen before them
        if !out.tell(w) {
            return;
        }
        if unsent {
            unsent = out.snapshots.try_send(Box::new(w.snapshot())).is_err();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::live::trainer::Event;

    #[test]
    fn events_arrive_in_the_order_made_and_none_is_lost_under_a_slow_screen() {
        let h = spawn(crate::maze::presets::named("close"), Params::default(), 1).expect("trainer");
        // 300 exports asked for in three bursts while the screen reads nothing; it then reads
        // slowly, one event every few milliseconds, and takes few of the snapshots sent meanwhile
        for burst in 0..3 {
            for i in 0..100 {
                let path = std::path::PathBuf::from(format!("{}.csv", burst * 100 + i));
                h.commands.send(TrainerCmd::Export { path, free: false }).expect("sent");
            }
            h.commands.send(TrainerCmd::Step).expect("sent");
            std::thread::sleep(Duration::from_millis(100));
        }
        let mut paths = Vec::new();
        while paths.len() < 300 {
            match h.events.recv_timeout(Duration::from_secs(20)) {
                Ok(Event::Export(job)) => paths.push(job.path.display().to_string()),
                Ok(_) => {}
                Err(e) => panic!("{} events, then {e:?}", paths.len()),
            }
            if paths.len() % 50 == 0 {
                std::thread::sleep(Duration::from_millis(5));
                let _ = h.snapshots.try_recv();
            }
        }
        let made: Vec<String> = (0..300).map(|k| format!("{k}.csv")).collect();
        assert_eq!(paths, made, "every one, in order");
        h.stop();
    }
}
