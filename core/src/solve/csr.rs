//! [`SymmetricCsr`]: symmetric sparse matrix in compressed sparse row form.

use super::SolveError;
use super::vector::{REDUCTION_CHUNK, chunk_dot, chunked_map_reduce};
use rayon::prelude::*;

/// Sparse symmetric matrix in CSR with **both** triangles stored, column
/// indices strictly increasing within each row, and an explicit diagonal entry
/// in every row (stored as `0.0` if nothing was assembled there).
///
/// Because `A = Aᵀ`, the CSR arrays are also the CSC arrays of the same matrix,
/// which is how the matrix is handed to faer. Entries whose assembled value is
/// zero are kept as structural entries, so the sparsity pattern depends only on
/// which `(row, col)` pairs were assembled, never on cancellation — this keeps
/// [`SymmetricCsr::same_pattern`] stable for symbolic-factorization reuse.
#[derive(Clone, Debug, PartialEq)]
pub struct SymmetricCsr {
    n: usize,
    row_ptr: Vec<usize>,
    col: Vec<u32>,
    val: Vec<f64>,
}

impl SymmetricCsr {
    /// Builds the matrix from `(row, col, value)` triplets, **mirroring** every
    /// off-diagonal triplet: `(i, j, v)` with `i ≠ j` contributes `v` to both
    /// `A[i][j]` and `A[j][i]`; a diagonal triplet contributes once. Pass each
    /// off-diagonal coupling exactly once (either orientation, e.g. one triplet
    /// per mesh edge per element); use [`Self::from_triplets_full`] if you
    /// already generate both triangles.
    ///
    /// Duplicates are summed deterministically: entries are stably bucketed by
    /// row and stably sorted by column, then equal keys are summed sequentially
    /// in the original triplet order. `A[i][j]` and `A[j][i]` receive the same
    /// contributions in the same order, so the result is exactly symmetric.
    ///
    /// # Errors
    /// [`SolveError::InvalidMatrix`] if an index is `≥ n` or `n > u32::MAX`;
    /// [`SolveError::NonFinite`] if a value is NaN or infinite.
    pub fn from_triplets(n: usize, triplets: Vec<(u32, u32, f64)>) -> Result<Self, SolveError> {
        validate(n, &triplets)?;
        Ok(assemble(n, &triplets, true))
    }

    /// Builds the matrix from triplets that already contain **both** triangles
    /// (each off-diagonal contribution given as `(i, j, v)` and `(j, i, v)`).
    /// Duplicates are summed as in [`Self::from_triplets`]. The assembled
    /// matrix must be structurally symmetric and numerically symmetric to a
    /// relative `1e-10`; each pair is then replaced by its exact average
    /// `(a_ij + a_ji) / 2` so the stored matrix is exactly symmetric.
    ///
    /// # Errors
    /// As [`Self::from_triplets`], plus [`SolveError::InvalidMatrix`] if the
    /// input is not symmetric.
    pub fn from_triplets_full(
        n: usize,
        triplets: Vec<(u32, u32, f64)>,
    ) -> Result<Self, SolveError> {
        validate(n, &triplets)?;
        let mut m = assemble(n, &triplets, false);
        for i in 0..n {
            for idx in m.row_ptr[i]..m.row_ptr[i + 1] {
                let j = m.col[idx] as usize;
                if j <= i {
                    continue;
                }
                let Some(t) = m.find(j, i) else {
                    return Err(SolveError::InvalidMatrix {
                        reason: format!("entry ({i}, {j}) has no transpose ({j}, {i})"),
                    });
                };
                let (a, b) = (m.val[idx], m.val[t]);
                if (a - b).abs() > 1e-10 * a.abs().max(b.abs()) {
                    return Err(SolveError::InvalidMatrix {
                        reason: format!("A[{i}][{j}] = {a:e} but A[{j}][{i}] = {b:e}"),
                    });
                }
                let avg = 0.5 * (a + b);
                m.val[idx] = avg;
                m.val[t] = avg;
            }
        }
        Ok(m)
    }

    /// Internal constructor from raw arrays that already satisfy the type
    /// invariants (sorted, symmetric, diagonal present); checked in debug.
    pub(super) fn from_parts(n: usize, row_ptr: Vec<usize>, col: Vec<u32>, val: Vec<f64>) -> Self {
        debug_assert_eq!(row_ptr.len(), n + 1);
        debug_assert_eq!(col.len(), val.len());
        debug_assert!((0..n).all(|i| {
            let c = &col[row_ptr[i]..row_ptr[i + 1]];
            c.windows(2).all(|w| w[0] < w[1]) && c.binary_search(&(i as u32)).is_ok()
        }));
        Self {
            n,
            row_ptr,
            col,
            val,
        }
    }

    /// Number of rows (= columns).
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of stored entries (both triangles and the diagonal).
    pub fn nnz(&self) -> usize {
        self.val.len()
    }

    /// Row pointer array (`n + 1` entries).
    pub fn row_ptr(&self) -> &[usize] {
        &self.row_ptr
    }

    /// Column indices, sorted within each row.
    pub fn col_indices(&self) -> &[u32] {
        &self.col
    }

    /// Stored values, aligned with [`Self::col_indices`].
    pub fn values(&self) -> &[f64] {
        &self.val
    }

    /// Columns and values of row `i`.
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let r = self.row_ptr[i]..self.row_ptr[i + 1];
        (&self.col[r.clone()], &self.val[r])
    }

    /// Position of entry `(i, j)` in the value array, if stored.
    pub fn find(&self, i: usize, j: usize) -> Option<usize> {
        let (c, _) = self.row(i);
        c.binary_search(&(j as u32))
            .ok()
            .map(|k| self.row_ptr[i] + k)
    }

    /// Value of `A[i][j]` (0 if not stored).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.find(i, j).map_or(0.0, |k| self.val[k])
    }

    /// Positions of the diagonal entries in the value array (always present).
    pub(super) fn diag_positions(&self) -> Vec<usize> {
        (0..self.n)
            .map(|i| {
                self.find(i, i)
                    .expect("SymmetricCsr invariant: diagonal entry stored")
            })
            .collect()
    }

    /// The diagonal `A[i][i]` as a vector.
    pub fn diagonal(&self) -> Vec<f64> {
        self.diag_positions()
            .into_iter()
            .map(|k| self.val[k])
            .collect()
    }

    /// `y = A x`. Parallel over fixed chunks of rows; each `y[i]` is summed
    /// sequentially in column order, so the result is bit-identical for any
    /// thread count.
    ///
    /// # Panics
    /// If `x.len() != n` or `y.len() != n` (programming error).
    pub fn matvec(&self, x: &[f64], y: &mut [f64]) {
        assert!(
            x.len() == self.n && y.len() == self.n,
            "matvec: dimension mismatch"
        );
        y.par_chunks_mut(REDUCTION_CHUNK)
            .enumerate()
            .for_each(|(c, yc)| self.rows_into(c * REDUCTION_CHUNK, x, yc));
    }

    /// `y = A x` and returns the ordered dot product `xᵀ y` (fused).
    pub(super) fn matvec_dot(&self, x: &[f64], y: &mut [f64]) -> f64 {
        assert!(
            x.len() == self.n && y.len() == self.n,
            "matvec: dimension mismatch"
        );
        chunked_map_reduce(y, |c, yc| {
            let start = c * REDUCTION_CHUNK;
            self.rows_into(start, x, yc);
            chunk_dot(&x[start..start + yc.len()], yc)
        })
    }

    /// `r = b − A x` and returns the ordered `‖r‖²` (fused).
    pub(super) fn residual(&self, b: &[f64], x: &[f64], r: &mut [f64]) -> f64 {
        assert!(
            b.len() == self.n && r.len() == self.n,
            "residual: dimension mismatch"
        );
        chunked_map_reduce(r, |c, rc| {
            let start = c * REDUCTION_CHUNK;
            self.rows_into(start, x, rc);
            for (k, v) in rc.iter_mut().enumerate() {
                *v = b[start + k] - *v;
            }
            chunk_dot(rc, rc)
        })
    }

    /// `r = b − A x` without the norm (row-parallel).
    pub(super) fn residual_into(&self, b: &[f64], x: &[f64], r: &mut [f64]) {
        assert!(
            b.len() == self.n && r.len() == self.n,
            "residual: dimension mismatch"
        );
        r.par_chunks_mut(REDUCTION_CHUNK)
            .enumerate()
            .for_each(|(c, rc)| {
                let start = c * REDUCTION_CHUNK;
                self.rows_into(start, x, rc);
                for (k, v) in rc.iter_mut().enumerate() {
                    *v = b[start + k] - *v;
                }
            });
    }

    /// Computes rows `start .. start + out.len()` of `A x` sequentially.
    #[inline]
    fn rows_into(&self, start: usize, x: &[f64], out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            let i = start + k;
            let mut s = 0.0;
            for idx in self.row_ptr[i]..self.row_ptr[i + 1] {
                s += self.val[idx] * x[self.col[idx] as usize];
            }
            *o = s;
        }
    }

    /// Whether `other` has exactly the same dimension and sparsity pattern
    /// (row pointers and column indices), values ignored.
    pub fn same_pattern(&self, other: &Self) -> bool {
        self.n == other.n && self.row_ptr == other.row_ptr && self.col == other.col
    }

    /// Symmetric permutation `B = P A Pᵀ` with `B[i][j] = A[perm[i]][perm[j]]`
    /// (`perm[new] = old`); `inv` is the inverse permutation.
    pub(super) fn permuted(&self, perm: &[usize], inv: &[usize]) -> Self {
        let n = self.n;
        let mut row_ptr = Vec::with_capacity(n + 1);
        row_ptr.push(0);
        for &old in perm {
            let len = self.row_ptr[old + 1] - self.row_ptr[old];
            row_ptr.push(row_ptr[row_ptr.len() - 1] + len);
        }
        let mut col = vec![0u32; self.nnz()];
        let mut val = vec![0.0; self.nnz()];
        // Split the output into disjoint per-task row ranges; rows are
        // independent, so the result does not depend on scheduling.
        let mut tasks = Vec::new();
        let (mut col_rest, mut val_rest) = (col.as_mut_slice(), val.as_mut_slice());
        for start in (0..n).step_by(PERMUTE_TASK) {
            let end = (start + PERMUTE_TASK).min(n);
            let len = row_ptr[end] - row_ptr[start];
            let (c, cr) = col_rest.split_at_mut(len);
            let (v, vr) = val_rest.split_at_mut(len);
            (col_rest, val_rest) = (cr, vr);
            tasks.push((start, end, c, v));
        }
        tasks
            .into_par_iter()
            .for_each(|(start, end, c_out, v_out)| {
                let mut buf: Vec<(u32, f64)> = Vec::new();
                let base = row_ptr[start];
                for i in start..end {
                    let (c, v) = self.row(perm[i]);
                    buf.clear();
                    buf.extend(c.iter().zip(v).map(|(&j, &a)| (inv[j as usize] as u32, a)));
                    buf.sort_unstable_by_key(|e| e.0); // keys are unique within a row
                    for (k, &(j, a)) in buf.iter().enumerate() {
                        c_out[row_ptr[i] - base + k] = j;
                        v_out[row_ptr[i] - base + k] = a;
                    }
                }
            });
        Self::from_parts(n, row_ptr, col, val)
    }
}

/// Rows per parallel task in [`SymmetricCsr::permuted`].
const PERMUTE_TASK: usize = 2048;

fn validate(n: usize, triplets: &[(u32, u32, f64)]) -> Result<(), SolveError> {
    if n > u32::MAX as usize {
        return Err(SolveError::InvalidMatrix {
            reason: format!("n = {n} exceeds u32 indices"),
        });
    }
    for &(r, c, v) in triplets {
        if r as usize >= n || c as usize >= n {
            return Err(SolveError::InvalidMatrix {
                reason: format!("triplet ({r}, {c}) out of range for n = {n}"),
            });
        }
        if !v.is_finite() {
            return Err(SolveError::NonFinite {
                what: "triplet value",
                iteration: 0,
            });
        }
    }
    Ok(())
}

/// Deterministic assembly: stable bucket by row (a zero diagonal placeholder
/// first, then triplets in input order, mirrored ones at the position of their
/// source triplet), stable sort by column per row, sequential summation.
fn assemble(n: usize, triplets: &[(u32, u32, f64)], mirror: bool) -> SymmetricCsr {
    let mut count = vec![1usize; n + 1]; // 1 = diagonal placeholder
    for &(r, c, _) in triplets {
        count[r as usize] += 1;
        if mirror && r != c {
            count[c as usize] += 1;
        }
    }
    let mut start = vec![0usize; n + 1];
    for i in 0..n {
        start[i + 1] = start[i] + count[i];
    }
    let mut fill = start.clone();
    let mut entries = vec![(0u32, 0.0f64); start[n]];
    for i in 0..n {
        entries[fill[i]] = (i as u32, 0.0);
        fill[i] += 1;
    }
    for &(r, c, v) in triplets {
        entries[fill[r as usize]] = (c, v);
        fill[r as usize] += 1;
        if mirror && r != c {
            entries[fill[c as usize]] = (r, v);
            fill[c as usize] += 1;
        }
    }
    // Split into per-row slices and stable-sort each by column (in parallel;
    // rows are independent, so the result does not depend on scheduling).
    let mut rows: Vec<&mut [(u32, f64)]> = Vec::with_capacity(n);
    let mut rest = entries.as_mut_slice();
    for i in 0..n {
        let (head, tail) = rest.split_at_mut(start[i + 1] - start[i]);
        rows.push(head);
        rest = tail;
    }
    rows.par_iter_mut().for_each(|r| r.sort_by_key(|e| e.0));
    let mut row_ptr = Vec::with_capacity(n + 1);
    let mut col = Vec::with_capacity(entries.len());
    let mut val = Vec::with_capacity(entries.len());
    row_ptr.push(0);
    for i in 0..n {
        let mut k = start[i];
        while k < start[i + 1] {
            let (c, mut s) = entries[k];
            k += 1;
            while k < start[i + 1] && entries[k].0 == c {
                s += entries[k].1;
                k += 1;
            }
            col.push(c);
            val.push(s);
        }
        row_ptr.push(col.len());
    }
    SymmetricCsr::from_parts(n, row_ptr, col, val)
}
