//! The agent's process: started by `sh -c`, asked one line at a time, each answer awaited at
//! most the timeout (a watchdog thread stops an agent that takes longer, so no read hangs); its
//! standard error kept, the last lines of it, for the message when it fails. When the agent
//! exits or is stopped, the read of its output ends too (whatever still holds the pipe), and at
//! every end everything it started is stopped ([`super::reap`]).

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use super::reap::Started;
use super::spin::SpinReader;
use super::{AgentError, AgentSpec};

/// Lines of the agent's standard error kept.
const STDERR_LINES: usize = 12;

/// The watchdog's view of the question under way.
struct Watch {
    /// Nanoseconds after `base` by which the answer is due; 0 when nothing is asked.
    deadline: AtomicU64,
    /// The watchdog stopped the agent.
    fired: AtomicBool,
    /// The process is being closed: the watchdog ends.
    closed: AtomicBool,
    /// The agent is gone (stopped or exited): a read that finds nothing left ends.
    gone: Arc<AtomicBool>,
    base: Instant,
}

/// A running agent.
pub struct AgentProcess {
    child: Arc<Mutex<Child>>,
    stdin: Option<BufWriter<ChildStdin>>,
    stdout: BufReader<SpinReader<ChildStdout>>,
    stderr: Arc<Mutex<VecDeque<String>>>,
    watch: Arc<Watch>,
    timeout: Duration,
    /// The run's end (`AgentSpec::deadline`), with the limit it stands for.
    until: Option<(Instant, Duration)>,
    line: String,
    /// The questions sent and not yet answered, oldest first (their types, for messages).
    pending: VecDeque<&'static str>,
    /// The question the last answer read was to.
    answered: &'static str,
    /// What to stop at the end.
    started: Started,
}

impl std::fmt::Debug for AgentProcess {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AgentProcess").field("timeout", &self.timeout).finish_non_exhaustive()
    }
}

/// The first words of a question, for messages: `act`, `learn` (its type).
/// (Every line qmaze sends starts `{"type":"…"`: read there, not parsed.)
fn question(msg: &str) -> &str {
    msg.strip_prefix(r#"{"type":""#).and_then(|rest| rest.split_once('"')).map_or("message", |(t, _)| t)
}

/// Stops the agent and everything it started, then the shell itself.
fn stop(child: &mut Child, started: Started) {
    started.stop_all();
    let _ = child.kill();
}

/// The watchdog, every `tick` until the process is closed: an answer overdue stops the agent;
/// an agent that exited has what it left running stopped; either way the read ends.
fn keep_watch(w: &Watch, child: &Mutex<Child>, started: Started, tick: Duration) {
    while !w.closed.load(Ordering::Relaxed) {
        std::thread::sleep(tick);
        let due = w.deadline.load(Ordering::Relaxed);
        let mut c = child.lock().unwrap_or_else(PoisonError::into_inner);
        if due != 0 && w.base.elapsed().as_nanos() > u128::from(due) {
            w.fired.store(true, Ordering::Relaxed);
            stop(&mut c, started);
            w.gone.store(true, Ordering::Release);
            return;
        }
        if matches!(c.try_wait(), Ok(Some(_)) | Err(_)) {
            started.stop_all();
            w.gone.store(true, Ordering::Release);
            return;
        }
    }
}

/// `line` cut at 200 characters.
fn cut(line: &str) -> String {
    let mut s: String = line.chars().take(200).collect();
    if s.len() < line.len() {
        s.push('…');
    }
    s
}

impl AgentProcess {
    /// Starts `spec`'s command with `sh -c` (its memory bounded by the shell's `ulimit -d` when
    /// `spec.memory` says so); each answer is awaited at most `spec.timeout`.
    ///
    /// # Errors
    /// The shell cannot be started.
    pub fn spawn(spec: &AgentSpec) -> Result<Self, AgentError> {
        let (command, timeout) = (spec.command.as_str(), spec.timeout);
        let spawn_error = |e: std::io::Error| AgentError::Spawn { command: command.to_owned(), reason: e.to_string() };
        let mut shell = Command::new("sh");
        match spec.memory {
            // the limit set by the shell, then the command run in it (`$1`, as it was given)
            Some(bytes) => {
                shell.arg("-c").arg(format!("ulimit -d {}; eval \"$1\"", bytes.div_ceil(1024))).arg("sh").arg(command)
            }
            None => shell.arg("-c").arg(command),
        };
        shell.stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped());
        // a group of its own: stopping it stops what the shell started too
        #[cfg(unix)]
        std::os::unix::process::CommandExt::process_group(&mut shell, 0);
        let mut child = shell.spawn().map_err(spawn_error)?;
        let pipes = (child.stdin.take(), child.stdout.take(), child.stderr.take());
        let (Some(stdin), Some(stdout), Some(err)) = pipes else {
            let started = Started { shell: child.id(), pipe: None };
            stop(&mut child, started);
            return Err(spawn_error(std::io::Error::other("no pipes")));
        };
        let started = Started::new(child.id(), &stdout);
        let stderr = Arc::new(Mutex::new(VecDeque::new()));
        let kept = Arc::clone(&stderr);
        std::thread::spawn(move || {
            // lines read 4 KiB at most at a time: a long one is kept in pieces, never whole
            let mut r = BufReader::new(err);
            let mut piece = Vec::new();
            while let Ok(n) = (&mut r).take(4096).read_until(b'\n', &mut piece) {
                if n == 0 {
                    break;
                }
                let line = String::from_utf8_lossy(&piece).trim_end().to_owned();
                piece.clear();
                let mut k = kept.lock().unwrap_or_else(PoisonError::into_inner);
                if k.len() == STDERR_LINES {
                    k.pop_front();
                }
                k.push_back(cut(&line));
            }
        });
        let child = Arc::new(Mutex::new(child));
        let gone = Arc::new(AtomicBool::new(false));
        let watch = Arc::new(Watch {
            deadline: AtomicU64::new(0),
            fired: AtomicBool::new(false),
            closed: AtomicBool::new(false),
            gone: Arc::clone(&gone),
            base: Instant::now(),
        });
        let (w, c) = (Arc::clone(&watch), Arc::clone(&child));
        let tick = (timeout / 20).clamp(Duration::from_millis(1), Duration::from_millis(20));
        std::thread::spawn(move || keep_watch(&w, &c, started, tick));
        Ok(Self {
            child,
            stdin: Some(BufWriter::new(stdin)),
            stdout: BufReader::new(SpinReader::new(stdout).giving_up_on(gone)),
            stderr,
            watch,
            timeout,
            until: None,
            line: String::new(),
            pending: VecDeque::new(),
            answered: "message",
            started,
        })
    }

    /// Answers awaited until `deadline` at most: the run's end and the limit it stands for
    /// ([`super::AgentSpec::deadline`]).
    #[must_use]
    pub const fn until(mut self, deadline: Option<(Instant, Duration)>) -> Self {
        self.until = deadline;
        self
    }

    /// When the answer now awaited is due, from the watch's base: the timeout's end, or the
    /// run's end where that comes first.
    fn due(&self) -> Duration {
        let by_timeout = self.watch.base.elapsed() + self.timeout;
        self.until.map_or(by_timeout, |(end, _)| by_timeout.min(end.saturating_duration_since(self.watch.base)))
    }

    /// The last lines of the agent's standard error, as the end of a message (`""` if none).
    #[must_use]
    pub fn stderr_tail(&self) -> String {
        // what it wrote just before it exited may still be on its way
        std::thread::sleep(Duration::from_millis(20));
        let k = self.stderr.lock().unwrap_or_else(PoisonError::into_inner);
        if k.is_empty() {
            return String::new();
        }
        let lines: Vec<&str> = k.iter().map(String::as_str).collect();
        format!("; its standard error ended:\n  {}", lines.join("\n  "))
    }

    /// Queues `msg` (one line) to be sent with the next [`AgentProcess::answer`]: questions
    /// sent together cost one wake-up of the agent instead of one each.
    pub fn send(&mut self, msg: &str) {
        // the types qmaze sends, named once
        let name =
            ["start", "act", "learn", "values", "end"].into_iter().find(|&t| t == question(msg)).unwrap_or("message");
        self.pending.push_back(name);
        if let Some(w) = self.stdin.as_mut()
            && w.write_all(msg.as_bytes()).and_then(|()| w.write_all(b"\n")).is_err()
        {
            self.stdin = None;
        }
    }

    /// Sends what is queued and reads the answer to the oldest question, without its line end;
    /// at most `limit` bytes are read.
    ///
    /// # Errors
    /// The agent exited, closed its output or did not answer within the timeout.
    pub fn answer(&mut self, limit: u64) -> Result<&str, AgentError> {
        self.answered = self.pending.pop_front().unwrap_or("message");
        let due = self.due();
        self.watch.deadline.store(u64::try_from(due.as_nanos()).unwrap_or(u64::MAX).max(1), Ordering::Relaxed);
        let sent = self.stdin.as_mut().is_some_and(|w| w.flush().is_ok());
        self.line.clear();
        let read = if sent { (&mut self.stdout).take(limit).read_line(&mut self.line) } else { Ok(0) };
        self.watch.deadline.store(0, Ordering::Relaxed);
        match read {
            Ok(0) | Err(_) => Err(self.gone()),
            Ok(_) if !self.line.ends_with('\n') && self.line.len() as u64 >= limit => Err(AgentError::BadAnswer {
                asked: format!("`{}`", self.answered),
                expected: format!("a line of at most {limit} bytes"),
                line: cut(&self.line),
                stderr: String::new(),
            }),
            Ok(_) => Ok(self.line.trim_end_matches(['\n', '\r'])),
        }
    }

    /// Sends what is queued and reads the answer to the oldest question, a table, as it comes
    /// ([`super::values::read_table`]): at most `limit` bytes, each row handed to `row`.
    ///
    /// # Errors
    /// As [`AgentProcess::answer`], and a table refused.
    pub fn answer_table(
        &mut self,
        limit: u64,
        states: usize,
        row: impl FnMut(usize, [f64; 4]),
    ) -> Result<bool, AgentError> {
        use super::values::{Streamed, read_table};
        self.answered = self.pending.pop_front().unwrap_or("message");
        let due = self.due();
        self.watch.deadline.store(u64::try_from(due.as_nanos()).unwrap_or(u64::MAX).max(1), Ordering::Relaxed);
        let sent = self.stdin.as_mut().is_some_and(|w| w.flush().is_ok());
        let read = if sent { read_table(&mut self.stdout, limit, states, row) } else { Err(Streamed::Gone) };
        self.watch.deadline.store(0, Ordering::Relaxed);
        let asked = format!("`{}`", self.answered);
        match read {
            Ok(table) => Ok(table),
            Err(Streamed::Gone) => Err(self.gone()),
            Err(Streamed::TooLong) => Err(AgentError::BadAnswer {
                asked,
                expected: format!("a line of at most {limit} bytes"),
                line: String::from("(longer)"),
                stderr: String::new(),
            }),
            Err(Streamed::Refused(r, tail)) => {
                Err(AgentError::BadAnswer { asked, expected: r.0, line: cut(&tail), stderr: self.stderr_tail() })
            }
        }
    }

    /// Sends `msg` and reads its answer ([`AgentProcess::answer`]).
    ///
    /// # Errors
    /// As [`AgentProcess::answer`].
    pub fn ask(&mut self, msg: &str, limit: u64) -> Result<&str, AgentError> {
        self.send(msg);
        self.answer(limit)
    }

    /// Why no answer came: the watchdog stopped it, or it exited.
    fn gone(&self) -> AgentError {
        let asked = format!("`{}`", self.answered);
        if self.watch.fired.load(Ordering::Relaxed) {
            if let Some((_, limit)) = self.until.filter(|&(end, _)| Instant::now() >= end) {
                return AgentError::OutOfTime {
                    asked,
                    seconds: format!("{}", limit.as_secs_f64()),
                    stderr: self.stderr_tail(),
                };
            }
            let seconds = format!("{}", self.timeout.as_secs_f64());
            return AgentError::Timeout { asked, seconds, stderr: self.stderr_tail() };
        }
        let start = Instant::now();
        let status = loop {
            let status = self.child.lock().unwrap_or_else(PoisonError::into_inner).try_wait();
            match status {
                Ok(Some(s)) => break format!(" ({s})"),
                _ if start.elapsed() > Duration::from_millis(500) => break String::new(),
                _ => std::thread::sleep(Duration::from_millis(5)),
            }
        };
        AgentError::Exited { asked, status, stderr: self.stderr_tail() }
    }

    /// The last answer refused, as an error: what was asked, expected and received.
    #[must_use]
    pub fn refused(&self, expected: String) -> AgentError {
        AgentError::BadAnswer {
            asked: format!("`{}`", self.answered),
            expected,
            line: cut(self.line.trim_end_matches(['\n', '\r'])),
            stderr: self.stderr_tail(),
        }
    }
}

impl Drop for AgentProcess {
    /// `end`, then the agent has a second to exit before it is stopped; what it started is
    /// stopped either way.
    fn drop(&mut self) {
        if let Some(mut w) = self.stdin.take() {
            let _ =
                w.write_all(super::protocol::END.as_bytes()).and_then(|()| w.write_all(b"\n")).and_then(|()| w.flush());
        }
        let start = Instant::now();
        loop {
            let mut child = self.child.lock().unwrap_or_else(PoisonError::into_inner);
            match child.try_wait() {
                Ok(Some(_)) | Err(_) => {
                    self.started.stop_all();
                    break;
                }
                Ok(None) if start.elapsed() > Duration::from_secs(1) => {
                    stop(&mut child, self.started);
                    let _ = child.wait();
                    break;
                }
                Ok(None) => {}
            }
            drop(child);
            std::thread::sleep(Duration::from_millis(2));
        }
        self.watch.closed.store(true, Ordering::Relaxed);
    }
}
