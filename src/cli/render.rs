//! `qmaze render`: a learned policy as a print-ready SVG figure (and `train --render`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use clap::Args;

use qmaze::learn::QTable;
use qmaze::maze::presets;
use qmaze::world::World;

/// Options of `render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The maze the table was learned on: a file or a built-in name.
    #[arg(long, short, default_value = presets::DEFAULT, value_parser = super::utf8_name())]
    pub maze: String,
    /// The Q-table saved by `qmaze train --save-q`.
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub q: PathBuf,
    /// The figure to write (SVG).
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub out: PathBuf,
    /// CS188's four values a cell instead of the policy's arrows.
    #[arg(long)]
    pub four_values: bool,
    /// The figure's title [default: the maze and the table's file].
    #[arg(long)]
    pub title: Option<String>,
}

/// Writes the figure of `q` on `world` to `out`; what to say of it (and whether it replaced a
/// file).
///
/// # Errors
/// The file cannot be written (an old one is then untouched).
pub fn write_figure(out: &Path, title: &str, world: &World, q: &QTable, four_values: bool) -> anyhow::Result<String> {
    write_svg(out, "figure", &qmaze::svg::policy::policy(title, world, q, four_values))
}

/// Writes `svg` (or any text) to `out` through the atomic writer; `WHAT written to OUT`, and
/// whether it replaced a file that was there.
///
/// # Errors
/// The file cannot be written (an old one is then untouched).
pub fn write_svg(out: &Path, what: &str, svg: &str) -> anyhow::Result<String> {
    let existed = super::was_there(out);
    qmaze::files::write_atomic(out, svg.as_bytes()).with_context(|| format!("cannot write {}", out.display()))?;
    Ok(format!("{what} written to {}{}\n", out.display(), super::replaced(existed)))
}

/// Renders the table.
///
/// # Errors
/// A bad maze, a table of another maze, a file that cannot be written.
pub fn run(args: &RenderArgs) -> anyhow::Result<ExitCode> {
    let maze_file = Path::new(&args.maze);
    let mut files: Vec<(&str, &Path)> = if maze_file.is_file() { vec![("--maze", maze_file)] } else { vec![] };
    files.push(("--q", &args.q));
    let inputs = files.len();
    files.push(("--out", &args.out));
    qmaze::files::check_distinct(&files, inputs).map_err(anyhow::Error::msg)?;
    let (maze, world) = presets::load_usable(&args.maze)?;
    let q = qmaze::qfile::load(&args.q, &world)?;
    let title = args.title.clone().unwrap_or_else(|| format!("{} · the Q-table of {}", maze.name, args.q.display()));
    out!("{}", write_figure(&args.out, &title, &world, &q, args.four_values)?);
    Ok(ExitCode::SUCCESS)
}
