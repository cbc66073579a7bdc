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
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub episode: u64,
    /// The recording: FILE.cast (asciicast v2) or FILE.svg (an animated SVG).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Frames (steps) a second.
    #[arg(long, default_value_t = 8.0)]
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
    args.learn.one_side()?;
    let (maze, _) = qmaze::maze::presets::load_usable(&args.learn.maze)?;
    let maze = args.learn.rewarded(maze);
    let params = args.learn.params();
    params.validate()?;
    anyhow::ensure!(
        args.fps.is_finite() && (0.1..=1000.0).contains(&args.fps),
        "--fps must be in [0.1, 1000], got {}",
        args.fps
    );
    let (w, h) = qmaze::maze::parse_size(&args.size)?;
    let size = (u16::try_from(w).unwrap_or(u16::MAX), u16::try_from(h).unwrap_or(u16::MAX));
    anyhow::ensure!(
        size.0 >= 80 && size.1 >= 24 && size.0 <= 400 && size.1 <= 200,
        "--size must be from 80x24 to 400x200, got {}",
        args.size
    );
    let kind = args.out.extension().and_then(|e| e.to_str()).unwrap_or_default().to_owned();
    anyhow::ensure!(
        kind == "cast" || kind == "svg",
        "--out must end in .cast (asciicast) or .svg (animated SVG): {}",
        args.out.display()
    );
    anyhow::ensure!(
        args.episode <= params.max_episodes,
        "episode {} is past the run's budget of {} episodes",
        args.episode,
        params.max_episodes
    );
    let frames = qmaze::tui::recording::frames(&maze, params, args.learn.seed, args.episode, size)?;
    let title =
        format!("{}, episode {} ({}, seed {})", maze.name, args.episode, params.algorithm.title(), args.learn.seed);
    let text = if kind == "cast" {
        qmaze::tui::recording::cast(&frames, args.fps, &title)
    } else {
        qmaze::tui::recording::animated_svg(&frames, args.fps)
    };
    out!(
        "{}",
        super::render::write_svg(&args.out, &format!("{} frames of episode {}", frames.len(), args.episode), &text)?
    );
    Ok(ExitCode::SUCCESS)
}
