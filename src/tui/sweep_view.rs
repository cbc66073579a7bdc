//! The α × γ sweep view: the grid for the current maze, filled in as cells finish on a thread
//! of their own; Enter loads the selected cell's α and γ into the live screen.

use std::sync::mpsc::{Receiver, channel};

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget};

use qmaze::learn::Params;
use qmaze::maze::Maze;
use qmaze::sweep::{self, Cell};

/// The α of the view's columns.
pub const ALPHAS: [f64; 10] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
/// The γ of the view's rows (the paper's range).
pub const GAMMAS: [f64; 7] = [0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0];
/// Seeds per cell in the view (a quick look; `qmaze sweep` for more).
pub const SEEDS: u64 = 3;

/// The grid and what of it has finished.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepView {
    /// Finished cells, row by row (rows γ, columns α).
    pub cells: Vec<Option<Cell>>,
    /// The selected (row, column).
    pub selected: (usize, usize),
}

impl Default for SweepView {
    fn default() -> Self {
        Self { cells: vec![None; ALPHAS.len() * GAMMAS.len()], selected: (GAMMAS.len() - 2, 2) }
    }
}

impl SweepView {
    /// Moves the selection.
    pub fn select(&mut self, drow: i64, dcol: i64) {
        let r = (self.selected.0 as i64 + drow).clamp(0, GAMMAS.len() as i64 - 1);
        let c = (self.selected.1 as i64 + dcol).clamp(0, ALPHAS.len() as i64 - 1);
        self.selected = (r as usize, c as usize);
    }

    /// The selected cell's (α, γ).
    #[must_use]
    pub fn rates(&self) -> (f64, f64) {
        (ALPHAS[self.selected.1], GAMMAS[self.selected.0])
    }

    /// Cells finished.
    #[must_use]
    pub fn done(&self) -> usize {
        self.cells.iter().filter(|c| c.is_some()).count()
    }
}

/// Starts the sweep of `maze` on a thread: each finished cell arrives as `(index, cell)`.
pub fn start(maze: Maze, base: Params) -> Receiver<(usize, Cell)> {
    let (tx, rx) = channel();
    std::thread::spawn(move || {
        for (r, &g) in GAMMAS.iter().enumerate() {
            for (c, &a) in ALPHAS.iter().enumerate() {
                let Ok(s) = sweep::run(&maze, base, &[a], &[g], SEEDS, 1) else { return };
                if tx.send((r * ALPHAS.len() + c, s.cells[0].clone())).is_err() {
                    return; // the view was closed
                }
            }
        }
    });
    rx
}

/// Draws the view over `area`.
pub fn render(v: &SweepView, color: bool, area: Rect, buf: &mut Buffer) {
    let cw = 7u16;
    let w = (8 + cw * ALPHAS.len() as u16 + 2).min(area.width);
    let h = (GAMMAS.len() as u16 + 6).min(area.height);
    let popup = Rect { x: area.x + (area.width - w) / 2, y: area.y + (area.height - h) / 2, width: w, height: h };
    let episodes: Vec<Option<u64>> =
        v.cells.iter().map(|c| c.as_ref().filter(|c| c.converged > 0.0).map(|c| c.episodes)).collect();
    let shades = crate::palette::fewer_is_lighter(&episodes);
    let mut lines = vec![Line::from(format!(
        "median episodes over {SEEDS} seeds ({}/{} done); Enter loads α, γ",
        v.done(),
        v.cells.len()
    ))];
    let mut head = vec![Span::raw("  γ \\ α ")];
    head.extend(ALPHAS.iter().map(|a| Span::raw(format!("{a:^7}"))));
    lines.push(Line::from(head));
    for (r, g) in GAMMAS.iter().enumerate() {
        let mut spans = vec![Span::raw(format!("{g:>6}  "))];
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
    lines.push(Line::from(format!("selected: α {a}, γ {g}   (arrows move, Esc closes)")));
    Clear.render(popup, buf);
    let block = Block::default().borders(Borders::ALL).title(" α × γ sweep of this maze ");
    Paragraph::new(lines).block(block).render(popup, buf);
}
