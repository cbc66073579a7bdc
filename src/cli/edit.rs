//! `qmaze edit [FILE]`: the maze editor, and training on what it makes.

use std::process::ExitCode;

use clap::Args;

use super::LearnArgs;

/// Options of the editor.
#[derive(Debug, Args)]
pub struct EditArgs {
    /// The maze file to edit; a new maze when it does not exist yet.
    #[arg(value_parser = super::utf8_path())]
    pub file: Option<std::path::PathBuf>,
    /// The size of a new maze, as WIDTHxHEIGHT (asked for when not given).
    #[arg(long, value_parser = |s: &str| qmaze::maze::parse_size(s).map_err(|e| e.to_string()))]
    pub size: Option<(usize, usize)>,
    /// Training, once back from the editor (`T`), uses these.
    #[command(flatten)]
    pub learn: LearnArgs,
    /// Plain ASCII glyphs, for terminals without Unicode.
    #[arg(long)]
    pub ascii: bool,
    /// Key bindings file of the live screen (see `qmaze tui --help`).
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub keys: Option<std::path::PathBuf>,
}

/// Without the terminal app, the editor is refused.
///
/// # Errors
/// Always.
#[cfg(not(feature = "tui"))]
pub fn run(_: &EditArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("{}", super::tui::NO_TUI)
}

#[cfg(feature = "tui")]
/// Opens the editor.
///
/// # Errors
/// No terminal; a file that exists but is not a maze (with its line and column); a bad
/// parameter.
pub fn run(args: &EditArgs) -> anyhow::Result<ExitCode> {
    use qmaze::maze::presets;
    use qmaze::tui::editor::Editor;
    let editor = if let Some(path) = &args.file {
        Editor::open(path, args.size)?
    } else {
        let (w, h) = args.size.unwrap_or((16, 16));
        let mut ed = Editor::new(qmaze::maze::Maze::empty(w, h), None, false);
        if args.size.is_none() {
            ed.prompt = Some(qmaze::tui::editor::Prompt::Size(qmaze::maze::format_size(w, h)));
        }
        ed
    };
    args.learn.one_side()?;
    let params = args.learn.params();
    params.validate()?;
    let keys = super::tui::keymap(args.keys.as_deref())?;
    super::tui::need_terminal()?;
    // the trainer starts on the edited maze when it can be trained on, else on the default
    let (maze, file) = if editor.check.problem.is_none() {
        (editor.maze.clone(), args.file.clone().filter(|p| p.exists()))
    } else {
        (presets::load_usable(presets::DEFAULT)?.0, None)
    };
    let start = qmaze::tui::AppStart {
        lesson_file: None,
        maze,
        file,
        comments: false,
        editor: Some(Box::new(editor)),
        export: None,
        compare: None,
        lesson: None,
        pause_at_convergence: true,
        operate_in: None,
    };
    Ok(qmaze::tui::run(start, params, args.learn.seed, args.ascii, keys)?.exit_code())
}
