//! `Q`: a cell's four action values in fixed places, CS188-style: up above the centre, down
//! below it, left and right beside it, the best move's arrow (or the robot, the start, the
//! target) at the centre. Each value keeps a blank from its neighbours (the cell's first column
//! is one), all four with the same rounding: the finest of 2, 1 or 0 decimals at which all four
//! fit. A cell whose values fit at no rounding shows its arrow alone, and the app says how wide
//! the cells must be.

use crate::live::step::fixed;

/// The smallest cell that holds four one-digit values.
pub const MIN: (u16, u16) = (8, 3);

/// Where a cell of `width` × `height` puts its four values, as offsets in the cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Slots {
    /// The centre's column and row (the arrow or the glyph).
    pub centre: (u16, u16),
    /// Room for the left value, right-aligned to end two columns left of the centre.
    pub left: u16,
    /// Room for the right value, from two columns right of the centre to the cell's end.
    pub right: u16,
    /// Room for the up and down values, centred (the first and last columns kept blank).
    pub across: u16,
}

impl Slots {
    /// The slots of a `width` × `height` cell, if it is at least [`MIN`].
    #[must_use]
    pub const fn of(width: u16, height: u16) -> Option<Self> {
        if width < MIN.0 || height < MIN.1 {
            return None;
        }
        let c = width / 2;
        Some(Self { centre: (c, height / 2), left: c - 2, right: width - c - 2, across: width - 2 })
    }
}

/// The four values written to fit `slots`, in the order up, down, left, right, and the
/// decimals used; `None` when even whole numbers do not fit.
#[must_use]
pub fn texts(row: &[f64; 4], slots: &Slots) -> Option<([String; 4], usize)> {
    (0..=2).rev().find_map(|d| {
        let t = row.map(|v| fixed(v, d));
        let fits = [slots.across, slots.across, slots.left, slots.right]
            .iter()
            .zip(&t)
            .all(|(&room, s)| s.chars().count() <= usize::from(room));
        fits.then_some((t, d))
    })
}

/// The narrowest cell width at which `row`'s four values fit as whole numbers.
#[must_use]
pub fn width_needed(row: &[f64; 4]) -> u16 {
    let len = |v: f64| fixed(v, 0).chars().count() as u16;
    let side = len(row[2]).max(len(row[3]));
    let across = len(row[0]).max(len(row[1])) + 2;
    (2 * side + 4).max(across).max(MIN.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_finest_rounding_that_fits_all_four() {
        let s = Slots::of(12, 3).unwrap();
        assert_eq!((s.left, s.right, s.across), (4, 4, 10));
        let (t, d) = texts(&[-6.91, -6.52, -5.01, 17.7], &s).unwrap();
        assert_eq!(d, 1, "−5.01 needs 5 places");
        assert_eq!(t, ["−6.9", "−6.5", "−5.0", "17.7"].map(String::from));
        let (_, d) = texts(&[0.5, 0.25, 0.1, 0.0], &s).unwrap();
        assert_eq!(d, 2);
        let narrow = Slots::of(8, 3).unwrap();
        assert_eq!((narrow.left, narrow.right), (2, 2));
        assert_eq!(texts(&[-6.91, -6.52, -5.01, 17.7], &narrow).map(|t| t.1), Some(0), "−7 −7 −5 18");
        assert_eq!(texts(&[-1.0, -2.0, -3.0, 4.0], &narrow).map(|t| t.1), Some(0));
        assert_eq!(texts(&[-10.0, 0.0, 0.0, 0.0], &narrow).map(|t| t.1), Some(0), "up has 6 places");
        assert_eq!(texts(&[0.0, 0.0, -10.0, 0.0], &narrow), None);
        assert_eq!(width_needed(&[0.0, 0.0, -10.0, 0.0]), 10);
        assert!(Slots::of(7, 3).is_none() && Slots::of(8, 2).is_none());
    }
}
