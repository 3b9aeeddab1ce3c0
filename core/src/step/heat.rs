//! Heat (paper §3): `ρ DT/Dt = ∇·(κ∇T)` by backward Euler on the codimensional solver,
//! `(W_D + Δt Gᵀ diag(κ_n/(ρ_n W_n)) G) T^{n+1} = W_D T^n` with the zero-flux gradient G_N:
//! free surfaces are insulated. There is no heat capacity in the paper's equation, so the
//! diffusivity is κ/ρ (docs/method.md §5).

use super::solver::Solver;
use super::{Frame, Simulation, StepError};
use crate::ops::{ParticleMetric, assemble_normal_matrix};

/// Stage 4: one backward-Euler heat step; temperatures return to particles by PIC/FLIP.
pub fn solve_heat(sim: &mut Simulation, frame: &Frame, dt: f64) -> Result<(), StepError> {
    let n = sim.topology.dofs.len;
    if n == 0 {
        return Ok(());
    }
    let p = &sim.complex.particles;
    let wd = &frame.volumes.dof;
    let kappa: Vec<f64> = p
        .material
        .iter()
        .map(|&m| sim.materials[m as usize].conductivity)
        .collect();
    let metric = frame.diffusion_metric(&sim.complex, &kappa, None);
    let t_old = frame.transfer.to_dofs(&p.temperature);
    let nm = assemble_normal_matrix(
        &frame.diffusion,
        ParticleMetric::Scalar(&metric),
        dt,
        wd,
        None,
    )
    .map_err(|cause| sim.assembly_error("heat", cause))?;
    let rhs: Vec<f64> = (0..n).map(|d| wd[d] * t_old[d]).collect();
    let mut t_new = t_old.clone();
    let mut solver = Solver::new(sim, &nm.matrix, "heat", 0.0)?;
    let report = solver.solve(&rhs, &mut t_new)?;
    let cost = solver.preconditioner_cost();
    solver.finish(sim);
    sim.solve_stats.record("heat", &report, cost);
    let flip = sim.settings.flip;
    frame
        .transfer
        .to_particles(&mut sim.complex.particles.temperature, &t_old, &t_new, flip);
    Ok(())
}
