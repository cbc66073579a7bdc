//! The curves' export (`x`): the trainer hands over what to write, and the screen's runner
//! writes it off the screen's thread (no file is written, nor thread started, by the trainer).

use std::path::{Path, PathBuf};

use super::EpisodePoint;

/// A run of at most this many episodes is exported every episode (recomputed from its log,
/// off the screen's thread, a CSV of up to ~50 MB); a longer one as its curves are drawn.
pub const EXPORT_EVERY_EPISODE: u64 = 1_000_000;

/// What to export: the CSV's path, the figure's title, and the rows.
#[derive(Debug, Clone)]
pub struct ExportJob {
    /// The CSV's path (the figure goes beside it, [`figure_path`]).
    pub path: PathBuf,
    title: String,
    rows: Rows,
}

#[derive(Debug, Clone)]
enum Rows {
    /// The curves as drawn (thinned evenly).
    Drawn(Vec<EpisodePoint>),
    /// Every episode, recomputed from the run's log.
    Replayed { log: Box<crate::replay::Log>, episodes: u64 },
}

/// Two jobs are the same export when they write the same file with the same title and rows.
impl PartialEq for ExportJob {
    fn eq(&self, other: &Self) -> bool {
        let rows = |j: &Self| match &j.rows {
            Rows::Drawn(r) => (0, r.len() as u64),
            Rows::Replayed { episodes, .. } => (1, *episodes),
        };
        self.path == other.path && self.title == other.title && rows(self) == rows(other)
    }
}

impl ExportJob {
    /// The export of a run of `episodes`: every one from `log`, or past
    /// [`EXPORT_EVERY_EPISODE`] the curves as drawn (`history`).
    #[must_use]
    pub fn new(
        path: PathBuf,
        title: String,
        log: &crate::replay::Log,
        episodes: u64,
        history: &[EpisodePoint],
    ) -> Self {
        let rows = if episodes > EXPORT_EVERY_EPISODE {
            Rows::Drawn(history.to_vec())
        } else {
            Rows::Replayed { log: Box::new(log.clone()), episodes }
        };
        Self { path, title, rows }
    }

    /// Writes the CSV and its figure (recomputing the episodes first, which can take seconds):
    /// what to say of it, written or not.
    #[must_use]
    pub fn write(&self) -> String {
        let (rows, what) = match &self.rows {
            Rows::Drawn(rows) => (
                rows.clone(),
                format!("{} episodes (the curves as drawn, thinned evenly: the run has over a million),", rows.len()),
            ),
            Rows::Replayed { log, episodes } => {
                let mut rows = Vec::with_capacity(usize::try_from(*episodes).unwrap_or(0));
                log.episodes(*episodes, |s, p| rows.push(crate::curve::Row::of(s, p)));
                let what = format!("{} episodes, every one,", rows.len());
                (rows, what)
            }
        };
        match save_with_figure(&self.path, &self.title, rows) {
            Ok(()) => {
                format!("{what} written to {}, drawn in {}", self.path.display(), figure_path(&self.path).display())
            }
            Err((file, e)) => format!("could not write {}: {e} (nothing written)", file.display()),
        }
    }
}

/// `rows` as CSV at `path` and as a figure titled `title` beside it (`.svg`), each through the
/// atomic writer.
fn save_with_figure(path: &Path, title: &str, rows: Vec<EpisodePoint>) -> Result<(), (PathBuf, std::io::Error)> {
    let figure_file = figure_path(path);
    // both checked before either is written: a figure that cannot be written leaves the CSV
    for p in [path, figure_file.as_path()] {
        crate::files::check_writable(p).map_err(|e| (p.to_path_buf(), e))?;
    }
    let figure = crate::svg::curves::svg(title, &rows);
    crate::curve::save(path, rows).map_err(|e| (path.to_path_buf(), e))?;
    crate::files::write_atomic(&figure_file, figure.as_bytes()).map_err(|e| (figure_file.clone(), e))
}

/// Where the figure of the curves exported to `path` goes: beside it, `.svg` for its extension.
#[must_use]
pub fn figure_path(path: &Path) -> PathBuf {
    if path.extension().is_some_and(|e| e == "svg") {
        path.with_extension("curves.svg")
    } else {
        path.with_extension("svg")
    }
}
