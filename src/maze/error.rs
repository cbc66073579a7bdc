//! A maze that cannot be used, with where and why.

/// Where in a file a problem is: 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub col: usize,
}

impl Location {
    /// The location of byte `offset` in `src` (clamped to the text, and to a char boundary).
    #[must_use]
    pub fn of_offset(src: &str, offset: usize) -> Self {
        let mut offset = offset.min(src.len());
        while !src.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &src[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let col = before[line_start..].chars().count() + 1;
        Self { line, col }
    }
}

/// Why a maze file cannot be used. Shown as `PATH:LINE:COL: message`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct MazeError {
    /// The file (or built-in name) it came from.
    pub path: String,
    /// Where in the file, when known.
    pub location: Option<Location>,
    /// What is wrong.
    pub message: String,
}

impl MazeError {
    /// An error at a location.
    pub fn at(path: &str, location: Location, message: impl Into<String>) -> Self {
        Self { path: path.to_owned(), location: Some(location), message: message.into() }
    }

    /// An error about the file as a whole (cannot read it, say).
    pub fn whole(path: &str, message: impl Into<String>) -> Self {
        Self { path: path.to_owned(), location: None, message: message.into() }
    }
}

impl std::fmt::Display for MazeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.location {
            Some(Location { line, col }) => write!(f, "{}:{line}:{col}: {}", self.path, self.message),
            None => write!(f, "{}: {}", self.path, self.message),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_map_to_lines_and_columns() {
        let src = "ab\ncdé\nf";
        assert_eq!(Location::of_offset(src, 0), Location { line: 1, col: 1 });
        assert_eq!(Location::of_offset(src, 3), Location { line: 2, col: 1 });
        assert_eq!(Location::of_offset(src, 7), Location { line: 2, col: 4 });
        assert_eq!(Location::of_offset(src, 8), Location { line: 3, col: 1 });
        // inside the two bytes of 'é' rounds down to it
        assert_eq!(Location::of_offset(src, 6), Location { line: 2, col: 3 });
        assert_eq!(Location::of_offset(src, 999), Location { line: 3, col: 2 });
    }
}
