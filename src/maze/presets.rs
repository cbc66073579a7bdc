//! The built-in mazes: every file shipped in `mazes/`, compiled in so that the binary works from
//! any directory.

use super::{Maze, format};
use crate::files::FileError;
use crate::world::{World, WorldError};

/// The name of the maze used when none is given.
pub const DEFAULT: &str = "open";

/// `(name, TOML source)` of every built-in maze; the paper's five first.
pub const BUILTIN: &[(&str, &str)] = &[
    ("open", include_str!("../../mazes/open.toml")),
    ("close", include_str!("../../mazes/close.toml")),
    ("random", include_str!("../../mazes/random.toml")),
    ("zigzag-close", include_str!("../../mazes/zigzag-close.toml")),
    ("zigzag-open", include_str!("../../mazes/zigzag-open.toml")),
    ("moving-obstacles", include_str!("../../mazes/moving-obstacles.toml")),
    ("moving-target", include_str!("../../mazes/moving-target.toml")),
    ("evading-target", include_str!("../../mazes/evading-target.toml")),
    ("wandering-target", include_str!("../../mazes/wandering-target.toml")),
    ("trap", include_str!("../../mazes/trap.toml")),
    ("guard", include_str!("../../mazes/guard.toml")),
    ("parked", include_str!("../../mazes/parked.toml")),
    ("crossing", include_str!("../../mazes/crossing.toml")),
    ("open-dynamic", include_str!("../../mazes/open-dynamic.toml")),
    ("close-dynamic", include_str!("../../mazes/close-dynamic.toml")),
    ("random-dynamic", include_str!("../../mazes/random-dynamic.toml")),
    ("cliff", include_str!("../../mazes/cliff.toml")),
    ("exits", include_str!("../../mazes/exits.toml")),
    ("aima-4x3", include_str!("../../mazes/aima-4x3.toml")),
    ("dyna-maze", include_str!("../../mazes/dyna-maze.toml")),
    ("windy", include_str!("../../mazes/windy.toml")),
];

/// The paper's five environments (its Fig. 3).
pub const PAPER: &[&str] = &["close", "open", "random", "zigzag-close", "zigzag-open"];

/// The names of the built-in mazes.
pub fn names() -> impl Iterator<Item = &'static str> {
    BUILTIN.iter().map(|(n, _)| *n)
}

/// A built-in maze by name, or `None`.
#[must_use]
pub fn builtin(name: &str) -> Option<Result<Maze, FileError>> {
    let (_, src) = BUILTIN.iter().find(|(n, _)| *n == name)?;
    Some(format::parse(src, &format!("<built-in {name}>"), name))
}

/// The built-in maze `name`, for code and tests that name one of them.
///
/// # Panics
/// If `name` is not a built-in or does not read: a fault of this build, which the tests of
/// every built-in hold.
#[must_use]
#[track_caller]
pub fn named(name: &str) -> Maze {
    match builtin(name) {
        Some(Ok(maze)) => maze,
        Some(Err(e)) => panic!("the built-in maze {name} does not read: {e}"),
        None => panic!("no built-in maze is called {name}"),
    }
}

/// Loads a maze from a file path or a built-in name: a file that exists wins, then a built-in
/// of that name.
///
/// # Errors
/// A file that cannot be read or used, or a name that is neither a file nor built in.
pub fn load(spec: &str) -> Result<Maze, FileError> {
    let (src, name, path) = source(spec)?;
    format::parse(&src, &path, &name)
}

/// Loads a maze as [`load`] does and compiles it into a world, so that an unreachable target
/// is reported at its `G`, and a table too large at the map.
///
/// # Errors
/// As [`load`], and a maze the world cannot be built from.
pub fn load_usable(spec: &str) -> Result<(Maze, World), FileError> {
    let (src, name, path) = source(spec)?;
    let (maze, spans) = format::parse_located(&src, &path, &name)?;
    match World::new(&maze) {
        Ok(world) => Ok((maze, world)),
        Err(e @ WorldError::Unreachable { .. }) => Err(FileError::at(&path, spans.target, e.to_string())),
        Err(e) => Err(FileError::at(&path, spans.map, e.to_string())),
    }
}

/// The text of a maze file or a built-in, its default name, and how errors name it. A
/// built-in's name is the built-in, even where a file or folder of that name is here, unless
/// the argument has a `/` or ends in `.toml` (`./cliff`, `cliff.toml` are files).
fn source(spec: &str) -> Result<(String, String, String), FileError> {
    let path = std::path::Path::new(spec);
    let file_like = spec.contains('/') || path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let builtin = BUILTIN.iter().any(|(n, _)| *n == spec);
    if (file_like || !builtin) && std::fs::symlink_metadata(path).is_ok() {
        let bytes = crate::files::read_bounded(path, crate::files::MAX_MAZE)
            .map_err(|e| FileError::whole(spec, format!("cannot read: {e}")))?;
        let stem = path.file_stem().map_or_else(|| spec.to_owned(), |s| s.to_string_lossy().into_owned());
        return match String::from_utf8(bytes) {
            Ok(src) => Ok((src, stem, spec.to_owned())),
            Err(e) => Err(format::parse_bytes(e.as_bytes(), spec, &stem)
                .err()
                .unwrap_or_else(|| FileError::whole(spec, "not UTF-8 text"))),
        };
    }
    if let Some((name, src)) = BUILTIN.iter().find(|(n, _)| *n == spec) {
        Ok(((*src).to_owned(), (*name).to_owned(), format!("<built-in {name}>")))
    } else {
        let known: Vec<&str> = names().collect();
        Err(FileError::whole(
            spec,
            format!("no such file, and no built-in maze of that name (built-ins: {})", known.join(", ")),
        ))
    }
}
