//! `stress-sessions`: seeded random painting sessions replayed to the end without blowing
//! up, with mass exact and the volume kept.
//!
//! Each session ([`session`]) is a valid stroke file on a canvas of about 3 × 2 cm at the
//! default paint spacing: one or two layers of paint (the second may lie on the first), a
//! glob, loads and reloads, strokes with both brush presets and brush changes between them,
//! pens at 0.02–1 m/s (log-uniform per stroke, a random walk of direction), samples every
//! 1–10 ms with repeated sample times, pressures that spike 0 → 1 → 0 within 4 ms, tilts up
//! to 30°, and waits. It replays to the end of the file.
//!
//! **Checks**, per session: the replay ends without an error; the mass on the canvas equals
//! what was put there (placed, laid down, less what brushes picked up), and the mass on the
//! canvas and the brushes together the mass placed and loaded, to 1e-12 (relative;
//! remeshing, placement and the brush exchange move mass exactly); the volume Σ W_n stays within 0.5 % of the volume the mass fills, Σ m/ρ. A failure names the
//! seed, which regenerates the session (`session(seed, duration)`), and its Δt figures.
//!
//! Quick: 1 session of 0.05 s; full: 50 sessions of 2 s.

use serde_json::{Value, json};

use furrow_core::verify::CaseResult;

use crate::replay::{Replay, ReplayOptions};
use crate::rng::Rng;
use crate::stroke::StrokeFile;

const PIGMENTS: [&str; 3] = ["titanium_white", "ultramarine", "cadmium_red"];
/// Largest relative mass error.
const MASS_TOL: f64 = 1e-12;
/// Largest relative volume drift.
const VOLUME_TOL: f64 = 5e-3;

fn pigments(r: &mut Rng) -> Value {
    let mut m = serde_json::Map::new();
    m.insert(PIGMENTS[r.below(3)].into(), json!(r.range(0.3, 1.0)));
    if r.coin() {
        m.insert(PIGMENTS[r.below(3)].into(), json!(r.range(0.05, 0.5)));
    }
    Value::Object(m)
}

/// Rounds a time to the microsecond, as a recorder's timestamps are.
fn stamp(t: f64) -> f64 {
    (t * 1e6).round() / 1e6
}

/// One stroke from time `t0`: samples, its end time.
fn stroke(r: &mut Rng, w: f64, h: f64, t0: f64, tilted: bool) -> (Value, f64) {
    let margin = 0.003;
    let length = r.range(0.05, 0.4);
    let speed = r.magnitude(0.02, 1.0);
    let interval = [0.001, 0.002, 0.005, 0.01][r.below(4)];
    let base = r.range(0.1, 0.6);
    let (mut x, mut y) = (r.range(margin, w - margin), r.range(margin, h - margin));
    let mut heading = r.range(0.0, std::f64::consts::TAU);
    let tilt = json!({"x": r.range(-30.0, 30.0), "y": r.range(-30.0, 30.0)});
    let mut samples = Vec::new();
    let mut t = t0;
    let end = t0 + length;
    let mut spike_at = if r.coin() {
        Some(t0 + r.range(0.0, length))
    } else {
        None
    };
    while t <= end {
        let mut p = base;
        if t == t0 {
            p = 0.0;
        }
        if let Some(s) = spike_at
            && t >= s
        {
            // 0 → 1 → 0 within 4 ms, sampled at 1 kHz whatever the stroke's rate.
            for (k, sp) in [0.0, 1.0, 0.0].into_iter().enumerate() {
                let ts = stamp(t + 0.002 * k as f64);
                let mut sm = json!({"t": ts, "x": x, "y": y, "pressure": sp});
                if tilted {
                    sm["tilt"] = tilt.clone();
                }
                samples.push(sm);
            }
            t += 0.004 + interval;
            spike_at = None;
            continue;
        }
        let ts = stamp(t);
        let mut sm = json!({"t": ts, "x": x, "y": y, "pressure": p});
        if tilted {
            sm["tilt"] = tilt.clone();
        }
        samples.push(sm.clone());
        if r.chance(0.05) {
            // A repeated timestamp, a little further on.
            sm["x"] = json!((x + 1e-4).min(w - margin));
            samples.push(sm);
        }
        heading += r.range(-0.6, 0.6);
        let step = speed * interval;
        x += step * heading.cos();
        y += step * heading.sin();
        if x < margin || x > w - margin {
            heading = std::f64::consts::PI - heading;
            x = x.clamp(margin, w - margin);
        }
        if y < margin || y > h - margin {
            heading = -heading;
            y = y.clamp(margin, h - margin);
        }
        t += interval;
    }
    let last = samples.last().expect("a stroke has samples")["t"]
        .as_f64()
        .expect("a time");
    let mut lift = samples.last().expect("samples").clone();
    lift["t"] = json!(stamp(last + interval));
    lift["pressure"] = json!(0.0);
    samples.push(lift);
    let reported = if tilted {
        json!(["pressure", "tilt"])
    } else {
        json!(["pressure"])
    };
    let end = stamp(last + interval);
    (
        json!({"type": "stroke", "reported": reported, "samples": samples}),
        end,
    )
}

/// The random painting session of `seed`, `duration` seconds long (its last stroke may end
/// a little later).
pub fn session(seed: u64, duration: f64) -> StrokeFile {
    let mut r = Rng::new(seed);
    let (w, h) = (r.range(0.027, 0.033), r.range(0.018, 0.022));
    let mut events = Vec::new();
    for k in 0..1 + r.below(2) {
        let (x0, y0) = (r.range(0.002, w / 2.0), r.range(0.002, h / 2.0));
        let (x1, y1) = (
            r.range(x0 + 0.006, w - 0.002),
            r.range(y0 + 0.004, h - 0.002),
        );
        events.push(json!({"type": "place_paint",
            "shape": {"kind": "layer", "min": [x0, y0], "max": [x1, y1],
                      "thickness": r.range(2e-4, 6e-4)},
            "pigments": pigments(&mut r)}));
        if k == 0 && r.coin() {
            events.push(json!({"type": "place_paint",
                "shape": {"kind": "glob", "center": [r.range(0.005, w - 0.005), r.range(0.005, h - 0.005)],
                          "radius": r.range(1.5e-3, 3e-3)},
                "pigments": pigments(&mut r)}));
        }
    }
    let brushes = ["round", "flat"];
    let mut hand = r.below(2);
    let mut loaded = [false; 2];
    let mut t = 0.0;
    events.push(json!({"type": "brush_change", "brush": brushes[hand]}));
    while t < duration {
        if r.chance(0.3) {
            hand = 1 - hand;
            events.push(json!({"type": "brush_change", "brush": brushes[hand]}));
        }
        if loaded[hand] && r.chance(0.3) {
            events.push(json!({"type": "reload"}));
        } else if r.chance(0.5) {
            events.push(json!({"type": "load_brush", "pigments": pigments(&mut r),
                "amount": r.magnitude(5e-10, 5e-9)}));
            loaded[hand] = true;
        }
        let start = if r.coin() { t } else { t + r.range(0.0, 0.03) };
        let tilted = r.coin();
        let (s, end) = stroke(&mut r, w, h, start, tilted);
        events.push(s);
        t = end;
        if r.chance(0.3) {
            let d = r.range(0.005, 0.05);
            events.push(json!({"type": "wait", "duration": d}));
            t += d;
        }
    }
    let doc = json!({
        "format": "furrow-strokes", "version": 1,
        "canvas": {"width": w, "height": h, "friction": 1.0},
        "simulation": {"cfl": 1.0, "max_dt": 0.001, "frame_interval": 0.05, "remesh": true},
        "materials": [{"name": "paint", "preset": "brush-paint"}],
        "paint_material": "paint",
        "seed": seed,
        "pigments": PIGMENTS,
        "brushes": [{"id": "round", "preset": "round"}, {"id": "flat", "preset": "flat"}],
        "events": events,
    });
    StrokeFile::parse(&doc.to_string(), &format!("stress session {seed}"))
        .unwrap_or_else(|e| panic!("the generator wrote an invalid file (seed {seed}): {e}"))
}

/// What one session did.
struct Outcome {
    particles: usize,
    steps: u64,
    mass_error: f64,
    volume_drift: f64,
    min_dt: f64,
    median_dt: f64,
    by_rule: String,
    duration: f64,
}

fn run(seed: u64, duration: f64) -> Result<Outcome, String> {
    let file = session(seed, duration);
    let name = format!("stress session {seed}");
    let mut replay =
        Replay::new(file, &name, ReplayOptions::default()).map_err(|e| e.to_string())?;
    let end = replay.duration();
    replay.advance_to(end).map_err(|e| e.to_string())?;
    let off_canvas = replay.session.paint_off_canvas().mass;
    let given = replay.session.brush_stats.placed_mass + replay.session.brush_stats.loaded_mass;
    let sim = &mut replay.session.sim;
    let volume = sim.volume().map_err(|e| e.to_string())?;
    let p = &sim.complex.particles;
    let expect = sim.initial_mass + sim.emitted_mass;
    // The paint on the canvas and on the brushes is all the paint placed and loaded.
    let all_error = (p.total_mass() + off_canvas - sim.initial_mass - given).abs() / given;
    let mass_volume: f64 = p.mass.iter().zip(&p.density).map(|(m, r)| m / r).sum();
    let dt = sim.dt_log.summary();
    Ok(Outcome {
        particles: p.len(),
        steps: sim.step_index,
        mass_error: ((p.total_mass() - expect).abs() / expect).max(all_error),
        volume_drift: (volume - mass_volume).abs() / mass_volume,
        min_dt: dt.min,
        median_dt: dt.median,
        by_rule: dt.by_rule_text(),
        duration: end,
    })
}

/// `stress-sessions`: see the module docs.
pub fn stress_sessions(quick: bool) -> Vec<CaseResult> {
    let (count, duration) = if quick { (1, 0.05) } else { (50, 2.0) };
    (0..count)
        .map(|k| {
            let seed = 0x5eed_0000 + k as u64;
            let name = format!("stress-sessions/seed-{seed:#x}");
            match run(seed, duration) {
                Ok(o) => {
                    let ok = o.mass_error <= MASS_TOL;
                    CaseResult::new(
                        &name,
                        if ok { o.volume_drift } else { f64::INFINITY },
                        VOLUME_TOL,
                        format!(
                            "seed {seed:#x}, {:.3} s: {} particles, {} steps (Δt min {:.2e} s, \
                             median {:.2e} s; bound by {}); mass error {:.1e} (≤ {MASS_TOL:.0e} \
                             required), volume drift {:.2e} (≤ {VOLUME_TOL} required)",
                            o.duration,
                            o.particles,
                            o.steps,
                            o.min_dt,
                            o.median_dt,
                            o.by_rule,
                            o.mass_error,
                            o.volume_drift
                        ),
                    )
                }
                Err(m) => CaseResult::failed(&name, VOLUME_TOL, format!("seed {seed:#x}: {m}")),
            }
        })
        .collect()
}
