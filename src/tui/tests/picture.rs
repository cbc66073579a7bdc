//! The picture a class reads from the back of the room: the maze's share of the screen,
//! presentation mode, four values per cell, the heatmap's scales, glyphs that read on every
//! colour, no colour, and nothing outside ASCII with `--ascii`.

use super::*;
use crate::tui::view::heat::Scale;

const SIZES: [(u16, u16); 3] = [(80, 24), (120, 40), (200, 60)];

/// The rows the maze's drawn cells take on a `w` × `h` screen.
fn maze_rows(app: &App, w: u16, h: u16) -> u16 {
    let area = crate::tui::view::maze_area(app, Rect::new(0, 0, w, h));
    let g = crate::tui::view::maze::geometry(app, app.snap.as_deref(), area);
    let last = g.rect(0, g.shown.1 - 1);
    last.bottom() - g.rect(0, 0).y
}

#[test]
fn the_maze_fills_its_share_of_the_screen() {
    let mut app = app_after("open", 20, 1);
    for (w, h) in [(120, 40), (200, 60)] {
        let share = f64::from(maze_rows(&app, w, h)) / f64::from(h);
        assert!(share >= 0.6, "{w}x{h}: the maze takes {:.0} % of the height", 100.0 * share);
    }
    app.update(Action::TogglePresentation);
    for (w, h) in [(120, 40), (200, 60)] {
        let share = f64::from(maze_rows(&app, w, h)) / f64::from(h);
        assert!(share >= 0.9, "{w}x{h} presenting: {:.0} %", 100.0 * share);
    }
    // a wide, flat maze grows too
    let mut flat = app_after("moving-obstacles", 0, 1);
    flat.maze = crate::maze::Maze::empty(12, 4);
    let g = crate::tui::view::maze::geometry(&flat, None, crate::tui::view::maze_area(&flat, Rect::new(0, 0, 200, 60)));
    assert!(g.cell.0 >= 6, "a 12 x 4 maze at 200 x 60 gets big cells: {:?}", g.cell);
}

/// Every glyph on the maze reads on the colour behind it: 4.5:1 at least, in every scale.
#[test]
fn every_glyph_reads_on_the_colour_behind_it() {
    let mut app = app_after("moving-obstacles", 30, 1);
    let rgb = |c: Color| match c {
        Color::Rgb(r, g, b) => Some((r, g, b)),
        Color::Black => Some((0, 0, 0)),
        Color::White => Some((255, 255, 255)),
        _ => None,
    };
    for scale in [Scale::Linear, Scale::Diverging, Scale::Rank] {
        app.heat = scale;
        let t = screen(&app, 120, 40);
        let buf = t.backend().buffer();
        let area = crate::tui::view::maze_area(&app, buf.area);
        let mut checked = 0;
        for y in area.top()..area.bottom() {
            for x in area.left()..area.right() {
                let c = &buf[(x, y)];
                if c.symbol() == " " || c.symbol() == "█" {
                    continue;
                }
                if let (Some(fg), Some(bg)) = (rgb(c.fg), rgb(c.bg)) {
                    let ratio = crate::palette::contrast(fg, bg);
                    assert!(ratio >= 4.5, "{scale:?}: {:?} at ({x}, {y}): {ratio:.2}", c.symbol());
                    checked += 1;
                }
            }
        }
        assert!(checked > 100, "{scale:?}: {checked} glyphs checked");
    }
}

#[test]
fn four_values_per_cell_where_cells_are_large_enough() {
    let mut app = app_after("open", 50, 1);
    app.screen = Size::new(80, 24);
    app.update(Action::ToggleFourValues);
    assert!(app.message.as_deref().is_some_and(|m| m.contains("too small") && m.contains("F")), "{:?}", app.message);
    app.update(Action::TogglePresentation);
    app.screen = Size::new(200, 60);
    assert!(app.cell_size().0 >= 6, "{:?}", app.cell_size());
    let t = screen(&app, 200, 60);
    let shown = text(t.backend().buffer());
    // a free cell's four values are written around it, up and down across the cell, left and
    // right in half of it each
    let (cw, _) = app.cell_size();
    let s = app.snap.as_ref().expect("snapshot");
    let plain = |i: usize| {
        let p = app.maze.pos(i);
        !app.maze.walls()[i] && p != app.maze.start && p != s.robot && p != s.target && s.values[i][0] != 0.0
    };
    let i = (0..app.maze.cells()).find(|&i| plain(i)).expect("a cell learned");
    let row = s.values[i];
    let (up, left) = (
        crate::tui::view::maze::value_text(row[0], usize::from(cw)),
        crate::tui::view::maze::value_text(row[2], usize::from(cw / 2)),
    );
    assert!(shown.contains(&up) && shown.contains(&left), "{up} and {left} on screen:\n{shown}");
    snap!("../../../snapshots", "four_values_open_ep50_present_200x60", t);
}

#[test]
fn no_colour_draws_the_heatmap_in_shading() {
    let mut app = app_after("open", 50, 1);
    app.looks.color = false;
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(["░", "▒", "▓"].iter().all(|s| shown.contains(s)), "{shown}");
    app.looks.ascii = true;
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!([".", ":", "+"].iter().all(|s| shown.contains(s)) && shown.is_ascii(), "{shown}");
}

/// Every screen and mode at three sizes, drawn with `--ascii`: nothing outside ASCII.
#[test]
fn ascii_screens_hold_nothing_but_ascii() {
    let mut base = app_after("moving-obstacles", 30, 1);
    base.looks = Looks { ascii: true, color: true };
    let mut w = Worker::new(base.maze.clone(), Params::default(), 1).expect("world");
    for _ in 0..30 {
        w.apply(TrainerCmd::Episode);
    }
    w.apply(TrainerCmd::Step);
    let with_step = {
        let mut a = base.clone();
        a.receive(Box::new(w.snapshot()));
        a
    };
    let mut modes: Vec<(&str, App)> = vec![("live", base.clone()), ("step", with_step.clone())];
    let mut help = base.clone();
    help.update(Action::Help);
    modes.push(("help", help));
    let mut present = with_step.clone();
    present.update(Action::TogglePresentation);
    present.update(Action::ToggleFourValues);
    modes.push(("present", present));
    let mut confirm = base.clone();
    confirm.update(Action::ResetQ);
    modes.push(("confirm", confirm));
    let mut picker = base.clone();
    settle(&mut picker, vec![Effect::ListMazes]);
    modes.push(("picker", picker));
    let mut prompt = base.clone();
    prompt.update(Action::Replay);
    modes.push(("replay prompt", prompt));
    let mut sweep = base.clone();
    sweep.update(Action::OpenSweep);
    modes.push(("sweep", sweep));
    let mut compare = base.clone();
    compare.update(Action::Compare);
    modes.push(("compare", compare));
    let mut editor = base.clone();
    editor.update(Action::Edit);
    modes.push(("editor", editor.clone()));
    editor.update(Action::Help);
    modes.push(("editor help", editor));
    for (name, app) in &modes {
        for (w, h) in SIZES {
            let shown = text(screen(app, w, h).backend().buffer());
            let odd: String = shown.chars().filter(|c| !c.is_ascii()).collect();
            assert!(odd.is_empty(), "{name} at {w}x{h}: {odd:?}\n{shown}");
        }
    }
}

/// The screens a teacher shows, at three sizes.
#[test]
fn screens_at_three_sizes() {
    let trained = app_after("open", 60, 1);
    let mut present = trained.clone();
    present.update(Action::TogglePresentation);
    let mut diverging = trained.clone();
    diverging.heat = Scale::Diverging;
    let mut rank = trained.clone();
    rank.heat = Scale::Rank;
    let mut plain = trained.clone();
    plain.looks = Looks { ascii: false, color: false };
    let mut ascii = trained.clone();
    ascii.looks = Looks { ascii: true, color: false };
    let screens = [
        ("first", app_after("open", 0, 1)),
        ("trained", trained),
        ("present", present),
        ("diverging", diverging),
        ("rank", rank),
        ("no_color", plain),
        ("ascii", ascii),
    ];
    for (name, app) in &screens {
        for (w, h) in SIZES {
            snap!("../../../snapshots", format!("picture_{name}_open_seed1_{w}x{h}"), screen(app, w, h));
        }
    }
}

/// The side-by-side view at three sizes: both whole mazes, zoomed out where they must be.
#[test]
fn side_by_side_at_three_sizes() {
    use crate::live::pair::Pair;
    use crate::live::trainer::Runner as _;
    let maze = presets::builtin("open").expect("built in").expect("valid");
    let mut app = App::new(maze.clone(), Params::default(), 1, COLOR);
    app.update(Action::Compare);
    let Mode::Compare(c) = &app.mode else { panic!("open") };
    let mut pair = Pair::new(&maze, c.params, 1).expect("pair");
    for _ in 0..20 {
        pair.apply(TrainerCmd::Episode);
    }
    let mut snap = pair.snapshot();
    snap.reports = None; // the headless summary's wall times depend on the machine
    for s in &mut snap.sides {
        s.steps_per_sec = 0.0;
    }
    app.receive_pair(Box::new(snap));
    for (w, h) in SIZES {
        let t = screen(&app, w, h);
        let shown = text(t.backend().buffer());
        // the mazes' rows: below the header, above the counters
        let mazes: String = shown.lines().skip(1).take_while(|l| !l.contains("episode ")).collect();
        assert!(
            mazes.matches('S').count() >= 2 && mazes.matches('●').count() >= 2,
            "{w}x{h}: both starts and robots\n{shown}"
        );
        snap!("../../../snapshots", format!("picture_compare_open_ep20_{w}x{h}"), t);
    }
}

#[test]
fn a_long_lesson_note_wraps_and_scrolls_at_80x24() {
    let mut app = app_after("open", 3, 1);
    app.lesson = Some((String::from("a long note"), Vec::new()));
    let mut snap = app.snap.clone().expect("snapshot");
    snap.note = Some(String::from(
        "First words of a note that goes on and on, about alpha and gamma and the way the values spread back from the target, one cell at a time, until the last words.",
    ));
    app.receive(snap);
    let t = screen(&app, 80, 24);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("Lesson (Tab: more,"), "{shown}");
    assert!(shown.contains("First words"), "{shown}");
    app.update(Action::ScrollNote);
    let after = text(screen(&app, 80, 24).backend().buffer());
    assert!(!after.contains("First words") && after.contains("Lesson (Tab: more,"), "{after}");
}
