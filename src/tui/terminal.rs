//! The terminal's setup and its restoration on every exit: a guard whose `Drop` restores it
//! (raw mode off, alternate screen left, cursor shown, mouse capture off), a panic hook that
//! does the same in any thread before the panic is reported, the signals that end the app as
//! `q` does, and SIGTSTP, which suspends it until SIGCONT.

use std::io::Write as _;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use ratatui::DefaultTerminal;
use ratatui::crossterm::cursor::Show;
use ratatui::crossterm::event::{DisableMouseCapture, EnableMouseCapture};
use ratatui::crossterm::execute;

/// Restores the terminal when dropped.
pub struct Guard {
    /// The terminal, drawing on the alternate screen.
    pub terminal: DefaultTerminal,
}

/// Puts everything back as it was. Safe to call more than once, from any thread.
pub fn restore() {
    let mut out = std::io::stdout();
    let _ = execute!(out, DisableMouseCapture, Show);
    ratatui::restore();
    let _ = out.flush();
}

impl Guard {
    /// Enters raw mode and the alternate screen, turns mouse capture on, and makes a panic in
    /// any thread restore the terminal before it is reported.
    #[must_use]
    pub fn new() -> Self {
        let terminal = ratatui::init();
        let ratatui_hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore();
            ratatui_hook(info);
        }));
        let _ = execute!(std::io::stdout(), EnableMouseCapture);
        Self { terminal }
    }
}

impl Guard {
    /// SIGTSTP: the terminal is put back as it was and the app stops, as a shell expects; on
    /// SIGCONT it takes the terminal again (raw mode, the alternate screen, mouse capture) and
    /// the next frame is drawn whole.
    ///
    /// # Errors
    /// The terminal cannot be taken again.
    pub fn suspend(&mut self) -> std::io::Result<()> {
        restore();
        #[cfg(unix)]
        signal_hook::low_level::emulate_default_handler(signal_hook::consts::SIGTSTP)?;
        // continued
        ratatui::crossterm::terminal::enable_raw_mode()?;
        execute!(
            std::io::stdout(),
            ratatui::crossterm::terminal::EnterAlternateScreen,
            EnableMouseCapture,
            ratatui::crossterm::cursor::Hide,
            ratatui::crossterm::terminal::Clear(ratatui::crossterm::terminal::ClearType::All)
        )?;
        // both buffers blank, so the next frame is written whole (`clear` would ask the
        // terminal where its cursor is, and the input thread would take the answer)
        self.terminal.swap_buffers();
        self.terminal.swap_buffers();
        Ok(())
    }
}

impl Default for Guard {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        restore();
    }
}

/// The signals that end the app as `q` does: SIGTERM and SIGINT everywhere; on Unix SIGHUP,
/// SIGQUIT and every other signal whose default is to end the process and that the app does not
/// use (SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ): each left the terminal in
/// the alternate screen with the mouse reported and lost the editor's unsaved edits. SIGPIPE is
/// ignored by the Rust runtime: a write to a closed pipe is an error, not an end.
#[cfg(unix)]
const STOPPING: [std::ffi::c_int; 11] = {
    use signal_hook::consts::{
        SIGALRM, SIGHUP, SIGINT, SIGPROF, SIGQUIT, SIGTERM, SIGUSR1, SIGUSR2, SIGVTALRM, SIGXCPU, SIGXFSZ,
    };
    [SIGTERM, SIGHUP, SIGINT, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ]
};
#[cfg(not(unix))]
const STOPPING: [std::ffi::c_int; 2] = [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT];

/// Where the stopping signals ([`STOPPING`]) leave their number:
/// the loop sees it and ends as `q` does, so the terminal is restored then too, and the app
/// exits with 128 + the number.
///
/// # Errors
/// The handlers cannot be installed.
pub fn stop_signals() -> std::io::Result<Arc<AtomicUsize>> {
    let stop = Arc::new(AtomicUsize::new(0));
    for sig in STOPPING {
        signal_hook::flag::register_usize(sig, Arc::clone(&stop), sig as usize)?;
    }
    Ok(stop)
}

/// The stop signal that has come, if one has.
#[must_use]
pub fn stopped(flag: &AtomicUsize) -> Option<i32> {
    i32::try_from(flag.load(Ordering::Relaxed)).ok().filter(|&n| n != 0)
}

/// A flag that SIGTSTP raises: the loop suspends the app ([`Guard::suspend`]). Where there is
/// no SIGTSTP (Windows) the flag is never raised.
///
/// # Errors
/// The handler cannot be installed.
#[cfg_attr(not(unix), allow(clippy::unnecessary_wraps, reason = "it can fail only where SIGTSTP is registered"))]
pub fn suspend_signal() -> std::io::Result<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    #[cfg(unix)]
    signal_hook::flag::register(signal_hook::consts::SIGTSTP, Arc::clone(&flag))?;
    Ok(flag)
}

/// Takes a raised flag down: whether it was raised.
#[must_use]
pub fn take(flag: &AtomicBool) -> bool {
    flag.swap(false, Ordering::Relaxed)
}
