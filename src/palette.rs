//! The colour scale shared by the screen's heatmap, the sweep table and the report's SVGs.

/// Viridis, dark to light: readable by colour-blind viewers and in greyscale.
pub const VIRIDIS: [(u8, u8, u8); 10] = [
    (68, 1, 84),
    (72, 40, 120),
    (62, 74, 137),
    (49, 104, 142),
    (38, 130, 142),
    (31, 158, 137),
    (53, 183, 121),
    (109, 205, 89),
    (180, 222, 44),
    (253, 231, 37),
];

/// Whether dark text reads better than light text on `rgb`.
#[must_use]
pub fn is_light((r, g, _): (u8, u8, u8)) -> bool {
    u16::from(r) + u16::from(g) > 250
}

/// Shades for counts of episodes to convergence: fewer is lighter, over the range present;
/// `None` (did not converge, or not done yet) stays `None`.
#[must_use]
pub fn fewer_is_lighter(episodes: &[Option<u64>]) -> Vec<Option<(u8, u8, u8)>> {
    let (lo, hi) = episodes
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &e| (l.min(e as f64), h.max(e as f64)));
    episodes.iter().map(|e| e.map(|e| viridis(lo + hi - e as f64, lo, hi))).collect()
}

/// The colour of `v` on a scale from `lo` to `hi` (the middle when they are equal).
#[must_use]
pub fn viridis(v: f64, lo: f64, hi: f64) -> (u8, u8, u8) {
    let t = if hi > lo { ((v - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
    VIRIDIS[((t * 9.0).round() as usize).min(9)]
}

/// The screen's heat scale: viridis from its middle teal up, eight stops (two of them halfway
/// between viridis's own), so that every heat colour stands at least 3:1 from the walls, which
/// are near black: a wall reads as a wall from the back of the room whatever the values round it
/// (no wall colour stands 3:1 from every colour of the full viridis, whose luminance runs
/// through them all). Still viridis: readable by colour-blind viewers and in greyscale.
pub const SCREEN_VIRIDIS: [(u8, u8, u8); 8] =
    [VIRIDIS[4], (34, 144, 140), VIRIDIS[5], VIRIDIS[6], (81, 194, 105), VIRIDIS[7], VIRIDIS[8], VIRIDIS[9]];

/// The colour of `t` (0 to 1) on the screen's heat scale.
#[must_use]
pub fn screen_viridis(t: f64) -> (u8, u8, u8) {
    let last = SCREEN_VIRIDIS.len() - 1;
    SCREEN_VIRIDIS[((t.clamp(0.0, 1.0) * last as f64).round() as usize).min(last)]
}

/// The walls on the screen: near black (see [`SCREEN_VIRIDIS`]).
pub const WALL: (u8, u8, u8) = (28, 28, 34);

/// The robot: a hot pink that no heat colour, wall, obstacle, hazard, exit, flash or path
/// takes, its cell filled with it, more than 3:1 from the walls; with a dark core
/// ([`ROBOT_CORE`]) round its `●`, so that one of its two tones stands at least 3:1 from
/// whatever is next to it (the pink from the dark walls, the core from every heat colour).
pub const ROBOT: (u8, u8, u8) = (230, 0, 140);

/// The robot's dark core: black, the `●` on it in the robot's pink.
pub const ROBOT_CORE: (u8, u8, u8) = (0, 0, 0);

/// The target's cell: filled white, its `◎` black, the brightest mark on the maze.
pub const TARGET: (u8, u8, u8) = (255, 255, 255);

/// A wall of the operational world that the robot did not learn on: a brown of its own, drawn
/// hatched (`▒`) over the near-black.
pub const NEW_WALL: (u8, u8, u8) = (176, 112, 48);

/// A moving obstacle's cell: a colour of its own, unlike any wall or heat.
pub const OBSTACLE: (u8, u8, u8) = (255, 128, 0);

/// The flash of the cell the last update changed (cyan: apart from the robot's pink).
pub const UPDATED: (u8, u8, u8) = (0, 225, 255);

/// The flash of the cells planning replayed.
pub const REPLAYED: (u8, u8, u8) = (0, 140, 190);

/// A hazard cell's colour: a red no heat takes.
pub const HAZARD: (u8, u8, u8) = (190, 20, 40);

/// The wind's marks under its columns: a mid blue that reads on a dark or a light terminal.
pub const WIND: (u8, u8, u8) = (70, 150, 230);

/// An exit cell's colour: gold.
pub const EXIT: (u8, u8, u8) = (240, 200, 40);

/// A diverging scale for values around 0 (cool for below, warm for above, light grey at 0):
/// the sign of a value reads at a glance.
/// Its ends are lighter than the classic coolwarm's, so that they too stand 3:1 from the walls.
pub const COOLWARM: [(u8, u8, u8); 9] = [
    (72, 100, 220),
    (98, 130, 234),
    (141, 176, 254),
    (184, 208, 249),
    (221, 221, 221),
    (245, 196, 173),
    (244, 154, 123),
    (222, 96, 77),
    (205, 40, 50),
];

/// The colour of cells that no update has reached yet, in every scale.
pub const UNVISITED: (u8, u8, u8) = (112, 112, 112);

/// The colour of `v` on the diverging scale, `max_abs` at either end.
#[must_use]
pub fn diverging(v: f64, max_abs: f64) -> (u8, u8, u8) {
    let t = if max_abs > 0.0 { (v / max_abs).clamp(-1.0, 1.0) } else { 0.0 };
    // between the scale's stops, so that small values already lean to their side
    let x = (t + 1.0) * 4.0;
    let (i, f) = ((x.floor() as usize).min(7), x - x.floor().min(7.0));
    let (a, b) = (COOLWARM[i], COOLWARM[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + (f64::from(q) - f64::from(p)) * f).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The relative luminance of an sRGB colour (WCAG 2).
#[must_use]
pub fn luminance((r, g, b): (u8, u8, u8)) -> f64 {
    let lin = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.039_28 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b)
}

/// The contrast ratio of two colours (WCAG 2): from 1 (the same) to 21 (black on white).
#[must_use]
pub fn contrast(a: (u8, u8, u8), b: (u8, u8, u8)) -> f64 {
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// Black or white, whichever reads better on `bg` (at least 4.5:1 on any colour).
#[must_use]
pub fn ink(bg: (u8, u8, u8)) -> (u8, u8, u8) {
    let (black, white) = ((0, 0, 0), (255, 255, 255));
    if contrast(black, bg) >= contrast(white, bg) { black } else { white }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ink_reads_on_every_colour_of_every_scale() {
        for bg in VIRIDIS.iter().chain(&COOLWARM).chain(std::iter::once(&UNVISITED)) {
            let c = contrast(ink(*bg), *bg);
            assert!(c >= 4.5, "{bg:?}: {c:.2}");
        }
        // and on any colour at all
        for v in (0..=255u8).step_by(5) {
            for bg in [(v, v, v), (v, 255 - v, 0), (0, v, 255 - v), (255 - v, 0, v)] {
                assert!(contrast(ink(bg), bg) >= 4.5, "{bg:?}");
            }
        }
        assert!((contrast((0, 0, 0), (255, 255, 255)) - 21.0).abs() < 1e-9);
    }

    /// Every colour a cell of the screen's heatmap can take, in every scale: the screen's
    /// viridis, the diverging scale finely sampled (near 0 included), and the unreached grey.
    fn heat_colours() -> Vec<(u8, u8, u8)> {
        let mut all: Vec<(u8, u8, u8)> = SCREEN_VIRIDIS.to_vec();
        all.extend((0..=400).map(|k| diverging(f64::from(k) / 200.0 - 1.0, 1.0)));
        all.push(UNVISITED);
        all
    }

    #[test]
    fn walls_stand_out_from_every_heat_colour_and_the_robot_from_everything() {
        for c in heat_colours() {
            assert!(contrast(c, WALL) >= 3.0, "heat {c:?} against the wall: {:.2}", contrast(c, WALL));
        }
        // one of the robot's two tones stands 3:1 from anything that can be next to it
        let neighbours = [WALL, HAZARD, EXIT, UPDATED, REPLAYED, OBSTACLE, NEW_WALL, TARGET];
        for c in heat_colours().into_iter().chain(neighbours) {
            let best = contrast(ROBOT, c).max(contrast(ROBOT_CORE, c));
            assert!(best >= 3.0, "the robot's best tone against {c:?}: {best:.2}");
        }
        // and the robot's `●` on its core
        assert!(contrast(ROBOT, ROBOT_CORE) >= 3.0);
        // the target's fill against the floor no update has reached, its glyph on it
        assert!(contrast(TARGET, UNVISITED) >= 1.5, "target on the floor: {:.2}", contrast(TARGET, UNVISITED));
        assert!(contrast(ink(TARGET), TARGET) >= 4.5);
        assert!(contrast(ROBOT, WALL) >= 3.0, "robot against wall: {:.2}", contrast(ROBOT, WALL));
        // the robot's colour is no other thing's: far in colour from every heat colour and
        // every other part's
        let distance = |a: (u8, u8, u8), b: (u8, u8, u8)| {
            let d = |x: u8, y: u8| (f64::from(x) - f64::from(y)).powi(2);
            (d(a.0, b.0) + d(a.1, b.1) + d(a.2, b.2)).sqrt()
        };
        let others = [WALL, HAZARD, EXIT, UPDATED, REPLAYED, OBSTACLE, NEW_WALL];
        // a wall the robot did not learn on reads as hatching on the near-black
        assert!(contrast(NEW_WALL, WALL) >= 3.0, "new walls: {:.2}", contrast(NEW_WALL, WALL));
        for c in heat_colours().into_iter().chain(others) {
            assert!(distance(ROBOT, c) >= 90.0, "the robot {ROBOT:?} is near {c:?}: {:.0}", distance(ROBOT, c));
        }
    }
}
