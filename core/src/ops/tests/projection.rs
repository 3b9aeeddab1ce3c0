//! The pressure projection on filaments and sheets (hand-checked cases; docs/method.md §2).

// Index loops read more plainly than iterator chains in the dense reference computations.
#![allow(clippy::needless_range_loop)]

#[allow(unused_imports)]
use super::*;

/// Three particles at x = 0, 1, 2 (two segments of length L = 1) with unit cross-section
/// (π λ²/4 = 1) and velocities (0, 1, 2) along the filament, projected once with
/// viscosity `mu` on every particle. Returns (velocities before, after, masses).
pub(super) fn filament_projection(mu: f64) -> (Vec<DVec3>, Vec<DVec3>, Vec<f64>) {
    let mut c = common::complex(Domain::OPEN);
    let diameter = (4.0 / PI).sqrt();
    let dir = DVec3::new(0.6, 0.0, 0.8); // unit
    build::add_filament(
        &mut c,
        &[DVec3::ZERO, 2.0 * dir],
        2,
        diameter,
        false,
        attr(1.0),
    );
    for (k, v) in c.particles.v.iter_mut().enumerate() {
        *v = k as f64 * dir;
    }
    let mut sim = common::simulation(c, newtonian(mu, RHO, 0.0), vec![], common::settings(DT));
    sim.viscosity = vec![mu; 3];
    let before = sim.complex.particles.v.clone();
    let frame = sim.measure().unwrap();
    for s in 0..2 {
        assert!((frame.geometry.seg_len[s] - 1.0).abs() < 1e-14);
        assert!((frame.volumes.dof[s] - 1.0).abs() < 1e-12);
    }
    pressure::project(&mut sim, &frame, DT).unwrap();
    let after = sim.complex.particles.v.clone();
    (before, after, sim.complex.particles.mass.clone())
}

pub(super) fn momentum(m: &[f64], v: &[DVec3]) -> DVec3 {
    m.iter().zip(v).map(|(&m, &v)| m * v).sum()
}

#[test]
pub(super) fn stiff_filament_viscosity_gives_uniform_velocity() {
    // Huge μ: the filament's whole membrane stress is in the viscosity solve (its viscous
    // pressure included), so a stretched thread of stiff paint moves as a rigid body.
    let mut c = common::complex(Domain::OPEN);
    let dir = DVec3::new(0.6, 0.0, 0.8);
    build::add_filament(
        &mut c,
        &[DVec3::ZERO, 2.0 * dir],
        2,
        (4.0 / PI).sqrt(),
        false,
        attr(1.0),
    );
    for (k, v) in c.particles.v.iter_mut().enumerate() {
        *v = k as f64 * dir;
    }
    let mu = 1e12;
    let mut sim = common::simulation(c, newtonian(mu, RHO, 0.0), vec![], common::settings(DT));
    sim.viscosity = vec![mu; 3];
    // PIC: the particles take the DOFs' velocity (FLIP would keep the part of (0, 1, 2) that
    // two segment DOFs cannot represent).
    sim.settings.flip = 0.0;
    let before = sim.complex.particles.v.clone();
    let frame = sim.measure().unwrap();
    crate::step::viscosity::apply_viscosity(&mut sim, &frame, DT).unwrap();
    let after = sim.complex.particles.v.clone();
    let mass = sim.complex.particles.mass.clone();
    let (p0, p1) = (momentum(&mass, &before), momentum(&mass, &after));
    let uniform = p0 / mass.iter().sum::<f64>();
    let worst = after
        .iter()
        .map(|v| (*v - uniform).length())
        .fold(0.0f64, f64::max);
    assert!(
        worst <= 1e-6 * uniform.length(),
        "viscous filament velocities {after:?}, expected uniform {uniform:?} (error {worst:e})"
    );
    assert!(
        (p1 - p0).length() <= 1e-10 * p0.length(),
        "momentum {p0:?} → {p1:?}"
    );
}

#[test]
pub(super) fn the_projection_leaves_a_viscous_filament_to_the_viscosity_solve() {
    // Segment DOFs carry no pressure: the projection does not resist stretching at any
    // viscosity (it used to carry the filament's viscous pressure, a second stiff solve
    // after the viscosity's whose splitting error reversed a held thread's flow).
    for mu in [RHO / (2.0 * DT), 1e20] {
        let (before, after, _) = filament_projection(mu);
        assert_eq!(
            before, after,
            "μ = {mu}: the projection moved a free filament"
        );
    }
}

#[test]
pub(super) fn filament_projection_inviscid_leaves_stretching_untouched() {
    // Tiny μ: C = ρ W_D/(Δt μ) = 1e15, so the projection barely acts and the filament is free
    // to stretch (it thins instead).
    let (before, after, mass) = filament_projection(1e-9);
    let worst = before
        .iter()
        .zip(&after)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-9,
        "an almost inviscid filament's stretching changed by {worst:e} (tolerance 1e-9)"
    );
    let (p0, p1) = (momentum(&mass, &before), momentum(&mass, &after));
    assert!((p1 - p0).length() <= 1e-12 * p0.length());
}

pub(super) struct SheetProjection {
    before: Vec<DVec3>,
    after: Vec<DVec3>,
    mass: Vec<f64>,
    /// ‖Gᵀv‖ before and after.
    divergence: (f64, f64),
}

/// Projects a stretching, shearing and bending planar sheet (tets none) once with a huge
/// viscosity (C → 0, incompressible).
pub(super) fn sheet_projection(jitter: f64) -> SheetProjection {
    let mut c = common::complex(Domain::OPEN);
    sheet_with_jitter(&mut c, 12, jitter);
    let n = sheet_normal();
    let (e1, e2) = (SHEET_U.normalize(), n.cross(SHEET_U.normalize()));
    let mut rng = Lcg::new(13);
    for (v, x) in c.particles.v.iter_mut().zip(&c.particles.x) {
        let r = *x - SHEET_ORIGIN;
        let (s, t) = (r.dot(e1), r.dot(e2));
        // In-plane stretching + shear + noise, and a non-uniform normal motion.
        let in_plane = (0.8 * s + 0.3 * t + 0.2 * rng.sym()) * e1 + (0.5 * t - 0.2 * s) * e2;
        *v = in_plane + (0.4 + s * s - 0.7 * t) * n;
    }
    let before = c.particles.v.clone();
    let mut sim = common::simulation(c, newtonian(1e20, RHO, 0.0), vec![], common::settings(DT));
    sim.viscosity = vec![1e20; before.len()];
    let frame = sim.measure().unwrap();
    let g = ParticleGradient::new(
        GradientKind::Pressure,
        &sim.complex,
        &sim.topology().incidence,
        &frame.geometry,
        &sim.topology().dofs,
    );
    let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let d0 = norm(&g.apply_transpose(&before));
    pressure::project(&mut sim, &frame, DT).unwrap();
    let after = sim.complex.particles.v.clone();
    let d1 = norm(&g.apply_transpose(&after));
    SheetProjection {
        before,
        after,
        mass: sim.complex.particles.mass.clone(),
        divergence: (d0, d1),
    }
}

#[test]
pub(super) fn planar_sheet_projection_removes_in_plane_divergence_only() {
    let r = sheet_projection(0.1);
    let n = sheet_normal();
    let (d0, d1) = r.divergence;
    assert!(
        d0 > 1e-3,
        "the test velocity has no in-plane divergence ({d0:e})"
    );
    assert!(
        d1 <= 1e-8 * d0,
        "in-plane divergence ‖Gᵀv‖ {d0:e} → {d1:e} (tolerance 1e-8 relative)"
    );
    let worst_normal = r
        .before
        .iter()
        .zip(&r.after)
        .map(|(a, b)| (a.dot(n) - b.dot(n)).abs())
        .fold(0.0, f64::max);
    assert!(
        worst_normal <= 1e-12,
        "normal velocity changed by {worst_normal:e} (tolerance 1e-12)"
    );
    let changed = r
        .before
        .iter()
        .zip(&r.after)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    assert!(changed > 1e-3, "the projection did nothing ({changed:e})");
}

#[test]
pub(super) fn planar_sheet_projection_conserves_momentum_at_uniform_thickness() {
    // A regular sheet keeps its uniform thickness, so every column of G sums to zero.
    let r = sheet_projection(0.0);
    let (p0, p1) = (momentum(&r.mass, &r.before), momentum(&r.mass, &r.after));
    assert!(r.divergence.1 <= 1e-8 * r.divergence.0);
    assert!(
        (p1 - p0).length() <= 1e-12 * p0.length(),
        "momentum {p0:?} → {p1:?}"
    );
}

/// A sheet or filament whose thickness is not uniform (jittered, then the thickness update),
/// translating uniformly, projected once with viscosity `mu`. Returns (λ range, max |v − u|/|u|,
/// |Δ(Σ m v)|/|Σ m v|).
pub(super) fn translating_codim_projection(sheet: bool, mu: f64) -> ((f64, f64), f64, f64) {
    let mut c = common::complex(Domain::OPEN);
    if sheet {
        jittered_sheet(&mut c, 30);
    } else {
        jittered_filament(&mut c, 31);
    }
    let u = DVec3::new(0.3, -0.2, 0.5);
    c.particles.v.iter_mut().for_each(|v| *v = u);
    let mut sim = common::simulation(c, newtonian(mu, RHO, 0.0), vec![], common::settings(DT));
    sim.viscosity = vec![mu; sim.complex.particles.len()];
    let frame = sim.measure().unwrap();
    let lam = &sim.complex.particles.thickness;
    let range = lam
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, &l| (a.0.min(l), a.1.max(l)));
    let p0 = sim.complex.particles.momentum();
    pressure::project(&mut sim, &frame, DT).unwrap();
    let p = &sim.complex.particles;
    let worst = p.v.iter().map(|v| (*v - u).length()).fold(0.0, f64::max);
    (
        range,
        worst / u.length(),
        (p.momentum() - p0).length() / p0.length(),
    )
}

/// A uniform translation has no divergence, so the projection must leave it alone (Galilean
/// invariance), and the pressure forces of an isolated body must sum to zero (momentum).
/// Both fail where the thickness λ varies: the codim coefficients of G use the *particle's*
/// λ_i, so a column of G sums to `−A_f Σ_j λ_j ∇φ_j^f = −A_f ∇λ` (sheet) or
/// `−L_s (π/4) ∇(λ²)` (filament), and `D u = A_f u·∇λ ≠ 0` for a constant u. Measured
/// (λ varying by ±20 %): incompressible limit, max |Δv|/|u| = 7.1e-2 (sheet) and 1.7e-1
/// (filament); μ = 10 Pa·s, Δt = 1e-3 s: 1.4e-4 per step. See the report of the ops tests.
#[test]
pub(super) fn codim_projection_leaves_uniform_translation_unchanged() {
    let mut failures = Vec::new();
    for sheet in [true, false] {
        for mu in [1e20, 10.0] {
            let ((lmin, lmax), dv, dp) = translating_codim_projection(sheet, mu);
            let what = if sheet { "sheet" } else { "filament" };
            assert!(
                lmax > 1.1 * lmin,
                "{what}: thickness is uniform, nothing tested"
            );
            if dv > 1e-12 || dp > 1e-12 {
                failures.push(format!(
                    "{what}, μ = {mu:e}, λ ∈ [{lmin:.4e}, {lmax:.4e}]: max |v − u|/|u| = {dv:.3e}, \
                     momentum drift {dp:.3e} (tolerance 1e-12)"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------
// Transfers.
// ---------------------------------------------------------------------------------------
