//! Files read and written safely, for every kind qmaze reads or writes, and the one error type
//! of a file that cannot be used ([`FileError`], with its [`Location`]): saves through a
//! temporary file beside the target renamed into place (never half a file, never through a
//! link or onto a device, never over a read-only file), new files under a free name, outputs
//! checked before the work, and reads that look before they open and stop at a size limit.

use std::io::Write as _;
use std::path::{Path, PathBuf};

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

/// Why a file cannot be used (a maze, a lesson, a keys file, a Q-table, a sweep shard), with
/// where in it and why. Shown as `PATH:LINE:COL: message`, or `PATH: message` about the file
/// as a whole.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct FileError {
    /// The file (or built-in name) it came from.
    pub path: String,
    /// Where in the file, when known.
    pub location: Option<Location>,
    /// What is wrong.
    pub message: String,
}

impl FileError {
    /// An error at a location.
    pub fn at(path: &str, location: Location, message: impl Into<String>) -> Self {
        Self { path: path.to_owned(), location: Some(location), message: message.into() }
    }

    /// An error about the file as a whole (cannot read it, say).
    pub fn whole(path: &str, message: impl Into<String>) -> Self {
        Self { path: path.to_owned(), location: None, message: message.into() }
    }
}

impl std::fmt::Display for FileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.location {
            Some(Location { line, col }) => write!(f, "{}:{line}:{col}: {}", self.path, self.message),
            None => write!(f, "{}: {}", self.path, self.message),
        }
    }
}

/// Values a TOML file may hold before it is parsed: 50 000, and one more for every 128 bytes
/// past that. Parsing builds every value with its place in the file, some 600 bytes a value
/// (a waypoint `[3, 4]` included), so a file of millions of tiny values would take forty to a
/// hundred times its size; refused first, a file takes at most about eight times its size
/// above a floor of some 30 MB. No real maze, lesson or keys file comes near it (the lesson
/// limit of 10 000 cues is some 30 000 values).
#[must_use]
pub const fn most_toml_values(bytes: usize) -> usize {
    50_000 + bytes / 128
}

/// The values in TOML text, counted without parsing it: each key's `=`, each array's or
/// table's `[` or `{`, each `,` between elements, outside strings and comments.
#[must_use]
pub fn toml_values(src: &str) -> usize {
    let b = src.as_bytes();
    let (mut i, mut n) = (0, 0);
    while i < b.len() {
        match b[i] {
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            q @ (b'"' | b'\'') => {
                let triple = b[i..].starts_with(if q == b'"' { b"\"\"\"" } else { b"'''" });
                let close: &[u8] = match (q, triple) {
                    (b'"', true) => b"\"\"\"",
                    (_, true) => b"'''",
                    (b'"', false) => b"\"",
                    _ => b"'",
                };
                i += close.len();
                while i < b.len() && !b[i..].starts_with(close) {
                    // an escape in a basic string skips the character after it
                    i += if q == b'"' && b[i] == b'\\' { 2 } else { 1 };
                }
                i += close.len() - 1;
            }
            b'=' | b'[' | b'{' | b',' => n += 1,
            _ => {}
        }
        i += 1;
    }
    n
}

/// Refuses TOML text with more values than [`most_toml_values`] allows for its size, before
/// it is parsed, at the first value past the limit.
///
/// # Errors
/// Too many values for the file's size.
pub fn check_toml_values(src: &str, path: &str) -> Result<(), FileError> {
    let (n, most) = (toml_values(src), most_toml_values(src.len()));
    if n <= most {
        return Ok(());
    }
    Err(FileError::whole(
        path,
        format!(
            "{n} values in {} bytes, over the limit of {most} for a file of this size \
             (50 000 and one for every 128 bytes): refused before parsing it",
            src.len()
        ),
    ))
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
/// The folder a file is in (`.` for a bare name).
#[must_use]
pub fn folder_of(path: &Path) -> &Path {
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

/// Refuses, before long work, to replace files the user did not name: `side` are the files a
/// command writes beside its output `out` (the report's charts and tables); where some are there
/// already and `replace` is not given, the error lists them. Each is checked writable too.
///
/// # Errors
/// The files that are there, or one that cannot be written.
pub fn check_side_files(out: &Path, side: &[PathBuf], replace: bool) -> Result<(), String> {
    let there: Vec<&PathBuf> =
        side.iter().filter(|p| p.as_path() != out && std::fs::symlink_metadata(p).is_ok()).collect();
    if !there.is_empty() && !replace {
        let mut names: Vec<String> = there.iter().take(6).map(|p| p.display().to_string()).collect();
        if there.len() > names.len() {
            names.push(format!("and {} more", there.len() - names.len()));
        }
        return Err(format!(
            "{} is written with {} files beside it, and {} of them {} there already: {} (--replace replaces them; another --out keeps them)",
            out.display(),
            side.iter().filter(|p| p.as_path() != out).count(),
            there.len(),
            if there.len() == 1 { "is" } else { "are" },
            names.join(", ")
        ));
    }
    for path in side.iter().chain(std::iter::once(&out.to_path_buf())) {
        check_writable(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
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
    let too_big = |len: u64| {
        if len > max {
            return Err(std::io::Error::other(format!(
                "it is {len} bytes, over the limit of {max} bytes for this kind of file"
            )));
        }
        Ok(())
    };
    let (file, len) = open_regular(path)?;
    too_big(len)?;
    let mut bytes = Vec::new();
    file.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(std::io::Error::other(format!("it grew past the limit of {max} bytes while read")));
    }
    Ok(bytes)
}

/// The first `n` bytes of a regular file at most (a header), whatever its size.
///
/// # Errors
/// Not a regular file, or unreadable.
pub fn read_head(path: &Path, n: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let (file, _) = open_regular(path)?;
    let mut bytes = Vec::new();
    file.take(n).read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// `path` opened for reading if it is a regular file, with its length. It is looked at
/// before it is opened (opening a FIFO would wait for a writer) and again once open.
fn open_regular(path: &Path) -> std::io::Result<(std::fs::File, u64)> {
    let regular = |m: &std::fs::Metadata| {
        if m.is_file() {
            Ok(m.len())
        } else {
            Err(std::io::Error::other("it is not a regular file, which qmaze does not read"))
        }
    };
    regular(&std::fs::metadata(path)?)?;
    let file = std::fs::File::open(path)?;
    let len = regular(&file.metadata()?)?;
    Ok((file, len))
}

/// Reads a text file as [`read_bounded`] does, within `max` bytes (one of the limits above).
///
/// # Errors
/// As [`read_bounded`], and text that is not UTF-8.
pub fn read_text(path: &Path, max: u64) -> std::io::Result<String> {
    String::from_utf8(read_bounded(path, max)?)
        .map_err(|_| std::io::Error::new(std::io::ErrorKind::InvalidData, "not UTF-8 text"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_values_are_counted_outside_strings_and_comments() {
        assert_eq!(toml_values("a = 1\nb = [1, 2, 3] # x = [1, 2]\n"), 5);
        assert_eq!(toml_values("map = \"\"\"\nS,[=.\n..G\n\"\"\"\nname = 'a=b'\n"), 2);
        assert_eq!(toml_values("s = \"q\\\"[,\"\n[[at]]\nepisode = 1\n"), 4);
        assert!(check_toml_values(&"k = 1\n".repeat(60_000), "f.toml").is_err());
        assert!(check_toml_values(&"k = 1\n".repeat(40_000), "f.toml").is_ok());
    }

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
