//! The protocol's lines: the messages qmaze sends, written without allocating more than the
//! line itself, and the answers it reads, parsed strictly (one object with the field asked for,
//! finite numbers, an action in range).

use std::fmt::Write as _;

use serde::Deserialize;

/// The actions, in the order of their indices.
pub const ACTIONS: [&str; 4] = ["up", "down", "left", "right"];

/// What the start message tells the agent.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The maze's name.
    pub maze: String,
    /// Its width and height in cells.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Q-table rows: `width × height`, times the target's cells when it moves.
    pub states: usize,
    /// α, γ, ε at the start.
    pub alpha: f64,
    /// Discount.
    pub gamma: f64,
    /// Exploration.
    pub epsilon: f64,
    /// The run's seed (for the agent's own random numbers).
    pub seed: u64,
}

impl Start {
    /// The `start` line (its type first, as every line qmaze sends).
    #[must_use]
    pub fn line(&self) -> String {
        let mut out = format!(
            r#"{{"type":"start","maze":{},"width":{},"height":{},"states":{},"actions":["up","down","left","right"],"alpha":"#,
            serde_json::to_string(&self.maze).unwrap_or_else(|_| String::from("\"\"")),
            self.width,
            self.height,
            self.states
        );
        num(&mut out, self.alpha);
        out.push_str(r#","gamma":"#);
        num(&mut out, self.gamma);
        out.push_str(r#","epsilon":"#);
        num(&mut out, self.epsilon);
        let _ = write!(out, r#","seed":{}}}"#, self.seed);
        out
    }
}

/// A finite number as JSON (Rust's shortest round-trip form is valid JSON).
fn num(out: &mut String, v: f64) {
    debug_assert!(v.is_finite());
    let _ = write!(out, "{v}");
}

/// The `act` line into `out` (cleared first).
pub fn act(out: &mut String, state: usize, cell: (u32, u32), episode: u64, step: u64, epsilon: f64) {
    out.clear();
    let _ = write!(
        out,
        r#"{{"type":"act","state":{state},"cell":[{},{}],"episode":{episode},"step":{step},"epsilon":"#,
        cell.0, cell.1
    );
    num(out, epsilon);
    out.push('}');
}

/// One real step, as the `learn` line tells it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Learn {
    /// State before.
    pub state: usize,
    /// The action taken.
    pub action: usize,
    /// The reward.
    pub reward: f64,
    /// State after.
    pub next_state: usize,
    /// The episode ended there.
    pub done: bool,
    /// The action that will be taken in `next_state`, when known (SARSA).
    pub next_action: Option<usize>,
    /// α and γ in force.
    pub alpha: f64,
    /// Discount.
    pub gamma: f64,
    /// ε in force (for a next move offered with the answer).
    pub epsilon: f64,
}

/// The `learn` line into `out` (cleared first).
pub fn learn(out: &mut String, l: &Learn) {
    out.clear();
    let _ = write!(out, r#"{{"type":"learn","state":{},"action":{},"reward":"#, l.state, l.action);
    num(out, l.reward);
    let _ = write!(out, r#","next_state":{},"done":{}"#, l.next_state, l.done);
    if let Some(a) = l.next_action {
        let _ = write!(out, r#","next_action":{a}"#);
    }
    out.push_str(r#","alpha":"#);
    num(out, l.alpha);
    out.push_str(r#","gamma":"#);
    num(out, l.gamma);
    out.push_str(r#","epsilon":"#);
    num(out, l.epsilon);
    out.push('}');
}

/// The longest answer line read to a question about one state (an action, a row).
pub const LINE_LIMIT_SMALL: u64 = 1 << 16;

/// The `values` line.
pub const VALUES: &str = r#"{"type":"values"}"#;
/// The `end` line.
pub const END: &str = r#"{"type":"end"}"#;

/// Why an answer was refused: what was expected (the caller adds the line and the question).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refused(pub String);

#[derive(Deserialize)]
struct ActAnswer {
    action: serde_json::Value,
}

#[derive(Deserialize)]
struct RowAnswer {
    q: Option<Vec<f64>>,
    action: Option<serde_json::Value>,
}

/// A line that is not JSON because it holds a value JSON cannot: Python's `json.dumps` writes
/// `NaN` and `Infinity`, its `repr` `nan` and `inf`.
fn not_finite(line: &str) -> Option<Refused> {
    ["NaN", "Infinity", "nan", "inf"]
        .iter()
        .any(|w| line.contains(w))
        .then(|| Refused(String::from("finite numbers (NaN and infinities are not numbers JSON holds)")))
}

fn object(line: &str, expected: &str) -> Result<(), Refused> {
    match serde_json::from_str::<serde_json::Value>(line) {
        Ok(serde_json::Value::Object(_)) => Ok(()),
        Ok(_) => Err(Refused(format!("one JSON object {expected}"))),
        Err(e) => Err(not_finite(line).unwrap_or_else(|| Refused(format!("one JSON object {expected} ({e})")))),
    }
}

/// `line` read as `T` where it is an object (serde reads a struct from a list too).
fn json_object<'a, T: Deserialize<'a>>(line: &'a str, expected: &str) -> Result<serde_json::Result<T>, Refused> {
    if line.trim_start().starts_with('{') {
        Ok(serde_json::from_str(line))
    } else {
        Err(object(line, expected).err().unwrap_or_else(|| Refused(format!("one JSON object {expected}"))))
    }
}

/// The action of an `act` answer: `{"action":I}` with I in 0–3, or an action's name.
///
/// # Errors
/// Anything else.
pub fn action(line: &str) -> Result<usize, Refused> {
    const WANT: &str = r#"{"action": 0–3 or "up", "down", "left", "right"}"#;
    // the common answer, read without a parser: `{"action":2}`
    if let Some(d) = line.strip_prefix(r#"{"action":"#).and_then(|r| r.strip_suffix('}'))
        && let [c @ b'0'..=b'3'] = d.trim().as_bytes()
    {
        return Ok(usize::from(c - b'0'));
    }
    let a: ActAnswer = json_object(line, WANT)?
        .map_err(|_| object(line, WANT).err().unwrap_or_else(|| Refused(format!("{WANT}: no \"action\" field"))))?;
    action_of(&a.action, WANT)
}

/// An action field's value: 0–3, or an action's name.
fn action_of(v: &serde_json::Value, want: &str) -> Result<usize, Refused> {
    match v {
        serde_json::Value::Number(n) => match n.as_u64() {
            Some(i) if i < 4 => Ok(i as usize),
            _ => Err(Refused(format!("{want}: action {n} is out of range"))),
        },
        serde_json::Value::String(s) => {
            ACTIONS.iter().position(|n| n == s).ok_or_else(|| Refused(format!("{want}: no action is named {s:?}")))
        }
        other => Err(Refused(format!("{want}: the action is {other}"))),
    }
}

/// The row of a `learn` answer: `Some` for `{"q":[four finite numbers]}`, `None` for `{}` (an
/// agent that keeps no table); and the move for the next state where the answer offers one
/// (`"action"`, as in an `act` answer).
///
/// # Errors
/// Anything else.
pub fn row(line: &str) -> Result<(Option<[f64; 4]>, Option<usize>), Refused> {
    const WANT: &str = r#"{"q": [four numbers]} or {}"#;
    let r: RowAnswer = json_object(line, WANT)?.map_err(|_| {
        object(line, WANT).err().unwrap_or_else(|| Refused(format!("{WANT}: \"q\" is not a list of numbers")))
    })?;
    let next = r.action.as_ref().map(|a| action_of(a, r#"{"q": [four numbers], "action": 0–3}"#)).transpose()?;
    let row = match r.q {
        None => object(line, WANT).map(|()| None),
        Some(v) => match <[f64; 4]>::try_from(v) {
            Ok(row) if row.iter().all(|x| x.is_finite()) => Ok(Some(row)),
            Ok(_) => Err(Refused(String::from("finite numbers"))),
            Err(v) => Err(Refused(format!("{WANT}: \"q\" has {} numbers", v.len()))),
        },
    }?;
    Ok((row, next))
}

/// The table of a `values` answer: `{"q":[[four numbers] × states]}`; `None` for `{}` (read
/// as [`super::values::read_table`] reads it from the pipe).
///
/// # Errors
/// Anything else, a table of another length included.
pub fn table(line: &str, states: usize) -> Result<Option<Vec<[f64; 4]>>, Refused> {
    use super::values::{Streamed, read_table};
    let mut rows = Vec::new();
    match read_table(line.as_bytes(), u64::MAX, states, |_, row| rows.push(row)) {
        Ok(true) => Ok(Some(rows)),
        Ok(false) => Ok(None),
        Err(Streamed::Refused(r, _)) => Err(r),
        Err(Streamed::Gone | Streamed::TooLong) => {
            Err(Refused(format!(r#"one JSON object {{"q": [[four numbers] × {states}]}}, whole"#)))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lines_sent_are_json_with_the_contracts_fields() {
        let mut out = String::new();
        act(&mut out, 17, (1, 2), 3, 4, 0.1);
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        assert_eq!(v["type"], "act");
        assert_eq!((v["state"].as_u64(), v["episode"].as_u64(), v["step"].as_u64()), (Some(17), Some(3), Some(4)));
        assert_eq!(v["cell"], serde_json::json!([1, 2]));
        let l = Learn {
            state: 1,
            action: 3,
            reward: -1.0,
            next_state: 2,
            done: false,
            next_action: Some(0),
            alpha: 0.5,
            gamma: 0.99,
            epsilon: 0.1,
        };
        learn(&mut out, &l);
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        assert_eq!(v["reward"].as_f64(), Some(-1.0));
        assert_eq!(
            (v["done"].as_bool(), v["next_action"].as_u64(), v["gamma"].as_f64()),
            (Some(false), Some(0), Some(0.99))
        );
        learn(&mut out, &Learn { next_action: None, done: true, reward: 1e-7, ..l });
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        assert!(v.get("next_action").is_none() && v["reward"].as_f64() == Some(1e-7));
        let start = Start {
            maze: "open".into(),
            width: 16,
            height: 16,
            states: 256,
            alpha: 0.5,
            gamma: 0.99,
            epsilon: 0.1,
            seed: 1,
        };
        let v: serde_json::Value = serde_json::from_str(&start.line()).expect("json");
        assert_eq!(v["actions"], serde_json::json!(["up", "down", "left", "right"]));
        assert_eq!(v["states"].as_u64(), Some(256));
        assert!(start.line().starts_with(r#"{"type":"start","#), "the type first: {}", start.line());
        let odd = Start { maze: "a \"quoted\" name".into(), ..start };
        let v: serde_json::Value = serde_json::from_str(&odd.line()).expect("json");
        assert_eq!(v["maze"], "a \"quoted\" name");
    }

    #[test]
    fn answers_are_read_strictly() {
        assert_eq!(action(r#"{"action":2}"#), Ok(2));
        assert_eq!(action(r#"{"action":"right"}"#), Ok(3));
        for bad in [
            r#"{"action":7}"#,
            r#"{"action":-1}"#,
            r#"{"action":1.5}"#,
            r#"{"action":"north"}"#,
            "{}",
            "[1]",
            "2",
            "garbage",
        ] {
            assert!(action(bad).is_err(), "{bad}");
        }
        assert!(action(r#"{"action":7}"#).is_err_and(|r| r.0.contains("out of range")));
        assert_eq!(row(r#"{"q":[1,2,3.5,-4]}"#), Ok((Some([1.0, 2.0, 3.5, -4.0]), None)));
        assert_eq!(row("{}"), Ok((None, None)));
        assert_eq!(
            row(r#"{"q":[1,2,3,4],"action":"left"}"#),
            Ok((Some([1.0, 2.0, 3.0, 4.0]), Some(2))),
            "the next move offered"
        );
        assert!(row(r#"{"q":[1,2,3,4],"action":9}"#).is_err_and(|r| r.0.contains("out of range")));
        assert!(row(r#"{"q":[1,2,3]}"#).is_err_and(|r| r.0.contains("has 3 numbers")));
        assert!(row(r#"{"q":[NaN,0,0,0]}"#).is_err_and(|r| r.0.contains("finite")));
        assert!(row(r#"{"q":[inf,0,0,0]}"#).is_err_and(|r| r.0.contains("finite")), "Python's repr");
        assert_eq!(
            row(r#"{"q":[1,2,3,4],"info":"NaN"}"#),
            Ok((Some([1.0, 2.0, 3.0, 4.0]), None)),
            "valid JSON is read"
        );
        assert!(row(r#"{"q":[1e999,0,0,0]}"#).is_err(), "an overflow is not a number either");
        assert!(row("[]").is_err() && row("").is_err());
        assert_eq!(
            table(r#"{"q":[[0,0,0,1],[1,0,0,0]]}"#, 2),
            Ok(Some(vec![[0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.0]]))
        );
        assert!(table(r#"{"q":[[0,0,0,1]]}"#, 2).is_err_and(|r| r.0.contains("1 rows")));
    }
}
