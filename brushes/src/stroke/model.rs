//! The stroke file's data model (serde types of version [`CURRENT_VERSION`]).
//!
//! These types hold exactly what the file says, f64 for f64, with no defaults filled in
//! beyond the documented serde defaults, so that writing and reading back gives an equal
//! value. Their meaning (units, ranges, the timeline) is documented on each field and in
//! `docs/stroke-format.md`; [`StrokeFile::validate`](super::StrokeFile::validate) enforces
//! the ranges.
//!
//! Reading goes through [`StrokeFile::parse`](super::StrokeFile::parse) only:
//! [`StrokeFile`] and [`Event`] implement `Serialize` but deliberately not `Deserialize`,
//! because the parser reads events one by one to keep exact JSON paths in its errors and
//! validates what it reads. The leaf types derive both.
//!
//! [`CURRENT_VERSION`]: super::migrate::CURRENT_VERSION

use std::collections::BTreeMap;

use furrow_core::scene::canvas_paint::CanvasPaint;
use furrow_core::scene::spec::MaterialSpec;
use serde::{Deserialize, Serialize};

use super::tilt::Tilt;

/// Pigment concentrations by pigment name: dimensionless, ≥ 0, at least one > 0. A pigment
/// of [`StrokeFile::pigments`] left out has concentration 0. They enter the Kubelka–Munk mix
/// as weights (K = Σ cᵢKᵢ, S = Σ cᵢSᵢ), so for an opaque layer only their ratios matter.
pub type Pigments = BTreeMap<String, f64>;

/// A whole stroke file (the current version; older versions are upgraded on reading).
///
/// The header keys `format` (`"furrow-strokes"`) and `version` are not fields: they are
/// checked and consumed by [`migrate`](super::migrate) on reading and written by
/// [`StrokeFile::to_json_pretty`](super::StrokeFile::to_json_pretty).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StrokeFile {
    /// The canvas rectangle and its surface.
    pub canvas: Canvas,
    /// Time stepping and solver settings of the replay.
    pub simulation: Simulation,
    /// Paint materials (furrow-core's scene-file material description).
    pub materials: Vec<MaterialSpec>,
    /// Name of the material of paint events that name none (one of `materials`).
    pub paint_material: String,
    /// Seed of every random number the replay draws (default 0).
    pub seed: u64,
    /// Pigment names, each a per-particle concentration channel, in channel order. Unique.
    pub pigments: Vec<String>,
    /// The brushes the events use; the first is in the hand when the file starts.
    pub brushes: Vec<BrushSpec>,
    /// What happens, in order (see [`Event`] for the timeline).
    pub events: Vec<Event>,
}

/// `canvas`: the plane z = 0, paint side +z, covering x ∈ [0, width], y ∈ [0, height].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Canvas {
    /// Extent along x (m), > 0.
    pub width: f64,
    /// Extent along y (m), > 0.
    pub height: f64,
    /// Base (Coulomb) friction coefficient of the canvas surface, ≥ 0 (default 1); the
    /// simulator scales it by the paint's viscosity like any contact friction.
    #[serde(default = "one")]
    pub friction: f64,
}

/// `simulation`: how the replay steps time. All times in seconds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// CFL number of the adaptive step (default 1), > 0. Unused when `dt` is given.
    #[serde(default = "one")]
    pub cfl: f64,
    /// Largest adaptive step (s, default 1e-3), > 0. Unused when `dt` is given.
    #[serde(default = "default_max_dt")]
    pub max_dt: f64,
    /// A fixed step (s) instead of the CFL rule; > 0 when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// Relative residual tolerance of the linear solves (default 1e-6), in (0, 1).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Iteration cap of the linear solves (default 2000), ≥ 1.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Time between output frames (s, default 1/30), > 0.
    #[serde(default = "default_frame_interval")]
    pub frame_interval: f64,
    /// Gravity (m/s², default [0, 0, −9.81]: toward the canvas).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Adaptive remeshing of the paint (default true).
    #[serde(default = "yes")]
    pub remesh: bool,
}

impl Default for Simulation {
    fn default() -> Simulation {
        Simulation {
            cfl: one(),
            max_dt: default_max_dt(),
            dt: None,
            tolerance: default_tolerance(),
            max_iterations: default_max_iterations(),
            frame_interval: default_frame_interval(),
            gravity: default_gravity(),
            remesh: yes(),
        }
    }
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn default_max_dt() -> f64 {
    1e-3
}
fn default_tolerance() -> f64 {
    1e-6
}
fn default_max_iterations() -> usize {
    2000
}
fn default_frame_interval() -> f64 {
    1.0 / 30.0
}
fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

/// `brushes[i]`: a brush preset with per-file changes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrushSpec {
    /// Name events refer to; unique, non-empty.
    pub id: String,
    /// Brush preset name (the brush-preset module resolves and checks it).
    pub preset: String,
    /// Preset parameters to change, as written. Kept as raw JSON: the brush-preset module
    /// checks the keys and values, naming them by
    /// [`StrokeFile::override_path`](super::StrokeFile::override_path).
    #[serde(default, skip_serializing_if = "serde_json::Map::is_empty")]
    pub overrides: serde_json::Map<String, serde_json::Value>,
}

/// One entry of `events`, tagged by `"type"`.
///
/// Timeline (all times in seconds from the start of the file, t = 0): a cursor starts at 0.
/// A `stroke` happens at its samples' absolute times; its first sample must be at or after
/// the cursor, and the cursor moves to its last sample. A `wait` starts at the cursor and
/// moves it by `duration`. Every other event is instantaneous and happens at the cursor.
/// Between strokes the brush is off the canvas.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Event {
    /// Put paint on the canvas.
    PlacePaint(PlacePaint),
    /// Dip the brush in the hand into paint.
    LoadBrush(LoadBrush),
    /// Take another brush in the hand.
    BrushChange(BrushChange),
    /// Dip the brush in the hand again with its last `load_brush`.
    Reload,
    /// Let time pass with the brush off the canvas.
    Wait(Wait),
    /// Paint a stroke from recorded pen samples.
    Stroke(Stroke),
}

impl Event {
    /// The `"type"` tag of this event as written in the file.
    pub fn type_name(&self) -> &'static str {
        match self {
            Event::PlacePaint(_) => "place_paint",
            Event::LoadBrush(_) => "load_brush",
            Event::BrushChange(_) => "brush_change",
            Event::Reload => "reload",
            Event::Wait(_) => "wait",
            Event::Stroke(_) => "stroke",
        }
    }
}

/// Every `"type"` tag, in the order of [`Event`]'s variants.
pub const EVENT_TYPES: [&str; 6] = [
    "place_paint",
    "load_brush",
    "brush_change",
    "reload",
    "wait",
    "stroke",
];

/// `place_paint`: paint laid on the canvas at the cursor time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacePaint {
    /// Where and how much (furrow-core's canvas-paint description, metres on the canvas).
    pub shape: CanvasPaint,
    /// Material name (one of `materials`); default `paint_material`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Pigment concentrations of this paint.
    pub pigments: Pigments,
}

/// `load_brush`: the brush in the hand picks up paint at the cursor time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadBrush {
    /// Pigment concentrations of the paint.
    pub pigments: Pigments,
    /// Volume of paint the brush picks up (m³), > 0 (e.g. 2e-8 m³ = 20 mm³); the fiber
    /// module spreads it over the bristles.
    pub amount: f64,
    /// Material name (one of `materials`); default `paint_material`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
}

/// `brush_change`: another brush is in the hand from the cursor time on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrushChange {
    /// The brush's `id`.
    pub brush: String,
}

/// `wait`: the brush stays off the canvas for `duration`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wait {
    /// Seconds, > 0.
    pub duration: f64,
}

/// `stroke`: the pen on the canvas from its first sample to its last.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stroke {
    /// The brush's `id`; the brush in the hand takes it at the first sample. Default: the
    /// brush already in the hand.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub brush: Option<String>,
    /// Which optional sample fields the input device really measured. Every sample carries
    /// exactly these fields; the driver gives the others defaults. Unique entries.
    #[serde(default)]
    pub reported: Vec<Channel>,
    /// Pen samples, at least one, times never decreasing (a tablet may report two samples
    /// at one time: the later one holds from it).
    pub samples: Vec<Sample>,
}

/// An optional per-sample measurement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// [`Sample::pressure`].
    Pressure,
    /// [`Sample::tilt`].
    Tilt,
    /// [`Sample::twist`].
    Twist,
}

impl Channel {
    /// The name as written in `reported` and as the sample field.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Pressure => "pressure",
            Channel::Tilt => "tilt",
            Channel::Twist => "twist",
        }
    }
}

/// One pen sample, as recorded (f64, no rounding).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    /// Time (s from the start of the file), ≥ 0.
    pub t: f64,
    /// Canvas x of the point the bristle tips touch (m); may lie off the canvas.
    pub x: f64,
    /// Canvas y (m).
    pub y: f64,
    /// Normalised pen pressure in [0, 1]; present iff `reported` lists `pressure`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure: Option<f64>,
    /// Pen tilt; present iff `reported` lists `tilt`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tilt: Option<Tilt>,
    /// Rotation of the pen about its own axis (degrees, counter-clockwise seen from the top
    /// of the handle), any finite value; present iff `reported` lists `twist`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub twist: Option<f64>,
}

impl Sample {
    /// Whether the sample carries the field of `channel`.
    pub fn has(&self, channel: Channel) -> bool {
        match channel {
            Channel::Pressure => self.pressure.is_some(),
            Channel::Tilt => self.tilt.is_some(),
            Channel::Twist => self.twist.is_some(),
        }
    }
}
