//! `--ascii`: no character outside ASCII on any screen, and no change of meaning. Text is
//! spelled out before it is laid out ([`text`]: `<-` for ←, `->` for →, `>=` for ≥, `alpha` for
//! α, `Q(lambda)` for Q(λ)), so that it wraps at its real width; then the drawn screen's
//! remaining symbols, one character each, are replaced by ASCII ones ([`asciify`]): box lines by
//! `+ - |`, the maze's arrows by `^ v < >` (one a cell, as in CS188's grid world), curves' dots by
//! `*`, shading by `. : #`; anything else left becomes `?`, so a new glyph can never slip
//! through.

use std::borrow::Cow;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span, Text};

/// The spelled-out ASCII of a character of text, where one character would change the meaning
/// (an arrow read as an inequality, ≥ as >) or lose it (a Greek letter).
const fn spelled(c: char) -> Option<&'static str> {
    Some(match c {
        '←' => "<-",
        '→' => "->",
        '≥' => ">=",
        '≤' => "<=",
        'α' => "alpha",
        'γ' => "gamma",
        'ε' => "epsilon",
        'λ' => "lambda",
        'δ' => "delta",
        'Δ' => "Delta",
        'θ' => "theta",
        '…' => "...",
        '±' => "+/-",
        '↔' => "<->",
        'Φ' => "Phi",
        'φ' => "phi",
        'π' => "pi",
        'Σ' => "Sum",
        '≈' => "~",
        '∞' => "inf",
        '²' => "^2",
        '⁴' => "^4",
        '⁶' => "^6",
        _ => return None,
    })
}

/// `s` spelled out in ASCII where a character stands for more (see `spelled`); the rest is
/// left to [`asciify`].
#[must_use]
pub fn spell(s: &str) -> Cow<'_, str> {
    if s.is_ascii() || !s.chars().any(|c| spelled(c).is_some()) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    // a product of two letters keeps a sign between them
    let s = s.replace("γλ", "γ*λ");
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match spelled(c) {
            Some(t) => {
                out.push_str(t);
                // an arrow before a number keeps apart from its sign: `<- -12.8`, not `<--12.8`
                if matches!(c, '←' | '→') && chars.peek().is_some_and(|n| n.is_ascii_digit() || matches!(n, '-' | '−'))
                {
                    out.push(' ');
                }
            }
            None => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// `s` spelled out in ASCII when `ascii`, else as it is.
#[must_use]
pub fn spell_if(ascii: bool, s: &str) -> String {
    if ascii { spell(s).into_owned() } else { s.to_owned() }
}

/// `text` spelled out in ASCII when `ascii` (each span's content; styles kept).
#[must_use]
pub fn text<'a>(ascii: bool, text: impl Into<Text<'a>>) -> Text<'a> {
    let mut text = text.into();
    if ascii {
        for line in &mut text.lines {
            spell_line(line);
        }
    }
    text
}

/// `line` spelled out in ASCII when `ascii`.
#[must_use]
pub fn line(ascii: bool, mut line: Line<'_>) -> Line<'_> {
    if ascii {
        spell_line(&mut line);
    }
    line
}

fn spell_line(line: &mut Line<'_>) {
    for span in &mut line.spans {
        if let Cow::Owned(s) = spell(&span.content) {
            *span = Span::styled(s, span.style);
        }
    }
}

/// The ASCII stand-in of a character.
#[must_use]
#[allow(clippy::match_same_arms, reason = "an arm for each kind of glyph, as a reader looks them up")]
pub fn ascii_of(c: char) -> char {
    match c {
        ' '..='~' => c,
        '─' | '━' | '═' | '╌' | '┄' => '-',
        '│' | '┃' | '║' | '╎' | '┆' | '┊' | '▏' | '▕' => '|',
        '┌' | '┐' | '└' | '┘' | '├' | '┤' | '┬' | '┴' | '┼' | '╭' | '╮' | '╯' | '╰' | '╔' | '╗' | '╚' | '╝' => {
            '+'
        }
        'α' => 'a',
        'γ' => 'g',
        'ε' => 'e',
        'Δ' | 'δ' => 'd',
        'θ' => 't',
        '↑' | '▲' => '^',
        '↓' | '▼' => 'v',
        '←' | '◀' => '<',
        '→' | '▶' => '>',
        '−' | '–' | '—' => '-',
        '≥' => '>',
        '≤' => '<',
        '×' => 'x',
        '±' => '+',
        '…' | '·' | '░' => '.',
        '•' | '◆' | '∙' => '*',
        '●' => '@',
        '◎' => 'G',
        '■' => 'O',
        '▒' => ':',
        '█' | '▓' | '▄' | '▀' | '▌' | '▐' => '#',
        '′' | '’' | '‘' => '\'',
        '“' | '”' => '"',
        '✓' => 'v',
        '✗' => 'x',
        'é' => 'e',
        '\u{2800}' | '\u{a0}' => ' ',
        '\u{2801}'..='\u{28ff}' => '*',
        _ => '?',
    }
}

/// Replaces every symbol of `area` in `buf` by its ASCII stand-in.
pub fn asciify(buf: &mut Buffer, area: Rect) {
    for y in area.top()..area.bottom() {
        for x in area.left()..area.right() {
            let cell = &mut buf[(x, y)];
            let symbol = cell.symbol();
            if !symbol.is_ascii() {
                let s: String = symbol.chars().map(ascii_of).collect();
                cell.set_symbol(&s);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::style::Style;

    #[test]
    fn text_is_spelled_out_where_one_character_would_change_the_meaning() {
        assert_eq!(spell("Q((0, 0), ←) ← 0.00"), "Q((0, 0), <-) <- 0.00");
        assert_eq!(spell("draw 0.812 ≥ ε 0.10, Q(λ), α′ γ′"), "draw 0.812 >= epsilon 0.10, Q(lambda), alpha′ gamma′");
        assert_eq!(spell("γλ 0.50"), "gamma*lambda 0.50");
        assert_eq!(spell("↑−12.2 ←−12.8 →3"), "↑−12.2 <- −12.8 -> 3");
        assert!(matches!(spell("plain"), Cow::Borrowed(_)));
        let line = line(true, Line::from(vec![Span::raw("a "), Span::styled("α", Style::default().bold())]));
        assert_eq!(line.spans[1].content, "alpha");
        assert!(line.spans[1].style.add_modifier.contains(ratatui::style::Modifier::BOLD));
    }
}
