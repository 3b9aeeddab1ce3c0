//! Extensional viscosity of filaments and sheets (docs/verification.md, Trouton cases).
//!
//! Two measurements per codimension:
//! 1. **Trouton ratio.** Start from uniform extension (filament u = ε̇ x; sheet
//!    u = (ε̇x, −ε̇y/2, 0), free lateral contraction) and take one small step. The kinetic
//!    energy the step dissipates, per unit time, is ∫σ:D dV, which for a 3-D Newtonian fluid
//!    is 3 μ ε̇² V in both cases (filament: σ_axial = 3μ ε̇; sheet: N = 2μh(D + tr D I)).
//!    The ratio P/(μ ε̇² V) must be 3 ± 0.15. A scheme that forbids thinning, or ignores the
//!    normal strain rate thinning implies, gives 1 or 2.
//! 2. **Thinning rate.** A low-viscosity filament (sheet) stretched ballistically must thin as
//!    3-D incompressibility implies: filament λ = λ0 (1 + ε̇t)^(−1/2), sheet (planar extension)
//!    λ = λ0/(1 + ε̇t). The mean thinning rate must be within 5 %.

use glam::DVec3;

use super::CaseResult;
use super::common::{self, attr, newtonian};
use crate::complex::Domain;
use crate::scene::build;
use crate::step::Simulation;

const RHO: f64 = 1000.0;
const RATIO_TOL: f64 = 0.15;
const THINNING_TOL: f64 = 0.05;

fn dissipation_ratio(
    mut sim: Simulation,
    mu: f64,
    rate: f64,
    dt: f64,
) -> Result<(f64, f64), String> {
    let volume = sim.volume().map_err(|e| e.to_string())?;
    let ke0 = sim.complex.particles.kinetic_energy();
    let taken = sim.step(dt).map_err(|e| e.to_string())?;
    let ke1 = sim.complex.particles.kinetic_energy();
    let power = (ke0 - ke1) / taken;
    Ok((power / (mu * rate * rate * volume), volume))
}

fn filament(n: usize, length: f64, diameter: f64, mu: f64, rate: f64) -> Simulation {
    let mut c = common::complex(Domain::OPEN);
    let pts = [
        DVec3::new(-length / 2.0, 0.0, 0.0),
        DVec3::new(length / 2.0, 0.0, 0.0),
    ];
    build::add_filament(
        &mut c,
        &pts,
        n,
        diameter,
        false,
        attr(RHO, length / n as f64),
    );
    for (v, x) in c.particles.v.iter_mut().zip(&c.particles.x) {
        *v = DVec3::new(rate * x.x, 0.0, 0.0);
    }
    common::simulation(c, newtonian(mu, RHO, 0.0), vec![], common::settings(1.0))
}

fn sheet(
    n: usize,
    side: f64,
    thickness: f64,
    mu: f64,
    velocity: &dyn Fn(DVec3) -> DVec3,
) -> Simulation {
    let mut c = common::complex(Domain::OPEN);
    build::add_sheet(
        &mut c,
        DVec3::new(-side / 2.0, -side / 2.0, 0.0),
        DVec3::new(side, 0.0, 0.0),
        DVec3::new(0.0, side, 0.0),
        [n, n],
        [false, false],
        thickness,
        attr(RHO, side / n as f64),
    );
    for (v, x) in c.particles.v.iter_mut().zip(&c.particles.x) {
        *v = velocity(*x);
    }
    common::simulation(c, newtonian(mu, RHO, 0.0), vec![], common::settings(1.0))
}

/// Index of the particle nearest the origin.
fn middle(sim: &Simulation) -> usize {
    let x = &sim.complex.particles.x;
    (0..x.len())
        .min_by(|&a, &b| x[a].length().total_cmp(&x[b].length()))
        .unwrap_or(0)
}

/// Runs ballistic stretching for `steps` steps of `dt`, returns (time, λ_mid/λ0, relative
/// volume drift).
fn stretch(mut sim: Simulation, steps: usize, dt: f64) -> Result<(f64, f64, f64), String> {
    let mid = middle(&sim);
    let l0 = sim.complex.particles.thickness[mid];
    let v0 = sim.volume().map_err(|e| e.to_string())?;
    let mut t = 0.0;
    for _ in 0..steps {
        t += sim.step(dt).map_err(|e| e.to_string())?;
    }
    let v1 = sim.volume().map_err(|e| e.to_string())?;
    Ok((
        t,
        sim.complex.particles.thickness[mid] / l0,
        (v1 - v0).abs() / v0,
    ))
}

fn results(
    case: &str,
    ratio: Result<(f64, f64), String>,
    thinning: Result<(f64, f64, f64), String>,
    expected: &dyn Fn(f64) -> f64,
    rate: f64,
) -> Vec<CaseResult> {
    let mut out = Vec::new();
    match ratio {
        Ok((r, v)) => out.push(CaseResult::new(
            &format!("{case}/ratio"),
            (r - 3.0).abs(),
            RATIO_TOL,
            format!("extensional/shear viscosity ratio {r:.4} (expected 3), volume {v:.3e} m³"),
        )),
        Err(m) => out.push(CaseResult::failed(&format!("{case}/ratio"), RATIO_TOL, m)),
    }
    match thinning {
        Ok((t, measured, drift)) => {
            out.push(CaseResult::new(
                &format!("{case}/volume"),
                drift,
                1e-3,
                format!("volume drift {drift:.3e} over the stretching run"),
            ));
            let exact = expected(t);
            let got_rate = -measured.ln() / t;
            let exact_rate = -exact.ln() / t;
            out.push(CaseResult::new(
                &format!("{case}/thinning"),
                (got_rate / exact_rate - 1.0).abs(),
                THINNING_TOL,
                format!(
                    "after t={t:.3} s at ε̇0={rate} 1/s: λ/λ0 = {measured:.4} (exact {exact:.4}); mean thinning rate {got_rate:.4} vs {exact_rate:.4} 1/s"
                ),
            ));
        }
        Err(m) => out.push(CaseResult::failed(
            &format!("{case}/thinning"),
            THINNING_TOL,
            m,
        )),
    }
    out
}

/// `trouton-filament`.
pub fn trouton_filament(quick: bool) -> Vec<CaseResult> {
    let n = if quick { 32 } else { 128 };
    let (length, d, mu, rate) = (0.1, 2e-3, 10.0, 1.0);
    let h = length / n as f64;
    let dt = 1e-3 * RHO * h * h / mu;
    let ratio = dissipation_ratio(filament(n, length, d, mu, rate), mu, rate, dt);
    let thin = stretch(
        filament(n, length, d, 1e-3, rate),
        if quick { 50 } else { 200 },
        1.0 / if quick { 50.0 } else { 200.0 },
    );
    results(
        "trouton-filament",
        ratio,
        thin,
        &|t| (1.0 + rate * t).powf(-0.5),
        rate,
    )
}

/// `trouton-sheet`.
pub fn trouton_sheet(quick: bool) -> Vec<CaseResult> {
    let n = if quick { 16 } else { 48 };
    let (side, th, mu, rate) = (0.1, 1e-3, 10.0, 1.0);
    let h = side / n as f64;
    let dt = 1e-3 * RHO * h * h / mu;
    let ratio = dissipation_ratio(
        sheet(n, side, th, mu, &|x| {
            DVec3::new(rate * x.x, -0.5 * rate * x.y, 0.0)
        }),
        mu,
        rate,
        dt,
    );
    let steps = if quick { 50 } else { 200 };
    let thin = stretch(
        sheet(n, side, th, 1e-3, &|x| DVec3::new(rate * x.x, 0.0, 0.0)),
        steps,
        1.0 / steps as f64,
    );
    results(
        "trouton-sheet",
        ratio,
        thin,
        &|t| 1.0 / (1.0 + rate * t),
        rate,
    )
}
