//! Smoothed-aggregation AMG setup: rectangular CSR, aggregation, prolongator
//! smoothing and Galerkin products. Everything is deterministic: sequential
//! where order matters (aggregation), row-parallel where rows are independent.

use super::SymmetricCsr;
use super::vector::{dot, norm2, unit_hash};
use rayon::prelude::*;

/// Rows per parallel task in the row-wise kernels below.
const ROW_TASK: usize = 1024;
/// Power iterations for the ρ(D⁻¹A) estimate.
const POWER_ITERATIONS: usize = 15;
/// Marker for "not aggregated".
const NONE: u32 = u32::MAX;

/// General (rectangular) CSR matrix with sorted columns; used for the
/// prolongators `P` and restrictions `R = Pᵀ`.
pub(super) struct Csr {
    pub(super) ncols: usize,
    pub(super) ptr: Vec<usize>,
    pub(super) col: Vec<u32>,
    pub(super) val: Vec<f64>,
}

impl Csr {
    pub(super) fn nrows(&self) -> usize {
        self.ptr.len() - 1
    }

    /// `y = M x` (`add = false`) or `y += M x` (`add = true`), row-parallel,
    /// each entry summed sequentially in column order.
    pub(super) fn spmv(&self, x: &[f64], y: &mut [f64], add: bool) {
        y.par_chunks_mut(ROW_TASK).enumerate().for_each(|(c, yc)| {
            for (k, yi) in yc.iter_mut().enumerate() {
                let i = c * ROW_TASK + k;
                let mut s = 0.0;
                for idx in self.ptr[i]..self.ptr[i + 1] {
                    s += self.val[idx] * x[self.col[idx] as usize];
                }
                *yi = if add { *yi + s } else { s };
            }
        });
    }

    /// Transpose by a stable counting sort (columns of the result sorted).
    pub(super) fn transpose(&self) -> Csr {
        let (m, n) = (self.nrows(), self.ncols);
        let mut ptr = vec![0usize; n + 1];
        for &c in &self.col {
            ptr[c as usize + 1] += 1;
        }
        for j in 0..n {
            ptr[j + 1] += ptr[j];
        }
        let mut fill = ptr.clone();
        let mut col = vec![0u32; self.col.len()];
        let mut val = vec![0.0; self.col.len()];
        for i in 0..m {
            for idx in self.ptr[i]..self.ptr[i + 1] {
                let j = self.col[idx] as usize;
                col[fill[j]] = i as u32;
                val[fill[j]] = self.val[idx];
                fill[j] += 1;
            }
        }
        Csr {
            ncols: m,
            ptr,
            col,
            val,
        }
    }
}

/// `C = L · B` (Gustavson). `L` is given by raw CSR slices; row-parallel in
/// fixed tasks, each output entry accumulated in the fixed traversal order.
pub(super) fn spgemm(l_ptr: &[usize], l_col: &[u32], l_val: &[f64], b: &Csr) -> Csr {
    let nrows = l_ptr.len() - 1;
    let ntasks = nrows.div_ceil(ROW_TASK);
    let parts: Vec<(Vec<usize>, Vec<u32>, Vec<f64>)> = (0..ntasks)
        .into_par_iter()
        .map(|t| {
            let rows = t * ROW_TASK..((t + 1) * ROW_TASK).min(nrows);
            let mut pos = vec![usize::MAX; b.ncols];
            let (mut lens, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
            let mut row: Vec<(u32, f64)> = Vec::new();
            for i in rows {
                row.clear();
                for idx in l_ptr[i]..l_ptr[i + 1] {
                    let (k, lv) = (l_col[idx] as usize, l_val[idx]);
                    for bi in b.ptr[k]..b.ptr[k + 1] {
                        let j = b.col[bi] as usize;
                        if pos[j] == usize::MAX {
                            pos[j] = row.len();
                            row.push((j as u32, lv * b.val[bi]));
                        } else {
                            row[pos[j]].1 += lv * b.val[bi];
                        }
                    }
                }
                for &(j, _) in &row {
                    pos[j as usize] = usize::MAX;
                }
                row.sort_unstable_by_key(|e| e.0); // unique keys
                lens.push(row.len());
                cols.extend(row.iter().map(|e| e.0));
                vals.extend(row.iter().map(|e| e.1));
            }
            (lens, cols, vals)
        })
        .collect();
    let mut ptr = Vec::with_capacity(nrows + 1);
    ptr.push(0);
    let (mut col, mut val) = (Vec::new(), Vec::new());
    for (lens, c, v) in parts {
        for len in lens {
            ptr.push(ptr[ptr.len() - 1] + len);
        }
        col.extend(c);
        val.extend(v);
    }
    Csr {
        ncols: b.ncols,
        ptr,
        col,
        val,
    }
}

/// Standard three-phase (Vaněk–Mandel–Brezina) aggregation on the strength
/// graph `|a_ij| ≥ θ sqrt(a_ii a_jj)`, processing vertices in index order.
/// Phase 1 makes an aggregate of every vertex whose strong neighbourhood is
/// still free; phase 2 attaches leftovers to the phase-1 aggregate of their
/// strongest neighbour; phase 3 groups what remains with its free strong
/// neighbours. Vertices without strong neighbours are left unaggregated
/// (their rows of `P` are empty; the smoother handles them).
/// Returns the aggregate of every vertex (`u32::MAX` = none) and the count.
pub(super) fn aggregate(a: &SymmetricCsr, theta: f64) -> (Vec<u32>, usize) {
    let n = a.n();
    let d = a.diagonal();
    // Strong neighbours of every vertex, CSR-like: (column, |a_ij|).
    let mut s_ptr = Vec::with_capacity(n + 1);
    let mut s_nbr: Vec<(usize, f64)> = Vec::new();
    s_ptr.push(0);
    for i in 0..n {
        let (c, v) = a.row(i);
        for (&j, &x) in c.iter().zip(v) {
            let j = j as usize;
            if j != i && x != 0.0 && x.abs() >= theta * (d[i] * d[j]).abs().sqrt() {
                s_nbr.push((j, x.abs()));
            }
        }
        s_ptr.push(s_nbr.len());
    }
    let strong = |i: usize| &s_nbr[s_ptr[i]..s_ptr[i + 1]];
    let mut agg = vec![NONE; n];
    let mut count = 0u32;
    for i in 0..n {
        let nb = strong(i);
        if agg[i] != NONE || nb.is_empty() || nb.iter().any(|&(j, _)| agg[j] != NONE) {
            continue;
        }
        agg[i] = count;
        nb.iter().for_each(|&(j, _)| agg[j] = count);
        count += 1;
    }
    let phase1 = agg.clone();
    for (i, g) in agg.iter_mut().enumerate() {
        if *g != NONE {
            continue;
        }
        let mut best: Option<(usize, f64)> = None;
        for &(j, x) in strong(i) {
            if phase1[j] != NONE && best.is_none_or(|(_, bx)| x > bx) {
                best = Some((j, x));
            }
        }
        if let Some((j, _)) = best {
            *g = phase1[j];
        }
    }
    for i in 0..n {
        let nb = strong(i);
        if agg[i] != NONE || nb.is_empty() {
            continue;
        }
        agg[i] = count;
        for &(j, _) in nb {
            if agg[j] == NONE {
                agg[j] = count;
            }
        }
        count += 1;
    }
    (agg, count as usize)
}

/// Tentative prolongator: `P[i][agg(i)] = 1/sqrt(|agg|)` (orthonormal
/// columns representing the constant near-null-space vector).
pub(super) fn tentative(agg: &[u32], n_agg: usize) -> Csr {
    let mut size = vec![0usize; n_agg];
    agg.iter()
        .filter(|&&g| g != NONE)
        .for_each(|&g| size[g as usize] += 1);
    let mut ptr = Vec::with_capacity(agg.len() + 1);
    ptr.push(0);
    let (mut col, mut val) = (Vec::new(), Vec::new());
    for &g in agg {
        if g != NONE {
            col.push(g);
            val.push(1.0 / (size[g as usize] as f64).sqrt());
        }
        ptr.push(col.len());
    }
    Csr {
        ncols: n_agg,
        ptr,
        col,
        val,
    }
}

/// Estimates `ρ(D⁻¹A)` by 15 power iterations on `D^{-1/2} A D^{-1/2}` from a
/// fixed pseudo-random start vector (Rayleigh quotient of the last iterate).
pub(super) fn spectral_radius_dinv_a(a: &SymmetricCsr) -> f64 {
    let n = a.n();
    let s: Vec<f64> = a.diagonal().iter().map(|&d| 1.0 / d.sqrt()).collect();
    let mut u: Vec<f64> = (0..n as u64).map(|i| 0.5 + unit_hash(i)).collect();
    let nu = norm2(&u);
    u.iter_mut().for_each(|x| *x /= nu);
    let (mut t, mut w) = (vec![0.0; n], vec![0.0; n]);
    let mut rho = 0.0;
    for _ in 0..POWER_ITERATIONS {
        t.iter_mut()
            .zip(&u)
            .zip(&s)
            .for_each(|((t, u), s)| *t = u * s);
        a.matvec(&t, &mut w);
        w.iter_mut().zip(&s).for_each(|(w, s)| *w *= s);
        rho = dot(&u, &w);
        let nw = norm2(&w);
        if nw.is_nan() || nw <= 0.0 {
            break;
        }
        u.iter_mut().zip(&w).for_each(|(u, w)| *u = w / nw);
    }
    rho
}

/// Smoothed prolongator `P = (I − ω D⁻¹ A) P_tent`.
pub(super) fn smooth_prolongator(a: &SymmetricCsr, pt: &Csr, omega: f64) -> Csr {
    let mut ap = spgemm(a.row_ptr(), a.col_indices(), a.values(), pt);
    let d = a.diagonal();
    for (i, &di) in d.iter().enumerate() {
        let f = -omega / di;
        let (s, e) = (ap.ptr[i], ap.ptr[i + 1]);
        ap.val[s..e].iter_mut().for_each(|v| *v *= f);
        for t in pt.ptr[i]..pt.ptr[i + 1] {
            // Pattern of A·P_tent contains that of P_tent (diagonal of A stored).
            let k = ap.col[s..e]
                .binary_search(&pt.col[t])
                .expect("pattern of A·P_tent contains P_tent");
            ap.val[s + k] += pt.val[t];
        }
    }
    ap
}

/// Galerkin coarse operator `A_c = Pᵀ A P` (with `r = Pᵀ`), made exactly
/// symmetric by averaging `(A_c[i][j] + A_c[j][i]) / 2`.
pub(super) fn galerkin(a: &SymmetricCsr, p: &Csr, r: &Csr) -> SymmetricCsr {
    let ap = spgemm(a.row_ptr(), a.col_indices(), a.values(), p);
    let ac = spgemm(&r.ptr, &r.col, &r.val, &ap);
    let nc = ac.nrows();
    // Exact symmetrization, row-parallel: each entry reads its transpose.
    let mut val = vec![0.0; ac.val.len()];
    val.par_chunks_mut(ROW_TASK * 16)
        .enumerate()
        .for_each(|(c, out)| {
            let first = c * ROW_TASK * 16;
            // Row containing entry `first`.
            let mut i = ac.ptr.partition_point(|&p| p <= first) - 1;
            for (k, o) in out.iter_mut().enumerate() {
                let idx = first + k;
                while idx >= ac.ptr[i + 1] {
                    i += 1;
                }
                let j = ac.col[idx] as usize;
                let t = ac.col[ac.ptr[j]..ac.ptr[j + 1]]
                    .binary_search(&(i as u32))
                    .expect("Galerkin product is structurally symmetric");
                *o = 0.5 * (ac.val[idx] + ac.val[ac.ptr[j] + t]);
            }
        });
    SymmetricCsr::from_parts(nc, ac.ptr, ac.col, val)
}

/// Drops entries `|p_ij| < eps · max_j |p_ij|` from each row and rescales the
/// row so that its sum is preserved (keeps constants interpolated exactly).
pub(super) fn truncate(p: &Csr, eps: f64) -> Csr {
    let mut ptr = vec![0usize];
    let (mut col, mut val) = (Vec::new(), Vec::new());
    for i in 0..p.nrows() {
        let r = p.ptr[i]..p.ptr[i + 1];
        let max = p.val[r.clone()].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let sum: f64 = p.val[r.clone()].iter().sum();
        let start = col.len();
        let mut kept = 0.0;
        for k in r {
            if p.val[k].abs() >= eps * max {
                col.push(p.col[k]);
                val.push(p.val[k]);
                kept += p.val[k];
            }
        }
        if kept != 0.0 {
            let f = sum / kept;
            val[start..].iter_mut().for_each(|v| *v *= f);
        }
        ptr.push(col.len());
    }
    Csr {
        ncols: p.ncols,
        ptr,
        col,
        val,
    }
}
