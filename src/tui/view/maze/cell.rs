//! One cell of the maze, at any size: the heatmap under it (or shading without colour), the
//! arrow, trail or path on it, the start, the moving parts and the robot over them, the four
//! action values around its centre when asked and there is room, the update's marks and the
//! cursor. Every glyph's ink is black or white, whichever reads better on the colour behind it.

use std::collections::HashSet;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};

use super::super::heat::{Heat, value_of};
use super::four;
use crate::learn::qtable::best_of;
use crate::live::trainer::Snapshot;
use crate::maze::{CellKind, Pos};
use crate::tui::app::App;

/// The glyphs of the maze's parts.
pub struct Glyphs {
    /// A wall's character (a cell is filled with it).
    pub wall: &'static str,
    /// The robot.
    pub robot: &'static str,
    /// The target.
    pub target: &'static str,
    /// A moving obstacle.
    pub obstacle: &'static str,
    /// The start.
    pub start: &'static str,
    /// A cell of the greedy path.
    pub path: &'static str,
    /// A cell of the robot's trail.
    pub trail: &'static str,
    /// Policy arrows, in the order of the moves.
    pub arrows: [&'static str; 4],
    /// A hazard cell.
    pub hazard: &'static str,
    /// An exit cell.
    pub exit: &'static str,
    /// A wall of the operational world that the robot did not learn on.
    pub new_wall: &'static str,
}

/// The glyphs for plain ASCII or Unicode.
#[must_use]
pub const fn glyphs(ascii: bool) -> &'static Glyphs {
    if ascii { &ASCII } else { &UNICODE }
}

const UNICODE: Glyphs = Glyphs {
    wall: "█",
    robot: "●",
    target: "◎",
    obstacle: "■",
    start: "S",
    path: "◆",
    trail: "·",
    arrows: ["↑", "↓", "←", "→"],
    hazard: "X",
    exit: "E",
    new_wall: "▒",
};
const ASCII: Glyphs = Glyphs {
    wall: "#",
    robot: "@",
    target: "G",
    obstacle: "O",
    start: "S",
    path: "*",
    trail: ".",
    arrows: ["^", "v", "<", ">"],
    hazard: "X",
    exit: "E",
    new_wall: "%",
};

pub use crate::palette::OBSTACLE;

pub use crate::palette::{EXIT, HAZARD};

/// The legend's entries: glyph and meaning (hazards and exits, and the wind, where the maze has them; the
/// path as a planner's plan when `planned`).
#[must_use]
pub fn legend(ascii: bool, maze: &crate::maze::Maze, planned: bool) -> Vec<(&'static str, &'static str)> {
    let g = glyphs(ascii);
    let mut entries = vec![
        (g.robot, "robot"),
        (g.target, "target"),
        (g.obstacle, "obstacle"),
        (g.start, "start"),
        (g.path, if planned { "planned path" } else { "greedy path" }),
        (g.trail, "trail"),
    ];
    if maze.has_kinds() {
        entries.extend([(g.hazard, "hazard"), (g.exit, "exit")]);
    }
    if maze.windy() {
        entries.push(("0 1 2", "wind, cells up"));
    }
    entries
}

/// Draws a hazard or an exit cell: its colour and letter, the robot over it when it is there.
fn draw_kind(app: &App, snap: Option<&Snapshot>, p: Pos, kind: CellKind, r: Rect, buf: &mut Buffer) {
    let g = glyphs(app.looks.ascii);
    let (glyph, bg) = if kind == CellKind::Exit { (g.exit, EXIT) } else { (g.hazard, HAZARD) };
    let style = if app.looks.color { on(Some(bg)) } else { Style::default() }.add_modifier(Modifier::BOLD);
    fill(buf, r, " ", style);
    let at = (r.x + (r.width / 2).saturating_sub(1), r.y + r.height / 2);
    match snap {
        Some(s) if s.scene.robot == p => draw_robot(app, r, at, buf),
        _ => {
            buf.set_string(at.0, at.1, glyph, style);
        }
    }
}

/// The robot in cell `r`, its `●` at `at`: the cell filled pink, and (in colour) a dark core of
/// two characters round the `●`, so that one of its tones stands out from any neighbour.
fn draw_robot(app: &App, r: Rect, at: (u16, u16), buf: &mut Buffer) {
    let g = glyphs(app.looks.ascii);
    fill(buf, r, " ", robot_style(app.looks.color));
    if !app.looks.color {
        buf.set_string(at.0, at.1, g.robot, robot_style(false));
        return;
    }
    let core = Style::default()
        .bg(rgb(crate::palette::ROBOT_CORE))
        .fg(rgb(crate::palette::ROBOT))
        .add_modifier(Modifier::BOLD);
    let text = if r.right() > at.0 + 1 { format!("{} ", g.robot) } else { g.robot.to_owned() };
    buf.set_string(at.0, at.1, text, core);
}

/// The robot's cell: filled with its own colour and its best ink, or reversed without colour.
#[must_use]
pub fn robot_style(color: bool) -> Style {
    if color {
        on(Some(crate::palette::ROBOT)).add_modifier(Modifier::BOLD)
    } else {
        Style::default().add_modifier(Modifier::REVERSED | Modifier::BOLD)
    }
}

/// What is drawn over the cells of one frame: the heatmap, the greedy path, the trail, and the
/// cells the last update changed (the real one and those replayed from memory).
pub struct Overlay {
    /// The frame's heatmap.
    pub heat: Option<Heat>,
    on_path: HashSet<Pos>,
    trail: HashSet<Pos>,
    updated: Option<Pos>,
    replayed: HashSet<Pos>,
    /// Where the four values go in every cell (the smallest cell's slots, so that all cells
    /// agree), when `Q` is on and the cells hold them.
    pub four: Option<four::Slots>,
}

impl Overlay {
    /// The overlay of `snap` on the app's maze, with the frame's heatmap.
    pub fn of(app: &App, snap: Option<&Snapshot>, heat: Option<Heat>) -> Self {
        let on_path = match (app.view.layers.path, snap.and_then(|s| s.greedy.as_ref())) {
            (true, Some(p)) => p.iter().copied().collect(),
            _ => HashSet::new(),
        };
        let trail = snap.map(|s| s.scene.trail.iter().copied().collect()).unwrap_or_default();
        let (updated, replayed) = match snap.and_then(|s| s.step.as_ref()) {
            Some(st) => (Some(st.from), st.replayed.iter().map(|r| r.cell).collect()),
            None => (None, HashSet::new()),
        };
        Self { heat, on_path, trail, updated, replayed, four: None }
    }
}

fn rgb((r, g, b): (u8, u8, u8)) -> Color {
    Color::Rgb(r, g, b)
}

/// The style of text on `bg`: its best ink, or the terminal's own colours without one.
fn on(bg: Option<(u8, u8, u8)>) -> Style {
    bg.map_or_else(Style::default, |bg| Style::default().bg(rgb(bg)).fg(rgb(crate::palette::ink(bg))))
}

/// Draws cell `p` into `r`.
pub fn draw(app: &App, snap: Option<&Snapshot>, o: &Overlay, p: Pos, r: Rect, buf: &mut Buffer) {
    let g = glyphs(app.looks.ascii);
    if app.maze.is_wall(p) {
        draw_wall(app, p, r, buf);
        return;
    }
    let kind = app.maze.kind(p);
    if kind != CellKind::Plain {
        draw_kind(app, snap, p, kind, r, buf);
        return;
    }
    let i = app.maze.index(p);
    let value = snap.map(|s| value_of(s, i));
    let (bg, shade) = ground(app, o, value);
    let mut style = on(bg);
    let mut text: &'static str = " ";
    let values = o.four.zip(snap).and_then(|(slots, s)| four::texts(&s.values[i], &slots).map(|(t, _)| (slots, t)));
    if app.view.layers.arrows
        && let Some(a) = snap.and_then(|s| s.arrow(i))
    {
        text = g.arrows[a];
    }
    // with the four values around it, the trail gives way to the numbers and the path is the
    // arrow in bold
    if o.trail.contains(&p) && values.is_none() {
        text = g.trail;
    }
    if o.on_path.contains(&p) {
        if values.is_none() {
            text = g.path;
        }
        style = style.add_modifier(Modifier::BOLD);
    }
    if p == app.maze.start {
        text = g.start;
    }
    if let Some(s) = snap.filter(|s| s.scene.robot == p) {
        // its four values round its core, when they are shown
        let at = match &values {
            Some((slots, _)) => (r.x + slots.centre.0, r.y + slots.centre.1),
            None => (r.x + (r.width / 2).saturating_sub(1), r.y + r.height / 2),
        };
        draw_robot(app, r, at, buf);
        if let Some((slots, texts)) = &values {
            write_four(buf, r, slots, texts, best_of(&s.values[i]), robot_style(app.looks.color));
        }
        mark_robot(app, o, p, r, buf);
        return;
    }
    let (text, style, whole) = what_moves(app, snap, p, (text, style));
    let style = changed_marks(app, o, p, style);
    let under = whole.map_or(changed_marks(app, o, p, on(bg)), |w| changed_marks(app, o, p, w));
    fill(buf, r, shade, under);
    // the glyph at the centre: among the four values, the one between them
    let (x, y) = match &values {
        Some((slots, texts)) => {
            let best = snap.map_or(0, |s| best_of(&s.values[i]));
            write_four(buf, r, slots, texts, best, under);
            (r.x + slots.centre.0, r.y + slots.centre.1)
        }
        None => (r.x + (r.width / 2).saturating_sub(1), r.y + r.height / 2),
    };
    buf.set_string(x, y, text, style);
}

/// A free cell's ground for its `value`: in colour, its heat colour (or, without values or the
/// heatmap, the floor's grey, so that the near-black walls stand out from every cell); without
/// colour, the heat's shade.
fn ground(app: &App, o: &Overlay, value: Option<(f64, bool)>) -> (Option<(u8, u8, u8)>, &'static str) {
    let color = app.looks.color;
    match (&o.heat, value) {
        (Some(h), Some((v, reached))) if color => (Some(h.colour(v, reached)), " "),
        (Some(h), Some((v, reached))) => (None, h.shade(v, reached, app.looks.ascii)),
        _ if color => (Some(crate::palette::UNVISITED), " "),
        _ => (None, " "),
    }
}

/// A wall: filled with its glyph, a wall the robot did not learn on hatched.
fn draw_wall(app: &App, p: Pos, r: Rect, buf: &mut Buffer) {
    let (g, color) = (glyphs(app.looks.ascii), app.looks.color);
    let (glyph, style) = match (new_wall(app, p), color) {
        (true, true) => (g.new_wall, Style::default().fg(rgb(crate::palette::NEW_WALL)).bg(rgb(crate::palette::WALL))),
        (true, false) => (g.new_wall, Style::default()),
        (false, true) => (g.wall, Style::default().fg(rgb(crate::palette::WALL))),
        (false, false) => (g.wall, Style::default()),
    };
    fill(buf, r, glyph, style);
}

/// What moves over cell `p`'s glyph and style: the robot (its cell filled with its own
/// colour, or in reverse without colour), the target, a moving obstacle (its cell filled);
/// with the style that fills the whole cell when one does.
fn what_moves(
    app: &App,
    snap: Option<&Snapshot>,
    p: Pos,
    (text, style): (&'static str, Style),
) -> (&'static str, Style, Option<Style>) {
    let (g, color) = (glyphs(app.looks.ascii), app.looks.color);
    let target = if color { on(Some(crate::palette::TARGET)) } else { Style::default() }.add_modifier(Modifier::BOLD);
    match snap {
        Some(s) if s.scene.robot == p => (g.robot, robot_style(color), Some(robot_style(color))),
        Some(s) if s.scene.target == p => (g.target, target, Some(target)),
        Some(s) if s.scene.obstacles.contains(&p) => {
            let style = if color { on(Some(OBSTACLE)) } else { Style::default() }.add_modifier(Modifier::BOLD);
            (g.obstacle, style, Some(style))
        }
        None if p == app.maze.target.start() => (g.target, target, Some(target)),
        _ => (text, style, None),
    }
}

/// Writes the four values `texts` into their `slots` of `r`; the best move's bold and
/// underlined.
fn write_four(buf: &mut Buffer, r: Rect, slots: &four::Slots, texts: &[String; 4], best: usize, style: Style) {
    let (c, m) = slots.centre;
    let len = |t: &String| t.chars().count() as u16;
    let across = |t: &String| r.x + 1 + (slots.across - len(t)) / 2;
    let places = [
        (across(&texts[0]), r.y + m.saturating_sub(1)),
        (across(&texts[1]), (r.y + m + 1).min(r.bottom() - 1)),
        (r.x + c - 1 - len(&texts[2]), r.y + m),
        (r.x + c + 2, r.y + m),
    ];
    for (a, ((x, y), t)) in places.into_iter().zip(texts).enumerate() {
        let s = if a == best { style.add_modifier(Modifier::BOLD | Modifier::UNDERLINED) } else { style };
        buf.set_string(x, y, t, s);
    }
}

/// Whether `p` is a wall of the operational world (`--operate-in`, a lesson's `operate_in`)
/// that the maze the robot learned on does not have.
#[must_use]
pub fn new_wall(app: &App, p: Pos) -> bool {
    app.run.stage == crate::live::trainer::Stage::Operational
        && app.run.operate_in.as_ref().is_some_and(|learned| learned.contains(p) && !learned.is_wall(p))
        && app.maze.is_wall(p)
}

/// The marks of the update and the cursor on the robot's cell, kept in its tones: underlined.
fn mark_robot(app: &App, o: &Overlay, p: Pos, r: Rect, buf: &mut Buffer) {
    if o.updated == Some(p) || o.replayed.contains(&p) || p == app.view.cursor {
        for x in r.left()..r.right() {
            let cell = &mut buf[(x, r.bottom() - 1)];
            let style = cell.style().add_modifier(Modifier::UNDERLINED);
            cell.set_style(style);
        }
    }
}

/// Fills `r` with `symbol` in `style`.
fn fill(buf: &mut Buffer, r: Rect, symbol: &str, style: Style) {
    for y in r.top()..r.bottom() {
        for x in r.left()..r.right() {
            buf[(x, y)].set_symbol(symbol).set_style(style);
        }
    }
}

/// The cells just changed: underlined, and flashing for a moment after the update; the cursor
/// reversed.
fn changed_marks(app: &App, o: &Overlay, p: Pos, mut style: Style) -> Style {
    let lit = app.flash_on();
    if o.replayed.contains(&p) {
        style = style.add_modifier(Modifier::UNDERLINED);
        if app.looks.color && lit {
            style = style.bg(rgb(crate::palette::REPLAYED));
        }
    }
    if o.updated == Some(p) {
        style = style.add_modifier(Modifier::UNDERLINED | Modifier::BOLD);
        if app.looks.color && lit {
            style = style.bg(rgb(crate::palette::UPDATED)).fg(Color::Black);
        } else if !app.looks.color && lit {
            style = style.add_modifier(Modifier::REVERSED);
        }
    }
    // the cursor reverses a cell, but for the robot's, which keeps its colour (underlined)
    let robot = app.snap.as_ref().is_some_and(|s| s.scene.robot == p);
    if p == app.view.cursor {
        style = style.add_modifier(if robot { Modifier::UNDERLINED } else { Modifier::REVERSED });
    }
    style
}
