//! A maze as SVG: walls, start, target and, if given, a greedy path drawn over it.

use std::fmt::Write as _;

use crate::maze::{Maze, Pos};

/// Pixels a cell.
const CELL: usize = 18;

/// `maze` titled `title`, with `path` (cells from the start) drawn as a line if given.
#[must_use]
pub fn maze(title: &str, maze: &Maze, path: Option<&[Pos]>) -> String {
    let (w, h) = (maze.width() * CELL, maze.height() * CELL);
    let (left, top) = (8, 32);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif" font-size="12">"#,
        w + 2 * left,
        h + top + 8
    );
    let _ = writeln!(out, r#"<text x="{left}" y="20" font-size="13">{}</text>"#, super::escape(title));
    let _ = writeln!(out, r#"<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="white" stroke="black"/>"#);
    for y in 0..maze.height() {
        for x in 0..maze.width() {
            let p = Pos { x: u32::try_from(x).unwrap_or(u32::MAX), y: u32::try_from(y).unwrap_or(u32::MAX) };
            if maze.is_wall(p) {
                let _ = writeln!(
                    out,
                    r#"<rect class="wall" x="{}" y="{}" width="{CELL}" height="{CELL}" fill="{}"/>"#,
                    left + x * CELL,
                    top + y * CELL,
                    super::WALL
                );
            }
        }
    }
    let centre = |p: Pos| (left + p.x as usize * CELL + CELL / 2, top + p.y as usize * CELL + CELL / 2);
    if let Some(path) = path {
        let pts: Vec<String> = path.iter().map(|&p| centre(p)).map(|(x, y)| format!("{x},{y}")).collect();
        let _ = writeln!(
            out,
            r#"<polyline class="path" points="{}" fill="none" stroke="{}" stroke-width="4" stroke-linejoin="round"/>"#,
            pts.join(" "),
            super::PATH
        );
    }
    let target = maze.target.path.first().copied().unwrap_or(maze.start);
    for (p, label, fill) in [(maze.start, "S", super::START), (target, "G", super::TARGET)] {
        let (x, y) = centre(p);
        let _ = writeln!(out, r#"<circle cx="{x}" cy="{y}" r="{}" fill="{fill}"/>"#, CELL / 2 - 1);
        let _ = writeln!(
            out,
            r#"<text x="{x}" y="{}" text-anchor="middle" fill="white" font-size="11">{label}</text>"#,
            y + 4
        );
    }
    out.push_str("</svg>\n");
    out
}
