//! The operational stage's drivers on screen: the planners' step panel, and side by side the
//! learned policy beside a planner on the same world and seed.

use super::*;
use crate::live::trainer::{Snapshot, Stage};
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
    for o in s.operation.iter_mut().chain(s.rival.iter_mut().filter_map(|r| r.operation.as_mut())) {
        for run in std::iter::once(&mut o.current).chain(o.last.as_mut()) {
            run.planning_us = 0.0;
        }
    }
    s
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
    let cmds_c = cmds(app.update(Action::Compare));
    assert_eq!(cmds_c, vec![TrainerCmd::Rival(Some(Driver::Astar))], "c: side by side, A* beside the table");
    deliver(&mut worker, cmds_c);
    sync(&mut app, &mut worker);
    assert_eq!((app.run.driver, app.run.rival), (Driver::Learned, Some(Driver::Astar)));
    // b: the next planner beside it (both start again)
    keys(&mut app, &mut worker, "b");
    assert_eq!(app.run.rival, Some(Driver::DstarLite));
    let s = worker.snapshot();
    let rival = s.rival.as_deref().expect("the planner's side");
    let (mine, theirs) = (s.operation.as_ref().expect("operating"), rival.operation.as_ref().expect("operating"));
    assert_eq!((mine.driver, theirs.driver), (Driver::Learned, Driver::DstarLite));
    assert_eq!((mine.current.steps, theirs.current.steps), (0, 0), "both from the start");
    assert_eq!(rival.scene.robot, s.scene.robot, "from the same cell");
    assert!(rival.values.iter().all(|v| *v == [0.0; 4]), "a planner keeps no values: no heat, no arrows");
    // run for run: D* Lite reaches the target first, and waits there for the learned policy
    let mut held = None;
    for _ in 0..400 {
        worker.apply(TrainerCmd::Step);
        let s = worker.snapshot();
        let (mine, theirs) = (s.operation.clone().expect("operating"), s.rival.and_then(|r| r.operation).expect("r"));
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
    let s = worker.snapshot();
    let (mine, theirs) = (s.operation.clone().expect("o"), s.rival.clone().and_then(|r| r.operation).expect("r"));
    assert_eq!((mine.runs, theirs.runs), (1, 1), "then both start the next run together");
    let (l, r) = (mine.last.clone().expect("a run"), theirs.last.clone().expect("a run"));
    assert!(l.reached && r.reached);
    assert_eq!(r.extra_steps, Some(0), "D* Lite repairs to the shortest way round what it finds");
    assert!(l.extra_steps.is_some_and(|e| e > 0) && l.detours > 0, "the learned policy detours: {l:?}");
    // the screen: both sides named, each tick under its maze, how each did so far
    app.receive(Box::new(steady(s)));
    app.message = None;
    for (w, h) in [(80, 24), (120, 40), (200, 60)] {
        let shown = text(screen(&app, w, h).backend().buffer());
        for want in
            ["SIDE BY SIDE", "learned policy", "D* Lite", "learned policy: reached 1 of 1", "D* Lite: reached 1 of 1"]
        {
            assert!(shown.contains(want), "{w}x{h}: {want}\n{shown}");
        }
        assert_eq!(shown.matches("waits ").count(), 2, "{w}x{h}: each side's counters\n{shown}");
        assert!(shown.contains("b: another planner"), "{w}x{h}\n{shown}");
    }
    snap!("../../../snapshots", "side_by_side_operational_open_in_open_dynamic_seed1_120x40", screen(&app, 120, 40));
    // c: the learned policy alone again; m: back to learning
    keys(&mut app, &mut worker, "c");
    assert!(worker.snapshot().rival.is_none() && app.run.rival.is_none());
    keys(&mut app, &mut worker, "cm");
    assert_eq!(app.run.stage, Stage::Learning);
    assert!(app.run.rival.is_none() && worker.snapshot().rival.is_none() && worker.snapshot().operation.is_none());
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
