//! The default bindings of every mode, one table each: the key, the action,
//! what it does in a few words, and its short name on the key bar if it is there.

use ratatui::crossterm::event::KeyCode;

use super::{Action, Key, KeyMode};

/// One default binding.
#[derive(Debug, Clone, Copy)]
pub struct Def {
    /// The key.
    pub key: Key,
    /// The action.
    pub action: Action,
    /// What it does (the help's line).
    pub help: &'static str,
    /// Its short name on the key bar, if it is there.
    pub bar: Option<&'static str>,
}

const fn key(code: KeyCode, action: Action, help: &'static str, bar: Option<&'static str>) -> Def {
    Def { key: Key { code, ctrl: false }, action, help, bar }
}

const fn ch(c: char, action: Action, help: &'static str, bar: Option<&'static str>) -> Def {
    key(KeyCode::Char(c), action, help, bar)
}

const fn ctrl(c: char, action: Action, help: &'static str) -> Def {
    Def { key: Key { code: KeyCode::Char(c), ctrl: true }, action, help, bar: None }
}

use Action as A;
use KeyCode as K;

// The view's keys, the same in every mode that has them (the live screen, the replay, side by
// side, driving, the editor's picture): one definition each.
/// The heatmap's scale.
/// Tab: the next lines of a lesson's note (the live screen and side by side).
const NOTE: Def = key(K::Tab, A::ScrollNote, "lesson note: next lines", None);
const HEATMAP: Def = ch('H', A::ToggleHeatmap, "heatmap: off/linear/±/rank", None);
/// The policy arrows.
const ARROWS: Def = ch('V', A::ToggleArrows, "policy arrows on/off", None);
/// The greedy path.
const GREEDY_PATH: Def = ch('t', A::TogglePath, "greedy path on/off", None);
/// The screen as a picture.
const PICTURE: Def = ch('P', A::SaveScreen, "the screen as an SVG picture", None);
/// Zoom.
const ZOOM: Def = ch('z', A::ToggleZoom, "zoom out / in", None);
/// The curves' window.
const CURVE_WINDOW: Def = ch('W', A::CycleCurveWindow, "curves: all/last/since change", None);
/// The curves' episode axis.
const LOG_X: Def = ch('X', A::ToggleLogX, "curves: log / linear episodes", None);

const LIVE: &[Def] = &[
    ch(' ', A::TogglePause, "pause / resume", Some("run")),
    ch('.', A::Step, "one step", Some("step")),
    ch('n', A::Episode, "one / ten episodes", Some("episode")),
    ch('N', A::TenEpisodes, "one / ten episodes", None),
    ch('[', A::Slower, "slower / faster (up to turbo)", Some("slow")),
    ch(']', A::Faster, "slower / faster (up to turbo)", Some("fast")),
    ch('a', A::AlphaDown, "α − / + 0.05", None),
    ch('A', A::AlphaUp, "α − / + 0.05", None),
    ch('g', A::GammaDown, "γ − / + 0.05", None),
    ch('G', A::GammaUp, "γ − / + 0.05", None),
    ch('e', A::EpsilonDown, "ε − / + 0.05", None),
    ch('E', A::EpsilonUp, "ε − / + 0.05", None),
    ch('u', A::SlipDown, "slip (noisy moves) − / + 0.1", None),
    ch('U', A::SlipUp, "slip (noisy moves) − / + 0.1", None),
    ch('m', A::ToggleStage, "stage: learn ↔ operate", Some("stage")),
    ch('b', A::CycleDriver, "operate: next driver", None),
    ch('C', A::ToggleConvergencePause, "pause at convergence on/off", None),
    CURVE_WINDOW,
    LOG_X,
    ch('1', A::UseQ, "Q-learning / improved / SARSA", None),
    ch('2', A::UseImproved, "Q-learning / improved / SARSA", None),
    ch('3', A::UseSarsa, "Q-learning / improved / SARSA", None),
    ch('4', A::UseExpectedSarsa, "expected SARSA / double Q", None),
    ch('5', A::UseDoubleQ, "expected SARSA / double Q", None),
    ch('6', A::UseQLambda, "Q(λ) / SARSA(λ), with traces", None),
    ch('7', A::UseSarsaLambda, "Q(λ) / SARSA(λ), with traces", None),
    ch('8', A::UseDynaQ, "Dyna-Q / your agent (--agent)", None),
    ch('9', A::UseAgent, "Dyna-Q / your agent (--agent)", None),
    ch('p', A::CycleParts, "improved: next parts", None),
    ch('r', A::ResetQ, "reset the Q-table", None),
    ch('s', A::NewSeed, "new seed", None),
    HEATMAP,
    ARROWS,
    ch('O', A::ToggleOptimal, "maze: Q* (solved) / Q", None),
    ch('D', A::Drive, "drive the robot by hand", None),
    ch('T', A::ToggleTraces, "maze: traces e(s,a) / Q", None),
    GREEDY_PATH,
    PICTURE,
    ch('F', A::TogglePresentation, "presentation: maze only", None),
    ch('Q', A::ToggleFourValues, "four values per cell", None),
    ch('f', A::Follow, "view follows the robot", None),
    ZOOM,
    key(K::Up, A::CursorUp, "cursor up / down", None),
    ch('k', A::CursorUp, "cursor up / down", None),
    key(K::Down, A::CursorDown, "cursor up / down", None),
    ch('j', A::CursorDown, "cursor up / down", None),
    key(K::Left, A::CursorLeft, "cursor left / right", None),
    ch('h', A::CursorLeft, "cursor left / right", None),
    key(K::Right, A::CursorRight, "cursor left / right", None),
    ch('l', A::CursorRight, "cursor left / right", None),
    ch('w', A::OpenSweep, "α × γ sweep view", None),
    ch('o', A::OpenPicker, "open another maze or a lesson", Some("open")),
    ch('i', A::Edit, "edit this maze", None),
    ch('x', A::ExportCsv, "curves to a CSV file", None),
    ch('R', A::Replay, "replay an episode", None),
    ch('c', A::Compare, "side-by-side view", None),
    ch('L', A::SaveLesson, "save run as a lesson", None),
    NOTE,
    ch('?', A::Help, "help", Some("help")),
    ch('q', A::Quit, "quit", Some("quit")),
];

const REPLAY: &[Def] = &[
    key(K::Left, A::Back, "one step back", Some("back")),
    ch('h', A::Back, "one step back", None),
    ch(',', A::Back, "one step back", None),
    key(K::Right, A::Forward, "one step on", Some("forward")),
    ch('l', A::Forward, "one step on", None),
    ch('.', A::Forward, "one step on", None),
    key(K::Home, A::ToStart, "to the episode's start", Some("start")),
    ch('0', A::ToStart, "to the episode's start", None),
    key(K::End, A::ToEnd, "to its end", Some("end")),
    ch('$', A::ToEnd, "to its end", None),
    ch(' ', A::TogglePause, "play / pause", Some("play")),
    ch('[', A::Slower, "slower", Some("slow")),
    ch(']', A::Faster, "faster", Some("fast")),
    ch('?', A::Help, "help", Some("help")),
    key(K::Esc, A::Close, "back to live training", Some("live")),
    ch('R', A::Close, "back to live training", None),
    PICTURE,
    ch('w', A::RecordEpisode, "record the episode (.cast, animated .svg)", None),
    ch('q', A::Close, "back to live training", None),
];

const COMPARE: &[Def] = &[
    ch(' ', A::TogglePause, "pause / resume both", Some("run")),
    ch('.', A::Step, "one step each", Some("step")),
    ch('n', A::Episode, "one episode each", Some("episode")),
    ch('N', A::TenEpisodes, "ten episodes each", Some("ten")),
    ch('[', A::Slower, "slower", Some("slow")),
    ch(']', A::Faster, "faster (up to turbo)", Some("fast")),
    ch('r', A::ResetQ, "reset both Q-tables", Some("reset both")),
    HEATMAP,
    ARROWS,
    GREEDY_PATH,
    PICTURE,
    ZOOM,
    ch('f', A::Follow, "view follows the robots", None),
    CURVE_WINDOW,
    LOG_X,
    ch('c', A::Compare, "back to one learner", Some("back to one")),
    NOTE,
    ch('?', A::Help, "help", Some("help")),
    ch('q', A::Quit, "quit", Some("quit")),
];

const PICKER: &[Def] = &[
    key(K::Up, A::CursorUp, "previous maze", Some("move")),
    ch('k', A::CursorUp, "previous maze", None),
    key(K::Down, A::CursorDown, "next maze", Some("move")),
    ch('j', A::CursorDown, "next maze", None),
    key(K::Enter, A::Choose, "open it", Some("open")),
    key(K::Esc, A::Close, "close", Some("close")),
    ch('o', A::Close, "close", None),
    ch('q', A::Close, "close", None),
    ch('?', A::Help, "help", None),
    PICTURE,
];

const SWEEP: &[Def] = &[
    key(K::Up, A::CursorUp, "γ up a row", Some("move")),
    ch('k', A::CursorUp, "γ up a row", None),
    key(K::Down, A::CursorDown, "γ down a row", None),
    ch('j', A::CursorDown, "γ down a row", None),
    key(K::Left, A::CursorLeft, "α left a column", None),
    ch('h', A::CursorLeft, "α left a column", None),
    key(K::Right, A::CursorRight, "α right a column", None),
    ch('l', A::CursorRight, "α right a column", None),
    key(K::Enter, A::Choose, "load the cell's α, γ", Some("loads α, γ")),
    key(K::Esc, A::Close, "close", Some("closes")),
    ch('w', A::Close, "close", None),
    ch('q', A::Close, "close", None),
    PICTURE,
    ch('?', A::Help, "help", None),
];

const EDITOR: &[Def] = &[
    ch('?', A::Help, "help", Some("help")),
    ch('q', A::Quit, "leave (asks if unsaved)", Some("quit")),
    Def { key: Key { code: KeyCode::Char('s'), ctrl: true }, action: A::Save, help: "save", bar: Some("save") },
    key(K::Up, A::CursorUp, "cursor up", None),
    ch('k', A::CursorUp, "cursor up", None),
    key(K::Down, A::CursorDown, "cursor down", None),
    ch('j', A::CursorDown, "cursor down", None),
    key(K::Left, A::CursorLeft, "cursor left", None),
    ch('h', A::CursorLeft, "cursor left", None),
    key(K::Right, A::CursorRight, "cursor right", None),
    ch('l', A::CursorRight, "cursor right", None),
    ch(' ', A::ToggleWall, "wall on/off", Some("wall")),
    ch('X', A::CycleKind, "cell: hazard / exit / plain", None),
    ch('s', A::PlaceStart, "start here", Some("start")),
    ch('t', A::PlaceTarget, "target here", Some("target")),
    ch('o', A::AddObstacle, "new moving obstacle here", Some("obstacle")),
    ch('+', A::AddWaypoint, "waypoint here (selected)", Some("waypoint")),
    ch('=', A::AddWaypoint, "waypoint here (selected)", None),
    ch('-', A::RemoveWaypoint, "last waypoint off", None),
    key(K::Tab, A::SelectNext, "select next obstacle / target", Some("select")),
    ch('m', A::CycleMotion, "next motion of the selected", None),
    ch('<', A::PeriodDown, "period − 1 (ticks per move)", None),
    ch('>', A::PeriodUp, "period + 1", None),
    ch('x', A::DeleteSelected, "delete the selected", None),
    ch('b', A::SetArea, "its area (2 corners)", None),
    ch('B', A::ClearArea, "no area: the whole grid", None),
    ch('r', A::FillWalls, "fill walls (2 corners)", None),
    ch('R', A::FillFree, "fill free cells (2 corners)", None),
    ch('c', A::ClearMaze, "clear walls and moving parts", None),
    ch('z', A::Resize, "resize", None),
    ch('g', A::Generate, "generate a maze", Some("generate")),
    ch('u', A::Undo, "undo", Some("undo")),
    ctrl('z', A::Undo, "undo"),
    ch('U', A::Redo, "redo", None),
    ctrl('y', A::Redo, "redo"),
    ch('S', A::SaveAs, "save as", None),
    ch('T', A::Train, "train on this maze", Some("train")),
    PICTURE,
    key(K::Enter, A::Train, "train on this maze", None),
    key(K::Esc, A::Cancel, "drop corner and selection", None),
];

const PROMPT: &[Def] = &[
    key(K::Enter, A::Submit, "take it", Some("ok")),
    key(K::Esc, A::Cancel, "cancel", Some("cancel")),
    key(K::Backspace, A::DeleteChar, "delete a character", None),
];

const CONFIRM: &[Def] = &[
    ch('y', A::Yes, "yes", Some("yes")),
    ch('n', A::No, "no", Some("no")),
    ch('s', A::Save, "save", Some("save")),
    ch('d', A::Discard, "discard them", Some("discard them")),
    key(K::Esc, A::Cancel, "cancel", Some("cancel")),
];

const GENERATE: &[Def] = &[
    ch('r', A::GenerateRandom, "random obstacles (density, seed)", None),
    ch('p', A::GeneratePerfect, "a perfect maze", None),
    ch('1', A::PaperMaze1, "the paper's close", None),
    ch('2', A::PaperMaze2, "the paper's open", None),
    ch('3', A::PaperMaze3, "the paper's random", None),
    ch('4', A::PaperMaze4, "the paper's zigzag-close", None),
    ch('5', A::PaperMaze5, "the paper's zigzag-open", None),
    key(K::Esc, A::Cancel, "cancel", None),
];

const DRIVE: &[Def] = &[
    key(K::Up, A::DriveUp, "move up: a real step and update", Some("move")),
    ch('k', A::DriveUp, "move up: a real step and update", None),
    key(K::Down, A::DriveDown, "move down", None),
    ch('j', A::DriveDown, "move down", None),
    key(K::Left, A::DriveLeft, "move left", None),
    ch('h', A::DriveLeft, "move left", None),
    key(K::Right, A::DriveRight, "move right", None),
    ch('l', A::DriveRight, "move right", None),
    ch('.', A::Step, "one step of the policy instead", Some("policy step")),
    HEATMAP,
    ARROWS,
    ch('?', A::Help, "help", Some("help")),
    key(K::Esc, A::Close, "back to the live screen", Some("live")),
    ch('D', A::Close, "back to the live screen", None),
    PICTURE,
    ch('q', A::Close, "back to the live screen", None),
];

/// The default bindings of a mode.
#[must_use]
pub const fn defaults(mode: KeyMode) -> &'static [Def] {
    match mode {
        KeyMode::Live => LIVE,
        KeyMode::Replay => REPLAY,
        KeyMode::Compare => COMPARE,
        KeyMode::Picker => PICKER,
        KeyMode::Sweep => SWEEP,
        KeyMode::Editor => EDITOR,
        KeyMode::Prompt => PROMPT,
        KeyMode::Confirm => CONFIRM,
        KeyMode::Generate => GENERATE,
        KeyMode::Drive => DRIVE,
    }
}
