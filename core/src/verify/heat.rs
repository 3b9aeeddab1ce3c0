//! Heat-mode decay in every codimension (docs/verification.md, heat cases): a mode
//! T = 1 + A cos(k·x) decays by backward Euler as 1/(1 + Δt κ λ_h/ρ) per step; a consistent
//! operator has λ_h → k² as the mesh is refined. The case reports the relative eigenvalue
//! error at three or more resolutions and the observed order of convergence (floor 1.8).

use std::f64::consts::PI;

use glam::DVec3;

use super::CaseResult;
use super::common::{self, attr, newtonian, observed_order};
use crate::complex::Domain;
use crate::scene::build;
use crate::step::Simulation;

const RHO: f64 = 1000.0;
const KAPPA: f64 = 1.0;
const ORDER_FLOOR: f64 = 1.8;

/// Runs one backward-Euler step on a mode and returns the measured discrete eigenvalue
/// relative error |λ_h − k²|/k². `mode` gives cos(k·x) at a particle position.
fn eigen_error(mut sim: Simulation, k2: f64, mode: &dyn Fn(DVec3) -> f64) -> Result<f64, String> {
    let amp = 0.1;
    let x = sim.complex.particles.x.clone();
    for (t, &xi) in sim.complex.particles.temperature.iter_mut().zip(&x) {
        *t = 1.0 + amp * mode(xi);
    }
    let project = |sim: &mut Simulation| -> Result<f64, String> {
        let w = sim.measure().map_err(|e| e.to_string())?.volumes.w;
        let p = &sim.complex.particles;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..p.len() {
            let c = mode(p.x[i]);
            num += w[i] * (p.temperature[i] - 1.0) * c;
            den += w[i] * c * c;
        }
        Ok(num / den)
    };
    let a0 = project(&mut sim)?;
    let rate = KAPPA * k2 / RHO;
    let dt = 0.05 / rate;
    let taken = sim.step(dt).map_err(|e| e.to_string())?;
    let a1 = project(&mut sim)?;
    let f = a1 / a0;
    let lambda_h = (1.0 / f - 1.0) * RHO / (taken * KAPPA);
    Ok((lambda_h - k2).abs() / k2)
}

fn report(case: &str, hs: &[f64], errs: Result<Vec<f64>, String>) -> Vec<CaseResult> {
    let errs = match errs {
        Ok(e) => e,
        Err(m) => return vec![CaseResult::failed(case, ORDER_FLOOR, m)],
    };
    let order = observed_order(hs, &errs);
    let table: Vec<String> = hs
        .iter()
        .zip(&errs)
        .map(|(h, e)| format!("h={h:.4e}: |λh-k²|/k²={e:.3e}"))
        .collect();
    // The error metric is the shortfall of the observed order below its floor (0 = meets it).
    let mut r = CaseResult::new(
        case,
        (ORDER_FLOOR - order).max(0.0),
        0.0,
        format!(
            "observed order {order:.3} (floor {ORDER_FLOOR}); {}",
            table.join("; ")
        ),
    );
    r.passed = order >= ORDER_FLOOR;
    vec![r]
}

fn resolutions(quick: bool, base: &[usize]) -> Vec<usize> {
    if quick {
        base[..3].to_vec()
    } else {
        base.to_vec()
    }
}

/// Tets: a bar [0, L] × [0, L/8]² with insulated faces, mode cos(π x/L).
pub fn heat_tet(quick: bool) -> Vec<CaseResult> {
    let l = 0.1;
    let k = PI / l;
    let ns = resolutions(quick, &[8, 16, 32, 64]);
    let hs: Vec<f64> = ns.iter().map(|&n| l / n as f64).collect();
    let errs = ns
        .iter()
        .map(|&n| {
            let mut c = common::complex(Domain::OPEN);
            let h = l / n as f64;
            build::add_tet_block(
                &mut c,
                DVec3::ZERO,
                DVec3::new(l, l / 8.0, l / 8.0),
                [n, 2, 2],
                [false; 3],
                attr(RHO, h),
                &|_| true,
            );
            let sim =
                common::simulation(c, newtonian(1.0, RHO, KAPPA), vec![], common::settings(1.0));
            eigen_error(sim, k * k, &|x| (k * x.x).cos())
        })
        .collect();
    report("heat-tet", &hs, errs)
}

/// Triangles: a periodic square sheet, in-plane mode cos(2π x/L).
pub fn heat_sheet(quick: bool) -> Vec<CaseResult> {
    let l = 0.1;
    let k = 2.0 * PI / l;
    let ns = resolutions(quick, &[8, 16, 32, 64]);
    let hs: Vec<f64> = ns.iter().map(|&n| l / n as f64).collect();
    let errs = ns
        .iter()
        .map(|&n| {
            let mut c = common::complex(Domain {
                period: [l, l, 0.0],
            });
            build::add_sheet(
                &mut c,
                DVec3::ZERO,
                DVec3::new(l, 0.0, 0.0),
                DVec3::new(0.0, l, 0.0),
                [n, n],
                [true, true],
                1e-3,
                attr(RHO, l / n as f64),
            );
            let sim =
                common::simulation(c, newtonian(1.0, RHO, KAPPA), vec![], common::settings(1.0));
            eigen_error(sim, k * k, &|x| (k * x.x).cos())
        })
        .collect();
    report("heat-sheet", &hs, errs)
}

/// Segments: a closed ring of radius R, mode cos θ (k = 1/R along the arc).
pub fn heat_filament(quick: bool) -> Vec<CaseResult> {
    let r = 0.05;
    let k = 1.0 / r;
    let ns = resolutions(quick, &[16, 32, 64, 128]);
    let hs: Vec<f64> = ns.iter().map(|&n| 2.0 * PI * r / n as f64).collect();
    let errs = ns
        .iter()
        .map(|&n| {
            let mut c = common::complex(Domain::OPEN);
            // Polyline of many points on the circle, resampled to n segments.
            let pts: Vec<DVec3> = (0..n)
                .map(|j| {
                    let t = 2.0 * PI * j as f64 / n as f64;
                    DVec3::new(r * t.cos(), r * t.sin(), 0.0)
                })
                .collect();
            build::add_filament(
                &mut c,
                &pts,
                n,
                1e-3,
                true,
                attr(RHO, 2.0 * PI * r / n as f64),
            );
            let sim =
                common::simulation(c, newtonian(1.0, RHO, KAPPA), vec![], common::settings(1.0));
            eigen_error(sim, k * k, &|x| x.y.atan2(x.x).cos())
        })
        .collect();
    report("heat-filament", &hs, errs)
}
