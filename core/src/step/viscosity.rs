//! Viscosity: the rheology update (paper §3, Eqs. 2–3) and the implicit viscous step of
//! paper §5. The paper's Eq. 6, `(W + Δt/ρ Gᵀ Ŵ⁻¹ G) u** = W u*` with `Ŵ⁻¹ = diag(μ_n/W_n)`
//! on the zero-flux gradient G_N and DOF volumes W_D (docs/method.md §4), takes `∇·(μ∇u)`
//! implicitly and leaves `∇·(μ∇uᵀ)` explicit (Rasmussen et al. 2004). Sheets keep that
//! split (their viscous pressure is in the projection); in tets the whole symmetric stress,
//! and on filaments the whole membrane stress with its viscous pressure, are implicit
//! (`ops::viscous_stress`); the three components are solved together.

use glam::DVec3;

use super::kinematics::{shear_rates, velocity_gradients};
use super::pressure::FILAMENT_MEMBRANE_FACTOR;
use super::solver::Solver;
use super::{ContactState, Frame, Simulation, StepError};
use crate::complex::DofKind;
use crate::ops::assemble_viscosity_system;

/// Per-component warm starts of the implicit viscosity solve.
#[derive(Clone, Debug, Default)]
pub struct WarmStarts {
    /// Last solution of each component, on DOFs.
    pub velocity: [Vec<f64>; 3],
}

/// Particle velocities interpolated to DOFs, one vector per component.
pub fn dof_velocities(sim: &Simulation, frame: &Frame) -> [Vec<f64>; 3] {
    let v = &sim.complex.particles.v;
    [0, 1, 2].map(|k| {
        let comp: Vec<f64> = v.iter().map(|x| x[k]).collect();
        frame.transfer.to_dofs(&comp)
    })
}

/// Stage 3: μ_n from the shear rate of the current velocity, times e^(−cT), per particle.
pub fn update_viscosity(sim: &mut Simulation, frame: &Frame) {
    let u = dof_velocities(sim, frame);
    let grads = velocity_gradients(&frame.gn, &u, &frame.volumes.w);
    let inc = &sim.topology.incidence;
    let rates = shear_rates(&sim.complex, inc, &frame.geometry, &grads);
    let p = &sim.complex.particles;
    for i in 0..p.len() {
        let m = &sim.materials[p.material[i] as usize];
        sim.viscosity[i] = m.viscosity(rates[i], p.temperature[i]);
    }
    sim.shear_rate = rates;
    // Per-tet viscosity from the tet's own (constant) P1 velocity gradient: the element
    // stress then obeys the constitutive law exactly, which keeps a yield surface or a
    // thinning layer sharp inside one element instead of averaging vertex viscosities.
    let c = &sim.complex;
    let dofs = &sim.topology.dofs;
    sim.tet_viscosity = c
        .tets
        .iter()
        .enumerate()
        .map(|(t, tet)| {
            let mut j = glam::DMat3::ZERO;
            for (m, &v) in tet.iter().enumerate() {
                let d = dofs.particle_dof[v as usize] as usize;
                let uv = DVec3::new(u[0][d], u[1][d], u[2][d]);
                // J += u_m ⊗ ∇φ_m (J.col(l) = ∂u/∂x_l).
                let g = frame.geometry.tet_grad[t][m];
                j += glam::DMat3::from_cols(uv * g.x, uv * g.y, uv * g.z);
            }
            let rate = crate::rheology::shear_rate(j);
            tet.iter()
                .map(|&v| {
                    let v = v as usize;
                    sim.materials[p.material[v] as usize].viscosity(rate, p.temperature[v])
                })
                .sum::<f64>()
                / 4.0
        })
        .collect();
}

/// Which DOFs are Dirichlet (a stuck particle, or a codim element whose vertices are all
/// stuck) and their velocity.
pub fn fixed_dofs(sim: &Simulation) -> (Vec<bool>, Vec<DVec3>) {
    let dofs = &sim.topology.dofs;
    let mut fixed = vec![false; dofs.len];
    let mut val = vec![DVec3::ZERO; dofs.len];
    let stuck = |i: u32| match sim.contact[i as usize] {
        ContactState::Stuck { velocity, .. } => Some(velocity),
        _ => None,
    };
    for d in 0..dofs.len {
        let verts: Vec<u32> = match dofs.kind(d) {
            DofKind::TetVertex(i) => vec![i],
            DofKind::Triangle(f) => sim.complex.tris[f as usize].to_vec(),
            DofKind::Segment(s) => sim.complex.segs[s as usize].to_vec(),
        };
        let vs: Vec<DVec3> = verts.iter().filter_map(|&i| stuck(i)).collect();
        if !verts.is_empty() && vs.len() == verts.len() {
            fixed[d] = true;
            val[d] = vs.iter().copied().sum::<DVec3>() / vs.len() as f64;
        }
    }
    (fixed, val)
}

/// The stuck particles whose velocity the DOFs interpolate rather than hold: sheet and
/// filament particles held by static friction whose triangles or segments are not all held
/// (those are Dirichlet). The viscosity solve holds them through their held neighbours only;
/// the contact stage resets them every step (see the PIC update in [`apply_viscosity`]).
fn holds(sim: &Simulation, frame: &Frame, fixed: &[bool]) -> Vec<usize> {
    (0..sim.complex.particles.len())
        .filter(|&i| {
            matches!(sim.contact[i], ContactState::Stuck { .. })
                && !frame
                    .transfer
                    .particle_weights(i)
                    .iter()
                    .all(|&(d, _)| fixed[d as usize])
        })
        .collect()
}

/// The penalty factor of a sliding contact with a [`Solid::viscous_wall`] in the viscosity
/// solve, relative to the DOF's mass diagonal W_d: the normal velocity relative to the wall
/// is left at about 1/κ of what the rest of the system asks of it (the projection's contact
/// filter then removes it exactly).
///
/// [`Solid::viscous_wall`]: crate::contact::Solid::viscous_wall
pub const WALL_PENALTY: f64 = 1e6;

/// Wall terms `(DOF, normal, κ, c)` and their right-hand sides `(DOF, κ n (n · v_solid) +
/// c (I − n nᵀ) v_solid)`.
type Walls = (Vec<(u32, DVec3, f64, f64)>, Vec<(u32, DVec3)>);

/// The walls of the viscosity solve: for each tet-vertex DOF whose particle slides within
/// the contact margin of a solid flagged `viscous_wall`, `(d, n, κ, c)` with κ =
/// [`WALL_PENALTY`] W_d on the normal velocity and, on a Navier-slip wall of slip length ℓ,
/// the tangential drag c = Δt μ A_d / (ℓ ρ_d) of the wall shear stress τ = (μ/ℓ) u_t on the
/// particle's share A_d of the wetted wall (a third of each free tet face whose three
/// vertices all touch the wall), μ the particle's viscosity. Without them the solve sees the
/// wall as a free surface (traction-free in every direction) and only the projection stops
/// the normal motion: the fluid by the wall sags and the projection turns that into
/// spurious flow along it.
fn walls(sim: &Simulation, wd: &[f64], rho_dof: &[f64], dt: f64) -> Walls {
    let mut walls = Vec::new();
    let mut rhs = Vec::new();
    if !sim.solids.iter().any(|s| s.viscous_wall) {
        return (walls, rhs);
    }
    let dofs = &sim.topology.dofs;
    let margin = sim.settings.contact.margin;
    let x = &sim.complex.particles.x;
    // Per slip solid, each particle's share of the wetted wall (one distance query per
    // particle, not per tet corner).
    let wetted: Vec<Option<Vec<f64>>> = sim
        .solids
        .iter()
        .map(|solid| {
            solid.slip_length.filter(|_| solid.viscous_wall).map(|_| {
                let touching: Vec<bool> = (0..x.len())
                    .map(|i| {
                        matches!(sim.contact[i], ContactState::Sliding { .. })
                            && solid.signed_distance(x[i], sim.time).0 < margin
                    })
                    .collect();
                wetted_area(sim, &touching)
            })
        })
        .collect();
    for d in 0..dofs.tet_len() {
        let DofKind::TetVertex(i) = dofs.kind(d) else {
            continue;
        };
        if !matches!(sim.contact[i as usize], ContactState::Sliding { .. }) {
            continue;
        }
        let xi = x[i as usize];
        let kappa = WALL_PENALTY * wd[d];
        for (solid, area) in sim.solids.iter().zip(&wetted) {
            if !solid.viscous_wall {
                continue;
            }
            let (phi, n) = solid.signed_distance(xi, sim.time);
            if phi < margin {
                let vs = solid.point_velocity(xi, sim.time);
                let drag = match (solid.slip_length, area) {
                    (Some(l), Some(a)) if rho_dof[d] > 0.0 => {
                        dt * sim.viscosity[i as usize] * a[i as usize] / (l * rho_dof[d])
                    }
                    _ => 0.0,
                };
                walls.push((d as u32, n, kappa, drag));
                let vt = vs - n * n.dot(vs);
                rhs.push((d as u32, kappa * n * n.dot(vs) + drag * vt));
            }
        }
    }
    (walls, rhs)
}

/// Per particle, its share of the wetted wall: a third of the area of each free tet face
/// (a face of one tet only) whose three vertices are all `touching`.
fn wetted_area(sim: &Simulation, touching_flags: &[bool]) -> Vec<f64> {
    let touching = |v: u32| touching_flags[v as usize];
    let c = &sim.complex;
    let mut faces: std::collections::HashMap<[u32; 3], u32> = std::collections::HashMap::new();
    for tet in &c.tets {
        if tet.iter().filter(|&&v| touching(v)).count() < 3 {
            continue;
        }
        for skip in 0..4 {
            let mut f = [0u32; 3];
            let mut k = 0;
            for (j, &v) in tet.iter().enumerate() {
                if j != skip {
                    f[k] = v;
                    k += 1;
                }
            }
            if f.iter().all(|&v| touching(v)) {
                f.sort_unstable();
                *faces.entry(f).or_insert(0) += 1;
            }
        }
    }
    let mut area = vec![0.0; c.particles.len()];
    let x = &c.particles.x;
    let mut free: Vec<[u32; 3]> = faces
        .into_iter()
        .filter(|&(_, n)| n == 1)
        .map(|(f, _)| f)
        .collect();
    // Summed in a fixed order (HashMap iteration is not), so the bits do not depend on it.
    free.sort_unstable();
    for f in free {
        let a = x[f[0] as usize];
        let [ab, ac] = [f[1], f[2]].map(|v| c.domain.delta(a, x[v as usize]));
        let third = ab.cross(ac).length() / 6.0;
        for v in f {
            area[v as usize] += third;
        }
    }
    area
}

/// Per DOF, the implicit drag coefficient c_d = κΔt δ (averaged from the particles like any
/// transfer) and its target velocity (the c-weighted mean of the particles' targets); `None`
/// when no fiber drags this step.
fn fiber_drag(sim: &Simulation, frame: &Frame) -> Option<(Vec<f64>, Vec<DVec3>)> {
    let drag = &sim.immersed.as_ref()?.drag;
    if drag.len() != sim.complex.particles.len() || drag.iter().all(|d| d.0 == 0.0) {
        return None;
    }
    let weight: Vec<f64> = drag.iter().map(|d| d.0).collect();
    let c = frame.transfer.to_dofs(&weight);
    let target = [0, 1, 2].map(|k| {
        let wt: Vec<f64> = drag.iter().map(|d| d.0 * d.1[k]).collect();
        frame.transfer.to_dofs(&wt)
    });
    let t = (0..c.len())
        .map(|d| {
            if c[d] > 0.0 {
                DVec3::new(target[0][d], target[1][d], target[2][d]) / c[d]
            } else {
                DVec3::ZERO
            }
        })
        .collect();
    Some((c, t))
}

/// Stage 6: the viscous step: the explicit transpose part on sheets, then the implicit solve
/// (Eq. 6; the whole stress in tets and on filaments).
pub fn apply_viscosity(sim: &mut Simulation, frame: &Frame, dt: f64) -> Result<(), StepError> {
    let n_dofs = sim.topology.dofs.len;
    if n_dofs == 0 {
        return Ok(());
    }
    let u_old = dof_velocities(sim, frame);
    let wd = &frame.volumes.dof;
    let p = &sim.complex.particles;
    let rho_dof = frame.transfer.to_dofs(&p.density);

    // Explicit part on sheets only: σ_i = μ_i J_iᵀ, f_{k,m} = −Σ_i g^N_{i,m} · σ_i[k,:]
    // (docs/method.md §4). In tets the whole symmetric stress is implicit (explicit, the
    // transpose part is unstable for Δt ≫ ρh²/μ: a slumping glob tangled in a few dozen
    // steps at the demo's Δt), and on filaments the whole membrane stress is (the explicit
    // half of the Trouton stress let a held thread of stiff paint flow backwards).
    let w = &frame.volumes.w;
    let inc = &sim.topology.incidence;
    let mut u_star = u_old.clone();
    let sheets = !sim.complex.tris.is_empty();
    let grads = if sheets {
        velocity_gradients(&frame.gn, &u_old, w)
    } else {
        Vec::new()
    };
    for i in (0..p.len()).filter(|&i| sheets && inc.codimension(i) == 1) {
        let mu = sim.viscosity[i];
        if mu == 0.0 {
            continue;
        }
        let (ds, cs) = frame.gn.row(i);
        for k in 0..3 {
            let sigma_row = mu * DVec3::new(grads[i][0][k], grads[i][1][k], grads[i][2][k]);
            for (&d, &c) in ds.iter().zip(cs) {
                let d = d as usize;
                if wd[d] > 0.0 {
                    u_star[k][d] -= dt * c.dot(sigma_row) / (rho_dof[d] * wd[d]);
                }
            }
        }
    }
    let u_star = &u_star;

    // Implicit part, one coupled solve on 3 × DOFs (`ops::viscous_stress`): the symmetric
    // stress in tets, Eq. 6's component-wise operator on sheets, the whole membrane stress
    // (with its viscous pressure) on filaments.
    let membrane: Vec<f64> = (0..p.len())
        .map(|i| match inc.codimension(i) {
            2 => FILAMENT_MEMBRANE_FACTOR,
            _ => 0.0,
        })
        .collect();
    let metric = frame.diffusion_metric(&sim.complex, &sim.viscosity, Some(&sim.tet_viscosity));
    let np = sim.complex.particles.len();
    let codim_metric: Vec<f64> = metric[..np].iter().map(|m| dt * m).collect();
    // Tet rows of the metric are μ_t/(ρ_t V_t); the stress blocks take Δt μ_t/ρ_t.
    let tet_coef: Vec<f64> = metric[np..]
        .iter()
        .zip(&frame.geometry.tet_vol)
        .map(|(m, v)| dt * m * v)
        .collect();
    let (fixed, fixed_val) = fixed_dofs(sim);
    // Implicit fiber drag (paper §7 forces taken implicitly, `immersed::ib_forces`): the
    // mass diagonal W_d grows to W_d(1 + c_d) and the right side gains W_d c_d w_d.
    let drag = fiber_drag(sim, frame);
    let wd_drag: Vec<f64> = match &drag {
        Some((c, _)) => wd.iter().zip(c).map(|(w, c)| w * (1.0 + c)).collect(),
        None => wd.to_vec(),
    };
    let (walls, wall_rhs) = walls(sim, &wd_drag, &rho_dof, dt);
    let holds = holds(sim, frame, &fixed);
    let nm = assemble_viscosity_system(
        &sim.complex,
        &frame.geometry,
        &sim.topology.dofs,
        &frame.diffusion,
        &wd_drag,
        &tet_coef,
        &codim_metric,
        &membrane,
        &fixed,
        &walls,
    )
    .map_err(|cause| sim.assembly_error("viscosity", cause))?;
    let mut rhs: Vec<f64> = (0..3 * n_dofs)
        .map(|r| {
            let (d, k) = (r / 3, r % 3);
            let pull = drag.as_ref().map_or(0.0, |(c, t)| c[d] * t[d][k]);
            wd[d] * (u_star[k][d] + pull)
        })
        .collect();
    for (d, f) in wall_rhs {
        for k in 0..3 {
            rhs[3 * d as usize + k] += f[k];
        }
    }
    let xf: Vec<f64> = (0..3 * n_dofs).map(|r| fixed_val[r / 3][r % 3]).collect();
    nm.eliminate_rhs(&mut rhs, &xf);
    let mut x: Vec<f64> = (0..3 * n_dofs)
        .map(|r| {
            let (d, k) = (r / 3, r % 3);
            if sim.caches.warm.velocity[k].len() == n_dofs {
                sim.caches.warm.velocity[k][d]
            } else {
                u_star[k][d]
            }
        })
        .collect();
    let mut solver = Solver::new(sim, &nm.matrix, "viscosity", 0.0)?;
    let report = solver.solve(&rhs, &mut x)?;
    let cost = solver.preconditioner_cost();
    solver.finish(sim);
    sim.solve_stats.record("viscosity", &report, cost);
    let u_new: [Vec<f64>; 3] = [0, 1, 2].map(|k| (0..n_dofs).map(|d| x[3 * d + k]).collect());

    let flip = sim.settings.flip;
    let pm = &mut sim.complex.particles;
    for k in 0..3 {
        let mut comp: Vec<f64> = pm.v.iter().map(|x| x[k]).collect();
        frame
            .transfer
            .to_particles(&mut comp, &u_old[k], &u_new[k], flip);
        for (v, c) in pm.v.iter_mut().zip(comp) {
            v[k] = c;
        }
    }
    // Next to a held particle the DOFs' velocity replaces the particles' (PIC): the hold
    // resets a held particle's velocity every step, a change the DOFs cannot represent,
    // and FLIP would carry it into its neighbours as a velocity the solves never see (a
    // thread of stiff paint held at one end crept at 30 times its flow rate there).
    for &i in &holds {
        for &(d, _) in frame.transfer.particle_weights(i) {
            for &j in frame.transfer.dof_particles(d as usize) {
                let j = j as usize;
                pm.v[j] = frame
                    .transfer
                    .particle_weights(j)
                    .iter()
                    .map(|&(e, w)| {
                        let e = e as usize;
                        w * DVec3::new(u_new[0][e], u_new[1][e], u_new[2][e])
                    })
                    .sum();
            }
        }
    }
    for (i, c) in sim.contact.iter().enumerate() {
        if let ContactState::Stuck { velocity, .. } = c {
            pm.v[i] = *velocity;
        }
    }
    sim.caches.warm.velocity = u_new;
    Ok(())
}
