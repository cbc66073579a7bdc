//! What the editor does with an action: its own keys (from its keymap, see
//! [`crate::tui::keymap`]), its questions' answers and lines of input, and mouse strokes.

use ratatui::layout::{Rect, Size};

use crate::maze::generate;
use crate::maze::presets::{self, PAPER};
use crate::tui::keymap::Action;

use super::{Editor, Prompt, SaveRequest};

/// Carries out an action; a save it asks for is returned, for the app to write.
#[must_use]
pub fn apply(ed: &mut Editor, action: Action, screen: Size) -> Vec<super::Request> {
    let save = apply_action(ed, action, screen);
    let mut requests: Vec<super::Request> = save.map(super::Request::Save).into_iter().collect();
    requests.extend(ed.take_requests());
    requests
}

/// The action's own work; a save it asks for.
fn apply_action(ed: &mut Editor, action: Action, screen: Size) -> Option<SaveRequest> {
    if !matches!(action, Action::StrokeTo(..) | Action::StrokeEnd) {
        ed.message = None;
    }
    if ed.prompt.is_some() {
        return prompt_action(ed, action);
    }
    let mut move_by = |dx: i64, dy: i64| {
        let x = (i64::from(ed.cursor.x) + dx).clamp(0, ed.maze.width() as i64 - 1);
        let y = (i64::from(ed.cursor.y) + dy).clamp(0, ed.maze.height() as i64 - 1);
        ed.cursor = crate::maze::Pos::new(x as u32, y as u32);
    };
    match action {
        Action::CursorUp => move_by(0, -1),
        Action::CursorDown => move_by(0, 1),
        Action::CursorLeft => move_by(-1, 0),
        Action::CursorRight => move_by(1, 0),
        Action::ToggleWall => ed.toggle_wall(),
        Action::CycleKind => ed.cycle_kind(),
        Action::PlaceStart => ed.place_start(),
        Action::PlaceTarget => ed.place_target(),
        Action::AddObstacle => ed.add_obstacle(),
        Action::AddWaypoint => ed.add_waypoint(),
        Action::RemoveWaypoint => ed.remove_waypoint(),
        Action::SelectNext => ed.select_next(),
        Action::CycleMotion => ed.cycle_motion(),
        Action::PeriodDown => ed.period(false),
        Action::PeriodUp => ed.period(true),
        Action::DeleteSelected => ed.delete_selected(),
        Action::SetArea => ed.area(false),
        Action::ClearArea => ed.area(true),
        Action::FillWalls => ed.rectangle(true),
        Action::FillFree => ed.rectangle(false),
        Action::ClearMaze => ed.clear(),
        Action::Resize => ed.ask_line(Prompt::Size(crate::maze::format_size(ed.maze.width(), ed.maze.height()))),
        Action::Generate => ed.prompt = Some(Prompt::Generate),
        Action::Undo => ed.undo(),
        Action::Redo => ed.redo(),
        Action::Save => return ed.save_here(),
        Action::SaveAs => {
            let name = ed.path.as_ref().map_or_else(|| format!("{}.toml", ed.maze.name), |p| p.display().to_string());
            ed.ask_line(Prompt::SaveAs(name));
        }
        Action::Train => ed.train(None),
        Action::Help => ed.help = true,
        Action::Quit => ed.close(false),
        Action::Cancel => {
            ed.anchor = None;
            ed.selected = None;
        }
        Action::StrokeBegin(..) | Action::StrokeTo(..) | Action::StrokeEnd => stroke(ed, action, screen),
        _ => {}
    }
    None
}

/// The mouse's stroke of walls (left) or free cells (right) over the grid.
fn stroke(ed: &mut Editor, action: Action, screen: Size) {
    match action {
        Action::StrokeBegin(col, row, walls) => {
            if let Some(p) = cell(ed, screen, col, row) {
                ed.stroke_begin(p, walls);
            }
        }
        Action::StrokeTo(col, row) => {
            if let Some(p) = cell(ed, screen, col, row) {
                ed.stroke_to(p);
            }
        }
        Action::StrokeEnd => ed.stroke_end(),
        _ => {}
    }
}

/// The maze cell under a screen position.
fn cell(ed: &Editor, screen: Size, col: u16, row: u16) -> Option<crate::maze::Pos> {
    super::view::cell_at(ed, Rect::new(0, 0, screen.width, screen.height), col, row)
}

/// An action while a question or a line of input is open.
fn prompt_action(ed: &mut Editor, action: Action) -> Option<SaveRequest> {
    let prompt = ed.prompt.take()?;
    match prompt {
        Prompt::Size(text) => line(ed, action, text, Prompt::Size, |ed, t| match crate::maze::parse_size(t) {
            Ok((w, h)) => {
                ed.resize(w, h);
                (true, None)
            }
            Err(e) => {
                ed.message = Some(e.to_string());
                (false, None)
            }
        }),
        Prompt::SaveAs(text) => line(ed, action, text, Prompt::SaveAs, |ed, t| match save_path(t) {
            Ok(path) => (true, ed.save(path, false)),
            Err(why) => {
                ed.message = Some(why);
                (false, None)
            }
        }),
        Prompt::Random(text) => line(ed, action, text, Prompt::Random, |ed, t| (random(ed, t), None)),
        Prompt::Generate => {
            generate_action(ed, action);
            None
        }
        Prompt::Unsaved => unsaved_action(ed, action),
        Prompt::DropComments(path) | Prompt::Overwrite(path) | Prompt::ChangedOnDisk(path) if action == Action::Yes => {
            ed.save(path, true)
        }
        p @ (Prompt::DropComments(_) | Prompt::Overwrite(_) | Prompt::ChangedOnDisk(_)) => {
            if matches!(action, Action::No | Action::Cancel) {
                ed.close_after_save = false;
                ed.quit_app = false;
            } else {
                ed.prompt = Some(p);
            }
            None
        }
        Prompt::KeepQ => {
            match action {
                Action::Yes => ed.train(Some(true)),
                Action::No => ed.train(Some(false)),
                Action::Cancel => {}
                _ => ed.prompt = Some(Prompt::KeepQ),
            }
            None
        }
    }
}

/// The choice of maze to generate.
fn generate_action(ed: &mut Editor, action: Action) {
    match action {
        Action::GenerateRandom => ed.ask_line(Prompt::Random(String::from("20 1"))),
        Action::GeneratePerfect => {
            let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(ed.seed);
            ed.seed += 1;
            ed.replace(generate::perfect(ed.maze.width(), ed.maze.height(), &mut rng));
        }
        a => {
            if let Some(name) = a.paper_maze().map(|i| PAPER[i])
                && let Some(Ok(m)) = presets::builtin(name)
            {
                ed.replace(m);
                ed.message = Some(format!("the paper's {name} maze"));
            }
        }
    }
}

/// Unsaved edits on the way out: save and leave, leave without them, or stay.
fn unsaved_action(ed: &mut Editor, action: Action) -> Option<SaveRequest> {
    match action {
        Action::Save => {
            ed.close_after_save = true;
            let request = ed.save_here();
            if request.is_none() && ed.prompt.is_none() {
                // refused (the status line says why): stay, and the app does not quit
                ed.close_after_save = false;
                ed.quit_app = false;
            }
            request
        }
        Action::Discard => {
            ed.close(true);
            None
        }
        Action::Cancel | Action::No => {
            // stay: and the app does not quit either
            ed.quit_app = false;
            None
        }
        _ => {
            ed.prompt = Some(Prompt::Unsaved);
            None
        }
    }
}

/// A line of input: typing, Backspace, Cancel, Submit (`submit` returns whether to close the
/// prompt, its message saying why not, and a save it asks for). The first character typed
/// into a suggested line replaces it.
fn line(
    ed: &mut Editor,
    action: Action,
    text: String,
    make: fn(String) -> Prompt,
    submit: impl FnOnce(&mut Editor, &str) -> (bool, Option<SaveRequest>),
) -> Option<SaveRequest> {
    let mut input = crate::tui::input::Input { text, fresh: ed.fresh_input };
    let full = !input.fresh && input.text.chars().count() >= MAX_LINE;
    input.type_action(action, MAX_LINE, |_| true);
    if full && matches!(action, Action::Type(_)) {
        // a character past the limit is refused with a word, not dropped without one
        ed.message = Some(format!("at most {MAX_LINE} characters"));
    }
    ed.fresh_input = input.fresh;
    match action {
        Action::Cancel => None,
        Action::Submit => {
            ed.fresh_input = false;
            let (done, request) = submit(ed, &input.text);
            if !done {
                ed.prompt = Some(make(input.text));
            }
            request
        }
        _ => {
            ed.prompt = Some(make(input.text));
            None
        }
    }
}

/// The longest line of input (a path, as the system allows one).
const MAX_LINE: usize = 4096;

/// The file a typed name saves to: trimmed, each part at most 255 bytes (what a file system
/// allows), `.toml` added where it has no extension (the picker and `--maze` look for it).
pub(crate) fn save_path(typed: &str) -> Result<std::path::PathBuf, String> {
    let t = typed.trim();
    if t.is_empty() {
        return Err(String::from("type the file's path"));
    }
    let mut path = std::path::PathBuf::from(t);
    if path.extension().is_none() {
        path.set_extension("toml");
    }
    if let Some(long) = path.iter().find(|part| part.len() > 255) {
        return Err(format!(
            "a file name is at most 255 bytes; this one is {} (\"{}…\")",
            long.len(),
            long.to_string_lossy().chars().take(12).collect::<String>()
        ));
    }
    Ok(path)
}

/// Random obstacles from `DENSITY SEED` (density in percent of the cells), nothing more.
fn random(ed: &mut Editor, text: &str) -> bool {
    let mut parts = text.split_whitespace();
    let density =
        parts.next().and_then(|d| d.trim_end_matches('%').parse::<f64>().ok()).filter(|d| (0.0..=90.0).contains(d));
    let seed = parts.next().map_or(Some(1), |s| s.parse::<u64>().ok());
    let (Some(density), Some(seed), None) = (density, seed, parts.next()) else {
        ed.message = Some(String::from("type the density in percent (0 to 90) and a seed, as: 20 7"));
        return false;
    };
    let (width, height) = (ed.maze.width(), ed.maze.height());
    let count = ((width * height - 2) as f64 * density / 100.0).round() as usize;
    // made off the screen's thread: the screen goes on while it is made
    ed.request(super::Request::Generate(super::GenerateRequest { width, height, count, seed }));
    ed.message = Some(format!("placing {count} random obstacles…"));
    true
}
