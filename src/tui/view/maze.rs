//! The maze with its heatmap, policy arrows, greedy path, trail and moving parts. Cells are
//! twice as wide as they are high, so they look square, and as large as the space allows
//! (2 × 1, 4 × 2, 6 × 3 … characters), centred; a maze too big for 2 × 1 scrolls with the cursor
//! or the robot, or zooms out (`z`, several cells to a square). From 8 × 3, `Q` shows each
//! cell's four action values around its centre (see [`four`]).

mod cell;
pub mod four;
mod zoomed;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;

use crate::live::trainer::Snapshot;
use crate::maze::{Maze, Pos};
use crate::tui::app::App;

pub use cell::{glyphs, legend, new_wall};
pub use zoomed::legend as zoomed_legend;

/// Where a maze's cells go in an area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// A cell's width and height in whole characters (`2s` × `s`, at least), or 2 × 1 zoomed out.
    pub cell: (u16, u16),
    /// The distance from one cell to the next, across and down: the cell's size, or more when
    /// the maze is stretched to fill its area (presentation mode), in whole characters.
    pub pitch: (f64, f64),
    /// Maze cells per drawn cell on each side (1 unless zoomed out).
    pub k: usize,
    /// The top-left maze cell shown (a big maze scrolls).
    pub origin: (usize, usize),
    /// Drawn cells across and down.
    pub shown: (usize, usize),
    /// The screen position of the top-left drawn cell (the maze centred in its area).
    pub at: (u16, u16),
}

/// The largest `s` at which a `w` × `h` maze fits `width` × `height` characters in cells of
/// `2s` × `s`; 0 when not even 2 × 1 fits.
#[must_use]
pub fn fit(w: usize, h: usize, width: u16, height: u16) -> u16 {
    let by_w = usize::from(width) / (2 * w.max(1));
    let by_h = usize::from(height) / h.max(1);
    by_w.min(by_h).min(usize::from(u16::MAX)) as u16
}

/// The cell size chosen for a maze in `area`, at least 2 × 1.
#[must_use]
pub fn cell_size(maze: &Maze, area: Rect) -> (u16, u16) {
    let s = fit(maze.width(), maze.height(), area.width, area.height).max(1);
    (2 * s, s)
}

/// The geometry of the app's maze (with the robot of `snap`) in `area`.
#[must_use]
pub fn geometry(app: &App, snap: Option<&Snapshot>, area: Rect) -> Geometry {
    geometry_zoomed(app, snap, area, app.view.zoom)
}

/// The geometry in `area`, zoomed out to the whole maze when `zoom` and it does not fit.
#[must_use]
pub fn geometry_zoomed(app: &App, snap: Option<&Snapshot>, area: Rect, zoom: bool) -> Geometry {
    let maze = &app.maze;
    let (cw, ch) = cell_size(maze, area);
    let (cols, rows) = (usize::from(area.width / cw), usize::from(area.height / ch));
    let k = if zoom { zoom_for(maze, cols, rows) } else { 1 };
    let (cells_w, cells_h) = (maze.width().div_ceil(k), maze.height().div_ceil(k));
    let shown = (cells_w.min(cols), cells_h.min(rows));
    let origin = if k > 1 { (0, 0) } else { origin(app, snap, cols, rows) };
    let mut pitch = (f64::from(cw), f64::from(ch));
    if app.view.present && k == 1 && shown == (maze.width(), maze.height()) {
        // presentation: the whole maze stretched to fill the area, cells about twice as wide
        // as high
        // as high as the area allows and twice as wide, in whole characters: every cell of one
        // size, the spare rows and columns a margin round the maze
        let h = (f64::from(area.height) / shown.1 as f64).min(f64::from(area.width) / (2.0 * shown.0 as f64));
        pitch = (pitch.0.max((2.0 * h).floor()), pitch.1.max(h.floor()));
        if app.view.four_values {
            // four values a cell: as wide as the area allows, for the numbers' sake
            pitch.0 = pitch.0.max((f64::from(area.width) / shown.0 as f64).floor());
        }
    }
    let used = ((shown.0 as f64 * pitch.0) as u16, (shown.1 as f64 * pitch.1) as u16);
    let at = (area.x + area.width.saturating_sub(used.0) / 2, area.y + area.height.saturating_sub(used.1) / 2);
    Geometry { cell: (cw, ch), pitch, k, origin, shown, at }
}

/// How the wind's strength `push` is marked under its column: the cells it pushes up, as the
/// book's figure prints them under the grid (`0 0 0 1 1 1 2 2 1 0` on windy).
#[must_use]
pub fn wind_mark(push: u32) -> String {
    push.to_string()
}

/// Where the columns of a drawn maze are: each shown column's maze `x`, its screen `x` and
/// width, and the screen row just under the maze (the box's border when it fills its box).
pub struct Columns {
    /// `(maze x, screen x, width)` of each shown column.
    pub each: Vec<(u32, u16, u16)>,
    /// The row under the maze.
    pub under: u16,
}

/// Marks each windy column's strength ([`wind_mark`]) under it, centred, bold and in the wind's
/// colour; nothing where the maze has no wind or the row is off the screen.
pub fn draw_wind(maze: &Maze, looks: crate::tui::app::Looks, columns: Columns, buf: &mut Buffer) {
    if !maze.windy() || columns.under >= buf.area.bottom() {
        return;
    }
    let mut style = ratatui::style::Style::default().add_modifier(ratatui::style::Modifier::BOLD);
    if looks.color {
        let (r, g, b) = crate::palette::WIND;
        style = style.fg(ratatui::style::Color::Rgb(r, g, b));
    }
    for (x, at, width) in columns.each {
        let mark = wind_mark(maze.wind_at(x));
        let w = mark.chars().count() as u16;
        if w > 0 && w <= width {
            buf.set_string(at + (width - w) / 2, columns.under, mark, style);
        }
    }
}

impl Geometry {
    /// The shown columns and the row under them, for the wind's marks (a zoomed-out column shows
    /// the wind of the first maze column in it).
    #[must_use]
    pub fn columns(&self) -> Columns {
        let each = (0..self.shown.0)
            .map(|vx| {
                let r = self.rect(vx, 0);
                (((self.origin.0 + vx) * self.k) as u32, r.x, r.width)
            })
            .collect();
        Columns { each, under: self.rect(0, self.shown.1.saturating_sub(1)).bottom() }
    }

    /// Where the four values go in each cell, when `Q` is on and the smallest cell holds them.
    #[must_use]
    pub fn four_slots(&self, app: &App) -> Option<four::Slots> {
        let (w, h) = self.smallest_cell();
        (app.view.four_values && self.k == 1).then(|| four::Slots::of(w, h)).flatten()
    }

    /// The smallest drawn cell's width and height (cells of a stretched maze differ by one).
    #[must_use]
    pub fn smallest_cell(&self) -> (u16, u16) {
        (self.pitch.0.floor() as u16, self.pitch.1.floor() as u16)
    }

    /// The screen rectangle of a drawn cell (`vx`, `vy` from the top-left drawn cell).
    #[must_use]
    pub fn rect(&self, vx: usize, vy: usize) -> Rect {
        let edge = |k: usize, pitch: f64, from: u16| from + (k as f64 * pitch).floor() as u16;
        let (x0, x1) = (edge(vx, self.pitch.0, self.at.0), edge(vx + 1, self.pitch.0, self.at.0));
        let (y0, y1) = (edge(vy, self.pitch.1, self.at.1), edge(vy + 1, self.pitch.1, self.at.1));
        Rect::new(x0, y0, x1 - x0, y1 - y0)
    }

    /// The maze cell drawn at screen position (`col`, `row`), if any.
    #[must_use]
    pub fn cell_at(&self, maze: &Maze, col: u16, row: u16) -> Option<Pos> {
        let (x, y) = (col.checked_sub(self.at.0)?, row.checked_sub(self.at.1)?);
        let (vx, vy) = ((f64::from(x) / self.pitch.0) as usize, (f64::from(y) / self.pitch.1) as usize);
        if vx >= self.shown.0 || vy >= self.shown.1 {
            return None;
        }
        let p = Pos::new(((self.origin.0 + vx) * self.k) as u32, ((self.origin.1 + vy) * self.k) as u32);
        maze.contains(p).then_some(p)
    }
}

/// The top-left cell shown when the maze is larger than `cols` × `rows` cells: the robot (while
/// the view follows it) or the cursor stays in view, centred when it can be.
#[must_use]
pub fn origin(app: &App, snap: Option<&Snapshot>, cols: usize, rows: usize) -> (usize, usize) {
    let centre = match snap {
        Some(s) if app.view.follow => s.scene.robot,
        _ => app.view.cursor,
    };
    window(centre, &app.maze, cols, rows)
}

/// The top-left cell of a `cols` × `rows` window on `maze` that keeps `centre` in view, centred
/// when it can be.
#[must_use]
pub fn window(centre: Pos, maze: &Maze, cols: usize, rows: usize) -> (usize, usize) {
    let fit = |pos: u32, size: usize, view: usize| {
        if size <= view { 0 } else { (pos as usize).saturating_sub(view / 2).min(size - view) }
    };
    (fit(centre.x, maze.width(), cols), fit(centre.y, maze.height(), rows))
}

/// Maze cells per drawn cell (on each side) to fit the whole maze into `cols` × `rows`; 1 when
/// it fits.
#[must_use]
pub fn zoom_for(maze: &Maze, cols: usize, rows: usize) -> usize {
    if cols == 0 || rows == 0 {
        return 1;
    }
    maze.width().div_ceil(cols).max(maze.height().div_ceil(rows)).max(1)
}

/// Draws the maze into `area`, with the robot, values and moving parts of `snap` (the app's
/// own, or one side of the side-by-side view).
pub fn render(app: &App, snap: Option<&Snapshot>, area: Rect, buf: &mut Buffer) {
    render_in(app, snap, geometry(app, snap, area), buf);
}

/// Draws the maze in a given geometry; returns the heatmap it was drawn in (over its cells, or
/// over its blocks when zoomed out), for the legend to show the same scale without looking at
/// every cell again.
pub fn render_in(app: &App, snap: Option<&Snapshot>, g: Geometry, buf: &mut Buffer) -> Option<super::heat::Heat> {
    draw_wind(&app.maze, app.looks, g.columns(), buf);
    if g.k > 1 {
        return zoomed::render(app, snap, &g, buf);
    }
    let heat = snap.and_then(|s| super::heat::Heat::of(app.view.heat, &app.maze, s));
    let mut overlay = cell::Overlay::of(app, snap, heat);
    overlay.four = g.four_slots(app);
    for vy in 0..g.shown.1 {
        for vx in 0..g.shown.0 {
            let p = Pos::new((g.origin.0 + vx) as u32, (g.origin.1 + vy) as u32);
            cell::draw(app, snap, &overlay, p, g.rect(vx, vy), buf);
        }
    }
    overlay.heat
}
