//! The side-by-side view: both mazes with their heatmaps and robots, each side's progress, the
//! learning curves overlaid, and who converged first.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget};

use crate::learn::{Algorithm, Params};
use crate::metrics::Report;

use crate::live::pair::{Compare, first};
use crate::live::trainer::Snapshot;
use crate::tui::app::App;
use crate::tui::view::panels::grouped;

/// Each side's colour on the overlaid curves.
pub const COLOURS: [Color; 2] = [Color::LightYellow, Color::LightCyan];

fn side_name(p: &Params) -> String {
    let name = if p.algorithm == Algorithm::Q { p.algorithm.title() } else { p.algorithm.short() };
    format!("{name} α {:.2} γ {:.2} ε {:.2}", p.alpha, p.gamma, p.epsilon.start)
}

/// The rows of each half's maze box: its cells as large as the half's width and the rows left
/// allow (the live screen's 2s × s); all those rows when the maze must zoom out. `fixed` rows go
/// to the rest of the view.
fn maze_rows(app: &App, area: Rect, fixed: u16) -> u16 {
    let room = area.height.saturating_sub(fixed).max(3);
    let s = cell_scale(app, area, fixed);
    if s == 0 { room } else { (s * app.maze.height() as u16 + 2).min(room) }
}

/// The scale of each half's maze cells (2s × s) with `fixed` rows given to the rest of the
/// view: 0 when the maze must zoom out (the operational side by side's too).
pub(super) fn cell_scale(app: &App, area: Rect, fixed: u16) -> u16 {
    let room = area.height.saturating_sub(fixed).max(3);
    crate::tui::view::maze::fit(app.maze.width(), app.maze.height(), (area.width / 2).saturating_sub(2), room - 2)
}

/// A side's last update in a line of at most `width` characters, in the most words that fit:
/// `step 3: (0, 1) → (0, 2) ↓ (greedy) · Q −1.00 → −1.50`, down to `3: ↓ Q −1.00→−1.50`.
fn step_line(st: &crate::live::step::StepView, width: usize) -> String {
    use crate::live::step::{arrow, num};
    let how = if st.explored { "explore" } else { "greedy" };
    let (n, from, to, a, old, new) =
        (st.number, st.from, st.to, arrow(st.action), num(st.update.old), num(st.update.new));
    let forms = [
        format!("step {n}: {from} → {to} {a} ({how}) · Q {old} → {new}"),
        format!("step {n}: {from} → {to} {a} · Q {old} → {new}"),
        format!("{n}: {from}→{to} {a} Q {old}→{new}"),
    ];
    forms.iter().find(|f| f.chars().count() <= width).cloned().unwrap_or_else(|| format!("{n}: {a} Q {old}→{new}"))
}

/// How far a side has come in episodes: the one under way (`episode 57`), or between episodes
/// those finished (`episodes 300`: a side at its budget never shows one past it).
fn episodes_line(s: &Snapshot) -> String {
    if s.counts.mid_episode {
        format!("episode {}", grouped(s.counts.episodes + 1))
    } else {
        format!("episodes {}", grouped(s.counts.episodes))
    }
}

/// A side's episodes, steps and backups in at most `room` characters (backups go first).
fn counts_line(s: &Snapshot, room: usize) -> String {
    let (e, steps, backups) = (episodes_line(s), grouped(s.counts.steps), grouped(s.counts.backups));
    let forms = [
        format!("{e}   steps {steps}   backups {backups}"),
        format!("{e}  steps {steps}  backups {backups}"),
        format!("{e}  steps {steps}"),
    ];
    crate::tui::view::panels::fitted(&forms, room, false)
}

/// Draws the view.
pub fn render(app: &App, c: &Compare, area: Rect, buf: &mut Buffer) {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let note = c
        .snap
        .as_ref()
        .and_then(|s| s.sides[0].lesson.note.as_deref())
        .map(|n| crate::tui::keymap::with_keys(n, app.keymap.of(crate::tui::keymap::KeyMode::Compare)));
    // the note's box: its title and three lines (Tab scrolls a longer note)
    let note_h = if note.is_some() { 5 } else { 0 };
    // a row more for the summary where a side never took a shortest path (where it settled)
    let settled_h =
        u16::from(c.snap.as_ref().and_then(|s| s.reports.as_ref()).is_some_and(|r| r.iter().any(|rep| !rep.converged)));
    let snaps: [Option<&Snapshot>; 2] = [0, 1].map(|i| c.snap.as_ref().map(|s| &s.sides[i]));
    // a step line a side when paused on an update
    let progress_h = 2 + u16::from(snaps.iter().any(|s| s.is_some_and(|s| s.step.is_some())));
    // the charts (4 rows at least) and the summary in a box; where that would zoom the mazes
    // out but they fit whole without the charts (80 x 24), no charts and the summary unboxed
    let rest = 1 + progress_h + settled_h + note_h + 1;
    let compact = cell_scale(app, area, rest + 4 + 4) == 0 && cell_scale(app, area, rest + 2) > 0;
    let (charts_h, summary_h) = if compact { (0, 2 + settled_h) } else { (4, 4 + settled_h) };
    let maze_h = maze_rows(app, area, rest - settled_h + charts_h + summary_h);
    let [top, mazes, progress, charts, summary, lesson, bar] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Length(maze_h),
        Constraint::Length(progress_h),
        Constraint::Min(charts_h),
        Constraint::Length(summary_h),
        Constraint::Length(note_h),
        Constraint::Length(1),
    ])
    .areas(area);
    let state = if app.run.paused { "paused" } else { "running" };
    let speed = crate::tui::view::panels::rate_label(app.speed_per_sec());
    Line::from(vec![
        Span::styled(" SIDE BY SIDE ", bold.add_modifier(Modifier::REVERSED)),
        Span::raw(format!(" {} · seed {} · lockstep · {state} · {speed}", app.maze.name, app.run.seed)),
    ])
    .render(top, buf);
    let halves: [Rect; 2] = Layout::horizontal([Constraint::Ratio(1, 2); 2]).areas(mazes);
    let below: [Rect; 2] = Layout::horizontal([Constraint::Ratio(1, 2); 2]).areas(progress);
    for i in 0..2 {
        side(app, c, i, snaps[i], (halves[i], below[i]), buf);
    }
    curves_and_summary(app, c, &snaps, (charts, summary), buf);
    if let Some(note) = note {
        let title = app.run.lesson.as_ref().map_or("Lesson", |l| l.0.as_str());
        let snap = c.snap.as_ref().map(|s| &s.sides[0]);
        crate::tui::view::lesson_box(app, (title, &note), snap, crate::tui::keymap::KeyMode::Compare, lesson, buf);
    }
    crate::tui::view::keys::bar(app.keymap.of(crate::tui::keymap::KeyMode::Compare), &[], app.looks.ascii, bar.width)
        .render(bar, buf);
}

/// One side: its maze (whole, zoomed out when it must be, and saying so) under its learner's
/// name, and its progress below (with the update, when paused on one).
fn side(app: &App, c: &Compare, i: usize, snap: Option<&Snapshot>, (half, below): (Rect, Rect), buf: &mut Buffer) {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let colour = if app.looks.color { COLOURS[i] } else { Color::Reset };
    let inner = Block::bordered().inner(half);
    let geo = crate::tui::view::maze::geometry_zoomed(app, snap, inner, true);
    let zoomed = if geo.k > 1 { format!(" ({0} x {0} cells a square)", geo.k) } else { String::new() };
    let block = Block::bordered().title(Span::styled(
        crate::tui::view::ascii::spell_if(app.looks.ascii, &format!(" {}{zoomed} ", side_name(&c.params[i]))),
        bold.fg(colour),
    ));
    block.render(half, buf);
    crate::tui::view::maze::render_in(app, snap, geo, buf);
    let lines = match snap {
        None => vec![Line::raw(" starting…")],
        Some(s) => {
            // the stopping rule's word, as on the live screen: converged, or only stable
            let room = usize::from(below.width).saturating_sub(2);
            let standing = crate::live::standing::Standing::of(s);
            let settled = crate::tui::view::panels::fitted(&standing.convergence, room, app.looks.ascii);
            vec![Line::raw(format!(" {}", counts_line(s, room))), Line::raw(format!(" {settled}"))]
                .into_iter()
                .chain(s.step.as_ref().map(|st| {
                    let room = usize::from(below.width).saturating_sub(2);
                    Line::raw(format!(" {}", step_line(st, room)))
                }))
                .collect()
        }
    };
    Paragraph::new(crate::tui::view::ascii::text(app.looks.ascii, lines)).render(below, buf);
}

/// Both sides' curves, and the summary of who converged first.
fn curves_and_summary(
    app: &App,
    c: &Compare,
    snaps: &[Option<&Snapshot>; 2],
    (charts, summary): (Rect, Rect),
    buf: &mut Buffer,
) {
    let runs: Vec<(&Snapshot, Color)> =
        snaps.iter().enumerate().filter_map(|(i, s)| s.map(|s| (s, COLOURS[i]))).collect();
    // no room for charts (a chart takes 4 rows): the summary without its box
    let boxed = charts.height >= 4;
    if boxed {
        let two: [Rect; 2] = Layout::horizontal([Constraint::Ratio(1, 2); 2]).areas(charts);
        crate::tui::view::charts::plot(
            app,
            two[0],
            buf,
            "Steps per episode (left yellow, right cyan)",
            |p| p.steps as f64,
            &runs,
        );
        crate::tui::view::charts::plot(app, two[1], buf, "Return per episode", |p| p.ret, &runs);
    }
    let text = c
        .snap
        .as_ref()
        .and_then(|s| s.reports.as_ref())
        .map_or_else(|| vec![Line::raw(" training both to the end, headless…")], |r| summary_lines(r, &c.params));
    let text = crate::tui::view::ascii::text(app.looks.ascii, text);
    let block = if boxed { Block::bordered().title(" Who converged first ") } else { Block::new() };
    Paragraph::new(text).block(block).render(summary, buf);
}

/// The summary: for each measure, the side that converged first and both figures.
#[must_use]
pub fn summary_lines(r: &[Report; 2], params: &[Params; 2]) -> Vec<Line<'static>> {
    let at = |rep: &Report, v: f64| rep.converged.then_some(v);
    let short = |p: &Params| p.algorithm.short();
    let names =
        if short(&params[0]) == short(&params[1]) { ["left", "right"] } else { [short(&params[0]), short(&params[1])] };
    let measure = |what: &str, a: f64, b: f64, fmt: fn(f64) -> String| {
        let winner = first(at(&r[0], a), at(&r[1], b)).map_or("neither", |i| names[i]);
        let show = |rep: &Report, v: f64| if rep.converged { fmt(v) } else { String::from("—") };
        format!("{what}: {winner} ({} vs {})", show(&r[0], a), show(&r[1], b))
    };
    // a side that never took a shortest path, named by where it settled (the stable rule)
    let settled: Vec<String> = (0..2)
        .filter(|&i| !r[i].converged)
        .map(|i| match (r[i].stable, r[i].path_length) {
            (true, Some(len)) => format!("{}: stable at {len} moves (episode {})", names[i], r[i].episodes),
            _ => format!("{}: no stable path in {}", names[i], crate::live::count(r[i].episodes, "episode")),
        })
        .collect();
    // counts with their thousands apart, as everywhere on screen
    let n = |v: f64| grouped(v.round() as u64);
    let ms = |v: f64| format!("{v:.2} ms");
    vec![
        Line::raw(format!(
            " {}   {}",
            measure("episodes", r[0].episodes as f64, r[1].episodes as f64, n),
            measure("steps", r[0].steps as f64, r[1].steps as f64, n),
        )),
        Line::raw(format!(
            " {}   {}",
            measure("backups", r[0].backups as f64, r[1].backups as f64, n),
            measure("wall time", r[0].wall_ms, r[1].wall_ms, ms),
        )),
    ]
    .into_iter()
    .chain((!settled.is_empty()).then(|| Line::raw(format!(" {} (— : never the shortest path)", settled.join("; ")))))
    .collect()
}
