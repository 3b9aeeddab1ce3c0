//! Wet into wet: a stroke of one colour across wet paint of another drags the wet paint
//! along and mixes the two, on the canvas and on the brush.

use furrow_brushes::replay::{Replay, ReplayOptions};
use furrow_brushes::stroke::StrokeFile;

/// A red layer; a round brush loaded with blue strokes across it, from bare canvas on the
/// left to bare canvas on the right.
const FILE: &str = r#"{
  "format": "furrow-strokes", "version": 1,
  "canvas": {"width": 0.04, "height": 0.02},
  "simulation": {"dt": 5e-4, "frame_interval": 0.05},
  "materials": [{"name": "paint", "preset": "brush-paint"}],
  "paint_material": "paint",
  "pigments": ["ultramarine", "cadmium_red"],
  "brushes": [{"id": "round", "preset": "round", "overrides": {"fibers": {"count": 16}}}],
  "events": [
    {"type": "place_paint", "shape": {"kind": "layer", "min": [0.012, 0.005], "max": [0.024, 0.015],
     "thickness": 3e-4}, "pigments": {"cadmium_red": 1.0}},
    {"type": "load_brush", "pigments": {"ultramarine": 1.0}, "amount": 5e-9},
    {"type": "stroke", "reported": ["pressure"], "samples": [
      {"t": 0.0, "x": 0.006, "y": 0.01, "pressure": 0.8},
      {"t": 0.15, "x": 0.034, "y": 0.01, "pressure": 0.8}
    ]},
    {"type": "wait", "duration": 0.02}
  ]
}"#;

#[test]
fn a_stroke_across_wet_paint_drags_it_and_mixes_the_colours() {
    let file = StrokeFile::parse(FILE, "wet.json").unwrap();
    let mut r = Replay::new(file, "wet.json", ReplayOptions::default()).unwrap();
    let end = r.duration();
    while r.time() < end * (1.0 - 1e-12) {
        r.step(end - r.time()).unwrap();
    }
    let p = &r.session.sim.complex.particles;
    let ch = p.channels.iter().find(|c| c.name == "pigment").unwrap();
    let (mut red_total, mut red_dragged, mut mixed, mut blue_on_red) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let (blue, red) = (ch.data[2 * i], ch.data[2 * i + 1]);
        let x = p.x[i];
        red_total += p.mass[i] * red;
        // Red carried past the layer's right edge, along the stroke (beyond the spread of
        // the layer itself, half a millimetre).
        if x.x > 0.0245 && (x.y - 0.01).abs() < 0.004 {
            red_dragged += p.mass[i] * red;
        }
        if blue > 0.1 && red > 0.1 {
            mixed += p.mass[i];
        }
        if x.x > 0.0125 && x.x < 0.0235 {
            blue_on_red += p.mass[i] * blue;
        }
    }
    let brush = r.session.paint_off_canvas();
    println!(
        "red dragged past the layer {:.2} %, mixed particles {:.3e} kg, blue laid on the red \
         {blue_on_red:.3e} kg, red on the brush {:.3e} kg",
        100.0 * red_dragged / red_total,
        mixed,
        brush.pigment[1]
    );
    assert!(
        red_dragged > 1e-3 * red_total,
        "the stroke did not drag the red along"
    );
    assert!(mixed > 0.0, "no particle holds both colours");
    assert!(blue_on_red > 0.0, "the brush laid no blue over the red");
    assert!(brush.pigment[1] > 0.0, "the brush picked up no red");
}
