//! Smoothed-aggregation algebraic multigrid preconditioner (symmetric V-cycle).

use super::amg_build::{
    Csr, aggregate, galerkin, smooth_prolongator, spectral_radius_dinv_a, tentative,
};
use super::direct::DirectSolver;
use super::precond::check_positive_diagonal;
use super::vector::REDUCTION_CHUNK;
use super::{SolveError, SymmetricCsr};
use rayon::prelude::*;

/// Levels with at most this many unknowns are solved directly.
const COARSE_MAX: usize = 1500;
/// Maximum number of levels (including the coarsest).
const MAX_LEVELS: usize = 12;
/// Strength threshold on the finest level (halved on each coarser level).
const THETA0: f64 = 0.08;
/// Stop coarsening if a level shrinks by less than this factor.
const MIN_REDUCTION: f64 = 0.8;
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

/// Smoothed-aggregation AMG hierarchy.
///
/// Setup per level: strength graph `|a_ij| ≥ θ sqrt(a_ii a_jj)` (θ = 0.08,
/// halved per level), Vaněk three-phase aggregation, tentative prolongator of
/// the constant vector, prolongator smoothing `P = (I − ω D⁻¹A) P_tent` with
/// `ω = 4 / (3 ρ(D⁻¹A))` (ρ by 20 power iterations from a fixed start vector),
/// Galerkin `A_c = Pᵀ A P` symmetrized exactly. Coarsening stops at
/// ≤ 1500 unknowns, 12 levels, or when a level shrinks by less than 20 %; the
/// coarsest level is factored by [`DirectSolver`].
///
/// Application is one V(1,1)-cycle with ℓ1 hybrid Gauss–Seidel smoothing:
/// Gauss–Seidel inside fixed blocks of 4096 rows, Jacobi coupling between
/// blocks with the off-block ℓ1 row norm added to the diagonal (always
/// convergent). Pre-smoothing is a forward sweep, post-smoothing a backward
/// sweep, so the cycle is a symmetric positive definite operator (valid CG
/// preconditioner). Blocks run in parallel; since the blocks are fixed, the
/// result does not depend on the thread count.
pub(super) struct Amg {
    /// Coarse-level matrices (level `l ≥ 1` is `coarse[l − 1]`).
    coarse: Vec<SymmetricCsr>,
    transitions: Vec<Transition>,
    coarsest: DirectSolver,
    /// Unknowns and stored entries per level (for the summary).
    sizes: Vec<(usize, usize)>,
    /// Shift used on the coarsest level if it was singular (0 otherwise).
    coarsest_shift: f64,
}

impl Amg {
    /// Builds the hierarchy for `a` (see the type docs).
    pub(super) fn new(a: &SymmetricCsr) -> Result<Self, SolveError> {
        check_positive_diagonal(&a.diagonal())?;
        let mut coarse: Vec<SymmetricCsr> = Vec::new();
        let mut transitions = Vec::new();
        let mut sizes = vec![(a.n(), a.nnz())];
        let mut theta = THETA0;
        loop {
            let cur = coarse.last().unwrap_or(a);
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
            let p = smooth_prolongator(cur, &pt, omega);
            let r = p.transpose();
            let ac = galerkin(cur, &p, &r);
            check_positive_diagonal(&ac.diagonal())?;
            transitions.push(Transition {
                inv_l1_diag: l1_inverse_diagonal(cur),
                p,
                r,
            });
            sizes.push((ac.n(), ac.nnz()));
            coarse.push(ac);
            theta *= 0.5;
        }
        let last = coarse.last().unwrap_or(a);
        let mut coarsest = DirectSolver::new();
        let mut coarsest_shift = 0.0;
        if let Err(err) = coarsest.factor(last) {
            // Singular coarsest operator (e.g. pure Neumann problem): factor
            // A_c + 1e-8 diag(A_c) instead, which keeps the cycle SPD.
            let SolveError::NotPositiveDefinite { .. } = err else {
                return Err(err);
            };
            coarsest_shift = 1e-8;
            let shifted = shifted_diagonal(last, coarsest_shift);
            coarsest.factor(&shifted)?;
        }
        Ok(Self {
            coarse,
            transitions,
            coarsest,
            sizes,
            coarsest_shift,
        })
    }

    /// Scratch length needed by [`Self::apply`].
    pub(super) fn work_len(&self) -> usize {
        self.sizes.windows(2).map(|w| w[0].0 + 2 * w[1].0).sum()
    }

    /// `z = B r` with `B` one symmetric V-cycle started from zero. `a` must be
    /// the fine matrix the hierarchy was built from.
    pub(super) fn apply(&self, a: &SymmetricCsr, r: &[f64], z: &mut [f64], work: &mut [f64]) {
        self.cycle(0, a, r, z, work);
    }

    fn cycle(&self, l: usize, a0: &SymmetricCsr, b: &[f64], x: &mut [f64], work: &mut [f64]) {
        if l == self.transitions.len() {
            x.copy_from_slice(b);
            self.coarsest
                .solve_in_place(x)
                .expect("coarsest level is factored and sized consistently");
            return;
        }
        let a = if l == 0 { a0 } else { &self.coarse[l - 1] };
        let t = &self.transitions[l];
        let (n, nc) = (a.n(), t.r.nrows());
        forward_sweep_from_zero(a, &t.inv_l1_diag, b, x);
        let (res, rest) = work.split_at_mut(n);
        a.residual_into(b, x, res);
        let (bc, rest) = rest.split_at_mut(nc);
        let (xc, rest) = rest.split_at_mut(nc);
        t.r.spmv(res, bc, false);
        self.cycle(l + 1, a0, bc, xc, rest);
        t.p.spmv(xc, x, true);
        res.copy_from_slice(x);
        backward_sweep(a, &t.inv_l1_diag, b, x, res);
    }

    #[cfg(test)]
    pub(super) fn profile(&self, a0: &SymmetricCsr, b0: &[f64]) {
        use std::time::Instant;
        for l in 0..self.transitions.len() {
            let a = if l == 0 { a0 } else { &self.coarse[l - 1] };
            let t = &self.transitions[l];
            let n = a.n();
            let b = &b0[..n];
            let mut x = vec![0.0; n];
            let mut res = vec![0.0; n];
            let mut bc = vec![0.0; t.r.nrows()];
            let reps = 20;
            let s = Instant::now();
            for _ in 0..reps {
                forward_sweep_from_zero(a, &t.inv_l1_diag, b, &mut x);
            }
            let f = s.elapsed() / reps;
            let s = Instant::now();
            for _ in 0..reps {
                a.residual_into(b, &x, &mut res);
            }
            let rr = s.elapsed() / reps;
            let s = Instant::now();
            for _ in 0..reps {
                t.r.spmv(&res, &mut bc, false);
            }
            let rs = s.elapsed() / reps;
            let s = Instant::now();
            for _ in 0..reps {
                t.p.spmv(&bc, &mut x, true);
            }
            let ps = s.elapsed() / reps;
            let s = Instant::now();
            for _ in 0..reps {
                res.copy_from_slice(&x);
                backward_sweep(a, &t.inv_l1_diag, b, &mut x, &res);
            }
            let bs = s.elapsed() / reps;
            println!(
                "level {l}: n {n} nnz {} nnzP {} fwd {f:?} res {rr:?} R {rs:?} P {ps:?} bwd {bs:?}",
                a.nnz(),
                t.p.col.len()
            );
        }
        let nc = self.sizes.last().unwrap().0;
        let mut x = b0[..nc].to_vec();
        let s = Instant::now();
        for _ in 0..20 {
            x.copy_from_slice(&b0[..nc]);
            self.coarsest.solve_in_place(&mut x).unwrap();
        }
        println!("coarsest n {nc}: {:?}", s.elapsed() / 20);
    }

    /// Levels, sizes and operator complexity.
    pub(super) fn summary(&self) -> String {
        let nnz0 = self.sizes[0].1 as f64;
        let oc: f64 = self.sizes.iter().map(|s| s.1 as f64).sum::<f64>() / nnz0;
        let ns: Vec<String> = self.sizes.iter().map(|s| s.0.to_string()).collect();
        format!(
            "SA-AMG ({} levels, n = [{}], operator complexity {:.2}, coarsest shift {:e})",
            self.sizes.len(),
            ns.join(", "),
            oc,
            self.coarsest_shift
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
