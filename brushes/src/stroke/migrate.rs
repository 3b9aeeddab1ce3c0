//! The stroke-file header (`format`, `version`) and the version policy.
//!
//! # Policy
//!
//! * Every file says `"format": "furrow-strokes"` and `"version": n` (a positive integer).
//!   Writers always write [`CURRENT_VERSION`].
//! * A reader refuses a file newer than its [`CURRENT_VERSION`], naming the file's version
//!   and the versions it reads; it never guesses at fields it does not know.
//! * A reader upgrades an older file by a chain of pure functions on the JSON body,
//!   v(n) → v(n+1) → … → current ([`UPGRADES`]), before the typed parse and validation.
//!   Each step is deterministic, reads no files and no clock, and keeps the file's meaning:
//!   e.g. if v(n+1) changes a default, the step writes the old default out explicitly. A
//!   released step is never edited; a later fix is a new version.
//! * Breaking change = anything that makes a reader of the previous version reject a file
//!   or read it differently: a new field or event type (readers reject unknown keys), a
//!   renamed or removed field, a changed unit, default or meaning, a tightened range. Each
//!   bumps the version and adds one step. Documentation-only changes do not.
//! * Every released version keeps an example in `assets/strokes/` that current readers must
//!   keep reading (the tests parse them all).
//!
//! Version 1 is the first version, so the chain is empty today.

use serde_json::{Map, Value};

use super::error::StrokeError;

/// The `format` value of every stroke file.
pub const FORMAT: &str = "furrow-strokes";

/// The oldest version this build reads.
pub const FIRST_VERSION: u64 = 1;

/// The version this build reads natively and writes.
pub const CURRENT_VERSION: u64 = 1;

/// One upgrade step: the body (the top-level object without `format`/`version`) of a file of
/// version n, to that of version n + 1. Errors are paths and messages in the version-n body.
pub type Upgrade = fn(Map<String, Value>) -> Result<Map<String, Value>, StrokeError>;

/// `UPGRADES[i]` upgrades version `FIRST_VERSION + i` to `FIRST_VERSION + i + 1`.
pub const UPGRADES: &[Upgrade] = &[];

const _: () = assert!(UPGRADES.len() as u64 == CURRENT_VERSION - FIRST_VERSION);

/// Checks the header of a parsed file and returns its body upgraded to [`CURRENT_VERSION`].
pub fn upgrade(document: Value) -> Result<Map<String, Value>, StrokeError> {
    let Value::Object(mut body) = document else {
        return Err(StrokeError::new(
            "",
            format!(
                "a stroke file is a JSON object, found {}",
                kind_of(&document)
            ),
        ));
    };
    check_format(body.remove("format"))?;
    let version = read_version(body.remove("version"))?;
    run_chain(body, version, FIRST_VERSION, UPGRADES)
}

/// Applies `steps` (where `steps[i]` upgrades version `first + i`) to a body of version
/// `from` (`first ≤ from ≤ first + steps.len()`), giving a body of version
/// `first + steps.len()`.
pub fn run_chain(
    mut body: Map<String, Value>,
    from: u64,
    first: u64,
    steps: &[Upgrade],
) -> Result<Map<String, Value>, StrokeError> {
    let skip = from
        .checked_sub(first)
        .and_then(|s| usize::try_from(s).ok());
    let Some(skip) = skip.filter(|&s| s <= steps.len()) else {
        return Err(StrokeError::new(
            "version",
            format!(
                "no upgrade path from version {from} (the chain covers {first} to {})",
                first + steps.len() as u64
            ),
        ));
    };
    for (i, step) in steps.iter().enumerate().skip(skip) {
        let v = first + i as u64;
        body = step(body).map_err(|e| StrokeError {
            message: format!("upgrading version {v} to {}: {}", v + 1, e.message),
            ..e
        })?;
    }
    Ok(body)
}

fn check_format(format: Option<Value>) -> Result<(), StrokeError> {
    match format {
        Some(Value::String(s)) if s == FORMAT => Ok(()),
        Some(other) => Err(StrokeError::new(
            "format",
            format!("expected \"{FORMAT}\", found {other}; this is not a furrow stroke file"),
        )),
        None => Err(StrokeError::new(
            "format",
            format!("missing; a stroke file starts with \"format\": \"{FORMAT}\""),
        )),
    }
}

fn read_version(version: Option<Value>) -> Result<u64, StrokeError> {
    let supported = if FIRST_VERSION == CURRENT_VERSION {
        format!("version {CURRENT_VERSION} only")
    } else {
        format!("versions {FIRST_VERSION} to {CURRENT_VERSION}")
    };
    let Some(version) = version else {
        return Err(StrokeError::new(
            "version",
            format!("missing; the header needs \"version\": {CURRENT_VERSION}"),
        ));
    };
    let Some(v) = version.as_u64() else {
        return Err(StrokeError::new(
            "version",
            format!("expected a positive integer, found {version} (this build reads {supported})"),
        ));
    };
    if v > CURRENT_VERSION {
        return Err(StrokeError::new(
            "version",
            format!(
                "unsupported version {v}: this build of furrow reads {supported} \
                 (the file was written by a newer furrow)"
            ),
        ));
    }
    if v < FIRST_VERSION {
        return Err(StrokeError::new(
            "version",
            format!("{v} is not a stroke-file version (this build reads {supported})"),
        ));
    }
    Ok(v)
}

/// "an array", "a string", ... for messages.
pub(crate) fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}
