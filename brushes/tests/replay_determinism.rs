//! A replay is deterministic: the same stroke file gives bit-identical paint and fibers in
//! rayon pools of one and two threads (fibers step in parallel, paint reductions are
//! ordered, nothing reads a clock).

use furrow_brushes::replay::{Replay, ReplayOptions};
use furrow_brushes::stroke::StrokeFile;

const FILE: &str = r#"{
  "format": "furrow-strokes", "version": 1,
  "canvas": {"width": 0.02, "height": 0.02},
  "simulation": {"max_dt": 1e-3, "frame_interval": 0.01},
  "materials": [{"name": "paint", "preset": "brush-paint"}],
  "paint_material": "paint",
  "pigments": ["ultramarine", "cadmium_yellow"],
  "brushes": [{"id": "round", "preset": "round", "overrides": {"fibers": {"count": 16}}}],
  "events": [
    {"type": "place_paint", "shape": {"kind": "glob", "center": [0.009, 0.01], "radius": 0.0015},
     "pigments": {"ultramarine": 1.0}},
    {"type": "place_paint", "shape": {"kind": "layer", "min": [0.004, 0.004], "max": [0.016, 0.008],
     "thickness": 3e-4}, "pigments": {"cadmium_yellow": 1.0}},
    {"type": "stroke", "samples": [
      {"t": 0.0, "x": 0.006, "y": 0.009},
      {"t": 0.03, "x": 0.012, "y": 0.007}
    ]}
  ]
}"#;

fn run(threads: usize) -> (Vec<u64>, Vec<u64>, usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let file = StrokeFile::parse(FILE, "determinism.json").unwrap();
        let mut r = Replay::new(file, "determinism.json", ReplayOptions::default()).unwrap();
        r.advance_to(0.03).unwrap();
        let p = &r.session.sim.complex.particles;
        let paint: Vec<u64> =
            p.x.iter()
                .chain(&p.v)
                .flat_map(|x| x.to_array().map(f64::to_bits))
                .chain(p.mass.iter().map(|m| m.to_bits()))
                .chain(
                    p.channels
                        .iter()
                        .flat_map(|c| c.data.iter().map(|x| x.to_bits())),
                )
                .collect();
        let fibers: Vec<u64> = r
            .session
            .brush
            .1
            .fibers()
            .iter()
            .flat_map(|f| f.x.iter().chain(&f.v))
            .flat_map(|x| x.to_array().map(f64::to_bits))
            .collect();
        let touched = r.session.brush_stats.paint_touched;
        (paint, fibers, touched)
    })
}

#[test]
fn replay_is_bit_identical_on_one_and_two_threads() {
    let (p1, f1, _) = run(1);
    let (p2, f2, _) = run(2);
    assert!(!p1.is_empty() && !f1.is_empty());
    assert_eq!(p1.len(), p2.len(), "same particle count");
    let dp = p1.iter().zip(&p2).filter(|(a, b)| a != b).count();
    let df = f1.iter().zip(&f2).filter(|(a, b)| a != b).count();
    assert_eq!((dp, df), (0, 0), "differing paint / fiber words");
}
