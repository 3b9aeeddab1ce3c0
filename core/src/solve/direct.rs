//! Direct reference solver: faer sparse Cholesky `A = L Lᵀ`.

use super::{SolveError, SolveReport, SymmetricCsr};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::sparse::linalg::cholesky::{
    LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

/// Sparse Cholesky solver (faer, AMD fill-reducing ordering, simplicial or
/// supernodal chosen by faer). The symbolic analysis (ordering, elimination
/// tree, supernodes) is kept and reused by the next [`DirectSolver::factor`]
/// whenever the new matrix has the same sparsity pattern
/// ([`SymmetricCsr::same_pattern`]), so only the numeric factorization is
/// redone when the mesh topology is unchanged.
///
/// faer runs with `Par::Seq`, so factor and solve are deterministic and
/// independent of the rayon thread count. Only the lower triangle of the CSR
/// (= CSC of the symmetric matrix) is read by faer.
pub struct DirectSolver {
    /// Pattern of the analysed matrix: row pointers and `usize` column indices.
    row_ptr: Vec<usize>,
    col: Vec<usize>,
    symbolic: Option<SymbolicCholesky<usize>>,
    /// Numeric factor values; valid iff `factored`.
    l_values: Vec<f64>,
    /// Copy of the factored matrix, for the residual in the solve report.
    matrix: Option<SymmetricCsr>,
    factored: bool,
    reused: bool,
}

impl Default for DirectSolver {
    fn default() -> Self {
        Self::new()
    }
}

impl DirectSolver {
    /// An empty solver; call [`Self::factor`] before [`Self::solve`].
    pub fn new() -> Self {
        Self {
            row_ptr: Vec::new(),
            col: Vec::new(),
            symbolic: None,
            l_values: Vec::new(),
            matrix: None,
            factored: false,
            reused: false,
        }
    }

    /// Factors `a`. Reuses the stored symbolic analysis if `a` has the same
    /// pattern as the previously analysed matrix, otherwise recomputes it.
    ///
    /// # Errors
    /// [`SolveError::NotPositiveDefinite`] if a pivot is not positive (the
    /// index refers to the AMD-permuted order); [`SolveError::NonFinite`] for
    /// NaN/inf values; [`SolveError::Factorization`] for allocation or index
    /// overflow failures. After an error the solver holds no valid factor.
    pub fn factor(&mut self, a: &SymmetricCsr) -> Result<(), SolveError> {
        self.factored = false;
        self.matrix = None;
        if !a.values().iter().all(|v| v.is_finite()) {
            return Err(SolveError::NonFinite {
                what: "matrix values",
                iteration: 0,
            });
        }
        let n = a.n();
        let same = self.symbolic.is_some()
            && self.row_ptr.as_slice() == a.row_ptr()
            && self.col.len() == a.nnz()
            && self
                .col
                .iter()
                .zip(a.col_indices())
                .all(|(&x, &y)| x == y as usize);
        self.reused = same;
        if !same {
            self.symbolic = None;
            self.row_ptr = a.row_ptr().to_vec();
            self.col = a.col_indices().iter().map(|&c| c as usize).collect();
            let pattern =
                SymbolicSparseColMatRef::new_checked(n, n, &self.row_ptr, None, &self.col);
            let sym = factorize_symbolic_cholesky(
                pattern,
                Side::Lower,
                SymmetricOrdering::Amd,
                Default::default(),
            )
            .map_err(|e| SolveError::Factorization {
                reason: format!("symbolic analysis: {e:?}"),
            })?;
            self.symbolic = Some(sym);
        }
        let sym = self
            .symbolic
            .as_ref()
            .expect("symbolic analysis present after analysis step");
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &self.row_ptr, None, &self.col);
        let mat = SparseColMatRef::new(pattern, a.values());
        self.l_values.clear();
        self.l_values.resize(sym.len_val(), 0.0);
        let req = sym.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        let mut mem = MemBuffer::try_new(req).map_err(|_| SolveError::Factorization {
            reason: "out of memory (numeric scratch)".into(),
        })?;
        sym.factorize_numeric_llt::<f64>(
            &mut self.l_values,
            mat,
            Side::Lower,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|e| match e {
            LltError::NonPositivePivot { index } => SolveError::NotPositiveDefinite {
                what: "Cholesky pivot",
                index,
                value: f64::NAN,
            },
        })?;
        self.matrix = Some(a.clone());
        self.factored = true;
        Ok(())
    }

    /// Whether the last [`Self::factor`] call reused the symbolic analysis.
    pub fn symbolic_reused(&self) -> bool {
        self.reused
    }

    /// Dimension of the factored matrix (0 before the first factorization).
    pub fn n(&self) -> usize {
        self.matrix.as_ref().map_or(0, SymmetricCsr::n)
    }

    /// Number of stored values of the Cholesky factor (fill-in measure).
    pub fn factor_nnz(&self) -> usize {
        if self.factored {
            self.l_values.len()
        } else {
            0
        }
    }

    /// Overwrites `x` with the solution of `A x = b` (input `x` is ignored).
    /// The report carries 0 iterations, 1 matvec and the true relative residual.
    ///
    /// # Errors
    /// [`SolveError::Factorization`] if nothing is factored,
    /// [`SolveError::DimensionMismatch`], or [`SolveError::NonFinite`] for a
    /// non-finite `b` or solution.
    pub fn solve(&self, b: &[f64], x: &mut [f64]) -> Result<SolveReport, SolveError> {
        x.copy_from_slice_checked(b)?;
        self.solve_in_place(x)?;
        let a = self
            .matrix
            .as_ref()
            .expect("factored implies matrix present");
        let mut r = vec![0.0; a.n()];
        let rr = a.residual(b, x, &mut r);
        let b_norm = super::norm2(b);
        if !rr.is_finite() {
            return Err(SolveError::NonFinite {
                what: "direct solution",
                iteration: 0,
            });
        }
        let rel = if b_norm > 0.0 {
            rr.sqrt() / b_norm
        } else {
            0.0
        };
        Ok(SolveReport {
            iterations: 0,
            relative_residual: rel,
            converged: true,
            matvecs: 1,
        })
    }

    /// Solves in place without computing a residual (used by the AMG coarse
    /// level). `x` holds `b` on entry and the solution on exit.
    pub(super) fn solve_in_place(&self, x: &mut [f64]) -> Result<(), SolveError> {
        let (Some(sym), true) = (self.symbolic.as_ref(), self.factored) else {
            return Err(SolveError::Factorization {
                reason: "solve called before factor".into(),
            });
        };
        let n = sym.nrows();
        if x.len() != n {
            return Err(SolveError::DimensionMismatch {
                expected: n,
                found: x.len(),
            });
        }
        let mut mem = MemBuffer::new(sym.solve_in_place_scratch::<f64>(1, Par::Seq));
        LltRef::<usize, f64>::new(sym, &self.l_values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(x, n, 1),
            Par::Seq,
            MemStack::new(&mut mem),
        );
        Ok(())
    }
}

/// Length-checked copy returning [`SolveError::DimensionMismatch`].
trait CopyChecked {
    fn copy_from_slice_checked(&mut self, src: &[f64]) -> Result<(), SolveError>;
}

impl CopyChecked for [f64] {
    fn copy_from_slice_checked(&mut self, src: &[f64]) -> Result<(), SolveError> {
        if self.len() != src.len() {
            return Err(SolveError::DimensionMismatch {
                expected: src.len(),
                found: self.len(),
            });
        }
        if !src.iter().all(|v| v.is_finite()) {
            return Err(SolveError::NonFinite {
                what: "right-hand side",
                iteration: 0,
            });
        }
        self.copy_from_slice(src);
        Ok(())
    }
}
