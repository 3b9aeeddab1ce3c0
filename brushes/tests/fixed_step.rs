//! A fixed `simulation.dt` fixes the step of paint and brush alike: the session decides Δt
//! once, and the paint advances by exactly that step even where its own CFL rule would ask
//! for less. Regression: the paint applied its CFL rule again inside its step, so with a
//! fixed `dt` its clock fell behind the brush's (the brush stepped by `dt`, the paint by
//! less).

use furrow_brushes::replay::{Replay, ReplayOptions};
use furrow_brushes::stroke::StrokeFile;
use furrow_core::step::DtRule;

const DT: f64 = 2.5e-4;

/// A round brush pressed into a glob and dragged through it at 0.3 m/s, with a CFL number so
/// small that the paint's own rule binds as soon as the paint moves (the file's `cfl` is
/// unused when `dt` is given).
const FILE: &str = r#"{
  "format": "furrow-strokes", "version": 1,
  "canvas": {"width": 0.02, "height": 0.02},
  "simulation": {"dt": 2.5e-4, "cfl": 1e-6, "frame_interval": 0.01},
  "materials": [{"name": "paint", "preset": "brush-paint"}],
  "paint_material": "paint",
  "pigments": ["ultramarine"],
  "brushes": [{"id": "round", "preset": "round", "overrides": {"fibers": {"count": 12}}}],
  "events": [
    {"type": "place_paint", "shape": {"kind": "glob", "center": [0.01, 0.01], "radius": 0.0015},
     "pigments": {"ultramarine": 1.0}},
    {"type": "stroke", "reported": ["pressure"], "samples": [
      {"t": 0.0, "x": 0.007, "y": 0.01, "pressure": 1.0},
      {"t": 0.02, "x": 0.013, "y": 0.01, "pressure": 1.0}
    ]}
  ]
}"#;

#[test]
fn a_fixed_dt_steps_paint_and_brush_together() {
    let file = StrokeFile::parse(FILE, "fixed.json").unwrap();
    let mut r = Replay::new(file, "fixed.json", ReplayOptions::default()).unwrap();
    let end = r.duration();
    let (mut steps, mut sum, mut cfl_would_bind) = (0u64, 0.0f64, 0);
    let mut smallest_cfl = f64::INFINITY;
    while r.time() < end * (1.0 - 1e-12) {
        let cfl = r.session.sim.cfl_dt();
        smallest_cfl = smallest_cfl.min(cfl);
        if cfl < DT {
            cfl_would_bind += 1;
        }
        let before = r.time();
        let taken = r.step(end - r.time()).unwrap();
        let dt = taken.dt;
        steps += 1;
        sum += dt;
        // Every step is the fixed one, but where an event or the end cuts it short.
        let ends_at_a_limit = (r.time() - end).abs() < 1e-12 || dt < DT;
        assert!(
            (dt == DT && taken.rule == DtRule::Fixed) || ends_at_a_limit,
            "step {steps} at t = {before}: Δt = {dt} s, not the fixed {DT} s"
        );
        // The paint advanced by exactly the Δt the session returned.
        assert_eq!(
            r.time(),
            before + dt,
            "step {steps}: the paint's clock moved otherwise"
        );
    }
    println!(
        "{steps} steps; the paint's CFL rule asked for less on {cfl_would_bind} (down to {smallest_cfl:e} s)"
    );
    assert!(
        cfl_would_bind > steps / 2,
        "the paint's CFL step never fell below the fixed Δt: the test would not catch a \
         second CFL rule"
    );
    assert_eq!(
        r.session.sim.step_index, steps,
        "one paint step per session step"
    );
    assert_eq!(
        r.session.brush_stats.steps, steps,
        "one brush step per session step"
    );
    assert!(
        (r.time() - sum).abs() < 1e-15,
        "paint time {} vs Σ Δt {sum}",
        r.time()
    );
    assert!(
        (r.time() - end).abs() < 1e-12,
        "ended at {} of {end}",
        r.time()
    );
    let expected = (end / DT).round() as u64;
    assert!(
        steps <= expected + 2,
        "{steps} steps for {end} s at {DT} s (expected about {expected})"
    );
}
