//! Draws the α × γ sweep view (its grid is [`crate::live::sweep_grid`]).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};

use crate::live::sweep_grid::{ALPHAS, GAMMAS, SEEDS, SweepView};
use crate::tui::keymap::{Action, ModeKeys};
use crate::tui::view::keys::hint;

/// Draws the view over `area`.
pub fn render(v: &SweepView, keys: &ModeKeys, looks: crate::tui::app::Looks, area: Rect, buf: &mut Buffer) {
    let (color, ascii) = (looks.color, looks.ascii);
    let cw = 7u16;
    // the corner names the axes (spelled out with --ascii, the rows' labels as wide)
    let corner = crate::tui::view::ascii::spell_if(ascii, "  γ \\ α ");
    let lw = corner.chars().count();
    let popup = crate::tui::view::popup(area, lw as u16 + cw * ALPHAS.len() as u16 + 2, GAMMAS.len() as u16 + 6);
    let episodes: Vec<Option<u64>> =
        v.cells.iter().map(|c| c.as_ref().filter(|c| c.converged > 0.0).map(|c| c.episodes)).collect();
    let shades = crate::palette::fewer_is_lighter(&episodes);
    let mut lines = vec![Line::from(format!(
        "median episodes over {SEEDS} seeds ({}/{} done); {}",
        v.done(),
        v.cells.len(),
        hint(keys, &[(Action::Choose, "loads α, γ")])
    ))];
    let mut head = vec![Span::raw(corner)];
    head.extend(ALPHAS.iter().map(|a| Span::raw(format!("{a:^7}"))));
    lines.push(Line::from(head));
    for (r, g) in GAMMAS.iter().enumerate() {
        let mut spans = vec![Span::raw(format!("{g:>w$}  ", w = lw - 2))];
        for c in 0..ALPHAS.len() {
            let cell = &v.cells[r * ALPHAS.len() + c];
            let (text, mut style) = match cell {
                None => ("  …".to_owned(), Style::default()),
                Some(c) if c.converged == 0.0 => (" none".to_owned(), Style::default().fg(Color::Gray)),
                Some(cell) => {
                    let style = match shades[r * ALPHAS.len() + c] {
                        Some(rgb @ (red, green, blue)) if color => {
                            let ink = if crate::palette::is_light(rgb) { Color::Black } else { Color::White };
                            Style::default().bg(Color::Rgb(red, green, blue)).fg(ink)
                        }
                        _ => Style::default(),
                    };
                    (format!("{:>6}", cell.episodes), style)
                }
            };
            if (r, c) == v.selected {
                style = style.add_modifier(Modifier::REVERSED | Modifier::BOLD);
            }
            spans.push(Span::styled(format!("{text:<7}"), style));
        }
        lines.push(Line::from(spans));
    }
    let (a, g) = v.rates();
    lines.push(Line::from(format!(
        "selected: α {a}, γ {g}   ({})",
        hint(keys, &[(Action::Choose, "loads"), (Action::Close, "closes")])
    )));
    Clear.render(popup, buf);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(crate::tui::view::ascii::spell_if(ascii, " α × γ sweep of this maze "));
    Paragraph::new(super::view::ascii::text(ascii, lines)).block(block).render(popup, buf);
}
