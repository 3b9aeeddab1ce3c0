//! [`StrokeError`]: what is wrong with a stroke file, and where.

use std::fmt;

/// A stroke-file problem: the file it came from (when known), the JSON path of the offending
/// value and a message saying what is wrong with it.
///
/// Paths use the dotted/indexed form `events[3].samples[17].t`; the empty path means the
/// document as a whole (e.g. unreadable file, trailing garbage). Display joins the three
/// parts with `": "`, leaving out the empty ones:
/// `strokes.json: events[3].samples[17].t: time goes backwards (0.52 s after 0.61 s at
/// samples[16])`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StrokeError {
    /// The file name as given to [`StrokeFile::parse`](super::StrokeFile::parse) or the path
    /// given to [`StrokeFile::load`](super::StrokeFile::load); `None` when unknown.
    pub file: Option<String>,
    /// JSON path of the offending value (`brushes[1].overrides`, `events[3].samples[17].t`).
    pub path: String,
    /// What is wrong, in words, with the values involved.
    pub message: String,
}

impl StrokeError {
    /// An error at `path` with no file attached yet (see [`StrokeError::in_file`]).
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> StrokeError {
        StrokeError {
            file: None,
            path: path.into(),
            message: message.into(),
        }
    }

    /// The same error, naming `file` (keeps a file name already set).
    pub fn in_file(mut self, file: &str) -> StrokeError {
        if self.file.is_none() && !file.is_empty() {
            self.file = Some(file.to_string());
        }
        self
    }

    /// The same error with `prefix` put in front of its path (`events[2]` + `samples[0].t`
    /// → `events[2].samples[0].t`).
    pub fn under(mut self, prefix: &str) -> StrokeError {
        self.path = join(prefix, &self.path);
        self
    }
}

/// Joins two JSON paths: `join("events[2]", "samples[0].t") == "events[2].samples[0].t"`,
/// `join("events", "[2]") == "events[2]"`; either side may be empty.
pub fn join(prefix: &str, rest: &str) -> String {
    match (prefix.is_empty(), rest.is_empty()) {
        (true, _) => rest.to_string(),
        (_, true) => prefix.to_string(),
        _ if rest.starts_with('[') => format!("{prefix}{rest}"),
        _ => format!("{prefix}.{rest}"),
    }
}

impl fmt::Display for StrokeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}: ")?;
        }
        if !self.path.is_empty() {
            write!(f, "{}: ", self.path)?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for StrokeError {}

/// A number for messages: plain decimals for ordinary magnitudes (`0.52`, `-2`), exponent
/// form for very small or large ones (`2e-8`) — exact either way (shortest round-trip).
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
