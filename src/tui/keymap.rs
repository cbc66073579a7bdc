//! Keys → actions, one keymap per mode. The default bindings of every mode live here, in one
//! table each; every key bar and help overlay is generated from the keymap in force, so they
//! cannot drift from what the keys do. A keys file rebinds keys in any mode, a section per mode.

mod action;
mod tables;

use std::collections::BTreeMap;

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind};

use crate::files::FileError;
use crate::files::Location;

pub use action::Action;
pub use tables::Def;

crate::named_enum! {
    /// Which keymap is in force: one per mode (and one per kind of question). The names are the
    /// keys file's sections, in the order of its documentation.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
    pub enum KeyMode ("keys section") {
        /// The live training screen (the keys file's `[keys]`, or `[live]`).
        Live = "live",
        /// A replay.
        Replay = "replay",
        /// The side-by-side view.
        Compare = "compare",
        /// The maze picker.
        Picker = "picker",
        /// The sweep view.
        Sweep = "sweep",
        /// The maze editor.
        Editor = "editor",
        /// A line of input (a replay's episode, a size, a file name).
        Prompt = "prompt",
        /// A question (overwrite, unsaved edits, keep the Q-table).
        Confirm = "confirm",
        /// The editor's choice of maze to generate.
        Generate = "generate",
        /// Driving the robot by hand.
        Drive = "drive",
    }
}

impl KeyMode {
    const fn index(self) -> usize {
        self as usize
    }
}

/// Ctrl-C: it quits in every mode, whatever a keys file says.
const CTRL_C: Key = Key { code: KeyCode::Char('c'), ctrl: true };

/// A key: its code and whether Ctrl is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    /// The key's code.
    pub code: KeyCode,
    /// With Ctrl.
    pub ctrl: bool,
}

impl Key {
    /// The key of a key press (Shift is in the character itself).
    #[must_use]
    pub fn of(event: &KeyEvent) -> Self {
        Self { code: event.code, ctrl: event.modifiers.contains(KeyModifiers::CONTROL) }
    }
}

impl Key {
    /// The key as the key bar and the help show it: `Space`, `↑`, `Enter`, `^S`, `x`.
    #[must_use]
    pub fn label(self) -> String {
        let name = match self.code {
            KeyCode::Char(' ') => String::from("Space"),
            KeyCode::Char(c) => c.to_string(),
            KeyCode::Up => String::from("↑"),
            KeyCode::Down => String::from("↓"),
            KeyCode::Left => String::from("←"),
            KeyCode::Right => String::from("→"),
            KeyCode::F(n) => format!("F{n}"),
            KeyCode::BackTab => String::from("S-Tab"),
            other => format!("{other}"),
        };
        if self.ctrl { format!("^{}", name.to_uppercase()) } else { name }
    }
}

/// One binding: the key and what it does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    /// The key.
    pub key: Key,
    /// The action.
    pub action: Action,
    /// Shown on the key bar: the action's first default key, and every key a keys file gave.
    pub primary: bool,
}

/// One mode's bindings, and what each of its actions is called.
#[derive(Debug, Clone)]
pub struct ModeKeys {
    bindings: Vec<Binding>,
    defs: &'static [Def],
}

impl ModeKeys {
    fn of(defs: &'static [Def]) -> Self {
        let bindings = defs
            .iter()
            .enumerate()
            .map(|(i, d)| Binding {
                key: d.key,
                action: d.action,
                primary: !defs[..i].iter().any(|e| e.action == d.action),
            })
            .collect();
        Self { bindings, defs }
    }

    /// The action of a key, if the mode has one. Ctrl-C always quits.
    #[must_use]
    pub fn action_of(&self, key: Key) -> Option<Action> {
        if key == CTRL_C {
            return Some(Action::Quit);
        }
        self.bindings.iter().find(|b| b.key == key).map(|b| b.action)
    }

    /// Whether the mode has this action.
    #[must_use]
    pub fn has(&self, action: Action) -> bool {
        self.defs.iter().any(|d| d.action == action)
    }

    /// The keys of an action as shown: each key's label, joined by `/` (`↑/k`); empty if none.
    #[must_use]
    pub fn keys_of(&self, action: Action) -> String {
        self.labels(action, false)
    }

    /// The main keys of an action as shown (its first default key, and any a keys file gave),
    /// for the key bar and the hints.
    #[must_use]
    pub fn main_keys(&self, action: Action) -> String {
        self.labels(action, true)
    }

    fn labels(&self, action: Action, primary: bool) -> String {
        let labels: Vec<String> = self
            .bindings
            .iter()
            .filter(|b| b.action == action && (b.primary || !primary))
            .map(|b| b.key.label())
            .collect();
        labels.join("/")
    }

    /// The help's lines: every action of the mode once, with its keys and what it does.
    /// Actions next to each other with the same help (`α − / + 0.05`) share its line.
    pub fn help_lines(&self) -> impl Iterator<Item = (String, &'static str)> + '_ {
        let lines: Vec<(String, &'static str)> =
            self.firsts().map(|d| (self.keys_of(d.action), d.help)).filter(|(keys, _)| !keys.is_empty()).collect();
        let mut merged: Vec<(String, &'static str)> = Vec::with_capacity(lines.len());
        for (keys, help) in lines {
            match merged.last_mut() {
                Some(last) if last.1 == help => *last = (format!("{} {keys}", last.0), help),
                _ => merged.push((keys, help)),
            }
        }
        merged.into_iter()
    }

    /// The key bar: the actions the mode shows there, with their main keys and short names.
    pub fn bar(&self) -> impl Iterator<Item = (String, &'static str)> + '_ {
        self.bar_entries().map(|(_, keys, name)| (keys, name))
    }

    /// The key bar's entries with their actions.
    pub fn bar_entries(&self) -> impl Iterator<Item = (Action, String, &'static str)> + '_ {
        self.firsts()
            .filter_map(|d| d.bar.map(|name| (d.action, self.main_keys(d.action), name)))
            .filter(|(_, keys, _)| !keys.is_empty())
    }

    /// The first definition of each action.
    fn firsts(&self) -> impl Iterator<Item = &'static Def> + '_ {
        self.defs
            .iter()
            .enumerate()
            .filter(|(i, d)| !self.defs[..*i].iter().any(|e| e.action == d.action))
            .map(|(_, d)| d)
    }

    /// The bindings in force.
    #[must_use]
    pub fn bindings(&self) -> &[Binding] {
        &self.bindings
    }

    /// Binds `key` to `action`, taking it from what it did.
    fn rebind(&mut self, key: Key, action: Action) {
        self.bindings.retain(|b| b.key != key);
        self.bindings.push(Binding { key, action, primary: true });
    }
}

/// The bindings in force in every mode: the defaults, with a user's overrides applied.
#[derive(Debug, Clone)]
pub struct Keymap {
    modes: Vec<ModeKeys>,
}

impl Default for Keymap {
    fn default() -> Self {
        Self { modes: KeyMode::ALL.iter().map(|&m| ModeKeys::of(tables::defaults(m))).collect() }
    }
}

/// A keys file: a section per mode, named as the mode is, each mapping a key to an action
/// (`x = "toggle-pause"`); `[keys]` is the live screen's, as `[live]` is.
type KeysFile = BTreeMap<String, Section>;

type Section = BTreeMap<String, Action>;

/// The mode of a keys file's section: the mode of that name, or the live screen's for `[keys]`.
fn section_mode(name: &str) -> Result<KeyMode, crate::names::UnknownName> {
    if name == "keys" { Ok(KeyMode::Live) } else { name.parse() }
}

/// Key names a keys file may use.
pub const KEY_NAMES: &str =
    "one character, space, enter, esc, tab, backspace, up, down, left, right, home, end, f1-f12, or ctrl-X";

/// Parses a key's name: one character, or `space`, `enter`, `esc`, `tab`, `backspace`, `up`,
/// `down`, `left`, `right`, `home`, `end`, `f1`…`f12`, each optionally `ctrl-`.
#[must_use]
pub fn parse_key(name: &str) -> Option<Key> {
    if let Some(rest) = name.strip_prefix("ctrl-").or_else(|| name.strip_prefix("Ctrl-")) {
        return parse_key(rest).filter(|k| !k.ctrl).map(|k| Key { ctrl: true, ..k });
    }
    let mut chars = name.chars();
    if let (Some(c), None) = (chars.next(), chars.next()) {
        return Some(Key { code: KeyCode::Char(c), ctrl: false });
    }
    let code = match name.to_ascii_lowercase().as_str() {
        "space" => KeyCode::Char(' '),
        "enter" => KeyCode::Enter,
        "esc" => KeyCode::Esc,
        "tab" => KeyCode::Tab,
        "backspace" => KeyCode::Backspace,
        "up" => KeyCode::Up,
        "down" => KeyCode::Down,
        "left" => KeyCode::Left,
        "right" => KeyCode::Right,
        "home" => KeyCode::Home,
        "end" => KeyCode::End,
        f if f.starts_with('f') => KeyCode::F(f[1..].parse().ok().filter(|n| (1..=12).contains(n))?),
        _ => return None,
    };
    Some(Key { code, ctrl: false })
}

/// Where the binding of key `name` starts in `src` at or after `from`: the first line whose text
/// begins with the name (bare or quoted) and then `=`, before the next section.
fn key_line(src: &str, from: usize, name: &str) -> Option<usize> {
    let mut offset = from;
    for line in src[from..].split_inclusive('\n') {
        let text = line.trim_start();
        let indent = line.len() - text.len();
        if offset > from && text.starts_with('[') {
            return None;
        }
        let quoted = [format!("\"{name}\""), format!("'{name}'"), name.to_owned()];
        if quoted.iter().any(|q| text.strip_prefix(q.as_str()).is_some_and(|rest| rest.trim_start().starts_with('='))) {
            return Some(offset + indent);
        }
        offset += line.len();
    }
    None
}

impl Keymap {
    /// The defaults with the bindings of a keys file applied: each key given is taken from
    /// whatever it did in that mode and bound to its new action (the action's other keys stay).
    ///
    /// # Errors
    /// TOML that is not a keys file, an unknown mode, action or key name, or an action that is
    /// not one of its mode's; with the file's name, line and column.
    pub fn with_overrides(src: &str, path: &str) -> Result<Self, FileError> {
        crate::files::check_toml_values(src, path)?;
        let file: KeysFile = toml::from_str(src).map_err(|e| {
            let at = Location::of_offset(src, e.span().map_or(0, |s| s.start));
            FileError::at(path, at, e.message().trim())
        })?;
        let mut map = Self::default();
        for (section, keys) in file {
            let header = src.find(&format!("[{section}]")).map_or(0, |i| i + 1);
            let mode = section_mode(&section).map_err(|e| {
                FileError::at(path, Location::of_offset(src, header), format!("{e} (or keys, as live)"))
            })?;
            let mut named: Vec<(Key, String)> = Vec::new();
            for (name, action) in keys {
                // the key's own line: its name at a line's start after its section's header
                // (found anywhere, `t` was found inside an earlier line's `toggle-pause`)
                let at = key_line(src, header, &name).unwrap_or(header);
                let bad = |what: String| FileError::at(path, Location::of_offset(src, at), what);
                let key = parse_key(&name).ok_or_else(|| bad(format!("unknown key {name:?} ({KEY_NAMES})")))?;
                if let Some((_, first)) = named.iter().find(|(k, _)| *k == key) {
                    return Err(bad(format!("{name:?} is the key {first:?} is: bound twice in [{section}]")));
                }
                named.push((key, name.clone()));
                if key == CTRL_C && action != Action::Quit {
                    return Err(bad(format!("{name:?} always quits, in every mode; bind another key")));
                }
                let keys = &mut map.modes[mode.index()];
                if !keys.has(action) {
                    let actions: Vec<String> = keys.firsts().map(|d| kebab(d.action)).collect();
                    return Err(bad(format!(
                        "{:?} is not an action of the {} keys; they are: {}",
                        kebab(action),
                        mode.name(),
                        actions.join(", ")
                    )));
                }
                keys.rebind(key, action);
            }
        }
        Ok(map)
    }

    /// The keys of a mode.
    #[must_use]
    pub fn of(&self, mode: KeyMode) -> &ModeKeys {
        &self.modes[mode.index()]
    }
}

/// `text` with each `{key:ACTION}` (an action's keys-file name, `{key:toggle-pause}`) written as
/// the main keys of that action in `keys` (`Space`), so a lesson's note names the keys in force
/// whatever a keys file rebinds; a name that is no action of the mode, or has no key there, is
/// left as written.
#[must_use]
pub fn with_keys(text: &str, keys: &ModeKeys) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find("{key:") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 5..];
        let Some(end) = after.find('}') else {
            out.push_str(&rest[start..]);
            return out;
        };
        let label = after[..end].parse::<Action>().ok().map(|a| keys.main_keys(a)).filter(|k| !k.is_empty());
        match label {
            Some(label) => out.push_str(&label),
            None => out.push_str(&rest[start..=start + 5 + end]),
        }
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    out
}

/// An action's name in the keys file (`toggle-pause`); an action that has none (a click, a
/// typed character) by its variant.
#[must_use]
pub fn kebab(action: Action) -> String {
    action.name().map_or_else(|| format!("{action:?}"), str::to_owned)
}

/// The action of a mouse event in a mode: the live screens take left clicks, the editor paints
/// (left) and erases (right) by strokes; other modes take no mouse.
#[must_use]
pub fn mouse_action(mode: KeyMode, m: &MouseEvent) -> Option<Action> {
    match (mode, m.kind) {
        (KeyMode::Live | KeyMode::Replay, MouseEventKind::Down(MouseButton::Left)) => {
            Some(Action::Click(m.column, m.row))
        }
        (KeyMode::Editor, MouseEventKind::Down(b @ (MouseButton::Left | MouseButton::Right))) => {
            Some(Action::StrokeBegin(m.column, m.row, b == MouseButton::Left))
        }
        (KeyMode::Editor, MouseEventKind::Drag(MouseButton::Left | MouseButton::Right)) => {
            Some(Action::StrokeTo(m.column, m.row))
        }
        (KeyMode::Editor, MouseEventKind::Up(_)) => Some(Action::StrokeEnd),
        _ => None,
    }
}

/// The action of a key press in a mode: the mode's keymap, and in a line of input any other
/// character typed.
#[must_use]
pub fn key_action(keymap: &Keymap, mode: KeyMode, event: &KeyEvent) -> Option<Action> {
    let key = Key::of(event);
    keymap.of(mode).action_of(key).or(match (mode, key) {
        (KeyMode::Prompt, Key { code: KeyCode::Char(c), ctrl: false }) => Some(Action::Type(c)),
        _ => None,
    })
}
