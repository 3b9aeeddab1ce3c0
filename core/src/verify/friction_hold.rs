//! `friction-hold`: paint held by friction at one end stretches the way it is pulled, at the
//! creeping-flow rate.
//!
//! Set-up, SI units: a Newtonian filament (μ = 10 Pa·s, ρ = 1000 kg/m³, diameter 1 mm,
//! 20 mm long, 20 segments) lies along x on a **frictionless** canvas z = 0. Its first 2.5 mm
//! rest on the top of a box lying in the canvas plane whose friction is high (the box's
//! friction scale 1000, so μ_f = 5000: every particle on it sticks). Gravity is tilted,
//! g = (±1, 0, −9.81) m/s²: the pull along the canvas is g_x = ±1 m/s².
//!
//! Held at x₀ and pulled along its length, a thin viscous thread carries the tension
//! T(x) = ρ A g_x (x_e − x) of the paint beyond x (x_e the free end); Trouton's extensional
//! viscosity 3μ gives the strain rate ε̇ = ρ g_x (x_e − x)/(3μ) (inertia is negligible:
//! ρ v L/μ ≈ 0.01, and the viscous time ρL²/(3μ) ≈ 0.01 s is short of T). Between a point a
//! of the free part and the free end the velocity therefore grows by
//!
//! Δv = ρ g_x (x_e − x_a)² / (6 μ),
//!
//! which depends neither on where exactly the hold ends nor on how the stuck particles hand
//! the tension over. Measured at time T from the particles' positions and velocities, with a
//! the particle a third of the way from the hold to the end. **Threshold: |Δv / that − 1| ≤
//! 0.1** in both directions of the pull (the runs measure 2–5 %, the 20-segment
//! discretisation and the small change of area under strain). Paint that flowed against
//! the pull (a bug once reported under every brush) gives a ratio near −1; a hold that did
//! not grip (friction applied only by the first solid in slice order, which took the whole
//! normal impulse: the frictionless canvas) lets the thread slide as a block, Δv ≈ 0.
//! Also checked: the particles on the box do not move (≤ 1e-9 m/s), and mass is exact.
//!
//! Quick: T = 0.05 s; full: T = 0.2 s.

use glam::DVec3;

use super::CaseResult;
use super::common::{self, attr, newtonian};
use crate::complex::Domain;
use crate::contact::{BasePose, Solid, SolidShape};
use crate::scene::build;
use crate::step::Simulation;

const RHO: f64 = 1000.0;
const LENGTH: f64 = 0.02;
const DIAMETER: f64 = 1e-3;
const SEGMENTS: usize = 20;
/// Where the box's top ends (m): the thread rests on it for x < HOLD.
const HOLD: f64 = 0.0025;
const TOL: f64 = 0.1;

/// What one pull did.
struct Pull {
    /// Measured Δv between the particle a third of the way along the free part and the end.
    dv: f64,
    /// Expected Δv (creeping flow).
    expected: f64,
    /// Fastest particle on the box (m/s).
    held_speed: f64,
    mass_error: f64,
    steps: u64,
}

fn pull(mu: f64, gx: f64, dt: f64, t_end: f64) -> Result<Pull, String> {
    let mut c = common::complex(Domain::OPEN);
    let z = 1e-6;
    build::add_filament(
        &mut c,
        &[DVec3::new(0.0, 0.0, z), DVec3::new(LENGTH, 0.0, z)],
        SEGMENTS,
        DIAMETER,
        false,
        attr(RHO, LENGTH / SEGMENTS as f64),
    );
    let canvas = Solid::new(
        "canvas",
        SolidShape::Plane {
            normal: DVec3::Z,
            offset: 0.0,
        },
    )
    .with_friction_scale(0.0);
    // The box's top lies in the canvas plane; it ends at x = HOLD.
    let half = DVec3::new(0.005, 0.005, 0.002);
    let holder = Solid::new("holder", SolidShape::Box { half_extents: half })
        .with_pose(BasePose::from_translation(DVec3::new(
            HOLD - half.x,
            0.0,
            -half.z,
        )))
        .with_friction_scale(1000.0);
    let mut s = common::settings(dt);
    s.gravity = DVec3::new(gx, 0.0, -9.81);
    s.cfl = 1.0;
    let mut m = newtonian(mu, RHO, 0.0);
    m.friction = 0.5;
    let mut sim: Simulation = common::simulation(c, m, vec![canvas, holder], s);
    let m0 = sim.complex.particles.total_mass();
    while sim.time < t_end * (1.0 - 1e-12) {
        sim.step(t_end - sim.time).map_err(|e| e.to_string())?;
    }
    let p = &sim.complex.particles;
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p.x[a].x.total_cmp(&p.x[b].x));
    // The free end is the particle farthest from the hold, whichever way the pull goes.
    let end = order[p.len() - 1];
    let x_end = p.x[end].x;
    let x_a_target = HOLD + (x_end - HOLD) / 3.0;
    let a = order
        .iter()
        .copied()
        .min_by(|&i, &j| {
            (p.x[i].x - x_a_target)
                .abs()
                .total_cmp(&(p.x[j].x - x_a_target).abs())
        })
        .expect("particles");
    let dv = p.v[end].x - p.v[a].x;
    let expected = RHO * gx * (x_end - p.x[a].x).powi(2) / (6.0 * mu);
    let held_speed = (0..p.len())
        .filter(|&i| p.x[i].x < HOLD - 0.5 * LENGTH / SEGMENTS as f64)
        .map(|i| p.v[i].length())
        .fold(0.0, f64::max);
    Ok(Pull {
        dv,
        expected,
        held_speed,
        mass_error: (p.total_mass() - m0).abs() / m0,
        steps: sim.step_index,
    })
}

/// `friction-hold`: see the module docs for the set-up and the threshold.
pub fn case(quick: bool) -> Vec<CaseResult> {
    let t = if quick { 0.05 } else { 0.2 };
    let runs: &[(f64, f64)] = if quick {
        &[(10.0, 1e-3), (1000.0, 1e-3)]
    } else {
        &[
            (10.0, 2.5e-4),
            (10.0, 1e-3),
            (10.0, 4e-3),
            (100.0, 1e-3),
            (1000.0, 2.5e-4),
            (1000.0, 1e-3),
            (1000.0, 4e-3),
        ]
    };
    let mut out = Vec::new();
    for &(mu, dt) in runs {
        for (dir, gx) in [("pull", 1.0), ("push", -1.0)] {
            let name = format!("friction-hold/{dir}-mu{mu}-dt{}ms", dt * 1e3);
            match pull(mu, gx, dt, t) {
                Ok(r) => {
                    let ratio = r.dv / r.expected;
                    let held = r.held_speed <= 1e-9 && r.mass_error <= 1e-12;
                    out.push(CaseResult::new(
                        &name,
                        if held {
                            (ratio - 1.0).abs()
                        } else {
                            f64::INFINITY
                        },
                        TOL,
                        format!(
                            "μ = {mu} Pa·s, g_x = {gx:+} m/s², Δt = {dt} s (Δt μ/(ρh²) = {:.0}), \
                             {} steps to T = {t} s: the free part stretched by Δv = {:+.4e} m/s \
                             between a third of the way and the end, creeping flow \
                             ρ g_x (x_e − x_a)²/(6μ) = {:+.4e} m/s, ratio {ratio:.4} (0.9–1.1 \
                             required); fastest particle on the holder {:.1e} m/s (≤ 1e-9 \
                             required), mass change {:.1e}",
                            dt * mu / (RHO * (LENGTH / SEGMENTS as f64).powi(2)),
                            r.steps,
                            r.dv,
                            r.expected,
                            r.held_speed,
                            r.mass_error
                        ),
                    ));
                }
                Err(m) => out.push(CaseResult::failed(&name, TOL, m)),
            }
        }
    }
    out
}
