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

/// The colour of `v` on a scale from `lo` to `hi` (the middle when they are equal).
#[must_use]
pub fn viridis(v: f64, lo: f64, hi: f64) -> (u8, u8, u8) {
    let t = if hi > lo { ((v - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
    VIRIDIS[((t * 9.0).round() as usize).min(9)]
}
