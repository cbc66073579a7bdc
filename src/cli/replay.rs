//! `qmaze replay`: an episode of a run as a recording, one frame a step: an asciicast v2 file
//! (`.cast`, for asciinema) or an animated SVG (`.svg`, for a browser or slides).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

/// Options of `replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// The run: its maze, learner, rates and seed.
    #[command(flatten)]
    pub learn: super::LearnArgs,
    /// The episode to record, from 1.
    #[arg(long, value_parser = super::whole::<u64>(1, 1_000_000), allow_negative_numbers = true)]
    pub episode: u64,
    /// The recording: FILE.cast (asciicast v2) or FILE.svg (an animated SVG).
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub out: PathBuf,
    /// Frames (steps) a second.
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    pub fps: f64,
    /// The screen's size, WIDTHxHEIGHT (at least 80x24).
    #[arg(long, default_value = "100x30")]
    pub size: String,
}

/// Records the episode.
///
/// # Errors
/// Always, in a build without the terminal app.
#[cfg(not(feature = "tui"))]
pub fn run(_: &ReplayArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("{}", super::tui::NO_TUI)
}

/// Records the episode.
///
/// # Errors
/// A bad maze, parameter, size or file name; an episode past the run's budget; a file that
/// cannot be written.
#[cfg(feature = "tui")]
pub fn run(args: &ReplayArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context as _;
    use qmaze::tui::recording as rec;
    use std::io::Write as _;
    args.learn.one_side()?;
    let maze_file = std::path::Path::new(&args.learn.maze);
    if maze_file.is_file() {
        qmaze::files::check_distinct(&[("--maze", maze_file), ("--out", &args.out)], 1).map_err(anyhow::Error::msg)?;
    }
    let (maze, _) = qmaze::maze::presets::load_usable(&args.learn.maze)?;
    let maze = args.learn.rewarded(maze);
    let params = args.learn.params();
    params.validate()?;
    let (size, kind) = checked_output(args, params.max_episodes)?;
    // the file is checked before the work, and written as the frames are made: memory stays
    // flat in the episode's length
    qmaze::files::check_writable(&args.out).with_context(|| format!("cannot write {}", args.out.display()))?;
    let (seed, episode) = (args.learn.seed, args.episode);
    let title = format!("{}, episode {episode} ({}, seed {seed})", maze.name, params.algorithm.title());
    // the episode's length, found without drawing: one past the frame limit is refused at once
    // (a cast found it frame by frame, 70 s on 1024 × 1024); an animated SVG's timing needs it
    // before the first frame
    // frames: step 0, then one a step
    let n = usize::try_from(rec::steps_of(&maze, params, seed, episode)?)? + 1;
    let existed = super::was_there(&args.out);
    let mut made = Ok(0);
    let mut prev: Option<ratatui::buffer::Buffer> = None;
    qmaze::files::write_atomic_with(&args.out, |f| {
        if kind == "cast" {
            f.write_all(rec::cast_header(size, &title).as_bytes())?;
        }
        made = rec::each_frame(&maze, params, seed, episode, size, |k, frame| {
            let text = if kind == "cast" {
                rec::cast_frame(k, args.fps, prev.as_ref(), frame)
            } else {
                rec::svg_frame(k, n, args.fps, prev.as_ref(), frame)
            };
            prev = Some(frame.clone());
            f.write_all(text.as_bytes())
        });
        match &made {
            Ok(_) if kind == "svg" => f.write_all(rec::SVG_END.as_bytes()),
            Ok(_) => Ok(()),
            Err(e) => Err(std::io::Error::other(e.to_string())),
        }
    })
    .map_err(|e| match made {
        // the recording's own refusal (too long, not replayable), not the file's
        Err(ref why) => anyhow::anyhow!("{why}"),
        Ok(_) => anyhow::Error::new(e).context(format!("cannot write {}", args.out.display())),
    })?;
    let frames = made?;
    out!("{frames} frames of episode {episode} written to {}{}\n", args.out.display(), super::replaced(existed));
    Ok(ExitCode::SUCCESS)
}

/// The recording's screen size and kind (`cast` or `svg`), checked with its frame rate and
/// episode before any work.
#[cfg(feature = "tui")]
fn checked_output(args: &ReplayArgs, max_episodes: u64) -> anyhow::Result<((u16, u16), String)> {
    anyhow::ensure!(
        args.fps.is_finite() && (0.1..=1000.0).contains(&args.fps),
        "--fps must be in [0.1, 1000], got {}",
        qmaze::shown::number(args.fps)
    );
    // a screen's size, not a maze's: its own range in the message
    let bad_size = || anyhow::anyhow!("--size must be from 80x24 to 400x200, got {}", qmaze::shown::text(&args.size));
    let (w, h) = qmaze::maze::parse_size(&args.size).map_err(|_| bad_size())?;
    let size = (u16::try_from(w).unwrap_or(u16::MAX), u16::try_from(h).unwrap_or(u16::MAX));
    if !(80..=400).contains(&size.0) || !(24..=200).contains(&size.1) {
        return Err(bad_size());
    }
    let kind = args.out.extension().and_then(|e| e.to_str()).unwrap_or_default().to_owned();
    anyhow::ensure!(
        kind == "cast" || kind == "svg",
        "--out must end in .cast (asciicast) or .svg (animated SVG): {}",
        args.out.display()
    );
    anyhow::ensure!(
        args.episode <= max_episodes,
        "episode {} is past the run's budget of {max_episodes} episodes",
        args.episode,
    );
    Ok((size, kind))
}
