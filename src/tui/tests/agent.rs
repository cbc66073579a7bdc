//! An agent of the student's own on the live screen: its episodes replay as they were run.

use super::teaching::press;
use super::*;

/// The Python example agent, checked against Q-learning.
fn example_agent() -> Params {
    let spec = crate::agent::AgentSpec {
        command: String::from("python3 examples/agents/q_learning.py"),
        timeout: crate::agent::DEFAULT_TIMEOUT,
        check: Algorithm::Q,
        deadline: None,
        memory: None,
    };
    Params { algorithm: Algorithm::Agent, agent: Some(crate::agent::register(spec)), ..Params::default() }
}

/// A worker and its screen on `maze`, seed 1, after `episodes` episodes.
fn trained(maze: &crate::maze::Maze, params: Params, episodes: usize) -> (Worker, App) {
    let mut worker = Worker::new(maze.clone(), params, 1).expect("world");
    let mut app = App::new(maze.clone(), params, 1, COLOR);
    deliver(&mut worker, vec![TrainerCmd::Episode; episodes]);
    sync(&mut app, &mut worker);
    (worker, app)
}

#[test]
fn an_agents_episode_replays_as_recorded_with_its_values_of_that_moment() {
    let (maze, params) = (presets::named("open"), example_agent());
    let (mut worker, mut app) = trained(&maze, params, 3);
    // the same agent and seed again, to the end of episode 2
    let mut again = Worker::new(maze, params, 1).expect("world");
    deliver(&mut again, vec![TrainerCmd::Episode; 2]);
    let q_after_2 = again.snapshot().values;
    // R, 2, Enter: a fresh agent process is told the run again, to that episode
    press(&mut app, &mut worker, &[KeyCode::Char('R'), KeyCode::Char('2'), KeyCode::Enter]);
    let info = app.snap.as_ref().and_then(|s| s.replay.clone()).expect("replaying");
    assert_eq!((info.episode, info.pos, info.matches), (2, 0, Some(true)));
    press(&mut app, &mut worker, &[KeyCode::End]);
    let s = app.snap.as_ref().expect("snapshot");
    let info = s.replay.clone().expect("replaying");
    assert_eq!((info.ended, info.matches), (true, Some(true)), "the same moves as recorded");
    assert_eq!(s.values, q_after_2, "the agent's values of that moment");
}

#[test]
fn side_by_side_qmazes_q_learning_and_the_agent_learn_the_same_maze_in_lockstep() {
    use crate::live::pair::Pair;
    use crate::live::trainer::Runner;
    let maze = presets::named("open");
    let sides = [Params::default(), example_agent()];
    let mut pair = Pair::with_summary(&maze, &sides, 1).expect("pair");
    for _ in 0..5 {
        pair.apply(TrainerCmd::Episode);
    }
    let snap = pair.snapshot();
    assert_eq!([&snap.sides[0], &snap.sides[1]].map(|s| s.counts.episodes), [5, 5], "lockstep");
    assert!(snap.sides[1].values.iter().any(|v| v.iter().any(|&x| x != 0.0)), "the agent's values");
    let reports = snap.reports.expect("each side trained headless to the end");
    assert!(reports.iter().all(|r| r.converged), "{reports:?}");
    assert_eq!(reports[1].algorithm, "agent");
}

#[test]
fn key_9_brings_the_agent_back_after_another_learner_and_says_so_without_one() {
    let maze = presets::named("open");
    let (mut worker, mut app) = trained(&maze, example_agent(), 1);
    let first = worker.snapshot().values;
    // 1 and yes: Q-learning afresh; an episode of it; 9 and yes: the agent afresh
    press(&mut app, &mut worker, &[KeyCode::Char('1'), KeyCode::Char('y'), KeyCode::Char('n')]);
    assert_eq!(app.run.params.algorithm, Algorithm::Q);
    assert!(text(screen(&app, 120, 40).backend().buffer()).contains("algorithm q"));
    press(&mut app, &mut worker, &[KeyCode::Char('9')]);
    assert!(matches!(app.mode, Mode::Confirm(_)), "a switch that starts afresh asks first");
    press(&mut app, &mut worker, &[KeyCode::Char('y'), KeyCode::Char('n')]);
    assert_eq!(app.run.params.algorithm, Algorithm::Agent);
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("agent `python3 examples/agents/q_learning.py`"), "{shown}");
    assert_eq!(worker.snapshot().values, first, "a fresh agent, the same seed: the same first episode");

    // without --agent, 9 says how to bring one and changes nothing
    let (mut worker, mut app) = trained(&maze, Params::default(), 0);
    press(&mut app, &mut worker, &[KeyCode::Char('9')]);
    assert_eq!(app.run.params.algorithm, Algorithm::Q);
    assert!(matches!(app.mode, Mode::Live), "nothing asked");
    let shown = text(screen(&app, 80, 24).backend().buffer());
    assert!(shown.contains("no agent in this run: start qmaze with --agent CMD"), "{shown}");
}
