//! An episode as a recording: the replay's screens one step at a time, as an asciicast v2 file
//! (`.cast`, what asciinema plays and converts: a JSON header line, then one
//! `[time, "o", data]` line a frame) or as an animated SVG (the screens as SVG frames, each shown
//! in turn by SMIL, which browsers and slide tools play).

use std::fmt::Write as _;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;

use super::app::{App, Looks};
use super::mode::Mode;
use crate::learn::Params;
use crate::live::replaying::ReplayCmd;
use crate::live::trainer::{TrainerCmd, Worker};
use crate::maze::Maze;

/// The most frames a recording holds (an episode cut off at the step cap runs to thousands of
/// steps, and each frame of an animated SVG is tens of kilobytes).
pub const MAX_FRAMES: usize = 2000;

/// Why an episode cannot be recorded.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The run cannot start.
    #[error(transparent)]
    Start(#[from] crate::live::trainer::StartError),
    /// Episodes count from 1.
    #[error("episodes count from 1")]
    EpisodeZero,
    /// The run does not reach that episode, or it cannot be replayed.
    #[error("episode {0} cannot be replayed")]
    NotReplayable(u64),
    /// It is longer than a recording holds.
    #[error(
        "episode {0} runs past {MAX_FRAMES} steps: a recording holds at most {MAX_FRAMES} steps (pick a later episode)"
    )]
    TooLong(u64),
    /// Writing a frame failed.
    #[error(transparent)]
    Write(#[from] std::io::Error),
}

/// The replay of episode `episode` of the run on `maze` with `params` and `seed`, as the screen
/// of `size` shows it at its start and after each of its steps.
///
/// # Errors
/// The maze cannot be trained on, the episode is not one the run reaches, or it is longer than
/// [`MAX_FRAMES`] steps.
pub fn frames(
    maze: &Maze,
    params: Params,
    seed: u64,
    episode: u64,
    size: (u16, u16),
) -> Result<Vec<Buffer>, RecordingError> {
    let mut out = Vec::new();
    each_frame(maze, params, seed, episode, size, |_, buf| {
        out.push(buf.clone());
        Ok(())
    })?;
    Ok(out)
}

/// The episode's length in steps (a frame each), replayed without drawing: what an animated
/// SVG's timing needs before its first frame is written.
///
/// # Errors
/// As [`frames`].
pub fn steps_of(maze: &Maze, params: Params, seed: u64, episode: u64) -> Result<u64, RecordingError> {
    let mut worker = replay_of(maze, params, seed, episode)?;
    let mut steps = 0;
    loop {
        worker.apply(TrainerCmd::Replay(ReplayCmd::Forward));
        let Some(info) = worker.replay_info() else { return Err(RecordingError::NotReplayable(episode)) };
        if steps == info.pos {
            return Ok(steps);
        }
        steps = info.pos;
        if steps >= MAX_FRAMES as u64 && !info.ended {
            return Err(RecordingError::TooLong(episode));
        }
        if info.ended {
            return Ok(steps);
        }
    }
}

/// A worker that has run `episode` episodes and opened the last one's replay.
fn replay_of(maze: &Maze, params: Params, seed: u64, episode: u64) -> Result<Worker, RecordingError> {
    if episode == 0 {
        return Err(RecordingError::EpisodeZero);
    }
    let mut worker = Worker::new(maze.clone(), params, seed)?;
    for _ in 0..episode {
        worker.apply(TrainerCmd::Episode);
    }
    worker.apply(TrainerCmd::SetPaused(true));
    worker.apply(TrainerCmd::Replay(ReplayCmd::Open(episode)));
    Ok(worker)
}

/// The frames of [`frames`] (step 0, the robot at the start, then one a step), handed to
/// `each` one at a time as they are drawn (with their number from 0), so that a recording is written as it is made, in memory flat in the
/// episode's length. The frames handed.
///
/// # Errors
/// As [`frames`], and what `each` returns.
pub fn each_frame(
    maze: &Maze,
    params: Params,
    seed: u64,
    episode: u64,
    size: (u16, u16),
    mut each: impl FnMut(usize, &Buffer) -> std::io::Result<()>,
) -> Result<usize, RecordingError> {
    let mut worker = replay_of(maze, params, seed, episode)?;
    let mut app = App::new(maze.clone(), params, seed, Looks { ascii: false, color: true });
    app.screen = ratatui::layout::Size::new(size.0, size.1);
    app.mode = Mode::Replay;
    app.run.paused = true;
    app.view.recorded = true;
    let area = Rect::new(0, 0, size.0, size.1);
    // the first frame is step 0, the robot at the start; then a frame a step
    let (mut made, mut last) = (0, None);
    loop {
        let mut snap = worker.snapshot();
        // the one number that depends on the machine
        snap.counts.steps_per_sec = None;
        let info = snap.replay.clone();
        let Some(info) = info else { return Err(RecordingError::NotReplayable(episode)) };
        if last == Some(info.pos) {
            break; // no step more: the episode's end was the last frame
        }
        last = Some(info.pos);
        app.receive(Box::new(snap));
        // the trainer's notices (a convergence long past) are not the replay's
        app.message = None;
        let mut buf = Buffer::empty(area);
        ratatui::widgets::Widget::render(&app, area, &mut buf);
        each(made, &buf)?;
        made += 1;
        if info.ended {
            break;
        }
        if made > MAX_FRAMES {
            return Err(RecordingError::TooLong(episode));
        }
        worker.apply(TrainerCmd::Replay(ReplayCmd::Forward));
    }
    Ok(made)
}

/// The ANSI bytes that draw `buf` on a terminal of its size from the top-left corner.
#[must_use]
pub fn ansi(buf: &Buffer) -> String {
    let area = buf.area;
    let mut out = String::from("\x1b[H");
    let mut last: Option<String> = None;
    for y in area.top()..area.bottom() {
        if y > area.top() {
            out.push_str("\r\n");
        }
        for x in area.left()..area.right() {
            put_cell(&mut out, &mut last, &buf[(x, y)]);
        }
    }
    out.push_str("\x1b[0m");
    out
}

/// The ANSI bytes that turn a terminal showing `prev` into `buf` (of the same size): only the
/// cells that changed, each run of them after a move of the cursor to its start.
#[must_use]
pub fn ansi_diff(prev: &Buffer, buf: &Buffer) -> String {
    let area = buf.area;
    let mut out = String::new();
    let mut last: Option<String> = None;
    for y in area.top()..area.bottom() {
        let mut x = area.left();
        while x < area.right() {
            if prev[(x, y)] == buf[(x, y)] {
                x += 1;
                continue;
            }
            let _ = write!(out, "\x1b[{};{}H", y - area.top() + 1, x - area.left() + 1);
            while x < area.right() && prev[(x, y)] != buf[(x, y)] {
                put_cell(&mut out, &mut last, &buf[(x, y)]);
                x += 1;
            }
        }
    }
    if last.is_some() {
        out.push_str("\x1b[0m");
    }
    out
}

/// One cell's bytes: its colours and modifiers when they differ from the last cell's, then its
/// symbol (nothing for the blank half of a wide character).
fn put_cell(out: &mut String, last: &mut Option<String>, cell: &ratatui::buffer::Cell) {
    if cell.symbol().is_empty() {
        return;
    }
    let (bg, fg) = super::svg::colours(cell);
    let m = cell.modifier;
    let mut sgr = format!("\x1b[0;38;2;{};{};{};48;2;{};{};{}", fg.0, fg.1, fg.2, bg.0, bg.1, bg.2);
    for (flag, code) in [(Modifier::BOLD, ";1"), (Modifier::ITALIC, ";3"), (Modifier::UNDERLINED, ";4")] {
        if m.contains(flag) {
            sgr.push_str(code);
        }
    }
    sgr.push('m');
    if last.as_ref() != Some(&sgr) {
        out.push_str(&sgr);
        *last = Some(sgr);
    }
    // a full block is drawn in its colour (the SVG's rule), as a space on it
    out.push_str(if cell.symbol() == "█" { " " } else { cell.symbol() });
}

/// A whole frame every this many, so that a player can seek; the others carry what changed.
pub const FULL_FRAME_EVERY: usize = 100;

/// `frames` as an asciicast v2 recording, `fps` frames a second, titled `title`.
#[must_use]
pub fn cast(frames: &[Buffer], fps: f64, title: &str) -> String {
    let size = frames.first().map_or((80, 24), |b| (b.area.width, b.area.height));
    let mut out = cast_header(size, title);
    for (k, f) in frames.iter().enumerate() {
        out.push_str(&cast_frame(k, fps, k.checked_sub(1).map(|p| &frames[p]), f));
    }
    out
}

/// An asciicast v2 recording's header line, for a screen of `size` titled `title`.
#[must_use]
pub fn cast_header(size: (u16, u16), title: &str) -> String {
    let header = serde_json::json!({
        "version": 2,
        "width": size.0,
        "height": size.1,
        "title": title,
        "env": { "TERM": "xterm-256color" }
    });
    format!("{header}\n")
}

/// Frame `k` of an asciicast recording at `fps` frames a second, after `prev`: its event line,
/// the whole screen every [`FULL_FRAME_EVERY`] frames, else what changed since `prev`.
#[must_use]
pub fn cast_frame(k: usize, fps: f64, prev: Option<&Buffer>, frame: &Buffer) -> String {
    let data = match prev {
        Some(p) if !k.is_multiple_of(FULL_FRAME_EVERY) && p.area == frame.area => ansi_diff(p, frame),
        _ => ansi(frame),
    };
    let mut line = serde_json::json!([k as f64 / fps, "o", data]).to_string();
    line.push('\n');
    line
}

/// `frames` as an animated SVG, `fps` frames a second, looping.
#[must_use]
pub fn animated_svg(frames: &[Buffer], fps: f64) -> String {
    let n = frames.len();
    let mut out = String::new();
    for (k, f) in frames.iter().enumerate() {
        out.push_str(&svg_frame(k, n, fps, k.checked_sub(1).map(|p| &frames[p]), f));
    }
    out.push_str(SVG_END);
    out
}

/// What ends an animated SVG, after its last frame.
pub const SVG_END: &str = "</svg>\n";

/// Frame `k` of `n` of an animated SVG at `fps` frames a second, looping, after `prev`: the
/// SVG's head first (before frame 0), then the frame as a group shown from its step's time. A
/// whole frame every [`FULL_FRAME_EVERY`] (or without `prev`) is shown until the next whole
/// one; the frames between carry only the cells that changed since the frame before and stay
/// shown, each over the last, until then too: the static parts are drawn once a stretch.
/// [`SVG_END`] follows the last.
#[must_use]
pub fn svg_frame(k: usize, n: usize, fps: f64, prev: Option<&Buffer>, frame: &Buffer) -> String {
    let n = n.max(1);
    let dur = n as f64 / fps;
    let whole = k.is_multiple_of(FULL_FRAME_EVERY) || prev.is_none_or(|p| p.area != frame.area);
    let body = super::svg::body(frame, if whole { None } else { prev });
    let mut out = if k == 0 { super::svg::head(frame.area) } else { String::new() };
    let stretch_end = ((k / FULL_FRAME_EVERY + 1) * FULL_FRAME_EVERY).min(n).max(k + 1);
    let (from, to) = (k as f64 / n as f64, stretch_end as f64 / n as f64);
    let (values, times) = if k == 0 {
        ("visible;hidden".to_owned(), format!("0;{to:.6}"))
    } else {
        ("hidden;visible;hidden".to_owned(), format!("0;{from:.6};{to:.6}"))
    };
    let _ = writeln!(
        out,
        r#"<g class="frame" visibility="{}"><animate attributeName="visibility" values="{values}" keyTimes="{times}" dur="{dur:.3}s" calcMode="discrete" repeatCount="indefinite"/>{body}</g>"#,
        if k == 0 { "visible" } else { "hidden" },
    );
    out
}
