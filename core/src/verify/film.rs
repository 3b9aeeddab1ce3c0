//! Steady films down an incline (docs/verification.md, film cases): a periodic layer of tets
//! on a no-slip plane under tilted gravity, run to steady state; the particle velocities are
//! compared with the steady profile (Newtonian: Nusselt; Bingham: the Beverly–Tanner closed
//! form through [`super::profile`]; Carreau–Yasuda: the numerically integrated profile).
//! Relative L2 error floor 2 %.

use glam::DVec3;

use super::CaseResult;
use super::common::{self, attr};
use super::profile::{film_profile, interpolate};
use crate::complex::Domain;
use crate::contact::{Solid, SolidShape};
use crate::rheology::{Material, ViscosityLaw};
use crate::scene::build;

const RHO: f64 = 1000.0;
const H: f64 = 0.01;
const THETA: f64 = std::f64::consts::FRAC_PI_6;
const G: f64 = 9.81;
const TOL: f64 = 0.02;

/// The canvas: the plane z = 0, fluid above.
pub fn canvas() -> Solid {
    Solid::new(
        "canvas",
        SolidShape::Plane {
            normal: DVec3::Z,
            offset: 0.0,
        },
    )
}

/// One film run's results.
#[derive(Clone, Debug)]
pub struct FilmRun {
    /// Relative L2 error of the particle velocities against the steady profile.
    pub error: f64,
    /// Relative volume drift over the run.
    pub volume_drift: f64,
    /// What was measured, in words.
    pub detail: String,
    /// Cost.
    pub figures: super::common::RunFigures,
}

/// Runs a film with the given law from rest to 8 viscous times `ρh²/μ`. With `cfl = None`
/// the step is a tenth of the viscous time; with `Some(c)` it is the CFL step
/// `c · h / max|v|` (the first step, from rest, a tenth of the viscous time).
pub fn run_film(
    law: ViscosityLaw,
    nz: usize,
    viscous_time: f64,
    cfl: Option<f64>,
) -> Result<FilmRun, String> {
    run_film_on(law, nz, viscous_time, cfl, None)
}

/// [`run_film`] on a canvas of Navier slip length `slip` (m) when given
/// ([`Solid::with_navier_slip`]): the steady profile is the no-slip one plus the wall's slip
/// speed u_s = τ_w ℓ/μ_w, τ_w = ρ g sin θ H the wall shear stress and μ_w the viscosity
/// at that stress.
pub fn run_film_on(
    law: ViscosityLaw,
    nz: usize,
    viscous_time: f64,
    cfl: Option<f64>,
    slip: Option<f64>,
) -> Result<FilmRun, String> {
    let cells_xy = 3;
    let dx = H / nz as f64;
    let lx = cells_xy as f64 * dx;
    let mut c = common::complex(Domain {
        period: [lx, lx, 0.0],
    });
    build::add_tet_block(
        &mut c,
        DVec3::ZERO,
        DVec3::new(lx, lx, H),
        [cells_xy, cells_xy, nz],
        [true, true, false],
        attr(RHO, dx),
        &|_| true,
    );
    let mut m = Material::new("film", RHO, law.clone());
    m.friction = 1e6;
    let mut s = match cfl {
        None => common::settings(viscous_time / 10.0),
        Some(c) => {
            let mut s = common::settings(8.0 * viscous_time);
            s.cfl = c;
            s
        }
    };
    s.gravity = DVec3::new(G * THETA.sin(), 0.0, -G * THETA.cos());
    s.contact.margin = 1e-6 * dx;
    s.contact.mu_ref = 1e-3;
    let floor = match slip {
        Some(l) => canvas().with_navier_slip(l),
        None => canvas(),
    };
    let mut sim = common::simulation(c, m, vec![floor], s);
    let v0 = sim.volume().map_err(|e| e.to_string())?;
    let t_end = 8.0 * viscous_time;
    let clock = std::time::Instant::now();
    // With a CFL number the first step, from rest, is a tenth of the viscous time; after
    // that the CFL condition alone sets Δt.
    let mut first = cfl.is_some();
    while sim.time < t_end * (1.0 - 1e-12) {
        let left = t_end - sim.time;
        let limit = if first {
            left.min(viscous_time / 10.0)
        } else {
            left
        };
        first = false;
        sim.step(limit).map_err(|e| e.to_string())?;
    }
    let figures = super::common::RunFigures::collect(&sim, clock.elapsed().as_secs_f64());
    let v1 = sim.volume().map_err(|e| e.to_string())?;
    let gs = RHO * G * THETA.sin();
    let mut profile = film_profile(&law, gs, H, 20_000);
    if let Some(l) = slip {
        let tau_w = gs * H;
        let mu_w = tau_w / super::profile::shear_rate_for_stress(&law, tau_w);
        let u_s = tau_w * l / mu_w;
        profile.iter_mut().for_each(|u| *u += u_s);
    }
    let (mut num, mut den) = (0.0, 0.0);
    let mut max_vz: f64 = 0.0;
    for (x, v) in sim.complex.particles.x.iter().zip(&sim.complex.particles.v) {
        let exact = interpolate(&profile, H, x.z);
        num += (v.x - exact).powi(2);
        den += exact * exact;
        max_vz = max_vz.max(v.z.abs());
    }
    let err = (num / den).sqrt();
    let drift = (v1 - v0).abs() / v0;
    Ok(FilmRun {
        error: err,
        volume_drift: drift,
        figures,
        detail: format!(
            "{nz} layers, {} particles, {} steps to t={:.4} s: L2 error {:.3e}, surface speed {:.4e} m/s (exact {:.4e}), max |v_z| {:.2e} m/s, volume drift {:.2e}",
            sim.complex.particles.len(),
            sim.step_index,
            sim.time,
            err,
            sim.complex
                .particles
                .v
                .iter()
                .map(|v| v.x)
                .fold(0.0, f64::max),
            profile[profile.len() - 1],
            max_vz,
            drift
        ),
    })
}

fn case(name: &str, law: ViscosityLaw, quick: bool, mu_slow: f64) -> Vec<CaseResult> {
    case_on(name, law, quick, mu_slow, None)
}

fn case_on(
    name: &str,
    law: ViscosityLaw,
    quick: bool,
    mu_slow: f64,
    slip: Option<f64>,
) -> Vec<CaseResult> {
    let nz = if quick { 8 } else { 16 };
    match run_film_on(law, nz, RHO * H * H / mu_slow, None, slip) {
        Ok(FilmRun {
            error: err,
            volume_drift: drift,
            detail,
            ..
        }) => vec![
            CaseResult::new(name, err, TOL, detail),
            CaseResult::new(
                &format!("{name}/volume"),
                drift,
                1e-3,
                format!("volume drift {drift:.3e}"),
            ),
        ],
        Err(m) => vec![CaseResult::failed(name, TOL, m)],
    }
}

/// `film-newtonian`: Nusselt film, μ = 20 Pa·s.
pub fn film_newtonian(quick: bool) -> Vec<CaseResult> {
    case(
        "film-newtonian",
        ViscosityLaw::Newtonian { mu: 20.0 },
        quick,
        20.0,
    )
}

/// `film-slip`: the Nusselt film (μ = 20 Pa·s) on a Navier-slip canvas of slip length H/4,
/// which slides at u_s = ρ g sin θ H²/(4μ), half the no-slip film's surface speed, under the
/// parabola.
pub fn film_slip(quick: bool) -> Vec<CaseResult> {
    case_on(
        "film-slip",
        ViscosityLaw::Newtonian { mu: 20.0 },
        quick,
        20.0,
        Some(H / 4.0),
    )
}

/// `film-carreau`: a shear-thinning Carreau–Yasuda film (μ0 = 50, μ∞ = 2 Pa·s, Λ = 2 s,
/// α = 2, n = 0.4) whose wall shear rate lies in the thinning transition.
pub fn film_carreau(quick: bool) -> Vec<CaseResult> {
    let law = ViscosityLaw::CarreauYasuda {
        mu0: 50.0,
        mu_inf: 2.0,
        lambda: 2.0,
        alpha: 2.0,
        n: 0.4,
    };
    // The slowest relaxation is set by the smallest viscosity met in the film.
    let gs = RHO * G * THETA.sin();
    let mu_wall = gs * H / super::profile::shear_rate_for_stress(&law, gs * H);
    case("film-carreau", law, quick, mu_wall)
}

/// `film-bingham`: the paper's Beverly–Tanner model (q = 1, continuous τ0), yield surface at
/// mid-depth (μ0 = 200, μ∞ = 10 Pa·s).
pub fn film_bingham(quick: bool) -> Vec<CaseResult> {
    let (mu0, mu_inf) = (200.0, 10.0);
    let gs = RHO * G * THETA.sin();
    let sc = gs * H / 2.0 / mu0;
    let law = ViscosityLaw::Bingham {
        mu0,
        mu_inf,
        gamma_c: std::f64::consts::SQRT_2 * sc,
        q: 1.0,
        tau0: None,
    };
    case("film-bingham", law, quick, mu_inf)
}
