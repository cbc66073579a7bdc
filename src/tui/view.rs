//! The screen, drawn from the app's state alone.

pub mod ascii;
pub mod charts;
pub mod compare;
pub mod heat;
pub mod keys;
pub mod maze;
pub mod panels;
pub mod present;
pub mod rivals;
pub mod step;
pub mod titles;

use ratatui::buffer::Buffer;
use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget, Wrap};

use super::app::App;
use super::keymap::{Action, KeyMode};
use super::mode::Mode;
use crate::live::trainer::Shown;

/// The smallest full layout.
pub const MIN_WIDTH: u16 = 80;
/// The smallest full layout.
pub const MIN_HEIGHT: u16 = 24;

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        draw(self, area, buf);
        if self.looks.ascii {
            ascii::asciify(buf, area);
        }
    }
}

fn title(text: &str) -> Block<'_> {
    Block::default()
        .borders(Borders::ALL)
        .title(Span::styled(format!(" {text} "), Style::default().add_modifier(Modifier::BOLD)))
}

/// Where the full layout puts things (the mouse's hit-test reads the same).
pub struct ScreenAreas {
    /// The header line.
    pub top: Rect,
    /// The key bar.
    pub bar: Rect,
    /// The maze's box, borders included.
    pub maze: Rect,
    /// The legend under it.
    pub legend: Rect,
    /// The panels.
    pub right: Rect,
}

/// The full layout of `area` (at least [`MIN_WIDTH`] × [`MIN_HEIGHT`]).
#[must_use]
pub fn areas(app: &App, area: Rect) -> ScreenAreas {
    let [top, body, bar] =
        Layout::vertical([Constraint::Length(1), Constraint::Min(0), Constraint::Length(1)]).areas(area);
    // the maze as large as fits beside panels 40 columns wide and above its 4-line legend, in
    // cells of 2s x s; a maze too big even at 2 x 1 takes all of that room and scrolls
    let room = (body.width.saturating_sub(40 + 2), body.height.saturating_sub(4 + 2));
    let (mw, mh) = (app.maze.width(), app.maze.height());
    let s = maze::fit(mw, mh, room.0, room.1);
    let (maze_w, maze_h) =
        if s == 0 { (room.0 + 2, (mh as u16).min(room.1) + 2) } else { (mw as u16 * 2 * s + 2, mh as u16 * s + 2) };
    // (a screen under the minimum is never drawn this way, but the keys ask for cell sizes
    // at any size: no panic there)
    // (at least as wide as the legend's lines under it, `S start  ◆ greedy path  · trail`, so
    // that a narrow maze's legend is never cut inside a word)
    let maze_w = maze_w.clamp(LEGEND_WIDTH, body.width.saturating_sub(40).max(LEGEND_WIDTH));
    let [left, right] = Layout::horizontal([Constraint::Length(maze_w), Constraint::Min(40)]).areas(body);
    let maze_h = maze_h.min(left.height.saturating_sub(4));
    let [maze, legend, _] =
        Layout::vertical([Constraint::Length(maze_h), Constraint::Length(4), Constraint::Min(0)]).areas(left);
    ScreenAreas { top, bar, maze, legend, right }
}

/// The narrowest the maze's column is: its legend's widest line of three entries.
const LEGEND_WIDTH: u16 = 33;

/// Draws the whole screen.
pub fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        let msg = format!(
            "terminal too small: qmaze needs {MIN_WIDTH} x {MIN_HEIGHT}, this is {} x {}",
            area.width, area.height
        );
        let y = area.y + area.height / 2;
        Paragraph::new(msg)
            .alignment(Alignment::Center)
            .wrap(Wrap { trim: true })
            .render(Rect { y, height: area.height - area.height / 2, ..area }, buf);
        return;
    }
    if let (Mode::Editor, Some(ed)) = (&app.mode, &app.editor) {
        super::editor::view::render(ed, &app.keymap, app.looks, area, buf);
        return;
    }
    let extra = titles::message_extra_rows(app, area.width);
    if extra == 0 {
        screen(app, area, buf);
    } else {
        // the screen one row lower, its key bar dropped: the header's row and the one above it
        // are the message's, and nothing rescales (the message covers no border)
        let mut drawn = Buffer::empty(area);
        screen(app, area, &mut drawn);
        for y in area.y..area.bottom().saturating_sub(extra) {
            for x in area.x..area.right() {
                if let (Some(from), Some(to)) = (drawn.cell((x, y)), buf.cell_mut((x, y + extra))) {
                    to.clone_from(from);
                }
            }
        }
    }
    titles::long_message(app, Rect { height: extra + 1, ..area }, buf);
    if app.help {
        let mode = app.key_mode();
        keys::help(app.keymap.of(mode), &format!("{} keys", mode.name()), &[], app.looks.ascii, area, buf);
    }
}

/// The screen of the mode, the header's row at its top.
fn screen(app: &App, area: Rect, buf: &mut Buffer) {
    match &app.mode {
        Mode::Confirm(q) if q.over.is_some() => {
            if let Some(c) = &q.over {
                side_by_side(app, c, area, buf);
            }
            confirm_popup(app, q, area, buf);
        }
        Mode::Compare(c) => {
            side_by_side(app, c, area, buf);
            if app.message.is_some() {
                // over the view's own top line: cleared first, so nothing of it shows through
                let top = Rect { height: 1, ..area };
                Clear.render(top, buf);
                titles::header(app, top, buf);
            }
        }
        _ => live_screen(app, area, buf),
    }
}

/// The question before a run is thrown away, over the screen it was asked on.
fn confirm_popup(app: &App, c: &crate::tui::app::Confirm, area: Rect, buf: &mut Buffer) {
    let hint =
        keys::hint(app.keymap.of(KeyMode::Confirm), &[(Action::Yes, "goes ahead"), (Action::No, "keeps the run")]);
    let question = ascii::spell_if(app.looks.ascii, &c.question);
    let w = (question.chars().count().max(hint.chars().count()) as u16 + 4).min(area.width.saturating_sub(4));
    let text = vec![Line::raw(question), Line::raw(""), Line::raw(hint)];
    let r = popup(area, w.max(30), 6);
    Clear.render(r, buf);
    Paragraph::new(text).wrap(Wrap { trim: true }).block(title("Start afresh?")).render(r, buf);
}

/// A popup of `w` × `h` (at most the area) centred in `area`.
#[must_use]
pub fn popup(area: Rect, w: u16, h: u16) -> Rect {
    area.centered(Constraint::Length(w.min(area.width)), Constraint::Length(h.min(area.height)))
}

/// Side by side: two learners, or the learned policy beside a planner (the live screen until the
/// pair's first snapshot comes).
fn side_by_side(app: &App, c: &crate::live::pair::Compare, area: Rect, buf: &mut Buffer) {
    match (c.rival, c.snap.as_deref()) {
        (Some(_), Some(s)) => rivals::render(app, &s.sides[0], &s.sides[1], area, buf),
        (Some(_), None) => live_screen(app, area, buf),
        (None, _) => compare::render(app, c, area, buf),
    }
}

/// The live screen (and the replay), with the picker, the replay's question or the sweep view
/// over it.
fn live_screen(app: &App, area: Rect, buf: &mut Buffer) {
    if app.view.present {
        present::render(app, area, buf);
    } else {
        panelled(app, area, buf);
    }
    overlays(app, area, buf);
}

/// Where the maze is drawn on a screen of `screen`: inside its box, or the whole middle in
/// presentation mode.
#[must_use]
pub fn maze_area(app: &App, screen: Rect) -> Rect {
    let r =
        if app.view.present { present::maze_area(screen) } else { Block::bordered().inner(areas(app, screen).maze) };
    // drawn a row lower under a two-row message
    let extra = titles::message_extra_rows(app, screen.width);
    Rect { y: r.y + extra, height: r.height.min(screen.bottom().saturating_sub(r.y + extra)), ..r }
}

/// The live screen with its panels.
fn panelled(app: &App, area: Rect, buf: &mut Buffer) {
    let ScreenAreas { top, bar, maze: maze_area, legend: legend_area, right, .. } = areas(app, area);
    titles::header(app, top, buf);
    let pairs = [
        (Action::AlphaDown, Action::AlphaUp, "α"),
        (Action::GammaDown, Action::GammaUp, "γ"),
        (Action::EpsilonDown, Action::EpsilonUp, "ε"),
    ];
    let bar_mode = match app.mode {
        Mode::Replay => KeyMode::Replay,
        Mode::Drive => KeyMode::Drive,
        _ => KeyMode::Live,
    };
    let pairs: &[_] = if bar_mode == KeyMode::Live { &pairs } else { &[] };
    keys::bar(app.keymap.of(bar_mode), pairs, app.looks.ascii, bar.width).render(bar, buf);
    let snap = app.snap.as_deref();
    let geo = maze::geometry(app, snap, Block::bordered().inner(maze_area));
    let k = geo.k;
    let name = titles::maze_title(app, snap, k, usize::from(maze_area.width.saturating_sub(4)));
    title(&ascii::spell_if(app.looks.ascii, &name)).render(maze_area, buf);
    let heat = maze::render_in(app, snap, geo, buf);
    legend(app, heat.as_ref(), k, legend_area, buf);
    let [params, progress, lesson, chart] = right_panels(app, right);
    panels::parameters(app, params, buf);
    panels::progress(app, progress, buf);
    if let Some((title, _)) = &app.run.lesson {
        lesson_panel(app, title, lesson, buf);
    }
    charts::chart_panel(app, chart, buf);
}

/// What opens over the live screen: the picker, the replay's question, the sweep view, a
/// question before a reset.
fn overlays(app: &App, area: Rect, buf: &mut Buffer) {
    match &app.mode {
        Mode::Picker(p) => picker(p, app.keymap.of(KeyMode::Picker), app.looks.ascii, area, buf),
        Mode::ReplayPrompt(input) => {
            let text = &input.text;
            let (first, last) = app.snap.as_ref().map_or((1, 0), |s| (s.replay_from, s.counts.episodes));
            let hint =
                keys::hint(app.keymap.of(KeyMode::Prompt), &[(Action::Submit, "replays"), (Action::Cancel, "cancels")]);
            let lines = vec![Line::raw(format!("episode: {text}▏")), Line::raw(format!("{first} to {last}; {hint}"))];
            let r = popup(area, 44, 4);
            Clear.render(r, buf);
            Paragraph::new(ascii::text(app.looks.ascii, lines)).block(title("Replay")).render(r, buf);
        }
        Mode::Sweep(v) => super::sweep_view::render(v, app.keymap.of(KeyMode::Sweep), app.looks, area, buf),
        Mode::Confirm(c) => confirm_popup(app, c, area, buf),
        _ => {}
    }
}

/// The maze cell under a screen position on the live screen, if any (the same layout as the
/// view draws).
#[must_use]
pub fn maze_cell_at(app: &App, screen: Rect, col: u16, row: u16) -> Option<crate::maze::Pos> {
    if screen.width < MIN_WIDTH || screen.height < MIN_HEIGHT {
        return None;
    }
    maze::geometry(app, app.snap.as_deref(), maze_area(app, screen)).cell_at(&app.maze, col, row)
}

/// The lines `text` takes wrapped at words in `width` columns (as the paragraph wraps it, near
/// enough to know whether it scrolls).
fn wrapped_lines(text: &str, width: u16) -> u16 {
    let width = usize::from(width.max(1));
    let mut lines = 0u16;
    for para in text.lines() {
        let mut used = 0usize;
        lines += 1;
        for word in para.split_whitespace() {
            let w = word.chars().count();
            if used > 0 && used + 1 + w > width {
                lines += 1;
                used = w;
            } else {
                used += w + usize::from(used > 0);
            }
        }
    }
    lines
}

/// The lesson's box: its title (bold) and the note shown, wrapped at words; a note longer than
/// the box scrolls with its key, and the frame says so, with where the notes stand and, after
/// the last, how to open the next lesson.
fn lesson_panel(app: &App, title_text: &str, area: Rect, buf: &mut Buffer) {
    let note = live_note(app);
    lesson_box(app, (title_text, &note), app.snap.as_deref(), KeyMode::Live, area, buf);
}

/// A lesson's box: its title, and its note (`title_text`, `note`) wrapped, `Tab` scrolling a note
/// longer than the box (the keys of `mode`), where the notes of `snap`'s lesson stand in the
/// frame's title. The live screen's, and side by side's.
pub fn lesson_box(
    app: &App,
    (title_text, note): (&str, &str),
    snap: Option<&crate::live::trainer::Snapshot>,
    mode: KeyMode,
    area: Rect,
    buf: &mut Buffer,
) {
    let note = ascii::spell_if(app.looks.ascii, note);
    let inner = Block::bordered().inner(area);
    let lines = wrapped_lines(&note, inner.width);
    let room = inner.height.saturating_sub(1);
    let last_top = lines.saturating_sub(room);
    let top = app.view.note_scroll % (last_top + 1);
    let key = app.keymap.of(mode).main_keys(Action::ScrollNote);
    let more = |counted: bool| match (last_top > 0, counted) {
        (false, _) => String::new(),
        (true, true) => format!(" · {key}: more {}/{}", top + room.min(lines), lines),
        (true, false) => format!(" · {key}: more"),
    };
    // the frame's title in the first form that fits (it was cut inside a word at 80 x 24)
    let notes = snap.and_then(|s| s.lesson.notes);
    let (notes, short) = (notes_line(app, notes), notes_short(notes));
    let forms = [
        format!("Lesson{notes}{}", more(true)),
        format!("Lesson{notes}{}", more(false)),
        format!("Lesson{short}{}", more(true)),
        format!("Lesson{short}{}", more(false)),
        format!("Lesson{short}"),
    ];
    let frame = panels::fitted(&forms, usize::from(area.width.saturating_sub(4)), app.looks.ascii);
    let text =
        vec![Line::styled(ascii::spell_if(app.looks.ascii, title_text), Style::default().add_modifier(Modifier::BOLD))];
    let body = Paragraph::new(note).wrap(Wrap { trim: true }).scroll((top, 0));
    Paragraph::new(text).block(title(&frame)).render(area, buf);
    body.render(Rect { y: inner.y + 1, height: room, ..inner }, buf);
}

/// The lesson's note now (empty if none), its keys named as the live screen binds them.
fn live_note(app: &App) -> String {
    let note = app.snap.as_ref().and_then(|s| s.lesson.note.as_deref()).unwrap_or_default();
    super::keymap::with_keys(note, app.keymap.of(KeyMode::Live))
}

/// ` · note 3 of 6 · next at 400`, after the last how to open the next lesson, or nothing
/// outside a lesson.
fn notes_line(app: &App, notes: Option<(usize, usize, Option<u64>)>) -> String {
    let key = app.keymap.of(KeyMode::Live).main_keys(Action::OpenPicker);
    match notes {
        Some((shown, total, Some(next))) => {
            format!(" · note {shown} of {total} · next at {}", crate::live::grouped(next))
        }
        Some((shown, total, None)) => format!(" · note {shown} of {total}, the last · {key}: next lesson"),
        None => String::new(),
    }
}

/// ` · 3/6`: where the notes stand, in few words (for a narrow box).
fn notes_short(notes: Option<(usize, usize, Option<u64>)>) -> String {
    notes.map_or_else(String::new, |(shown, total, _)| format!(" · {shown}/{total}"))
}

/// The rows of the lesson's box in a right column of `height` rows: its title and five lines
/// of the note on a tall screen (up to seven as the note needs); three on a short one, where
/// it gives its room to a step or tick panel while one is shown (the whole update first).
fn lesson_rows(app: &App, width: u16, height: u16) -> u16 {
    if app.snap.is_none() || app.run.lesson.is_none() {
        return u16::from(app.run.lesson.is_some()) * 3;
    }
    let lines = wrapped_lines(&live_note(app), width.saturating_sub(2));
    if height >= 30 {
        (lines + 3).clamp(8, 10)
    } else if charts::panel_height(app, width, height).is_some() {
        0
    } else {
        6
    }
}

fn picker(p: &super::app::Picker, keys: &super::keymap::ModeKeys, ascii: bool, area: Rect, buf: &mut Buffer) {
    // each maze with its description, each lesson with its title, as wide as the screen allows
    let label_w = p.items.iter().map(|i| i.label.chars().count()).max().unwrap_or(0).min(34);
    let want = p.items.iter().map(|i| label_w + i.about.chars().count() + 5).max().unwrap_or(50);
    let w = (want as u16).clamp(50, area.width.saturating_sub(4).max(50));
    let h = (p.items.len() as u16 + 2).min(area.height.saturating_sub(2)).max(3);
    let r = popup(area, w, h);
    let rows = usize::from(r.height.saturating_sub(2));
    let room = usize::from(r.width.saturating_sub(2));
    let first = p.selected.saturating_sub(rows.saturating_sub(1));
    let lines: Vec<Line> = p
        .items
        .iter()
        .enumerate()
        .skip(first)
        .take(rows)
        .map(|(i, item)| {
            let style =
                if i == p.selected { Style::default().add_modifier(Modifier::REVERSED) } else { Style::default() };
            // cut after a whole word where they must be (lesson titles, descriptions)
            let label = panels::fitted(std::slice::from_ref(&item.label), label_w, ascii);
            let about = panels::fitted(std::slice::from_ref(&item.about), room.saturating_sub(label_w + 3), ascii);
            let (label, about) = (ascii::spell_if(ascii, &label), ascii::spell_if(ascii, &about));
            let line: String = format!(" {label:<label_w$}  {about}").chars().take(room).collect();
            Line::styled(format!("{line:<room$}"), style)
        })
        .collect();
    Clear.render(r, buf);
    let moves = format!("{}{} move", keys.main_keys(Action::CursorUp), keys.main_keys(Action::CursorDown));
    let hint = keys::hint(keys, &[(Action::Choose, "opens"), (Action::Close, "closes")]);
    let heading =
        panels::title_fitted(&[format!("Open a maze or a lesson ({moves}, {hint})")], usize::from(r.width), ascii);
    Paragraph::new(lines).block(title(&heading)).render(r, buf);
}

/// The maze's glyphs, the shading of its squares when zoomed out `k` × `k`, and the heatmap's
/// scale.
fn legend(app: &App, heat: Option<&heat::Heat>, k: usize, area: Rect, buf: &mut Buffer) {
    // a planner drives: the path drawn is its plan
    let planned = app.snap.as_ref().and_then(|s| s.operation.as_ref()).is_some_and(|o| o.driver.plans());
    let mut entries = maze::legend(app.looks.ascii, &app.maze, planned);
    if k > 1 {
        entries.push(maze::zoomed_legend(app.looks.ascii));
    }
    let mut lines: Vec<Line> = entries
        .chunks(3)
        .map(|chunk| {
            let spans: Vec<Span> = chunk
                .iter()
                .flat_map(|(glyph, what)| {
                    [
                        Span::styled(*glyph, Style::default().add_modifier(Modifier::BOLD)),
                        Span::raw(format!(" {what}  ")),
                    ]
                })
                .collect();
            Line::from(spans)
        })
        .collect();
    lines.extend(heat_legend(app, heat, area.width));
    Paragraph::new(ascii::text(app.looks.ascii, lines)).render(area, buf);
}

/// The heatmap's line of the legend: its scale, and a colour bar (or shading) with the values
/// at its ends; grey for cells not reached yet, on a line of its own when `width` has no room
/// for it beside the bar.
fn heat_legend(app: &App, heat: Option<&heat::Heat>, width: u16) -> Vec<Line<'static>> {
    let key = app.keymap.of(KeyMode::Live).main_keys(Action::ToggleHeatmap);
    let Some(h) = heat else {
        return vec![Line::from(if app.view.heat == heat::Scale::Off {
            format!("heatmap off ({key} cycles the scales)")
        } else {
            format!("heatmap {}: no values yet", app.view.heat.name())
        })];
    };
    let (lo, hi) = h.range;
    let one = |v: f64| crate::live::step::fixed(v, 1);
    // the scale's name, its first word where the whole line would lose its top value
    let name = app.view.heat.name();
    let whole = name.chars().count() + one(lo).chars().count() + one(hi).chars().count() + 13;
    let name = if whole > usize::from(width) { name.split(' ').next().unwrap_or(name) } else { name };
    let mut spans = vec![Span::raw(format!("{name} {} ", one(lo)))];
    for k in 0..10 {
        let t = f64::from(k) / 9.0;
        if app.looks.color {
            let (r, g, b) = h.colour_at(t);
            spans.push(Span::styled(" ", Style::default().bg(Color::Rgb(r, g, b))));
        } else {
            spans.push(Span::raw(h.shade(lo + t * (hi - lo), true, app.looks.ascii)));
        }
    }
    spans.push(Span::raw(format!(" {}", one(hi))));
    if !app.looks.color {
        return vec![Line::from(spans)];
    }
    let (r, g, b) = crate::palette::UNVISITED;
    let unvisited = [Span::styled(" ", Style::default().bg(Color::Rgb(r, g, b))), Span::raw(" not reached")];
    let bar = Line::from(spans.clone()).width();
    if bar + 2 + 12 <= usize::from(width) {
        spans.push(Span::raw("  "));
        spans.extend(unvisited);
        vec![Line::from(spans)]
    } else {
        vec![Line::from(spans), Line::from(unvisited.to_vec())]
    }
}

/// The right side's panels: parameters, progress, and the step panel with the charts. A short
/// screen that shows a step (or a tick) gives it Progress's last lines: the update whole, with
/// its result, is what the class reads then.
fn right_panels(app: &App, right: Rect) -> [Rect; 4] {
    // a tall screen has room for the line against Q* below the six of progress; a short one
    // gives up to four of Progress's lines to a panel that would not fit whole; a lesson's box
    // comes between Progress and the charts
    let lesson = lesson_rows(app, right.width, right.height);
    let progress = if right.height >= 30 {
        9
    } else {
        let room = right.height.saturating_sub(7 + 8 + lesson);
        let wanted = charts::panel_height(app, right.width, right.height).unwrap_or(0);
        8 - wanted.saturating_sub(room).min(4)
    };
    // beside a lesson on a short screen the charts take what is left, if anything
    let charts = if lesson > 0 && right.height < 30 { 0 } else { 4 };
    Layout::vertical([
        Constraint::Length(7),
        Constraint::Length(progress),
        Constraint::Length(lesson),
        Constraint::Min(charts),
    ])
    .areas(right)
}
