//! The volume-weighted gradient G (Eq. 4) and the zero-flux gradient G_N.
//!
//! Both map a scalar field on DOFs to one vector per particle: `(G p)_i = Σ_m g_{i,m} p_m`,
//! the *volume-weighted* gradient `W_i ∇p` at particle i. They are stored as compressed rows,
//! one row per particle, entries sorted by DOF.
//!
//! **G (pressure, docs/method.md §2)** is minus the transpose of the divergence
//! `(Dv)_m = ∫ ∇·v` over DOF m's element(s), so `GᵀW⁻¹G` is symmetric, and the free surface
//! `p = 0` outside the fluid is built in: at a boundary particle the coefficients do not sum
//! to zero, exactly as if a ghost neighbour held p = 0.
//! - tet t ∋ i, vertex m of t: `g_{i,m} += −(V_t/4) ∇φ_i^t`
//! - free triangle f ∋ i: `g_{i,f} = −λ_i A_f ∇φ_i^f`
//! - free segment s ∋ i: `g_{i,s} = −(π/4) λ_i² L_s ∇φ_i^s`
//!
//! **G_N (viscosity, elasticity, heat; docs/method.md §2)** annihilates constants at every
//! particle, so a rigid translation or a constant temperature feels nothing (an insulated,
//! traction-free surface). Its tet part is the strong gradient `+(V_t/4)∇φ_m^t` (exact for
//! linear fields); its triangle and segment parts are G's minus their row sum spread over the
//! particle's codim DOFs by volume share. At interior particles G_N = G.

use std::f64::consts::PI;

use glam::DVec3;

use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, DofMap, Incidence};

/// A particle-row sparse gradient: for each particle, (DOF, 3-vector coefficient) pairs.
#[derive(Clone, Debug, Default)]
pub struct ParticleGradient {
    ptr: Vec<u32>,
    dof: Vec<u32>,
    coef: Vec<DVec3>,
    /// Number of DOF columns.
    pub n_dofs: usize,
    /// Number of particle rows (the rest, for [`GradientKind::Diffusion`], are tet rows).
    pub particle_rows: usize,
}

fn local_index<const K: usize>(e: &[u32; K], i: u32) -> usize {
    e.iter()
        .position(|&v| v == i)
        .expect("incidence lists only elements that contain the particle")
}

/// Sorts a row's entries by DOF and sums duplicates (stable sort: deterministic order).
fn merge_row(row: &mut Vec<(u32, DVec3)>, dof: &mut Vec<u32>, coef: &mut Vec<DVec3>) {
    row.sort_by_key(|e| e.0);
    let mut k = 0;
    while k < row.len() {
        let d = row[k].0;
        let mut s = DVec3::ZERO;
        while k < row.len() && row[k].0 == d {
            s += row[k].1;
            k += 1;
        }
        dof.push(d);
        coef.push(s);
    }
    row.clear();
}

/// Which gradient to build.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradientKind {
    /// G of Eq. 4 (weak, free surface p = 0 built in): pressure.
    Pressure,
    /// G_N (zero flux), particle rows: velocity gradients, shear rates, explicit stresses.
    Neumann,
    /// The diffusion operator of the implicit solves (viscosity, heat): G_N's codimensional
    /// part on particle rows, and one row per tet holding the element gradient `V_t ∇φ_m^t`,
    /// so the tet part of `Gᵀ M G` is the standard P1 stiffness `Σ_t μ_t V_t ∇φ_a·∇φ_b`.
    /// Averaging tet gradients to particles first (G_N's tet part) would leave checkerboard
    /// modes unpenalized, and a fixed-topology tet mesh then tangles under load; the
    /// element rows control every non-rigid mode. Rows `0..n` are particles, rows
    /// `n..n + tets` are tets ([`ParticleGradient::tet_row`]).
    Diffusion,
}

/// Whether particle `i` lies on a sheet rim: an edge of its incident free triangles that
/// only one of them contains (in the star of an interior vertex every neighbour is shared by
/// two triangles). Topological, so a curved interior is never mistaken for a rim.
fn is_sheet_rim(c: &Complex, inc: &Incidence, i: usize) -> bool {
    let mut neighbours: Vec<u32> = Vec::with_capacity(2 * inc.tris(i).len());
    for &f in inc.tris(i) {
        neighbours.extend(
            c.tris[f as usize]
                .iter()
                .copied()
                .filter(|&v| v as usize != i),
        );
    }
    neighbours.sort_unstable();
    let mut k = 0;
    while k < neighbours.len() {
        let mut run = 1;
        while k + run < neighbours.len() && neighbours[k + run] == neighbours[k] {
            run += 1;
        }
        if run == 1 {
            return true;
        }
        k += run;
    }
    false
}

/// Least-squares gradient at a sheet boundary (rim) particle from the barycentre values of
/// its incident triangles: fit `p ≈ p0 + g·(c_f − x_i)` in the tangent plane, weighted by
/// triangle area. Returns, per incident triangle (in incidence order), the vector `a_f` with
/// `g = Σ_f a_f p_f`; `Σ_f a_f = 0`, so constants give zero and linear fields are exact.
/// `None` when the barycentres do not span the plane (fewer than three, or collinear).
fn sheet_boundary_gradient(
    c: &Complex,
    inc: &Incidence,
    geo: &ElementGeometry,
    i: usize,
) -> Option<Vec<DVec3>> {
    let tris = inc.tris(i);
    let xi = c.particles.x[i];
    let n: DVec3 = tris
        .iter()
        .map(|&f| {
            let nf = geo.tri_normal[f as usize];
            let n0 = geo.tri_normal[tris[0] as usize];
            if nf.dot(n0) < 0.0 { -nf } else { nf }
        })
        .sum::<DVec3>()
        .normalize_or_zero();
    if n == DVec3::ZERO {
        return None;
    }
    let (e1, e2) = n.any_orthonormal_pair();
    let rows: Vec<(DVec3, f64)> = tris
        .iter()
        .map(|&f| {
            let d: DVec3 = c.tris[f as usize]
                .iter()
                .map(|&v| c.domain.delta(xi, c.particles.x[v as usize]))
                .sum::<DVec3>()
                / 3.0;
            (
                DVec3::new(1.0, d.dot(e1), d.dot(e2)),
                geo.tri_area[f as usize],
            )
        })
        .collect();
    let mut nm = glam::DMat3::ZERO;
    for &(r, w) in &rows {
        nm += glam::DMat3::from_cols(r * r.x, r * r.y, r * r.z) * w;
    }
    // The fit needs the barycentres to spread in both in-plane directions: test the weighted
    // covariance S of their offsets (the Schur complement of the normal matrix).
    let wsum: f64 = rows.iter().map(|r| r.1).sum();
    let mean = rows.iter().map(|&(r, w)| w * r).sum::<DVec3>() / wsum;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for &(r, w) in &rows {
        let (dx, dy) = (r.y - mean.y, r.z - mean.z);
        sxx += w * dx * dx;
        sxy += w * dx * dy;
        syy += w * dy * dy;
    }
    let tr = sxx + syy;
    if !(sxx * syy - sxy * sxy > 1e-3 * tr * tr) {
        return None;
    }
    let inv = nm.inverse();
    Some(
        rows.iter()
            .map(|&(r, w)| {
                let a = inv * r * w;
                a.y * e1 + a.z * e2
            })
            .collect(),
    )
}

impl ParticleGradient {
    /// Builds G or G_N for the current geometry and thickness.
    pub fn new(
        kind: GradientKind,
        c: &Complex,
        inc: &Incidence,
        geo: &ElementGeometry,
        dofs: &DofMap,
    ) -> Self {
        let n = c.particles.len();
        let lam = &c.particles.thickness;
        let mut g = ParticleGradient {
            ptr: Vec::with_capacity(n + 1),
            dof: Vec::new(),
            coef: Vec::new(),
            n_dofs: dofs.len,
            particle_rows: n,
        };
        g.ptr.push(0);
        let mut row: Vec<(u32, DVec3)> = Vec::new();
        let mut codim: Vec<(u32, DVec3, f64)> = Vec::new();
        for i in 0..n {
            let iu = i as u32;
            for &t in inc.tets(i) {
                if kind == GradientKind::Diffusion {
                    break;
                }
                let t = t as usize;
                let tet = &c.tets[t];
                let li = local_index(tet, iu);
                let q = geo.tet_vol[t] / 4.0;
                for (m, &vm) in tet.iter().enumerate() {
                    let d = dofs.particle_dof[vm as usize];
                    let c = match kind {
                        GradientKind::Pressure => -q * geo.tet_grad[t][li],
                        GradientKind::Neumann | GradientKind::Diffusion => q * geo.tet_grad[t][m],
                    };
                    row.push((d, c));
                }
            }
            for &f in inc.tris(i) {
                let fu = f as usize;
                let li = local_index(&c.tris[fu], iu);
                let a = geo.tri_area[fu];
                // G uses the element thickness λ̄_f (so D v = W_D ∇·v and a translation has no
                // divergence where λ varies); G_N the particle's own λ_i of Eq. 4.
                let lam_g = match kind {
                    GradientKind::Pressure => {
                        c.tris[fu].iter().map(|&v| lam[v as usize]).sum::<f64>() / 3.0
                    }
                    _ => lam[i],
                };
                codim.push((
                    dofs.tri(f),
                    -lam_g * a * geo.tri_grad[fu][li],
                    lam[i] * a / 3.0,
                ));
            }
            for &s in inc.segs(i) {
                let su = s as usize;
                let li = local_index(&c.segs[su], iu);
                let l = geo.seg_len[su];
                let area = 0.25
                    * PI
                    * match kind {
                        GradientKind::Pressure => {
                            c.segs[su]
                                .iter()
                                .map(|&v| lam[v as usize].powi(2))
                                .sum::<f64>()
                                / 2.0
                        }
                        _ => lam[i] * lam[i],
                    };
                codim.push((
                    dofs.seg(s),
                    -area * l * geo.seg_grad[su][li],
                    area * l / 2.0,
                ));
            }
            let rim_fit = kind != GradientKind::Pressure
                && inc.tets(i).is_empty()
                && inc.segs(i).is_empty()
                && codim.len() >= 3
                && is_sheet_rim(c, inc, i);
            if rim_fit {
                if let Some(fit) = sheet_boundary_gradient(c, inc, geo, i) {
                    // Volume-weighted: the particle's sheet share λ_i A_i of W_i.
                    let scale: f64 = codim.iter().map(|e| e.2).sum();
                    for (e, a) in codim.iter_mut().zip(fit) {
                        e.1 = scale * a;
                    }
                    row.extend(codim.drain(..).map(|e| (e.0, e.1)));
                    merge_row(&mut row, &mut g.dof, &mut g.coef);
                    g.ptr.push(g.dof.len() as u32);
                    continue;
                }
            }
            if kind != GradientKind::Pressure && !codim.is_empty() {
                let b: DVec3 = codim.iter().map(|e| e.1).sum();
                let wsum: f64 = codim.iter().map(|e| e.2).sum();
                let k = codim.len() as f64;
                for e in codim.iter_mut() {
                    let w = if wsum > 0.0 { e.2 / wsum } else { 1.0 / k };
                    e.1 -= w * b;
                }
            }
            row.extend(codim.drain(..).map(|e| (e.0, e.1)));
            merge_row(&mut row, &mut g.dof, &mut g.coef);
            g.ptr.push(g.dof.len() as u32);
        }
        if kind == GradientKind::Diffusion {
            for (t, tet) in c.tets.iter().enumerate() {
                for (m, &vm) in tet.iter().enumerate() {
                    row.push((
                        dofs.particle_dof[vm as usize],
                        geo.tet_vol[t] * geo.tet_grad[t][m],
                    ));
                }
                merge_row(&mut row, &mut g.dof, &mut g.coef);
                g.ptr.push(g.dof.len() as u32);
            }
        }
        g.particle_rows = n;
        g
    }

    /// Row index of tet `t` in a [`GradientKind::Diffusion`] operator.
    pub fn tet_row(&self, t: usize) -> usize {
        self.particle_rows + t
    }

    /// Number of rows (particles, plus tets for [`GradientKind::Diffusion`]).
    pub fn rows(&self) -> usize {
        self.ptr.len() - 1
    }

    /// Row i: (DOF indices, coefficients).
    #[inline]
    pub fn row(&self, i: usize) -> (&[u32], &[DVec3]) {
        let r = self.ptr[i] as usize..self.ptr[i + 1] as usize;
        (&self.dof[r.clone()], &self.coef[r])
    }

    /// `(G p)_i` for every particle.
    pub fn apply(&self, p: &[f64]) -> Vec<DVec3> {
        (0..self.rows())
            .map(|i| {
                let (d, c) = self.row(i);
                d.iter().zip(c).map(|(&d, &c)| c * p[d as usize]).sum()
            })
            .collect()
    }

    /// `(Gᵀ v)_m = Σ_i g_{i,m}·v_i` (sequential scatter in particle order: deterministic).
    pub fn apply_transpose(&self, v: &[DVec3]) -> Vec<f64> {
        let mut out = vec![0.0; self.n_dofs];
        for (i, vi) in v.iter().enumerate() {
            let (d, c) = self.row(i);
            for (&d, &c) in d.iter().zip(c) {
                out[d as usize] += c.dot(*vi);
            }
        }
        out
    }

    /// Row sum `Σ_m g_{i,m}` (zero at interior particles; zero everywhere for G_N).
    pub fn row_sum(&self, i: usize) -> DVec3 {
        self.row(i).1.iter().copied().sum()
    }
}
