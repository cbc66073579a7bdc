//! What a message shows of a value it was given: a number as short as it reads (`1e300`, not
//! its 301 digits), a text cut at [`MAX_CHARS`] characters.

/// The most characters of a given text a message repeats.
pub const MAX_CHARS: usize = 24;

/// `v` as a message shows it: as Rust prints it where that is short, else in scientific
/// notation (`1e300`, `-2.5e-12`).
#[must_use]
pub fn number(v: f64) -> String {
    let plain = v.to_string();
    if plain.len() <= 12 { plain } else { format!("{v:e}") }
}

/// `s` as a message repeats it: whole up to [`MAX_CHARS`] characters, else cut with `…`.
#[must_use]
pub fn text(s: &str) -> String {
    if s.chars().count() <= MAX_CHARS {
        s.to_owned()
    } else {
        format!("{}…", s.chars().take(MAX_CHARS).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_texts_are_shown_short() {
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(1000.0), "1000");
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(-2.5e-12), "-2.5e-12");
        assert_eq!(number(f64::NAN), "NaN");
        assert_eq!(text("12"), "12");
        assert_eq!(text(&"9".repeat(309)), format!("{}…", "9".repeat(24)));
    }
}
