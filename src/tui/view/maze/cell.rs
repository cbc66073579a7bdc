//! One cell of the maze, at any size: the heatmap under it (or shading without colour), the
//! arrow, trail or path on it, the start, the moving parts and the robot over them, the four
//! action values around its centre when asked and there is room, the update's marks and the
//! cursor. Every glyph's ink is black or white, whichever reads better on the colour behind it.

use std::collections::HashSet;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};

use super::super::heat::{Heat, value_of};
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
};

pub use crate::palette::OBSTACLE;

pub use crate::palette::{EXIT, HAZARD};

/// The legend's entries: glyph and meaning (hazards and exits where the maze has some).
#[must_use]
pub fn legend(ascii: bool, kinds: bool) -> Vec<(&'static str, &'static str)> {
    let g = glyphs(ascii);
    let mut entries = vec![
        (g.robot, "robot"),
        (g.target, "target"),
        (g.obstacle, "obstacle"),
        (g.start, "start"),
        (g.path, "greedy path"),
        (g.trail, "trail"),
    ];
    if kinds {
        entries.extend([(g.hazard, "hazard"), (g.exit, "exit")]);
    }
    entries
}

/// Draws a hazard or an exit cell: its colour and letter, the robot over it when it is there.
fn draw_kind(app: &App, snap: Option<&Snapshot>, p: Pos, kind: CellKind, r: Rect, buf: &mut Buffer) {
    let g = glyphs(app.looks.ascii);
    let (glyph, bg) = if kind == CellKind::Exit { (g.exit, EXIT) } else { (g.hazard, HAZARD) };
    let style = if app.looks.color { on(Some(bg)) } else { Style::default() }.add_modifier(Modifier::BOLD);
    fill(buf, r, " ", style);
    let (text, style) = match snap {
        Some(s) if s.robot == p => (g.robot, robot_style(app.looks.color)),
        _ => (glyph, style),
    };
    buf.set_string(r.x + (r.width / 2).saturating_sub(1), r.y + r.height / 2, text, style);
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
}

impl Overlay {
    /// The overlay of `snap` on the app's maze, with the frame's heatmap.
    pub fn of(app: &App, snap: Option<&Snapshot>, heat: Option<Heat>) -> Self {
        let on_path = match (app.view.layers.path, snap.and_then(|s| s.greedy.as_ref())) {
            (true, Some(p)) => p.iter().copied().collect(),
            _ => HashSet::new(),
        };
        let trail = snap.map(|s| s.trail.iter().copied().collect()).unwrap_or_default();
        let (updated, replayed) = match snap.and_then(|s| s.step.as_ref()) {
            Some(st) => (Some(st.from), st.replayed.iter().map(|r| r.cell).collect()),
            None => (None, HashSet::new()),
        };
        Self { heat, on_path, trail, updated, replayed }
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
    let color = app.looks.color;
    if app.maze.is_wall(p) {
        let style = if color { Style::default().fg(rgb(crate::palette::WALL)) } else { Style::default() };
        fill(buf, r, g.wall, style);
        return;
    }
    let kind = app.maze.kind(p);
    if kind != CellKind::Plain {
        draw_kind(app, snap, p, kind, r, buf);
        return;
    }
    let i = app.maze.index(p);
    let value = snap.map(|s| value_of(s, i));
    // in colour, a cell without a heat colour (no values yet, or the heatmap off) is the
    // floor's grey: the near-black walls stand out from every cell
    let bg = match (&o.heat, value) {
        (Some(h), Some((v, reached))) if color => Some(h.colour(v, reached)),
        _ if color => Some(crate::palette::UNVISITED),
        _ => None,
    };
    let shade = match (&o.heat, value) {
        (Some(h), Some((v, reached))) if !color => h.shade(v, reached, app.looks.ascii),
        _ => " ",
    };
    let mut style = on(bg);
    let mut text: &'static str = " ";
    let values_shown = app.view.four_values && r.width >= 6 && r.height >= 3;
    // with the four values around it, the best one highlighted is the arrow
    if app.view.layers.arrows
        && !values_shown
        && let Some(s) = snap
        && s.values[i].iter().any(|&v| v != 0.0)
    {
        text = g.arrows[best_of(&s.values[i])];
    }
    // with the four values around it, the trail and the path give way to the numbers
    if o.trail.contains(&p) && !values_shown {
        text = g.trail;
    }
    if o.on_path.contains(&p) && !values_shown {
        text = g.path;
        style = style.add_modifier(Modifier::BOLD);
    }
    if p == app.maze.start {
        text = g.start;
    }
    let mut whole = None;
    match snap {
        // the robot: its cell filled with its own colour (without colour, in reverse)
        Some(s) if s.robot == p => {
            text = g.robot;
            style = robot_style(color);
            whole = Some(style);
        }
        Some(s) if s.target == p => {
            text = g.target;
            style = style.add_modifier(Modifier::BOLD);
        }
        Some(s) if s.obstacles.contains(&p) => {
            text = g.obstacle;
            style = if color { on(Some(OBSTACLE)) } else { Style::default() }.add_modifier(Modifier::BOLD);
            whole = Some(style);
        }
        None if p == app.maze.target.start() => text = g.target,
        _ => {}
    }
    let style = changed_marks(app, o, p, style);
    fill(buf, r, shade, whole.map_or(changed_marks(app, o, p, on(bg)), |w| changed_marks(app, o, p, w)));
    if values_shown && let Some(s) = snap {
        four_values(buf, r, &s.values[i], on(bg));
    }
    // the glyph at the centre; among the four values, the start, the target or a moving part
    // sits at the cell's foot, so that the row of left and right values stays whole
    let row = if values_shown { r.bottom() - 1 } else { r.y + r.height / 2 };
    if text != " " || !values_shown {
        buf.set_string(r.x + (r.width / 2).saturating_sub(1), row, text, style);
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

/// A value in at most `w` characters: one decimal when it fits, else whole, else cut to its
/// sign and nines.
pub fn value_text(v: f64, w: usize) -> String {
    let one = format!("{v:.1}");
    if one.chars().count() <= w {
        return one;
    }
    let whole = format!("{v:.0}");
    if whole.chars().count() <= w {
        return whole;
    }
    let nines = "9".repeat(w.saturating_sub(1).max(1));
    if v < 0.0 { format!("-{nines}") } else { format!("+{nines}") }
}

/// The four action values around the cell's centre, CS188-style: up on top, down below, left
/// and right beside the middle; the best one bold and underlined.
fn four_values(buf: &mut Buffer, r: Rect, row: &[f64; 4], style: Style) {
    let best = best_of(row);
    let half = usize::from(r.width / 2).max(1);
    let full = usize::from(r.width);
    let mid = r.y + r.height / 2;
    let put = |buf: &mut Buffer, a: usize, x: u16, y: u16| {
        let s = if a == best { style.add_modifier(Modifier::BOLD | Modifier::UNDERLINED) } else { style };
        buf.set_string(x, y, value_text(row[a], if a < 2 { full } else { half }), s);
    };
    let centred = |t: &str| r.x + (r.width.saturating_sub(t.chars().count() as u16)) / 2;
    let up = value_text(row[0], full);
    put(buf, 0, centred(&up), r.y);
    let down = value_text(row[1], full);
    put(buf, 1, centred(&down), r.bottom() - 1);
    put(buf, 2, r.x, mid);
    let right = value_text(row[3], usize::from(r.width) - half);
    put(buf, 3, r.right() - right.chars().count() as u16, mid);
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
    let robot = app.snap.as_ref().is_some_and(|s| s.robot == p);
    if p == app.view.cursor {
        style = style.add_modifier(if robot { Modifier::UNDERLINED } else { Modifier::REVERSED });
    }
    style
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_fit_their_room() {
        assert_eq!(value_text(-3.456, 6), "-3.5");
        assert_eq!(value_text(-12.3, 3), "-12");
        assert_eq!(value_text(99.0, 2), "99");
        assert_eq!(value_text(-1234.0, 3), "-99");
        assert_eq!(value_text(0.0, 2), "0");
    }
}
