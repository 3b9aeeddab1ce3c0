//! The implicit viscosity system with the full symmetric stress in tets.
//!
//! Paper Eq. 5–6 treat `∇·(μ∇u)` implicitly and `∇·(μ∇uᵀ)` explicitly (Rasmussen et al.
//! 2004). Explicit, the transpose part is unstable for Δt ≫ ρh²/μ, and dropping it damps
//! rigid rotation at free surfaces. In tets we therefore make the whole symmetric stress
//! implicit: the P1 form `∫ μ (∇u + ∇uᵀ) : ∇w`, whose per-tet block is
//! `K_(a,k),(b,l) = μ_t V_t [δ_kl ∇φ_a·∇φ_b + (∇φ_a)_l (∇φ_b)_k]`. Its null space is the
//! rigid motions, so translations and rotations feel nothing. On sheets and filaments the
//! component-wise operator of Eq. 6 stays (their transpose part is explicit, see
//! `step::viscosity`). Unknowns are interleaved, `3 d + k` for DOF d and component k.

use super::ParticleGradient;
use super::assemble::{NormalMatrix, TripletBuilder};
use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, DofMap};
use crate::solve::SolveError;

/// Assembles `W_D ⊗ I₃ + Σ_t c_t K_t + Σ_i s_i G_N,iᵀ G_N,i ⊗ I₃` on `3 · dofs.len`
/// unknowns, with DOFs flagged in `fixed` Dirichlet in all three components.
///
/// - `tet_coef[t]` = Δt μ_t/ρ_t multiplies tet t's stress block;
/// - `codim_metric[i]` = Δt μ_i/(ρ_i W^codim_i) weighs particle i's codimensional row of the
///   diffusion operator (`diffusion.row(i)` for `i < diffusion.particle_rows`);
/// - each `(d, n, κ, c)` of `walls` adds κ n nᵀ + c (I − n nᵀ) to DOF d's diagonal block: a
///   penalty κ on the velocity along the wall's unit normal n and a drag c along the wall
///   (Navier slip; 0 for a frictionless wall). The caller adds the matching
///   κ n (n · v_wall) + c (I − n nᵀ) v_wall to the right-hand side.
#[allow(clippy::too_many_arguments)]
pub fn assemble_viscosity_system(
    c: &Complex,
    geo: &ElementGeometry,
    dofs: &DofMap,
    diffusion: &ParticleGradient,
    wd: &[f64],
    tet_coef: &[f64],
    codim_metric: &[f64],
    fixed: &[bool],
    walls: &[(u32, glam::DVec3, f64, f64)],
) -> Result<NormalMatrix, SolveError> {
    let n = dofs.len;
    let fixed3: Vec<bool> = (0..3 * n).map(|i| fixed[i / 3]).collect();
    let mut tb = TripletBuilder::new(3 * n, Some(&fixed3));
    for (d, &w) in wd.iter().enumerate() {
        for k in 0..3 {
            let i = (3 * d + k) as u32;
            tb.add(i, i, w);
        }
    }
    for (t, tet) in c.tets.iter().enumerate() {
        let coef = tet_coef[t] * geo.tet_vol[t];
        if coef == 0.0 {
            continue;
        }
        let g = &geo.tet_grad[t];
        let d: [u32; 4] = tet.map(|v| dofs.particle_dof[v as usize]);
        for a in 0..4 {
            for b in a..4 {
                let gab = g[a].dot(g[b]);
                for k in 0..3 {
                    // On the diagonal block only the upper triangle (l ≥ k) is given.
                    let l0 = if a == b { k } else { 0 };
                    for l in l0..3 {
                        let mut v = g[a][l] * g[b][k];
                        if k == l {
                            v += gab;
                        }
                        tb.add(3 * d[a] + k as u32, 3 * d[b] + l as u32, coef * v);
                    }
                }
            }
        }
    }
    for (i, &s) in codim_metric
        .iter()
        .enumerate()
        .take(diffusion.particle_rows)
    {
        if s == 0.0 {
            continue;
        }
        let (ds, cs) = diffusion.row(i);
        for (ka, (&a, &ga)) in ds.iter().zip(cs).enumerate() {
            for (&b, &gb) in ds[ka..].iter().zip(&cs[ka..]) {
                let v = s * ga.dot(gb);
                for k in 0..3 {
                    tb.add(3 * a + k, 3 * b + k, v);
                }
            }
        }
    }
    for &(d, nrm, kappa, drag) in walls {
        for k in 0..3 {
            for l in k..3 {
                let along = if k == l { drag } else { 0.0 };
                tb.add(
                    3 * d + k as u32,
                    3 * d + l as u32,
                    (kappa - drag) * nrm[k] * nrm[l] + along,
                );
            }
        }
    }
    tb.finish()
}
