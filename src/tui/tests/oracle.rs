//! The consistency oracle: the app and its trainer driven through random key sequences on
//! built-in mazes, the screen drawn after every key at 80×24, 120×40 or 200×60 in turn, and
//! read back as a student reads it. Where two panels show one fact they must agree, at every
//! frame. The invariants (each a function below, each naming what it read):
//!
//! 1. **Standing**: a convergence line with nothing after its episode (`converged: at episode
//!    N`) never stands beside a greedy path that does not reach the target or the class
//!    `no-convergence`; a lost path is said on the greedy line too.
//! 2. **No rate while paused**: a paused header never stands beside a measured steps/s.
//! 3. **Budgets**: no episode past the run's episode budget is shown, on the screen or in the
//!    snapshot.
//! 4. **Replay**: at a replay's step 0 the robot is drawn at the start.
//! 5. **Operational totals**: the step panel's waits, detours and collisions are Progress's
//!    run-under-way waits, detours and hits.
//! 6. **Side by side** (`c`, two learners or the learned policy beside a planner, run as the
//!    runner runs the pair): no side's episode past the budget; run for run, each side's runs
//!    in the box are its own, and a side with a run more than the other waits at its end.
//!
//! Sessions: `QMAZE_ORACLE_SESSIONS` (1 000 by default), from `QMAZE_ORACLE_SEED` (1 by default,
//! so a run is repeatable; `random` hunts afresh); `QMAZE_ORACLE_STATS=1` prints, per
//! frame, which of these the screen showed (to see that sessions reach what they check).

use proptest::prelude::*;

use super::*;
use crate::live::pair::Pair;
use crate::live::trainer::Runner;
use crate::tui::mode::Mode;

/// The keys a session presses: the live screen's run, rate, stage, driver, learner, reset,
/// replay, side-by-side and answer keys (no key that opens a file, a picker or the editor).
const KEYS: &[KeyCode] = &[
    KeyCode::Char(' '),
    KeyCode::Char('.'),
    KeyCode::Char('n'),
    KeyCode::Char('N'),
    KeyCode::Char('['),
    KeyCode::Char(']'),
    KeyCode::Char('a'),
    KeyCode::Char('A'),
    KeyCode::Char('g'),
    KeyCode::Char('G'),
    KeyCode::Char('e'),
    KeyCode::Char('E'),
    KeyCode::Char('m'),
    KeyCode::Char('b'),
    KeyCode::Char('C'),
    KeyCode::Char('1'),
    KeyCode::Char('2'),
    KeyCode::Char('3'),
    KeyCode::Char('6'),
    KeyCode::Char('8'),
    KeyCode::Char('r'),
    KeyCode::Char('s'),
    KeyCode::Char('y'),
    KeyCode::Char('u'),
    KeyCode::Char('U'),
    KeyCode::Char('O'),
    KeyCode::Char('R'),
    KeyCode::Char('c'),
    KeyCode::Enter,
    KeyCode::Esc,
    KeyCode::Left,
    KeyCode::Right,
    KeyCode::Home,
    KeyCode::End,
];

/// The built-ins a session runs on: static and moving, wind, slip, hazards and exits.
const MAZES: &[&str] = &["open", "close", "moving-obstacles", "moving-target", "parked", "cliff", "windy", "aima-4x3"];

const SIZES: [(u16, u16); 3] = [(80, 24), (120, 40), (200, 60)];

/// The episode budget of every session: small, so sessions reach it.
const BUDGET: u64 = 300;

fn sessions() -> u32 {
    std::env::var("QMAZE_ORACLE_SESSIONS").ok().and_then(|v| v.parse().ok()).unwrap_or(1000)
}

/// The sessions' seed: fixed (1) unless `QMAZE_ORACLE_SEED` names another, or `random` for a
/// fresh hunt; a failure's report names it beside the minimal session.
fn seed() -> proptest::test_runner::RngSeed {
    use std::hash::BuildHasher;
    let seed = match std::env::var("QMAZE_ORACLE_SEED").as_deref() {
        Ok("random") => std::collections::hash_map::RandomState::new().hash_one(std::process::id()),
        Ok(n) => n.parse().unwrap_or(1),
        Err(_) => 1,
    };
    eprintln!("QMAZE_ORACLE_SEED={seed}");
    proptest::test_runner::RngSeed::Fixed(seed)
}

/// The first number after `key` in `line`.
fn number_after(line: &str, key: &str) -> Option<u64> {
    let rest = &line[line.find(key)? + key.len()..];
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

fn standing(screen: &str) -> Result<(), String> {
    super::standing::agrees(screen)
}

fn no_rate_while_paused(screen: &str) -> Result<(), String> {
    let header = screen.lines().next().unwrap_or_default();
    if !header.contains("paused") {
        return Ok(());
    }
    for line in screen.lines() {
        if let Some(at) = line.find(" steps/s (").or_else(|| line.find(" step/s (")) {
            let before = line[..at].trim_end().chars().last();
            if before != Some('—') {
                return Err(format!("a rate while paused: {line}"));
            }
        }
    }
    Ok(())
}

fn within_budget(screen: &str, app: &App) -> Result<(), String> {
    let shown = screen.lines().find(|l| {
        ["episode ", "episodes "]
            .iter()
            .any(|word| l.match_indices(word).any(|(at, _)| number_after(&l[at..], word).is_some_and(|n| n > BUDGET)))
    });
    if let Some(line) = shown {
        return Err(format!("past the budget of {BUDGET}: {line}"));
    }
    match app.snap.as_deref() {
        Some(s) if s.counts.episodes > BUDGET => Err(format!("{} episodes in the snapshot", s.counts.episodes)),
        _ => Ok(()),
    }
}

/// The characters of maze cell `p` on a `w` × `h` live screen.
fn cell_text(app: &App, buf: &Buffer, (w, h): (u16, u16), p: Pos) -> String {
    let inner = ratatui::widgets::Block::bordered().inner(super::super::view::areas(app, Rect::new(0, 0, w, h)).maze);
    let g = super::super::view::maze::geometry(app, app.snap.as_deref(), inner);
    if (p.x as usize) < g.origin.0 || (p.y as usize) < g.origin.1 {
        return String::new();
    }
    let r = g.rect(p.x as usize - g.origin.0, p.y as usize - g.origin.1).intersection(buf.area);
    (r.y..r.bottom())
        .flat_map(|y| (r.x..r.right()).map(move |x| (x, y)))
        .map(|xy| buf[xy].symbol().to_owned())
        .collect()
}

fn replay_starts_at_the_start(screen: &str, app: &App, buf: &Buffer, size: (u16, u16)) -> Result<(), String> {
    let header = screen.lines().next().unwrap_or_default();
    if !(header.contains("REPLAY") && header.contains("· step 0 of")) {
        return Ok(());
    }
    let at_start = cell_text(app, buf, size, app.maze.start);
    if at_start.contains('●') || at_start.is_empty() {
        Ok(())
    } else {
        Err(format!("replay at step 0, the robot not at the start ({:?}): {at_start:?}", app.maze.start))
    }
}

fn operational_totals(screen: &str) -> Result<(), String> {
    let now = screen.lines().find(|l| l.contains("now: step ") && l.contains(", hits "));
    let panel = screen.lines().find(|l| l.contains("waits ") && l.contains(" · collisions "));
    let (Some(now), Some(panel)) = (now, panel) else { return Ok(()) };
    let now = &now[now.find("now: step ").unwrap_or(0)..];
    let panel = &panel[panel.find("waits ").unwrap_or(0)..];
    let progress = (number_after(now, "waits "), number_after(now, "detours "), number_after(now, "hits "));
    let step = (number_after(panel, "waits "), number_after(panel, "detours "), number_after(panel, "collisions "));
    if progress == step {
        Ok(())
    } else {
        Err(format!("Progress {progress:?} against the step panel {step:?}:\n{now}\n{panel}"))
    }
}

fn side_by_side(screen: &str, pair: Option<&Pair>, app: &App) -> Result<(), String> {
    let Mode::Compare(c) = &app.mode else { return Ok(()) };
    let Some(s) = c.snap.as_deref() else { return Ok(()) };
    if let Some(side) = s.sides.iter().find(|s| s.counts.episodes > BUDGET) {
        return Err(format!("a side at {} episodes", side.counts.episodes));
    }
    if c.rival.is_none() || pair.is_none() {
        return Ok(());
    }
    let runs: Vec<(u64, u64)> =
        s.sides.iter().filter_map(|s| s.operation.as_ref()).map(|o| (o.reached, o.runs)).collect();
    // the box's lines: `A*: reached 2 of 2 · …`, or narrow `learned policy: 0/1 · …`
    let boxed: Vec<(u64, u64)> = screen
        .lines()
        .filter_map(|l| {
            let at = l.find(": reached ").or_else(|| l.find(": ").filter(|&i| l[i + 2..].contains('/')))?;
            let rest = l[at + 2..].trim_start_matches("reached ");
            let (reached, runs) = rest.split_once(" of ").or_else(|| rest.split_once('/'))?;
            let runs: String = runs.chars().take_while(char::is_ascii_digit).collect();
            Some((reached.parse().ok()?, runs.parse().ok()?))
        })
        .collect();
    match (runs.as_slice(), boxed.as_slice()) {
        ([a, b], [x, y]) if a == x && b == y => Ok(()),
        ([_, _], []) => Ok(()),
        _ => Err(format!("side by side: the runs {runs:?}, the box {boxed:?}\n{screen}")),
    }
}

/// What the runner does with the effects of a key: the live run's commands to its worker, the
/// pair's to the pair, the pair started (learners, or the live run's copies) and stopped.
fn carry_out(app: &mut App, w: &mut Worker, pair: &mut Option<Pair>, effects: Vec<Effect>) -> Result<(), String> {
    for e in effects {
        match e {
            Effect::Live(c) => w.apply(c),
            Effect::Pair(c) => {
                if let Some(p) = pair.as_mut() {
                    p.apply(c);
                }
            }
            Effect::StopPair => *pair = None,
            Effect::StartPair(params) => {
                // no summary: it is trained on a thread of its own, and no invariant reads it
                let (_, none) = std::sync::mpsc::channel();
                *pair = Some(Pair::new(&app.maze, &params, app.run.seed, none).map_err(|e| e.to_string())?);
            }
            Effect::RunPair(job) => *pair = job.take().map(|p| *p),
            _ => {}
        }
    }
    Ok(())
}

/// What the runner hands the app: the live worker's events and snapshot, the pair's, and what
/// they ask for.
fn hand_over(app: &mut App, w: &mut Worker, pair: &mut Option<Pair>) -> Result<(), String> {
    loop {
        sync(app, w);
        if let Some(p) = pair.as_mut() {
            for e in p.take_events() {
                app.event(e);
            }
            app.receive_pair(Box::new(p.snapshot()));
        }
        let effects = app.take_effects();
        if effects.is_empty() {
            return Ok(());
        }
        carry_out(app, w, pair, effects)?;
    }
}

/// One session: `maze`, `seed`, the keys; after each, time passes (a few steps or a small batch
/// while running) and the screen is drawn and read.
fn session(maze: &str, seed: u64, keys: &[usize]) -> Result<(), String> {
    let maze = presets::named(maze);
    let params = Params { max_episodes: BUDGET, ..Params::default() };
    let mut w = Worker::new(maze.clone(), params, seed).map_err(|e| e.to_string())?;
    let mut app = App::new(maze, params, seed, COLOR);
    let mut pair: Option<Pair> = None;
    sync(&mut app, &mut w);
    for (i, &k) in keys.iter().enumerate() {
        let size = SIZES[i % SIZES.len()];
        let event = Event::Key(KeyEvent::new(KEYS[k], KeyModifiers::NONE));
        let effects = handle_event(&mut app, &event, Size::new(size.0, size.1));
        carry_out(&mut app, &mut w, &mut pair, effects)?;
        hand_over(&mut app, &mut w, &mut pair)?;
        // time passes: while running, what the trainer's threads would do in a moment
        if !w.paused {
            let stepping = app.snap.as_deref().is_some_and(|s| s.operation.is_some() || s.replay.is_some());
            if stepping || crate::live::trainer::SPEEDS[w.speed].is_some() {
                deliver(&mut w, vec![TrainerCmd::Step; 3]);
            } else {
                w.run_batch(60);
            }
        }
        if let Some(p) = pair.as_mut().filter(|p| !p.paused()) {
            let turbo = app.run.speed == crate::live::trainer::SPEEDS.len() - 1;
            if p.operating() {
                (0..if turbo { 100 } else { 3 }).for_each(|_| p.tick());
            } else if turbo {
                p.lockstep(20, |side| {
                    let _ = side.run_batch(1);
                });
            } else {
                p.lockstep(3, Worker::step);
            }
        }
        hand_over(&mut app, &mut w, &mut pair)?;
        let t = screen(&app, size.0, size.1);
        let buf = t.backend().buffer();
        let shown = text(buf);
        let keys: Vec<KeyCode> = keys[..=i].iter().map(|&k| KEYS[k]).collect();
        let context = |e: String| format!("{e}\n(after {keys:?} at {}×{})", size.0, size.1);
        standing(&shown).map_err(context)?;
        no_rate_while_paused(&shown).map_err(context)?;
        within_budget(&shown, &app).map_err(context)?;
        replay_starts_at_the_start(&shown, &app, buf, size).map_err(context)?;
        operational_totals(&shown).map_err(context)?;
        side_by_side(&shown, pair.as_ref(), &app).map_err(context)?;
        if std::env::var("QMAZE_ORACLE_STATS").is_ok() {
            let has = |w: &str| u8::from(shown.contains(w));
            eprintln!(
                "STATS conv={} lost={} replay0={} ops={} paused={} budget={} pair={} rivals={}",
                has("converged: at episode") + has("stable: at episode"),
                has("lost at") + has("longer since") + has("shorter since"),
                u8::from(shown.contains("REPLAY") && shown.contains("· step 0 of")),
                u8::from(shown.contains("now: step ") && shown.contains(" · collisions ")),
                u8::from(shown.lines().next().unwrap_or_default().contains("paused")),
                has("episode budget is spent"),
                u8::from(matches!(app.mode, Mode::Compare(_))),
                u8::from(app.rival().is_some() && shown.contains(": reached ")),
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: sessions(), rng_seed: seed(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn every_frame_of_a_random_session_says_one_truth(
        maze in 0..MAZES.len(),
        seed in 1..50u64,
        start in 0..3_u8,
        presses in prop::collection::vec((0..KEYS.len(), prop_oneof![4 => Just(1_usize), 1 => 2..20_usize]), 3..16),
    ) {
        // two sessions in three start running in turbo, so they reach convergence and the
        // budget, and one of those goes on side by side in the operational stage; a key is
        // sometimes pressed many times running (γ down to where the path is lost)
        let key = |c: char| KEYS.iter().position(|&k| k == KeyCode::Char(c)).unwrap_or(0);
        let mut keys: Vec<usize> = match start {
            0 => Vec::new(),
            1 => [vec![key(']'); 7], vec![key(' ')]].concat(),
            _ => [vec![key(']'); 7], vec![key(' '); 1], vec![key('m'), key('c'), key(' ')]].concat(),
        };
        keys.extend(presses.into_iter().flat_map(|(k, n)| std::iter::repeat_n(k, n)));
        session(MAZES[maze], seed, &keys).map_err(TestCaseError::fail)?;
    }
}
