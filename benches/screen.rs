//! The live screen's costs. `cargo bench --bench screen`.
//!
//! Drawing one full frame into ratatui's `TestBackend`: `open` and a 512 × 512 maze at 120 × 40
//! and 200 × 60, with four values per cell, zoomed out. Turbo with the screen open against
//! headless `train` is `cargo bench --bench ladder`.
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
    let open = app_for(presets::builtin("open").expect("built in").expect("valid"), 100);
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

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    targets = frames
}
criterion_main!(benches);
