//! The implicit viscosity system with the full symmetric stress in tets.
//!
//! Paper Eq. 5–6 treat `∇·(μ∇u)` implicitly and `∇·(μ∇uᵀ)` explicitly (Rasmussen et al.
//! 2004). Explicit, the transpose part is unstable for Δt ≫ ρh²/μ, and dropping it damps
//! rigid rotation at free surfaces. In tets we therefore make the whole symmetric stress
//! implicit: the P1 form `∫ μ (∇u + ∇uᵀ) : ∇w`, whose per-tet block is
//! `K_(a,k),(b,l) = μ_t V_t [δ_kl ∇φ_a·∇φ_b + (∇φ_a)_l (∇φ_b)_k]`. Its null space is the
//! rigid motions, so translations and rotations feel nothing.
//!
//! On filaments the whole membrane stress is implicit too, in the same solve: per filament
//! particle with velocity gradient J (its columns along the tangent), the form
//! `μ (J : J + J : Jᵀ + c (tr J)²)` with c = 1, whose last term is the "viscous pressure" of
//! the stress-free surface: stretching costs Trouton's 3μ, μ from each term. Split into two
//! sequential implicit solves (the first term here, the last in the pressure projection,
//! the middle one explicit) the steady flow carries an error Δt L₂L₁ that dominates once
//! Δt μ/(ρh²) ≫ 1, as it is for paint: a thread of 1000 Pa·s held on a box and pulled along
//! flowed backwards at Δt = 1 ms (`friction-hold`). Sheets keep the paper's split (Eq. 6
//! here, the transpose part explicit in `step::viscosity`, the viscous pressure in the
//! projection): the same all-implicit form on sheets blew the embedded demo up at
//! t = 0.3 s, for a reason not found yet.
//! Unknowns are interleaved, `3 d + k` for DOF d and component k.

use super::ParticleGradient;
use super::assemble::{NormalMatrix, TripletBuilder};
use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, DofMap};
use crate::solve::SolveError;

/// Assembles `W_D ⊗ I₃ + Σ_t c_t K_t + Σ_i s_i M_i` on `3 · dofs.len`
/// unknowns, with DOFs flagged in `fixed` Dirichlet in all three components.
///
/// - `tet_coef[t]` = Δt μ_t/ρ_t multiplies tet t's stress block;
/// - `codim_metric[i]` = Δt μ_i/(ρ_i W^codim_i) weighs particle i's codimensional row of the
///   diffusion operator (`diffusion.row(i)` for `i < diffusion.particle_rows`): the form
///   `δ_kl g_a·g_b`, and with c_i = `codim_membrane[i]` > 0 the membrane form
///   `δ_kl g_a·g_b + (g_a)_l (g_b)_k + c_i (g_a)_k (g_b)_l`;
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
    codim_membrane: &[f64],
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
        let c = codim_membrane[i];
        let (ds, cs) = diffusion.row(i);
        for (ka, (&a, &ga)) in ds.iter().zip(cs).enumerate() {
            for (&b, &gb) in ds[ka..].iter().zip(&cs[ka..]) {
                let gab = ga.dot(gb);
                for k in 0..3 {
                    let l0 = if a == b { k } else { 0 };
                    for l in l0..3 {
                        // Eq. 6's component-wise term; with c > 0 (filaments) also the
                        // transpose part and the viscous pressure.
                        let mut v = if c > 0.0 {
                            ga[l] * gb[k] + c * ga[k] * gb[l]
                        } else {
                            0.0
                        };
                        if k == l {
                            v += gab;
                        }
                        tb.add(3 * a + k as u32, 3 * b + l as u32, s * v);
                    }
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
