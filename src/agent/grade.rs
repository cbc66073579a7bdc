//! The autograder, in the manner of CS188's: (a) the agent's update on a fixed script of
//! transitions against qmaze's own, to 1e-6, the first mismatch explained; (b) its ε-greedy
//! choice on its own table, 10 000 times; (c) its learning on a maze, within the episodes qmaze's
//! learner needs on 998 of its 1 000 seeds, in one of three attempts.

use serde::Serialize;

use super::protocol::{self, Learn, Start};
use super::{AgentError, AgentProcess, AgentSpec};
use crate::learn::{Algorithm, Params, QTable};
use crate::maze::Maze;
use crate::train::Trainer;

/// Agreement asked of each value.
pub const TOLERANCE: f64 = 1e-6;
/// α, γ, ε of the script.
const ALPHA: f64 = 0.5;
const GAMMA: f64 = 0.9;
const EPSILON: f64 = 0.2;
/// `act` questions of part (b).
pub const ACTS: u32 = 10_000;
/// Seeds of the reference learner in part (c).
pub const SEEDS: u64 = 1000;

/// The script's maze: 3 × 3, a wall, a hazard (X) and the target.
const SCRIPT_MAZE: &str = "map = '''\nS..\n.#X\n..G\n'''";

/// The script: (state, action, reward, next state, done, the next move for SARSA). Bumps
/// (1 ↑, 1 ↓ into the wall), the hazard ending a run (2 ↓), the target (7 →), pairs repeated
/// once their next state has values, and the hazard ending a run again once each of the hazard's
/// own values is set (from 5 ↓ to the target, 5 ↑, and bumps at 5 ← and 5 →): an update that
/// bootstraps at the end shows there, whichever next move it takes (SARSA is sent none there).
const SCRIPT: [(usize, usize, f64, usize, bool, usize); 22] = [
    (0, 3, -1.0, 1, false, 3),
    (1, 0, -1.0, 1, false, 3),
    (1, 3, -1.0, 2, false, 1),
    (2, 1, -100.0, 5, true, 0),
    (0, 3, -1.0, 1, false, 3),
    (1, 3, -1.0, 2, false, 2),
    (2, 2, -1.0, 1, false, 1),
    (1, 1, -1.0, 1, false, 2),
    (1, 2, -1.0, 0, false, 1),
    (0, 1, -1.0, 3, false, 1),
    (3, 1, -1.0, 6, false, 3),
    (6, 3, -1.0, 7, false, 3),
    (7, 3, 100.0, 8, true, 0),
    (6, 3, -1.0, 7, false, 3),
    (7, 3, 100.0, 8, true, 0),
    (3, 1, -1.0, 6, false, 3),
    (5, 1, 100.0, 8, true, 0),
    (5, 0, -1.0, 2, false, 2),
    (5, 2, -1.0, 5, false, 3),
    (5, 3, -1.0, 5, false, 1),
    (2, 1, -100.0, 5, true, 0),
    (0, 1, -1.0, 3, false, 1),
];

/// One part's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Part {
    /// `update`, `epsilon-greedy` or `learning`.
    pub name: &'static str,
    /// It passed (false, too, when it could not be tested).
    pub passed: bool,
    /// It could be tested: part (c) on a maze where qmaze's own learner misses every limit a
    /// correct agent would meet cannot, and is left out of the grade, saying so.
    pub testable: bool,
    /// Its score: `17/17`, `1/1`.
    pub score: String,
    /// What was measured, and on a failure what went wrong and a hint.
    pub details: Vec<String>,
}

impl Part {
    /// A part that was tested.
    fn of(name: &'static str, passed: bool, score: String, details: Vec<String>) -> Self {
        Self { name, passed, testable: true, score, details }
    }
}

/// The grade: each part, and whether all passed (the fields of `qmaze grade --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Grade {
    /// What the agent was graded as: `q`, `sarsa` or `expected-sarsa`.
    pub learner: Algorithm,
    /// The maze of part (c).
    pub maze: String,
    /// (a), (b), (c).
    pub parts: Vec<Part>,
    /// Every part that could be tested passed.
    pub passed: bool,
}

/// Grades the agent `spec` as `spec.check`, its learning on `maze`.
///
/// # Errors
/// The agent broke the protocol (exit code 2).
pub fn grade(spec: &AgentSpec, maze: &Maze) -> Result<Grade, AgentError> {
    grade_against(spec, maze, &Reference::of(maze, spec.check))
}

/// Grades the agent `spec` as [`grade`] does, part (c) against `bar` (computed once for a class).
///
/// # Errors
/// The agent broke the protocol (exit code 2).
pub fn grade_against(spec: &AgentSpec, maze: &Maze, bar: &Reference) -> Result<Grade, AgentError> {
    let (update, mut p, table) = script(spec)?;
    let greedy = epsilon_greedy(&mut p, &table)?;
    drop(p);
    // a learning run on a wrong update or a wrong choice tells nothing more and can take
    // minutes (an agent that always moves up ran 10 minutes saying nothing): not run
    let failed: Vec<&str> =
        [(&update, "(a)"), (&greedy, "(b)")].into_iter().filter(|(p, _)| !p.passed).map(|(_, name)| name).collect();
    if !failed.is_empty() {
        let details = vec![format!(
            "not run: part {} failed; a run learns right only on a right update and choice, so fix {} first",
            failed.join(" and part "),
            if failed.len() == 1 { "it" } else { "them" }
        )];
        let learning = Part::of("learning", false, String::from("0/1"), details);
        let parts = vec![update, greedy, learning];
        return Ok(Grade { learner: spec.check, maze: maze.name.clone(), parts, passed: false });
    }
    // an agent whose learning goes wrong in the maze (not on the script) may send values past
    // what JSON holds: part (c) fails then, saying so; any other protocol error ends the grade
    let learning = match learning(spec, maze, bar) {
        Err(AgentError::BadAnswer { expected, line, .. }) if expected.starts_with("finite") => Part::of(
            "learning",
            false,
            String::from("0/1"),
            vec![format!("the run ended: the agent's values are no longer finite numbers: `{line}`")],
        ),
        other => other?,
    };
    let parts = vec![update, greedy, learning];
    let passed = parts.iter().filter(|p| p.testable).all(|p| p.passed);
    Ok(Grade { learner: spec.check, maze: maze.name.clone(), parts, passed })
}

/// The value bootstrapped from `s2` by `learner` in `q` (SARSA's from the script's next move).
fn next_value(learner: Algorithm, q: &QTable, s2: usize, a2: usize) -> f64 {
    super::learner::bootstrap(learner, q, s2, Some(a2), EPSILON)
}

/// The hint for a bootstrap where the run ended.
const AT_THE_END: &str =
    "it bootstrapped from the next state at the end of the run: where done is true there is no next value (use 0)";

/// The usual mistakes, each as the value it would have given: the first that matches the
/// agent's value is the hint.
fn hint(learner: Algorithm, q: &QTable, t: &(usize, usize, f64, usize, bool, usize), agent: f64) -> String {
    let &(s, a, r, s2, done, a2) = t;
    let old = q.get(s, a);
    let right = if done { 0.0 } else { next_value(learner, q, s2, a2) };
    let step = |next: f64, alpha: f64, gamma: f64| old + alpha * (r + gamma * next - old);
    let once = step(right, ALPHA, GAMMA);
    let twice = once + ALPHA * (r + GAMMA * right - once);
    let mut mistakes = vec![
        (step(next_value(learner, q, s2, a2), ALPHA, GAMMA), AT_THE_END),
        (step(right, ALPHA * ALPHA, GAMMA), "α is applied twice (α² in the update)"),
        (twice, "the update is applied twice"),
        (old + ALPHA * (r + GAMMA * right), "the update forgets to subtract the old value: Q + α (r + γ V(s′) − Q)"),
        (step(right, ALPHA, 1.0), "γ is missing: the next state's value is not discounted"),
        (step(right, 1.0, GAMMA), "α is missing: the old value is replaced instead of moved toward the target"),
        (step(right, ALPHA, GAMMA * GAMMA), "γ is applied twice (γ² in the update)"),
    ];
    if done {
        // SARSA is sent no next move at the end: one it chose itself, any of the four
        mistakes.extend((0..4).map(|b| (step(q.get(s2, b), ALPHA, GAMMA), AT_THE_END)));
    } else {
        // the value of the state the move left, in place of the next state's
        mistakes.push((
            step(next_value(learner, q, s, a2), ALPHA, GAMMA),
            "it bootstraps from the state it left, Q(s, ·): the target uses the next state's values, Q(s′, ·)",
        ));
        // expected SARSA's mean over the three moves that are not the best, not all four
        let row = q.row(s2);
        let (best, sum) = (q.max(s2), row.iter().sum::<f64>());
        mistakes.push((
            step((1.0 - EPSILON) * best + EPSILON * (sum - best) / 3.0, ALPHA, GAMMA),
            "the exploring part's mean is over the other three moves: with chance ε the move is any of the four, the best included (mean of all four)",
        ));
    }
    if !done {
        // the wrong learner's target: max for SARSA and expected SARSA; for Q-learning a
        // SARSA-style next move's value (Q-learning is sent none: any of the four)
        let max = step(q.max(s2), ALPHA, GAMMA);
        match learner {
            Algorithm::Sarsa => mistakes.push((
                max,
                "it bootstraps from max Q(s′, ·): SARSA uses Q(s′, a′) of the next action taken (next_action)",
            )),
            Algorithm::ExpectedSarsa => mistakes.push((
                max,
                "it bootstraps from max Q(s′, ·): expected SARSA uses the ε-greedy mean, (1 − ε) max + ε · mean",
            )),
            _ => mistakes.extend((0..4).map(|b| {
                (
                    step(q.get(s2, b), ALPHA, GAMMA),
                    "it bootstraps from the next action's value: Q-learning uses max Q(s′, ·)",
                )
            })),
        }
    }
    // a mistake that gives the right value here cannot be told apart from it
    let right_value = step(right, ALPHA, GAMMA);
    mistakes
        .into_iter()
        .find(|(v, _)| (v - agent).abs() <= TOLERANCE && (v - right_value).abs() > TOLERANCE)
        .map_or_else(|| String::from("compare each term of the update with the equation above"), |(_, h)| h.to_owned())
}

/// Starts the agent on the script's maze.
fn start(spec: &AgentSpec) -> Result<(AgentProcess, usize), AgentError> {
    let maze = crate::maze::format::parse(SCRIPT_MAZE, "grade", "grade")
        .map_err(|e| AgentError::Spawn { command: spec.command.clone(), reason: format!("the script's maze: {e}") })?;
    let s = Start {
        maze: String::from("grade"),
        width: 3,
        height: 3,
        states: maze.cells(),
        alpha: ALPHA,
        gamma: GAMMA,
        epsilon: EPSILON,
        seed: 1,
    };
    let mut p = AgentProcess::spawn(spec)?.until(spec.deadline);
    p.ask(&s.line(), protocol::LINE_LIMIT_SMALL)?;
    Ok((p, maze.cells()))
}

/// Part (a): the script, each answer against qmaze's own update; the agent's table after it.
fn script(spec: &AgentSpec) -> Result<(Part, AgentProcess, Vec<[f64; 4]>), AgentError> {
    let (mut p, states) = start(spec)?;
    let learner = spec.check;
    let mut q = QTable::new(states);
    let (mut matched, mut details) = (0, Vec::new());
    let mut line = String::new();
    for (k, t) in SCRIPT.iter().enumerate() {
        let &(s, a, r, s2, done, a2) = t;
        let next_action = (learner == Algorithm::Sarsa && !done).then_some(a2);
        let l = Learn {
            state: s,
            action: a,
            reward: r,
            next_state: s2,
            done,
            next_action,
            alpha: ALPHA,
            gamma: GAMMA,
            epsilon: EPSILON,
        };
        protocol::learn(&mut line, &l);
        let (row, _) = protocol::row(p.ask(&line, protocol::LINE_LIMIT_SMALL)?).map_err(|e| p.refused(e.0))?;
        let old = q.get(s, a);
        let next = if done { 0.0 } else { next_value(learner, &q, s2, a2) };
        let want = old + ALPHA * (r + GAMMA * next - old);
        let Some(row) = row else {
            return Err(p.refused(String::from(r#"{"q": [four numbers]}: the grader checks the agent's values"#)));
        };
        let mut expected = *q.row(s);
        expected[a] = want;
        let wrong = (0..4).find(|&i| (row[i] - expected[i]).abs() > TOLERANCE);
        match wrong {
            None => matched += 1,
            Some(i) if details.is_empty() => {
                let moves = protocol::ACTIONS;
                let what = if i == a { "the value updated" } else { "a value the update must leave alone" };
                let v = if done { String::from("0 (the run ended)") } else { format!("{next:.6}") };
                details.push(format!(
                    "transition {} of {}: state {s}, action {} ({}), reward {r}, next state {s2}{}{}",
                    k + 1,
                    SCRIPT.len(),
                    a,
                    moves[a],
                    if done { ", done" } else { "" },
                    next_action.map_or_else(String::new, |a2| format!(", next action {a2}")),
                ));
                details.push(format!("Q(s, {}) is {:.6}; expected {:.6} ({what})", moves[i], row[i], expected[i]));
                // a negative term in brackets, so that no sign follows another
                let o = if old < 0.0 { format!("({old:.6})") } else { format!("{old:.6}") };
                details.push(format!(
                    "{}: Q(s, a) ← {o} + {ALPHA} × ({r} + {GAMMA} × {v} − {o}) = {want:.6}",
                    learner.title()
                ));
                details.push(format!("hint: {}", hint(learner, &q, t, row[a])));
            }
            Some(_) => {}
        }
        q.set(s, a, want);
    }
    let n = SCRIPT.len();
    if details.is_empty() {
        details
            .push(format!("every value within {TOLERANCE:e} of {}'s after each of {n} transitions", learner.title()));
    }
    let part = Part::of("update", matched == n, format!("{matched}/{n}"), details);
    let table = {
        let answer = p.ask(protocol::VALUES, protocol::LINE_LIMIT_SMALL)?;
        protocol::table(answer, states).map_err(|e| p.refused(e.0))?.unwrap_or_else(|| q.rows().to_vec())
    };
    Ok((part, p, table))
}

/// The chance a correct agent fails part (b), at most: its two measured rounds share it.
pub const FALSE_FAIL: f64 = 1e-6;

/// `act` questions of part (b)'s rounds at ε 0, at ε 1, and at ε 0 where moves tie.
const ACTS_GREEDY: u32 = 1_000;
const ACTS_RANDOM: u32 = 2_000;
const ACTS_TIES: u32 = 2_000;

/// The counts of a binomial(`n`, `p`) that a test at false-failure `alpha` accepts: the
/// smallest and largest `k` with each tail beyond them at most `alpha / 2` (exact sums, the
/// factorials in logarithms).
#[must_use]
pub fn binomial_band(n: u32, p: f64, alpha: f64) -> (u32, u32) {
    let ln_fact: Vec<f64> = std::iter::once(0.0)
        .chain((1..=n).scan(0.0, |acc, k| {
            *acc += f64::from(k).ln();
            Some(*acc)
        }))
        .collect();
    let pmf = |k: u32| {
        let (k_, n_) = (k as usize, n as usize);
        (ln_fact[n_] - ln_fact[k_] - ln_fact[n_ - k_] + f64::from(k) * p.ln() + f64::from(n - k) * (1.0 - p).ln()).exp()
    };
    let tail = alpha / 2.0;
    let (mut lo, mut below) = (0, 0.0);
    while lo < n && below + pmf(lo) <= tail {
        below += pmf(lo);
        lo += 1;
    }
    let (mut hi, mut above) = (n, 0.0);
    while hi > 0 && above + pmf(hi) <= tail {
        above += pmf(hi);
        hi -= 1;
    }
    (lo, hi)
}

/// `n` `act` questions at ε 0 in `states` whose best moves tie (each with its tied moves):
/// the answers that were the first of the tied moves, and those that were none of them.
fn ask_ties(
    p: &mut AgentProcess,
    states: &[(usize, Vec<usize>)],
    n: u32,
    first: u64,
) -> Result<(u32, u32), AgentError> {
    let (mut firsts, mut off, mut line) = (0u32, 0u32, String::new());
    for k in 0..n {
        let (s, tied) = &states[k as usize % states.len()];
        let cell = (u32::try_from(s % 3).unwrap_or(0), u32::try_from(s / 3).unwrap_or(0));
        protocol::act(&mut line, *s, cell, 1, first + u64::from(k), 0.0);
        let a = protocol::action(p.ask(&line, protocol::LINE_LIMIT_SMALL)?).map_err(|e| p.refused(e.0))?;
        firsts += u32::from(a == tied[0]);
        off += u32::from(!tied.contains(&a));
    }
    Ok((firsts, off))
}

/// `n` `act` questions at `epsilon` in `states` (each with its one best move): the greedy
/// answers and each move's count.
fn ask_acts(
    p: &mut AgentProcess,
    states: &[(usize, usize)],
    n: u32,
    epsilon: f64,
    first: u64,
) -> Result<(u32, [u32; 4]), AgentError> {
    let (mut greedy, mut used, mut line) = (0u32, [0u32; 4], String::new());
    for k in 0..n {
        let (s, best) = states[k as usize % states.len()];
        let cell = (u32::try_from(s % 3).unwrap_or(0), u32::try_from(s / 3).unwrap_or(0));
        protocol::act(&mut line, s, cell, 1, first + u64::from(k), epsilon);
        let a = protocol::action(p.ask(&line, protocol::LINE_LIMIT_SMALL)?).map_err(|e| p.refused(e.0))?;
        greedy += u32::from(a == best);
        used[a] += 1;
    }
    Ok((greedy, used))
}

/// Part (b): `act` on the agent's own table, in the states where one move is best, at three ε:
/// the script's (the greedy share within an exact binomial band, every move taken), 0 (every
/// move greedy) and 1 (a quarter greedy, within its band); and at ε 0 in the states whose best
/// moves tie (one of them, each as often: the first of them within its band). A correct agent
/// fails at most [`FALSE_FAIL`] of the time; one that keeps `start`'s ε, not each message's,
/// fails at ε 0; one that always takes the first of equal moves fails at the ties.
fn epsilon_greedy(p: &mut AgentProcess, table: &[[f64; 4]]) -> Result<Part, AgentError> {
    let best_of = |row: &[f64; 4]| {
        let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (0..4).filter(|&a| row[a] >= best - 1e-9).collect::<Vec<usize>>()
    };
    let states: Vec<(usize, usize)> = table
        .iter()
        .enumerate()
        .filter_map(|(s, r)| Some(best_of(r)).filter(|b| b.len() == 1).map(|b| (s, b[0])))
        .collect();
    // the states whose best moves tie, of the most common number of tied moves
    let tied: Vec<(usize, Vec<usize>)> =
        table.iter().enumerate().map(|(s, r)| (s, best_of(r))).filter(|(_, b)| b.len() > 1).collect();
    let t =
        (2..=4).max_by_key(|&t| (tied.iter().filter(|(_, b)| b.len() == t).count(), std::cmp::Reverse(t))).unwrap_or(2);
    let tied: Vec<(usize, Vec<usize>)> = tied.into_iter().filter(|(_, b)| b.len() == t).collect();
    if states.is_empty() {
        // one question all the same: an answer that breaks the protocol ends the grade as in a
        // run (part (c), where a run would have met it, is not run once a part failed)
        ask_acts(p, &[(0, 0)], 1, 0.0, 1)?;
        let details = vec![String::from("after the script no state has one best move: nothing to check ε-greedy on")];
        return Ok(Part::of("epsilon-greedy", false, String::from("0/1"), details));
    }
    let (greedy, used) = ask_acts(p, &states, ACTS, EPSILON, 1)?;
    let (zero, _) = ask_acts(p, &states, ACTS_GREEDY, 0.0, u64::from(ACTS) + 1)?;
    let (one, _) = ask_acts(p, &states, ACTS_RANDOM, 1.0, u64::from(ACTS + ACTS_GREEDY) + 1)?;
    let ties = if tied.is_empty() {
        None
    } else {
        Some(ask_ties(p, &tied, ACTS_TIES, u64::from(ACTS + ACTS_GREEDY + ACTS_RANDOM) + 1)?)
    };
    let want = 1.0 - EPSILON + EPSILON / 4.0;
    // the false-failure rate shared by the three measured rounds (the ε 0 counts of moves that
    // are not best cannot fail a correct agent)
    let (lo, hi) = binomial_band(ACTS, want, FALSE_FAIL / 3.0);
    let (lo1, hi1) = binomial_band(ACTS_RANDOM, 0.25, FALSE_FAIL / 3.0);
    let (lot, hit) = binomial_band(ACTS_TIES, 1.0 / t as f64, FALSE_FAIL / 3.0);
    let ties_fair = ties.is_none_or(|(firsts, off)| off == 0 && (lot..=hit).contains(&firsts));
    let near = (lo..=hi).contains(&greedy);
    let all = used.iter().all(|&u| u > 0);
    let greedy_at_zero = zero == ACTS_GREEDY;
    let random_at_one = (lo1..=hi1).contains(&one);
    let mut details = vec![
        format!(
            "ε {EPSILON}: greedy {greedy} of {ACTS} ({:.4}) in the {} states with one best move; a correct agent gives {lo}–{hi} (expected {want:.4}; exact binomial, failing a correct agent at most {FALSE_FAIL:e} of the time over this part)",
            f64::from(greedy) / f64::from(ACTS),
            states.len(),
        ),
        format!("moves taken: up {}, down {}, left {}, right {}", used[0], used[1], used[2], used[3]),
        format!(
            "ε 0: greedy {zero} of {ACTS_GREEDY} (every one must be); ε 1: greedy {one} of {ACTS_RANDOM} (a correct agent gives {lo1}–{hi1}: a quarter)"
        ),
    ];
    details.push(match ties {
        None => String::from("ties: no state of the agent's table has tied best moves: not asked"),
        Some((firsts, off)) => format!(
            "ties at ε 0: in the {} states where {t} moves tie, the first of them {firsts} of {ACTS_TIES} (a correct agent gives {lot}–{hit}: one in {t}), a move not among them {off}",
            tied.len()
        ),
    });
    if ties.is_some_and(|(_, off)| off > 0) {
        details.push(String::from(
            "hint: at ε 0 a move that is not among the best was taken: greedy is one of the moves of the largest Q",
        ));
    } else if !ties_fair {
        details.push(String::from(
            "hint: among equal best moves the choice must be at random (it kept to the first, or to one of them): draw one of the tied moves",
        ));
    }
    if !greedy_at_zero {
        details.push(String::from(
            "hint: at ε 0 a move was not the greedy one: is ε read from each act message, not kept from start?",
        ));
    } else if !random_at_one {
        details.push(String::from(
            "hint: at ε 1 every move must be random, any of the four: is ε read from each act message, not kept from start?",
        ));
    } else if !near {
        details.push(String::from(if f64::from(greedy) > f64::from(ACTS) * want {
            "hint: too greedy: with chance ε the move is random, any of the four (the greedy one included)"
        } else {
            "hint: not greedy enough: with chance 1 − ε take the move of the largest Q (is ε read from the message? is the best move the max?)"
        }));
    }
    if !all {
        details.push(String::from("hint: some move was never taken: an exploring move is any of the four"));
    }
    let passed = near && all && greedy_at_zero && random_at_one && ties_fair;
    Ok(Part::of("epsilon-greedy", passed, format!("{}/1", u8::from(passed)), details))
}

/// Part (c)'s step limit, as a multiple of the most steps qmaze's learner took in a run within
/// the episode limit.
pub const STEPS_OVER: u64 = 2;
/// Part (c)'s attempts: the agent passes when one of them converges within the limit.
pub const ATTEMPTS: u64 = 3;
/// Of the reference's [`SEEDS`] runs, this many converge within part (c)'s episode limit (the
/// limit is the episodes of the run ranked here): at most `SEEDS − WITHIN` miss it.
pub const WITHIN: usize = 998;

/// Part (c)'s bar: qmaze's own learner of the same kind on the maze, over seeds 1–[`SEEDS`].
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The learner.
    pub learner: Algorithm,
    /// The episodes each seed's run took to converge, in order (`None`: it did not).
    pub episodes: Vec<Option<u64>>,
    /// The episode limit: the [`WITHIN`]-th smallest of `episodes`; `None` when fewer runs
    /// converged (the part is not testable there).
    pub limit: Option<u64>,
    /// The step limit: [`STEPS_OVER`] × the most steps a run within `limit` took.
    pub steps: u64,
}

impl Reference {
    /// qmaze's `learner` on `maze`, seeds 1–[`SEEDS`] (on every core: 0.3 s on `open`).
    #[must_use]
    pub fn of(maze: &Maze, learner: Algorithm) -> Self {
        use rayon::prelude::*;
        let own = Params { algorithm: learner, ..Params::default() };
        let runs: Vec<Option<(u64, u64)>> = (1..=SEEDS)
            .into_par_iter()
            .map(|seed| {
                let r = Trainer::new(maze, own, seed).ok()?.train();
                r.converged.then_some((r.episodes, r.steps))
            })
            .collect();
        let mut sorted: Vec<u64> = runs.iter().flatten().map(|r| r.0).collect();
        sorted.sort_unstable();
        let limit = sorted.get(WITHIN - 1).copied();
        let most = runs.iter().flatten().filter(|r| limit.is_some_and(|l| r.0 <= l)).map(|r| r.1).max();
        Self {
            learner,
            episodes: runs.iter().map(|r| r.map(|r| r.0)).collect(),
            limit,
            steps: STEPS_OVER * most.unwrap_or(0),
        }
    }

    /// The reference's runs that miss the episode limit (or never converge).
    #[must_use]
    pub fn missed(&self) -> usize {
        self.episodes.iter().filter(|e| e.zip(self.limit).is_none_or(|(e, l)| e > l)).count()
    }

    /// The share of a correct agent's attempts (learning as qmaze's learner does) that miss
    /// the limit, at most, at 95 % confidence from the reference's own misses (Clopper–Pearson).
    #[must_use]
    pub fn miss_share(&self) -> f64 {
        let n = u32::try_from(self.episodes.len()).unwrap_or(u32::MAX);
        let k = u32::try_from(self.missed()).unwrap_or(u32::MAX);
        // the least p under which k misses or fewer is in the lower 5 % tail
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..50 {
            let p = f64::midpoint(lo, hi);
            if binomial_band(n, p, 0.1).0 > k { hi = p } else { lo = p }
        }
        hi
    }

    /// The chance a correct agent fails all [`ATTEMPTS`], at most: [`Reference::miss_share`]
    /// to the power of the attempts.
    #[must_use]
    pub fn false_fail(&self) -> f64 {
        self.miss_share().powi(i32::try_from(ATTEMPTS).unwrap_or(i32::MAX))
    }

    /// The median of the runs that converged.
    fn median(&self) -> Option<u64> {
        let mut e: Vec<u64> = self.episodes.iter().flatten().copied().collect();
        e.sort_unstable();
        e.get(e.len() / 2).copied()
    }
}

/// Part (c): the agent learns `maze` within the episodes qmaze's own learner of the same kind
/// needs on 998 of its 1 000 seeds, in one of three attempts (seeds 1, 2, 3).
fn learning(spec: &AgentSpec, maze: &Maze, bar: &Reference) -> Result<Part, AgentError> {
    let Some(limit) = bar.limit else {
        let details = vec![format!(
            "not testable on {}: {} converges there on {} of its seeds 1–{SEEDS}, fewer than {WITHIN}, so there is no limit a correct agent meets; choose another maze (--maze open)",
            maze.name,
            bar.learner.title(),
            bar.episodes.iter().flatten().count(),
        )];
        return Ok(Part { name: "learning", passed: false, testable: false, score: String::from("n/a"), details });
    };
    let steps = bar.steps;
    let mut details = vec![format!(
        "{} over seeds 1–{SEEDS} converges in {} episodes (median), within {limit} on {} of them; the agent's limit is {limit} episodes or {steps} steps ({STEPS_OVER} × the most such a run took), in one of {ATTEMPTS} attempts",
        bar.learner.title(),
        bar.median().unwrap_or(0),
        bar.episodes.len() - bar.missed(),
    )];
    details.push(format!(
        "a correct agent misses the limit on at most {:.2} % of attempts (95 % confidence from {} of {SEEDS} misses), all {ATTEMPTS} with chance at most {:.0e}",
        100.0 * bar.miss_share(),
        bar.missed(),
        bar.false_fail(),
    ));
    let id = super::register(spec.clone());
    let params = Params {
        algorithm: Algorithm::Agent,
        agent: Some(id),
        max_episodes: limit,
        max_steps: steps,
        ..Params::default()
    };
    let mut runs = Vec::new();
    for seed in 1..=ATTEMPTS {
        let mut t = Trainer::new(maze, params, seed)
            .map_err(|e| AgentError::Spawn { command: spec.command.clone(), reason: e.to_string() })?;
        let r = t.train();
        t.refresh_agent()?;
        let r = if r.converged { r } else { t.report() };
        details.push(attempt(seed, maze, &r, limit, steps));
        let converged = r.converged;
        runs.push((r.episodes, r.steps, r.steps < steps));
        if converged {
            return Ok(Part::of("learning", true, String::from("1/1"), details));
        }
    }
    // the same run each time, ended by its episodes (an agent stuck in an episode ends by its
    // steps, and its trouble is not its draws)
    if runs.windows(2).all(|w| w[0] == w[1]) && runs.iter().all(|r| r.2) {
        details.push(String::from("hint: the attempts were the same run: draw from a generator seeded by start's seed, so each attempt explores anew"));
    }
    details.push(String::from("hint: with parts (a) and (b) right this is rare: is the table indexed by the state sent, and are the rates those of the messages?"));
    Ok(Part::of("learning", false, String::from("0/1"), details))
}

/// What attempt `seed` of part (c) did.
fn attempt(seed: u64, maze: &Maze, r: &crate::metrics::Report, limit: u64, steps: u64) -> String {
    if r.converged {
        return format!(
            "attempt {seed}: the agent converged on {} in {} episodes ({} steps), its greedy path {} moves",
            maze.name,
            r.episodes,
            r.steps,
            r.path_length.unwrap_or(0)
        );
    }
    let budget = if r.steps >= steps {
        format!("{steps} steps (by episode {})", r.episodes)
    } else {
        format!("{limit} episodes")
    };
    format!(
        "attempt {seed}: the agent did not converge on {} in {budget} (greedy path: {})",
        maze.name,
        r.path_length.map_or_else(|| String::from("does not reach the target"), |l| format!("{l} moves"))
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bootstrap_at_the_end_shows_whichever_next_move_it_takes() {
        // where the script's run ends at a cell whose values are all set, any next move's
        // value differs from 0, under each learner: the mistake cannot pass transition by luck
        for learner in [Algorithm::Q, Algorithm::Sarsa, Algorithm::ExpectedSarsa] {
            let mut q = QTable::new(9);
            let mut caught = false;
            for &(s, a, r, s2, done, a2) in &SCRIPT {
                if done && (0..4).all(|b| q.get(s2, b).abs() > 1e-3) {
                    caught = true;
                }
                let old = q.get(s, a);
                let next = if done { 0.0 } else { next_value(learner, &q, s2, a2) };
                q.set(s, a, old + ALPHA * (r + GAMMA * next - old));
            }
            assert!(caught, "{learner:?}: no run ends where every next move has a value");
        }
    }
}
