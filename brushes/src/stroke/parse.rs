//! Typed reading of an (upgraded) stroke-file body, with the JSON path of every error.
//!
//! Serde's derived deserializers say *what* is wrong ("missing field `x`", "invalid type:
//! string, expected f64"); `serde_path_to_error` adds *where*. Events are read one by one
//! (dispatching on `"type"` here rather than through serde's internally tagged enums, which
//! buffer their content and lose the path), so an error inside a sample still names it:
//! `events[3].samples[17].x`.

use furrow_core::scene::spec::MaterialSpec;
use serde::Deserialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};
use serde_path_to_error::Segment;

use super::error::{StrokeError, join};
use super::migrate::kind_of;
use super::model::{BrushSpec, Canvas, EVENT_TYPES, Event, Simulation, StrokeFile};

/// The top level of the body: [`StrokeFile`] with its events still raw.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Body {
    canvas: Canvas,
    #[serde(default)]
    simulation: Simulation,
    materials: Vec<MaterialSpec>,
    paint_material: String,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    pigments: Vec<String>,
    #[serde(default)]
    brushes: Vec<BrushSpec>,
    events: Vec<Value>,
}

/// Reads a body (top-level object without `format` and `version`) into a [`StrokeFile`],
/// checking types and keys only; ranges and references are [`super::validate`]'s job.
pub(crate) fn body(body: Map<String, Value>) -> Result<StrokeFile, StrokeError> {
    let body: Body = typed(&Value::Object(body))?;
    let events = body
        .events
        .iter()
        .enumerate()
        .map(|(i, e)| event(e).map_err(|err| err.under(&format!("events[{i}]"))))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(StrokeFile {
        canvas: body.canvas,
        simulation: body.simulation,
        materials: body.materials,
        paint_material: body.paint_material,
        seed: body.seed,
        pigments: body.pigments,
        brushes: body.brushes,
        events,
    })
}

/// One event object, dispatched on its `"type"`.
fn event(value: &Value) -> Result<Event, StrokeError> {
    let Value::Object(map) = value else {
        return Err(StrokeError::new(
            "",
            format!(
                "an event is an object with a \"type\", found {}",
                kind_of(value)
            ),
        ));
    };
    let expected = EVENT_TYPES.join(", ");
    let ty = match map.get("type") {
        Some(Value::String(s)) => s.as_str(),
        Some(other) => {
            return Err(StrokeError::new(
                "type",
                format!("expected a string (one of {expected}), found {other}"),
            ));
        }
        None => {
            return Err(StrokeError::new(
                "",
                format!("missing field `type` (one of {expected})"),
            ));
        }
    };
    let mut rest = map.clone();
    rest.remove("type");
    let rest = Value::Object(rest);
    Ok(match ty {
        "place_paint" => Event::PlacePaint(typed(&rest)?),
        "load_brush" => Event::LoadBrush(typed(&rest)?),
        "brush_change" => Event::BrushChange(typed(&rest)?),
        "wait" => Event::Wait(typed(&rest)?),
        "stroke" => Event::Stroke(typed(&rest)?),
        "reload" => match map.keys().find(|k| *k != "type") {
            None => Event::Reload,
            Some(k) => {
                return Err(StrokeError::new(
                    k.as_str(),
                    "unknown field: a reload event has only `type` (it repeats the brush's \
                     last load_brush)",
                ));
            }
        },
        other => {
            return Err(StrokeError::new(
                "type",
                format!("unknown event type `{other}`; expected one of {expected}"),
            ));
        }
    })
}

/// Deserializes `value` as `T`, naming the path of any error inside it.
fn typed<T: DeserializeOwned>(value: &Value) -> Result<T, StrokeError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let segments: Vec<&Segment> = e.path().iter().collect();
        let path = segments.iter().fold(String::new(), |p, s| match s {
            Segment::Seq { index } => join(&p, &format!("[{index}]")),
            Segment::Map { key } => join(&p, key),
            Segment::Enum { variant } => join(&p, variant),
            Segment::Unknown => join(&p, "?"),
        });
        let message = e.inner().to_string();
        let message = match lookup(value, &segments) {
            Some(Value::String(s)) if message.starts_with("invalid type: string") => {
                match s.trim().parse::<f64>() {
                    Ok(v) if !v.is_finite() => format!(
                        "not a finite number (the string \"{s}\"; numbers must be finite JSON \
                         numbers)"
                    ),
                    Ok(_) => format!("{message}; write numbers without quotes"),
                    Err(_) => message,
                }
            }
            _ => message,
        };
        StrokeError::new(path, message)
    })
}

/// The value at `segments` below `value`, if there is one.
fn lookup<'v>(value: &'v Value, segments: &[&Segment]) -> Option<&'v Value> {
    segments.iter().try_fold(value, |v, s| match s {
        Segment::Seq { index } => v.get(*index),
        Segment::Map { key } => v.get(key.as_str()),
        Segment::Enum { .. } | Segment::Unknown => Some(v),
    })
}
