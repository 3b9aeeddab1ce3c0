//! `fiber-energy`, brush part: each preset pressed into the canvas and dragged over it at
//! up to 1 m/s with the fluid's largest step, Δt = 1 ms, backward Euler, gravity on.
//!
//! The ferrule follows a piecewise-linear path: it comes down from 0.5 mm above touching to
//! `max_press_depth` (30 ms), tilts the handle 20° forward while starting to move (30 ms),
//! drags along +x at 1 m/s, reverses to −x at 1 m/s within 10 ms (pushing the bristles
//! against their bend, the harshest case), lifts clear (30 ms) and hangs still (150 ms).
//! Checks:
//! * every step succeeds (no NaN, no runaway speed, SPD solves);
//! * no particle is below the canvas by more than 1e-12 m after a step, no root below it;
//! * energy bounded: the mechanical (kinetic + elastic) energy never exceeds the cap
//!   Σ_fibers [2 P_cr d + π² E I / (8 L) + ½ m (2 v_max)²]: the work of pressing the fiber by
//!   d = `max_press_depth` against twice its clamped–pinned Euler load P_cr = 20.19 E I / L²
//!   (a bristle whose tip friction pins is an elastica whose load stays below 2 P_cr up to
//!   40 % end shortening), plus a quarter-circle bend, plus moving at twice the ferrule's
//!   top speed (E I at the root radius). The reported error is max E / cap (≤ 1). For
//!   scale: on this path Selle's single linear solve ([`Integrator::SEMI_IMPLICIT`], same
//!   canvas and friction) runs past 100 m/s within 90 steps for the round, flat and filbert
//!   presets and reaches 190 × the cap for the fan, while the default Newton step stays
//!   below 0.07;
//! * after the brush is lifted and hangs, the mechanical energy is back below 1e-3 of the
//!   cap (the stroke pumped nothing into the fibers that damping does not remove).

use std::f64::consts::PI;

use furrow_core::verify::CaseResult;
use glam::{DQuat, DVec3};

use crate::brush::{Brush, BrushPreset, FerrulePose};
use crate::fiber::Integrator;

const DT: f64 = 1e-3;
const SPEED: f64 = 1.0;
const TILT: f64 = 20.0 * PI / 180.0;
const PENETRATION_TOL: f64 = 1e-12;
const SETTLED: f64 = 1e-3;

/// Ferrule keyframes (time s, x m, press depth m, tilt rad), linearly interpolated.
fn keyframes(preset: &BrushPreset, quick: bool) -> Vec<(f64, f64, f64, f64)> {
    let d = preset.max_press_depth;
    let drag = if quick { 0.06 } else { 0.2 };
    let t1 = 0.03;
    let t2 = t1 + 0.03;
    let x2 = 0.5 * SPEED * 0.03;
    let t3 = t2 + drag;
    let x3 = x2 + SPEED * drag;
    let t4 = t3 + 0.01;
    let t5 = t4 + drag;
    let x5 = x3 - SPEED * drag;
    let t6 = t5 + 0.03;
    vec![
        (0.0, 0.0, -5e-4, 0.0),
        (t1, 0.0, d, 0.0),
        (t2, x2, d, TILT),
        (t3, x3, d, TILT),
        (t4, x3, d, TILT),
        (t5, x5, d, TILT),
        (t6, x5, -5e-3, TILT),
        (t6 + 0.15, x5, -5e-3, TILT),
    ]
}

/// The ferrule pose at time t: the face is `depth` below the height at which the tilted
/// bristle tips would just touch the canvas.
fn pose_at(frames: &[(f64, f64, f64, f64)], length: f64, t: f64) -> FerrulePose {
    let k = frames
        .windows(2)
        .position(|w| t <= w[1].0)
        .unwrap_or(frames.len() - 2);
    let (a, b) = (frames[k], frames[k + 1]);
    let s = ((t - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
    let lerp = |p: f64, q: f64| p + s * (q - p);
    let (x, depth, tilt) = (lerp(a.1, b.1), lerp(a.2, b.2), lerp(a.3, b.3));
    FerrulePose {
        position: DVec3::new(x, 0.0, length * tilt.cos() - depth),
        // The handle leans toward +x; the tips trail toward −x.
        orientation: DQuat::from_rotation_y(tilt),
    }
}

/// The energy cap of the module doc (J).
fn energy_cap(brush: &Brush) -> f64 {
    let depth = brush.preset().max_press_depth;
    brush
        .fibers()
        .iter()
        .map(|f| {
            let s = f.spec();
            let ei = s.young_modulus * PI * s.root_radius.powi(4) / 4.0;
            let euler = 20.19 * ei / (s.length * s.length);
            let mass: f64 = f.masses().iter().sum();
            2.0 * euler * depth
                + PI * PI * ei / (8.0 * s.length)
                + 0.5 * mass * (2.0 * SPEED).powi(2)
        })
        .sum()
}

/// Figures of one drag run.
#[derive(Clone, Copy, Debug)]
pub struct DragFigures {
    /// Steps taken.
    pub steps: usize,
    /// max over steps of mechanical energy / cap.
    pub max_energy_ratio: f64,
    /// Mechanical energy / cap at the end (hanging still).
    pub final_energy_ratio: f64,
    /// Lowest particle clearance z − r over all steps (m).
    pub min_clearance: f64,
    /// Deepest penetration the solve left for the post-step push-out (m).
    pub max_penetration: f64,
    /// Most particles on the canvas at once.
    pub max_contacts: usize,
    /// Largest particle speed (m/s).
    pub max_speed: f64,
    /// Most linear solves a fiber needed in a step.
    pub max_iterations: usize,
    /// Fiber steps that ended unconverged.
    pub unconverged: usize,
}

/// Drags the preset along the path with `integrator`; an error names the step.
pub fn drag(
    preset: &BrushPreset,
    quick: bool,
    integrator: Integrator,
) -> Result<DragFigures, String> {
    let frames = keyframes(preset, quick);
    let length = preset.fibers.length;
    let gravity = DVec3::new(0.0, 0.0, -9.81);
    let mut brush = Brush::new(preset, pose_at(&frames, length, 0.0))
        .and_then(|b| b.with_integrator(integrator))
        .map_err(|e| e.to_string())?;
    let cap = energy_cap(&brush);
    let steps = (frames.last().map_or(0.0, |f| f.0) / DT).round() as usize;
    let mut fig = DragFigures {
        steps,
        max_energy_ratio: 0.0,
        final_energy_ratio: 0.0,
        min_clearance: f64::INFINITY,
        max_penetration: 0.0,
        max_contacts: 0,
        max_speed: 0.0,
        max_iterations: 0,
        unconverged: 0,
    };
    for k in 1..=steps {
        let target = pose_at(&frames, length, k as f64 * DT);
        let r = brush
            .step(DT, target, gravity)
            .map_err(|e| format!("step {k} (t = {:.3} s): {e}", k as f64 * DT))?;
        let e = brush.energy(gravity).mechanical() / cap;
        fig.max_energy_ratio = fig.max_energy_ratio.max(e);
        fig.final_energy_ratio = e;
        fig.max_penetration = fig.max_penetration.max(r.max_penetration);
        fig.max_contacts = fig.max_contacts.max(r.contacts);
        fig.max_speed = fig.max_speed.max(r.max_speed);
        fig.max_iterations = fig.max_iterations.max(r.max_iterations);
        fig.unconverged += r.unconverged;
        for f in brush.fibers() {
            for (x, rad) in f.x.iter().zip(f.radii()) {
                fig.min_clearance = fig.min_clearance.min(x.z - rad);
            }
        }
    }
    Ok(fig)
}

/// One result per compiled-in preset.
pub fn drag_presets(quick: bool) -> Vec<CaseResult> {
    BrushPreset::names()
        .into_iter()
        .map(|name| {
            let case = format!("fiber-energy/drag-{name}");
            let preset = match BrushPreset::named(name) {
                Ok(p) => p,
                Err(e) => return CaseResult::failed(&case, 1.0, e.to_string()),
            };
            match drag(&preset, quick, Integrator::default()) {
                Ok(f) => {
                    let mut r = CaseResult::new(
                        &case,
                        f.max_energy_ratio,
                        1.0,
                        format!(
                            "{} fibers × {} segments, Δt = {DT} s, {} steps at up to {SPEED} m/s: \
                             max E_mech/cap {:.3e}, final {:.3e} (≤ {SETTLED}), min clearance \
                             {:.2e} m, penetration left for the push-out {:.2e} m, up to {} \
                             particles on the canvas, max speed {:.3} m/s, up to {} solves per \
                             fiber step, {} unconverged fiber steps",
                            preset.fibers.count,
                            preset.fibers.segments,
                            f.steps,
                            f.max_energy_ratio,
                            f.final_energy_ratio,
                            f.min_clearance,
                            f.max_penetration,
                            f.max_contacts,
                            f.max_speed,
                            f.max_iterations,
                            f.unconverged
                        ),
                    );
                    r.passed &= f.final_energy_ratio <= SETTLED
                        && f.min_clearance >= -PENETRATION_TOL
                        && f.max_contacts > 0;
                    r
                }
                Err(m) => CaseResult::failed(&case, 1.0, m),
            }
        })
        .collect()
}
