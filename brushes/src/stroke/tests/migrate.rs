//! The header check and the upgrade-chain machinery.

use serde_json::{Map, Value, json};

use crate::stroke::StrokeError;
use crate::stroke::migrate::{CURRENT_VERSION, FIRST_VERSION, UPGRADES, run_chain, upgrade};

#[test]
fn the_current_version_needs_no_upgrade() {
    assert_eq!(UPGRADES.len() as u64, CURRENT_VERSION - FIRST_VERSION);
    let body = upgrade(json!({"format": "furrow-strokes", "version": 1, "seed": 4})).unwrap();
    assert_eq!(Value::Object(body), json!({"seed": 4}));
}

// A chain of two steps standing for versions 1 → 2 → 3, to exercise the machinery (the
// product's chain is empty: version 1 is the only version).
fn rename_seed(mut b: Map<String, Value>) -> Result<Map<String, Value>, StrokeError> {
    let seed = b.remove("seed").unwrap_or(json!(0));
    b.insert("random_seed".into(), seed);
    Ok(b)
}

fn add_unit(mut b: Map<String, Value>) -> Result<Map<String, Value>, StrokeError> {
    if b.contains_key("unit") {
        return Err(StrokeError::new("unit", "already present"));
    }
    b.insert("unit".into(), json!("m"));
    Ok(b)
}

#[test]
fn the_chain_runs_from_the_file_version_to_the_last() {
    let steps: &[crate::stroke::migrate::Upgrade] = &[rename_seed, add_unit];
    let body = |v: Value| v.as_object().unwrap().clone();
    let from1 = run_chain(body(json!({"seed": 9})), 1, 1, steps).unwrap();
    assert_eq!(Value::Object(from1), json!({"random_seed": 9, "unit": "m"}));
    let from2 = run_chain(body(json!({"random_seed": 9})), 2, 1, steps).unwrap();
    assert_eq!(Value::Object(from2), json!({"random_seed": 9, "unit": "m"}));
    let from3 = run_chain(body(json!({"x": 1})), 3, 1, steps).unwrap();
    assert_eq!(Value::Object(from3), json!({"x": 1}));
    let e = run_chain(body(json!({})), 4, 1, steps).unwrap_err();
    assert_eq!(
        e.to_string(),
        "version: no upgrade path from version 4 (the chain covers 1 to 3)"
    );
    let e = run_chain(body(json!({"unit": "m"})), 2, 1, steps).unwrap_err();
    assert_eq!(
        e.to_string(),
        "unit: upgrading version 2 to 3: already present"
    );
}
