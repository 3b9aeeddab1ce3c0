//! The painting corpus in `assets/strokes/` (glaze, wet-on-wet, round-word), each replayed at
//! 1 mm paint spacing (its golden image is in `tests/golden/`): the mass of every pigment is
//! exact on the canvas and the brushes together, the volume drift stays within 0.5 %, and
//! paint lies only where the shapes were placed and the strokes went.

use std::path::Path;

use furrow_brushes::replay::{Replay, ReplayOptions, load};
use furrow_brushes::stroke::{Event, StrokeFile};

/// Σ m·c per pigment on the canvas and off it (brushes, deposits on their way down).
fn pigment_masses(r: &Replay) -> Vec<f64> {
    let p = &r.session.sim.complex.particles;
    let ch = p.channels.iter().find(|c| c.name == "pigment").unwrap();
    let w = ch.width;
    let mut m = r.session.paint_off_canvas().pigment;
    for i in 0..p.len() {
        for (k, mk) in m.iter_mut().enumerate() {
            *mk += p.mass[i] * ch.data[i * w + k];
        }
    }
    m
}

/// The canvas box (min, max) holding every placed shape and stroke sample, widened by
/// `reach` around the strokes and `spread` around the shapes.
fn painted_box(file: &StrokeFile, reach: f64, spread: f64) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut grow = |p: [f64; 2], d: f64| {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k] - d);
            hi[k] = hi[k].max(p[k] + d);
        }
    };
    for e in &file.events {
        match e {
            Event::PlacePaint(pp) => {
                let (a, b) = pp.shape.bounds().unwrap();
                grow(a, spread);
                grow(b, spread);
            }
            Event::Stroke(s) => {
                for smp in &s.samples {
                    grow([smp.x, smp.y], reach);
                }
            }
            _ => {}
        }
    }
    (lo, hi)
}

/// How far from a stroke's contact points a pressed brush lays paint: half the bristle
/// length (the round's 18 mm bristles bend and splay about the ferrule).
const REACH: f64 = 9e-3;

fn check(name: &str, reach: f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/strokes")
        .join(name);
    let options = ReplayOptions {
        spacing: 1e-3,
        ..ReplayOptions::default()
    };
    let mut r = load(&path, options).unwrap();
    let end = r.duration();
    // Everything in these files is placed and loaded at t = 0.
    r.step(end).unwrap();
    let start = pigment_masses(&r);
    while r.time() < end * (1.0 - 1e-12) {
        r.step(end - r.time()).unwrap();
    }
    let now = pigment_masses(&r);
    for (k, (a, b)) in start.iter().zip(&now).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * a.max(1e-30),
            "{name}: pigment {k}: {a:e} -> {b:e}"
        );
        assert!(*a > 0.0 || *b == 0.0);
    }
    let sim = &mut r.session.sim;
    let volume = sim.volume().unwrap();
    let p = &sim.complex.particles;
    let rest: f64 = (0..p.len()).map(|i| p.mass[i] / p.density[i]).sum();
    let drift = (volume - rest).abs() / rest;
    assert!(drift <= 5e-3, "{name}: volume drift {drift:e}");
    let (lo, hi) = painted_box(&r.file, reach, 1e-3);
    let stray: f64 = (0..p.len())
        .filter(|&i| {
            let x = p.x[i];
            x.x < lo[0] || x.x > hi[0] || x.y < lo[1] || x.y > hi[1]
        })
        .map(|i| p.mass[i] / p.density[i])
        .sum();
    println!(
        "{name}: {} particles, drift {drift:.2e}, {stray:.2e} m³ of {rest:.2e} m³ outside",
        p.len()
    );
    assert!(
        stray <= 0.01 * rest,
        "{name}: {stray:e} of {rest:e} m³ lies where no paint went"
    );
}

#[test]
fn glaze_of_three_layers() {
    check("glaze.json", 0.0);
}

#[test]
fn wet_on_wet_blending() {
    check("wet-on-wet.json", REACH);
}

#[test]
fn a_round_brush_writes_a_word() {
    check("round-word.json", REACH);
}
