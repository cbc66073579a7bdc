//! The parsers under random and mutated input: maze files, lessons, keys files, Q-tables and
//! curve files. Whatever comes in, each returns a result: never a panic, never a hang. The
//! number of cases per parser is `QMAZE_FUZZ_CASES` (512 by default, so `cargo test` stays
//! quick; set it higher for a longer hunt).

use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("QMAZE_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(512)
}

/// A valid file's text with some of its bytes replaced, inserted or removed.
fn mutated(seed: &'static str) -> impl Strategy<Value = Vec<u8>> {
    let len = seed.len();
    prop::collection::vec((0..len.max(1), any::<u8>(), 0..3u8), 1..12).prop_map(move |edits| {
        let mut b = seed.as_bytes().to_vec();
        for (at, byte, kind) in edits {
            let at = at.min(b.len());
            match kind {
                0 if at < b.len() => b[at] = byte,
                1 => b.insert(at, byte),
                _ if at < b.len() => {
                    b.remove(at);
                }
                _ => {}
            }
        }
        b
    })
}

const MAZE: &str = include_str!("../mazes/moving-obstacles.toml");
const LESSON: &str = include_str!("../lessons/alpha-gamma-open.toml");
#[cfg(feature = "tui")]
const KEYS: &str =
    "[keys]\nx = \"toggle-pause\"\nf1 = \"help\"\n[editor]\nw = \"toggle-wall\"\n[replay]\nb = \"back\"\n";

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn maze_files_never_panic(bytes in prop_oneof![mutated(MAZE), prop::collection::vec(any::<u8>(), 0..400)]) {
        let _ = qmaze::maze::format::parse_bytes(&bytes, "fuzz.toml", "fuzz");
    }

    #[test]
    fn lessons_never_panic(bytes in mutated(LESSON)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = qmaze::lesson::Lesson::parse(&text, "fuzz.toml");
    }

    #[test]
    fn q_tables_never_panic(header in prop::collection::vec(any::<u8>(), 0..64), shape in (any::<u32>(), any::<u32>(), any::<u32>(), any::<u64>())) {
        // random bytes, and well-formed headers claiming any shape
        let _ = qmaze::qfile::decode(&header, "fuzz.q");
        let mut b = b"QMAZE-Q\0".to_vec();
        b.extend(u32::from(shape.3 % 2 == 0).saturating_add(1).to_le_bytes()); // version 1 or 2
        b.extend(shape.0.to_le_bytes());
        b.extend(shape.1.to_le_bytes());
        b.extend(shape.2.to_le_bytes());
        b.extend(shape.3.to_le_bytes());
        b.extend(&header);
        let _ = qmaze::qfile::decode(&b, "fuzz.q");
    }

    #[test]
    fn curve_files_never_panic(text in "episode,steps,return,max_abs_dq,epsilon,alpha,gamma\n[0-9,.eE+-]{0,200}") {
        let _ = qmaze::curve::parse(&text);
    }
}

#[cfg(feature = "tui")]
mod keys {
    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases()))]

        #[test]
        fn keys_files_never_panic(bytes in prop_oneof![mutated(KEYS), prop::collection::vec(any::<u8>(), 0..200)]) {
            let text = String::from_utf8_lossy(&bytes);
            let _ = qmaze::tui::keymap::Keymap::with_overrides(&text, "keys.toml");
        }
    }
}
