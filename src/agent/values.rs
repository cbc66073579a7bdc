//! The `values` answer, `{"q":[[four numbers] × states]}`, read as it comes from the pipe: each
//! row goes to its place as soon as it is parsed and no line is kept, so the whole table of a
//! maze of millions of states costs no memory beyond the Q-table it is written into (a line of
//! it would be up to 128 bytes a state, over the memory budget on large mazes).

use std::collections::VecDeque;
use std::fmt;
use std::io::{BufRead, Read};

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};

use super::protocol::Refused;

/// What the answer should be, for messages.
fn want(states: usize) -> String {
    format!(r#"{{"q": [[four numbers] × {states}]}}"#)
}

/// Why a `values` answer read as it came gave no table.
#[derive(Debug)]
pub enum Streamed {
    /// The pipe ended or failed (the agent exited, was stopped, or did not answer in time).
    Gone,
    /// The answer ran past the bytes allowed (`limit`).
    TooLong,
    /// Not such an answer: what was expected, and the last bytes read (where it went wrong).
    Refused(Refused, String),
}

/// Bytes kept of what was read last, for the message when an answer is refused.
const TAIL: usize = 200;

/// A reader that counts what it gives and keeps its last [`TAIL`] bytes.
struct Counted<R> {
    inner: R,
    read: u64,
    tail: VecDeque<u8>,
}

impl<R: Read> Read for Counted<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.read += n as u64;
        for &b in &buf[..n] {
            if self.tail.len() == TAIL {
                self.tail.pop_front();
            }
            self.tail.push_back(b);
        }
        Ok(n)
    }
}

impl<R> Counted<R> {
    fn tail(&self) -> String {
        let (a, b) = self.tail.as_slices();
        String::from_utf8_lossy(&[a, b].concat()).trim_end().to_owned()
    }
}

/// The rows of `"q"`, each handed to `row` with its state.
struct Rows<'a, F> {
    states: usize,
    row: &'a mut F,
}

impl<'de, F: FnMut(usize, [f64; 4])> Visitor<'de> for Rows<'_, F> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a list of {} rows of four numbers", self.states)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut s = 0;
        while let Some(values) = seq.next_element::<[f64; 4]>()? {
            if s == self.states {
                return Err(de::Error::custom(format!("{}: it has more than {} rows", want(self.states), self.states)));
            }
            (self.row)(s, values);
            s += 1;
        }
        if s != self.states {
            return Err(de::Error::custom(format!("{}: it has {s} rows", want(self.states))));
        }
        Ok(())
    }
}

impl<'de, F: FnMut(usize, [f64; 4])> DeserializeSeed<'de> for Rows<'_, F> {
    type Value = ();

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

/// The answer's object: `"q"` read into the rows, anything else passed over; whether it held
/// `"q"`.
struct Answer<'a, F> {
    states: usize,
    row: &'a mut F,
}

impl<'de, F: FnMut(usize, [f64; 4])> Visitor<'de> for Answer<'_, F> {
    type Value = bool;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "one JSON object {}", want(self.states))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<bool, A::Error> {
        let mut table = false;
        while let Some(key) = map.next_key::<String>()? {
            if key == "q" && !table {
                map.next_value_seed(Rows { states: self.states, row: &mut *self.row })?;
                table = true;
            } else {
                map.next_value::<IgnoredAny>()?;
            }
        }
        Ok(table)
    }
}

/// Reads one `values` answer from `r` (bounded by the caller), handing each row to `row` as it
/// comes: `Ok(true)` when it held the table, `Ok(false)` for an object without one (`{}`: the
/// agent keeps no table). Rows before a refusal have been handed on already.
///
/// # Errors
/// [`Streamed`]: the pipe ended, the answer ran past `limit` bytes, or it is not such an answer
/// (not one object, a row not of four finite numbers, another number of rows).
pub fn read_table(
    r: impl BufRead,
    limit: u64,
    states: usize,
    mut row: impl FnMut(usize, [f64; 4]),
) -> Result<bool, Streamed> {
    let mut counted = Counted { inner: r.take(limit), read: 0, tail: VecDeque::new() };
    let mut finite = true;
    let mut keep = |s: usize, v: [f64; 4]| {
        finite &= v.iter().all(|x| x.is_finite());
        if finite {
            row(s, v);
        }
    };
    let parsed = {
        let mut de = serde_json::Deserializer::from_reader(&mut counted);
        de::Deserializer::deserialize_map(&mut de, Answer { states, row: &mut keep })
    };
    let refused = |what: String, c: &Counted<_>| Streamed::Refused(Refused(what), c.tail());
    let table = match parsed {
        Ok(table) => table,
        Err(_) if counted.read >= limit => return Err(Streamed::TooLong),
        Err(e) if e.is_io() || e.is_eof() => return Err(Streamed::Gone),
        Err(e) => {
            // a little more of the line, for the message (`NaN` is refused at its `N`)
            let mut more = Vec::new();
            let _ = counted.read_to_newline(&mut more, 64);
            let tail = counted.tail();
            let what = if ["NaN", "Infinity", "nan", "inf"].iter().any(|w| tail.contains(w)) {
                String::from("finite numbers (NaN and infinities are not numbers JSON holds)")
            } else {
                format!("{} ({e})", want(states))
            };
            return Err(Streamed::Refused(Refused(what), tail));
        }
    };
    if !finite {
        return Err(refused(String::from("finite numbers"), &counted));
    }
    // the rest of the line: nothing but blanks up to its end
    let mut rest = Vec::new();
    match counted.read_to_newline(&mut rest, u64::MAX) {
        Ok(_) if rest.iter().all(u8::is_ascii_whitespace) => Ok(table),
        Ok(_) if counted.read >= limit => Err(Streamed::TooLong),
        Ok(0) | Err(_) => Err(Streamed::Gone),
        Ok(_) => Err(refused(format!("one JSON object {} and nothing after it on its line", want(states)), &counted)),
    }
}

impl<R: Read> Counted<R> {
    /// Reads up to and including the next line end (or the end of what may be read, or `most`
    /// bytes), keeping what comes before it in `out`.
    fn read_to_newline(&mut self, out: &mut Vec<u8>, most: u64) -> std::io::Result<usize> {
        let mut byte = [0u8];
        for _ in 0..most {
            match self.read(&mut byte)? {
                0 => return Ok(out.len()),
                _ if byte[0] == b'\n' => return Ok(out.len() + 1),
                _ => out.push(byte[0]),
            }
        }
        Ok(out.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(answer: &str, states: usize) -> Result<(bool, Vec<[f64; 4]>), Streamed> {
        let mut rows = Vec::new();
        let table = read_table(answer.as_bytes(), 1 << 16, states, |s, v| {
            assert_eq!(s, rows.len(), "rows come in order");
            rows.push(v);
        })?;
        Ok((table, rows))
    }

    fn refusal(answer: &str, states: usize) -> String {
        match read(answer, states) {
            Err(Streamed::Refused(r, _)) => r.0,
            other => panic!("{answer}: refused, not {other:?}"),
        }
    }

    #[test]
    fn a_table_is_read_row_by_row_and_the_line_end_after_it() {
        let (table, rows) = read("{\"q\":[[0,0,0,1],[1,0,0,0.5]]}\n{\"next\":1}\n", 2).expect("a table");
        assert!(table);
        assert_eq!(rows, [[0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.5]]);
        assert!(!read("{}\n", 2).expect("no table").0, "{{}}: the agent keeps none");
        assert_eq!(read("{\"other\": [1, 2], \"q\": [[0,0,0,0]]} \r\n", 1).expect("a table").1.len(), 1);
    }

    #[test]
    fn anything_else_is_refused_with_what_was_expected() {
        assert!(refusal("{\"q\":[[0,0,0,1]]}\n", 2).contains("it has 1 rows"));
        assert!(refusal("{\"q\":[[0,0,0,1],[0,0,0,1],[0,0,0,1]]}\n", 2).contains("more than 2 rows"));
        assert!(refusal("{\"q\":[[0,0,1]]}\n", 1).contains("[four numbers]"));
        assert!(refusal("{\"q\":[[NaN,0,0,1]]}\n", 1).contains("NaN and infinities"));
        assert!(refusal("{\"q\":[[1e999,0,0,1]]}\n", 1).contains("number out of range"));
        assert!(refusal("[1, 2]\n", 1).contains("one JSON object"));
        assert!(refusal("{} x\n", 1).contains("nothing after it"));
    }

    #[test]
    fn an_answer_past_its_limit_or_cut_short_is_told_apart() {
        let long = format!("{{\"q\":[{}]}}\n", vec!["[0,0,0,0]"; 1000].join(","));
        assert!(matches!(read_table(long.as_bytes(), 100, 1000, |_, _| {}), Err(Streamed::TooLong)));
        assert!(matches!(read("{\"q\":[[0,0,0,1]", 2), Err(Streamed::Gone)));
    }
}
