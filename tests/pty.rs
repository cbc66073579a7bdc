//! The real binary in a real (pseudo-)terminal: keys typed, the screen read back as a terminal
//! would show it (the `vt100` crate), signals and resizes, and the terminal's state after
//! every way out — alternate screen left, cursor shown, mouse reporting off, and (read by
//! `stty` in the same terminal) raw mode off.

#![cfg(all(unix, feature = "tui"))]

use std::io::{Read, Write};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use portable_pty::{Child, CommandBuilder, MasterPty, PtySize, native_pty_system};

/// How long anything may take before a test gives up.
const PATIENCE: Duration = Duration::from_secs(20);

/// The app running in a pseudo-terminal, under `sh`, which runs `stty -a` in the same terminal
/// once the app has exited and prints its exit code.
struct Term {
    parser: Arc<Mutex<vt100::Parser>>,
    /// Everything the terminal was sent, as text.
    output: Arc<Mutex<String>>,
    writer: Box<dyn Write + Send>,
    child: Box<dyn Child + Send + Sync>,
    master: Box<dyn MasterPty + Send>,
}

impl Term {
    /// `qmaze ARGS` in a `cols` × `rows` terminal, with `env` set.
    fn spawn(args: &str, env: &[(&str, &str)], cols: u16, rows: u16) -> Self {
        let pty = native_pty_system();
        let size = PtySize { rows, cols, pixel_width: 0, pixel_height: 0 };
        let pair = pty.openpty(size).expect("a pseudo-terminal");
        let script = format!(
            "{} {args}; code=$?; echo; echo \"EXIT=$code\"; stty -a; echo DONE; sleep 5",
            env!("CARGO_BIN_EXE_qmaze")
        );
        let mut cmd = CommandBuilder::new("sh");
        cmd.args(["-c", &script]);
        cmd.cwd(env!("CARGO_MANIFEST_DIR"));
        cmd.env("TERM", "xterm-256color");
        cmd.env_remove("NO_COLOR");
        for (k, v) in env {
            cmd.env(k, v);
        }
        let child = pair.slave.spawn_command(cmd).expect("spawn");
        drop(pair.slave);
        let parser = Arc::new(Mutex::new(vt100::Parser::new(nonzero(rows), nonzero(cols), 0)));
        let output = Arc::new(Mutex::new(String::new()));
        let mut reader = pair.master.try_clone_reader().expect("reader");
        let (p, o) = (Arc::clone(&parser), Arc::clone(&output));
        std::thread::spawn(move || {
            let mut buf = [0u8; 8192];
            while let Ok(n) = reader.read(&mut buf) {
                if n == 0 {
                    break;
                }
                p.lock().expect("parser").process(&buf[..n]);
                o.lock().expect("output").push_str(&String::from_utf8_lossy(&buf[..n]));
            }
        });
        let writer = pair.master.take_writer().expect("writer");
        Self { parser, output, writer, child, master: pair.master }
    }

    fn send(&mut self, keys: &str) {
        self.writer.write_all(keys.as_bytes()).expect("type");
        self.writer.flush().expect("flush");
    }

    /// The screen as text.
    fn screen(&self) -> String {
        self.parser.lock().expect("parser").screen().contents()
    }

    /// Waits until the screen satisfies `ok`; the screen then, or the last one seen.
    fn wait_for(&self, what: &str, ok: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        loop {
            let s = self.screen();
            if ok(&s) {
                return s;
            }
            assert!(start.elapsed() < PATIENCE, "waited for {what}; the screen:\n{s}");
            std::thread::sleep(Duration::from_millis(30));
        }
    }

    /// Waits for the app to end: its exit code, and what `stty -a` then said.
    fn wait_exit(&self) -> (i32, String) {
        let start = Instant::now();
        loop {
            let out = self.output.lock().expect("output").clone();
            if let Some(at) = out.rfind("EXIT=")
                && out[at..].contains("DONE")
            {
                let rest = &out[at + 5..];
                let code = rest.split_whitespace().next().and_then(|c| c.parse().ok()).expect("an exit code");
                return (code, rest.to_owned());
            }
            assert!(start.elapsed() < PATIENCE, "the app did not end; the screen:\n{}", self.screen());
            std::thread::sleep(Duration::from_millis(30));
        }
    }

    /// The app's own process (the shell's child).
    fn app_pid(&self) -> i32 {
        let sh = self.child.process_id().expect("the shell's pid");
        let start = Instant::now();
        loop {
            let children = std::fs::read_to_string(format!("/proc/{sh}/task/{sh}/children")).unwrap_or_default();
            if let Some(pid) = children.split_whitespace().next().and_then(|p| p.parse().ok()) {
                return pid;
            }
            assert!(start.elapsed() < PATIENCE, "the app never started");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn resize(&self, cols: u16, rows: u16) {
        self.master.resize(PtySize { rows, cols, pixel_width: 0, pixel_height: 0 }).expect("resize");
        self.parser.lock().expect("parser").set_size(nonzero(rows), nonzero(cols));
    }

    /// Asserts the terminal is as it was before the app: the main screen, the cursor shown,
    /// no mouse reporting, and `stty` reading canonical mode with echo (raw mode off).
    fn assert_restored(&self, stty: &str) {
        let parser = self.parser.lock().expect("parser");
        let screen = parser.screen();
        assert!(!screen.alternate_screen(), "the alternate screen was left");
        assert!(!screen.hide_cursor(), "the cursor is shown");
        assert_eq!(screen.mouse_protocol_mode(), vt100::MouseProtocolMode::None, "mouse reporting is off");
        let flags: Vec<&str> = stty.split(|c: char| c.is_whitespace() || c == ';').collect();
        assert!(flags.contains(&"icanon") && flags.contains(&"echo"), "raw mode is off: {stty}");
    }
}

fn nonzero(n: u16) -> std::num::NonZeroU16 {
    std::num::NonZeroU16::new(n).expect("a terminal has a size")
}

impl Drop for Term {
    fn drop(&mut self) {
        let _ = self.child.kill();
    }
}

/// A fresh folder of the test's own, removed when dropped.
fn scratch(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("qmaze-pty-{tag}-")).tempdir().expect("a temporary folder")
}

/// The live screen's first frame is up.
fn started(s: &str) -> bool {
    s.contains("qmaze") && s.contains("learning stage") && s.contains("Progress")
}

/// The episode counter shown (the largest number after an `episode `, its thousands apart).
fn episode(s: &str) -> u64 {
    s.split("episode ")
        .skip(1)
        .filter_map(|r| {
            let b = r.as_bytes();
            let mut digits = String::new();
            for (i, &c) in b.iter().enumerate() {
                match c {
                    b'0'..=b'9' => digits.push(c as char),
                    b' ' if b.get(i + 1).is_some_and(u8::is_ascii_digit) && !digits.is_empty() => {}
                    _ => break,
                }
            }
            digits.parse().ok()
        })
        .max()
        .unwrap_or(0)
}

#[test]
fn space_runs_the_episodes_and_q_quits_with_the_terminal_restored() {
    let mut t = Term::spawn("", &[], 80, 24);
    // the first frame may come before the trainer's first snapshot ("starting…"): wait for the
    // snapshot, then read what a paused start shows
    let first = t.wait_for("the first snapshot", |s| started(s) && steps(s).is_some());
    assert!(first.contains("paused"), "it starts paused:\n{first}");
    assert_eq!(steps(&first), Some(0), "no step before Space:\n{first}");
    assert!(episode(&first) <= 1, "the first episode at most:\n{first}");
    // paused stays paused: a later snapshot still counts no step
    std::thread::sleep(Duration::from_millis(300));
    let later = t.screen();
    assert_eq!(steps(&later), Some(0), "paused, yet it stepped:\n{later}");
    // run, then up the ladder to turbo: the episode counter moves
    t.send(" ]]]]]]");
    t.wait_for("episodes counted", |s| episode(s) >= 3);
    t.send("q");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    t.assert_restored(&stty);
}

#[test]
fn ctrl_c_quits_with_the_terminal_restored() {
    let mut t = Term::spawn("--maze close", &[], 120, 40);
    t.wait_for("the live screen", started);
    t.send("\u{3}");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    t.assert_restored(&stty);
}

#[test]
fn sigterm_and_sighup_restore_the_terminal() {
    // USR1, USR2 and ALRM end a process by default: they left the alternate screen on
    for (signal, number) in
        [("TERM", 15), ("HUP", 1), ("INT", 2), ("QUIT", 3), ("USR1", 10), ("USR2", 12), ("ALRM", 14)]
    {
        let mut t = Term::spawn("", &[], 80, 24);
        t.wait_for("the live screen", started);
        t.send(" ");
        let pid = t.app_pid();
        let sent = std::process::Command::new("kill").args([&format!("-{signal}"), &pid.to_string()]).status();
        assert!(sent.expect("kill").success());
        let (code, stty) = t.wait_exit();
        assert_eq!(code, 128 + number, "SIG{signal} ends the app as q does, with the status a shell expects");
        t.assert_restored(&stty);
    }
}

#[test]
fn a_resize_to_20x5_and_back_keeps_it_running() {
    let mut t = Term::spawn("", &[], 80, 24);
    t.wait_for("the live screen", started);
    t.resize(20, 5);
    t.wait_for("the too-small notice", |s| s.contains("too small"));
    t.resize(120, 40);
    let back = t.wait_for("the full screen again", |s| started(s) && !s.contains("too small"));
    assert!(back.contains("Parameters"), "{back}");
    t.send("q");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    t.assert_restored(&stty);
}

#[test]
fn a_panic_in_the_trainer_ends_the_app_with_a_message_and_the_terminal_restored() {
    let mut t = Term::spawn("", &[("QMAZE_TEST_PANIC", "1")], 80, 24);
    t.wait_for("the live screen", started);
    t.send(" ");
    let (code, stty) = t.wait_exit();
    assert_ne!(code, 0, "a dead trainer is a failure");
    let out = t.output.lock().expect("output").clone();
    assert!(out.contains("the trainer thread stopped"), "the app says why: {out}");
    assert!(out.contains("QMAZE_TEST_PANIC"), "with the panic's message: {out}");
    t.assert_restored(&stty);
}

/// `qmaze edit DIR/NAME --size 8x6` in a folder of the test's own (`tag` names it), with one
/// wall drawn and not saved: the terminal, the folder and the file.
fn editor_with_an_unsaved_edit(tag: &str, name: &str) -> (Term, tempfile::TempDir, std::path::PathBuf) {
    let dir = scratch(tag);
    let file = dir.path().join(name);
    let mut t = Term::spawn(&format!("edit {} --size 8x6", file.display()), &[], 120, 40);
    t.wait_for("the editor", |s| s.contains("qmaze editor"));
    t.send("l ");
    t.wait_for("the edit", |s| s.contains("modified"));
    (t, dir, file)
}

#[test]
fn the_editor_asks_before_quitting_with_unsaved_edits() {
    let (mut t, _dir, file) = editor_with_an_unsaved_edit("ask", "new.toml");
    t.send("q");
    t.wait_for("the question", |s| s.contains("unsaved changes"));
    t.send("d");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    t.assert_restored(&stty);
    assert!(!file.exists(), "discarded: nothing written");
}

/// The steps counter of the Progress panel (`steps 12 481   backups …`).
fn steps(s: &str) -> Option<u64> {
    let rest = s.split("steps ").find(|r| r.contains("backups"))?;
    let digits: String = rest.split("backups").next()?.chars().filter(char::is_ascii_digit).collect();
    digits.parse().ok()
}

/// Steps made over `secs` at the rung reached by `keys` from the default (100 steps/s), counted
/// from the first step seen, and the last screen.
fn steps_over(keys: &str, label: &str, secs: f64) -> (u64, String) {
    let mut t = Term::spawn("--no-pause-at-convergence", &[], 120, 40);
    t.wait_for("the live screen", started);
    t.send(keys);
    t.wait_for("the rung", |s| s.lines().next().is_some_and(|l| l.contains(label)));
    t.send(" ");
    let first = t.wait_for("a first step", |s| steps(s).is_some_and(|n| n >= 1));
    let (s0, t0) = (steps(&first).expect("steps"), Instant::now());
    std::thread::sleep(Duration::from_secs_f64(secs).saturating_sub(t0.elapsed()));
    let last = t.screen();
    let s1 = steps(&last).expect("steps");
    t.send("q");
    t.wait_exit();
    (s1 - s0, last)
}

#[test]
fn at_1_step_a_second_the_robot_makes_one_step_a_second() {
    let (n, last) = steps_over("[[[[[", "· 1 step/s", 3.0);
    assert!((1..=3).contains(&n), "{n} steps in 3 s at 1 step/s");
    // the rate measured over a window that holds steps: a quarter second read 0 or 4 here
    let measured = last.split(" (chosen: 1 step/s)").next().and_then(|l| l.rsplit('│').next()).unwrap_or_default();
    assert!(["1 step/s", "2 steps/s"].contains(&measured.trim()), "measured {measured:?}");
}

#[test]
fn at_10_steps_a_second_no_more_than_10_a_second() {
    let (n, _) = steps_over("[[", "· 10 steps/s", 2.0);
    // one step of slack for where the two readings of the screen fall
    assert!((1..=22).contains(&n), "{n} steps in 2 s at 10 steps/s");
}

#[test]
fn a_fast_rung_never_runs_faster_than_its_label() {
    let (n, _) = steps_over("]]", "· 1 000 steps/s", 2.0);
    // slack for where the two readings of the screen fall (a frame and a snapshot each, about
    // 70 steps at this rung) and for the pace's first step; the old ladder ran 4 M steps/s here
    assert!((1..=2150).contains(&n), "{n} steps in 2 s at 1 000 steps/s");
}

#[test]
fn at_80x24_one_update_shows_its_equation() {
    let mut t = Term::spawn("", &[], 80, 24);
    t.wait_for("the live screen", started);
    t.send(".");
    let s = t.wait_for("the step panel", |s| s.contains("Step ("));
    assert!(s.contains("Q((0, 0),") && s.contains(" ← "), "the equation line at 80 x 24:\n{s}");
    t.send("q");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    t.assert_restored(&stty);
}

#[test]
fn sigtstp_gives_the_terminal_back_and_sigcont_takes_it_again() {
    let mut t = Term::spawn("", &[], 80, 24);
    t.wait_for("the live screen", started);
    let pid = t.app_pid().to_string();
    let kill =
        |sig: &str| assert!(std::process::Command::new("kill").args([sig, &pid]).status().expect("kill").success());
    kill("-TSTP");
    let start = Instant::now();
    loop {
        let p = t.parser.lock().expect("parser");
        let s = p.screen();
        if !s.alternate_screen() && !s.hide_cursor() && s.mouse_protocol_mode() == vt100::MouseProtocolMode::None {
            break;
        }
        drop(p);
        assert!(start.elapsed() < PATIENCE, "the terminal was not given back on SIGTSTP");
        std::thread::sleep(Duration::from_millis(30));
    }
    kill("-CONT");
    let start = Instant::now();
    while !t.parser.lock().expect("parser").screen().alternate_screen() {
        assert!(start.elapsed() < PATIENCE, "the app did not take the terminal again on SIGCONT");
        std::thread::sleep(Duration::from_millis(30));
    }
    t.wait_for("the screen drawn again", started);
    // raw mode again: q alone quits, no Enter needed
    t.send("q");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    t.assert_restored(&stty);
}

#[test]
fn q_answers_while_the_editor_generates_a_big_maze() {
    let tmp = scratch("gen");
    let dir = tmp.path();
    let file = dir.join("big.toml");
    let mut t = Term::spawn(&format!("edit {} --size 1024x1024", file.display()), &[], 120, 40);
    t.wait_for("the editor", |s| s.contains("qmaze editor"));
    // random obstacles at 90 %: seconds of work, off the screen's thread
    t.send("gr");
    t.wait_for("the density question", |s| s.contains("density % and seed"));
    t.send("90 1\r");
    t.wait_for("the work under way", |s| s.contains("placing"));
    let asked = Instant::now();
    t.send("q");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    assert!(asked.elapsed() < PATIENCE, "q answered");
    t.assert_restored(&stty);
}

#[test]
fn t_in_the_editor_asks_about_the_q_table_at_once() {
    // a run with something learned (two episodes), then the editor on the same maze: T asks
    // whether to keep the Q-table, on the frame drawn for the key, not a tick later
    let mut t = Term::spawn("", &[], 120, 40);
    t.wait_for("the live screen", started);
    t.send("nn");
    t.wait_for("two episodes", |s| s.contains("episode 2 finished"));
    t.send("i");
    t.wait_for("the editor", |s| s.contains("qmaze editor"));
    let asked = Instant::now();
    t.send("T");
    t.wait_for("the question", |s| s.contains("Same shape as the maze being learned"));
    let took = asked.elapsed();
    assert!(took < Duration::from_millis(700), "the question took {took:?} (the app ticks once a second)");
    // Esc stays in the editor, q leaves it, q quits
    t.send("\u{1b}");
    t.wait_for("the question gone", |s| !s.contains("Same shape"));
    t.send("q");
    t.wait_for("the live screen", started);
    t.send("q");
    let (code, _) = t.wait_exit();
    assert_eq!(code, 0);
}

#[test]
fn a_partial_escape_sequence_does_not_wedge_the_keys() {
    for junk in ["\u{1b}[?", "\u{1b}[200~", "\u{1b}[?12;"] {
        let mut t = Term::spawn("", &[], 80, 24);
        t.wait_for("the live screen", started);
        t.send(junk);
        std::thread::sleep(Duration::from_millis(200));
        t.send("q");
        let (code, stty) = t.wait_exit();
        assert_eq!(code, 0, "{junk:?}: q still quits");
        t.assert_restored(&stty);
    }
}

#[test]
fn arrows_and_clicks_still_read() {
    let mut t = Term::spawn("", &[], 120, 40);
    t.wait_for("the live screen", started);
    // → → ↓ moves the cursor to (2, 1): the Parameters panel shows the cell under it
    t.send("\u{1b}[C\u{1b}[C\u{1b}[B");
    t.wait_for("the cursor moved", |s| s.contains("(2,1)"));
    // a click (SGR report, 1-based) on the maze's first cell moves it back
    t.send("\u{1b}[<0;3;3M\u{1b}[<0;3;3m");
    t.wait_for("the click", |s| s.contains("(0,0)"));
    t.send("q");
    let (code, _) = t.wait_exit();
    assert_eq!(code, 0);
}

/// A 1024 × 1024 open maze with 4 096 obstacles moving at random anywhere: one episode may take
/// hours (a step ticks every obstacle).
fn huge_moving_maze(dir: &std::path::Path) -> std::path::PathBuf {
    use std::fmt::Write as _;
    let n = 1024;
    let mut text = String::from("name = \"huge\"\nmap = \"\"\"\n");
    for y in 0..n {
        let row: String = (0..n)
            .map(|x| match (x, y) {
                (0, 0) => 'S',
                (x, y) if x == n - 1 && y == n - 1 => 'G',
                _ => '.',
            })
            .collect();
        text.push_str(&row);
        text.push('\n');
    }
    text.push_str("\"\"\"\n");
    for k in 0..4096_u32 {
        let (x, y) = (1 + k * 7919 % (n - 2), 1 + k * 104_729 % (n - 2));
        let _ = write!(
            text,
            "\n[[obstacle]]\nmotion = \"random\"\npath = [[{x}, {y}]]\narea = [[0, 0], [{}, {}]]\n",
            n - 1,
            n - 1
        );
    }
    let file = dir.join("huge.toml");
    std::fs::write(&file, text).expect("write the maze");
    file
}

#[test]
fn on_a_huge_moving_maze_turbo_pauses_and_q_quits_at_once() {
    let tmp = scratch("huge");
    let dir = tmp.path();
    let file = huge_moving_maze(dir);
    let mut t = Term::spawn(&format!("--maze {}", file.display()), &[], 120, 40);
    t.wait_for("the live screen", |s| started(s) && steps(s).is_some());
    t.send(" ]]]]]]]");
    t.wait_for("turbo under way", |s| s.contains("turbo") && steps(s).is_some_and(|n| n >= 10));
    // pause answers mid-episode: the header says so and the steps come to stand still (for
    // 2 s: a frame of this maze in a debug build on a loaded machine takes a good part of one)
    t.send(" ");
    t.wait_for("the pause", |s| s.lines().next().is_some_and(|l| l.contains("paused")));
    let seen = std::cell::Cell::new((None, Instant::now()));
    let paused = t.wait_for("the steps to stand still for 2 s", |s| {
        let (last, since) = seen.get();
        if steps(s) != last {
            seen.set((steps(s), Instant::now()));
        }
        since.elapsed() > Duration::from_secs(2) && steps(s) == last
    });
    std::thread::sleep(Duration::from_secs(1));
    let later = t.screen();
    assert_eq!(steps(&later), steps(&paused), "paused, yet it stepped:\n{later}");
    // running again, then q: the process ends, not just the screen
    t.send(" ");
    t.wait_for("running again", |s| s.lines().next().is_some_and(|l| l.contains("running")));
    let asked = Instant::now();
    t.send("q");
    let (code, stty) = t.wait_exit();
    let took = asked.elapsed();
    assert_eq!(code, 0);
    // it used to run on for hours; a frame of this maze in the debug build on a loaded machine
    // takes up to a second, which q may wait for (the release build ends in about 0.1 s)
    assert!(took < Duration::from_secs(5), "q took {took:?} to end the process");
    t.assert_restored(&stty);
}

/// CPU time (user + system, in clock ticks) a process has used so far.
fn cpu_ticks(pid: i32) -> u64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).expect("the app's stat");
    // the fields after the command's closing parenthesis: utime and stime are the 12th and 13th
    let rest = &stat[stat.rfind(')').expect("a stat line") + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    fields[11].parse::<u64>().expect("utime") + fields[12].parse::<u64>().expect("stime")
}

#[test]
fn paused_on_a_1024x1024_maze_the_app_is_idle() {
    let tmp = scratch("idle");
    let dir = tmp.path();
    let n = 1024;
    let mut text = String::from("name = \"plain\"\nmap = \"\"\"\nS");
    for y in 0..n {
        // the first row starts with S, the last ends with G
        let row = ".".repeat(if y == 0 || y == n - 1 { n - 1 } else { n });
        text.push_str(&row);
        text.push_str(if y == n - 1 { "G\n" } else { "\n" });
    }
    text.push_str("\"\"\"\n");
    let file = dir.join("plain.toml");
    std::fs::write(&file, text).expect("write");
    let t = Term::spawn(&format!("--maze {}", file.display()), &[], 120, 40);
    t.wait_for("the live screen", |s| started(s) && steps(s).is_some());
    let pid = t.app_pid();
    std::thread::sleep(Duration::from_millis(500));
    let (c0, t0) = (cpu_ticks(pid), Instant::now());
    std::thread::sleep(Duration::from_secs(3));
    let used = (cpu_ticks(pid) - c0) as f64 / 100.0 / t0.elapsed().as_secs_f64();
    // nothing changes while paused: no frame is drawn (it used 30 % a core drawing 30 a second)
    assert!(used < 0.05, "paused, it used {:.1} % of a core", used * 100.0);
}

#[test]
fn a_stop_signal_keeps_the_editors_unsaved_edits_in_a_recovery_file_and_says_so_next_time() {
    // SIGUSR1 as SIGTERM: it lost the edits
    let (t, dir, _) = editor_with_an_unsaved_edit("recover-usr1", "mine.toml");
    let pid = t.app_pid();
    assert!(std::process::Command::new("kill").args(["-USR1", &pid.to_string()]).status().expect("kill").success());
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 138);
    t.assert_restored(&stty);
    assert!(dir.path().join("mine.toml.save").is_file(), "SIGUSR1 keeps the edits too");
    let (t, dir, file) = editor_with_an_unsaved_edit("recover", "mine.toml");
    let pid = t.app_pid();
    assert!(std::process::Command::new("kill").args(["-TERM", &pid.to_string()]).status().expect("kill").success());
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 143);
    t.assert_restored(&stty);
    let out = t.output.lock().expect("output").clone();
    let saved = dir.path().join("mine.toml.save");
    assert!(out.contains("unsaved edits are in") && out.contains("mine.toml.save"), "{out}");
    assert!(!file.exists(), "the file itself is not written without a word");
    let kept = std::fs::read_to_string(&saved).expect("the recovery file");
    assert!(kept.contains("map = "), "{kept}");
    // the next session on the file says so
    let t = Term::spawn(&format!("edit {} --size 8x6", file.display()), &[], 120, 40);
    t.wait_for("the note", |s| s.contains("mine.toml.save holds unsaved edits"));
}

#[test]
fn an_agent_learns_on_the_live_screen_its_update_beside_qmazes() {
    let mut t = Term::spawn(r#"--agent "python3 examples/agents/q_learning.py""#, &[], 80, 24);
    t.wait_for("the live screen", started);
    // a whole episode by the agent, then one update in the step panel
    t.send("n");
    t.wait_for("the first episode", |s| s.contains("episode 1 finished") || episode(s) >= 2);
    t.send(".");
    let s = t.wait_for("the agent's update beside qmaze's", |s| s.contains("agent: Q((") && s.contains("Q-learning:"));
    assert!(s.contains('✓'), "the example agent's update is Q-learning's:\n{s}");
    assert!(s.contains("agent python3 examples/agents/q_learning.py"), "the agent named:\n{s}");
    // its values on the maze: the best move's arrow in the cells it has been in
    let arrows = s.matches(['↑', '↓', '←', '→']).count();
    assert!(arrows > 50, "{arrows} arrows:\n{s}");
    t.send("q");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    t.assert_restored(&stty);
}

#[test]
fn an_agent_that_exits_ends_its_run_with_a_message_and_q_still_quits() {
    let dir = scratch("agent-exits");
    let log = dir.path().join("received.jsonl");
    let args = format!(r#"--agent "python3 tests/agents/fake.py exits {}""#, log.display());
    let mut t = Term::spawn(&args, &[], 120, 40);
    t.wait_for("the live screen", started);
    t.send(" ");
    let s = t.wait_for("the run's end", |s| s.contains("the run has ended: the agent exited"));
    assert!(s.contains("oops: this"), "its standard error shown:\n{s}");
    // paused: no step after the one it failed on
    std::thread::sleep(Duration::from_millis(300));
    assert!(t.screen().contains("steps 1 "), "{}", t.screen());
    t.send("q");
    let (code, stty) = t.wait_exit();
    assert_eq!(code, 0);
    t.assert_restored(&stty);
}
