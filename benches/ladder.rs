//! The speed ladder, rung by rung: the rate each rung achieves over a few seconds with the
//! screen open (the real trainer thread, and a UI drawing 30 frames a second into ratatui's
//! `TestBackend`), against its label; and turbo against headless `train` on the same maze, in
//! the same run. `cargo bench --bench ladder` (5 s a rung); `cargo test --benches` runs it for
//! a moment only, so that it cannot rot.

use std::time::{Duration, Instant};

use qmaze::learn::Params;
use qmaze::live::trainer::{self, SPEEDS, TrainerCmd};
use qmaze::maze::presets;
use qmaze::train::Trainer;
use qmaze::tui::app::{App, Looks};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

/// Steps per second at rung `speed` over `secs`, with the screen drawing.
fn rung(speed: usize, secs: f64) -> f64 {
    let maze = presets::named("open");
    let params = Params { max_episodes: u64::MAX, max_steps: u64::MAX, ..Params::default() };
    let h = trainer::spawn(maze.clone(), params, 1).expect("trainer");
    for cmd in [TrainerCmd::PauseAtConvergence(false), TrainerCmd::Speed(speed), TrainerCmd::SetPaused(false)] {
        let _ = h.commands.send(cmd);
    }
    let mut app = App::new(maze, params, 1, Looks { ascii: false, color: true });
    let mut t = Terminal::new(TestBackend::new(120, 40)).expect("terminal");
    let start = Instant::now();
    // the rate between the first and the last change of the counter seen: at a slow rung the
    // steps are few, and the time from a step to the end of the window is not a step's
    let mut first: Option<(Instant, u64)> = None;
    let mut last = (start, 0);
    while start.elapsed().as_secs_f64() < secs {
        if let Some(s) = h.snapshots.try_iter().last() {
            if first.is_none_or(|f| s.counts.steps != f.1) && s.counts.steps != last.1 {
                first.get_or_insert((Instant::now(), s.counts.steps));
                last = (Instant::now(), s.counts.steps);
            }
            app.receive(s);
        }
        let _ = t.draw(|f| f.render_widget(&app, f.area()));
        std::thread::sleep(Duration::from_millis(33));
    }
    h.stop();
    let (t0, s0) = first.unwrap_or((start, 0));
    (last.1 - s0) as f64 / (last.0 - t0).as_secs_f64().max(1e-9)
}

/// Headless `train` on the same maze: steps per second over `secs`.
fn headless(secs: f64) -> f64 {
    let maze = presets::named("open");
    let params = Params { max_episodes: u64::MAX, max_steps: u64::MAX, ..Params::default() };
    let mut tr = Trainer::new(&maze, params, 1).expect("world");
    let start = Instant::now();
    while start.elapsed().as_secs_f64() < secs {
        tr.run_episodes(1000, false);
    }
    tr.counters().steps as f64 / start.elapsed().as_secs_f64()
}

fn main() {
    let quick = !std::env::args().any(|a| a == "--bench");
    let secs = if quick { 0.2 } else { 5.0 };
    println!("| rung | achieved steps/s | of the label |");
    println!("| --- | --- | --- |");
    let mut turbo = 0.0;
    for (speed, label) in SPEEDS.iter().enumerate() {
        let rate = rung(speed, secs);
        if let Some(l) = label {
            println!("| {l} | {rate:.1} | {:.1} % |", 100.0 * rate / f64::from(*l));
        } else {
            turbo = rate;
            println!("| turbo | {rate:.0} | |");
        }
    }
    let alone = headless(secs);
    println!(
        "turbo with the screen: {:.1} M steps/s; headless train: {:.1} M steps/s; {:.0} %",
        turbo / 1e6,
        alone / 1e6,
        100.0 * turbo / alone
    );
}
