//! Side by side in the operational stage: the learned policy and a planner on the same world
//! and seed, run for run: both mazes with their robots (the planner's with its plan), each
//! side's tick under it, and how each has done so far.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

use crate::live::trainer::Snapshot;
use crate::tui::app::App;
use crate::tui::keymap::{Action, KeyMode};
use crate::tui::view::compare::{COLOURS, cell_scale};
use crate::tui::view::{ascii, keys, maze, panels, titles};

/// The rows of the view but the mazes' when it is compact: the header, two of tick a side, a
/// line of runs a side, the legend.
const COMPACT: u16 = 1 + 2 + 2 + 1;

/// The rows each side's tick takes under its maze: its lines wrapped to `width`.
fn tick_rows(lines: &[String], width: u16, ascii: bool) -> u16 {
    let w = usize::from(width.max(1));
    lines.iter().map(|l| ascii::spell_if(ascii, l).chars().count().max(1).div_ceil(w) as u16).sum()
}

/// Draws the view (`left` the learned policy's snapshot, with the planner's beside it).
pub fn render(app: &App, left: &Snapshot, right: &Snapshot, area: Rect, buf: &mut Buffer) {
    let sides = [left, right];
    let rewards = &app.maze.rewards;
    let lines: [Vec<String>; 2] =
        sides.map(|s| s.operation.as_ref().map_or_else(Vec::new, |o| crate::live::operating::lines(o, rewards)));
    let half = area.width / 2;
    let tick_h = lines.iter().map(|l| tick_rows(l, half.saturating_sub(1), app.looks.ascii)).max().unwrap_or(1).min(8);
    // where the furniture would zoom the mazes out but they fit whole beside less (80 x 24):
    // two rows of tick a side, the runs unboxed, and no key bar (the legend line has the keys)
    let fixed = 1 + tick_h + 4 + 1 + 1;
    let compact = cell_scale(app, area, fixed) == 0 && cell_scale(app, area, COMPACT) > 0;
    let (tick_h, runs_h, bar_h, fixed) = if compact { (2, 2, 0, COMPACT) } else { (tick_h, 4, 1, fixed) };
    let maze_h = maze_rows(app, area, fixed);
    let [top, mazes, ticks, summary, legend, _, bar] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Length(maze_h),
        Constraint::Length(tick_h),
        Constraint::Length(runs_h),
        Constraint::Length(1),
        Constraint::Min(0),
        Constraint::Length(bar_h),
    ])
    .areas(area);
    header(app, left, top, buf);
    let halves: [Rect; 2] = Layout::horizontal([Constraint::Ratio(1, 2); 2]).areas(mazes);
    let below: [Rect; 2] = Layout::horizontal([Constraint::Ratio(1, 2); 2]).areas(ticks);
    for i in 0..2 {
        side(app, i, sides[i], halves[i], buf);
        let text: Vec<Line> = if compact {
            // the run's counters first (waits, detours, collisions), then the tick's reason, in
            // its two rows, cut at a word
            let (counters, rest): (Vec<&String>, Vec<&String>) = lines[i].iter().partition(|l| l.starts_with("waits "));
            let all = counters.into_iter().chain(rest).map(String::as_str).collect::<Vec<_>>().join(" · ");
            vec![Line::raw(titles::cut_to_rows(
                &all,
                usize::from(below[i].width.saturating_sub(1)),
                2,
                app.looks.ascii,
                0,
            ))]
        } else {
            lines[i].iter().map(|l| Line::raw(l.clone())).collect()
        };
        Paragraph::new(ascii::text(app.looks.ascii, text))
            .wrap(Wrap { trim: false })
            .render(Rect { x: below[i].x + 1, width: below[i].width.saturating_sub(1), ..below[i] }, buf);
    }
    runs_box(app, &sides, summary, !compact, buf);
    legend_line(app, legend, buf);
    keys::bar(app.keymap.of(KeyMode::Live), &[], app.looks.ascii, bar.width).render(bar, buf);
}

/// The view's title line: the world, the seed, time and speed.
fn header(app: &App, s: &Snapshot, top: Rect, buf: &mut Buffer) {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let state = if app.run.paused { "paused" } else { "running" };
    let speed = panels::rate_label(app.speed_per_sec());
    let world = s.operation.as_ref().map_or(app.maze.name.as_str(), |o| o.world.as_str());
    let seed = s.seed;
    let forms = [
        format!(" {world} · seed {seed} · operational stage · the same world and seed · {state} · {speed}"),
        format!(" {world} · seed {seed} · the same world and seed · {state} · {speed}"),
        format!(" {world} · seed {seed} · {state} · {speed}"),
    ];
    let label = " SIDE BY SIDE ";
    let width = usize::from(top.width).saturating_sub(label.len());
    Line::from(vec![
        Span::styled(label, bold.add_modifier(Modifier::REVERSED)),
        Span::raw(ascii::spell_if(app.looks.ascii, &panels::fitted(&forms, width, app.looks.ascii))),
    ])
    .render(top, buf);
}

/// The rows of each half's maze box: its cells as large as the half's width and the rows left
/// allow; all those rows when the maze must zoom out.
fn maze_rows(app: &App, area: Rect, fixed: u16) -> u16 {
    let room = area.height.saturating_sub(fixed).max(3);
    let (w, h) = ((area.width / 2).saturating_sub(2), room - 2);
    let s = cell_scale(app, area, fixed);
    if s > 0 {
        return (s * app.maze.height() as u16 + 2).min(room);
    }
    // zoomed out: the rows its squares take
    let k = maze::zoom_for(&app.maze, usize::from(w / 2), usize::from(h));
    (app.maze.height().div_ceil(k) as u16 + 2).min(room)
}

/// One side's maze under its driver's name.
fn side(app: &App, i: usize, snap: &Snapshot, half: Rect, buf: &mut Buffer) {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let colour = if app.looks.color { COLOURS[i] } else { Color::Reset };
    let inner = Block::bordered().inner(half);
    let geo = maze::geometry_zoomed(app, Some(snap), inner, true);
    let who = snap.operation.as_ref().map_or("", |o| o.driver.title());
    let k = geo.k;
    let forms = if k > 1 {
        vec![format!(" {who} ({k} x {k} cells a square) "), format!(" {who} ")]
    } else {
        vec![format!(" {who} ")]
    };
    let name = ascii::spell_if(
        app.looks.ascii,
        &panels::fitted(&forms, usize::from(half.width.saturating_sub(2)), app.looks.ascii),
    );
    Block::bordered().title(Span::styled(name, bold.fg(colour))).render(half, buf);
    maze::render_in(app, Some(snap), geo, buf);
}

/// How each side has done so far, a line each, in its colour (in a box under its title when
/// `boxed`).
fn runs_box(app: &App, sides: &[&Snapshot; 2], area: Rect, boxed: bool, buf: &mut Buffer) {
    let width = usize::from(area.width.saturating_sub(if boxed { 2 } else { 1 }));
    let lines: Vec<Line> = sides
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let o = s.operation.as_ref()?;
            let text = panels::fitted(&crate::live::operating::runs_forms(o), width, app.looks.ascii);
            let colour = if app.looks.color { COLOURS[i] } else { Color::Reset };
            Some(Line::styled(text, Style::default().fg(colour)))
        })
        .collect();
    let para = Paragraph::new(ascii::text(app.looks.ascii, lines));
    if boxed {
        let title = ascii::spell_if(app.looks.ascii, " Run for run: each starts when both have finished ");
        para.block(Block::bordered().title(title)).render(area, buf);
    } else {
        para.render(Rect { x: area.x + 1, width: area.width.saturating_sub(1), ..area }, buf);
    }
}

/// The maze's glyphs in a line (the path is the learned policy's greedy one on the left, the
/// planner's plan on the right), and the keys of the view; the fewer glyphs that fit.
fn legend_line(app: &App, area: Rect, buf: &mut Buffer) {
    let key = app.keymap.of(KeyMode::Live);
    let hint = format!(
        "{}: another planner  {}: back to one",
        key.main_keys(Action::CycleDriver),
        key.main_keys(Action::Compare)
    );
    let all = maze::legend(app.looks.ascii, &app.maze, false);
    let width = |entries: &[(&str, &str)], path: &str| {
        let drawn: usize = entries
            .iter()
            .map(|(g, w)| g.chars().count() + 3 + if *w == "greedy path" { path.len() } else { w.len() })
            .sum();
        1 + drawn + hint.chars().count()
    };
    // the start and the trail go first, then the path's long name
    let few: Vec<(&str, &str)> = all.iter().copied().filter(|(_, w)| !matches!(*w, "start" | "trail")).collect();
    let fits = |e: &[(&str, &str)], p: &str| width(e, p) <= usize::from(area.width);
    let (entries, path) = [(&all, "greedy / planned path"), (&few, "greedy / planned path"), (&few, "path")]
        .into_iter()
        .find(|(e, p)| fits(e, p))
        .unwrap_or((&few, "path"));
    let spans: Vec<Span> = entries
        .iter()
        .flat_map(|&(glyph, what)| {
            let what = if what == "greedy path" { path } else { what };
            [Span::styled(glyph, Style::default().add_modifier(Modifier::BOLD)), Span::raw(format!(" {what}  "))]
        })
        .collect();
    let spans: Vec<Span> = [Span::raw(" ")].into_iter().chain(spans).chain([Span::raw(hint)]).collect();
    Paragraph::new(ascii::text(app.looks.ascii, vec![Line::from(spans)])).render(area, buf);
}
