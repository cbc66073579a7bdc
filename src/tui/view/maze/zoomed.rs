//! A big maze zoomed out to fit: `k` × `k` maze cells to a drawn cell. A block all walls is a
//! wall; a block partly walls is shaded by their share (░ ▒ ▓ over the heat), so corridors and
//! rooms still read; the heat is the block's best value, its arrow that cell's greedy move; the
//! greedy path, the robot, the target and an obstacle show where one is inside.

use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier, Style};

use super::Geometry;
use super::cell::glyphs;
use crate::learn::qtable::best_of;
use crate::live::trainer::Snapshot;
use crate::maze::Pos;
use crate::tui::app::App;
use crate::tui::view::heat::Heat;

/// What a block of `k` × `k` maze cells holds.
#[derive(Clone, Copy)]
struct Block {
    /// The share of its cells that are walls.
    walls: f64,
    /// Its free cells' best value (−∞ without values).
    best: f64,
    /// The greedy move of the cell with that value.
    best_move: Option<usize>,
}

impl Block {
    fn of(app: &App, snap: Option<&Snapshot>, bx: usize, by: usize, k: usize) -> Self {
        let (w, h) = (app.maze.width(), app.maze.height());
        let (mut walls, mut cells) = (0usize, 0usize);
        let mut block = Self { walls: 0.0, best: f64::NEG_INFINITY, best_move: None };
        for y in by * k..((by + 1) * k).min(h) {
            for x in bx * k..((bx + 1) * k).min(w) {
                let p = Pos::new(x as u32, y as u32);
                cells += 1;
                if app.maze.is_wall(p) {
                    walls += 1;
                    continue;
                }
                if let Some(s) = snap {
                    let i = app.maze.index(p);
                    let row = &s.values[i];
                    let a = best_of(row);
                    if row[a] > block.best {
                        block.best = row[a];
                        block.best_move = s.arrow(i);
                    }
                }
            }
        }
        block.walls = walls as f64 / cells.max(1) as f64;
        block
    }

    /// The shading of its walls' share: none, light, medium or dark.
    fn shade(&self, ascii: bool) -> Option<&'static str> {
        let shades = wall_shades(ascii);
        match self.walls {
            w if w <= 0.0 => None,
            w if w <= 1.0 / 3.0 => Some(shades[0]),
            w if w <= 2.0 / 3.0 => Some(shades[1]),
            _ => Some(shades[2]),
        }
    }
}

/// The shadings of a square partly walls: up to a third, two thirds, more.
const fn wall_shades(ascii: bool) -> [&'static str; 3] {
    if ascii { [".", ":", "%"] } else { ["░", "▒", "▓"] }
}

/// The legend's entry for the squares of a zoomed-out maze: their shading is their walls' share.
#[must_use]
pub fn legend(ascii: bool) -> (&'static str, &'static str) {
    (if ascii { ". : %" } else { "░ ▒ ▓" }, "a square's share of walls")
}

/// Draws the zoomed-out maze; returns its heatmap (over the blocks drawn).
pub fn render(app: &App, snap: Option<&Snapshot>, geo: &Geometry, buf: &mut Buffer) -> Option<Heat> {
    let k = geo.k;
    let (cols, rows) = geo.shown;
    let block_of = |p: Pos| (p.x as usize / k, p.y as usize / k);
    let index = |(bx, by): (usize, usize)| (bx < cols && by < rows).then_some(by * cols + bx);
    // each block once, and the scale over the blocks shown
    let blocks: Vec<Block> = (0..rows)
        .flat_map(|by| (0..cols).map(move |bx| (bx, by)))
        .map(|(bx, by)| Block::of(app, snap, bx, by, k))
        .collect();
    let heat =
        Heat::of_values(app.view.heat, blocks.iter().filter(|b| b.walls < 1.0 && b.best.is_finite()).map(|b| b.best))
            .filter(|_| snap.is_some());
    let colour = heat.as_ref().filter(|_| app.looks.color);
    // the blocks the greedy path passes through
    let mut on_path = vec![false; blocks.len()];
    if app.view.layers.path
        && let Some(path) = snap.and_then(|s| s.greedy.as_ref())
    {
        for &p in path {
            if let Some(i) = index(block_of(p)) {
                on_path[i] = true;
            }
        }
    }
    let look = Look { k, colour, on_path: &on_path, cols };
    for by in 0..rows {
        for bx in 0..cols {
            let r = geo.rect(bx, by);
            let (text, style) = block_look(app, snap, &look, blocks[by * cols + bx], (bx, by));
            buf.set_string(r.x, r.y, text, style);
        }
    }
    heat
}

/// What every block's look depends on beside the block: the zoom, the heat scale (in colour),
/// the blocks on the greedy path, the blocks a row.
struct Look<'a> {
    k: usize,
    colour: Option<&'a Heat>,
    on_path: &'a [bool],
    cols: usize,
}

/// What the zoomed-out block at (`bx`, `by`) shows: a wall's glyph when it is all walls; else
/// its mark in the first column (the robot over the target over an obstacle over the start
/// over the path over the arrow) and its walls' shading in the second, on its heat colour.
fn block_look(
    app: &App,
    snap: Option<&Snapshot>,
    look: &Look<'_>,
    b: Block,
    (bx, by): (usize, usize),
) -> (String, Style) {
    let g = glyphs(app.looks.ascii);
    let block_of = |p: Pos| (p.x as usize / look.k, p.y as usize / look.k);
    if b.walls >= 1.0 {
        let wall = if app.looks.color {
            let (wr, wg, wb) = crate::palette::WALL;
            Style::default().fg(Color::Rgb(wr, wg, wb))
        } else {
            Style::default()
        };
        return (g.wall.repeat(2), wall);
    }
    let mut style = Style::default();
    if let Some(h) = look.colour.filter(|_| b.best.is_finite()) {
        let (red, green, blue) = h.colour(b.best, b.best != 0.0);
        let ink = crate::palette::ink((red, green, blue));
        style = style.bg(Color::Rgb(red, green, blue)).fg(Color::Rgb(ink.0, ink.1, ink.2));
    }
    let mut mark = app.view.layers.arrows.then_some(b.best_move).flatten().map(|a| g.arrows[a]);
    if look.on_path[by * look.cols + bx] {
        mark = Some(g.path);
    }
    if block_of(app.maze.start) == (bx, by) {
        mark = Some(g.start);
    }
    if let Some(s) = snap {
        if s.scene.obstacles.iter().any(|&o| block_of(o) == (bx, by)) {
            mark = Some(g.obstacle);
        }
        if block_of(s.scene.target) == (bx, by) {
            mark = Some(g.target);
        }
        if block_of(s.scene.robot) == (bx, by) {
            mark = Some(g.robot);
            style = super::cell::robot_style(app.looks.color);
        }
    }
    let text = match (mark, b.shade(app.looks.ascii)) {
        (Some(m), Some(s)) => format!("{m}{s}"),
        (Some(m), None) => format!("{m} "),
        (None, Some(s)) => s.repeat(2),
        (None, None) => String::from("  "),
    };
    if block_of(app.view.cursor) == (bx, by) {
        style = style.add_modifier(Modifier::REVERSED);
    }
    if mark.is_some() {
        style = style.add_modifier(Modifier::BOLD);
    }
    (text, style)
}
