//! Where the run stands is said once: the convergence line, the greedy path and its class come
//! from one function ([`crate::live::standing::Standing`]), so a path lost after convergence is
//! said on all three, and a path that comes back is converged again.

use super::*;

/// Progress's text on a `w` × `h` screen.
fn progress(app: &App, w: u16, h: u16) -> String {
    text(screen(app, w, h).backend().buffer())
}

/// The invariant read off the screen: a convergence line with nothing after its episode stands
/// beside a greedy path that reaches the target and a smoothness class.
pub(super) fn agrees(screen: &str) -> Result<(), String> {
    let plain = ["converged: at episode", "stable: at episode"].iter().any(|w| screen.contains(w));
    // (the learned table's path: in the Q* view Progress names Q*'s path and class as Q*'s)
    let lost = screen.contains("greedy path: does not reach the target") || screen.contains("no longer reaches");
    if plain && (lost || screen.contains("no-convergence")) {
        return Err(format!("converged beside a lost path:\n{screen}"));
    }
    // converged means a shortest path: never beside the class of a longer one
    if screen.contains("converged: at episode") && screen.contains("· winding") {
        return Err(format!("converged beside a winding path:\n{screen}"));
    }
    // (a small Progress panel may have no room for the greedy line: then it says nothing)
    let says_lost = screen.contains("no longer reaches the target") || screen.contains("greedy: lost");
    let greedy_shown = screen.contains("greedy path:") || screen.contains("greedy: ");
    if screen.contains("lost at") && greedy_shown && !says_lost {
        return Err(format!("lost, but the greedy line says otherwise:\n{screen}"));
    }
    Ok(())
}

#[test]
fn a_path_lost_after_convergence_is_said_on_every_line_and_found_again() {
    let maze = presets::named("open");
    let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    w.apply(TrainerCmd::SetPaused(false));
    while w.run_batch(1 << 16) {}
    let at = w.snapshot().converged_at.expect("converged");
    sync(&mut app, &mut w);
    // γ down to 0.09 as 18 presses of g do, then on: the far values tie and the path is lost
    for _ in 0..18 {
        let effects = app.update(Action::GammaDown);
        deliver(&mut w, cmds(effects));
    }
    assert!((w.snapshot().params.gamma - 0.09).abs() < 1e-9);
    let mut lost_at = None;
    for _ in 0..400 {
        w.apply(TrainerCmd::Episode);
        sync(&mut app, &mut w);
        for (cols, rows) in [(80, 24), (120, 40), (200, 60)] {
            agrees(&progress(&app, cols, rows)).unwrap_or_else(|e| panic!("{cols}×{rows}: {e}"));
        }
        let s = app.snap.as_deref().expect("snapshot");
        if let Some(d) = s.drift.as_ref().filter(|d| d.now.is_none()) {
            lost_at = Some(d.episode);
            break;
        }
    }
    let lost_at = lost_at.expect("γ 0.09 loses the path within 400 episodes");
    assert!(lost_at > at);
    let shown = progress(&app, 120, 40);
    let line = format!("converged at episode {at} · lost at {lost_at} (γ 0.09)");
    assert!(shown.contains(&line), "{line:?} in\n{shown}");
    assert!(shown.contains("greedy path: no longer reaches the target"), "{shown}");
    assert!(shown.contains("no class (path lost)"), "{shown}");
    // back to γ 0.99: the path comes back, and the run is converged again, at its episode
    for _ in 0..18 {
        let effects = app.update(Action::GammaUp);
        deliver(&mut w, cmds(effects));
    }
    for _ in 0..2000 {
        w.apply(TrainerCmd::Episode);
        if w.snapshot().drift.is_none() {
            break;
        }
    }
    sync(&mut app, &mut w);
    let shown = progress(&app, 120, 40);
    assert!(shown.contains(&format!("converged: at episode {at}")), "{shown}");
    agrees(&shown).unwrap_or_else(|e| panic!("{e}"));
    // and a new run forgets it
    deliver(&mut w, [TrainerCmd::Reset]);
    assert!(w.snapshot().drift.is_none());
}

#[test]
fn in_the_q_star_view_progress_names_the_path_and_class_as_q_star_s() {
    // the maze draws Q*'s path: Progress says so, beside the learned run's convergence, and
    // classes that path as a solved table's (not `no-convergence` before the run has settled)
    let maze = presets::named("cliff");
    let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    deliver(&mut w, vec![TrainerCmd::Episode; 3]);
    sync(&mut app, &mut w);
    deliver(&mut w, cmds(app.update(Action::ToggleOptimal)));
    sync(&mut app, &mut w);
    let early = progress(&app, 120, 40);
    assert!(early.contains("converged: not yet") && early.contains("Q*'s path: 13 moves"), "{early}");
    assert!(early.contains("· Q*'s ") && !early.contains("no-convergence"), "{early}");
    w.apply(TrainerCmd::SetPaused(false));
    while w.run_batch(1 << 16) {}
    // slip 0.2 after convergence: Q*'s best move at the start bumps the edge, waiting for a
    // slip up (the cliff is beside the first move right): its path, walked without slips, is none
    for _ in 0..2 {
        deliver(&mut w, cmds(app.update(Action::SlipUp)));
    }
    sync(&mut app, &mut w);
    for (cols, rows) in [(80, 24), (120, 40), (200, 60)] {
        agrees(&progress(&app, cols, rows)).unwrap_or_else(|e| panic!("{cols}×{rows}: {e}"));
    }
    let late = progress(&app, 120, 40);
    assert!(late.contains("converged: at episode") && late.contains("Q*'s path: does not reach the target"), "{late}");
    assert!(late.contains("· Q*: no path") && !late.contains("· winding"), "{late}");
    // back to the learned table: the learned run's own path and class
    deliver(&mut w, cmds(app.update(Action::ToggleOptimal)));
    sync(&mut app, &mut w);
    let learned = progress(&app, 120, 40);
    assert!(learned.contains("greedy path:") && !learned.contains("Q*'s"), "{learned}");
}
