//! Jacobi and IC(0) preconditioners, and the [`Preconditioner`] dispatcher.

use super::amg::Amg;
use super::ordering::reverse_cuthill_mckee;
use super::vector::{REDUCTION_CHUNK, chunk_dot, chunked_map_reduce, dot};
use super::{PreconditionerKind, SolveError, SymmetricCsr};

/// A built preconditioner `M ≈ A` (SPD); applying it computes `z = M⁻¹ r`.
pub(super) enum Preconditioner {
    Jacobi(Jacobi),
    Ic0(Ic0),
    Amg(Box<Amg>),
}

impl Preconditioner {
    /// Builds the preconditioner of the requested kind for `a`.
    pub(super) fn build(kind: PreconditionerKind, a: &SymmetricCsr) -> Result<Self, SolveError> {
        Ok(match kind {
            PreconditionerKind::Jacobi => Self::Jacobi(Jacobi::new(a)?),
            PreconditionerKind::IncompleteCholesky => Self::Ic0(Ic0::new(a, true)?),
            PreconditionerKind::Amg => Self::Amg(Box::new(Amg::new(a)?)),
        })
    }

    /// `z = M⁻¹ r`; returns the ordered dot product `rᵀ z`. `work` is scratch
    /// space sized by [`Self::work_len`].
    pub(super) fn apply_dot(&self, r: &[f64], z: &mut [f64], work: &mut [f64]) -> f64 {
        match self {
            Self::Jacobi(j) => j.apply_dot(r, z),
            Self::Ic0(ic) => {
                ic.apply(r, z, work);
                dot(r, z)
            }
            Self::Amg(amg) => {
                amg.apply(r, z, work);
                dot(r, z)
            }
        }
    }

    /// Length of the scratch buffer `apply_dot` needs.
    pub(super) fn work_len(&self) -> usize {
        match self {
            Self::Jacobi(_) => 0,
            Self::Ic0(ic) => ic.n(),
            Self::Amg(amg) => amg.work_len(),
        }
    }

    /// Work of one application in units of one matvec with `a` (stored
    /// entries touched; vector operations not counted).
    pub(super) fn cost(&self, a: &SymmetricCsr) -> f64 {
        match self {
            Self::Jacobi(_) => 0.0,
            Self::Ic0(ic) => 2.0 * ic.val.len() as f64 / a.nnz() as f64,
            Self::Amg(amg) => amg.cost(),
        }
    }

    /// One-line human-readable description (kind, shift, levels, …).
    pub(super) fn summary(&self) -> String {
        match self {
            Self::Jacobi(j) => format!("Jacobi (n = {})", j.inv_diag.len()),
            Self::Ic0(ic) => format!(
                "IC(0) (n = {}, nnz(L) = {}, shift α = {:e}, ordering = {})",
                ic.n(),
                ic.val.len(),
                ic.shift(),
                if ic.perm.is_some() { "RCM" } else { "natural" }
            ),
            Self::Amg(amg) => amg.summary(),
        }
    }
}

/// Diagonal (Jacobi) preconditioner `M = diag(A)`.
pub(super) struct Jacobi {
    inv_diag: Vec<f64>,
}

impl Jacobi {
    /// Fails with [`SolveError::NotPositiveDefinite`] on a non-positive (or
    /// non-finite) diagonal entry.
    pub(super) fn new(a: &SymmetricCsr) -> Result<Self, SolveError> {
        let d = a.diagonal();
        check_positive_diagonal(&d)?;
        Ok(Self {
            inv_diag: d.iter().map(|&v| 1.0 / v).collect(),
        })
    }

    /// `z = D⁻¹ r` fused with the ordered `rᵀ z`.
    fn apply_dot(&self, r: &[f64], z: &mut [f64]) -> f64 {
        chunked_map_reduce(z, |c, zc| {
            let s = c * REDUCTION_CHUNK;
            let rc = &r[s..s + zc.len()];
            for (k, v) in zc.iter_mut().enumerate() {
                *v = self.inv_diag[s + k] * rc[k];
            }
            chunk_dot(rc, zc)
        })
    }
}

/// Checks `d[i] > 0` and finite for all rows.
pub(super) fn check_positive_diagonal(d: &[f64]) -> Result<(), SolveError> {
    match d.iter().position(|&v| !(v > 0.0 && v.is_finite())) {
        Some(i) if !d[i].is_finite() => Err(SolveError::NonFinite {
            what: "matrix diagonal",
            iteration: 0,
        }),
        Some(i) => Err(SolveError::NotPositiveDefinite {
            what: "diagonal entry",
            index: i,
            value: d[i],
        }),
        None => Ok(()),
    }
}

/// Zero-fill incomplete Cholesky factor `L` (row-wise lower triangle,
/// diagonal last in each row) of the optionally RCM-permuted matrix.
pub(super) struct Ic0 {
    /// `(perm, inv)`: `perm[new] = old`; `None` = natural ordering.
    perm: Option<(Vec<usize>, Vec<usize>)>,
    ptr: Vec<usize>,
    col: Vec<u32>,
    val: Vec<f64>,
    /// Manteuffel shift α that succeeded (0 if none was needed).
    shift: f64,
}

/// Relative pivot threshold: a pivot `d ≤ PIVOT_TOL · a_ii` counts as failed.
const PIVOT_TOL: f64 = 1e-12;
/// First Manteuffel shift and number of doublings tried.
const FIRST_SHIFT: f64 = 1e-3;
const MAX_SHIFTS: usize = 30;

impl Ic0 {
    /// Factors `A` (after RCM reordering if `reorder`). Tries `α = 0`, then
    /// `α = 1e-3 · 2^k`, `k = 0..30`, factoring `A + α diag(A)`; returns the
    /// first success, or [`SolveError::NotPositiveDefinite`].
    pub(super) fn new(a: &SymmetricCsr, reorder: bool) -> Result<Self, SolveError> {
        check_positive_diagonal(&a.diagonal())?;
        let (perm, owned);
        let m = if reorder {
            let p = reverse_cuthill_mckee(a);
            owned = a.permuted(&p.0, &p.1);
            perm = Some(p);
            &owned
        } else {
            perm = None;
            a
        };
        let n = m.n();
        // Lower triangle incl. diagonal (columns sorted ⇒ diagonal is last).
        let mut ptr = Vec::with_capacity(n + 1);
        let mut col = Vec::new();
        let mut aval = Vec::new();
        ptr.push(0);
        for i in 0..n {
            let (c, v) = m.row(i);
            for (&j, &x) in c.iter().zip(v) {
                if j as usize <= i {
                    col.push(j);
                    aval.push(x);
                }
            }
            ptr.push(col.len());
        }
        let mut val = vec![0.0; aval.len()];
        let mut last_fail = (0, 0.0);
        for attempt in 0..=MAX_SHIFTS {
            let shift = if attempt == 0 {
                0.0
            } else {
                FIRST_SHIFT * (1u64 << (attempt - 1)) as f64
            };
            match factor(&ptr, &col, &aval, shift, &mut val) {
                Ok(()) => {
                    return Ok(Self {
                        perm,
                        ptr,
                        col,
                        val,
                        shift,
                    });
                }
                Err(fail) => last_fail = fail,
            }
        }
        Err(SolveError::NotPositiveDefinite {
            what: "IC(0) pivot after maximal diagonal shift",
            index: last_fail.0,
            value: last_fail.1,
        })
    }

    pub(super) fn n(&self) -> usize {
        self.ptr.len() - 1
    }

    /// Manteuffel shift α that was needed (0 if the plain IC(0) succeeded).
    pub(super) fn shift(&self) -> f64 {
        self.shift
    }

    /// `z = (L Lᵀ)⁻¹ r` (in the permuted numbering), sequential substitutions.
    pub(super) fn apply(&self, r: &[f64], z: &mut [f64], work: &mut [f64]) {
        let n = self.n();
        let w = &mut work[..n];
        match &self.perm {
            Some((perm, _)) => w.iter_mut().zip(perm).for_each(|(v, &p)| *v = r[p]),
            None => w.copy_from_slice(r),
        }
        for i in 0..n {
            let (s, e) = (self.ptr[i], self.ptr[i + 1] - 1);
            let mut acc = w[i];
            for k in s..e {
                acc -= self.val[k] * w[self.col[k] as usize];
            }
            w[i] = acc / self.val[e];
        }
        for i in (0..n).rev() {
            let (s, e) = (self.ptr[i], self.ptr[i + 1] - 1);
            let xi = w[i] / self.val[e];
            w[i] = xi;
            for k in s..e {
                w[self.col[k] as usize] -= self.val[k] * xi;
            }
        }
        match &self.perm {
            Some((perm, _)) => perm.iter().zip(w.iter()).for_each(|(&p, &v)| z[p] = v),
            None => z.copy_from_slice(w),
        }
    }
}

/// Row-oriented IC(0) on the lower pattern: for each row `i` and each stored
/// `k < i`, `L_ik = (a_ik − Σ_j L_ij L_kj) / L_kk` over common columns `j < k`,
/// then `L_ii = sqrt(a_ii (1 + α) − Σ_j L_ij²)`. Sequential, fixed order.
/// Returns `(row, pivot)` of the first failed pivot.
fn factor(
    ptr: &[usize],
    col: &[u32],
    aval: &[f64],
    shift: f64,
    l: &mut [f64],
) -> Result<(), (usize, f64)> {
    let n = ptr.len() - 1;
    // marker[j] = position of column j in the current row i (or usize::MAX).
    let mut marker = vec![usize::MAX; n];
    for i in 0..n {
        let (s, e) = (ptr[i], ptr[i + 1] - 1);
        for k in s..=e {
            marker[col[k] as usize] = k;
        }
        let mut diag_sum = 0.0;
        for idx in s..e {
            let k = col[idx] as usize;
            let mut acc = aval[idx];
            for t in ptr[k]..ptr[k + 1] - 1 {
                let m = marker[col[t] as usize];
                if m != usize::MAX && m < idx {
                    acc -= l[m] * l[t];
                }
            }
            let v = acc / l[ptr[k + 1] - 1];
            l[idx] = v;
            diag_sum += v * v;
        }
        let a_ii = aval[e];
        let d = a_ii * (1.0 + shift) - diag_sum;
        for k in s..=e {
            marker[col[k] as usize] = usize::MAX;
        }
        if d.is_nan() || d <= PIVOT_TOL * a_ii || !d.is_finite() {
            return Err((i, d));
        }
        l[e] = d.sqrt();
    }
    Ok(())
}
