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
    /// `title` or a `maze` and no `map`): a lesson is played headless and every claim of its notes checked.
    #[arg(required = true, value_parser = super::utf8_name())]
    pub files: Vec<String>,
    /// Play each lesson on these seeds too, as `1-10` (or one seed): each claim's hold rate is
    /// printed, and a claim that holds on fewer than 9 in 10 of them fails (those marked
    /// `seed_only` are checked on the lesson's own seed).
    #[arg(long, value_name = "A-B", value_parser = parse_seeds)]
    pub seeds: Option<(u64, u64)>,
}

/// `A-B` (A ≤ B, at most 1000 seeds) or `A`.
fn parse_seeds(s: &str) -> Result<(u64, u64), String> {
    let bad = || format!("{s:?}: seeds are a range A-B (as 1-10, at most 1000 seeds) or one seed");
    let (a, b) = s.split_once('-').unwrap_or((s, s));
    let (a, b): (u64, u64) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    if a > b || b - a >= 1000 {
        return Err(bad());
    }
    Ok((a, b))
}

/// One line about a usable maze.
#[must_use]
pub fn summary(maze: &Maze, world: &World) -> String {
    let target = match maze.target.motion {
        Motion::Static => "static target".to_owned(),
        m => format!("{} target", m.name()),
    };
    // no fewest turns where the world's own moves make them meaningless (wind): none said
    let best = plan::baseline(maze).map_or_else(String::new, |b| match b.fewest_turns {
        usize::MAX => format!(", shortest {} moves", b.shortest),
        turns => format!(", shortest {} moves (fewest turns {turns})", b.shortest),
    });
    format!(
        "ok: {} x {}, {} walls, {} moving obstacle(s), {target}, target reachable{best}, {} states",
        maze.width(),
        maze.height(),
        maze.wall_count(),
        maze.obstacles.len(),
        world.states()
    )
}

/// What each learner would need on the live screen (the most any command needs), against the
/// budget: `memory, live: q 21.0 KiB, improved 79.5 KiB, …; the budget 8.0 GiB`.
fn memory(world: &World) -> String {
    let needs: Vec<String> = qmaze::learn::Algorithm::OWN
        .iter()
        .map(|&algorithm| {
            let params = qmaze::learn::Params { algorithm, ..qmaze::learn::Params::default() };
            let need = qmaze::train::memory_need(world, &params, true).bytes();
            let over = if need > qmaze::budget::limit() { " (over the budget)" } else { "" };
            format!("{algorithm} {}{over}", qmaze::budget::size(need))
        })
        .collect();
    format!("memory, live: {}; the budget {}", needs.join(", "), qmaze::budget::size(qmaze::budget::limit()))
}

/// Checks every file; exit 2 if any is bad.
///
/// # Errors
/// Standard output closed.
pub fn run(args: &CheckArgs) -> anyhow::Result<ExitCode> {
    let mut bad = false;
    for f in &args.files {
        if is_lesson(f) {
            bad |= !check_lesson(f, args.seeds)?;
            continue;
        }
        match presets::load_usable(f) {
            Ok((maze, world)) => out!("{f}: {}\n  {}\n", summary(&maze, &world), memory(&world)),
            Err(e) => {
                bad = true;
                out!("{e}\n");
            }
        }
    }
    Ok(if bad { ExitCode::from(super::BAD_INPUT) } else { ExitCode::SUCCESS })
}

/// Whether `f` is a lesson file rather than a maze: a file with a `title` or a `maze` and no
/// `map`. Read up to a maze's limit, so a lesson over its own limit is refused as a lesson, by
/// its size (it was read as a maze: "unknown field `maze`").
fn is_lesson(f: &str) -> bool {
    let path = std::path::Path::new(f);
    path.is_file()
        && qmaze::files::read_text(path, qmaze::files::MAX_MAZE).is_ok_and(|t| qmaze::lesson::is_lesson_text(&t))
}

/// Plays the lesson `f` headless and prints each claim of its notes; `false` if one fails or
/// the lesson is bad. With `seeds`, on each of them.
fn check_lesson(f: &str, seeds: Option<(u64, u64)>) -> anyhow::Result<bool> {
    let path = std::path::Path::new(f);
    let loaded = qmaze::lesson::Lesson::load(path).and_then(|(m, _, l)| Ok((m, l.operate_in(f)?, l)));
    let (maze, operate_in, lesson) = match loaded {
        Ok(v) => v,
        Err(e) => {
            out!("{e}\n");
            return Ok(false);
        }
    };
    if let Some(range) = seeds {
        return on_seeds(f, &lesson, &maze, operate_in.as_ref(), range);
    }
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

/// A claim's tally over seeds: where it is (episode, side, claim), the seeds it held on, the
/// seeds it was checked on, and what the first few that failed showed.
struct Tally {
    at: (u64, usize, String),
    held: u64,
    of: u64,
    seed_only: bool,
    failed: Vec<(u64, String)>,
}

/// The lesson on every seed of `range` (and its own, for its `seed_only` claims): each claim's
/// hold rate; `false` if one holds on fewer than 9 in 10.
fn on_seeds(
    f: &str,
    lesson: &qmaze::lesson::Lesson,
    maze: &Maze,
    operate_in: Option<&Maze>,
    (first, last): (u64, u64),
) -> anyhow::Result<bool> {
    let mut tallies: Vec<Tally> = Vec::new();
    let own = lesson.seed;
    let seeds: Vec<u64> = (first..=last).chain((!(first..=last).contains(&own)).then_some(own)).collect();
    for &seed in &seeds {
        for c in qmaze::lesson::play::check_on(lesson, maze, operate_in, seed)? {
            // the lesson's own seed outside the range counts for its own claims only
            if !(first..=last).contains(&seed) && !c.seed_only {
                continue;
            }
            let at = (c.episode, c.side, c.claim.clone());
            let i = tallies.iter().position(|t| t.at == at).unwrap_or_else(|| {
                tallies.push(Tally { at, held: 0, of: 0, seed_only: c.seed_only, failed: Vec::new() });
                tallies.len() - 1
            });
            let t = &mut tallies[i];
            t.of += 1;
            t.held += u64::from(c.holds);
            if !c.holds && t.failed.len() < 3 {
                t.failed.push((seed, c.seen));
            }
        }
    }
    // at least 9 in 10 of the seeds
    let enough = |t: &Tally| if t.seed_only { t.held == t.of } else { t.held * 10 >= t.of * 9 };
    let good = tallies.iter().filter(|t| enough(t)).count();
    out!(
        "{f}: lesson {:?} on seeds {first}-{last}: {} claims, {good} hold on at least 9 in 10 (seed-only claims: on seed {own})\n",
        lesson.title,
        tallies.len()
    );
    for t in &tallies {
        let (episode, side, claim) = &t.at;
        let side = if lesson.compare.is_some() { ["left: ", "right: "][(*side).min(1)] } else { "" };
        let mark = if enough(t) { "ok  " } else { "FAIL" };
        let rate = if t.seed_only { format!("seed {own} only") } else { format!("{}/{}", t.held, t.of) };
        let seen: Vec<String> = t.failed.iter().map(|(s, what)| format!("seed {s}: {what}")).collect();
        let seen = if seen.is_empty() { String::new() } else { format!(" ({})", seen.join("; ")) };
        out!("  {mark} {rate:>5} episode {episode}: {side}{claim}{seen}\n");
    }
    Ok(good == tallies.len())
}
