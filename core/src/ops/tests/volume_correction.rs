//! The volume correction of the projection (paper §4's projection with a target divergence
//! β (m/ρ − W)/Δt per tet particle).

use super::*;

/// Projects a ball at rest in which one interior particle carries 20 % more mass than its
/// control volume holds (a remeshing density jump), with Δt = `dt`; returns the largest
/// speed the correction gives.
fn correction_speed(dt: f64) -> f64 {
    let mut c = common::complex(Domain::OPEN);
    build::add_tet_ball(&mut c, DVec3::ZERO, 0.01, 6, attr(1.0));
    let centre = (0..c.particles.len())
        .min_by(|&a, &b| {
            c.particles.x[a]
                .length()
                .total_cmp(&c.particles.x[b].length())
        })
        .expect("particles");
    c.particles.mass[centre] *= 1.2;
    let mut s = common::settings(1e-3);
    s.volume_correction = 1.0;
    s.solver_path = SolverPath::Direct;
    let mut sim = common::simulation(c, newtonian(1.0, RHO, 0.0), vec![], s);
    let frame = sim.measure().unwrap();
    pressure::project(&mut sim, &frame, dt).unwrap();
    sim.complex
        .particles
        .v
        .iter()
        .map(|v| v.length())
        .fold(0.0, f64::max)
}

/// Regression (the pour scene, paper Fig. 3): the correction's speed used to scale as
/// 1/Δt, the CFL step then shrank with it, so each step carried out less of its correction
/// and the next one was faster still (speeds 0.5 → 7000 m/s in five steps, Δt 7e-4 →
/// 3e-8 s). A large error is now removed at a rate bounded by the step cap `max_dt`, not by
/// Δt: the speed must not grow as Δt shrinks a thousandfold.
#[test]
fn volume_correction_speed_does_not_grow_as_dt_shrinks() {
    let at_cap = correction_speed(1e-3);
    let tiny = correction_speed(1e-6);
    assert!(at_cap > 0.0, "no correction at all");
    assert!(
        tiny <= at_cap * (1.0 + 1e-6),
        "correction speed {tiny:e} m/s at Δt = 1e-6 s against {at_cap:e} m/s at Δt = 1e-3 s"
    );
}
