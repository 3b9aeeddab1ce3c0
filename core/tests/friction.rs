//! Viscosity-scaled friction (paper §7): the same block of fluid on the same inclined canvas
//! slides when it is runny and sticks when it is viscous, because the friction coefficient
//! scales with the local viscosity, μ_f = clamp(μ_f0 μ/μ_ref, 0, max).

use furrow_core::complex::Complex;
use furrow_core::contact::{Solid, SolidShape};
use furrow_core::rheology::{Material, ViscosityLaw};
use furrow_core::scene::build::{self, ShapeAttributes};
use furrow_core::step::Simulation;
use furrow_core::verify::common;
use glam::DVec3;

/// Centroid displacement along the incline after `t_end` for a block of viscosity `mu`.
fn slide(mu: f64, t_end: f64) -> f64 {
    let rho = 1000.0;
    let mut c = Complex::default();
    let a = ShapeAttributes {
        material: 0,
        density: rho,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: 0.0025,
    };
    build::add_tet_block(
        &mut c,
        DVec3::new(-0.01, -0.01, 0.0),
        DVec3::new(0.01, 0.01, 0.01),
        [8, 8, 4],
        [false; 3],
        a,
        &|_| true,
    );
    let mut m = Material::new("paint", rho, ViscosityLaw::Newtonian { mu });
    m.friction = 0.5;
    let theta = std::f64::consts::FRAC_PI_6;
    let mut s = common::settings(1e-3);
    s.gravity = DVec3::new(9.81 * theta.sin(), 0.0, -9.81 * theta.cos());
    s.contact.margin = 2.5e-6;
    s.contact.mu_ref = 100.0;
    s.contact.max_friction = 1e6;
    s.cfl = 0.5;
    let canvas = Solid::new(
        "canvas",
        SolidShape::Plane {
            normal: DVec3::Z,
            offset: 0.0,
        },
    );
    let mut sim = Simulation::new(c, vec![m], vec![canvas], s);
    let centroid = |sim: &Simulation| {
        let p = &sim.complex.particles;
        p.x.iter().zip(&p.mass).map(|(x, m)| x.x * m).sum::<f64>() / p.total_mass()
    };
    let x0 = centroid(&sim);
    while sim.time < t_end * (1.0 - 1e-12) {
        sim.step(t_end - sim.time).expect("step");
    }
    centroid(&sim) - x0
}

#[test]
fn runny_paint_slides_and_viscous_paint_sticks() {
    let t = 0.1;
    // A frictionless block would move ½ g sin θ t² down the incline.
    let free = 0.5 * 9.81 * 0.5 * t * t;
    let runny = slide(1.0, t); // μ_f = 0.5 · 1/100 = 0.005
    let viscous = slide(1000.0, t); // μ_f = 0.5 · 1000/100 = 5
    println!("free slide {free:.4e} m, runny {runny:.4e} m, viscous {viscous:.4e} m");
    assert!(
        runny > 0.5 * free,
        "runny paint moved {runny:e} m, less than half the free slide {free:e} m"
    );
    assert!(
        viscous < 0.01 * free,
        "viscous paint moved {viscous:e} m, more than 1 % of the free slide {free:e} m"
    );
}
