//! `friction-slide-stick` (paper §7, Fig. 4 top): the same glob on the same tilted canvas
//! slides when it is runny and sticks when it is viscous, because the Coulomb coefficient
//! against solids scales with the local viscosity, μ_f = clamp(μ_f0 · μ/μ_ref, 0, max)
//! (`crate::contact::friction_coefficient`).
//!
//! Set-up, SI units: a glob (dome of tets, `CanvasPaint::Glob`, radius R = 5 mm) on the
//! canvas plane z = 0; the canvas is tilted by θ = 30° by tilting gravity instead, g = 9.81 ·
//! (sin θ, 0, −cos θ) m/s² (equivalent and keeps the plane axis-aligned). The friction
//! settings are the scene defaults (μ_f0 = 0.5 from the material, μ_ref = 1 Pa·s, clamp
//! 1e6, contact margin 1e-3 h), so nothing is tuned to the case. Two presets (and a control)
//! run for the same time T; d is the centre of mass's displacement along the slope (+x).
//!
//! * **runny**, `water-like` (μ = 1e-3 Pa·s): μ_f = 5e-4 ≪ tan θ = 0.577. With Coulomb
//!   friction only, the centre of mass accelerates at g (sin θ − μ_f cos θ) whatever the glob
//!   does internally (the canvas's tangential force on it is friction alone, and it only
//!   removes μ_f times the normal impulse); viscous drag is internal and cannot slow the
//!   centre of mass. Expected d = ½ g (sin θ − μ_f cos θ) T² (0.99913 of the free slide).
//!   **Threshold: |d / that − 1| ≤ 0.1.** The 10 % allow the impulses of the glob's own
//!   collapse onto the canvas (its bottom particles approach the plane faster than gravity
//!   alone makes them, and friction acts on that extra normal impulse too); more than the
//!   expected slide would mean momentum from nowhere, so the bound is two-sided.
//! * **viscous**, `brush-paint` (Carreau–Yasuda, μ0 = 40, μ∞ = 2 Pa·s): μ_f = 0.5 · 40 = 20
//!   at rest and still 0.5 · 2 = 1 > tan θ at any shear rate, so every particle touching the
//!   canvas sticks (static friction: in one step gravity adds the tangential g sin θ Δt and
//!   the normal approach g cos θ Δt, and μ_f g cos θ Δt ≥ g sin θ Δt). The glob can then
//!   only creep: a film of thickness H stuck to an incline flows with mean velocity
//!   ū = ρ g sin θ H² / (3 μ). With H = R (the dome's top; its mean thickness is 2R/3) and
//!   μ = μ0 the creep is d_creep = ρ g sin θ R² T / (3 μ0). Corrections either way:
//!   lubrication theory over the dome's profile H(r) = √(R² − r²) gives 3/5 of it (the
//!   dome is not thin, so this underestimates), and shear thinning raises it — at the
//!   creep's shear rate γ̇ ≈ √2 · 2ū/R ≈ 0.6 1/s (paper convention), μ = μ∞ + (μ0 − μ∞)
//!   (1 + Λγ̇)^(n−1) ≈ 31 Pa·s, a factor ≈ 1.3. **Threshold: d ≤ 3 d_creep** (≈ 0.06 R):
//!   sliding as a block would give the free slide instead, ~80 times that bound. The runs
//!   measure 0.9 d_creep.
//!
//! * **control**, `brush-paint` on a frictionless canvas (the solid's friction scale 0): the
//!   same viscous glob must slide like the runny one (|d / (½ g sin θ T²) − 1| ≤ 0.1),
//!   which shows that the viscosity-scaled friction, not the viscosity itself (an internal
//!   force, which cannot move the centre of mass), is what holds the viscous glob.
//!
//! Also reported: mass (exact), the relative volume drift |Σ W_n − V₀| / V₀ of each run, and
//! the mean slip along the slope of the particles that started on the canvas (the glob's
//! foot: 0 when it sticks, about d when it slides).
//!
//! Quick: T = 0.1 s; full: T = 0.2 s (free slide 24.5 mm and 98 mm); both with 8 lattice
//! cells per diameter (265 particles). The runny glob collapses, as inviscid fluid must,
//! into a pancake that spreads over ±3 cm (quick) or ±6 cm (full) while it slides, its top
//! 0.2 mm or 0.05 mm above the canvas; the fixed-topology lattice follows that at 8 cells,
//! but at 10 and 12 cells one rim tet inverts (t = 0.046 s and 0.025 s), and with adaptive
//! remeshing the inversion guard shrinks Δt to ~1e-5 s and the pressure solve meets a
//! non-finite value at t = 0.036 s. The final height of each glob is in the detail.

use std::path::Path;

use glam::DVec3;

use super::CaseResult;
use super::common;
use super::film::canvas;
use crate::complex::Domain;
use crate::rheology::{self, Material};
use crate::scene::build::ShapeAttributes;
use crate::scene::canvas_paint::{CanvasPaint, add_canvas_paint};
use crate::step::Simulation;

/// Tilt of the canvas (rad).
pub const THETA: f64 = std::f64::consts::FRAC_PI_6;
/// Glob radius (m).
pub const RADIUS: f64 = 0.005;
/// |g| (m/s²).
pub const G: f64 = 9.81;
/// Lattice cells across the glob's diameter (see the module docs for why not more).
pub const CELLS: usize = 8;

/// What one glob did.
#[derive(Clone, Debug)]
pub struct SlideRun {
    /// Centre-of-mass displacement along the slope (m).
    pub displacement: f64,
    /// Relative mass change.
    pub mass_error: f64,
    /// Relative volume drift at the end.
    pub volume_drift: f64,
    /// Highest particle above the canvas at the end (m).
    pub top: f64,
    /// Mean displacement along the slope of the particles that started on the canvas (m).
    pub base_slip: f64,
    /// Steps taken.
    pub steps: u64,
    /// Particles.
    pub particles: usize,
}

/// The tilted-canvas run of a glob of `material` (`cells` per diameter) for `t_end` s, the
/// canvas's friction scaled by `friction_scale` (1 = as the material says, 0 = none).
pub fn slide(
    material: Material,
    cells: usize,
    t_end: f64,
    friction_scale: f64,
) -> Result<SlideRun, String> {
    let mut c = common::complex(Domain::OPEN);
    let attr = ShapeAttributes {
        material: 0,
        density: material.density,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: 0.0,
    };
    let glob = CanvasPaint::Glob {
        center: [0.0, 0.0],
        radius: RADIUS,
        height: None,
        cells: Some(cells),
    };
    add_canvas_paint(&mut c, &glob, 0.0, attr, 1.0, Path::new("")).map_err(|e| e.to_string())?;
    let h = c.particles.length_scale[0];
    let mut s = common::settings(1e-3);
    s.gravity = G * DVec3::new(THETA.sin(), 0.0, -THETA.cos());
    s.cfl = 0.5;
    s.flip = 0.95;
    s.solver.relative_tolerance = 1e-8;
    // The scene defaults (`[simulation]`): nothing tuned for the case.
    s.contact.margin = 1e-3 * h;
    s.contact.mu_ref = 1.0;
    s.contact.max_friction = 1e6;
    let solid = canvas().with_friction_scale(friction_scale);
    let mut sim = Simulation::new(c, vec![material], vec![solid], s);
    let foot: Vec<usize> = (0..sim.complex.particles.len())
        .filter(|&i| sim.complex.particles.x[i].z == 0.0)
        .collect();
    let foot_x0: Vec<f64> = foot.iter().map(|&i| sim.complex.particles.x[i].x).collect();
    let com = |sim: &Simulation| {
        let p = &sim.complex.particles;
        p.x.iter().zip(&p.mass).map(|(x, m)| x.x * m).sum::<f64>() / p.total_mass()
    };
    let x0 = com(&sim);
    let m0 = sim.complex.particles.total_mass();
    let v0 = sim.volume().map_err(|e| e.to_string())?;
    while sim.time < t_end * (1.0 - 1e-12) {
        sim.step(t_end - sim.time).map_err(|e| e.to_string())?;
    }
    let v1 = sim.volume().map_err(|e| e.to_string())?;
    let base_slip = foot
        .iter()
        .zip(&foot_x0)
        .map(|(&i, x)| sim.complex.particles.x[i].x - x)
        .sum::<f64>()
        / foot.len().max(1) as f64;
    let top = sim
        .complex
        .particles
        .x
        .iter()
        .map(|x| x.z)
        .fold(0.0, f64::max);
    Ok(SlideRun {
        top,
        displacement: com(&sim) - x0,
        base_slip,
        mass_error: (sim.complex.particles.total_mass() - m0).abs() / m0,
        volume_drift: (v1 - v0).abs() / v0,
        steps: sim.step_index,
        particles: sim.complex.particles.len(),
    })
}

/// `friction-slide-stick`: see the module docs for the set-up and the thresholds.
pub fn case(quick: bool) -> Vec<CaseResult> {
    let (cells, t) = (CELLS, if quick { 0.1 } else { 0.2 });
    let runny = rheology::preset("water-like").expect("preset");
    let viscous = rheology::preset("brush-paint").expect("preset");
    let mu_f = (runny.friction * 1e-3).min(1e6);
    let coulomb = 0.5 * G * (THETA.sin() - mu_f * THETA.cos()) * t * t;
    let mu0 = 40.0;
    let creep = viscous.density * G * THETA.sin() * RADIUS * RADIUS * t / (3.0 * mu0);
    let mut out = Vec::new();
    let report = |r: &SlideRun, name: &str| {
        format!(
            "{name}: {} particles, {} steps to T = {t} s: centre of mass moved {:.4e} m down \
             the slope, foot slip {:.3e} m, top {:.2e} m above the canvas; mass change {:.1e}, \
             volume drift {:.2e}",
            r.particles, r.steps, r.displacement, r.base_slip, r.top, r.mass_error, r.volume_drift
        )
    };
    match slide(runny, cells, t, 1.0) {
        Ok(r) => {
            out.push(CaseResult::new(
                "friction-slide-stick/runny",
                (r.displacement / coulomb - 1.0).abs(),
                0.1,
                format!(
                    "{}; Coulomb slide ½ g (sin θ − μ_f cos θ) T² = {coulomb:.4e} m (μ_f = \
                     {mu_f:.1e}), moved {:.3} of it (0.9–1.1 required)",
                    report(&r, "water-like"),
                    r.displacement / coulomb
                ),
            ));
        }
        Err(m) => out.push(CaseResult::failed("friction-slide-stick/runny", 0.1, m)),
    }
    match slide(viscous.clone(), cells, t, 1.0) {
        Ok(r) => out.push(CaseResult::new(
            "friction-slide-stick/viscous",
            r.displacement.abs(),
            3.0 * creep,
            format!(
                "{}; creep bound ρ g sin θ R² T / (3 μ0) = {creep:.3e} m, moved {:.2} of it \
                 (≤ 3 required), {:.1e} of the free slide, {:.1e} R",
                report(&r, "brush-paint"),
                r.displacement / creep,
                r.displacement / (0.5 * G * THETA.sin() * t * t),
                r.displacement / RADIUS
            ),
        )),
        Err(m) => out.push(CaseResult::failed(
            "friction-slide-stick/viscous",
            3.0 * creep,
            m,
        )),
    }
    let free = 0.5 * G * THETA.sin() * t * t;
    match slide(viscous, cells, t, 0.0) {
        Ok(r) => {
            out.push(CaseResult::new(
                "friction-slide-stick/control",
                (r.displacement / free - 1.0).abs(),
                0.1,
                format!(
                    "{}; on a frictionless canvas: free slide ½ g sin θ T² = {free:.4e} m, moved \
                     {:.3} of it (0.9–1.1 required)",
                    report(&r, "brush-paint"),
                    r.displacement / free
                ),
            ));
        }
        Err(m) => out.push(CaseResult::failed("friction-slide-stick/control", 0.1, m)),
    }
    out
}
