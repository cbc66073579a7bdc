//! The Q-table: one row of four `f64` action values per state.

/// The action values, one row per state: `Q(s, a)` is `rows[s][a]`.
///
/// `f64`, not `f32`: at small γ the values of far cells differ by less than `f32` resolves and
/// learning never settles.
///
/// Beside the values it keeps each row's greedy action, refreshed on every write: choosing the
/// greedy move is then one byte load on the step loop's loop-carried chain, instead of four
/// loads and three data-dependent branches (measured: 55 → 85 M steps/s on `open`).
#[derive(Debug, Clone, Default)]
pub struct QTable {
    rows: Vec<[f64; 4]>,
    greedy: Vec<u8>,
}

impl PartialEq for QTable {
    fn eq(&self, other: &Self) -> bool {
        self.rows == other.rows
    }
}

impl QTable {
    /// Bytes a row takes: its four values and its greedy move.
    pub const BYTES_PER_STATE: usize = size_of::<[f64; 4]>() + size_of::<u8>();

    /// A table of `states` rows, all zero, its memory reserved first.
    ///
    /// # Errors
    /// The machine cannot give the memory.
    pub fn try_new(states: usize) -> Result<Self, std::collections::TryReserveError> {
        Ok(Self { rows: crate::budget::filled(states, [0.0; 4])?, greedy: crate::budget::filled(states, 0)? })
    }

    /// A table of `states` rows, all zero.
    #[must_use]
    pub fn new(states: usize) -> Self {
        Self { rows: vec![[0.0; 4]; states], greedy: vec![0; states] }
    }

    /// Makes this table equal to `other`, reusing its memory when it has the room (so a copy
    /// into a table of the same size allocates nothing).
    pub fn copy_from(&mut self, other: &Self) {
        self.rows.clone_from(&other.rows);
        self.greedy.clone_from(&other.greedy);
    }

    /// A table from its rows.
    #[must_use]
    pub fn from_rows(rows: Vec<[f64; 4]>) -> Self {
        let greedy = rows.iter().map(|r| best_of(r) as u8).collect();
        Self { rows, greedy }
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

    /// Nothing learned: every value is 0 (every move ties in every state).
    #[must_use]
    pub fn is_blank(&self) -> bool {
        self.rows.iter().all(|r| r.iter().all(|&v| v == 0.0))
    }

    /// The row of state `s`.
    #[inline(always)]
    #[must_use]
    pub fn row(&self, s: usize) -> &[f64; 4] {
        &self.rows[s]
    }

    /// `Q(s, a)`.
    #[inline(always)]
    #[must_use]
    pub fn get(&self, s: usize, a: usize) -> f64 {
        self.rows[s][a & 3]
    }

    /// Sets `Q(s, a)`.
    #[inline(always)]
    pub fn set(&mut self, s: usize, a: usize, v: f64) {
        let row = &mut self.rows[s];
        row[a & 3] = v;
        self.greedy[s] = best_of(row) as u8;
    }

    /// The greedy action of state `s`: the first of the largest values.
    #[inline(always)]
    #[must_use]
    pub fn best(&self, s: usize) -> usize {
        usize::from(self.greedy[s] & 3)
    }

    /// `max_a Q(s, a)`.
    /// One of the best moves of `s`, chosen by `draw` among equals.
    #[must_use]
    pub fn best_drawn(&self, s: usize, draw: u64) -> usize {
        let row = &self.rows[s];
        let best = row[self.best(s)];
        let equal: [bool; 4] = std::array::from_fn(|a| row[a] == best);
        let count = equal.iter().filter(|&&e| e).count() as u64;
        let k = ((draw as u32) as u64 % count.max(1)) as usize;
        (0..4).filter(|&a| equal[a]).nth(k).unwrap_or_else(|| self.best(s))
    }

    #[inline(always)]
    #[must_use]
    pub fn max(&self, s: usize) -> f64 {
        self.rows[s][self.best(s)]
    }

    /// Sets every value to zero.
    pub fn clear(&mut self) {
        self.rows.fill([0.0; 4]);
        self.greedy.fill(0);
    }

    /// Whether every value is finite.
    #[must_use]
    pub fn all_finite(&self) -> bool {
        self.rows.iter().flatten().all(|v| v.is_finite())
    }
}

/// The index of the first largest of four values.
///
/// Comparisons feed arithmetic, not branches or float selects (which the compiler turns into
/// branches): which value wins is data, not a pattern a branch predictor could learn.
#[inline(always)]
#[must_use]
pub fn best_of(r: &[f64; 4]) -> usize {
    let a = usize::from(r[1] > r[0]);
    let b = 2 + usize::from(r[3] > r[2]);
    let later = usize::from(r[b] > r[a]);
    a + later * (b - a)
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
        assert_eq!(best_of(&[1.0, 0.0, 0.0, 3.0]), 3);
    }

    #[test]
    fn greedy_action_follows_every_write() {
        let mut q = QTable::new(2);
        assert_eq!((q.best(0), q.max(0)), (0, 0.0));
        q.set(0, 2, 1.5);
        assert_eq!((q.best(0), q.max(0)), (2, 1.5));
        q.set(0, 2, -1.0);
        assert_eq!((q.best(0), q.max(0)), (0, 0.0));
        q.set(0, 0, -2.0);
        assert_eq!(q.best(0), 1, "the first of the zeros left");
        let back = QTable::from_rows(q.rows().to_vec());
        assert_eq!((back.best(0), back.best(1)), (q.best(0), q.best(1)));
        assert_eq!(back, q);
        q.clear();
        assert_eq!(q, QTable::new(2));
        assert_eq!(q.best(0), 0);
    }
}
