//! The screen's one-line texts that grow with what is shown: the header (stage, state, speed;
//! a replay's position; a message) and the maze's title. Each is written in forms, longest
//! first, and the first that fits is drawn ([`fitted`]): shortened by a rule, never cut inside
//! a word. A message too long for the header is wrapped over the top of the screen instead.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget, Wrap};

use super::panels::fitted;
use super::{Shown, ascii, maze};
use crate::live::trainer::{Snapshot, Stage};
use crate::tui::app::App;
use crate::tui::keymap::{Action, KeyMode};
use crate::tui::mode::Mode;

/// The header's label (reversed) and its text's forms, longest first.
#[must_use]
pub fn header_forms(app: &App) -> (&'static str, Vec<String>) {
    let state = if app.run.paused { "paused" } else { "running" };
    let speed = super::panels::rate_label(app.speed_per_sec());
    if app.mode == Mode::Drive {
        let back = app.keymap.of(KeyMode::Drive).main_keys(Action::Close);
        let forms = [stage_name(app), stage_short(app.run.stage).to_owned()]
            .map(|stage| format!("  {stage} · each move a real update · {back}: back"));
        return (" DRIVING BY HAND ", forms.into_iter().chain([format!(" {back}: back")]).collect());
    }
    if let Some(r) = app.snap.as_ref().and_then(|s| s.replay.as_ref()) {
        let of = r.len.map_or_else(String::new, |n| format!(" of {n}"));
        let (check, short) = match r.matches {
            Some(true) => (" · same moves as recorded", " · same moves"),
            Some(false) => (" · DIFFERS from the recorded moves", " · DIFFERS"),
            None => (" · (no longer recorded: recomputed)", " · recomputed"),
        };
        let end = if r.ended { " · end" } else { "" };
        let pace = if app.view.recorded { String::from("a frame a step") } else { format!("{state} {speed}") };
        let at = format!(" episode {} · step {}{of}{end}", r.episode, r.pos);
        let forms = vec![format!("{at}{check} · {pace}"), format!("{at}{short} · {pace}"), format!("{at}{short}")];
        return (" REPLAY ", forms);
    }
    let (learned, operated) = match (&app.run.operate_in, app.run.stage) {
        (None, _) => (String::new(), String::new()),
        (Some(other), Stage::Learning) => (app.maze.name.clone(), other.name.clone()),
        (Some(other), Stage::Operational) => (other.name.clone(), app.maze.name.clone()),
    };
    // both worlds matter more than the stage's gloss
    let stages = [stage_name(app), stage_short(app.run.stage).to_owned()];
    let mut forms = Vec::new();
    if !learned.is_empty() {
        for stage in &stages {
            forms.push(format!("  {stage} · learns in {learned}, operates in {operated} · {state} · {speed}"));
            forms.push(format!("  {stage} · {learned} → {operated} · {state} · {speed}"));
        }
    }
    forms.extend(stages.map(|stage| format!("  {stage} · {state} · {speed}")));
    forms.push(format!(" {} · {state} · {speed}", stage_word(app.run.stage)));
    (" qmaze ", forms)
}

/// Draws the header: a message when there is one and it fits, else the label and the first
/// form of the text that fits.
pub fn header(app: &App, area: Rect, buf: &mut Buffer) {
    let ascii = app.looks.ascii;
    if let Some(m) = &app.message {
        if fits_header(app, m, area.width) {
            message_line(app, m).render(area, buf);
        }
        return;
    }
    let (label, forms) = header_forms(app);
    let room = usize::from(area.width).saturating_sub(label.chars().count());
    let spans = vec![
        Span::styled(label, Style::default().add_modifier(Modifier::BOLD | Modifier::REVERSED)),
        Span::raw(fitted(&forms, room, ascii)),
    ];
    ascii::line(ascii, Line::from(spans)).render(area, buf);
}

/// Whether message `m` (as drawn, after its leading blank) fits a header `width` wide; a longer
/// one is wrapped over the top rows instead ([`long_message`]).
fn fits_header(app: &App, m: &str, width: u16) -> bool {
    ascii::spell_if(app.looks.ascii, m).chars().count() < usize::from(width)
}

/// What a message tells, for its colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MessageKind {
    /// Something failed (`could not save …`, `cannot train on this maze: …`): red.
    Failure,
    /// Something was done (`written: …`, `saved …`, `reset: …`, `kept the run`): green.
    Done,
    /// Anything else: a note, a hint, a key that does nothing here: yellow.
    Note,
}

/// The kind of message `m`, by its first words: every message the app makes starts with what
/// happened (`src/tui/tests/palette.rs` holds each kind's messages).
#[must_use]
pub fn message_kind(m: &str) -> MessageKind {
    const FAILED: [&str; 5] = ["could not", "cannot ", "not saved", "failed", "the run has ended: "];
    const DONE: [&str; 7] = ["written", "saved", "reset:", "kept ", "episode ", "recorded", "loaded"];
    let m = m.trim_start();
    if FAILED.iter().any(|w| m.starts_with(w)) {
        MessageKind::Failure
    } else if DONE.iter().any(|w| m.starts_with(w)) && !m.contains("could not") {
        MessageKind::Done
    } else {
        MessageKind::Note
    }
}

fn message_line<'a>(app: &App, m: &str) -> Line<'a> {
    let colour = match message_kind(m) {
        MessageKind::Failure => Color::LightRed,
        MessageKind::Done => Color::LightGreen,
        MessageKind::Note => Color::LightYellow,
    };
    let style = Style::default().add_modifier(Modifier::BOLD);
    let style = if app.looks.color { style.fg(colour) } else { style };
    ascii::line(app.looks.ascii, Line::styled(format!(" {m}"), style))
}

/// The most rows a message takes: the header's and the one the screen moves down for (a
/// longer message is cut at a word, with `…`).
pub const MESSAGE_ROWS: u16 = 2;

/// The rows a message longer than the header's line takes beyond that line (0 when there is
/// none or it fits): the screen is drawn that many rows lower, so the message covers no border.
#[must_use]
pub fn message_extra_rows(app: &App, width: u16) -> u16 {
    let Some(m) = app.message.as_deref().filter(|m| !fits_header(app, m, width)) else { return 0 };
    let spelled = ascii::spell_if(app.looks.ascii, m);
    let rows = u16::try_from(wrapped_rows(&format!(" {spelled}"), usize::from(width))).unwrap_or(u16::MAX);
    rows.clamp(1, MESSAGE_ROWS) - 1
}

/// A message longer than the header's line, wrapped over `rows` (the header's line and the
/// rows above it the screen made room for); nothing when there is none or it fits the header.
pub fn long_message(app: &App, rows: Rect, buf: &mut Buffer) {
    let Some(m) = app.message.as_deref().filter(|m| !fits_header(app, m, rows.width)) else { return };
    let shown = cut_to_rows(m, usize::from(rows.width), usize::from(rows.height), app.looks.ascii, 1);
    Clear.render(rows, buf);
    Paragraph::new(message_line(app, &shown)).wrap(Wrap { trim: true }).render(rows, buf);
}

/// `text` cut at a word, with `…`, so that wrapped to `width` (after `indent` columns) it
/// takes at most `rows` rows (as spelled with `ascii`); whole when it fits.
#[must_use]
pub fn cut_to_rows(text: &str, width: usize, rows: usize, ascii: bool, indent: usize) -> String {
    let pad = " ".repeat(indent);
    let fits = |t: &str| wrapped_rows(&format!("{pad}{}", ascii::spell_if(ascii, t)), width) <= rows;
    let mut words: Vec<&str> = text.split_whitespace().collect();
    let mut shown = text.to_owned();
    while words.len() > 1 && !fits(&shown) {
        words.pop();
        shown = format!("{} …", words.join(" "));
    }
    shown
}

/// The rows `text` takes wrapped at blanks to `width` columns (a word longer than a row takes
/// rows of its own), as the paragraph wraps it.
fn wrapped_rows(text: &str, width: usize) -> usize {
    let width = width.max(1);
    let (mut rows, mut used) = (1, 0);
    for word in text.split_whitespace().map(|w| w.chars().count()) {
        let need = if used == 0 { word } else { used + 1 + word };
        if need <= width {
            used = need;
        } else {
            rows += usize::from(used > 0) + (word.saturating_sub(1)) / width;
            used = if word % width == 0 { width } else { word % width };
        }
    }
    rows
}

/// The maze box's title: the maze's name, the zoom, what the cells show, the new walls; in the
/// first form that fits `width` columns.
#[must_use]
pub fn maze_title(app: &App, snap: Option<&Snapshot>, k: usize, width: usize) -> String {
    let zoom_key = app.keymap.of(KeyMode::Live).main_keys(Action::ToggleZoom);
    let zoom = [format!(" ({k} x {k} cells a square, {zoom_key}: zoom in)"), format!(" ({k} x {k} a square)")];
    let shown = match (app.view.shown, snap.map(|s| s.shown)) {
        (Shown::Learned, _) => [String::new(), String::new()],
        (Shown::Optimal, Some(Shown::Optimal)) => match snap.map_or(0, |s| s.no_move.iter().filter(|&&t| t).count()) {
            0 => [" · Q* (value iteration)".into(), " · Q*".into()],
            // as `qmaze solve` says under its `·`
            n => [
                format!(" · Q* (value iteration; {} no arrow: their moves tie)", crate::live::count(n as u64, "cell")),
                format!(" · Q*, {n} ties"),
            ],
        },
        (Shown::Optimal, _) => {
            [" · Q* needs a learner other than improved, in a maze where nothing moves".into(), " · no Q* here".into()]
        }
        (Shown::Traces, Some(Shown::Traces)) => [" · traces e(s,a), not Q".into(), " · traces".into()],
        (Shown::Traces, _) => [" · traces need Q(λ) or SARSA(λ)".into(), " · no traces here".into()],
    };
    let new_walls = if app.run.stage == Stage::Operational && app.run.operate_in.is_some() {
        (0..app.maze.cells()).filter(|&i| maze::new_wall(app, app.maze.pos(i))).count()
    } else {
        0
    };
    let g = maze::glyphs(app.looks.ascii).new_wall;
    let walls = if new_walls > 0 {
        let n = crate::live::count(new_walls as u64, "wall");
        [format!(" · {g} {n} it did not learn on"), format!(" · {g} {n} new")]
    } else {
        [String::new(), String::new()]
    };
    let name = &app.maze.name;
    let zoom = |i: usize| if k > 1 { zoom[i].as_str() } else { "" };
    let forms = vec![
        format!("{name}{}{}{}", zoom(0), shown[0], walls[0]),
        format!("{name}{}{}{}", zoom(1), shown[0], walls[1]),
        format!("{name}{}{}{}", zoom(1), shown[1], walls[1]),
        format!("{name}{}{}", shown[1], walls[1]),
        name.clone(),
    ];
    fitted(&forms, width, app.looks.ascii)
}

/// The stage's name in the header, with who drives in the operational stage.
#[must_use]
fn stage_name(app: &App) -> String {
    use crate::operate::Driver;
    match (app.run.stage, app.run.driver, app.rival()) {
        (Stage::Learning, ..) => String::from("learning stage"),
        (Stage::Operational, _, Some(r)) => format!("operational stage (ε = 0, greedy policy beside {})", r.title()),
        (Stage::Operational, Driver::Learned, None) => String::from("operational stage (ε = 0, greedy policy)"),
        (Stage::Operational, d, _) => format!("operational stage ({} drives)", d.title()),
    }
}

fn stage_short(stage: Stage) -> &'static str {
    match stage {
        Stage::Learning => "learning stage",
        Stage::Operational => "operational stage",
    }
}

fn stage_word(stage: Stage) -> &'static str {
    match stage {
        Stage::Learning => "learning",
        Stage::Operational => "operating",
    }
}
