//! The learning curves (steps, return, max |ΔQ| per episode, with a mark where a rate was
//! changed), the step panel above them when a step is shown, and the mouse's pick of an episode
//! on them.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Paragraph, Widget};

use super::{areas, right_panels, step, title};
use crate::tui::app::App;
use crate::tui::curves::{self, Mark, Rate, Window, XScale};
use crate::tui::keymap::Action;
use crate::tui::view::panels::grouped;

/// What the panel above the charts shows: its lines (spelled out with `--ascii`, so that they
/// are measured as drawn) and its title, or `None` for the last update's panel, whose title
/// names the keys that step in the words that fit.
struct Panel {
    lines: Vec<ratatui::text::Line<'static>>,
    title: Option<String>,
}

/// The panel there is to show, worked out once a frame: the operational stage's tick, else
/// value iteration's backup at the cursor with `Q*` shown, else the last update.
fn panel(app: &App) -> Option<Panel> {
    let text = |lines: Vec<String>, title: String| Panel { lines: step::text_lines(&lines), title: Some(title) };
    let shown = if let Some(lines) = operating_lines(app) {
        let keys = app.keymap.of(crate::tui::keymap::KeyMode::Live);
        let title = super::keys::hint(keys, &[(Action::Step, "next tick"), (Action::Episode, "whole run")]);
        text(lines, format!("Operating · {}", title.replace(", ", " · ")))
    } else if let Some(lines) = bellman_lines(app) {
        text(lines, "Value iteration at the cursor (arrows move it)".to_owned())
    } else {
        let st = app.snap.as_ref().and_then(|s| s.step.as_ref())?;
        Panel { lines: step::lines(st), title: None }
    };
    let ascii = app.looks.ascii;
    Some(Panel { lines: shown.lines.into_iter().map(|l| super::ascii::line(ascii, l)).collect(), ..shown })
}

/// The panel's area (when there is one) and the charts' area, in `area`.
fn step_and_charts(panel: Option<&Panel>, area: Rect) -> (Option<Rect>, Rect) {
    let Some(h) = panel.map(|p| height_of(p, area.width, area.height)) else { return (None, area) };
    // the panel whole; the charts below it when a chart (4 rows at least) still fits, else the
    // panel takes their room too
    let h = if area.height.saturating_sub(h) < 4 { area.height } else { h.max(4) };
    let [panel, rest] = Layout::vertical([Constraint::Length(h), Constraint::Min(0)]).areas(area);
    (Some(panel), rest)
}

/// The keys that step, from the keymap in force (the replay's when replaying); `short` in
/// fewer words.
fn step_keys(app: &App, short: bool) -> String {
    let pick = |long, brief| if short { brief } else { long };
    if app.mode == crate::tui::mode::Mode::Replay {
        let keys = app.keymap.of(crate::tui::keymap::KeyMode::Replay);
        super::keys::hint(keys, &[(Action::Back, "back"), (Action::Forward, pick("next update", "next"))])
    } else {
        let keys = app.keymap.of(crate::tui::keymap::KeyMode::Live);
        super::keys::hint(
            keys,
            &[
                (Action::Step, pick("next update", "next")),
                (Action::Episode, "episode"),
                (Action::TenEpisodes, pick("ten episodes", "ten")),
            ],
        )
    }
}

/// Rows the panel wants in `width` columns, at most `max`.
fn height_of(panel: &Panel, width: u16, max: u16) -> u16 {
    step::height(&panel.lines, width, max)
}

/// Rows the step's or the tick's panel above the charts wants in `width` columns, at most
/// `max`, if one is shown.
pub(super) fn panel_height(app: &App, width: u16, max: u16) -> Option<u16> {
    panel(app).map(|p| height_of(&p, width, max))
}

/// The episode under screen position (`col`, `row`) on a learning curve, if any (the screen
/// is `screen`): where the mouse picks an episode to replay.
#[must_use]
pub fn episode_at(app: &App, screen: Rect, col: u16, row: u16) -> Option<u64> {
    let s = app.snap.as_ref()?;
    let shown = curves::points(s, app.view.curve_window);
    if shown.is_empty() {
        return None;
    }
    let x = XScale::of(&shown, app.view.log_x);
    let (_, charts) = step_and_charts(panel(app).as_ref(), right_panels(app, areas(app, screen).right)[3]);
    let inner = Block::bordered().inner(charts);
    if !inner.contains(ratatui::layout::Position::new(col, row)) {
        return None;
    }
    // the plot starts after the y axis's labels (about 6 columns)
    let plot_x = inner.x + 6;
    let width = inner.width.saturating_sub(6).max(1);
    let frac = f64::from(col.saturating_sub(plot_x)) / f64::from(width);
    let [lo, hi] = x.bounds();
    let episode = x.episode(lo + frac * (hi - lo)).round() as u64;
    Some(episode.clamp(x.lo.max(1.0) as u64, x.hi as u64))
}

/// With `O` on and `Q*` shown: value iteration's backup at the cursor, in place of the step.
fn bellman_lines(app: &App) -> Option<Vec<String>> {
    let optimal = crate::live::trainer::Shown::Optimal;
    let s = app.snap.as_ref().filter(|s| app.view.shown == optimal && s.shown == optimal)?;
    let world = crate::world::World::new(&app.maze).ok()?;
    Some(crate::live::bellman::lines(&world, app.view.cursor, s.params.gamma, &s.values))
}

/// The operational stage's step panel, when it has made a tick.
fn operating_lines(app: &App) -> Option<Vec<String>> {
    let o = app.snap.as_ref()?.operation.as_ref()?;
    o.tick?;
    Some(crate::live::operating::lines(o, &app.maze.rewards))
}

pub(super) fn chart_panel(app: &App, area: Rect, buf: &mut Buffer) {
    type Curve = (&'static str, fn(&crate::live::trainer::EpisodePoint) -> f64);
    let shown = panel(app);
    let (at, area) = step_and_charts(shown.as_ref(), area);
    if let (Some(at), Some(Panel { lines, title })) = (at, shown) {
        let title = title.unwrap_or_else(|| {
            // the keys that step, from the keymap in force (the replay's when replaying), in
            // words that fit the frame (" Step (…) " and its corners)
            let room = usize::from(at.width.saturating_sub(10));
            let keys = [false, true]
                .map(|short| step_keys(app, short).replace(", ", " · "))
                .into_iter()
                .find(|t| t.chars().count() <= room)
                .unwrap_or_else(|| step_keys(app, true).replace(", ", " · "));
            format!("Step ({keys})")
        });
        step::render(lines, &title, at, buf);
    }
    let curves: [Curve; 3] = [
        ("Steps per episode", |p| p.steps as f64),
        ("Return per episode", |p| p.ret),
        ("Max |ΔQ| per episode", |p| p.max_dq),
    ];
    // all three when there is room, else the first; none in fewer rows than a chart needs
    if area.height < 4 {
        return;
    }
    let shown = if area.height >= 21 { 3 } else { 1 };
    let areas = Layout::vertical(vec![Constraint::Ratio(1, shown); shown as usize]).split(area);
    // with O on and Q* known, the last chart shown is the table's error against it instead
    let against = app
        .snap
        .as_deref()
        .filter(|s| app.view.shown == crate::live::trainer::Shown::Optimal && !s.curves.optimal_curve.is_empty());
    for (k, (&(name, value), &a)) in curves.iter().zip(areas.iter()).enumerate() {
        match against {
            // the last chart there is room for (the only one on a small screen)
            Some(s) if k + 1 == shown as usize => {
                let series: Series<'_> = ("Max |Q − Q*| (sampled)", |p| p.max_dq, curves::optimal_points);
                plot_of(app, a, buf, series, &[(s, Color::LightYellow)]);
            }
            _ => curve(app, a, buf, name, value),
        }
    }
}

/// One learning curve, with a vertical mark where α, γ or ε was changed.
fn curve(app: &App, area: Rect, buf: &mut Buffer, name: &str, value: fn(&crate::live::trainer::EpisodePoint) -> f64) {
    match app.snap.as_deref() {
        Some(s) => plot(app, area, buf, name, value, &[(s, Color::Cyan)]),
        None => plot(app, area, buf, name, value, &[]),
    }
}

/// A mark's colour and, without colour, its glyph: α, γ and ε look different either way.
fn mark_look(rate: Rate, color: bool) -> (Color, symbols::Marker) {
    let c = |c| if color { c } else { Color::Reset };
    match rate {
        Rate::Alpha => (c(Color::LightMagenta), symbols::Marker::Dot),
        Rate::Gamma => (c(Color::LightGreen), symbols::Marker::Bar),
        Rate::Epsilon => (c(Color::LightBlue), symbols::Marker::HalfBlock),
    }
}

/// An axis label: an integer where the values are (episodes, steps), its thousands apart.
fn label(v: f64, integers: bool) -> Span<'static> {
    Span::raw(if integers || v == 0.0 || v.abs() >= 100.0 {
        let r = v.round();
        if r < 0.0 { format!("-{}", grouped(r.abs() as u64)) } else { grouped(r as u64) }
    } else {
        format!("{v:.2}")
    })
}

/// Learning curves of one run or more (each in its colour) on one chart, in the app's window
/// and x scale, with a mark of its own colour (and glyph) where α, γ or ε was changed, labelled
/// with what changed at the chart's foot.
pub fn plot(
    app: &App,
    area: Rect,
    buf: &mut Buffer,
    name: &str,
    value: fn(&crate::live::trainer::EpisodePoint) -> f64,
    runs: &[(&crate::live::trainer::Snapshot, Color)],
) {
    plot_of(app, area, buf, (name, value, curves::points), runs);
}

/// What a chart draws: its name, the value of a point, and the points of a run in a window.
pub type Series<'a> = (
    &'a str,
    fn(&crate::live::trainer::EpisodePoint) -> f64,
    fn(&crate::live::trainer::Snapshot, Window) -> Vec<crate::live::trainer::EpisodePoint>,
);

/// [`plot`] of any series of points (the episodes', or the samples of the error against Q*).
/// Every change of rates labelled at a chart's foot in its colour, together where they are many.
fn mark_labels_line(app: &App, marks: &[Mark], width: u16) -> ratatui::text::Line<'static> {
    let room = usize::from(width.saturating_sub(4));
    let mut spans = vec![Span::raw(" ")];
    for (text, rate) in curves::mark_labels(marks, room) {
        let text = super::ascii::spell_if(app.looks.ascii, &text);
        spans.push(Span::styled(text, Style::default().fg(mark_look(rate, app.looks.color).0)));
        spans.push(Span::raw(" "));
    }
    ratatui::text::Line::from(spans)
}

/// One run's curve through `points`, in its colour (the terminal's own without colour).
fn run_curve<'a>(app: &App, colour: Color, points: &'a [(f64, f64)]) -> Dataset<'a> {
    Dataset::default()
        .marker(if app.looks.ascii { symbols::Marker::Dot } else { symbols::Marker::Braille })
        .graph_type(GraphType::Line)
        .style(Style::default().fg(if app.looks.color { colour } else { Color::Reset }))
        .data(points)
}

pub fn plot_of(
    app: &App,
    area: Rect,
    buf: &mut Buffer,
    (name, value, points_of): Series<'_>,
    runs: &[(&crate::live::trainer::Snapshot, Color)],
) {
    let window = app.view.curve_window;
    let shown: Vec<_> = runs.iter().map(|r| (points_of(r.0, window), r.1)).filter(|r| !r.0.is_empty()).collect();
    let forms = if window == Window::All {
        vec![name.to_owned()]
    } else {
        vec![format!("{name} · {}", window.name()), format!("{name} · {}", window.short_name())]
    };
    let heading = crate::tui::view::panels::title_fitted(&forms, usize::from(area.width), app.looks.ascii);
    let mut block = title(&heading);
    if shown.is_empty() {
        let empty = if runs.iter().any(|r| !r.0.curves.history.is_empty()) {
            "no episode in this window yet"
        } else {
            "no episode finished yet"
        };
        Paragraph::new(empty).block(block).render(area, buf);
        return;
    }
    let x = XScale::of(shown.iter().flat_map(|r| r.0.iter()), app.view.log_x);
    let points: Vec<Vec<(f64, f64)>> =
        shown.iter().map(|r| r.0.iter().map(|p| (x.at(p.episode as f64), value(p))).collect()).collect();
    let (y_min, y_max) =
        points.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
    let (y_min, y_max) = if y_max > y_min { (y_min.min(0.0), y_max) } else { (y_min - 1.0, y_max + 1.0) };
    let integers = points.iter().flatten().all(|p| p.1.fract() == 0.0);
    let marks: Vec<Mark> = runs
        .first()
        .map(|r| curves::marks(r.0))
        .unwrap_or_default()
        .into_iter()
        .filter(|m| (x.lo..=x.hi).contains(&(m.episode as f64)))
        .collect();
    let lines: Vec<[(f64, f64); 2]> =
        marks.iter().map(|m| [(x.at(m.episode as f64), y_min), (x.at(m.episode as f64), y_max)]).collect();
    let mut sets: Vec<Dataset> = shown.iter().zip(&points).map(|(r, p)| run_curve(app, r.1, p)).collect();
    for (m, line) in marks.iter().zip(&lines) {
        let (colour, marker) = mark_look(m.rate, app.looks.color);
        sets.push(
            Dataset::default().graph_type(GraphType::Line).marker(marker).style(Style::default().fg(colour)).data(line),
        );
    }
    if !marks.is_empty() {
        block = block.title_bottom(mark_labels_line(app, &marks, area.width));
    }
    let x_label = |v: f64| label(x.episode(v), true);
    let [x_lo, x_hi] = x.bounds();
    let x_labels = if x.log {
        vec![x_label(x_lo), x_label(f64::midpoint(x_lo, x_hi)), x_label(x_hi)]
    } else {
        vec![x_label(x_lo), x_label(x_hi)]
    };
    Chart::new(sets)
        .block(block)
        .x_axis(Axis::default().bounds([x_lo, x_hi]).labels(x_labels))
        .y_axis(Axis::default().bounds([y_min, y_max]).labels([label(y_min, integers), label(y_max, integers)]))
        .render(area, buf);
}
