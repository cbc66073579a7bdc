//! Everything an agent started, stopped: its process group, the processes descended from it
//! (a helper that left the group with `setsid` among them) and any process still holding the
//! agent's standard output (a detached grandchild whose parent has gone), so that nothing an
//! agent starts outlives its run or holds qmaze's read of the pipe.
//!
//! The group is stopped on every Unix; the descendants and the holders of the pipe are found
//! in `/proc`, on Linux.

/// What to stop when an agent's run ends: the shell's pid (its process group's id too) and the
/// pipe its standard output is written into.
#[derive(Debug, Clone, Copy)]
pub struct Started {
    /// The shell `sh -c` qmaze started, leader of the agent's process group.
    pub shell: u32,
    /// The inode of the agent's standard output pipe (`None` where it cannot be read).
    pub pipe: Option<u64>,
}

impl Started {
    /// The pipe's inode of `stdout`, qmaze's read end of the agent's standard output.
    #[cfg(unix)]
    pub fn new(shell: u32, stdout: &impl std::os::fd::AsFd) -> Self {
        let pipe = rustix::fs::fstat(stdout).ok().map(|st| st.st_ino);
        Self { shell, pipe }
    }

    /// No pipe to follow off Unix.
    #[cfg(not(unix))]
    pub fn new<T>(shell: u32, _stdout: &T) -> Self {
        Self { shell, pipe: None }
    }

    /// Stops (SIGKILL) everything the agent started, the shell included. Safe to call more than
    /// once: what is gone is not found again.
    pub fn stop_all(self) {
        #[cfg(target_os = "linux")]
        let found = linux::started_by(self);
        #[cfg(unix)]
        {
            use rustix::process::{Pid, Signal, kill_process, kill_process_group};
            // the shell's pid is never 0 or 1 (init): a group id of 1 would signal every process
            if let Some(group) = Pid::from_raw(self.shell as i32).filter(|p| p.as_raw_nonzero().get() > 1) {
                let _ = kill_process_group(group, Signal::KILL);
            }
            #[cfg(target_os = "linux")]
            for pid in found {
                if let Some(p) = Pid::from_raw(pid) {
                    let _ = kill_process(p, Signal::KILL);
                }
            }
        }
    }
}

#[cfg(target_os = "linux")]
mod linux {
    use std::collections::HashMap;

    use super::Started;

    /// The processes to stop: descendants of the shell and holders of its pipe (never qmaze).
    pub(super) fn started_by(started: Started) -> Vec<i32> {
        let me = std::process::id() as i32;
        let mut parent_of = HashMap::new();
        let mut holders = Vec::new();
        let pipe = started.pipe.map(|ino| format!("pipe:[{ino}]"));
        let Ok(procs) = std::fs::read_dir("/proc") else { return Vec::new() };
        for entry in procs.flatten() {
            let Some(pid) = entry.file_name().to_str().and_then(|n| n.parse::<i32>().ok()) else { continue };
            if pid == me {
                continue;
            }
            if let Some(ppid) = parent(pid) {
                parent_of.insert(pid, ppid);
            }
            if pipe.as_ref().is_some_and(|p| holds(pid, p)) {
                holders.push(pid);
            }
        }
        let shell = started.shell as i32;
        let descends = |mut pid: i32| {
            // a chain of parents ends at init; bounded by the table's size against a cycle
            for _ in 0..=parent_of.len() {
                match parent_of.get(&pid) {
                    Some(&p) if p == shell => return true,
                    Some(&p) if p > 1 => pid = p,
                    _ => return false,
                }
            }
            false
        };
        let mut found: Vec<i32> = parent_of.keys().copied().filter(|&p| descends(p)).collect();
        found.extend(holders);
        found.sort_unstable();
        found.dedup();
        found
    }

    /// The parent of `pid`, from `/proc/PID/stat` (its fourth field, after the name in parentheses).
    fn parent(pid: i32) -> Option<i32> {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
        stat.rsplit_once(')')?.1.split_whitespace().nth(1)?.parse().ok()
    }

    /// Whether `pid` has a descriptor open on `pipe` (`pipe:[INODE]`).
    fn holds(pid: i32, pipe: &str) -> bool {
        let Ok(fds) = std::fs::read_dir(format!("/proc/{pid}/fd")) else { return false };
        fds.flatten().any(|fd| std::fs::read_link(fd.path()).is_ok_and(|l| l.as_os_str() == pipe))
    }
}
