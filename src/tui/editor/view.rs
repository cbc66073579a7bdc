//! The editor's screen, drawn from its state alone: the maze with the moving parts' routes,
//! a panel of what is selected, the status line of checks, prompts and the help.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use crate::maze::format::segment;
use crate::maze::{Motion, Mover, Pos};

use super::{Editor, Prompt};
use crate::tui::app::Looks;
use crate::tui::keymap::{Action, KeyMode, Keymap};
use crate::tui::view::keys;
use crate::tui::view::maze::{glyphs, window};

/// Where the editor's screen puts things.
pub struct EditorAreas {
    /// The title line.
    pub top: Rect,
    /// The maze's box, borders included.
    pub maze: Rect,
    /// The panel on the right.
    pub side: Rect,
    /// The status line of checks.
    pub status: Rect,
    /// The key bar (or a message).
    pub bar: Rect,
}

/// The layout of `area`: the maze's box takes what the panel leaves, its grid scaled in it.
#[must_use]
pub fn areas(ed: &Editor, area: Rect) -> EditorAreas {
    let [top, body, status, bar] =
        Layout::vertical([Constraint::Length(1), Constraint::Min(0), Constraint::Length(1), Constraint::Length(1)])
            .areas(area);
    // the box round the grid scaled in what the panel leaves (at least as wide as its title
    // needs); the panel takes the rest
    let left = Rect { width: body.width.saturating_sub(36).max(24.min(body.width)), ..body };
    let grid = Grid::of(ed, Block::bordered().inner(left));
    let w = (grid.rect.width + 2).max(24).min(left.width);
    let [maze, side] = Layout::horizontal([Constraint::Length(w), Constraint::Min(0)]).areas(body);
    let maze = Rect { height: (grid.rect.height + 2).min(body.height), ..maze };
    EditorAreas { top, maze, side, status, bar }
}

/// Where the editor's grid goes: cells of `2s` × `s` characters as on the live screen (the
/// largest `s` the box holds, 1 when the maze is bigger and scrolls), centred in the box.
#[derive(Debug, Clone, Copy)]
struct Grid {
    /// The characters the shown cells take.
    rect: Rect,
    /// A cell's width and height.
    cell: (u16, u16),
    /// The top-left maze cell shown.
    origin: (usize, usize),
}

impl Grid {
    fn of(ed: &Editor, inner: Rect) -> Self {
        let (w, h) = (ed.maze.width(), ed.maze.height());
        let s = crate::tui::view::maze::fit(w, h, inner.width, inner.height).max(1);
        let cell = (2 * s, s);
        let (cols, rows) = (usize::from(inner.width / cell.0), usize::from(inner.height / cell.1));
        let origin = window(ed.cursor, &ed.maze, cols, rows);
        let shown = (cols.min(w) as u16, rows.min(h) as u16);
        let (gw, gh) = (shown.0 * cell.0, shown.1 * cell.1);
        let rect = Rect::new(inner.x + (inner.width - gw) / 2, inner.y + (inner.height - gh) / 2, gw, gh);
        Self { rect, cell, origin }
    }

    /// The shown columns and the row under them, for the wind's marks.
    fn columns(&self, maze: &crate::maze::Maze) -> crate::tui::view::maze::Columns {
        let shown = usize::from(self.rect.width / self.cell.0).min(maze.width() - self.origin.0);
        let each = (0..shown)
            .map(|vx| ((self.origin.0 + vx) as u32, self.rect.x + vx as u16 * self.cell.0, self.cell.0))
            .collect();
        crate::tui::view::maze::Columns { each, under: self.rect.bottom() }
    }

    /// The maze cell at screen position (`col`, `row`), if one is drawn there.
    fn cell_at(&self, maze: &crate::maze::Maze, col: u16, row: u16) -> Option<Pos> {
        if !self.rect.contains(ratatui::layout::Position::new(col, row)) {
            return None;
        }
        let (vx, vy) = (usize::from((col - self.rect.x) / self.cell.0), usize::from((row - self.rect.y) / self.cell.1));
        let p = Pos::new((self.origin.0 + vx) as u32, (self.origin.1 + vy) as u32);
        maze.contains(p).then_some(p)
    }
}

/// The maze cell under screen position (`col`, `row`), on a screen of `screen`.
#[must_use]
pub fn cell_at(ed: &Editor, screen: Rect, col: u16, row: u16) -> Option<Pos> {
    if screen.width < crate::tui::view::MIN_WIDTH || screen.height < crate::tui::view::MIN_HEIGHT {
        return None;
    }
    let grid = Grid::of(ed, Block::bordered().inner(areas(ed, screen).maze));
    grid.cell_at(&ed.maze, col, row)
}

/// The cells a mover goes through, waypoint to waypoint (patrol and loop).
fn route(m: &Mover) -> Vec<Pos> {
    let mut cells = Vec::new();
    if m.follows_path() {
        for pair in m.path.windows(2) {
            cells.extend(segment(pair[0], pair[1]));
        }
        if m.motion == Motion::Loop && m.path.len() > 1 {
            cells.extend(segment(m.path[m.path.len() - 1], m.path[0]));
        }
    }
    cells
}

/// Draws the editor.
pub fn render(ed: &Editor, keymap: &Keymap, looks: Looks, area: Rect, buf: &mut Buffer) {
    let a = areas(ed, area);
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let editor_keys = keymap.of(KeyMode::Editor);
    let file = ed.path.as_ref().map_or_else(
        || format!("(no file yet: {} saves as)", editor_keys.main_keys(Action::SaveAs)),
        |p| p.display().to_string(),
    );
    let modified = if ed.dirty() { " · modified" } else { "" };
    Line::from(vec![
        Span::styled(" qmaze editor ", bold),
        Span::raw(format!("· {file} · {} x {}{modified}", ed.maze.width(), ed.maze.height())),
    ])
    .render(a.top, buf);
    let block = Block::bordered().title(Span::styled(format!(" {} ", ed.maze.name), bold));
    let grid = Grid::of(ed, block.inner(a.maze));
    block.render(a.maze, buf);
    draw_grid(ed, looks, grid, buf);
    crate::tui::view::maze::draw_wind(&ed.maze, looks, grid.columns(&ed.maze), buf);
    side(ed, editor_keys, looks, a.side, buf);
    status(ed, looks, a.status, buf);
    match &ed.message {
        Some(m) => Line::styled(format!(" {m}"), bold).render(a.bar, buf),
        None => keys::bar(keymap.of(KeyMode::Editor), &[], looks.ascii, a.bar.width).render(a.bar, buf),
    }
    if let Some(p) = &ed.prompt {
        prompt(p, ed.fresh_input, keymap, area, buf);
    }
    if ed.help {
        let mouse = [("mouse", "left: walls, right: erase")];
        keys::help(keymap.of(KeyMode::Editor), "editor keys", &mouse, looks.ascii, area, buf);
    }
}

/// The routes drawn on the grid: every mover's, and the selected one's (drawn brighter).
struct Routes {
    all: std::collections::HashSet<Pos>,
    picked: std::collections::HashSet<Pos>,
}

impl Routes {
    fn of(ed: &Editor) -> Self {
        let m = &ed.maze;
        let all = m.obstacles.iter().chain(std::iter::once(&m.target)).flat_map(route).collect();
        let picked = ed.selected_mover().map(route).unwrap_or_default().into_iter().collect();
        Self { all, picked }
    }
}

fn draw_grid(ed: &Editor, looks: Looks, grid: Grid, buf: &mut Buffer) {
    let (ox, oy) = grid.origin;
    let (cw, ch) = grid.cell;
    let (cols, rows) = (usize::from(grid.rect.width / cw), usize::from(grid.rect.height / ch));
    let m = &ed.maze;
    let routes = Routes::of(ed);
    for vy in 0..rows.min(m.height() - oy) {
        for vx in 0..cols.min(m.width() - ox) {
            let p = Pos::new((ox + vx) as u32, (oy + vy) as u32);
            let cell = Rect::new(grid.rect.x + vx as u16 * cw, grid.rect.y + vy as u16 * ch, cw, ch);
            let (text, style) = cell_look(ed, looks, &routes, p);
            let wall = m.is_wall(p) && text == glyphs(looks.ascii).wall.repeat(2);
            paint_cell(buf, cell, wall, &text, style);
        }
    }
}

/// What the editor draws in cell `p`: the ground (wall, kind, route), then what stands on it
/// (a waypoint's number, an obstacle, the start, the target), then the marks over it (the
/// selected mover's area, the rectangle being marked, the cursor).
fn cell_look(ed: &Editor, looks: Looks, routes: &Routes, p: Pos) -> (String, Style) {
    let g = glyphs(looks.ascii);
    // the live screen's palette: near-black walls on the floor's grey, obstacles, hazards and
    // exits filled with their colours, the target white, each glyph in its best ink
    let rgb = |(r, gr, b): (u8, u8, u8)| Color::Rgb(r, gr, b);
    let color = |c: Color| if looks.color { Style::default().fg(c) } else { Style::default() };
    let filled = |bg: (u8, u8, u8)| {
        let style =
            if looks.color { Style::default().bg(rgb(bg)).fg(rgb(crate::palette::ink(bg))) } else { Style::default() };
        style.add_modifier(Modifier::BOLD)
    };
    let floor = |fg: Option<Color>| match (looks.color, fg) {
        (true, Some(fg)) => Style::default().bg(rgb(crate::palette::UNVISITED)).fg(fg),
        (true, None) => filled(crate::palette::UNVISITED).remove_modifier(Modifier::BOLD),
        (false, _) => Style::default(),
    };
    let m = &ed.maze;
    let selected = ed.selected_mover();
    let kind = m.kind(p);
    let (mut text, mut style) = if m.is_wall(p) {
        (g.wall.repeat(2), color(rgb(crate::palette::WALL)))
    } else if kind != crate::maze::CellKind::Plain {
        let (glyph, bg) = if kind == crate::maze::CellKind::Exit {
            (g.exit, crate::palette::EXIT)
        } else {
            (g.hazard, crate::palette::HAZARD)
        };
        (format!("{glyph:<2}"), filled(bg))
    } else if routes.picked.contains(&p) {
        (format!("{:<2}", g.trail), floor(Some(Color::LightYellow)).add_modifier(Modifier::BOLD))
    } else if routes.all.contains(&p) {
        (format!("{:<2}", g.trail), floor(None))
    } else {
        (String::from("  "), floor(None))
    };
    // waypoints counted from 1, the start (the obstacle's own cell) being the first
    if let Some(i) = selected.and_then(|s| s.path.iter().skip(1).rposition(|&w| w == p)) {
        (text, style) = (format!("{:<2}", (i + 2) % 100), floor(Some(Color::LightYellow)).add_modifier(Modifier::BOLD));
    }
    if let Some(i) = m.obstacles.iter().rposition(|o| o.start() == p) {
        (text, style) = (format!("{:<2}", g.obstacle), filled(crate::palette::OBSTACLE));
        if ed.selected == Some(i) {
            style = style.add_modifier(Modifier::UNDERLINED);
        }
    }
    if p == m.start {
        (text, style) = (format!("{:<2}", g.start), floor(None).add_modifier(Modifier::BOLD));
    }
    if p == m.target.start() {
        (text, style) = (format!("{:<2}", g.target), filled(crate::palette::TARGET));
        if ed.selected == Some(m.obstacles.len()) {
            style = style.add_modifier(Modifier::UNDERLINED);
        }
    }
    if selected.and_then(|s| s.area).is_some_and(|a| a.contains(p)) && looks.color {
        style = style.bg(Color::Indexed(236));
    }
    if ed.anchor.is_some_and(|a| crate::maze::Area::spanning(a, ed.cursor).contains(p)) {
        style = style.bg(if looks.color { Color::Blue } else { Color::Reset }).add_modifier(Modifier::DIM);
    }
    if p == ed.cursor {
        // on a wall, reversed, the block would read as a hole: brackets instead
        if m.is_wall(p) {
            (text, style) = (String::from("[]"), Style::default().add_modifier(Modifier::BOLD));
        }
        style = style.add_modifier(Modifier::REVERSED);
    }
    (text, style)
}

/// Fills `cell` in `style`: with the wall glyph when `wall`, else blank with the two-character
/// `label` at its centre.
fn paint_cell(buf: &mut Buffer, cell: Rect, wall: bool, label: &str, style: Style) {
    let fill = if wall { label.chars().next().map_or_else(String::new, |c| c.to_string()) } else { String::from(" ") };
    for y in cell.top()..cell.bottom() {
        buf.set_string(cell.x, y, fill.repeat(usize::from(cell.width)), style);
    }
    if !wall {
        buf.set_string(cell.x + (cell.width - 2) / 2, cell.y + (cell.height - 1) / 2, label, style);
    }
}

fn mover_line(what: &str, m: &Mover) -> String {
    let period = if m.period == 1 { String::from("every tick") } else { format!("every {} ticks", m.period) };
    format!("{what}: {}, {period}", m.motion.name())
}

fn side(ed: &Editor, keys: &crate::tui::keymap::ModeKeys, looks: Looks, area: Rect, buf: &mut Buffer) {
    let m = &ed.maze;
    let mut lines = vec![
        Line::raw(format!("start  {}   target {}", m.start, m.target.start())),
        Line::raw(format!("walls  {}   moving obstacles {}", m.wall_count(), m.obstacles.len())),
        Line::raw(format!("undo   {} levels (of {})", ed.can_undo(), ed.undo_levels())),
    ];
    if m.windy() {
        let pushes: Vec<String> = m.wind.iter().map(u32::to_string).collect();
        let noise = if m.wind_noise { ", ± 1 at random" } else { "" };
        lines.push(Line::raw(format!("wind   {} up{noise}", pushes.join(" "))));
    }
    lines.push(Line::raw(""));
    if let (Some(i), Some(s)) = (ed.selected, ed.selected_mover()) {
        let what = if i == m.obstacles.len() { String::from("target") } else { format!("obstacle {}", i + 1) };
        lines.push(Line::styled(mover_line(&what, s), Style::default().add_modifier(Modifier::BOLD)));
        let path: Vec<String> = s.path.iter().map(ToString::to_string).collect();
        lines.push(Line::raw(format!("waypoints {}", path.join(" "))));
        if let Some(a) = s.area {
            lines.push(Line::raw(format!("area {} to {}", a.min, a.max)));
        }
        // two lines, so no hint is wrapped inside itself
        lines.push(Line::raw("+ waypoint  - drop last  m motion"));
        lines.push(Line::raw("< > period  b area  x delete"));
    } else {
        lines.push(Line::raw("nothing selected: Tab selects a mover"));
        for (i, o) in m.obstacles.iter().enumerate() {
            lines.push(Line::raw(mover_line(&format!("obstacle {}", i + 1), o)));
        }
        if m.target.motion != Motion::Static {
            lines.push(Line::raw(mover_line("target", &m.target)));
        }
    }
    lines.push(Line::raw(""));
    let g = glyphs(looks.ascii);
    lines.push(Line::raw(format!("{} start  {} target  {} moving obstacle", g.start, g.target, g.obstacle)));
    lines.push(Line::raw(format!("{} route  2-9 waypoints after the start", g.trail)));
    if ed.comments {
        lines.push(Line::raw("this file has comments: saving drops them (asks first)"));
    }
    if ed.anchor.is_some() {
        lines.push(Line::raw(""));
        let hint = keys::hint(
            keys,
            &[(Action::FillWalls, "fills walls"), (Action::FillFree, "free cells"), (Action::Cancel, "cancels")],
        );
        lines.push(Line::raw(format!("rectangle: {hint}")));
    }
    Paragraph::new(lines).wrap(Wrap { trim: false }).block(Block::bordered().title(" maze ")).render(area, buf);
}

fn status(ed: &Editor, looks: Looks, area: Rect, buf: &mut Buffer) {
    let c = &ed.check;
    let (text, colour) = if let Some(p) = &c.problem {
        (format!(" ✗ {p}"), Color::LightRed)
    } else {
        let length = c.shortest.map_or_else(String::new, |n| format!(" in {}", crate::live::count(n as u64, "move")));
        let target = if c.target == Motion::Static { String::new() } else { format!(" · target {}", c.target.name()) };
        (
            format!(
                " ✓ start, target · reachable{length} · {} · {} moving{target}",
                crate::live::count(c.walls as u64, "obstacle"),
                c.moving
            ),
            Color::LightGreen,
        )
    };
    let text = if looks.ascii { text.replace('✓', "ok").replace('✗', "!!") } else { text };
    let style = if looks.color { Style::default().fg(colour) } else { Style::default() };
    Line::styled(text, style.add_modifier(Modifier::BOLD)).render(area, buf);
}

fn prompt(p: &Prompt, fresh: bool, keymap: &Keymap, area: Rect, buf: &mut Buffer) {
    let (title, lines) = prompt_text(p, fresh, keymap);
    let w = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0) as u16 + 4;
    let r = crate::tui::view::popup(area, w.max(30), lines.len() as u16 + 2);
    Clear.render(r, buf);
    let text: Vec<Line> = lines.into_iter().map(Line::raw).collect();
    Paragraph::new(text).block(Block::bordered().title(format!(" {title} "))).render(r, buf);
}

/// A question's title and lines, its keys named from the keys in force.
fn prompt_text(p: &Prompt, fresh: bool, keymap: &Keymap) -> (&'static str, Vec<String>) {
    let line = keymap.of(KeyMode::Prompt);
    let ask = keymap.of(KeyMode::Confirm);
    let line_hint = |does: &str| keys::hint(line, &[(Action::Submit, does), (Action::Cancel, "cancels")]);
    match p {
        Prompt::Size(t) => ("resize", vec![format!("size (width x height): {t}▏"), line_hint("resizes")]),
        Prompt::SaveAs(t) => {
            let note = if fresh { "   (typing replaces it)" } else { "" };
            ("save as", vec![format!("file: {t}▏{note}"), line_hint("saves")])
        }
        Prompt::Random(t) => ("random obstacles", vec![format!("density % and seed: {t}▏"), line_hint("generates")]),
        Prompt::Generate => {
            ("generate", keymap.of(KeyMode::Generate).help_lines().map(|(k, h)| format!("{k:<4} {h}")).collect())
        }
        Prompt::Unsaved => (
            "unsaved changes",
            vec![keys::hint(
                ask,
                &[(Action::Save, "saves"), (Action::Discard, "discards them"), (Action::Cancel, "stays")],
            )],
        ),
        Prompt::DropComments(path) => (
            "comments",
            vec![
                format!("{} has comments that saving will drop.", path.display()),
                keys::hint(ask, &[(Action::Yes, "saves anyway"), (Action::No, "cancels")]),
                format!("({} saves as another file)", keymap.of(KeyMode::Editor).main_keys(Action::SaveAs)),
            ],
        ),
        Prompt::ChangedOnDisk(path) => (
            "changed on disk",
            vec![
                format!("{} changed on disk since it was read.", path.display()),
                keys::hint(ask, &[(Action::Yes, "overwrites those changes"), (Action::No, "cancels")]),
                format!("({} saves as another file)", keymap.of(KeyMode::Editor).main_keys(Action::SaveAs)),
            ],
        ),
        Prompt::Overwrite(path) => (
            "file exists",
            vec![
                format!("{} exists.", path.display()),
                keys::hint(ask, &[(Action::Yes, "overwrites"), (Action::No, "cancels")]),
            ],
        ),
        Prompt::KeepQ => (
            "train",
            vec![
                String::from("Same shape as the maze being learned."),
                keys::hint(
                    ask,
                    &[(Action::Yes, "keeps its Q-table"), (Action::No, "starts fresh"), (Action::Cancel, "stays")],
                ),
            ],
        ),
    }
}
