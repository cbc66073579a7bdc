//! The pace of a class: the run stops by itself at convergence and at its budgets, the keys
//! that would throw the run away ask first, and the numbers read as a student reads them.

use super::*;
use crate::live::trainer::Runner as _;

fn worker(maze: &str, params: Params) -> Worker {
    Worker::new(presets::named(maze), params, 1).expect("world")
}

#[test]
fn the_run_pauses_once_at_convergence_and_says_so() {
    let mut w = worker("open", Params::default());
    w.apply(TrainerCmd::SetPaused(false));
    // turbo batches run until the stop
    while w.run_batch(1 << 16) {}
    let s = w.snapshot();
    let at = s.converged_at.expect("converged");
    assert_eq!(s.counts.episodes, at, "the batch ended at the episode of convergence");
    let events = w.take_events();
    let said = super::notices(&events);
    assert_eq!(said.len(), 1, "said once: {said:?}");
    assert!(said[0].starts_with(&format!("converged at episode {at}")), "{said:?}");
    assert!(events.contains(&crate::live::trainer::Event::Paused(crate::live::trainer::Pause::Stop)));
    // the screen follows: paused, with the message, naming the key that goes on in the keys in
    // force (a keys file's too)
    let mut app = App::new(presets::named("open"), Params::default(), 1, COLOR);
    app.run.paused = false;
    let mut rebound = app.clone();
    rebound.keymap =
        crate::tui::keymap::Keymap::with_overrides("[keys]\nx = \"toggle-pause\"\n", "keys.toml").expect("valid");
    for e in events.clone() {
        app.event(e);
    }
    app.receive(Box::new(s.clone()));
    assert!(app.run.paused, "the screen shows the pause");
    assert!(
        app.message.as_deref().is_some_and(|m| m.contains("converged at episode") && m.ends_with(". Space goes on"))
    );
    for e in events {
        rebound.event(e);
    }
    rebound.receive(Box::new(s));
    assert!(rebound.message.as_deref().is_some_and(|m| m.ends_with(". Space/x goes on")), "{:?}", rebound.message);
    // Space goes on: once only
    w.apply(TrainerCmd::SetPaused(false));
    assert!(w.run_batch(50), "no second stop at convergence");
    assert_eq!(w.snapshot().counts.episodes, at + 50);
}

#[test]
fn pausing_at_convergence_can_be_switched_off() {
    let mut w = worker("open", Params::default());
    w.apply(TrainerCmd::PauseAtConvergence(false));
    w.apply(TrainerCmd::SetPaused(false));
    assert!(w.run_batch(400), "it runs on");
    let s = w.snapshot();
    assert!(s.converged_at.is_some_and(|at| at < 400) && s.counts.episodes == 400);
    // and the key says so
    let mut app = app_after("open", 0, 1);
    let effects = app.update(Action::ToggleConvergencePause);
    assert_eq!(effects, vec![TrainerCmd::PauseAtConvergence(false)]);
    assert_eq!(app.message.as_deref(), Some("pause at convergence: off"));
}

#[test]
fn the_episode_budget_stops_the_run_and_ten_episodes_cannot_pass_it() {
    let params = Params { max_episodes: 50, ..Params::default() };
    let maze = presets::named("close");
    let mut w = Worker::new(maze.clone(), params, 1).expect("world");
    w.apply(TrainerCmd::PauseAtConvergence(false));
    let mut app = App::new(maze, params, 1, COLOR);
    // eight N: 80 episodes asked for, 50 run
    for _ in 0..8 {
        for cmd in cmds(app.update(Action::TenEpisodes)) {
            w.apply(cmd);
        }
    }
    let s = w.snapshot();
    assert_eq!(s.counts.episodes, 50, "the budget holds");
    let events = w.take_events();
    let said = super::notices(&events);
    assert!(said.iter().any(|t| t.contains("episode budget is spent: 50 episodes (--max-episodes)")), "{said:?}");
    // the screen names the key that starts again
    for e in events {
        app.event(e);
    }
    app.receive(Box::new(s.clone()));
    assert!(
        app.message.as_deref().is_some_and(|m| m.ends_with("(--max-episodes); r starts again")),
        "{:?}",
        app.message
    );
    // running on is refused, and says so
    w.apply(TrainerCmd::SetPaused(false));
    assert!(w.paused(), "it stays paused");
    w.apply(TrainerCmd::Step);
    assert_eq!(w.snapshot().counts.episodes, 50);
    assert_eq!(w.snapshot().counts.steps, s.counts.steps, "not even a step");
}

#[test]
fn the_step_budget_stops_a_turbo_run() {
    let params = Params { max_steps: 5000, ..Params::default() };
    let mut w = worker("close", params);
    w.apply(TrainerCmd::PauseAtConvergence(false));
    w.apply(TrainerCmd::SetPaused(false));
    while w.run_batch(1 << 16) {}
    let s = w.snapshot();
    assert!(s.counts.steps >= 5000 && !s.counts.mid_episode, "stopped at an episode's end past the budget");
    let said = super::last_notice(&mut w);
    assert!(said.contains("step budget is spent: 5 000 steps (--max-steps)"), "{said}");
}

/// Every key that would throw the run away asks first: n keeps it, y resets and says what.
#[test]
fn keys_that_throw_the_run_away_ask_first() {
    for (action, said) in [
        (Action::ResetQ, "reset: the Q-table starts afresh"),
        (Action::NewSeed, "reset: a new seed, 2"),
        (Action::UseSarsa, "reset: SARSA starts afresh"),
        (Action::CycleParts, "reset: improved Q-learning's parts changed"),
    ] {
        let mut app = app_after("open", 3, 1);
        let before = app.run.params;
        assert!(app.update(action).is_empty(), "{action:?} asks first, nothing is sent");
        assert!(matches!(app.mode, Mode::Confirm(_)), "{action:?}");
        let Mode::Confirm(c) = &app.mode else { panic!("a question") };
        assert!(c.question.ends_with("The Q-table of 3 episodes starts afresh."), "{}", c.question);
        let shown = text(screen(&app, 120, 40).backend().buffer());
        assert!(shown.contains("The Q-table of 3 episodes starts afresh"), "{shown}");
        assert!(shown.contains("y goes ahead") && shown.contains("n keeps the run"), "{shown}");
        assert!(app.update(Action::No).is_empty());
        assert_eq!((app.mode.clone(), app.run.params, app.run.seed), (Mode::Live, before, 1), "n keeps the run");
        assert_eq!(app.message.as_deref(), Some("kept the run"));
        app.update(action);
        assert!(!cmds(app.update(Action::Yes)).is_empty(), "{action:?}: y does it");
        assert_eq!(app.message.as_deref(), Some(said));
    }
    // nothing trained yet: nothing to lose, no question
    let mut fresh = app_after("open", 0, 1);
    assert_eq!(fresh.update(Action::ResetQ), vec![TrainerCmd::Reset]);
    // another maze from the picker asks too
    let mut app = app_after("open", 3, 1);
    let close = super::super::app::Item::maze("close", "", "close");
    app.mode = Mode::Picker(super::super::app::Picker { items: vec![close], selected: 0 });
    assert!(app.update(Action::Choose).is_empty());
    assert!(matches!(&app.mode, Mode::Confirm(c) if c.question.starts_with("Open close?")));
    assert_eq!(app.update(Action::Yes), vec![Effect::LoadMaze(String::from("close"))]);
}

#[test]
fn numbers_read_as_a_student_reads_them() {
    use crate::tui::view::panels::{grouped, rate_label};
    assert_eq!(grouped(392_849_222), "392 849 222");
    assert_eq!(grouped(999), "999");
    assert_eq!(grouped(1000), "1 000");
    assert_eq!(rate_label(Some(1)), "1 step/s");
    assert_eq!(rate_label(Some(10_000)), "10 000 steps/s");
    assert_eq!(rate_label(None), "turbo");
    // at an episode's end the panel says which episode finished, in how many steps
    let mut app = app_after("close", 0, 1);
    let mut w = worker("close", Params::default());
    w.apply(TrainerCmd::Episode);
    let s = w.snapshot();
    let steps = s.curves.last_episode.expect("one finished").steps;
    app.receive(Box::new(s));
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains(&format!("episode 1 finished: {} steps", grouped(steps))), "{shown}");
    // the ε shown is the ε in use: the current episode's when it decays
    let decaying = Params { epsilon: crate::learn::Epsilon { start: 0.5, decay: 0.5, min: 0.0 }, ..Params::default() };
    let mut w = worker("close", decaying);
    w.apply(TrainerCmd::Episode);
    w.apply(TrainerCmd::Episode);
    let mut app = App::new(presets::named("close"), decaying, 1, COLOR);
    sync(&mut app, &mut w);
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("ε 0.12 now (from 0.50, × 0.5)"), "{shown}");
}

/// A long run with two changes of rates: its curves in each window, labelled marks, log x.
#[test]
fn curves_stay_readable_after_a_long_run_in_each_window() {
    let maze = presets::named("close");
    let mut w = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    w.apply(TrainerCmd::PauseAtConvergence(false));
    for e in 0..6000 {
        match e {
            5200 => w.apply(TrainerCmd::Rates { alpha: 0.3, gamma: 0.99, epsilon: 0.1 }),
            5600 => w.apply(TrainerCmd::Rates { alpha: 0.3, gamma: 0.9, epsilon: 0.2 }),
            _ => {}
        }
        w.apply(TrainerCmd::Episode);
    }
    let mut snap = w.snapshot();
    snap.counts.steps_per_sec = None;
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    tell(&mut app, &mut w);
    app.receive(Box::new(snap));
    app.message = None;
    let bottom = |t: &Terminal<TestBackend>| text(t.backend().buffer());
    let wide = bottom(&screen(&app, 200, 60));
    assert!(wide.contains("α 0.50→0.30 at 5 201"), "each mark says what changed:\n{wide}");
    // the same episode as the exported CSV's first row at the new rate, and the figure's mark
    let dir = tempfile::tempdir().expect("dir");
    let csv = dir.path().join("curves.csv");
    let said = super::written(&mut w, TrainerCmd::Export { path: csv.clone(), free: false });
    assert!(said.contains("written to"), "{said}");
    let rows = crate::curve::parse(&std::fs::read_to_string(&csv).expect("csv")).expect("rows");
    let first_new = rows.iter().find(|r| (r.alpha - 0.3).abs() < 1e-12).map(|r| r.episode);
    assert_eq!(first_new, Some(5201), "the CSV's first row at α 0.3");
    assert_eq!(crate::svg::curves::changes(&rows).first().map(|c| c.0), Some(5201), "the figure's mark");
    let figure = std::fs::read_to_string(crate::live::trainer::figure_path(&csv)).expect("figure");
    assert!(figure.contains("α 0.50 → 0.30 at 5201"), "the figure's label");
    let t = screen(&app, 120, 40);
    let shown = bottom(&t);
    // every change labelled in the room of 120 x 40: each rate's new value and episode
    assert!(shown.contains("α→0.30 at 5 201 γ→0.90 at 5 601 ε→0.20 at 5 601"), "{shown}");
    assert!(shown.contains("6 000"), "the last episode, an integer with its thousands apart");
    snap!("../../../snapshots", "curves_all_close_ep6000_120x40", t);
    // the marks differ in colour
    let big = screen(&app, 200, 60);
    let colours: std::collections::HashSet<Color> = (0..200)
        .flat_map(|x| (0..60).map(move |y| (x, y)))
        .filter(|&(x, y)| ["α", "γ", "ε"].contains(&big.backend().buffer()[(x, y)].symbol()))
        .map(|(x, y)| big.backend().buffer()[(x, y)].fg)
        .filter(|&c| c != Color::Reset)
        .collect();
    assert_eq!(colours.len(), 3, "α, γ and ε labels in their own colours: {colours:?}");
    app.update(Action::CycleCurveWindow);
    assert_eq!(app.view.curve_window, crate::tui::curves::Window::Last);
    let t = screen(&app, 120, 40);
    assert!(bottom(&t).contains("the last 500 episodes") && bottom(&t).contains("5 501"), "{}", bottom(&t));
    snap!("../../../snapshots", "curves_last500_close_ep6000_120x40", t);
    snap!("../../../snapshots", "curves_last500_close_ep6000_80x24", screen(&app, 80, 24));
    app.update(Action::CycleCurveWindow);
    let t = screen(&app, 120, 40);
    assert!(bottom(&t).contains("since the last change of rates") && bottom(&t).contains("5 601"), "{}", bottom(&t));
    snap!("../../../snapshots", "curves_since_change_close_ep6000_120x40", t);
    snap!("../../../snapshots", "curves_since_change_close_ep6000_80x24", screen(&app, 80, 24));
    app.update(Action::CycleCurveWindow);
    assert_eq!(app.view.curve_window, crate::tui::curves::Window::All);
    app.update(Action::ToggleLogX);
    snap!("../../../snapshots", "curves_all_logx_close_ep6000_120x40", screen(&app, 120, 40));
}

#[test]
fn a_rate_is_of_running_time_and_none_while_paused_or_just_reset() {
    let mut w = worker("open", Params { max_episodes: u64::MAX, ..Params::default() });
    w.apply(TrainerCmd::PauseAtConvergence(false));
    w.apply(TrainerCmd::SetPaused(false));
    assert_eq!(w.snapshot().counts.steps_per_sec, None, "nothing measured yet");
    let start = std::time::Instant::now();
    let mut measured = None;
    while measured.is_none() && start.elapsed() < std::time::Duration::from_secs(20) {
        w.run_batch(20);
        measured = w.snapshot().counts.steps_per_sec;
    }
    assert!(measured.is_some_and(|r| r > 0.0), "measured while running: {measured:?}");
    // paused: no figure, on the worker and on the screen
    w.apply(TrainerCmd::SetPaused(true));
    let s = w.snapshot();
    assert_eq!(s.counts.steps_per_sec, None);
    let mut app = App::new(presets::named("open"), Params::default(), 1, COLOR);
    app.receive(Box::new(s));
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("— steps/s (chosen: 100 steps/s)"), "{shown}");
    // running again after a reset: none until a new quarter second is measured
    w.apply(TrainerCmd::SetPaused(false));
    w.apply(TrainerCmd::Reset);
    assert_eq!(w.snapshot().counts.steps_per_sec, None);
}
