//! Each kind of bad input gives an error naming the file, the JSON path and the problem.

use serde_json::{Value, json};

use super::base;
use crate::stroke::StrokeFile;

/// Parses `text` as `bad.json`; the error's Display.
fn error_of(text: &str) -> String {
    match StrokeFile::parse(text, "bad.json") {
        Ok(_) => panic!("parsed, but should have failed:\n{text}"),
        Err(e) => {
            assert_eq!(e.file.as_deref(), Some("bad.json"));
            e.to_string()
        }
    }
}

/// `base()` with the value at JSON `pointer` replaced (or removed for `None`).
fn edited(pointer: &str, value: Option<Value>) -> String {
    let mut doc = base();
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    let target = doc
        .pointer_mut(parent)
        .unwrap_or_else(|| panic!("no {parent}"));
    match (target, value) {
        (Value::Object(m), Some(v)) => {
            m.insert(key.to_string(), v);
        }
        (Value::Object(m), None) => {
            m.remove(key).unwrap_or_else(|| panic!("no {pointer}"));
        }
        (Value::Array(a), Some(v)) => a[key.parse::<usize>().unwrap()] = v,
        (Value::Array(a), None) => {
            a.remove(key.parse::<usize>().unwrap());
        }
        _ => panic!("{parent} is not a container"),
    }
    serde_json::to_string_pretty(&doc).unwrap()
}

/// Asserts that the edit fails with exactly `expected` before the first `…`, or all of it.
fn fails(pointer: &str, value: Option<Value>, expected: &str) {
    let got = error_of(&edited(pointer, value));
    let ok = match expected.split_once('…') {
        Some((head, tail)) => got.starts_with(head) && got.ends_with(tail),
        None => got == expected,
    };
    assert!(
        ok,
        "edit {pointer}\n  expected: {expected}\n  got:      {got}"
    );
}

#[test]
fn the_base_file_is_valid() {
    StrokeFile::parse(&base().to_string(), "base.json").unwrap();
}

#[test]
fn bad_json_names_line_and_column() {
    let text = "{\n  \"format\": \"furrow-strokes\",\n  \"version\": 1\n  \"canvas\": {}\n}";
    assert_eq!(
        error_of(text),
        "bad.json: bad JSON: expected `,` or `}` at line 4 column 3"
    );
    assert_eq!(
        error_of("{\"format\": \"furrow-strokes\", \"events\": [1, 2"),
        "bad.json: events[2]: bad JSON: EOF while parsing a list at line 1 column 44"
    );
    assert_eq!(
        error_of(""),
        "bad.json: bad JSON: EOF while parsing a value at line 1 column 0"
    );
    assert_eq!(
        error_of("{} x"),
        "bad.json: bad JSON: trailing characters at line 1 column 4"
    );
}

#[test]
fn non_finite_numbers_are_named() {
    let sample = |x: &str| {
        base()
            .to_string()
            .replace("\"x\":0.02,\"y\":0.02", &format!("\"x\":{x},\"y\":0.02"))
    };
    for token in ["NaN", "-Infinity", "Infinity", "1e999", "-2e400", "nan"] {
        let got = error_of(&sample(token));
        let want =
            format!("bad.json: events[2].samples[1].x: not a finite number (`{token}` at line 1");
        assert!(got.starts_with(&want), "{token}: {got}");
    }
    for s in ["NaN", "inf", "-Infinity"] {
        fails(
            "/events/2/samples/1/x",
            Some(json!(s)),
            &format!(
                "bad.json: events[2].samples[1].x: not a finite number (the string \"{s}\"; \
                 numbers must be finite JSON numbers)"
            ),
        );
    }
    fails(
        "/events/2/samples/1/x",
        Some(json!("0.5")),
        "bad.json: events[2].samples[1].x: invalid type: string \"0.5\", expected f64; write \
         numbers without quotes",
    );
}

#[test]
fn missing_unknown_duplicate_and_mistyped_fields() {
    fails(
        "/events/2/samples/1/x",
        None,
        "bad.json: events[2].samples[1]: missing field `x`",
    );
    fails("/canvas", None, "bad.json: missing field `canvas`");
    fails(
        "/events/2/samples/1/z",
        Some(json!(1.0)),
        "bad.json: events[2].samples[1].z: unknown field `z`, expected one of `t`, `x`, `y`, \
         `pressure`, `tilt`, `twist`",
    );
    fails(
        "/colour",
        Some(json!("red")),
        "bad.json: colour: unknown field `colour`, expected one of `canvas`, `simulation`, …",
    );
    fails(
        "/events/2/samples/1/y",
        Some(json!([1])),
        "bad.json: events[2].samples[1].y: invalid type: sequence, expected f64",
    );
    fails(
        "/seed",
        Some(json!(-1)),
        "bad.json: seed: invalid value: integer `-1`, expected u64",
    );
    fails(
        "/events/1/type",
        Some(json!("dip")),
        "bad.json: events[1].type: unknown event type `dip`; expected one of place_paint, \
         load_brush, brush_change, reload, wait, stroke",
    );
    fails(
        "/events/1/type",
        None,
        "bad.json: events[1]: missing field `type` (one of place_paint, load_brush, \
         brush_change, reload, wait, stroke)",
    );
    fails(
        "/events/7/amount",
        Some(json!(1.0)),
        "bad.json: events[7].amount: unknown field: a reload event has only `type` (it \
         repeats the brush's last load_brush)",
    );
    fails(
        "/events/3/duration",
        None,
        "bad.json: events[3]: missing field `duration`",
    );
    fails(
        "/events/2/samples/0/tilt",
        Some(json!({"x": 1.0, "azimuth": 3.0})),
        "bad.json: events[2].samples[0].tilt: mixes the two forms; a tilt is {\"x\": deg, \
         \"y\": deg} or {\"altitude\": deg, \"azimuth\": deg}",
    );
    fails(
        "/events/0/shape",
        Some(json!({"kind": "blob"})),
        "bad.json: events[0].shape.kind: unknown variant `blob`, expected one of `glob`, `layer`, \
         `polygons`, `mask`",
    );
    // Duplicate keys fail while reading the JSON, before anything else is looked at.
    assert_eq!(
        error_of(r#"{"events": [{"samples": [{"t": 0, "x": 1, "x": 2}]}]}"#),
        "bad.json: events[0].samples[0].x: duplicate key `x` at line 1 column 45"
    );
}

#[test]
fn values_out_of_range() {
    fails(
        "/events/2/samples/1/pressure",
        Some(json!(1.5)),
        "bad.json: events[2].samples[1].pressure: a normalised pressure lies in [0, 1], got 1.5",
    );
    fails(
        "/events/2/samples/1/pressure",
        Some(json!(-0.1)),
        "bad.json: events[2].samples[1].pressure: a normalised pressure lies in [0, 1], got -0.1",
    );
    fails(
        "/canvas/width",
        Some(json!(0.0)),
        "bad.json: canvas.width: must be > 0 m, got 0",
    );
    fails(
        "/canvas/height",
        Some(json!(-2.0)),
        "bad.json: canvas.height: must be > 0 m, got -2",
    );
    fails(
        "/events/2/samples/0/tilt",
        Some(json!({"x": 90.0, "y": 0.0})),
        "bad.json: events[2].samples[0].tilt.x: a tilt angle lies in (−90°, 90°), got 90°",
    );
    fails(
        "/events/2/samples/0/tilt",
        Some(json!({"altitude": 0.0, "azimuth": 0.0})),
        "bad.json: events[2].samples[0].tilt.altitude: an altitude lies in (0°, 90°] (90° = \
         upright), got 0°",
    );
    fails(
        "/events/3/duration",
        Some(json!(0.0)),
        "bad.json: events[3].duration: must be > 0 s, got 0",
    );
    fails(
        "/events/1/amount",
        Some(json!(-1e-8)),
        "bad.json: events[1].amount: must be > 0 m³ (a paint volume), got -1e-8",
    );
    fails(
        "/simulation",
        Some(json!({"tolerance": 2.0})),
        "bad.json: simulation.tolerance: a relative residual tolerance must be < 1, got 2",
    );
    fails(
        "/events/0/shape/radius",
        Some(json!(0.0)),
        "bad.json: events[0].shape.radius: must be > 0 m, got 0",
    );
    fails(
        "/events/2/samples",
        Some(json!([])),
        "bad.json: events[2].samples: a stroke needs at least one sample",
    );
    fails(
        "/events/2/samples/0/t",
        Some(json!(-0.5)),
        "bad.json: events[2].samples[0].t: must be ≥ 0 s (times count from the start of the \
         file), got -0.5",
    );
}

/// Regression (absurd but finite numbers passed validation and failed late under another
/// name: `amount = 1e308` as `events[2].shape.radius`, `canvas.width = 1e308` as the
/// `--scale` flag, a huge thickness as `mass inf`): each is named at its own key.
#[test]
fn absurd_finite_values_are_named_at_their_key() {
    fails(
        "/events/1/amount",
        Some(json!(1e308)),
        "bad.json: events[1].amount: 1e308 m³ is out of range: a load on this canvas (a half \
         ball as wide as its larger side) is at most 0.00026179938779914946 m³",
    );
    fails(
        "/canvas/width",
        Some(json!(1e308)),
        "bad.json: canvas.width: 1e308 m is out of range: a canvas side is at most 1 m",
    );
    fails(
        "/events/0/shape",
        Some(json!({"kind": "layer", "min": [0.0, 0.0], "max": [0.01, 0.01], "thickness": 1e300})),
        "bad.json: events[0].shape.thickness: 1e300 m is out of range: a size on this canvas \
         (its larger side) is at most 0.1 m",
    );
    fails(
        "/events/0/shape/center",
        Some(json!([1e308, 0.02])),
        "bad.json: events[0].shape.center[0]: 1e308 m is out of range: a canvas x lies within \
         one canvas side of the canvas, in [-0.1, 0.2] m",
    );
    fails(
        "/events/2/samples/1/y",
        Some(json!(-1e308)),
        "bad.json: events[2].samples[1].y: -1e308 m is out of range: a canvas y lies within one \
         canvas side of the canvas, in [-0.1, 0.15000000000000002] m",
    );
    fails(
        "/events/2/samples/2/t",
        Some(json!(1e300)),
        "bad.json: events[2].samples[2].t: 1e300 s is out of range: a sample time is at most \
         86400 s",
    );
    fails(
        "/simulation",
        Some(json!({"gravity": [0.0, 0.0, -1e200]})),
        "bad.json: simulation.gravity[2]: 1e200 m/s² is out of range: the size of a gravity \
         component is at most 1000 m/s²",
    );
    fails(
        "/events/0/pigments/blue",
        Some(json!(1e300)),
        "bad.json: events[0].pigments.blue: 1e300 is out of range: a concentration is at most \
         1000000",
    );
}

#[test]
fn reported_fields_match_the_samples() {
    fails(
        "/events/2/samples/1/pressure",
        None,
        "bad.json: events[2].samples[1]: missing `pressure`: the stroke's `reported` lists \
         `pressure`, so every sample carries it",
    );
    fails(
        "/events/6/samples/0/twist",
        Some(json!(3.0)),
        "bad.json: events[6].samples[0].twist: given, but the stroke's `reported` does not \
         list `twist`; list it or leave `twist` out of the samples",
    );
    fails(
        "/events/2/reported",
        Some(json!(["pressure", "tilt", "pressure"])),
        "bad.json: events[2].reported[2]: `pressure` is listed twice",
    );
    fails(
        "/events/2/reported",
        Some(json!(["pressure", "tilt", "angle"])),
        "bad.json: events[2].reported[2]: unknown variant `angle`, expected one of \
         `pressure`, `tilt`, `twist`",
    );
}

#[test]
fn time_must_not_go_backwards() {
    // Within a stroke.
    let mut doc = base();
    let samples = doc.pointer_mut("/events/2/samples").unwrap();
    let mut many: Vec<Value> = (0..17)
        .map(|k| {
            json!({"t": 0.1 + 0.03 * k as f64, "x": 0.0, "y": 0.0, "pressure": 0.1,
                         "tilt": {"x": 0.0, "y": 0.0}})
        })
        .collect();
    many[16]["t"] = json!(0.61);
    many.push(
        json!({"t": 0.52, "x": 0.0, "y": 0.0, "pressure": 0.1, "tilt": {"x": 0.0, "y": 0.0}}),
    );
    *samples = Value::Array(many);
    doc["events"][3]["duration"] = json!(0.1);
    let got = error_of(&doc.to_string());
    assert_eq!(
        got,
        "bad.json: events[2].samples[17].t: time goes backwards (0.52 s after 0.61 s at \
         samples[16])"
    );
    // Across events: the second stroke starts before the wait after the first one ends.
    fails(
        "/events/6/samples/0/t",
        Some(json!(0.7)),
        "bad.json: events[6].samples[0].t: time goes backwards (0.7 s, but events[3] (wait) \
         ends at 0.8 s)",
    );
    fails(
        "/events/8/samples/0/t",
        Some(json!(0.95)),
        "bad.json: events[8].samples[0].t: time goes backwards (0.95 s, but events[6] \
         (stroke) ends at 1 s)",
    );
}

#[test]
fn references_must_resolve() {
    fails(
        "/events/4/brush",
        Some(json!("b9")),
        "bad.json: events[4].brush: unknown brush `b9`; the file's brushes are b1, b2",
    );
    fails(
        "/events/8/brush",
        Some(json!("b3")),
        "bad.json: events[8].brush: unknown brush `b3`; the file's brushes are b1, b2",
    );
    fails(
        "/events/0/pigments",
        Some(json!({"red": 1.0})),
        "bad.json: events[0].pigments.red: unknown pigment; the file's pigments are white, blue",
    );
    fails(
        "/events/1/pigments",
        Some(json!({"white": -0.5, "blue": 1.0})),
        "bad.json: events[1].pigments.white: must be ≥ 0 (a concentration), got -0.5",
    );
    fails(
        "/events/1/pigments",
        Some(json!({"white": 0.0})),
        "bad.json: events[1].pigments: concentrations sum to 0; paint needs at least one \
         pigment with a positive concentration",
    );
    fails(
        "/events/1/pigments",
        Some(json!({})),
        "bad.json: events[1].pigments: concentrations sum to 0; paint needs at least one \
         pigment with a positive concentration",
    );
    fails(
        "/events/0/material",
        Some(json!("oil")),
        "bad.json: events[0].material: unknown material `oil`; the file's materials are paint",
    );
    fails(
        "/paint_material",
        Some(json!("oil")),
        "bad.json: paint_material: unknown material `oil`; the file's materials are paint",
    );
    fails(
        "/materials/0/preset",
        Some(json!("ketchup")),
        "bad.json: materials[0].preset: unknown preset 'ketchup'; known: …",
    );
    fails(
        "/brushes/1/id",
        Some(json!("b1")),
        "bad.json: brushes[1].id: duplicate brush id `b1` (also at brushes[0].id)",
    );
    fails(
        "/pigments",
        Some(json!(["white", "blue", "white"])),
        "bad.json: pigments[2]: duplicate pigment `white` (also at pigments[0])",
    );
    // reload before the brush in the hand was ever loaded.
    let mut doc = base();
    doc["events"].as_array_mut().unwrap().remove(5);
    assert_eq!(
        error_of(&doc.to_string()),
        "bad.json: events[6]: reload: brush `b2` has no earlier load_brush to repeat"
    );
    let mut doc = base();
    doc["brushes"] = json!([]);
    assert_eq!(
        error_of(&doc.to_string()),
        "bad.json: events[1]: a load_brush event needs a brush, but `brushes` is empty"
    );
}

#[test]
fn header_format_and_version() {
    fails(
        "/version",
        Some(json!(2)),
        "bad.json: version: unsupported version 2: this build of furrow reads version 1 only \
         (the file was written by a newer furrow)",
    );
    fails(
        "/version",
        Some(json!(0)),
        "bad.json: version: 0 is not a stroke-file version (this build reads version 1 only)",
    );
    fails(
        "/version",
        Some(json!("1")),
        "bad.json: version: expected a positive integer, found \"1\" (this build reads version \
         1 only)",
    );
    fails(
        "/version",
        None,
        "bad.json: version: missing; the header needs \"version\": 1",
    );
    fails(
        "/format",
        Some(json!("furrow-scene")),
        "bad.json: format: expected \"furrow-strokes\", found \"furrow-scene\"; this is not a \
         furrow stroke file",
    );
    fails(
        "/format",
        None,
        "bad.json: format: missing; a stroke file starts with \"format\": \"furrow-strokes\"",
    );
    assert_eq!(
        error_of("[1, 2]"),
        "bad.json: a stroke file is a JSON object, found an array"
    );
}

#[test]
fn load_names_the_file() {
    let e = StrokeFile::load("/nonexistent/strokes.json").unwrap_err();
    assert_eq!(e.file.as_deref(), Some("/nonexistent/strokes.json"));
    assert!(
        e.to_string()
            .starts_with("/nonexistent/strokes.json: cannot read: "),
        "{e}"
    );
}
