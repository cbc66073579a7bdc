//! What `update` asks to be done outside it, and what comes back: commands to the trainers,
//! workers to start or stop, files to read or write. The runner carries effects out; the file
//! ones are done here, by [`perform_io`], whose outcome goes back into the app.

use std::path::{Path, PathBuf};

use crate::learn::Params;
use crate::live::trainer::TrainerCmd;
use crate::maze::Maze;

use super::app::Picker;

/// What `update` asks the runner to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// A command to the live run's trainer.
    Live(TrainerCmd),
    /// A command to the side-by-side view's pair (of learners, or of the learned policy and a
    /// planner).
    Pair(TrainerCmd),
    /// Start the side-by-side pair of learners on the app's maze and seed.
    StartPair([Params; 2]),
    /// Run the copies of the live run the trainer made for side by side in the operational
    /// stage, as the pair.
    RunPair(std::sync::Arc<crate::live::trainer::event::SideBySide>),
    /// Stop it.
    StopPair,
    /// Start the sweep view's cells on the app's maze and parameters.
    StartSweep,
    /// Stop them.
    StopSweep,
    /// Start the live run afresh in a trainer of its own: a lesson opened from the picker
    /// brings its maze, parameters and seed.
    StartLive { maze: Box<Maze>, params: Params, seed: u64 },
    /// Load a lesson file (from the picker).
    LoadLesson(PathBuf),
    /// List the mazes that can be opened (the built-ins and the files of `mazes/`).
    ListMazes,
    /// Load a maze: a file or a built-in's name.
    LoadMaze(String),
    /// Save the editor's maze to a file; `overwrite` replaces another file that exists; `stamp`
    /// is how the file looked when the editor last read or wrote it (a save refuses to write
    /// over changes made on disk meanwhile).
    SaveMaze { path: PathBuf, text: String, overwrite: bool, stamp: Option<Stamp> },
    /// Save a run as a lesson file under `path`, or under the next free name after it: an
    /// existing file is never replaced.
    SaveLesson { path: PathBuf, text: String },
    /// Write a picture (SVG) under `path`, or under the next free name after it
    /// (`NAME-2.svg`, …): an existing file is never replaced.
    SavePicture { path: PathBuf, text: String },
    /// Make random obstacles for the editor (off the screen's thread).
    GenerateMaze(crate::tui::editor::GenerateRequest),
    /// Write the curves' CSV and figure that the trainer handed over (off the screen's thread:
    /// recomputing a long run's episodes takes seconds).
    Export(std::sync::Arc<crate::live::trainer::ExportJob>),
}

/// A maze loaded for the live screen.
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    /// The maze.
    pub maze: Maze,
    /// Its file, if it came from one.
    pub file: Option<PathBuf>,
    /// The file has comments (which an editor's save would drop).
    pub comments: bool,
    /// How the file looked when read.
    pub stamp: Option<Stamp>,
}

/// What a file effect gave, fed back into the app.
#[derive(Debug, Clone, PartialEq)]
pub enum EffectOutcome {
    /// The picker's list.
    Mazes(Picker),
    /// A maze loaded, or why not.
    MazeLoaded(Result<Box<Loaded>, String>),
    /// A lesson loaded, or why not.
    LessonLoaded(Result<Box<LessonStart>, String>),
    /// The editor's save: done (with the file's stamp now), refused because another file is
    /// there or it changed on disk, or failed.
    MazeSaved { path: PathBuf, result: Result<Option<Stamp>, SaveError> },
    /// A lesson was written (where, and whether that name was taken first), or not.
    LessonSaved { path: PathBuf, taken: bool, result: Result<(), String> },
    /// A picture was written (where, and whether that name was taken first), or not.
    PictureSaved { path: PathBuf, taken: bool, result: Result<(), String> },
    /// The side-by-side pair could not start.
    PairFailed(String),
    /// The editor's random obstacles, made (or `None`: no placement keeps the target reachable).
    Generated(crate::tui::editor::GenerateRequest, Option<Box<Maze>>),
    /// The curves' export: what to say of it, written or not.
    Exported(String),
}

/// How a file looked on disk: its modification time, length and inode (a save that renames a
/// new file into place changes the inode, whatever the clock's resolution).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stamp {
    /// Last modified.
    pub modified: std::time::SystemTime,
    /// Bytes.
    pub len: u64,
    /// The inode (0 where there is none).
    pub inode: u64,
}

impl Stamp {
    /// The stamp of the file at `path`, if there is one.
    #[must_use]
    pub fn of(path: &Path) -> Option<Self> {
        let m = std::fs::metadata(path).ok()?;
        #[cfg(unix)]
        let inode = std::os::unix::fs::MetadataExt::ino(&m);
        #[cfg(not(unix))]
        let inode = 0;
        Some(Self { modified: m.modified().ok()?, len: m.len(), inode })
    }
}

/// Why a save did not happen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SaveError {
    /// Another file is there (and overwriting was not asked for).
    Exists,
    /// The file changed on disk since the editor read or wrote it.
    Changed,
    /// The write failed: the reason (nothing on disk changed).
    Failed(String),
}

/// Writes `text` as a new file at `path` or the next free name after it: where, whether the
/// first name was taken, and how it went.
fn write_new(path: &Path, text: &str) -> (PathBuf, bool, Result<(), String>) {
    match crate::files::write_new(path, text.as_bytes()) {
        Ok(written) => (written.clone(), written != *path, Ok(())),
        Err(e) => (path.to_path_buf(), false, Err(e.to_string())),
    }
}

/// Where the picker looks for maze files.
pub const MAZES_DIR: &str = "mazes";
/// Where the picker looks for lessons.
pub const LESSONS_DIR: &str = "lessons";

/// A lesson ready to play: its file, maze, parameters (one a side when it compares), seed,
/// title and timeline, and the world it operates in.
#[derive(Debug, Clone, PartialEq)]
pub struct LessonStart {
    /// The lesson's file.
    pub path: PathBuf,
    /// Its maze, with the maze's file when it names one.
    pub maze: Loaded,
    /// The learner's parameters at the start (the first side's when it compares).
    pub params: Params,
    /// The side-by-side view's two, when it compares.
    pub compare: Option<[Params; 2]>,
    /// The seed.
    pub seed: u64,
    /// Its title.
    pub title: String,
    /// Its timeline.
    pub cues: Vec<crate::lesson::Cue>,
    /// The world of its operational stage, when it is another.
    pub operate_in: Option<Maze>,
}

/// Why a lesson cannot be played.
#[derive(Debug, thiserror::Error)]
pub enum LessonError {
    /// The file cannot be read, is not a valid lesson, or names a maze that is not.
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    /// Its parameters are not valid.
    #[error("{path}: {source}")]
    Params { path: String, source: crate::learn::ParamError },
}

/// Reads the lesson at `path`, ready to play.
///
/// # Errors
/// The file cannot be read, is not a valid lesson, or names a maze or parameters that are not.
pub fn load_lesson(path: &Path) -> Result<LessonStart, LessonError> {
    let params_error = |source| LessonError::Params { path: path.display().to_string(), source };
    let (maze, file, lesson) = crate::lesson::Lesson::load(path)?;
    let params = lesson.start_params(0).map_err(params_error)?;
    let compare = match &lesson.compare {
        Some(_) => Some([params, lesson.start_params(1).map_err(params_error)?]),
        None => None,
    };
    let comments = file.as_deref().is_some_and(has_comments);
    let stamp = file.as_deref().and_then(Stamp::of);
    Ok(LessonStart {
        path: path.to_path_buf(),
        maze: Loaded { maze, file, comments, stamp },
        params,
        compare,
        seed: lesson.seed,
        title: lesson.title.clone(),
        cues: lesson.timeline.clone(),
        operate_in: lesson.operate_in(&path.display().to_string())?,
    })
}

/// Carries out a file effect and says how it went; `None` for the effects that are not about
/// files (the runner's own).
#[must_use]
pub fn perform_io(effect: &Effect) -> Option<EffectOutcome> {
    Some(match effect {
        Effect::ListMazes => EffectOutcome::Mazes(Picker::new(Path::new(MAZES_DIR), Path::new(LESSONS_DIR))),
        Effect::LoadMaze(spec) => EffectOutcome::MazeLoaded(load(spec).map(Box::new).map_err(|e| e.to_string())),
        Effect::LoadLesson(path) => {
            EffectOutcome::LessonLoaded(load_lesson(path).map(Box::new).map_err(|e| e.to_string()))
        }
        Effect::SaveMaze { path, text, overwrite, stamp } => {
            let result = if !overwrite && std::fs::symlink_metadata(path).is_ok() {
                Err(SaveError::Exists)
            } else if stamp.is_some() && Stamp::of(path) != *stamp {
                Err(SaveError::Changed)
            } else {
                crate::files::write_atomic(path, text.as_bytes())
                    .map(|()| Stamp::of(path))
                    .map_err(|e| SaveError::Failed(e.to_string()))
            };
            EffectOutcome::MazeSaved { path: path.clone(), result }
        }
        Effect::SaveLesson { path, text } => {
            let (path, taken, result) = write_new(path, text);
            EffectOutcome::LessonSaved { path, taken, result }
        }
        Effect::SavePicture { path, text } => {
            let (path, taken, result) = write_new(path, text);
            EffectOutcome::PictureSaved { path, taken, result }
        }
        Effect::Export(job) => EffectOutcome::Exported(job.write()),
        Effect::GenerateMaze(r) => EffectOutcome::Generated(
            *r,
            crate::maze::generate::random_obstacles(r.width, r.height, r.count, r.seed).map(Box::new),
        ),
        _ => return None,
    })
}

/// Whether an effect's work may take long enough to be done off the screen's thread (the
/// runner then does it on a thread of its own and hands its outcome back later).
#[must_use]
pub const fn is_slow(effect: &Effect) -> bool {
    matches!(effect, Effect::GenerateMaze(_) | Effect::ListMazes | Effect::Export(_))
}

/// Whether the maze file at `path` has comments (which an editor's save would drop).
#[must_use]
pub fn has_comments(path: &Path) -> bool {
    crate::files::read_text(path, crate::files::MAX_MAZE).is_ok_and(|src| crate::maze::format::has_comments(&src))
}

/// Loads a maze for the live screen: a file (with whether it has comments) or a built-in.
///
/// # Errors
/// A maze that cannot be read or trained on, with its file, line and column.
pub fn load(spec: &str) -> Result<Loaded, crate::files::FileError> {
    let (maze, _) = crate::maze::presets::load_usable(spec)?;
    let file = Path::new(spec);
    let file = file.is_file().then(|| file.to_path_buf());
    let comments = file.as_deref().is_some_and(has_comments);
    let stamp = file.as_deref().and_then(Stamp::of);
    Ok(Loaded { maze, file, comments, stamp })
}

/// In tests, an effect is compared with the trainer command it carries.
#[cfg(test)]
impl PartialEq<TrainerCmd> for Effect {
    fn eq(&self, cmd: &TrainerCmd) -> bool {
        matches!(self, Self::Live(c) | Self::Pair(c) if c == cmd)
    }
}
