//! Invariants (docs/verification.md, `rest` and `conservation`): a fluid at rest on the
//! canvas stays at rest; a rigid translation feels no viscosity; mass is exact and volume
//! drifts ≤ 0.1 % over a run.

use glam::DVec3;

use super::CaseResult;
use super::common::{self, attr, newtonian};
use super::film::canvas;
use crate::complex::Domain;
use crate::scene::build;
use crate::step::Simulation;

const RHO: f64 = 1000.0;

fn run(sim: &mut Simulation, steps: usize, dt: f64) -> Result<(), String> {
    for _ in 0..steps {
        sim.step(dt).map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn layer(mu: f64) -> Simulation {
    let (h, n) = (0.01, 6);
    let dx = h / n as f64;
    let lx = 3.0 * dx;
    let mut c = common::complex(Domain {
        period: [lx, lx, 0.0],
    });
    build::add_tet_block(
        &mut c,
        DVec3::ZERO,
        DVec3::new(lx, lx, h),
        [3, 3, n],
        [true, true, false],
        attr(RHO, dx),
        &|_| true,
    );
    let mut s = common::settings(1e-3);
    s.gravity = DVec3::new(0.0, 0.0, -9.81);
    s.contact.margin = 1e-6 * dx;
    let mut m = newtonian(mu, RHO, 0.0);
    m.friction = 1e6;
    common::simulation(c, m, vec![canvas()], s)
}

/// `rest`: (a) a periodic layer resting on the canvas under gravity stays at rest
/// (max speed ≤ 1e-9 m/s after 100 steps in which gravity alone would add ~1 m/s);
/// (b) a ball translating rigidly in free space keeps its velocity (relative change ≤ 1e-9):
/// viscosity, which sees only gradients, must not touch it; (c) a ball spinning rigidly keeps
/// its kinetic energy up to the O((ω Δt)²)-per-step error of straight-line advection.
pub fn rest(quick: bool) -> Vec<CaseResult> {
    let steps = if quick { 30 } else { 100 };
    let mut out = Vec::new();
    let mut sim = layer(10.0);
    match run(&mut sim, steps, 1e-3) {
        Ok(()) => {
            let vmax = sim
                .complex
                .particles
                .v
                .iter()
                .map(|v| v.length())
                .fold(0.0, f64::max);
            out.push(CaseResult::new(
                "rest/hydrostatic",
                vmax,
                1e-9,
                format!(
                    "periodic layer on the canvas, {steps} steps of 1 ms: max speed {vmax:.3e} m/s"
                ),
            ));
        }
        Err(m) => out.push(CaseResult::failed("rest/hydrostatic", 1e-9, m)),
    }
    let mut c = common::complex(Domain::OPEN);
    let v0 = DVec3::new(0.1, -0.05, 0.02);
    let mut a = attr(RHO, 0.002);
    a.velocity = v0;
    build::add_tet_ball(&mut c, DVec3::ZERO, 0.01, 8, a);
    let mut sim = common::simulation(
        c,
        newtonian(100.0, RHO, 0.0),
        vec![],
        common::settings(1e-3),
    );
    match run(&mut sim, steps, 1e-3) {
        Ok(()) => {
            let dev = sim
                .complex
                .particles
                .v
                .iter()
                .map(|v| (*v - v0).length() / v0.length())
                .fold(0.0, f64::max);
            out.push(CaseResult::new(
                "rest/translation",
                dev,
                1e-9,
                format!(
                    "tet ball ({} particles) translating at {:.3} m/s, μ = 100 Pa·s, {steps} steps: max relative velocity change {dev:.3e}",
                    sim.complex.particles.len(),
                    v0.length()
                ),
            ));
        }
        Err(m) => out.push(CaseResult::failed("rest/translation", 1e-9, m)),
    }
    // (c) A ball spinning rigidly in free space keeps its kinetic energy: the implicit
    // stress annihilates rigid motions, so only the advection and projection errors of
    // O((ω Δt)²) per step remain.
    let mut c = common::complex(Domain::OPEN);
    build::add_tet_ball(&mut c, DVec3::ZERO, 0.01, 8, attr(RHO, 0.0025));
    let omega = DVec3::new(0.0, 0.0, 10.0);
    for (v, x) in c.particles.v.iter_mut().zip(&c.particles.x) {
        *v = omega.cross(*x);
    }
    let mut sim = common::simulation(
        c,
        newtonian(100.0, RHO, 0.0),
        vec![],
        common::settings(1e-3),
    );
    let ke0 = sim.complex.particles.kinetic_energy();
    match run(&mut sim, steps, 1e-3) {
        Ok(()) => {
            let ke1 = sim.complex.particles.kinetic_energy();
            let loss = (ke0 - ke1).abs() / ke0;
            // Straight-line advection and the projection cost O((ω Δt)²) per step; viscous
            // damping of the rotation would cost μΔt/(ρR²) = 1 per step here.
            let bound = steps as f64 * (omega.length() * 1e-3).powi(2);
            out.push(CaseResult::new(
                "rest/rotation",
                loss,
                bound,
                format!(
                    "tet ball spinning at ω = {} rad/s (ω Δt = 0.01), μ = 100 Pa·s, {steps} steps: relative kinetic energy change {loss:.3e}",
                    omega.length()
                ),
            ));
        }
        Err(m) => out.push(CaseResult::failed("rest/rotation", 1e-2, m)),
    }
    out
}

/// `conservation`: mass exact to 1e-12 relative and volume drift ≤ 0.1 % over a glob of
/// shear-thinning paint slumping on the canvas, and over a stretching filament and sheet.
pub fn conservation(quick: bool) -> Vec<CaseResult> {
    let mut out = Vec::new();
    let steps = if quick { 40 } else { 200 };
    let mut scenarios: Vec<(&str, Simulation, f64)> = Vec::new();
    {
        let mut c = common::complex(Domain::OPEN);
        build::add_tet_dome(&mut c, DVec3::ZERO, 0.01, 8, attr(RHO, 0.0025));
        let mut s = common::settings(2e-3);
        s.gravity = DVec3::new(0.0, 0.0, -9.81);
        s.cfl = 2.0;
        s.flip = 0.95;
        s.contact.margin = 2.5e-6;
        let mut m = crate::rheology::preset("brush-paint").expect("preset exists");
        m.density = RHO;
        scenarios.push(("dome", Simulation::new(c, vec![m], vec![canvas()], s), 2e-3));
    }
    {
        let mut c = common::complex(Domain::OPEN);
        let pts = [DVec3::new(-0.05, 0.0, 0.0), DVec3::new(0.05, 0.0, 0.0)];
        build::add_filament(&mut c, &pts, 32, 2e-3, false, attr(RHO, 0.1 / 32.0));
        for (v, x) in c.particles.v.iter_mut().zip(&c.particles.x) {
            *v = DVec3::new(x.x, 0.0, 0.0);
        }
        let s = common::settings(5e-3);
        scenarios.push((
            "filament",
            common::simulation(c, newtonian(1.0, RHO, 0.0), vec![], s),
            5e-3,
        ));
    }
    {
        let mut c = common::complex(Domain::OPEN);
        build::add_sheet(
            &mut c,
            DVec3::new(-0.05, -0.05, 0.0),
            DVec3::new(0.1, 0.0, 0.0),
            DVec3::new(0.0, 0.1, 0.0),
            [12, 12],
            [false, false],
            1e-3,
            attr(RHO, 0.1 / 12.0),
        );
        for (v, x) in c.particles.v.iter_mut().zip(&c.particles.x) {
            *v = DVec3::new(x.x, 0.5 * x.y, 0.0);
        }
        let s = common::settings(5e-3);
        scenarios.push((
            "sheet",
            common::simulation(c, newtonian(1.0, RHO, 0.0), vec![], s),
            5e-3,
        ));
    }
    for (name, mut sim, dt) in scenarios {
        let m0 = sim.complex.particles.total_mass();
        let v0 = match sim.volume() {
            Ok(v) => v,
            Err(e) => {
                out.push(CaseResult::failed(
                    &format!("conservation/{name}"),
                    1e-3,
                    e.to_string(),
                ));
                continue;
            }
        };
        let res = run(&mut sim, steps, dt).and_then(|_| sim.volume().map_err(|e| e.to_string()));
        match res {
            Ok(v1) => {
                let m1 = sim.complex.particles.total_mass();
                let dm = (m1 - m0).abs() / m0;
                let dv = (v1 - v0).abs() / v0;
                out.push(CaseResult::new(
                    &format!("conservation/{name}-mass"),
                    dm,
                    1e-12,
                    format!("{steps} steps: relative mass change {dm:.3e}"),
                ));
                out.push(CaseResult::new(
                    &format!("conservation/{name}-volume"),
                    dv,
                    1e-3,
                    format!(
                        "{steps} steps to t={:.3} s: relative volume drift {dv:.3e}",
                        sim.time
                    ),
                ));
            }
            Err(m) => out.push(CaseResult::failed(&format!("conservation/{name}"), 1e-3, m)),
        }
    }
    out
}
