//! `furrow-profile`: a flat brush dragged once through a uniform layer of paint on the canvas
//! leaves furrows — troughs under its fibers and ridges beside them (paper §7, Figure 8).
//!
//! The layer (a triangle sheet of thickness λ0 on the canvas, `brush-paint`) is crossed by
//! one stroke of the `flat` preset along +x, its wide side across the stroke (twist 90°),
//! the handle leaning 25° toward the stroke direction, pressure ramping to 0.6. Afterwards the cross-section across the stroke
//! (sheet particles within one spacing of the line x = x_c, sorted by y) is the profile.
//! The brush holds almost no paint (`paint.capacity` 1e-15 m³): the paper's fibers carry
//! none, and a clean brush that fills from the layer scoops the troughs to the canvas and
//! leaves one ridge instead of furrows (measured with the flat preset's 40 mm³: depth
//! 99.9 %, 1 ridge).
//! Checked:
//! - **trough depth** `(λ0 − min λ)/λ0 ≥ 0.3` inside the brush's footprint (the error
//!   reported is `0.3 − depth`, which must be ≤ 0);
//! - **ridges beside the troughs**: the profile has at least two local maxima above λ0 within
//!   the footprint and its edges (paint pushed aside piles up);
//! - **paint mass exact** (on the canvas and the brush, which picks some up; relative change
//!   ≤ 1e-12) and **volume drift** `|Σ W − Σ m/ρ|/Σ m/ρ` ≤ 0.5 %.
//!
//! The quick variant (spacing 0.5 mm, 0.25 s stroke) runs in the test suite; the full one
//! uses spacing 0.3 mm and a longer stroke.

use furrow_core::verify::CaseResult;
use serde_json::json;

use crate::replay::{Replay, ReplayOptions};
use crate::stroke::StrokeFile;

const CASE: &str = "furrow-profile";
const DEPTH_FLOOR: f64 = 0.3;
const VOLUME_DRIFT: f64 = 5e-3;
const MASS_EXACT: f64 = 1e-12;

/// The stroke file of the case: a layer, a wait, one stroke.
pub fn stroke_file(quick: bool) -> String {
    let (x0, x1, t1) = if quick {
        (0.006, 0.018, 0.25)
    } else {
        (0.006, 0.024, 0.45)
    };
    let n = 26;
    let samples: Vec<_> = (0..n)
        .map(|k| {
            let f = k as f64 / (n - 1) as f64;
            let p = if f <= 0.0 || f >= 1.0 {
                0.0
            } else {
                0.6 * (f / 0.1).min((1.0 - f) / 0.1).min(1.0)
            };
            json!({"t": 0.05 + (t1 - 0.05) * f, "x": x0 + (x1 - x0) * f, "y": 0.01,
                   "pressure": p, "tilt": {"x": 25.0, "y": 0.0}, "twist": 90.0})
        })
        .collect();
    let layer_max = if quick { 0.022 } else { 0.028 };
    json!({
        "format": "furrow-strokes", "version": 1,
        "canvas": {"width": 0.03, "height": 0.02},
        "simulation": {"cfl": 1.0, "max_dt": 1e-3, "frame_interval": 0.05, "remesh": true},
        "materials": [{"name": "paint", "preset": "brush-paint"}],
        "paint_material": "paint",
        "pigments": ["ultramarine"],
        // The paper's brush carries no paint: one that holds (almost) none picks none up,
        // so the profile is the furrowing alone.
        "brushes": [{"id": "flat", "preset": "flat",
                     "overrides": {"paint": {"capacity": 1e-15}}}],
        "events": [
            {"type": "place_paint",
             "shape": {"kind": "layer", "min": [0.002, 0.002], "max": [layer_max, 0.018],
                       "thickness": 4e-4},
             "pigments": {"ultramarine": 1.0}},
            {"type": "wait", "duration": 0.05},
            {"type": "stroke", "reported": ["pressure", "tilt", "twist"], "samples": samples}
        ]
    })
    .to_string()
}

/// Runs the case.
pub fn furrow_profile(quick: bool) -> Vec<CaseResult> {
    match run(quick) {
        Ok(r) => vec![r],
        Err(e) => vec![CaseResult::failed(CASE, DEPTH_FLOOR, e)],
    }
}

fn run(quick: bool) -> Result<CaseResult, String> {
    let file = StrokeFile::parse(&stroke_file(quick), CASE).map_err(|e| e.to_string())?;
    let options = ReplayOptions {
        spacing: if quick { 5e-4 } else { 3e-4 },
        ..ReplayOptions::default()
    };
    let spacing = options.spacing;
    let lambda0 = 4e-4;
    let mut replay = Replay::new(file, CASE, options).map_err(|e| e.to_string())?;
    // The paint on the canvas and on the brush (which picks some up).
    let all_paint = |r: &Replay| {
        r.session.sim.complex.particles.total_mass() + r.session.paint_off_canvas().mass
    };
    let m0 = all_paint(&replay);
    let end = replay.duration();
    replay.advance_to(end).map_err(|e| e.to_string())?;
    let m1 = all_paint(&replay);
    let mass_err = (m1 - m0).abs() / m0;
    let vol = replay.session.sim.volume().map_err(|e| e.to_string())?;
    let p = &replay.session.sim.complex.particles;
    let rest: f64 = (0..p.len()).map(|i| p.mass[i] / p.density[i]).sum();
    let drift = (vol - rest).abs() / rest;
    // The brush's footprint across the stroke: the flat ferrule's width (12 mm) about y = 1 cm.
    let half = match replay.session.presets[0].layout {
        crate::brush::layout::Layout::Flat { width, .. } => 0.5 * width,
        _ => unreachable!("the case uses the flat preset"),
    };
    let x_c = if quick { 0.012 } else { 0.015 };
    let inc = &replay.session.sim.topology().incidence;
    let mut profile: Vec<(f64, f64)> = (0..p.len())
        .filter(|&i| {
            !inc.tris(i).is_empty()
                && inc.tets(i).is_empty()
                && (p.x[i].x - x_c).abs() < spacing
                && (p.x[i].y - 0.01).abs() < half + 2.0 * spacing
        })
        .map(|i| (p.x[i].y, p.thickness[i]))
        .collect();
    profile.sort_by(|a, b| a.0.total_cmp(&b.0));
    if profile.len() < 5 {
        return Err(format!(
            "only {} sheet particles on the cross-section x = {x_c} m",
            profile.len()
        ));
    }
    let inside: Vec<f64> = profile
        .iter()
        .filter(|(y, _)| (y - 0.01).abs() < half)
        .map(|&(_, l)| l)
        .collect();
    let min = inside.iter().copied().fold(f64::INFINITY, f64::min);
    let depth = (lambda0 - min) / lambda0;
    let lam: Vec<f64> = profile.iter().map(|&(_, l)| l).collect();
    let ridges = (1..lam.len() - 1)
        .filter(|&k| lam[k] > lambda0 * 1.02 && lam[k] >= lam[k - 1] && lam[k] >= lam[k + 1])
        .count();
    let troughs = (1..lam.len() - 1)
        .filter(|&k| lam[k] < lambda0 * 0.7 && lam[k] <= lam[k - 1] && lam[k] <= lam[k + 1])
        .count();
    let c = &replay.session.sim.complex;
    let shape: Vec<String> = profile
        .iter()
        .map(|(y, l)| format!("{:.2}:{:.0}", y * 1e3, l * 1e6))
        .collect();
    let detail = format!(
        "trough depth {:.1} % of λ0 = {:.0} µm (floor 30 %); {troughs} troughs < 0.7 λ0 and \
         {ridges} ridges > 1.02 λ0 on the cross-section x = {:.1} mm; mass change {mass_err:.1e} \
         (≤ 1e-12), volume drift {drift:.2e} (≤ 5e-3); {} tets, {} triangles, {} segments, {} \
         particles; spacing {:.2} mm; profile y(mm):λ(µm) {}",
        100.0 * depth,
        lambda0 * 1e6,
        x_c * 1e3,
        c.tets.len(),
        c.tris.len(),
        c.segs.len(),
        c.particles.len(),
        spacing * 1e3,
        shape.join(" ")
    );
    let mut r = CaseResult::new(CASE, DEPTH_FLOOR - depth, 0.0, detail);
    r.passed &= ridges >= 2 && mass_err <= MASS_EXACT && drift <= VOLUME_DRIFT;
    Ok(r)
}
