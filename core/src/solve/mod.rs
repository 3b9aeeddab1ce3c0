//! Sparse symmetric positive definite (SPD) linear solvers for `furrow`.
//!
//! Used by the pressure projection, the implicit viscosity solve (three
//! right-hand sides sharing one matrix) and the heat solve. Systems have
//! 1k–300k unknowns with irregular, graph-Laplacian-like sparsity coming from
//! tetrahedral / triangle / segment meshes, optionally plus a positive diagonal.
//!
//! # Components
//! * [`SymmetricCsr`]: the matrix type (CSR, both triangles stored, sorted
//!   columns, explicit diagonal in every row), deterministic triplet assembly.
//! * [`PcgSolver`]: preconditioned conjugate gradients bound to one matrix,
//!   with a [`PreconditionerKind::Jacobi`], [`PreconditionerKind::IncompleteCholesky`]
//!   (IC(0) with Manteuffel shift fallback, reverse Cuthill–McKee ordering) or
//!   [`PreconditionerKind::Amg`] (smoothed-aggregation algebraic multigrid,
//!   symmetric V-cycle) preconditioner.
//! * [`DirectSolver`]: faer sparse Cholesky (supernodal/simplicial LLᵀ with AMD
//!   ordering), reusing the symbolic analysis while the pattern is unchanged.
//! * [`fixtures`]: grid / tetrahedral-mesh Laplacians used as test and
//!   benchmark fixtures.
//!
//! # Determinism
//! Every routine here produces bit-identical results regardless of the number
//! of rayon threads. Row-wise kernels (matrix-vector products, Jacobi sweeps,
//! sparse products) compute each output entry sequentially in a fixed order.
//! All reductions (dot products, norms) are *ordered*: the vectors are cut into
//! fixed chunks of [`REDUCTION_CHUNK`] entries (independent of the thread
//! count), each chunk is summed sequentially, and the per-chunk partial sums
//! are folded in index order. IC(0) triangular solves are sequential; the AMG
//! Gauss–Seidel smoother works on fixed blocks of rows (not per thread). The
//! direct solver runs faer with `Par::Seq`. (faer selects SIMD kernels at run
//! time, so direct-solver bits are reproducible per machine, not necessarily
//! across CPUs with different instruction sets; the module's own kernels
//! depend only on the compiled binary.)

mod amg;
mod amg_build;
mod csr;
mod direct;
pub mod fixtures;
mod ordering;
mod pcg;
mod precond;
mod vector;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_edge;

pub use csr::SymmetricCsr;
pub use direct::DirectSolver;
pub use fixtures::{grid_laplacian_3d, tet_grid_laplacian_3d};
pub use pcg::{PcgSolver, SharedPreconditioner};
pub use vector::{REDUCTION_CHUNK, dot, norm2};

/// Which preconditioner [`PcgSolver`] builds for its matrix.
///
/// Guidance (measured on ~100k-unknown 3-D Laplacians, 2 cores; see
/// `examples/solve_bench.rs`): IC(0) has the best setup + one-solve total and
/// is the default; AMG needs 4–5× fewer iterations and about half the work
/// per solve, with an iteration count that stays flat as the mesh is refined,
/// but its setup costs ~2–3 solves — prefer it for large or badly conditioned
/// systems (pressure), or when one matrix serves several right-hand sides.
/// Jacobi suits strongly diagonally dominant (mass-dominated) systems.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PreconditionerKind {
    /// Diagonal scaling `M = diag(A)`. Cheapest setup, parallel apply, slowest
    /// convergence. Requires a strictly positive diagonal.
    Jacobi,
    /// Zero-fill incomplete Cholesky `M = L Lᵀ` on the lower-triangle pattern of
    /// `A`, computed after a reverse Cuthill–McKee reordering (better cache
    /// behaviour and no dependence on the input numbering). If a pivot is
    /// non-positive or tiny (`≤ 1e-12 a_ii`), the factorization is retried on
    /// `A + α diag(A)` with `α = 1e-3, 2e-3, 4e-3, …` (Manteuffel shift).
    /// Apply is two sequential triangular solves.
    #[default]
    IncompleteCholesky,
    /// Smoothed-aggregation algebraic multigrid, one symmetric V(1,1) cycle per
    /// application (forward Gauss–Seidel pre-smoothing, backward Gauss–Seidel
    /// post-smoothing, Galerkin coarse operators, sparse Cholesky on the
    /// coarsest level), so the preconditioner is a fixed SPD operator and CG
    /// stays valid.
    Amg,
}

/// Convergence and preconditioner settings for [`PcgSolver`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveSettings {
    /// Stop when `‖b − A x‖₂ ≤ relative_tolerance · ‖b‖₂` (default `1e-6`).
    pub relative_tolerance: f64,
    /// Absolute floor: also stop when `‖b − A x‖₂ ≤ absolute_tolerance`
    /// (default `0.0`, i.e. purely relative).
    pub absolute_tolerance: f64,
    /// Maximum number of CG iterations before returning
    /// [`SolveError::NotConverged`] (default 2000).
    pub max_iterations: usize,
    /// Preconditioner to build (default [`PreconditionerKind::IncompleteCholesky`]).
    pub preconditioner: PreconditionerKind,
}

impl Default for SolveSettings {
    fn default() -> Self {
        Self {
            relative_tolerance: 1e-6,
            absolute_tolerance: 0.0,
            max_iterations: 2000,
            preconditioner: PreconditionerKind::default(),
        }
    }
}

/// Outcome of a successful solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveReport {
    /// CG iterations performed (0 if the initial guess already converged; 0 for
    /// the direct solver).
    pub iterations: usize,
    /// True relative residual `‖b − A x‖₂ / ‖b‖₂` of the returned `x`,
    /// recomputed from scratch at exit (0 when `b = 0`).
    pub relative_residual: f64,
    /// Whether the tolerance was met (always `true` in an `Ok` report).
    pub converged: bool,
    /// Number of products with the fine matrix `A`, including the initial and
    /// the final verification residuals (preconditioner work not included).
    pub matvecs: usize,
}

/// Errors of the solver module.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum SolveError {
    /// CG reached `max_iterations` without meeting the tolerance. `x` holds the
    /// last iterate; `relative_residual` is its true relative residual.
    #[error(
        "CG did not converge in {iterations} iterations (relative residual {relative_residual:.3e})"
    )]
    NotConverged {
        iterations: usize,
        relative_residual: f64,
    },
    /// A NaN or infinity appeared in the input or during the iteration.
    /// `iteration` is 0 for inputs / setup.
    #[error("non-finite value in {what} (iteration {iteration})")]
    NonFinite {
        what: &'static str,
        iteration: usize,
    },
    /// The matrix (or a preconditioner built from it) is not positive
    /// definite: `what` names the test that failed, `index` the row, pivot or
    /// iteration, and `value` the offending quantity.
    #[error("not positive definite: {what} at index {index} (value {value:.3e})")]
    NotPositiveDefinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    /// A vector or matrix has the wrong dimension.
    #[error("dimension mismatch: expected {expected}, got {found}")]
    DimensionMismatch { expected: usize, found: usize },
    /// Invalid matrix input (index out of range, asymmetric full input, …).
    #[error("invalid matrix: {reason}")]
    InvalidMatrix { reason: String },
    /// Failure inside the sparse direct factorization not caused by
    /// indefiniteness (out of memory, index overflow, no factorization yet).
    #[error("direct solver failure: {reason}")]
    Factorization { reason: String },
}
