//! What every mode shows of its keys, made from its keymap: the key bar, the help overlay,
//! and the hints of questions and views (`Enter replays, Esc cancels`).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};

use crate::tui::keymap::{Action, ModeKeys};

/// The key bar's spans: each key (reversed) with its short name; `extra` pairs of actions
/// (down, up) follow with their names (`a/A α`). Entries that do not fit `width` columns (as
/// drawn, spelled out with `--ascii`) are left out whole, the last first, help and quit kept
/// longest: a bar is never cut inside an entry.
#[must_use]
pub fn bar(keys: &ModeKeys, pairs: &[(Action, Action, &str)], ascii: bool, width: u16) -> Line<'static> {
    // each entry: its spans, its width, and whether it is kept to the last
    let mut entries: Vec<(Vec<Span<'static>>, bool)> = keys
        .bar_entries()
        .map(|(action, label, name)| {
            let spans = vec![
                Span::raw(" "),
                Span::styled(label, Style::default().add_modifier(Modifier::REVERSED)),
                Span::raw(format!(" {name} ")),
            ];
            (spans, matches!(action, Action::Help | Action::Quit))
        })
        .collect();
    for &(down, up, name) in pairs {
        let (d, u) = (keys.main_keys(down), keys.main_keys(up));
        if !d.is_empty() || !u.is_empty() {
            entries.push((vec![Span::raw(format!(" {d}/{u} {name}"))], false));
        }
    }
    let mut entries: Vec<(Vec<Span<'static>>, usize, bool)> = entries
        .into_iter()
        .map(|(spans, keep)| {
            let spans = super::ascii::line(ascii, Line::from(spans)).spans;
            let w = spans.iter().map(|s| s.content.chars().count()).sum();
            (spans, w, keep)
        })
        .collect();
    // the last entry's trailing blank may fall off the edge
    let drawn = |e: &[(Vec<Span<'static>>, usize, bool)]| {
        let trailing = e.last().is_some_and(|(s, _, _)| s.last().is_some_and(|s| s.content.ends_with(' ')));
        e.iter().map(|(_, w, _)| w).sum::<usize>() - usize::from(trailing)
    };
    while drawn(&entries) > usize::from(width) {
        let drop = entries.iter().rposition(|(_, _, keep)| !keep).unwrap_or(entries.len() - 1);
        entries.remove(drop);
    }
    Line::from(entries.into_iter().flat_map(|(spans, _, _)| spans).collect::<Vec<_>>())
}

/// A hint: each action's keys and what it does here, as `Enter replays, Esc cancels`.
#[must_use]
pub fn hint(keys: &ModeKeys, what: &[(Action, &str)]) -> String {
    what.iter()
        .map(|&(a, does)| (keys.main_keys(a), does))
        .filter(|(k, _)| !k.is_empty())
        .map(|(k, does)| format!("{k} {does}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The help overlay: every key of the mode with what it does (two columns when one does not
/// fit), and `extra` lines after them (the mouse).
pub fn help(keys: &ModeKeys, title: &str, extra: &[(&str, &str)], ascii: bool, area: Rect, buf: &mut Buffer) {
    let spell = |t: &str| if ascii { super::ascii::spell(t).into_owned() } else { t.to_owned() };
    let mut entries: Vec<(String, String)> = keys.help_lines().map(|(k, h)| (spell(&k), spell(h))).collect();
    entries.extend(extra.iter().map(|&(k, h)| (spell(k), spell(h))));
    let key_w = entries.iter().map(|(k, _)| k.chars().count()).max().unwrap_or(0).min(12);
    let help_w = entries.iter().map(|(_, h)| h.chars().count()).max().unwrap_or(0);
    // as many columns as the height needs; each cell cut to the width there is
    let fit_rows = usize::from(area.height.saturating_sub(2)).max(1);
    let columns = entries.len().div_ceil(fit_rows).max(1);
    let rows = entries.len().div_ceil(columns).max(1);
    let room = (usize::from(area.width.saturating_sub(2)) + 1) / columns;
    let one = (key_w + 2 + help_w).min(room.saturating_sub(1)).max(1);
    let cells: Vec<String> = entries
        .iter()
        .map(|(k, h)| format!("{k:>key_w$}  {h:<help_w$}").chars().take(one).collect::<String>())
        .map(|c| format!("{c:<one$}"))
        .collect();
    let lines: Vec<Line> = (0..rows)
        .map(|r| Line::from(cells.iter().skip(r).step_by(rows).cloned().collect::<Vec<_>>().join(" ")))
        .collect();
    let w = (one * columns + columns - 1 + 2) as u16;
    let popup = super::popup(area, w, rows as u16 + 2);
    Clear.render(popup, buf);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(Span::styled(format!(" {title} (any key closes) "), Style::default().add_modifier(Modifier::BOLD)));
    Paragraph::new(lines).block(block).render(popup, buf);
}
