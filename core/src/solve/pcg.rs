//! Preconditioned conjugate gradients bound to one matrix.

use std::sync::Arc;

use super::precond::Preconditioner;
use super::vector::{all_finite, cg_update, xpby};
use super::{SolveError, SolveReport, SolveSettings, SymmetricCsr};
use rayon::prelude::*;

/// A preconditioned CG solver bound to one SPD matrix: the preconditioner is
/// built once in [`PcgSolver::new`], then any number of right-hand sides can be
/// solved with [`PcgSolver::solve`] (or concurrently with
/// [`PcgSolver::solve_batch`]), each warm-started from the `x` passed in.
///
/// Results are bit-identical for any rayon thread count (see the module docs).
pub struct PcgSolver<'a> {
    a: &'a SymmetricCsr,
    settings: SolveSettings,
    precond: Arc<Preconditioner>,
    kind: super::PreconditionerKind,
}

impl<'a> PcgSolver<'a> {
    /// Builds the preconditioner selected in `settings` for `a`.
    ///
    /// # Errors
    /// [`SolveError::NotPositiveDefinite`] / [`SolveError::NonFinite`] if the
    /// preconditioner cannot be built (non-positive diagonal, IC(0) failing
    /// even with the largest shift, singular coarsest AMG level);
    /// [`SolveError::InvalidMatrix`] on invalid settings.
    pub fn new(a: &'a SymmetricCsr, settings: SolveSettings) -> Result<Self, SolveError> {
        if !(settings.relative_tolerance >= 0.0 && settings.absolute_tolerance >= 0.0) {
            return Err(SolveError::InvalidMatrix {
                reason: "tolerances must be non-negative numbers".into(),
            });
        }
        if !all_finite(a.values()) {
            return Err(SolveError::NonFinite {
                what: "matrix values",
                iteration: 0,
            });
        }
        let precond = Arc::new(Preconditioner::build(settings.preconditioner, a)?);
        Ok(Self {
            a,
            settings,
            precond,
            kind: settings.preconditioner,
        })
    }

    /// Like [`PcgSolver::new`], but reuses a preconditioner built earlier for a matrix of the
    /// same sparsity pattern and kind (a *lagged* preconditioner: CG stays exact with any
    /// fixed SPD preconditioner, only its iteration count can grow as the values drift).
    /// Falls back to building a new one when the pattern or kind differ.
    pub fn with_shared(
        a: &'a SymmetricCsr,
        settings: SolveSettings,
        shared: &SharedPreconditioner,
    ) -> Result<Self, SolveError> {
        if shared.kind != settings.preconditioner || !shared.matches(a) {
            return Self::new(a, settings);
        }
        if !all_finite(a.values()) {
            return Err(SolveError::NonFinite {
                what: "matrix values",
                iteration: 0,
            });
        }
        Ok(Self {
            a,
            settings,
            precond: Arc::clone(&shared.precond),
            kind: shared.kind,
        })
    }

    /// The built preconditioner, to reuse for a later matrix of the same pattern.
    pub fn share(&self) -> SharedPreconditioner {
        SharedPreconditioner {
            precond: Arc::clone(&self.precond),
            kind: self.kind,
            row_ptr: self.a.row_ptr().to_vec(),
            col: self.a.col_indices().to_vec(),
        }
    }

    /// The matrix this solver is bound to.
    pub fn matrix(&self) -> &SymmetricCsr {
        self.a
    }

    /// The settings in use.
    pub fn settings(&self) -> &SolveSettings {
        &self.settings
    }

    /// One-line description of the built preconditioner (kind, IC shift, AMG
    /// levels and operator complexity, …), for logs.
    pub fn preconditioner_summary(&self) -> String {
        self.precond.summary()
    }

    /// Work of one preconditioner application in units of one matvec with
    /// the bound matrix, counting stored matrix/factor entries touched
    /// (Jacobi 0, IC(0) `2 nnz(L)/nnz(A)`, AMG the whole V-cycle). A solve
    /// costs about `iterations · (1 + preconditioner_cost())` matvecs plus
    /// vector updates.
    pub fn preconditioner_cost(&self) -> f64 {
        self.precond.cost(self.a)
    }

    /// Solves `A x = b` by PCG starting from the `x` passed in.
    ///
    /// Stops when the residual `‖b − A x‖₂ ≤ max(rel_tol · ‖b‖₂, abs_tol)`. The
    /// recurrence residual drives the iteration; when it passes the test the
    /// true residual is recomputed, and if that fails the recurrence is
    /// replaced by the true residual and CG restarts from the current `x`. The
    /// reported `relative_residual` is always the true one of the returned `x`.
    /// `b = 0` gives `x = 0` in 0 iterations; an initial guess that already
    /// satisfies the test returns after 0 iterations (1 matvec).
    ///
    /// # Errors
    /// * [`SolveError::DimensionMismatch`] if `b` or `x` has the wrong length.
    /// * [`SolveError::NonFinite`] if `b`, `x` or an iterate contains NaN/inf
    ///   (`x` is then unspecified).
    /// * [`SolveError::NotPositiveDefinite`] on a CG breakdown `pᵀAp ≤ 0` or
    ///   `rᵀM⁻¹r ≤ 0` (matrix or preconditioner not SPD).
    /// * [`SolveError::NotConverged`] after `max_iterations`; `x` holds the
    ///   last iterate.
    pub fn solve(&self, b: &[f64], x: &mut [f64]) -> Result<SolveReport, SolveError> {
        let a = self.a;
        let n = a.n();
        for len in [b.len(), x.len()] {
            if len != n {
                return Err(SolveError::DimensionMismatch {
                    expected: n,
                    found: len,
                });
            }
        }
        if !all_finite(b) {
            return Err(SolveError::NonFinite {
                what: "right-hand side",
                iteration: 0,
            });
        }
        if !all_finite(x) {
            return Err(SolveError::NonFinite {
                what: "initial guess",
                iteration: 0,
            });
        }
        let b_norm = super::norm2(b);
        if b_norm == 0.0 {
            x.iter_mut().for_each(|v| *v = 0.0);
            return Ok(SolveReport {
                iterations: 0,
                relative_residual: 0.0,
                converged: true,
                matvecs: 0,
            });
        }
        let target =
            (self.settings.relative_tolerance * b_norm).max(self.settings.absolute_tolerance);
        let target2 = target * target;
        let (mut r, mut z, mut p, mut q) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut work = vec![0.0; self.precond.work_len()];
        let mut matvecs = 1;
        let mut rr = a.residual(b, x, &mut r);
        let nonfinite = |it| SolveError::NonFinite {
            what: "CG iterate",
            iteration: it,
        };
        if !rr.is_finite() {
            return Err(nonfinite(0));
        }
        let report = |it, rr: f64, mv| SolveReport {
            iterations: it,
            relative_residual: rr.sqrt() / b_norm,
            converged: true,
            matvecs: mv,
        };
        if rr <= target2 {
            return Ok(report(0, rr, matvecs));
        }
        let mut rz = 0.0;
        let mut restart = true;
        let mut it = 0;
        while it < self.settings.max_iterations {
            let rz_new = self.precond.apply_dot(&r, &mut z, &mut work);
            if !rz_new.is_finite() {
                return Err(nonfinite(it));
            }
            if rz_new <= 0.0 {
                return Err(SolveError::NotPositiveDefinite {
                    what: "preconditioner rᵀM⁻¹r",
                    index: it,
                    value: rz_new,
                });
            }
            if restart {
                p.copy_from_slice(&z);
                restart = false;
            } else {
                xpby(&z, rz_new / rz, &mut p);
            }
            rz = rz_new;
            let pq = a.matvec_dot(&p, &mut q);
            matvecs += 1;
            if !pq.is_finite() {
                return Err(nonfinite(it));
            }
            if pq <= 0.0 {
                return Err(SolveError::NotPositiveDefinite {
                    what: "CG curvature pᵀAp",
                    index: it,
                    value: pq,
                });
            }
            rr = cg_update(rz / pq, &p, &q, x, &mut r);
            it += 1;
            if !rr.is_finite() {
                return Err(nonfinite(it));
            }
            if rr <= target2 {
                // Verify with the true residual; replace and restart if needed.
                rr = a.residual(b, x, &mut r);
                matvecs += 1;
                if rr <= target2 {
                    return Ok(report(it, rr, matvecs));
                }
                restart = true;
            }
        }
        let true_rr = a.residual(b, x, &mut r);
        Err(SolveError::NotConverged {
            iterations: it,
            relative_residual: true_rr.sqrt() / b_norm,
        })
    }

    /// Solves several right-hand sides with the same matrix and preconditioner
    /// (e.g. the three velocity components of the viscosity solve), running
    /// the solves concurrently as rayon tasks. Each solve is independent and
    /// deterministic, so results equal those of sequential [`Self::solve`]
    /// calls. Returns one result per right-hand side.
    ///
    /// # Errors
    /// [`SolveError::DimensionMismatch`] for the whole batch if `bs` and `xs`
    /// differ in length; per-solve errors are returned in the vector.
    pub fn solve_batch(
        &self,
        bs: &[&[f64]],
        xs: &mut [&mut [f64]],
    ) -> Result<Vec<Result<SolveReport, SolveError>>, SolveError> {
        if bs.len() != xs.len() {
            return Err(SolveError::DimensionMismatch {
                expected: bs.len(),
                found: xs.len(),
            });
        }
        Ok(bs
            .par_iter()
            .zip(xs.par_iter_mut())
            .map(|(b, x)| self.solve(b, x))
            .collect())
    }
}

/// A built preconditioner kept for reuse with later matrices of the same sparsity pattern
/// (see [`PcgSolver::with_shared`]).
#[derive(Clone)]
pub struct SharedPreconditioner {
    precond: Arc<Preconditioner>,
    kind: super::PreconditionerKind,
    row_ptr: Vec<usize>,
    col: Vec<u32>,
}

impl SharedPreconditioner {
    /// Whether `a` has the pattern this preconditioner was built for.
    pub fn matches(&self, a: &SymmetricCsr) -> bool {
        a.row_ptr() == self.row_ptr.as_slice() && a.col_indices() == self.col.as_slice()
    }
}
