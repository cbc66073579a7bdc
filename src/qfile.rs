//! Saved Q-tables: a small binary file that carries the maze's shape and a format version.
//!
//! Layout (little-endian): the 8 bytes `QMAZE-Q\0`, `u32` version, `u32` width, `u32` height,
//! `u32` target cells, `u64` states, (version 2) the `u64` fingerprint of the maze it was
//! learned on ([`maze_fingerprint`]: its map and its rules), then `states × 4` `f64` values,
//! row by row. Version 1 files (no fingerprint) are still read, checked by their shape only.
//! Files are written beside their target and renamed into place ([`crate::files`]), so a
//! failed save never leaves half a file.

use std::path::Path;

use crate::files::FileError;

use crate::learn::QTable;
use crate::world::World;

const MAGIC: &[u8; 8] = b"QMAZE-Q\0";
/// The format version written.
pub const VERSION: u32 = 2;
/// The header of version 1, without the fingerprint.
const HEADER_V1: usize = 8 + 4 * 4 + 8;
/// The header written.
const HEADER: usize = HEADER_V1 + 8;

/// The shape a table was saved for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shape {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Cells the target can be in.
    pub target_cells: u32,
    /// The fingerprint of the maze it was learned on (none in a version 1 file).
    pub maze: Option<u64>,
}

/// A fingerprint of what a Q-table's values mean: the maze's size, walls, special cells, start,
/// the target's cells and motion, the rewards, the slip and what a hazard does (FNV-1a over
/// them, the same on every machine). Two mazes of the same size with other walls or rules have
/// different fingerprints (but for a collision one in 2⁶⁴).
#[must_use]
pub fn maze_fingerprint(world: &World) -> u64 {
    let maze = world.maze();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for v in [maze.width(), maze.height(), maze.index(maze.start), world.target_cells()] {
        eat(&(v as u64).to_le_bytes());
    }
    eat(&(world.target_start() as u64).to_le_bytes());
    eat(maze.target.motion.name().as_bytes());
    for (i, &wall) in maze.walls().iter().enumerate() {
        let kind = maze.kinds().get(i).map_or(0, |&k| k as u8);
        eat(&[u8::from(wall) | kind << 1]);
    }
    let r = maze.rewards;
    for v in [r.step, r.bump, r.collision, r.goal, r.hazard, r.exit, maze.slip] {
        eat(&v.to_bits().to_le_bytes());
    }
    eat(maze.on_hazard.name().as_bytes());
    // the mazes without wind keep the fingerprint they had before it
    if maze.windy() {
        for &w in &maze.wind {
            eat(&w.to_le_bytes());
        }
        eat(&[u8::from(maze.wind_noise)]);
    }
    h
}

/// Encodes a table for `world`.
#[must_use]
pub fn encode(world: &World, q: &QTable) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER + q.states() * 32);
    out.extend_from_slice(MAGIC);
    for v in [VERSION, to_u32(world.width()), to_u32(world.maze().height()), to_u32(world.target_cells())] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&(q.states() as u64).to_le_bytes());
    out.extend_from_slice(&maze_fingerprint(world).to_le_bytes());
    for v in q.rows().iter().flatten() {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

fn to_u32(v: usize) -> u32 {
    u32::try_from(v).unwrap_or(u32::MAX)
}

/// Decodes a table; `path` names it in errors.
///
/// # Errors
/// Not a Q-table file, another version, or damaged.
pub fn decode(bytes: &[u8], path: &str) -> Result<(Shape, QTable), FileError> {
    let bad = |why: &str| FileError::whole(path, why);
    let (shape, states, header) = decode_header(bytes, path)?;
    let body = &bytes[header..];
    let wanted = states.checked_mul(32);
    if Some(body.len() as u64) != wanted {
        return Err(bad(&format!(
            "the file holds {} bytes of values, {} expected: it is damaged",
            body.len(),
            wanted.map_or_else(|| String::from("more than can be"), |w| w.to_string())
        )));
    }
    let mut rows = Vec::with_capacity(usize::try_from(states).unwrap_or(0));
    for chunk in body.chunks_exact(32) {
        let mut row = [0.0; 4];
        for (v, b) in row.iter_mut().zip(chunk.chunks_exact(8)) {
            let mut a = [0u8; 8];
            a.copy_from_slice(b);
            *v = f64::from_le_bytes(a);
        }
        if row.iter().any(|v| !v.is_finite()) {
            return Err(bad("the table holds a value that is not a finite number"));
        }
        rows.push(row);
    }
    Ok((shape, QTable::from_rows(rows)))
}

/// The header of a Q-table file: its shape, its states and the header's length.
///
/// # Errors
/// Not a Q-table, a version this qmaze does not read, or states that do not match the shape.
fn decode_header(bytes: &[u8], path: &str) -> Result<(Shape, u64, usize), FileError> {
    let bad = |why: &str| FileError::whole(path, why);
    if bytes.len() < HEADER_V1 || &bytes[..8] != MAGIC {
        return Err(bad("not a qmaze Q-table file"));
    }
    let u32_at = |i: usize| u32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let u64_at = |i: usize| {
        let mut n = [0u8; 8];
        n.copy_from_slice(&bytes[i..i + 8]);
        u64::from_le_bytes(n)
    };
    let version = u32_at(8);
    let header = match version {
        1 => HEADER_V1,
        VERSION if bytes.len() >= HEADER => HEADER,
        VERSION => return Err(bad("not a qmaze Q-table file")),
        _ => return Err(bad(&format!("Q-table format version {version}; this qmaze reads versions 1 and {VERSION}"))),
    };
    let maze = (version == VERSION).then(|| u64_at(HEADER_V1));
    let shape = Shape { width: u32_at(12), height: u32_at(16), target_cells: u32_at(20), maze };
    let states = u64_at(24);
    let expect = u64::from(shape.width)
        .checked_mul(u64::from(shape.height))
        .and_then(|c| c.checked_mul(u64::from(shape.target_cells)));
    if Some(states) != expect || states == 0 {
        return Err(bad(&format!("the header says {states} states for a {}x{} maze", shape.width, shape.height)));
    }
    Ok((shape, states, header))
}

/// Checks that a decoded table fits `world`.
///
/// # Errors
/// The shapes differ.
pub fn check_fits(shape: Shape, world: &World, path: &str) -> Result<(), FileError> {
    let maze = world.maze();
    if shape.width as usize == maze.width()
        && shape.height as usize == maze.height()
        && shape.target_cells as usize == world.target_cells()
    {
        return match shape.maze {
            Some(f) if f != maze_fingerprint(world) => Err(FileError::whole(
                path,
                format!(
                    "the Q-table was learned on another {} x {} maze (its walls, cells or rules differ from {}'s)",
                    maze.width(),
                    maze.height(),
                    maze.name
                ),
            )),
            _ => Ok(()),
        };
    }
    Err(FileError::whole(
        path,
        format!(
            "the Q-table is for a {} x {} maze with {} target cell(s), this maze is {} x {} with {}",
            shape.width,
            shape.height,
            shape.target_cells,
            maze.width(),
            maze.height(),
            world.target_cells()
        ),
    ))
}

/// Saves a table for `world` to `path`.
///
/// # Errors
/// Any I/O failure.
pub fn save(path: &Path, world: &World, q: &QTable) -> Result<(), FileError> {
    crate::files::write_atomic(path, &encode(world, q))
        .map_err(|error| FileError::whole(&path.display().to_string(), error.to_string()))
}

/// Loads a table from `path` and checks it fits `world`.
///
/// # Errors
/// Unreadable, not a table, damaged, or for another shape.
pub fn load(path: &Path, world: &World) -> Result<QTable, FileError> {
    let name = path.display().to_string();
    // a table's size follows from its shape: the world's, at most
    let limit = (world.states() as u64).saturating_mul(32).saturating_add(HEADER as u64);
    let bytes = crate::files::read_bounded(path, limit.max(HEADER as u64)).map_err(|error| {
        // a table of a larger maze is over this one's limit: its header says whose it is
        crate::files::read_head(path, HEADER as u64)
            .ok()
            .and_then(|head| decode_header(&head, &name).ok())
            .and_then(|(shape, _, _)| check_fits(shape, world, &name).err())
            .unwrap_or_else(|| FileError::whole(&name, error.to_string()))
    })?;
    let (shape, q) = decode(&bytes, &name)?;
    check_fits(shape, world, &name)?;
    Ok(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::presets;

    fn world(name: &str) -> World {
        World::new(&presets::named(name)).expect("world")
    }

    #[test]
    fn round_trip_keeps_every_value() {
        let w = world("open");
        let mut q = QTable::new(w.states());
        q.set(5, 2, -1.25);
        q.set(200, 3, 7.5e-300);
        let (shape, back) = decode(&encode(&w, &q), "t").expect("decodes");
        assert_eq!(back, q);
        assert!(check_fits(shape, &w, "t").is_ok());
    }

    #[test]
    fn damage_and_mismatch_are_clear_errors() {
        let w = world("open");
        let bytes = encode(&w, &QTable::new(w.states()));
        let cut = decode(&bytes[..bytes.len() - 3], "t").unwrap_err().to_string();
        assert!(cut.contains("damaged"), "{cut}");
        assert!(decode(b"hello", "t").unwrap_err().to_string().contains("not a qmaze Q-table"));
        let mut v9 = bytes.clone();
        v9[8] = 9;
        assert!(decode(&v9, "t").unwrap_err().to_string().contains("version 9; this qmaze reads versions 1 and 2"));
        let moving = world("moving-target");
        let (shape, _) = decode(&bytes, "t").expect("decodes");
        let e = check_fits(shape, &moving, "t").unwrap_err().to_string();
        assert!(e.contains("16 x 16 maze with 1 target cell(s)"), "{e}");
    }

    #[test]
    fn a_table_is_refused_by_a_maze_of_the_same_size_with_other_walls_or_rules() {
        let open = world("open");
        let mut q = QTable::new(open.states());
        q.set(3, 1, 2.5);
        let bytes = encode(&open, &q);
        let (shape, back) = decode(&bytes, "t").expect("decodes");
        assert_eq!(shape.maze, Some(maze_fingerprint(&open)));
        assert_eq!(back, q);
        check_fits(shape, &open, "t").expect("its own maze");
        // close is 16 x 16 too: the shape fits, the walls do not
        let close = world("close");
        assert_eq!((close.width(), close.target_cells()), (open.width(), open.target_cells()));
        let e = check_fits(shape, &close, "t").unwrap_err().to_string();
        assert!(e.contains("the Q-table was learned on another 16 x 16 maze"), "{e}");
        // the same walls with other rewards or slip are another maze for the values
        let mut m = presets::named("open");
        m.rewards.goal = 50.0;
        let other_rewards = World::new(&m).expect("world");
        assert!(check_fits(shape, &other_rewards, "t").is_err(), "other rewards");
        let mut m = presets::named("open");
        m.slip = 0.1;
        assert!(check_fits(shape, &World::new(&m).expect("world"), "t").is_err(), "other slip");
        // a version 1 file (no fingerprint) is read, checked by its shape only
        let mut v1 = bytes[..HEADER_V1].to_vec();
        v1[8] = 1;
        v1.extend_from_slice(&bytes[HEADER..]);
        let (shape1, back1) = decode(&v1, "t").expect("version 1 reads");
        assert_eq!((shape1.maze, back1), (None, q));
        check_fits(shape1, &close, "t").expect("no fingerprint to tell them apart");
    }
}
