//! The learning curves as CSV, one row per episode: `episode,steps,return,max_abs_dq,epsilon,
//! alpha,gamma`. Numbers are written in Rust's shortest form that reads back to the same
//! `f64`, so a file parses back to exactly the numbers of the run.

use std::io::Write;

use crate::learn::Params;
use crate::train::EpisodeStats;

/// The header line.
pub const HEADER: &str = "episode,steps,return,max_abs_dq,epsilon,alpha,gamma";

/// One episode's row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Episode number, from 1.
    pub episode: u64,
    /// Steps it took.
    pub steps: u64,
    /// The sum of its rewards.
    pub ret: f64,
    /// The largest |ΔQ| of its real updates.
    pub max_dq: f64,
    /// ε during it.
    pub epsilon: f64,
    /// α during it.
    pub alpha: f64,
    /// γ during it.
    pub gamma: f64,
}

impl Row {
    /// The row of an episode run with `params`.
    #[must_use]
    pub const fn of(s: &EpisodeStats, params: &Params) -> Self {
        Self {
            episode: s.episode,
            steps: s.steps,
            ret: s.ret,
            max_dq: s.max_dq,
            epsilon: s.epsilon,
            alpha: params.alpha,
            gamma: params.gamma,
        }
    }
}

/// Writes the header line.
///
/// # Errors
/// The writer's.
pub fn write_header(out: &mut impl Write) -> std::io::Result<()> {
    writeln!(out, "{HEADER}")
}

/// Writes one row.
///
/// # Errors
/// The writer's.
pub fn write_row(out: &mut impl Write, r: &Row) -> std::io::Result<()> {
    writeln!(out, "{},{},{},{},{},{},{}", r.episode, r.steps, r.ret, r.max_dq, r.epsilon, r.alpha, r.gamma)
}

/// Writes a header and `rows` to `path`, aside and renamed (a failed write leaves no half file).
///
/// # Errors
/// Any I/O failure.
pub fn save(path: &std::path::Path, rows: impl IntoIterator<Item = Row>) -> std::io::Result<()> {
    crate::files::write_atomic_with(path, |f| {
        write_header(f)?;
        rows.into_iter().try_for_each(|r| write_row(f, &r))
    })
}

/// Reads a curve back.
///
/// # Errors
/// Not this header, or a row without seven numbers, with its line number.
pub fn parse(text: &str) -> Result<Vec<Row>, CurveError> {
    let mut lines = text.lines();
    if lines.next() != Some(HEADER) {
        return Err(CurveError { line: 1, what: format!("the header is not {HEADER}") });
    }
    lines
        .enumerate()
        .map(|(i, line)| {
            let bad = || CurveError { line: i + 2, what: format!("not a row of seven numbers: {line}") };
            let f: Vec<&str> = line.split(',').collect();
            if f.len() != 7 {
                return Err(bad());
            }
            let n = |k: usize| f[k].parse::<f64>().map_err(|_| bad());
            let u = |k: usize| f[k].parse::<u64>().map_err(|_| bad());
            Ok(Row {
                episode: u(0)?,
                steps: u(1)?,
                ret: n(2)?,
                max_dq: n(3)?,
                epsilon: n(4)?,
                alpha: n(5)?,
                gamma: n(6)?,
            })
        })
        .collect()
}

/// A curves file that does not read: the line and what is wrong there.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {what}")]
pub struct CurveError {
    /// The line, from 1.
    pub line: usize,
    /// What is wrong.
    pub what: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_read_back_exactly_and_bad_lines_are_located() {
        let rows = [
            Row { episode: 1, steps: 412, ret: -311.0, max_dq: 50.0, epsilon: 0.1, alpha: 0.3, gamma: 0.8 },
            Row { episode: 2, steps: 7, ret: 1.0 / 3.0, max_dq: 1e-300, epsilon: 0.0, alpha: 1.0, gamma: 0.99 },
        ];
        let mut out = Vec::new();
        write_header(&mut out).expect("write");
        for r in &rows {
            write_row(&mut out, r).expect("write");
        }
        let text = String::from_utf8(out).expect("utf-8");
        assert_eq!(parse(&text).expect("parses"), rows);
        assert!(parse("episode\n").is_err());
        let err = parse(&format!("{HEADER}\n1,2,3\n")).unwrap_err();
        assert_eq!(err.line, 2);
        assert_eq!(err.to_string(), "line 2: not a row of seven numbers: 1,2,3");
    }
}
