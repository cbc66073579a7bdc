//! Teaching: the step panel, stepping by update and by episodes.

use super::*;
use crate::live::step::StepView;

/// A worker on `maze` with `params`, after `episodes` episodes and `steps` single steps.
fn stepped(maze: &str, params: Params, episodes: u64, steps: u64, seed: u64) -> (Worker, App) {
    let maze = presets::named(maze);
    let mut worker = Worker::new(maze.clone(), params, seed).expect("world");
    for _ in 0..episodes {
        worker.apply(TrainerCmd::Episode);
    }
    for _ in 0..steps {
        worker.apply(TrainerCmd::Step);
    }
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None;
    let mut app = App::new(maze, params, seed, COLOR);
    tell(&mut app, &mut worker);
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
    let shown = app.snap.as_ref().expect("snapshot").values[app.maze.index(st.from)][st.action.index()];
    assert_eq!(shown, u.new, "the heatmap has the new value");
    let eq = st.equation();
    assert!(
        eq.starts_with(&format!("Q({}, ", st.from)) && eq.contains(" + 0.30 × (") && eq.contains(" + 0.80 × "),
        "{eq}"
    );
    assert!(eq.ends_with(&format!("= {}", crate::live::step::num(u.new))), "{eq}");
    assert_eq!(st.explored, st.draw < st.epsilon, "the draw decides: {}", st.why());
    snap!("../../../snapshots", "step_panel_open_seed1_ep20_step3_120x40", screen(&app, 120, 40));
}

#[test]
fn improved_steps_list_their_planning_backups() {
    let params = Params { algorithm: crate::learn::Algorithm::Improved, alpha: 0.3, gamma: 0.8, ..Params::default() };
    let (_, app) = stepped("open", params, 5, 1, 1);
    let st = step_of(&app);
    assert_eq!(st.replayed.len(), 5, "five planning backups a step by default");
    assert!(st.update.shaping != 0.0, "potential shaping adds to the reward");
    assert_eq!(st.update.backups, 6);
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("planning from memory: 5 backups"), "{shown}");
    assert!(shown.contains("shaping adds"), "{shown}");
    // the equation's rate and discount are α′ and γ′, and the panel names them with their rule
    let a = st.adapted.expect("improved adapts its rates by default");
    let alpha = 0.3 + 0.7 / (1.0 + f64::from(a.visits));
    assert!((st.update.alpha - alpha).abs() < 1e-12 && st.update.gamma == 0.8, "{:?}", st.update);
    let named = format!("α′ {} = α + (1 − α)/(1 + {} visits before), γ′ 0.80", crate::live::step::num(alpha), a.visits);
    assert!(
        shown.replace("│\n", "").contains(&named[..30]) && st.rates_line().is_some_and(|l| l.starts_with(&named)),
        "{named}\n{shown}"
    );
    snap!("../../../snapshots", "step_panel_improved_open_seed1_ep5_step1_120x40", t);
}

#[test]
fn prioritized_steps_show_the_queue_and_each_backups_td_error() {
    let mut params =
        Params { algorithm: crate::learn::Algorithm::Improved, alpha: 0.3, gamma: 0.8, ..Params::default() };
    params.improved.planning_order = crate::learn::PlanningOrder::Priority;
    // the first step of an episode whose planning backs up several pairs
    let (mut worker, _) = stepped("open", params, 0, 0, 1);
    let mut steps = 0;
    let st = loop {
        worker.apply(TrainerCmd::Step);
        steps += 1;
        let snap = worker.snapshot();
        let st = snap.step.clone().expect("a step");
        if st.replayed.len() >= 3 {
            break st;
        }
        assert!(steps < 5000, "some step sweeps");
    };
    let q = st.queue.expect("prioritized planning has a queue");
    let p: Vec<f64> = st.replayed.iter().map(|r| r.priority.expect("by priority")).collect();
    assert!(p.iter().all(|&p| p > params.improved.planning_threshold), "{p:?}");
    assert_eq!(st.update.backups as usize, 1 + st.replayed.len());
    let (_, app) = stepped("open", params, 0, steps, 1);
    assert_eq!(step_of(&app).replayed, st.replayed, "the same seed, the same sweep");
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    let head = format!("planning by priority: {} backups", st.replayed.len());
    assert!(shown.contains(&head), "{shown}");
    assert!(shown.contains("|δ|"), "{shown}");
    if q.len > 0 {
        assert!(shown.contains(&format!("{} queued, next Q(", q.len)), "{shown}");
    }
    snap!("../../../snapshots", "step_panel_priority_open_seed1_120x40", t);
}

#[test]
fn n_runs_ten_episodes_and_running_fast_hides_the_panel() {
    let (mut worker, mut app) = stepped("close", Params::default(), 0, 1, 2);
    let cmds = cmds(app.update(Action::TenEpisodes));
    assert_eq!(cmds.iter().filter(|c| **c == TrainerCmd::Episode).count(), 10);
    for c in cmds {
        worker.apply(c);
    }
    let snap = worker.snapshot();
    assert_eq!(snap.counts.episodes, 10);
    assert!(snap.step.is_none(), "a whole episode has no single update to show");
    worker.apply(TrainerCmd::Step);
    assert!(worker.snapshot().step.is_some());
}

/// Sends `cmds` to the worker as the run loop would (pausing is the thread's business).
pub(super) fn press(app: &mut App, worker: &mut Worker, keys: &[KeyCode]) {
    for &k in keys {
        let effects = handle_event(app, &Event::Key(KeyEvent::new(k, KeyModifiers::NONE)), Size::new(120, 40));
        deliver(worker, cmds(effects));
        sync(app, worker);
    }
}

#[test]
fn a_replayed_episode_reproduces_the_recorded_one_with_its_q_table() {
    let maze = presets::named("moving-obstacles");
    let mut worker = Worker::new(maze.clone(), Params::default(), 4).expect("world");
    let mut app = App::new(maze.clone(), Params::default(), 4, COLOR);
    // two episodes whole, a few single steps, α changed mid-episode, then more episodes
    deliver(&mut worker, vec![TrainerCmd::Episode, TrainerCmd::Episode, TrainerCmd::Step, TrainerCmd::Step]);
    sync(&mut app, &mut worker);
    press(&mut app, &mut worker, &[KeyCode::Char('A')]);
    deliver(&mut worker, vec![TrainerCmd::Episode; 6]);
    // the run to the end of episode 3, step by step, for comparison
    let mut again = Worker::new(maze, Params::default(), 4).expect("world");
    deliver(&mut again, vec![TrainerCmd::Episode, TrainerCmd::Episode, TrainerCmd::Step, TrainerCmd::Step]);
    again.apply(TrainerCmd::Rates { alpha: 0.55, gamma: 0.99, epsilon: 0.1 });
    again.apply(TrainerCmd::Episode);
    let q_after_3 = again.snapshot().values;
    sync(&mut app, &mut worker);
    // R offers the last episode; typing 3 replaces it (it is not appended); Enter: the replay
    // opens before the episode's first step
    press(&mut app, &mut worker, &[KeyCode::Char('R')]);
    assert!(matches!(&app.mode, Mode::ReplayPrompt(i) if i.text == "8"), "{:?}", app.mode);
    press(&mut app, &mut worker, &[KeyCode::Char('3')]);
    assert!(matches!(&app.mode, Mode::ReplayPrompt(i) if i.text == "3"), "{:?}", app.mode);
    press(&mut app, &mut worker, &[KeyCode::Enter]);
    let info = app.snap.as_ref().and_then(|s| s.replay.clone()).expect("replaying");
    assert_eq!((info.episode, info.pos, info.matches), (3, 0, Some(true)));
    // step 0 draws the robot at the start, not where the episode before ended
    let s = app.snap.as_deref().expect("snapshot");
    assert_eq!((s.scene.robot, s.scene.trail.as_slice()), (app.maze.start, [app.maze.start].as_slice()));
    let len = info.len.expect("recorded");
    press(&mut app, &mut worker, &[KeyCode::Right, KeyCode::Right, KeyCode::Right]);
    let third = app.snap.as_ref().and_then(|s| s.step.clone()).expect("a step");
    press(&mut app, &mut worker, &[KeyCode::Right, KeyCode::Left]);
    assert_eq!(app.snap.as_ref().and_then(|s| s.step.clone()), Some(third), "back one step is the same step");
    press(&mut app, &mut worker, &[KeyCode::End]);
    let s = app.snap.as_ref().expect("snapshot");
    let info = s.replay.clone().expect("replaying");
    assert_eq!((info.pos, info.ended, info.matches), (len, true, Some(true)), "the same moves as recorded");
    assert_eq!(s.values, q_after_3, "the Q-table of that moment");
    // Esc: back to live, where the run had gone on
    press(&mut app, &mut worker, &[KeyCode::Esc]);
    assert!(app.snap.as_ref().expect("snapshot").replay.is_none() && app.mode == Mode::Live);
    assert_eq!(app.snap.as_ref().expect("snapshot").counts.episodes, 8);
}

#[test]
fn replay_screen_and_picking_an_episode_on_the_chart() {
    let maze = presets::named("open");
    let mut worker = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    deliver(&mut worker, vec![TrainerCmd::Episode; 40]);
    sync(&mut app, &mut worker);
    // a click on the steps curve, halfway along, offers about episode 20
    let area = Rect::new(0, 0, 120, 40);
    let right = crate::tui::view::areas(&app, area).right;
    let (x, y) = (right.x + 1 + 6 + (right.width - 2 - 6) / 2, 26);
    let click =
        MouseEvent { kind: MouseEventKind::Down(MouseButton::Left), column: x, row: y, modifiers: KeyModifiers::NONE };
    handle_event(&mut app, &Event::Mouse(click), Size::new(area.width, area.height));
    let Mode::ReplayPrompt(prompt) = &app.mode else { panic!("a prompt with an episode") };
    let offered: u64 = prompt.text.parse().expect("an episode");
    assert!((15..=25).contains(&offered), "{offered}");
    press(
        &mut app,
        &mut worker,
        &[KeyCode::Enter, KeyCode::Right, KeyCode::Right, KeyCode::Right, KeyCode::Right, KeyCode::Right],
    );
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None;
    tell(&mut app, &mut worker);
    app.receive(Box::new(snap));
    let t = screen(&app, 120, 40);
    assert!(text(t.backend().buffer()).contains(&format!("REPLAY  episode {offered} · step 5 of ")));
    snap!("../../../snapshots", "replay_open_seed1_ep40_step5_120x40", t);
}

#[test]
fn side_by_side_runs_both_in_lockstep_and_says_who_converged_first() {
    use crate::live::pair::Pair;
    use crate::live::trainer::Runner;
    let maze = presets::named("open");
    let mut app = App::new(maze.clone(), Params::default(), 1, COLOR);
    let key = |c| Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
    let effects = handle_event(&mut app, &key('c'), Size::new(120, 40));
    let Mode::Compare(c) = app.mode.clone() else { panic!("open") };
    assert!(effects.contains(&Effect::StartPair(c.params)), "the runner starts the pair");
    assert_eq!(
        [c.params[0].algorithm, c.params[1].algorithm],
        [crate::learn::Algorithm::Q, crate::learn::Algorithm::Improved]
    );
    let mut pair = Pair::with_summary(&maze, &c.params, 1).expect("pair");
    for e in [key('n'), key('n'), key('n'), key('.'), key('.')] {
        for effect in handle_event(&mut app, &e, Size::new(120, 40)) {
            let Effect::Pair(cmd) = effect else { panic!("the pair's own commands: {effect:?}") };
            pair.apply(cmd);
        }
    }
    // the headless summary arrives from its own thread
    let mut snap = pair.snapshot();
    poll_until("the headless summary", || {
        snap = pair.snapshot();
        snap.reports.is_some()
    });
    let [a, b] = &snap.sides;
    assert_eq!((a.counts.episodes, b.counts.episodes), (3, 3), "the same episodes on both sides");
    assert_eq!((a.counts.episode_steps, b.counts.episode_steps), (2, 2), "and the same steps");
    // each side learns what it learns alone with the same seed
    let mut alone = Worker::new(maze.clone(), c.params[1], 1).expect("world");
    for cmd in [TrainerCmd::Episode, TrainerCmd::Episode, TrainerCmd::Episode, TrainerCmd::Step, TrainerCmd::Step] {
        alone.apply(cmd);
    }
    assert_eq!(alone.snapshot().values, b.values);
    let reports = snap.reports.clone().expect("the summary");
    let solo = |p: Params| crate::train::Trainer::new(&maze, p, 1).expect("world").train();
    assert_eq!((reports[0].episodes, reports[1].steps), (solo(c.params[0]).episodes, solo(c.params[1]).steps));
    for s in &mut snap.sides {
        s.counts.steps_per_sec = None;
    }
    for r in snap.reports.as_mut().expect("reports") {
        r.wall_ms = 0.0; // the one number that depends on the machine
    }
    app.receive_pair(Box::new(snap));
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("Who converged first") && shown.contains("episodes: "), "{shown}");
    snap!("../../../snapshots", "compare_open_q_improved_seed1_ep3_120x40", t);
    // c closes it; keys that change one run wait until then
    handle_event(&mut app, &key('1'), Size::new(120, 40));
    assert!(app.message.as_deref().is_some_and(|m| m.contains("c closes it")));
    // the message takes the view's top line whole: nothing of the header shows after it (it
    // read "side by side: c closes it firstockstep")
    let top = text(screen(&app, 120, 40).backend().buffer()).lines().next().unwrap_or_default().to_owned();
    assert_eq!(top.trim_end(), format!(" {}", app.message.as_deref().unwrap_or_default()), "{top:?}");
    let effects = handle_event(&mut app, &key('c'), Size::new(120, 40));
    assert_eq!(app.mode, Mode::Live);
    assert_eq!(effects[0], Effect::StopPair);
}

/// Plays `lesson` at turbo through the worker until its pauses: the screen (as text, the
/// machine's speed left out) and the episode at each pause.
fn play(path: &str, pauses: usize) -> Vec<(u64, String)> {
    use crate::live::trainer::Runner;
    let (maze, _, lesson) = crate::lesson::Lesson::load(std::path::Path::new(path)).expect("lesson");
    let params = lesson.start_params(0).expect("params");
    let mut worker = Worker::new(maze.clone(), params, lesson.seed).expect("world");
    let mut app = App::new(maze, params, lesson.seed, COLOR);
    app.run.lesson = Some((lesson.title.clone(), lesson.timeline.clone()));
    worker.apply(TrainerCmd::Lesson(lesson.timeline.clone()));
    worker.apply(TrainerCmd::Speed(crate::live::trainer::SPEEDS.len() - 1));
    let mut seen = Vec::new();
    while seen.len() < pauses {
        worker.apply(TrainerCmd::SetPaused(false));
        while !Runner::paused(&worker) {
            Runner::work(&mut worker, std::time::Instant::now());
        }
        let mut snap = worker.snapshot();
        snap.counts.steps_per_sec = None;
        tell(&mut app, &mut worker);
        app.receive(Box::new(snap));
        seen.push((
            app.snap.as_ref().expect("snapshot").counts.episodes,
            text(screen(&app, 120, 40).backend().buffer()),
        ));
    }
    seen
}

#[test]
fn a_lesson_played_twice_gives_the_same_screens() {
    let first = play("lessons/alpha-gamma-open.toml", 3);
    assert_eq!(first.iter().map(|p| p.0).collect::<Vec<_>>(), [10, 150, 400], "it pauses at its cues, exactly");
    assert!(
        first[2].1.contains("┌ Lesson · note ") && first[2].1.contains("Converged: a 30-move path"),
        "{}",
        first[2].1
    );
    assert!(first[2].1.contains("γ 0.10"), "the cue set γ, and the panel shows it");
    assert!(first[2].1.contains("note 4 of 6 · next at 700"), "where the notes stand: {}", first[2].1);
    assert_eq!(play("lessons/alpha-gamma-open.toml", 3), first);
}

#[test]
fn lesson_screen_and_saving_a_run_as_a_lesson() {
    let (maze, _, lesson) =
        crate::lesson::Lesson::load(std::path::Path::new("lessons/alpha-gamma-open.toml")).expect("lesson");
    let params = lesson.start_params(0).expect("params");
    let mut worker = Worker::new(maze.clone(), params, 1).expect("world");
    let mut app = App::new(maze, params, 1, COLOR);
    app.run.lesson = Some((lesson.title.clone(), lesson.timeline.clone()));
    worker.apply(TrainerCmd::Lesson(lesson.timeline.clone()));
    deliver(&mut worker, vec![TrainerCmd::Episode; 10]);
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None;
    tell(&mut app, &mut worker);
    app.receive(Box::new(snap));
    assert!(app.run.paused);
    snap!("../../../snapshots", "lesson_alpha_gamma_open_ep10_120x40", screen(&app, 120, 40));
    // a change of α by hand, then the run saved as a lesson reads back with both timelines
    app.run.paused = false;
    let effects = app.update(Action::AlphaUp);
    deliver(&mut worker, cmds(effects));
    deliver(&mut worker, vec![TrainerCmd::Episode; 3]);
    sync(&mut app, &mut worker);
    let saved = app.as_lesson().expect("a lesson");
    let back = crate::lesson::Lesson::parse(&saved.to_toml(), "saved.toml").expect("parses");
    assert_eq!(back, saved);
    assert_eq!(back.params.alpha, Some(0.3));
    assert!(back.timeline.iter().any(|c| c.episode == 10 && c.alpha == Some(0.35)), "{:?}", back.timeline);
    assert!(back.timeline.iter().any(|c| c.episode == 400 && c.pause && c.note.is_some()));
}

#[test]
fn l_never_replaces_a_lesson_file_it_goes_under_the_next_free_name() {
    let (_, mut app) = stepped("open", Params::default(), 3, 0, 1);
    let effects = app.update(Action::SaveLesson);
    let [Effect::SaveLesson { path, text }] = effects.as_slice() else { panic!("{effects:?}") };
    let dir = tempfile::tempdir().expect("dir");
    let taken = dir.path().join(path.file_name().expect("a name"));
    std::fs::write(&taken, "# my own lesson, with comments\ntitle = \"mine\"\n").expect("write");
    for _ in 0..2 {
        let effect = Effect::SaveLesson { path: taken.clone(), text: text.clone() };
        app.outcome(crate::tui::effect::perform_io(&effect).expect("a file effect"));
    }
    assert!(std::fs::read_to_string(&taken).expect("read").starts_with("# my own lesson"), "the old file is untouched");
    let stem = taken.file_stem().and_then(|s| s.to_str()).expect("stem").to_owned();
    for k in [2, 3] {
        let next = dir.path().join(format!("{stem}-{k}.toml"));
        assert_eq!(std::fs::read_to_string(&next).expect("the new one"), *text, "{}", next.display());
    }
    let said = app.message.clone().unwrap_or_default();
    assert!(said.contains(&format!("{stem}-3.toml")) && said.contains("the first name was taken"), "{said}");
}

#[test]
fn the_shipped_lessons_load() {
    for f in ["lessons/alpha-gamma-open.toml", "lessons/q-vs-sarsa-hazard.toml"] {
        let (maze, file, lesson) = crate::lesson::Lesson::load(std::path::Path::new(f)).expect(f);
        assert!(!lesson.timeline.is_empty());
        if lesson.compare.is_some() {
            assert_eq!(maze.name, "hazard");
            assert!(file.is_some_and(|p| p.ends_with("lessons/hazard.toml")), "found beside the lesson");
            assert_eq!(lesson.start_params(1).expect("params").algorithm, crate::learn::Algorithm::Sarsa);
        }
    }
}

#[test]
fn side_by_side_scales_each_maze_and_shows_each_sides_step() {
    use crate::live::pair::Pair;
    use crate::live::trainer::Runner;
    let maze = presets::named("cliff");
    let mut app = App::new(maze.clone(), Params::default(), 1, COLOR);
    app.update(Action::Compare);
    let Mode::Compare(c) = &app.mode else { panic!("open") };
    let mut pair = Pair::with_summary(&maze, &c.params, 1).expect("pair");
    pair.apply(TrainerCmd::Step);
    pair.apply(TrainerCmd::Step);
    let snap = pair.snapshot();
    let steps = snap.sides.clone().map(|s| s.step.expect("a step a side"));
    app.receive_pair(Box::new(snap));
    for (w, h, cell) in [(80, 24, 2), (120, 40, 4), (200, 60, 6)] {
        let shown = text(screen(&app, w, h).backend().buffer());
        // the 12 x 4 maze's bottom row: start, ten hazards, target, `cell` columns apart
        let row = shown.lines().find(|l| l.contains('S') && l.contains('◎')).expect("the cliff's row");
        let half: String = row.chars().take(usize::from(w / 2)).collect();
        let (s, g) = (half.find('S').expect("S"), half.find('◎').expect("◎"));
        let apart = half[s..g].chars().count();
        assert!(apart >= 11 * cell, "{w}x{h}: cells at least {cell} wide ({apart} columns S to ◎)\n{shown}");
        // each side's step, with its own numbers
        for st in &steps {
            let q = format!("{}→{}", crate::live::step::num(st.update.old), crate::live::step::num(st.update.new));
            let spaced =
                format!("{} → {}", crate::live::step::num(st.update.old), crate::live::step::num(st.update.new));
            assert!(shown.contains(&q) || shown.contains(&spaced), "{w}x{h}: {q}\n{shown}");
        }
    }
}

#[test]
fn side_by_side_fits_small_terminals_and_big_mazes() {
    use crate::live::pair::{Pair, PairSnapshot};
    use crate::live::trainer::Runner;
    let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(2);
    for maze in [presets::named("close"), crate::maze::generate::perfect(41, 41, &mut rng)] {
        let mut app = App::new(maze.clone(), Params::default(), 1, Looks { ascii: true, color: false });
        app.update(Action::Compare);
        let Mode::Compare(c) = &app.mode else { panic!("open") };
        let params = c.params;
        let mut pair = Pair::with_summary(&maze, &params, 1).expect("pair");
        pair.apply(TrainerCmd::Episode);
        let snap: PairSnapshot = pair.snapshot();
        app.receive_pair(Box::new(snap));
        for (w, h) in [(80, 24), (120, 40), (200, 60)] {
            let shown = text(screen(&app, w, h).backend().buffer());
            // drawn in ASCII: α spelled out
            assert!(
                shown.contains("Q-learning alpha 0.50") && shown.contains("improved alpha 0.50"),
                "{w}x{h}:\n{shown}"
            );
            assert!(shown.is_ascii(), "{w}x{h}: nothing outside ASCII");
        }
    }
}

#[test]
fn the_cells_an_update_changed_flash_then_stay_underlined() {
    use ratatui::style::Modifier;
    let (_, mut app) = stepped("open", Params::default(), 3, 1, 1);
    let from = step_of(&app).from;
    assert_eq!(app.view.flash, crate::tui::app::FLASH_FRAMES, "a new update starts the flash");
    let cell = |app: &App| {
        let t = screen(app, 120, 40);
        let b = t.backend().buffer().clone();
        b[(1 + 2 * from.x as u16, 2 + from.y as u16)].clone()
    };
    let flash = {
        let (r, g, b) = crate::palette::UPDATED;
        Color::Rgb(r, g, b)
    };
    let mut lit = 0;
    for _ in 0..crate::tui::app::FLASH_FRAMES {
        if cell(&app).bg == flash {
            lit += 1;
        }
        app.frame_drawn();
    }
    assert!(lit > 0 && lit < crate::tui::app::FLASH_FRAMES as usize, "on and off: lit {lit} frames");
    let after = cell(&app);
    assert_ne!(after.bg, flash, "the flash is over");
    assert!(after.modifier.contains(Modifier::UNDERLINED), "the cell stays marked");
}

#[test]
fn the_draw_explains_each_move_with_a_decaying_epsilon() {
    let params = Params { epsilon: crate::learn::Epsilon { start: 0.9, decay: 0.5, min: 0.0 }, ..Params::default() };
    let maze = presets::named("open");
    let mut worker = Worker::new(maze, params, 3).expect("world");
    worker.apply(TrainerCmd::Episode);
    worker.apply(TrainerCmd::Episode);
    // episode 3 runs at ε 0.9 × 0.5² = 0.225, to its last step
    loop {
        worker.apply(TrainerCmd::Step);
        let st = worker.snapshot().step.expect("a step");
        assert_eq!(st.epsilon, 0.225);
        assert_eq!(st.explored, st.draw < st.epsilon, "{}", st.why());
        if st.ended.is_some() {
            break;
        }
    }
}

#[test]
fn the_parameters_panel_says_when_gamma_prime_overrides_gamma() {
    let params = Params { algorithm: crate::learn::Algorithm::Improved, alpha: 0.3, gamma: 0.5, ..Params::default() };
    let (_, app) = stepped("open", params, 0, 1, 1);
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("α 0.30   γ 0.50 → γ′ 0.70"), "{shown}");
    let (_, plain) = stepped("open", Params { algorithm: crate::learn::Algorithm::Q, ..params }, 0, 1, 1);
    assert!(!text(screen(&plain, 120, 40).backend().buffer()).contains("γ′"), "plain Q-learning uses γ");
}

#[test]
fn the_live_screen_sets_the_table_against_q_star() {
    let maze = presets::named("open");
    let world = crate::world::World::new(&maze).expect("world");
    let (mut worker, app) = stepped("open", Params::default(), 50, 0, 1);
    let snap = worker.snapshot();
    let against = |gamma: f64, values: &[[f64; 4]]| {
        let q = crate::learn::QTable::from_rows(values.to_vec());
        crate::solve::exact(&world, gamma).expect("static").against(&world, &q)
    };
    assert_eq!(snap.optimal, Some(against(0.99, &snap.values)), "the table against Q* at the run's γ");
    let o = snap.optimal.expect("Q-learning on a static maze");
    let shown = text(screen(&app, 120, 40).backend().buffer());
    // in the words that fit 120 x 40, the error whole
    let line = format!(
        "against Q*: {:.0} % optimal, max |Q − Q*| {}",
        100.0 * o.optimal_moves,
        crate::live::step::num(o.max_error)
    );
    assert!(shown.contains(&line), "{line}\n{shown}");
    // a new γ is a new Q*
    worker.apply(TrainerCmd::Rates { alpha: 0.5, gamma: 0.8, epsilon: 0.1 });
    let snap = worker.snapshot();
    assert_eq!(snap.optimal, Some(against(0.8, &snap.values)));
    let (mut improved, _) =
        stepped("open", Params { algorithm: crate::learn::Algorithm::Improved, ..Params::default() }, 1, 0, 1);
    assert_eq!(improved.snapshot().optimal, None, "improved's shaped values are not Q*'s");
    let (mut moving, _) = stepped("moving-obstacles", Params::default(), 1, 0, 1);
    assert_eq!(moving.snapshot().optimal, None, "no Q* where things move");
}

#[test]
fn o_shows_q_star_on_the_maze_in_place_of_the_learned_table() {
    let maze = presets::named("open");
    let world = crate::world::World::new(&maze).expect("world");
    let (mut worker, mut app) = stepped("open", Params::default(), 20, 0, 1);
    let learned = worker.snapshot().values;
    deliver(&mut worker, cmds(app.update(Action::ToggleOptimal)));
    let snap = worker.snapshot();
    assert_eq!(snap.shown, crate::live::trainer::Shown::Optimal);
    let star = crate::solve::exact(&world, 0.99).expect("static");
    assert_eq!(snap.values, star.q.rows().to_vec(), "the maze's values are Q*'s");
    assert_ne!(snap.values, learned);
    assert_eq!(snap.greedy.as_ref().map(|p| p.len() - 1), Some(30), "Q*'s path is a shortest one");
    app.receive(Box::new(snap));
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("open · Q* (value iteration)"), "{shown}");
    deliver(&mut worker, cmds(app.update(Action::ToggleOptimal)));
    let back = worker.snapshot();
    assert_eq!(back.shown, crate::live::trainer::Shown::Learned);
    assert_eq!(back.values, learned, "and back to the learned table");
    // where there is no Q*, the title says why
    let params = Params { algorithm: crate::learn::Algorithm::Improved, ..Params::default() };
    let (mut worker, mut app) = stepped("open", params, 1, 0, 1);
    deliver(&mut worker, cmds(app.update(Action::ToggleOptimal)));
    sync(&mut app, &mut worker);
    let shown = text(screen(&app, 200, 60).backend().buffer());
    assert!(shown.contains("Q* needs a learner other than improved"), "{shown}");
}

#[test]
fn the_q_star_view_draws_the_arrows_qmaze_solve_prints_and_none_where_it_prints_a_tie() {
    // at γ 0.5 the far cells' values all come to −2 to the last bit: `solve` prints `·` there
    let maze = presets::named("zigzag-close");
    let world = crate::world::World::new(&maze).expect("world");
    let params = Params { gamma: 0.5, ..Params::default() };
    let (mut worker, mut app) = stepped("zigzag-close", params, 0, 0, 1);
    deliver(&mut worker, cmds(app.update(Action::ToggleOptimal)));
    sync(&mut app, &mut worker);
    let policy = crate::solve::exact(&world, 0.5).expect("static").policy(&world);
    let (w, h) = (120, 40);
    let t = screen(&app, w, h);
    let buf = t.backend().buffer();
    let inner = ratatui::widgets::Block::bordered().inner(crate::tui::view::areas(&app, Rect::new(0, 0, w, h)).maze);
    let g = crate::tui::view::maze::geometry(&app, app.snap.as_deref(), inner);
    let (mut ties, mut arrows) = (0, 0);
    for (y, row) in policy.iter().enumerate() {
        for (x, printed) in row.chars().enumerate() {
            let p = crate::maze::Pos::new(x as u32, y as u32);
            if !"↑↓←→·".contains(printed) || p == maze.start {
                continue;
            }
            let r = g.rect(x, y);
            let drawn = buf[(r.x + (r.width / 2).saturating_sub(1), r.y + r.height / 2)].symbol().to_owned();
            // the greedy path (◆) is drawn over the arrow
            if drawn == "◆" {
                continue;
            }
            let expected = if printed == '·' { String::from(" ") } else { printed.to_string() };
            assert_eq!(drawn, expected, "cell ({x}, {y}): solve prints {printed}");
            if printed == '·' { ties += 1 } else { arrows += 1 }
        }
    }
    assert!(ties > 10 && arrows > 50, "{ties} ties and {arrows} arrows compared");
    let shown = text(buf);
    assert!(shown.contains("zigzag-close · Q*, 33 ties"), "{shown}");
}

#[test]
fn each_new_learner_shows_its_own_update_in_the_step_panel() {
    use crate::learn::Algorithm as A;
    use crate::live::step::{Bootstrap, num};
    for (algorithm, name) in [
        (A::ExpectedSarsa, "expected_sarsa"),
        (A::DoubleQ, "double_q"),
        (A::QLambda, "q_lambda"),
        (A::SarsaLambda, "sarsa_lambda"),
    ] {
        let params = Params { algorithm, alpha: 0.3, gamma: 0.8, ..Params::default() };
        let (_, app) = stepped("open", params, 10, 5, 1);
        let st = step_of(&app);
        let u = st.update;
        let reward: f64 = st.parts.iter().map(|p| p.1).sum();
        let expected = u.old + u.alpha * (reward + u.gamma * u.next_value - u.old);
        assert!((u.new - expected).abs() < 1e-9, "{algorithm}: the numbers are the update's");
        let (eq, next) = (st.equation(), st.next_line());
        let row = app.snap.as_ref().expect("snapshot").values[app.maze.index(st.to)];
        match st.bootstrap {
            Bootstrap::Expected { epsilon } => {
                assert!(next.contains("(1 − ε)·max Q(") && next.contains("ε 0.10"), "{next}");
                let max = row.iter().copied().fold(f64::MIN, f64::max);
                let mean = row.iter().sum::<f64>() / 4.0;
                assert!((u.next_value - ((1.0 - epsilon) * max + epsilon * mean)).abs() < 1e-9, "{next}");
            }
            Bootstrap::Double { half, mean, .. } => {
                assert!(eq.starts_with(&format!("Q_{half}({}, ", st.from)), "{eq}");
                let shown = app.snap.as_ref().expect("snapshot").values[app.maze.index(st.from)][st.action.index()];
                assert_eq!(shown, mean, "the heatmap shows the halves' mean");
                assert!(next.contains(&format!("(Q_A + Q_B)/2 = {}", num(mean))), "{next}");
            }
            Bootstrap::Traces { delta, greedy, .. } => {
                assert_eq!(greedy, algorithm == A::QLambda);
                assert!(eq.starts_with("δ = ") && eq.contains(&format!("= {};", num(delta))), "{eq}");
                assert!((u.new - u.old - u.alpha * delta).abs() < 1e-9);
                assert!(next.contains("traced pair"), "{next}");
                assert!(u.backups >= 1);
            }
            other => panic!("{algorithm}: {other:?}"),
        }
        let t = screen(&app, 120, 40);
        let shown = text(t.backend().buffer());
        assert!(shown.contains(&format!("algorithm {algorithm}")), "{shown}");
        snap!("../../../snapshots", format!("step_panel_{name}_open_seed1_ep10_step5_120x40"), t);
    }
}

#[test]
fn t_shows_the_eligibility_traces_as_a_heatmap_and_back() {
    let params =
        Params { algorithm: crate::learn::Algorithm::SarsaLambda, alpha: 0.3, gamma: 0.8, ..Params::default() };
    let (mut worker, mut app) = stepped("open", params, 3, 6, 1);
    let learned = worker.snapshot().values;
    deliver(&mut worker, cmds(app.update(Action::ToggleTraces)));
    let said = app.message.clone().unwrap_or_default();
    assert!(said.contains("the pair just taken 1 × γλ = 0.40"), "the value the cursor shows: {said}");
    let snap = worker.snapshot();
    assert_eq!(snap.shown, crate::live::trainer::Shown::Traces);
    let st = snap.step.clone().expect("a step");
    // the pair just taken has trace 1 (before it decays by γλ = 0.4 for the next step)
    let just = snap.values[app.maze.index(st.from)][st.action.index()];
    assert!((just - 0.4).abs() < 1e-12, "{just}");
    let traced = snap.values.iter().flatten().filter(|&&e| e > 0.0).count();
    assert!((2..=6).contains(&traced), "the pairs of the last steps are traced: {traced}");
    assert!(snap.values.iter().flatten().all(|&e| (0.0..=1.0).contains(&e)));
    app.receive(Box::new(snap));
    let t = screen(&app, 120, 40);
    assert!(text(t.backend().buffer()).contains("open · traces e(s,a), not Q"));
    snap!("../../../snapshots", "traces_sarsa_lambda_open_seed1_ep3_step6_120x40", t);
    deliver(&mut worker, cmds(app.update(Action::ToggleTraces)));
    let back = worker.snapshot();
    assert_eq!(back.shown, crate::live::trainer::Shown::Learned);
    assert_eq!(back.values, learned, "and back to Q");
    // a learner without traces says so
    let (mut worker, mut app) = stepped("open", Params::default(), 1, 0, 1);
    deliver(&mut worker, cmds(app.update(Action::ToggleTraces)));
    sync(&mut app, &mut worker);
    assert!(text(screen(&app, 120, 40).backend().buffer()).contains("traces need Q(λ) or SARSA(λ)"));
}

#[test]
fn the_maze_shows_one_thing_at_a_time_o_and_t_switch_between_them() {
    use crate::live::trainer::Shown;
    let params = Params { algorithm: crate::learn::Algorithm::QLambda, ..Params::default() };
    let (mut worker, mut app) = stepped("open", params, 3, 2, 1);
    let mut press = |app: &mut App, a| {
        let effects = app.update(a);
        assert_eq!(effects, vec![TrainerCmd::Show(app.view.shown)], "the trainer is told");
        deliver(&mut worker, cmds(effects));
        worker.snapshot().shown
    };
    assert_eq!(press(&mut app, Action::ToggleOptimal), Shown::Optimal);
    assert_eq!(press(&mut app, Action::ToggleTraces), Shown::Traces, "T from Q* shows the traces");
    assert_eq!(press(&mut app, Action::ToggleOptimal), Shown::Optimal, "O from the traces shows Q*");
    assert_eq!(press(&mut app, Action::ToggleOptimal), Shown::Learned, "O again: the learned Q");
}

#[test]
fn the_summary_names_where_a_side_that_never_took_the_shortest_path_settled() {
    use crate::live::pair::Pair;
    use crate::live::trainer::Runner;
    let path = std::path::Path::new("lessons/q-vs-sarsa-hazard.toml");
    let (maze, _, lesson) = crate::lesson::Lesson::load(path).expect("the lesson");
    let params = [lesson.start_params(0).expect("left"), lesson.start_params(1).expect("right")];
    let mut pair = Pair::with_summary(&maze, &params, lesson.seed).expect("pair");
    let mut snap = pair.snapshot();
    poll_until("the headless summary", || {
        snap = pair.snapshot();
        snap.reports.is_some()
    });
    let reports = snap.reports.clone().expect("the summary");
    assert!(reports[0].converged, "Q-learning takes the 11-move path: {:?}", reports[0]);
    assert!(!reports[1].converged && reports[1].stable, "{:?}", reports[1]);
    assert_eq!(reports[1].path_length, Some(17), "SARSA settles on the safe path");
    let lines: Vec<String> = crate::tui::view::compare::summary_lines(&reports, &params)
        .iter()
        .map(|l| l.spans.iter().map(|s| s.content.as_ref()).collect())
        .collect();
    let shown = lines.join("\n");
    assert!(shown.contains("SARSA: stable at 17 moves (episode "), "{shown}");
}

#[test]
fn y_and_shift_y_set_the_slip_and_the_learned_table_stays() {
    let (mut worker, mut app) = stepped("open", Params::default(), 5, 0, 1);
    let learned = worker.snapshot().values;
    deliver(&mut worker, cmds(app.update(Action::SlipUp)));
    deliver(&mut worker, cmds(app.update(Action::SlipUp)));
    assert!((app.maze.slip - 0.2).abs() < 1e-12);
    assert!(app.message.as_deref().is_some_and(|m| m.contains("20 times in 100")), "{:?}", app.message);
    let snap = worker.snapshot();
    assert_eq!(snap.values, learned, "the table learned so far stays");
    assert_eq!(snap.counts.episodes, 5, "and so do the counters");
    app.receive(Box::new(snap));
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("ε 0.10   slip 0.2"), "{shown}");
    // the next episodes slip: the robot sometimes lands beside where it meant to go
    let mut slipped = false;
    for _ in 0..300 {
        worker.apply(TrainerCmd::Step);
        let st = worker.snapshot().step.expect("a step");
        let meant = st.action.apply(st.from);
        slipped |= st.from != st.to && Some(st.to) != meant;
    }
    assert!(slipped, "some move went sideways");
    for _ in 0..3 {
        deliver(&mut worker, cmds(app.update(Action::SlipDown)));
    }
    assert_eq!(app.maze.slip, 0.0, "down to 0 and no further");
}

/// The shipped lessons (the `.toml` files of `lessons/` that are lessons, not mazes).
fn shipped_lessons() -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir("lessons")
        .expect("lessons/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| std::fs::read_to_string(p).is_ok_and(|t| !t.contains("map = ")))
        .collect();
    v.sort();
    v
}

#[test]
fn every_claim_of_every_lesson_holds_headless_and_on_the_screen() {
    use crate::lesson::play::{Seen, check, judge};
    use crate::live::trainer::Runner;
    let lessons = shipped_lessons();
    assert!(lessons.len() >= 9, "eight class segments and the paper's story: {lessons:?}");
    for path in &lessons {
        let name = path.display().to_string();
        let (maze, _, lesson) = crate::lesson::Lesson::load(path).expect(&name);
        let operate_in = lesson.operate_in(&name).expect("operate_in");
        // headless: every claim of every note at its episode
        let checked = check(&lesson, &maze, operate_in.as_ref()).expect("playable");
        // (two at least: a claim that held on one seed only was no claim to keep)
        assert!(checked.len() >= 2, "{name}: its notes make claims");
        for c in &checked {
            assert!(
                c.holds,
                "{name}, episode {}, side {}: {} but the run shows {}",
                c.episode, c.side, c.claim, c.seen
            );
        }
        // on the screen: each side's worker, at turbo, paused at each claim's note
        let sides = if lesson.compare.is_some() { 2 } else { 1 };
        for side in 0..sides {
            let params = lesson.start_params(side).expect("params");
            let mut worker = Worker::new(maze.clone(), params, lesson.seed).expect("world");
            if let Some(m) = &operate_in {
                worker.apply(TrainerCmd::OperateIn(Box::new(m.clone())));
            }
            worker.apply(TrainerCmd::Lesson(lesson.timeline.clone()));
            worker.apply(TrainerCmd::Speed(crate::live::trainer::SPEEDS.len() - 1));
            for (k, cue) in lesson.timeline.iter().enumerate() {
                let Some(e) = (if side == 0 { cue.expect.as_ref() } else { cue.expect_right.as_ref() }) else {
                    continue;
                };
                assert!(cue.pause, "{name}: a note that makes a claim pauses, so the class can see it");
                while worker.snapshot().lesson.cue_paused < k + 1 {
                    worker.apply(TrainerCmd::SetPaused(false));
                    while !Runner::paused(&worker) {
                        Runner::work(&mut worker, std::time::Instant::now());
                    }
                }
                let snap = worker.snapshot();
                assert_eq!(snap.counts.episodes, cue.episode, "{name}: paused at its note");
                let mut seen = Seen {
                    path: snap.greedy.as_ref().map(|p| p.len() - 1),
                    class: snap.smoothness.name().to_owned(),
                    converged_at: snap.converged_at,
                    against: snap.optimal,
                    operation: None,
                };
                if e.operates() {
                    // b to the note's driver, m: the operational stage, run to its end tick by tick
                    use crate::live::trainer::Stage;
                    worker.apply(TrainerCmd::Driver(e.operation_driver.unwrap_or_default()));
                    worker.apply(TrainerCmd::Stage(Stage::Operational));
                    while worker.snapshot().operation.as_ref().is_some_and(|o| o.runs == 0) {
                        worker.apply(TrainerCmd::Step);
                    }
                    seen.operation = worker.snapshot().operation.and_then(|o| o.last);
                    // and back to learning, the table as it was
                    worker.apply(TrainerCmd::Stage(Stage::Learning));
                }
                for (claim, shown, holds) in judge(e, &seen) {
                    assert!(
                        holds,
                        "{name} on screen, episode {}, side {side}: {claim} but it shows {shown}",
                        cue.episode
                    );
                }
            }
        }
    }
}

#[test]
fn driving_by_hand_makes_real_updates_and_replays_as_driven() {
    let (mut worker, mut app) = stepped("open", Params { alpha: 0.3, gamma: 0.8, ..Params::default() }, 3, 0, 1);
    press(&mut app, &mut worker, &[KeyCode::Char('D')]);
    assert_eq!(app.mode, Mode::Drive);
    assert!(app.run.paused, "the policy stops while the class drives");
    // down, down, right: the robot goes where it is told, each step an update
    press(&mut app, &mut worker, &[KeyCode::Down]);
    let st = worker.snapshot().step.expect("a step");
    assert!(st.by_hand && st.action == crate::maze::Move::Down, "{st:?}");
    assert!(st.why().starts_with("by hand: you chose ↓"), "{}", st.why());
    let u = st.update;
    let reward: f64 = st.parts.iter().map(|p| p.1).sum();
    assert_eq!(u.new, u.old + u.alpha * (reward + u.gamma * u.next_value - u.old), "a real Q-learning update");
    assert_eq!((st.from, st.to), (Pos::new(0, 0), Pos::new(0, 1)));
    press(&mut app, &mut worker, &[KeyCode::Down, KeyCode::Right]);
    let snap = worker.snapshot();
    assert_eq!(snap.scene.robot, Pos::new(1, 2));
    assert_eq!(snap.counts.episode_steps, 3, "three steps into the episode, all by hand");
    app.receive(Box::new(snap));
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("DRIVING BY HAND") && shown.contains("by hand: you chose →"), "{shown}");
    snap!("../../../snapshots", "drive_open_seed1_ep3_120x40", t);
    // Esc goes back; the policy finishes the episode; the replay shows the driven moves
    press(&mut app, &mut worker, &[KeyCode::Esc]);
    assert_eq!(app.mode, Mode::Live);
    worker.apply(TrainerCmd::Episode);
    sync(&mut app, &mut worker);
    press(&mut app, &mut worker, &[KeyCode::Char('R'), KeyCode::Enter]);
    let info = app.snap.as_ref().and_then(|s| s.replay.clone()).expect("replaying");
    assert_eq!((info.episode, info.matches), (4, Some(true)), "the replay's moves are those recorded");
    press(&mut app, &mut worker, &[KeyCode::Right, KeyCode::Right, KeyCode::Right]);
    let third = app.snap.as_ref().and_then(|s| s.step.clone()).expect("a step");
    assert!(third.by_hand && third.action == crate::maze::Move::Right && third.to == Pos::new(1, 2), "{third:?}");
}

#[test]
fn with_q_star_shown_the_panel_is_value_iterations_backup_and_the_chart_its_error() {
    let params = Params { alpha: 0.3, gamma: 0.9, ..Params::default() };
    let (mut worker, mut app) = stepped("open", params, 0, 0, 1);
    // the error's curve: one point per snapshot that finds new episodes
    for _ in 0..40 {
        worker.apply(TrainerCmd::Episode);
        worker.snapshot();
    }
    deliver(&mut worker, cmds(app.update(Action::ToggleOptimal)));
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None;
    assert_eq!(snap.curves.optimal_curve.len(), 40, "every episode sampled at this pace");
    assert!(snap.curves.optimal_curve.windows(2).all(|w| w[0].0 < w[1].0));
    let last = snap.curves.optimal_curve.last().expect("a point").1;
    assert_eq!(Some(last), snap.optimal.map(|a| a.max_error), "the curve ends at the Progress panel's number");
    app.receive(Box::new(snap));
    app.view.cursor = Pos::new(13, 15);
    let t = screen(&app, 120, 40);
    let shown = text(t.backend().buffer());
    assert!(
        shown.contains("Value iteration at the cursor")
            && shown.contains("(13, 15), γ 0.90: each move's r + γ·V*(next)"),
        "{shown}"
    );
    assert!(shown.contains("→ to (14, 15): ") && shown.contains(" = −1.00 + 0.90 × "), "{shown}");
    assert!(shown.contains("Max |Q − Q*| (sampled)"), "{shown}");
    snap!("../../../snapshots", "value_iteration_panel_open_ep40_120x40", t);
}

#[test]
fn w_in_the_replay_records_the_episode_as_the_command_line_does() {
    let maze = presets::named("cliff");
    let params = Params::default();
    let mut worker = Worker::new(maze.clone(), params, 1).expect("world");
    // the keys come from a 120 x 40 screen: the recording is of that size
    let mut app = App::new(maze.clone(), params, 1, COLOR);
    deliver(&mut worker, vec![TrainerCmd::Episode; 60]);
    sync(&mut app, &mut worker);
    press(&mut app, &mut worker, &[KeyCode::Char('R'), KeyCode::Enter]);
    assert_eq!(app.mode, Mode::Replay);
    press(&mut app, &mut worker, &[KeyCode::Char('w')]);
    // the runner's part: what receiving raised is carried out, snapshot after snapshot
    let mut files = Vec::new();
    for _ in 0..200 {
        let mut snap = worker.snapshot();
        snap.counts.steps_per_sec = None;
        tell(&mut app, &mut worker);
        app.receive(Box::new(snap));
        for e in app.take_effects() {
            match e {
                Effect::Live(cmd) => worker.apply(cmd),
                Effect::SavePicture { path, text } => files.push((path, text)),
                other => panic!("{other:?}"),
            }
        }
        if app.recording.is_none() {
            break;
        }
    }
    let [(cast_path, cast_text), (svg_path, svg_text)] = files.as_slice() else { panic!("{files:?}") };
    assert_eq!(cast_path.to_str(), Some("qmaze-episode-cliff-seed1-ep60.cast"));
    assert_eq!(svg_path.to_str(), Some("qmaze-episode-cliff-seed1-ep60.svg"));
    // the very recording `qmaze replay --maze cliff --episode 60 --size 120x40` makes
    let frames = crate::tui::recording::frames(&maze, params, 1, 60, (120, 40)).expect("frames");
    assert_eq!(*cast_text, crate::tui::recording::cast(&frames, 8.0, "cliff, episode 60"));
    assert_eq!(svg_text.matches(r#"class="frame""#).count(), frames.len());
    assert!(app.message.as_deref().is_some_and(|m| m.contains(&format!("{} frames recorded", frames.len()))));
}

#[test]
fn l_names_the_maze_as_the_lesson_will_find_it_or_says_why_it_cannot() {
    let (_, mut app) = stepped("open", Params::default(), 3, 0, 1);
    // a maze file in this folder: named by its path from here, where the lesson is saved
    app.files.maze = Some(std::path::PathBuf::from("./mazes/../mazes/open.toml"));
    let effects = app.update(Action::SaveLesson);
    let [Effect::SaveLesson { path, text }] = effects.as_slice() else { panic!("{effects:?}") };
    let lesson = crate::lesson::Lesson::parse(text, "l.toml").expect("parses");
    assert_eq!(lesson.maze, "mazes/open.toml");
    assert_eq!(
        crate::lesson::maze_reference(path, std::path::Path::new(&lesson.maze)).as_deref(),
        Some("mazes/open.toml")
    );
    // a maze file outside it: L wrote maze = "../../up.toml", which check then refused
    let outside = tempfile::tempdir().expect("dir");
    let up = outside.path().join("up.toml");
    std::fs::copy("mazes/open.toml", &up).expect("copy");
    app.files.maze = Some(up);
    assert!(app.update(Action::SaveLesson).is_empty(), "nothing written");
    let said = app.message.clone().unwrap_or_default();
    assert!(
        said.starts_with("not saved: a lesson names its maze by a built-in's name or a file in the lesson's folder"),
        "{said}"
    );
}

#[test]
fn the_wind_is_marked_under_its_columns_and_the_step_panel_names_its_push() {
    let (mut worker, mut app) = stepped("windy", Params::default(), 0, 0, 1);
    // drive right four times from S (0, 3): the fourth move starts in column 3, whose wind is 1
    press(&mut app, &mut worker, &[KeyCode::Char('D'), KeyCode::Right, KeyCode::Right, KeyCode::Right, KeyCode::Right]);
    let st = worker.snapshot().step.expect("a step");
    assert_eq!((st.from, st.to, st.pushed), (Pos::new(3, 3), Pos::new(4, 2), 1), "{st:?}");
    let first = crate::tui::view::step::lines(&st)[0].to_string();
    assert_eq!(first, "step 4: robot (3, 3) → (4, 2), move right →, pushed up 1 by the wind");
    sync(&mut app, &mut worker);
    for (w, h) in [(80, 24), (120, 40), (200, 60)] {
        let t = screen(&app, w, h);
        let buf = t.backend().buffer();
        let shown = text(buf);
        // the panel's first line (wrapped at 80 columns) says it
        assert!(shown.contains("pushed up"), "{w}x{h}: {shown}");
        assert!(shown.contains("0 1 2 wind, cells up"), "{w}x{h}: the legend names the marks\n{shown}");
        // each column's mark sits under the column's cells, on the row under the maze
        let inner =
            ratatui::widgets::Block::bordered().inner(crate::tui::view::areas(&app, Rect::new(0, 0, w, h)).maze);
        let g = crate::tui::view::maze::geometry(&app, app.snap.as_deref(), inner);
        let under = g.rect(0, 6).bottom();
        for x in 0..10u32 {
            let r = g.rect(x as usize, 0);
            let marks: String = (r.x..r.right()).map(|c| buf[(c, under)].symbol().to_owned()).collect();
            // the book's row under the grid
            let want = ["0", "0", "0", "1", "1", "1", "2", "2", "1", "0"][x as usize];
            assert_eq!(marks.trim_matches(|c| c == ' ' || c == '─'), want, "{w}x{h}, column {x}: {marks:?}");
        }
    }
}

#[test]
fn a_planner_drives_with_b_and_its_plan_is_the_path_drawn() {
    use crate::live::trainer::Stage;
    let (mut worker, mut app) = stepped("close", Params::default(), 0, 0, 1);
    worker.apply(TrainerCmd::Stage(Stage::Operational));
    sync(&mut app, &mut worker);
    press(&mut app, &mut worker, &[KeyCode::Char('m')]);
    // b: the next driver, from the learned table to A*
    press(&mut app, &mut worker, &[KeyCode::Char('b')]);
    assert_eq!(app.run.driver, crate::operate::Driver::Astar);
    for _ in 0..3 {
        worker.apply(TrainerCmd::Step);
    }
    let snap = worker.snapshot();
    let path = snap.greedy.clone().expect("A* has a plan");
    assert_eq!(path.first(), Some(&snap.scene.robot), "the plan starts at the robot");
    assert_eq!(path.last(), Some(&snap.scene.target), "and ends at the target");
    assert_eq!(path.len() - 1, 36 - 3, "three ticks along close's 36-move shortest path");
    let tick = snap.operation.as_ref().and_then(|o| o.tick.as_ref()).expect("a tick");
    assert!(crate::live::operating::decision_line(&tick.decision).starts_with("A*: "), "{tick:?}");
    app.receive(Box::new(snap));
    let shown = text(screen(&app, 80, 24).backend().buffer());
    assert!(shown.contains("◆ planned path") && shown.contains("A* planner drives"), "{shown}");
}

#[test]
fn side_by_side_stops_at_either_sides_convergence_and_never_passes_the_budget() {
    use crate::live::pair::Pair;
    use crate::live::trainer::{Event, Pause, Runner};
    let maze = presets::named("open");
    let p = Params { max_episodes: 300, ..Params::default() };
    let params = [p, crate::live::pair::counterpart(p)];
    let mut pair = Pair::with_summary(&maze, &params, 1).expect("pair");
    pair.apply(TrainerCmd::Speed(crate::live::trainer::SPEEDS.len() - 1));
    let mut stops = Vec::new();
    for _ in 0..20 {
        pair.apply(TrainerCmd::SetPaused(false));
        while !pair.paused() {
            pair.work(std::time::Instant::now());
        }
        let events = pair.take_events();
        let s = pair.snapshot();
        let episodes = [s.sides[0].counts.episodes, s.sides[1].counts.episodes];
        assert!(episodes.iter().all(|&e| e <= 300), "no run passes its budget: {episodes:?}");
        assert!(events.contains(&Event::Paused(Pause::Stop)), "a stop pauses both: {events:?}");
        stops.push((episodes, super::notices(&events)));
        if episodes == [300, 300] {
            break;
        }
    }
    // each side's convergence stops both once, in lockstep, said with its learner's name
    let converged: Vec<_> = stops.iter().filter(|(_, said)| said.iter().any(|t| t.contains("converged at"))).collect();
    assert_eq!(converged.len(), 2, "{stops:?}");
    for (episodes, said) in &converged {
        assert_eq!(episodes[0], episodes[1], "both at the same episode: {said:?}");
        assert!(
            said.iter().any(|t| t.starts_with("Q-learning: ") || t.starts_with("improved Q-learning: ")),
            "{said:?}"
        );
    }
    // and the budget, reached by both, said once
    let (last, said) = stops.last().expect("stops");
    assert_eq!(*last, [300, 300]);
    assert!(said.iter().filter(|t| t.contains("episode budget is spent")).count() == 1, "{said:?}");
}

#[test]
fn side_by_side_r_asks_first_and_starts_both_afresh_with_a_new_summary() {
    let maze = presets::named("open");
    let mut app = App::new(maze.clone(), Params::default(), 1, COLOR);
    let key = |c| Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE));
    handle_event(&mut app, &key('c'), Size::new(120, 40));
    let Mode::Compare(c) = app.mode.clone() else { panic!("open") };
    // nothing trained yet: r starts afresh at once
    let effects = handle_event(&mut app, &key('r'), Size::new(120, 40));
    assert_eq!(effects, vec![Effect::StopPair, Effect::StartPair(c.params)]);
    // after some episodes, it asks, over the view
    let mut pair = crate::live::pair::Pair::with_summary(&maze, &c.params, 1).expect("pair");
    crate::live::trainer::Runner::apply(&mut pair, TrainerCmd::Episode);
    app.receive_pair(Box::new(crate::live::trainer::Runner::snapshot(&mut pair)));
    let effects = handle_event(&mut app, &key('r'), Size::new(120, 40));
    assert!(effects.is_empty(), "nothing thrown away yet: {effects:?}");
    let Mode::Confirm(q) = &app.mode else { panic!("asked: {:?}", app.mode) };
    assert!(q.question.contains("Both Q-tables of 1 episode start afresh"), "{}", q.question);
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(shown.contains("Start afresh?") && shown.contains("Q-learning") && shown.contains("improved"), "{shown}");
    // n keeps both runs and goes back to them
    assert!(handle_event(&mut app, &key('n'), Size::new(120, 40)).is_empty());
    assert!(matches!(app.mode, Mode::Compare(_)) && app.message.as_deref() == Some("kept both runs"));
    // y starts a new pair: its summary is worked out again, none is shown meanwhile
    handle_event(&mut app, &key('r'), Size::new(120, 40));
    let effects = handle_event(&mut app, &key('y'), Size::new(120, 40));
    assert_eq!(effects, vec![Effect::StopPair, Effect::StartPair(c.params)]);
    let Mode::Compare(after) = &app.mode else { panic!("back to the view") };
    assert!(after.snap.is_none(), "the old runs' summary is gone");
}
