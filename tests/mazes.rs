//! Maze files: every error case names its line and column, valid files load and round-trip,
//! every shipped maze loads, and no bytes make the parser panic.

use std::fs;
use std::path::Path;

use proptest::prelude::*;
use qmaze::maze::format::{self, parse, parse_bytes};
use qmaze::maze::{Maze, Motion, Mover, Pos, generate, presets};
use qmaze::world::World;

fn files(dir: &str) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join(dir))
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_invalid_file_is_reported_at_its_line_and_column() {
    let all = files("tests/invalid_mazes");
    assert!(all.len() >= 20, "one file per error case");
    for path in all {
        let bytes = fs::read(&path).expect("read");
        let first = String::from_utf8_lossy(&bytes).lines().next().unwrap_or_default().to_owned();
        let expect = first.strip_prefix("# expect: ").unwrap_or_else(|| panic!("{}: no expect line", path.display()));
        let spec = path.to_str().expect("utf-8 path");
        let err = presets::load_usable(spec).err().unwrap_or_else(|| panic!("{spec} loaded"));
        let shown = err.to_string();
        // "LINE:COL: words": the location exactly, the words somewhere in the message
        let (at, words) = expect.split_at(expect.find(": ").map_or(expect.len(), |i| i + 2));
        let want = format!("{spec}:{at}");
        assert!(shown.starts_with(&want) && shown.contains(words.trim()), "\n  got  {shown}\n  want {want}{words}");
        assert!(err.location.is_some(), "{shown}");
    }
}

#[test]
fn every_valid_file_loads_and_round_trips() {
    for path in files("tests/valid_mazes") {
        let spec = path.to_str().expect("utf-8 path");
        let (maze, _) = presets::load_usable(spec).unwrap_or_else(|e| panic!("{e}"));
        let again = parse(&format::write(&maze), "again", "x").unwrap_or_else(|e| panic!("{spec}: {e}"));
        assert_eq!(again, maze, "{spec}");
    }
}

#[test]
fn every_shipped_maze_loads_and_is_built_in() {
    let shipped = files("mazes");
    assert_eq!(shipped.len(), presets::BUILTIN.len());
    for path in shipped {
        let spec = path.to_str().expect("utf-8 path");
        let (from_file, world) = presets::load_usable(spec).unwrap_or_else(|e| panic!("{e}"));
        let name = path.file_stem().and_then(|s| s.to_str()).expect("stem");
        let built_in = presets::named(name);
        assert_eq!(from_file, built_in, "{name}");
        assert!(world.states() > 0);
        if presets::PAPER.contains(&name) || name.ends_with("-dynamic") {
            assert_eq!((from_file.width(), from_file.height()), (16, 16), "{name}: the paper's grid is 16 x 16");
        }
    }
}

#[test]
fn paper_mazes_have_the_papers_obstacle_counts() {
    for (name, walls) in [("close", 102), ("open", 33), ("random", 77)] {
        let m = presets::named(name);
        assert_eq!(m.wall_count(), walls, "{name}");
    }
    let random = presets::named("random");
    let generated = generate::random_obstacles(16, 16, 77, 77).expect("placement");
    assert_eq!(random.walls(), generated.walls(), "random.toml is the generator's seed 77");
}

#[test]
fn operational_mazes_cover_the_moving_kinds() {
    let motions = |name: &str| {
        let m = presets::named(name);
        (m.target.motion, m.obstacles.iter().map(|o| o.motion).collect::<Vec<_>>())
    };
    let (_, obstacles) = motions("moving-obstacles");
    for kind in [Motion::Patrol, Motion::Loop, Motion::Random] {
        assert!(obstacles.contains(&kind), "moving-obstacles has a {kind:?} obstacle");
    }
    let targets: Vec<Motion> =
        ["moving-target", "evading-target", "wandering-target"].iter().map(|n| motions(n).0).collect();
    assert_eq!(targets, vec![Motion::Patrol, Motion::Evade, Motion::Random]);
    // trap: the straight line from S to G hits the U's bottom wall
    let trap = presets::named("trap");
    let (s, g) = (trap.start, trap.target.start());
    assert_eq!(s.x, g.x);
    assert!((s.y..g.y).any(|y| trap.is_wall(Pos::new(s.x, y))), "a wall between robot and target");
}

#[test]
fn the_default_step_cap_lets_the_first_episode_finish_on_every_built_in_maze() {
    // the first episode is a walk before anything is learned: cut short, it is a different
    // curve from the books' (the Dyna maze's first episode was cut in about 28 % of runs)
    for name in presets::names() {
        let maze = presets::named(name);
        for seed in 1..=100 {
            let mut t = qmaze::train::Trainer::new(&maze, qmaze::learn::Params::default(), seed).expect("world");
            let first = t.run_episode();
            assert!(!first.cut_off, "{name}, seed {seed}: the first episode was cut off at {} steps", t.step_cap());
        }
    }
}

#[test]
fn unknown_names_list_the_built_ins() {
    let e = presets::load("no-such-maze").unwrap_err().to_string();
    assert!(e.contains("no such file") && e.contains("zigzag-open"), "{e}");
}

/// A random valid maze: any grid, start and target, a patrol along a row cleared for it and a
/// random walker.
fn arb_maze() -> impl Strategy<Value = Maze> {
    (2usize..24, 1usize..24, any::<u64>(), 0.0f64..0.5).prop_map(|(w, h, seed, density)| {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut maze = Maze::empty(w, h);
        for i in 0..maze.cells() {
            if rng.random_bool(density) {
                maze.set_wall(maze.pos(i), true);
            }
        }
        let start = maze.pos(rng.random_range(0..maze.cells()));
        let mut target = maze.pos(rng.random_range(0..maze.cells()));
        if target == start {
            target = maze.pos((maze.index(start) + 1) % maze.cells());
        }
        maze.set_wall(start, false);
        maze.set_wall(target, false);
        maze.start = start;
        maze.target = Mover::fixed(target);
        if w >= 3 && rng.random_bool(0.5) {
            let y = rng.random_range(0..h) as u32;
            for x in 0..w as u32 {
                maze.set_wall(Pos::new(x, y), false);
            }
            let period = rng.random_range(1..4);
            maze.obstacles.push(Mover {
                motion: Motion::Patrol,
                path: vec![Pos::new(0, y), Pos::new(w as u32 - 1, y)],
                area: None,
                period,
                operational_only: false,
            });
            maze.obstacles.push(Mover {
                motion: Motion::Random,
                path: vec![Pos::new(1, y)],
                area: None,
                period: 1,
                operational_only: false,
            });
        }
        maze.name = format!("m{seed}");
        maze
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_mazes_round_trip_through_the_file_format(maze in arb_maze()) {
        let text = format::write(&maze);
        let back = parse(&text, "t", "t").map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(back, maze);
    }

    #[test]
    fn no_bytes_make_the_parser_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        let _ = parse_bytes(&bytes, "t", "t");
    }

    #[test]
    fn damaged_files_give_errors_not_panics(cut in 0usize..400, byte in any::<u8>()) {
        let src = presets::BUILTIN.iter().find(|(n, _)| *n == "moving-obstacles").expect("built in").1;
        let mut bytes = src.as_bytes().to_vec();
        let at = cut % bytes.len();
        bytes[at] = byte;
        if let Ok(maze) = parse_bytes(&bytes, "t", "t") {
            let _ = World::new(&maze);
        }
        let _ = parse_bytes(&bytes[..at], "t", "t");
    }
}

#[test]
fn comments_are_told_from_walls_in_strings() {
    let with: Vec<&str> =
        presets::BUILTIN.iter().filter(|(_, src)| format::has_comments(src)).map(|(n, _)| *n).collect();
    // every shipped map is full of `#` walls; only these have comments
    assert_eq!(with, ["moving-obstacles", "guard", "parked", "crossing"]);
    for (_, src) in presets::BUILTIN {
        let maze = parse(src, "t", "t").expect("built in");
        assert!(!format::has_comments(&format::write(&maze)), "what we write has none");
    }
    assert!(format::has_comments("name = \"a#b\" # here\n"));
    assert!(!format::has_comments("name = \"a\\\"#b\"\nmap = \"\"\"\n#\"#\n\"\"\"\n"));
    assert!(format::has_comments("name = 'x'\n#\n"));
}

#[test]
fn the_readmes_example_maze_file_loads_with_every_optional_part() {
    let readme = fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).expect("README");
    let from = readme.find("## Maze files").expect("the section");
    let block = &readme[from..];
    let start = block.find("```toml\n").expect("an example") + "```toml\n".len();
    let src = &block[start..start + block[start..].find("```").expect("its end")];
    let maze = parse(src, "README.md", "corridor").expect("the README's example is a valid maze file");
    assert_eq!((maze.width(), maze.height()), (6, 3));
    assert_eq!((maze.slip, maze.wind.clone(), maze.wind_noise), (0.1, vec![0, 1, 1, 2, 1, 0], false));
    assert_eq!((maze.obstacles.len(), maze.target.motion), (2, Motion::Patrol));
}
