//! Range and reference checks of a [`StrokeFile`] (everything but the timeline, which
//! [`Timeline::build`](super::timeline::Timeline::build) checks).
//!
//! Every f64 is checked to be finite: a parsed file cannot hold NaN (JSON has none), but a
//! file built in code can, and serde_json would write it as `null`. Every number is also
//! checked against the range a painting can use ([`Limits`]): an absurd finite value
//! (`1e308`) is named here, at its key, before anything runs or is written, instead of
//! failing later under another name.

use std::collections::BTreeSet;

use furrow_core::scene::canvas_paint::CanvasPaint;
use furrow_core::scene::{Scene, SceneError};

use super::error::{StrokeError, num};
use super::model::{Channel, Event, Pigments, Sample, Stroke, StrokeFile};
use super::tilt::Tilt;

type Check = Result<(), StrokeError>;

fn finite(path: &str, v: f64) -> Check {
    if v.is_finite() {
        Ok(())
    } else {
        Err(StrokeError::new(path, format!("not a finite number ({v})")))
    }
}

fn positive(path: &str, v: f64, unit: &str) -> Check {
    finite(path, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(StrokeError::new(
            path,
            format!("must be > 0 {unit}, got {}", num(v)),
        ))
    }
}

fn non_negative(path: &str, v: f64, unit: &str) -> Check {
    finite(path, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(StrokeError::new(
            path,
            format!("must be ≥ 0 {unit}, got {}", num(v)),
        ))
    }
}

/// At most `max`, with what the bound is in the message.
fn at_most(path: &str, v: f64, max: f64, unit: &str, what: &str) -> Check {
    if v <= max {
        Ok(())
    } else {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        Err(StrokeError::new(
            path,
            format!(
                "{}{unit} is out of range: {what} is at most {}{unit}",
                num(v),
                num(max)
            ),
        ))
    }
}

/// The largest canvas side furrow paints on (m).
pub const MAX_CANVAS: f64 = 1.0;
/// The longest time a file may span (s): a day of painting.
pub const MAX_TIME: f64 = 86_400.0;
/// The largest gravity component (m/s²).
pub const MAX_GRAVITY: f64 = 1e3;
/// The largest time step (s).
pub const MAX_STEP: f64 = 1.0;
/// The largest pigment concentration.
pub const MAX_CONCENTRATION: f64 = 1e6;
/// The largest canvas friction coefficient.
pub const MAX_FRICTION: f64 = 1e6;

/// The ranges of positions and sizes in a file, from its canvas: positions lie within one
/// canvas side of the canvas, sizes (radii, thicknesses, spacings) are at most its larger
/// side.
struct Limits {
    width: f64,
    height: f64,
    side: f64,
}

impl Limits {
    fn x(&self, path: &str, v: f64) -> Check {
        self.coordinate(path, v, self.width, "x")
    }
    fn y(&self, path: &str, v: f64) -> Check {
        self.coordinate(path, v, self.height, "y")
    }
    fn coordinate(&self, path: &str, v: f64, extent: f64, axis: &str) -> Check {
        finite(path, v)?;
        let (lo, hi) = (-self.side, extent + self.side);
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(StrokeError::new(
                path,
                format!(
                    "{} m is out of range: a canvas {axis} lies within one canvas side of the \
                     canvas, in [{}, {}] m",
                    num(v),
                    num(lo),
                    num(hi)
                ),
            ))
        }
    }
    fn size(&self, path: &str, v: f64) -> Check {
        positive(path, v, "m")?;
        at_most(
            path,
            v,
            self.side,
            "m",
            "a size on this canvas (its larger side)",
        )
    }
}

/// Checks everything about `file` except the timeline.
pub(crate) fn static_checks(file: &StrokeFile) -> Check {
    let c = &file.canvas;
    positive("canvas.width", c.width, "m")?;
    at_most("canvas.width", c.width, MAX_CANVAS, "m", "a canvas side")?;
    positive("canvas.height", c.height, "m")?;
    at_most("canvas.height", c.height, MAX_CANVAS, "m", "a canvas side")?;
    non_negative("canvas.friction", c.friction, "")?;
    at_most(
        "canvas.friction",
        c.friction,
        MAX_FRICTION,
        "",
        "a friction coefficient",
    )?;
    let limits = Limits {
        width: c.width,
        height: c.height,
        side: c.width.max(c.height),
    };

    let s = &file.simulation;
    positive("simulation.cfl", s.cfl, "")?;
    at_most("simulation.cfl", s.cfl, 100.0, "", "a CFL number")?;
    positive("simulation.max_dt", s.max_dt, "s")?;
    at_most("simulation.max_dt", s.max_dt, MAX_STEP, "s", "a time step")?;
    if let Some(dt) = s.dt {
        positive("simulation.dt", dt, "s")?;
        at_most("simulation.dt", dt, MAX_STEP, "s", "a time step")?;
    }
    positive("simulation.tolerance", s.tolerance, "")?;
    if s.tolerance >= 1.0 {
        return Err(StrokeError::new(
            "simulation.tolerance",
            format!(
                "a relative residual tolerance must be < 1, got {}",
                num(s.tolerance)
            ),
        ));
    }
    if s.max_iterations == 0 {
        return Err(StrokeError::new(
            "simulation.max_iterations",
            "must be at least 1",
        ));
    }
    positive("simulation.frame_interval", s.frame_interval, "s")?;
    at_most(
        "simulation.frame_interval",
        s.frame_interval,
        MAX_TIME,
        "s",
        "a frame interval",
    )?;
    for (k, g) in s.gravity.iter().enumerate() {
        let path = format!("simulation.gravity[{k}]");
        finite(&path, *g)?;
        at_most(
            &path,
            g.abs(),
            MAX_GRAVITY,
            "m/s²",
            "the size of a gravity component",
        )?;
    }

    materials(file)?;
    names("pigments", &file.pigments, "pigment")?;
    let ids: Vec<String> = file.brushes.iter().map(|b| b.id.clone()).collect();
    for (i, b) in file.brushes.iter().enumerate() {
        if b.preset.is_empty() {
            return Err(StrokeError::new(
                format!("brushes[{i}].preset"),
                "empty preset name",
            ));
        }
    }
    names_at(&ids, |i| format!("brushes[{i}].id"), "brush id")?;

    for (i, e) in file.events.iter().enumerate() {
        event(file, &limits, e).map_err(|err| err.under(&format!("events[{i}]")))?;
    }
    Ok(())
}

/// Materials, by furrow-core's own scene rules, and `paint_material`.
fn materials(file: &StrokeFile) -> Check {
    let mut scene = Scene::parse("[simulation]\nduration = 1.0\n", "")
        .map_err(|e| StrokeError::new("materials", e.to_string()))?;
    scene.materials = file.materials.clone();
    scene.materials().map_err(|e| match e {
        SceneError::Invalid { key, message, .. } => StrokeError::new(key, message),
        other => StrokeError::new("materials", other.to_string()),
    })?;
    material_ref(file, "paint_material", &file.paint_material)
}

fn material_ref(file: &StrokeFile, path: &str, name: &str) -> Check {
    if file.materials.iter().any(|m| m.name == name) {
        return Ok(());
    }
    let known: Vec<&str> = file.materials.iter().map(|m| m.name.as_str()).collect();
    Err(StrokeError::new(
        path,
        if known.is_empty() {
            format!("unknown material `{name}`: `materials` is empty")
        } else {
            format!(
                "unknown material `{name}`; the file's materials are {}",
                known.join(", ")
            )
        },
    ))
}

/// A list of names at `list`: non-empty, unique.
fn names(list: &str, items: &[String], what: &str) -> Check {
    names_at(items, |i| format!("{list}[{i}]"), what)
}

fn names_at(items: &[String], path: impl Fn(usize) -> String, what: &str) -> Check {
    for (i, n) in items.iter().enumerate() {
        if n.is_empty() {
            return Err(StrokeError::new(path(i), format!("empty {what}")));
        }
        if let Some(j) = items[..i].iter().position(|m| m == n) {
            return Err(StrokeError::new(
                path(i),
                format!("duplicate {what} `{n}` (also at {})", path(j)),
            ));
        }
    }
    Ok(())
}

fn event(file: &StrokeFile, limits: &Limits, e: &Event) -> Check {
    match e {
        Event::PlacePaint(p) => {
            canvas_paint(limits, &p.shape).map_err(|err| err.under("shape"))?;
            if let Some(m) = &p.material {
                material_ref(file, "material", m)?;
            }
            pigments(file, &p.pigments).map_err(|err| err.under("pigments"))
        }
        Event::LoadBrush(l) => {
            pigments(file, &l.pigments).map_err(|err| err.under("pigments"))?;
            positive("amount", l.amount, "m³ (a paint volume)")?;
            // The load lands as a half ball; it must fit on the canvas.
            let most = 2.0 / 3.0 * std::f64::consts::PI * (limits.side / 2.0).powi(3);
            at_most(
                "amount",
                l.amount,
                most,
                "m³",
                "a load on this canvas (a half ball as wide as its larger side)",
            )?;
            if let Some(m) = &l.material {
                material_ref(file, "material", m)?;
            }
            Ok(())
        }
        Event::Wait(w) => {
            positive("duration", w.duration, "s")?;
            at_most("duration", w.duration, MAX_TIME, "s", "a wait")
        }
        Event::Stroke(s) => stroke(limits, s),
        Event::BrushChange(_) | Event::Reload => Ok(()),
    }
}

/// Concentrations: known pigments, finite, ≥ 0, positive sum.
fn pigments(file: &StrokeFile, p: &Pigments) -> Check {
    for (name, &c) in p {
        if !file.pigments.contains(name) {
            return Err(StrokeError::new(
                name.as_str(),
                if file.pigments.is_empty() {
                    "unknown pigment: the file's `pigments` list is empty".to_string()
                } else {
                    format!(
                        "unknown pigment; the file's pigments are {}",
                        file.pigments.join(", ")
                    )
                },
            ));
        }
        non_negative(name, c, "(a concentration)")?;
        at_most(name, c, MAX_CONCENTRATION, "", "a concentration")?;
    }
    let sum = p.values().fold(0.0, |s, c| s + c);
    if sum > 0.0 {
        Ok(())
    } else {
        Err(StrokeError::new(
            "",
            format!(
                "concentrations sum to {sum}; paint needs at least one pigment with a \
                 positive concentration"
            ),
        ))
    }
}

fn canvas_paint(limits: &Limits, shape: &CanvasPaint) -> Check {
    let point = |path: &str, p: &[f64; 2]| -> Check {
        limits.x(&format!("{path}[0]"), p[0])?;
        limits.y(&format!("{path}[1]"), p[1])
    };
    let corners = |min: &[f64; 2], max: &[f64; 2]| -> Check {
        point("min", min)?;
        point("max", max)?;
        for k in 0..2 {
            if min[k] >= max[k] {
                return Err(StrokeError::new(
                    format!("max[{k}]"),
                    format!(
                        "must exceed min[{k}] ({} m), got {} m",
                        num(min[k]),
                        num(max[k])
                    ),
                ));
            }
        }
        Ok(())
    };
    let spacing = |s: &Option<f64>| s.map_or(Ok(()), |s| limits.size("spacing", s));
    match shape {
        CanvasPaint::Glob {
            center,
            radius,
            height,
            cells,
        } => {
            point("center", center)?;
            limits.size("radius", *radius)?;
            if let Some(h) = height {
                limits.size("height", *h)?;
            }
            if *cells == Some(0) {
                return Err(StrokeError::new("cells", "must be at least 1"));
            }
            Ok(())
        }
        CanvasPaint::Layer {
            min,
            max,
            thickness,
            spacing: s,
        } => {
            corners(min, max)?;
            limits.size("thickness", *thickness)?;
            spacing(s)
        }
        CanvasPaint::Polygons {
            polygons,
            thickness,
            spacing: s,
        } => {
            if polygons.is_empty() {
                return Err(StrokeError::new("polygons", "no polygon given"));
            }
            for (i, ring) in polygons.iter().enumerate() {
                if ring.len() < 3 {
                    return Err(StrokeError::new(
                        format!("polygons[{i}]"),
                        format!("a polygon needs at least 3 points, got {}", ring.len()),
                    ));
                }
                for (j, p) in ring.iter().enumerate() {
                    point(&format!("polygons[{i}][{j}]"), p)?;
                }
            }
            limits.size("thickness", *thickness)?;
            spacing(s)
        }
        CanvasPaint::Mask {
            path,
            min,
            max,
            thickness,
            threshold,
            invert: _,
            spacing: s,
        } => {
            if path.is_empty() {
                return Err(StrokeError::new("path", "empty image path"));
            }
            corners(min, max)?;
            limits.size("thickness", *thickness)?;
            if let Some(t) = threshold {
                finite("threshold", *t)?;
                if !(0.0..=1.0).contains(t) {
                    return Err(StrokeError::new(
                        "threshold",
                        format!("a luminance threshold lies in [0, 1], got {}", num(*t)),
                    ));
                }
            }
            spacing(s)
        }
    }
}

fn stroke(limits: &Limits, s: &Stroke) -> Check {
    let mut seen = BTreeSet::new();
    for (k, c) in s.reported.iter().enumerate() {
        if !seen.insert(*c) {
            return Err(StrokeError::new(
                format!("reported[{k}]"),
                format!("`{}` is listed twice", c.name()),
            ));
        }
    }
    if s.samples.is_empty() {
        return Err(StrokeError::new(
            "samples",
            "a stroke needs at least one sample",
        ));
    }
    for (i, p) in s.samples.iter().enumerate() {
        sample(limits, s, p).map_err(|e| e.under(&format!("samples[{i}]")))?;
    }
    Ok(())
}

fn sample(limits: &Limits, s: &Stroke, p: &Sample) -> Check {
    non_negative("t", p.t, "s (times count from the start of the file)")?;
    at_most("t", p.t, MAX_TIME, "s", "a sample time")?;
    limits.x("x", p.x)?;
    limits.y("y", p.y)?;
    for c in [Channel::Pressure, Channel::Tilt, Channel::Twist] {
        let listed = s.reported.contains(&c);
        match (listed, p.has(c)) {
            (true, false) => {
                return Err(StrokeError::new(
                    "",
                    format!(
                        "missing `{0}`: the stroke's `reported` lists `{0}`, so every sample \
                         carries it",
                        c.name()
                    ),
                ));
            }
            (false, true) => {
                return Err(StrokeError::new(
                    c.name(),
                    format!(
                        "given, but the stroke's `reported` does not list `{0}`; list it or \
                         leave `{0}` out of the samples",
                        c.name()
                    ),
                ));
            }
            _ => {}
        }
    }
    if let Some(pr) = p.pressure {
        finite("pressure", pr)?;
        if !(0.0..=1.0).contains(&pr) {
            return Err(StrokeError::new(
                "pressure",
                format!("a normalised pressure lies in [0, 1], got {}", num(pr)),
            ));
        }
    }
    if let Some(t) = &p.tilt {
        tilt(t).map_err(|e| e.under("tilt"))?;
    }
    if let Some(tw) = p.twist {
        finite("twist", tw)?;
        at_most("twist", tw.abs(), 1e6, "°", "the size of a twist angle")?;
    }
    Ok(())
}

fn tilt(t: &Tilt) -> Check {
    match *t {
        Tilt::Xy { x, y } => {
            for (name, v) in [("x", x), ("y", y)] {
                finite(name, v)?;
                if v.abs() >= 90.0 {
                    return Err(StrokeError::new(
                        name,
                        format!("a tilt angle lies in (−90°, 90°), got {}°", num(v)),
                    ));
                }
            }
            Ok(())
        }
        Tilt::AltitudeAzimuth { altitude, azimuth } => {
            finite("altitude", altitude)?;
            if !(altitude > 0.0 && altitude <= 90.0) {
                return Err(StrokeError::new(
                    "altitude",
                    format!(
                        "an altitude lies in (0°, 90°] (90° = upright), got {}°",
                        num(altitude)
                    ),
                ));
            }
            finite("azimuth", azimuth)?;
            at_most("azimuth", azimuth.abs(), 1e6, "°", "the size of an azimuth")
        }
    }
}
