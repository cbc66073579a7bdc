//! The live screen's costs. `cargo bench --bench screen`.
//!
//! Drawing one full frame into ratatui's `TestBackend`: `open` and a 512 × 512 maze at 120 × 40
//! and 200 × 60, with four values per cell, zoomed out. Recording an episode (`qmaze replay`,
//! `w`): `open`'s first episode, 1 702 steps, at the default 100 × 30, as `.cast` and as an
//! animated SVG (the sizes printed). Turbo with the screen open against headless `train` is
//! `cargo bench --bench ladder`.
//!
//! The terminal app is reached through the library (`qmaze::tui`, the default feature).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use qmaze::learn::Params;
use qmaze::maze::{generate, presets};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use qmaze::live::trainer::{TrainerCmd, Worker};
use qmaze::tui::app::{App, Looks};

fn app_for(maze: qmaze::maze::Maze, episodes: u64) -> App {
    let params = Params::default();
    let mut w = Worker::new(maze.clone(), params, 1).expect("world");
    for _ in 0..episodes {
        w.apply(TrainerCmd::Episode);
    }
    let mut app = App::new(maze, params, 1, Looks { ascii: false, color: true });
    app.receive(Box::new(w.snapshot()));
    app
}

fn frames(c: &mut Criterion) {
    let open = app_for(presets::named("open"), 100);
    let big = app_for(generate::random_obstacles(512, 512, 50_000, 1).expect("maze"), 1);
    let mut zoomed = big.clone();
    zoomed.view.zoom = true;
    let mut four = open.clone();
    four.view.four_values = true;
    four.view.present = true;
    let mut g = c.benchmark_group("frame");
    for (name, app, (w, h)) in [
        ("open_120x40", &open, (120, 40)),
        ("open_200x60", &open, (200, 60)),
        ("open_four_values_present_200x60", &four, (200, 60)),
        ("maze512_120x40", &big, (120, 40)),
        ("maze512_200x60", &big, (200, 60)),
        ("maze512_zoomed_120x40", &zoomed, (120, 40)),
    ] {
        let mut t = Terminal::new(TestBackend::new(w, h)).expect("terminal");
        g.bench_function(name, |b| b.iter(|| t.draw(|f| f.render_widget(black_box(app), f.area())).map(|_| ())));
    }
    g.finish();
}

/// `open`'s first episode recorded: the frames drawn and written as asciicast, or as SVG.
fn recordings(c: &mut Criterion) {
    use qmaze::tui::recording::{animated_svg, cast, frames};
    let maze = presets::named("open");
    let shots = frames(&maze, Params::default(), 1, 1, (100, 30)).expect("frames");
    let (n, cast_len, svg_len) = (shots.len(), cast(&shots, 8.0, "open").len(), animated_svg(&shots, 8.0).len());
    eprintln!(
        "recording open, episode 1: {n} frames; .cast {cast_len} bytes ({} a frame); .svg {svg_len} bytes ({} a frame)",
        cast_len / n,
        svg_len / n
    );
    let mut g = c.benchmark_group("recording");
    g.sample_size(10);
    g.bench_function("open_ep1_cast", |b| {
        b.iter(|| cast(&frames(&maze, Params::default(), 1, 1, (100, 30)).expect("frames"), 8.0, "open").len());
    });
    g.bench_function("open_ep1_svg", |b| {
        b.iter(|| animated_svg(&frames(&maze, Params::default(), 1, 1, (100, 30)).expect("frames"), 8.0).len());
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    targets = frames, recordings
}
criterion_main!(benches);
