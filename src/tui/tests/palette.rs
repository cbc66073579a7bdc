//! Seen from the back of the room, measured from the screen's own colours: on every built-in
//! maze, at 80×24, 120×40 and 200×60 (cells from 2×1 to 6×3), over the steps of a run, one of the
//! robot's tones stands at least 3:1 from every cell next to it; every heat colour drawn stands
//! at least 3:1 from the walls; the target's fill stands at least 1.5:1 from the floor.

use super::*;
use crate::palette::contrast;

type Rgb = (u8, u8, u8);

fn rgb_of(c: Color) -> Option<Rgb> {
    match c {
        Color::Rgb(r, g, b) => Some((r, g, b)),
        _ => None,
    }
}

/// The colour a character shows most of: its glyph's for a full block, else its ground's.
fn seen(cell: &ratatui::buffer::Cell) -> Option<Rgb> {
    if cell.symbol() == "█" { rgb_of(cell.fg) } else { rgb_of(cell.bg) }
}

/// The maze cells' screen rectangles on a `w` × `h` screen of `app`.
fn cell_rects(app: &App, (w, h): (u16, u16)) -> Vec<(Pos, Rect)> {
    // where the screen draws the maze: in its box, or the whole middle in presentation mode
    let inner = super::super::view::maze_area(app, Rect::new(0, 0, w, h));
    let g = super::super::view::maze::geometry(app, app.snap.as_deref(), inner);
    let mut out = Vec::new();
    for y in 0..g.shown.1 {
        for x in 0..g.shown.0 {
            let p = Pos::new((g.origin.0 + x) as u32, (g.origin.1 + y) as u32);
            if app.maze.contains(p) {
                out.push((p, g.rect(x, y)));
            }
        }
    }
    out
}

/// The colour most of a cell's characters show.
fn dominant(buf: &Buffer, r: Rect) -> Option<Rgb> {
    let mut counts: Vec<(Rgb, usize)> = Vec::new();
    for y in r.top()..r.bottom() {
        for x in r.left()..r.right() {
            if let Some(c) = seen(&buf[(x, y)]) {
                match counts.iter_mut().find(|(k, _)| *k == c) {
                    Some((_, n)) => *n += 1,
                    None => counts.push((c, 1)),
                }
            }
        }
    }
    counts.into_iter().max_by_key(|&(_, n)| n).map(|(c, _)| c)
}

/// Every colour in a cell: its characters' grounds and glyphs.
fn tones(buf: &Buffer, r: Rect) -> Vec<Rgb> {
    let mut out = Vec::new();
    for y in r.top()..r.bottom() {
        for x in r.left()..r.right() {
            let cell = &buf[(x, y)];
            out.extend(rgb_of(cell.bg));
            if cell.symbol() != " " {
                out.extend(rgb_of(cell.fg));
            }
        }
    }
    out
}

/// The three measures on one frame; the worst robot ratio found.
fn measure(app: &App, size: (u16, u16)) -> Result<f64, String> {
    let t = screen(app, size.0, size.1);
    let buf = t.backend().buffer();
    let s = app.snap.as_deref().ok_or("no snapshot")?;
    let rects = cell_rects(app, size);
    let rect_of = |p: Pos| rects.iter().find(|(q, _)| *q == p).map(|&(_, r)| r);
    let wall = crate::palette::WALL;
    // walls against every heat colour drawn on a free cell
    for &(p, r) in &rects {
        let plain = !app.maze.is_wall(p) && app.maze.kind(p) == crate::maze::CellKind::Plain;
        let special = [s.scene.robot, s.scene.target].contains(&p) || s.scene.obstacles.contains(&p);
        if plain
            && !special
            && let Some(c) = dominant(buf, r)
        {
            let ratio = contrast(c, wall);
            if ratio < 3.0 {
                return Err(format!("heat {c:?} at {p:?} stands {ratio:.2}:1 from the walls"));
            }
        }
    }
    // the target's fill against the floor
    if let Some(r) = rect_of(s.scene.target).filter(|_| s.scene.target != s.scene.robot) {
        let fill = dominant(buf, r).ok_or("the target has no fill")?;
        let ratio = contrast(fill, crate::palette::UNVISITED);
        if ratio < 1.5 {
            return Err(format!("the target's fill {fill:?} stands {ratio:.2}:1 from the floor"));
        }
    }
    // one of the robot's tones against each cell next to it
    let Some(robot) = rect_of(s.scene.robot) else { return Ok(f64::INFINITY) };
    let mine = tones(buf, robot);
    let mut worst = f64::INFINITY;
    let (rx, ry) = (i64::from(s.scene.robot.x), i64::from(s.scene.robot.y));
    for (dx, dy) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
        let (Ok(x), Ok(y)) = (u32::try_from(rx + dx), u32::try_from(ry + dy)) else { continue };
        let Some(r) = rect_of(Pos::new(x, y)) else { continue };
        let Some(next) = dominant(buf, r) else { continue };
        let best = mine.iter().map(|&c| contrast(c, next)).fold(0.0, f64::max);
        if best < 3.0 {
            return Err(format!(
                "the robot at {:?} stands {best:.2}:1 at best from {next:?} at ({x}, {y})",
                s.scene.robot
            ));
        }
        worst = worst.min(best);
    }
    Ok(worst)
}

#[test]
fn the_robot_walls_and_target_read_from_the_back_of_the_room_on_every_built_in() {
    let mut worst = f64::INFINITY;
    for name in presets::names() {
        let maze = presets::named(name);
        let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
        let mut app = App::new(maze, Params::default(), 1, COLOR);
        deliver(&mut w, vec![TrainerCmd::Episode; 60]);
        // over the steps of an episode, and in every heat scale
        for k in 0..24 {
            deliver(&mut w, [TrainerCmd::Step]);
            sync(&mut app, &mut w);
            if k % 8 == 7 {
                app.update(Action::ToggleHeatmap);
            }
            for size in [(80, 24), (120, 40), (200, 60)] {
                let r = measure(&app, size).unwrap_or_else(|e| panic!("{name} at {}×{}: {e}", size.0, size.1));
                worst = worst.min(r);
            }
        }
    }
    assert!(worst >= 3.0, "the robot's worst best tone: {worst:.2}");
}

#[test]
fn the_robot_reads_from_the_back_of_the_room_in_every_view() {
    // the live screen's other views: presentation (cells up to 12 x 6), Q* shown, four values
    // per cell while presenting, the operational stage (its obstacles moving), each on every
    // built-in where the view exists, over a few steps at each size
    let views: [&[Action]; 4] = [
        &[Action::TogglePresentation],
        &[Action::ToggleOptimal],
        &[Action::TogglePresentation, Action::ToggleFourValues],
        &[Action::ToggleStage],
    ];
    let (mut worst, mut frames, mut seen) = (f64::INFINITY, 0, 0);
    for name in presets::names() {
        for view in views {
            let maze = presets::named(name);
            let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
            let mut app = App::new(maze, Params::default(), 1, COLOR);
            deliver(&mut w, vec![TrainerCmd::Episode; 40]);
            sync(&mut app, &mut w);
            for &a in view {
                deliver(&mut w, cmds(app.update(a)));
            }
            for _ in 0..4 {
                deliver(&mut w, [TrainerCmd::Step]);
                sync(&mut app, &mut w);
                for size in [(80, 24), (120, 40), (200, 60)] {
                    app.screen = ratatui::layout::Size::new(size.0, size.1);
                    let r = measure(&app, size)
                        .unwrap_or_else(|e| panic!("{name}, {view:?}, at {}×{}: {e}", size.0, size.1));
                    worst = worst.min(r);
                    frames += 1;
                    seen += usize::from(r.is_finite());
                }
            }
        }
    }
    assert!(worst >= 3.0, "the robot's worst best tone: {worst:.2}");
    // the robot was on the maze and measured on nearly every frame (not off a scrolled view)
    assert!(seen * 10 >= frames * 9, "measured on {seen} of {frames} frames");
}

#[test]
fn messages_are_coloured_by_what_they_tell_and_plain_without_colour() {
    use super::super::view::titles::{MessageKind, message_kind};
    // messages the app makes, each of its kind (every one was red)
    let failures = [
        "could not save mazes/a.toml: Permission denied; nothing on disk was changed",
        "could not write shot.svg: No space left on device",
        "cannot train on this maze: the target cannot be reached",
        "cannot start the lesson: lessons/x.toml:3:1: missing field `title`",
        "not saved: the maze has no start",
        "the run has ended: the agent exited before answering `act`",
    ];
    let done = [
        "written: qmaze-open-ep50.svg",
        "saved mazes/mine.toml",
        "saved as a lesson: lessons/mine.toml (qmaze tui --lesson lessons/mine.toml)",
        "reset: the Q-table starts afresh",
        "reset: both sides start again with seed 2",
        "kept the run",
        "kept both runs",
        "episode 12: 31 frames recorded",
    ];
    let notes = [
        "no episode to replay yet",
        "nothing to undo",
        "heatmap: values",
        "the editor edits the maze learned on: o goes back to it first",
        "the episode budget is spent: 20 000 episodes (--max-episodes); r starts again",
        "converged at episode 133: the greedy path is stable. Space goes on",
        "the run has ended (the episode budget): the new rates apply to the next run",
        "side by side: the learned policy and A*, from the start",
    ];
    for (messages, kind) in
        [(&failures[..], MessageKind::Failure), (&done, MessageKind::Done), (&notes, MessageKind::Note)]
    {
        for m in messages {
            assert_eq!(message_kind(m), kind, "{m}");
        }
    }
    // on screen: the header's message in its kind's colour; plain with NO_COLOR
    let mut app = app_after("open", 3, 1);
    for (m, colour) in [(failures[0], Color::LightRed), (done[3], Color::LightGreen), (notes[0], Color::LightYellow)] {
        for color in [true, false] {
            app.looks.color = color;
            app.message = Some(m.to_owned());
            let t = screen(&app, 200, 60);
            let cell = &t.backend().buffer()[(2, 0)];
            assert_eq!(cell.fg, if color { colour } else { Color::Reset }, "{m} (colour {color})");
        }
    }
}

#[test]
fn the_editor_and_the_live_screen_draw_each_kind_of_cell_in_one_palette() {
    // each kind's glyph drawn in the same colours on both screens, read off the buffers
    // (on a filled ground: a legend's glyph stands on the terminal's own)
    let style_of = |buf: &Buffer, glyph: &str| {
        let area = buf.area;
        (area.top()..area.bottom())
            .flat_map(|y| (area.left()..area.right()).map(move |x| (x, y)))
            .map(|p| &buf[p])
            .find(|c| c.symbol() == glyph && (c.bg != Color::Reset || glyph == "█"))
            .map(|c| (c.fg, c.bg))
    };
    let mut compared = 0;
    for name in ["open", "exits", "moving-obstacles", "cliff"] {
        let maze = presets::named(name);
        let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
        let mut live = App::new(maze, Params::default(), 1, COLOR);
        sync(&mut live, &mut w);
        let mut editor = live.clone();
        editor.update(Action::Edit);
        assert!(matches!(editor.mode, Mode::Editor), "{name}: the editor opened");
        let (a, b) = (screen(&live, 120, 40), screen(&editor, 120, 40));
        for glyph in ["█", "X", "E", "◎", "■"] {
            if let (Some(on_live), Some(in_editor)) =
                (style_of(a.backend().buffer(), glyph), style_of(b.backend().buffer(), glyph))
            {
                assert_eq!(on_live, in_editor, "{name}: {glyph} on the live screen and in the editor");
                compared += 1;
            }
        }
    }
    assert!(compared >= 6, "kinds compared: {compared}");
}
