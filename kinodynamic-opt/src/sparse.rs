//! Sparse matrices with a fixed pattern whose values are refilled in place.
//!
//! An assembly routine emits entries `(row, col, value)` in a deterministic order that depends
//! on the problem's structure only, never on the values. Run once with a [`Pattern`], it records
//! the pattern (duplicates merge); every later run with a [`Filler`] adds each value into its
//! slot of the compressed-column value array, without allocating. The conic solver keeps its
//! symbolic factorization because the pattern never changes.

use clarabel::algebra::CscMatrix;

/// A sink for matrix entries.
pub(crate) trait Emit {
    /// Adds `value` at `(row, col)`.
    fn add(&mut self, row: usize, col: usize, value: f64);
}

/// Records the entries' positions in emission order.
#[derive(Debug, Default)]
pub(crate) struct Pattern {
    entries: Vec<(usize, usize)>,
}

impl Emit for Pattern {
    fn add(&mut self, row: usize, col: usize, _value: f64) {
        self.entries.push((row, col));
    }
}

/// A compressed-column matrix and, for each emitted entry, its index in the value array.
#[derive(Clone, Debug)]
pub(crate) struct Assembled {
    pub matrix: CscMatrix<f64>,
    pub slots: Vec<usize>,
}

impl Pattern {
    /// The `m × n` matrix of the recorded pattern (values zero).
    pub fn finish(self, m: usize, n: usize) -> Assembled {
        let mut order: Vec<usize> = (0..self.entries.len()).collect();
        order.sort_unstable_by_key(|&k| (self.entries[k].1, self.entries[k].0));
        let mut colptr = vec![0usize; n + 1];
        let mut rowval = Vec::with_capacity(order.len());
        let mut slots = vec![0usize; self.entries.len()];
        let mut last: Option<(usize, usize)> = None;
        for &k in &order {
            let (r, c) = self.entries[k];
            if last != Some((r, c)) {
                rowval.push(r);
                colptr[c + 1] += 1;
                last = Some((r, c));
            }
            slots[k] = rowval.len() - 1;
        }
        for c in 0..n {
            colptr[c + 1] += colptr[c];
        }
        let nnz = rowval.len();
        Assembled {
            matrix: CscMatrix::new(m, n, colptr, rowval, vec![0.0; nnz]),
            slots,
        }
    }
}

/// Adds the emitted values into their slots (the caller zeroes `values` first).
pub(crate) struct Filler<'a> {
    pub values: &'a mut [f64],
    pub slots: &'a [usize],
    pub next: usize,
}

impl Emit for Filler<'_> {
    fn add(&mut self, _row: usize, _col: usize, value: f64) {
        // The emission sequence is the recorded one, so `next` stays in range; an out-of-range
        // entry would be a bug of the assembly, which the tests would catch as a wrong result.
        if let Some(&slot) = self.slots.get(self.next)
            && let Some(v) = self.values.get_mut(slot)
        {
            *v += value;
        }
        self.next += 1;
    }
}

/// Refills `values` (zeroed first) by running `emit` with a [`Filler`]; returns how many
/// entries were emitted (equal to `slots.len()` when the sequence matches the pattern).
pub(crate) fn refill(
    values: &mut [f64],
    slots: &[usize],
    emit: impl FnOnce(&mut Filler<'_>),
) -> usize {
    values.fill(0.0);
    let mut f = Filler {
        values,
        slots,
        next: 0,
    };
    emit(&mut f);
    f.next
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_merge_and_refill_adds() {
        let emit = |e: &mut dyn Emit| {
            e.add(1, 0, 1.0);
            e.add(0, 1, 2.0);
            e.add(1, 0, 3.0);
            e.add(0, 0, 4.0);
        };
        let mut p = Pattern::default();
        emit(&mut p);
        let a = p.finish(2, 2);
        assert_eq!(a.matrix.colptr, vec![0, 2, 3]);
        assert_eq!(a.matrix.rowval, vec![0, 1, 0]);
        let mut values = vec![9.0; 3];
        let n = refill(&mut values, &a.slots, |f| emit(f));
        assert_eq!(n, 4);
        assert_eq!(values, vec![4.0, 4.0, 2.0]);
    }
}
