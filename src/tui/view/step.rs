//! The step panel: the last update as an equation with its numbers, why the move was taken,
//! the reward's parts, and the planning backups made from memory in that step.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

use crate::live::step::{StepView, arrow, num};

/// Rows a panel of `lines` wants in `width` columns (borders included, long lines wrapped), at
/// most `max`.
#[must_use]
pub fn height(lines: &[Line<'_>], width: u16, max: u16) -> u16 {
    let inner = usize::from(width.saturating_sub(2)).max(1);
    let rows: usize = lines.iter().map(|l| l.width().div_ceil(inner).max(1)).sum();
    ((rows + 2) as u16).min(max)
}

/// A panel of plain `lines`, the first bold.
#[must_use]
pub fn text_lines(lines: &[String]) -> Vec<Line<'static>> {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    lines
        .iter()
        .enumerate()
        .map(|(i, l)| if i == 0 { Line::styled(l.clone(), bold) } else { Line::raw(l.clone()) })
        .collect()
}

/// Draws a panel of `lines` titled `title`, wrapped.
pub fn render(lines: Vec<Line<'static>>, title: &str, area: Rect, buf: &mut Buffer) {
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(
            Block::bordered().title(format!(
                " {} ",
                super::panels::title_fitted(&[title.to_owned()], usize::from(area.width), false)
            )),
        )
        .render(area, buf);
}

/// The step panel's lines: the move, the update with its result, why the move, the reward's
/// parts, what comes next, the planning backups and the episode's end.
#[must_use]
pub fn lines(step: &StepView) -> Vec<Line<'static>> {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let mut target = step.target.map_or_else(String::new, |t| format!(", the target at {t}"));
    if step.pushed > 0 {
        target = format!(", pushed up {} by the wind{target}", step.pushed);
    }
    let mut lines = vec![
        Line::raw(format!(
            "step {}: robot {} → {}, move {} {}{target}",
            step.number,
            step.from,
            step.to,
            step.move_name(),
            arrow(step.action)
        )),
        // the equation second: a small screen shows at least the move and the backup
        Line::styled(step.equation(), bold),
    ];
    // an agent's value beside it, third: what the class checks
    lines.extend(step.agent_line().map(Line::raw));
    lines.extend([Line::raw(step.why()), Line::raw(reward_line(step))]);
    // improved's own rates named, after what every small screen shows
    lines.extend(step.rates_line().map(Line::raw));
    lines.push(Line::raw(step.next_line()));
    if let Some(q) = step.queue {
        lines.push(Line::raw(queue_line(&q, step.replayed.len())));
    } else if !step.replayed.is_empty() {
        lines.push(Line::raw(format!(
            "planning from memory: {} (highlighted on the maze)",
            crate::live::count(step.replayed.len() as u64, "backup")
        )));
    }
    let listed = 6;
    // one format for the list: three decimals when a change is below 0.1, so it shows
    let small = step.replayed.iter().take(listed).any(|r| r.new != r.old && (r.new - r.old).abs() < 0.1);
    let (decimals, scale) = if small { (3, 1000.0) } else { (2, 100.0) };
    for r in step.replayed.iter().take(listed) {
        let d = r.new - r.old;
        let v = |x: f64| crate::live::step::fixed(x, decimals);
        // the change between the two values as shown (rounded first), so they add up
        let shown = ((r.new * scale).round() - (r.old * scale).round()) / scale;
        let sign = if d < 0.0 { "−" } else { "+" };
        let change = match d {
            0.0 => String::from("unchanged"),
            _ if shown == 0.0 => format!("{sign}< {}", v(1.0 / scale)),
            _ => format!("{sign}{}", v(shown.abs())),
        };
        let why = r.priority.map_or_else(String::new, |p| format!(", |δ| {}", num(p)));
        lines.push(Line::raw(format!(
            "  Q({}, {}) {} → {} ({change}{why})",
            r.cell,
            arrow(r.action),
            v(r.old),
            v(r.new)
        )));
    }
    if step.replayed.len() > listed {
        lines.push(Line::raw(format!("  +{} more (all highlighted on the maze)", step.replayed.len() - listed)));
    }
    if let Some(ends) = step.ended {
        let line = if ends {
            format!("the episode ends {}", step.end_place())
        } else {
            "the episode is cut off (step cap)".into()
        };
        lines.push(Line::styled(line, bold));
    }
    lines
}

fn reward_line(step: &StepView) -> String {
    let total: f64 = step.parts.iter().map(|p| p.1).sum();
    let parts: Vec<String> = step.parts.iter().map(|(name, v)| format!("{name} {}", num(*v))).collect();
    let shaping = step.update.shaping;
    let shaped = if shaping == 0.0 { String::new() } else { format!("; shaping adds {}", num(shaping)) };
    format!("reward {} = {}{shaped}", num(total), parts.join(" + "))
}

/// Prioritized planning's line: the backups it made, and what is queued next.
fn queue_line(q: &crate::live::step::Queued, made: usize) -> String {
    let next = q.next.map_or_else(
        || String::from("the queue is empty"),
        |(cell, a, p)| format!("{} queued, next Q({cell}, {}) at |δ| {}", q.len, arrow(a), num(p)),
    );
    let made = crate::live::count(made as u64, "backup");
    format!("planning by priority: {made}, the largest |δ| first (highlighted); {next}")
}
