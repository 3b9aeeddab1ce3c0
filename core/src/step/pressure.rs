//! Pressure projection (paper §4: `∇·(Δt/ρ ∇p) = ∇·u`, `u ← u − Δt/ρ ∇p`; docs/method.md §2).
//!
//! With `q = Δt p/ρ` and the weak gradient G of Eq. 4:
//! `(C + Gᵀ W⁻¹ G) q = Gᵀ v*`, `v ← v* − W⁻¹ G q`.
//!
//! **How codimensional DOFs enter (docs/method.md §2).** Tet-vertex DOFs are
//! incompressible (C = 0). A free triangle or segment is a slab or tube of 3-D incompressible
//! fluid whose thickness λ is free to change, so its in-plane (axial) divergence is *not*
//! forbidden: thinning takes it up. What the stress-free faces do imply is an extra membrane
//! stress, a "viscous pressure" `−c μ ∇·u` with c = 2 on sheets (N = 2μh(D + tr D I)) and
//! c = 1 on filaments (Trouton: 3μ ε̇ = 2μ ε̇ from Eq. 5 + μ ε̇). On sheets it is here:
//! treated implicitly, that stress is `(W + G M Gᵀ) v = W v*` with `M = Δt c μ/(ρ W_D)` per
//! triangle DOF, whose Schur complement is this projection with `C = ρ W_D/(Δt c μ)` there.
//! As μ → ∞ a sheet becomes area-preserving (the literal reading); an inviscid sheet feels
//! no pressure. On filaments it is part of the viscosity solve (`ops::viscous_stress`), and
//! segment DOFs carry no pressure (q = 0): two stiff implicit solves in sequence carry a
//! splitting error Δt L₂L₁ in the steady flow that dominates for stiff paint.
//!
//! Contact (docs/method.md §2): a sliding particle keeps the solid's normal velocity
//! (`W⁻¹ → W⁻¹(I − n nᵀ)`), a stuck one is not moved by pressure (`W⁻¹ → 0`).

use glam::{DMat3, DVec3};

use super::solver::Solver;
use super::{ContactState, Frame, Simulation, StepError};
use crate::complex::DofKind;
use crate::ops::gradient::GradientKind;
use crate::ops::{ParticleGradient, ParticleMetric, assemble_normal_matrix};

/// The membrane coefficient c of the viscous pressure: 2 on sheets (applied here), 1 on
/// filaments (applied by the viscosity solve); see the module documentation.
pub const SHEET_MEMBRANE_FACTOR: f64 = 2.0;
/// See [`SHEET_MEMBRANE_FACTOR`].
pub const FILAMENT_MEMBRANE_FACTOR: f64 = 1.0;
/// Relative diagonal added on tet-vertex DOFs of the projection (see [`project_with_target`]).
pub const PRESSURE_REGULARIZATION: f64 = 1e-9;

/// Largest fraction of a particle's volume the volume correction removes in a step of
/// `max_dt`; a shorter step removes proportionally less, so the correction's speed is
/// bounded by `MAX_VOLUME_CORRECTION · h / max_dt` whatever Δt is. (A cap per step instead
/// let the speed grow as 1/Δt: the CFL step shrank with it, each step carried out only
/// Δt_{k+1}/Δt_k of its correction, and the pour scene's particles went 0.5 → 7000 m/s in
/// five steps.)
pub const MAX_VOLUME_CORRECTION: f64 = 0.05;

/// Stage 7: the projection. `target_divergence` (m³/s per DOF) is added to the right-hand
/// side (fiber furrows, paper §7); `None` for zero.
pub fn project(sim: &mut Simulation, frame: &Frame, dt: f64) -> Result<(), StepError> {
    project_with_target(sim, frame, dt, None)
}

/// The projection with an optional target divergence `r`: afterwards `D v = r` on tet DOFs.
pub fn project_with_target(
    sim: &mut Simulation,
    frame: &Frame,
    dt: f64,
    target_divergence: Option<&[f64]>,
) -> Result<(), StepError> {
    let dofs = &sim.topology.dofs;
    let n = dofs.len;
    let n_tet = dofs.tet_len();
    if n == 0 {
        return Ok(());
    }
    let g = ParticleGradient::new(
        GradientKind::Pressure,
        &sim.complex,
        &sim.topology.incidence,
        &frame.geometry,
        dofs,
    );
    let w = &frame.volumes.w;
    let np = sim.complex.particles.len();
    let dofs_particles = dofs.dof_particle.clone();

    // Contact filter on v* and in the metric.
    let mut metric = vec![DMat3::ZERO; np];
    for i in 0..np {
        if w[i] <= 0.0 {
            continue;
        }
        let inv = 1.0 / w[i];
        metric[i] = match sim.contact[i] {
            ContactState::Free => DMat3::from_diagonal(DVec3::splat(inv)),
            ContactState::Stuck { .. } => DMat3::ZERO,
            sliding => {
                let (v, free) = sliding.filter(sim.complex.particles.v[i]);
                sim.complex.particles.v[i] = v;
                free * inv
            }
        };
    }

    // Compressibility diagonal C on triangle DOFs (the sheets' viscous pressure); segment
    // DOFs carry no pressure (q = 0), their viscous pressure is in the viscosity solve, and
    // DOFs with no viscosity (or no coupling) are pinned to q = 0.
    let mu_dof = frame.transfer.to_dofs(&sim.viscosity);
    let rho_dof = frame.transfer.to_dofs(&sim.complex.particles.density);
    let mut diag = vec![0.0; n];
    let mut fixed = vec![false; n];
    for d in 0..n {
        match dofs.kind(d) {
            DofKind::TetVertex(_) => {}
            DofKind::Triangle(_) if mu_dof[d] > 0.0 && frame.volumes.dof[d] > 0.0 => {
                diag[d] =
                    rho_dof[d] * frame.volumes.dof[d] / (dt * SHEET_MEMBRANE_FACTOR * mu_dof[d]);
            }
            DofKind::Triangle(_) | DofKind::Segment(_) => fixed[d] = true,
        }
    }
    // The diagonal of Gᵀ M G, known before assembly. Equal-order (P1–P1) tets leave near-null
    // pressure modes that do not move the velocity (G q ≈ 0, docs/method.md §2); a relative 1e-9 of
    // it on tet DOFs makes the matrix definite so the direct path factors it, at no visible
    // cost to the velocity. A DOF whose particles are all stuck has an empty row: it is
    // pinned to q = 0 like the inviscid codim DOFs.
    let mut gmg = vec![0.0; n];
    for i in 0..np {
        let (ds, cs) = g.row(i);
        for (&d, &c) in ds.iter().zip(cs) {
            gmg[d as usize] += c.dot(metric[i] * c);
        }
    }
    for d in 0..n {
        if d < n_tet {
            diag[d] += PRESSURE_REGULARIZATION * gmg[d];
        }
        if !(diag[d] + gmg[d] > 0.0) {
            fixed[d] = true;
        }
    }
    let nm = assemble_normal_matrix(
        &g,
        ParticleMetric::Tensor(&metric),
        1.0,
        &diag,
        Some(&fixed),
    )
    .map_err(|cause| sim.assembly_error("pressure", cause))?;

    let mut rhs = g.apply_transpose(&sim.complex.particles.v);
    // Rounding level of the right-hand side, |Gᵀ||v*| per DOF, for the solver's absolute
    // floor: a right-hand side that is pure rounding noise is not chased into the noise.
    let mut rhs_abs = vec![0.0; n];
    for (i, vi) in sim.complex.particles.v.iter().enumerate() {
        let (ds, cs) = g.row(i);
        for (&d, &c) in ds.iter().zip(cs) {
            rhs_abs[d as usize] += c.length() * vi.length();
        }
    }
    // Volume correction: each tet-vertex DOF's control volume W_n is driven back to its rest
    // volume m/ρ over one step (a target divergence β (m/ρ − W_n)/Δt), so per-particle volume
    // does not drift; the free surface makes this well posed.
    // The correction is capped at MAX_VOLUME_CORRECTION of the particle's volume per
    // max_dt of time, so a large local error (a remeshing operation's density jump) is
    // removed over several steps instead of by one violent impulse, at a speed that does
    // not grow as Δt shrinks.
    let beta = sim.settings.volume_correction;
    if beta > 0.0 {
        let p = &sim.complex.particles;
        for (d, &i) in dofs_particles.iter().enumerate() {
            let i = i as usize;
            let rest = p.mass[i] / p.density[i];
            let w = frame.volumes.w[i];
            if frame.volumes.tri_share[i] == 0.0 && frame.volumes.seg_share[i] == 0.0 {
                let cap = MAX_VOLUME_CORRECTION * w * (dt / sim.settings.max_dt).min(1.0);
                rhs[d] += (beta * (rest - w)).clamp(-cap, cap) / dt;
            }
            rhs_abs[d] += beta * (rest + w) / dt;
        }
    }
    if let Some(r) = target_divergence {
        for (b, r) in rhs.iter_mut().zip(r) {
            *b += r;
        }
    }
    nm.eliminate_rhs(&mut rhs, &vec![0.0; n]);
    let mut q = if sim.caches.warm_pressure.len() == n {
        sim.caches.warm_pressure.clone()
    } else {
        vec![0.0; n]
    };
    let floor = 1e-13 * rhs_abs.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut solver = Solver::new(sim, &nm.matrix, "pressure", floor)?;
    let report = solver.solve(&rhs, &mut q)?;
    let cost = solver.preconditioner_cost();
    solver.finish(sim);
    sim.solve_stats.record("pressure", &report, cost);

    let gq = g.apply(&q);
    for (i, v) in sim.complex.particles.v.iter_mut().enumerate() {
        *v -= metric[i] * gq[i];
    }
    sim.caches.warm_pressure = q;
    Ok(())
}
