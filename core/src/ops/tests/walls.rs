//! Hydrostatic balance against walls: a tank of viscous fluid on a no-slip floor between
//! frictionless walls, at the Huppert puddle's height, viscosity and time step (the
//! Huppert quarter puddle's symmetry planes are such walls). At rest the only
//! right answer is v = 0; g Δt = 5.6 m/s, so any speed left is a balance error.
//!
//! Broke before: the viscosity solve saw a sliding contact as a free surface (the fluid by
//! the wall sagged freely and only the projection stopped it), a particle on the edge where
//! two walls meet was held by one of them only, and on a plain Kuhn lattice the half star of
//! a wall particle holds 8 tets above it and 4 below, so the projection cannot remove the
//! viscous sag by the wall: 4e-5 m/s, which is 40 % of the Huppert spreading speed.

use super::*;
use crate::contact::{Solid, SolidShape};
use crate::verify::film::canvas;

/// `scene::build::add_tet_block` or `add_mirrored_tet_block`.
type LatticeBuilder =
    fn(&mut Complex, DVec3, DVec3, [usize; 3], [bool; 3], ShapeAttributes, &dyn Fn(DVec3) -> bool);

/// The fastest particle after `steps` steps of the tank (m/s), built with `block`.
fn tank_speed(block: LatticeBuilder, steps: usize) -> f64 {
    let (h, n, layers) = (2e-3, 6, 6);
    let dx = 2.0 * h / layers as f64;
    let lx = n as f64 * dx;
    let mut c = common::complex(Domain::OPEN);
    block(
        &mut c,
        DVec3::ZERO,
        DVec3::new(lx, lx, h),
        [n, n, layers],
        [false; 3],
        common::attr(RHO, dx),
        &|_| true,
    );
    let dt = 0.57;
    let mut s = common::settings(dt);
    s.gravity = DVec3::new(0.0, 0.0, -9.81);
    s.contact.margin = 1e-6 * dx;
    s.contact.mu_ref = 1e-3;
    s.solver.relative_tolerance = 1e-9;
    let mut m = newtonian(10.0, RHO, 0.0);
    m.friction = 1e6;
    let mut solids = vec![canvas()];
    for (normal, offset) in [
        (DVec3::X, 0.0),
        (-DVec3::X, -lx),
        (DVec3::Y, 0.0),
        (-DVec3::Y, -lx),
    ] {
        solids.push(
            Solid::new("wall", SolidShape::Plane { normal, offset })
                .with_friction_scale(0.0)
                .with_viscous_wall(),
        );
    }
    let mut sim = common::simulation(c, m, solids, s);
    for _ in 0..steps {
        sim.step(dt).unwrap();
    }
    sim.complex
        .particles
        .v
        .iter()
        .map(|v| v.length())
        .fold(0.0, f64::max)
}

#[test]
fn a_tank_with_frictionless_walls_stays_at_rest() {
    // Measured 1.0e-7 m/s (the wall penalty leaves ~1e-6 of the normal force).
    let speed = tank_speed(build::add_mirrored_tet_block, 2);
    assert!(speed < 1e-6, "tank at rest moves at {speed:.3e} m/s");
}

#[test]
fn a_plain_kuhn_lattice_by_a_wall_is_out_of_balance() {
    // The reason the Huppert quarter puddle is built on the mirrored lattice: the
    // same tank on the plain Kuhn lattice keeps 4e-5 m/s of spurious flow.
    let speed = tank_speed(build::add_tet_block, 1);
    assert!(speed > 1e-5, "the Kuhn tank moves at only {speed:.3e} m/s");
}
