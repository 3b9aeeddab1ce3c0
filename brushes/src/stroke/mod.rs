//! Stroke files: recorded pen samples plus brush and paint events, in versioned JSON.
//!
//! ```json
//! {
//!   "format": "furrow-strokes",
//!   "version": 1,
//!   "canvas": {"width": 0.1, "height": 0.05, "friction": 1.0},
//!   "simulation": {"cfl": 1.0, "max_dt": 0.001, "frame_interval": 0.0333},
//!   "materials": [{"name": "paint", "preset": "brush-paint"}],
//!   "paint_material": "paint",
//!   "seed": 7,
//!   "pigments": ["titanium_white", "ultramarine"],
//!   "brushes": [{"id": "b1", "preset": "flat", "overrides": {"bristles": 200}}],
//!   "events": [
//!     {"type": "place_paint", "shape": {"kind": "glob", "center": [0.02, 0.025],
//!      "radius": 0.004}, "pigments": {"ultramarine": 1.0}},
//!     {"type": "wait", "duration": 0.1},
//!     {"type": "stroke", "reported": ["pressure"], "samples": [
//!       {"t": 0.1, "x": 0.015, "y": 0.025, "pressure": 0.2},
//!       {"t": 0.4, "x": 0.06, "y": 0.025, "pressure": 0.6}]}
//!   ]
//! }
//! ```
//!
//! Units are SI (m, s, m³), angles in degrees. `docs/stroke-format.md` is the reference and
//! `assets/stroke.schema.json` the JSON Schema; [`model`] documents every field, [`timeline`]
//! the time rules, [`tilt`] the tilt conventions and [`migrate`] the version policy.
//!
//! Reading is strict and every error names the file, the JSON path and what is wrong
//! ([`StrokeError`]): bad JSON (with line and column), unknown or duplicate keys, missing
//! fields, wrong types, non-finite numbers, values out of range, times going backwards,
//! unknown brush, material or pigment names, unsupported versions.

pub mod error;
mod json;
pub mod migrate;
pub mod model;
mod parse;
pub mod tilt;
pub mod timeline;
mod validate;
mod write;

#[cfg(test)]
mod tests;

use std::path::Path;

pub use error::StrokeError;
pub use model::{
    BrushChange, BrushSpec, Canvas, Channel, Event, LoadBrush, Pigments, PlacePaint, Sample,
    Simulation, Stroke, StrokeFile, Wait,
};
pub use tilt::Tilt;
pub use timeline::{Action, StrokeSpan, TimedEvent, Timeline};

impl StrokeFile {
    /// Parses and validates stroke-file text; `file_name` names it in errors (may be empty).
    /// Older versions are upgraded ([`migrate`]).
    pub fn parse(text: &str, file_name: &str) -> Result<StrokeFile, StrokeError> {
        let read = || -> Result<StrokeFile, StrokeError> {
            let document = json::read(text)?;
            let body = migrate::upgrade(document)?;
            let file = parse::body(body)?;
            file.validate()?;
            Ok(file)
        };
        read().map_err(|e| e.in_file(file_name))
    }

    /// Reads, parses and validates the stroke file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<StrokeFile, StrokeError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| StrokeError::new("", format!("cannot read: {e}")).in_file(&name))?;
        StrokeFile::parse(&text, &name)
    }

    /// The file as JSON (header first, the layout of [`write`]), ending in a newline.
    /// Lossless: `StrokeFile::parse(&f.to_json_pretty(), "") == Ok(f)` for every valid `f`.
    /// It does not validate; a file built in code should pass [`StrokeFile::validate`] first
    /// ([`StrokeFile::save`] does).
    pub fn to_json_pretty(&self) -> String {
        write::to_json(self)
    }

    /// Validates and writes the file to `path`, through a temporary file in the same folder
    /// renamed into place, so `path` never holds a half-written file.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), StrokeError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        self.validate().map_err(|e| e.in_file(&name))?;
        let tmp = path.with_file_name(format!(
            ".{}.tmp",
            path.file_name()
                .map_or("strokes".into(), |n| n.to_string_lossy())
        ));
        std::fs::write(&tmp, self.to_json_pretty())
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                StrokeError::new("", format!("cannot write: {e}")).in_file(&name)
            })
    }

    /// Checks every range, reference and the timeline (what [`StrokeFile::parse`] checks
    /// after reading the types).
    pub fn validate(&self) -> Result<(), StrokeError> {
        validate::static_checks(self)?;
        Timeline::build(self).map(|_| ())
    }

    /// The resolved timeline (event times, brush in the hand, reload targets).
    pub fn timeline(&self) -> Result<Timeline, StrokeError> {
        validate::static_checks(self)?;
        Timeline::build(self)
    }

    /// End of the last event (s, from the file's start at 0): the last sample of the last
    /// stroke or the end of the last wait, whichever is later; 0 for no strokes or waits.
    pub fn duration(&self) -> f64 {
        timeline::duration(&self.events)
    }

    /// Index into `brushes` of the brush with this `id`.
    pub fn brush_index(&self, id: &str) -> Option<usize> {
        self.brushes.iter().position(|b| b.id == id)
    }

    /// Index into `pigments` (the concentration channel) of a pigment name.
    pub fn pigment_index(&self, name: &str) -> Option<usize> {
        self.pigments.iter().position(|p| p == name)
    }

    /// The material called `name`.
    pub fn material(&self, name: &str) -> Option<&furrow_core::scene::spec::MaterialSpec> {
        self.materials.iter().find(|m| m.name == name)
    }

    /// JSON path of `brushes[index]`: `brushes[1]`.
    pub fn brush_path(index: usize) -> String {
        format!("brushes[{index}]")
    }

    /// JSON path of a brush's overrides: `brushes[1].overrides`.
    pub fn overrides_path(index: usize) -> String {
        format!("brushes[{index}].overrides")
    }

    /// JSON path of one override key, written verbatim: `brushes[1].overrides.stiffness`.
    pub fn override_path(index: usize, key: &str) -> String {
        format!("brushes[{index}].overrides.{key}")
    }

    /// Each brush's overrides with their JSON path, for the brush-preset module's checks.
    pub fn brush_overrides(
        &self,
    ) -> impl Iterator<Item = (String, &serde_json::Map<String, serde_json::Value>)> {
        self.brushes
            .iter()
            .enumerate()
            .map(|(i, b)| (StrokeFile::overrides_path(i), &b.overrides))
    }

    /// JSON path of `events[index]`.
    pub fn event_path(index: usize) -> String {
        format!("events[{index}]")
    }

    /// JSON path of a sample: `events[3].samples[17]`.
    pub fn sample_path(event: usize, sample: usize) -> String {
        format!("events[{event}].samples[{sample}]")
    }
}
