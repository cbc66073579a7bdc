//! One vocabulary: the word the live screen pauses with (converged, stable) is the word the
//! headless report of the same run gives, on every built-in maze.

use qmaze::learn::Params;
use qmaze::live::trainer::{TrainerCmd, Worker};
use qmaze::maze::presets;
use qmaze::metrics::Settled;
use qmaze::train::Trainer;

#[test]
fn the_live_pause_says_what_the_headless_report_says_on_every_built_in_maze() {
    let mut seen = [0; 3];
    for (name, _) in presets::BUILTIN {
        let maze = presets::named(name);
        let params = Params { max_episodes: 3000, ..Params::default() };
        let report = Trainer::new(&maze, params, 1).expect("world").train();
        let mut live = Worker::new(maze, params, 1).expect("world");
        live.apply(TrainerCmd::SetPaused(false));
        while live.run_batch(64) {}
        let snap = live.snapshot();
        let notices: Vec<String> = live.take_events().iter().filter_map(|e| Some(e.notice()?.text.clone())).collect();
        let said = notices.last().expect("the pause says why");
        let word = match (report.converged, report.stable) {
            (true, _) => Settled::Converged,
            (false, true) => Settled::Stable,
            (false, false) => Settled::NotYet,
        };
        seen[word as usize] += 1;
        assert_eq!(snap.settled, word, "{name}: the panel's word is the report's ({said})");
        match word {
            Settled::NotYet => assert!(said.starts_with("the episode budget is spent"), "{name}: {said}"),
            w => {
                // in the screen's one number format (2 401)
                let at = qmaze::live::grouped(report.episodes);
                assert!(said.starts_with(&format!("{} at episode {at}: ", w.word())), "{name}: {said} ({report:?})");
                assert!(said.contains(w.meaning()), "{name}: {said}");
            }
        }
    }
    // the built-ins show both words (moving targets that settle on a longer catch: stable)
    assert!(seen[Settled::Converged as usize] > 0 && seen[Settled::Stable as usize] > 0, "{seen:?}");
}

#[test]
fn the_word_is_the_episode_the_rule_held_in_and_stays_while_learning_goes_on() {
    // a moving target's catch changes as the table does after the stop: the word said at the
    // stop (stable, at episode N) must not turn into converged and back on the panel
    let maze = presets::named("moving-target");
    let params = Params { max_episodes: 20_000, ..Params::default() };
    let report = Trainer::new(&maze, params, 1).expect("world").train();
    assert!(report.stable && !report.converged, "{report:?}");
    let mut live = Worker::new(maze, params, 1).expect("world");
    live.apply(TrainerCmd::SetPaused(false));
    while live.run_batch(64) {}
    let at_stop = live.snapshot();
    assert_eq!((at_stop.settled, at_stop.converged_at), (Settled::Stable, Some(report.episodes)));
    // Space goes on: the pause at convergence is used up, so it learns to the budget
    let mut lengths = std::collections::BTreeSet::new();
    for _ in 0..40 {
        live.apply(TrainerCmd::SetPaused(false));
        for _ in 0..8 {
            live.run_batch(64);
        }
        let s = live.snapshot();
        lengths.insert(s.greedy.as_ref().map(Vec::len));
        assert_eq!((s.settled, s.converged_at), (Settled::Stable, Some(report.episodes)), "{:?}", s.counts);
    }
    assert!(lengths.len() > 1, "the greedy catch changed meanwhile: {lengths:?}");
}
