//! Teaching: the step panel, stepping by update and by episodes.

use super::*;
use crate::tui::step::StepView;

/// A worker on `maze` with `params`, after `episodes` episodes and `steps` single steps.
fn stepped(maze: &str, params: Params, episodes: u64, steps: u64, seed: u64) -> (Worker, App) {
    let maze = presets::builtin(maze).expect("built in").expect("valid");
    let mut worker = Worker::new(maze.clone(), params, seed).expect("world");
    for _ in 0..episodes {
        worker.apply(TrainerCmd::Episode);
    }
    for _ in 0..steps {
        worker.apply(TrainerCmd::Step);
    }
    let mut snap = worker.snapshot();
    snap.steps_per_sec = 0.0;
    let mut app = App::new(maze, params, seed, COLOR);
    app.receive(Box::new(snap));
    (worker, app)
}

fn step_of(app: &App) -> &StepView {
    app.snap.as_ref().and_then(|s| s.step.as_ref()).expect("a step")
}

#[test]
fn the_step_panel_shows_the_update_with_its_numbers() {
    let params = Params { alpha: 0.3, gamma: 0.8, ..Params::default() };
    let (_, app) = stepped("open", params, 20, 3, 1);
    let st = step_of(&app);
    let u = st.update;
    let reward: f64 = st.parts.iter().map(|p| p.1).sum();
    assert_eq!(u.new, u.old + u.alpha * (reward + u.gamma * u.next_value - u.old), "the numbers are the update's");
    assert_eq!((u.alpha, u.gamma), (0.3, 0.8));
    assert_eq!(st.number, 3);
    let shown = app.snap.as_ref().expect("snapshot").values[app.maze.index(st.from)][st.action];
    assert_eq!(shown, u.new, "the heatmap has the new value");
    let eq = st.equation();
    assert!(
        eq.starts_with(&format!("Q({}, ", st.from)) && eq.contains(" + 0.30 × (") && eq.contains(" + 0.80 × "),
        "{eq}"
    );
    assert!(eq.ends_with(&format!("= {}", crate::tui::step::num(u.new))), "{eq}");
    assert_eq!(st.explored, st.draw < st.epsilon, "the draw decides: {}", st.why());
    snap!("../../../snapshots", "step_panel_open_seed1_ep20_step3_120x40", screen(&app, 120, 40));
}

#[test]
fn improved_steps_list_their_planning_backups() {
    let params = Params { algorithm: qmaze::learn::Algorithm::Improved, alpha: 0.3, gamma: 0.8, ..Params::default() };
    let (_, app) = stepped("open", params, 5, 1, 1);
    let st = step_of(&app);
    assert_eq!(st.replayed.len(), 5, "five planning backups a step by default");
    assert!(st.update.shaping != 0.0, "potential shaping adds to the reward");
    assert_eq!(st.update.backups, 6);
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("planning from memory: 5 backups"), "{shown}");
    assert!(shown.contains("shaping adds"), "{shown}");
    snap!("../../../snapshots", "step_panel_improved_open_seed1_ep5_step1_120x40", t);
}

#[test]
fn n_runs_ten_episodes_and_running_fast_hides_the_panel() {
    let (mut worker, mut app) = stepped("close", Params::default(), 0, 1, 2);
    let cmds = app.update(Action::TenEpisodes);
    assert_eq!(cmds.iter().filter(|c| **c == TrainerCmd::Episode).count(), 10);
    for c in cmds {
        worker.apply(c);
    }
    let snap = worker.snapshot();
    assert_eq!(snap.episodes, 10);
    assert!(snap.step.is_none(), "a whole episode has no single update to show");
    worker.apply(TrainerCmd::Step);
    assert!(worker.snapshot().step.is_some());
}
