//! `assets/stroke.schema.json` agrees with the reader: every valid file (examples, random
//! files) validates against it, and typical invalid ones do not. A small validator for the
//! keywords the schema uses stands in for a JSON Schema crate; it refuses any other keyword,
//! so the schema cannot drift into parts this test ignores.

use std::path::PathBuf;

use serde_json::{Value, json};

use super::{base, random};
use crate::stroke::StrokeFile;

fn schema() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/stroke.schema.json");
    let text = std::fs::read_to_string(&path).unwrap();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn type_ok(name: &str, v: &Value) -> bool {
    match name {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "number" => v.is_number(),
        "integer" => v.is_u64() || v.is_i64(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        other => panic!("unknown type {other}"),
    }
}

/// Validates `v` against `s` (a schema inside `root`); the error names the instance path.
fn check(root: &Value, s: &Value, v: &Value, at: &str) -> Result<(), String> {
    let s = s.as_object().expect("a schema is an object");
    let fail = |m: String| Err(format!("{at}: {m}"));
    for (k, arg) in s {
        match k.as_str() {
            "$schema" | "title" | "description" | "default" | "$defs" => {}
            "$ref" => {
                let name = arg.as_str().unwrap().strip_prefix("#/$defs/").unwrap();
                check(root, &root["$defs"][name], v, at)?;
            }
            "type" => {
                if !type_ok(arg.as_str().unwrap(), v) {
                    return fail(format!("not of type {arg}"));
                }
            }
            "const" if v != arg => return fail(format!("is not {arg}")),
            "const" => {}
            "enum" if !arg.as_array().unwrap().contains(v) => return fail(format!("not in {arg}")),
            "enum" => {}
            "minimum" if v.is_number() && num(v) < num(arg) => return fail(format!("< {arg}")),
            "maximum" if v.is_number() && num(v) > num(arg) => return fail(format!("> {arg}")),
            "exclusiveMinimum" if v.is_number() && num(v) <= num(arg) => {
                return fail(format!("≤ {arg}"));
            }
            "exclusiveMaximum" if v.is_number() && num(v) >= num(arg) => {
                return fail(format!("≥ {arg}"));
            }
            "minimum" | "maximum" | "exclusiveMinimum" | "exclusiveMaximum" => {}
            "minLength"
                if v.as_str()
                    .is_some_and(|t| (t.chars().count() as u64) < arg.as_u64().unwrap()) =>
            {
                return fail("too short".into());
            }
            "minLength" => {}
            "minItems" | "maxItems" | "uniqueItems" | "items" => {
                let Some(a) = v.as_array() else { continue };
                let n = arg.as_u64().unwrap_or(0) as usize;
                match k.as_str() {
                    "minItems" if a.len() < n => return fail(format!("fewer than {n} items")),
                    "maxItems" if a.len() > n => return fail(format!("more than {n} items")),
                    "uniqueItems" if arg == &json!(true) => {
                        for (i, x) in a.iter().enumerate() {
                            if a[..i].contains(x) {
                                return fail(format!("repeats {x}"));
                            }
                        }
                    }
                    "items" => {
                        for (i, x) in a.iter().enumerate() {
                            check(root, arg, x, &format!("{at}[{i}]"))?;
                        }
                    }
                    _ => {}
                }
            }
            "required" | "properties" | "additionalProperties" | "minProperties" => {
                let Some(o) = v.as_object() else { continue };
                let props = s.get("properties").and_then(Value::as_object);
                match k.as_str() {
                    "required" => {
                        for r in arg.as_array().unwrap() {
                            if !o.contains_key(r.as_str().unwrap()) {
                                return fail(format!("missing {r}"));
                            }
                        }
                    }
                    "properties" => {
                        for (name, sub) in arg.as_object().unwrap() {
                            if let Some(x) = o.get(name) {
                                check(root, sub, x, &format!("{at}.{name}"))?;
                            }
                        }
                    }
                    "additionalProperties" => {
                        for (name, x) in o {
                            if props.is_some_and(|p| p.contains_key(name)) {
                                continue;
                            }
                            match arg {
                                Value::Bool(false) => return fail(format!("unknown key {name}")),
                                Value::Bool(true) => {}
                                sub => check(root, sub, x, &format!("{at}.{name}"))?,
                            }
                        }
                    }
                    _ => {
                        if (o.len() as u64) < arg.as_u64().unwrap() {
                            return fail("too few keys".into());
                        }
                    }
                }
            }
            "oneOf" => {
                let passing = arg
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|sub| check(root, sub, v, at).is_ok())
                    .count();
                if passing != 1 {
                    return fail(format!("matches {passing} of the oneOf alternatives"));
                }
            }
            other => panic!("schema keyword `{other}` is not supported by this test"),
        }
    }
    Ok(())
}

fn valid(doc: &Value) -> Result<(), String> {
    let root = schema();
    check(&root, &root, doc, "")
}

#[test]
fn every_valid_file_satisfies_the_schema() {
    valid(&base()).unwrap();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/strokes");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue; // generate_examples.py
        }
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        valid(&doc).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    for seed in 0..100 {
        let text = random::file(seed).to_json_pretty();
        let doc: Value = serde_json::from_str(&text).unwrap();
        valid(&doc).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    }
}

#[test]
fn the_schema_rejects_what_the_reader_rejects() {
    let cases: [(&str, Value); 9] = [
        ("/events/2/samples/1/pressure", json!(1.5)),
        ("/events/2/samples/1/z", json!(0.0)),
        ("/canvas/width", json!(0.0)),
        ("/version", json!(2)),
        ("/format", json!("furrow-scene")),
        ("/events/1/type", json!("dip")),
        ("/events/2/samples", json!([])),
        (
            "/events/2/samples/0/tilt",
            json!({"x": 1.0, "azimuth": 2.0}),
        ),
        ("/events/0/shape/kind", json!("blob")),
    ];
    for (pointer, value) in cases {
        let mut doc = base();
        let (parent, key) = pointer.rsplit_once('/').unwrap();
        doc.pointer_mut(parent).unwrap()[key] = value;
        assert!(valid(&doc).is_err(), "schema accepts {pointer}");
        assert!(
            StrokeFile::parse(&doc.to_string(), "").is_err(),
            "reader accepts {pointer}"
        );
    }
}
