//! The live screen's panels: the parameters (with the ε in use and the cell under the
//! cursor) and the progress (episode, counters, the measured rate beside the chosen one,
//! convergence, the greedy path against the shortest), and the number formats they share.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget};

use super::title;
use crate::learn::Algorithm;
use crate::learn::qtable::best_of;
use crate::live::count;
use crate::live::trainer::{Snapshot, Stage};
use crate::tui::app::App;
use crate::tui::keymap::{Action, KeyMode};

pub use crate::live::grouped;

/// A rung of the speed ladder as said: `1 step/s`, `10 000 steps/s`, `turbo`.
#[must_use]
pub fn rate_label(per_sec: Option<u32>) -> String {
    match per_sec {
        None => String::from("turbo"),
        Some(1) => String::from("1 step/s"),
        Some(n) => format!("{} steps/s", grouped(u64::from(n))),
    }
}

/// The rate measured, beside the one chosen: its forms, longest first.
fn measured_rate(app: &App, measured: Option<f64>) -> Vec<String> {
    // none while paused or just reset: a figure is of the last second of running
    let m = measured.map(|m| m.round() as u64);
    let unit = if m == Some(1) { "step/s" } else { "steps/s" };
    let (m, chosen) = (m.map_or_else(|| "—".to_owned(), grouped), rate_label(app.speed_per_sec()));
    vec![format!("{m} {unit} (chosen: {chosen})"), format!("{m} {unit} (of {chosen})"), format!("{m} {unit}")]
}

/// The episode under way, or the one just finished (until the next step starts another).
fn episode_forms(s: &Snapshot) -> Vec<String> {
    match s.curves.last_episode {
        Some(last) if !s.counts.mid_episode && last.episode == s.counts.episodes => {
            let (e, steps) = (grouped(last.episode), count(last.steps, "step"));
            match (last.reached, last.cut_off) {
                (true, _) => vec![format!("episode {e} finished: {steps}"), format!("episode {e}: {steps}")],
                (false, true) => {
                    vec![format!("episode {e} finished: {steps} (cut off)"), format!("episode {e}: {steps}, cut off")]
                }
                (false, false) => vec![
                    format!("episode {e} finished: {steps} (out at an exit or a hazard)"),
                    format!("episode {e}: {steps}, out at an exit or a hazard"),
                    format!("episode {e}: {steps}, out (exit or hazard)"),
                    format!("episode {e}: {steps}, out"),
                ],
            }
        }
        _ => {
            // between episodes (a replay at its step 0, a reset) the next one has made no step
            let steps = if s.counts.mid_episode { s.counts.episode_steps } else { 0 };
            let (e, step) = (grouped(s.counts.episodes + 1), grouped(steps));
            vec![format!("episode {e}   step {step} in this episode"), format!("episode {e}, step {step}")]
        }
    }
}

/// The ε in use now: the current episode's (it decays from its start), 0 while operating; in
/// a long and a short form.
fn epsilon_forms(app: &App) -> Vec<String> {
    let p = &app.run.params;
    if app.run.stage == Stage::Operational {
        return vec![String::from("ε 0 (operating: greedy)"), String::from("ε 0")];
    }
    let episode = app.snap.as_ref().map_or(0, |s| s.counts.episodes);
    let now = p.epsilon.at(episode);
    let (start, decay) = (p.epsilon.start, p.epsilon.decay);
    if decay < 1.0 {
        vec![
            format!("ε {now:.2} now (from {start:.2}, × {decay} an episode)"),
            format!("ε {now:.2} now (from {start:.2}, × {decay})"),
            format!("ε {now:.2}"),
        ]
    } else {
        vec![format!("ε {now:.2}")]
    }
}

/// Improved's γ′ where it overrides γ (`γ′ = max(γ, 1 − α)` above γ), else nothing.
fn gamma_used(p: &crate::learn::Params) -> String {
    let overrides = p.algorithm == Algorithm::Improved && p.improved.adaptive && p.gamma < 1.0 - p.alpha;
    if overrides { format!(" → γ′ {:.2}", 1.0 - p.alpha) } else { String::new() }
}

pub(super) fn parameters(app: &App, area: Rect, buf: &mut Buffer) {
    let lines: Vec<Line> =
        parameter_lines(app, usize::from(area.width.saturating_sub(2))).into_iter().map(Line::from).collect();
    Paragraph::new(super::ascii::text(app.looks.ascii, lines)).block(title("Parameters")).render(area, buf);
}

/// The first of `forms` (longest first) that fits `width` columns as drawn (spelled out with
/// `--ascii`); past the last, it cut at a word's end with `…`: a label is shortened by a rule,
/// never cut inside a word.
#[must_use]
pub fn fitted(forms: &[String], width: usize, ascii: bool) -> String {
    let drawn = |t: &str| super::ascii::spell_if(ascii, t).chars().count();
    if let Some(f) = forms.iter().find(|f| drawn(f) <= width) {
        return f.clone();
    }
    let last = forms.last().map_or("", String::as_str);
    let mut out = String::new();
    for word in last.split(' ') {
        let next = if out.is_empty() { word.to_owned() } else { format!("{out} {word}") };
        if drawn(&next) + 1 > width {
            break;
        }
        out = next;
    }
    format!("{out}…")
}

/// A box's title in `width` columns (its border's corners and the blanks round it left out): the
/// first of `forms` that fits, else the last without its parentheses (`Steps per episode (left
/// yellow, right cyan)` → `Steps per episode`), else that cut after a whole word ([`fitted`]).
#[must_use]
pub fn title_fitted(forms: &[String], width: usize, ascii: bool) -> String {
    let title = forms.last().map_or("", String::as_str);
    let mut bare = String::new();
    let mut depth = 0_usize;
    for c in title.chars() {
        match c {
            '(' => depth += 1,
            ')' => depth = depth.saturating_sub(1),
            _ if depth == 0 => bare.push(c),
            _ => {}
        }
    }
    let bare = bare.split_whitespace().collect::<Vec<_>>().join(" ");
    let forms: Vec<String> = forms.iter().cloned().chain([bare]).collect();
    fitted(&forms, width.saturating_sub(4), ascii)
}

/// The Parameters panel's lines, each fitted to `width` ([`fitted`]).
#[must_use]
pub fn parameter_lines(app: &App, width: usize) -> Vec<String> {
    let forms =
        [algorithm_forms(&app.run.params), rates_forms(app), run_forms(app), cursor_forms(app), vec![visits_line(app)]];
    forms.iter().map(|forms| fitted(forms, width, app.looks.ascii)).collect()
}

/// The learner, with improved's parts or the traces' λ.
fn algorithm_forms(p: &crate::learn::Params) -> Vec<String> {
    match p.algorithm {
        Algorithm::Improved => {
            let i = &p.improved;
            let order = if i.planning > 0 && i.planning_order == crate::learn::PlanningOrder::Priority {
                " by priority"
            } else {
                ""
            };
            let rates = if i.adaptive { "adaptive" } else { "fixed" };
            let shaping = i.shaping.name();
            vec![
                format!("algorithm improved (shaping {shaping}, memory {}{order}, rates {rates})", i.planning),
                format!("improved (shaping {shaping}, memory {}{order}, rates {rates})", i.planning),
                format!("improved: {shaping}, memory {}{order}, {rates}", i.planning),
                format!("improved: {shaping}, mem. {}, {rates}", i.planning),
            ]
        }
        Algorithm::DynaQ => vec![
            format!("algorithm dyna-q (planning {} a step, random order)", p.improved.planning),
            format!("dyna-q (planning {} a step)", p.improved.planning),
            format!("dyna-q, planning {}", p.improved.planning),
        ],
        a if a.traces() => vec![
            format!("algorithm {a} (λ {:.2}, γλ {:.2})", p.lambda, p.gamma * p.lambda),
            format!("{a} (λ {:.2}, γλ {:.2})", p.lambda, p.gamma * p.lambda),
            format!("{a} (λ {:.2})", p.lambda),
        ],
        Algorithm::Agent => {
            let spec = p.agent.and_then(crate::agent::spec);
            let cmd = spec.as_ref().map_or("(none)", |s| s.command.as_str());
            let own = spec.as_ref().map_or(Algorithm::Q, |s| s.check).short();
            vec![format!("agent `{cmd}`, checked against {own}"), format!("agent `{cmd}`"), format!("agent {cmd}")]
        }
        a => vec![format!("algorithm {a}"), a.to_string()],
    }
}

/// The rates in use (γ′ where it overrides γ, ε now), and the slip.
fn rates_forms(app: &App) -> Vec<String> {
    let p = &app.run.params;
    // noisy moves beside the rates: the line under them is full with the states
    let slip = if app.maze.slip > 0.0 { format!("   slip {:.1}", app.maze.slip) } else { String::new() };
    let epsilon = epsilon_forms(app);
    let (a, g, used) = (p.alpha, p.gamma, gamma_used(p));
    let mut rates: Vec<String> = epsilon
        .iter()
        .flat_map(|e| [format!("α {a:.2}   γ {g:.2}{used}   {e}{slip}"), format!("α {a:.2} γ {g:.2}{used} {e}{slip}")])
        .collect();
    if !slip.is_empty() {
        rates.push(format!("α {a:.2} γ {g:.2}{used} {} {}", epsilon[epsilon.len() - 1], slip.trim_start()));
    }
    rates
}

/// The seed, the step's reward and its reading, the states (a moving target's slice shown).
fn run_forms(app: &App) -> Vec<String> {
    // the living reward (CS188's name for the step's), and the reading it belongs to
    let step = format!("{}", app.maze.rewards.step).replace('-', "−");
    let reading = crate::maze::reading::Reading::of(&app.maze.rewards).map_or("custom rewards", |r| r.name());
    let seed = app.run.seed;
    match app.snap.as_ref() {
        Some(s) if s.states > app.maze.cells() => {
            let (n, t) = (grouped(s.states as u64), s.scene.target);
            vec![
                format!(
                    "seed {seed}  step {step} ({reading})  states {n} (robot × target); shown: target at ({}, {})",
                    t.x, t.y
                ),
                format!("seed {seed}  step {step}  states {n} (robot × target), target at ({}, {})", t.x, t.y),
                format!("seed {seed}  {n} states (robot × target), target ({}, {})", t.x, t.y),
                format!("seed {seed}  step {step}  {n} states, target ({}, {})", t.x, t.y),
                format!("seed {seed}  {n} states, target ({}, {})", t.x, t.y),
            ]
        }
        Some(s) => vec![
            format!("seed {seed}  step {step} ({reading})  states {}", grouped(s.states as u64)),
            format!("seed {seed}  step {step}  states {}", grouped(s.states as u64)),
        ],
        None => vec![format!("seed {seed}  step {step} ({reading})"), format!("seed {seed}  step {step}")],
    }
}

/// The cursor's cell and its four values, in the step panel's number format (two decimals, a
/// real minus sign), with the best move: its forms, longest first (fewer decimals where two do
/// not fit).
fn cursor_forms(app: &App) -> Vec<String> {
    let c = app.view.cursor;
    match app.snap.as_ref() {
        _ if app.maze.is_wall(c) => vec![format!("({},{}) wall", c.x, c.y)],
        Some(s) => {
            let row = &s.values[app.maze.index(c)];
            let arrows = ["↑", "↓", "←", "→"];
            let values = |decimals: usize| {
                let num = |v: f64| crate::live::step::fixed(v, decimals);
                format!("({},{}) ↑{} ↓{} ←{} →{}", c.x, c.y, num(row[0]), num(row[1]), num(row[2]), num(row[3]))
            };
            let best = arrows[best_of(row)];
            vec![format!("{} best {best}", values(2)), values(2), values(1), values(0)]
        }
        None => vec![format!("cell ({}, {})", c.x, c.y)],
    }
}

fn visits_line(app: &App) -> String {
    match app.snap.as_ref().and_then(|s| s.visits.get(app.maze.index(app.view.cursor))) {
        Some(v) if !app.maze.is_wall(app.view.cursor) => format!("visits ↑{} ↓{} ←{} →{}", v[0], v[1], v[2], v[3]),
        None if app.snap.as_ref().is_some_and(|s| s.replay.is_some()) => String::from("visits: counted live only"),
        _ => String::new(),
    }
}

/// A finished run of the operational stage, in a line: its forms, longest first, named as
/// everywhere else (`learned policy`, `A*`, `D* Lite`, `potential field`).
fn last_run_forms(l: &crate::operate::Run) -> Vec<String> {
    let (reached, steps) = (if l.reached { "reached in" } else { "did not reach in" }, l.steps);
    let extra = l.extra_steps.map_or_else(String::new, |e| format!(", +{e}"));
    let extra_short = l.extra_steps.map_or_else(String::new, |e| format!(" (+{e})"));
    let (w, d, c) = (l.waits, l.detours, l.collisions);
    let who = l.driver.title();
    let replans = if l.driver.plans() { format!(" replans {}", l.replans) } else { String::new() };
    vec![
        format!("last {who}: {reached} {}{extra}, waits {w} detours {d} hits {c}{replans}", count(steps, "step")),
        format!("last {who}: {reached} {steps}{extra}, waits {w} detours {d} hits {c}"),
        format!("{who}: {reached} {steps}{extra_short}, waits {w} detours {d} hits {c}"),
        format!("{who}: {reached} {steps}{extra_short}"),
    ]
}

/// Every driver's last run in one form: the longest that fits `width` for all of them.
fn last_runs_lines(runs: &[&crate::operate::Run], width: usize, ascii: bool) -> Vec<String> {
    let forms: Vec<Vec<String>> = runs.iter().map(|l| last_run_forms(l)).collect();
    let fits = |k: usize| forms.iter().all(|f| super::ascii::spell_if(ascii, &f[k]).chars().count() <= width);
    let k = (0..4).find(|&k| fits(k)).unwrap_or(3);
    forms.iter().map(|f| fitted(&f[k..], width, ascii)).collect()
}

/// Progress's lines in the operational stage, each fitted to `width` ([`fitted`]): the runs,
/// the pace, the run under way, the last run of each driver, and who drives.
#[must_use]
pub fn operation_lines(app: &App, s: &Snapshot, width: usize) -> Vec<String> {
    let Some(o) = s.operation.as_ref() else { return Vec::new() };
    let now = &o.current;
    let (w, d, c) = (now.waits, now.detours, now.collisions);
    let (run, state) = if o.finished { (o.runs, " ended") } else { (o.runs + 1, "") };
    let mut forms = vec![
        vec![
            format!("run {}{state}   reached in {} of {}", grouped(run), grouped(o.reached), count(o.runs, "run")),
            format!("run {}{state}, reached {} of {}", grouped(run), grouped(o.reached), grouped(o.runs)),
        ],
        measured_rate(app, s.counts.steps_per_sec),
        vec![
            format!("now: step {}, waits {w}, detours {d}, hits {c}", now.steps),
            format!("now: step {}, waits {w} detours {d} hits {c}", now.steps),
            format!("now: step {}", now.steps),
        ],
    ];
    let runs: Vec<&crate::operate::Run> = o.last.iter().chain(&o.others).collect();
    let last_runs = last_runs_lines(&runs, width, app.looks.ascii);
    let key = app.keymap.of(KeyMode::Live).main_keys(Action::CycleDriver);
    let name = |d: crate::operate::Driver| match d {
        crate::operate::Driver::Learned => "the learned table",
        crate::operate::Driver::Potential => "the potential field",
        crate::operate::Driver::Astar => "the A* planner",
        crate::operate::Driver::DstarLite => "the D* Lite planner",
    };
    let (drives, other) = (name(o.driver), name(o.driver.next()).trim_start_matches("the "));
    let short = drives.trim_start_matches("the ");
    forms.push(vec![
        format!("{drives} drives · {key}: {other}"),
        format!("{short} drives · {key}: {other}"),
        format!("{short} drives"),
    ]);
    let mut lines: Vec<String> = forms.iter().map(|f| fitted(f, width, app.looks.ascii)).collect();
    // the last runs before who drives
    let at = lines.len() - 1;
    lines.splice(at..at, last_runs);
    lines
}

/// The shortest path's line with the greedy path's class: `shortest 30 moves, 3 turns ·
/// without-smoothing`; the class `shortest` (turns not classed: a moving target's catch, a
/// windy map) is named as a class, not read as the word again (`shortest 15 moves · shortest`).
fn shortest_forms(best: &str, short: &str, class: &str) -> Vec<String> {
    let shown = if class == crate::metrics::Smoothness::Shortest.name() {
        format!("class {class} (turns not classed)")
    } else {
        class.to_owned()
    };
    vec![
        format!("shortest {best} · {shown}"),
        format!("shortest {best} · {class}"),
        // the class kept before the word "moves" (80 x 24: `shortest 30, 3 turns · without-smoothing`)
        format!("shortest {short} · {class}"),
        format!("shortest {best}"),
    ]
}

/// Progress's lines in the learning stage, each fitted to `width` ([`fitted`]): the episode,
/// the counters, the pace, the stopping word, the greedy path, the shortest and, with `Q*`
/// known, the table against it.
#[must_use]
pub fn progress_lines(app: &App, s: &Snapshot, width: usize) -> Vec<String> {
    // the three lines of where the run stands, derived together (a moving target's catch can
    // settle longer than the shortest: stable, not converged)
    let standing = crate::live::standing::Standing::of(s);
    let best = s.baseline.map_or_else(String::new, |b| {
        if b.fewest_turns == usize::MAX {
            count(b.shortest as u64, "move")
        } else {
            format!("{}, {}", count(b.shortest as u64, "move"), count(b.fewest_turns as u64, "turn"))
        }
    });
    let short = s.baseline.map_or_else(String::new, |b| {
        if b.fewest_turns == usize::MAX {
            grouped(b.shortest as u64)
        } else {
            format!("{}, {}", grouped(b.shortest as u64), count(b.fewest_turns as u64, "turn"))
        }
    });
    let mut forms = vec![
        episode_forms(s),
        vec![format!("steps {}   backups {}", grouped(s.counts.steps), grouped(s.counts.backups))],
        measured_rate(app, s.counts.steps_per_sec),
        standing.convergence,
        standing.greedy,
        shortest_forms(&best, &short, &standing.class),
    ];
    if let Some(o) = s.optimal {
        let (share, error) = (100.0 * o.optimal_moves, crate::live::step::num(o.max_error));
        forms.push(vec![
            format!("against Q*: {share:.0} % of moves optimal, max |Q − Q*| {error}"),
            format!("against Q*: {share:.0} % optimal, max |Q − Q*| {error}"),
            format!("Q*: {share:.0} % optimal, max error {error}"),
        ]);
    }
    forms.iter().map(|f| fitted(f, width, app.looks.ascii)).collect()
}

pub(super) fn progress(app: &App, area: Rect, buf: &mut Buffer) {
    let lines = match app.snap.as_ref() {
        None => vec![Line::from("starting…")],
        Some(s) if s.operation.is_some() => {
            operation_lines(app, s, usize::from(area.width.saturating_sub(2))).into_iter().map(Line::from).collect()
        }
        Some(s) => {
            progress_lines(app, s, usize::from(area.width.saturating_sub(2))).into_iter().map(Line::from).collect()
        }
    };
    Paragraph::new(super::ascii::text(app.looks.ascii, lines)).block(title("Progress")).render(area, buf);
}
