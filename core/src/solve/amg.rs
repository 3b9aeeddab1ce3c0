//! Smoothed-aggregation algebraic multigrid preconditioner (symmetric V-cycle).

use super::amg_build::{
    Csr, aggregate, galerkin, smooth_prolongator, spectral_radius_dinv_a, tentative, truncate,
};
use super::direct::DirectSolver;
use super::ordering::reverse_cuthill_mckee;
use super::precond::check_positive_diagonal;
use super::vector::REDUCTION_CHUNK;
use super::{SolveError, SymmetricCsr};
use rayon::prelude::*;

/// Levels with at most this many unknowns are solved directly.
const COARSE_MAX: usize = 500;
/// Maximum number of levels (including the coarsest).
const MAX_LEVELS: usize = 12;
/// Strength threshold on the finest level (halved on each coarser level).
const THETA0: f64 = 0.08;
/// Relative drop tolerance for the smoothed prolongator (row sums preserved).
const P_TRUNCATION: f64 = 0.2;
/// Stop coarsening if a level shrinks by less than this factor.
const MIN_REDUCTION: f64 = 0.8;
/// Largest coarsest level that is factored directly; if coarsening stalls
/// above this size, the coarsest level gets a symmetric smoothing step instead.
const DIRECT_MAX: usize = 5000;
/// Fixed smoother block length (independent of the thread count).
const SMOOTH_BLOCK: usize = REDUCTION_CHUNK;

/// One fine→coarse transition: smoother data of the fine level and the
/// transfer operators.
struct Transition {
    /// `1 / (a_ii + Σ_{j outside i's block} |a_ij|)` (ℓ1 hybrid Gauss–Seidel).
    inv_l1_diag: Vec<f64>,
    p: Csr,
    r: Csr,
}

/// Treatment of the coarsest level.
enum Coarsest {
    /// Sparse Cholesky (exact solve).
    Direct(Box<DirectSolver>),
    /// One forward + one backward ℓ1 hybrid Gauss–Seidel sweep from zero
    /// (symmetric SPD approximate solve), with this inverse ℓ1 diagonal.
    Smooth(Vec<f64>),
}

/// Smoothed-aggregation AMG hierarchy.
///
/// Setup: the fine matrix is first renumbered by reverse Cuthill–McKee (so the
/// fixed smoother blocks are contiguous in the mesh even for scrambled input
/// numberings). Per level: strength graph `|a_ij| ≥ θ sqrt(a_ii a_jj)`
/// (θ = 0.08, halved per level), Vaněk three-phase aggregation, tentative
/// prolongator of the constant vector, prolongator smoothing
/// `P = (I − ω D⁻¹A) P_tent` with `ω = 4 / (3 ρ(D⁻¹A))` (ρ by 15 power
/// iterations from a fixed start vector), truncation of `P` (entries below
/// 0.2 × the row maximum dropped, row sums preserved; lowers operator
/// complexity at equal iteration counts), Galerkin `A_c = Pᵀ A P` symmetrized
/// exactly. Coarsening stops at ≤ 500 unknowns, 12 levels, or when a level
/// shrinks by less than 20 %. The coarsest level is factored by
/// [`DirectSolver`] (with a `1e-8` relative diagonal shift if it is singular,
/// e.g. pure Neumann problems); if coarsening stalled above 5000 unknowns
/// (only weak couplings, e.g. mass-dominated matrices) it gets one symmetric
/// smoothing step instead, so AMG degrades to a symmetric Gauss–Seidel
/// preconditioner rather than to a huge factorization.
///
/// Application is one V(1,1)-cycle with ℓ1 hybrid Gauss–Seidel smoothing:
/// Gauss–Seidel inside fixed blocks of 4096 rows, Jacobi coupling between
/// blocks with the off-block ℓ1 row norm added to the diagonal (always
/// convergent). Pre-smoothing is a forward sweep, post-smoothing a backward
/// sweep, so the cycle is a symmetric positive definite operator (valid CG
/// preconditioner). Blocks run in parallel; since the blocks are fixed, the
/// result does not depend on the thread count.
pub(super) struct Amg {
    /// RCM permutation of the fine level (`perm[new] = old`).
    perm: Vec<usize>,
    /// Level matrices; `levels[0]` is the RCM-permuted fine matrix.
    levels: Vec<SymmetricCsr>,
    transitions: Vec<Transition>,
    coarsest: Coarsest,
    /// Unknowns and stored entries per level (for the summary).
    sizes: Vec<(usize, usize)>,
    /// Shift used on the coarsest level if it was singular (0 otherwise).
    coarsest_shift: f64,
}

impl Amg {
    /// Builds the hierarchy for `a` (see the type docs).
    pub(super) fn new(a: &SymmetricCsr) -> Result<Self, SolveError> {
        check_positive_diagonal(&a.diagonal())?;
        let (perm, inv) = reverse_cuthill_mckee(a);
        let mut levels = vec![a.permuted(&perm, &inv)];
        let mut transitions = Vec::new();
        let mut sizes = vec![(a.n(), a.nnz())];
        let mut theta = THETA0;
        loop {
            let cur = levels.last().expect("at least the fine level");
            let n = cur.n();
            if n <= COARSE_MAX || sizes.len() >= MAX_LEVELS {
                break;
            }
            let (agg, n_agg) = aggregate(cur, theta);
            if n_agg == 0 || n_agg as f64 > MIN_REDUCTION * n as f64 {
                break;
            }
            let pt = tentative(&agg, n_agg);
            let rho = spectral_radius_dinv_a(cur);
            let omega = if rho > 0.0 { 4.0 / (3.0 * rho) } else { 0.0 };
            let p = truncate(&smooth_prolongator(cur, &pt, omega), P_TRUNCATION);
            let r = p.transpose();
            let ac = galerkin(cur, &p, &r);
            check_positive_diagonal(&ac.diagonal())?;
            transitions.push(Transition {
                inv_l1_diag: l1_inverse_diagonal(cur),
                p,
                r,
            });
            sizes.push((ac.n(), ac.nnz()));
            levels.push(ac);
            theta *= 0.5;
        }
        let last = levels.last().expect("at least the fine level");
        let mut coarsest_shift = 0.0;
        let coarsest = if last.n() > DIRECT_MAX {
            // Coarsening stalled on a large level (e.g. a diagonally dominant
            // matrix with only weak couplings): smooth instead of factoring.
            Coarsest::Smooth(l1_inverse_diagonal(last))
        } else {
            let mut direct = DirectSolver::new();
            if let Err(err) = direct.factor(last) {
                // Singular coarsest operator (e.g. pure Neumann problem):
                // factor A_c + 1e-8 diag(A_c) instead; the cycle stays SPD.
                let SolveError::NotPositiveDefinite { .. } = err else {
                    return Err(err);
                };
                coarsest_shift = 1e-8;
                direct.factor(&shifted_diagonal(last, coarsest_shift))?;
            }
            Coarsest::Direct(Box::new(direct))
        };
        Ok(Self {
            perm,
            levels,
            transitions,
            coarsest,
            sizes,
            coarsest_shift,
        })
    }

    /// Scratch length needed by [`Self::apply`].
    pub(super) fn work_len(&self) -> usize {
        let last = self.sizes[self.sizes.len() - 1].0;
        2 * self.sizes[0].0
            + self
                .sizes
                .windows(2)
                .map(|w| w[0].0 + 2 * w[1].0)
                .sum::<usize>()
            + last
    }

    /// `z = B r` with `B` one symmetric V-cycle started from zero (computed in
    /// the RCM numbering; `r` and `z` are in the caller's numbering).
    pub(super) fn apply(&self, r: &[f64], z: &mut [f64], work: &mut [f64]) {
        let n = self.perm.len();
        let (rp, rest) = work.split_at_mut(n);
        let (zp, rest) = rest.split_at_mut(n);
        rp.iter_mut().zip(&self.perm).for_each(|(v, &p)| *v = r[p]);
        self.cycle(0, rp, zp, rest);
        self.perm
            .iter()
            .zip(zp.iter())
            .for_each(|(&p, &v)| z[p] = v);
    }

    fn cycle(&self, l: usize, b: &[f64], x: &mut [f64], work: &mut [f64]) {
        if l == self.transitions.len() {
            match &self.coarsest {
                Coarsest::Direct(direct) => {
                    x.copy_from_slice(b);
                    direct
                        .solve_in_place(x)
                        .expect("coarsest level is factored and sized consistently");
                }
                Coarsest::Smooth(inv_d) => {
                    let a = &self.levels[l];
                    let (x_old, _) = work.split_at_mut(a.n());
                    forward_sweep_from_zero(a, inv_d, b, x);
                    x_old.copy_from_slice(x);
                    backward_sweep(a, inv_d, b, x, x_old);
                }
            }
            return;
        }
        let a = &self.levels[l];
        let t = &self.transitions[l];
        let (n, nc) = (a.n(), t.r.nrows());
        forward_sweep_from_zero(a, &t.inv_l1_diag, b, x);
        let (res, rest) = work.split_at_mut(n);
        a.residual_into(b, x, res);
        let (bc, rest) = rest.split_at_mut(nc);
        let (xc, rest) = rest.split_at_mut(nc);
        t.r.spmv(res, bc, false);
        self.cycle(l + 1, bc, xc, rest);
        t.p.spmv(xc, x, true);
        res.copy_from_slice(x);
        backward_sweep(a, &t.inv_l1_diag, b, x, res);
    }

    /// Work of one V-cycle in units of one fine-level matvec, counting stored
    /// entries touched: `2.5 nnz(A_l)` per level (forward sweep from zero ½,
    /// residual 1, backward sweep 1) plus `2 nnz(P_l)` for the transfers; the
    /// coarsest solve counts `2 nnz(L)` (or `1.5 nnz` when smoothed).
    pub(super) fn cost(&self) -> f64 {
        let nnz0 = self.sizes[0].1 as f64;
        let mut w = 0.0;
        for (l, t) in self.transitions.iter().enumerate() {
            w += 2.5 * self.levels[l].nnz() as f64 + 2.0 * t.p.col.len() as f64;
        }
        w += match &self.coarsest {
            Coarsest::Direct(d) => 2.0 * d.factor_nnz() as f64,
            Coarsest::Smooth(_) => 1.5 * self.levels[self.levels.len() - 1].nnz() as f64,
        };
        w / nnz0
    }

    /// Levels, sizes and operator complexity.
    pub(super) fn summary(&self) -> String {
        let nnz0 = self.sizes[0].1 as f64;
        let oc: f64 = self.sizes.iter().map(|s| s.1 as f64).sum::<f64>() / nnz0;
        let ns: Vec<String> = self.sizes.iter().map(|s| s.0.to_string()).collect();
        format!(
            "SA-AMG ({} levels, n = [{}], operator complexity {:.2}, V-cycle ≈ {:.2} matvecs, coarsest: {})",
            self.sizes.len(),
            ns.join(", "),
            oc,
            self.cost(),
            match &self.coarsest {
                Coarsest::Direct(_) if self.coarsest_shift > 0.0 => {
                    format!("Cholesky of A + {:e}·diag(A)", self.coarsest_shift)
                }
                Coarsest::Direct(_) => "Cholesky".to_string(),
                Coarsest::Smooth(_) => "symmetric Gauss–Seidel (coarsening stalled)".to_string(),
            }
        )
    }
}

/// `A + α diag(A)` with the same pattern.
fn shifted_diagonal(a: &SymmetricCsr, alpha: f64) -> SymmetricCsr {
    let mut val = a.values().to_vec();
    for k in a.diag_positions() {
        val[k] *= 1.0 + alpha;
    }
    SymmetricCsr::from_parts(a.n(), a.row_ptr().to_vec(), a.col_indices().to_vec(), val)
}

/// Inverse ℓ1-modified diagonal for the hybrid Gauss–Seidel smoother.
fn l1_inverse_diagonal(a: &SymmetricCsr) -> Vec<f64> {
    (0..a.n())
        .map(|i| {
            let lo = i / SMOOTH_BLOCK * SMOOTH_BLOCK;
            let hi = lo + SMOOTH_BLOCK;
            let (c, v) = a.row(i);
            let mut d = 0.0;
            for (&j, &x) in c.iter().zip(v) {
                let j = j as usize;
                if j == i {
                    d += x;
                } else if j < lo || j >= hi {
                    d += x.abs();
                }
            }
            1.0 / d
        })
        .collect()
}

/// Forward hybrid Gauss–Seidel sweep for `A x = b` from `x = 0`:
/// `x_i = (b_i − Σ_{j<i, same block} a_ij x_j) / d_i`.
fn forward_sweep_from_zero(a: &SymmetricCsr, inv_d: &[f64], b: &[f64], x: &mut [f64]) {
    x.par_chunks_mut(SMOOTH_BLOCK)
        .enumerate()
        .for_each(|(blk, xc)| {
            let lo = blk * SMOOTH_BLOCK;
            for k in 0..xc.len() {
                let i = lo + k;
                let (c, v) = a.row(i);
                let mut acc = b[i];
                for (&j, &aij) in c.iter().zip(v) {
                    let j = j as usize;
                    if j >= i {
                        break;
                    }
                    if j >= lo {
                        acc -= aij * xc[j - lo];
                    }
                }
                xc[k] = acc * inv_d[i];
            }
        });
}

/// Backward hybrid Gauss–Seidel sweep: rows of each block in decreasing
/// order, `x_i += (b_i − (A x)_i) / d_i`, using current in-block values and
/// `x_old` (a copy of `x` before the sweep) outside the block.
fn backward_sweep(a: &SymmetricCsr, inv_d: &[f64], b: &[f64], x: &mut [f64], x_old: &[f64]) {
    x.par_chunks_mut(SMOOTH_BLOCK)
        .enumerate()
        .for_each(|(blk, xc)| {
            let lo = blk * SMOOTH_BLOCK;
            let hi = lo + xc.len();
            for k in (0..xc.len()).rev() {
                let i = lo + k;
                let (c, v) = a.row(i);
                let mut acc = b[i];
                for (&j, &aij) in c.iter().zip(v) {
                    let j = j as usize;
                    let xj = if j >= lo && j < hi {
                        xc[j - lo]
                    } else {
                        x_old[j]
                    };
                    acc -= aij * xj;
                }
                xc[k] += acc * inv_d[i];
            }
        });
}
