//! `fiber-energy`, single-fiber parts: a plucked undamped fiber conserves energy to the
//! integrator's order, and a damped one loses energy at every step.
//!
//! The fiber is a nylon bristle (r = 75 µm, L = 18 mm, E = 3 GPa, N = 16), clamped, released
//! from rest from an inextensible bent shape (every segment at its rest length, curvature of
//! a uniformly loaded cantilever, so almost all the energy is in the fundamental mode) with a
//! tip deflection of 10 % of L, and run
//! for one fundamental period 2π/ω₁. The error is the largest relative deviation
//! max_n |E^n − E⁰| / E⁰ of the total energy over the run (kinetic + elastic, no gravity).
//!
//! * θ = ½ ([`Integrator::MIDPOINT`]): for the linear (bending) part the implicit midpoint
//!   rule conserves energy exactly, the nonlinear edges leave an O(Δt²) error; the observed
//!   order over successive Δt halvings must be ≥ 1.8.
//! * θ = 1 ([`Integrator::BACKWARD_EULER`]): numerical dissipation, O(Δt); the observed
//!   order must lie in [0.8, 1.3].
//! * Damped (the preset damping ratios, gravity on, θ = 1 at Δt = 0.1 ms and 1 ms, and θ = ½
//!   at 0.1 ms): E^{n+1} ≤ E^n at every step, to round-off (1e-12 of the initial elastic
//!   energy).
//!
//! Δt for the order checks is chosen to resolve the fiber's stiffest (axial) modes,
//! ω_max Δt ≲ 1 (ω_max ≈ 2√(E/ρ)/l0 ≈ 3e6 rad/s), where the asymptotic rates show; at brush
//! step sizes those modes are unresolved and only stability matters (the drag part).

use std::f64::consts::PI;

use furrow_core::verify::CaseResult;
use furrow_core::verify::common::observed_order;
use glam::{DQuat, DVec3};

use super::drag;
use crate::fiber::{Fiber, FiberSpec, Integrator, integrate};

const ORDER_FLOOR: f64 = 1.8;
const FIRST_ORDER: (f64, f64) = (0.8, 1.3);
/// Allowed per-step energy increase of the damped fiber, relative to its initial elastic
/// energy.
const ROUND_OFF: f64 = 1e-12;

/// The test bristle; `damped` selects the preset-like damping or none.
pub fn spec(damped: bool) -> FiberSpec {
    FiberSpec {
        length: 0.018,
        root_radius: 7.5e-5,
        tip_radius: 7.5e-5,
        density: 1140.0,
        young_modulus: 3.0e9,
        damping_ratio: if damped { 0.3 } else { 0.0 },
        edge_damping_ratio: if damped { 1.0 } else { 0.0 },
        friction: 0.0,
        segments: 16,
    }
}

/// A fiber clamped along +x at the origin, bent in the x–z plane into the shape of a
/// cantilever under a uniform load (curvature κ(s) = 4δ(L − s)²/L⁴, which meets both
/// free-end conditions, so the shape is nearly the fundamental mode) with every segment at
/// its rest length and the tip raised by about `tip_fraction` · L.
pub fn plucked(spec: &FiberSpec, tip_fraction: f64) -> Fiber {
    let mut f = Fiber::straight(spec, DVec3::ZERO, DVec3::X);
    let (l0, len) = (f.rest_length(), spec.length);
    let c = 4.0 * tip_fraction * len / len.powi(4);
    let mut angle = 0.0;
    for i in 2..f.len() {
        // Particle i − 1 turns the chain by κ(s_{i−1}) l0.
        let s = (i as f64 - 1.5) * l0;
        angle += c * (len - s).powi(2) * l0;
        f.x[i] = f.x[i - 1] + DQuat::from_rotation_y(-angle) * DVec3::new(l0, 0.0, 0.0);
    }
    f
}

/// Runs `fiber` (clamped where it is) for `t_end` seconds with steps of `dt`; calls
/// `observe` with the total energy after every step.
fn run(
    mut fiber: Fiber,
    integrator: &Integrator,
    dt: f64,
    t_end: f64,
    gravity: DVec3,
    mut observe: impl FnMut(f64),
) -> Result<(), String> {
    let roots = [fiber.x[0], fiber.x[1]];
    let steps = (t_end / dt).round() as usize;
    for k in 1..=steps {
        integrate::step(&mut fiber, dt, gravity, roots, integrator, None)
            .map_err(|e| format!("Δt = {dt:.1e}, step {k}: {e}"))?;
        fiber
            .check(1e3)
            .map_err(|e| format!("Δt = {dt:.1e}, step {k}: {e}"))?;
        observe(fiber.energy(gravity).total());
    }
    Ok(())
}

/// max_n |E^n − E⁰| / E⁰ of the undamped plucked fiber over one fundamental period.
pub fn energy_error(integrator: &Integrator, dt: f64) -> Result<f64, String> {
    let s = spec(false);
    let fiber = plucked(&s, 0.1);
    let e0 = fiber.energy(DVec3::ZERO).total();
    let period = 2.0 * PI / s.fundamental_frequency();
    let mut worst = 0.0f64;
    run(fiber, integrator, dt, period, DVec3::ZERO, |e| {
        worst = worst.max((e - e0).abs() / e0)
    })?;
    Ok(worst)
}

fn order_result(
    name: &str,
    integrator: &Integrator,
    dts: &[f64],
    accept: (f64, f64),
) -> CaseResult {
    let errs: Result<Vec<f64>, String> =
        dts.iter().map(|&dt| energy_error(integrator, dt)).collect();
    let errs = match errs {
        Ok(e) => e,
        Err(m) => return CaseResult::failed(name, accept.0, m),
    };
    let order = observed_order(dts, &errs);
    let table: Vec<String> = dts
        .iter()
        .zip(&errs)
        .map(|(dt, e)| format!("Δt={dt:.2e}: max|ΔE|/E0={e:.3e}"))
        .collect();
    let shortfall = (accept.0 - order).max(order - accept.1).max(0.0);
    let mut r = CaseResult::new(
        name,
        shortfall,
        0.0,
        format!(
            "θ = {}: observed order {order:.3} (accepted [{}, {}]); {}",
            integrator.theta,
            accept.0,
            accept.1,
            table.join("; ")
        ),
    );
    r.passed = (accept.0..=accept.1).contains(&order);
    r
}

/// The largest per-step increase of the total energy (kinetic + elastic + gravitational) of
/// the damped plucked fiber under gravity over `t_end`, and the energy change over the run,
/// both relative to the initial elastic energy.
pub fn damped_increase(integrator: &Integrator, dt: f64, t_end: f64) -> Result<(f64, f64), String> {
    let gravity = DVec3::new(0.0, 0.0, -9.81);
    let s = spec(true);
    let fiber = plucked(&s, 0.1);
    let start = fiber.energy(gravity);
    let (e0, scale) = (start.total(), start.elastic);
    let (mut last, mut worst) = (e0, f64::NEG_INFINITY);
    run(fiber, integrator, dt, t_end, gravity, |e| {
        worst = worst.max((e - last) / scale);
        last = e;
    })?;
    Ok((worst, (last - e0) / scale))
}

fn damped_result(quick: bool) -> CaseResult {
    let name = "fiber-energy/damped-monotone";
    let t_end = if quick { 0.05 } else { 0.2 };
    let runs = [
        (Integrator::BACKWARD_EULER, 1e-4),
        (Integrator::BACKWARD_EULER, 1e-3),
        (Integrator::MIDPOINT, 1e-4),
    ];
    let mut worst = f64::NEG_INFINITY;
    let mut table = Vec::new();
    for (integ, dt) in runs {
        match damped_increase(&integ, dt, t_end) {
            Ok((inc, fin)) => {
                worst = worst.max(inc);
                table.push(format!(
                    "θ={} Δt={dt:.0e}: max step increase {inc:.3e}, total change {fin:.4}",
                    integ.theta
                ));
            }
            Err(m) => return CaseResult::failed(name, ROUND_OFF, m),
        }
    }
    CaseResult::new(
        name,
        worst.max(0.0),
        ROUND_OFF,
        format!(
            "damped plucked fiber under gravity for {t_end} s, E = kinetic + elastic − Σ m g·x, \
             changes relative to the initial elastic energy; {}",
            table.join("; ")
        ),
    )
}

/// The `fiber-energy` case: implicit-midpoint and backward-Euler orders, damped monotone loss,
/// and the four presets dragged over the canvas.
pub fn fiber_energy(quick: bool) -> Vec<CaseResult> {
    let fine: &[f64] = if quick {
        &[4e-7, 2e-7, 1e-7]
    } else {
        &[8e-7, 4e-7, 2e-7, 1e-7]
    };
    let mut out = vec![
        order_result(
            "fiber-energy/midpoint-order",
            &Integrator::MIDPOINT,
            fine,
            (ORDER_FLOOR, f64::INFINITY),
        ),
        order_result(
            "fiber-energy/backward-euler-order",
            &Integrator::BACKWARD_EULER,
            fine,
            FIRST_ORDER,
        ),
        damped_result(quick),
    ];
    out.extend(drag::drag_presets(quick));
    out
}
