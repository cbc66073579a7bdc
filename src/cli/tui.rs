//! `qmaze tui` (and `qmaze` alone).

use std::io::IsTerminal as _;
use std::process::ExitCode;

use anyhow::bail;
use clap::Args;

use qmaze::maze::presets;

use super::LearnArgs;

/// Options of the live screen.
#[derive(Debug, Args)]
pub struct TuiArgs {
    #[command(flatten)]
    pub learn: LearnArgs,
    /// Plain ASCII glyphs, for terminals without Unicode.
    #[arg(long)]
    pub ascii: bool,
}

/// Opens the live screen.
///
/// # Errors
/// No terminal, a bad maze or parameter.
pub fn run(args: &TuiArgs) -> anyhow::Result<ExitCode> {
    let (maze, _) = presets::load_usable(&args.learn.maze)?;
    let params = args.learn.params();
    params.validate()?;
    if !std::io::stdout().is_terminal() || !std::io::stdin().is_terminal() {
        bail!("the live screen needs a terminal; for headless runs see `qmaze --help` (train, check, operate)");
    }
    crate::tui::run(maze, params, args.learn.seed, args.ascii)?;
    Ok(ExitCode::SUCCESS)
}
