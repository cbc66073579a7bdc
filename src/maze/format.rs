//! The TOML maze format: parse with exact error locations, and write back.
//!
//! ```toml
//! name = "corridor"
//! description = "optional"
//! wind = [0, 1, 2, 0]   # optional: each column's push upward after a move (0 to the height)
//! wind_noise = true     # optional: a windy column's push varies by -1, 0 or +1
//! map = """
//! S..#
//! ..#G
//! """
//!
//! [target]              # optional; the target starts at G
//! motion = "patrol"     # static | patrol | loop | random | evade
//! path = [[3, 1], [3, 0]]
//! period = 2            # ticks per move
//!
//! [[obstacle]]          # any number
//! motion = "random"     # patrol | loop | random | park (along its path once, then stays)
//! path = [[1, 1]]       # the first waypoint is where it starts
//! area = [[0, 0], [2, 1]]
//! stage = "operational" # optional: there in the operational stage only (default "both")
//! ```

use std::ops::Range;

use serde::Deserialize;
use toml::Spanned;

use super::{Area, CellKind, Maze, Motion, Mover, Pos, Rewards, to_u32};
use crate::files::FileError;
use crate::files::Location;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaze {
    name: Option<String>,
    description: Option<String>,
    map: Spanned<String>,
    target: Option<Spanned<RawMover>>,
    #[serde(default)]
    obstacle: Vec<Spanned<RawMover>>,
    rewards: Option<RawRewards>,
    slip: Option<Spanned<f64>>,
    hazard_ends: Option<bool>,
    on_hazard: Option<Spanned<String>>,
    wind: Option<Spanned<Vec<Spanned<i64>>>>,
    wind_noise: Option<Spanned<bool>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRewards {
    preset: Option<Spanned<String>>,
    step: Option<Spanned<f64>>,
    bump: Option<Spanned<f64>>,
    collision: Option<Spanned<f64>>,
    goal: Option<Spanned<f64>>,
    hazard: Option<Spanned<f64>>,
    exit: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMover {
    motion: Spanned<Motion>,
    #[serde(default)]
    path: Vec<Spanned<Xy>>,
    area: Option<Spanned<Corners>>,
    period: Option<Spanned<i64>>,
    stage: Option<Spanned<StageTag>>,
}

/// When a moving obstacle is there.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum StageTag {
    /// Learning and operating.
    Both,
    /// The operational stage only.
    Operational,
}

/// Exactly two of `T` from a TOML array (serde's fixed arrays let a third pass unseen);
/// `what` says what a wrong count should have been, given the count.
pub(crate) fn exactly_two<'de, D, T>(d: D, what: impl FnOnce(usize) -> String) -> Result<[T; 2], D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    let v = Vec::<T>::deserialize(d)?;
    let n = v.len();
    <[T; 2]>::try_from(v).map_err(|_| serde::de::Error::custom(what(n)))
}

/// A cell as the file writes it, `[x, y]`: exactly two numbers (`[3, 2, 1]` is an error).
#[derive(Debug, Clone, Copy)]
struct Xy([i64; 2]);

impl<'de> Deserialize<'de> for Xy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        exactly_two(d, |n| format!("a cell is [x, y]: two numbers, not {n}")).map(Self)
    }
}

/// An area as the file writes it, `[[x, y], [x, y]]`: exactly two corners.
#[derive(Debug, Clone, Copy)]
struct Corners([Xy; 2]);

impl<'de> Deserialize<'de> for Corners {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        exactly_two(d, |n| format!("an area is two corners, [[x, y], [x, y]], not {n}")).map(Self)
    }
}

/// Longest period a mover may have, in ticks.
pub const MAX_PERIOD: i64 = 1_000_000;

/// Parses a maze file's bytes. `path` names the file in errors; `default_name` is used when the
/// file has no `name`.
///
/// # Errors
/// Anything that makes the maze unusable, as `PATH:LINE:COL: message`.
pub fn parse_bytes(bytes: &[u8], path: &str, default_name: &str) -> Result<Maze, FileError> {
    match std::str::from_utf8(bytes) {
        Ok(src) => parse(src, path, default_name),
        Err(e) => {
            let good = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
            let at = Location::of_offset(good, good.len());
            Err(FileError::at(path, at, "the file is not UTF-8 text"))
        }
    }
}

/// Parses a maze from TOML text. See [`parse_bytes`].
///
/// # Errors
/// Anything that makes the maze unusable, as `PATH:LINE:COL: message`.
pub fn parse(src: &str, path: &str, default_name: &str) -> Result<Maze, FileError> {
    parse_located(src, path, default_name).map(|(maze, _)| maze)
}

/// Where the map's parts are in the source, for errors found after parsing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Spans {
    /// The map string.
    pub map: Location,
    /// The `S`.
    pub start: Location,
    /// The `G`.
    pub target: Location,
}

/// Parses like [`parse`] and also says where the map, `S` and `G` are.
///
/// # Errors
/// As [`parse`].
pub fn parse_located(src: &str, path: &str, default_name: &str) -> Result<(Maze, Spans), FileError> {
    let ctx = Ctx { src, path };
    crate::files::check_toml_values(src, path)?;
    let raw: RawMaze = toml::from_str(src).map_err(|e| {
        let at = Location::of_offset(src, e.span().map_or(0, |s| s.start));
        FileError::at(path, at, e.message().trim().to_owned())
    })?;
    let grid = parse_map(&ctx, &raw.map)?;
    let mut maze = Maze::empty(grid.width, grid.height);
    maze.walls = grid.walls;
    for (p, k) in grid.kinds {
        maze.set_kind(p, k);
    }
    maze.on_hazard = match (&raw.on_hazard, raw.hazard_ends) {
        (Some(s), _) => match s.get_ref().as_str() {
            "end" => super::OnHazard::End,
            "restart" => super::OnHazard::Restart,
            "stay" => super::OnHazard::Stay,
            other => {
                return Err(ctx.err(&s.span(), format!("on_hazard is end, restart or stay, not {other:?}")));
            }
        },
        (None, Some(false)) => super::OnHazard::Stay,
        (None, _) => super::OnHazard::End,
    };
    maze.start = grid.start;
    maze.name = raw.name.unwrap_or_else(|| default_name.to_owned());
    maze.description = raw.description.unwrap_or_default();
    if let Some(rewards) = &raw.rewards {
        maze.rewards = check_rewards(&ctx, rewards)?;
    }
    if let Some(slip) = &raw.slip {
        maze.slip =
            crate::learn::params::check_unit("slip", *slip.get_ref()).map_err(|e| ctx.err(&slip.span(), e.0))?;
    }
    (maze.wind, maze.wind_noise) = wind(&ctx, &maze, raw.wind.as_ref(), raw.wind_noise.as_ref())?;
    maze.target = match raw.target {
        Some(t) => mover(&ctx, &maze, &t, Role::Target(grid.target))?,
        None => Mover::fixed(grid.target),
    };
    if raw.obstacle.len() > MAX_OBSTACLES {
        let span = raw.obstacle[MAX_OBSTACLES].span();
        return Err(
            ctx.err(&span, format!("{} moving obstacles, over the limit of {MAX_OBSTACLES}", raw.obstacle.len()))
        );
    }
    let mut total = route_cells(&maze.target.path, maze.target.motion);
    for o in &raw.obstacle {
        let m = mover(&ctx, &maze, o, Role::Obstacle)?;
        total += route_cells(&m.path, m.motion);
        if total > MAX_ROUTE_CELLS {
            return Err(ctx.err(
                &o.span(),
                format!("the moving parts' routes are over {MAX_ROUTE_CELLS} cells long in all, the limit"),
            ));
        }
        maze.obstacles.push(m);
    }
    Ok((maze, grid.spans))
}

struct Ctx<'a> {
    src: &'a str,
    path: &'a str,
}

impl Ctx<'_> {
    fn err(&self, span: &Range<usize>, message: impl Into<String>) -> FileError {
        self.err_at(span.start, message)
    }

    fn err_at(&self, offset: usize, message: impl Into<String>) -> FileError {
        FileError::at(self.path, Location::of_offset(self.src, offset), message)
    }
}

struct Grid {
    width: usize,
    height: usize,
    walls: Vec<bool>,
    kinds: Vec<(Pos, CellKind)>,
    start: Pos,
    target: Pos,
    spans: Spans,
}

/// Where the characters of the map string sit in the source: `Some(offset)` when the string's
/// text is the source's text (no escapes), so map byte `i` is source byte `offset + i`.
fn map_origin(src: &str, span: &Range<usize>, value: &str) -> Option<usize> {
    let raw = src.get(span.clone())?;
    let (open, close) = if raw.starts_with("\"\"\"") || raw.starts_with("'''") { (3, 3) } else { (1, 1) };
    let mut start = span.start + open;
    let inner = src.get(start..span.end.checked_sub(close)?)?;
    let inner = if open == 3 {
        if let Some(rest) = inner.strip_prefix("\r\n") {
            start += 2;
            rest
        } else if let Some(rest) = inner.strip_prefix('\n') {
            start += 1;
            rest
        } else {
            inner
        }
    } else {
        inner
    };
    (inner == value).then_some(start)
}

fn parse_map(ctx: &Ctx<'_>, map: &Spanned<String>) -> Result<Grid, FileError> {
    let span = map.span();
    let text = map.get_ref();
    let origin = map_origin(ctx.src, &span, text);
    // The source offset of map byte `a`, or the map's start when the text has escapes.
    let at = |a: usize| origin.map_or(span.start, |o| o + a);
    let rows = map_rows(text);
    let Some(&(_, first)) = rows.first() else {
        return Err(ctx.err(&span, "the map is empty: draw the grid with # . S G, one row per line"));
    };
    let width = first.chars().count();
    let height = rows.len();
    if let Err(e) = super::check_size(width, height) {
        return Err(ctx.err(&span, format!("the map is {e}")));
    }
    let cells = map_cells(ctx, &rows, width, at)?;
    let (start, start_at) = cells.start.ok_or_else(|| ctx.err(&span, "the map has no start S"))?;
    let (target, target_at) = cells.target.ok_or_else(|| ctx.err(&span, "the map has no target G"))?;
    let loc = |offset| Location::of_offset(ctx.src, offset);
    let spans = Spans { map: loc(span.start), start: loc(start_at), target: loc(target_at) };
    Ok(Grid { width, height, walls: cells.walls, kinds: cells.kinds, start, target, spans })
}

/// The map's rows with their byte offsets, trimmed; blank lines at either end dropped.
fn map_rows(text: &str) -> Vec<(usize, &str)> {
    let mut rows: Vec<(usize, &str)> = Vec::new();
    let mut offset = 0;
    for line in text.split('\n') {
        let lead = line.len() - line.trim_start().len();
        rows.push((offset + lead, line.trim()));
        offset += line.len() + 1;
    }
    let first = rows.iter().position(|r| !r.1.is_empty()).unwrap_or(rows.len());
    let last = rows.iter().rposition(|r| !r.1.is_empty()).map_or(first, |i| i + 1);
    rows.drain(last..);
    rows.drain(..first);
    rows
}

/// What a map's cells say: walls, special cells, and the start and target with the source
/// offsets they are at.
struct MapCells {
    walls: Vec<bool>,
    kinds: Vec<(Pos, CellKind)>,
    start: Option<(Pos, usize)>,
    target: Option<(Pos, usize)>,
}

/// Reads the cells of `rows`, each `width` long; `at` gives a map byte's source offset.
fn map_cells(
    ctx: &Ctx<'_>,
    rows: &[(usize, &str)],
    width: usize,
    at: impl Fn(usize) -> usize,
) -> Result<MapCells, FileError> {
    let mut cells =
        MapCells { walls: Vec::with_capacity(width * rows.len()), kinds: Vec::new(), start: None, target: None };
    for (y, &(row_offset, row)) in rows.iter().enumerate() {
        let len = row.chars().count();
        if len != width {
            let what =
                if len == 0 { "a blank line inside the map".to_owned() } else { format!("this row has {len} cells") };
            return Err(ctx.err_at(
                at(row_offset),
                format!("{what}; the first row has {width}: all rows must be the same length"),
            ));
        }
        for (x, (byte, ch)) in row.char_indices().enumerate() {
            let here = at(row_offset + byte);
            let p = Pos::new(to_u32(x), to_u32(y));
            cells.walls.push(ch == '#');
            match ch {
                '#' | '.' => {}
                'X' => cells.kinds.push((p, CellKind::Hazard)),
                'E' => cells.kinds.push((p, CellKind::Exit)),
                'S' if cells.start.is_some() => {
                    return Err(ctx.err_at(here, "a second start S: a maze has exactly one"));
                }
                'S' => cells.start = Some((p, here)),
                'G' if cells.target.is_some() => {
                    return Err(ctx.err_at(here, "a second target G: a maze has exactly one"));
                }
                'G' => cells.target = Some((p, here)),
                other => {
                    return Err(ctx.err_at(
                        here,
                        format!(
                            "unknown character {other:?} in the map: use # wall, . free, S start, G target, X hazard, E exit"
                        ),
                    ));
                }
            }
        }
    }
    Ok(cells)
}

fn check_rewards(ctx: &Ctx<'_>, raw: &RawRewards) -> Result<Rewards, FileError> {
    let mut r = match &raw.preset {
        None => Rewards::default(),
        Some(p) => p
            .get_ref()
            .parse::<super::reading::Reading>()
            .map_err(|e| ctx.err(&p.span(), format!("rewards.preset: {e}")))?
            .rewards(),
    };
    for (name, given, slot) in [
        ("step", &raw.step, &mut r.step),
        ("bump", &raw.bump, &mut r.bump),
        ("collision", &raw.collision, &mut r.collision),
        ("goal", &raw.goal, &mut r.goal),
        ("hazard", &raw.hazard, &mut r.hazard),
        ("exit", &raw.exit, &mut r.exit),
    ] {
        if let Some(v) = given {
            let x = *v.get_ref();
            if !x.is_finite() || x.abs() > 1e9 {
                return Err(ctx.err(
                    &v.span(),
                    format!("rewards.{name} must be a finite number within ±1e9, got {}", crate::shown::number(x)),
                ));
            }
            *slot = x;
        }
    }
    Ok(r)
}

#[derive(Clone, Copy)]
enum Role {
    Target(Pos),
    Obstacle,
}

fn mover(ctx: &Ctx<'_>, maze: &Maze, raw: &Spanned<RawMover>, role: Role) -> Result<Mover, FileError> {
    let r = raw.get_ref();
    let motion = *r.motion.get_ref();
    let what = match role {
        Role::Target(_) => "the target",
        Role::Obstacle => "an obstacle",
    };
    check_motion(ctx, &r.motion, role)?;
    let operational_only = match (&r.stage, &role) {
        (Some(t), Role::Target(_)) => return Err(ctx.err(&t.span(), "only a moving obstacle has a stage")),
        (Some(t), Role::Obstacle) => *t.get_ref() == StageTag::Operational,
        (None, _) => false,
    };
    let period = period(ctx, r.period.as_ref())?;
    let path = waypoints(ctx, maze, raw, role, what)?;
    let Some(&(first, _)) = path.first() else {
        return Err(ctx.err(&raw.span(), format!("{what} needs a path: its first waypoint is where it starts")));
    };
    if matches!(motion, Motion::Patrol | Motion::Loop | Motion::Park) {
        route(ctx, maze, raw, &path, what)?;
    }
    let area = r.area.as_ref().map(|a| area(ctx, maze, a, first, what)).transpose()?;
    Ok(Mover { motion, path: path.into_iter().map(|w| w.0).collect(), area, period, operational_only })
}

/// The motions each role may have: an obstacle neither stands nor evades, the target does not
/// park.
fn check_motion(ctx: &Ctx<'_>, motion: &Spanned<Motion>, role: Role) -> Result<(), FileError> {
    let m = *motion.get_ref();
    if matches!(role, Role::Obstacle) && matches!(m, Motion::Static | Motion::Evade) {
        return Err(
            ctx.err(&motion.span(), format!("an obstacle's motion is patrol, loop, random or park, not {}", m.name()))
        );
    }
    if matches!(role, Role::Target(_)) && m == Motion::Park {
        return Err(ctx.err(&motion.span(), "the target's motion is static, patrol, loop, random or evade, not park"));
    }
    Ok(())
}

/// Ticks a move takes (1 when not given).
fn period(ctx: &Ctx<'_>, period: Option<&Spanned<i64>>) -> Result<u32, FileError> {
    let Some(p) = period else { return Ok(1) };
    let v = *p.get_ref();
    if !(1..=MAX_PERIOD).contains(&v) {
        return Err(
            ctx.err(&p.span(), format!("period must be a whole number of ticks from 1 to {MAX_PERIOD}, got {v}"))
        );
    }
    Ok(u32::try_from(v).unwrap_or(1))
}

/// The waypoints with their spans, none on a wall; the target's path starts at its cell.
fn waypoints(
    ctx: &Ctx<'_>,
    maze: &Maze,
    raw: &Spanned<RawMover>,
    role: Role,
    what: &str,
) -> Result<Vec<(Pos, Range<usize>)>, FileError> {
    let r = raw.get_ref();
    let mut path = Vec::with_capacity(r.path.len() + 1);
    for w in &r.path {
        let p = cell(ctx, maze, &w.get_ref().0, &w.span(), what)?;
        if maze.is_wall(p) {
            return Err(ctx.err(&w.span(), format!("{what}'s waypoint {p} is on a wall")));
        }
        path.push((p, w.span()));
    }
    if let Role::Target(g) = role
        && path.first().is_none_or(|w| w.0 != g)
    {
        path.insert(0, (g, raw.span()));
    }
    Ok(path)
}

/// A route along waypoints (patrol, loop, park): at least two of them, its length within the
/// limit (measured before it is walked: a small file must not spell out a route of billions),
/// each leg clear of walls, a loop's way back too.
fn route(
    ctx: &Ctx<'_>,
    maze: &Maze,
    raw: &Spanned<RawMover>,
    path: &[(Pos, Range<usize>)],
    what: &str,
) -> Result<(), FileError> {
    let motion = *raw.get_ref().motion.get_ref();
    if path.len() < 2 {
        return Err(ctx.err(&raw.span(), format!("a {} needs at least two waypoints in its path", motion.name())));
    }
    let length = route_cells(&path.iter().map(|p| p.0).collect::<Vec<_>>(), motion);
    if length > MAX_ROUTE_CELLS {
        return Err(ctx.err(
            &raw.span(),
            format!("{what}'s route is {length} cells long, over the limit of {MAX_ROUTE_CELLS} cells"),
        ));
    }
    for pair in path.windows(2) {
        segment_clear(ctx, maze, pair[0].0, pair[1].0, &pair[1].1, what)?;
    }
    if motion == Motion::Loop {
        segment_clear(ctx, maze, path[path.len() - 1].0, path[0].0, &path[path.len() - 1].1, what)?;
    }
    Ok(())
}

/// A random walker's area: two corners in order, holding where it starts.
fn area(ctx: &Ctx<'_>, maze: &Maze, a: &Spanned<Corners>, first: Pos, what: &str) -> Result<Area, FileError> {
    let [lo, hi] = a.get_ref().0;
    let (lo, hi) = (cell(ctx, maze, &lo.0, &a.span(), what)?, cell(ctx, maze, &hi.0, &a.span(), what)?);
    if lo.x > hi.x || lo.y > hi.y {
        return Err(ctx.err(
            &a.span(),
            "area is [[left, top], [right, bottom]]: the first corner must be above and left of the second",
        ));
    }
    let area = Area { min: lo, max: hi };
    if !area.contains(first) {
        return Err(ctx.err(&a.span(), format!("{what} starts at {first}, outside its area")));
    }
    Ok(area)
}

fn cell(ctx: &Ctx<'_>, maze: &Maze, xy: &[i64; 2], span: &Range<usize>, what: &str) -> Result<Pos, FileError> {
    let [x, y] = *xy;
    let inside = |v: i64, n: usize| usize::try_from(v).is_ok_and(|v| v < n);
    if !inside(x, maze.width()) || !inside(y, maze.height()) {
        return Err(ctx.err(
            span,
            format!("{what}'s cell [{x}, {y}] is off the grid (x 0..{}, y 0..{})", maze.width() - 1, maze.height() - 1),
        ));
    }
    Ok(Pos::new(to_u32(usize::try_from(x).unwrap_or(0)), to_u32(usize::try_from(y).unwrap_or(0))))
}

/// The most moving obstacles a maze may have.
pub const MAX_OBSTACLES: usize = 4096;

/// The most cells the routes of a maze's moving parts may take in all, unrolled (patrols there
/// and back, loops round): what the world keeps of them is bounded by it.
pub const MAX_ROUTE_CELLS: usize = 1 << 22;

/// The cells of a mover's route unrolled (0 for those that do not follow one).
#[must_use]
pub fn route_cells(path: &[Pos], motion: Motion) -> usize {
    let steps = |a: Pos, b: Pos| (a.x.abs_diff(b.x) + a.y.abs_diff(b.y)) as usize;
    let one_way: usize = path.windows(2).map(|w| steps(w[0], w[1])).sum();
    match motion {
        Motion::Patrol => 2 * one_way,
        Motion::Park => one_way + 1,
        Motion::Loop => one_way + path.first().zip(path.last()).map_or(0, |(&a, &b)| steps(b, a)),
        _ => 0,
    }
}

/// The cells from `a` to `b` (both included), along the row first and then the column.
#[must_use]
pub fn segment(a: Pos, b: Pos) -> Vec<Pos> {
    let mut cells = vec![a];
    let mut p = a;
    while p.x != b.x {
        p.x = if b.x > p.x { p.x + 1 } else { p.x - 1 };
        cells.push(p);
    }
    while p.y != b.y {
        p.y = if b.y > p.y { p.y + 1 } else { p.y - 1 };
        cells.push(p);
    }
    cells
}

fn segment_clear(ctx: &Ctx<'_>, maze: &Maze, a: Pos, b: Pos, span: &Range<usize>, what: &str) -> Result<(), FileError> {
    match segment(a, b).into_iter().find(|&p| maze.is_wall(p)) {
        Some(w) => Err(ctx.err(span, format!("{what}'s path from {a} to {b} runs through a wall at {w}"))),
        None => Ok(()),
    }
}

/// Whether TOML text has comments (a `#` outside strings), which [`write`](fn@write) does not keep.
#[must_use]
pub fn has_comments(src: &str) -> bool {
    let b = src.as_bytes();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'#' => return true,
            q @ (b'"' | b'\'') => {
                let long = b[i..].starts_with(if q == b'"' { b"\"\"\"" } else { b"\'\'\'" });
                let close: &[u8] = if long { &b[i..i + 3] } else { &b[i..=i] };
                i += close.len();
                while i < b.len() && !b[i..].starts_with(close) {
                    // a basic string's escape skips the next byte
                    i += if q == b'"' && b[i] == b'\\' { 2 } else { 1 };
                    if !long && b.get(i) == Some(&b'\n') {
                        break;
                    }
                }
                i += close.len();
            }
            _ => i += 1,
        }
    }
    false
}

/// The wind's pushes, one per column, each from 0 to the maze's height, and its noise (only
/// with wind).
fn wind(
    ctx: &Ctx<'_>,
    maze: &Maze,
    wind: Option<&Spanned<Vec<Spanned<i64>>>>,
    noise: Option<&Spanned<bool>>,
) -> Result<(Vec<u32>, bool), FileError> {
    let Some(wind) = wind else {
        return match noise {
            Some(n) if *n.get_ref() => Err(ctx.err(&n.span(), "wind_noise needs a wind = [...] to vary")),
            _ => Ok((Vec::new(), false)),
        };
    };
    let (w, h) = (maze.width(), maze.height());
    if wind.get_ref().len() != w {
        let n = wind.get_ref().len();
        return Err(ctx.err(&wind.span(), format!("wind has {n} columns, the map {w}: one push for each column")));
    }
    let pushes = wind
        .get_ref()
        .iter()
        .map(|v| match u32::try_from(*v.get_ref()) {
            Ok(p) if p as usize <= h => Ok(p),
            _ => Err(
                ctx.err(&v.span(), format!("a column's wind is from 0 to {h} (the map's height), not {}", v.get_ref()))
            ),
        })
        .collect::<Result<Vec<u32>, FileError>>()?;
    Ok((pushes, noise.is_some_and(|n| *n.get_ref())))
}

/// Writes a maze as TOML; [`parse`] gives the same maze back.
#[must_use]
pub fn write(maze: &Maze) -> String {
    use std::fmt::Write as _;
    let quote = |s: &str| toml::Value::String(s.to_owned()).to_string();
    let mut out = String::new();
    let _ = writeln!(out, "name = {}", quote(&maze.name));
    if !maze.description.is_empty() {
        let _ = writeln!(out, "description = {}", quote(&maze.description));
    }
    if maze.slip > 0.0 {
        let _ = writeln!(out, "slip = {:?}", maze.slip);
    }
    if maze.on_hazard != super::OnHazard::End {
        let _ = writeln!(out, "on_hazard = {}", quote(maze.on_hazard.name()));
    }
    if maze.windy() {
        let pushes: Vec<String> = maze.wind.iter().map(u32::to_string).collect();
        let _ = writeln!(out, "wind = [{}]", pushes.join(", "));
        if maze.wind_noise {
            let _ = writeln!(out, "wind_noise = true");
        }
    }
    let _ = write!(out, "map = '''\n{}'''\n", maze.map_text());
    if let Some(reading) = super::reading::Reading::of(&maze.rewards).filter(|_| maze.rewards != Rewards::default()) {
        let _ = write!(out, "\n[rewards]\npreset = {}\n", quote(reading.name()));
    } else if maze.rewards != Rewards::default() {
        let r = maze.rewards;
        let _ = write!(
            out,
            "\n[rewards]\nstep = {:?}\nbump = {:?}\ncollision = {:?}\ngoal = {:?}\nhazard = {:?}\nexit = {:?}\n",
            r.step, r.bump, r.collision, r.goal, r.hazard, r.exit
        );
    }
    if maze.target.motion != Motion::Static {
        out.push_str("\n[target]\n");
        write_mover(&mut out, &maze.target);
    }
    for o in &maze.obstacles {
        out.push_str("\n[[obstacle]]\n");
        write_mover(&mut out, o);
    }
    out
}

fn write_mover(out: &mut String, m: &Mover) {
    use std::fmt::Write as _;
    let xy = |p: Pos| format!("[{}, {}]", p.x, p.y);
    let _ = writeln!(out, "motion = \"{}\"", m.motion.name());
    let path: Vec<String> = m.path.iter().map(|&p| xy(p)).collect();
    let _ = writeln!(out, "path = [{}]", path.join(", "));
    if let Some(a) = m.area {
        let _ = writeln!(out, "area = [{}, {}]", xy(a.min), xy(a.max));
    }
    if m.period != 1 {
        let _ = writeln!(out, "period = {}", m.period);
    }
    if m.operational_only {
        out.push_str("stage = \"operational\"\n");
    }
}
