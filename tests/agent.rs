//! Agents of the student's own: the protocol message by message with a scripted agent, the
//! grader on the example agent and on its buggy copy, and every protocol failure ending the run
//! with exit code 2, a message naming what was received, and no panic or hang.

use std::path::PathBuf;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// The scripted agent in `mode`, logging what it receives to a file of its own.
fn fake(mode: &str) -> (String, PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let log = dir.path().join("received.jsonl");
    (format!("python3 tests/agents/fake.py {mode} {}", log.display()), log, dir)
}

fn qmaze(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qmaze")).args(args).output().expect("qmaze runs")
}

/// A 1 × 3 corridor: start, a free cell, the target.
fn corridor() -> (PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("corridor.toml");
    std::fs::write(&path, "name = \"corridor\"\nmap = '''\nS.G\n'''\n").expect("write");
    (path, dir)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn each_message_and_answer_of_a_run() {
    let (cmd, log, _d) = fake("right");
    let (maze, _m) = corridor();
    let out =
        qmaze(&["train", "--maze", maze.to_str().expect("utf8"), "--agent", &cmd, "--max-episodes", "2", "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&log)
        .expect("the log")
        .lines()
        .map(|l| serde_json::from_str(l).expect("every line qmaze sends is JSON"))
        .collect();
    let kinds: Vec<&str> = lines.iter().map(|v| v["type"].as_str().expect("a type")).collect();
    // two episodes of two moves right: act, learn (and the next act with it), ...; the whole
    // table at the end; then end
    assert_eq!(kinds, ["start", "act", "learn", "act", "learn", "act", "learn", "act", "learn", "values", "end"]);
    let start = &lines[0];
    assert_eq!(start["maze"], "corridor");
    assert_eq!(
        (start["width"].as_u64(), start["height"].as_u64(), start["states"].as_u64()),
        (Some(3), Some(1), Some(3))
    );
    assert_eq!(start["actions"], serde_json::json!(["up", "down", "left", "right"]));
    assert_eq!(
        (start["alpha"].as_f64(), start["gamma"].as_f64(), start["epsilon"].as_f64()),
        (Some(0.5), Some(0.99), Some(0.1))
    );
    assert_eq!(start["seed"].as_u64(), Some(1));
    let act = &lines[1];
    assert_eq!((act["state"].as_u64(), act["episode"].as_u64(), act["step"].as_u64()), (Some(0), Some(1), Some(1)));
    assert_eq!(act["cell"], serde_json::json!([0, 0]));
    let learn = &lines[2];
    assert_eq!(
        (learn["state"].as_u64(), learn["action"].as_u64(), learn["next_state"].as_u64()),
        (Some(0), Some(3), Some(1))
    );
    assert_eq!((learn["reward"].as_f64(), learn["done"].as_bool()), (Some(-1.0), Some(false)));
    assert_eq!(
        (lines[3]["state"].as_u64(), lines[3]["step"].as_u64()),
        (Some(1), Some(2)),
        "the next move, asked after the update"
    );
    assert_eq!(
        (lines[4]["next_state"].as_u64(), lines[4]["done"].as_bool()),
        (Some(2), Some(true)),
        "the target ends it"
    );
    assert_eq!((lines[5]["episode"].as_u64(), lines[5]["step"].as_u64()), (Some(2), Some(1)));
    // the report is made from the agent's values: its table, answered to values
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(report["algorithm"], "agent");
    assert_eq!(report["episodes"].as_u64(), Some(2));
}

#[test]
fn an_agent_that_offers_its_next_move_with_the_update_is_not_asked_for_it() {
    let (cmd, log, _d) = fake("offers");
    let (maze, _m) = corridor();
    let out = qmaze(&["train", "--maze", maze.to_str().expect("utf8"), "--agent", &cmd, "--max-episodes", "2"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let kinds: Vec<String> = std::fs::read_to_string(&log)
        .expect("log")
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).expect("json")["type"].as_str().expect("t").to_owned())
        .collect();
    // the first update is sent with the next act (nothing offered yet); then none is asked
    // after an update, only at each episode's first step
    assert_eq!(kinds, ["start", "act", "learn", "act", "learn", "act", "learn", "learn", "values", "end"]);
}

#[test]
fn sarsa_asks_the_next_move_before_the_update_and_sends_it() {
    let (cmd, log, _d) = fake("right");
    let (maze, _m) = corridor();
    let m = maze.to_str().expect("utf8");
    let out = qmaze(&["train", "--maze", m, "--agent", &cmd, "--check-against", "sarsa", "--max-episodes", "1"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let lines: Vec<serde_json::Value> =
        std::fs::read_to_string(&log).expect("log").lines().map(|l| serde_json::from_str(l).expect("json")).collect();
    let kinds: Vec<&str> = lines.iter().map(|v| v["type"].as_str().expect("a type")).collect();
    assert_eq!(kinds, ["start", "act", "act", "learn", "learn", "values", "end"]);
    assert_eq!(lines[3]["next_action"].as_u64(), Some(3), "the move asked before it");
    assert!(lines[4].get("next_action").is_none(), "none at the end of the run");
}

/// The run `mode`'s agent makes ends with exit code 2 and a message holding `says`, quickly.
fn fails(mode: &str, says: &[&str]) {
    let (cmd, _log, _d) = fake(mode);
    let start = Instant::now();
    let out = qmaze(&["train", "--agent", &cmd, "--agent-timeout", "0.5", "--max-episodes", "3"]);
    assert!(start.elapsed() < Duration::from_secs(20), "{mode}: it took {:?}", start.elapsed());
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{mode}: {err}");
    assert!(!err.contains("panicked"), "{mode}: {err}");
    for s in says {
        assert!(err.contains(s), "{mode}: {s:?} in {err}");
    }
}

#[test]
fn every_protocol_failure_ends_the_run_with_exit_2_and_says_what_came() {
    fails("garbage", &["`act`", "received `hello there`"]);
    fails("nan", &["`learn`", "finite", "NaN"]);
    fails("seven", &["`act`", "action 7 is out of range", r#"received `{"action": 7}`"#]);
    fails("exits", &["exited", "exit status: 3", "oops: this agent gives up"]);
    fails("hangs", &["did not answer `act` within 0.5 s"]);
    // grade reports them alike
    let (cmd, _log, _d) = fake("seven");
    let out = qmaze(&["grade", "--agent", &cmd]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let out = qmaze(&["train", "--agent", "/no/such/agent"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
}

#[cfg(target_os = "linux")]
/// Whether process `pid` is gone (or a zombie, stopped and waiting for its parent to read it).
fn gone(pid: &str) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        Ok(stat) => stat.rsplit_once(')').is_some_and(|(_, rest)| rest.trim_start().starts_with('Z')),
    }
}

#[cfg(target_os = "linux")]
/// The helper's pid the scripted agent wrote beside its log, found gone within two seconds.
fn helper_gone(log: &std::path::Path) -> bool {
    let pid = std::fs::read_to_string(log.with_extension("jsonl.helper")).expect("the helper's pid");
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(2) {
        if gone(pid.trim()) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

#[cfg(target_os = "linux")]
#[test]
fn a_detached_grandchild_holding_the_output_cannot_hold_qmaze_and_is_stopped() {
    // the agent starts a helper in a session of its own (outside its process group) that holds
    // its standard output, then never answers
    let (cmd, log, _d) = fake("detaches");
    let start = Instant::now();
    let out = qmaze(&["train", "--agent", &cmd, "--agent-timeout", "0.5", "--max-episodes", "3"]);
    assert!(start.elapsed() < Duration::from_secs(20), "it took {:?}", start.elapsed());
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("did not answer `act` within 0.5 s"), "{err}");
    assert!(helper_gone(&log), "the detached helper is stopped with the agent");
}

#[cfg(target_os = "linux")]
#[test]
fn an_agent_that_exits_while_a_helper_holds_its_output_is_told_as_exited() {
    let (cmd, log, _d) = fake("helper-exits");
    let start = Instant::now();
    let out = qmaze(&["train", "--agent", &cmd, "--max-episodes", "3"]);
    // the default timeout is 5 s: told before it, by the exit
    assert!(start.elapsed() < Duration::from_secs(4), "it took {:?}", start.elapsed());
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("exited") && err.contains("exit status: 3"), "{err}");
    assert!(helper_gone(&log), "the helper is stopped");
}

#[cfg(target_os = "linux")]
#[test]
fn a_helper_the_agent_started_is_stopped_at_a_normal_end() {
    let (cmd, log, _d) = fake("helper");
    let (maze, _m) = corridor();
    let out = qmaze(&["train", "--maze", maze.to_str().expect("utf8"), "--agent", &cmd, "--max-episodes", "2"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(helper_gone(&log), "nothing the agent started outlives its run");
}

#[test]
fn an_agent_that_keeps_no_table_is_asked_for_its_values() {
    let (cmd, log, _d) = fake("keeps-no-table");
    let (maze, _m) = corridor();
    let out =
        qmaze(&["train", "--maze", maze.to_str().expect("utf8"), "--agent", &cmd, "--max-episodes", "1", "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(std::fs::read_to_string(&log).expect("log").contains(r#"{"type":"values"}"#));
}

#[test]
fn the_grader_passes_the_example_agent_and_finds_the_bug_in_its_copy() {
    let out = qmaze(&["grade", "--agent", "python3 examples/agents/q_learning.py", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}{}", text(&out.stdout), text(&out.stderr));
    let g: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(g["passed"], true);
    let scores: Vec<&str> =
        g["parts"].as_array().expect("parts").iter().map(|p| p["score"].as_str().expect("s")).collect();
    assert_eq!(scores, ["22/22", "1/1", "1/1"]);
    let out = qmaze(&["grade", "--agent", "python3 examples/agents/q_learning_buggy.py"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let report = text(&out.stdout);
    assert!(report.contains("(a) update           21/22  FAIL"), "{report}");
    assert!(
        report.contains("transition 21 of 22: state 2, action 1 (down), reward -100, next state 5, done"),
        "{report}"
    );
    assert!(report.contains("Q(s, down) is -52.500000; expected -75.000000"), "{report}");
    assert!(report.contains("hint: it bootstrapped from the next state at the end of the run"), "{report}");
}

#[test]
fn the_grader_names_each_usual_mistake() {
    // the example agent with one change each: the grader's hint names it
    let good = std::fs::read_to_string("examples/agents/q_learning.py").expect("the example");
    let dir = tempfile::tempdir().expect("dir");
    let cases = [
        (
            "q[s][a] += alpha * (r + gamma * future - q[s][a])",
            "q[s][a] += alpha * alpha * (r + gamma * future - q[s][a])",
            "q",
            "α is applied twice",
        ),
        (
            "q[s][a] += alpha * (r + gamma * future - q[s][a])",
            "q[s][a] += alpha * (r + future - q[s][a])",
            "q",
            "γ is missing",
        ),
        (
            "q[s][a] += alpha * (r + gamma * future - q[s][a])",
            "q[s][a] += alpha * (r + gamma * future)",
            "q",
            "forgets to subtract the old value",
        ),
        ("q[s][a] += alpha * (r + gamma * future - q[s][a])", "q[s][a] = r + gamma * future", "q", "α is missing"),
        (
            "q[s][a] += alpha * (r + gamma * future - q[s][a])",
            "q[s][a] += alpha * (r + gamma * future - q[s][a]); q[s][a] += alpha * (r + gamma * future - q[s][a])",
            "q",
            "the update is applied twice",
        ),
        (
            "q[s][a] += alpha * (r + gamma * future - q[s][a])",
            "q[s][a] += alpha * (r + gamma * gamma * future - q[s][a])",
            "q",
            "γ is applied twice",
        ),
        (
            "future = 0.0 if msg[\"done\"] else max(q[s2])",
            "future = 0.0 if msg[\"done\"] else max(q[s])",
            "q",
            "bootstraps from the state it left",
        ),
        // ε kept from start, not read from each act: caught at ε 0 (issue 45)
        (
            "            epsilon = msg.get(\"epsilon\", epsilon)\n",
            "",
            "q",
            "at ε 0 a move was not the greedy one: is ε read from each act message, not kept from start?",
        ),
        // the first of equal moves, always: caught where the agent's table ties
        (
            "    return rng.choice([a for a in range(4) if row[a] == best])",
            "    return [a for a in range(4) if row[a] == best][0]",
            "q",
            "among equal best moves the choice must be at random",
        ),
        // graded as SARSA or expected SARSA, the Q-learning update bootstraps from the max
        ("q[s][a] += alpha", "q[s][a] += alpha", "sarsa", "SARSA uses Q(s′, a′) of the next action taken"),
        ("q[s][a] += alpha", "q[s][a] += alpha", "expected-sarsa", "expected SARSA uses the ε-greedy mean"),
        // SARSA that bootstraps at the end, from a next move of its own (none is sent there)
        (
            "future = 0.0 if msg[\"done\"] else max(q[s2])",
            "future = q[s2][msg[\"next_action\"] if \"next_action\" in msg else choose(q[s2], epsilon, rng)]",
            "sarsa",
            "it bootstrapped from the next state at the end of the run",
        ),
        // a SARSA agent graded as Q-learning: the README promises the hint
        (
            "future = 0.0 if msg[\"done\"] else max(q[s2])",
            "future = 0.0 if msg[\"done\"] else q[s2][msg[\"next_action\"] if \"next_action\" in msg else 0]",
            "q",
            "it bootstraps from the next action's value: Q-learning uses max Q(s′, ·)",
        ),
        // expected SARSA whose exploring part averages the three other moves, not all four
        (
            "future = 0.0 if msg[\"done\"] else max(q[s2])",
            "future = 0.0 if msg[\"done\"] else (1 - epsilon) * max(q[s2]) + epsilon * (sum(q[s2]) - max(q[s2])) / 3",
            "expected-sarsa",
            "the exploring part's mean is over the other three moves",
        ),
    ];
    for (k, (from, to, learner, hint)) in cases.iter().enumerate() {
        assert!(good.contains(from));
        let path = dir.path().join(format!("agent{k}.py"));
        std::fs::write(&path, good.replace(from, to)).expect("write");
        let cmd = format!("python3 {}", path.display());
        let out = qmaze(&["grade", "--agent", &cmd, "--learner", learner, "--maze", "open"]);
        let report = text(&out.stdout);
        assert_eq!(out.status.code(), Some(1), "{report}{}", text(&out.stderr));
        assert!(report.contains(hint), "{hint}:\n{report}");
    }
}

#[test]
fn the_grader_says_not_testable_where_its_reference_does_not_converge() {
    // exits: Q-learning itself does not converge on every seed; a correct agent is not failed
    let out = qmaze(&["grade", "--agent", "python3 examples/agents/q_learning.py", "--maze", "exits", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}{}", text(&out.stdout), text(&out.stderr));
    let g: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(g["passed"], true);
    let c = &g["parts"][2];
    assert_eq!((c["testable"].as_bool(), c["score"].as_str()), (Some(false), Some("n/a")), "{c}");
    assert!(c["details"][0].as_str().is_some_and(|d| d.starts_with("not testable on exits")), "{c}");
}

#[test]
fn a_correct_agent_with_its_own_random_seed_passes_every_grading() {
    // the example agent drawing from an unseeded generator: each grading sees other draws
    // (QMAZE_GRADE_RUNS sets how many; 200 for the issue's check, 10 in `cargo test`)
    let runs: usize = std::env::var("QMAZE_GRADE_RUNS").ok().and_then(|v| v.parse().ok()).unwrap_or(10);
    let good = std::fs::read_to_string("examples/agents/q_learning.py").expect("the example");
    assert!(good.contains("rng.seed(msg[\"seed\"])"));
    let dir = tempfile::tempdir().expect("dir");
    let path = dir.path().join("unseeded.py");
    std::fs::write(&path, good.replace("rng.seed(msg[\"seed\"])", "pass")).expect("write");
    let cmd = format!("python3 {}", path.display());
    let mut greedy = std::collections::HashSet::new();
    for _ in 0..runs {
        let out = qmaze(&["grade", "--agent", &cmd]);
        let report = text(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{report}");
        greedy.insert(report.lines().find(|l| l.contains("ε 0.2: greedy")).unwrap_or_default().to_owned());
    }
    assert!(runs < 3 || greedy.len() > 1, "the gradings saw other draws: {greedy:?}");
}

#[test]
fn part_b_fails_a_correct_agent_at_most_one_time_in_a_million() {
    // the band of each measured round holds at least 1 − 1e-6 / 4 of a binomial on each side
    use qmaze::agent::grade::binomial_band;
    let (lo, hi) = binomial_band(10_000, 0.85, 0.5e-6);
    assert!(lo < 8500 && hi > 8500 && hi - lo < 400, "{lo}–{hi}");
    // the old 3 σ band (±107) failed a correct agent about one time in 385
    assert!(8500 - lo > 150 && hi - 8500 > 150, "{lo}–{hi}");
    // a small case summed by hand: binomial(10, 0.5), tails of at most 0.05 each
    // (P(X ≤ 1) = 11/1024 ≈ 0.0107, P(X ≤ 2) = 56/1024 ≈ 0.0547)
    assert_eq!(binomial_band(10, 0.5, 0.1), (2, 8));
}

#[test]
fn part_c_fails_a_correct_agent_at_most_one_time_in_a_million_as_the_readme_says() {
    use qmaze::agent::grade::{ATTEMPTS, Reference, WITHIN};
    use qmaze::learn::Algorithm;
    let open = qmaze::maze::presets::named("open");
    for learner in [Algorithm::Q, Algorithm::Sarsa, Algorithm::ExpectedSarsa] {
        let bar = Reference::of(&open, learner);
        assert!(bar.missed() <= bar.episodes.len() - WITHIN, "{learner:?}: {}", bar.missed());
        assert!(bar.false_fail() <= 1e-6, "{learner:?}: {} over {ATTEMPTS} attempts", bar.false_fail());
        // the bound is the share's, not the misses' own (0 of 1 000 is not a chance of 0)
        assert!(bar.miss_share() > 0.002, "{learner:?}: {}", bar.miss_share());
        if learner == Algorithm::Q {
            let mut e: Vec<u64> = bar.episodes.iter().flatten().copied().collect();
            e.sort_unstable();
            let (limit, median) = (bar.limit.expect("testable"), e[e.len() / 2]);
            let share = format!("at most {:.2} % of attempts", 100.0 * bar.miss_share());
            let readme = std::fs::read_to_string("README.md").expect("README");
            let says = format!("({} on `open` for Q-learning, whose median is {median})", qmaze::live::grouped(limit));
            assert!(
                readme.contains(&says) && readme.contains(&share.replace(" of attempts", " of attempts on `open`")),
                "README: {says}, {share}"
            );
        }
    }
}

#[test]
fn part_c_says_when_every_attempt_was_the_same_run() {
    // an agent with a seed of its own (not start's) repeats its run: with a limit no run
    // meets (one episode), three identical misses and a hint to seed from start
    use qmaze::agent::{AgentSpec, grade};
    let good = std::fs::read_to_string("examples/agents/q_learning.py").expect("the example");
    let dir = tempfile::tempdir().expect("dir");
    let fixed = dir.path().join("fixed.py");
    std::fs::write(&fixed, good.replace("rng.seed(msg[\"seed\"])", "rng.seed(7)")).expect("write");
    let open = qmaze::maze::presets::named("open");
    let bar = grade::Reference {
        learner: qmaze::learn::Algorithm::Q,
        episodes: vec![Some(1)],
        limit: Some(1),
        steps: 100_000,
    };
    let spec = |path: &std::path::Path| AgentSpec {
        command: format!("python3 {}", path.display()),
        timeout: Duration::from_secs(5),
        check: qmaze::learn::Algorithm::Q,
        deadline: None,
        memory: None,
    };
    let hint = |path: &std::path::Path| {
        let g = grade::grade_against(&spec(path), &open, &bar).expect("graded");
        assert!(!g.passed, "{g:?}");
        g.parts[2].details.iter().any(|d| d.contains("the attempts were the same run"))
    };
    assert!(hint(&fixed), "a fixed seed repeats its run");
    assert!(!hint(std::path::Path::new("examples/agents/q_learning.py")), "start's seed gives three runs");
}

#[test]
fn the_readme_and_the_homework_sheet_state_the_grader_s_own_bands() {
    // the bands the grader tests part (b) with, as both documents print them
    use qmaze::agent::grade::{FALSE_FAIL, binomial_band};
    let band = |n: u32, p: f64| {
        let (lo, hi) = binomial_band(n, p, FALSE_FAIL / 3.0);
        format!("{}–{}", qmaze::live::grouped(u64::from(lo)), qmaze::live::grouped(u64::from(hi)))
    };
    let (greedy, random) = (band(10_000, 1.0 - 0.2 + 0.2 / 4.0), band(2_000, 0.25));
    for doc in ["README.md", "lessons/homework-q-learning.md"] {
        let text = std::fs::read_to_string(doc).expect("the document");
        assert!(text.contains(&greedy) && text.contains(&random), "{doc}: {greedy} and {random}");
        assert!(text.contains("one time in a million") && !text.contains("3 σ of"), "{doc}");
    }
}

#[test]
fn the_rust_example_agent_passes_the_grade_too() {
    // `cargo test` builds the examples beside the tests: target/<profile>/examples/agent
    let exe = std::env::current_exe().expect("the test's path");
    let dir = exe.parent().and_then(std::path::Path::parent).expect("target/<profile>");
    let agent = dir.join("examples").join(if cfg!(windows) { "agent.exe" } else { "agent" });
    assert!(agent.exists(), "{} is built with the tests", agent.display());
    let out = qmaze(&["grade", "--agent", agent.to_str().expect("utf8"), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}{}", text(&out.stdout), text(&out.stderr));
}

#[test]
fn a_whole_class_is_graded_in_one_command_into_a_csv() {
    let class = tempfile::tempdir().expect("dir");
    let put = |name: &str, text: &str| std::fs::write(class.path().join(name), text).expect("write");
    put("alice.py", &std::fs::read_to_string("examples/agents/q_learning.py").expect("example"));
    put("bob.py", &std::fs::read_to_string("examples/agents/q_learning_buggy.py").expect("example"));
    put("carol.py", "import sys\nsys.exit(3)\n");
    put("erin.py", "import time\ntime.sleep(600)\n");
    put("notes.txt", "not a student\n");
    let dana = class.path().join("dana");
    std::fs::create_dir(&dana).expect("dir");
    std::fs::write(dana.join("agent.py"), std::fs::read_to_string("examples/agents/q_learning.py").expect("example"))
        .expect("write");
    std::fs::write(dana.join("agent.toml"), "command = \"python3 agent.py\"\n").expect("write");
    let csv = class.path().join("grades.csv");
    let dir = class.path().to_str().expect("utf8");
    let out = qmaze(&["grade", "--class", dir, "--agent-timeout", "1", "--out", csv.to_str().expect("utf8")]);
    let table = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "every student graded, whatever the grades: {table}{}", text(&out.stderr));
    assert!(table.contains("5 students: 2 pass, 1 do not, 2 could not be graded"), "{table}");
    let rows = std::fs::read_to_string(&csv).expect("the csv");
    let lines: Vec<&str> = rows.lines().collect();
    assert_eq!(lines[0], "student,a,b,c,passed,first mismatch,hint");
    assert_eq!(lines.len(), 6, "{rows}");
    assert!(lines[1].starts_with("alice.py,22/22,1/1,1/1,yes,"), "{rows}");
    assert!(lines[2].starts_with("bob.py,21/22,") && lines[2].contains("bootstrapped from the next state"), "{rows}");
    assert!(lines[3].starts_with("carol.py,error,error,error,error,") && lines[3].contains("exited"), "{rows}");
    assert!(lines[4].starts_with("dana,22/22,1/1,1/1,yes"), "{rows}");
    assert!(lines[5].starts_with("erin.py,error") && lines[5].contains("did not answer"), "{rows}");
    // the same as JSON, a row a student
    let json = qmaze(&["grade", "--class", dir, "--agent-timeout", "1", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).expect("json");
    assert_eq!(v.as_array().map(Vec::len), Some(5));
    assert_eq!(v[0]["grade"]["passed"], true);
    assert!(v[2]["error"].is_string());
    // written again: said as every command says it
    assert!(text(&out.stderr).contains("grades written to") && !text(&out.stderr).contains("replaced"));
    let again = qmaze(&["grade", "--class", dir, "--agent-timeout", "1", "--out", csv.to_str().expect("utf8")]);
    assert!(text(&again.stderr).contains("(it replaced the file that was there)"), "{}", text(&again.stderr));
}

#[test]
fn a_student_who_takes_too_much_memory_or_starts_many_processes_affects_no_one_else() {
    // one asks for 3 GiB under --agent-memory 256M: an allocation error, its own row; one
    // starts 30 sleepers and hangs: its row, and nothing it started outlives the grade
    let class = tempfile::tempdir().expect("dir");
    let put = |name: &str, text: &str| std::fs::write(class.path().join(name), text).expect("write");
    put("alice.py", &std::fs::read_to_string("examples/agents/q_learning.py").expect("example"));
    put("hog.py", "b = bytearray(3 << 30)\nprint('{}')\n");
    let marker = format!("{}.{}", 600 + std::process::id() % 100, std::process::id());
    put(
        "many.py",
        &format!(
            "import subprocess, time\nfor _ in range(30):\n    subprocess.Popen(['sleep', '{marker}'])\ntime.sleep(600)\n"
        ),
    );
    let dir = class.path().to_str().expect("utf8");
    let out = qmaze(&["grade", "--class", dir, "--agent-timeout", "1", "--agent-memory", "256M", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let row = |k: usize| (v[k]["student"].as_str().unwrap_or_default(), v[k]["error"].as_str().unwrap_or_default());
    assert_eq!((row(0).0, v[0]["grade"]["passed"].as_bool()), ("alice.py", Some(true)), "{v}");
    assert!(row(1).0 == "hog.py" && row(1).1.contains("MemoryError"), "{v}");
    assert!(row(2).0 == "many.py" && row(2).1.contains("did not answer"), "{v}");
    let left = Command::new("pgrep").args(["-f", &format!("sleep {marker}")]).output().expect("pgrep");
    assert!(text(&left.stdout).trim().is_empty(), "still running: {}", text(&left.stdout));
}

#[test]
fn a_grade_whose_part_fails_ends_in_seconds_saying_why() {
    let good = std::fs::read_to_string("examples/agents/q_learning.py").expect("the example");
    let dir = tempfile::tempdir().expect("dir");
    let choose = "choose(q[msg[\"state\"]], epsilon, rng)";
    let next = "choose(q[s2], msg.get(\"epsilon\", epsilon), rng)";
    assert!(good.contains(choose) && good.contains(next));
    // always up: part (b) fails and part (c) is not run (it ran 10 minutes saying nothing)
    let up = dir.path().join("up.py");
    std::fs::write(&up, good.replace(choose, "0").replace(next, "0")).expect("write");
    let out = qmaze(&["grade", "--agent", &format!("python3 {}", up.display()), "--json"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let g: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(g["parts"][1]["passed"], false);
    let c = &g["parts"][2];
    assert_eq!(c["passed"], false);
    assert!(c["details"][0].as_str().is_some_and(|d| d.starts_with("not run: part (b) failed")), "{c}");
    // right on the script's 3 × 3 maze, always up on a larger one: part (c) stops at its
    // step limit (each episode ran to its cap of 51 200 steps until the episode limit)
    let big = dir.path().join("up_on_big.py");
    let wrong = |c: &str| format!("(0 if len(q) > 9 else {c})");
    std::fs::write(&big, good.replace(choose, &wrong(choose)).replace(next, &wrong(next))).expect("write");
    let out = qmaze(&["grade", "--agent", &format!("python3 {}", big.display()), "--json"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let g: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!((g["parts"][0]["passed"].as_bool(), g["parts"][1]["passed"].as_bool()), (Some(true), Some(true)), "{g}");
    let c = g["parts"][2]["details"].to_string();
    assert!(c.contains("steps (2 × the most such a run took)") && c.contains("did not converge on open in"), "{c}");
    assert!(c.contains("attempt 3:") && !c.contains("the same run"), "three attempts, stuck each time: {c}");
    assert!(c.contains("steps (by episode"), "stopped by its steps, not its episodes: {c}");
}

#[test]
fn a_grade_ends_at_its_time_limit_however_slowly_the_agent_answers() {
    // each answer just under the timeout: 17 000 of them took hours; the grade stops at its limit
    let good = std::fs::read_to_string("examples/agents/q_learning.py").expect("the example");
    let dir = tempfile::tempdir().expect("dir");
    let slow = dir.path().join("slow.py");
    let answer = "        sys.stdout.write(answer + \"\\n\")";
    assert!(good.contains(answer));
    let patched = good.replace(answer, &format!("        __import__(\"time\").sleep(0.05)\n{answer}"));
    std::fs::write(&slow, patched).expect("write");
    let start = Instant::now();
    let out = qmaze(&["grade", "--agent", &format!("python3 {}", slow.display()), "--time-limit", "2"]);
    let took = start.elapsed();
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("the grade's time limit of 2 s (--time-limit) ran out while the agent answered"),
        "{}",
        text(&out.stderr)
    );
    assert!(took < Duration::from_secs(20), "it stopped near its limit: {took:?}");
}
