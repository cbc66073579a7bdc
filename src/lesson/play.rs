//! A lesson played headless, its claims checked: what each note says the screen shows at its
//! episode (`expect = { greedy_path_length = 30 }`), against the same run the screen plays
//! (the same seed, the cues' rates applied at the same episode boundaries).

use serde::{Deserialize, Serialize};

use super::{Cue, Lesson};
use crate::learn::ParamError;
use crate::maze::Maze;
use crate::train::Trainer;

/// What a note says the screen shows at its episode. Every field is optional; each one given
/// is a claim checked.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expect {
    /// The greedy path's moves (it reaches the target).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub greedy_path_length: Option<usize>,
    /// Whether the greedy path reaches the target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reaches: Option<bool>,
    /// The greedy path is not one of this many moves (it reaches the target some other way, or
    /// not at all): "it does not take the 11-move path along the hazard".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub greedy_path_length_not: Option<usize>,
    /// The path's class as the Progress panel names it (`smooth`, `less-smooth`,
    /// `without-smoothing`, `winding`, `shortest`, `no-convergence`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub class: Option<String>,
    /// Whether the run has converged (by this episode).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub converged: Option<bool>,
    /// The episode it converged in, exactly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub converged_at: Option<u64>,
    /// At most this many episodes to converge.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub converged_within: Option<u64>,
    /// The share of cells whose greedy move is optimal against `Q*`, at least (0 to 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimal_moves_at_least: Option<f64>,
    /// The largest |Q − Q*|, at most.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_error_at_most: Option<f64>,
    /// `m` now: the first operational run reaches the target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operation_reached: Option<bool>,
    /// `m` now: the first operational run waits at least this often for a moving obstacle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operation_waits_at_least: Option<u64>,
    /// `m` now: the first operational run detours at least this often.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operation_detours_at_least: Option<u64>,
    /// `m` now: the first operational run takes this many ticks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operation_steps: Option<u64>,
    /// Who drives the operational run the claims are of (`b` on the screen; default: the
    /// learned table).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operation_driver: Option<crate::operate::Driver>,
    /// These claims name this seed's own numbers (an episode, a length that another seed's run
    /// differs in): `check --seeds` checks them on the lesson's seed only, and the note says
    /// "in this run".
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub seed_only: bool,
}

impl Expect {
    /// The claim's values checked, each against what it can be: the key of the first that is
    /// not, with why. A class that is none of Progress's, a share outside [0, 1], an error
    /// below 0, or a convergence past the run's `budget` of episodes could never hold.
    ///
    /// # Errors
    /// The key and the reason.
    pub fn check(&self, budget: u64) -> Result<(), (&'static str, String)> {
        if let Some(c) = &self.class {
            c.parse::<crate::metrics::Smoothness>().map_err(|e| ("class", e.to_string()))?;
        }
        if let Some(v) = self.optimal_moves_at_least.filter(|v| !(0.0..=1.0).contains(v)) {
            return Err(("optimal_moves_at_least", format!("a share is in [0, 1], got {}", crate::shown::number(v))));
        }
        if let Some(v) = self.max_error_at_most.filter(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(("max_error_at_most", format!("an error is a number ≥ 0, got {}", crate::shown::number(v))));
        }
        for (key, v) in [("converged_at", self.converged_at), ("converged_within", self.converged_within)] {
            if let Some(v) = v.filter(|&v| v == 0 || v > budget) {
                return Err((key, format!("episode {v} is not one of the run's 1 to {budget}: it could never hold")));
            }
        }
        if self.greedy_path_length == Some(0) {
            return Err(("greedy_path_length", String::from("a path to the target takes at least 1 move, got 0")));
        }
        Ok(())
    }

    /// Whether a claim is of the operational stage (`m`).
    #[must_use]
    pub const fn operates(&self) -> bool {
        self.operation_reached.is_some()
            || self.operation_waits_at_least.is_some()
            || self.operation_detours_at_least.is_some()
            || self.operation_steps.is_some()
    }
}

/// One claim and what the run showed.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked {
    /// The episode of the note.
    pub episode: u64,
    /// 0, or 1 for the right side of a comparison.
    pub side: usize,
    /// The claim, as `greedy_path_length = 30`.
    pub claim: String,
    /// What was there, as `greedy_path_length = 30`.
    pub seen: String,
    /// Whether they agree.
    pub holds: bool,
    /// The claim is of the lesson's own seed only (`seed_only`).
    pub seed_only: bool,
}

/// What the screen shows of a run at a moment, as far as the claims go.
#[derive(Debug, Clone, Default)]
pub struct Seen {
    /// The greedy path's moves, if it reaches the target.
    pub path: Option<usize>,
    /// Its class's name.
    pub class: String,
    /// The episode the run converged in.
    pub converged_at: Option<u64>,
    /// The table against `Q*`.
    pub against: Option<crate::solve::Against>,
    /// The first operational run from the table (what `m` shows).
    pub operation: Option<crate::operate::Run>,
}

fn seen(t: &Trainer, operate_in: Option<&Maze>, wanted: &Expect) -> Seen {
    let greedy = t.greedy_path();
    let against = (wanted.optimal_moves_at_least.is_some() || wanted.max_error_at_most.is_some())
        .then(|| crate::solve::exact(t.world(), t.params().gamma).ok())
        .flatten()
        .map(|s| s.against(t.world(), t.q()));
    let driver = wanted.operation_driver.unwrap_or_default();
    let operation = wanted.operates().then(|| operation(t, operate_in, driver)).flatten();
    Seen {
        path: greedy.as_ref().map(|p| p.len() - 1),
        class: t.smoothness_of(greedy.as_deref()).name().to_owned(),
        converged_at: t.convergence().at.map(|c| c.episodes),
        against,
        operation,
    }
}

/// The first run of the operational stage from `t`'s table, as `m` starts it on the screen,
/// `driver` driving (a planner given the map learned on).
fn operation(t: &Trainer, operate_in: Option<&Maze>, driver: crate::operate::Driver) -> Option<crate::operate::Run> {
    use rand::SeedableRng;
    let world = crate::world::World::operational(operate_in.unwrap_or(t.world().maze())).ok()?;
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(t.seed());
    let mut q = t.q().clone();
    let opts = crate::operate::Options { driver, ..crate::operate::Options::default() };
    Some(crate::operate::run_given(&world, t.world().maze(), &mut q, &opts, &mut rng))
}

/// Each claim of `e` against `s`: the claim, what was seen, and whether they agree.
#[must_use]
pub fn judge(e: &Expect, s: &Seen) -> Vec<(String, String, bool)> {
    let mut out = Vec::new();
    judge_path(e, s, &mut out);
    judge_convergence(e, s, &mut out);
    judge_against_optimal(e, s, &mut out);
    judge_operation(e, s, &mut out);
    out
}

/// A claim, what was seen, and whether it holds.
type Judged = Vec<(String, String, bool)>;

/// The greedy path's claims: its length (or not that length), whether it reaches, its class.
fn judge_path(e: &Expect, s: &Seen, out: &mut Judged) {
    let opt = |v: Option<usize>| v.map_or_else(|| "none (it does not reach the target)".to_owned(), |v| v.to_string());
    if let Some(n) = e.greedy_path_length {
        out.push((
            format!("greedy_path_length = {n}"),
            format!("greedy_path_length = {}", opt(s.path)),
            s.path == Some(n),
        ));
    }
    if let Some(n) = e.greedy_path_length_not {
        out.push((
            format!("greedy_path_length_not = {n}"),
            format!("greedy_path_length = {}", opt(s.path)),
            s.path != Some(n),
        ));
    }
    if let Some(r) = e.reaches {
        out.push((format!("reaches = {r}"), format!("reaches = {}", s.path.is_some()), s.path.is_some() == r));
    }
    if let Some(c) = &e.class {
        out.push((format!("class = {c:?}"), format!("class = {:?}", s.class), &s.class == c));
    }
}

/// The stopping rule's claims: converged or not, at or within an episode.
fn judge_convergence(e: &Expect, s: &Seen, out: &mut Judged) {
    if let Some(c) = e.converged {
        let now = s.converged_at.is_some();
        out.push((format!("converged = {c}"), format!("converged = {now}"), now == c));
    }
    if let Some(k) = e.converged_at {
        let at = s.converged_at.map_or_else(|| "never".to_owned(), |a| format!("episode {a}"));
        out.push((format!("converged_at = {k}"), format!("converged at {at}"), s.converged_at == Some(k)));
    }
    if let Some(k) = e.converged_within {
        let at = s.converged_at.map_or_else(|| "never".to_owned(), |a| format!("episode {a}"));
        out.push((
            format!("converged_within = {k}"),
            format!("converged at {at}"),
            s.converged_at.is_some_and(|a| a <= k),
        ));
    }
}

/// The claims against `Q*`: the share of optimal moves, the largest error.
fn judge_against_optimal(e: &Expect, s: &Seen, out: &mut Judged) {
    if let Some(share) = e.optimal_moves_at_least {
        let got = s.against.map(|a| a.optimal_moves);
        let shown = got.map_or_else(|| "no Q* here".to_owned(), |g| format!("{g:.3}"));
        out.push((
            format!("optimal_moves_at_least = {share}"),
            format!("optimal moves {shown}"),
            got.is_some_and(|g| g >= share),
        ));
    }
    if let Some(most) = e.max_error_at_most {
        let got = s.against.map(|a| a.max_error);
        let shown = got.map_or_else(|| "no Q* here".to_owned(), |g| format!("{g:.3e}"));
        out.push((
            format!("max_error_at_most = {most}"),
            format!("max |Q − Q*| {shown}"),
            got.is_some_and(|g| g <= most),
        ));
    }
}

/// The operational stage's claims: reached, waits.
fn judge_operation(e: &Expect, s: &Seen, out: &mut Judged) {
    if let Some(r) = e.operation_reached {
        let got = s.operation.as_ref().map(|o| o.reached);
        out.push((format!("operation_reached = {r}"), format!("operation_reached = {got:?}"), got == Some(r)));
    }
    if let Some(w) = e.operation_waits_at_least {
        let got = s.operation.as_ref().map(|o| o.waits);
        out.push((format!("operation_waits_at_least = {w}"), format!("waits {got:?}"), got.is_some_and(|g| g >= w)));
    }
    if let Some(d) = e.operation_detours_at_least {
        let got = s.operation.as_ref().map(|o| o.detours);
        out.push((
            format!("operation_detours_at_least = {d}"),
            format!("detours {got:?}"),
            got.is_some_and(|g| g >= d),
        ));
    }
    if let Some(n) = e.operation_steps {
        let got = s.operation.as_ref().map(|o| o.steps);
        out.push((format!("operation_steps = {n}"), format!("steps {got:?}"), got == Some(n)));
    }
}

/// Applies cue `c`'s rates to `t`, as the screen does at its episode.
fn apply(t: &mut Trainer, c: &Cue) {
    if c.alpha.is_some() || c.gamma.is_some() || c.epsilon.is_some() {
        let p = *t.params();
        t.set_rates(c.alpha.unwrap_or(p.alpha), c.gamma.unwrap_or(p.gamma), c.epsilon.unwrap_or(p.epsilon.start));
    }
}

/// Plays `lesson` on `maze` headless and checks every claim of its notes at its episode.
///
/// # Errors
/// The lesson's parameters or maze cannot be trained on.
pub fn check(lesson: &Lesson, maze: &Maze, operate_in: Option<&Maze>) -> Result<Vec<Checked>, ParamError> {
    check_on(lesson, maze, operate_in, lesson.seed)
}

/// [`check`] with another seed, as a teacher pressing `s` would see the lesson: the claims
/// marked `seed_only` are left out on any seed but the lesson's own.
///
/// # Errors
/// As [`check`].
pub fn check_on(
    lesson: &Lesson,
    maze: &Maze,
    operate_in: Option<&Maze>,
    seed: u64,
) -> Result<Vec<Checked>, ParamError> {
    let sides = if lesson.compare.is_some() { 2 } else { 1 };
    let mut runs = (0..sides)
        .map(|side| {
            let p = lesson.start_params(side)?;
            Trainer::new(maze, p, seed).map_err(|e| ParamError(e.to_string()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut out = Vec::new();
    for c in &lesson.timeline {
        for (side, t) in runs.iter_mut().enumerate() {
            while t.counters().episodes < c.episode {
                t.run_episode();
            }
            apply(t, c);
            let wanted = if side == 0 { c.expect.as_ref() } else { c.expect_right.as_ref() };
            if let Some(e) = wanted.filter(|e| !e.seed_only || seed == lesson.seed) {
                let s = seen(t, operate_in, e);
                for (claim, shown, holds) in judge(e, &s) {
                    out.push(Checked { episode: c.episode, side, claim, seen: shown, holds, seed_only: e.seed_only });
                }
            }
        }
    }
    Ok(out)
}
