//! Saved Q-tables: a small binary file that carries the maze's shape and a format version.
//!
//! Layout (little-endian): the 8 bytes `QMAZE-Q\0`, `u32` version, `u32` width, `u32` height,
//! `u32` target cells, `u64` states, then `states × 4` `f64` values, row by row.
//! Files are written beside their target and renamed into place, so a failed save never leaves
//! half a file.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::learn::QTable;
use crate::world::World;

const MAGIC: &[u8; 8] = b"QMAZE-Q\0";
/// The format version written.
pub const VERSION: u32 = 1;
const HEADER: usize = 8 + 4 * 4 + 8;

/// Why a Q-table file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum QFileError {
    /// Reading or writing failed.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: String,
        /// The error (said in the message, not kept as a source: a chain printed whole would
        /// say it twice).
        error: std::io::Error,
    },
    /// Not a Q-table file, or a damaged one.
    #[error("{path}: {why}")]
    Format {
        /// The file.
        path: String,
        /// What is wrong.
        why: String,
    },
    /// A table for another shape of maze.
    #[error("{path}: the Q-table is for a {w} x {h} maze with {t} target cell(s), this maze is {mw} x {mh} with {mt}")]
    Mismatch {
        /// The file.
        path: String,
        /// The table's width, height and target cells.
        w: u32,
        /// Height.
        h: u32,
        /// Target cells.
        t: u32,
        /// The maze's width, height and target cells.
        mw: usize,
        /// Height.
        mh: usize,
        /// Target cells.
        mt: usize,
    },
}

/// The shape a table was saved for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shape {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Cells the target can be in.
    pub target_cells: u32,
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
pub fn decode(bytes: &[u8], path: &str) -> Result<(Shape, QTable), QFileError> {
    let bad = |why: &str| QFileError::Format { path: path.to_owned(), why: why.to_owned() };
    if bytes.len() < HEADER || &bytes[..8] != MAGIC {
        return Err(bad("not a qmaze Q-table file"));
    }
    let u32_at = |i: usize| u32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let version = u32_at(8);
    if version != VERSION {
        return Err(bad(&format!("Q-table format version {version}; this qmaze reads version {VERSION}")));
    }
    let shape = Shape { width: u32_at(12), height: u32_at(16), target_cells: u32_at(20) };
    let mut n = [0u8; 8];
    n.copy_from_slice(&bytes[24..32]);
    let states = u64::from_le_bytes(n);
    let expect = u64::from(shape.width)
        .checked_mul(u64::from(shape.height))
        .and_then(|c| c.checked_mul(u64::from(shape.target_cells)));
    if Some(states) != expect || states == 0 {
        return Err(bad(&format!("the header says {states} states for a {}x{} maze", shape.width, shape.height)));
    }
    let body = &bytes[HEADER..];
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

/// Checks that a decoded table fits `world`.
///
/// # Errors
/// The shapes differ.
pub fn check_fits(shape: Shape, world: &World, path: &str) -> Result<(), QFileError> {
    let maze = world.maze();
    if shape.width as usize == maze.width()
        && shape.height as usize == maze.height()
        && shape.target_cells as usize == world.target_cells()
    {
        return Ok(());
    }
    Err(QFileError::Mismatch {
        path: path.to_owned(),
        w: shape.width,
        h: shape.height,
        t: shape.target_cells,
        mw: maze.width(),
        mh: maze.height(),
        mt: world.target_cells(),
    })
}

/// Writes `bytes` to `path` safely: to a temporary file beside it, flushed, then renamed.
///
/// # Errors
/// Any I/O failure; the old file is then untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(path, |f| f.write_all(bytes))
}

/// Like [`write_atomic`], with what is written streamed by `write` (through a buffer).
///
/// # Errors
/// Any I/O failure, `write`'s included; the old file is then untouched.
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<&mut std::fs::File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let old = replaceable(path)?;
    let mut tmp = temp_beside(path)?;
    let mut f = std::io::BufWriter::new(tmp.as_file_mut());
    write(&mut f)?;
    f.into_inner().map_err(std::io::IntoInnerError::into_error)?;
    if let Some(perms) = old {
        tmp.as_file().set_permissions(perms)?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// The folder `path` is in (`.` for a bare name).
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// A temporary file of its own in `path`'s folder (a unique name, so two writes of one file
/// never collide), to be renamed into place once whole; removed if dropped. A new file gets
/// what the umask leaves of rw-rw-rw-, as any new file would.
fn temp_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let mut builder = tempfile::Builder::new();
    builder.prefix(".qmaze-");
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    builder.tempfile_in(folder_of(path))
}

/// Writes `bytes` as a new file: at `path` if nothing is there, else at the first of
/// `NAME-2.EXT`, `NAME-3.EXT`, … that nothing is at. Nothing is ever replaced (the rename into
/// place refuses a name that was taken meanwhile, and the next is tried). Where it was written.
///
/// # Errors
/// Any I/O failure; nothing is then left behind.
pub fn write_new(path: &Path, bytes: &[u8]) -> std::io::Result<PathBuf> {
    let mut tmp = temp_beside(path)?;
    tmp.as_file_mut().write_all(bytes)?;
    tmp.as_file().sync_all()?;
    for name in candidates(path) {
        if std::fs::symlink_metadata(&name).is_ok() {
            continue;
        }
        match tmp.persist_noclobber(&name) {
            Ok(_) => return Ok(name),
            Err(e) if e.error.kind() == std::io::ErrorKind::AlreadyExists => tmp = e.file,
            Err(e) => return Err(e.error),
        }
    }
    Err(std::io::Error::other(format!("{} and 9 999 names after it are taken", path.display())))
}

/// `path`, then `NAME-2.EXT`, `NAME-3.EXT`, … up to `NAME-10000.EXT`.
fn candidates(path: &Path) -> impl Iterator<Item = PathBuf> + '_ {
    let stem = path.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = path.extension().map_or_else(String::new, |e| format!(".{}", e.to_string_lossy()));
    std::iter::once(path.to_path_buf())
        .chain((2..=10_000).map(move |k| path.with_file_name(format!("{stem}-{k}{ext}"))))
}

/// The first of `path`, `NAME-2.EXT`, … at which nothing is, nor at the file that goes beside
/// it (`beside` of the name): a pair of new files that replaces nothing.
#[must_use]
pub fn free_name_beside(path: &Path, beside: impl Fn(&Path) -> PathBuf) -> PathBuf {
    let taken = |p: &Path| std::fs::symlink_metadata(p).is_ok();
    candidates(path).find(|p| !taken(p) && !taken(&beside(p))).unwrap_or_else(|| path.to_path_buf())
}

/// The path as the file system resolves it: a file that exists canonicalized, else its folder
/// canonicalized with its name kept (so that a file still to be written compares too).
fn resolved(p: &Path) -> Option<PathBuf> {
    if let Ok(c) = std::fs::canonicalize(p) {
        return Some(c);
    }
    Some(std::fs::canonicalize(folder_of(p)).ok()?.join(p.file_name()?))
}

/// Refuses a command's files where two of them are one: an output that is an input, or two
/// outputs of one name (the second would replace the first). `files` are (the option that
/// named it, the path), the inputs first; `inputs` of them are read.
///
/// # Errors
/// The two options and their file.
pub fn check_distinct(files: &[(&str, &Path)], inputs: usize) -> Result<(), String> {
    let resolved: Vec<Option<PathBuf>> = files.iter().map(|(_, p)| resolved(p)).collect();
    for (j, (second, path)) in files.iter().enumerate().skip(inputs.min(files.len())) {
        for (i, (first, _)) in files.iter().enumerate().take(j) {
            if resolved[j].is_some() && resolved[i] == resolved[j] {
                let what = if i < inputs { "is read" } else { "is written" };
                return Err(format!(
                    "{second} {} is the file that {first} names, which {what}: give each output a name of its own",
                    path.display()
                ));
            }
        }
    }
    Ok(())
}

/// Checks, before long work, that a save to `path` can happen: its folder is there, and what is
/// at `path`, if anything, is a regular file (a save replaces nothing else).
///
/// # Errors
/// No such folder, or something there that a save would not replace.
pub fn check_writable(path: &Path) -> std::io::Result<()> {
    replaceable(path)?;
    let dir = folder_of(path);
    if !std::fs::metadata(dir)?.is_dir() {
        return Err(std::io::Error::other(format!("{} is not a folder", dir.display())));
    }
    Ok(())
}

/// Whether `path` may be replaced: it does not exist, or is a regular file that may be written
/// (whose permissions the new file keeps). A symbolic link, a device, a folder, a FIFO and a
/// read-only file (no write bit, whoever runs qmaze: root too) are refused.
fn replaceable(path: &Path) -> std::io::Result<Option<std::fs::Permissions>> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e),
        Ok(m) if m.file_type().is_symlink() => {
            Err(std::io::Error::other("it is a symbolic link, which a save does not replace"))
        }
        Ok(m) if !m.is_file() => Err(std::io::Error::other("it is not a regular file, which a save does not replace")),
        Ok(m) if m.permissions().readonly() => Err(std::io::Error::other(
            "it is read-only (no write bit), which a save does not replace: give it one (chmod u+w) to let it be",
        )),
        Ok(m) => Ok(Some(m.permissions())),
    }
}

/// The largest maze file read: the largest map (1024 × 1024 cells, 1 MiB) with room for 4 096
/// obstacles' routes and comments. Parsing TOML takes about 40 bytes of memory a byte read, so
/// each kind of file has a limit of its own, near what it can need (a Q-table is bounded by the
/// shape its header claims).
pub const MAX_MAZE: u64 = 8 << 20;
/// The largest lesson file read (a note is at most 4 KiB).
pub const MAX_LESSON: u64 = 1 << 20;
/// The largest keys file read.
pub const MAX_KEYS: u64 = 64 << 10;
/// The largest sweep shard read.
pub const MAX_SHARD: u64 = 64 << 20;

/// Reads a file that must be a regular one of at most `max` bytes: a FIFO, a device or a folder
/// is refused at once (never waited on, never read without end), and so is a bigger file.
///
/// # Errors
/// Not a regular file, too big, or unreadable.
pub fn read_bounded(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let regular = |m: &std::fs::Metadata| {
        if !m.is_file() {
            return Err(std::io::Error::other("it is not a regular file, which qmaze does not read"));
        }
        if m.len() > max {
            return Err(std::io::Error::other(format!(
                "it is {} bytes, over the limit of {max} bytes for this kind of file",
                m.len()
            )));
        }
        Ok(())
    };
    // looked at before it is opened: opening a FIFO would wait for a writer
    regular(&std::fs::metadata(path)?)?;
    let file = std::fs::File::open(path)?;
    regular(&file.metadata()?)?;
    let mut bytes = Vec::new();
    file.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(std::io::Error::other(format!("it grew past the limit of {max} bytes while read")));
    }
    Ok(bytes)
}

/// Reads a text file as [`read_bounded`] does, within `max` bytes (one of the limits above).
///
/// # Errors
/// As [`read_bounded`], and text that is not UTF-8.
pub fn read_text(path: &Path, max: u64) -> std::io::Result<String> {
    String::from_utf8(read_bounded(path, max)?)
        .map_err(|_| std::io::Error::new(std::io::ErrorKind::InvalidData, "not UTF-8 text"))
}

/// Saves a table for `world` to `path`.
///
/// # Errors
/// Any I/O failure.
pub fn save(path: &Path, world: &World, q: &QTable) -> Result<(), QFileError> {
    write_atomic(path, &encode(world, q)).map_err(|error| QFileError::Io { path: path.display().to_string(), error })
}

/// Loads a table from `path` and checks it fits `world`.
///
/// # Errors
/// Unreadable, not a table, damaged, or for another shape.
pub fn load(path: &Path, world: &World) -> Result<QTable, QFileError> {
    let name = path.display().to_string();
    // a table's size follows from its shape: the world's, at most
    let limit = (world.states() as u64).saturating_mul(32).saturating_add(HEADER as u64);
    let bytes =
        read_bounded(path, limit.max(HEADER as u64)).map_err(|error| QFileError::Io { path: name.clone(), error })?;
    let (shape, q) = decode(&bytes, &name)?;
    check_fits(shape, world, &name)?;
    Ok(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::presets;

    fn world(name: &str) -> World {
        World::new(&presets::builtin(name).expect("built in").expect("valid")).expect("world")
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
        let mut v2 = bytes.clone();
        v2[8] = 2;
        assert!(decode(&v2, "t").unwrap_err().to_string().contains("version 2"));
        let moving = world("moving-target");
        let (shape, _) = decode(&bytes, "t").expect("decodes");
        let e = check_fits(shape, &moving, "t").unwrap_err().to_string();
        assert!(e.contains("16 x 16 maze with 1 target cell(s)"), "{e}");
    }

    /// A fresh folder of the test's own, removed when dropped.
    fn scratch(name: &str) -> tempfile::TempDir {
        tempfile::Builder::new().prefix(&format!("qmaze-qfile-{name}-")).tempdir().expect("a temporary folder")
    }

    #[test]
    fn overlapping_writes_of_one_file_all_succeed_and_leave_no_temporary_file() {
        let tmp = scratch("overlap");
        let dir = tmp.path();
        let file = dir.join("curves.csv");
        let writers: Vec<_> = (0..4u8)
            .map(|k| {
                let file = file.clone();
                std::thread::spawn(move || {
                    for _ in 0..25 {
                        write_atomic_with(&file, |f| {
                            for _ in 0..2000 {
                                f.write_all(&[b'a' + k])?;
                            }
                            Ok(())
                        })
                        .expect("every write succeeds");
                    }
                })
            })
            .collect();
        for w in writers {
            w.join().expect("writer");
        }
        let text = std::fs::read(&file).expect("written");
        assert_eq!(text.len(), 2000);
        assert!(text.iter().all(|&b| b == text[0]), "one whole write won, not a mix");
        let left: Vec<_> = std::fs::read_dir(dir).expect("dir").filter_map(Result::ok).map(|e| e.file_name()).collect();
        assert_eq!(left, vec![std::ffi::OsString::from("curves.csv")], "no temporary file is left");
    }

    #[test]
    #[cfg(unix)]
    fn a_save_keeps_the_permissions_and_replaces_no_link_or_device() {
        use std::os::unix::fs::PermissionsExt as _;
        let tmp = scratch("perms");
        let dir = tmp.path();
        let file = dir.join("run.q");
        std::fs::write(&file, b"old").expect("write");
        std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o600)).expect("chmod");
        write_atomic(&file, b"new").expect("saved");
        assert_eq!(std::fs::read(&file).expect("read"), b"new");
        assert_eq!(std::fs::metadata(&file).expect("meta").permissions().mode() & 0o777, 0o600, "still private");
        let link = dir.join("link.q");
        std::os::unix::fs::symlink(&file, &link).expect("link");
        let err = write_atomic(&link, b"through the link").expect_err("refused");
        assert!(err.to_string().contains("symbolic link"), "{err}");
        assert!(std::fs::symlink_metadata(&link).expect("meta").file_type().is_symlink(), "the link stays a link");
        assert_eq!(std::fs::read(&file).expect("read"), b"new", "its target is untouched");
        let err = write_atomic(Path::new("/dev/null"), b"x").expect_err("refused");
        assert!(err.to_string().contains("not a regular file"), "{err}");
        let err = write_atomic(dir, b"x").expect_err("a folder is refused");
        assert!(err.to_string().contains("not a regular file"), "{err}");
    }

    #[test]
    #[cfg(unix)]
    fn a_new_file_gets_the_umasks_permissions() {
        use std::os::unix::fs::PermissionsExt as _;
        let tmp = scratch("umask");
        let dir = tmp.path();
        let file = dir.join("new.q");
        write_atomic(&file, b"x").expect("saved");
        // as any new file here: a plain file made beside it the ordinary way
        let plain = dir.join("plain");
        std::fs::write(&plain, b"x").expect("write");
        let mode = |p: &Path| std::fs::metadata(p).expect("meta").permissions().mode() & 0o777;
        assert_eq!(mode(&file), mode(&plain), "not the temporary file's 0600");
    }
}
