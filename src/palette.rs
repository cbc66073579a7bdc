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
