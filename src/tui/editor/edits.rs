//! The edits: walls (by key and by mouse stroke), start and target, moving obstacles and the
//! target's motion, rectangles, areas, clearing, resizing and generated mazes. Each is one undo
//! level.

use crate::maze::edit;
use crate::maze::{Area, Maze, Motion, Mover, Pos};

use super::{Editor, STROKE_CHECK_CELLS};

impl Editor {
    /// Makes `p` a wall or free; start and target stay free.
    fn paint(maze: &mut Maze, p: Pos, wall: bool) {
        if !wall || (p != maze.start && p != maze.target.start()) {
            maze.set_wall(p, wall);
        }
    }

    /// The cursor's cell: plain, then a hazard, then an exit, then plain again (the start and
    /// the target stay as they are; a wall becomes free first).
    pub fn cycle_kind(&mut self) {
        use crate::maze::CellKind;
        let p = self.cursor;
        if p == self.maze.start || p == self.maze.target.start() {
            return;
        }
        self.edit(|m| {
            let next = match m.kind(p) {
                CellKind::Plain => CellKind::Hazard,
                CellKind::Hazard => CellKind::Exit,
                CellKind::Exit => CellKind::Plain,
            };
            m.set_wall(p, false);
            m.set_kind(p, next);
        });
    }

    /// Toggles the wall at the cursor.
    pub fn toggle_wall(&mut self) {
        let p = self.cursor;
        self.edit(|m| {
            let wall = !m.is_wall(p);
            Self::paint(m, p, wall);
        });
    }

    /// Starts a mouse stroke at `p`: painting walls or erasing, one undo level for it all.
    pub fn stroke_begin(&mut self, p: Pos, wall: bool) {
        self.remember();
        self.stroke = Some(wall);
        self.cursor = p;
        Self::paint(&mut self.maze, p, wall);
        self.check = edit::check(&self.maze);
    }

    /// The stroke goes on to `p`.
    pub fn stroke_to(&mut self, p: Pos) {
        if let Some(wall) = self.stroke {
            self.cursor = p;
            if self.maze.is_wall(p) != wall {
                Self::paint(&mut self.maze, p, wall);
                // big mazes are checked once, when the stroke ends
                if self.maze.cells() <= STROKE_CHECK_CELLS {
                    self.check = edit::check(&self.maze);
                }
            }
        }
    }

    /// The stroke ends; one that changed nothing leaves no undo level.
    pub fn stroke_end(&mut self) {
        if self.stroke.take().is_some() {
            if self.undo.last() == Some(&self.maze) {
                self.undo.pop();
            }
            self.check = edit::check(&self.maze);
        }
    }

    /// Puts the start at the cursor (freeing the cell).
    pub fn place_start(&mut self) {
        let p = self.cursor;
        if p == self.maze.target.start() {
            self.message = Some(String::from("the target is there: the start goes on another cell"));
            return;
        }
        self.edit(|m| {
            m.set_wall(p, false);
            m.set_kind(p, crate::maze::CellKind::Plain);
            m.start = p;
        });
    }

    /// Puts the target at the cursor (freeing the cell); a moving target starts its path there.
    pub fn place_target(&mut self) {
        let p = self.cursor;
        if p == self.maze.start {
            self.message = Some(String::from("the start is there: the target goes on another cell"));
            return;
        }
        self.edit(|m| {
            m.set_wall(p, false);
            m.set_kind(p, crate::maze::CellKind::Plain);
            m.target.path[0] = p;
        });
    }

    /// Adds a moving obstacle at the cursor (patrolling; add a waypoint to give it a path) and
    /// selects it.
    pub fn add_obstacle(&mut self) {
        let p = self.cursor;
        if self.maze.is_wall(p) {
            self.message = Some(String::from("a moving obstacle starts on a free cell, not a wall"));
            return;
        }
        self.edit(|m| {
            m.obstacles.push(Mover {
                motion: Motion::Patrol,
                path: vec![p],
                area: None,
                period: 1,
                operational_only: false,
            });
        });
        self.selected = Some(self.maze.obstacles.len() - 1);
        self.message = Some(String::from(
            "obstacle added: now add its waypoints (waypoint on the key bar), one per cell it patrols",
        ));
    }

    /// The mover selected, if any.
    #[must_use]
    pub fn selected_mover(&self) -> Option<&Mover> {
        let i = self.selected?;
        self.maze.obstacles.get(i).or((i == self.maze.obstacles.len()).then_some(&self.maze.target))
    }

    fn with_selected(&mut self, f: impl FnOnce(&mut Mover, bool)) {
        let Some(i) = self.selected else {
            self.message = Some(String::from("select an obstacle or the target first (Tab)"));
            return;
        };
        self.edit(|m| {
            let n = m.obstacles.len();
            match m.obstacles.get_mut(i) {
                Some(o) => f(o, false),
                None if i == n => f(&mut m.target, true),
                None => {}
            }
        });
    }

    /// Selects the next mover: each obstacle, then the target, then none.
    pub fn select_next(&mut self) {
        let n = self.maze.obstacles.len();
        self.selected = match self.selected {
            None => Some(0).filter(|_| n > 0).or(Some(n)),
            Some(i) if i < n => Some(i + 1),
            Some(_) => None,
        };
    }

    /// Adds the cursor's cell as the selected mover's next waypoint.
    pub fn add_waypoint(&mut self) {
        let p = self.cursor;
        if self.maze.is_wall(p) {
            self.message = Some(String::from("a waypoint goes on a free cell, not a wall"));
            return;
        }
        self.with_selected(|m, target| {
            if target && m.motion == Motion::Static {
                m.motion = Motion::Patrol;
            }
            m.path.push(p);
        });
    }

    /// Removes the selected mover's last waypoint (never its first: where it starts).
    pub fn remove_waypoint(&mut self) {
        self.with_selected(|m, _| {
            if m.path.len() > 1 {
                m.path.pop();
            }
        });
    }

    /// The selected mover's next motion: obstacles patrol, loop, random or park; the target also
    /// stays still or evades. A still target keeps only its cell.
    pub fn cycle_motion(&mut self) {
        self.with_selected(|m, target| {
            let order: &[Motion] = if target {
                &[Motion::Static, Motion::Patrol, Motion::Loop, Motion::Random, Motion::Evade]
            } else {
                &[Motion::Patrol, Motion::Loop, Motion::Random, Motion::Park]
            };
            let k = order.iter().position(|&o| o == m.motion).map_or(0, |k| (k + 1) % order.len());
            m.motion = order[k];
            if m.motion == Motion::Static {
                m.path.truncate(1);
                m.area = None;
                m.period = 1;
            }
        });
    }

    /// The selected mover's period (ticks per move) up or down by one.
    pub fn period(&mut self, up: bool) {
        self.with_selected(|m, target| {
            if !(target && m.motion == Motion::Static) {
                m.period = if up {
                    m.period.saturating_add(1).min(crate::maze::format::MAX_PERIOD as u32)
                } else {
                    m.period.saturating_sub(1).max(1)
                };
            }
        });
    }

    /// Deletes the selected obstacle (the target stays, still).
    pub fn delete_selected(&mut self) {
        match self.selected {
            Some(i) if i < self.maze.obstacles.len() => {
                self.edit(|m| {
                    m.obstacles.remove(i);
                });
                self.selected = None;
            }
            Some(_) => self.with_selected(|m, _| {
                m.motion = Motion::Static;
                m.path.truncate(1);
                m.area = None;
                m.period = 1;
            }),
            None => self.message = Some(String::from("select an obstacle first (Tab)")),
        }
    }

    /// The rectangle from the marked corner to the cursor, or `None` after marking the cursor
    /// as its first corner (`what` says what the rectangle is for).
    fn corners(&mut self, what: &str) -> Option<Area> {
        match self.anchor.take() {
            None => {
                self.anchor = Some(self.cursor);
                self.message = Some(format!("{what} corner marked: move to the opposite corner and press again"));
                None
            }
            Some(a) => Some(Area::spanning(a, self.cursor)),
        }
    }

    /// Marks a rectangle's first corner, or fills the rectangle up to the cursor.
    pub fn rectangle(&mut self, wall: bool) {
        if let Some(r) = self.corners("rectangle") {
            self.edit(|m| edit::fill(m, r.min, r.max, wall));
        }
    }

    /// The selected mover's area (where a random or evading mover may go): marks a corner, or
    /// sets the rectangle up to the cursor; `clear` removes it (the whole grid).
    pub fn area(&mut self, clear: bool) {
        if self.selected.is_none() {
            self.message = Some(String::from("select an obstacle or the target first (Tab)"));
            return;
        }
        if clear {
            self.with_selected(|m, _| m.area = None);
            return;
        }
        if let Some(area) = self.corners("area") {
            self.with_selected(|m, _| m.area = Some(area));
        }
    }

    /// Removes every wall and moving obstacle; the target stops moving.
    pub fn clear(&mut self) {
        self.edit(|m| {
            edit::fill(m, Pos::new(0, 0), m.pos(m.cells() - 1), false);
            for i in 0..m.cells() {
                m.set_kind(m.pos(i), crate::maze::CellKind::Plain);
            }
            m.obstacles.clear();
            m.target = Mover::fixed(m.target.start());
        });
        self.selected = None;
    }

    /// Resizes to `width` × `height`.
    pub fn resize(&mut self, width: usize, height: usize) {
        self.edit(|m| *m = edit::resized(m, width, height));
    }

    /// Replaces the maze with a generated one (keeping its name and description).
    pub fn replace(&mut self, new: Maze) {
        self.edit(|m| {
            let (name, description) = (std::mem::take(&mut m.name), std::mem::take(&mut m.description));
            *m = new;
            m.name = name;
            m.description = description;
        });
        self.selected = None;
    }
}
