//! The operational stage's drivers on screen: the planners' step panel, and side by side the
//! learned policy beside a planner on the same world and seed.

use super::*;
use crate::live::pair::Pair;
use crate::live::trainer::{Runner, Snapshot, Stage};
use crate::operate::Driver;

/// A worker that learned `maze` for `episodes` episodes with seed 1, and an app showing it.
fn learned(maze: &str, episodes: u64) -> (Worker, App) {
    let maze = presets::named(maze);
    let mut worker = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    deliver(&mut worker, vec![TrainerCmd::Episode; episodes as usize]);
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    sync(&mut app, &mut worker);
    (worker, app)
}

/// Carries out `keys` in the app and their commands in the worker; the app sees each snapshot.
fn keys(app: &mut App, worker: &mut Worker, keys: &str) {
    for k in keys.chars() {
        let effects =
            handle_event(app, &Event::Key(KeyEvent::new(KeyCode::Char(k), KeyModifiers::NONE)), Size::new(120, 40));
        deliver(worker, cmds(effects));
        sync(app, worker);
    }
}

/// The snapshot with the machine's figures (the rate, the planners' microseconds) zeroed.
fn steady(mut s: Snapshot) -> Snapshot {
    s.counts.steps_per_sec = None;
    if let Some(o) = s.operation.as_mut() {
        for run in std::iter::once(&mut o.current).chain(o.last.as_mut()) {
            run.planning_us = 0.0;
        }
    }
    s
}

/// `c` side by side in the operational stage: the live worker's copies, as the runner starts
/// them (the event the worker sends, the effect the app makes of it, the pair it carries).
fn open_side_by_side(app: &mut App, worker: &mut Worker) -> Pair {
    let effects = app.update(Action::Compare);
    deliver(worker, cmds(effects));
    tell(app, worker);
    let job = app.take_effects().into_iter().find_map(|e| match e {
        Effect::RunPair(job) => Some(job),
        _ => None,
    });
    *job.expect("the copies, for the pair's thread").take().expect("taken once")
}

/// Carries out `keys` side by side: the app's commands go to the pair, the app sees its snapshot.
fn pair_keys(app: &mut App, pair: &mut Pair, keys: &str) -> Vec<Effect> {
    let mut rest = Vec::new();
    for k in keys.chars() {
        let effects =
            handle_event(app, &Event::Key(KeyEvent::new(KeyCode::Char(k), KeyModifiers::NONE)), Size::new(120, 40));
        for e in effects {
            match e {
                Effect::Pair(c) => pair.apply(c),
                other => rest.push(other),
            }
        }
        app.receive_pair(Box::new(pair.snapshot()));
    }
    rest
}

/// Both sides' operations now.
fn both(pair: &mut Pair) -> [crate::live::trainer::snapshot::Operation; 2] {
    pair.snapshot().sides.map(|s| s.operation.expect("operating"))
}

#[test]
fn each_planners_step_panel_says_what_its_tick_did() {
    let maze = presets::named("close-dynamic");
    let mut out = String::new();
    for driver in [Driver::Astar, Driver::DstarLite, Driver::Potential] {
        let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
        deliver(&mut w, [TrainerCmd::Stage(Stage::Operational), TrainerCmd::Driver(driver)]);
        out.push_str("── ");
        out.push_str(driver.title());
        out.push_str(" ──\n");
        for _ in 0..6 {
            w.apply(TrainerCmd::Step);
            let o = w.snapshot().operation.expect("operating");
            for l in crate::live::operating::lines(&o, &maze.rewards) {
                out.push_str(&l);
                out.push('\n');
            }
        }
    }
    // the first tick of each: A* searched from scratch, D* Lite its whole first search
    assert!(out.contains("A*: ") && out.contains("nodes expanded from scratch, path 38 moves: ↓"), "{out}");
    assert!(out.contains("D* Lite: ") && out.contains("updated, ") && out.contains("popped, path 38 moves"), "{out}");
    assert!(out.contains("potential field: ↓ down the field: attraction"), "{out}");
    insta::with_settings!({ snapshot_path => "../../../snapshots", prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!("planners_step_panel_close_dynamic_seed1_6_ticks", out);
    });
}

#[test]
fn side_by_side_the_learned_policy_and_a_planner_run_for_run_on_the_same_world() {
    // learned on open; operated in open-dynamic (walls it never learned of, moving obstacles)
    let (mut worker, mut app) = learned("open", 300);
    let harder = presets::named("open-dynamic");
    app.run.operate_in = Some(harder.clone());
    worker.apply(TrainerCmd::OperateIn(Box::new(harder)));
    keys(&mut app, &mut worker, "m");
    // a few ticks of the live run first: side by side starts from the start of a run
    deliver(&mut worker, [TrainerCmd::Step, TrainerCmd::Step]);
    let live_before = steady(worker.snapshot());
    let mut pair = open_side_by_side(&mut app, &mut worker);
    assert_eq!(app.rival(), Some(Driver::Astar), "c: side by side, A* beside the table");
    assert!(worker.paused, "the live run waits");
    // b: the next planner beside it (both start again)
    let rest = pair_keys(&mut app, &mut pair, "b");
    assert!(rest.is_empty(), "b goes to the pair alone: {rest:?}");
    assert_eq!(app.rival(), Some(Driver::DstarLite));
    let s = pair.snapshot();
    let [mine, theirs] = both(&mut pair);
    assert_eq!((mine.driver, theirs.driver), (Driver::Learned, Driver::DstarLite));
    assert_eq!((mine.current.steps, theirs.current.steps), (0, 0), "both from the start");
    assert_eq!(s.sides[1].scene.robot, s.sides[0].scene.robot, "from the same cell");
    assert!(s.sides[1].values.iter().all(|v| *v == [0.0; 4]), "a planner keeps no values: no heat, no arrows");
    assert!(s.sides[0].values.iter().any(|v| *v != [0.0; 4]), "the learned side shows its table");
    // run for run: D* Lite reaches the target first, and waits there for the learned policy
    let mut held = None;
    for _ in 0..400 {
        pair.apply(TrainerCmd::Step);
        let [mine, theirs] = both(&mut pair);
        if mine.runs > 0 {
            break;
        }
        if theirs.current.reached && !mine.current.reached {
            assert_eq!(theirs.runs, 1, "its run is counted when it ends, and it waits there for the other");
            held = Some((theirs.current.steps, mine.current.steps));
        }
    }
    let (done_at, other_at) = held.expect("D* Lite finished first and waited");
    assert!(other_at > done_at, "the learned policy went on: {other_at} > {done_at}");
    let [mine, theirs] = both(&mut pair);
    assert_eq!((mine.runs, theirs.runs), (1, 1), "then both start the next run together");
    let (l, r) = (mine.last.clone().expect("a run"), theirs.last.clone().expect("a run"));
    assert!(l.reached && r.reached);
    assert_eq!(r.extra_steps, Some(0), "D* Lite repairs to the shortest way round what it finds");
    assert!(l.extra_steps.is_some_and(|e| e > 0) && l.detours > 0, "the learned policy detours: {l:?}");
    // the next tick starts both runs again, together
    pair.apply(TrainerCmd::Step);
    let [mine, theirs] = both(&mut pair);
    assert_eq!((mine.current.steps, theirs.current.steps), (0, 0), "the tick after both ended starts both");
    // n: to the end of the run under way, both sides
    pair_keys(&mut app, &mut pair, "n");
    let [mine, theirs] = both(&mut pair);
    assert_eq!((mine.runs, theirs.runs), (2, 2), "n ran both runs to their ends");
    // the screen: both sides named, each tick under its maze, how each did so far
    let mut shown = pair.snapshot();
    shown.sides = shown.sides.map(steady);
    app.receive_pair(Box::new(shown));
    app.message = None;
    for (w, h) in [(80, 24), (120, 40), (200, 60)] {
        let shown = text(screen(&app, w, h).backend().buffer());
        for want in
            ["SIDE BY SIDE", "learned policy", "D* Lite", "learned policy: reached 2 of 2", "D* Lite: reached 2 of 2"]
        {
            assert!(shown.contains(want), "{w}x{h}: {want}\n{shown}");
        }
        assert_eq!(shown.matches("waits ").count(), 2, "{w}x{h}: each side's counters\n{shown}");
        // each 16 x 16 maze whole, at 2 x 1 cells (80 x 24: the runs unboxed, no key bar)
        assert!(!shown.contains("cells a square"), "{w}x{h}: zoomed out\n{shown}");
        assert!(shown.contains("b: another planner"), "{w}x{h}\n{shown}");
    }
    snap!("../../../snapshots", "side_by_side_operational_open_in_open_dynamic_seed1_120x40", screen(&app, 120, 40));
    // what would change what was learned waits for the live run
    let rest = pair_keys(&mut app, &mut pair, "r");
    assert!(rest.is_empty() && app.message.as_deref().is_some_and(|m| m.contains("goes back to the live run")));
    // c: the live run again, as it was; m there: back to learning
    let rest = pair_keys(&mut app, &mut pair, "c");
    assert!(rest.contains(&Effect::StopPair) && app.rival().is_none(), "{rest:?}");
    deliver(&mut worker, cmds(rest));
    sync(&mut app, &mut worker);
    assert_eq!(steady(worker.snapshot()).operation, live_before.operation, "the live run waited where it was");
    keys(&mut app, &mut worker, "m");
    assert_eq!(app.run.stage, Stage::Learning);
    assert!(worker.snapshot().operation.is_none());
    // m side by side: the view closes and the live run goes back to learning
    keys(&mut app, &mut worker, "m");
    let mut pair = open_side_by_side(&mut app, &mut worker);
    let rest = pair_keys(&mut app, &mut pair, "m");
    assert!(rest.contains(&Effect::StopPair) && app.rival().is_none());
    deliver(&mut worker, cmds(rest));
    assert_eq!(app.run.stage, Stage::Learning);
    assert!(worker.snapshot().operation.is_none());
}

#[test]
fn operating_a_table_with_nothing_learned_says_so_and_pretends_no_blockage() {
    let (mut w, mut app) = learned("open", 0);
    keys(&mut app, &mut w, "m");
    let said = app.message.clone().unwrap_or_default();
    assert!(said.starts_with("nothing learned yet: every value of the table is 0"), "{said}");
    assert!(said.contains("m goes back to learning and Space trains it"), "{said}");
    keys(&mut app, &mut w, &".".repeat(20));
    let s = app.snap.as_deref().expect("snapshot");
    let o = s.operation.as_ref().expect("operating");
    assert_eq!((o.current.no_values, o.current.stuck, o.current.steps), (20, 0, 20), "{:?}", o.current);
    assert_eq!(o.tick.map(|t| t.decision), Some(crate::operate::Decision::NoValues));
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("no values learned: every move ties"), "{shown}");
    assert!(!shown.contains("no way round"), "{shown}");
    // with something learned, the table drives as before
    let (mut w, mut app) = learned("open", 5);
    keys(&mut app, &mut w, "m.");
    assert!(!app.message.clone().unwrap_or_default().contains("nothing learned"));
    let o = app.snap.as_deref().and_then(|s| s.operation.clone()).expect("operating");
    assert_eq!(o.current.no_values, 0);
}

#[test]
fn a_planner_run_that_never_catches_the_fleeing_target_says_why_on_screen() {
    let (mut w, mut app) = learned("evading-target", 0);
    keys(&mut app, &mut w, "mbn");
    let s = app.snap.as_deref().expect("snapshot");
    let o = s.operation.as_ref().expect("operating");
    assert_eq!(o.driver, Driver::Astar);
    assert!(o.finished && !o.current.reached, "{:?}", o.current);
    let shown = text(screen(&app, 200, 60).backend().buffer());
    assert!(shown.contains("not reached: the target moves away as fast as the robot"), "{shown}");
}

#[test]
fn a_tick_that_sensed_an_obstacle_says_where_it_is_as_the_picture_draws_it() {
    // the tick's decision is made on what the robot sensed at its start; the picture is drawn
    // after it: an obstacle that moved on in the tick was named where the picture showed none
    let (mut said_gone, mut said_there) = (0, 0);
    for (maze, episodes) in [("guard", 1500), ("moving-obstacles", 1500), ("crossing", 1500)] {
        let (mut worker, _) = learned(maze, episodes);
        deliver(&mut worker, [TrainerCmd::Stage(Stage::Operational)]);
        for _ in 0..150 {
            worker.apply(TrainerCmd::Step);
            let s = worker.snapshot();
            let o = s.operation.as_ref().expect("operating");
            let Some(cell) = o.tick.and_then(|t| crate::live::operating::sensed_obstacle(&t.decision)) else {
                continue;
            };
            let drawn = s.scene.obstacles.contains(&cell);
            let text = crate::live::operating::lines(o, &presets::named(maze).rewards).join("\n");
            let gone = text.contains(&format!("the obstacle sensed at {cell} moved on"));
            assert_eq!(
                gone, !drawn,
                "{maze}: the line and the picture of one tick:\n{text}\nobstacles {:?}",
                s.scene.obstacles
            );
            if gone { said_gone += 1 } else { said_there += 1 }
        }
    }
    assert!(said_gone > 0 && said_there > 0, "both cases met: {said_gone} moved on, {said_there} still there");
}

#[test]
fn a_planner_on_a_world_of_random_moves_says_what_it_plans_on() {
    // aima-4x3 slips 20 %: A* and D* Lite plan on the move meant and say so under the tick;
    // the learned table says nothing of it, nor does a planner where moves are sure
    let (mut w, mut app) = learned("aima-4x3", 50);
    keys(&mut app, &mut w, "m");
    let said = |app: &App| text(screen(app, 120, 40).backend().buffer()).replace('\n', " ");
    let line = "moves slip 20 %: it plans on the most likely outcome";
    keys(&mut app, &mut w, ".");
    assert!(!said(&app).contains("it plans on the most likely"), "the learned table: {}", said(&app));
    for planner in ["A*", "D* Lite"] {
        keys(&mut app, &mut w, "b.");
        let shown = text(screen(&app, 200, 60).backend().buffer());
        assert!(shown.contains(planner) && shown.contains(line), "{planner}:\n{shown}");
    }
    let (mut w, mut app) = learned("open", 50);
    keys(&mut app, &mut w, "mb.");
    assert!(!said(&app).contains("it plans on the most likely"), "open: {}", said(&app));
}
