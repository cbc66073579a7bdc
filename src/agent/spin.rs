//! Reading the other end of a pipe without going to sleep at once: for a few microseconds the
//! read asks again (the pipe set not to block) before it sleeps until something comes.
//!
//! Each step of the protocol is one round trip, and on a machine whose idle processors halt
//! (a virtual machine above all) most of a round trip is waking the sleeper up: measured here,
//! a line to `cat` and back costs 11–25 µs while the two processes work under 3 µs of it. A
//! reader that asks for a while before it sleeps is awake when the answer comes.
//!
//! The asking is bounded ([`SpinWait::BUDGET`]) and backs off: after a read that ran out of time
//! (a slow agent, or a machine too busy to run both ends at once) the next reads sleep at once,
//! 2 of them after one such read, 4 after two in a row, up to [`SpinWait::BACK_OFF`].
//!
//! A reader given a flag to give up on ([`SpinReader::giving_up_on`]) sleeps in slices of at
//! most [`GIVE_UP_SLICE`] and, once the flag is set and nothing is left to read, ends the read
//! with an error: a process still holding the pipe's other end (a detached grandchild of an
//! agent that was stopped) cannot hold the reader.

#[cfg(unix)]
use std::io::ErrorKind;
use std::io::Read;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
#[cfg(unix)]
use std::sync::atomic::Ordering;
use std::time::Duration;
#[cfg(unix)]
use std::time::Instant;

/// When a read asks again before it sleeps: the budget and its back-off.
#[derive(Debug, Default, Clone)]
#[cfg_attr(not(unix), allow(dead_code))]
pub struct SpinWait {
    /// Reads left that go to sleep at once (after one that ran out of time).
    skip: u32,
    /// Reads in a row that ran out of time (each doubles the back-off).
    misses: u32,
}

#[cfg_attr(not(unix), allow(dead_code))]
impl SpinWait {
    /// The longest a read asks again before it sleeps.
    pub const BUDGET: Duration = Duration::from_micros(50);
    /// The most reads that sleep at once after reads that ran out of time.
    pub const BACK_OFF: u32 = 256;

    /// A read begins: whether it may ask again before it sleeps (not while backing off).
    fn begin(&mut self) -> bool {
        if self.skip > 0 {
            self.skip -= 1;
            return false;
        }
        true
    }

    /// A read that asked found something in time.
    fn in_time(&mut self) {
        self.misses = 0;
    }

    /// A read ran out of time: the next ones sleep at once, twice as many as last time.
    fn ran_out(&mut self) {
        self.misses = self.misses.saturating_add(1);
        self.skip = (1u32 << self.misses.min(31)).min(Self::BACK_OFF);
    }
}

/// A reader of a pipe that asks again for [`SpinWait::BUDGET`] before it sleeps. Anything else
/// (a terminal, a file) is read as it is; the pipe's own setting comes back when it is dropped.
#[derive(Debug)]
pub struct SpinReader<R> {
    inner: R,
    /// `None` when `inner` is not a pipe (or not on Unix): read as it is.
    #[cfg_attr(not(unix), allow(dead_code))]
    spin: Option<SpinWait>,
    /// The pipe (a second descriptor of it) and its flags before it was set not to block.
    #[cfg(unix)]
    restore: Option<(std::os::fd::OwnedFd, rustix::fs::OFlags)>,
    /// Set when the writer is known gone (stopped or exited): a read that finds nothing ends.
    #[cfg_attr(not(unix), allow(dead_code))]
    give_up: Option<Arc<AtomicBool>>,
}

/// The longest a reader that may give up sleeps before it looks at its flag again.
pub const GIVE_UP_SLICE: Duration = Duration::from_millis(20);

#[cfg(unix)]
impl<R: Read + std::os::fd::AsFd> SpinReader<R> {
    /// Reads `inner`; if it is a pipe, sets it not to block.
    pub fn new(inner: R) -> Self {
        use rustix::fs::{FileType, OFlags, fcntl_getfl, fcntl_setfl, fstat};
        let fd = inner.as_fd();
        let pipe = fstat(fd).is_ok_and(|st| FileType::from_raw_mode(st.st_mode) == FileType::Fifo);
        // a second descriptor to set the flags back with when dropped (`R` may be gone by then)
        let restore = pipe.then(|| Some((fd.try_clone_to_owned().ok()?, fcntl_getfl(fd).ok()?))).flatten();
        let restore = restore.filter(|(_, f)| fcntl_setfl(fd, *f | OFlags::NONBLOCK).is_ok());
        Self { inner, spin: restore.is_some().then(SpinWait::default), restore, give_up: None }
    }
}

/// Sleeps until `pipe` has something to read or has been closed, or at most `slice`.
#[cfg(unix)]
fn sleep_until_readable(pipe: &impl std::os::fd::AsFd, slice: Option<Duration>) {
    use rustix::event::{PollFd, PollFlags, Timespec, poll};
    let mut ready = [PollFd::new(pipe, PollFlags::IN)];
    let timeout = slice.map(|d| Timespec { tv_sec: d.as_secs() as _, tv_nsec: d.subsec_nanos() as _ });
    // an error or a signal: the read after it tells
    let _ = poll(&mut ready, timeout.as_ref());
}

#[cfg(not(unix))]
impl<R: Read> SpinReader<R> {
    /// Reads `inner` as it is.
    pub fn new(inner: R) -> Self {
        Self { inner, spin: None, give_up: None }
    }
}

#[cfg(unix)]
impl<R: Read + std::os::fd::AsFd> Read for SpinReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let Some(spin) = self.spin.as_mut() else { return self.inner.read(buf) };
        let mut asking = spin.begin();
        let mut since = None;
        loop {
            // looked at before the read: what was written before the writer went is still read
            let gone = self.give_up.as_ref().is_some_and(|g| g.load(Ordering::Acquire));
            match self.inner.read(buf) {
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::Interrupted) => {}
                read => {
                    if asking {
                        spin.in_time();
                    }
                    return read;
                }
            }
            if gone {
                return Err(std::io::Error::new(ErrorKind::BrokenPipe, "the writer is gone"));
            }
            if asking && since.get_or_insert_with(Instant::now).elapsed() <= SpinWait::BUDGET {
                std::hint::spin_loop();
                continue;
            }
            if asking {
                spin.ran_out();
                asking = false;
            }
            sleep_until_readable(&self.inner, self.give_up.as_ref().map(|_| GIVE_UP_SLICE));
        }
    }
}

#[cfg(not(unix))]
impl<R: Read> Read for SpinReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.inner.read(buf)
    }
}

impl<R> SpinReader<R> {
    /// The reader gives up once `flag` is set and nothing is left to read (on Unix, for a pipe).
    #[must_use]
    pub fn giving_up_on(mut self, flag: Arc<AtomicBool>) -> Self {
        self.give_up = Some(flag);
        self
    }

    /// What is read.
    pub fn get_ref(&self) -> &R {
        &self.inner
    }
}

#[cfg(unix)]
impl<R> Drop for SpinReader<R> {
    /// The pipe set back to block, as it was.
    fn drop(&mut self) {
        if let Some((fd, flags)) = self.restore.take() {
            let _ = rustix::fs::fcntl_setfl(fd, flags);
        }
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::{SpinReader, SpinWait};
    use std::io::{BufRead, BufReader, Read, Write};
    use std::time::{Duration, Instant};

    fn nonblocking(r: &std::io::PipeReader) -> bool {
        rustix::fs::fcntl_getfl(r).expect("flags").contains(rustix::fs::OFlags::NONBLOCK)
    }

    #[test]
    fn a_line_waiting_is_read_at_once() {
        let (reader, mut writer) = std::io::pipe().expect("pipe");
        writer.write_all(b"{}\n").expect("write");
        let mut r = BufReader::new(SpinReader::new(reader));
        let mut line = String::new();
        let start = Instant::now();
        r.read_line(&mut line).expect("read");
        assert_eq!(line, "{}\n");
        assert!(start.elapsed() < SpinWait::BUDGET, "{:?}", start.elapsed());
        assert_eq!(r.get_ref().spin.as_ref().map(|s| (s.skip, s.misses)), Some((0, 0)));
    }

    #[test]
    fn a_late_line_is_read_after_sleeping_and_the_next_reads_sleep_at_once() {
        let (reader, mut writer) = std::io::pipe().expect("pipe");
        let late = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(30));
            writer.write_all(b"late\n").expect("write");
            writer
        });
        let mut r = BufReader::new(SpinReader::new(reader));
        let mut line = String::new();
        r.read_line(&mut line).expect("read");
        assert_eq!(line, "late\n", "a read that ran out of time sleeps until the line comes");
        let spin = r.get_ref().spin.as_ref().map(|s| (s.skip, s.misses));
        assert_eq!(spin, Some((2, 1)), "then the next 2 reads sleep at once");
        drop(late.join());
    }

    #[test]
    fn the_back_off_doubles_up_to_its_bound_and_an_answer_in_time_ends_it() {
        let mut s = SpinWait::default();
        let mut skips = vec![];
        for _ in 0..10 {
            s.ran_out();
            skips.push(s.skip);
        }
        assert_eq!(skips, [2, 4, 8, 16, 32, 64, 128, 256, 256, 256]);
        assert!(!s.begin(), "backing off: the read sleeps at once");
        s.in_time();
        s.ran_out();
        assert_eq!(s.skip, 2);
    }

    #[test]
    fn the_end_of_the_pipe_is_read_as_its_end() {
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(writer);
        let mut r = SpinReader::new(reader);
        assert_eq!(r.read(&mut [0; 8]).expect("read"), 0);
    }

    #[test]
    fn a_pipe_is_set_not_to_block_while_read_and_set_back_after() {
        let (reader, _writer) = std::io::pipe().expect("pipe");
        let copy = reader.try_clone().expect("clone");
        assert!(!nonblocking(&copy));
        let r = SpinReader::new(reader);
        assert!(nonblocking(&copy), "one description: the copy sees the setting");
        drop(r);
        assert!(!nonblocking(&copy), "set back when the reader is dropped");
    }

    #[test]
    fn a_file_is_read_as_it_is() {
        let mut f = tempfile::tempfile().expect("file");
        f.write_all(b"x\n").expect("write");
        let r = SpinReader::new(f);
        assert!(r.spin.is_none(), "only a pipe asks again");
    }
}
