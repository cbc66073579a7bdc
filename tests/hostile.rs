//! Small inputs that ask for a lot: each is refused with what it would need, or bounded, never
//! an abort, a panic or a hang.
//!
//! The memory budget is the process's; every test here that sets it sets the same one.

use std::process::Command;

use qmaze::learn::{Algorithm, Params};
use qmaze::maze::Maze;

/// The budget the in-process tests run under.
const BUDGET: u64 = 64 << 20;

/// An open `w` × `h` maze whose target moves at random anywhere: `(w·h)²` states.
fn wandering_target(w: usize, h: usize) -> String {
    let mut map = String::new();
    for y in 0..h {
        for x in 0..w {
            map.push(match (x, y) {
                (0, 0) => 'S',
                _ if x == w - 1 && y == h - 1 => 'G',
                _ => '.',
            });
        }
        map.push('\n');
    }
    format!(
        "name = \"wander\"\nmap = '''\n{map}'''\n\n[target]\nmotion = \"random\"\npath = [[{}, {}]]\narea = [[0, 0], [{}, {}]]\n",
        w - 1,
        h - 1,
        w - 1,
        h - 1
    )
}

fn maze(text: &str) -> Maze {
    qmaze::maze::format::parse(text, "wander.toml", "wander").expect("a maze")
}

/// `qmaze ARGS FILE`: its exit code and what it said on standard error.
fn refusal(args: &[&str], file: &std::path::Path) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_qmaze")).args(args).arg(file).output().expect("qmaze runs");
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// A fresh folder of the test's own, removed when dropped.
fn dir(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("qmaze-hostile-{name}-")).tempdir().expect("a temporary folder")
}

#[test]
fn an_8_kb_maze_of_67_m_states_is_refused_for_improved_with_its_size_and_cause() {
    let tmp = dir("states");
    let d = tmp.path();
    let file = d.join("states.toml");
    std::fs::write(&file, wandering_target(90, 91)).expect("write");
    assert!(std::fs::metadata(&file).expect("written").len() < 9000, "a small file");
    let (code, err) = refusal(&["train", "--algorithm", "improved", "--memory-limit", "4G", "--maze"], &file);
    assert_eq!(code, Some(2), "refused, not aborted: {err}");
    assert!(err.contains("67 076 100 states = 8 190 robot cells × 8 190 target cells"), "{err}");
    assert!(err.contains("would need 14.3 GiB") && err.contains("over the budget of 4.0 GiB"), "{err}");
    // check says beforehand what each learner would need on the live screen
    let out = Command::new(env!("CARGO_BIN_EXE_qmaze"))
        .args(["check", "--memory-limit", "8G"])
        .arg(&file)
        .output()
        .expect("qmaze runs");
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("memory, live: q 5.1 GiB, improved 29.6 GiB (over the budget)"), "{said}");
    assert!(said.contains("the budget 8.0 GiB"), "{said}");
}

#[test]
fn every_learner_refuses_a_run_over_the_budget_before_allocating_it() {
    qmaze::budget::set_limit(BUDGET);
    // 1 521 × 1 521 states: 72.8 MiB for a Q-table alone
    let m = maze(&wandering_target(39, 39));
    for algorithm in Algorithm::OWN {
        let params = Params { algorithm, ..Params::default() };
        let Err(e) = qmaze::train::Trainer::new(&m, params, 1) else { panic!("{algorithm} was let through") };
        let text = e.to_string();
        assert!(text.contains("2 313 441 states = 1 521 robot cells × 1 521 target cells"), "{text}");
        assert!(text.contains("the Q-table 72.8 MiB"), "{text}");
    }
}

#[test]
fn the_live_screen_refuses_a_learner_over_the_budget_and_keeps_its_run() {
    use qmaze::live::trainer::{TrainerCmd, Worker};
    qmaze::budget::set_limit(BUDGET);
    // 552 × 552 states: Q-learning's live run fits in 64 MiB, improved's does not
    let m = maze(&wandering_target(24, 23));
    let mut w = Worker::new(m, Params::default(), 1).expect("Q-learning fits");
    w.apply(TrainerCmd::Episode);
    let before = w.snapshot();
    w.apply(TrainerCmd::Algorithm(Algorithm::Improved));
    let after = w.snapshot();
    let said: Vec<String> = w.take_events().iter().filter_map(|e| Some(e.notice()?.text.clone())).collect();
    let [said] = &said[..] else { panic!("one notice: {said:?}") };
    assert!(said.contains("improved on wander would need"), "{said}");
    assert!(said.contains("304 704 states = 552 robot cells × 552 target cells"), "{said}");
    assert!(said.ends_with("the run goes on as it was"), "{said}");
    assert_eq!(after.params.algorithm, Algorithm::Q, "the run is still Q-learning's");
    assert_eq!(after.counts.episodes, before.counts.episodes, "and it goes on where it was");
}

#[test]
#[cfg(unix)]
fn a_read_only_file_is_never_replaced_even_by_root() {
    use std::os::unix::fs::PermissionsExt as _;
    let d = tempfile::tempdir().expect("dir");
    let file = d.path().join("kept.csv");
    std::fs::write(&file, "mine").expect("write");
    std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o444)).expect("chmod");
    let (code, err) = refusal(&["train", "--maze", "open", "--max-episodes", "3", "--curve-csv"], &file);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("read-only"), "{err}");
    assert_eq!(std::fs::read_to_string(&file).expect("read"), "mine", "byte for byte");
}

#[test]
fn a_file_of_millions_of_tiny_values_is_refused_before_it_is_parsed() {
    // 300 000 waypoints in 1.8 MB: parsed, it took 177 MB (a hundred times its size)
    let points: Vec<&str> = (0..300_000).map(|i| if i % 2 == 0 { "[1,0]" } else { "[5,0]" }).collect();
    let text = format!(
        "map = \"\"\"\nS{}\n{}G\n\"\"\"\n[[obstacle]]\nmotion = \"patrol\"\npath = [{}]\n",
        ".".repeat(999),
        ".".repeat(999),
        points.join(",")
    );
    let e = qmaze::maze::format::parse(&text, "way.toml", "way").expect_err("refused");
    assert!(e.to_string().contains("900005 values in 1802056 bytes, over the limit of 64078"), "{e}");
    // the same limit for lessons and keys files
    let many_keys = format!("title = \"t\"\nmaze = \"open\"\n{}", "[params]\n".repeat(60_000));
    assert!(qmaze::lesson::Lesson::parse(&many_keys, "l.toml").expect_err("refused").to_string().contains("values in"));
}

#[cfg(target_os = "linux")]
#[test]
fn every_learners_own_tables_are_an_error_not_an_abort_when_the_machine_runs_short() {
    // 12 960 000 states: the Q-table (415 MB) fits under a 1 GB address-space cap; each learner's
    // second table, traces or model does not, though the budget (8 GiB) lets them through
    let tmp = dir("short");
    let file = tmp.path().join("wander.toml");
    std::fs::write(&file, wandering_target(60, 60)).expect("write");
    for algorithm in ["double-q", "q-lambda", "sarsa-lambda", "improved", "dyna-q"] {
        let script = format!(
            "ulimit -v 1000000 && exec \"$0\" train --maze \"$1\" --algorithm {algorithm} --max-episodes 1 --memory-limit 8G"
        );
        let out =
            Command::new("sh").args(["-c", &script, env!("CARGO_BIN_EXE_qmaze")]).arg(&file).output().expect("sh runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{algorithm}: an error, not an abort: {err}");
        assert!(err.contains("the machine could not give the"), "{algorithm}: {err}");
    }
}

#[test]
fn a_lesson_whose_operational_world_cannot_follow_its_maze_is_refused_at_its_key() {
    let tmp = dir("operate-in");
    for (world, says) in [
        ("moving-target", "the target of moving-target moves over other cells than in open"),
        ("cliff", "cliff is 12 x 4 and open is 16 x 16"),
    ] {
        let file = tmp.path().join(format!("{world}.toml"));
        std::fs::write(&file, format!("title = \"x\"\nmaze = \"open\"\noperate_in = \"{world}\"\n")).expect("write");
        let out = Command::new(env!("CARGO_BIN_EXE_qmaze")).arg("check").arg(&file).output().expect("qmaze runs");
        // check tells a bad file on standard output, with the others it checked
        let err = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(2), "{world}: {err}");
        assert!(err.contains(&format!("{}:3:", file.display())) && err.contains(says), "{world}: {err}");
    }
}

#[test]
fn no_output_replaces_an_input_or_a_file_the_user_did_not_name() {
    let tmp = dir("outputs");
    let d = tmp.path();
    let q = d.join("q.bin");
    let o = Command::new(env!("CARGO_BIN_EXE_qmaze"))
        .args(["train", "--maze", "open", "--max-episodes", "20", "--save-q"])
        .arg(&q)
        .output()
        .expect("qmaze runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = std::fs::read(&q).expect("the table");
    // render's figure over its own table
    let o = Command::new(env!("CARGO_BIN_EXE_qmaze")).arg("render").arg("--q").arg(&q).arg("--out").arg(&q).output();
    let o = o.expect("qmaze runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is the file that --q names"), "{o:?}");
    assert_eq!(std::fs::read(&q).expect("still there"), table, "the table is untouched");
    // replay's recording over the maze it reads
    let maze = d.join("maze.toml");
    std::fs::write(&maze, "name = \"m\"\nmap = '''\nS.G\n'''\n").expect("write");
    let o = Command::new(env!("CARGO_BIN_EXE_qmaze"))
        .args(["replay", "--episode", "1", "--maze"])
        .arg(&maze)
        .arg("--out")
        .arg(&maze)
        .output()
        .expect("qmaze runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is the file that --maze names"), "{o:?}");
    assert!(std::fs::read_to_string(&maze).expect("kept").starts_with("name = \"m\""));
    // the paper's report beside files of the names it would write: refused before the work
    let kept = d.join("report-table1-time.svg");
    std::fs::write(&kept, "mine").expect("write");
    let (code, err) = refusal(&["paper", "--out"], &d.join("report.md"));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("1 of them is there already") && err.contains("report-table1-time.svg"), "{err}");
    assert!(err.contains("--replace"), "{err}");
    assert_eq!(std::fs::read_to_string(&kept).expect("kept"), "mine");
    assert!(!d.join("report.md").exists(), "nothing written");
}

#[test]
fn a_lesson_over_its_size_limit_is_refused_by_its_size() {
    let tmp = dir("big-lesson");
    let file = tmp.path().join("big.toml");
    // 1.1 MiB: over a lesson's 1 MiB, under a maze's 8 MiB; it was read as a maze
    // ("unknown field `maze`")
    let text = format!("title = \"big\"\nmaze = \"open\"\n# {}\n", "x".repeat(1100 << 10));
    std::fs::write(&file, text).expect("write");
    // check says what is wrong with each file on its standard output
    let said = |file: &std::path::Path| {
        let out = Command::new(env!("CARGO_BIN_EXE_qmaze")).arg("check").arg(file).output().expect("qmaze runs");
        (out.status.code(), format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr)))
    };
    let (code, err) = said(&file);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("over the limit of 1048576 bytes"), "{err}");
    assert!(!err.contains("unknown field"), "{err}");
    // a lesson that forgot its title is a lesson too: its missing field is named
    std::fs::write(&file, "maze = \"open\"\n").expect("write");
    let (code, err) = said(&file);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("missing field `title`"), "{err}");
}
