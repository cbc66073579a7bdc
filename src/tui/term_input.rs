//! The terminal's input, read byte by byte and parsed here, so that no sequence can wedge the
//! keys: an escape sequence that is not finished within [`FLUSH_AFTER`] (or runs past
//! [`MAX_SEQUENCE`] bytes) is given up (read as Esc, its bytes dropped), and what follows reads
//! as usual.
//! (crossterm's own parser waits for ever after `ESC [ ?` for a `u` or a `c`, swallowing every
//! key, `q` and Ctrl-C included: why this parser exists.) It knows what the app reads:
//! characters, control keys, arrows, Home, End, the function keys with their modifiers
//! (`ESC [ 1 ; 5 A` is Ctrl-Up, `ESC [ 3 ; 2 ~` Shift-Delete), Alt and a key (`ESC x`), SGR mouse
//! reports, bracketed paste (`ESC [ 200 ~` … `ESC [ 201 ~`, up to [`MAX_PASTE`] bytes) and focus
//! reports (`ESC [ I`, `ESC [ O`); other sequences are dropped. A property test holds that any
//! bytes parse without a panic and, flushed, are all taken.

// The byte parser reads the terminal on Unix; elsewhere crossterm's reader does, and the
// parser is left to its tests.
#![cfg_attr(not(unix), allow(dead_code))]

#[cfg(unix)]
use std::io::Read as _;
use std::sync::mpsc::{self, Receiver};
#[cfg(unix)]
use std::sync::mpsc::{RecvTimeoutError, Sender};
use std::time::Duration;

use ratatui::crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind};

/// How long an unfinished escape sequence may wait for its end.
pub const FLUSH_AFTER: Duration = Duration::from_millis(50);

/// The longest escape sequence read; a longer one is given up.
pub const MAX_SEQUENCE: usize = 64;

/// The longest bracketed paste read; a longer one is given up (its start dropped, the rest read
/// as keys).
pub const MAX_PASTE: usize = 1 << 20;

/// How a bracketed paste starts and ends.
const PASTE: (&[u8], &[u8]) = (b"\x1b[200~", b"\x1b[201~");

/// What the bytes so far make: events, and how many bytes they took; the rest waits for more
/// (unless `flush`, when an unfinished sequence is given up as keys).
#[must_use]
pub fn parse(bytes: &[u8], flush: bool) -> (Vec<Event>, usize) {
    let mut events = Vec::new();
    let mut at = 0;
    while at < bytes.len() {
        match one(&bytes[at..]) {
            Parsed::Event(e, n) => {
                events.extend(e);
                at += n;
            }
            Parsed::More if bytes[at..].starts_with(PASTE.0) => {
                if !flush && bytes.len() - at <= MAX_PASTE {
                    break;
                }
                // a paste that never ends: its start dropped, what follows read as keys
                at += PASTE.0.len();
            }
            Parsed::More if flush || bytes.len() - at > MAX_SEQUENCE => {
                // given up: a lone escape is the Esc key; the bytes of a sequence that never
                // ended are dropped with it, not read as keys of their own
                events.push(key(KeyCode::Esc, KeyModifiers::NONE));
                at = if bytes.len() - at > MAX_SEQUENCE { at + MAX_SEQUENCE } else { bytes.len() };
            }
            Parsed::More => break,
        }
    }
    (events, at)
}

enum Parsed {
    /// An event (or none: a sequence dropped) and the bytes it took.
    Event(Option<Event>, usize),
    /// An unfinished sequence.
    More,
}

fn key(code: KeyCode, modifiers: KeyModifiers) -> Event {
    Event::Key(KeyEvent::new(code, modifiers))
}

/// The first event of `b` (not empty).
fn one(b: &[u8]) -> Parsed {
    match b[0] {
        0x1b => escape(b),
        b'\r' | b'\n' => Parsed::Event(Some(key(KeyCode::Enter, KeyModifiers::NONE)), 1),
        b'\t' => Parsed::Event(Some(key(KeyCode::Tab, KeyModifiers::NONE)), 1),
        0x7f | 0x08 => Parsed::Event(Some(key(KeyCode::Backspace, KeyModifiers::NONE)), 1),
        0 => Parsed::Event(Some(key(KeyCode::Char(' '), KeyModifiers::CONTROL)), 1),
        c @ 0x01..=0x1a => Parsed::Event(Some(key(KeyCode::Char(char::from(c - 1 + b'a')), KeyModifiers::CONTROL)), 1),
        0x1c..=0x1f => Parsed::Event(None, 1),
        _ => utf8(b),
    }
}

fn utf8(b: &[u8]) -> Parsed {
    let len = match b[0] {
        0x00..=0x7f => 1,
        0xc0..=0xdf => 2,
        0xe0..=0xef => 3,
        0xf0..=0xf7 => 4,
        _ => return Parsed::Event(None, 1),
    };
    if b.len() < len {
        return Parsed::More;
    }
    match std::str::from_utf8(&b[..len]).ok().and_then(|s| s.chars().next()) {
        Some(c) => {
            let shift = if c.is_uppercase() { KeyModifiers::SHIFT } else { KeyModifiers::NONE };
            Parsed::Event(Some(key(KeyCode::Char(c), shift)), len)
        }
        None => Parsed::Event(None, 1),
    }
}

fn escape(b: &[u8]) -> Parsed {
    match b.get(1) {
        None => Parsed::More,
        Some(b'[') => csi(b),
        Some(b'O') => match b.get(2) {
            None => Parsed::More,
            Some(&c) => {
                let code = match c {
                    b'P' => Some(KeyCode::F(1)),
                    b'Q' => Some(KeyCode::F(2)),
                    b'R' => Some(KeyCode::F(3)),
                    b'S' => Some(KeyCode::F(4)),
                    b'A' => Some(KeyCode::Up),
                    b'B' => Some(KeyCode::Down),
                    b'C' => Some(KeyCode::Right),
                    b'D' => Some(KeyCode::Left),
                    b'H' => Some(KeyCode::Home),
                    b'F' => Some(KeyCode::End),
                    _ => None,
                };
                Parsed::Event(code.map(|k| key(k, KeyModifiers::NONE)), 3)
            }
        },
        // Esc then Esc: the first is a key of its own
        Some(0x1b) => Parsed::Event(Some(key(KeyCode::Esc, KeyModifiers::NONE)), 1),
        // Alt and a key: the key with Alt
        Some(_) => match one(&b[1..]) {
            Parsed::Event(Some(Event::Key(mut k)), n) => {
                k.modifiers |= KeyModifiers::ALT;
                Parsed::Event(Some(Event::Key(k)), n + 1)
            }
            Parsed::Event(e, n) => Parsed::Event(e, n + 1),
            Parsed::More => Parsed::More,
        },
    }
}

/// `ESC [` parameters and a final byte (0x40–0x7e).
fn csi(b: &[u8]) -> Parsed {
    if b.starts_with(PASTE.0) {
        return paste(b);
    }
    let Some(end) = b.iter().skip(2).position(|c| (0x40..=0x7e).contains(c)).map(|i| i + 2) else {
        return Parsed::More;
    };
    let params = &b[2..end];
    let n = end + 1;
    // the numbers between `;`, the second (when there is one) the modifiers plus one
    let numbers: Vec<Option<u16>> =
        params.split(|&c| c == b';').map(|p| std::str::from_utf8(p).ok().and_then(|s| s.parse().ok())).collect();
    let modifiers = numbers.get(1).copied().flatten().map_or(KeyModifiers::NONE, modifiers_of);
    let code = match (b[end], params) {
        (b'M' | b'm', [b'<', rest @ ..]) => return Parsed::Event(sgr_mouse(rest, b[end] == b'm'), n),
        (b'I', []) => return Parsed::Event(Some(Event::FocusGained), n),
        (b'O', []) => return Parsed::Event(Some(Event::FocusLost), n),
        (b'A', _) => Some(KeyCode::Up),
        (b'B', _) => Some(KeyCode::Down),
        (b'C', _) => Some(KeyCode::Right),
        (b'D', _) => Some(KeyCode::Left),
        (b'H', _) => Some(KeyCode::Home),
        (b'F', _) => Some(KeyCode::End),
        (b'Z', _) => Some(KeyCode::BackTab),
        (b'~', _) => match numbers.first().copied().flatten() {
            Some(1 | 7) => Some(KeyCode::Home),
            Some(4 | 8) => Some(KeyCode::End),
            Some(2) => Some(KeyCode::Insert),
            Some(3) => Some(KeyCode::Delete),
            Some(5) => Some(KeyCode::PageUp),
            Some(6) => Some(KeyCode::PageDown),
            Some(k @ 11..=15) => Some(KeyCode::F((k - 10) as u8)),
            Some(k @ 17..=21) => Some(KeyCode::F((k - 11) as u8)),
            Some(k @ 23..=24) => Some(KeyCode::F((k - 12) as u8)),
            _ => None,
        },
        _ => None,
    };
    Parsed::Event(code.map(|k| key(k, modifiers)), n)
}

/// The modifiers a sequence's parameter names (xterm's: one more than a bit set of Shift 1,
/// Alt 2, Ctrl 4).
fn modifiers_of(m: u16) -> KeyModifiers {
    let bits = m.saturating_sub(1);
    let mut out = KeyModifiers::NONE;
    for (bit, modifier) in [(1, KeyModifiers::SHIFT), (2, KeyModifiers::ALT), (4, KeyModifiers::CONTROL)] {
        if bits & bit != 0 {
            out |= modifier;
        }
    }
    out
}

/// A bracketed paste: its text (invalid UTF-8 replaced), once its end has come.
fn paste(b: &[u8]) -> Parsed {
    let body = &b[PASTE.0.len()..];
    match body.windows(PASTE.1.len()).position(|w| w == PASTE.1) {
        Some(i) => Parsed::Event(
            Some(Event::Paste(String::from_utf8_lossy(&body[..i]).into_owned())),
            PASTE.0.len() + i + PASTE.1.len(),
        ),
        None => Parsed::More,
    }
}

/// An SGR mouse report: `button;column;row`, 1-based, `M` pressed (or moved) and `m` released.
fn sgr_mouse(params: &[u8], released: bool) -> Option<Event> {
    let text = std::str::from_utf8(params).ok()?;
    let mut it = text.split(';').map(|v| v.parse::<u16>().ok());
    let (b, x, y) = (it.next()??, it.next()??, it.next()??);
    let button = match b & 3 {
        0 => MouseButton::Left,
        1 => MouseButton::Middle,
        _ => MouseButton::Right,
    };
    let kind = if b & 64 != 0 {
        if b & 1 == 0 { MouseEventKind::ScrollUp } else { MouseEventKind::ScrollDown }
    } else if released {
        MouseEventKind::Up(button)
    } else if b & 32 != 0 {
        if b & 3 == 3 { MouseEventKind::Moved } else { MouseEventKind::Drag(button) }
    } else {
        MouseEventKind::Down(button)
    };
    Some(Event::Mouse(MouseEvent {
        kind,
        column: x.saturating_sub(1),
        row: y.saturating_sub(1),
        modifiers: KeyModifiers::NONE,
    }))
}

/// Reads the terminal on two threads of its own (one waits on the bytes, one parses them with
/// the flush's clock) and sends what it reads; a resize (SIGWINCH) is sent as one too.
///
/// # Errors
/// A thread or the resize handler cannot be started.
#[cfg(unix)]
pub fn spawn() -> std::io::Result<Receiver<Event>> {
    let (events, rx) = mpsc::channel::<Event>();
    let (bytes_tx, bytes) = mpsc::channel::<Vec<u8>>();
    std::thread::Builder::new().name("input-bytes".into()).spawn(move || {
        let mut stdin = std::io::stdin();
        let mut buf = [0u8; 1024];
        loop {
            match stdin.read(&mut buf) {
                // a signal (a resize, a stop and go on) breaks the wait, not the input
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Ok(n) if n > 0 && bytes_tx.send(buf[..n].to_vec()).is_ok() => {}
                _ => return,
            }
        }
    })?;
    let resized = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    signal_hook::flag::register(signal_hook::consts::SIGWINCH, std::sync::Arc::clone(&resized))?;
    std::thread::Builder::new().name("input".into()).spawn(move || parse_loop(&bytes, &events, &resized))?;
    Ok(rx)
}

/// Where the terminal is not a byte stream of escape sequences (Windows' console gives input
/// records), crossterm's own reader, on a thread of its own, sends what it reads.
///
/// # Errors
/// The thread cannot be started.
#[cfg(not(unix))]
pub fn spawn() -> std::io::Result<Receiver<Event>> {
    let (events, rx) = mpsc::channel::<Event>();
    std::thread::Builder::new().name("input".into()).spawn(move || {
        while let Ok(e) = ratatui::crossterm::event::read() {
            if events.send(e).is_err() {
                return;
            }
        }
    })?;
    Ok(rx)
}

#[cfg(unix)]
fn parse_loop(bytes: &Receiver<Vec<u8>>, events: &Sender<Event>, resized: &std::sync::atomic::AtomicBool) {
    let mut pending: Vec<u8> = Vec::new();
    loop {
        let flush = match bytes.recv_timeout(FLUSH_AFTER) {
            Ok(b) => {
                pending.extend(b);
                false
            }
            Err(RecvTimeoutError::Timeout) => true,
            Err(RecvTimeoutError::Disconnected) => return,
        };
        if resized.swap(false, std::sync::atomic::Ordering::Relaxed)
            && let Ok((w, h)) = ratatui::crossterm::terminal::size()
            && events.send(Event::Resize(w, h)).is_err()
        {
            return;
        }
        let (got, used) = parse(&pending, flush);
        pending.drain(..used);
        for e in got {
            if events.send(e).is_err() {
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(bytes: &[u8], flush: bool) -> Vec<KeyCode> {
        parse(bytes, flush)
            .0
            .into_iter()
            .filter_map(|e| if let Event::Key(k) = e { Some(k.code) } else { None })
            .collect()
    }

    #[test]
    fn keys_arrows_and_function_keys() {
        assert_eq!(keys(b"q ", false), [KeyCode::Char('q'), KeyCode::Char(' ')]);
        assert_eq!(
            keys(b"\x1b[A\x1b[D\x1bOP\x1b[15~\x1b[H\x1b[4~", false),
            [KeyCode::Up, KeyCode::Left, KeyCode::F(1), KeyCode::F(5), KeyCode::Home, KeyCode::End]
        );
        assert_eq!(keys(b"\r\t\x7f", false), [KeyCode::Enter, KeyCode::Tab, KeyCode::Backspace]);
        let ctrl = parse(b"\x03", false).0;
        assert!(
            matches!(&ctrl[..], [Event::Key(k)] if k.code == KeyCode::Char('c') && k.modifiers.contains(KeyModifiers::CONTROL))
        );
        assert_eq!(keys("é".as_bytes(), false), [KeyCode::Char('é')]);
    }

    #[test]
    fn a_lone_escape_waits_then_is_esc() {
        assert_eq!(parse(b"\x1b", false), (vec![], 0), "it may be the start of a sequence");
        assert_eq!(keys(b"\x1b", true), [KeyCode::Esc]);
    }

    #[test]
    fn an_unfinished_sequence_is_given_up_and_the_keys_after_it_read() {
        // crossterm waits for ever here
        let (events, used) = parse(b"\x1b[?", false);
        assert!(events.is_empty() && used == 0, "waits a moment for its end");
        assert_eq!(keys(b"\x1b[?", true), [KeyCode::Esc], "given up: Esc, the rest dropped");
        // a sequence that ends is dropped whole; q after it reads
        assert_eq!(keys(b"\x1b[?1049hq", false), [KeyCode::Char('q')]);
        // a paste's start waits for its end; given up, only the start is dropped
        assert!(keys(b"\x1b[200~q", false).is_empty());
        assert_eq!(keys(b"\x1b[200~q", true), [KeyCode::Char('q')]);
        // one that never ends gives up past its length
        let long: Vec<u8> = b"\x1b[".iter().chain(std::iter::repeat_n(&b'1', 100)).copied().collect();
        let (events, used) = parse(&long, false);
        assert!(!events.is_empty() && used >= MAX_SEQUENCE, "given up past its length");
    }

    #[test]
    fn sgr_mouse_reports() {
        let e = parse(b"\x1b[<0;11;6M\x1b[<32;12;6M\x1b[<0;12;6m\x1b[<2;1;1M", false).0;
        let kinds: Vec<(MouseEventKind, u16, u16)> = e
            .into_iter()
            .filter_map(|e| if let Event::Mouse(m) = e { Some((m.kind, m.column, m.row)) } else { None })
            .collect();
        assert_eq!(
            kinds,
            [
                (MouseEventKind::Down(MouseButton::Left), 10, 5),
                (MouseEventKind::Drag(MouseButton::Left), 11, 5),
                (MouseEventKind::Up(MouseButton::Left), 11, 5),
                (MouseEventKind::Down(MouseButton::Right), 0, 0),
            ]
        );
    }

    fn events(bytes: &[u8]) -> Vec<Event> {
        parse(bytes, false).0
    }

    fn with(code: KeyCode, modifiers: KeyModifiers) -> Event {
        key(code, modifiers)
    }

    #[test]
    fn modifiers_alt_paste_and_focus_are_read() {
        assert_eq!(
            events(b"\x1b[1;5A\x1b[1;2B\x1b[1;3C\x1b[3;5~\x1b[1;6H\x1b[D"),
            [
                with(KeyCode::Up, KeyModifiers::CONTROL),
                with(KeyCode::Down, KeyModifiers::SHIFT),
                with(KeyCode::Right, KeyModifiers::ALT),
                with(KeyCode::Delete, KeyModifiers::CONTROL),
                with(KeyCode::Home, KeyModifiers::CONTROL | KeyModifiers::SHIFT),
                with(KeyCode::Left, KeyModifiers::NONE),
            ]
        );
        assert_eq!(events(b"\x1bx"), [with(KeyCode::Char('x'), KeyModifiers::ALT)]);
        // a paste, whole, even past the length of a sequence, and in two reads
        let text = "a line\nand a longer one, past the sixty-four bytes of a sequence: é ✓";
        let pasted = [b"\x1b[200~".as_slice(), text.as_bytes(), b"\x1b[201~q"].concat();
        assert_eq!(events(&pasted), [Event::Paste(text.to_owned()), with(KeyCode::Char('q'), KeyModifiers::NONE)]);
        let (first, used) = parse(&pasted[..20], false);
        assert!(first.is_empty() && used == 0, "a paste waits for its end");
        assert_eq!(events(b"\x1b[I\x1b[O"), [Event::FocusGained, Event::FocusLost]);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]

        /// Any bytes parse without a panic; flushed, they are all taken; unflushed, what is
        /// left starts an unfinished sequence or character.
        #[test]
        fn any_bytes_parse_and_flushed_are_all_taken(bytes in proptest::collection::vec(
            proptest::prop_oneof![
                proptest::prelude::any::<u8>(),
                proptest::sample::select(b"\x1b[;0123456789~ABCDHFIOMm<".to_vec()),
            ],
            0..200,
        )) {
            let (_, used) = parse(&bytes, true);
            proptest::prop_assert_eq!(used, bytes.len());
            let (_, used) = parse(&bytes, false);
            proptest::prop_assert!(used <= bytes.len());
            if used < bytes.len() {
                proptest::prop_assert!(bytes[used] == 0x1b || bytes[used] >= 0xc0, "what waits starts a sequence");
            }
        }
    }
}
