//! `fiber-deflection`: a single fiber clamped horizontally, sagging under gravity, against
//! the small-deflection cantilever δ = w L⁴ / (8 E I) (w = ρ A g, weight per length, N/m).
//!
//! The fiber is a fine nylon filament (r = 40 µm, L = 20 mm, E = 3 GPa, ρ = 1140 kg/m³), for
//! which δ/L = ρ g L³ / (2 E r²) ≈ 0.9 %: small deflection, so the linear beam value is the
//! reference to O((δ/L)²). It is run to rest by stepping the brush integrator (backward Euler,
//! Δt = 1 ms, critical damping of the fundamental mode): at a fixed point of the step
//! f(x) = 0, so the rest state is the exact static equilibrium of the discrete model,
//! independent of Δt and damping. Reported: the relative tip error at N = 10, 20, 40 segments
//! (and 80 in the full variant) and the observed order of the discretisation error (the clamp
//! centred on the ferrule face makes it second order, see [`crate::fiber::chain`]).

use furrow_core::verify::CaseResult;
use furrow_core::verify::common::observed_order;
use glam::DVec3;

use crate::fiber::{Fiber, FiberSpec, Integrator, integrate};

const CASE: &str = "fiber-deflection";
const TOL: f64 = 0.05;
const G: f64 = 9.81;

/// The test fiber with `segments` segments.
pub fn spec(segments: usize) -> FiberSpec {
    FiberSpec {
        length: 0.02,
        root_radius: 4e-5,
        tip_radius: 4e-5,
        density: 1140.0,
        young_modulus: 3.0e9,
        damping_ratio: 1.0,
        edge_damping_ratio: 1.0,
        friction: 0.0,
        segments,
    }
}

/// δ = w L⁴/(8EI) for a uniform circular fiber (m).
pub fn cantilever_deflection(s: &FiberSpec, g: f64) -> f64 {
    let area = std::f64::consts::PI * s.root_radius.powi(2);
    let inertia = std::f64::consts::PI * s.root_radius.powi(4) / 4.0;
    s.density * area * g * s.length.powi(4) / (8.0 * s.young_modulus * inertia)
}

/// Steps the clamped horizontal fiber to rest; returns (tip sag (m), steps taken).
pub fn static_tip_sag(spec: &FiberSpec) -> Result<(f64, usize), String> {
    let mut fiber = Fiber::straight(spec, DVec3::ZERO, DVec3::X);
    let roots = [fiber.x[0], fiber.x[1]];
    let gravity = DVec3::new(0.0, 0.0, -G);
    let dt = 1e-3;
    // Rest: no particle moves faster than 1e-9 of a length per second.
    let rest_speed = 1e-9 * spec.length;
    for k in 1..=50_000 {
        integrate::step(
            &mut fiber,
            dt,
            gravity,
            roots,
            &Integrator::BACKWARD_EULER,
            None,
        )
        .map_err(|e| format!("step {k}: {e}"))?;
        fiber.check(1e3).map_err(|e| format!("step {k}: {e}"))?;
        if k > 10 && fiber.max_speed() < rest_speed {
            return Ok((-fiber.x[spec.segments].z, k));
        }
    }
    Err("did not come to rest in 50000 steps".into())
}

/// Runs the case: quick N = 10, 20, 40; full adds N = 80.
pub fn fiber_deflection(quick: bool) -> Vec<CaseResult> {
    let ns: &[usize] = if quick {
        &[10, 20, 40]
    } else {
        &[10, 20, 40, 80]
    };
    let exact = cantilever_deflection(&spec(10), G);
    let mut errs = Vec::new();
    let mut table = Vec::new();
    for &n in ns {
        match static_tip_sag(&spec(n)) {
            Ok((sag, steps)) => {
                let e = (sag - exact).abs() / exact;
                table.push(format!(
                    "N={n}: δ={sag:.5e} m, error {e:.3e} ({steps} steps)"
                ));
                errs.push(e);
            }
            Err(m) => return vec![CaseResult::failed(CASE, TOL, format!("N={n}: {m}"))],
        }
    }
    let hs: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    let order = observed_order(&hs, &errs);
    let worst = errs.iter().cloned().fold(0.0, f64::max);
    let s = spec(10);
    vec![CaseResult::new(
        CASE,
        worst,
        TOL,
        format!(
            "tip sag vs wL⁴/(8EI) = {exact:.5e} m (δ/L = {:.3} %, r = {} m, L = {} m, E = {} Pa); \
             worst relative error {worst:.3e}; observed order {order:.2}; {}",
            100.0 * exact / s.length,
            s.root_radius,
            s.length,
            s.young_modulus,
            table.join("; ")
        ),
    )]
}
