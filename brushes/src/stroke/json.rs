//! Strict JSON reading: text → [`serde_json::Value`] with the JSON path of every failure.
//!
//! serde_json reports syntax errors by line and column only; this reader also keeps a stack
//! of the keys and indices it is inside, so an error names the value it is in
//! (`events[3].samples[17].x: not a finite number ...`). On top of plain JSON it rejects
//! duplicate object keys (serde_json would keep the last one silently), and it recognises
//! the non-finite tokens some writers emit (`NaN`, `Infinity`, `-Infinity`, or numbers
//! beyond ±1.8e308) and says so instead of "expected value".
//!
//! Nesting is bounded by serde_json's recursion limit (128), so hostile input cannot
//! overflow the stack.

use std::cell::RefCell;
use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};

use super::error::StrokeError;

/// One step of a JSON path.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

/// Renders a path: `[Key(events), Index(3), Key(t)]` → `events[3].t`.
fn render(steps: &[Step]) -> String {
    let mut out = String::new();
    for s in steps {
        match s {
            Step::Key(k) if out.is_empty() => out.push_str(k),
            Step::Key(k) => {
                out.push('.');
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// Parses `text` into a JSON value, strictly (see the module docs).
pub(crate) fn read(text: &str) -> Result<Value, StrokeError> {
    let stack = RefCell::new(Vec::new());
    let mut de = serde_json::Deserializer::from_str(text);
    let result = Reader { stack: &stack }
        .deserialize(&mut de)
        .and_then(|v| de.end().map(|()| v));
    result.map_err(|e| describe(&e, text, &render(&stack.borrow())))
}

/// Turns a serde_json error into a [`StrokeError`] at `path`.
fn describe(e: &serde_json::Error, text: &str, path: &str) -> StrokeError {
    use serde_json::error::Category;
    let message = match e.classify() {
        Category::Syntax => match non_finite_token(text, e.line(), e.column()) {
            Some(token) => format!(
                "not a finite number (`{token}` at line {}, column {}; JSON numbers must be \
                 finite, and JSON has no NaN or Infinity)",
                e.line(),
                e.column()
            ),
            None => format!("bad JSON: {e}"),
        },
        Category::Eof => format!("bad JSON: {e}"),
        Category::Data | Category::Io => e.to_string(),
    };
    StrokeError::new(path, message)
}

/// The token around a syntax error at (`line`, `column`) (1-based, as serde_json counts) if
/// it spells a non-finite number (`NaN`, `inf`, `-Infinity`, `1e999`, ...).
fn non_finite_token(text: &str, line: usize, column: usize) -> Option<String> {
    let line_start = if line <= 1 {
        0
    } else {
        text.match_indices('\n').nth(line - 2)?.0 + 1
    };
    let bytes = text.as_bytes();
    let pos = (line_start + column.saturating_sub(1)).min(bytes.len());
    let is_token = |b: u8| b.is_ascii_alphanumeric() || b == b'+' || b == b'-' || b == b'.';
    let mut start = pos;
    while start > line_start && is_token(bytes[start - 1]) {
        start -= 1;
    }
    let mut end = pos;
    while end < bytes.len() && is_token(bytes[end]) {
        end += 1;
    }
    let token = text.get(start..end)?;
    match token.parse::<f64>() {
        Ok(v) if !v.is_finite() => Some(token.to_string()),
        _ => None,
    }
}

/// A [`DeserializeSeed`] building a [`Value`] while keeping the path in `stack`. A step is
/// pushed before a child is read and popped after it succeeds, so when an error unwinds the
/// stack still holds the path of the value where it happened.
#[derive(Clone, Copy)]
struct Reader<'s> {
    stack: &'s RefCell<Vec<Step>>,
}

impl<'de> DeserializeSeed<'de> for Reader<'_> {
    type Value = Value;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Reader<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| E::custom(format!("not a finite number ({v})")))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }

    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        loop {
            self.stack.borrow_mut().push(Step::Index(out.len()));
            match seq.next_element_seed(self)? {
                Some(v) => out.push(v),
                None => break,
            }
            self.stack.borrow_mut().pop();
        }
        self.stack.borrow_mut().pop();
        Ok(Value::Array(out))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let duplicate = out.contains_key(&key);
            self.stack.borrow_mut().push(Step::Key(key.clone()));
            if duplicate {
                return Err(de::Error::custom(format!("duplicate key `{key}`")));
            }
            let v = map.next_value_seed(self)?;
            self.stack.borrow_mut().pop();
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}
