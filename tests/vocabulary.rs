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
        let said = &snap.notice.text;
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
