//! Transfers, assembly and Dirichlet elimination, the viscosity and heat steps, the
//! thickness update.

// Index loops read more plainly than iterator chains in the dense reference computations.
#![allow(clippy::needless_range_loop)]

#[allow(unused_imports)]
use super::*;

/// The mixed complex measured by a Simulation (so the thickness update makes m = ρ W).
pub(super) fn measured_simulation(seed: u64) -> (Simulation, crate::step::Frame) {
    let c = mixed_complex(seed);
    let mut sim = common::simulation(c, newtonian(1.0, RHO, 0.0), vec![], common::settings(DT));
    let frame = sim.measure().unwrap();
    (sim, frame)
}

#[test]
pub(super) fn transfer_weights_sum_to_one_and_constants_round_trip() {
    let (sim, frame) = measured_simulation(14);
    let tr: &Transfer = &frame.transfer;
    let inc = &sim.topology().incidence;
    let np = sim.complex.particles.len();
    for i in 0..np {
        let s: f64 = tr.particle_weights(i).iter().map(|e| e.1).sum();
        if inc.is_point(i) {
            assert!(!tr.has_dofs(i), "droplet {i} has DOF weights");
        } else {
            assert!((s - 1.0).abs() <= 1e-14, "particle {i}: weights sum to {s}");
        }
    }
    let k = 2.75;
    let q = vec![k; np];
    let qd = tr.to_dofs(&q);
    for (d, v) in qd.iter().enumerate() {
        assert!((v - k).abs() <= 1e-14 * k, "DOF {d}: constant {k} → {v}");
    }
    for flip in [0.0, 0.95, 1.0] {
        let mut back = vec![k; np];
        tr.to_particles(&mut back, &qd, &qd, flip);
        let mut pic = vec![-1.0; np];
        tr.to_particles(&mut pic, &qd, &qd, 0.0);
        for i in 0..np {
            assert!(
                (back[i] - k).abs() <= 1e-14 * k,
                "flip {flip}: {} ",
                back[i]
            );
            if tr.has_dofs(i) {
                assert!((pic[i] - k).abs() <= 1e-14 * k, "PIC: {}", pic[i]);
            }
        }
    }
}

#[test]
pub(super) fn transfer_increment_conserves_momentum() {
    let (sim, frame) = measured_simulation(15);
    let tr = &frame.transfer;
    let p = &sim.complex.particles;
    let mut rng = Lcg::new(16);
    let delta: Vec<f64> = (0..tr.n_dofs).map(|_| rng.sym()).collect();
    let mut dv = vec![0.0; p.len()];
    tr.add_increment(&mut dv, &delta);
    let lhs: f64 = p.mass.iter().zip(&dv).map(|(m, d)| m * d).sum();
    let rho_dof = tr.to_dofs(&p.density);
    let rhs: f64 = (0..tr.n_dofs)
        .map(|d| rho_dof[d] * frame.volumes.dof[d] * delta[d])
        .sum();
    let mag: f64 = (0..tr.n_dofs)
        .map(|d| (rho_dof[d] * frame.volumes.dof[d] * delta[d]).abs())
        .sum();
    assert!(
        (lhs - rhs).abs() <= 1e-12 * mag,
        "Σ m Δv = {lhs:e}, Σ ρ W_D Δu = {rhs:e} (difference {:e}, scale {mag:e})",
        lhs - rhs
    );
}

// ---------------------------------------------------------------------------------------
// Assembly.
// ---------------------------------------------------------------------------------------

/// Dense `diag(d) + s Gᵀ M G` straight from the rows, for comparison.
pub(super) fn dense_normal(
    g: &ParticleGradient,
    m: &dyn Fn(usize, DVec3) -> DVec3,
    s: f64,
    d: &[f64],
) -> Vec<Vec<f64>> {
    let n = g.n_dofs;
    let mut a = vec![vec![0.0; n]; n];
    for (k, &v) in d.iter().enumerate() {
        a[k][k] += v;
    }
    for i in 0..g.rows() {
        let (ds, cs) = g.row(i);
        for (&p, &gp) in ds.iter().zip(cs) {
            for (&q, &gq) in ds.iter().zip(cs) {
                a[p as usize][q as usize] += s * m(i, gp).dot(gq);
            }
        }
    }
    a
}

#[test]
pub(super) fn assembled_matrices_are_exactly_symmetric_and_correct() {
    let c = mixed_complex(17);
    let m = measured(&c);
    let mut rng = Lcg::new(18);
    // Pressure: tensor metric (random SPD blocks); Diffusion: scalar metric plus W_D.
    let tensors: Vec<DMat3> = (0..c.particles.len())
        .map(|i| {
            let u = rng.vec3();
            let w = m.cv.w[i].max(1e-30);
            DMat3::from_diagonal(DVec3::splat(1.0 / w))
                + DMat3::from_cols(u * u.x, u * u.y, u * u.z) * (0.5 / w)
        })
        .collect();
    let gp = gradient(GradientKind::Pressure, &c, &m);
    let gd = gradient(GradientKind::Diffusion, &c, &m);
    let scalars: Vec<f64> = (0..gd.rows()).map(|_| 0.5 + rng.unit()).collect();
    let zero = vec![0.0; m.dofs.len];
    let cases = [
        (
            assemble_normal_matrix(&gp, ParticleMetric::Tensor(&tensors), 1.0, &zero, None)
                .unwrap(),
            dense_normal(&gp, &|i, g| tensors[i] * g, 1.0, &zero),
        ),
        (
            assemble_normal_matrix(&gd, ParticleMetric::Scalar(&scalars), 0.3, &m.cv.dof, None)
                .unwrap(),
            dense_normal(&gd, &|i, g| scalars[i] * g, 0.3, &m.cv.dof),
        ),
    ];
    for (k, (nm, dense)) in cases.iter().enumerate() {
        let a = &nm.matrix;
        let n = a.n();
        assert_eq!(n, m.dofs.len);
        let amax = dense.iter().flatten().fold(0.0f64, |x, y| x.max(y.abs()));
        for i in 0..n {
            let (cols, _) = a.row(i);
            for &j in cols {
                let j = j as usize;
                assert!(
                    a.find(j, i).is_some(),
                    "case {k}: ({i},{j}) stored, ({j},{i}) not"
                );
                assert_eq!(
                    a.get(i, j).to_bits(),
                    a.get(j, i).to_bits(),
                    "case {k}: A[{i}][{j}] = {:e} ≠ A[{j}][{i}] = {:e}",
                    a.get(i, j),
                    a.get(j, i)
                );
            }
            for j in 0..n {
                let e = (a.get(i, j) - dense[i][j]).abs();
                assert!(
                    e <= 1e-12 * amax,
                    "case {k}: A[{i}][{j}] = {:e}, dense reference {:e}",
                    a.get(i, j),
                    dense[i][j]
                );
            }
        }
    }
}

/// Gaussian elimination with partial pivoting on a dense copy.
pub(super) fn dense_solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            if f != 0.0 {
                for j in k..n {
                    a[i][j] -= f * a[k][j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x
}

#[test]
pub(super) fn dirichlet_elimination_matches_full_system_with_fixed_rows_replaced() {
    let c = mixed_complex(19);
    let m = measured(&c);
    let g = gradient(GradientKind::Diffusion, &c, &m);
    let mut rng = Lcg::new(20);
    let metric: Vec<f64> = (0..g.rows()).map(|_| 1.0 + rng.unit()).collect();
    let n = m.dofs.len;
    let fixed: Vec<bool> = (0..n).map(|d| d % 5 == 2).collect();
    let nfix = fixed.iter().filter(|&&f| f).count();
    assert!(nfix > 3 && nfix < n);
    let b: Vec<f64> = (0..n).map(|d| m.cv.dof[d] * rng.sym()).collect();
    // Dirichlet values at fixed DOFs only; the free entries are NaN, which must never be read.
    let xf: Vec<f64> = (0..n)
        .map(|d| if fixed[d] { rng.sym() } else { f64::NAN })
        .collect();
    let s = 0.05;
    let nm = assemble_normal_matrix(
        &g,
        ParticleMetric::Scalar(&metric),
        s,
        &m.cv.dof,
        Some(&fixed),
    )
    .unwrap();
    let mut rhs = b.clone();
    nm.eliminate_rhs(&mut rhs, &xf);
    let mut direct = DirectSolver::new();
    direct.factor(&nm.matrix).expect("eliminated matrix is SPD");
    let mut x = vec![0.0; n];
    direct.solve(&rhs, &mut x).unwrap();
    // Reference: the full matrix with the fixed rows replaced by identity rows.
    let full =
        assemble_normal_matrix(&g, ParticleMetric::Scalar(&metric), s, &m.cv.dof, None).unwrap();
    let mut dense: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| full.matrix.get(i, j)).collect())
        .collect();
    let mut bref = b.clone();
    for d in 0..n {
        if fixed[d] {
            dense[d] = (0..n).map(|j| if j == d { 1.0 } else { 0.0 }).collect();
            bref[d] = xf[d];
        }
    }
    let xref = dense_solve(dense, bref);
    let xmax = xref.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let worst = x
        .iter()
        .zip(&xref)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-10 * xmax,
        "eliminated solution differs from the full system's by {worst:e} (max |x| {xmax:e})"
    );
    for d in 0..n {
        if fixed[d] {
            assert_eq!(x[d], xf[d], "fixed DOF {d} moved");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Viscosity: a rigid translation is unchanged.
// ---------------------------------------------------------------------------------------

#[test]
pub(super) fn viscosity_step_leaves_rigid_translation_unchanged() {
    use crate::step::viscosity;
    let mut c = mixed_complex(25);
    let u = DVec3::new(-0.4, 0.9, 0.2);
    c.particles.v.iter_mut().for_each(|v| *v = u);
    let mut sim = common::simulation(c, newtonian(50.0, RHO, 0.0), vec![], common::settings(DT));
    assert!(sim.plan.viscosity);
    let frame = sim.measure().unwrap();
    viscosity::update_viscosity(&mut sim, &frame);
    viscosity::apply_viscosity(&mut sim, &frame, DT).unwrap();
    let worst = sim
        .complex
        .particles
        .v
        .iter()
        .map(|v| (*v - u).length())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-12 * u.length(),
        "a rigid translation changed by {worst:e} in the viscosity step (tolerance 1e-12)"
    );
}

// ---------------------------------------------------------------------------------------
// Heat.
// ---------------------------------------------------------------------------------------

pub(super) fn heat_simulation(c: Complex, kappa: f64, path: SolverPath) -> Simulation {
    let mut s = common::settings(0.01);
    s.solver_path = path;
    common::simulation(c, newtonian(0.0, RHO, kappa), vec![], s)
}

#[test]
pub(super) fn heat_step_keeps_constant_temperature() {
    let mut c = mixed_complex(21);
    c.particles.temperature.iter_mut().for_each(|t| *t = 3.25);
    let mut sim = heat_simulation(c, 1e4, SolverPath::Iterative);
    assert!(sim.plan.heat);
    let frame = sim.measure().unwrap();
    heat::solve_heat(&mut sim, &frame, 0.01).unwrap();
    let worst = sim
        .complex
        .particles
        .temperature
        .iter()
        .map(|t| (t - 3.25).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-12 * 3.25,
        "constant T moved by {worst:e} (tolerance 1e-12 relative)"
    );
}

#[test]
pub(super) fn heat_step_conserves_energy_with_insulated_boundaries() {
    let mut c = common::complex(Domain::OPEN);
    build::add_tet_ball(&mut c, DVec3::new(0.1, 0.0, -0.2), 1.0, 6, attr(1.0 / 3.0));
    let t0: Vec<f64> = c
        .particles
        .x
        .iter()
        .map(|x| 1.0 + x.x + 0.5 * x.y * x.y - 0.3 * x.z * x.x)
        .collect();
    c.particles.temperature = t0.clone();
    // Diffusivity κ/ρ = 10 m²/s over Δt = 0.01 s: a diffusion length of 0.3, about one cell.
    let mut sim = heat_simulation(c, 1e4, SolverPath::Direct);
    let frame = sim.measure().unwrap();
    let dofs = &sim.topology().dofs;
    let energy = |t: &[f64]| -> (f64, f64) {
        let mut s = 0.0;
        let mut a = 0.0;
        for (d, &i) in dofs.dof_particle.iter().enumerate() {
            s += frame.volumes.dof[d] * t[i as usize];
            a += (frame.volumes.dof[d] * t[i as usize]).abs();
        }
        (s, a)
    };
    let (e0, mag) = energy(&t0);
    heat::solve_heat(&mut sim, &frame, 0.01).unwrap();
    let t1 = sim.complex.particles.temperature.clone();
    let dofs = &sim.topology().dofs;
    let mut e1 = 0.0;
    for (d, &i) in dofs.dof_particle.iter().enumerate() {
        e1 += frame.volumes.dof[d] * t1[i as usize];
    }
    let moved = t0
        .iter()
        .zip(&t1)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        moved > 1e-3,
        "the heat step did nothing (max |ΔT| {moved:e})"
    );
    assert!(
        (e1 - e0).abs() <= 1e-10 * mag,
        "Σ W_D T {e0:.15e} → {e1:.15e} (relative change {:e}, tolerance 1e-10)",
        (e1 - e0).abs() / mag
    );
}

// ---------------------------------------------------------------------------------------
// Thickness update.
// ---------------------------------------------------------------------------------------

#[test]
pub(super) fn thickness_update_conserves_particle_volume_after_random_motion() {
    let mut c = common::complex(Domain::OPEN);
    jittered_sheet(&mut c, 22);
    let first_fil = c.particles.len();
    jittered_filament(&mut c, 23);
    // A free segment joining a sheet corner to the filament's first particle, so two particles
    // have both triangle and segment shares (the quadratic branch with b > 0 and a > 0).
    c.segs.push([0, first_fil as u32]);
    let mut rng = Lcg::new(24);
    for x in c.particles.x.iter_mut() {
        *x += 0.02 * rng.vec3();
    }
    let m = measured(&c);
    let mut cv = m.cv.clone();
    let deficit = cv.update_thickness(&mut c, &m.inc, &m.geo, &m.dofs, 1e-12);
    let p = &c.particles;
    let total_m = p.total_mass();
    let total_rw: f64 = (0..p.len()).map(|i| p.density[i] * cv.w[i]).sum();
    let worst = (0..p.len())
        .map(|i| (p.density[i] * cv.w[i] - p.mass[i]).abs() / p.mass[i])
        .fold(0.0, f64::max);
    assert!(
        (total_rw - total_m).abs() <= 1e-12 * total_m,
        "Σ ρ W = {total_rw:.15e}, Σ m = {total_m:.15e}"
    );
    assert!(worst <= 1e-12, "worst particle |ρW − m|/m = {worst:e}");
    assert!(
        deficit <= 1e-12 * total_m / RHO,
        "unrepresented volume {deficit:e}"
    );
    // The motion did change the geometry (so the thickness really was re-derived).
    let changed = p
        .thickness
        .iter()
        .filter(|&&l| (l - 0.01).abs() > 1e-6 && (l - 0.02).abs() > 1e-6)
        .count();
    assert!(changed > p.len() / 2, "only {changed} thicknesses changed");
}
