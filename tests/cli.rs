//! The `qmaze` binary as users and scripts drive it: exit codes, messages, the JSON contract.

use std::path::Path;
use std::process::{Command, Output};

fn qmaze(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qmaze")).args(args).output().expect("runs")
}

fn text(o: &[u8]) -> String {
    String::from_utf8_lossy(o).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", text(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

/// A fresh folder of the test's own, removed when dropped.
fn dir(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("qmaze-cli-{name}-")).tempdir().expect("a temporary folder")
}

#[test]
fn check_summarises_good_files_and_locates_bad_ones() {
    let good = qmaze(&["check", "mazes/open.toml", "close"]);
    assert_eq!(good.status.code(), Some(0));
    let out = text(&good.stdout);
    assert!(out.contains("mazes/open.toml: ok: 16 x 16, 33 walls") && out.contains("shortest 30 moves"), "{out}");
    // a windy world's turns are not counted: none said (never a sentinel)
    let windy = text(&qmaze(&["check", "windy"]).stdout);
    assert!(windy.contains("shortest 15 moves, 70 states") && !windy.contains("fewest turns"), "{windy}");
    let bad = qmaze(&["check", "mazes/open.toml", "tests/invalid_mazes/unknown-char.toml"]);
    assert_eq!(bad.status.code(), Some(2), "one bad file fails the check");
    assert!(text(&bad.stdout).contains("tests/invalid_mazes/unknown-char.toml:4:3: unknown character 'x'"));
}

#[test]
fn train_json_has_the_contract_fields_and_is_deterministic() {
    let args = [
        "train",
        "--maze",
        "close",
        "--algorithm",
        "improved",
        "--alpha",
        "0.3",
        "--gamma",
        "0.8",
        "--epsilon",
        "0.1",
        "--seed",
        "7",
        "--max-episodes",
        "3000",
        "--json",
    ];
    let mut a = json(&qmaze(&args));
    let mut b = json(&qmaze(&args));
    for key in [
        "converged",
        "episodes",
        "steps",
        "backups",
        "wall_ms",
        "path_length",
        "shortest_length",
        "turns",
        "fewest_turns",
        "smoothness",
        "alpha",
        "gamma",
        "epsilon",
        "seed",
        "algorithm",
    ] {
        assert!(a.get(key).is_some(), "missing {key}");
    }
    assert_eq!(a["converged"], true);
    assert_eq!(a["algorithm"], "improved");
    assert_eq!(a["seed"], 7);
    assert_eq!(a["alpha"], 0.3);
    assert!(a["backups"].as_u64() > a["steps"].as_u64(), "planning adds backups");
    assert!(a["improved"].as_str().is_some_and(|s| s.contains("γ′")), "the rule is in the output");
    a.as_object_mut().expect("object").remove("wall_ms");
    b.as_object_mut().expect("object").remove("wall_ms");
    assert_eq!(a, b, "same seed and inputs, same JSON but the time");
}

#[test]
fn readable_summary_names_the_result() {
    let o = qmaze(&["train", "--maze", "random", "--seed", "3"]);
    assert!(o.status.success());
    let s = text(&o.stdout);
    assert!(s.contains("q on random: converged after") && s.contains("smoothness:"), "{s}");
}

#[test]
fn out_of_range_parameters_name_the_range() {
    for (flag, value, range) in [
        ("--alpha", "1.5", "(0, 1]"),
        ("--alpha", "0", "(0, 1]"),
        ("--gamma", "-0.1", "[0, 1]"),
        ("--epsilon", "2", "[0, 1]"),
        ("--lambda", "2", "[0, 1]"),
    ] {
        let o = qmaze(&["train", flag, value]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        assert!(text(&o.stderr).contains(range), "{flag} {value}: {}", text(&o.stderr));
    }
    let o = qmaze(&["train", "--algorithm", "dqn"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr)
            .contains("use q, improved, sarsa, expected-sarsa, double-q, q-lambda, sarsa-lambda, dyna-q or agent")
    );
    // the four learners a course compares are there by their names
    for name in ["expected-sarsa", "double-q", "q-lambda", "sarsa-lambda"] {
        let o = qmaze(&["train", "--algorithm", name, "--json"]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", text(&o.stderr));
        assert!(text(&o.stdout).contains(&format!("\"algorithm\":\"{name}\"")), "{name}");
    }
}

#[test]
fn an_unreachable_target_is_reported_at_its_cell() {
    let o = qmaze(&["train", "--maze", "tests/invalid_mazes/unreachable.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).starts_with("tests/invalid_mazes/unreachable.toml:5:3: the target at (2, 2) cannot be reached")
    );
}

#[test]
fn saved_tables_drive_the_operational_stage() {
    let tmp = dir("operate");
    let d = tmp.path();
    let q = d.join("open.q");
    let q = q.to_str().expect("utf-8");
    assert!(qmaze(&["train", "--maze", "open", "--save-q", q, "--json"]).status.success());
    let same = json(&qmaze(&["operate", "--maze", "open", "--q", q, "--json"]));
    assert_eq!(same["reached"], true);
    assert_eq!(same["steps"], 30, "the shortest path");
    assert_eq!(same["path"].as_array().map(Vec::len), Some(31));
    let harder = json(&qmaze(&["operate", "--maze", "moving-obstacles", "--q", q, "--seed", "2", "--json"]));
    assert!(harder.get("collisions").is_some() && harder.get("waits").is_some());
    let other = qmaze(&["operate", "--maze", "moving-target", "--q", q]);
    assert_eq!(other.status.code(), Some(2));
    assert!(
        text(&other.stderr).contains("the Q-table is for a 16 x 16 maze with 1 target cell(s)"),
        "{}",
        text(&other.stderr)
    );
    std::fs::write(d.join("junk.q"), b"not a table").expect("write");
    let junk = qmaze(&["operate", "--q", d.join("junk.q").to_str().expect("utf-8")]);
    assert_eq!(junk.status.code(), Some(2));
    assert!(text(&junk.stderr).contains("not a qmaze Q-table file"));
}

#[test]
fn generated_mazes_check_clean() {
    let tmp = dir("generate");
    let d = tmp.path();
    for args in [
        vec!["generate", "--size", "20x10", "--obstacles", "40", "--seed", "5"],
        vec!["generate", "--kind", "perfect", "--size", "21x21"],
    ] {
        let o = qmaze(&args);
        assert!(o.status.success());
        let f = d.join("g.toml");
        std::fs::write(&f, &o.stdout).expect("write");
        assert!(qmaze(&["check", f.to_str().expect("utf-8")]).status.success(), "{}", text(&o.stdout));
    }
    assert_eq!(qmaze(&["generate", "--size", "0x4"]).status.code(), Some(2));
}

#[test]
fn without_a_terminal_the_screen_refuses_clearly_and_help_lists_the_commands() {
    let o = qmaze(&[]);
    assert_eq!(o.status.code(), Some(2), "no terminal in tests");
    assert!(text(&o.stderr).contains("the live screen needs a terminal"), "{}", text(&o.stderr));
    let o = qmaze(&["tui", "--maze", "close", "--alpha", "3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("alpha must be in (0, 1]"), "options are checked before the terminal");
    let help = text(&qmaze(&["--help"]).stdout);
    for cmd in ["tui", "check", "train", "operate", "generate", "mazes"] {
        assert!(help.contains(cmd), "{cmd}");
    }
    let m = text(&qmaze(&["mazes"]).stdout);
    for name in ["open", "close", "random", "zigzag-close", "zigzag-open", "trap", "moving-target"] {
        assert!(m.contains(name), "{name}");
    }
    assert!(Path::new(env!("CARGO_BIN_EXE_qmaze")).exists());
}

#[test]
fn sweeps_parse_back_the_same_in_csv_and_json_with_any_number_of_jobs() {
    let args = [
        "sweep",
        "--maze",
        "close",
        "--alphas",
        "0.3,1",
        "--gammas",
        "0.5,0.8",
        "--seeds",
        "3",
        "--max-episodes",
        "500",
    ];
    let run = |format: &str, jobs: &str| {
        let mut a = args.to_vec();
        a.extend(["--format", format, "--jobs", jobs]);
        let o = qmaze(&a);
        assert!(o.status.success(), "{}", text(&o.stderr));
        text(&o.stdout)
    };
    let csv = run("csv", "1");
    let rows: Vec<Vec<String>> = csv.lines().skip(1).map(|l| l.split(',').map(str::to_owned).collect()).collect();
    assert_eq!(rows.len(), 4, "one line per cell");
    let json: serde_json::Value = serde_json::from_str(&run("json", "2")).expect("json");
    let cells = json["cells"].as_array().expect("cells");
    for (row, cell) in rows.iter().zip(cells) {
        // every number but the wall time, in both formats, from 1 and from 2 jobs
        assert_eq!(row[0].parse::<f64>().ok(), cell["alpha"].as_f64());
        assert_eq!(row[1].parse::<f64>().ok(), cell["gamma"].as_f64());
        assert_eq!(row[3].parse::<f64>().ok(), cell["converged"].as_f64());
        assert_eq!(row[4].parse::<u64>().ok(), cell["episodes"].as_u64());
        assert_eq!(row[7].parse::<u64>().ok(), cell["steps"].as_u64());
        assert_eq!(row[10].parse::<u64>().ok(), cell["backups"].as_u64());
        assert_eq!(Some(row[12].as_str()), cell["smoothness"].as_str());
    }
    let table = run("table", "2");
    assert!(table.lines().nth(1).is_some_and(|l| l.contains("0.3") && l.contains('1')), "columns are α: {table}");
    assert!(run("markdown", "1").contains("|---"));
    let bad = qmaze(&["sweep", "--alphas", "0.5,1.5"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("alpha must be in (0, 1], got 1.5"));
}

#[test]
#[allow(clippy::too_many_lines, reason = "one report read top to bottom, a check for each part")]
fn the_paper_report_names_every_table_and_cell_of_the_paper() {
    let tmp = dir("paper");
    let d = tmp.path();
    let out = d.join("report.md");
    let o = qmaze(&["paper", "--seeds", "1", "--max-steps", "20000", "--out", out.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let report = std::fs::read_to_string(&out).expect("written");
    // the files checked before the work are the files written
    let written: std::collections::BTreeSet<_> =
        std::fs::read_dir(d).expect("dir").map(|e| e.expect("entry").path()).collect();
    let planned: std::collections::BTreeSet<_> = qmaze::paper::report::planned_files(&out).into_iter().collect();
    assert_eq!(written, planned, "every file written was checked first, and only those");
    for t in qmaze::paper::tables() {
        assert!(report.contains(&format!("## {}: {} ({} obstacles)", t.name, t.maze, t.obstacles)), "{}", t.name);
        let section = report.split(&format!("## {}:", t.name)).nth(1).expect("section");
        let section = section.split("\n## ").next().unwrap_or_default();
        for (r, g) in t.gammas.iter().enumerate() {
            let rows: Vec<&str> = section.lines().filter(|l| l.starts_with(&format!("| γ {g} |"))).collect();
            assert_eq!(rows.len(), 2, "{} γ {g}: a row for Q and one for improved", t.name);
            for row in rows {
                let cells: Vec<&str> = row.split(" | ").skip(1).collect();
                assert_eq!(cells.len(), t.alphas.len(), "{} γ {g}", t.name);
                for (c, time) in t.times[r].iter().enumerate() {
                    assert!(
                        cells[c].trim_start().starts_with(&format!("{time} / ")),
                        "{} γ {g} α {}: {}",
                        t.name,
                        t.alphas[c],
                        cells[c]
                    );
                    let ours = cells[c].split(" / ").nth(1).unwrap_or_default().trim_end_matches(" |").trim();
                    let full = ours.contains(" ep, ") && ours.contains(" steps, ") && ours.contains(" ms");
                    assert!(ours == "no-convergence" || full, "our figures: {ours}");
                }
            }
        }
    }
    assert!(report.contains("**α = 1**") && report.contains("**The operational stage**"));
    // the settings, each table's times against the paper's, and a verdict for every claim
    assert!(report.contains("Settings: rewards `step-cost`") && report.contains("stopping rule `shortest`"));
    assert_eq!(report.matches("#### Times against the paper's").count(), 4, "one per table");
    assert_eq!(report.matches("Spearman ρ of the paper's times").count(), 8, "per table and learner");
    for claim in [
        "α = 1",
        "γ = 1",
        "γ = 0",
        "γ near 1 learns faster",
        "The α trend",
        "The fastest cells",
        "Smooth pairs",
        "Winding pairs",
        "Pairs without smoothing",
        "The prose labels",
        "Close (α 0.2, γ 0.8): winding and smooth",
        "Keep α and γ apart",
        "Smooth paths take less time",
        "Q faster in time",
        "Improved marginally faster",
        "Improved's path smoother",
        "Improved's path shorter",
        "Table 1 against Table 2",
    ] {
        let line = report.lines().find(|l| l.starts_with(&format!("- **{claim}** — verdict: **")));
        let line = line.unwrap_or_else(|| panic!("{claim}: no verdict"));
        let word = line.split("verdict: **").nth(1).and_then(|r| r.split("**").next()).unwrap_or_default();
        assert!(["agree", "disagree", "not testable", "stated"].contains(&word), "{claim}: {word}");
    }
    // one seed is one timing a cell: verdicts on time are judged on backups, and say so; the
    // winding labels and "shorter" need the stable rule; every prose label judged or named
    let verdict = |claim: &str| {
        let line = report.lines().find(|l| l.starts_with(&format!("- **{claim}** — verdict: **"))).expect("a verdict");
        line.to_owned()
    };
    for claim in ["Q faster in time", "Smooth paths take less time", "Improved marginally faster", "The fastest cells"]
    {
        assert!(
            verdict(claim).contains("judged on backups")
                && verdict(claim).contains("1 timings a cell are fewer than 5"),
            "{}",
            verdict(claim)
        );
    }
    assert!(
        verdict("Winding pairs").contains("verdict: **not testable**")
            && verdict("Winding pairs").contains("--until stable")
    );
    assert!(verdict("Improved's path shorter").contains("verdict: **not testable**"));
    assert!(verdict("The prose labels").contains("47 of 51 are judged"), "{}", verdict("The prose labels"));
    assert!(report.contains("Each verdict is under `step-cost / shortest` only; `--fit` gives each"));
    // the environments drawn, and a path of each table on its maze
    for name in qmaze::maze::presets::PAPER {
        let svg = std::fs::read_to_string(d.join(format!("report-env-{name}.svg"))).expect("drawn");
        let walls = qmaze::maze::presets::named(name).map_text().matches('#').count();
        assert_eq!(svg.matches(r#"class="wall""#).count(), walls, "{name}: a square per wall");
    }
    for t in qmaze::paper::tables() {
        let tag = t.name.to_lowercase().replace(' ', "");
        let svg = std::fs::read_to_string(d.join(format!("report-path-{tag}.svg"))).expect("a path drawn");
        let line = report.lines().find(|l| l.starts_with(&format!("- {}, {}, α ", t.name, t.maze))).expect("its line");
        if let Some(moves) =
            line.split(": ").nth(1).and_then(|r| r.split(" moves").next()).and_then(|m| m.parse::<usize>().ok())
        {
            let points =
                svg.split(r#"class="path" points=""#).nth(1).and_then(|r| r.split('"').next()).expect("the path");
            assert_eq!(points.split(' ').count(), moves + 1, "{}: a point per cell of the path", t.name);
        }
        assert!(report.contains(&format!("](report-path-{tag}.svg)")));
    }
    // improved's parts one at a time: 8 combinations on each of open, close and random
    let parts = report.split("## Improved Q-learning's parts, one at a time").nth(1).expect("the ablation");
    let parts = parts.split("\n## ").next().unwrap_or_default();
    for maze in ["open", "close", "random"] {
        assert_eq!(parts.lines().filter(|l| l.starts_with(&format!("| {maze} | "))).count(), 8, "{maze}");
    }
    assert!(parts.contains("the shaping weight is"), "{parts}");
    // the second stage: a row for each learner in each paper maze and its harder world
    let stage = report.split("## The operational stage").nth(1).expect("the operational stage's section");
    for (maze, world) in qmaze::operate::experiment::WORLDS {
        for w in [maze, world] {
            for learner in ["q", "improved", "potential"] {
                let row = stage.lines().find(|l| {
                    let cells: Vec<&str> = l.split('|').map(str::trim).collect();
                    cells.get(1..4) == Some(&[*maze, *w, learner][..])
                });
                let row = row.unwrap_or_else(|| panic!("{maze} in {w}, {learner}: a row"));
                assert_eq!(row.split('|').nth(4).map(str::trim), Some("1"), "one run a seed: {row}");
            }
        }
    }
    for t in qmaze::paper::tables() {
        for tag in ["q", "improved"] {
            let name = format!("report-{}-{tag}.svg", t.name.to_lowercase().replace(' ', ""));
            assert!(report.contains(&format!("]({name})")), "the report links {name}");
            let svg = std::fs::read_to_string(d.join(&name)).expect("the heatmap is written beside the report");
            assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
            assert_eq!(svg.matches("<rect").count(), t.alphas.len() * t.gammas.len(), "{name}: a square per cell");
        }
    }
}

#[test]
fn edit_refuses_a_broken_file_with_its_location_and_a_bad_size_with_the_range() {
    let bad = qmaze(&["edit", "tests/invalid_mazes/bad-period.toml"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = text(&bad.stderr);
    assert!(err.starts_with("tests/invalid_mazes/bad-period.toml:10:10: period must be"), "{err}");
    let size = qmaze(&["edit", "new.toml", "--size", "0x16"]);
    assert_eq!(size.status.code(), Some(2));
    assert!(text(&size.stderr).contains("each side is 1 to 1024 (the limit is 1024 x 1024)"), "{}", text(&size.stderr));
    // one rule for a size everywhere: 1 x 5 is a maze for edit as for generate, 1 x 1 for neither
    let thin = qmaze(&["edit", "thin.toml", "--size", "1x5"]);
    assert!(text(&thin.stderr).contains("needs a terminal"), "the size is taken: {}", text(&thin.stderr));
    assert!(qmaze(&["generate", "--size", "1x5", "--obstacles", "0"]).status.success());
    for cmd in [&["edit", "one.toml", "--size", "1x1"][..], &["generate", "--size", "1x1"][..]] {
        let out = qmaze(cmd);
        assert_eq!(out.status.code(), Some(2), "{cmd:?}");
        assert!(text(&out.stderr).contains("1 x 1 cells: each side is 1 to 1024"), "{cmd:?}: {}", text(&out.stderr));
    }
    // a replay's size is a screen's, and says so in a screen's words
    let screen = qmaze(&["replay", "--episode", "1", "--size", "1x1", "--out", "x.cast"]);
    assert_eq!(screen.status.code(), Some(2));
    assert!(text(&screen.stderr).contains("--size must be from 80x24 to 400x200, got 1x1"), "{}", text(&screen.stderr));
    // a good file, but no terminal: it says so and writes nothing
    let tmp = dir("edit");
    let d = tmp.path();
    let file = d.join("new.toml");
    let none = qmaze(&["edit", &file.to_string_lossy(), "--size", "8x8"]);
    assert_eq!(none.status.code(), Some(2));
    assert!(text(&none.stderr).contains("needs a terminal"));
    assert!(!file.exists());
}

#[test]
fn train_writes_the_curve_as_csv_that_parses_back_to_the_run() {
    let tmp = dir("curve");
    let d = tmp.path();
    let file = d.join("curve.csv");
    let args = ["train", "--maze", "close", "--alpha", "0.3", "--gamma", "0.8", "--seed", "4", "--json"];
    let plain = json(&qmaze(&args));
    let with_csv = json(&qmaze(&[&args[..], &["--curve-csv", &file.to_string_lossy()]].concat()));
    for field in ["episodes", "steps", "backups", "path_length", "converged"] {
        assert_eq!(plain[field], with_csv[field], "{field}: writing the curve changes nothing");
    }
    let rows = qmaze::curve::parse(&std::fs::read_to_string(&file).expect("written")).expect("parses");
    assert_eq!(rows.len() as u64, plain["episodes"].as_u64().expect("episodes"));
    assert_eq!(rows.iter().map(|r| r.steps).sum::<u64>(), plain["steps"].as_u64().expect("steps"));
    assert!(rows.iter().enumerate().all(|(i, r)| r.episode == i as u64 + 1 && r.alpha == 0.3 && r.gamma == 0.8));
    // the same run in the library gives the same numbers, bit for bit
    let maze = qmaze::maze::presets::named("close");
    let params = qmaze::learn::Params { alpha: 0.3, gamma: 0.8, ..qmaze::learn::Params::default() };
    let mut again = Vec::new();
    qmaze::train::Trainer::new(&maze, params, 4).expect("world").train_each(|s, p| {
        again.push(qmaze::curve::Row::of(s, p));
        true
    });
    assert_eq!(rows, again);
    // --export is the same option
    let out =
        qmaze(&["train", "--maze", "close", "--max-episodes", "3", "--export", &d.join("e.csv").to_string_lossy()]);
    assert!(out.status.success());
    assert_eq!(std::fs::read_to_string(d.join("e.csv")).expect("written").lines().count(), 4);
}

#[test]
fn two_rates_are_for_the_comparison_only() {
    let two = qmaze(&["train", "--alpha", "0.3,0.5"]);
    assert_eq!(two.status.code(), Some(2));
    assert!(
        text(&two.stderr).contains("two values are for the two sides of `qmaze tui --compare`"),
        "{}",
        text(&two.stderr)
    );
    let bad = qmaze(&["tui", "--compare", "q,improved", "--alpha", "0.3,1.5"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("alpha"), "{}", text(&bad.stderr));
    let one = qmaze(&["tui", "--compare", "q"]);
    assert_eq!(one.status.code(), Some(2));
    assert!(text(&one.stderr).contains("name two learners"), "{}", text(&one.stderr));
    // well formed: it gets as far as wanting a terminal
    let ok = qmaze(&["tui", "--compare", "q,sarsa", "--alpha", "0.3,0.5", "--gamma", "0.8"]);
    assert_eq!(ok.status.code(), Some(2));
    assert!(text(&ok.stderr).contains("needs a terminal"), "{}", text(&ok.stderr));
    let op = qmaze(&["operate", "--maze", "open", "--q", "nowhere.q", "--learn-alpha", "0.5"]);
    assert!(!text(&op.stderr).contains("panicked"), "{}", text(&op.stderr));
}

#[test]
#[cfg(unix)]
fn a_failed_save_names_the_file_and_the_reason_and_replaces_no_device() {
    let train = |to: &str| qmaze(&["train", "--maze", "open", "--max-episodes", "3", "--save-q", to]);
    let out = train("/nonexistent-qmaze-dir/run.q");
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("cannot save the Q-table"), "{err}");
    assert!(
        err.contains("/nonexistent-qmaze-dir/run.q") && err.contains("No such file"),
        "the file and the reason: {err}"
    );
    let out = train("/dev/null");
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("not a regular file"), "{}", text(&out.stderr));
    assert!(
        std::os::unix::fs::FileTypeExt::is_char_device(&std::fs::metadata("/dev/null").expect("there").file_type()),
        "still the device"
    );
}

#[test]
fn the_paper_digest_the_readme_and_the_library_cite_is_there() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README");
    let lib = std::fs::read_to_string(root.join("src/lib.rs")).expect("lib.rs");
    assert!(readme.contains("`PAPER.md`") && lib.contains("`PAPER.md`"), "both cite it");
    let paper = std::fs::read_to_string(root.join("PAPER.md")).expect("PAPER.md at the top level");
    for part in ["## What the paper describes", "## What it measured", "## How qmaze reads what the paper leaves open"]
    {
        assert!(paper.contains(part), "PAPER.md has {part:?}");
    }
}

/// Runs qmaze with a deadline: a read that waits on a FIFO would hang; it must not.
fn qmaze_within(args: &[&str], secs: u64) -> Output {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_qmaze"))
        .args(args)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("qmaze runs");
    let start = std::time::Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed().as_secs() >= secs {
            let _ = child.kill();
            panic!("qmaze {args:?} hung for {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

#[test]
#[cfg(unix)]
fn fifos_devices_and_huge_files_are_refused_at_once() {
    let tmp = dir("reads");
    let d = tmp.path();
    let fifo = d.join("maze.toml");
    let _ = std::fs::remove_file(&fifo);
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().expect("mkfifo").success());
    let f = fifo.to_string_lossy().into_owned();
    let keys = d.join("keys.toml");
    let _ = std::fs::remove_file(&keys);
    assert!(std::process::Command::new("mkfifo").arg(&keys).status().expect("mkfifo").success());
    let huge = d.join("huge.toml");
    std::fs::File::create(&huge).expect("file").set_len(9 << 20).expect("sparse");
    let h = huge.to_string_lossy().into_owned();
    let k = keys.to_string_lossy().into_owned();
    for args in [
        vec!["check", f.as_str()],
        vec!["train", "--maze", f.as_str()],
        vec!["check", "/dev/zero"],
        vec!["train", "--maze", "open", "--max-episodes", "2", "--save-q", "/dev/null"],
        vec!["tui", "--lesson", f.as_str()],
        vec!["tui", "--keys", k.as_str()],
        vec!["operate", "--maze", "open", "--q", f.as_str()],
        vec!["check", h.as_str()],
    ] {
        let out = qmaze_within(&args, 10);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        // check reports on stdout, the others on stderr
        let err = text(&out.stderr) + &text(&out.stdout);
        assert!(err.contains("not a regular file") || err.contains("over the limit"), "{args:?}: {err}");
    }
    let err = text(&qmaze_within(&["check", h.as_str()], 10).stdout);
    assert!(err.contains("over the limit of 8388608 bytes"), "a maze file is at most 8 MiB: {err}");
    // each kind of file has a limit near what it can need: a keys file 64 KiB, a lesson 1 MiB
    let big_keys = d.join("big-keys.toml");
    std::fs::write(&big_keys, format!("[keys]\n#{}\n", "x".repeat(70 << 10))).expect("write");
    let err = text(&qmaze_within(&["tui", "--keys", big_keys.to_str().expect("utf-8")], 10).stderr);
    assert!(err.contains("over the limit of 65536 bytes"), "{err}");
    let big_lesson = d.join("big-lesson.toml");
    std::fs::write(&big_lesson, format!("title = \"t\"\n#{}\n", "x".repeat(2 << 20))).expect("write");
    let err = text(&qmaze_within(&["tui", "--lesson", big_lesson.to_str().expect("utf-8")], 10).stderr);
    assert!(err.contains("over the limit of 1048576 bytes"), "{err}");
}

#[test]
fn a_tiny_q_table_claiming_a_huge_shape_is_an_error_not_a_panic() {
    let tmp = dir("qtable");
    let d = tmp.path();
    let file = d.join("huge.q");
    let mut bytes = b"QMAZE-Q\0".to_vec();
    for v in [1u32, 1 << 20, 1 << 20, 1 << 19] {
        bytes.extend(v.to_le_bytes());
    }
    bytes.extend((1u64 << 59).to_le_bytes());
    std::fs::write(&file, &bytes).expect("write");
    let out = qmaze_within(&["operate", "--maze", "open", "--q", &file.to_string_lossy()], 10);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(!text(&out.stderr).contains("panicked"), "{}", text(&out.stderr));
}

#[test]
fn a_closed_output_ends_quietly_not_with_a_panic() {
    for args in [
        &["train", "--maze", "open", "--json"][..],
        &["mazes"][..],
        &["generate", "--size", "8x8", "--obstacles", "5"][..],
    ] {
        // a pipe whose reader has gone before qmaze starts (as `| head -c0` would be)
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_qmaze"))
            .args(args)
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .expect("qmaze runs");
        assert_eq!(out.status.code(), Some(141), "{args:?}: {}", text(&out.stderr));
        assert!(!text(&out.stderr).contains("panicked"), "{args:?}: {}", text(&out.stderr));
    }
}

#[test]
fn output_paths_are_checked_before_the_training_not_after() {
    // γ 0 never converges: trained to its budget, this would run for minutes
    let long =
        ["train", "--maze", "open", "--gamma", "0", "--max-episodes", "100000000", "--max-steps", "100000000000"];
    for (flag, what) in [("--save-q", "cannot save the Q-table to"), ("--curve-csv", "cannot write")] {
        let args: Vec<&str> = long.iter().copied().chain([flag, "/nonexistent-qmaze-dir/out"]).collect();
        let out = qmaze_within(&args, 10);
        assert_eq!(out.status.code(), Some(2));
        assert!(text(&out.stderr).contains(what), "{flag}: {}", text(&out.stderr));
    }
    let out = qmaze_within(&["paper", "--out", "/nonexistent-qmaze-dir/report.md"], 10);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
}

#[test]
fn a_huge_jobs_count_is_capped_and_said() {
    let out = qmaze_within(
        &["sweep", "--maze", "open", "--alphas", "0.5", "--gammas", "0.9", "--seeds", "2", "--jobs", "100000"],
        20,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("--jobs 100000:") && text(&out.stderr).contains("threads do the work"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn a_small_file_cannot_spell_out_a_huge_route() {
    let tmp = dir("route");
    let d = tmp.path();
    let file = d.join("long-route.toml");
    // 1024 x 1024, one obstacle patrolling 3000 times between opposite corners: 12 M cells
    let row = ".".repeat(1024);
    let mut map: Vec<String> = vec![row.clone(); 1024];
    map[0].replace_range(0..1, "S");
    map[1023].replace_range(1023..1024, "G");
    let corners: Vec<String> =
        (0..3000).map(|k| if k % 2 == 0 { "[1, 1]".into() } else { "[1022, 1022]".into() }).collect();
    let text = format!(
        "map = '''\n{}\n'''\n\n[[obstacle]]\nmotion = \"patrol\"\npath = [{}]\n",
        map.join("\n"),
        corners.join(", ")
    );
    std::fs::write(&file, text).expect("write");
    let out = qmaze_within(&["check", &file.to_string_lossy()], 20);
    assert_eq!(out.status.code(), Some(2));
    let said = text_of(&out);
    assert!(said.contains("over the limit of 4194304 cells"), "{said}");
    assert!(said.contains("long-route.toml:1028:1"), "located at the obstacle: {said}");
}

fn text_of(out: &Output) -> String {
    text(&out.stdout) + &text(&out.stderr)
}

#[test]
fn the_step_budget_binds_inside_an_episode() {
    let tmp = dir("budget");
    let d = tmp.path();
    let file = d.join("empty.toml");
    let maze = qmaze(&["generate", "--size", "256x256", "--obstacles", "0"]);
    std::fs::write(&file, &maze.stdout).expect("write");
    for budget in ["1", "10", "1000"] {
        let out = qmaze_within(&["train", "--maze", &file.to_string_lossy(), "--max-steps", budget, "--json"], 20);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        assert_eq!(v["steps"].as_u64().map(|s| s.to_string()).as_deref(), Some(budget), "{v}");
    }
}

#[test]
fn an_interrupted_curve_export_leaves_no_file_behind() {
    let tmp = dir("interrupt");
    let d = tmp.path();
    let file = d.join("curves.csv");
    // γ 0 never converges: this would run for minutes
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_qmaze"))
        .args(["train", "--maze", "open", "--gamma", "0", "--max-episodes", "100000000", "--max-steps", "100000000000"])
        .arg("--curve-csv")
        .arg(&file)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("qmaze runs");
    // once its file aside is there, the export is under way (and the handlers are in place)
    let start = std::time::Instant::now();
    while std::fs::read_dir(d).expect("dir").next().is_none() {
        assert!(start.elapsed().as_secs() < 20, "the export never started");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(
        std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill").success()
    );
    let out = child.wait_with_output().expect("output");
    assert_eq!(out.status.code(), Some(130), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("was not written"), "{}", text(&out.stderr));
    let left: Vec<_> = std::fs::read_dir(d).expect("dir").filter_map(Result::ok).map(|e| e.file_name()).collect();
    assert!(left.is_empty(), "nothing left behind: {left:?}");
}

#[test]
fn a_full_device_is_an_error_with_its_reason_not_a_panic() {
    for args in [&["mazes"][..], &["train", "--maze", "open", "--json"][..]] {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_qmaze"))
            .args(args)
            .stdout(full)
            .stderr(std::process::Stdio::piped())
            .output()
            .expect("qmaze runs");
        let err = text(&out.stderr);
        assert!(!out.status.success() && out.status.code() != Some(101), "{args:?}: {:?}", out.status);
        assert!(err.contains("No space left on device") && !err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn train_takes_a_reward_reading_and_a_stopping_rule_and_says_which() {
    let run = |extra: &[&str]| {
        // seed 2: under sparse rewards this run settles on a 32-move path (the shortest is 30)
        let mut args = vec!["train", "--maze", "open", "--gamma", "0.8", "--seed", "2", "--json"];
        args.extend_from_slice(extra);
        let o = qmaze(&args);
        assert!(o.status.success(), "{}", text(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).expect("json")
    };
    let plain = run(&[]);
    assert_eq!((plain["rewards"].as_str(), plain["until"].as_str()), (Some("step-cost"), Some("shortest")));
    assert_eq!(plain["stable_episodes"], 10);
    let sparse = run(&["--rewards", "sparse", "--until", "stable", "--max-episodes", "2000"]);
    assert_eq!((sparse["rewards"].as_str(), sparse["until"].as_str()), (Some("sparse"), Some("stable")));
    assert_eq!(sparse["smoothness"], "winding", "{sparse}");
    assert_eq!((sparse["stable"].as_bool(), sparse["converged"].as_bool()), (Some(true), Some(false)));
    let o = qmaze(&["train", "--rewards", "dense"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("use step-cost or sparse"), "{}", text(&o.stderr));
}

#[test]
fn sweep_shards_merge_into_the_table_one_machine_prints() {
    let tmp = dir("shards");
    let d = tmp.path();
    let sweep = ["sweep", "--maze", "close", "--alphas", "0.3,0.6,1", "--gammas", "0.8,0.99", "--seeds", "2"];
    let strip = |mut v: serde_json::Value| {
        for c in v["cells"].as_array_mut().expect("cells") {
            c["wall_ms"] = serde_json::Value::Null;
        }
        v
    };
    let whole = qmaze(&[&sweep[..], &["--format", "json"]].concat());
    assert!(whole.status.success(), "{}", text(&whole.stderr));
    let mut files = Vec::new();
    for i in [3, 1, 2] {
        let shard = format!("{i}/3");
        let o = qmaze(&[&sweep[..], &["--format", "json", "--shard", &shard]].concat());
        assert!(o.status.success(), "{}", text(&o.stderr));
        let v = json(&o);
        assert_eq!(v["cells"].as_array().map(Vec::len), Some(2), "6 cells in 3 shards");
        assert_eq!(v["shard"], serde_json::json!([i, 3]));
        let f = d.join(format!("shard{i}.json"));
        std::fs::write(&f, &o.stdout).expect("write");
        files.push(f.to_str().expect("utf-8").to_owned());
    }
    let merged = qmaze(
        &[&["sweep", "merge"], &files.iter().map(String::as_str).collect::<Vec<_>>()[..], &["--format", "json"]]
            .concat(),
    );
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    assert_eq!(strip(json(&merged)), strip(json(&whole)), "the merged sweep is the single-machine one");
    // the table too, but for nothing: it shows no times
    let table = qmaze(&[&["sweep", "merge"], &files.iter().map(String::as_str).collect::<Vec<_>>()[..]].concat());
    assert_eq!(text(&table.stdout), text(&qmaze(&sweep).stdout));
    // a shard missing, or given twice, is named
    let two = qmaze(&["sweep", "merge", &files[0], &files[1]]);
    assert_eq!(two.status.code(), Some(2), "bad input");
    assert!(text(&two.stderr).contains("2 of 6 cells missing"), "{}", text(&two.stderr));
    let twice = qmaze(&["sweep", "merge", &files[0], &files[0], &files[1], &files[2]]);
    assert!(text(&twice.stderr).contains("is given twice"), "{}", text(&twice.stderr));
    let table_shard = qmaze(&[&sweep[..], &["--shard", "1/3"]].concat());
    assert!(text(&table_shard.stderr).contains("add --format json"), "{}", text(&table_shard.stderr));
    // a shard run with another budget is not of this sweep, and the setting is named
    let other = qmaze(&[&sweep[..], &["--format", "json", "--shard", "3/3", "--max-episodes", "500"]].concat());
    let f = d.join("other.json");
    std::fs::write(&f, &other.stdout).expect("write");
    let mixed = qmaze(&["sweep", "merge", &files[1], &files[2], f.to_str().expect("utf-8")]);
    assert_eq!(mixed.status.code(), Some(2));
    assert!(
        text(&mixed.stderr).contains("with max_episodes 500") && text(&mixed.stderr).contains("2000"),
        "{}",
        text(&mixed.stderr)
    );
    // numbers that cannot be are refused, each at its cell or place
    let good = std::fs::read_to_string(&files[0]).expect("read");
    for (what, from, to, says) in [
        ("a share of 7.5", r#""converged":"#, r#""converged":7.5,"was":"#, "a share outside [0, 1]"),
        ("a place 5 of 3", r#""shard":["#, r#""shard":[5,3],"was":["#, "is not I/N"),
        ("a place 0 of 0", r#""shard":["#, r#""shard":[0,0],"was":["#, "is not I/N"),
        ("a range backwards", r#""episodes_range":["#, r#""episodes_range":[500,1],"was":["#, "runs backwards"),
    ] {
        let broken = good.replacen(from, to, 1);
        assert_ne!(broken, good, "{what}: the shard was changed");
        let f = d.join("broken.json");
        std::fs::write(&f, broken).expect("write");
        let o = qmaze(&["sweep", "merge", f.to_str().expect("utf-8"), &files[1], &files[2]]);
        assert_eq!(o.status.code(), Some(2), "{what}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains(says), "{what}: {}", text(&o.stderr));
    }
}

#[test]
fn paper_fit_tries_every_reading_and_reruns_the_report_with_the_best() {
    let tmp = dir("paper-fit");
    let d = tmp.path();
    let out = d.join("fit.md");
    let o = qmaze(&["paper", "--fit", "--seeds", "1", "--max-steps", "20000", "--out", out.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let report = std::fs::read_to_string(&out).expect("written");
    let section = report.split("## Which reading fits the paper").nth(1).expect("the fit section");
    let rows: Vec<&str> =
        section.lines().filter(|l| l.starts_with("| step-cost |") || l.starts_with("| sparse |")).collect();
    assert_eq!(rows.len(), 4, "2 readings x 2 rules: {section}");
    let best = section.split("**Best reading: `--rewards ").nth(1).expect("a best reading");
    let (rewards, rest) = best.split_once(" --until ").expect("both named");
    let until = rest.split('`').next().unwrap_or_default();
    // the best row has the highest mean rho, and the report says it ran with it
    let mean = |row: &str| row.trim_end_matches(" |").rsplit("| ").next().and_then(|v| v.trim().parse::<f64>().ok());
    let best_row = rows.iter().find(|r| r.starts_with(&format!("| {rewards} | {until} |"))).expect("its row");
    assert!(rows.iter().all(|r| mean(r) <= mean(best_row)), "{rows:#?}");
    assert!(
        report.contains(&format!("Settings: rewards `{rewards}`"))
            && report.contains(&format!("stopping rule `{until}`"))
    );
    // each verdict says whether it depends on the reading; the winding pairs can only be judged
    // under the stable rule, so theirs always does
    let claims = report.split("## The paper's conclusions, checked").nth(1).expect("the claims");
    let verdicts: Vec<&str> =
        claims.lines().filter(|l| l.contains(" — verdict: **") && !l.contains("**stated**")).collect();
    assert!(verdicts.len() >= 15, "{claims}");
    for v in &verdicts {
        assert!(
            v.contains("The same verdict under every reading.") || v.contains("The verdict depends on the reading: "),
            "{v}"
        );
    }
    let winding = verdicts.iter().find(|l| l.starts_with("- **Winding pairs**")).expect("winding");
    assert!(winding.contains("not testable under step-cost / shortest, sparse / shortest"), "{winding}");
    let both = qmaze(&["paper", "--fit", "--rewards", "sparse"]);
    assert_eq!(both.status.code(), Some(2), "--fit chooses the reading itself");
}

/// Spearman's ρ with mean ranks for ties (a second implementation, to check the report's).
fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let ranks = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .map(|a| {
                let below = v.iter().filter(|b| *b < a).count() as f64;
                let equal = v.iter().filter(|b| *b == a).count() as f64;
                below + f64::midpoint(equal, 1.0)
            })
            .collect()
    };
    let (rx, ry) = (ranks(x), ranks(y));
    let n = x.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let cov: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - mx) * (b - my)).sum();
    let vx: f64 = rx.iter().map(|a| (a - mx).powi(2)).sum();
    let vy: f64 = ry.iter().map(|b| (b - my).powi(2)).sum();
    cov / (vx * vy).sqrt()
}

#[test]
fn the_reports_correlations_match_its_own_csv_and_its_charts_are_drawn() {
    let tmp = dir("paper-csv");
    let d = tmp.path();
    let out = d.join("r.md");
    let o = qmaze(&["paper", "--seeds", "2", "--max-steps", "40000", "--out", out.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let report = std::fs::read_to_string(&out).expect("written");
    let mut checked = 0;
    for t in qmaze::paper::tables() {
        let tag = t.name.to_lowercase().replace(' ', "");
        let csv = std::fs::read_to_string(d.join(format!("r-{tag}-q.csv"))).expect("the CSV beside the report");
        let rows: Vec<Vec<String>> = csv.lines().skip(1).map(|l| l.split(',').map(str::to_owned).collect()).collect();
        assert_eq!(rows.len(), t.alphas.len() * t.gammas.len(), "{}", t.name);
        let comparable: Vec<&Vec<String>> =
            rows.iter().filter(|r| !r[2].is_empty() && r[5].parse::<f64>().expect("share") >= 0.5).collect();
        let pts: Vec<(f64, f64)> =
            comparable.iter().map(|r| (r[2].parse().expect("seconds"), r[4].parse().expect("episodes"))).collect();
        let mut ratios: Vec<f64> = comparable
            .iter()
            .map(|r| r[2].parse::<f64>().expect("seconds") / (r[3].parse::<f64>().expect("ms") / 1000.0))
            .collect();
        ratios.sort_by(f64::total_cmp);
        let section = report.split(&format!("## {}:", t.name)).nth(1).expect("section");
        let line = section.lines().find(|l| l.starts_with("- Q-learning, ")).expect("the times line");
        assert!(line.contains(&format!("{} cells compared", pts.len())), "{line}");
        if let Some(m) = ratios.get(ratios.len() / 2) {
            assert!(line.contains(&format!("median {m:.0}×")), "{}: median ratio {m:.0}: {line}", t.name);
        }
        let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().copied().unzip();
        let rho = spearman(&x, &y);
        let said = line.split("with our episodes ").nth(1).and_then(|r| r.split(';').next()).expect("ρ with episodes");
        if rho.is_finite() {
            assert_eq!(said, format!("{rho:+.2}"), "{}: {line}", t.name);
            checked += 1;
        }
        let chart = std::fs::read_to_string(d.join(format!("r-{tag}-time.svg"))).expect("the chart");
        assert!(chart.starts_with("<svg") && chart.trim_end().ends_with("</svg>"));
        assert_eq!(chart.matches("<polyline").count(), 2 * t.alphas.len(), "a line per α in each panel");
        assert!(report.contains(&format!("](r-{tag}-time.svg)")), "the report shows the chart");
    }
    assert!(checked >= 3, "most tables have a ρ to check: {checked}");
}

#[test]
fn solve_prints_the_optimal_values_policy_and_sweeps() {
    let o = qmaze(&["solve", "--maze", "close", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v = json(&o);
    for field in ["sweeps", "value_start", "path_length", "shortest_length", "policy"] {
        assert!(v.get(field).is_some(), "{field}");
    }
    assert_eq!(v["path_length"], v["shortest_length"], "the optimal policy is a shortest path");
    let policy: Vec<&str> = v["policy"].as_array().expect("rows").iter().map(|r| r.as_str().expect("text")).collect();
    assert_eq!(policy.len(), 16);
    let maze = qmaze::maze::presets::named("close");
    assert_eq!(
        policy.concat().matches('#').count(),
        maze.map_text().matches('#').count(),
        "walls where the map has them"
    );
    // with no step cost and no discount every cell is worth the goal: no way to choose
    let flat = json(&qmaze(&["solve", "--maze", "open", "--rewards", "sparse", "--gamma", "1", "--json"]));
    assert_eq!(flat["value_start"], 100.0);
    assert!(flat["path_length"].is_null(), "{flat}");
    let moving = qmaze(&["solve", "--maze", "moving-obstacles"]);
    assert_eq!(moving.status.code(), Some(2));
    assert!(text(&moving.stderr).contains("nothing moves"), "{}", text(&moving.stderr));
}

#[test]
fn check_plays_a_lesson_and_names_a_claim_that_does_not_hold() {
    let o = qmaze(&["check", "lessons/discount-gamma.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    let out = text(&o.stdout);
    assert!(out.contains("4 claims, 4 hold") && out.contains("ok   episode 400: greedy_path_length = 36"), "{out}");
    // the same lesson claiming what the run does not show
    let dir = tempfile::tempdir().expect("dir");
    let wrong = std::fs::read_to_string("lessons/discount-gamma.toml").expect("lesson").replace(
        "expect = { converged_within = 400, greedy_path_length = 36 }",
        "expect = { converged_within = 400, greedy_path_length = 30 }",
    );
    let path = dir.path().join("wrong.toml");
    std::fs::write(&path, wrong).expect("write");
    let o = qmaze(&["check", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    let out = text(&o.stdout);
    assert!(out.contains("FAIL episode 400: greedy_path_length = 30 (the run shows greedy_path_length = 36)"), "{out}");
    // a claim it does not know is refused at its place
    std::fs::write(&path, "title = \"t\"\nmaze = \"open\"\n[[at]]\nepisode = 5\nexpect = { path = 3 }\n")
        .expect("write");
    let o = qmaze(&["check", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stdout).contains("wrong.toml:5:"), "{}", text(&o.stdout));
}

#[test]
fn check_on_seeds_gives_each_claims_hold_rate_and_fails_one_of_a_single_seed() {
    // every shipped lesson's claims hold on 9 in 10 of seeds 1-10 and of 11-20, which most
    // were not written on
    let lessons: Vec<String> = std::fs::read_dir("lessons")
        .expect("lessons")
        .filter_map(Result::ok)
        .map(|e| e.path().display().to_string())
        .filter(|p| std::path::Path::new(p).extension().is_some_and(|e| e == "toml") && !p.ends_with("hazard.toml"))
        .collect();
    for seeds in ["1-10", "11-20"] {
        let mut args = vec!["check", "--seeds", seeds];
        args.extend(lessons.iter().map(String::as_str));
        let o = qmaze(&args);
        assert_eq!(o.status.code(), Some(0), "seeds {seeds}: {}", text(&o.stdout));
        let out = text(&o.stdout);
        assert!(out.contains(&format!("on seeds {seeds}")) && out.contains(" 10/10 episode "), "{out}");
    }
    // a claim of one seed's own number fails on ten; marked seed_only it is checked on its seed
    let dir = tempfile::tempdir().expect("dir");
    let lesson = "title = \"t\"\nmaze = \"open\"\nseed = 1\n[params]\nalpha = 0.3\ngamma = 0.8\n[[at]]\nepisode = 400\npause = true\nexpect = { converged_at = 278 }\n";
    let path = dir.path().join("one.toml");
    std::fs::write(&path, lesson).expect("write");
    let o = qmaze(&["check", "--seeds", "1-10", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("FAIL  1/10 episode 400: converged_at = 278"), "{}", text(&o.stdout));
    std::fs::write(&path, lesson.replace("converged_at = 278", "converged_at = 278, seed_only = true")).expect("write");
    let o = qmaze(&["check", "--seeds", "1-10", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("ok   seed 1 only episode 400: converged_at = 278"), "{}", text(&o.stdout));
    let o = qmaze(&["check", "--seeds", "10-1", path.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("seeds are a range"), "{}", text(&o.stderr));
}

/// The `(cell, move)` of every arrow of a `render` figure.
fn arrows_of(svg: &str) -> Vec<((u32, u32), usize)> {
    let doc = roxmltree::Document::parse(svg).expect("the figure parses as XML");
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("arrow"))
        .map(|n| {
            let (x, y) = n.attribute("data-cell").and_then(|c| c.split_once(',')).expect("data-cell");
            let m = n.attribute("data-move").and_then(|m| m.parse().ok()).expect("data-move");
            ((x.parse().expect("x"), y.parse().expect("y")), m)
        })
        .collect()
}

#[test]
fn render_draws_the_greedy_policy_of_the_table_and_the_same_picture_for_the_same_seed() {
    let dir = tempfile::tempdir().expect("dir");
    let (q, fig, again) = (dir.path().join("run.q"), dir.path().join("fig.svg"), dir.path().join("again.svg"));
    let path = |p: &std::path::Path| p.to_str().expect("utf-8").to_owned();
    let o = qmaze(&["train", "--maze", "close", "--seed", "3", "--save-q", &path(&q), "--render", &path(&fig)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("figure written to"), "{}", text(&o.stdout));
    let o = qmaze(&["render", "--maze", "close", "--q", &path(&q), "--out", &path(&again), "--title", "x"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let (first, second) =
        (std::fs::read_to_string(&fig).expect("fig"), std::fs::read_to_string(&again).expect("again"));
    // the arrows equal the greedy policy of the table, cell by cell
    let maze = qmaze::maze::presets::named("close");
    let world = qmaze::world::World::new(&maze).expect("world");
    let table = qmaze::qfile::load(&q, &world).expect("the table");
    let arrows = arrows_of(&first);
    assert!(arrows.len() > 100, "{}", arrows.len());
    for ((x, y), m) in &arrows {
        let cell = maze.index(qmaze::maze::Pos::new(*x, *y));
        assert_eq!(*m, table.best(cell), "({x}, {y})");
    }
    assert_eq!(arrows_of(&second), arrows, "render draws what train --render drew");
    assert!(first.contains(r#"class="path""#), "the greedy path, converged");
    // the same seed, the same picture
    let o = qmaze(&["train", "--maze", "close", "--seed", "3", "--render", &path(&again)]);
    assert!(text(&o.stdout).contains("(it replaced the file that was there)"), "{}", text(&o.stdout));
    assert_eq!(std::fs::read_to_string(&again).expect("again"), first);
    // four values a cell
    let o = qmaze(&["render", "--maze", "close", "--q", &path(&q), "--out", &path(&fig), "--four-values"]);
    assert_eq!(o.status.code(), Some(0));
    let four = std::fs::read_to_string(&fig).expect("fig");
    let free = (0..maze.cells()).filter(|&i| !maze.is_wall(maze.pos(i)) && maze.pos(i) != maze.target.start()).count();
    assert_eq!(four.matches(r#"class="value""#).count(), 4 * free, "four values on every free cell");
    assert!(!four.contains(r#"class="arrow""#));
}

#[test]
fn train_plot_draws_the_csvs_rows() {
    let dir = tempfile::tempdir().expect("dir");
    let (csv, plot) = (dir.path().join("c.csv"), dir.path().join("c.svg"));
    let p = |p: &std::path::Path| p.to_str().expect("utf-8").to_owned();
    let o = qmaze(&["train", "--maze", "open", "--curve-csv", &p(&csv), "--plot", &p(&plot)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("curves written to"), "{}", text(&o.stdout));
    let rows = qmaze::curve::parse(&std::fs::read_to_string(&csv).expect("csv")).expect("parses");
    let svg = std::fs::read_to_string(&plot).expect("svg");
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let curves: Vec<_> = doc.descendants().filter(|n| n.attribute("class") == Some("curve")).collect();
    assert_eq!(curves.len(), 3, "steps, return, max |ΔQ|");
    for c in curves {
        assert_eq!(c.attribute("points").expect("points").split(' ').count(), rows.len(), "a point a row");
    }
}

#[test]
fn replay_records_an_episode_and_refuses_what_it_cannot() {
    let dir = tempfile::tempdir().expect("dir");
    let cast = dir.path().join("ep.cast");
    let p = |p: &std::path::Path| p.to_str().expect("utf-8").to_owned();
    let o = qmaze(&["replay", "--maze", "cliff", "--episode", "60", "--out", &p(&cast)]);
    if text(&o.stderr).contains("built without the terminal app") {
        return; // a build without the tui feature has no screens to record
    }
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let recorded = std::fs::read_to_string(&cast).expect("the recording");
    let frames = recorded.lines().count() - 1;
    assert!(text(&o.stdout).starts_with(&format!("{frames} frames of episode 60 written to")), "{}", text(&o.stdout));
    for (args, why) in [
        (vec!["--episode", "3", "--out", "x.txt"], "--out must end in .cast"),
        (vec!["--episode", "30000", "--out", "x.cast"], "past the run's budget"),
        (vec!["--episode", "3", "--out", "x.cast", "--size", "40x10"], "--size must be from 80x24"),
        (vec!["--episode", "3", "--out", "x.cast", "--fps", "0"], "--fps must be in"),
    ] {
        let mut all = vec!["replay", "--maze", "cliff"];
        all.extend(args);
        let o = qmaze(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        assert!(text(&o.stderr).contains(why), "{all:?}: {}", text(&o.stderr));
    }
    // an episode past the frame limit is refused by its length, before a frame is drawn, for a
    // cast as for an SVG (a cast drew 2 000 frames first: 70 s on 1024 × 1024), and nothing is left
    let big = dir.path().join("big.toml");
    let made = qmaze(&["generate", "--size", "200x200", "--obstacles", "0"]);
    std::fs::write(&big, &made.stdout).expect("write");
    for out in ["long.cast", "long.svg"] {
        let o = qmaze(&["replay", "--maze", &p(&big), "--episode", "1", "--out", &p(&dir.path().join(out))]);
        assert_eq!(o.status.code(), Some(2), "{out}");
        assert!(text(&o.stderr).contains("episode 1 runs past 2000 steps"), "{out}: {}", text(&o.stderr));
        assert!(!dir.path().join(out).exists(), "{out}");
    }
}

#[test]
fn negative_numbers_reach_their_range_message() {
    for (args, says) in [
        (vec!["train", "--slip", "-1"], "[0, 1]"),
        (vec!["train", "--seed", "-1"], "the seed is a whole number from 0 to 18446744073709551615"),
        (vec!["operate", "--seed", "-3"], "the seed is a whole number"),
        (vec!["generate", "--seed", "-2"], "the seed is a whole number"),
        (vec!["solve", "--slip", "-0.5"], "[0, 1]"),
        // whole numbers: negative, zero, fractions and past the type get the range (they got
        // the argument parser's "unexpected argument '-5' found" or "0 is not in 1..18446…")
        (vec!["train", "--max-episodes", "-5"], "a whole number from 1 to 18446744073709551615 is wanted, got -5"),
        (vec!["train", "--max-episodes", "0"], "a whole number from 1 to 18446744073709551615 is wanted, got 0"),
        (vec!["replay", "--episode", "-1", "--out", "x.cast"], "a whole number from 1 to 1000000 is wanted, got -1"),
        (vec!["operate", "--patience", "-1"], "a whole number from 0 to 1000000 is wanted, got -1"),
        (vec!["generate", "--obstacles", "2.5"], "a whole number from 0 to 1073741824 is wanted, got 2.5"),
        (vec!["sweep", "--jobs", "-2"], "a whole number from 0 to 18446744073709551615 is wanted, got -2"),
        (vec!["solve", "--tolerance", "-1e300"], "--tolerance must be a number ≥ 0, got -1e300"),
        (
            vec!["replay", "--episode", "1", "--out", "x.cast", "--fps", "1e300"],
            "--fps must be in [0.1, 1000], got 1e300",
        ),
    ] {
        let out = qmaze(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says) && !err.contains("unexpected argument"), "{args:?}: {err}");
    }
}

#[test]
fn a_309_digit_number_is_not_repeated_whole() {
    let huge = "9".repeat(309);
    for args in
        [vec!["train", "--alpha", &huge], vec!["train", "--max-episodes", &huge], vec!["train", "--seed", &huge]]
    {
        let out = qmaze(&args);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.len() < 400 && err.contains(&format!("{}…", "9".repeat(24))), "{args:?}: {err}");
    }
}

#[test]
fn an_output_that_is_an_input_or_another_output_is_refused_before_the_work() {
    let tmp = dir("distinct");
    let d = tmp.path();
    let maze = d.join("m.toml");
    std::fs::write(&maze, "map = '''\nS.\n.G\n'''\n").expect("write");
    let m = maze.to_str().expect("utf-8");
    let out = qmaze(&["train", "--maze", m, "--curve-csv", m]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--curve-csv") && err.contains("--maze") && err.contains("is read"), "{err}");
    assert_eq!(std::fs::read_to_string(&maze).expect("read"), "map = '''\nS.\n.G\n'''\n", "the maze is untouched");
    let q = d.join("out.bin");
    let q = q.to_str().expect("utf-8");
    let out = qmaze(&["train", "--maze", "open", "--save-q", q, "--plot", q]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--plot") && err.contains("--save-q") && err.contains("is written"), "{err}");
    assert!(!std::path::Path::new(q).exists(), "nothing written");
}

#[test]
fn a_bad_value_is_found_at_its_own_line_and_a_cause_is_said_once() {
    let d = tempfile::tempdir().expect("dir");
    let lesson = d.path().join("l.toml");
    // a bad rate in [params] on line 6, and in a cue on line 10
    std::fs::write(&lesson, "title = \"t\"\nmaze = \"open\"\nseed = 1\n\n[params]\nalpha = 7\n").expect("write");
    let out = text(&qmaze(&["check", lesson.to_str().expect("utf-8")]).stdout);
    assert!(out.contains("l.toml:6:9: alpha must be in (0, 1]"), "{out}");
    std::fs::write(
        &lesson,
        "title = \"t\"\nmaze = \"open\"\n\n[[at]]\nepisode = 5\n\n[[at]]\nepisode = 9\nnote = \"n\"\ngamma = 3.0\n",
    )
    .expect("write");
    let out = text(&qmaze(&["check", lesson.to_str().expect("utf-8")]).stdout);
    assert!(out.contains("l.toml:10:9: gamma must be in [0, 1]"), "{out}");
    // a keys file's bad key on line 3
    let keys = d.path().join("k.toml");
    std::fs::write(&keys, "[keys]\nx = \"step\"\nctrl-ctrl-y = \"quit\"\n").expect("write");
    let err = text(&qmaze(&["tui", "--keys", keys.to_str().expect("utf-8")]).stderr);
    assert!(err.contains("k.toml:3:"), "{err}");
    // a missing Q-table: the file and its cause, once
    let missing = d.path().join("none.q");
    let err = text(&qmaze(&["operate", "--maze", "open", "--q", missing.to_str().expect("utf-8")]).stderr);
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    assert!(err.contains("none.q"), "{err}");
}

#[test]
fn a_built_in_name_wins_over_a_folder_or_file_of_that_name_unless_it_looks_like_a_path() {
    let d = tempfile::tempdir().expect("dir");
    std::fs::create_dir(d.path().join("cliff")).expect("a folder named like the built-in");
    let run = |arg: &str| {
        Command::new(env!("CARGO_BIN_EXE_qmaze")).args(["check", arg]).current_dir(d.path()).output().expect("runs")
    };
    let o = run("cliff");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("12 x 4"), "the built-in: {}", text(&o.stdout));
    let o = run("./cliff");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stdout).contains("not a regular file"), "a path is a path: {}", text(&o.stdout));
}

#[test]
fn a_step_cap_or_an_operational_budget_past_what_the_world_can_need_is_refused_at_once() {
    for args in [
        vec!["train", "--maze", "open", "--step-cap", "18446744073709551615"],
        vec!["operate", "--maze", "open", "--max-steps", "18446744073709551615"],
    ] {
        let o = qmaze_within(&args, 10);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains("at most 1000000 (1 000 a state, at least 1 000 000)"), "{}", text(&o.stderr));
    }
}

#[test]
fn a_lesson_is_known_by_its_title_even_when_a_value_would_stop_a_toml_table() {
    let d = tempfile::tempdir().expect("dir");
    let f = d.path().join("big-seed.toml");
    std::fs::write(&f, "title = \"t\"\nmaze = \"open\"\nseed = 18446744073709551615\n").expect("write");
    let o = qmaze(&["check", f.to_str().expect("utf-8")]);
    let out = text(&o.stdout);
    assert!(out.contains("lesson \"t\"") && !out.contains("unknown field `maze`"), "{out}");
}

#[test]
fn a_bad_value_in_a_lesson_or_a_keys_file_is_reported_at_its_own_line_and_a_cause_once() {
    let tmp = dir("located");
    let d = tmp.path();
    // the lesson's bad value is on line 6 (not the title's line that holds the word "slip")
    let lesson = d.join("slip.toml");
    std::fs::write(&lesson, "title = \"slip\"\nmaze = \"open\"\n\n[params]\nalgorithm = \"q\"\nslip = 2.0\n")
        .expect("write");
    let o = qmaze(&["check", lesson.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    let said = format!("{}{}", text(&o.stdout), text(&o.stderr));
    assert!(said.contains("slip.toml:6:") && said.contains("slip must be in [0, 1], got 2"), "{said}");
    // the same for a bad learner, in the parameters and in `compare`, under titles that name them
    for (name, body, line) in [
        ("algorithm", "title = \"algorithm\"\nmaze = \"open\"\n\n[params]\nalgorithm = \"fly\"\n", ":5:"),
        ("compare", "title = \"compare\"\nmaze = \"open\"\ncompare = [\"q\", \"fly\"]\n", ":3:"),
    ] {
        let file = d.join(format!("{name}.toml"));
        std::fs::write(&file, body).expect("write");
        let said = text(&qmaze(&["check", file.to_str().expect("utf-8")]).stdout);
        assert!(said.contains(&format!("{name}.toml{line}")) && said.contains("unknown algorithm \"fly\""), "{said}");
    }
    // the keys file's bad action is on line 7, under the section header of line 5
    let keys = d.join("keys.toml");
    std::fs::write(&keys, "[live]\nx = \"step\"\n\n\n[editor]\n\nw = \"fly\"\n").expect("write");
    let o = qmaze(&["tui", "--keys", keys.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    let said = format!("{}{}", text(&o.stdout), text(&o.stderr));
    assert!(said.contains("keys.toml:7:") && said.contains("unknown action \"fly\""), "{said}");
    // a missing Q-table: its cause said once
    let missing = d.join("missing.q");
    let o = qmaze(&["operate", "--maze", "open", "--q", missing.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    let said = format!("{}{}", text(&o.stdout), text(&o.stderr));
    assert_eq!(said.matches("No such file or directory").count(), 1, "{said}");
}

#[test]
#[cfg(target_os = "linux")]
fn a_standard_error_that_cannot_be_written_loses_its_lines_not_the_results() {
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
    // --jobs past the cores says so on standard error: that line is lost, the table is not
    let args = ["sweep", "-m", "open", "--alphas", "0.5", "--gammas", "0.9", "--seeds", "1", "--jobs", "64"];
    let out = Command::new(env!("CARGO_BIN_EXE_qmaze")).args(args).stderr(full()).output().expect("runs");
    assert!(out.status.success(), "no panic: {:?}", out.status);
    assert!(text(&out.stdout).contains("151 (100%)"), "the result is written: {}", text(&out.stdout));
    // a standard output that cannot be written is an error that says which
    let out = Command::new(env!("CARGO_BIN_EXE_qmaze"))
        .args(["train", "-m", "open", "--json"])
        .stdout(full())
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot write to standard output: No space left"), "{}", text(&out.stderr));
}

#[test]
fn generate_refuses_what_cannot_be_made_at_once_and_says_why() {
    // 19 tries of a million cells (it made 1 000: 77 s), about a second in release
    let dense = qmaze(&["generate", "--size", "1024x1024", "--obstacles", "900000"]);
    assert_eq!(dense.status.code(), Some(2));
    assert!(text(&dense.stderr).contains("random placements tried"), "{}", text(&dense.stderr));
    assert!(text(&dense.stderr).contains("(19 random placements tried"), "{}", text(&dense.stderr));
    let full = qmaze(&["generate", "--size", "4x4", "--obstacles", "10"]);
    assert!(text(&full.stderr).contains("10 walls do not fit on 4x4 with a path from corner to corner: at most 9"));
    let small = qmaze(&["generate", "--kind", "perfect", "--size", "2x1"]);
    assert_eq!(small.status.code(), Some(2), "it printed a 3 x 3 maze");
    assert!(text(&small.stderr).contains("a perfect maze needs at least 3x3 cells"), "{}", text(&small.stderr));
}

#[test]
#[cfg(unix)]
fn paper_checks_every_file_it_will_write_before_the_work() {
    use std::os::unix::fs::PermissionsExt as _;
    let tmp = dir("paper-side");
    let d = tmp.path();
    let out = d.join("report.md");
    // one side file of the last table, read-only: found before any run (it was found after
    // the whole rerun, with 24 of 25 files written)
    let side = d.join("report-table4-q.csv");
    std::fs::write(&side, "kept\n").expect("write");
    std::fs::set_permissions(&side, std::fs::Permissions::from_mode(0o444)).expect("chmod");
    let o = qmaze(&["paper", "--seeds", "1", "--out", out.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("report-table4-q.csv"), "names the file: {}", text(&o.stderr));
    let left: Vec<_> = std::fs::read_dir(d).expect("dir").map(|e| e.expect("entry").file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("report-table4-q.csv")], "nothing written");
    assert_eq!(std::fs::read_to_string(&side).expect("read"), "kept\n");
}

#[test]
fn render_and_operate_refuse_a_q_table_learned_on_another_maze_of_the_same_size() {
    let tmp = dir("q-other");
    let q = tmp.path().join("open.q");
    let q = q.to_str().expect("utf-8");
    assert!(qmaze(&["train", "-m", "open", "--max-episodes", "20", "--save-q", q]).status.success());
    let svg = tmp.path().join("f.svg");
    let ok = qmaze(&["render", "-m", "open", "--q", q, "--out", svg.to_str().expect("utf-8")]);
    assert!(ok.status.success(), "its own maze: {}", text(&ok.stderr));
    // close is 16 x 16 as open is: it drew open's values on close's walls without a word
    for cmd in [
        &["render", "-m", "close", "--q", q, "--out", svg.to_str().expect("utf-8")][..],
        &["operate", "-m", "close", "--q", q][..],
    ] {
        let out = qmaze(cmd);
        assert_eq!(out.status.code(), Some(2), "{cmd:?}");
        assert!(text(&out.stderr).contains("the Q-table was learned on another 16 x 16 maze"), "{}", text(&out.stderr));
    }
    // a larger maze's table is over open's size limit: its header says whose it is (it was
    // "it is 32 832 bytes, over the limit of 8232 bytes")
    let wide = tmp.path().join("wide.toml");
    std::fs::write(&wide, qmaze(&["generate", "--size", "32x32", "--obstacles", "0"]).stdout).expect("write");
    let wide_q = tmp.path().join("wide.q");
    let wide_q = wide_q.to_str().expect("utf-8");
    let trained = qmaze(&["train", "-m", wide.to_str().expect("utf-8"), "--max-episodes", "1", "--save-q", wide_q]);
    assert!(trained.status.success(), "{}", text(&trained.stderr));
    assert!(std::fs::metadata(wide_q).expect("saved").len() > 8232);
    let out = qmaze(&["operate", "-m", "open", "--q", wide_q]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("the Q-table is for a 32 x 32 maze"), "{}", text(&out.stderr));
    assert!(!text(&out.stderr).contains("over the limit"), "{}", text(&out.stderr));
}

#[test]
#[cfg(unix)]
fn a_file_name_that_is_not_utf8_gets_one_message_from_every_command() {
    use std::os::unix::ffi::OsStrExt as _;
    let name = std::ffi::OsStr::from_bytes(b"/tmp/\xff-qmaze.toml");
    // a maze, a list of files, the editor's file, an output, a lesson: all refused the same way
    // (train refused the maze, edit took it, --save-q wrote under it)
    for args in [&["train", "-m"][..], &["check"], &["edit"], &["train", "--save-q"], &["tui", "--lesson"]] {
        let out = Command::new(env!("CARGO_BIN_EXE_qmaze")).args(args).arg(name).output().expect("runs");
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(text(&out.stderr).contains("file names must be UTF-8 text"), "{args:?}: {}", text(&out.stderr));
    }
}

#[test]
#[cfg(target_os = "linux")]
fn a_closed_standard_output_is_an_error_and_the_files_are_still_written() {
    let tmp = dir("closed-out");
    let q = tmp.path().join("run.q");
    // `>&-` closes it: the runtime puts /dev/null there and every write vanished (exit 0)
    let out = Command::new("sh")
        .args(["-c", "exec \"$0\" train -m open --max-episodes 3 --json --save-q \"$1\" >&-"])
        .arg(env!("CARGO_BIN_EXE_qmaze"))
        .arg(&q)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot write to standard output: it was closed"), "{}", text(&out.stderr));
    assert!(q.is_file(), "the Q-table, computed before, is written");
    // `> /dev/null` is the user's choice: quiet, and exit 0
    let quiet = Command::new(env!("CARGO_BIN_EXE_qmaze"))
        .args(["train", "-m", "open", "--max-episodes", "3"])
        .stdout(std::process::Stdio::null())
        .status()
        .expect("runs");
    assert!(quiet.success());
}

#[test]
#[cfg(target_os = "linux")]
fn the_list_and_the_help_to_a_closed_or_full_output_say_so_and_exit_2() {
    // `mazes` exited 1 and `--help` 0 with nothing written (the README says 2)
    for args in [&["mazes"][..], &["--help"], &["train", "--help"], &["--version"]] {
        for redirect in [">&-", "> /dev/full"] {
            let out = Command::new("sh")
                .args(["-c", &format!("exec \"$0\" \"$@\" {redirect}")])
                .arg(env!("CARGO_BIN_EXE_qmaze"))
                .args(args)
                .output()
                .expect("runs");
            assert_eq!(out.status.code(), Some(2), "{args:?} {redirect}: {}", text(&out.stderr));
            assert!(text(&out.stderr).contains("cannot write"), "{args:?} {redirect}: {}", text(&out.stderr));
        }
    }
    let help = qmaze(&["--help"]);
    assert!(help.status.success() && text(&help.stdout).contains("Usage: qmaze"), "{}", text(&help.stdout));
    let bad = qmaze(&["--bogus"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("unexpected argument '--bogus'"), "{}", text(&bad.stderr));
}

#[test]
fn solve_answers_a_large_deterministic_maze_in_one_ordered_pass() {
    // 256 x 256 with walls: value iteration swept 3 232 times (18 s); ordered, one checking sweep
    let tmp = dir("solve-big");
    let file = tmp.path().join("big.toml");
    std::fs::write(&file, qmaze(&["generate", "--size", "256x256", "--obstacles", "6000", "--seed", "3"]).stdout)
        .expect("write");
    let out = qmaze(&["solve", "-m", file.to_str().expect("utf-8"), "--json"]);
    // value iteration's own answer there, V*(start) to the last digit printed (read as text:
    // serde_json's float reading may be an ulp off)
    assert!(text(&out.stdout).contains(r#""value_start":-98.80555233287457,"#), "{}", text(&out.stdout));
    let s = json(&out);
    assert_eq!(
        (s["method"].as_str(), s["sweeps"].as_u64(), s["converged"].as_bool()),
        (Some("ordered"), Some(1), Some(true)),
        "{s}"
    );
    assert_eq!(s["path_length"], s["shortest_length"], "the optimal policy's path is a shortest one");
    // a small maze is swept as before
    let s = json(&qmaze(&["solve", "-m", "open", "--json"]));
    assert_eq!(s["method"], "value-iteration");
    assert!(s["sweeps"].as_u64().is_some_and(|n| n > 30), "{s}");
}

#[test]
fn solve_runs_to_the_values_f64_can_hold_and_says_when_they_cannot_part() {
    // γ 0.4 on close and 0.3 on open: a tolerance of 1e-9 stopped before the far cells'
    // values parted, and the policy's path never reached the target
    for (maze, gamma, shortest) in [("close", "0.4", 36), ("open", "0.3", 30)] {
        let s = json(&qmaze(&["solve", "-m", maze, "--gamma", gamma, "--json"]));
        assert_eq!(s["path_length"], shortest, "{maze} γ {gamma}: {s}");
    }
    // γ 0.1: 0.1^36 is below what an f64 adds to the step cost's sum; solve says so
    let out = qmaze(&["solve", "-m", "close", "--gamma", "0.1"]);
    assert!(out.status.success());
    let said = text(&out.stdout);
    assert!(
        said.contains("differ by less than a 64-bit number holds") && said.contains("tie to the last bit"),
        "{said}"
    );
    assert!(said.contains("ties: 81 cells (·) have no best move"), "{said}");
    let s = json(&qmaze(&["solve", "-m", "close", "--gamma", "0.1", "--json"]));
    assert!(s["tied_cells"].as_u64().is_some_and(|n| n > 0) && s["path_length"].is_null(), "{s}");
    // the cells drawn · are those counted; near the target the arrows are still there
    let policy: String = s["policy"].as_array().expect("rows").iter().filter_map(|r| r.as_str()).collect();
    assert_eq!(s["ties"], policy.chars().filter(|&c| c == '·').count(), "{s}");
    assert!(policy.contains('→') && policy.contains('↓'), "{s}");
    // a true tie (two ways as short) keeps its arrow: none on open at γ 0.99, or on the cliff
    for (maze, gamma) in [("open", "0.99"), ("cliff", "1")] {
        let s = json(&qmaze(&["solve", "-m", maze, "--gamma", gamma, "--json"]));
        assert_eq!(s["ties"], 0, "{maze}: {s}");
        assert!(s["tied_cells"].as_u64().is_some_and(|n| n > 0), "{maze} has true ties: {s}");
    }
}

#[test]
fn textbook_reruns_the_books_figures_beside_their_numbers_and_writes_the_charts() {
    let dir = dir("textbook");
    let out = dir.path().join("books.md");
    let o = qmaze(&["textbook", "--seeds", "40", "--out", out.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(0), "every quantity holds: {}", text(&o.stderr));
    let report = std::fs::read_to_string(&out).expect("the report");
    assert!(report.contains("19 of 19 quantities within their tolerance"), "{report}");
    for (figure, row) in [
        ("Figure 6.4", "| Q-learning's online return, episodes 100–500 | about −50"),
        ("Figure 6.3", "| SARSA's episodes completed in 8 000 time steps | about 170"),
        ("Figure 8.2", "| n = 5: the first episode of 20 steps or fewer (mean) | about 5 |"),
        ("Figure 17.3", "| U(0, 0) | 0.812 | 0.8116 | ± 0.0005 | ✓ |"),
    ] {
        assert!(report.contains(&format!("## {figure}")) && report.contains(row), "{figure}: {report}");
    }
    let charts: Vec<String> = std::fs::read_dir(dir.path())
        .expect("the folder")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with("books-") && std::path::Path::new(n).extension().is_some_and(|e| e == "svg"))
        .collect();
    assert_eq!(charts.len(), qmaze::textbook::CHARTS.len(), "the charts it checks before writing: {charts:?}");
    // a second run to the same report would replace them: refused at once with the list,
    // unless --replace
    let again = qmaze_within(&["textbook", "--seeds", "2", "--out", out.to_str().expect("utf-8")], 10);
    assert_eq!(again.status.code(), Some(2), "{}", text(&again.stderr));
    assert!(text(&again.stderr).contains("3 of them are there already"), "{}", text(&again.stderr));
    assert!(text(&again.stderr).contains("books-figure-6-4.svg"), "{}", text(&again.stderr));
    let replaced = qmaze(&["textbook", "--seeds", "2", "--replace", "--out", out.to_str().expect("utf-8")]);
    assert!(replaced.status.code().is_some_and(|c| c < 2), "{}", text(&replaced.stderr));
    for tag in ["figure-6-4", "figure-6-3", "figure-8-2"] {
        let file = format!("books-{tag}.svg");
        assert!(report.contains(&format!("]({file})")), "the report shows {file}");
        let svg = std::fs::read_to_string(dir.path().join(&file)).expect("the chart beside it");
        let doc = roxmltree::Document::parse(&svg).expect("the chart parses as XML");
        assert!(doc.descendants().filter(|n| n.has_tag_name("polyline")).count() >= 1, "{file} has its lines");
    }
    // to stdout without --out; a folder is refused before any work
    let o = qmaze(&["textbook", "--seeds", "2"]);
    assert!(text(&o.stdout).starts_with("# The textbooks' figures, rerun by qmaze"), "{}", text(&o.stdout));
    let o = qmaze(&["textbook", "--out", dir.path().to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("cannot write"), "{}", text(&o.stderr));
    let o = qmaze(&["textbook", "--seeds", "1"]);
    assert_eq!(o.status.code(), Some(2), "one seed has no standard error: {}", text(&o.stderr));
}

#[test]
fn operate_without_a_table_learns_first_within_the_budgets_a_user_sets() {
    // it learned with no bound a user could set (--max-steps bounds the operation's ticks)
    let o = qmaze(&["operate", "-m", "open", "--max-episodes", "5", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("learning first stopped at its budget before the stopping rule: 5 episodes"),
        "{}",
        text(&o.stderr)
    );
    let o = qmaze(&["operate", "-m", "open", "--learn-steps", "100", "--json"]);
    assert!(text(&o.stderr).contains(", 100 steps (--max-episodes 20000, --learn-steps 100)"), "{}", text(&o.stderr));
    // within the budgets it learns to the stopping rule and says nothing more
    let o = qmaze(&["operate", "-m", "open", "--json"]);
    assert_eq!(text(&o.stderr), "");
    assert_eq!(json(&o)["reached"], true);
}

#[test]
fn train_says_when_its_q_table_replaced_a_file() {
    let tmp = dir("save-q-again");
    let q = tmp.path().join("run.q");
    let q = q.to_str().expect("utf-8");
    let first = qmaze(&["train", "-m", "open", "--max-episodes", "3", "--save-q", q]);
    assert!(text(&first.stdout).contains(&format!("Q-table saved to {q}\n")), "{}", text(&first.stdout));
    let again = qmaze(&["train", "-m", "open", "--max-episodes", "3", "--save-q", q]);
    assert!(
        text(&again.stdout).contains(&format!("Q-table saved to {q} (it replaced the file that was there)")),
        "{}",
        text(&again.stdout)
    );
}
