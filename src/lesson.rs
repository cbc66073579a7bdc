//! Lessons: a maze, parameters, a seed, and a timeline of rate changes and notes at given
//! episodes, as TOML. Played, the same lesson gives the same run every time: the changes are
//! made by the trainer at the episode boundary they name.
//!
//! ```toml
//! title = "α and γ on open"
//! maze = "open"                  # a built-in name, or a file (relative to the lesson's folder)
//! seed = 1
//! compare = ["q", "sarsa"]       # optional: two learners side by side
//!
//! [params]                       # optional; the defaults otherwise
//! algorithm = "q"
//! alpha = 0.5
//! gamma = 0.99
//! epsilon = 0.1
//!
//! [[at]]
//! episode = 0                    # after this many episodes have finished
//! note = "Watch the values spread back from the target."
//!
//! [[at]]
//! episode = 40
//! alpha = 0.1                    # any of alpha, gamma, epsilon
//! note = "A small α: each update moves Q a little."
//! pause = true                   # stop here until Space
//! ```

pub mod play;

use serde::{Deserialize, Serialize};

use crate::files::FileError;
use crate::files::Location;
use crate::learn::params::{check_alpha, check_unit};
use crate::learn::{Algorithm, Epsilon, Params};

/// A change and a note at an episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cue {
    /// It applies once this many episodes have finished (0: at the start).
    pub episode: u64,
    /// New α.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// New γ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// New ε.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epsilon: Option<f64>,
    /// What to say from here on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Pause training here.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub pause: bool,
    /// What the note says the screen shows now (of the only run, or the left one): each a
    /// claim a test checks ([`play::check`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expect: Option<play::Expect>,
    /// The same, of the right side of a comparison.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expect_right: Option<play::Expect>,
}

/// The starting parameters.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartingParams {
    /// q, improved or sarsa.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub algorithm: Option<String>,
    /// α.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// γ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// ε.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epsilon: Option<f64>,
    /// λ of the traces (q-lambda, sarsa-lambda).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lambda: Option<f64>,
    /// The reward reading the maze is played with: step-cost or sparse.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rewards: Option<String>,
    /// Noisy moves: the chance a move slips sideways, in [0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slip: Option<f64>,
    /// Improved Q-learning's planning updates per step (0 turns its memory off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planning: Option<u32>,
}

/// Whether `text` is a lesson rather than a maze: a `title` or a `maze` and no `map`, by its keys' lines,
/// not by parsing (a lesson with a bad value, a seed past what TOML's integers hold, is still a
/// lesson, and its own error is located).
#[must_use]
pub fn is_lesson_text(text: &str) -> bool {
    let key = |k: &str| {
        text.lines().any(|l| l.trim_start().strip_prefix(k).is_some_and(|rest| rest.trim_start().starts_with('=')))
    };
    (key("title") || key("maze")) && !key("map")
}

/// A lesson file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lesson {
    /// Its title.
    pub title: String,
    /// A built-in maze's name or a maze file.
    pub maze: String,
    /// The seed.
    #[serde(default = "one")]
    pub seed: u64,
    /// Two learners side by side instead of one.
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "two_names")]
    pub compare: Option<[String; 2]>,
    /// The starting parameters.
    #[serde(default)]
    pub params: StartingParams,
    /// The world of the operational stage (`m`), a built-in's name; the maze itself without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operate_in: Option<String>,
    /// The timeline, in episode order.
    #[serde(default, rename = "at")]
    pub timeline: Vec<Cue>,
}

const fn one() -> u64 {
    1
}

/// The most cues a lesson's timeline may hold.
pub const MAX_CUES: usize = 10_000;

/// The longest note, in bytes: about a screen's worth (a longer one is no note a class reads).
pub const MAX_NOTE: usize = 4096;

/// `compare`: exactly two learners' names.
fn two_names<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<[String; 2]>, D::Error> {
    crate::maze::format::exactly_two(d, |n| format!("compare names two learners, not {n}")).map(Some)
}

fn bad(path: &str, src: &str, span: Option<std::ops::Range<usize>>, msg: impl Into<String>) -> FileError {
    match span {
        Some(s) => FileError::at(path, Location::of_offset(src, s.start), msg),
        None => FileError::whole(path, msg),
    }
}

/// How a lesson at `lesson` names the maze file `maze`: its path from the lesson's folder, if
/// the file is in that folder or below it (a lesson names nothing else, so a lesson from
/// elsewhere cannot read any file it likes); `None` for a file outside it, or none at all.
#[must_use]
pub fn maze_reference(lesson: &std::path::Path, maze: &std::path::Path) -> Option<String> {
    let folder = crate::files::folder_of(lesson).canonicalize().ok()?;
    let file = maze.canonicalize().ok()?;
    file.strip_prefix(&folder).ok().and_then(|p| p.to_str()).map(str::to_owned)
}

impl Lesson {
    /// Reads a lesson file and finds its maze (a file beside the lesson, else a built-in name
    /// or a path from here), loaded: the maze, its file if it is one, and the lesson.
    ///
    /// # Errors
    /// A lesson or maze that cannot be read or used, with the file, line and column.
    pub fn load(path: &std::path::Path) -> Result<(crate::maze::Maze, Option<std::path::PathBuf>, Self), FileError> {
        let name = path.display().to_string();
        let src = crate::files::read_text(path, crate::files::MAX_LESSON)
            .map_err(|e| FileError::whole(&name, format!("cannot read: {e}")))?;
        let lesson = Self::parse(&src, &name)?;
        // a built-in's name, or a file in the lesson's folder (or below it), nothing else
        let spec = if crate::maze::presets::builtin(&lesson.maze).is_some() {
            lesson.maze.clone()
        } else {
            let folder = crate::files::folder_of(path);
            let file = folder.join(&lesson.maze);
            if maze_reference(path, &file).is_none() {
                return Err(FileError::whole(
                    &name,
                    format!(
                        "the maze {:?} is neither a built-in's name nor a file in the lesson's folder",
                        lesson.maze
                    ),
                ));
            }
            file.display().to_string()
        };
        let (mut maze, _) = crate::maze::presets::load_usable(&spec)?;
        lesson.set_world(&mut maze);
        lesson.check_operate_in(&maze, &src, &name)?;
        let file = std::path::Path::new(&spec);
        Ok((maze, file.is_file().then(|| file.to_path_buf()), lesson))
    }

    /// Refuses an `operate_in` world that a table learned on `maze` cannot run in (another size,
    /// a target over other cells), as `--operate-in` refuses it, at the key's line and column.
    fn check_operate_in(&self, maze: &crate::maze::Maze, src: &str, path: &str) -> Result<(), FileError> {
        let Some(op) = self.operate_in(path)? else { return Ok(()) };
        let fits = crate::world::World::new(maze)
            .and_then(|learned| Ok((learned, crate::world::World::operational(&op)?)))
            .map_err(|e| e.to_string())
            .and_then(|(learned, world)| crate::operate::experiment::check_fit(&learned, &world));
        fits.map_err(|e| {
            let top = src.find("\n[").map_or(src.len(), |i| i + 1);
            bad(
                path,
                src,
                key_at(src, 0, top, "operate_in"),
                format!("operate_in {:?} cannot follow {:?}: {e}", op.name, maze.name),
            )
        })
    }

    /// `maze` with the lesson's rewards and slip, if it names them.
    pub fn set_world(&self, maze: &mut crate::maze::Maze) {
        if let Some(r) = self.params.rewards.as_deref().and_then(|r| r.parse::<crate::maze::reading::Reading>().ok()) {
            maze.rewards = r.rewards();
        }
        if let Some(s) = self.params.slip {
            maze.slip = s;
        }
    }

    /// The world of the operational stage it names, with its rewards and slip.
    ///
    /// # Errors
    /// Not a built-in's name.
    pub fn operate_in(&self, path: &str) -> Result<Option<crate::maze::Maze>, FileError> {
        let Some(name) = &self.operate_in else { return Ok(None) };
        let Some(Ok(mut maze)) = crate::maze::presets::builtin(name) else {
            return Err(FileError::whole(path, format!("operate_in {name:?} is not a built-in maze's name")));
        };
        self.set_world(&mut maze);
        Ok(Some(maze))
    }

    /// Parses a lesson; `path` names it in errors, as `PATH:LINE:COL: what` (a bad value at its
    /// own line and column).
    ///
    /// # Errors
    /// Not TOML, an unknown field, a rate out of range, a timeline out of order.
    pub fn parse(src: &str, path: &str) -> Result<Self, FileError> {
        crate::files::check_toml_values(src, path)?;
        let lesson: Self = toml::from_str(src).map_err(|e| bad(path, src, e.span(), e.message().trim()))?;
        let find = |needle: &str, nth: usize| src.match_indices(needle).nth(nth).map(|(i, _)| i..i + 1);
        // where each cue starts, found once (not once a cue: a long timeline parses in linear time)
        let ats: Vec<std::ops::Range<usize>> = src.match_indices("[[at]]").map(|(i, _)| i..i + 1).collect();
        if lesson.timeline.len() > MAX_CUES {
            let at = ats.get(MAX_CUES).cloned();
            return Err(bad(path, src, at, format!("{} cues, over the limit of {MAX_CUES}", lesson.timeline.len())));
        }
        // a bad value is found at its own line: the key the message names, in its section
        let params_at = src.find("[params]");
        let section_end = |from: usize| src[from + 1..].find("\n[").map_or(src.len(), |i| from + 1 + i);
        let in_params =
            |key: &str| params_at.and_then(|p| key_at(src, p, section_end(p), key)).or_else(|| find("[params]", 0));
        lesson.start_params(0).map_err(|e| {
            // the key the message names: its first word, or the second after "unknown"
            let mut words = e.0.split_whitespace();
            let first = words.next().unwrap_or_default();
            let key = if first == "unknown" { words.next().unwrap_or_default() } else { first }.to_owned();
            bad(path, src, in_params(&key), e.0)
        })?;
        if let Some(r) = &lesson.params.rewards {
            r.parse::<crate::maze::reading::Reading>()
                .map_err(|e| bad(path, src, in_params("rewards"), e.to_string()))?;
        }
        if let Some(s) = lesson.params.slip {
            check_unit("slip", s).map_err(|e| bad(path, src, in_params("slip"), e.0))?;
        }
        lesson.operate_in(path)?;
        if let Some(a) = &lesson.params.algorithm {
            // checked even when `compare` names the learners instead
            a.parse::<Algorithm>().map_err(|e| bad(path, src, in_params("algorithm"), e.to_string()))?;
        }
        if let Some(names) = &lesson.compare {
            for n in names {
                // a top-level key: before the first section
                let top = src.find("\n[").map_or(src.len(), |i| i + 1);
                n.parse::<Algorithm>().map_err(|e| bad(path, src, key_at(src, 0, top, "compare"), e.to_string()))?;
            }
        }
        lesson.check_timeline(src, path, &ats)?;
        Ok(lesson)
    }

    /// The timeline in order, each note within its size, each cue within the run's budget, and
    /// each rate it sets in range; an error at the cue's line (`ats`: where each cue starts).
    fn check_timeline(&self, src: &str, path: &str, ats: &[std::ops::Range<usize>]) -> Result<(), FileError> {
        let lesson = self;
        let mut last = 0;
        for (i, c) in lesson.timeline.iter().enumerate() {
            let at = ats.get(i).cloned();
            if c.episode < last {
                return Err(bad(
                    path,
                    src,
                    at,
                    format!("episode {} comes after episode {last}: keep the timeline in order", c.episode),
                ));
            }
            last = c.episode;
            if let Some(n) = c.note.as_ref().filter(|n| n.len() > MAX_NOTE) {
                let here = at
                    .as_ref()
                    .and_then(|a| key_at(src, a.start, ats.get(i + 1).map_or(src.len(), |r| r.start), "note"));
                return Err(bad(
                    path,
                    src,
                    here.or_else(|| at.clone()),
                    format!("a note of {} bytes, over the limit of {MAX_NOTE} (about a screen's worth)", n.len()),
                ));
            }
            let budget = lesson.start_params(0).map_or(u64::MAX, |p| p.max_episodes);
            if c.episode > budget {
                return Err(bad(
                    path,
                    src,
                    at.clone(),
                    format!("episode {} is past the run's budget of {budget} episodes: it would never come", c.episode),
                ));
            }
            let checks = [
                ("alpha", c.alpha.map(|v| check_alpha(v).map(|_| ()))),
                ("gamma", c.gamma.map(|v| check_unit("gamma", v).map(|_| ()))),
                ("epsilon", c.epsilon.map(|v| check_unit("epsilon", v).map(|_| ()))),
            ];
            let end = ats.get(i + 1).map_or(src.len(), |r| r.start);
            for (key, r) in checks.into_iter().filter_map(|(k, r)| r.map(|r| (k, r))) {
                let here = at.as_ref().and_then(|a| key_at(src, a.start, end, key)).or_else(|| at.clone());
                r.map_err(|e| bad(path, src, here, e.0))?;
            }
            for expect in [&c.expect, &c.expect_right].into_iter().flatten() {
                expect.check(budget).map_err(|(key, why)| {
                    let here = at.as_ref().and_then(|a| key_at(src, a.start, end, key)).or_else(|| at.clone());
                    bad(path, src, here, format!("expect.{key}: {why}"))
                })?;
            }
        }
        Ok(())
    }

    /// The parameters side `side` starts with (the compared learners differ in algorithm only).
    ///
    /// # Errors
    /// An unknown algorithm or a rate out of range.
    pub fn start_params(&self, side: usize) -> Result<Params, crate::learn::ParamError> {
        let d = Params::default();
        let algorithm = match (&self.compare, &self.params.algorithm) {
            (Some(pair), _) => pair[side.min(1)].parse()?,
            (None, Some(a)) => a.parse()?,
            (None, None) => d.algorithm,
        };
        let p = Params {
            algorithm,
            alpha: self.params.alpha.unwrap_or(d.alpha),
            gamma: self.params.gamma.unwrap_or(d.gamma),
            epsilon: Epsilon { start: self.params.epsilon.unwrap_or(d.epsilon.start), ..d.epsilon },
            lambda: self.params.lambda.unwrap_or(d.lambda),
            improved: crate::learn::Improvements {
                planning: self.params.planning.unwrap_or(d.improved.planning),
                ..d.improved
            },
            ..d
        };
        p.validate()?;
        Ok(p)
    }

    /// The lesson as TOML ([`Lesson::parse`] reads it back the same).
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

/// Where `key = …` is written in `src[from..to]` (a line that starts with the key): the value's
/// first character.
fn key_at(src: &str, from: usize, to: usize, key: &str) -> Option<std::ops::Range<usize>> {
    let mut offset = from;
    for line in src[from..to.min(src.len())].split_inclusive('\n') {
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed.strip_prefix(key)
            && rest.trim_start().starts_with('=')
        {
            let eq = line.find('=').unwrap_or(0);
            let value = line[eq + 1..].len() - line[eq + 1..].trim_start().len();
            let at = offset + eq + 1 + value;
            return Some(at..at + 1);
        }
        offset += line.len();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lessons_parse_check_and_round_trip() {
        let src = "title = \"t\"\nmaze = \"open\"\n[params]\nalpha = 0.3\n[[at]]\nepisode = 0\nnote = \"hi\"\n[[at]]\nepisode = 5\ngamma = 0.5\npause = true\n";
        let l = Lesson::parse(src, "l.toml").expect("valid");
        assert_eq!((l.seed, l.timeline.len(), l.timeline[1].gamma), (1, 2, Some(0.5)));
        assert_eq!(l.start_params(0).expect("params").alpha, 0.3);
        assert_eq!(Lesson::parse(&l.to_toml(), "again").expect("round trip"), l);
        let e = Lesson::parse(&src.replace("gamma = 0.5", "gamma = 1.5"), "l.toml").unwrap_err();
        // at the value itself, not its cue's header
        assert_eq!(e.to_string(), "l.toml:10:9: gamma must be in [0, 1], got 1.5");
        let e = Lesson::parse(
            &src.replace("episode = 5", "episode = 0\n[[at]]\nepisode = 3\n[[at]]\nepisode = 1"),
            "l.toml",
        );
        assert!(e.unwrap_err().message.contains("keep the timeline in order"));
        let e = Lesson::parse("title = \"t\"\nmaze = \"open\"\nspeed = 3\n", "l.toml").unwrap_err();
        assert!(e.to_string().starts_with("l.toml:3:1: unknown field `speed`"), "{e}");
    }

    #[test]
    fn a_claim_that_could_never_hold_is_refused_at_its_key() {
        // each was accepted and failed only when played
        let cue =
            |expect: &str| format!("title = \"t\"\nmaze = \"open\"\n[[at]]\nepisode = 5\n[at.expect]\n{expect}\n");
        for (expect, says) in [
            ("class = \"wavy\"", "l.toml:6:1: expect.class: unknown smoothness class \"wavy\""),
            (
                "optimal_moves_at_least = 1.5",
                "l.toml:6:1: expect.optimal_moves_at_least: a share is in [0, 1], got 1.5",
            ),
            ("max_error_at_most = -1", "l.toml:6:1: expect.max_error_at_most: an error is a number ≥ 0, got -1"),
            ("converged_within = 0", "l.toml:6:1: expect.converged_within: episode 0 is not one of the run's 1 to"),
            ("greedy_path_length = 0", "l.toml:6:1: expect.greedy_path_length: a path to the target takes at least 1"),
        ] {
            let e = Lesson::parse(&cue(expect), "l.toml").unwrap_err().to_string();
            // at its value: the line's key, then ` = `
            let at = format!("l.toml:6:{}: ", expect.find('=').unwrap_or(0) + 3);
            assert!(e.starts_with(&at) && e.contains(says.trim_start_matches("l.toml:6:1: ")), "{expect}: {e}");
        }
        let right = "title = \"t\"\nmaze = \"open\"\ncompare = [\"q\", \"sarsa\"]\n[[at]]\nepisode = 5\n[at.expect_right]\nconverged_at = 99999999\n";
        let e = Lesson::parse(right, "l.toml").unwrap_err().to_string();
        assert!(e.starts_with("l.toml:7:16: expect.converged_at: episode 99999999 is not one of the run's"), "{e}");
        assert!(Lesson::parse(&cue("class = \"smooth\"\noptimal_moves_at_least = 0.9"), "l.toml").is_ok());
    }

    #[test]
    fn hostile_lessons_are_refused_with_their_place() {
        // a note past a screen's worth, and a cue the run would never reach, at their places
        let long = format!("title = \"t\"\nmaze = \"open\"\n[[at]]\nepisode = 5\nnote = \"{}\"\n", "x".repeat(5000));
        let e = Lesson::parse(&long, "l.toml").unwrap_err().to_string();
        assert!(e.starts_with("l.toml:5:8: a note of 5000 bytes, over the limit of 4096"), "{e}");
        let far = "title = \"t\"\nmaze = \"open\"\n[[at]]\nepisode = 9200000000000000000\n";
        let e = Lesson::parse(far, "l.toml").unwrap_err().to_string();
        let budget = crate::learn::Params::default().max_episodes;
        assert!(
            e.starts_with(&format!("l.toml:3:1: episode 9200000000000000000 is past the run's budget of {budget}")),
            "{e}"
        );
        let three = "title = \"t\"\nmaze = \"open\"\ncompare = [\"q\", \"sarsa\", \"improved\"]\n";
        let e = Lesson::parse(three, "l.toml").unwrap_err().to_string();
        assert!(e.contains("compare names two learners, not 3"), "{e}");
        let bad = "title = \"t\"\nmaze = \"open\"\ncompare = [\"q\", \"sarsa\"]\n[params]\nalgorithm = \"fly\"\n";
        let e = Lesson::parse(bad, "l.toml").unwrap_err().to_string();
        assert!(e.starts_with("l.toml:5:1") && e.contains("fly"), "{e}");
        let many: String = (0..=MAX_CUES).fold(String::new(), |s, k| s + &format!("[[at]]\nepisode = {k}\n"));
        let src = format!("title = \"t\"\nmaze = \"open\"\n{many}");
        let start = std::time::Instant::now();
        let e = Lesson::parse(&src, "l.toml").unwrap_err().to_string();
        assert!(e.contains("over the limit of 10000"), "{e}");
        let ok: String = (0..MAX_CUES).fold(String::new(), |s, k| s + &format!("[[at]]\nepisode = {k}\n"));
        assert!(Lesson::parse(&format!("title = \"t\"\nmaze = \"open\"\n{ok}"), "l.toml").is_ok());
        assert!(start.elapsed().as_secs() < 10, "linear, not quadratic: {:?}", start.elapsed());
    }

    #[test]
    fn a_lessons_maze_is_a_built_in_or_a_file_in_its_folder() {
        let tmp = tempfile::Builder::new().prefix("qmaze-lesson-").tempdir().expect("a temporary folder");
        let dir = tmp.path();
        std::fs::create_dir_all(dir.join("sub")).expect("dir");
        std::fs::copy("mazes/open.toml", dir.join("sub/mine.toml")).expect("copy");
        for (maze, ok) in [("open", true), ("sub/mine.toml", true), ("/etc/passwd", false), ("../../etc/passwd", false)]
        {
            let file = dir.join("lesson.toml");
            std::fs::write(&file, format!("title = \"t\"\nmaze = \"{maze}\"\n")).expect("write");
            let got = Lesson::load(&file);
            assert_eq!(got.is_ok(), ok, "{maze}: {:?}", got.err());
            if let Err(e) = got {
                assert!(e.to_string().contains("neither a built-in's name nor a file in the lesson's folder"), "{e}");
            }
        }
    }
}
