//! `Q`: a cell's four action values in fixed places, CS188-style: up above the centre, down
//! below it, left and right beside it, the best move's arrow (or the robot, the start, the
//! target) at the centre. The cell's first and last columns stay blank, so neighbours' values
//! stand two blanks apart and one from a wall, all four with the same rounding: the finest of 2, 1 or 0 decimals at which all four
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
    /// Room for the right value, from two columns right of the centre to the column before the
    /// cell's last.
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
        Some(Self { centre: (c, height / 2), left: c - 2, right: width - c - 3, across: width - 2 })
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
    let (left, right, across) = (len(row[2]), len(row[3]), len(row[0]).max(len(row[1])));
    (MIN.0..u16::MAX)
        .find(|&w| Slots::of(w, MIN.1).is_some_and(|s| s.left >= left && s.right >= right && s.across >= across))
        .unwrap_or(u16::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_finest_rounding_that_fits_all_four() {
        let s = Slots::of(13, 3).unwrap();
        assert_eq!((s.left, s.right, s.across), (4, 4, 11));
        let (t, d) = texts(&[-6.91, -6.52, -5.01, 17.7], &s).unwrap();
        assert_eq!(d, 1, "−5.01 needs 5 places");
        assert_eq!(t, ["−6.9", "−6.5", "−5.0", "17.7"].map(String::from));
        // a 12-wide cell keeps its last column blank: 17.7 has 3 places there
        assert_eq!(texts(&[-6.91, -6.52, -5.01, 17.7], &Slots::of(12, 3).unwrap()).map(|t| t.1), Some(0));
        let (_, d) = texts(&[0.5, 0.25, 0.1, 0.0], &s).unwrap();
        assert_eq!(d, 2);
        let narrow = Slots::of(8, 3).unwrap();
        assert_eq!((narrow.left, narrow.right), (2, 1));
        assert_eq!(texts(&[-6.91, -6.52, -5.01, 7.7], &narrow).map(|t| t.1), Some(0), "−7 −7 −5 8");
        assert_eq!(texts(&[-1.0, -2.0, -3.0, 17.0], &narrow), None, "17 has one place on the right");
        assert_eq!(texts(&[-10.0, 0.0, 0.0, 0.0], &narrow).map(|t| t.1), Some(0), "up has 6 places");
        assert_eq!(texts(&[0.0, 0.0, -10.0, 0.0], &narrow), None);
        assert_eq!(width_needed(&[0.0, 0.0, -10.0, 0.0]), 10);
        assert_eq!(width_needed(&[0.0, 0.0, 0.0, -10.0]), 11, "the right has a column less");
        for row in [[0.0, 0.0, -10.0, 0.0], [-100.0, 3.0, 5.0, -55.0], [0.0; 4], [12_345.0, 0.0, 0.0, 0.0]] {
            let w = width_needed(&row);
            assert!(texts(&row, &Slots::of(w, 3).unwrap()).is_some(), "{row:?} at {w}");
            assert!(w == MIN.0 || texts(&row, &Slots::of(w - 1, 3).unwrap()).is_none(), "{row:?}: {w} is the least");
        }
        assert!(Slots::of(7, 3).is_none() && Slots::of(8, 2).is_none());
    }
}
