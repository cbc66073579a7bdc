//! A learned policy as a print-ready figure: the maze with each cell shaded by its best value
//! (the screen's viridis palette, with its colour bar), the policy's arrows, the greedy path,
//! start and target, hazards and exits in their colours, and a title; or CS188's four values per
//! cell. Arrows carry `data-cell` and `data-move` so a reader can check them against the table.

use std::fmt::Write as _;

use super::rgb;

use crate::learn::QTable;
use crate::maze::{CellKind, Pos};
use crate::world::World;

/// Pixels a cell: with arrows, and with four values in it.
const CELLS: (usize, usize) = (44, 72);
/// The figure's margins: left, top (the title), right (the colour bar).
const MARGIN: (usize, usize, usize) = (10, 40, 80);

/// The world's cells, as the cell numbers the world uses.
fn cell_count(world: &World) -> u32 {
    u32::try_from(world.cells()).unwrap_or(u32::MAX)
}

/// The figure of `q` on `world`, titled `title`; four values a cell with `four_values`.
#[must_use]
pub fn policy(title: &str, world: &World, q: &QTable, four_values: bool) -> String {
    let maze = world.maze();
    let cell_px = if four_values { CELLS.1 } else { CELLS.0 };
    let (w, h) = (maze.width() * cell_px, maze.height() * cell_px);
    let (left, top, right) = MARGIN;
    let mut sheet = Sheet { world, q, cell_px, four_values, range: (0.0, 0.0) };
    let cells: Vec<u32> = (0..cell_count(world)).filter(|&c| sheet.free(c)).collect();
    let (lo, hi) = cells
        .iter()
        .map(|&c| q.max(c as usize))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    sheet.range = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="DejaVu Sans, Helvetica, sans-serif" font-size="12">"#,
        w + left + right,
        h + top + 10
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(out, r#"<text x="{left}" y="24" font-size="15">{}</text>"#, super::escape(title));
    for c in 0..cell_count(world) {
        sheet.cell(&mut out, c);
    }
    sheet.path_and_ends(&mut out);
    colour_bar(&mut out, left + w + 16, top, h, sheet.range);
    out.push_str("</svg>\n");
    out
}

/// What the policy's figure is drawn from: the world, its table, the cells' size, whether each
/// cell holds its four values, and the heatmap's range.
struct Sheet<'a> {
    world: &'a World,
    q: &'a QTable,
    cell_px: usize,
    four_values: bool,
    range: (f64, f64),
}

impl Sheet<'_> {
    /// A cell the heatmap colours: not a wall, the target, a hazard or an exit.
    fn free(&self, c: u32) -> bool {
        let w = self.world;
        !w.maze().is_wall(w.pos(c)) && c != w.target_start() && !w.kind_of(c).1
    }

    /// The top-left corner of `p`'s square.
    fn at(&self, p: Pos) -> (usize, usize) {
        let (left, top, _) = MARGIN;
        (left + p.x as usize * self.cell_px, top + p.y as usize * self.cell_px)
    }

    /// Cell `c`'s square (a wall's, the target's, a kind's colour, or its value's), a kind's
    /// letter, and a free cell's arrow or four values.
    fn cell(&self, out: &mut String, c: u32) {
        let (maze, q, cell_px) = (self.world.maze(), self.q, self.cell_px);
        let (lo, hi) = self.range;
        let p = self.world.pos(c);
        let (x, y) = self.at(p);
        let fill = if maze.is_wall(p) {
            super::WALL.to_owned()
        } else if c == self.world.target_start() {
            "rgb(128,128,128)".to_owned()
        } else {
            match maze.kind(p) {
                CellKind::Hazard => rgb(crate::palette::HAZARD),
                CellKind::Exit => rgb(crate::palette::EXIT),
                CellKind::Plain => rgb(crate::palette::viridis(q.max(c as usize), lo, hi)),
            }
        };
        let _ = writeln!(
            out,
            r#"<rect x="{x}" y="{y}" width="{cell_px}" height="{cell_px}" fill="{fill}" stroke="white" stroke-width="0.5"/>"#
        );
        if !self.free(c) {
            let label = match (maze.is_wall(p), maze.kind(p)) {
                (false, CellKind::Hazard) => Some("X"),
                (false, CellKind::Exit) => Some("E"),
                _ => None,
            };
            if let Some(l) = label {
                let _ = writeln!(
                    out,
                    r#"<text x="{}" y="{}" text-anchor="middle" font-size="16" font-weight="bold" fill="white">{l}</text>"#,
                    x + cell_px / 2,
                    y + cell_px / 2 + 6
                );
            }
            return;
        }
        self.values(out, c, (x, y));
    }

    /// A free cell's four values (CS188's layout: each on the side of its move, the best in
    /// bold), or its best move's arrow once it has values.
    fn values(&self, out: &mut String, c: u32, (x, y): (usize, usize)) {
        let (q, cell_px) = (self.q, self.cell_px);
        let (lo, hi) = self.range;
        let p = self.world.pos(c);
        let ink = rgb(crate::palette::ink(crate::palette::viridis(q.max(c as usize), lo, hi)));
        let row = q.row(c as usize);
        if self.four_values {
            let best = q.best(c as usize);
            let spots = [
                (x + cell_px / 2, y + 14),
                (x + cell_px / 2, y + cell_px - 5),
                (x + 3, y + cell_px / 2 + 4),
                (x + cell_px - 3, y + cell_px / 2 + 4),
            ];
            for (m, (vx, vy)) in spots.iter().enumerate() {
                let anchor = ["middle", "middle", "start", "end"][m];
                let weight = if m == best { r#" font-weight="bold""# } else { "" };
                let _ = writeln!(
                    out,
                    r#"<text class="value" data-cell="{},{}" data-move="{m}" x="{vx}" y="{vy}" text-anchor="{anchor}" font-size="11" fill="{ink}"{weight}>{:.1}</text>"#,
                    p.x, p.y, row[m]
                );
            }
        } else if row.iter().any(|&v| v != 0.0) {
            let m = q.best(c as usize);
            let _ = writeln!(
                out,
                r#"<text class="arrow" data-cell="{},{}" data-move="{m}" x="{}" y="{}" text-anchor="middle" font-size="20" fill="{ink}">{}</text>"#,
                p.x,
                p.y,
                x + cell_px / 2,
                y + cell_px / 2 + 7,
                ["↑", "↓", "←", "→"][m]
            );
        }
    }

    /// The greedy path, and the start and the target over it.
    fn path_and_ends(&self, out: &mut String) {
        let (world, cell_px) = (self.world, self.cell_px);
        let centre = |p: Pos| {
            let (x, y) = self.at(p);
            (x + cell_px / 2, y + cell_px / 2)
        };
        if let Some(path) = crate::solve::greedy_path(world, self.q) {
            let pts: Vec<String> = path.iter().map(|&p| centre(p)).map(|(x, y)| format!("{x},{y}")).collect();
            let _ = writeln!(
                out,
                r#"<polyline class="path" points="{}" fill="none" stroke="{}" stroke-width="4" stroke-opacity="0.8" stroke-linejoin="round"/>"#,
                pts.join(" "),
                super::PATH
            );
        }
        let ends = [(world.maze().start, "S", super::START), (world.pos(world.target_start()), "G", super::TARGET)];
        for (p, label, fill) in ends {
            let (x, y) = centre(p);
            // small among four values, which it must not hide
            let r = if self.four_values { cell_px / 9 } else { cell_px / 4 };
            let _ = writeln!(out, r#"<circle cx="{x}" cy="{y}" r="{r}" fill="{fill}" stroke="white"/>"#);
            let _ = writeln!(
                out,
                r#"<text x="{x}" y="{}" text-anchor="middle" fill="white" font-size="12" font-weight="bold">{label}</text>"#,
                y + 4
            );
        }
    }
}

/// The heatmap's scale at `x`: the palette from `lo` (bottom) to `hi` (top), labelled.
fn colour_bar(out: &mut String, x: usize, top: usize, h: usize, (lo, hi): (f64, f64)) {
    let steps = crate::palette::VIRIDIS.len();
    let step = h as f64 / steps as f64;
    for (k, &c) in crate::palette::VIRIDIS.iter().rev().enumerate() {
        let _ = writeln!(
            out,
            r#"<rect class="bar" x="{x}" y="{:.1}" width="16" height="{:.1}" fill="{}"/>"#,
            top as f64 + k as f64 * step,
            step + 0.5,
            rgb(c)
        );
    }
    let _ = writeln!(out, r#"<text x="{}" y="{}">{hi:.1}</text>"#, x + 20, top + 10);
    let _ = writeln!(out, r#"<text x="{}" y="{}">{lo:.1}</text>"#, x + 20, top + h);
    let _ = writeln!(out, r#"<text x="{x}" y="{}" font-size="10">max Q</text>"#, top - 6);
}
