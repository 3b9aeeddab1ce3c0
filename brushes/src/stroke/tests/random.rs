//! Seeded random valid stroke files for property-style tests (`crate::rng`).

use serde_json::{Map, Value, json};

use crate::stroke::{
    BrushChange, BrushSpec, Canvas, Channel, Event, LoadBrush, Pigments, PlacePaint, Sample,
    Simulation, Stroke, StrokeFile, Tilt, Wait,
};
use furrow_core::scene::canvas_paint::CanvasPaint;
use furrow_core::scene::spec::MaterialSpec;

pub(super) use crate::rng::Rng;

trait CanvasPoint {
    fn point(&mut self, c: &Canvas) -> [f64; 2];
}

impl CanvasPoint for Rng {
    fn point(&mut self, c: &Canvas) -> [f64; 2] {
        [self.range(0.0, c.width), self.range(0.0, c.height)]
    }
}

fn pigments(r: &mut Rng, names: &[String]) -> Pigments {
    let mut p = Pigments::new();
    let k = 1 + r.below(names.len());
    for _ in 0..k {
        let c = if r.below(4) == 0 { 0.0 } else { r.unit() };
        p.insert(names[r.below(names.len())].clone(), c);
    }
    // At least one positive concentration.
    p.insert(names[r.below(names.len())].clone(), r.magnitude(1e-3, 1.0));
    p
}

fn json_value(r: &mut Rng, depth: usize) -> Value {
    match r.below(if depth == 0 { 4 } else { 6 }) {
        0 => json!(r.range(-1e3, 1e3)),
        1 => json!(r.next_u64() >> r.below(64)),
        2 => json!(r.coin()),
        3 => json!(format!("s{}", r.below(1000))),
        4 => Value::Array((0..r.below(4)).map(|_| json_value(r, depth - 1)).collect()),
        _ => {
            let mut m = Map::new();
            for _ in 0..r.below(4) {
                m.insert(format!("k{}", r.below(100)), json_value(r, depth - 1));
            }
            Value::Object(m)
        }
    }
}

fn shape(r: &mut Rng, c: &Canvas) -> CanvasPaint {
    let [x0, y0] = r.point(c);
    let (x1, y1) = (x0 + r.magnitude(1e-4, 0.05), y0 + r.magnitude(1e-4, 0.05));
    let opt = |r: &mut Rng, v: f64| r.coin().then_some(v);
    match r.below(4) {
        0 => CanvasPaint::Glob {
            center: [x0, y0],
            radius: r.magnitude(1e-4, 0.01),
            height: {
                let h = r.magnitude(1e-4, 0.01);
                opt(r, h)
            },
            cells: r.coin().then(|| 1 + r.below(30)),
        },
        1 => CanvasPaint::Layer {
            min: [x0, y0],
            max: [x1, y1],
            thickness: r.magnitude(1e-6, 1e-3),
            spacing: {
                let s = r.magnitude(1e-5, 1e-3);
                opt(r, s)
            },
        },
        2 => CanvasPaint::Polygons {
            polygons: (0..1 + r.below(3))
                .map(|_| (0..3 + r.below(5)).map(|_| r.point(c)).collect())
                .collect(),
            thickness: r.magnitude(1e-6, 1e-3),
            spacing: None,
        },
        _ => CanvasPaint::Mask {
            path: "mask.png".into(),
            min: [x0, y0],
            max: [x1, y1],
            thickness: r.magnitude(1e-6, 1e-3),
            threshold: {
                let t = r.unit();
                opt(r, t)
            },
            invert: r.coin(),
            spacing: None,
        },
    }
}

fn material(r: &mut Rng, name: &str) -> MaterialSpec {
    let mut m: MaterialSpec = serde_json::from_value(json!({"name": name})).unwrap();
    if r.coin() {
        m.preset = Some(["brush-paint", "honey", "toothpaste"][r.below(3)].into());
    } else {
        m.model = Some("newtonian".into());
        m.mu = Some(r.magnitude(1e-3, 1e3));
    }
    if r.coin() {
        m.density = Some(r.range(800.0, 2000.0));
    }
    m
}

fn tilt(r: &mut Rng) -> Tilt {
    if r.coin() {
        Tilt::Xy {
            x: r.range(-89.0, 89.0),
            y: r.range(-89.0, 89.0),
        }
    } else {
        Tilt::AltitudeAzimuth {
            altitude: r.range(1.0, 90.0),
            azimuth: r.range(-360.0, 720.0),
        }
    }
}

fn stroke(r: &mut Rng, file: &StrokeFile, cursor: &mut f64) -> Stroke {
    let mut reported: Vec<Channel> = [Channel::Pressure, Channel::Tilt, Channel::Twist]
        .into_iter()
        .filter(|_| r.coin())
        .collect();
    if reported.len() > 1 && r.coin() {
        reported.reverse();
    }
    let mut t = *cursor
        + if r.coin() {
            0.0
        } else {
            r.magnitude(1e-6, 1.0)
        };
    let n = 1 + r.below(40);
    let samples = (0..n)
        .map(|k| {
            if k > 0 {
                t += r.magnitude(1e-6, 0.05);
            }
            let [x, y] = r.point(&file.canvas);
            Sample {
                t,
                // Sometimes off the canvas.
                x: if r.below(8) == 0 { -x } else { x },
                y,
                pressure: reported
                    .contains(&Channel::Pressure)
                    .then(|| match r.below(6) {
                        0 => 0.0,
                        1 => 1.0,
                        _ => r.unit(),
                    }),
                tilt: reported.contains(&Channel::Tilt).then(|| tilt(r)),
                twist: reported
                    .contains(&Channel::Twist)
                    .then(|| r.range(-720.0, 720.0)),
            }
        })
        .collect();
    *cursor = t;
    Stroke {
        brush: r
            .coin()
            .then(|| file.brushes[r.below(file.brushes.len())].id.clone()),
        reported,
        samples,
    }
}

/// A random valid file from `seed`.
pub(super) fn file(seed: u64) -> StrokeFile {
    let mut r = Rng::new(seed);
    let canvas = Canvas {
        // 5 cm to the largest canvas (1 m), so every shape and load the generator makes
        // fits on it.
        width: r.magnitude(0.05, 1.0),
        height: r.magnitude(0.05, 1.0),
        friction: r.range(0.0, 2.0),
    };
    let simulation = Simulation {
        cfl: r.magnitude(0.05, 4.0),
        max_dt: r.magnitude(1e-6, 1e-2),
        dt: r.coin().then(|| r.magnitude(1e-6, 1e-3)),
        tolerance: r.magnitude(1e-12, 0.5),
        max_iterations: 1 + r.below(10_000),
        frame_interval: r.magnitude(1e-3, 0.5),
        gravity: [r.range(-1.0, 1.0), r.range(-1.0, 1.0), r.range(-20.0, 0.0)],
        remesh: r.coin(),
    };
    let materials: Vec<MaterialSpec> = (0..1 + r.below(3))
        .map(|k| material(&mut r, &format!("m{k}")))
        .collect();
    let paint_material = materials[r.below(materials.len())].name.clone();
    let pigment_names: Vec<String> = (0..1 + r.below(5))
        .map(|k| format!("pigment_{k}"))
        .collect();
    let brushes: Vec<BrushSpec> = (0..1 + r.below(3))
        .map(|k| BrushSpec {
            id: format!("b{k}"),
            preset: ["flat", "round", "filbert"][r.below(3)].into(),
            overrides: (0..r.below(4))
                .map(|j| (format!("key{j}"), json_value(&mut r, 2)))
                .collect(),
        })
        .collect();
    let mut file = StrokeFile {
        canvas,
        simulation,
        materials,
        paint_material,
        seed: r.next_u64(),
        pigments: pigment_names,
        brushes,
        events: Vec::new(),
    };
    let mut cursor = 0.0;
    let mut loaded = vec![false; file.brushes.len()];
    let mut hand = 0;
    for _ in 0..r.below(12) {
        let e = match r.below(6) {
            0 => Event::PlacePaint(PlacePaint {
                shape: shape(&mut r, &file.canvas),
                material: r
                    .coin()
                    .then(|| file.materials[r.below(file.materials.len())].name.clone()),
                pigments: pigments(&mut r, &file.pigments),
            }),
            1 => {
                loaded[hand] = true;
                Event::LoadBrush(LoadBrush {
                    pigments: pigments(&mut r, &file.pigments),
                    amount: r.magnitude(1e-10, 1e-6),
                    material: None,
                })
            }
            2 => {
                hand = r.below(file.brushes.len());
                Event::BrushChange(BrushChange {
                    brush: file.brushes[hand].id.clone(),
                })
            }
            3 if loaded[hand] => Event::Reload,
            4 => {
                let duration = r.magnitude(1e-4, 2.0);
                cursor += duration;
                Event::Wait(Wait { duration })
            }
            _ => {
                let s = stroke(&mut r, &file, &mut cursor);
                if let Some(id) = &s.brush {
                    hand = file.brush_index(id).unwrap();
                }
                Event::Stroke(s)
            }
        };
        file.events.push(e);
    }
    file
}
