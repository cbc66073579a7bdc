//! The runner: the loop that draws a frame, takes input, and carries out what `update` asked
//! for — commands to the trainers, the workers it starts and stops, the files it reads and
//! writes — feeding what they gave back into the app.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, TryRecvError};
use std::time::{Duration, Instant};

use ratatui::crossterm::event::Event;

use crate::learn::Params;
use crate::live::pair::{Pair, PairSnapshot};
use crate::live::trainer::{self, Handle, TrainerCmd};

use super::app::{App, Looks};
use super::effect::{Effect, perform_io};
use super::terminal::{self, Guard};
use super::{AppStart, handle_event};

/// Frames per second the screen is drawn at, whatever the training speed.
const FRAME: Duration = Duration::from_millis(33);

/// While an episode is recorded (`w`), the share of each frame its steps may take (a step a
/// snapshot, as fast as the trainer answers); input is read in the rest.
const RECORDING_SHARE: Duration = Duration::from_millis(25);

/// Input events handled between two frames at most.
const MAX_EVENTS_PER_FRAME: u32 = 1000;

/// A worker thread of the app stopped (it panicked): the app ends with this message.
#[derive(Debug, thiserror::Error)]
#[error("qmaze stopped: {0}")]
pub struct WorkerDied(pub String);

/// Why the app ended other than by quitting.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// The live run could not start.
    #[error(transparent)]
    Start(#[from] trainer::StartError),
    /// The terminal failed (setting it up, drawing, its size, its signals).
    #[error(transparent)]
    Terminal(#[from] std::io::Error),
    /// A write to the terminal failed: it has gone away.
    #[error("the terminal has gone away: {0}")]
    Gone(std::io::Error),
    /// The terminal's input has closed.
    #[error("the terminal's input has closed")]
    InputClosed,
    /// A worker thread stopped.
    #[error(transparent)]
    Worker(#[from] WorkerDied),
}

/// The workers the app runs, and where their results arrive.
struct Workers {
    live: Handle,
    pair: Option<Handle<PairSnapshot>>,
    sweep: Option<crate::live::sweep_grid::SweepRun>,
    /// Slow effects under way on threads of their own (listing the mazes, generating one).
    background: Vec<Receiver<super::effect::EffectOutcome>>,
}

impl Workers {
    /// Carries out effects, and those that their outcomes ask for, until none is left.
    fn perform(&mut self, app: &mut App, mut effects: Vec<Effect>) {
        while !effects.is_empty() {
            let mut next = Vec::new();
            for effect in effects {
                if super::effect::is_slow(&effect) {
                    // the screen goes on; the outcome arrives in `collect`
                    let (tx, rx) = mpsc::channel();
                    let spawned = std::thread::Builder::new().name("effect".into()).spawn(move || {
                        if let Some(o) = perform_io(&effect) {
                            let _ = tx.send(o);
                        }
                    });
                    if spawned.is_ok() {
                        self.background.push(rx);
                    }
                    continue;
                }
                if let Some(outcome) = perform_io(&effect) {
                    next.extend(app.outcome(outcome));
                    continue;
                }
                match effect {
                    Effect::Live(cmd) => {
                        let _ = self.live.commands.send(cmd);
                    }
                    Effect::Pair(cmd) => {
                        if let Some(p) = &self.pair {
                            let _ = p.commands.send(cmd);
                        }
                    }
                    Effect::StartPair(params) => next.extend(self.start_pair(app, &params)),
                    Effect::RunPair(job) => {
                        let started = job.take().map(|pair| trainer::spawn_runner(*pair));
                        match started {
                            Some(Ok(h)) => {
                                if let Some(old) = self.pair.replace(h) {
                                    old.stop();
                                }
                            }
                            Some(Err(e)) => {
                                next.extend(app.outcome(super::effect::EffectOutcome::PairFailed(e.to_string())));
                            }
                            None => {}
                        }
                    }
                    Effect::StopPair => {
                        if let Some(p) = self.pair.take() {
                            p.stop();
                        }
                    }
                    Effect::StartSweep => {
                        self.sweep = Some(crate::live::sweep_grid::start(app.maze.clone(), app.run.params));
                    }
                    Effect::StopSweep => self.sweep = None,
                    Effect::StartLive { maze, params, seed } => match trainer::spawn(*maze, params, seed) {
                        Ok(h) => std::mem::replace(&mut self.live, h).stop(),
                        Err(e) => app.message = Some(format!("cannot start the lesson: {e}")),
                    },
                    _ => {}
                }
            }
            effects = next;
        }
    }

    fn start_pair(&mut self, app: &mut App, params: &[Params; 2]) -> Vec<Effect> {
        // the summary (each side trained headless to the end) on a thread of its own
        let (tx, summary) = std::sync::mpsc::channel();
        let (maze, seed, sides) = (app.maze.clone(), app.run.seed, *params);
        let summarise = move || {
            if let Some(reports) = crate::live::pair::summary(&maze, &sides, seed) {
                let _ = tx.send(reports);
            }
        };
        let started = std::thread::Builder::new()
            .name("compare-summary".into())
            .spawn(summarise)
            .map_err(trainer::StartError::from)
            .and_then(|_| Pair::new(&app.maze, params, app.run.seed, summary))
            .and_then(trainer::spawn_runner);
        match started {
            Ok(h) => {
                if let Some((_, cues)) = &app.run.lesson {
                    let _ = h.commands.send(TrainerCmd::Lesson(cues.clone()));
                }
                self.pair = Some(h);
                vec![]
            }
            Err(e) => app.outcome(super::effect::EffectOutcome::PairFailed(e.to_string())),
        }
    }

    /// Hands what the workers published to the app: whether anything came. A trainer thread
    /// that has stopped ends the app, with its panic's message.
    fn collect(&mut self, app: &mut App) -> Result<bool, WorkerDied> {
        let died = |what: &str, because: String| WorkerDied(format!("{what} thread stopped ({because})"));
        // what happened, in order, before the state it led to
        let mut came = self.follow_events(app);
        if let Some(snap) =
            latest(&self.live.snapshots).map_err(|()| died("the trainer", self.live.stopped_because()))?
        {
            came = true;
            app.receive(snap);
            let effects = app.take_effects();
            self.perform(app, effects);
        }
        if let Some(p) = &mut self.pair {
            match latest(&p.snapshots) {
                Ok(Some(s)) => {
                    came = true;
                    app.receive_pair(s);
                }
                Ok(None) => {}
                Err(()) => return Err(died("the side-by-side view's trainer", p.stopped_because())),
            }
        }
        if let Some(run) = &self.sweep {
            for (i, cell) in run.cells.try_iter() {
                came = true;
                app.sweep_cell(i, cell);
            }
        }
        let mut done = Vec::new();
        self.background.retain(|rx| match rx.try_recv() {
            Ok(o) => {
                done.push(o);
                false
            }
            Err(TryRecvError::Empty) => true,
            Err(TryRecvError::Disconnected) => false,
        });
        came |= !done.is_empty();
        for o in done {
            let effects = app.outcome(o);
            self.perform(app, effects);
        }
        Ok(came)
    }
}

impl Workers {
    /// Hands the app every event the trainers (the live one, and the pair's) sent, in order,
    /// and carries out what they ask for: whether any came.
    fn follow_events(&mut self, app: &mut App) -> bool {
        let mut events: Vec<trainer::Event> = self.live.events.try_iter().collect();
        if let Some(p) = &self.pair {
            events.extend(p.events.try_iter());
        }
        let came = !events.is_empty();
        for e in events {
            app.event(e);
        }
        let effects = app.take_effects();
        self.perform(app, effects);
        came
    }

    /// While the app records an episode: the trainer's snapshots as they come (each makes the
    /// next step's frame and asks for the step after), for up to `budget`.
    fn record_for(&mut self, app: &mut App, budget: Duration) -> Result<bool, WorkerDied> {
        let until = Instant::now() + budget;
        let mut came = false;
        while app.recording.is_some() {
            let left = until.saturating_duration_since(Instant::now());
            match self.live.snapshots.recv_timeout(left) {
                Ok(snap) => {
                    came = true;
                    self.follow_events(app);
                    app.receive(snap);
                    let effects = app.take_effects();
                    self.perform(app, effects);
                }
                Err(RecvTimeoutError::Timeout) => break,
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(WorkerDied(format!("the trainer thread stopped ({})", self.live.stopped_because())));
                }
            }
        }
        Ok(came)
    }
}

/// The latest of what a worker published, if anything; `Err` when it has stopped.
fn latest<T>(rx: &Receiver<Box<T>>) -> Result<Option<Box<T>>, ()> {
    let mut last = None;
    loop {
        match rx.try_recv() {
            Ok(s) => last = Some(s),
            Err(TryRecvError::Empty) => return Ok(last),
            Err(TryRecvError::Disconnected) => return if last.is_some() { Ok(last) } else { Err(()) },
        }
    }
}

/// The app's state at the start.
fn initial(
    start: AppStart,
    params: Params,
    seed: u64,
    looks: Looks,
    keys: super::keymap::Keymap,
) -> (App, Vec<Effect>) {
    let maze = start.maze;
    let mut app = App::new(maze.clone(), params, seed, looks);
    app.keymap = keys;
    app.files.stamp = start.file.as_deref().and_then(super::effect::Stamp::of);
    app.files.maze = start.file;
    app.files.comments = start.comments;
    app.files.export = start.export;
    app.run.lesson = start.lesson;
    app.files.lesson = start.lesson_file;
    if app.run.lesson.is_some() {
        // a lesson's timeline makes its own pauses (the trainer turns this stop off)
        app.run.pause_at_convergence = false;
    }
    let mut effects = Vec::new();
    if !start.pause_at_convergence {
        app.run.pause_at_convergence = false;
        effects.push(Effect::Live(TrainerCmd::PauseAtConvergence(false)));
    }
    if let Some(other) = start.operate_in {
        effects.push(Effect::Live(TrainerCmd::OperateIn(Box::new(other.clone()))));
        app.run.operate_in = Some(other);
    }
    if let Some((_, cues)) = &app.run.lesson {
        effects.push(Effect::Live(TrainerCmd::Lesson(cues.clone())));
    }
    if let Some(sides) = start.compare {
        effects.extend(app.open_compare(sides));
    }
    if let Some(mut ed) = start.editor {
        // `qmaze edit`: nothing is being learned yet, so T trains at once, with no question
        ed.learning = None;
        ed.alone = true;
        app.editor = Some(*ed);
        app.mode = super::mode::Mode::Editor;
    }
    (app, effects)
}

/// Runs the app until the user quits. The terminal is restored on every exit: quit, error,
/// a panic in any thread, SIGTERM, SIGHUP, SIGINT and SIGQUIT.
///
/// # Errors
/// The maze cannot be trained on, the terminal fails, or a worker thread stopped
/// ([`WorkerDied`]).
pub fn run(
    start: AppStart,
    params: Params,
    seed: u64,
    ascii: bool,
    keys: super::keymap::Keymap,
) -> Result<Ended, AppError> {
    let color = std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    let live = trainer::spawn(start.maze.clone(), params, seed)?;
    let (mut app, effects) = initial(start, params, seed, Looks { ascii, color }, keys);
    let mut workers = Workers { live, pair: None, sweep: None, background: Vec::new() };
    let stop = terminal::stop_signals()?;
    let suspend = terminal::suspend_signal()?;
    let mut guard = Guard::new();
    let input = super::term_input::spawn()?;
    workers.perform(&mut app, effects);
    let result = event_loop(&mut guard, &mut app, &mut workers, &input, (&stop, &suspend));
    drop(guard);
    if let Some(p) = workers.pair.take() {
        p.stop();
    }
    workers.live.stop();
    let ended = terminal::stopped(&stop).map_or(Ended::Quit, Ended::Signal);
    if let (Ended::Signal(n), Some(ed)) = (ended, app.editor.as_ref().filter(|e| e.dirty())) {
        // a stop signal ends the app without asking: the unsaved edits are kept aside
        match ed.write_recovery() {
            Ok(path) => {
                say(&format!("qmaze: stopped by signal {n}: the editor's unsaved edits are in {}", path.display()));
            }
            Err(e) => say(&format!("qmaze: stopped by signal {n}: the editor's unsaved edits could not be kept: {e}")),
        }
    }
    result.map(|()| ended)
}

/// How the app ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The user quit.
    Quit,
    /// A stop signal ended it (its number).
    Signal(i32),
}

impl Ended {
    /// The exit status a shell expects: 0 after quitting, 128 + the signal's number after one.
    #[must_use]
    pub fn exit_code(self) -> std::process::ExitCode {
        match self {
            Self::Quit => std::process::ExitCode::SUCCESS,
            Self::Signal(n) => std::process::ExitCode::from(u8::try_from(128 + n).unwrap_or(u8::MAX)),
        }
    }
}

/// Waits up to `wait` for input, then handles what is pending, at most
/// [`MAX_EVENTS_PER_FRAME`] events (a resize sets `size`). Whether any came.
fn take_input(
    app: &mut App,
    workers: &mut Workers,
    input: &Receiver<Event>,
    size: &mut ratatui::layout::Size,
    wait: Duration,
) -> Result<bool, AppError> {
    let mut next = input.recv_timeout(wait);
    let mut taken = 0;
    loop {
        match next {
            Ok(ev) => {
                if let Event::Resize(w, h) = ev {
                    *size = ratatui::layout::Size::new(w, h);
                }
                let effects = handle_event(app, &ev, *size);
                workers.perform(app, effects);
            }
            Err(RecvTimeoutError::Timeout) => return Ok(taken > 0),
            Err(RecvTimeoutError::Disconnected) => return Err(AppError::InputClosed),
        }
        taken += 1;
        if taken >= MAX_EVENTS_PER_FRAME || app.quit {
            return Ok(true);
        }
        next = input.try_recv().map_err(|e| match e {
            TryRecvError::Empty => RecvTimeoutError::Timeout,
            TryRecvError::Disconnected => RecvTimeoutError::Disconnected,
        });
    }
}

fn event_loop(
    guard: &mut Guard,
    app: &mut App,
    workers: &mut Workers,
    input: &Receiver<Event>,
    (stop, suspend): (&std::sync::atomic::AtomicUsize, &std::sync::atomic::AtomicBool),
) -> Result<(), AppError> {
    let mut heartbeat = Instant::now();
    let mut size = guard.terminal.size()?;
    // a frame is drawn when something changed (what the workers sent, a key, a resize) or the
    // screen is animating, at most at the frame rate: idle is idle
    let mut changed = true;
    while !app.quit && terminal::stopped(stop).is_none() {
        let frame_start = Instant::now();
        if terminal::take(suspend) {
            guard.suspend()?;
            size = guard.terminal.size()?;
            changed = true;
        }
        changed |= workers.collect(app)?;
        if changed || app.animating() {
            guard.terminal.draw(|f| f.render_widget(&*app, f.area()))?;
            app.frame_drawn();
            changed = false;
        }
        // A frame with no change writes nothing: write something harmless once a second, so
        // that a terminal that has gone away shows as a failed write.
        if heartbeat.elapsed() >= Duration::from_secs(1) {
            heartbeat = Instant::now();
            ratatui::crossterm::execute!(std::io::stdout(), ratatui::crossterm::cursor::Hide)
                .map_err(AppError::Gone)?;
        }
        if app.recording.is_some() {
            changed |= workers.record_for(app, RECORDING_SHARE.saturating_sub(frame_start.elapsed()))?;
        }
        // wait for input until the next frame is due, then take what is pending (bounded)
        changed |= take_input(app, workers, input, &mut size, FRAME.saturating_sub(frame_start.elapsed()))?;
    }
    Ok(())
}

/// A line on standard error that is lost, not a panic, where standard error cannot be written.
fn say(line: &str) {
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr(), "{line}");
}
