//! `qmaze check FILE…`

use std::process::ExitCode;

use clap::Args;

use qmaze::maze::{Maze, Motion, presets};
use qmaze::plan;
use qmaze::world::World;

/// Options of `check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Maze files or built-in names, or lesson files (under `lessons/`, or any file with a
    /// `title` and no `map`): a lesson is played headless and every claim of its notes checked.
    #[arg(required = true)]
    pub files: Vec<String>,
}

/// One line about a usable maze.
#[must_use]
pub fn summary(maze: &Maze, world: &World) -> String {
    let target = match maze.target.motion {
        Motion::Static => "static target".to_owned(),
        m => format!("{} target", m.name()),
    };
    let best = plan::baseline(maze)
        .map_or_else(String::new, |b| format!(", shortest {} moves (fewest turns {})", b.shortest, b.fewest_turns));
    format!(
        "ok: {} x {}, {} walls, {} moving obstacle(s), {target}, target reachable{best}, {} states",
        maze.width(),
        maze.height(),
        maze.wall_count(),
        maze.obstacles.len(),
        world.states()
    )
}

/// Checks every file; exit 2 if any is bad.
///
/// # Errors
/// Standard output closed.
pub fn run(args: &CheckArgs) -> anyhow::Result<ExitCode> {
    let mut bad = false;
    for f in &args.files {
        if is_lesson(f) {
            bad |= !check_lesson(f)?;
            continue;
        }
        match presets::load_usable(f) {
            Ok((maze, world)) => out!("{f}: {}\n", summary(&maze, &world)),
            Err(e) => {
                bad = true;
                out!("{e}\n");
            }
        }
    }
    Ok(if bad { ExitCode::from(super::BAD_INPUT) } else { ExitCode::SUCCESS })
}

/// Whether `f` is a lesson file rather than a maze: a file with a `title` and no `map`.
fn is_lesson(f: &str) -> bool {
    let path = std::path::Path::new(f);
    path.is_file()
        && qmaze::qfile::read_text(path, qmaze::qfile::MAX_LESSON)
            .ok()
            .and_then(|t| t.parse::<toml::Table>().ok())
            .is_some_and(|t| t.contains_key("title") && !t.contains_key("map"))
}

/// Plays the lesson `f` headless and prints each claim of its notes; `false` if one fails or
/// the lesson is bad.
fn check_lesson(f: &str) -> anyhow::Result<bool> {
    let path = std::path::Path::new(f);
    let loaded = qmaze::lesson::Lesson::load(path).and_then(|(m, _, l)| Ok((m, l.operate_in(f)?, l)));
    let (maze, operate_in, lesson) = match loaded {
        Ok(v) => v,
        Err(e) => {
            out!("{e}\n");
            return Ok(false);
        }
    };
    let checked = qmaze::lesson::play::check(&lesson, &maze, operate_in.as_ref())?;
    let failed = checked.iter().filter(|c| !c.holds).count();
    out!("{f}: lesson {:?}, {} claims, {} hold\n", lesson.title, checked.len(), checked.len() - failed);
    for c in &checked {
        let side = if lesson.compare.is_some() { ["left: ", "right: "][c.side.min(1)] } else { "" };
        let mark = if c.holds { "ok  " } else { "FAIL" };
        let seen = if c.holds { String::new() } else { format!(" (the run shows {})", c.seen) };
        out!("  {mark} episode {}: {side}{}{seen}\n", c.episode, c.claim);
    }
    Ok(failed == 0)
}
