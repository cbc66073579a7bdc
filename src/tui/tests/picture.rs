//! The picture a class reads from the back of the room: the maze's share of the screen,
//! presentation mode, four values per cell, the heatmap's scales, glyphs that read on every
//! colour, no colour, and nothing outside ASCII with `--ascii`.

use super::*;
use crate::tui::view::heat::Scale;

const SIZES: [(u16, u16); 3] = [(80, 24), (120, 40), (200, 60)];

/// The rows the maze's drawn cells take on a `w` × `h` screen.
fn maze_rows(app: &App, w: u16, h: u16) -> u16 {
    let area = crate::tui::view::maze_area(app, Rect::new(0, 0, w, h));
    let g = crate::tui::view::maze::geometry(app, app.snap.as_deref(), area);
    let last = g.rect(0, g.shown.1 - 1);
    last.bottom() - g.rect(0, 0).y
}

#[test]
fn the_maze_fills_its_share_of_the_screen() {
    let mut app = app_after("open", 20, 1);
    for (w, h) in [(120, 40), (200, 60)] {
        let share = f64::from(maze_rows(&app, w, h)) / f64::from(h);
        assert!(share >= 0.6, "{w}x{h}: the maze takes {:.0} % of the height", 100.0 * share);
    }
    app.update(Action::TogglePresentation);
    for (w, h) in [(80, 24), (120, 40), (200, 60)] {
        // presenting: cells of one size, whole characters, the largest whose rows fit
        let area = crate::tui::view::maze_area(&app, Rect::new(0, 0, w, h));
        let g = crate::tui::view::maze::geometry(&app, app.snap.as_deref(), area);
        let sizes: std::collections::BTreeSet<(u16, u16)> = (0..g.shown.1)
            .flat_map(|y| (0..g.shown.0).map(move |x| (x, y)))
            .map(|(x, y)| {
                let r = g.rect(x, y);
                (r.width, r.height)
            })
            .collect();
        assert_eq!(sizes.len(), 1, "{w}x{h} presenting: one cell size, {sizes:?}");
        let rows = maze_rows(&app, w, h);
        let (_, ch) = sizes.first().copied().expect("a cell");
        assert!(
            rows + g.shown.1 as u16 > area.height,
            "{w}x{h}: cells one row higher would not fit ({rows} rows of {})",
            area.height
        );
        assert!(f64::from(rows) / f64::from(h) >= 0.65 && ch >= 1, "{w}x{h} presenting: {rows} rows");
    }
    // a wide, flat maze grows too
    let mut flat = app_after("moving-obstacles", 0, 1);
    flat.maze = crate::maze::Maze::empty(12, 4);
    let g = crate::tui::view::maze::geometry(&flat, None, crate::tui::view::maze_area(&flat, Rect::new(0, 0, 200, 60)));
    assert!(g.cell.0 >= 6, "a 12 x 4 maze at 200 x 60 gets big cells: {:?}", g.cell);
}

/// Every glyph on the maze reads on the colour behind it: 4.5:1 at least, in every scale.
#[test]
fn every_glyph_reads_on_the_colour_behind_it() {
    let mut app = app_after("moving-obstacles", 30, 1);
    let rgb = |c: Color| match c {
        Color::Rgb(r, g, b) => Some((r, g, b)),
        Color::Black => Some((0, 0, 0)),
        Color::White => Some((255, 255, 255)),
        _ => None,
    };
    for scale in [Scale::Linear, Scale::Diverging, Scale::Rank] {
        app.view.heat = scale;
        let t = screen(&app, 120, 40);
        let buf = t.backend().buffer();
        let area = crate::tui::view::maze_area(&app, buf.area);
        let mut checked = 0;
        for y in area.top()..area.bottom() {
            for x in area.left()..area.right() {
                let c = &buf[(x, y)];
                if c.symbol() == " " || c.symbol() == "█" {
                    continue;
                }
                if let (Some(fg), Some(bg)) = (rgb(c.fg), rgb(c.bg)) {
                    let ratio = crate::palette::contrast(fg, bg);
                    assert!(ratio >= 4.5, "{scale:?}: {:?} at ({x}, {y}): {ratio:.2}", c.symbol());
                    checked += 1;
                }
            }
        }
        assert!(checked > 100, "{scale:?}: {checked} glyphs checked");
    }
}

/// The words of row `y` of `r` in `buf`.
fn words(buf: &Buffer, r: Rect, y: u16) -> Vec<String> {
    let row: String = (r.left()..r.right()).map(|x| buf[(x, y)].symbol().to_owned()).collect();
    row.split_whitespace().map(String::from).collect()
}

/// A value as drawn (a real minus sign) and its decimals.
fn parse_value(t: &str) -> (f64, usize) {
    let v: f64 = t.replace('−', "-").parse().unwrap_or_else(|_| panic!("{t:?} is not a number"));
    (v, t.split_once('.').map_or(0, |(_, d)| d.len()))
}

#[test]
fn four_values_per_cell_read_back_from_the_screen() {
    let mut app = app_after("open", 50, 1);
    app.screen = Size::new(80, 24);
    app.update(Action::ToggleFourValues);
    let said = app.message.clone().unwrap_or_default();
    assert!(said.contains("too small") && said.contains("need 11 × 3") && said.contains('F'), "{said}");
    assert!(said.ends_with("F for presentation mode, or a bigger terminal"), "{said}");
    // presenting already at 80 × 24: it does not offer presentation mode again
    let mut presenting = app.clone();
    presenting.update(Action::TogglePresentation);
    presenting.update(Action::ToggleFourValues);
    presenting.update(Action::ToggleFourValues);
    let said = presenting.message.clone().unwrap_or_default();
    assert!(said.ends_with(": a bigger terminal") && !said.contains("presentation"), "{said}");
    app.update(Action::TogglePresentation);
    app.screen = Size::new(200, 60);
    let t = screen(&app, 200, 60);
    let buf = t.backend().buffer();
    let area = crate::tui::view::maze_area(&app, buf.area);
    let s = app.snap.as_deref().expect("snapshot");
    let g = crate::tui::view::maze::geometry(&app, Some(s), area);
    let slots = g.four_slots(&app).expect("cells large enough in presentation mode");
    let (mut read, mut decimals) = (0, std::collections::BTreeSet::new());
    for vy in 0..g.shown.1 {
        for vx in 0..g.shown.0 {
            let p = Pos::new(vx as u32, vy as u32);
            if app.maze.is_wall(p) {
                continue;
            }
            let r = g.rect(vx, vy);
            let (c, m) = (r.x + slots.centre.0, r.y + slots.centre.1);
            let (up, down, middle) = (words(buf, r, m - 1), words(buf, r, m + 1), words(buf, r, m));
            let row = s.values[app.maze.index(p)];
            // left, the glyph or arrow at the centre (blank before a cell's first value), right
            let (left, right) = (&middle[0], &middle[middle.len() - 1]);
            assert!(
                up.len() == 1 && down.len() == 1 && (2..=3).contains(&middle.len()),
                "{p:?}: {up:?} {middle:?} {down:?}"
            );
            let shown = [&up[0], &down[0], left, right].map(|t| parse_value(t));
            let d = shown[0].1;
            assert!(shown.iter().all(|x| x.1 == d), "{p:?}: one rounding for all four: {shown:?}");
            for (a, (v, _)) in shown.iter().enumerate() {
                let unit = 0.5 * 10f64.powi(-(d as i32)) + 1e-9;
                assert!((v - row[a]).abs() <= unit, "{p:?} move {a}: {v} shown for {}", row[a]);
            }
            // a blank each side of the centre: the values never touch the glyph or each other
            assert_eq!(buf[(c - 1, m)].symbol(), " ", "{p:?}");
            assert_eq!(buf[(c + 1, m)].symbol(), " ", "{p:?}");
            assert_eq!(buf[(r.x, m)].symbol(), " ", "{p:?}: the cell's first column is blank");
            // and its last: neighbours' values two blanks apart, one from a wall
            assert_eq!(buf[(r.right() - 1, m)].symbol(), " ", "{p:?}: the cell's last column is blank");
            if p == app.maze.start || p == s.scene.robot {
                let glyph = if p == s.scene.robot { "●" } else { "S" };
                assert_eq!(buf[(c, m)].symbol(), glyph, "{p:?}: the glyph takes the centre");
            }
            decimals.insert(d);
            read += 1;
        }
    }
    assert!(read > 200, "{read} cells read back");
    assert!(decimals.contains(&1), "decimals where they fit: {decimals:?}");
    snap!("../../../snapshots", "four_values_open_ep50_present_200x60", t);
}

#[test]
fn no_colour_draws_the_heatmap_in_shading() {
    let mut app = app_after("open", 50, 1);
    app.looks.color = false;
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!(["░", "▒", "▞"].iter().all(|s| shown.contains(s)), "{shown}");
    // the highest values never in the walls' near-solid shade
    let maze: String = shown.lines().take(18).collect();
    assert!(!maze.contains('▓'), "{shown}");
    app.looks.ascii = true;
    let shown = text(screen(&app, 120, 40).backend().buffer());
    assert!([".", ":", "+"].iter().all(|s| shown.contains(s)) && shown.is_ascii(), "{shown}");
}

/// Every screen and mode at three sizes, drawn with `--ascii`: nothing outside ASCII.
#[test]
fn ascii_screens_hold_nothing_but_ascii() {
    let mut base = app_after("moving-obstacles", 30, 1);
    base.looks = Looks { ascii: true, color: true };
    let mut w = Worker::new(base.maze.clone(), Params::default(), 1).expect("world");
    for _ in 0..30 {
        w.apply(TrainerCmd::Episode);
    }
    w.apply(TrainerCmd::Step);
    let with_step = {
        let mut a = base.clone();
        sync(&mut a, &mut w);
        a
    };
    let mut modes: Vec<(&str, App)> = vec![("live", base.clone()), ("step", with_step.clone())];
    // each learner's update, and the operational stage's tick
    for (name, algorithm) in [("improved step", Algorithm::Improved), ("q-lambda step", Algorithm::QLambda)] {
        let params = Params { algorithm, ..Params::default() };
        let mut w = Worker::new(base.maze.clone(), params, 1).expect("world");
        deliver(&mut w, [vec![TrainerCmd::Episode; 30], vec![TrainerCmd::Step]].concat());
        let mut a = App::new(base.maze.clone(), params, 1, base.looks);
        sync(&mut a, &mut w);
        modes.push((name, a));
    }
    let mut operating = base.clone();
    deliver(
        &mut w,
        [vec![TrainerCmd::Stage(crate::live::trainer::Stage::Operational)], vec![TrainerCmd::Step; 5]].concat(),
    );
    operating.run.stage = crate::live::trainer::Stage::Operational;
    sync(&mut operating, &mut w);
    modes.push(("operating", operating));
    let mut help = base.clone();
    help.update(Action::Help);
    modes.push(("help", help));
    let mut present = with_step.clone();
    present.update(Action::TogglePresentation);
    present.update(Action::ToggleFourValues);
    modes.push(("present", present));
    let mut confirm = base.clone();
    confirm.update(Action::ResetQ);
    modes.push(("confirm", confirm));
    let mut picker = base.clone();
    settle(&mut picker, vec![Effect::ListMazes]);
    modes.push(("picker", picker));
    let mut prompt = base.clone();
    prompt.update(Action::Replay);
    modes.push(("replay prompt", prompt));
    let mut sweep = base.clone();
    sweep.update(Action::OpenSweep);
    modes.push(("sweep", sweep));
    let mut compare = base.clone();
    compare.update(Action::Compare);
    modes.push(("compare", compare));
    let mut editor = base.clone();
    editor.update(Action::Edit);
    modes.push(("editor", editor.clone()));
    editor.update(Action::Help);
    modes.push(("editor help", editor));
    for (name, app) in &modes {
        for (w, h) in SIZES {
            let t = screen(app, w, h);
            let shown = text(t.backend().buffer());
            let odd: String = shown.chars().filter(|c| !c.is_ascii()).collect();
            assert!(odd.is_empty(), "{name} at {w}x{h}: {odd:?}\n{shown}");
            if !name.starts_with("editor") && *name != "compare" {
                let maze = crate::tui::view::maze_area(app, Rect::new(0, 0, w, h));
                let words = text_outside(t.backend().buffer(), maze);
                // as many lone < and > as the same screen in Unicode has (comparisons), no more
                let mut unicode = app.clone();
                unicode.looks.ascii = false;
                let literal = text_outside(screen(&unicode, w, h).backend().buffer(), maze);
                let lone = |t: &str| (lone_angles(t), t.matches(['<', '>']).count());
                assert!(lone(&words).0 <= lone(&literal).1, "{name} at {w}x{h}: < or > for an arrow or ≥:\n{words}");
                assert!(!words.contains("(?)"), "{name} at {w}x{h}: a glyph without a stand-in\n{words}");
            }
        }
    }
}

/// The screen's text outside `maze` (its cells blanked), a line a row.
fn text_outside(buf: &Buffer, maze: Rect) -> String {
    let area = buf.area;
    (0..area.height)
        .map(|y| {
            (0..area.width)
                .map(|x| {
                    let inside = maze.contains(ratatui::layout::Position::new(x, y));
                    if inside { " ".to_owned() } else { buf[(x, y)].symbol().to_owned() }
                })
                .collect::<String>()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// How many `<` and `>` in `shown` are not parts of `<-`, `->`, `<=`, `>=` (or `<->`), nor cut
/// by a popup's frame.
fn lone_angles(shown: &str) -> usize {
    shown
        .lines()
        .map(|line| {
            let c: Vec<char> = line.chars().collect();
            (0..c.len())
                .filter(|&i| {
                    let (prev, next) = (i.checked_sub(1).map(|j| c[j]), c.get(i + 1).copied());
                    // beside a frame's line, an arrow may be half covered by a popup
                    match c[i] {
                        '<' => !matches!(next, Some('-' | '=' | '|' | '+')),
                        '>' => !matches!(prev, Some('-' | '|' | '+')) && next != Some('='),
                        _ => false,
                    }
                })
                .count()
        })
        .sum()
}

/// Every line of the live screen that grows with what is shown (Parameters, Progress in both
/// stages, the header, the maze's title, the key bar) at `w` × `h`: each as drawn, with the
/// width it has.
fn grown_lines(app: &App, w: u16, h: u16) -> Vec<(String, usize)> {
    use crate::tui::view::panels::{operation_lines, parameter_lines, progress_lines};
    use crate::tui::view::{keys, panels::fitted, titles};
    let a = crate::tui::view::areas(app, Rect::new(0, 0, w, h));
    let width = usize::from(a.right.width - 2);
    let s = app.snap.as_deref().expect("a snapshot");
    let mut lines: Vec<(String, usize)> = parameter_lines(app, width).into_iter().map(|l| (l, width)).collect();
    let progress = if s.operation.is_some() { operation_lines(app, s, width) } else { progress_lines(app, s, width) };
    lines.extend(progress.into_iter().map(|l| (l, width)));
    let (label, forms) = titles::header_forms(app);
    let room = usize::from(w) - label.chars().count();
    lines.push((fitted(&forms, room, app.looks.ascii), room));
    let k = crate::tui::view::maze::geometry(app, Some(s), ratatui::widgets::Block::bordered().inner(a.maze)).k;
    let room = usize::from(a.maze.width - 4);
    lines.push((titles::maze_title(app, Some(s), k, room), room));
    let bar = keys::bar(app.keymap.of(crate::tui::keymap::KeyMode::Live), &[], app.looks.ascii, w);
    lines.push((bar.spans.iter().map(|s| s.content.as_ref()).collect(), usize::from(w)));
    lines
}

#[test]
fn no_line_of_the_live_screen_is_cut_inside_a_word_at_any_size() {
    use crate::live::trainer::Stage;
    let learners = [Algorithm::Q, Algorithm::Improved, Algorithm::Sarsa, Algorithm::QLambda];
    let mut checked = 0;
    for name in presets::names() {
        let maze = presets::named(name);
        for (i, algorithm) in learners.into_iter().enumerate() {
            let params = Params { algorithm, ..Params::default() };
            let Ok(mut worker) = Worker::new(maze.clone(), params, 1) else { continue };
            // a few episodes: a greedy path, and Q* where the world is static
            deliver(&mut worker, vec![TrainerCmd::Episode; 3]);
            let mut app = App::new(maze.clone(), params, 1, COLOR);
            // one learner in four operates in another world: the header names both
            if i == 1 {
                app.run.operate_in = Some(presets::named("open-dynamic"));
            }
            let mut snap = worker.snapshot();
            // the widest the rate's line gets
            snap.counts.steps_per_sec = Some(123_456_789.0);
            tell(&mut app, &mut worker);
            app.receive(Box::new(snap));
            // and the operational stage, after one run of the learned table
            let mut operating = app.clone();
            worker.apply(TrainerCmd::Stage(Stage::Operational));
            for _ in 0..5000 {
                if worker.snapshot().operation.as_ref().is_some_and(|o| o.runs > 0) {
                    break;
                }
                worker.apply(TrainerCmd::Step);
            }
            operating.run.stage = Stage::Operational;
            sync(&mut operating, &mut worker);
            let mut spelled = [app.clone(), operating.clone()];
            for a in &mut spelled {
                a.looks.ascii = true;
            }
            for app in [&app, &operating].into_iter().chain(&spelled) {
                for (w, h) in SIZES {
                    for (line, width) in grown_lines(app, w, h) {
                        assert!(
                            crate::tui::view::ascii::spell_if(app.looks.ascii, &line).chars().count() <= width
                                && !line.ends_with('…'),
                            "{name} {algorithm:?} {:?} (ascii {}) at {w}x{h}: {line:?} in {width}",
                            app.run.stage,
                            app.looks.ascii
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 6000, "{checked}");
}

#[test]
fn a_label_past_its_forms_is_cut_after_a_whole_word() {
    use crate::tui::view::panels::fitted;
    let forms = vec![String::from("algorithm improved (shaping potential, memory 5)")];
    assert_eq!(fitted(&forms, 30, false), "algorithm improved (shaping…");
    assert_eq!(fitted(&forms, 60, false), forms[0]);
}

#[test]
fn the_key_bar_leaves_out_whole_entries_never_part_of_one() {
    let app = App::new(presets::named("open"), Params::default(), 1, COLOR);
    let keys = app.keymap.of(crate::tui::keymap::KeyMode::Live);
    let full: String =
        crate::tui::view::keys::bar(keys, &[], false, 500).spans.iter().map(|s| s.content.as_ref()).collect();
    for w in [20, 40, 60, 79, 80, 119] {
        let bar: String =
            crate::tui::view::keys::bar(keys, &[], false, w).spans.iter().map(|s| s.content.as_ref()).collect();
        assert!(bar.chars().count() <= usize::from(w), "{bar:?} in {w}");
        // what shows is whole entries of the full bar, in its order
        let entries =
            |b: &str| b.split("  ").map(|e| e.trim().to_owned()).filter(|e| !e.is_empty()).collect::<Vec<_>>();
        let (all, shown) = (entries(&full), entries(&bar));
        let mut rest = all.iter();
        assert!(shown.iter().all(|e| rest.any(|a| a == e)), "{bar:?} in {w}: not whole entries of {full:?}");
        assert!(bar.contains("? help") && bar.contains("q quit"), "help and quit always show: {bar:?}");
    }
}

/// The screens a teacher shows, at three sizes.
#[test]
fn screens_at_three_sizes() {
    let trained = app_after("open", 60, 1);
    let mut present = trained.clone();
    present.update(Action::TogglePresentation);
    let mut diverging = trained.clone();
    diverging.view.heat = Scale::Diverging;
    let mut rank = trained.clone();
    rank.view.heat = Scale::Rank;
    let mut plain = trained.clone();
    plain.looks = Looks { ascii: false, color: false };
    let mut ascii = trained.clone();
    ascii.looks = Looks { ascii: true, color: false };
    let screens = [
        ("first", app_after("open", 0, 1)),
        ("trained", trained),
        ("present", present),
        ("diverging", diverging),
        ("rank", rank),
        ("no_color", plain),
        ("ascii", ascii),
    ];
    for (name, app) in &screens {
        for (w, h) in SIZES {
            snap!("../../../snapshots", format!("picture_{name}_open_seed1_{w}x{h}"), screen(app, w, h));
        }
    }
}

/// The side-by-side view at three sizes: both whole mazes, zoomed out where they must be.
/// The side-by-side view of plain and improved Q-learning on open, seed 1, after 20 episodes
/// (the headless summary left out: its wall times depend on the machine).
fn side_by_side_after_20() -> App {
    use crate::live::pair::Pair;
    use crate::live::trainer::Runner as _;
    let maze = presets::named("open");
    let mut app = App::new(maze.clone(), Params::default(), 1, COLOR);
    app.update(Action::Compare);
    let Mode::Compare(c) = &app.mode else { panic!("open") };
    let mut pair = Pair::with_summary(&maze, &c.params, 1).expect("pair");
    for _ in 0..20 {
        pair.apply(TrainerCmd::Episode);
    }
    let mut snap = pair.snapshot();
    snap.reports = None;
    for s in &mut snap.sides {
        s.counts.steps_per_sec = None;
    }
    app.receive_pair(Box::new(snap));
    app
}

#[test]
fn side_by_side_at_three_sizes() {
    let app = side_by_side_after_20();
    for (w, h) in SIZES {
        let t = screen(&app, w, h);
        let shown = text(t.backend().buffer());
        // the mazes' rows: below the header, above the counters
        let mazes: String = shown.lines().skip(1).take_while(|l| !l.contains("episode ")).collect();
        assert!(
            mazes.matches('S').count() >= 2 && mazes.matches('●').count() >= 2,
            "{w}x{h}: both starts and robots\n{shown}"
        );
        // every size keeps both 16 x 16 mazes whole at 2 x 1 cells and up, walls drawn (at 80 x
        // 24 the charts give way, and the summary loses its box)
        assert!(!shown.contains("a square") && mazes.contains("██"), "{w}x{h}: zoomed out\n{shown}");
        snap!("../../../snapshots", format!("picture_compare_open_ep20_{w}x{h}"), t);
    }
}

#[test]
fn a_long_lesson_note_wraps_and_scrolls_at_80x24() {
    let mut app = app_after("open", 3, 1);
    app.run.lesson = Some((String::from("a long note"), Vec::new()));
    let mut snap = app.snap.clone().expect("snapshot");
    snap.lesson.note = Some(String::from(
        "First words of a note that goes on and on, about alpha and gamma and the way the values spread back from the target, one cell at a time, until the last words.",
    ));
    app.receive(snap);
    let t = screen(&app, 80, 24);
    let shown = text(t.backend().buffer());
    assert!(shown.contains("Lesson · Tab: more 3/"), "{shown}");
    assert!(shown.contains("First words"), "{shown}");
    app.update(Action::ScrollNote);
    let after = text(screen(&app, 80, 24).backend().buffer());
    assert!(!after.contains("First words") && after.contains("Lesson · Tab: more 4/"), "{after}");
    // with the notes' count too, the frame's title takes the form that fits, never cut in a word
    // (it read "Lesson · note 1 of 3 · next at 300 · Tab: m" at 80 x 24)
    let mut snap = app.snap.clone().expect("snapshot");
    snap.lesson.notes = Some((1, 3, Some(300)));
    app.receive(snap);
    let shown = text(screen(&app, 80, 24).backend().buffer());
    let frame = shown.lines().find(|l| l.contains("┌ Lesson")).expect("the lesson's frame").to_owned();
    assert!(frame.contains("┌ Lesson · 1/3 · Tab: more 4/") && frame.contains(" ─"), "{frame}");
    let wide = text(screen(&app, 120, 40).backend().buffer());
    assert!(wide.contains("Lesson · note 1 of 3 · next at 300"), "the full form where it fits: {wide}");
}

/// Glyphs of an SVG by (x, y) in tenths of a px, with their ink.
type Glyphs = std::collections::HashMap<(i64, i64), (char, String)>;
/// Rectangles of an SVG: x, y, width and fill.
type Rects = Vec<(f64, f64, f64, String)>;

/// The SVG of a screen: its `<text>` glyphs by position, its `<rect>`s, its number of texts.
fn read_svg(svg: &str) -> (Glyphs, Rects, usize) {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses as XML");
    let (mut glyphs, mut rects, mut texts) = (std::collections::HashMap::new(), Vec::new(), 0);
    for n in doc.descendants() {
        match n.tag_name().name() {
            "text" => {
                texts += 1;
                let y: f64 = n.attribute("y").expect("y").parse().expect("number");
                let xs: Vec<f64> =
                    n.attribute("x").expect("x").split(' ').map(|v| v.parse().expect("number")).collect();
                let fill = n.attribute("fill").expect("fill").to_owned();
                let text: Vec<char> = n.text().unwrap_or_default().chars().collect();
                assert_eq!(xs.len(), text.len(), "one position per character");
                for (x, c) in xs.iter().zip(text) {
                    glyphs.insert(((x * 10.0).round() as i64, (y * 10.0).round() as i64), (c, fill.clone()));
                }
            }
            "rect" if n.attribute("x").is_some() => {
                let num = |a: &str| n.attribute(a).expect(a).parse::<f64>().expect("number");
                rects.push((num("x"), num("y"), num("width"), n.attribute("fill").expect("fill").to_owned()));
            }
            _ => {}
        }
    }
    (glyphs, rects, texts)
}

#[test]
fn the_screen_as_svg_has_the_buffers_glyphs_and_colours_and_a_text_per_run() {
    use crate::tui::svg::{CELL, colours, inked, screen as svg_of, text_runs};
    let hex = |(r, g, b): (u8, u8, u8)| format!("#{r:02x}{g:02x}{b:02x}");
    let app = app_after("open", 30, 1);
    let t = screen(&app, 120, 40);
    let buf = t.backend().buffer();
    let svg = svg_of(buf);
    let (glyphs, rects, texts) = read_svg(&svg);
    let runs: usize = (0..buf.area.height).map(|y| text_runs(buf, y).len()).sum();
    assert_eq!(texts, runs, "one text element per run of one style");
    let mut checked = 0;
    for y in 0..buf.area.height {
        for x in 0..buf.area.width {
            let cell = &buf[(x, y)];
            let (bg, ink) = colours(cell);
            let (px, py) = (f64::from(x) * CELL.0, f64::from(y) * CELL.1);
            if inked(cell) {
                let key = ((px * 10.0).round() as i64, ((py + CELL.1 * 0.75) * 10.0).round() as i64);
                let (c, fill) =
                    glyphs.get(&key).unwrap_or_else(|| panic!("({x}, {y}) {:?} is in the picture", cell.symbol()));
                assert_eq!(c.to_string(), cell.symbol(), "({x}, {y})");
                assert_eq!(fill, &hex(ink), "({x}, {y}) in its ink");
                checked += 1;
            }
            // the background: the rectangle over the cell, or the terminal's own
            let over = rects.iter().find(|r| (r.1 - py).abs() < 0.01 && r.0 <= px + 0.01 && px < r.0 + r.2 - 0.01);
            assert_eq!(over.map_or(hex(crate::tui::svg::DEFAULT.0), |r| r.3.clone()), hex(bg), "({x}, {y}) background");
        }
    }
    assert!(checked > 1000, "the screen has text: {checked}");
    // the heatmap's colours are there: some cell of the maze has a background of its own
    assert!(rects.len() > 50, "{}", rects.len());
}

#[test]
fn a_small_screens_svg_snapshot() {
    let app = app_after("open", 5, 1);
    let t = screen(&app, 80, 24);
    insta::with_settings!({ snapshot_path => "../../../snapshots", prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!("svg_open_ep5_80x24", crate::tui::svg::screen(t.backend().buffer()));
    });
}

#[test]
fn p_writes_the_screen_to_a_new_file_and_never_replaces_one() {
    let dir = tempfile::tempdir().expect("dir");
    let mut app = app_after("open", 3, 1);
    app.screen = ratatui::layout::Size::new(80, 24);
    let effects = app.update(Action::SaveScreen);
    let [Effect::SavePicture { path, text }] = effects.as_slice() else { panic!("{effects:?}") };
    assert_eq!(path.to_str(), Some("qmaze-screen-open-seed1-ep3.svg"));
    assert!(text.starts_with("<svg ") && text.contains("qmaze"));
    // run in a folder where the name is taken: the picture goes under the next free name
    let taken = dir.path().join("qmaze-screen-open-seed1-ep3.svg");
    std::fs::write(&taken, "mine").expect("write");
    let effect = Effect::SavePicture { path: taken.clone(), text: text.clone() };
    let outcome = crate::tui::effect::perform_io(&effect).expect("a file effect");
    app.outcome(outcome);
    assert_eq!(std::fs::read_to_string(&taken).expect("read"), "mine", "the old file is untouched");
    let again = dir.path().join("qmaze-screen-open-seed1-ep3-2.svg");
    assert_eq!(std::fs::read_to_string(&again).expect("the new one"), *text);
    let said = app.message.clone().unwrap_or_default();
    assert!(said.contains("ep3-2.svg") && said.contains("the first name was taken"), "{said}");
}

#[test]
fn an_episode_as_a_cast_plays_back_to_the_replays_last_screen_one_frame_a_step() {
    use crate::tui::recording::{animated_svg, cast, frames};
    let maze = presets::named("cliff");
    let params = Params::default();
    let shots = frames(&maze, params, 1, 60, (100, 30)).expect("frames");
    // the episode's steps, headless: one frame each, after the frame of its start
    let mut t = crate::train::Trainer::new(&maze, params, 1).expect("world");
    for _ in 0..59 {
        t.run_episode();
    }
    let steps = t.run_episode().steps;
    assert_eq!(shots.len() as u64, steps + 1, "the start, then one frame a step");
    // the first frame is step 0, the robot at the start (the .cast began at step 1)
    let first = super::text(&shots[0]);
    assert!(first.contains(&format!("step 0 of {steps}")), "{first}");
    let text = cast(&shots, 8.0, "cliff, episode 60");
    let mut lines = text.lines();
    let header: serde_json::Value = serde_json::from_str(lines.next().expect("a header")).expect("JSON");
    assert_eq!(
        (header["version"].as_u64(), header["width"].as_u64(), header["height"].as_u64()),
        (Some(2), Some(100), Some(30))
    );
    let nz = |n: u16| std::num::NonZeroU16::new(n).expect("non-zero");
    let mut parser = vt100::Parser::new(nz(30), nz(100), 0);
    let mut events = 0;
    let mut last_time = -1.0;
    let mut sizes = Vec::new();
    for (l, shot) in lines.zip(&shots) {
        let e: serde_json::Value = serde_json::from_str(l).expect("an event line");
        let (time, kind, data) = (e[0].as_f64().expect("time"), e[1].as_str(), e[2].as_str().expect("data"));
        assert!(time > last_time && kind == Some("o"), "{l:.80}");
        last_time = time;
        parser.process(data.as_bytes());
        sizes.push(data.len());
        events += 1;
        // after each frame (a whole screen, or what changed since the last) a terminal shows
        // that step's screen, cell by cell
        let screen = parser.screen();
        for y in 0..30u16 {
            for x in 0..100u16 {
                let want = match shot[(x, y)].symbol() {
                    "" => continue,
                    "█" => " ",
                    s => s,
                };
                let got = screen.cell(y, x).map(|c| c.contents().to_owned()).unwrap_or_default();
                let got = if got.is_empty() { " ".to_owned() } else { got };
                assert_eq!(got, want, "frame {events}, ({x}, {y})");
            }
        }
    }
    assert_eq!(events, shots.len());
    // the frames after the first carry only what changed: a fraction of a whole screen
    assert!(sizes[1..].iter().all(|&s| s * 4 < sizes[0]), "{sizes:?}");
    let last = shots.last().expect("a frame");
    let top: String = (0..100u16).map(|x| last[(x, 0)].symbol().to_owned()).collect();
    assert!(top.contains("REPLAY"), "the replay's own screen: {top}");
    assert!(top.contains("a frame a step") && !top.contains("paused"), "a recording's frame says so: {top}");
    // the animated SVG: a frame each, and it parses
    let svg = animated_svg(&shots, 8.0);
    roxmltree::Document::parse(&svg).expect("XML");
    assert_eq!(svg.matches(r#"class="frame""#).count(), shots.len());
}

/// The cells an animated SVG shows at frame `k` of `n`: each visible group's rectangles
/// (a background, covering the glyphs under it) and texts (a glyph a position), in order.
fn svg_cells_at(svg: &roxmltree::Document<'_>, k: usize, n: usize, size: (u16, u16)) -> Vec<((u8, u8, u8), String)> {
    use crate::tui::svg::{CELL, DEFAULT};
    let t = (k as f64 + 0.5) / n as f64;
    let mut cells = vec![(DEFAULT.0, " ".to_owned()); usize::from(size.0) * usize::from(size.1)];
    let colour = |h: &str| {
        let v = u32::from_str_radix(h.trim_start_matches('#'), 16).expect("a colour");
        ((v >> 16) as u8, (v >> 8) as u8, v as u8)
    };
    let at = |x: f64, y: f64| usize::from((y / CELL.1) as u16) * usize::from(size.0) + (x / CELL.0).round() as usize;
    for g in svg.root_element().children().filter(|c| c.has_tag_name("g")) {
        let anim = g.children().find(|c| c.has_tag_name("animate")).expect("an animation");
        let values: Vec<&str> = anim.attribute("values").expect("values").split(';').collect();
        let times: Vec<f64> =
            anim.attribute("keyTimes").expect("times").split(';').map(|v| v.parse().expect("a time")).collect();
        let shown = times.iter().zip(&values).rfind(|(time, _)| **time <= t).is_some_and(|(_, v)| *v == "visible");
        if !shown {
            continue;
        }
        for e in g.children().filter(roxmltree::Node::is_element) {
            let num = |a: &str| e.attribute(a).map(|v| v.parse::<f64>().expect("a number"));
            if e.has_tag_name("rect") {
                let (x, y, w) = (num("x").expect("x"), num("y").expect("y"), num("width").expect("w"));
                let fill = colour(e.attribute("fill").expect("fill"));
                let from = at(x, y);
                for c in &mut cells[from..from + (w / CELL.0).round() as usize] {
                    *c = (fill, " ".to_owned());
                }
            } else if e.has_tag_name("text") {
                let y = num("y").expect("y") - CELL.1 * 0.75;
                let xs = e.attribute("x").expect("x").split(' ').map(|v| v.parse::<f64>().expect("x"));
                for (x, ch) in xs.zip(e.text().unwrap_or_default().chars()) {
                    cells[at(x, y)].1 = ch.to_string();
                }
            }
        }
    }
    cells
}

#[test]
fn an_animated_svg_shows_each_step_s_screen_drawing_only_what_changed() {
    use crate::tui::recording::{FULL_FRAME_EVERY, animated_svg, frames};
    use crate::tui::svg::{colours, inked};
    let maze = presets::named("open");
    let size = (100, 30);
    let shots = frames(&maze, Params::default(), 1, 3, size).expect("frames");
    assert!(shots.len() > 2 * FULL_FRAME_EVERY, "{} frames: the test crosses whole frames", shots.len());
    let svg = animated_svg(&shots, 8.0);
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    for (k, shot) in shots.iter().enumerate() {
        let shown = svg_cells_at(&doc, k, shots.len(), size);
        for y in 0..size.1 {
            for x in 0..size.0 {
                let cell = &shot[(x, y)];
                if cell.symbol().is_empty() {
                    continue;
                }
                let (bg, glyph) = &shown[usize::from(y) * usize::from(size.0) + usize::from(x)];
                let want = if inked(cell) { cell.symbol() } else { " " };
                assert_eq!((*bg, glyph.as_str()), (colours(cell).0, want), "frame {k} at ({x}, {y})");
            }
        }
    }
    // the static parts once a stretch: the whole is a fraction of a frame a step
    let one = crate::tui::svg::screen(&shots[0]).len();
    assert!(svg.len() * 4 < one * shots.len(), "{} bytes for {} frames of {one}", svg.len(), shots.len());
}

/// The README's pictures: the screens as SVG, made by qmaze itself, kept in
/// `snapshots/readme/`. When a screen changes this fails; `QMAZE_PICTURES=write cargo test
/// readme_pictures` draws them again (and the diff shows what changed).
#[test]
fn readme_pictures_are_the_screens_as_they_are() {
    let mut pictures: Vec<(&str, String)> = Vec::new();
    // the live screen, paused on a step, with the step panel
    let maze = presets::named("open");
    let params = Params { alpha: 0.3, gamma: 0.8, ..Params::default() };
    let mut worker = Worker::new(maze.clone(), params, 1).expect("world");
    for _ in 0..60 {
        worker.apply(TrainerCmd::Episode);
    }
    for _ in 0..4 {
        worker.apply(TrainerCmd::Step);
    }
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None;
    let mut app = App::new(maze.clone(), params, 1, COLOR);
    tell(&mut app, &mut worker);
    app.receive(Box::new(snap));
    pictures.push(("live-step-panel", crate::tui::svg::screen(screen(&app, 120, 40).backend().buffer())));
    // Q* beside it: value iteration's panel and the error's curve
    app.view.shown = crate::live::trainer::Shown::Optimal;
    worker.apply(TrainerCmd::Show(app.view.shown));
    let mut snap = worker.snapshot();
    snap.counts.steps_per_sec = None;
    tell(&mut app, &mut worker);
    app.receive(Box::new(snap));
    app.view.cursor = Pos::new(12, 14);
    pictures.push(("live-q-star", crate::tui::svg::screen(screen(&app, 120, 40).backend().buffer())));
    // side by side
    let app = side_by_side_after_20();
    pictures.push(("side-by-side", crate::tui::svg::screen(screen(&app, 120, 40).backend().buffer())));
    // the editor
    let cliff = presets::named("moving-obstacles");
    let mut ed =
        crate::tui::editor::Editor::new(cliff, Some(std::path::PathBuf::from("mazes/moving-obstacles.toml")), true);
    ed.selected = Some(0);
    let mut app = App::new(ed.maze.clone(), Params::default(), 1, COLOR);
    app.editor = Some(ed);
    app.mode = Mode::Editor;
    pictures.push(("editor", crate::tui::svg::screen(screen(&app, 120, 40).backend().buffer())));
    let dir = std::path::Path::new("snapshots/readme");
    let write = std::env::var_os("QMAZE_PICTURES").is_some_and(|v| v == "write");
    let readme = include_str!("../../../README.md");
    for (name, svg) in pictures {
        let file = dir.join(format!("{name}.svg"));
        assert!(readme.contains(&format!("snapshots/readme/{name}.svg")), "the README shows {name}");
        if write {
            std::fs::create_dir_all(dir).expect("dir");
            std::fs::write(&file, &svg).expect("write");
        } else {
            let kept = std::fs::read_to_string(&file).unwrap_or_default();
            assert!(
                kept == svg,
                "{} is not the screen as it is: QMAZE_PICTURES=write cargo test readme_pictures",
                file.display()
            );
        }
    }
}

#[test]
fn p_is_bound_to_the_picture_in_every_mode_without_text_input_and_makes_it_there() {
    use crate::tui::keymap::{Key, KeyMode, Keymap};
    let map = Keymap::default();
    let p = Key { code: KeyCode::Char('P'), ctrl: false };
    for mode in KeyMode::ALL {
        let bound = map.of(mode).action_of(p);
        match mode {
            // a letter there: typed, or a question's answer
            KeyMode::Prompt | KeyMode::Confirm | KeyMode::Generate => assert_ne!(bound, Some(Action::SaveScreen)),
            _ => assert_eq!(bound, Some(Action::SaveScreen), "{}", mode.name()),
        }
    }
    let mut app = side_by_side_after_20();
    app.screen = ratatui::layout::Size::new(120, 40);
    let effects = app.update(Action::SaveScreen);
    let [Effect::SavePicture { text, .. }] = effects.as_slice() else { panic!("{effects:?}") };
    assert!(text.contains(">SIDE BY SIDE<"), "the side-by-side screen, as it is");
    assert!(matches!(app.mode, Mode::Compare(_)), "and it stays where it was");
}

/// The lines of the lesson's box on a screen: from its frame's top to its foot, inside.
fn lesson_box_lines(shown: &str) -> Vec<String> {
    let lines: Vec<Vec<char>> = shown.lines().map(|l| l.chars().collect()).collect();
    let starts = |l: &[char], k: usize| l[k..].iter().collect::<String>().starts_with("┌ Lesson");
    let (top, col) = lines
        .iter()
        .enumerate()
        .find_map(|(y, l)| (0..l.len()).find(|&k| starts(l, k)).map(|k| (y, k)))
        .expect("the lesson's box");
    lines[top + 1..].iter().map(|l| l[col..].iter().collect::<String>()).take_while(|l| !l.starts_with('└')).collect()
}

#[test]
fn a_lesson_note_has_its_rows_beside_the_legend_and_the_heat_scale() {
    let mut app = app_after("open", 3, 1);
    app.run.lesson = Some((String::from("a long note"), Vec::new()));
    let mut snap = app.snap.clone().expect("snapshot");
    let note = "First words of a note that goes on and on, about alpha and gamma and the way the values spread back from the target, one cell at a time, over the whole maze, until the last words.";
    snap.lesson.note = Some(note.to_owned());
    app.receive(snap);
    let shown = text(screen(&app, 200, 60).backend().buffer());
    assert!(shown.contains("First words") && shown.contains("until the last words."), "the whole note: {shown}");
    assert!(!shown.contains("Tab: more"), "no scrolling needed");
    assert!(shown.contains("linear "), "the heatmap's scale stays");
    assert!(shown.contains("● robot"), "and the glyphs' legend");
    // its title and at least five lines of the note at 120 x 40, three at 80 x 24
    for (w, h, lines) in [(120, 40, 5), (80, 24, 3)] {
        let shown = text(screen(&app, w, h).backend().buffer());
        let inside = lesson_box_lines(&shown);
        assert!(inside[0].contains("a long note"), "{w}x{h}: the title first: {inside:?}");
        assert!(inside.len() > lines, "{w}x{h}: {} lines: {inside:?}\n{shown}", inside.len());
        assert!(
            shown.contains("linear ") && shown.contains("● robot"),
            "{w}x{h}: the legend and the scale stay\n{shown}"
        );
    }
}

/// Where a box's title runs into its corner (`…right┐`): it was cut. The rows of `shown` where
/// the character before a corner is neither the border nor a blank.
fn cut_titles(shown: &str) -> Vec<String> {
    shown
        .lines()
        .filter(|l| {
            let cs: Vec<char> = l.chars().collect();
            (1..cs.len()).any(|i| matches!(cs[i], '┐' | '┘') && !matches!(cs[i - 1], '─' | ' ' | '┌' | '└' | '┴' | '┬'))
        })
        .map(str::to_owned)
        .collect()
}

#[test]
fn no_box_title_is_cut_at_its_corner_at_any_size() {
    let trained = app_after("open", 60, 1);
    // Q* on aima-4x3 (it slips), and value iteration's backup at the cursor
    let maze = presets::named("aima-4x3");
    let mut worker = Worker::new(maze.clone(), Params::default(), 1).expect("world");
    deliver(&mut worker, vec![TrainerCmd::Episode; 30]);
    let mut optimal = App::new(maze, Params::default(), 1, COLOR);
    deliver(&mut worker, cmds(optimal.update(Action::ToggleOptimal)));
    sync(&mut optimal, &mut worker);
    let mut backup = optimal.clone();
    backup.view.cursor = Pos::new(0, 2);
    // the backup's result, and each move's value, whole at every size (the sums come after)
    for (w, h) in SIZES {
        let shown = text(screen(&backup, w, h).backend().buffer());
        assert!(shown.contains("Value iteration at the cursor"), "{shown}");
        let joined: String = shown
            .lines()
            .map(|l| l.trim_end_matches('│').rsplit('│').next().unwrap_or_default().trim_end().to_owned() + " ")
            .collect();
        assert!(joined.contains("V*((0, 2)) = max(↑ 0.66, ↓ 0.61, ← 0.62, → 0.57) = 0.66: ↑"), "{w}x{h}\n{shown}");
    }
    // read as a whole: the backup with slip at 80 x 24
    snap!("../../../snapshots", "q_star_backup_aima_4x3_slip_cursor_0_2_80x24", screen(&backup, 80, 24));
    let mut present = trained.clone();
    present.update(Action::TogglePresentation);
    let screens = vec![
        ("backup", backup),
        ("first", app_after("open", 0, 1)),
        ("trained", trained),
        ("present", present),
        ("optimal", optimal),
        ("windy", app_after("windy", 5, 1)),
        ("cliff", app_after("cliff", 5, 1)),
        ("side by side", side_by_side_after_20()),
    ];
    let mut cut = Vec::new();
    for (name, app) in &screens {
        for (w, h) in SIZES {
            let shown = text(screen(app, w, h).backend().buffer());
            cut.extend(cut_titles(&shown).into_iter().map(|l| format!("{name} {w}x{h}: {l}")));
        }
    }
    assert!(cut.is_empty(), "titles cut at their corner:\n{}", cut.join("\n"));
}

#[test]
fn the_heat_legend_keeps_both_ends_at_every_size() {
    for scale in [Scale::Linear, Scale::Diverging, Scale::Rank] {
        let mut app = app_after("open", 60, 1);
        app.view.heat = scale;
        for (w, h) in SIZES {
            let shown = text(screen(&app, w, h).backend().buffer());
            let legend = shown.lines().find(|l| l.starts_with(scale.name().split(' ').next().unwrap_or_default()));
            let legend = legend.unwrap_or_else(|| panic!("{w}x{h}: the legend of {}\n{shown}", scale.name()));
            assert!(legend.contains("−12.0") && legend.contains("99.0"), "{w}x{h}: {legend}");
        }
    }
}

#[test]
fn the_class_shows_after_convergence_at_every_size() {
    let app = app_after("open", 140, 1);
    let class = app.snap.as_ref().expect("snapshot").smoothness.name();
    assert!(app.snap.as_ref().is_some_and(|s| s.converged_at.is_some()), "converged by 140 episodes");
    for (w, h) in SIZES {
        let shown = text(screen(&app, w, h).backend().buffer());
        let line = shown.lines().find(|l| l.contains("shortest 30")).unwrap_or_default();
        assert!(line.contains(&format!("· {class}")), "{w}x{h}: {line}\n{shown}");
    }
}

#[test]
fn side_by_side_a_long_lesson_note_scrolls_with_tab() {
    let mut app = side_by_side_after_20();
    app.run.lesson = Some((String::from("a long note"), Vec::new()));
    let Mode::Compare(c) = &mut app.mode else { panic!("side by side") };
    let mut snap = c.snap.clone().expect("snapshot");
    snap.sides[0].lesson.note = Some(String::from(
        "First words of a note that goes on and on, about alpha and gamma and the way the values spread back from the target, one cell at a time, side by side, until the last words.",
    ));
    app.receive_pair(snap);
    for (w, h) in SIZES {
        let shown = text(screen(&app, w, h).backend().buffer());
        assert!(shown.contains("First words") && shown.contains("a long note"), "{w}x{h}\n{shown}");
    }
    let shown = text(screen(&app, 80, 24).backend().buffer());
    assert!(shown.contains("Tab: more"), "{shown}");
    app.update(Action::ScrollNote);
    let after = text(screen(&app, 80, 24).backend().buffer());
    assert!(!after.contains("First words") && after.contains("Tab: more"), "{after}");
}

#[test]
fn the_picker_cuts_names_and_descriptions_after_a_whole_word() {
    let picker = crate::tui::app::Picker::new(std::path::Path::new("mazes"), std::path::Path::new("lessons"));
    let words: std::collections::HashSet<String> = picker
        .items
        .iter()
        .flat_map(|i| [i.label.clone(), i.about.clone()])
        .flat_map(|t| t.split_whitespace().map(str::to_owned).collect::<Vec<_>>())
        .collect();
    let mut app = app_after("open", 0, 1);
    for (w, h) in SIZES {
        for selected in [0, picker.items.len() - 1] {
            app.mode = Mode::Picker(crate::tui::app::Picker { selected, ..picker.clone() });
            let shown = text(screen(&app, w, h).backend().buffer());
            let rows = shown.lines().filter(|l| l.contains("built in ·") || l.contains(".toml"));
            for row in rows {
                let inside =
                    row.split('│').find(|seg| seg.contains("built in ·") || seg.contains(".toml")).unwrap_or_default();
                // every word drawn is a whole word of a name or a description, or ends in "…"
                for word in inside.split_whitespace() {
                    let word = word.trim_end_matches('…');
                    assert!(word.is_empty() || words.contains(word), "{w}x{h}: {word:?} cut in {inside:?}");
                }
            }
        }
    }
}
