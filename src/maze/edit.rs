//! What an editor does to a maze, and what it checks while it does: resize, fill a rectangle,
//! and a check by the file format's own rules, so that what can be saved can be loaded back.

use super::{Area, Maze, Motion, Pos, format, to_u32};
use crate::world::World;

/// What the editor's status line says about a maze.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Check {
    /// Why the maze cannot be saved or trained on, if it cannot.
    pub problem: Option<String>,
    /// Whether a saved file would load back as this maze (no `problem` of the file's rules).
    pub savable: bool,
    /// The fewest moves from start to target on the static map, when reachable.
    pub shortest: Option<usize>,
    /// Wall cells (the paper's "obstacles").
    pub walls: usize,
    /// Moving obstacles.
    pub moving: usize,
    /// How the target moves.
    pub target: Motion,
}

/// Checks `maze` by the file format's rules (it writes the maze and parses it back, so the
/// two cannot disagree), then that it can be trained on (the target reachable, the table not
/// too large).
#[must_use]
pub fn check(maze: &Maze) -> Check {
    let mut problem = match format::parse(&format::write(maze), "", &maze.name) {
        Ok(back) if back == *maze => None,
        Ok(_) => Some(String::from("this maze would not load back the same from its file")),
        Err(e) => Some(e.message),
    };
    let savable = problem.is_none();
    let shortest = if savable { crate::plan::shortest_length(maze) } else { None };
    if problem.is_none()
        && let Err(e) = World::new(maze)
    {
        problem = Some(e.to_string());
    }
    Check {
        problem,
        savable,
        shortest,
        walls: maze.wall_count(),
        moving: maze.obstacles.len(),
        target: maze.target.motion,
    }
}

/// Fills the rectangle with corners `a` and `b` (any two opposite corners, both included)
/// with walls or free cells; the start and the target's cell stay free.
pub fn fill(maze: &mut Maze, a: Pos, b: Pos, wall: bool) {
    let r = Area::spanning(a, b);
    for y in r.min.y..=r.max.y {
        for x in r.min.x..=r.max.x {
            let p = Pos::new(x, y);
            if !wall || (p != maze.start && p != maze.target.start()) {
                maze.set_wall(p, wall);
            }
        }
    }
}

/// The maze cropped or grown to `width` × `height` (clamped to the limits): the walls that
/// still fit are kept, new cells are free; the start and target are moved inside (and freed),
/// waypoints and areas off the grid are dropped or cropped, and obstacles left without a path
/// are removed.
#[must_use]
pub fn resized(maze: &Maze, width: usize, height: usize) -> Maze {
    let mut out = Maze::empty(width, height);
    let (w, h) = (out.width(), out.height());
    out.name.clone_from(&maze.name);
    out.description.clone_from(&maze.description);
    out.rewards = maze.rewards;
    out.slip = maze.slip;
    out.on_hazard = maze.on_hazard;
    if maze.windy() {
        out.wind = (0..w).map(|x| maze.wind_at(to_u32(x))).collect();
        out.wind_noise = maze.wind_noise;
    }
    for y in 0..h.min(maze.height()) {
        for x in 0..w.min(maze.width()) {
            let p = Pos::new(to_u32(x), to_u32(y));
            out.set_wall(p, maze.is_wall(p));
            out.set_kind(p, maze.kind(p));
        }
    }
    let inside = |p: Pos| Pos::new(p.x.min(to_u32(w - 1)), p.y.min(to_u32(h - 1)));
    out.start = inside(maze.start);
    let mut goal = inside(maze.target.start());
    if goal == out.start {
        // both squeezed into the same corner: the target goes to the other end
        goal = if out.start == Pos::new(0, 0) { Pos::new(to_u32(w - 1), to_u32(h - 1)) } else { Pos::new(0, 0) };
    }
    for p in [out.start, goal] {
        out.set_wall(p, false);
        out.set_kind(p, crate::maze::CellKind::Plain);
    }
    let crop = |a: Area| {
        let (min, max) = (inside(a.min), inside(a.max));
        Area { min, max }
    };
    let mut target = maze.target.clone();
    target.path =
        std::iter::once(goal).chain(maze.target.path.iter().skip(1).copied().filter(|&p| out.contains(p))).collect();
    target.area = target.area.map(crop);
    out.target = target;
    for o in &maze.obstacles {
        let mut o = o.clone();
        o.path.retain(|&p| out.contains(p));
        o.area = o.area.map(crop);
        if !o.path.is_empty() {
            out.obstacles.push(o);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::Mover;

    #[test]
    fn check_reports_the_file_rules_and_reachability() {
        let mut m = Maze::empty(5, 3);
        let c = check(&m);
        assert_eq!((c.problem.clone(), c.shortest, c.walls), (None, Some(6), 0));
        fill(&mut m, Pos::new(2, 0), Pos::new(2, 2), true);
        let c = check(&m);
        assert!(
            c.savable,
            "an unreachable target passes the file format's own rules (the editor still refuses to save it)"
        );
        assert!(c.problem.as_deref().is_some_and(|p| p.contains("cannot be reached")), "{c:?}");
        m.set_wall(Pos::new(2, 1), false);
        m.obstacles.push(Mover {
            motion: Motion::Patrol,
            path: vec![Pos::new(1, 1), Pos::new(3, 1)],
            area: None,
            period: 2,
            operational_only: false,
        });
        assert_eq!(check(&m).problem, None);
        m.set_wall(Pos::new(3, 1), true);
        let c = check(&m);
        assert!(!c.savable);
        assert!(c.problem.as_deref().is_some_and(|p| p.contains("is on a wall")), "{c:?}");
        assert_eq!((c.walls, c.moving), (3, 1));
    }

    #[test]
    fn fill_keeps_start_and_target_free() {
        let mut m = Maze::empty(4, 4);
        fill(&mut m, Pos::new(3, 3), Pos::new(0, 0), true);
        assert_eq!(m.wall_count(), 14);
        assert!(!m.is_wall(m.start) && !m.is_wall(m.target.start()));
        fill(&mut m, Pos::new(1, 1), Pos::new(2, 2), false);
        assert_eq!(m.wall_count(), 10);
    }

    #[test]
    fn resize_keeps_what_fits_and_moves_the_rest_inside() {
        let mut m = Maze::empty(8, 6);
        m.set_wall(Pos::new(1, 1), true);
        m.set_wall(Pos::new(7, 0), true);
        m.obstacles.push(Mover {
            motion: Motion::Loop,
            path: vec![Pos::new(6, 5), Pos::new(2, 5)],
            area: None,
            period: 1,
            operational_only: false,
        });
        m.obstacles.push(Mover {
            motion: Motion::Random,
            path: vec![Pos::new(3, 3)],
            area: Some(Area { min: Pos::new(2, 2), max: Pos::new(7, 5) }),
            period: 1,
            operational_only: false,
        });
        let small = resized(&m, 4, 4);
        assert_eq!((small.width(), small.height(), small.wall_count()), (4, 4, 1));
        assert_eq!(small.target.start(), Pos::new(3, 3));
        assert_eq!(small.obstacles.len(), 1, "the loop lost both waypoints");
        assert_eq!(small.obstacles[0].area, Some(Area { min: Pos::new(2, 2), max: Pos::new(3, 3) }));
        let big = resized(&small, 10, 10);
        assert_eq!((big.width(), big.wall_count(), big.target.start()), (10, 1, Pos::new(3, 3)));
        assert_eq!(check(&big).problem, None);
    }
}
