//! The operational stage's step panel, as text: what the robot sensed and did in the last tick,
//! what the world did, and the run's counters.

use crate::live::step::{arrow, num};
use crate::live::trainer::snapshot::Operation;
use crate::maze::Rewards;
use crate::operate::{Decision, Driver, Tick};

/// What the robot sensed and chose.
#[must_use]
pub fn decision_line(d: &Decision) -> String {
    match *d {
        Decision::Greedy { m, q } => format!("greedy move {} (Q {})", arrow(m), num(q)),
        Decision::Wait { m, cell, patience: 0, .. } => {
            format!("potential field: the nearer cell {cell} ({}) is held: waiting for it to pass", arrow(m))
        }
        Decision::Wait { m, cell, waited, patience } => {
            format!("sensed obstacle at {cell} on the greedy move {}: waiting {waited} of {patience}", arrow(m))
        }
        Decision::Detour { blocked, cell, wall, took, q_blocked, q_took, moves, rejoin } => {
            let what = match (wall, cell) {
                (true, Some(c)) => format!("sensed a wall it did not learn at {c}"),
                (true, None) => String::from("sensed the grid's edge"),
                (false, Some(c)) => format!("obstacle still at {c}"),
                (false, None) => String::from("blocked"),
            };
            format!(
                "{what} on the greedy move {}: detour: next-best {} (Q {} vs {}), {moves} move{} round it to {rejoin}",
                arrow(blocked),
                arrow(took),
                num(q_took),
                num(q_blocked),
                if moves == 1 { "" } else { "s" }
            )
        }
        Decision::Detouring { m, k, moves, rejoin } => {
            format!("detour move {k} of {moves}: {}, rejoining the learned path at {rejoin}", arrow(m))
        }
        Decision::Boxed => format!("no way round what blocks it within {} moves: waiting", crate::operate::MAX_DETOUR),
        Decision::NoValues => String::from("no values learned: every move ties, so it waits (learn first)"),
        Decision::Descend { m, distance, repelled_by } => format!(
            "potential field: {} down the field: attraction {distance} to go, repulsion {:.1} ({} round it)",
            arrow(m),
            0.2 * f64::from(repelled_by),
            crate::live::count(u64::from(repelled_by), "blocked cell")
        ),
        Decision::Stuck { distance } => {
            format!("potential field stuck in a local minimum: no free neighbour nearer the target than {distance}")
        }
        Decision::Escape { m, k, of } => {
            format!("potential field escaping a local minimum: random move {} ({k} of {of})", arrow(m))
        }
        Decision::Planned { m, length, work: crate::operate::Work::Expanded(n) } => {
            format!(
                "A*: {} expanded from scratch, path {}: {}",
                crate::live::count(u64::from(n), "node"),
                crate::live::count(u64::from(length), "move"),
                arrow(m)
            )
        }
        Decision::Planned { m, length, work: crate::operate::Work::Repaired { updated, popped } } => format!(
            "D* Lite: {} updated, {} popped, path {}: {}",
            crate::live::count(u64::from(updated), "cell"),
            crate::live::count(u64::from(popped), "key"),
            crate::live::count(u64::from(length), "move"),
            arrow(m)
        ),
        Decision::NoWay { work } => {
            format!("no way to the target on what it knows ({} of planning): waiting", work.count())
        }
    }
}

/// What the world did: a collision, the catch (of a moving target: `moving`) or the target
/// reached, or the reward.
#[must_use]
pub fn outcome_line(t: &Tick, rewards: &Rewards, moving: bool) -> String {
    let o = &t.outcome;
    if o.reached {
        let what = if moving { "caught the target" } else { "reached the target" };
        return format!("{what}: reward {}", num(o.reward));
    }
    if o.collided {
        return format!("collision with a moving obstacle: {}", num(rewards.collision));
    }
    match (o.entered, o.ended) {
        (crate::maze::CellKind::Hazard, true) => {
            return format!("into a hazard, the run ends: reward {}", num(o.reward));
        }
        (crate::maze::CellKind::Hazard, false) => return format!("across a hazard: reward {}", num(o.reward)),
        (crate::maze::CellKind::Exit, _) => return format!("out at an exit, the run ends: reward {}", num(o.reward)),
        (crate::maze::CellKind::Plain, _) => {}
    }
    if o.bumped {
        return format!("bumped into a wall: reward {}", num(o.reward));
    }
    format!("reward {}", num(o.reward))
}

/// The run's counters.
#[must_use]
pub fn counters_line(o: &Operation) -> String {
    let c = &o.current;
    // ticks over a shortest path to where the robot is: each move one nearer adds none
    let why = match o.extra_added {
        Some(1) => " (+1: a tick without a move)",
        Some(2) => " (+2: a move away from the target)",
        _ => "",
    };
    let extra = match (o.target, o.extra, c.shortest) {
        (None, Some(e), Some(s)) => format!(" · extra steps {e} over the shortest {s}{why}"),
        (None, None, Some(s)) => format!(" · shortest {s}"),
        (Some(_), _, Some(s)) => format!(" · shortest catch {s}"),
        _ => String::new(),
    };
    let stuck =
        if o.driver == Driver::Potential || c.stuck > 0 { format!(" · stuck {}", c.stuck) } else { String::new() };
    let replans = if o.driver.plans() { format!(" · replans {}", c.replans) } else { String::new() };
    format!("waits {} · detours {} · collisions {}{stuck}{replans}{extra}", c.waits, c.detours, c.collisions)
}

/// The cell a decision sensed held by a moving obstacle: it waited for it, or set off round it.
#[must_use]
pub const fn sensed_obstacle(d: &Decision) -> Option<crate::maze::Pos> {
    match *d {
        Decision::Wait { cell, .. } | Decision::Detour { cell: Some(cell), wall: false, .. } => Some(cell),
        _ => None,
    }
}

/// Every line of the panel: what the robot sensed and chose first (a small screen shows at
/// least that), then the tick's move and outcome, then the counters.
#[must_use]
pub fn lines(o: &Operation, rewards: &Rewards) -> Vec<String> {
    let mut out = Vec::new();
    match (&o.tick, o.moved) {
        (Some(t), Some((from, to))) => {
            out.push(decision_line(&t.decision));
            // a finished run stays, its totals with it, until the next tick starts the next run
            let target = o.target.map_or_else(String::new, |c| format!(", the target at {c}"));
            // the picture is drawn after the tick: an obstacle sensed at its start may have gone
            let gone = o.moved_on.map_or_else(String::new, |c| format!(" · the obstacle sensed at {c} moved on"));
            out.push(format!(
                "tick {}: robot {from} → {to}{target} · {}{gone}",
                o.current.steps,
                outcome_line(t, rewards, o.target.is_some())
            ));
        }
        _ if o.runs > 0 => {
            let target = o.target.map_or_else(String::new, |c| format!(", the target at {c}"));
            out.push(format!("run {} begins: the robot at the start{target}", crate::live::grouped(o.runs + 1)));
        }
        _ => {}
    }
    out.push(counters_line(o));
    // a planner on a world whose moves are random: what it plans on
    if let Some(what) = o.random_moves.as_ref().filter(|_| o.driver.plans()) {
        out.push(format!("{what}: it plans on the most likely outcome and plans again each tick"));
    }
    // a run that ended short of the target says why
    if let Some(why) = o.current.why_not.as_ref().filter(|_| o.finished) {
        out.push(format!("not reached: {why}"));
    }
    out
}

/// Side by side, one driver's runs so far in the forms of a line, longest first: how often it
/// reached the target, its last run's ticks against the shortest, and its planning a tick
/// (`A*: reached 3 of 3 · last run 30 ticks, 0 over the shortest · 29 nodes a tick, 1.5 µs`).
#[must_use]
pub fn runs_forms(o: &Operation) -> Vec<String> {
    let who = o.driver.title();
    let run = o.last.as_ref().unwrap_or(&o.current);
    let (reached, runs) = (crate::live::grouped(o.reached), crate::live::grouped(o.runs));
    let (last, extra) = match (&o.last, run.extra_steps, run.shortest) {
        (None, ..) => (format!("run 1 at tick {}", run.steps), String::new()),
        (Some(_), Some(e), Some(s)) => {
            (format!("last run {} ticks", run.steps), format!(", {e} over the shortest {s}"))
        }
        (Some(_), ..) if !run.reached => (format!("last run {} ticks, not reached", run.steps), String::new()),
        (Some(_), ..) => (format!("last run {} ticks", run.steps), String::new()),
    };
    let ticks = run.steps.max(1) as f64;
    let (work, short_work) = match o.driver {
        crate::operate::Driver::Learned => {
            (String::from("no planning: the table decides"), String::from("no planning"))
        }
        crate::operate::Driver::Potential => {
            (String::from("no planning: the field decides"), String::from("no planning"))
        }
        d => {
            let unit = if d == crate::operate::Driver::Astar { "nodes" } else { "cells" };
            let (w, us) = (run.planning_work as f64 / ticks, run.planning_us / ticks);
            (format!("{w:.0} {unit} a tick, {us:.1} µs"), format!("{w:.0} {unit}/tick"))
        }
    };
    vec![
        format!("{who}: reached {reached} of {runs} · {last}{extra} · {work}"),
        format!("{who}: reached {reached} of {runs} · {last}{extra} · {short_work}"),
        format!("{who}: reached {reached} of {runs} · {last} · {short_work}"),
        format!("{who}: {reached}/{runs} · {last}"),
    ]
}
