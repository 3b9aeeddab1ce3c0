//! The brush carries paint (docs/brushes.md, "Paint on the brush"): a loaded brush lays its
//! load along the stroke and runs out; a clean brush dragged through wet paint picks some up
//! and lays it down in the next stroke. Regression: a load was dropped whole as a half ball
//! where the brush first touched down, and the fibers held nothing.

use furrow_brushes::replay::{Replay, ReplayOptions};
use furrow_brushes::stroke::StrokeFile;

/// Σ m/ρ of the canvas paint whose particles lie in x ∈ [a, b).
fn volume_in(r: &Replay, a: f64, b: f64) -> f64 {
    let p = &r.session.sim.complex.particles;
    (0..p.len())
        .filter(|&i| p.x[i].x >= a && p.x[i].x < b)
        .map(|i| p.mass[i] / p.density[i])
        .sum()
}

/// Mass on the canvas plus mass on the brushes and on its way down (kg).
fn all_paint(r: &Replay) -> f64 {
    r.session.sim.complex.particles.total_mass() + r.session.paint_off_canvas().mass
}

fn run_to(r: &mut Replay, t: f64) {
    while r.time() < t * (1.0 - 1e-12) {
        r.step(t - r.time()).unwrap();
    }
}

/// A round brush loaded with 5 mm³ paints a 30 mm stroke at 0.2 m/s on a bare canvas; it
/// lays its paint down along 1 cm (`deposit_length`), so it runs out within the stroke.
const TRAIL: &str = r#"{
  "format": "furrow-strokes", "version": 1,
  "canvas": {"width": 0.04, "height": 0.02},
  "simulation": {"dt": 5e-4, "frame_interval": 0.05},
  "materials": [{"name": "paint", "preset": "brush-paint"}],
  "paint_material": "paint",
  "pigments": ["ultramarine"],
  "brushes": [{"id": "round", "preset": "round",
    "overrides": {"fibers": {"count": 16}, "paint": {"deposit_length": 0.01}}}],
  "events": [
    {"type": "load_brush", "pigments": {"ultramarine": 1.0}, "amount": 5e-9},
    {"type": "stroke", "reported": ["pressure"], "samples": [
      {"t": 0.0, "x": 0.005, "y": 0.01, "pressure": 0.8},
      {"t": 0.15, "x": 0.035, "y": 0.01, "pressure": 0.8}
    ]},
    {"type": "wait", "duration": 0.02}
  ]
}"#;

#[test]
fn a_loaded_brush_lays_a_trail_along_the_stroke_and_runs_out() {
    let file = StrokeFile::parse(TRAIL, "trail.json").unwrap();
    let mut r = Replay::new(file, "trail.json", ReplayOptions::default()).unwrap();
    let end = r.duration();
    r.step(end).unwrap();
    let loaded_volume = r.session.brush_stats.loaded_volume;
    assert!(
        (loaded_volume - 5e-9).abs() < 1e-12 * 5e-9,
        "loaded {loaded_volume:e} m³"
    );
    let loaded = r.session.sim.complex.particles.total_mass() + r.session.paint_off_canvas().mass;
    // Running out: the second half of the stroke lays less than the first. (For one fiber
    // touching all along, the rule gives e^(−a), a = (S/2)/L_d + (T/2)/τ_d = 0.22; for the
    // brush it is more, since fibers come down one by one and pick back up some of the
    // paint they laid.)
    let on_brush = |r: &Replay| r.session.paint_off_canvas().volume;
    let v0 = on_brush(&r);
    run_to(&mut r, 0.075);
    let v1 = on_brush(&r);
    run_to(&mut r, 0.15);
    let v2 = on_brush(&r);
    let ratio = (v1 - v2) / (v0 - v1);
    println!(
        "laid {:e} then {:e} m³ net: ratio {ratio:.3}; picked back up {:e} m³",
        v0 - v1,
        v1 - v2,
        r.session.brush_stats.picked_up_volume
    );
    assert!(
        ratio > 0.0 && ratio < 0.75,
        "the second half of the stroke laid {ratio:.3} of what the first did: the brush did \
         not run out"
    );
    run_to(&mut r, end);
    let left = r.session.paint_off_canvas();
    let on_canvas = r.session.sim.complex.particles.total_mass();
    assert!(
        (all_paint(&r) - loaded).abs() <= 1e-12 * loaded,
        "mass: {:e} kg on the canvas and {:e} on the brush, {:e} loaded",
        on_canvas,
        left.mass,
        loaded
    );
    // A fiber that touched all along keeps exp(−S/L_d − T/τ_d) of its paint; no fiber can
    // lay more than that (L_d = 1 cm, τ_d = 2 s; S = 30 mm in T = 0.15 s, plus the lift).
    let most_laid = 1.0 - (-(0.030 / 0.01) - 0.17 / 2.0f64).exp();
    let laid = 1.0 - left.volume / loaded_volume;
    assert!(
        laid > 0.05 && laid <= most_laid * 1.05,
        "the brush laid {:.1} % of its load; a fiber touching all along lays {:.1} %",
        100.0 * laid,
        100.0 * most_laid
    );
    // Paint all along the stroke (the brush also pushes paint ahead of it).
    let thirds: Vec<f64> = (0..3)
        .map(|k| volume_in(&r, 0.005 + 0.01 * k as f64, 0.015 + 0.01 * k as f64))
        .collect();
    println!(
        "laid {:.1} %; volume per third of the stroke {thirds:?} m³",
        100.0 * laid
    );
    assert!(
        thirds.iter().all(|&v| v > 0.02 * thirds[0]),
        "a gap in the trail: {thirds:?}"
    );
    let all = volume_in(&r, -1.0, 1.0);
    // The trail lies within the pressed brush's reach (its 18 mm bristles splay a few mm
    // around the ferrule) of the stroke, but for thin fragments the bristles may flick off
    // as they lift.
    let outside = volume_in(&r, -1.0, -0.001) + volume_in(&r, 0.041, 1.0);
    assert!(
        outside < 0.05 * all,
        "{outside:e} of {all:e} m³ lies more than 6 mm beyond the stroke's ends"
    );
}

/// A clean round brush is dragged through a wet red layer, lifted, and then makes a second
/// stroke on bare canvas to the right.
const PICKUP: &str = r#"{
  "format": "furrow-strokes", "version": 1,
  "canvas": {"width": 0.04, "height": 0.02},
  "simulation": {"dt": 5e-4, "frame_interval": 0.05},
  "materials": [{"name": "paint", "preset": "brush-paint"}],
  "paint_material": "paint",
  "pigments": ["ultramarine", "cadmium_red"],
  "brushes": [{"id": "round", "preset": "round", "overrides": {"fibers": {"count": 16}}}],
  "events": [
    {"type": "place_paint", "shape": {"kind": "layer", "min": [0.004, 0.006], "max": [0.016, 0.014],
     "thickness": 3e-4}, "pigments": {"cadmium_red": 1.0}},
    {"type": "stroke", "reported": ["pressure"], "samples": [
      {"t": 0.0, "x": 0.006, "y": 0.01, "pressure": 0.8},
      {"t": 0.06, "x": 0.014, "y": 0.01, "pressure": 0.8}
    ]},
    {"type": "wait", "duration": 0.03},
    {"type": "stroke", "reported": ["pressure"], "samples": [
      {"t": 0.09, "x": 0.024, "y": 0.01, "pressure": 0.8},
      {"t": 0.15, "x": 0.034, "y": 0.01, "pressure": 0.8}
    ]},
    {"type": "wait", "duration": 0.02}
  ]
}"#;

#[test]
fn a_clean_brush_picks_up_wet_paint_and_lays_it_in_the_next_stroke() {
    let file = StrokeFile::parse(PICKUP, "pickup.json").unwrap();
    let mut r = Replay::new(file, "pickup.json", ReplayOptions::default()).unwrap();
    let placed: f64 = 1.2e-2 * 0.8e-2 * 3e-4;
    r.step(1.0).unwrap();
    assert!((r.session.brush_stats.placed_volume - placed).abs() < 1e-9 * placed);
    let placed = all_paint(&r);
    run_to(&mut r, 0.08);
    let picked = r.session.paint_off_canvas();
    assert!(
        picked.volume > 0.0,
        "the brush picked nothing up in the wet layer"
    );
    assert!(
        picked.volume < r.session.presets[0].paint.capacity,
        "more than the brush holds"
    );
    assert!(
        picked.pigment[0] == 0.0 && picked.pigment[1] > 0.0,
        "{:?}",
        picked.pigment
    );
    let before = volume_in(&r, 0.02, 1.0);
    let end = r.duration();
    run_to(&mut r, end);
    assert!(
        (all_paint(&r) - placed).abs() <= 1e-12 * placed,
        "mass: {:e} kg placed, {:e} on canvas and brush",
        placed,
        all_paint(&r)
    );
    // The second stroke lays the red it picked up on the bare canvas.
    let p = &r.session.sim.complex.particles;
    let ch = p.channels.iter().find(|c| c.name == "pigment").unwrap();
    let (mut v, mut red) = (0.0, 0.0);
    for i in 0..p.len() {
        if p.x[i].x > 0.02 {
            v += p.mass[i] / p.density[i];
            red += p.mass[i] * ch.data[2 * i + 1];
        }
    }
    println!(
        "picked up {:.3e} m³; the second stroke laid {v:.3e} m³",
        picked.volume
    );
    assert!(
        v > 0.05 * picked.volume,
        "the second stroke laid {v:e} m³ of the {:e} picked up",
        picked.volume
    );
    assert!(red > 0.0);
    assert!(
        v > 5.0 * before,
        "{before:e} m³ right of the layer before the second stroke, {v:e} after"
    );
}
