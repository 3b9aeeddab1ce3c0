//! Viscous drop spreading on the canvas (Huppert 1982; docs/verification.md, `huppert`).
//!
//! A Newtonian puddle on a no-slip plane, started *on* the similarity solution
//! h(r, t0) = (V/r_N²)(4/(3π))(1 − r²/r_N²)^(1/3) with r_N(t0) = R0, is run while the fixed
//! topology allows (up to 8 t0, or until a tet has lost 80 % of its volume). The front radius follows from
//! the centre height, r_N = (4V/(3π h(0,t)))^(1/2) (the centre is far from the contact-line
//! mesh, which a fixed Lagrangian topology resolves poorly); a least-squares fit of
//! log r_N against log t over the window gives the exponent (1/8 ± 0.01), and the prefactor
//! c of r_N = c (g V³ t/(3ν))^(1/8) fitted with the exponent held at 1/8 must be within 5 %
//! of 0.8939. The outermost particle radius is reported alongside.

use glam::DVec3;

use super::CaseResult;
use super::common::{self, attr, fit_line, newtonian};
use super::film::canvas;
use crate::complex::Domain;
use crate::contact::Solid;
use crate::scene::build;

const RHO: f64 = 1000.0;
const MU: f64 = 10.0;
const G: f64 = 9.81;
const PREFACTOR: f64 = 0.8939;

/// One Huppert run's results.
#[derive(Clone, Debug)]
pub struct HuppertRun {
    /// Fitted exponent of r_N(t) (1/8 expected).
    pub exponent: f64,
    /// Fitted prefactor (0.8939 expected).
    pub prefactor: f64,
    /// What was measured, in words.
    pub detail: String,
    /// Relative volume drift over the run.
    pub volume_drift: f64,
    /// Where the run ended, t/t0 (it starts at 1).
    pub end: f64,
    /// Cost.
    pub figures: super::common::RunFigures,
}

/// The puddle's radius R0 at t0 (m).
const R0: f64 = 0.02;
/// The puddle's centre height at t0 (m).
const H0: f64 = 2e-3;
/// The similarity profile's rim has zero height; it is clamped to this fraction of H0 so
/// rim tets are not slivers (a blunt front, which the fit window starts after).
const RIM_CLAMP: f64 = 0.3;

/// The puddle's volume V and its similarity time t0 (r_N(t0) = r0), centre height H0.
fn scale_of(r0: f64) -> (f64, f64) {
    let v = 3.0 * std::f64::consts::PI * r0 * r0 * H0 / 4.0;
    let t0 = 3.0 * (MU / RHO) * (r0 / PREFACTOR).powi(8) / (G * v.powi(3));
    (v, t0)
}

/// The similarity profile of radius `r0` and centre height H0.
fn profile_of(r0: f64) -> impl Fn(f64) -> f64 {
    move |r: f64| H0 * (1.0 - (r / r0).powi(2)).max(0.0).powf(1.0 / 3.0)
}

/// The Huppert scene: a puddle of radius R0 on the similarity profile at `t = t0`, and
/// `t0` itself. With `cfl = None` Δt is capped at t0/50; with `Some(c)` at `t_factor · t0`.
pub fn huppert_simulation(
    cells: usize,
    layers: usize,
    t_factor: f64,
    cfl: Option<f64>,
    remesh: Option<crate::mesh::RemeshSettings>,
) -> (crate::step::Simulation, f64) {
    let mut c = common::complex(Domain::OPEN);
    let dx = 2.0 * R0 / cells as f64;
    build::add_tet_puddle(
        &mut c,
        R0,
        cells,
        layers,
        &profile_of(R0),
        RIM_CLAMP * H0,
        attr(RHO, crate::scene::spec::LATTICE_H * dx),
    );
    puddle_simulation(c, 1e-6 * dx, vec![canvas()], t_factor, cfl, remesh, R0)
}

/// The whole puddle of radius `r0` (centre height H0), `layers` layers of H0/`layers` at
/// the centre on columns `stretch` times as wide, with no symmetry planes, on a canvas of
/// Navier slip length `slip` (m; [`Solid::with_navier_slip`]) when given, else no-slip.
/// Remeshing, if on, measures in the meshing space (1, 1, `stretch`) (see
/// [`crate::mesh::RemeshSettings::metric`]), where these cells are cubes.
pub fn huppert_disk_simulation_slip(
    r0: f64,
    layers: usize,
    stretch: f64,
    remesh: Option<crate::mesh::RemeshSettings>,
    slip: Option<f64>,
) -> (crate::step::Simulation, f64) {
    let mut c = common::complex(Domain::OPEN);
    let dz = H0 / layers as f64;
    let dx = stretch * dz;
    let cells = 2 * (r0 / dx).ceil() as usize;
    let remesh = remesh.map(|r| crate::mesh::RemeshSettings {
        metric: DVec3::new(1.0, 1.0, stretch),
        ..r
    });
    build::add_tet_puddle(
        &mut c,
        cells as f64 * dx / 2.0,
        cells,
        layers,
        &profile_of(r0),
        RIM_CLAMP * H0,
        attr(RHO, crate::scene::spec::LATTICE_H * dx),
    );
    let floor = match slip {
        Some(l) => canvas().with_navier_slip(l),
        None => canvas(),
    };
    puddle_simulation(c, PUSHED_MARGIN * dz, vec![floor], 8.0, None, remesh, r0)
}

/// Contact margin, as a fraction of the cell size, of the puddles that remesh. A particle pushed back out of a solid (the canvas, under a remeshed rim;
/// a plane) sits `contact::SURFACE_EPSILON` = 1e-9 m off it, above the fixed-topology
/// margin of 1e-6 dx (5e-10 m at 0.5 mm cells): it would be free the next step and fall in
/// again every step.
const PUSHED_MARGIN: f64 = 1e-3;

#[allow(clippy::too_many_arguments)]
fn puddle_simulation(
    c: crate::complex::Complex,
    margin: f64,
    solids: Vec<Solid>,
    t_factor: f64,
    cfl: Option<f64>,
    remesh: Option<crate::mesh::RemeshSettings>,
    r0: f64,
) -> (crate::step::Simulation, f64) {
    let (_, t0) = scale_of(r0);
    let mut m = newtonian(MU, RHO, 0.0);
    m.friction = 1e6;
    let mut s = common::settings(match cfl {
        None => t0 / 50.0,
        Some(_) => t_factor * t0,
    });
    s.gravity = DVec3::new(0.0, 0.0, -G);
    s.cfl = cfl.unwrap_or(0.5);
    s.contact.margin = margin;
    s.contact.mu_ref = 1e-3;
    s.solver.relative_tolerance = 1e-9;
    s.remesh = remesh;
    let mut sim = common::simulation(c, m, solids, s);
    sim.time = t0;
    (sim, t0)
}

/// Runs the case on `cells` columns per diameter and `layers` layers, to `t_factor` t0.
/// With `cfl = None` Δt is t0/50 (the verification setting); with `Some(c)` the first step,
/// from rest, is t0/50 and the CFL condition `c · h / max|v|` alone sets the rest.
pub fn run_huppert(
    cells: usize,
    layers: usize,
    t_factor: f64,
    cfl: Option<f64>,
) -> Result<HuppertRun, String> {
    let (sim, t0) = huppert_simulation(cells, layers, t_factor, cfl, None);
    run_puddle(sim, t0, t_factor, true)
}

/// Steps a puddle scene from t0 to `t_factor` t0 and fits the spreading law; with
/// `stop_on_quality` the run ends when a tet has lost 80 % of its volume (fixed topology).
fn run_puddle(
    sim: crate::step::Simulation,
    t0: f64,
    t_factor: f64,
    stop_on_quality: bool,
) -> Result<HuppertRun, String> {
    run_puddle_growing(sim, t0, t_factor, stop_on_quality, None)
}

/// [`run_puddle`]; with `grow_stretch = Some(s0)` the meshing metric's vertical stretch
/// follows the film's thinning, s0 (t/t0)^(1/4) (the centre height goes as t^(−1/4)), so
/// the remesher keeps the number of layers instead of letting them thin with the puddle.
fn run_puddle_growing(
    mut sim: crate::step::Simulation,
    t0: f64,
    t_factor: f64,
    stop_on_quality: bool,
    grow_stretch: Option<f64>,
) -> Result<HuppertRun, String> {
    let nu = MU / RHO;
    let v0 = sim.volume().map_err(|e| e.to_string())?;
    let volume = v0;
    let mut ts = Vec::new();
    let mut rs = Vec::new();
    let mut front = Vec::new();
    let t_end = t_factor * t0;
    let vol_init: Vec<f64> = (0..sim.complex.tets.len())
        .map(|t| sim.complex.tet_signed_volume(t))
        .collect();
    // Time is counted from the similarity origin: the run starts at t = t0. It stops at
    // t_end, or when the worst tet has lost 80 % of its volume (the fixed topology's limit,
    // before an element inverts).
    let mut quality = 1.0;
    let clock = std::time::Instant::now();
    let mut first = true;
    while sim.time < t_end * (1.0 - 1e-12) && quality > 0.2 {
        let limit = if first {
            (t_end - sim.time).min(t0 / 50.0)
        } else {
            t_end - sim.time
        };
        first = false;
        if let (Some(s0), Some(r)) = (grow_stretch, sim.settings.remesh.as_mut()) {
            r.metric.z = s0 * (sim.time / t0).powf(0.25);
        }
        sim.step(limit).map_err(|e| e.to_string())?;
        let p = &sim.complex.particles;
        let hc = p.x.iter().map(|x| x.z).fold(0.0, f64::max);
        ts.push(sim.time);
        rs.push((4.0 * volume / (3.0 * std::f64::consts::PI * hc)).sqrt());
        front.push(
            p.x.iter()
                .map(|x| (x.x * x.x + x.y * x.y).sqrt())
                .fold(0.0, f64::max),
        );
        if stop_on_quality {
            quality = (0..sim.complex.tets.len())
                .map(|t| sim.complex.tet_signed_volume(t) / vol_init[t])
                .fold(f64::INFINITY, f64::min);
        }
    }
    let figures = super::common::RunFigures::collect(&sim, clock.elapsed().as_secs_f64());
    let samples = ts.len();
    if samples < 8 || ts[samples - 1] < 1.5 * t0 {
        return Err(format!(
            "the fixed topology allowed only t = {t0:.1}..{:.1} s ({samples} steps) before a tet lost 80 % of its volume: too short a window to fit",
            ts.last().copied().unwrap_or(t0)
        ));
    }
    let v1 = sim.volume().map_err(|e| e.to_string())?;
    // Fit over the later half of the window in log time (after the transient from the
    // clamped rim).
    let t_mid = (t0 * ts[samples - 1]).sqrt();
    let skip = ts
        .iter()
        .position(|&t| t >= t_mid)
        .unwrap_or(0)
        .min(samples - 4);
    let lt: Vec<f64> = ts[skip..].iter().map(|t| t.ln()).collect();
    let lr: Vec<f64> = rs[skip..].iter().map(|r| r.ln()).collect();
    let (exponent, _) = fit_line(&lt, &lr);
    let scale = |t: f64| (G * volume.powi(3) * t / (3.0 * nu)).powf(0.125);
    let prefactor = (ts[skip..]
        .iter()
        .zip(&rs[skip..])
        .map(|(&t, &r)| (r / scale(t)).ln())
        .sum::<f64>()
        / (samples - skip) as f64)
        .exp();
    let detail = format!(
        "{} particles, {} tets, {} steps, fitted over t = {:.1}..{:.1} s (run t0 = {t0:.1} s to {:.2} t0; worst tet volume ratio {quality:.2}): r_N {:.4e} → {:.4e} m (front particle {:.4e} → {:.4e} m); exponent {:.4} (1/8), prefactor {:.4} ({PREFACTOR}); volume drift {:.2e}",
        sim.complex.particles.len(),
        sim.complex.tets.len(),
        sim.step_index,
        ts[skip],
        ts[samples - 1],
        ts[samples - 1] / t0,
        rs[skip],
        rs[samples - 1],
        front[skip],
        front[samples - 1],
        exponent,
        prefactor,
        (v1 - v0).abs() / v0
    );
    Ok(HuppertRun {
        exponent,
        prefactor,
        detail,
        volume_drift: (v1 - v0).abs() / v0,
        end: ts[samples - 1] / t0,
        figures,
    })
}

/// Layers of the `huppert-remeshed` puddle at its centre.
pub const REMESHED_LAYERS: usize = 12;
/// How many times wider than its layers the `huppert-remeshed` puddle's columns are at t0
/// (its meshing metric's vertical stretch, grown as (t/t0)^(1/4) through the run).
pub const REMESHED_STRETCH: f64 = 32.0;
/// The `huppert-remeshed` canvas's Navier slip length (m), 0.5–0.8 % of the centre height.
/// On a no-slip canvas the contact line cannot move at all: the front rolls over it into an
/// overhang whose nose does not come down at this resolution, and the remeshed rim breaks
/// into sheets by 2 t0. With this slip the bottom particles slide and the contact line
/// follows the front. Its own effect on the spreading law, from the axisymmetric
/// lubrication equation h_t = (ρg/3μ) r⁻¹ ∂_r[r (h³ + 3ℓh²) ∂_r h] started on the same
/// similarity profile: exponent +0.0014, prefactor +0.2 % over 2.2–5 t0.
pub const REMESHED_SLIP: f64 = 1e-5;
/// How far the `huppert-remeshed` run goes (t/t0; it starts at 1).
pub const REMESHED_END: f64 = 5.0;

/// The remesher settings of `huppert-remeshed`: no altitude flattening (`c_flat` 0; the
/// whole puddle is a thin layer, and its rim tets are meant to stay tets), tets flattened
/// only below 0.3° (in the meshing space), and flat tets within the volume collapsed rather
/// than left as sheets ([`crate::mesh::RemeshSettings::collapse_embedded_slivers`]).
pub fn remeshed_settings() -> crate::mesh::RemeshSettings {
    crate::mesh::RemeshSettings {
        c_flat: 0.0,
        min_dihedral_deg: 0.3,
        collapse_embedded_slivers: true,
        ..Default::default()
    }
}

/// The `huppert-remeshed` run: the whole puddle of radius R0 on `layers` layers, columns
/// [`REMESHED_STRETCH`] times wider, on a canvas of slip length `slip`, remeshed with
/// [`remeshed_settings`] and the growing stretch, to `t_factor` t0.
pub fn run_huppert_remeshed_disk(
    layers: usize,
    t_factor: f64,
    slip: Option<f64>,
) -> Result<HuppertRun, String> {
    let (sim, t0) = huppert_disk_simulation_slip(
        R0,
        layers,
        REMESHED_STRETCH,
        Some(remeshed_settings()),
        slip,
    );
    run_puddle_growing(sim, t0, t_factor, false, Some(REMESHED_STRETCH))
}

/// The same puddle on its fixed topology, run until a tet has lost 80 % of its volume
/// (the `huppert` rule); its `end` is how far the fixed topology allows.
pub fn fixed_topology_run(layers: usize, slip: Option<f64>) -> Result<HuppertRun, String> {
    let (sim, t0) = huppert_disk_simulation_slip(R0, layers, REMESHED_STRETCH, None, slip);
    run_puddle(sim, t0, 8.0, true)
}

/// `huppert-remeshed`: the Huppert puddle with adaptive remeshing, run four times longer
/// (from t0) than its fixed topology allows, fitted like `huppert` over the later half of
/// the run in log time.
pub fn huppert_remeshed(_quick: bool) -> Vec<CaseResult> {
    // The baseline is the Huppert problem as posed, on a no-slip canvas: the same puddle on
    // its fixed topology. (With the slip it runs on, but its spreading exponent climbs to
    // 0.136 over 2.2–5 t0 as its coarse rim slides away; see docs/verification.md.)
    let runs = || -> Result<(f64, HuppertRun), String> {
        let fixed = fixed_topology_run(REMESHED_LAYERS, None)?;
        let run = run_huppert_remeshed_disk(REMESHED_LAYERS, REMESHED_END, Some(REMESHED_SLIP))?;
        Ok((fixed.end, run))
    };
    match runs() {
        Ok((fixed_end, run)) => {
            let ratio = (run.end - 1.0) / (fixed_end - 1.0);
            vec![
                CaseResult::new(
                    "huppert-remeshed/duration",
                    4.0 / ratio,
                    1.0,
                    format!(
                        "ran to {:.2} t0; on its fixed topology (no-slip canvas) the puddle stopped at {fixed_end:.2} t0, when a tet had lost 80 % of its volume: {ratio:.1} times as long (at least 4)",
                        run.end
                    ),
                ),
                CaseResult::new(
                    "huppert-remeshed/volume",
                    run.volume_drift,
                    1e-3,
                    format!("volume drift {:.3e} over the run", run.volume_drift),
                ),
                CaseResult::new(
                    "huppert-remeshed/exponent",
                    (run.exponent - 0.125).abs(),
                    0.01,
                    run.detail.clone(),
                ),
                CaseResult::new(
                    "huppert-remeshed/prefactor",
                    (run.prefactor / PREFACTOR - 1.0).abs(),
                    0.05,
                    format!("prefactor {:.4} vs {PREFACTOR}", run.prefactor),
                ),
            ]
        }
        Err(m) => vec![CaseResult::failed("huppert-remeshed", 0.01, m)],
    }
}

/// `huppert`.
pub fn huppert(quick: bool) -> Vec<CaseResult> {
    // The puddle is 20 times wider than it is high and the lubrication flow lives in z:
    // vertical resolution is what converges the spreading rate (8 cells: exponent 0.116,
    // 0.118, 0.121, 0.121, 0.121 at 4, 8, 12, 16, 24 layers), horizontal barely matters.
    let (cells, layers) = if quick { (8, 12) } else { (8, 24) };
    match run_huppert(cells, layers, 8.0, None) {
        Ok(HuppertRun {
            exponent: e,
            prefactor: c,
            detail,
            volume_drift,
            ..
        }) => vec![
            CaseResult::new(
                "huppert/volume",
                volume_drift,
                1e-3,
                format!("volume drift {volume_drift:.3e} over the run"),
            ),
            CaseResult::new("huppert/exponent", (e - 0.125).abs(), 0.01, detail.clone()),
            CaseResult::new(
                "huppert/prefactor",
                (c / PREFACTOR - 1.0).abs(),
                0.05,
                format!("prefactor {c:.4} vs {PREFACTOR}"),
            ),
        ],
        Err(m) => vec![CaseResult::failed("huppert", 0.01, m)],
    }
}
