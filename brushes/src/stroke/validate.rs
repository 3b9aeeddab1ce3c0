//! Range and reference checks of a [`StrokeFile`] (everything but the timeline, which
//! [`Timeline::build`](super::timeline::Timeline::build) checks).
//!
//! Every f64 is checked to be finite: a parsed file cannot hold NaN (JSON has none), but a
//! file built in code can, and serde_json would write it as `null`.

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

/// Checks everything about `file` except the timeline.
pub(crate) fn static_checks(file: &StrokeFile) -> Check {
    let c = &file.canvas;
    positive("canvas.width", c.width, "m")?;
    positive("canvas.height", c.height, "m")?;
    non_negative("canvas.friction", c.friction, "")?;

    let s = &file.simulation;
    positive("simulation.cfl", s.cfl, "")?;
    positive("simulation.max_dt", s.max_dt, "s")?;
    if let Some(dt) = s.dt {
        positive("simulation.dt", dt, "s")?;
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
    for (k, g) in s.gravity.iter().enumerate() {
        finite(&format!("simulation.gravity[{k}]"), *g)?;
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
        event(file, e).map_err(|err| err.under(&format!("events[{i}]")))?;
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

fn event(file: &StrokeFile, e: &Event) -> Check {
    match e {
        Event::PlacePaint(p) => {
            canvas_paint(&p.shape).map_err(|err| err.under("shape"))?;
            if let Some(m) = &p.material {
                material_ref(file, "material", m)?;
            }
            pigments(file, &p.pigments).map_err(|err| err.under("pigments"))
        }
        Event::LoadBrush(l) => {
            pigments(file, &l.pigments).map_err(|err| err.under("pigments"))?;
            positive("amount", l.amount, "m³ (a paint volume)")?;
            if let Some(m) = &l.material {
                material_ref(file, "material", m)?;
            }
            Ok(())
        }
        Event::Wait(w) => positive("duration", w.duration, "s"),
        Event::Stroke(s) => stroke(s),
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

fn canvas_paint(shape: &CanvasPaint) -> Check {
    let corners = |min: &[f64; 2], max: &[f64; 2]| -> Check {
        for k in 0..2 {
            finite(&format!("min[{k}]"), min[k])?;
            finite(&format!("max[{k}]"), max[k])?;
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
    let spacing = |s: &Option<f64>| s.map_or(Ok(()), |s| positive("spacing", s, "m"));
    match shape {
        CanvasPaint::Glob {
            center,
            radius,
            height,
            cells,
        } => {
            finite("center[0]", center[0])?;
            finite("center[1]", center[1])?;
            positive("radius", *radius, "m")?;
            if let Some(h) = height {
                positive("height", *h, "m")?;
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
            positive("thickness", *thickness, "m")?;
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
                    finite(&format!("polygons[{i}][{j}][0]"), p[0])?;
                    finite(&format!("polygons[{i}][{j}][1]"), p[1])?;
                }
            }
            positive("thickness", *thickness, "m")?;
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
            positive("thickness", *thickness, "m")?;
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

fn stroke(s: &Stroke) -> Check {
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
        sample(s, p).map_err(|e| e.under(&format!("samples[{i}]")))?;
    }
    Ok(())
}

fn sample(s: &Stroke, p: &Sample) -> Check {
    non_negative("t", p.t, "s (times count from the start of the file)")?;
    finite("x", p.x)?;
    finite("y", p.y)?;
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
            finite("azimuth", azimuth)
        }
    }
}
