//! Presentation mode (`F`): the maze takes the whole screen but for one line of status at the
//! top (episode, rates, speed, stage) and one at the foot: the last update's equation while it
//! is shown, else how to leave. The keys and the training are the live screen's.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::Widget;

use super::panels::{grouped, rate_label};
use crate::tui::app::App;
use crate::tui::keymap::{Action, KeyMode};

/// The maze's part of a screen of `screen`.
#[must_use]
pub fn maze_area(screen: Rect) -> Rect {
    Rect { y: screen.y + 1, height: screen.height.saturating_sub(2), ..screen }
}

/// Draws presentation mode.
pub fn render(app: &App, area: Rect, buf: &mut Buffer) {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let p = &app.run.params;
    let episode = app.snap.as_ref().map_or(1, |s| s.counts.episodes + u64::from(s.counts.mid_episode));
    let state = if app.run.paused { "paused" } else { "running" };
    let stage = if app.run.stage == crate::live::trainer::Stage::Learning { "learning" } else { "operating" };
    let (name, e, speed) = (&app.maze.name, grouped(episode), rate_label(app.speed_per_sec()));
    let rates = format!("α {:.2} γ {:.2} ε {:.2}", p.alpha, p.gamma, p.epsilon.start);
    // the words that fit, none cut: the speed goes first, then the maze's name
    let forms = [
        format!(" {name} · episode {e} · {rates} · {speed} · {stage} · {state}"),
        format!(" {name} · episode {e} · {rates} · {stage} · {state}"),
        format!(" episode {e} · {rates} · {stage} · {state}"),
        format!(" episode {e} · {rates} · {state}"),
    ];
    let width = usize::from(area.width);
    let status =
        app.message.as_ref().map_or_else(|| super::panels::fitted(&forms, width, app.looks.ascii), |m| format!(" {m}"));
    super::ascii::line(app.looks.ascii, Line::styled(status, bold)).render(Rect { height: 1, ..area }, buf);
    super::maze::render(app, app.snap.as_deref(), maze_area(area), buf);
    let foot = if let Some(step) = app.snap.as_ref().and_then(|s| s.step.as_ref()) {
        format!(" {}", step.equation())
    } else {
        let keys = app.keymap.of(KeyMode::Live);
        format!(
            " {}",
            super::keys::hint(
                keys,
                &[
                    (Action::TogglePresentation, "leaves presentation"),
                    (Action::TogglePause, "runs"),
                    (Action::Step, "steps")
                ]
            )
        )
    };
    let foot = super::ascii::line(app.looks.ascii, Line::styled(foot, bold));
    foot.render(Rect { y: area.bottom() - 1, height: 1, ..area }, buf);
}
