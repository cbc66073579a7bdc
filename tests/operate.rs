//! The operational stage: every scenario does what its description says, the potential field
//! falls into the trap the learned policy escapes, and the experiment's table reads back.

use std::process::{Command, Output};

use qmaze::learn::{Params, QTable};
use qmaze::maze::presets;
use qmaze::operate::{self, Driver, Options, Run, experiment};
use qmaze::train::Trainer;
use qmaze::world::World;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

/// Learns on `learn` with the defaults (seed 1), then operates once in `world` (seed 1).
fn learned_run(learn: &str, world: &str) -> Run {
    let mut t = Trainer::new(&presets::named(learn), Params::default(), 1).expect("world");
    t.train();
    let op = World::operational(&presets::named(world)).expect("world");
    let mut q = t.q().clone();
    operate::run(&op, &mut q, &Options::default(), &mut Xoshiro256PlusPlus::seed_from_u64(1))
}

#[test]
fn every_scenario_says_what_it_shows() {
    for name in
        ["guard", "parked", "crossing", "evading-target", "trap", "open-dynamic", "close-dynamic", "random-dynamic"]
    {
        let d = presets::named(name).description;
        assert!(d.starts_with("Operational stage"), "{name}: {d}");
        assert!(d.len() > 60, "{name} says what it shows: {d}");
    }
}

#[test]
fn the_guard_makes_the_robot_wait_at_the_crossing() {
    let r = learned_run("guard", "guard");
    assert!(r.reached, "{r:?}");
    assert!(r.waits > 0, "it waits for the guard: {r:?}");
    assert_eq!(r.collisions, 0, "it never walks into the guard: {r:?}");
    assert_eq!(r.extra_steps, Some(r.waits), "the waits are all it loses");
}

#[test]
fn the_parked_cart_makes_the_robot_detour() {
    let r = learned_run("parked", "parked");
    assert!(r.reached, "{r:?}");
    assert_eq!(r.waits, 2, "it waits its patience out first: {r:?}");
    assert!(r.detours > 0, "{r:?}");
    assert_eq!(r.collisions, 0);
    // the cart parks below the door; the robot goes round it, not back through the door
    let door = qmaze::maze::Pos::new(7, 5);
    assert_eq!(r.path.iter().filter(|&&p| p == door).count(), 1, "through the door once: {:?}", r.path);
}

#[test]
fn the_parked_cart_is_not_there_while_learning() {
    let maze = presets::named("parked");
    assert!(World::new(&maze).expect("world").is_dynamic() == maze.target.motion.ne(&qmaze::maze::Motion::Static));
    assert!(World::operational(&maze).expect("world").is_dynamic());
    let mut t = Trainer::new(&maze, Params::default(), 1).expect("world");
    let report = t.train();
    assert_eq!(report.path_length, Some(11), "it learned the straight way down");
}

#[test]
fn the_crossing_loops_hold_the_way_and_hit_from_the_side() {
    let r = learned_run("crossing", "crossing");
    assert!(r.reached, "{r:?}");
    assert!(r.waits > 0, "it waits for the loop ahead: {r:?}");
    assert!(r.collisions > 0, "the other loop runs into it from the side: {r:?}");
}

#[test]
fn the_evading_target_moves_from_the_first_tick() {
    let world = World::new(&presets::named("evading-target")).expect("world");
    let mut st = world.initial();
    let start = st.target.cell;
    assert!(world.manhattan(st.robot, start) <= 4, "it starts near the robot");
    world.step(&mut st, 1, &mut Xoshiro256PlusPlus::seed_from_u64(1));
    assert_ne!(st.target.cell, start, "it moved on tick 1");
    let r = learned_run("evading-target", "evading-target");
    assert!(r.reached, "the learned policy corners it: {r:?}");
}

#[test]
fn each_dynamic_variant_is_harder_and_fits_its_maze() {
    for &(maze, dynamic) in experiment::WORLDS {
        let (a, b) = (presets::named(maze), presets::named(dynamic));
        assert!(b.wall_count() > a.wall_count(), "{dynamic} has more walls than {maze}");
        assert!(!b.obstacles.is_empty(), "{dynamic} has moving obstacles");
        assert_eq!((a.start, a.target.start()), (b.start, b.target.start()));
        let (wa, wb) = (World::new(&a).expect("world"), World::operational(&b).expect("world"));
        assert_eq!(experiment::check_fit(&wa, &wb), Ok(()));
        let r = learned_run(maze, dynamic);
        if dynamic == "random-dynamic" {
            // the new wall at (3, 0) cuts the learned route at its start, and plain Q-learning's
            // table knows no way round it within a short detour: the robot is stuck
            assert!(!r.reached && r.stuck > 0, "{r:?}");
            continue;
        }
        assert!(r.reached, "{maze} → {dynamic}: {r:?}");
        assert!(r.detours > 0, "the new walls are on the learned path: {maze} → {dynamic}: {r:?}");
    }
}

#[test]
fn improved_q_learnings_wider_table_finds_the_way_round_where_plain_does_not() {
    let mut t = Trainer::new(
        &presets::named("random"),
        Params { algorithm: qmaze::learn::Algorithm::Improved, ..Params::default() },
        1,
    )
    .expect("world");
    t.train();
    let op = World::operational(&presets::named("random-dynamic")).expect("world");
    let mut q = t.q().clone();
    let r = operate::run(&op, &mut q, &Options::default(), &mut Xoshiro256PlusPlus::seed_from_u64(1));
    assert!(r.reached && r.detours > 0, "{r:?}");
}

#[test]
fn a_world_of_another_size_does_not_fit() {
    let (a, b) = (
        World::new(&presets::named("open")).expect("world"),
        World::operational(&presets::named("guard")).expect("world"),
    );
    let e = experiment::check_fit(&a, &b).expect_err("16 x 16 against 16 x 9");
    assert!(e.contains("16 x 9") && e.contains("16 x 16"), "{e}");
}

#[test]
fn the_potential_field_is_trapped_where_the_learned_policy_is_not() {
    let world = World::operational(&presets::named("trap")).expect("world");
    let mut q = QTable::new(world.states());
    // without its escape the field stays in the U's local minimum for ever
    let opts = Options { driver: Driver::Potential, escape: false, ..Options::default() };
    let baseline = operate::run(&world, &mut q, &opts, &mut Xoshiro256PlusPlus::seed_from_u64(1));
    assert!(!baseline.reached, "{baseline:?}");
    assert!(baseline.stuck > 0);
    // with it, a random walk that prefers the cells least visited gets out, on every seed
    for seed in 1..=20 {
        let opts = Options { driver: Driver::Potential, ..Options::default() };
        let escaped = operate::run(&world, &mut q, &opts, &mut Xoshiro256PlusPlus::seed_from_u64(seed));
        assert!(escaped.reached && escaped.stuck == 0, "seed {seed}: {escaped:?}");
        assert!(escaped.extra_steps.is_some_and(|e| e > 0), "the escape costs moves");
    }
    let learned = learned_run("trap", "trap");
    assert!(learned.reached);
    assert_eq!(learned.extra_steps, Some(0));
}

fn qmaze(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qmaze")).args(args).output().expect("runs")
}

fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).expect("utf-8")
}

#[test]
fn operate_baseline_potential_gets_stuck_on_trap() {
    let out = stdout(&qmaze(&["operate", "--maze", "trap", "--baseline", "potential", "--no-escape", "--json"]));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["driver"], "potential");
    assert_eq!(v["reached"], false);
    // --driver potential is the same driver, and with its escape it gets out
    let out = stdout(&qmaze(&["operate", "--maze", "trap", "--driver", "potential", "--json"]));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!((v["driver"].as_str(), v["reached"].as_bool()), (Some("potential"), Some(true)), "{v}");
    let both = qmaze(&["operate", "--maze", "trap", "--driver", "astar", "--baseline", "potential"]);
    assert_eq!(both.status.code(), Some(2), "one driver at a time");
    let learned: serde_json::Value =
        serde_json::from_str(&stdout(&qmaze(&["operate", "--maze", "trap", "--json"]))).expect("json");
    assert_eq!(learned["reached"], true);
}

#[test]
fn operate_in_a_harder_world_names_both() {
    let out = stdout(&qmaze(&["operate", "--maze", "open", "--operate-in", "open-dynamic"]));
    assert!(out.contains("open-dynamic (learned on open)"), "{out}");
    let bad = qmaze(&["operate", "--maze", "open", "--operate-in", "guard"]);
    assert_eq!(bad.status.code(), Some(2), "bad input");
    assert!(String::from_utf8_lossy(&bad.stderr).contains("needs the size learned in"));
}

#[test]
fn the_experiment_reads_back_and_does_not_depend_on_jobs() {
    let json =
        |jobs: &str| stdout(&qmaze(&["operate", "--experiment", "--seeds", "2", "--jobs", jobs, "--format", "json"]));
    // the rows but the microseconds, which are the machine's
    let rows_of = |json: &str| {
        let mut rows: Vec<serde_json::Value> = serde_json::from_str(json).expect("json rows");
        for r in &mut rows {
            r.as_object_mut().expect("a row").remove("us_per_tick");
        }
        rows
    };
    let rows = rows_of(&json("1"));
    assert_eq!(rows, rows_of(&json("2")), "the same rows on 1 and 2 threads");
    assert_eq!(rows.len(), 30, "3 mazes x 2 worlds x 5 drivers");
    for r in &rows {
        for field in [
            "maze",
            "world",
            "learner",
            "reached",
            "collisions",
            "waits",
            "detours",
            "steps",
            "extra_steps",
            "planning_per_tick",
        ] {
            assert!(r.get(field).is_some(), "{field} in {r}");
        }
    }
    // the planners get there in every world, each tick planned; the learners plan nothing
    for r in &rows {
        let planner = ["astar", "dstar-lite"].contains(&r["learner"].as_str().expect("a name"));
        if planner {
            assert_eq!(r["reached"], 100.0, "{r}");
        }
        assert_eq!(r["planning_per_tick"].as_f64().expect("a number") > 0.0, planner, "{r}");
    }
    // where the world is the map, A* and the learned policy take the same, shortest, path
    for maze in ["open", "close", "random"] {
        let steps = |who: &str| {
            rows.iter().find(|r| r["maze"] == maze && r["world"] == maze && r["learner"] == who).expect("a row")["steps"]
                .clone()
        };
        assert_eq!(steps("astar"), steps("q"), "{maze}");
        assert_eq!(steps("dstar-lite"), steps("astar"), "{maze}");
    }
    let csv = stdout(&qmaze(&["operate", "--experiment", "--seeds", "2", "--format", "csv"]));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "maze,world,learner,runs,reached,collisions,waits,detours,steps,extra_steps,planning_per_tick,us_per_tick"
    );
    assert_eq!(lines.len(), 31);
    for (line, row) in lines[1..].iter().zip(&rows) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 12, "{line}");
        assert_eq!(cells[0], row["maze"]);
        assert_eq!(cells[2], row["learner"]);
        assert_eq!(cells[4].parse::<f64>().expect("number"), row["reached"].as_f64().expect("number"));
    }
}

#[test]
fn the_step_panel_says_what_the_robot_sensed_and_did() {
    use qmaze::live::operating::{decision_line, outcome_line};
    let mut t = Trainer::new(&presets::named("parked"), Params::default(), 1).expect("world");
    t.train();
    let world = World::operational(&presets::named("parked")).expect("world");
    let mut q = t.q().clone();
    let mut op = operate::Operator::new(&world, Options::default());
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let mut said = Vec::new();
    while let Some(tick) = op.step(&world, &mut q, &mut rng) {
        said.push(decision_line(&tick.decision));
        said.push(outcome_line(&tick, &world.maze().rewards, world.target_moves()));
    }
    let has = |s: &str| said.iter().any(|l| l.contains(s));
    assert!(has("sensed obstacle at (7, 8) on the greedy move ↓: waiting 1 of 2"), "{said:#?}");
    assert!(has("waiting 2 of 2"));
    assert!(has("obstacle still at (7, 8) on the greedy move ↓: detour: next-best"), "{said:#?}");
    assert!(has("(Q 69.82 vs 92.63), 1 move round it to (6, 7)"), "{said:#?}");
    assert!(has("reached the target"), "a static target is reached, not caught: {said:#?}");
}

/// Each tick's planning work of `driver` operating in `world_name`, given the map of `map`.
fn planning_per_tick(map: &str, world_name: &str, driver: Driver, seed: u64) -> (operate::Run, Vec<u32>, Vec<String>) {
    let given = presets::named(map);
    let world = World::operational(&presets::named(world_name)).expect("world");
    let mut q = QTable::new(world.states());
    let mut op = operate::Operator::new(&world, Options { driver, ..Options::default() }).given(&given);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let (mut work, mut lines) = (Vec::new(), Vec::new());
    while let Some(tick) = op.step(&world, &mut q, &mut rng) {
        if let operate::Decision::Planned { work: w, .. } | operate::Decision::NoWay { work: w } = tick.decision {
            work.push(w.count());
        }
        lines.push(qmaze::live::operating::decision_line(&tick.decision));
    }
    (op.run().clone(), work, lines)
}

fn median(mut v: Vec<u32>) -> u32 {
    v.sort_unstable();
    v[v.len() / 2]
}

#[test]
fn d_star_lite_repairs_for_less_work_a_tick_than_a_star_searches_from_scratch() {
    for seed in 1..=5 {
        let (a, a_work, a_lines) = planning_per_tick("close", "close-dynamic", Driver::Astar, seed);
        let (d, d_work, d_lines) = planning_per_tick("close", "close-dynamic", Driver::DstarLite, seed);
        assert!(a.reached && d.reached, "seed {seed}: {a:?} {d:?}");
        assert!(a_lines[0].starts_with("A*: ") && a_lines[0].contains("expanded from scratch"), "{}", a_lines[0]);
        assert!(d_lines[0].starts_with("D* Lite: ") && d_lines[0].contains("keys popped"), "{}", d_lines[0]);
        let (ma, md) = (median(a_work), median(d_work));
        eprintln!("close-dynamic seed {seed}: median per tick A* {ma} nodes expanded, D* Lite {md} cells updated");
        assert!(md < ma, "seed {seed}: D* Lite {md} against A* {ma}");
    }
}

#[test]
fn the_potential_fields_escape_is_named_in_the_step_panel() {
    let (run, _, lines) = planning_per_tick("trap", "trap", Driver::Potential, 1);
    assert!(run.reached);
    let escape = lines.iter().find(|l| l.contains("escaping")).expect("an escape");
    assert!(escape.starts_with("potential field escaping a local minimum: random move"), "{escape}");
    // down the field: its two forces named
    let down = lines.iter().find(|l| l.contains("down the field")).expect("a move down the field");
    assert!(down.contains("attraction") && down.contains("to go, repulsion"), "{down}");
}

/// A planner's run on `maze` with `seed`, given the maze's own map.
fn planned_run(maze: &str, driver: Driver, seed: u64) -> Run {
    let world = World::operational(&presets::named(maze)).expect("world");
    let opts = Options { driver, ..Options::default() };
    operate::run(&world, &mut QTable::new(0), &opts, &mut Xoshiro256PlusPlus::seed_from_u64(seed))
}

#[test]
fn the_planners_reach_the_target_on_every_built_in_without_live_lock() {
    // not evading-target: a target that flees as fast as the robot is never caught by planning
    // to its cell
    // to its cell: there every run says why (seeds 1–20, every built-in, windy, cliff,
    // aima-4x3 and dyna-maze included)
    let not_yet = ["evading-target"];
    for maze in presets::names() {
        for driver in [Driver::Astar, Driver::DstarLite] {
            for seed in 1..=20 {
                let r = planned_run(maze, driver, seed);
                if not_yet.contains(&maze) {
                    let why = r.why_not.as_deref().unwrap_or_default();
                    assert!(
                        !r.reached && why.starts_with("the target moves away as fast as the robot"),
                        "{seed}: {why}"
                    );
                    continue;
                }
                assert!(
                    r.reached,
                    "{maze}, {driver:?}, seed {seed}: {} ticks, {} waits, {} stuck",
                    r.steps, r.waits, r.stuck
                );
            }
        }
    }
    // the parked cart: A* went back and forth between (7, 7) and (6, 7) for 768 ticks; it now
    // remembers the cart it sensed there twice and goes round it (15 ticks; the shortest is 11)
    let r = planned_run("parked", Driver::Astar, 1);
    assert!(r.reached && r.steps <= 15, "{r:?}");
    // windy: both plan with the wind's pushes, on the book's 15-move path
    for driver in [Driver::Astar, Driver::DstarLite] {
        let r = planned_run("windy", driver, 1);
        assert_eq!((r.reached, r.steps, r.bumps), (true, 15, 0), "{driver:?}: {r:?}");
    }
}

#[test]
fn a_planner_that_never_catches_a_fleeing_target_says_why() {
    for driver in [Driver::Astar, Driver::DstarLite] {
        let r = planned_run("evading-target", driver, 1);
        assert!(!r.reached);
        let why = r.why_not.as_deref().unwrap_or_default();
        assert!(why.starts_with("the target moves away as fast as the robot"), "{driver:?}: {why}");
    }
    // the learned table catches it: nothing to explain
    let r = learned_run("evading-target", "evading-target");
    assert!(r.reached && r.why_not.is_none(), "{r:?}");
    // and a run that reaches says nothing
    assert!(planned_run("open", Driver::Astar, 1).why_not.is_none());
}

#[test]
fn a_planner_counts_its_replans_each_a_tick_its_belief_changed() {
    // open as given: nothing differs from the map and nothing moves: the first plan holds
    for driver in [Driver::Astar, Driver::DstarLite] {
        assert_eq!(planned_run("open", driver, 1).replans, 0, "{driver:?}");
    }
    // open-dynamic given open's map: the walls it never learned of and the moving obstacles
    // change what it believes; each such tick is one replan, never more than the ticks
    let (learned, world) = (presets::named("open"), presets::named("open-dynamic"));
    let world = World::operational(&world).expect("world");
    for driver in [Driver::Astar, Driver::DstarLite] {
        let opts = Options { driver, ..Options::default() };
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let r = operate::run_given(&world, &learned, &mut QTable::new(0), &opts, &mut rng);
        assert!(r.reached && (1..=r.steps).contains(&r.replans), "{driver:?}: {r:?}");
    }
    // the learned table plans nothing
    assert_eq!(learned_run("open", "open-dynamic").replans, 0);
    // and the command line says it beside the other counts, equal to its JSON
    let text = qmaze(&["operate", "-m", "open", "--operate-in", "open-dynamic", "--driver", "astar"]);
    let json: serde_json::Value = serde_json::from_slice(
        &qmaze(&["operate", "-m", "open", "--operate-in", "open-dynamic", "--driver", "astar", "--json"]).stdout,
    )
    .expect("json");
    let said = format!("replans {}", json["replans"]);
    assert!(String::from_utf8_lossy(&text.stdout).contains(&said), "{said}: {}", String::from_utf8_lossy(&text.stdout));
}
