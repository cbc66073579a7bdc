//! `qmaze tui` (and `qmaze` alone).

use std::process::ExitCode;

use anyhow::bail;
use clap::Args;

use super::LearnArgs;

/// Options of the live screen.
#[derive(Debug, Args)]
pub struct TuiArgs {
    #[command(flatten)]
    pub learn: LearnArgs,
    /// Open the side-by-side view of two learners, as `q,improved` (any two of q, improved,
    /// sarsa); `--alpha`, `--gamma` and `--epsilon` then take one value per side (`0.3,0.5`).
    #[arg(long, value_name = "A,B", value_parser = parse_pair)]
    pub compare: Option<[qmaze::learn::Algorithm; 2]>,
    /// Play a lesson file (see `lessons/`): its maze, parameters, seed and timeline replace
    /// the options above.
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub lesson: Option<std::path::PathBuf>,
    /// Plain ASCII glyphs, for terminals without Unicode.
    #[arg(long)]
    pub ascii: bool,
    /// Where `x` writes the learning curves as CSV [default: qmaze-curves-MAZE-seedN.csv].
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub export: Option<std::path::PathBuf>,
    /// Run on when the live run converges (by default it pauses there once; `C` switches).
    #[arg(long)]
    pub no_pause_at_convergence: bool,
    /// Operate in this harder world (`m`): a maze of the same size and target cells, such as
    /// open-dynamic for open.
    #[arg(long, value_name = "MAZE", value_parser = super::utf8_name())]
    pub operate_in: Option<String>,
    /// Key bindings file [default: $XDG_CONFIG_HOME/qmaze/keys.toml or ~/.config/qmaze/keys.toml, if present].
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub keys: Option<std::path::PathBuf>,
}

fn parse_pair(s: &str) -> Result<[qmaze::learn::Algorithm; 2], String> {
    let (a, b) = s.split_once(',').ok_or_else(|| format!("{s:?}: name two learners, as q,improved"))?;
    let learner = |s: &str| s.trim().parse().map_err(|e: qmaze::names::UnknownName| e.to_string());
    Ok([learner(a)?, learner(b)?])
}

#[cfg(feature = "tui")]
/// The key bindings: the defaults, with the keys file's (named, or the default one) applied.
///
/// # Errors
/// A keys file that cannot be read or is not one.
pub fn keymap(given: Option<&std::path::Path>) -> anyhow::Result<qmaze::tui::keymap::Keymap> {
    Ok(match keys_file(given) {
        None => qmaze::tui::keymap::Keymap::default(),
        Some(path) => {
            let name = path.display().to_string();
            let src = qmaze::files::read_text(&path, qmaze::files::MAX_KEYS)
                .map_err(|e| anyhow::anyhow!("{name}: cannot read: {e}"))?;
            qmaze::tui::keymap::Keymap::with_overrides(&src, &name)?
        }
    })
}

#[cfg(feature = "tui")]
/// Fails unless both ends are a terminal.
///
/// # Errors
/// Not a terminal.
pub fn need_terminal() -> anyhow::Result<()> {
    use std::io::IsTerminal as _;
    if !std::io::stdout().is_terminal() || !std::io::stdin().is_terminal() {
        bail!("the live screen needs a terminal; for headless runs see `qmaze --help` (train, check, operate)");
    }
    Ok(())
}

#[cfg(feature = "tui")]
/// The keys file named, or the default one if it exists.
fn keys_file(given: Option<&std::path::Path>) -> Option<std::path::PathBuf> {
    if let Some(p) = given {
        return Some(p.to_path_buf());
    }
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(std::path::PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| std::path::PathBuf::from(h).join(".config")))?;
    Some(base.join("qmaze").join("keys.toml")).filter(|p| p.exists())
}

/// Without the terminal app (built with `--no-default-features`), the live screen is refused.
///
/// # Errors
/// Always.
#[cfg(not(feature = "tui"))]
pub fn run(_: &TuiArgs) -> anyhow::Result<ExitCode> {
    bail!("{NO_TUI}")
}

/// What a build without the terminal app says when asked for it.
#[cfg(not(feature = "tui"))]
pub const NO_TUI: &str = "this qmaze was built without the terminal app (cargo feature `tui`); the headless commands are train, check, operate, sweep, paper, textbook, generate";

#[cfg(feature = "tui")]
/// Opens the live screen.
///
/// # Errors
/// No terminal, a bad maze or parameter.
pub fn run(args: &TuiArgs) -> anyhow::Result<ExitCode> {
    if let Some(path) = &args.lesson {
        return run_lesson(args, path);
    }
    let mut loaded = qmaze::tui::effect::load(&args.learn.maze)?;
    loaded.maze = args.learn.rewarded(loaded.maze);
    let params = args.learn.params();
    params.validate()?;
    let compare = match args.compare {
        None => {
            args.learn.one_side()?;
            None
        }
        Some([a, b]) => {
            let sides = [
                qmaze::learn::Params { algorithm: a, ..args.learn.params_of(0) },
                qmaze::learn::Params { algorithm: b, ..args.learn.params_of(1) },
            ];
            for p in &sides {
                p.validate()?;
            }
            Some(sides)
        }
    };
    let operate_in = match &args.operate_in {
        None => None,
        Some(spec) => {
            Some(super::operate::operate_in(spec, &qmaze::world::World::new(&loaded.maze)?, args.learn.slip)?.0)
        }
    };
    let keys = keymap(args.keys.as_deref())?;
    need_terminal()?;
    let start = qmaze::tui::AppStart {
        maze: loaded.maze,
        file: loaded.file,
        comments: loaded.comments,
        editor: None,
        export: args.export.clone(),
        compare,
        lesson: None,
        lesson_file: None,
        pause_at_convergence: !args.no_pause_at_convergence,
        operate_in,
    };
    Ok(qmaze::tui::run(start, params, args.learn.seed, args.ascii, keys)?.exit_code())
}

#[cfg(feature = "tui")]
fn run_lesson(args: &TuiArgs, path: &std::path::Path) -> anyhow::Result<ExitCode> {
    let l = qmaze::tui::effect::load_lesson(path)?;
    let keys = keymap(args.keys.as_deref())?;
    need_terminal()?;
    let start = qmaze::tui::AppStart {
        maze: l.maze.maze,
        file: l.maze.file,
        comments: l.maze.comments,
        editor: None,
        export: args.export.clone(),
        compare: l.compare,
        lesson: Some((l.title, l.cues)),
        lesson_file: Some(l.path),
        pause_at_convergence: false,
        operate_in: l.operate_in,
    };
    Ok(qmaze::tui::run(start, l.params, l.seed, args.ascii, keys)?.exit_code())
}
