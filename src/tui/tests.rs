//! Screens rendered into ratatui's `TestBackend` at fixed sizes and seeds (insta snapshots in
//! `snapshots/`), and the app driven by actions and key events.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyEventKind, KeyEventState, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::{Rect, Size};
use ratatui::style::Color;

use crate::learn::{Algorithm, Params};
use crate::maze::{Pos, presets};

use super::app::{App, Looks};
use super::effect::{Effect, EffectOutcome, perform_io};
use super::handle_event;
use super::keymap::Action;
use super::mode::Mode;
use crate::live::trainer::{TrainerCmd, Worker};

const COLOR: Looks = Looks { ascii: false, color: true };

/// An app on `maze` whose snapshot is taken after `episodes` episodes with `seed`.
fn app_after(maze: &str, episodes: u64, seed: u64) -> App {
    let maze = presets::named(maze);
    let params = Params::default();
    let mut worker = Worker::new(maze.clone(), params, seed).expect("world");
    for _ in 0..episodes {
        worker.apply(TrainerCmd::Episode);
    }
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None; // the one number that depends on the machine
    let mut app = App::new(maze, params, seed, COLOR);
    tell(&mut app, &mut worker);
    app.receive(Box::new(snap));
    app
}

/// Carries out `cmds` in `worker`, in order.
fn deliver(worker: &mut Worker, cmds: impl IntoIterator<Item = TrainerCmd>) {
    for c in cmds {
        worker.apply(c);
    }
}

/// What `worker` made reaches `app` as the runner hands it over: its events in order, then
/// its snapshot (and what making it said).
pub(super) fn sync(app: &mut App, worker: &mut Worker) {
    tell(app, worker);
    app.receive(Box::new(worker.snapshot()));
    tell(app, worker);
}

/// `worker`'s events reach `app`, in order (as the runner hands them over).
pub(super) fn tell(app: &mut App, worker: &mut Worker) {
    for e in worker.take_events() {
        app.event(e);
    }
}

/// The texts of the notices among `events`, in order.
pub(super) fn notices(events: &[crate::live::trainer::Event]) -> Vec<String> {
    events.iter().filter_map(|e| Some(e.notice()?.text.clone())).collect()
}

/// The last notice `worker` made since its events were last taken (`""` if none).
pub(super) fn last_notice(worker: &mut Worker) -> String {
    notices(&worker.take_events()).pop().unwrap_or_default()
}

fn screen(app: &App, w: u16, h: u16) -> Terminal<TestBackend> {
    let mut t = Terminal::new(TestBackend::new(w, h)).expect("terminal");
    t.draw(|f| f.render_widget(app, f.area())).expect("draw");
    t
}

fn text(buf: &Buffer) -> String {
    let area = buf.area;
    (0..area.height)
        .map(|y| (0..area.width).map(|x| buf[(x, y)].symbol().to_owned()).collect::<String>())
        .collect::<Vec<_>>()
        .join("\n")
}

/// The screen position of the top-left character of maze cell `p` on a `w` × `h` live screen.
pub(super) fn cell_xy(app: &App, w: u16, h: u16, p: Pos) -> (u16, u16) {
    let inner = ratatui::widgets::Block::bordered().inner(super::view::areas(app, Rect::new(0, 0, w, h)).maze);
    let g = super::view::maze::geometry(app, app.snap.as_deref(), inner);
    let r = g.rect(p.x as usize - g.origin.0, p.y as usize - g.origin.1);
    (r.x, r.y)
}

/// Polls `ready` every 10 ms until it holds; fails, naming `what`, after a minute (what runs on
/// a thread of its own is slow on a loaded machine, never that slow).
pub(super) fn poll_until(what: &str, mut ready: impl FnMut() -> bool) {
    let start = std::time::Instant::now();
    while !ready() {
        assert!(start.elapsed() < std::time::Duration::from_secs(60), "waited a minute for {what}");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}

/// The trainer's commands among effects (the live run's and the pair's).
pub(super) fn cmds(effects: Vec<Effect>) -> Vec<TrainerCmd> {
    effects
        .into_iter()
        .filter_map(|e| match e {
            Effect::Live(c) | Effect::Pair(c) => Some(c),
            _ => None,
        })
        .collect()
}

/// Carries out the file effects for real, feeding their outcomes back into the app (as the
/// runner does), and returns the trainer's commands of them all.
pub(super) fn settle(app: &mut App, mut effects: Vec<Effect>) -> Vec<TrainerCmd> {
    let mut out = Vec::new();
    while !effects.is_empty() {
        let mut next = Vec::new();
        for e in effects {
            // pictures and lessons go to a folder of the tests' own, not where the tests run
            let dir = || {
                let dir = std::env::temp_dir().join(format!("qmaze-test-pictures-{}", std::process::id()));
                let _ = std::fs::create_dir_all(&dir);
                dir
            };
            let e = match e {
                Effect::SavePicture { path, text } => {
                    Effect::SavePicture { path: dir().join(path.file_name().unwrap_or_default()), text }
                }
                Effect::SaveLesson { path, text } => {
                    Effect::SaveLesson { path: dir().join(path.file_name().unwrap_or_default()), text }
                }
                other => other,
            };
            match perform_io(&e) {
                Some(outcome) => next.extend(app.outcome(outcome)),
                None => out.extend(cmds(vec![e])),
            }
        }
        effects = next;
    }
    out
}

/// A snapshot of a screen, kept in `snapshots/` (the path is from the test's own file).
macro_rules! snap {
    ($name:expr, $terminal:expr) => {
        snap!("../../snapshots", $name, $terminal)
    };
    ($dir:literal, $name:expr, $terminal:expr) => {
        insta::with_settings!({ snapshot_path => $dir, prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!($name, $terminal.backend());
        });
    };
}

mod agent;
mod editor;
mod operating;
mod oracle;
mod pace;
mod palette;
mod picture;
mod standing;
mod teaching;

#[test]
fn first_screen_open_80x24() {
    let t = screen(&app_after("open", 0, 1), 80, 24);
    let bar = text(t.backend().buffer()).lines().last().unwrap_or_default().to_owned();
    assert!(bar.contains("q quit") && bar.contains("? help"), "the key bar keeps quit and help at 80 columns: {bar}");
    snap!("first_open_seed1_80x24", t);
}

#[test]
fn learning_open_ep50_120x40() {
    let app = app_after("open", 50, 1);
    let t = screen(&app, 120, 40);
    snap!("learning_open_seed1_ep50_120x40", t);
}

#[test]
fn help_overlay_80x24() {
    let mut app = app_after("open", 0, 1);
    app.update(Action::Help);
    let t = screen(&app, 80, 24);
    let shown = text(t.backend().buffer());
    for (_, help) in app.keymap.of(super::keymap::KeyMode::Live).help_lines() {
        assert!(shown.contains(help), "the help lists {help:?}");
    }
    snap!("help_open_80x24", t);
}

#[test]
fn too_small_terminal_says_so() {
    let t = screen(&app_after("open", 0, 1), 60, 20);
    assert!(text(t.backend().buffer()).contains("terminal too small: qmaze needs 80 x 24, this is 60 x 20"));
    snap!("too_small_60x20", t);
}

#[test]
fn moving_obstacles_and_moving_target_screens() {
    snap!("moving_obstacles_seed1_ep20_120x40", screen(&app_after("moving-obstacles", 20, 1), 120, 40));
    snap!("moving_target_seed1_ep20_120x40", screen(&app_after("moving-target", 20, 1), 120, 40));
}

#[test]
fn a_big_maze_scrolls_with_the_cursor_and_zooms_out_whole() {
    let maze = crate::maze::generate::random_obstacles(64, 64, 600, 5).expect("maze");
    let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    w.apply(TrainerCmd::Episode);
    let mut snap = w.snapshot();
    snap.counts.steps_per_sec = None;
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    tell(&mut app, &mut w);
    app.receive(Box::new(snap));
    let robot = app.snap.as_ref().expect("snap").scene.robot;
    let origin = super::view::maze::origin(&app, app.snap.as_deref(), 39, 34);
    assert!(
        (origin.0..origin.0 + 39).contains(&(robot.x as usize))
            && (origin.1..origin.1 + 34).contains(&(robot.y as usize)),
        "the view follows the robot"
    );
    app.view.cursor = Pos::new(0, 0);
    app.update(Action::CursorRight);
    assert_eq!(
        super::view::maze::origin(&app, app.snap.as_deref(), 39, 34),
        (0, 0),
        "moving the cursor takes the view with it"
    );
    app.view.cursor = Pos::new(60, 60);
    let scrolled = text(screen(&app, 120, 40).backend().buffer());
    assert!(scrolled.contains("(60,60)"), "the inspector follows the cursor");
    app.update(Action::Follow);
    assert!(app.view.follow);
    app.update(Action::ToggleZoom);
    let t = screen(&app, 120, 40);
    assert!(text(t.backend().buffer()).contains("(2 x 2 cells a square"), "64 rows into 34: two cells a square");
    snap!("zoomed_random64_seed1_ep1_120x40", t);
}

#[test]
fn a_128x128_perfect_maze_zoomed_out_shows_its_walls_its_path_and_the_robot() {
    let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(3);
    let maze = crate::maze::generate::perfect(128, 128, &mut rng);
    let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    w.apply(TrainerCmd::Episode);
    let mut app = App::new(maze.clone(), Params::default(), 1, COLOR);
    sync(&mut app, &mut w);
    app.update(Action::ToggleZoom);
    let t = screen(&app, 120, 40);
    let buf = t.backend().buffer();
    let geo = super::view::maze::geometry(&app, app.snap.as_deref(), super::view::maze_area(&app, buf.area));
    assert!(geo.k >= 4, "zoomed out: {} cells a square", geo.k);
    // every drawn block whose maze cells hold walls shows them: a wall or a shading
    let (mut with_walls, mut shown) = (0, 0);
    for by in 0..geo.shown.1 {
        for bx in 0..geo.shown.0 {
            let (w, h) = (maze.width(), maze.height());
            let walls = (by * geo.k..((by + 1) * geo.k).min(h))
                .flat_map(|y| (bx * geo.k..((bx + 1) * geo.k).min(w)).map(move |x| Pos::new(x as u32, y as u32)))
                .filter(|&p| maze.is_wall(p))
                .count();
            let r = geo.rect(bx, by);
            let second = buf[(r.x + 1, r.y)].symbol();
            if walls > 0 {
                with_walls += 1;
                shown += usize::from(["█", "░", "▒", "▓"].contains(&second));
            } else {
                assert!(!["░", "▒", "▓"].contains(&second), "no shading without walls at block ({bx}, {by})");
            }
        }
    }
    assert!(with_walls > 100 && shown == with_walls, "{shown} of {with_walls} blocks with walls show them");
    let all = text(buf);
    assert!(all.contains('●'), "the robot is drawn");
    assert!(app.snap.as_ref().is_none_or(|s| s.greedy.is_none()) || all.contains('◆'), "and the greedy path");
}

#[test]
fn heatmap_colours_follow_the_values() {
    let app = app_after("open", 200, 1);
    let t = screen(&app, 120, 40);
    let buf = t.backend().buffer();
    let bg = |p: Pos| {
        let (x, y) = cell_xy(&app, 120, 40, p);
        buf[(x, y)].bg
    };
    let viridis: Vec<Color> = crate::palette::SCREEN_VIRIDIS.iter().map(|&(r, g, b)| Color::Rgb(r, g, b)).collect();
    let near = bg(Pos::new(14, 15)); // next to the target: the highest values
    let far = bg(Pos::new(0, 0)); // the start: far lower
    assert!(viridis.contains(&near) && viridis.contains(&far), "{near:?} {far:?}");
    let rank = |c: Color| viridis.iter().position(|&v| v == c).unwrap_or(0);
    assert!(rank(near) > rank(far), "near the target is lighter: {near:?} vs {far:?}");
    let mut off = app.clone();
    for _ in 0..3 {
        off.update(Action::ToggleHeatmap);
    }
    assert_eq!(off.view.heat, super::view::heat::Scale::Off, "linear, diverging, rank, off");
    let t = screen(&off, 120, 40);
    let (x, y) = cell_xy(&off, 120, 40, Pos::new(14, 15));
    let (r, g, b) = crate::palette::UNVISITED;
    assert_eq!(t.backend().buffer()[(x, y)].bg, Color::Rgb(r, g, b), "heatmap off: the floor's grey");
}

#[test]
fn the_robot_is_the_one_thing_in_its_colour_in_every_scale() {
    use crate::palette::{ROBOT, WALL};
    let rgb = |(r, g, b): (u8, u8, u8)| Color::Rgb(r, g, b);
    let mut app = app_after("open", 200, 1);
    let robot = app.snap.as_ref().expect("snapshot").scene.robot;
    for _ in 0..4 {
        let t = screen(&app, 120, 40);
        let buf = t.backend().buffer();
        let (x, y) = cell_xy(&app, 120, 40, robot);
        assert_eq!(buf[(x, y)].bg, rgb(ROBOT), "the robot's cell in {}", app.view.heat.name());
        let pink = buf.content().iter().filter(|c| c.bg == rgb(ROBOT) || c.fg == rgb(ROBOT)).count();
        // the robot's cell (4 x 2 characters here), and nothing else
        let (w, h) = super::view::maze::cell_size(&app.maze, super::view::maze_area(&app, buf.area));
        assert_eq!(pink, usize::from(w * h), "{pink} characters in the robot's colour in {}", app.view.heat.name());
        let wall = cell_xy(&app, 120, 40, Pos::new(8, 0));
        assert!(app.maze.is_wall(Pos::new(8, 0)));
        assert_eq!(buf[wall].fg, rgb(WALL));
        app.update(Action::ToggleHeatmap);
    }
}

#[test]
fn actions_change_state_and_reach_the_trainer() {
    let mut app = app_after("open", 0, 1);
    assert_eq!(app.update(Action::AlphaUp), vec![TrainerCmd::Rates { alpha: 0.55, gamma: 0.99, epsilon: 0.1 }]);
    assert!(text(screen(&app, 120, 40).backend().buffer()).contains("α 0.55"), "shown at once");
    assert_eq!(app.update(Action::TogglePause), vec![TrainerCmd::SetPaused(false)]);
    assert!(!app.run.paused);
    assert_eq!(app.update(Action::Step), vec![TrainerCmd::SetPaused(true), TrainerCmd::Step], "a step pauses first");
    assert_eq!(app.update(Action::UseImproved), vec![TrainerCmd::Algorithm(Algorithm::Improved)]);
    assert!(app.update(Action::UseImproved).is_empty(), "already improved");
    for _ in 0..30 {
        app.update(Action::GammaUp);
    }
    assert_eq!(app.run.params.gamma, 1.0, "clamped to the range");
    for _ in 0..30 {
        app.update(Action::AlphaDown);
    }
    assert_eq!(app.run.params.alpha, 0.05, "α stays above 0");
    for _ in 0..20 {
        app.update(Action::Faster);
    }
    assert_eq!(app.speed_per_sec(), None, "turbo at the top of the ladder");
}

#[test]
fn a_reset_starts_the_curves_afresh_with_every_episode_kept() {
    let maze = presets::named("close");
    let mut w = Worker::new(maze, Params::default(), 1).expect("world");
    // past the 4000 points the curves keep: they thin to every other episode
    for _ in 0..4100 {
        w.apply(TrainerCmd::Episode);
    }
    assert!(w.snapshot().curves.history.len() < 4100, "thinned");
    w.apply(TrainerCmd::Reset);
    for _ in 0..10 {
        w.apply(TrainerCmd::Episode);
    }
    let s = w.snapshot();
    assert_eq!(s.curves.history.len(), 10, "after a reset, 10 episodes are 10 points");
    assert_eq!(s.curves.history.iter().map(|p| p.episode).collect::<Vec<_>>(), (1..=10).collect::<Vec<u64>>());
}

#[test]
fn one_step_through_the_worker_moves_the_robot_once() {
    let maze = presets::named("open");
    let mut w = Worker::new(maze, Params::default(), 1).expect("world");
    w.apply(TrainerCmd::Step);
    let s = w.snapshot();
    assert_eq!((s.counts.steps, s.counts.episode_steps, s.counts.episodes), (1, 1, 0));
    assert_eq!(s.scene.trail.len(), 1);
    assert_eq!(s.visits[0].iter().sum::<u32>(), 1, "the inspector's visits count the one step from the start");
    w.apply(TrainerCmd::Episode);
    assert_eq!(w.snapshot().counts.episodes, 1);
}

#[test]
fn keys_and_clicks_drive_the_app() {
    let mut app = app_after("open", 0, 1);
    let key = |c| Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
    let size = Size::new(120, 40);
    assert_eq!(handle_event(&mut app, &key(' '), size), vec![TrainerCmd::SetPaused(false)]);
    handle_event(&mut app, &key('l'), size);
    handle_event(&mut app, &Event::Key(KeyEvent::new(KeyCode::Down, KeyModifiers::NONE)), size);
    assert_eq!(app.view.cursor, Pos::new(1, 1));
    let (column, row) = cell_xy(&app, 120, 40, Pos::new(5, 7));
    let click =
        MouseEvent { kind: MouseEventKind::Down(MouseButton::Left), column, row, modifiers: KeyModifiers::NONE };
    handle_event(&mut app, &Event::Mouse(click), size);
    assert_eq!(app.view.cursor, Pos::new(5, 7));
    let release = Event::Key(KeyEvent {
        code: KeyCode::Char('q'),
        modifiers: KeyModifiers::NONE,
        kind: KeyEventKind::Release,
        state: KeyEventState::NONE,
    });
    handle_event(&mut app, &release, size);
    assert!(!app.quit, "a key release does nothing");
    handle_event(&mut app, &Event::Key(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL)), size);
    assert!(app.quit);
}

#[test]
fn thousands_of_random_keys_and_resizes_never_panic() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(99);
    let maze = presets::named("moving-obstacles");
    let mut worker = Worker::new(maze.clone(), Params::default(), 3).expect("world");
    let mut app = App::new(maze, Params::default(), 3, Looks { ascii: true, color: false });
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let export = tmp.path().join("qmaze-fuzz.csv");
    app.files.export = Some(export.clone());
    // every size, the small ones often (the layout asks for cell sizes below the minimum too)
    let keys: Vec<char> = " .nN[]aAgGeE123rsHVPhjkl?x!mpowfzcR0123456789QOTDFtyYCL".chars().collect();
    let mut size = Size::new(80, 24);
    for i in 0..3000 {
        let ev = match rng.random_range(0..10) {
            0 => {
                size = match rng.random_range(0..4) {
                    0 => [Size::new(40, 12), Size::new(64, 20), Size::new(80, 24)][rng.random_range(0..3)],
                    _ => Size::new(rng.random_range(0..200), rng.random_range(0..70)),
                };
                Event::Resize(size.width, size.height)
            }
            1 => Event::Mouse(MouseEvent {
                kind: MouseEventKind::Down(MouseButton::Left),
                column: rng.random_range(0..200),
                row: rng.random_range(0..70),
                modifiers: KeyModifiers::NONE,
            }),
            2 => Event::Key(KeyEvent::new(
                [KeyCode::Enter, KeyCode::Esc, KeyCode::Up, KeyCode::Down][rng.random_range(0..4)],
                KeyModifiers::NONE,
            )),
            _ => Event::Key(KeyEvent::new(KeyCode::Char(keys[rng.random_range(0..keys.len())]), KeyModifiers::NONE)),
        };
        let effects = handle_event(&mut app, &ev, size);
        for cmd in settle(&mut app, effects) {
            // pausing and speed are the thread's business; everything else runs here
            if !matches!(cmd, TrainerCmd::SetPaused(_) | TrainerCmd::Speed(_)) {
                worker.apply(cmd);
            }
        }
        if i % 7 == 0 {
            sync(&mut app, &mut worker);
        }
        if app.quit {
            app.quit = false;
        }
        let mut buf = Buffer::empty(Rect::new(0, 0, size.width, size.height));
        super::view::draw(&app, buf.area, &mut buf);
    }
}

#[test]
fn x_exports_every_episode_as_csv_that_parses_back() {
    let maze = presets::named("close");
    let mut worker = Worker::new(maze.clone(), Params::default(), 2).expect("world");
    let mut app = App::new(maze.clone(), Params::default(), 2, COLOR);
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let file = tmp.path().join("qmaze-export.csv");
    app.files.export = Some(file.clone());
    let key = |c| Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
    // 3000 episodes, α up by one step, 2000 more: more than the curves keep
    for _ in 0..3000 {
        worker.apply(TrainerCmd::Episode);
    }
    for cmd in cmds(handle_event(&mut app, &key('A'), Size::new(120, 40))) {
        worker.apply(cmd);
    }
    for _ in 0..2000 {
        worker.apply(TrainerCmd::Episode);
    }
    sync(&mut app, &mut worker);
    assert!(app.snap.as_ref().expect("snapshot").curves.history.len() < 5000, "the curves are thinned");
    for cmd in cmds(handle_event(&mut app, &key('x'), Size::new(120, 40))) {
        worker.apply(cmd);
    }
    // the trainer hands the export over in its snapshot; the runner writes it (off the screen's
    // thread) and the app says how it went
    sync(&mut app, &mut worker);
    let effects = app.take_effects();
    assert!(matches!(effects.as_slice(), [Effect::Export(_)]), "{effects:?}");
    settle(&mut app, effects);
    let msg = app.message.clone().unwrap_or_default();
    assert!(msg.starts_with("5000 episodes, every one, written to"), "{msg}");
    let rows = crate::curve::parse(&std::fs::read_to_string(&file).expect("written")).expect("parses");
    // the run's own numbers: the same seed headless, with the same change, gives the same rows
    let mut t = crate::train::Trainer::new(&maze, Params::default(), 2).expect("world");
    let mut headless = Vec::new();
    t.run_episodes_each(3000, |s| {
        headless.push(crate::curve::Row::of(s, &Params::default()));
        true
    });
    t.set_rates(0.55, 0.99, 0.1);
    let changed = *t.params();
    t.run_episodes_each(2000, |s| {
        headless.push(crate::curve::Row::of(s, &changed));
        true
    });
    assert_eq!(rows, headless);
    assert_eq!((rows[2999].alpha, rows[3000].alpha), (0.5, 0.55));
    // and drawn beside it, with the change of α marked where it was made
    let figure = crate::live::trainer::figure_path(&file);
    assert!(msg.contains(&format!("drawn in {}", figure.display())), "{msg}");
    let svg = std::fs::read_to_string(&figure).expect("the figure");
    assert!(svg.contains("α 0.50 → 0.55 at 3001") && svg.matches(r#"class="curve""#).count() == 3, "{svg}");
}

/// An export asked of `worker` (`cmd`), written as the runner writes it: what it says. The job
/// is one event, handed over once.
fn written(worker: &mut Worker, cmd: TrainerCmd) -> String {
    use crate::live::trainer::Event;
    worker.apply(cmd);
    let mut events = worker.take_events();
    assert!(worker.take_events().is_empty(), "handed over once");
    let Some(Event::Export(job)) = events.pop() else { panic!("the export handed over: {events:?}") };
    let mut app = App::new(presets::named("open"), Params::default(), 1, COLOR);
    app.event(Event::Export(job.clone()));
    assert_eq!(app.take_effects(), vec![Effect::Export(job.clone())], "the app hands it to the runner");
    match perform_io(&Effect::Export(job)) {
        Some(crate::tui::effect::EffectOutcome::Exported(said)) => said,
        other => panic!("{other:?}"),
    }
}

#[test]
fn x_never_replaces_a_pair_of_files_and_names_the_one_it_could_not_write() {
    let maze = presets::named("open");
    let mut worker = Worker::new(maze, Params::default(), 1).expect("world");
    worker.apply(TrainerCmd::Episode);
    let dir = tempfile::tempdir().expect("dir");
    let csv = dir.path().join("qmaze-curves.csv");
    let export = |worker: &mut Worker, free| written(worker, TrainerCmd::Export { path: csv.clone(), free });
    // the default name, its figure's name taken: the export takes the next free pair
    std::fs::write(dir.path().join("qmaze-curves.svg"), "mine").expect("write");
    let said = export(&mut worker, true);
    assert!(said.contains("qmaze-curves-2.csv") && said.contains("qmaze-curves-2.svg"), "{said}");
    assert_eq!(std::fs::read_to_string(dir.path().join("qmaze-curves.svg")).expect("kept"), "mine");
    assert!(!csv.exists(), "a CSV whose figure's name is taken is not written either");
    // a figure that cannot be written: the message names it, and the CSV is not written
    let (csv3, svg3) = (dir.path().join("qmaze-curves-3.csv"), dir.path().join("qmaze-curves-3.svg"));
    std::fs::create_dir(&svg3).expect("a folder where the figure would go");
    let said = written(&mut worker, TrainerCmd::Export { path: csv3.clone(), free: false });
    assert!(said.contains("qmaze-curves-3.svg") && said.contains("nothing written"), "{said}");
    assert!(!csv3.exists(), "the CSV is left unwritten");
}

#[test]
fn every_action_has_a_key_and_keys_are_unique() {
    use super::keymap::{Key, KeyMode, Keymap, kebab};
    let map = Keymap::default();
    for mode in KeyMode::ALL {
        let keys = map.of(mode);
        let mut seen = std::collections::HashSet::new();
        for b in keys.bindings() {
            assert!(seen.insert((b.key.code, b.key.ctrl)), "{:?} bound twice in {}", b.key, mode.name());
        }
        for b in keys.bindings() {
            assert!(!keys.keys_of(b.action).is_empty(), "{} has a key in {}", kebab(b.action), mode.name());
        }
    }
    // every action a keys file can name has a key in some mode
    assert!(Action::ALL.len() > 60, "the named actions: {}", Action::ALL.len());
    for action in Action::ALL {
        let bound = KeyMode::ALL.iter().any(|&m| map.of(m).bindings().iter().any(|b| b.action == action));
        assert!(bound, "the action {} has a key in some mode", kebab(action));
    }
    let press = |m: &Keymap, mode, c| m.of(mode).action_of(Key { code: KeyCode::Char(c), ctrl: false });
    assert_eq!(press(&map, KeyMode::Live, 'q'), Some(Action::Quit));
    assert_eq!(press(&map, KeyMode::Live, 'A'), Some(Action::AlphaUp));
    assert_eq!(press(&map, KeyMode::Live, 'Z'), None);
    assert_eq!(press(&map, KeyMode::Picker, 'q'), Some(Action::Close));
    let ctrl_c = Key { code: KeyCode::Char('c'), ctrl: true };
    for mode in KeyMode::ALL {
        assert_eq!(map.of(mode).action_of(ctrl_c), Some(Action::Quit), "Ctrl-C in {}", mode.name());
    }
    // slip has keys of its own (y is yes in every prompt); a keys file brings the old ones back
    assert_eq!(
        (press(&map, KeyMode::Live, 'u'), press(&map, KeyMode::Live, 'U')),
        (Some(Action::SlipDown), Some(Action::SlipUp))
    );
    assert_eq!(press(&map, KeyMode::Live, 'y'), None);
    let old = Keymap::with_overrides("[live]\ny = \"slip-down\"\nY = \"slip-up\"\n", "keys.toml").expect("loads");
    assert_eq!(
        (press(&old, KeyMode::Live, 'y'), press(&old, KeyMode::Live, 'u')),
        (Some(Action::SlipDown), Some(Action::SlipDown))
    );
    // a keys file rebinds: x pauses, q now steps, and the help and the bar say so
    let custom = Keymap::with_overrides("[keys]\nx = \"toggle-pause\"\nq = \"step\"\nf2 = \"help\"\n", "keys.toml")
        .expect("valid");
    assert_eq!(press(&custom, KeyMode::Live, 'x'), Some(Action::TogglePause));
    assert_eq!(press(&custom, KeyMode::Live, 'q'), Some(Action::Step));
    assert_eq!(press(&custom, KeyMode::Live, ' '), Some(Action::TogglePause), "the default key stays");
    assert_eq!(custom.of(KeyMode::Live).action_of(Key { code: KeyCode::F(2), ctrl: false }), Some(Action::Help));
    assert!(custom.of(KeyMode::Live).help_lines().any(|(k, h)| k == "Space/x" && h == "pause / resume"));
    assert!(custom.of(KeyMode::Live).bar().any(|(k, name)| k == "Space/x" && name == "run"));
    let bad = Keymap::with_overrides("[keys]\nx = \"fly\"\n", "keys.toml").unwrap_err().to_string();
    assert!(bad.starts_with("keys.toml:2:5: unknown action \"fly\": use quit, toggle-pause,"), "{bad}");
    let bad = Keymap::with_overrides("[keys]\nctrl-ctrl-x = \"quit\"\n", "keys.toml").unwrap_err().to_string();
    assert!(bad.contains("unknown key \"ctrl-ctrl-x\""), "{bad}");
    let bad = Keymap::with_overrides("[picker]\nx = \"toggle-wall\"\n", "keys.toml").unwrap_err().to_string();
    assert!(bad.contains("\"toggle-wall\" is not an action of the picker keys"), "{bad}");
    let bad = Keymap::with_overrides("[nowhere]\nx = \"quit\"\n", "keys.toml").unwrap_err().to_string();
    assert!(bad.starts_with("keys.toml:1:2: unknown keys section \"nowhere\": use live, replay,"), "{bad}");
    // Ctrl-C cannot be bound away from quitting; a bad key is found on its own line
    let file = "[keys]\nx = \"toggle-pause\"\n\"ctrl-c\" = \"step\"\n";
    let bad = Keymap::with_overrides(file, "keys.toml").unwrap_err().to_string();
    assert!(bad.starts_with("keys.toml:3:") && bad.contains("\"ctrl-c\" always quits"), "{bad}");
    let bad =
        Keymap::with_overrides("[keys]\nx = \"step\"\nctrl-ctrl-x = \"quit\"\n", "keys.toml").unwrap_err().to_string();
    assert!(bad.starts_with("keys.toml:3:"), "{bad}");
    // one key under two names (TOML sees two names) is bound twice
    let bad =
        Keymap::with_overrides("[keys]\nspace = \"step\"\n\" \" = \"episode\"\n", "keys.toml").unwrap_err().to_string();
    assert!(bad.contains("bound twice in [keys]") && bad.contains("\"space\"") && bad.contains("\" \""), "{bad}");
    // a key named inside an earlier line (`t` in `toggle-pause`) is still found on its own line,
    // quoted or indented too (it was reported at 2:6)
    for file in [
        "[keys]\nx = \"toggle-pause\"\nt = \"fill-walls\"\n",
        "[keys]\nx = \"toggle-pause\"\n  \"t\" = \"fill-walls\"\n",
        "[replay]\nt = \"close\"\n[keys]\nx = \"toggle-pause\"\nt = \"fill-walls\"\n",
    ] {
        let bad = Keymap::with_overrides(file, "keys.toml").unwrap_err().to_string();
        let line = file.lines().position(|l| l.contains("fill-walls")).expect("the line") + 1;
        let col = file.lines().nth(line - 1).map_or(0, |l| l.len() - l.trim_start().len()) + 1;
        assert!(
            bad.starts_with(&format!("keys.toml:{line}:{col}: \"fill-walls\" is not an action")),
            "{file:?}: {bad}"
        );
    }
}

/// The README lists each keys-file section's actions: exactly those of the mode's keymap.
#[test]
fn the_readme_lists_every_sections_actions() {
    #[derive(serde::Deserialize)]
    struct One {
        a: Action,
    }
    use super::keymap::{KeyMode, Keymap, kebab};
    let readme = include_str!("../../README.md");
    let map = Keymap::default();
    let section_of = |name: &str| match name {
        "keys" => Some(KeyMode::Live),
        other => KeyMode::ALL.into_iter().find(|m| m.name() == other),
    };
    let mut seen = std::collections::HashSet::new();
    let lines = readme.lines().skip_while(|l| !l.starts_with("The actions of each section"));
    let mut item = String::new();
    let mut items = Vec::new();
    for l in lines.skip(2).take_while(|l| !l.trim().is_empty()) {
        if l.starts_with("- ") && !item.is_empty() {
            items.push(std::mem::take(&mut item));
        }
        item.push_str(l.trim());
        item.push(' ');
    }
    items.push(item);
    for it in items {
        let (head, body) = it.split_once(':').expect("a section's line");
        let mode = head.split('`').filter_map(|w| w.strip_prefix('[')?.strip_suffix(']')).find_map(section_of);
        let mode = mode.unwrap_or_else(|| panic!("a section in {head:?}"));
        let mut listed: Vec<String> =
            body.split('`').skip(1).step_by(2).map(str::to_owned).filter(|n| !n.contains(' ')).collect();
        if mode == KeyMode::Generate {
            listed.extend((2..=4).map(|k| format!("paper-maze{k}")));
        }
        let mut defined: Vec<String> = Vec::new();
        for b in map.of(mode).bindings() {
            let name = kebab(b.action);
            // the name is the keys file's own: it reads back as the action
            let back: One = toml::from_str(&format!("a = \"{name}\"")).expect("a keys-file name");
            assert_eq!(back.a, b.action, "{name}");
            if !defined.contains(&name) {
                defined.push(name);
            }
        }
        listed.sort();
        listed.dedup();
        defined.sort();
        assert_eq!(listed, defined, "the README's actions of [{}]", mode.name());
        seen.insert(mode);
    }
    assert_eq!(seen.len(), KeyMode::ALL.len(), "every mode has its line");
}

/// A keys file rebinds a key in every mode, and the mode's key bar or help shows the new key.
#[test]
fn rebinding_works_in_every_mode_and_shows_in_its_bar_and_help() {
    use super::keymap::{KeyMode, Keymap};
    let file = "[live]\nF = \"toggle-pause\"\n[replay]\nF = \"close\"\n[compare]\nF = \"compare\"\n\
        [picker]\nF = \"choose\"\n[sweep]\nF = \"choose\"\n[editor]\nF = \"train\"\n\
        [prompt]\nf1 = \"submit\"\n[confirm]\nF = \"yes\"\n[generate]\nF = \"generate-perfect\"\n\
        [drive]\nF = \"drive-up\"\n";
    let map = Keymap::with_overrides(file, "keys.toml").expect("valid");
    for mode in KeyMode::ALL {
        let keys = map.of(mode);
        let new = if mode == KeyMode::Prompt { "F1" } else { "F" };
        let in_help = keys.help_lines().any(|(k, _)| k.split('/').any(|k| k == new));
        assert!(in_help, "the {} help shows {new}", mode.name());
    }
    let live = map.of(KeyMode::Live);
    assert!(live.bar().any(|(k, n)| k == "Space/F" && n == "run"), "the live bar shows F");
    // on screen: the live bar and help, the replay's bar, the editor's bar
    let mut app = app_after("open", 3, 1);
    app.keymap = map;
    let bar = |app: &App| text(screen(app, 200, 60).backend().buffer()).lines().last().unwrap_or_default().to_owned();
    assert!(bar(&app).contains("Space/F run"), "{}", bar(&app));
    app.update(Action::Help);
    assert!(text(screen(&app, 120, 40).backend().buffer()).contains("Space/F"));
    app.update(Action::Help);
    app.mode = Mode::Replay;
    assert!(bar(&app).contains("Esc/F live"), "{}", bar(&app));
    app.mode = Mode::Live;
    app.update(Action::Edit);
    assert!(bar(&app).contains("T/F train"), "{}", bar(&app));
}

/// The operational panel's lines after each tick of a run (learned for `episodes` first).
fn operating_panel(
    maze: &str,
    episodes: usize,
    ticks: usize,
) -> Vec<(crate::live::trainer::snapshot::Operation, Vec<String>)> {
    let maze = presets::named(maze);
    let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    deliver(
        &mut w,
        [vec![TrainerCmd::Episode; episodes], vec![TrainerCmd::Stage(crate::live::trainer::Stage::Operational)]]
            .concat(),
    );
    (0..ticks)
        .map(|_| {
            w.apply(TrainerCmd::Step);
            let o = w.snapshot().operation.expect("operating");
            let lines = crate::live::operating::lines(&o, &maze.rewards);
            (o, lines)
        })
        .collect()
}

#[test]
fn the_operational_panel_says_what_its_numbers_count() {
    // a static target: "reached", and each growth of the extra steps with its reason
    // (a policy learned in 20 episodes, which wanders)
    let ticks = operating_panel("moving-obstacles", 20, 300);
    for (o, lines) in &ticks {
        let counters = lines.last().expect("counters");
        assert!(o.target.is_none() && !counters.contains("catch"), "{counters}");
        match o.extra_added {
            Some(1) => assert!(counters.contains("(+1: a tick without a move)"), "{counters}"),
            Some(2) => assert!(counters.contains("(+2: a move away from the target)"), "{counters}"),
            _ => assert!(!counters.contains("(+"), "{counters}"),
        }
    }
    let added: Vec<_> = ticks.iter().map(|(o, _)| o.extra_added).collect();
    assert!(added.iter().any(|a| a.is_some_and(|a| a > 0)), "some tick adds to the extra steps: {added:?}");
    let ticks = operating_panel("moving-obstacles", 300, 300);
    let reached =
        ticks.iter().find(|(o, _)| o.tick.is_some_and(|t| t.outcome.reached)).expect("a run reaches the target");
    assert!(reached.1.iter().any(|l| l.contains("reached the target")), "{:?}", reached.1);
    // a moving target: its cell every tick, "caught", the shortest catch
    let ticks = operating_panel("moving-target", 400, 60);
    for (o, lines) in &ticks {
        let at = o.target.expect("the target moves");
        assert!(lines.iter().any(|l| l.contains(&format!("the target at {at}"))), "{lines:?}");
        assert!(lines.last().is_some_and(|c| c.contains("shortest catch")), "{lines:?}");
    }
}

#[test]
fn the_walls_of_the_operational_world_the_robot_did_not_learn_on_are_marked() {
    let learned = presets::named("open");
    let harder = presets::named("open-dynamic");
    let mut app = App::new(learned.clone(), Params::default(), 1, COLOR);
    app.run.operate_in = Some(harder.clone());
    let added: Vec<Pos> =
        (0..harder.cells()).map(|i| harder.pos(i)).filter(|&p| harder.is_wall(p) && !learned.is_wall(p)).collect();
    assert!(!added.is_empty());
    let shown = |app: &App| text(screen(app, 120, 40).backend().buffer());
    assert!(!shown(&app).contains('▒'), "learning: the learned maze, nothing marked");
    app.update(Action::ToggleStage);
    let t = screen(&app, 120, 40);
    let all = text(t.backend().buffer());
    assert!(all.contains(&format!("open-dynamic · ▒ {} walls it did not learn on", added.len())), "{all}");
    for p in added {
        let (x, y) = cell_xy(&app, 120, 40, p);
        assert_eq!(t.backend().buffer()[(x, y)].symbol(), "▒", "{p:?}");
    }
    let old = (0..learned.cells()).map(|i| learned.pos(i)).find(|&p| learned.is_wall(p)).expect("a wall");
    let (x, y) = cell_xy(&app, 120, 40, old);
    assert_eq!(t.backend().buffer()[(x, y)].symbol(), "█", "a learned wall as ever");
}

#[test]
fn operational_stage_runs_the_learned_policy_and_repeats() {
    let maze = presets::named("moving-obstacles");
    let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    for _ in 0..400 {
        w.apply(TrainerCmd::Episode);
    }
    let learned = w.snapshot();
    assert!(learned.converged_at.is_some());
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    tell(&mut app, &mut w);
    let cmds = cmds(app.update(Action::ToggleStage));
    assert_eq!(cmds, vec![TrainerCmd::Stage(crate::live::trainer::Stage::Operational)]);
    for c in cmds {
        w.apply(c);
    }
    for _ in 0..12 {
        w.apply(TrainerCmd::Step);
    }
    let mut during = w.snapshot();
    let op = during.operation.clone().expect("operating");
    assert_eq!((op.runs, op.current.steps), (0, 12));
    assert_eq!(during.counts.episodes, learned.counts.episodes, "operating does not learn");
    during.counts.steps_per_sec = None;
    tell(&mut app, &mut w);
    app.receive(Box::new(during));
    snap!("operational_moving_obstacles_seed1_ep400_step12_120x40", screen(&app, 120, 40));
    w.apply(TrainerCmd::Episode);
    w.apply(TrainerCmd::Episode);
    let after = w.snapshot().operation.expect("operating");
    assert_eq!(after.runs, 2, "the run repeats");
    assert_eq!(after.reached, 2, "the learned policy reaches the target around the obstacles");
    w.apply(TrainerCmd::Stage(crate::live::trainer::Stage::Learning));
    let back = w.snapshot();
    assert!(back.operation.is_none());
    assert_eq!(back.values, learned.values, "back to learning keeps the Q-table");
}

#[test]
fn p_cycles_the_parts_of_improved_one_at_a_time() {
    let mut app = app_after("open", 0, 1);
    let cmds = cmds(app.update(Action::CycleParts));
    assert_eq!(app.run.params.algorithm, Algorithm::Improved, "p switches to improved");
    // from another learner: improved with every part on, as 2 gives it
    assert!(
        matches!(cmds.last(), Some(TrainerCmd::Improvements(i)) if *i == crate::learn::Improvements::default()),
        "{cmds:?}"
    );
    let mut seen = std::collections::HashSet::new();
    for _ in 0..9 {
        let i = app.run.params.improved;
        seen.insert((i.shaping, i.planning, i.planning_order, i.adaptive));
        app.update(Action::CycleParts);
    }
    assert_eq!(seen.len(), 9, "every combination once, and the memory by priority");
    assert!(seen.contains(&(crate::learn::Shaping::Potential, 5, crate::learn::PlanningOrder::Priority, true)));
    let shown = text(screen(&app, 120, 40).backend().buffer());
    // in the words that fit 120 x 40, none cut
    let i = app.run.params.improved;
    let parts = format!("improved: {}, memory {}", i.shaping.name(), i.planning);
    assert!(shown.contains(&parts), "the parts are on screen: {parts}\n{shown}");
}

#[test]
fn p_on_another_learner_asks_to_switch_to_improved_and_says_so() {
    let mut app = app_after("open", 5, 1);
    assert!(app.update(Action::CycleParts).is_empty(), "it asks first: 5 episodes would be lost");
    let Mode::Confirm(c) = &app.mode else { panic!("a question: {:?}", app.mode) };
    assert!(
        c.question.starts_with("Switch from Q-learning to improved Q-learning, all its parts on?"),
        "{}",
        c.question
    );
}

#[test]
fn the_picker_opens_another_maze_and_reports_a_bad_one() {
    let mut app = app_after("open", 0, 1);
    // opening asks for the list; the runner reads it and hands it back
    assert_eq!(app.update(Action::OpenPicker), vec![Effect::ListMazes]);
    settle(&mut app, vec![Effect::ListMazes]);
    let Mode::Picker(picker) = app.mode.clone() else { panic!("the picker is open") };
    let is = |i: &super::app::Item, spec: &str| i.open == super::app::Open::Maze(spec.into());
    assert!(picker.items.iter().any(|i| is(i, "close") && i.about.contains("102 obstacles")), "built-ins, described");
    let close = picker.items.iter().position(|i| is(i, "close")).expect("close");
    for _ in 0..close {
        app.update(Action::CursorDown);
    }
    let effects = app.update(Action::Choose);
    assert_eq!(effects, vec![Effect::LoadMaze(String::from("close"))], "update reads no file itself");
    let cmds = settle(&mut app, effects);
    assert_eq!(app.mode, Mode::Live);
    assert_eq!(app.maze.name, "close");
    assert!(matches!(cmds.as_slice(), [TrainerCmd::Maze { maze: m, keep_q: false }] if m.name == "close"));
    // a bad file: the error is shown, nothing else changes
    app.mode = Mode::Picker(super::app::Picker {
        items: vec![super::app::Item::maze("bad", "", "tests/invalid_mazes/two-starts.toml")],
        selected: 0,
    });
    let effects = app.update(Action::Choose);
    assert!(settle(&mut app, effects).is_empty());
    assert_eq!(app.maze.name, "close");
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("two-starts.toml:4:3: a second start S"), "{shown}");
}

#[test]
fn the_picker_opens_a_lesson_and_then_offers_the_next() {
    use super::app::Open;
    let mut app = app_after("open", 0, 1);
    settle(&mut app, vec![Effect::ListMazes]);
    let Mode::Picker(picker) = app.mode.clone() else { panic!("the picker is open") };
    // the lessons by file name, each with its title; the maze files beside them are not lessons
    let lessons: Vec<&super::app::Item> = picker.items.iter().filter(|i| matches!(i.open, Open::Lesson(_))).collect();
    assert_eq!(lessons.len(), 11, "{lessons:#?}");
    assert!(lessons.iter().all(|i| i.about.starts_with("lesson · ")), "{lessons:#?}");
    assert!(lessons.iter().any(|i| i.about == "lesson · α and γ on the open maze"));
    let first = picker.items.iter().position(|i| matches!(i.open, Open::Lesson(_))).expect("a lesson");
    for _ in 0..first {
        app.update(Action::CursorDown);
    }
    let path = std::path::PathBuf::from("lessons/alpha-gamma-open.toml");
    let effects = app.update(Action::Choose);
    assert_eq!(effects, vec![Effect::LoadLesson(path.clone())], "update reads no file itself");
    let Some(EffectOutcome::LessonLoaded(Ok(loaded))) = perform_io(&effects[0]) else { panic!("the lesson loads") };
    let effects = app.outcome(EffectOutcome::LessonLoaded(Ok(loaded.clone())));
    // a trainer of its own with the lesson's maze, parameters and seed, then its timeline
    assert!(
        matches!(&effects[0], Effect::StartLive { maze, params, seed } if maze.name == "open" && params.alpha == 0.3 && params.gamma == 0.8 && *seed == loaded.seed),
        "{effects:?}"
    );
    assert!(effects.contains(&Effect::Live(TrainerCmd::Lesson(loaded.cues.clone()))));
    assert_eq!((app.run.params.alpha, app.run.params.gamma), (0.3, 0.8));
    assert_eq!(app.run.lesson.as_ref().map(|l| l.0.as_str()), Some("α and γ on the open maze"));
    // the picker again: the next lesson is selected
    settle(&mut app, vec![Effect::ListMazes]);
    let Mode::Picker(picker) = &app.mode else { panic!("the picker is open") };
    assert_eq!(picker.items[picker.selected].open, Open::Lesson("lessons/discount-gamma.toml".into()));
    // a bad lesson: its error, nothing else changes
    app.mode = Mode::Live;
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let bad = tmp.path().join("bad-lesson.toml");
    std::fs::write(&bad, "title = \"x\"\nmaze = \"open\"\nslip = 2.0\n").expect("write");
    let Some(outcome) = perform_io(&Effect::LoadLesson(bad.clone())) else { panic!("an outcome") };
    assert!(app.outcome(outcome).is_empty());
    assert!(app.message.as_deref().is_some_and(|m| m.contains("3:")), "located: {:?}", app.message);
    assert_eq!(app.run.lesson.as_ref().map(|l| l.0.as_str()), Some("α and γ on the open maze"));
}

#[test]
fn the_picker_and_the_sweep_view_take_the_keys_while_open() {
    let mut app = app_after("open", 0, 1);
    let size = Size::new(120, 40);
    let key = |c: KeyCode| Event::Key(KeyEvent::new(c, KeyModifiers::NONE));
    let effects = handle_event(&mut app, &key(KeyCode::Char('o')), size);
    settle(&mut app, effects);
    assert!(matches!(app.mode, Mode::Picker(_)));
    handle_event(&mut app, &key(KeyCode::Down), size);
    handle_event(&mut app, &key(KeyCode::Char('q')), size);
    assert!(!app.quit && app.mode == Mode::Live, "q closes the picker, it does not quit");
    assert_eq!(app.view.cursor, app.maze.start, "arrows moved the picker, not the cursor");
    let effects = handle_event(&mut app, &key(KeyCode::Char('w')), size);
    assert!(matches!(app.mode, Mode::Sweep(_)) && effects == vec![Effect::StartSweep]);
    handle_event(&mut app, &key(KeyCode::Right), size);
    handle_event(&mut app, &key(KeyCode::Up), size);
    let effects = handle_event(&mut app, &key(KeyCode::Enter), size);
    assert_eq!(app.mode, Mode::Live);
    // the view opens on the run's own α 0.5, γ 0.99: right, then up, is α 0.6, γ 0.95
    assert_eq!((app.run.params.alpha, app.run.params.gamma), (0.6, 0.95), "the selected cell's rates are loaded");
    assert_eq!(
        effects,
        vec![Effect::StopSweep, Effect::Live(TrainerCmd::Rates { alpha: 0.6, gamma: 0.95, epsilon: 0.1 })]
    );
}

#[test]
fn a_change_of_rates_after_the_budget_ends_the_run_is_not_marked_at_an_episode_that_never_runs() {
    let maze = presets::named("open");
    let params = Params { max_episodes: 3, ..Params::default() };
    let mut w = Worker::new(maze, params, 1).expect("world");
    deliver(&mut w, vec![TrainerCmd::Episode; 3]);
    w.apply(TrainerCmd::Rates { alpha: 0.3, gamma: 0.99, epsilon: 0.1 });
    let snap = w.snapshot();
    assert!(snap.curves.changes.is_empty(), "no mark: {:?}", snap.curves.changes);
    let said = last_notice(&mut w);
    assert!(said.starts_with("the run has ended (the episode budget is spent"), "{said:?}");
    assert_eq!(snap.params.alpha, 0.3, "the rates are set for the next run");
    // within the budget a change is marked as ever
    let mut w = Worker::new(presets::named("open"), params, 1).expect("world");
    w.apply(TrainerCmd::Episode);
    w.apply(TrainerCmd::Rates { alpha: 0.3, gamma: 0.99, epsilon: 0.1 });
    assert_eq!(w.snapshot().curves.changes.len(), 1);
}

#[test]
fn sweep_view_fills_in_as_cells_finish() {
    use crate::live::sweep_grid::{ALPHAS, GAMMAS, SweepView};
    let mut app = app_after("open", 0, 1);
    app.update(Action::OpenSweep);
    let maze = app.maze.clone();
    let mut view = SweepView::default();
    // the first row and one more cell done, the rest pending
    for (k, cell) in view.cells.iter_mut().enumerate().take(ALPHAS.len() + 3) {
        let (r, c) = (k / ALPHAS.len(), k % ALPHAS.len());
        let s = crate::sweep::run(&maze, Params::default(), &[ALPHAS[c]], &[GAMMAS[r]], 1, 1).expect("sweep");
        *cell = Some(s.cells[0].clone());
    }
    for c in view.cells.iter_mut().flatten() {
        c.wall_ms = 0.0;
    }
    app.mode = Mode::Sweep(view);
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("(13/80 done)") && shown.contains('…'), "pending cells show as such");
    snap!("sweep_view_open_seed1_120x40", t);
    // opened on a run, the cell nearest its rates is selected: the default α 0.5, γ 0.99 has
    // a row of its own; α 0.33, γ 0.82 is nearest 0.3, 0.8
    let mut app = app_after("open", 0, 1);
    app.update(Action::OpenSweep);
    assert!(matches!(&app.mode, Mode::Sweep(v) if v.rates() == (0.5, 0.99)), "{:?}", app.mode);
    app.mode = Mode::Live;
    app.run.params.alpha = 0.33;
    app.run.params.gamma = 0.82;
    app.update(Action::OpenSweep);
    assert!(matches!(&app.mode, Mode::Sweep(v) if v.rates() == (0.3, 0.8)));
}

/// The operational stage on `maze` after learning to convergence, stepped until the last tick
/// is one `is` accepts; the app shows that snapshot.
fn operating_until(maze: &str, is: impl Fn(&crate::operate::Tick) -> bool) -> App {
    let maze = presets::named(maze);
    let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    for _ in 0..2000 {
        w.apply(TrainerCmd::Episode);
        if w.snapshot().converged_at.is_some() {
            break;
        }
    }
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    sync(&mut app, &mut w);
    app.update(Action::ToggleStage);
    w.apply(TrainerCmd::Stage(crate::live::trainer::Stage::Operational));
    for _ in 0..200 {
        w.apply(TrainerCmd::Step);
        let mut snap = w.snapshot();
        let tick = snap.operation.as_ref().and_then(|o| o.tick);
        if tick.as_ref().is_some_and(&is) {
            snap.counts.steps_per_sec = None;
            app.receive(Box::new(snap));
            return app;
        }
    }
    panic!("no such tick in 200");
}

#[test]
fn operational_step_panel_at_a_wait_a_detour_a_collision_and_a_catch() {
    use crate::operate::Decision;
    let wait = operating_until("parked", |t| matches!(t.decision, Decision::Wait { waited: 1, .. }));
    let shown = text(screen(&wait, 80, 24).backend().buffer());
    assert!(shown.contains("waiting 1 of 2"), "80 x 24 shows the wait:\n{shown}");
    snap!("operational_wait_parked_seed1_80x24", screen(&wait, 80, 24));
    let detour = operating_until("parked", |t| matches!(t.decision, Decision::Detour { .. }));
    snap!("operational_detour_parked_seed1_120x40", screen(&detour, 120, 40));
    let hit = operating_until("crossing", |t| t.outcome.collided);
    let shown = text(screen(&hit, 120, 40).backend().buffer());
    assert!(shown.contains("collision with a"), "{shown}");
    snap!("operational_collision_crossing_seed1_120x40", screen(&hit, 120, 40));
    let catch = operating_until("parked", |t| t.outcome.reached);
    snap!("operational_catch_parked_seed1_200x60", screen(&catch, 200, 60));
}

/// The small things issue 32 listed, each at the size where it showed.
#[test]
fn the_small_things_at_the_sizes_they_showed() {
    // improved on a moving target at 120 x 40: its algorithm line and the states' slice label
    // were cut inside a word
    let maze = presets::named("moving-target");
    let params = Params { algorithm: Algorithm::Improved, ..Params::default() };
    let mut worker = Worker::new(maze.clone(), params, 1).expect("world");
    worker.apply(TrainerCmd::Episode);
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None;
    let mut app = App::new(maze, params, 1, COLOR);
    tell(&mut app, &mut worker);
    app.receive(Box::new(snap));
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    assert!(!shown.contains('…'), "nothing cut: {shown}");
    snap!("small_improved_moving_target_ep1_120x40", t);
    // a change of rates after the budget: no mark, the screen says the run has ended
    let maze = presets::named("open");
    let params = Params { max_episodes: 3, ..Params::default() };
    let mut worker = Worker::new(maze.clone(), params, 1).expect("world");
    deliver(&mut worker, vec![TrainerCmd::Episode; 3]);
    worker.apply(TrainerCmd::Rates { alpha: 0.3, gamma: 0.99, epsilon: 0.1 });
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None;
    let mut app = App::new(maze, params, 1, COLOR);
    tell(&mut app, &mut worker);
    app.receive(Box::new(snap));
    let t = screen(&app, 80, 24);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("the run has ended") && !shown.contains("at 1 000 000"), "{shown}");
    snap!("small_rates_after_the_budget_open_80x24", t);
}

#[test]
fn a_lesson_note_names_the_keys_in_force() {
    use super::keymap::{KeyMode, Keymap, with_keys};
    let default = Keymap::default();
    let live = default.of(KeyMode::Live);
    assert_eq!(with_keys("{key:toggle-pause} runs, {key:faster} goes faster", live), "Space runs, ] goes faster");
    assert_eq!(with_keys("Press {key:toggle-optimal}: Q*", live), "Press O: Q*");
    // a name that is no action, or an action the mode has no key for, is left as written
    assert_eq!(with_keys("{key:fly} and {key:toggle-wall}", live), "{key:fly} and {key:toggle-wall}");
    assert_eq!(with_keys("an open {key:step", live), "an open {key:step");
    let rebound = Keymap::with_overrides("[keys]\nx = \"toggle-pause\"\n", "keys.toml").expect("valid");
    assert_eq!(with_keys("{key:toggle-pause} runs", rebound.of(KeyMode::Live)), "Space/x runs");
    // every key a shipped lesson's notes name is a key of the screen the lesson plays on
    let mut named = 0;
    for entry in std::fs::read_dir("lessons").expect("lessons") {
        let path = entry.expect("entry").path();
        let src = std::fs::read_to_string(&path).expect("read");
        if !src.contains("title") {
            continue;
        }
        let lesson = crate::lesson::Lesson::parse(&src, &path.display().to_string()).expect("a lesson");
        let mode = if lesson.compare.is_some() { KeyMode::Compare } else { KeyMode::Live };
        for note in lesson.timeline.iter().filter_map(|c| c.note.as_deref()) {
            named += note.matches("{key:").count();
            let shown = with_keys(note, default.of(mode));
            assert!(!shown.contains("{key:"), "{}: a key the {} screen lacks: {shown}", path.display(), mode.name());
        }
    }
    assert!(named > 20, "the lessons name their keys through the keymap: {named}");
}

#[test]
#[cfg(unix)]
fn a_file_name_that_is_not_utf8_is_refused_everywhere_so_the_picker_leaves_it_out() {
    use std::os::unix::ffi::OsStrExt as _;
    let tmp = tempfile::tempdir().expect("a folder");
    let (mazes, lessons) = (tmp.path().join("mazes"), tmp.path().join("lessons"));
    std::fs::create_dir_all(&mazes).expect("mazes");
    std::fs::create_dir_all(&lessons).expect("lessons");
    let src = std::fs::read_to_string("mazes/open.toml").expect("open");
    std::fs::write(mazes.join("mine.toml"), &src).expect("write");
    std::fs::write(mazes.join(std::ffi::OsStr::from_bytes(b"\xff.toml")), &src).expect("write");
    let picker = super::app::Picker::new(&mazes, &lessons);
    let files: Vec<&str> = picker.items.iter().map(|i| i.label.as_str()).filter(|l| l.contains('/')).collect();
    assert_eq!(files.len(), 1, "only the UTF-8 file: {files:?}");
    assert!(files[0].ends_with("mine.toml"), "{files:?}");
}

#[test]
fn the_shortest_class_is_named_as_a_class_not_as_the_word_again() {
    // windy: the shortest line read `shortest 15 moves · shortest`
    let app = app_after("windy", 400, 1);
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("shortest 15 moves · class shortest (turns not classed)"), "{shown}");
    assert!(!shown.contains("moves · shortest "), "{shown}");
}

#[test]
fn a_long_message_takes_rows_of_its_own_and_covers_no_border() {
    // two rows at most: the screen moves a row down (its key bar goes while the message shows),
    // so every box keeps its top border; a longer message is cut at a word, with …
    let maze = presets::named("open");
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    let long = "the run has ended (the episode budget is spent: 3 episodes (--max-episodes)): the new rates apply to the next run; r starts again";
    let longer = format!("{long}; {long}");
    for (cols, rows) in [(80, 24), (120, 40), (200, 60)] {
        app.message = None;
        let before = screen(&app, cols, rows);
        let before: Vec<String> = text(before.backend().buffer()).lines().map(str::to_owned).collect();
        for m in [long, longer.as_str()] {
            app.message = Some(m.to_owned());
            let shown = text(screen(&app, cols, rows).backend().buffer());
            let lines: Vec<&str> = shown.lines().collect();
            // the rows under the message are the screen's own, one row lower, bar dropped
            let two = usize::from(cols < 130 || m.len() > 130);
            for (k, line) in lines.iter().enumerate().skip(1 + two) {
                assert_eq!(*line, before[k - two], "{cols}×{rows} row {k} ({m:.20}…):\n{shown}");
            }
            let said: String = lines[..=two].iter().map(|l| l.trim()).collect::<Vec<_>>().join(" ");
            if m == long || said.len() >= m.len() {
                assert!(
                    said.starts_with("the run has ended") && said.ends_with("r starts again"),
                    "{cols}×{rows}: {said}"
                );
            } else {
                assert!(
                    said.ends_with('…')
                        && long.starts_with(said.trim_end_matches(" …").split("; ").next().unwrap_or("")),
                    "{said}"
                );
            }
        }
    }
}

#[test]
fn a_narrow_maze_s_legend_is_whole_at_every_size() {
    // cliff is 12 cells wide: at 80 x 24 its box is wider than its cells so its legend fits
    for name in presets::names() {
        let app = App::new(presets::named(name), Params::default(), 1, COLOR);
        for (w, h) in [(80, 24), (120, 40), (200, 60)] {
            let shown = text(screen(&app, w, h).backend().buffer());
            for entry in ["● robot", "◎ target", "■ obstacle", "S start", "◆ greedy path", "· trail"] {
                assert!(shown.contains(entry), "{name} at {w}x{h}: {entry}\n{shown}");
            }
        }
    }
}
