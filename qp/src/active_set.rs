//! The active set: which rows hold with equality at which bound, at most `N` of them (a dual
//! active-set method keeps its active rows linearly independent, so never more than n).

use crate::Error;

/// Which bound of a row is active.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Bound {
    /// `a_i x = l_i`; its multiplier y_i <= 0.
    Lower,
    /// `a_i x = u_i`; its multiplier y_i >= 0.
    Upper,
    /// An equality row (`l_i == u_i`); its multiplier has either sign.
    Equality,
}

/// A set of at most `N` active rows with their bounds, in the order the solver holds them (the
/// order of its factor's columns; a warm start adds them in this order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ActiveSet<const N: usize> {
    rows: [usize; N],
    bounds: [Bound; N],
    len: usize,
}

impl<const N: usize> Default for ActiveSet<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> ActiveSet<N> {
    /// The empty set (a warm start from it is the cold start).
    pub const fn new() -> Self {
        ActiveSet {
            rows: [0; N],
            bounds: [Bound::Lower; N],
            len: 0,
        }
    }

    /// Rows in the set.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Empties the set.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Appends `row` at `bound`. Errors when the set already holds `N` rows. Whether the set is
    /// consistent with a QP (rows in range, bounds finite, rows independent, no repeats) is
    /// checked by the warm start, which falls back to the cold start otherwise.
    pub fn push(&mut self, row: usize, bound: Bound) -> Result<(), Error> {
        if self.len == N {
            return Err(Error::Dimension {
                what: "active set",
                value: N + 1,
                capacity: N,
            });
        }
        self.rows[self.len] = row;
        self.bounds[self.len] = bound;
        self.len += 1;
        Ok(())
    }

    /// The rows and their bounds, in order.
    pub fn iter(&self) -> impl Iterator<Item = (usize, Bound)> + '_ {
        self.rows[..self.len]
            .iter()
            .copied()
            .zip(self.bounds[..self.len].iter().copied())
    }

    /// The active bound of `row`, if it is in the set.
    pub fn bound_of(&self, row: usize) -> Option<Bound> {
        self.iter().find(|&(r, _)| r == row).map(|(_, b)| b)
    }

    /// Whether both sets hold the same rows at the same bounds, in any order.
    pub fn same_rows(&self, other: &Self) -> bool {
        self.len == other.len && self.iter().all(|(r, b)| other.bound_of(r) == Some(b))
    }
}
