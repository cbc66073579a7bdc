//! The editor driven by key and mouse events through the app, as a user would: painting,
//! placing, undo, save and reload, a failed save, the questions it asks, and its screens.

use super::*;
use crate::tui::editor::{Editor, Prompt};

/// A fresh folder of the test's own, removed when dropped.
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("qmaze-editor-{name}-")).tempdir().expect("a temporary folder")
}

fn key(c: char) -> Event {
    Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE))
}

fn code(c: KeyCode) -> Event {
    Event::Key(KeyEvent::new(c, KeyModifiers::NONE))
}

fn ctrl(c: char) -> Event {
    Event::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL))
}

fn mouse(app: &App, kind: MouseEventKind, cell: Pos) -> Event {
    // the middle of the cell as drawn at SIZE (cells are scaled, several characters each)
    let (column, row) = editor_cell_xy(app, SIZE.width, SIZE.height, cell);
    Event::Mouse(MouseEvent { kind, column: column + 1, row: row + 1, modifiers: KeyModifiers::NONE })
}

const SIZE: Size = Size::new(120, 40);

/// An app opened by `qmaze edit FILE`: the editor first, leaving it quits.
fn editing(ed: Editor) -> App {
    let maze = presets::named("open");
    let mut app = App::new(maze, Params::default(), 1, COLOR);
    let mut ed = ed;
    ed.alone = true;
    app.editor = Some(ed);
    app.mode = Mode::Editor;
    app
}

/// Sends events as the runner would: their file effects are carried out (saves really
/// write); the trainer's commands are returned.
fn send(app: &mut App, events: &[Event]) -> Vec<TrainerCmd> {
    let mut cmds = Vec::new();
    for e in events {
        let effects = handle_event(app, e, SIZE);
        cmds.extend(settle(app, effects));
    }
    cmds
}

fn ed(app: &App) -> &Editor {
    app.editor.as_ref().expect("the editor")
}

#[test]
fn paint_place_undo_save_and_reload_through_keys_and_mouse() {
    let tmp = scratch("paint");
    let dir = tmp.path();
    let file = dir.join("small.toml");
    let mut app = editing(Editor::open(&file, Some((8, 6))).expect("a new file"));
    assert_eq!(ed(&app).maze.width(), 8);
    // a wall with Space, then a stroke of three painted cells and one erased by right-click
    send(&mut app, &[key('l'), key('l'), key(' ')]);
    assert!(ed(&app).maze.is_wall(Pos::new(2, 0)));
    let stroke = [
        mouse(&app, MouseEventKind::Down(MouseButton::Left), Pos::new(4, 1)),
        mouse(&app, MouseEventKind::Drag(MouseButton::Left), Pos::new(4, 2)),
        mouse(&app, MouseEventKind::Drag(MouseButton::Left), Pos::new(4, 3)),
        mouse(&app, MouseEventKind::Up(MouseButton::Left), Pos::new(4, 3)),
        mouse(&app, MouseEventKind::Down(MouseButton::Right), Pos::new(4, 2)),
        mouse(&app, MouseEventKind::Up(MouseButton::Right), Pos::new(4, 2)),
    ];
    send(&mut app, &stroke);
    let walls: Vec<Pos> = (0..48).map(|i| ed(&app).maze.pos(i)).filter(|&p| ed(&app).maze.is_wall(p)).collect();
    assert_eq!(walls, [Pos::new(2, 0), Pos::new(4, 1), Pos::new(4, 3)]);
    // start and target with s and t
    assert_eq!(ed(&app).cursor, Pos::new(4, 2), "the cursor follows the mouse");
    send(&mut app, &[code(KeyCode::Left), key('h'), key('s')]);
    assert_eq!(ed(&app).maze.start, Pos::new(2, 2));
    send(&mut app, &[key('l'), key('l'), key('l'), key('l'), key('t')]);
    assert_eq!(ed(&app).maze.target.start(), Pos::new(6, 2));
    // a moving obstacle patrolling (6,4)-(1,4), every 2 ticks
    send(
        &mut app,
        &[key('j'), key('j'), key('o'), key('h'), key('h'), key('h'), key('h'), key('h'), key('+'), key('>')],
    );
    let o = &ed(&app).maze.obstacles[0];
    assert_eq!((o.path.clone(), o.period), (vec![Pos::new(6, 4), Pos::new(1, 4)], 2));
    assert_eq!(ed(&app).check.problem, None, "{:?}", ed(&app).check);
    // undo the period and the waypoint, redo the waypoint
    send(&mut app, &[key('u'), key('u'), key('U')]);
    let o = &ed(&app).maze.obstacles[0];
    assert_eq!((o.path.len(), o.period), (2, 1));
    // the mouse stroke was one undo level: six levels back is before it
    let before = ed(&app).maze.clone();
    send(&mut app, &[key('u'), key('u'), key('u'), key('u'), key('u'), key('u')]);
    assert_eq!(ed(&app).maze.wall_count(), 1);
    send(&mut app, &[key('U'), key('U'), key('U'), key('U'), key('U'), key('U')]);
    assert_eq!(ed(&app).maze, before);
    // Ctrl-S writes the file; loading it gives the same maze back
    send(&mut app, &[ctrl('s')]);
    assert!(ed(&app).message.as_deref().is_some_and(|m| m.starts_with("saved")), "{:?}", ed(&app).message);
    assert!(!ed(&app).dirty());
    let back = presets::load(&file.to_string_lossy()).expect("loads");
    assert_eq!(back, ed(&app).maze);
    let others =
        std::fs::read_dir(dir).expect("dir").filter(|e| e.as_ref().is_ok_and(|e| e.file_name() != "small.toml"));
    assert_eq!(others.count(), 0, "no temporary file left");
    // saved: q leaves at once
    send(&mut app, &[key('q')]);
    assert!(app.quit);
}

#[test]
#[cfg(unix)]
fn a_failed_save_leaves_the_old_file_intact() {
    let tmp = scratch("failed");
    let dir = tmp.path();
    let file = dir.join("keep.toml");
    let good = crate::maze::format::write(&crate::maze::Maze::empty(5, 5));
    std::fs::write(&file, &good).expect("write");
    let mut app = editing(Editor::open(&file, None).expect("opens"));
    send(&mut app, &[key('l'), key(' ')]);
    // the file is now a symbolic link to another: a save refuses to replace a link, and fails
    let other = dir.join("other.toml");
    std::fs::rename(&file, &other).expect("move");
    std::os::unix::fs::symlink(&other, &file).expect("link");
    send(&mut app, &[ctrl('s')]);
    let msg = ed(&app).message.clone().unwrap_or_default();
    assert!(msg.contains("could not save") && msg.contains("nothing on disk was changed"), "{msg}");
    assert!(msg.contains("symbolic link"), "{msg}");
    assert!(std::fs::symlink_metadata(&file).expect("there").file_type().is_symlink(), "the link is left");
    assert_eq!(std::fs::read_to_string(&other).expect("still there"), good, "its target is whole");
    assert!(ed(&app).dirty(), "the edits are still unsaved");
    // quitting now asks; Esc stays
    send(&mut app, &[key('q')]);
    assert_eq!(ed(&app).prompt, Some(Prompt::Unsaved));
    send(&mut app, &[code(KeyCode::Esc)]);
    assert!(!app.quit && ed(&app).prompt.is_none());
    // once the file is back, the save goes through
    std::fs::remove_file(&file).expect("unlink");
    std::fs::rename(&other, &file).expect("back");
    send(&mut app, &[ctrl('s')]);
    assert!(presets::load(&file.to_string_lossy()).expect("loads").is_wall(Pos::new(1, 0)));
}

#[test]
fn quitting_with_unsaved_edits_asks_and_discard_loses_only_the_edits() {
    let tmp = scratch("discard");
    let dir = tmp.path();
    let file = dir.join("d.toml");
    let mut app = editing(Editor::open(&file, Some((6, 6))).expect("new"));
    send(&mut app, &[key('j'), key(' ')]);
    send(&mut app, &[key('q')]);
    assert!(!app.quit);
    assert_eq!(ed(&app).prompt, Some(Prompt::Unsaved));
    send(&mut app, &[key('d')]);
    assert!(app.quit);
    assert!(!file.exists(), "discarding writes nothing");
}

#[test]
fn ctrl_c_over_the_editors_help_quits_and_still_asks_for_unsaved_edits() {
    let tmp = scratch("help-ctrl-c");
    let file = tmp.path().join("h.toml");
    let mut app = editing(Editor::open(&file, Some((6, 6))).expect("new"));
    // with no edits: Ctrl-C over the help quits (it only closed the help)
    send(&mut app, &[key('?')]);
    assert!(ed(&app).help);
    send(&mut app, &[ctrl('c')]);
    assert!(app.quit, "Ctrl-C quits with the help open: {:?} {:?}", ed(&app).prompt, ed(&app).help);
    // with an edit: it closes the help and asks
    let mut app = editing(Editor::open(&file, Some((6, 6))).expect("new"));
    send(&mut app, &[key('j'), key(' '), key('?')]);
    send(&mut app, &[ctrl('c')]);
    assert!(!app.quit && !ed(&app).help);
    assert_eq!(ed(&app).prompt, Some(Prompt::Unsaved));
    // any other key only closes the help
    send(&mut app, &[code(KeyCode::Esc), key('?'), key('j')]);
    assert!(!ed(&app).help && !app.quit);
}

#[test]
fn comments_are_warned_about_before_a_save_drops_them() {
    let tmp = scratch("comments");
    let dir = tmp.path();
    let file = dir.join("c.toml");
    let src = presets::BUILTIN.iter().find(|(n, _)| *n == "moving-obstacles").expect("built in").1;
    std::fs::write(&file, src).expect("write");
    let mut app = editing(Editor::open(&file, None).expect("opens"));
    send(&mut app, &[key('l'), key(' '), ctrl('s')]);
    assert!(matches!(ed(&app).prompt, Some(Prompt::DropComments(_))), "{:?}", ed(&app).prompt);
    send(&mut app, &[key('n')]);
    assert_eq!(std::fs::read_to_string(&file).expect("read"), src, "no: nothing written");
    send(&mut app, &[ctrl('s'), key('y')]);
    let saved = std::fs::read_to_string(&file).expect("read");
    assert!(!crate::maze::format::has_comments(&saved));
    assert_eq!(presets::load(&file.to_string_lossy()).expect("loads"), ed(&app).maze);
}

#[test]
fn an_invalid_maze_is_not_saved_and_the_status_line_says_why() {
    let tmp = scratch("invalid");
    let dir = tmp.path();
    let file = dir.join("bad.toml");
    let mut app = editing(Editor::open(&file, Some((6, 4))).expect("new"));
    // an obstacle with one waypoint cannot patrol
    send(&mut app, &[key('j'), key('o'), ctrl('s')]);
    let msg = ed(&app).message.clone().unwrap_or_default();
    assert!(msg.starts_with("not saved") && msg.contains("two waypoints"), "{msg}");
    assert!(!file.exists());
    let t = screen(&app, 120, 40);
    assert!(text(t.backend().buffer()).contains("✗ a patrol needs at least two waypoints"));
}

#[test]
fn with_nothing_learned_yet_t_in_the_editor_trains_at_once() {
    // the live screen before any episode: no Q-table to keep, no question
    let mut app = app_after("open", 0, 1);
    send(&mut app, &[key('i'), key('l'), key(' ')]);
    let cmds = send(&mut app, &[key('T')]);
    assert!(ed_prompt_none(&app) && app.mode != Mode::Editor, "trains at once: {:?}", app.mode);
    assert!(matches!(cmds.as_slice(), [TrainerCmd::Maze { keep_q: false, .. }]), "{cmds:?}");
}

fn ed_prompt_none(app: &App) -> bool {
    app.editor.as_ref().is_none_or(|e| e.prompt.is_none())
}

#[test]
fn from_the_live_screen_edit_then_train_keeping_the_q_table() {
    let mut app = app_after("open", 30, 1);
    let mut worker = Worker::new(app.maze.clone(), Params::default(), 1).expect("world");
    for _ in 0..30 {
        worker.apply(TrainerCmd::Episode);
    }
    let learned = worker.snapshot().values;
    send(&mut app, &[key('i')]);
    assert!((app.mode == Mode::Editor));
    // a wall on a free cell, then train on the edited maze
    send(&mut app, &[key('l'), key('l'), key('l'), key(' ')]);
    assert!(send(&mut app, &[key('T')]).is_empty(), "it asks first");
    assert_eq!(ed(&app).prompt, Some(Prompt::KeepQ));
    let cmds = send(&mut app, &[key('y')]);
    assert!((app.mode != Mode::Editor));
    assert!(app.maze.is_wall(Pos::new(3, 0)));
    let [TrainerCmd::Maze { maze, keep_q: true }] = cmds.as_slice() else { panic!("{cmds:?}") };
    worker.apply(TrainerCmd::Maze { maze: maze.clone(), keep_q: true });
    assert_eq!(worker.snapshot().values, learned, "the Q-table came along");
    // the edits were never saved: quitting asks, in the editor
    send(&mut app, &[key('q')]);
    assert!((app.mode == Mode::Editor) && !app.quit);
    assert_eq!(ed(&app).prompt, Some(Prompt::Unsaved));
    send(&mut app, &[code(KeyCode::Esc)]);
    assert!(!app.quit, "stay");
    send(&mut app, &[key('q'), key('d')]);
    assert!(!app.quit, "leaving the editor from the live screen goes back to it");
    assert!((app.mode != Mode::Editor));
    // a new size starts fresh, without asking
    send(&mut app, &[key('i'), key('z'), key('1'), key('6'), key('x'), key('1'), key('2'), code(KeyCode::Enter)]);
    assert_eq!(ed(&app).maze.height(), 12);
    let cmds = send(&mut app, &[key('T')]);
    assert!(matches!(cmds.as_slice(), [TrainerCmd::Maze { keep_q: false, .. }]), "{cmds:?}");
}

#[test]
fn generate_random_perfect_and_the_papers_mazes() {
    let mut app = editing(Editor::new(crate::maze::Maze::empty(16, 16), None, false));
    send(&mut app, &[key('g'), key('r')]);
    assert_eq!(ed(&app).prompt, Some(Prompt::Random(String::from("20 1"))));
    send(&mut app, &[code(KeyCode::Enter)]);
    assert_eq!(ed(&app).maze.wall_count(), 51, "20% of 254 cells");
    assert_eq!(ed(&app).maze.walls(), crate::maze::generate::random_obstacles(16, 16, 51, 1).expect("maze").walls());
    send(&mut app, &[key('g'), key('p')]);
    assert_eq!(ed(&app).maze.cells() - ed(&app).maze.wall_count(), 7 * 7 + 48, "a spanning tree on 7 x 7 rooms");
    send(&mut app, &[key('g'), key('2')]);
    assert_eq!(ed(&app).maze.walls(), presets::named("open").walls());
    assert_eq!(ed(&app).maze.name, "untitled", "the name stays");
    assert_eq!(ed(&app).can_undo(), 3);
}

#[test]
fn random_keys_and_clicks_in_the_editor_never_panic() {
    use rand::{RngExt, SeedableRng};
    let tmp = scratch("fuzz");
    let dir = tmp.path();
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(5);
    let maze = presets::named("moving-obstacles");
    let mut app = App::new(maze, Params::default(), 3, Looks { ascii: true, color: false });
    // saves land in the scratch directory, whatever is typed after its name
    app.files.maze = Some(dir.join("m.toml"));
    let keys: Vec<char> = " stoo+=-m<>xrRcgpuU123456Tyn?qdhjkl iq".chars().collect();
    let mut size = Size::new(80, 24);
    for _ in 0..3000 {
        let ev = match rng.random_range(0..12) {
            0 => {
                size = Size::new(rng.random_range(0..200), rng.random_range(0..70));
                Event::Resize(size.width, size.height)
            }
            1 | 2 => Event::Mouse(MouseEvent {
                kind: [
                    MouseEventKind::Down(MouseButton::Left),
                    MouseEventKind::Drag(MouseButton::Left),
                    MouseEventKind::Down(MouseButton::Right),
                    MouseEventKind::Up(MouseButton::Left),
                ][rng.random_range(0..4)],
                column: rng.random_range(0..120),
                row: rng.random_range(0..40),
                modifiers: KeyModifiers::NONE,
            }),
            3 => code([KeyCode::Enter, KeyCode::Esc, KeyCode::Tab, KeyCode::Backspace][rng.random_range(0..4)]),
            4 => ctrl(['s', 'z', 'y'][rng.random_range(0..3)]),
            _ => key(keys[rng.random_range(0..keys.len())]),
        };
        handle_event(&mut app, &ev, size);
        app.quit = false;
        if app.mode != Mode::Editor {
            app.open_editor();
        }
        let mut buf = Buffer::empty(Rect::new(0, 0, size.width, size.height));
        crate::tui::view::draw(&app, buf.area, &mut buf);
    }
}

#[test]
fn editor_screens() {
    let maze = presets::named("moving-obstacles");
    let mut ed = Editor::new(maze, Some(std::path::PathBuf::from("mazes/moving-obstacles.toml")), true);
    ed.selected = Some(0);
    ed.cursor = Pos::new(3, 3);
    let app = editing(ed);
    // the selected obstacle's waypoints counted from 1, its start the first: the second is 2
    let second = app.editor.as_ref().expect("the editor").maze.obstacles[0].path[1];
    let t = screen(&app, 120, 40);
    assert_eq!(editor_cell_text(&app, t.backend().buffer(), second), "2", "{second:?}");
    // the cursor on a wall shows as brackets, not as the hole a reversed block makes
    let mut on_wall = app.clone();
    let wall = {
        let m = &on_wall.editor.as_ref().expect("the editor").maze;
        (0..m.cells()).map(|i| m.pos(i)).find(|&p| m.is_wall(p)).expect("a wall")
    };
    on_wall.editor.as_mut().expect("the editor").cursor = wall;
    let shown = screen(&on_wall, 120, 40);
    assert_eq!(editor_cell_text(&on_wall, shown.backend().buffer(), wall), "[]", "{wall:?}");
    snap!("../../../snapshots", "editor_moving_obstacles_selected_120x40", t);
    let mut app = editing(Editor::open(std::path::Path::new("new-maze.toml"), None).expect("new"));
    assert!(matches!(self::ed(&app).prompt, Some(Prompt::Size(_))), "a new file without --size asks for one");
    snap!("../../../snapshots", "editor_new_asks_size_80x24", screen(&app, 80, 24));
    send(&mut app, &[code(KeyCode::Enter), key('?')]);
    snap!("../../../snapshots", "editor_help_80x24", screen(&app, 80, 24));
}

#[test]
fn a_built_in_name_opens_a_copy_to_save_beside() {
    let mut ed = Editor::open(std::path::Path::new("zigzag-open"), None).expect("built in");
    assert_eq!(ed.maze, presets::named("zigzag-open"));
    assert_eq!(ed.path, None, "the built-in is not a file to write over");
    assert!(ed.prompt.is_none() && !ed.dirty());
    assert!(ed.save_here().is_none(), "nothing to write yet");
    assert_eq!(ed.prompt, Some(Prompt::SaveAs(String::from("zigzag-open.toml"))), "saving asks where");
}

#[test]
fn a_maze_whose_target_cannot_be_reached_is_not_saved() {
    let tmp = scratch("unreachable");
    let dir = tmp.path();
    let file = dir.join("walled.toml");
    // 3 x 3, target at the bottom right: walls on its two neighbours shut it in
    let mut app = editing(Editor::open(&file, Some((3, 3))).expect("new"));
    send(&mut app, &[key('l'), key('l'), key('j'), key(' '), key('j'), key('h'), key(' ')]);
    assert!(ed(&app).check.problem.as_deref().is_some_and(|p| p.contains("cannot be reached")), "{:?}", ed(&app).check);
    send(&mut app, &[ctrl('s')]);
    let msg = ed(&app).message.clone().unwrap_or_default();
    assert!(msg.starts_with("not saved") && msg.contains("cannot be reached"), "{msg}");
    assert!(!file.exists(), "what `qmaze check` would refuse is never written");
    // one wall off: it saves, and loads back
    send(&mut app, &[key(' '), ctrl('s')]);
    assert!(crate::maze::presets::load_usable(&file.to_string_lossy()).is_ok());
}

#[test]
fn save_as_replaces_the_suggested_name_with_what_is_typed() {
    let tmp = scratch("save-as");
    let dir = tmp.path();
    let mut ed0 = Editor::new(crate::maze::Maze::empty(4, 3), None, false);
    ed0.maze.name = String::from("open");
    let mut app = editing(ed0);
    send(&mut app, &[key('S')]);
    assert_eq!(ed(&app).prompt, Some(Prompt::SaveAs(String::from("open.toml"))), "the suggestion");
    let target = dir.join("mine.toml").display().to_string();
    let typed: Vec<Event> = target.chars().map(key).collect();
    send(&mut app, &typed);
    assert_eq!(ed(&app).prompt, Some(Prompt::SaveAs(target.clone())), "typing replaced it, not appended");
    send(&mut app, &[code(KeyCode::Enter)]);
    assert!(std::path::Path::new(&target).is_file(), "{:?}", ed(&app).message);
    // Backspace first keeps the suggestion to edit
    send(&mut app, &[key('S'), code(KeyCode::Backspace)]);
    assert_eq!(ed(&app).prompt, Some(Prompt::SaveAs(String::new())), "Backspace on a suggestion clears it");
}

#[test]
fn a_movers_period_goes_up_to_the_file_formats_limit() {
    let mut app = editing(Editor::new(crate::maze::Maze::empty(6, 4), None, false));
    send(&mut app, &[key('o'), key('l'), key('l'), key('+')]);
    let limit = crate::maze::format::MAX_PERIOD as u32;
    if let Some(e) = app.editor.as_mut() {
        e.maze.obstacles[0].period = limit - 1;
    }
    send(&mut app, &[key('>'), key('>')]);
    assert_eq!(ed(&app).maze.obstacles[0].period, limit, "one more, then no further");
    assert!(ed(&app).check.problem.is_none(), "{:?}", ed(&app).check);
}

#[test]
fn a_file_changed_on_disk_meanwhile_is_not_overwritten_without_asking() {
    let tmp = scratch("changed");
    let dir = tmp.path();
    let file = dir.join("shared.toml");
    std::fs::write(&file, crate::maze::format::write(&crate::maze::Maze::empty(5, 4))).expect("write");
    // two editors on one file: the other one saves first
    let mut mine = editing(Editor::open(&file, None).expect("opens"));
    let mut theirs = editing(Editor::open(&file, None).expect("opens"));
    send(&mut theirs, &[key('l'), key(' '), ctrl('s')]);
    assert!(ed(&theirs).message.as_deref().is_some_and(|m| m.starts_with("saved")), "{:?}", ed(&theirs).message);
    let their_text = std::fs::read_to_string(&file).expect("read");
    send(&mut mine, &[key('j'), key(' '), ctrl('s')]);
    assert!(matches!(&ed(&mine).prompt, Some(Prompt::ChangedOnDisk(p)) if p == &file), "{:?}", ed(&mine).prompt);
    assert_eq!(std::fs::read_to_string(&file).expect("read"), their_text, "their change is kept while asking");
    let shown = text(screen(&mine, 120, 40).backend().buffer());
    assert!(shown.contains("changed on disk since it was read"), "{shown}");
    // n keeps theirs; asked again, y writes mine over it
    send(&mut mine, &[key('n')]);
    assert_eq!(std::fs::read_to_string(&file).expect("read"), their_text);
    send(&mut mine, &[ctrl('s'), key('y')]);
    assert!(presets::load(&file.to_string_lossy()).expect("loads").is_wall(Pos::new(0, 1)), "mine now");
    // and my next save needs no question: the file is as I left it
    send(&mut mine, &[key(' '), ctrl('s')]);
    assert!(ed(&mine).prompt.is_none() && !ed(&mine).dirty(), "{:?}", ed(&mine).prompt);
}

/// The screen position of the first column of the editor's cell `p` on a `w` × `h` screen.
fn editor_cell_xy(app: &App, w: u16, h: u16, p: Pos) -> (u16, u16) {
    let ed = app.editor.as_ref().expect("the editor");
    let screen = Rect::new(0, 0, w, h);
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .find(|&(x, y)| crate::tui::editor::view::cell_at(ed, screen, x, y) == Some(p))
        .expect("the cell is on screen")
}

/// What the editor's cell `p` shows on the screen `buf`, its blanks left out (a label of one or
/// two characters, whatever the cell's size).
fn editor_cell_text(app: &App, buf: &Buffer, p: Pos) -> String {
    let ed = app.editor.as_ref().expect("the editor");
    let screen = buf.area;
    (0..screen.height)
        .flat_map(|y| (0..screen.width).map(move |x| (x, y)))
        .filter(|&(x, y)| crate::tui::editor::view::cell_at(ed, screen, x, y) == Some(p))
        .map(|xy| buf[xy].symbol().to_string())
        .collect::<String>()
        .replace(' ', "")
}

#[test]
fn the_editor_scales_a_small_maze_like_the_live_screen() {
    // an 8 x 6 maze at 120 x 40: cells of 10 x 5 (the largest 2s x s the box holds), centred
    let app = editing(Editor::open(std::path::Path::new("small.toml"), Some((8, 6))).expect("a new file"));
    let ed = app.editor.as_ref().expect("the editor");
    let whole = Rect::new(0, 0, 120, 40);
    let cells: Vec<(u16, u16)> = (0..40)
        .flat_map(|y| (0..120).map(move |x| (x, y)))
        .filter(|&(x, y)| crate::tui::editor::view::cell_at(ed, whole, x, y) == Some(Pos::new(0, 0)))
        .collect();
    assert_eq!(cells.len(), 50, "a cell of 10 x 5 characters");
    let (x0, x1) = (editor_cell_xy(&app, 120, 40, Pos::new(0, 0)).0, editor_cell_xy(&app, 120, 40, Pos::new(7, 0)).0);
    let t = screen(&app, 120, 40).backend().buffer().clone();
    let row = editor_cell_xy(&app, 120, 40, Pos::new(0, 0)).1;
    let line: Vec<&str> = (0..120).map(|x| t[(x, row - 1)].symbol()).collect();
    let (left, right) =
        (line.iter().position(|&c| c == "┌").expect("box"), line.iter().position(|&c| c == "┐").expect("box"));
    assert_eq!(
        usize::from(x0) - left - 1,
        right - 1 - usize::from(x1 + 9),
        "grid centred in its box: {}",
        line.concat()
    );
    assert_eq!(editor_cell_text(&app, &t, Pos::new(0, 0)), "S");
}

#[test]
fn a_small_maze_in_the_editor_at_120x40() {
    // 8 x 6 drew as 16 x 6 characters in a 22-wide box; now scaled and centred
    let mut app = editing(Editor::open(std::path::Path::new("small.toml"), Some((8, 6))).expect("a new file"));
    send(&mut app, &[key('l'), key('l'), key(' '), key('j'), key('o'), key('l'), key('l'), key('+')]);
    snap!("../../../snapshots", "editor_small_8x6_120x40", screen(&app, 120, 40));
}

#[test]
fn the_editors_lines_of_input_start_with_their_suggestion_and_take_only_what_they_mean() {
    // z: the size shown is a suggestion; typing replaces it (it read 16x163 after a 3)
    let mut app = editing(Editor::new(crate::maze::Maze::empty(16, 16), None, false));
    let type_all = |app: &mut App, s: &str| {
        send(app, &s.chars().map(key).collect::<Vec<_>>());
    };
    send(&mut app, &[key('z')]);
    type_all(&mut app, "12x10");
    assert_eq!(ed(&app).prompt, Some(Prompt::Size(String::from("12x10"))));
    send(&mut app, &[code(KeyCode::Enter)]);
    assert_eq!((ed(&app).maze.width(), ed(&app).maze.height()), (12, 10));
    // g r: the density line is a suggestion too, and a third number is refused, not dropped
    send(&mut app, &[key('g'), key('r')]);
    type_all(&mut app, "20 90 1");
    assert_eq!(ed(&app).prompt, Some(Prompt::Random(String::from("20 90 1"))));
    send(&mut app, &[code(KeyCode::Enter)]);
    assert!(ed(&app).prompt.is_some(), "refused: the line stays open");
    assert!(ed(&app).message.as_deref().unwrap_or_default().contains("density in percent"), "{:?}", ed(&app).message);
    send(&mut app, &[code(KeyCode::Esc)]);
    // S: a name is kept whole (it was cut to 200 characters, its .toml with it) and checked
    send(&mut app, &[key('S')]);
    type_all(&mut app, &"L".repeat(304));
    let typed = match &ed(&app).prompt {
        Some(Prompt::SaveAs(t)) => t.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(typed.len(), 304, "every character typed");
    send(&mut app, &[code(KeyCode::Enter)]);
    let said = ed(&app).message.clone().unwrap_or_default();
    assert!(said.contains("a file name is at most 255 bytes; this one is 309"), "{said}");
    assert!(matches!(ed(&app).prompt, Some(Prompt::SaveAs(_))), "still asking");
}

#[test]
fn a_name_without_an_extension_is_saved_as_toml() {
    assert_eq!(crate::tui::editor::keys::save_path(" mine ").expect("a name"), std::path::PathBuf::from("mine.toml"));
    assert_eq!(crate::tui::editor::keys::save_path("a/b.txt").expect("a name"), std::path::PathBuf::from("a/b.txt"));
    assert!(crate::tui::editor::keys::save_path("  ").is_err());
}
