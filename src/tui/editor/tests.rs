//! The editor's edits, undo and questions, without a screen.

use super::*;

fn editor() -> Editor {
    Editor::new(Maze::empty(6, 4), None, false)
}

#[test]
fn edits_undo_and_redo_level_by_level() {
    let mut ed = editor();
    assert!(!ed.dirty());
    ed.cursor = Pos::new(2, 1);
    ed.toggle_wall();
    ed.cursor = Pos::new(3, 1);
    ed.toggle_wall();
    assert_eq!(ed.maze.wall_count(), 2);
    assert!(ed.dirty());
    ed.undo();
    assert_eq!(ed.maze.wall_count(), 1);
    ed.undo();
    assert!(!ed.dirty(), "back where it started");
    ed.undo();
    assert_eq!(ed.message.as_deref(), Some("nothing to undo"));
    ed.redo();
    ed.redo();
    assert_eq!(ed.maze.wall_count(), 2);
    // a new edit drops what could be redone
    ed.undo();
    ed.cursor = Pos::new(0, 3);
    ed.toggle_wall();
    ed.redo();
    assert_eq!(ed.message.as_deref(), Some("nothing to redo"));
    assert!(ed.maze.is_wall(Pos::new(0, 3)) && !ed.maze.is_wall(Pos::new(3, 1)));
}

#[test]
fn start_and_target_are_never_walls() {
    let mut ed = editor();
    ed.cursor = ed.maze.start;
    ed.toggle_wall();
    assert_eq!(ed.maze.wall_count(), 0);
    assert_eq!(ed.can_undo(), 0, "an edit that changed nothing leaves no level");
    ed.cursor = Pos::new(2, 2);
    ed.toggle_wall();
    ed.place_target();
    assert!(!ed.maze.is_wall(Pos::new(2, 2)));
    assert_eq!(ed.maze.target.start(), Pos::new(2, 2));
    ed.place_start();
    assert!(ed.message.as_deref().is_some_and(|m| m.contains("target is there")));
}

#[test]
fn an_obstacle_gets_waypoints_motion_and_period() {
    let mut ed = editor();
    ed.cursor = Pos::new(1, 1);
    ed.add_obstacle();
    assert!(ed.check.problem.as_deref().is_some_and(|p| p.contains("two waypoints")), "{:?}", ed.check);
    ed.cursor = Pos::new(4, 1);
    ed.add_waypoint();
    assert_eq!(ed.check.problem, None);
    ed.cycle_motion();
    ed.period(true);
    ed.period(true);
    let o = &ed.maze.obstacles[0];
    assert_eq!(
        (o.motion, o.period, o.path.clone()),
        (crate::maze::Motion::Loop, 3, vec![Pos::new(1, 1), Pos::new(4, 1)])
    );
    // Tab: the obstacle, the target, none
    ed.selected = None;
    ed.select_next();
    ed.select_next();
    assert_eq!(ed.selected, Some(1));
    ed.cursor = Pos::new(5, 0);
    ed.add_waypoint();
    assert_eq!(ed.maze.target.motion, crate::maze::Motion::Patrol);
    ed.delete_selected();
    assert_eq!(ed.maze.target, crate::maze::Mover::fixed(Pos::new(5, 3)));
}

#[test]
fn a_random_obstacle_gets_an_area() {
    let mut ed = editor();
    ed.cursor = Pos::new(2, 1);
    ed.add_obstacle();
    ed.cycle_motion();
    ed.cycle_motion();
    assert_eq!(ed.maze.obstacles[0].motion, crate::maze::Motion::Random);
    ed.cursor = Pos::new(1, 1);
    ed.area(false);
    ed.cursor = Pos::new(4, 2);
    ed.area(false);
    let want = crate::maze::Area { min: Pos::new(1, 1), max: Pos::new(4, 2) };
    assert_eq!(ed.maze.obstacles[0].area, Some(want));
    assert_eq!(ed.check.problem, None);
    // an area that leaves out where it starts is refused by the status line
    ed.cursor = Pos::new(3, 3);
    ed.area(false);
    ed.cursor = Pos::new(5, 3);
    ed.area(false);
    assert!(ed.check.problem.as_deref().is_some_and(|p| p.contains("outside its area")), "{:?}", ed.check);
    ed.area(true);
    assert_eq!((ed.maze.obstacles[0].area, ed.check.problem.clone()), (None, None));
}

#[test]
fn keeping_the_q_table_is_asked_only_for_the_same_shape() {
    let mut ed = editor();
    ed.learning = Some((6, 4, 24));
    ed.train(None);
    assert_eq!(ed.prompt, Some(Prompt::KeepQ));
    ed.prompt = None;
    ed.train(Some(true));
    assert!(matches!(ed.take_requests().as_slice(), [super::Request::Exit(Exit::Train { keep_q: true, .. })]));
    let mut ed = editor();
    ed.learning = Some((8, 8, 64));
    ed.train(None);
    assert!(
        matches!(ed.take_requests().as_slice(), [super::Request::Exit(Exit::Train { keep_q: false, .. })]),
        "another shape starts fresh"
    );
}
