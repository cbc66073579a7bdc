//! The screen as a picture: a terminal buffer written as SVG, monospace text on coloured cells in
//! the terminal's own proportions (a cell 9.6 × 20 px, a 16 px font), every colour and glyph as
//! drawn. One `<rect>` per run of cells of one background, one `<text>` per run of cells of one
//! style holding a glyph; each glyph placed at its own cell's x, so columns stay aligned whatever
//! font the viewer picks.

use std::fmt::Write as _;

use ratatui::buffer::{Buffer, Cell};
use ratatui::style::{Color, Modifier};

use crate::svg::escape;

/// A cell's width and height in the picture, in px.
pub const CELL: (f64, f64) = (9.6, 20.0);
/// The terminal's own colours where a cell has none: the background and the text.
pub const DEFAULT: ((u8, u8, u8), (u8, u8, u8)) = ((16, 16, 16), (220, 220, 220));

/// The xterm value of a named colour.
#[must_use]
pub const fn rgb(c: Color, default: (u8, u8, u8)) -> (u8, u8, u8) {
    match c {
        Color::Reset => default,
        Color::Black => (0, 0, 0),
        Color::Red => (205, 0, 0),
        Color::Green => (0, 205, 0),
        Color::Yellow => (205, 205, 0),
        Color::Blue => (0, 0, 238),
        Color::Magenta => (205, 0, 205),
        Color::Cyan => (0, 205, 205),
        Color::Gray => (229, 229, 229),
        Color::DarkGray => (127, 127, 127),
        Color::LightRed => (255, 0, 0),
        Color::LightGreen => (0, 255, 0),
        Color::LightYellow => (255, 255, 0),
        Color::LightBlue => (92, 92, 255),
        Color::LightMagenta => (255, 0, 255),
        Color::LightCyan => (0, 255, 255),
        Color::White => (255, 255, 255),
        Color::Rgb(r, g, b) => (r, g, b),
        Color::Indexed(i) => indexed(i),
    }
}

/// The xterm 256-colour palette's entry `i`.
const fn indexed(i: u8) -> (u8, u8, u8) {
    const BASE: [(u8, u8, u8); 16] = [
        (0, 0, 0),
        (205, 0, 0),
        (0, 205, 0),
        (205, 205, 0),
        (0, 0, 238),
        (205, 0, 205),
        (0, 205, 205),
        (229, 229, 229),
        (127, 127, 127),
        (255, 0, 0),
        (0, 255, 0),
        (255, 255, 0),
        (92, 92, 255),
        (255, 0, 255),
        (0, 255, 255),
        (255, 255, 255),
    ];
    match i {
        0..=15 => BASE[i as usize],
        16..=231 => {
            let k = i - 16;
            (level(k / 36), level((k / 6) % 6), level(k % 6))
        }
        _ => {
            let v = 8 + (i - 232) * 10;
            (v, v, v)
        }
    }
}

/// A level of the 6 × 6 × 6 colour cube.
const fn level(v: u8) -> u8 {
    if v == 0 { 0 } else { 55 + v * 40 }
}

/// A cell's colours as drawn: its background and its ink (reversed where it says so); a full
/// block (a wall) is drawn as its ink over the whole cell, which no font leaves gaps in.
#[must_use]
pub fn colours(cell: &Cell) -> ((u8, u8, u8), (u8, u8, u8)) {
    let (bg, fg) = (rgb(cell.bg, DEFAULT.0), rgb(cell.fg, DEFAULT.1));
    let (bg, fg) = if cell.modifier.contains(Modifier::REVERSED) { (fg, bg) } else { (bg, fg) };
    if solid(cell) { (fg, fg) } else { (bg, fg) }
}

/// Whether a cell is a full block.
fn solid(cell: &Cell) -> bool {
    cell.symbol() == "█"
}

fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// What a run of text shares: its ink, bold, italic, underlined.
fn text_style(cell: &Cell) -> ((u8, u8, u8), bool, bool, bool) {
    let m = cell.modifier;
    (colours(cell).1, m.contains(Modifier::BOLD), m.contains(Modifier::ITALIC), m.contains(Modifier::UNDERLINED))
}

/// Whether a cell shows a glyph (not a space, not the blank half of a wide character).
#[must_use]
pub fn inked(cell: &Cell) -> bool {
    let s = cell.symbol();
    !s.is_empty() && s != " " && !solid(cell)
}

/// The runs of one row that hold text: `(first column, last column + 1)` of each maximal run of
/// cells of one text style with a glyph at both ends (the spaces inside a run belong to it).
#[must_use]
#[cfg(test)]
pub fn text_runs(buf: &Buffer, y: u16) -> Vec<(u16, u16)> {
    text_runs_in(buf, y, buf.area.left(), buf.area.right())
}

/// [`text_runs`] in the columns `from..to` of row `y`.
fn text_runs_in(buf: &Buffer, y: u16, from: u16, to: u16) -> Vec<(u16, u16)> {
    let mut runs = Vec::new();
    let mut x = from;
    while x < to {
        if !inked(&buf[(x, y)]) {
            x += 1;
            continue;
        }
        let style = text_style(&buf[(x, y)]);
        let (start, mut end) = (x, x + 1);
        let mut k = x + 1;
        while k < to && (text_style(&buf[(k, y)]) == style || buf[(k, y)].symbol().is_empty()) {
            if inked(&buf[(k, y)]) {
                end = k + 1;
            }
            k += 1;
        }
        runs.push((start, end));
        x = end;
    }
    runs
}

/// The SVG head of a picture of `area`: the element and the terminal's background.
#[must_use]
pub fn head(area: ratatui::layout::Rect) -> String {
    let (w, h) = (f64::from(area.width) * CELL.0, f64::from(area.height) * CELL.1);
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans Mono, Menlo, Consolas, monospace\" font-size=\"16\">\n<rect width=\"100%\" height=\"100%\" fill=\"{}\"/>\n",
        hex(DEFAULT.0)
    )
}

/// The buffer as an SVG picture.
#[must_use]
pub fn screen(buf: &Buffer) -> String {
    let mut out = head(buf.area);
    out.push_str(&body(buf, None));
    out.push_str("</svg>\n");
    out
}

/// The SVG elements that draw `buf`: every cell over the terminal's background, or with `prev`
/// only the cells that differ from it, their backgrounds included (to cover what was there), so
/// that a frame of an animation carries only what changed.
#[must_use]
pub fn body(buf: &Buffer, prev: Option<&Buffer>) -> String {
    let area = buf.area;
    let mut out = String::new();
    for y in area.top()..area.bottom() {
        let runs = match prev {
            Some(p) if p.area == area => changed_runs(p, buf, y),
            _ => vec![(area.left(), area.right())],
        };
        let cover = prev.is_some_and(|p| p.area == area);
        for (from, to) in runs {
            backgrounds(&mut out, buf, y, (from, to), cover);
            for (start, end) in text_runs_in(buf, y, from, to) {
                text(&mut out, buf, y, (start, end));
            }
        }
    }
    out
}

/// The runs of row `y` whose cells differ between `prev` and `buf`, a wide character whole.
fn changed_runs(prev: &Buffer, buf: &Buffer, y: u16) -> Vec<(u16, u16)> {
    let area = buf.area;
    let mut runs = Vec::new();
    let mut x = area.left();
    while x < area.right() {
        if prev[(x, y)] == buf[(x, y)] {
            x += 1;
            continue;
        }
        let mut start = x;
        while x < area.right() && prev[(x, y)] != buf[(x, y)] {
            x += 1;
        }
        // a wide character's blank half goes with the character before it, and after it
        if start > area.left() && buf[(start, y)].symbol().is_empty() {
            start -= 1;
        }
        while x < area.right() && buf[(x, y)].symbol().is_empty() {
            x += 1;
        }
        runs.push((start, x));
    }
    runs
}

/// A rectangle per run of one background in columns `from..to` of row `y`: those other than
/// the terminal's, or all of them where they `cover` an earlier frame.
fn backgrounds(out: &mut String, buf: &Buffer, y: u16, (from, to): (u16, u16), cover: bool) {
    let area = buf.area;
    let top = f64::from(y - area.y) * CELL.1;
    let mut x = from;
    while x < to {
        let bg = colours(&buf[(x, y)]).0;
        let mut k = x + 1;
        while k < to && colours(&buf[(k, y)]).0 == bg {
            k += 1;
        }
        if cover || bg != DEFAULT.0 {
            let _ = writeln!(
                out,
                r#"<rect x="{:.1}" y="{top}" width="{:.1}" height="{}" fill="{}"/>"#,
                f64::from(x - area.x) * CELL.0,
                f64::from(k - x) * CELL.0,
                CELL.1,
                hex(bg)
            );
        }
        x = k;
    }
}

/// The `<text>` of the run `start..end` of row `y`.
fn text(out: &mut String, buf: &Buffer, y: u16, (start, end): (u16, u16)) {
    let area = buf.area;
    let top = f64::from(y - area.y) * CELL.1;
    let (ink, bold, italic, underline) = text_style(&buf[(start, y)]);
    let (mut xs, mut text) = (Vec::new(), String::new());
    for k in start..end {
        // the glyphs and the spaces between them (so the text reads and copies as it shows);
        // not a wide character's blank half, nor a solid block (a rectangle)
        let s = buf[(k, y)].symbol();
        if s.is_empty() || solid(&buf[(k, y)]) {
            continue;
        }
        // one position per character: a cell's symbol is one grapheme, mostly one char
        for c in s.chars() {
            xs.push(format!("{:.1}", f64::from(k - area.x) * CELL.0));
            text.push(c);
        }
    }
    let mut attrs = format!(r#"x="{}" y="{:.1}" fill="{}""#, xs.join(" "), top + CELL.1 * 0.75, hex(ink));
    if bold {
        attrs.push_str(r#" font-weight="bold""#);
    }
    if italic {
        attrs.push_str(r#" font-style="italic""#);
    }
    if underline {
        attrs.push_str(r#" text-decoration="underline""#);
    }
    let _ = writeln!(out, r#"<text {attrs} xml:space="preserve">{}</text>"#, escape(&text));
}
