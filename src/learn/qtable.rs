//! The Q-table: one row of four `f64` action values per state.

/// The action values, one row per state: `Q(s, a)` is `rows[s][a]`.
///
/// `f64`, not `f32`: at small γ the values of far cells differ by less than `f32` resolves and
/// learning never settles.
#[derive(Debug, Clone, PartialEq)]
pub struct QTable {
    rows: Vec<[f64; 4]>,
}

impl QTable {
    /// A table of `states` rows, all zero.
    #[must_use]
    pub fn new(states: usize) -> Self {
        Self { rows: vec![[0.0; 4]; states] }
    }

    /// A table from its rows.
    #[must_use]
    pub const fn from_rows(rows: Vec<[f64; 4]>) -> Self {
        Self { rows }
    }

    /// Number of states.
    #[must_use]
    pub fn states(&self) -> usize {
        self.rows.len()
    }

    /// All rows.
    #[must_use]
    pub fn rows(&self) -> &[[f64; 4]] {
        &self.rows
    }

    /// The row of state `s`.
    #[inline]
    #[must_use]
    pub fn row(&self, s: usize) -> &[f64; 4] {
        &self.rows[s]
    }

    /// `Q(s, a)`.
    #[inline]
    #[must_use]
    pub fn get(&self, s: usize, a: usize) -> f64 {
        self.rows[s][a & 3]
    }

    /// Sets `Q(s, a)`.
    #[inline]
    pub fn set(&mut self, s: usize, a: usize, v: f64) {
        self.rows[s][a & 3] = v;
    }

    /// The greedy action of state `s`: the first of the largest values.
    #[inline]
    #[must_use]
    pub fn best(&self, s: usize) -> usize {
        best_of(&self.rows[s])
    }

    /// `max_a Q(s, a)`.
    #[inline]
    #[must_use]
    pub fn max(&self, s: usize) -> f64 {
        let r = &self.rows[s];
        r[0].max(r[1]).max(r[2].max(r[3]))
    }

    /// Sets every value to zero.
    pub fn clear(&mut self) {
        self.rows.fill([0.0; 4]);
    }

    /// Whether every value is finite.
    #[must_use]
    pub fn all_finite(&self) -> bool {
        self.rows.iter().flatten().all(|v| v.is_finite())
    }
}

/// The index of the first largest of four values.
#[inline]
#[must_use]
pub fn best_of(r: &[f64; 4]) -> usize {
    let (a, va) = if r[1] > r[0] { (1, r[1]) } else { (0, r[0]) };
    let (b, vb) = if r[3] > r[2] { (3, r[3]) } else { (2, r[2]) };
    if vb > va { b } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_takes_the_first_of_ties() {
        assert_eq!(best_of(&[0.0, 0.0, 0.0, 0.0]), 0);
        assert_eq!(best_of(&[-1.0, 0.0, 0.0, -1.0]), 1);
        assert_eq!(best_of(&[-1.0, -2.0, -3.0, 5.0]), 3);
        assert_eq!(best_of(&[-1.0, -2.0, 4.0, 4.0]), 2);
        assert_eq!(best_of(&[3.0, 3.0, 3.0, 3.0]), 0);
        assert_eq!(best_of(&[1.0, 3.0, 3.0, 0.0]), 1);
    }

    #[test]
    fn writes_move_the_greedy_action() {
        let mut q = QTable::new(2);
        assert_eq!((q.best(0), q.max(0)), (0, 0.0));
        q.set(0, 2, 1.5);
        assert_eq!((q.best(0), q.max(0)), (2, 1.5));
        q.set(0, 2, -1.0);
        assert_eq!((q.best(0), q.max(0)), (0, 0.0));
        q.set(0, 0, -2.0);
        assert_eq!(q.best(0), 1, "the first of the zeros left");
        let back = QTable::from_rows(q.rows().to_vec());
        assert_eq!(back, q);
        q.clear();
        assert_eq!(q, QTable::new(2));
    }
}
