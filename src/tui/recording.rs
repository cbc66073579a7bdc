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

/// The replay of episode `episode` of the run on `maze` with `params` and `seed`, as the screen
/// of `size` shows it after each of its steps.
///
/// # Errors
/// The maze cannot be trained on, the episode is not one the run reaches, or it is longer than
/// [`MAX_FRAMES`] steps.
pub fn frames(maze: &Maze, params: Params, seed: u64, episode: u64, size: (u16, u16)) -> anyhow::Result<Vec<Buffer>> {
    anyhow::ensure!(episode >= 1, "episodes count from 1");
    let mut worker = Worker::new(maze.clone(), params, seed)?;
    for _ in 0..episode {
        worker.apply(TrainerCmd::Episode);
    }
    worker.apply(TrainerCmd::SetPaused(true));
    worker.apply(TrainerCmd::Replay(ReplayCmd::Open(episode)));
    let mut app = App::new(maze.clone(), params, seed, Looks { ascii: false, color: true });
    app.screen = ratatui::layout::Size::new(size.0, size.1);
    app.mode = Mode::Replay;
    app.paused = true;
    let area = Rect::new(0, 0, size.0, size.1);
    let mut out = Vec::new();
    loop {
        worker.apply(TrainerCmd::Replay(ReplayCmd::Forward));
        let mut snap = worker.snapshot();
        // the one number that depends on the machine
        snap.steps_per_sec = 0.0;
        let info = snap.replay.clone();
        let Some(info) = info else { anyhow::bail!("episode {episode} cannot be replayed") };
        if out.len() as u64 == info.pos {
            break; // no step more: the episode's end was the last frame
        }
        app.receive(Box::new(snap));
        // the trainer's notices (a convergence long past) are not the replay's
        app.message = None;
        let mut buf = Buffer::empty(area);
        ratatui::widgets::Widget::render(&app, area, &mut buf);
        out.push(buf);
        if info.ended {
            break;
        }
        anyhow::ensure!(
            out.len() < MAX_FRAMES,
            "episode {episode} runs past {MAX_FRAMES} steps: a recording holds at most {MAX_FRAMES} frames (pick a later episode)"
        );
    }
    Ok(out)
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
            let cell = &buf[(x, y)];
            if cell.symbol().is_empty() {
                continue; // the blank half of a wide character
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
                last = Some(sgr);
            }
            // a full block is drawn in its colour (the SVG's rule), as a space on it
            out.push_str(if cell.symbol() == "█" { " " } else { cell.symbol() });
        }
    }
    out.push_str("\x1b[0m");
    out
}

/// `frames` as an asciicast v2 recording, `fps` frames a second, titled `title`.
#[must_use]
pub fn cast(frames: &[Buffer], fps: f64, title: &str) -> String {
    let (w, h) = frames.first().map_or((80, 24), |b| (b.area.width, b.area.height));
    let header = serde_json::json!({
        "version": 2,
        "width": w,
        "height": h,
        "title": title,
        "env": { "TERM": "xterm-256color" }
    });
    let mut out = format!("{header}\n");
    for (k, f) in frames.iter().enumerate() {
        let event = serde_json::json!([k as f64 / fps, "o", ansi(f)]);
        let _ = writeln!(out, "{event}");
    }
    out
}

/// `frames` as an animated SVG, `fps` frames a second, looping.
#[must_use]
pub fn animated_svg(frames: &[Buffer], fps: f64) -> String {
    let n = frames.len().max(1);
    let dur = n as f64 / fps;
    let mut body = String::new();
    let mut head = String::new();
    for (k, f) in frames.iter().enumerate() {
        let one = super::svg::screen(f);
        let (start, end) = (one.find('>').map_or(0, |i| i + 1), one.rfind("</svg>").unwrap_or(one.len()));
        if k == 0 {
            head = one[..start].to_owned();
        }
        // shown from its step's time to the next one's, hidden the rest of the loop
        let (from, to) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        let (values, times) = if k == 0 {
            ("visible;hidden".to_owned(), format!("0;{to:.6}"))
        } else {
            ("hidden;visible;hidden".to_owned(), format!("0;{from:.6};{to:.6}"))
        };
        let _ = writeln!(
            body,
            r#"<g class="frame" visibility="{}"><animate attributeName="visibility" values="{values}" keyTimes="{times}" dur="{dur:.3}s" calcMode="discrete" repeatCount="indefinite"/>{}</g>"#,
            if k == 0 { "visible" } else { "hidden" },
            &one[start..end]
        );
    }
    format!("{head}\n{body}</svg>\n")
}
