//! Paint set on the canvas before (or between) strokes: globs of tets, layers of triangle
//! sheets with a thickness, and flat shapes (letters) from a polygon list or a mask image.
//! Scene files (`[[shapes]] kind = "canvas_paint"`) and stroke files (`place_paint` events)
//! share this one description.
//!
//! The canvas is the plane z = `canvas_z` with +z on the paint side; every coordinate here is
//! in metres on that plane.

use serde::{Deserialize, Serialize};

/// One piece of paint placed on the canvas.
///
/// JSON: `{"kind": "glob", "center": [0.02, 0.03], "radius": 0.004}`,
/// `{"kind": "layer", "min": [0, 0], "max": [0.05, 0.02], "thickness": 5e-4}`,
/// `{"kind": "polygons", "polygons": [[[0,0],[0.01,0],[0.005,0.01]]], "thickness": 5e-4}`,
/// `{"kind": "mask", "path": "letters.png", "min": [0, 0], "max": [0.08, 0.03],
///   "thickness": 5e-4}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum CanvasPaint {
    /// A dome (half ball) of tets standing on the canvas.
    Glob {
        /// Centre on the canvas (m).
        center: [f64; 2],
        /// Radius (m).
        radius: f64,
        /// Height (m); default = radius (a half ball). A smaller height flattens the dome.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        height: Option<f64>,
        /// Lattice cells per diameter; default from the spacing of the paint's length scale.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cells: Option<usize>,
    },
    /// A rectangular layer: a triangle sheet of the given thickness lying on the canvas.
    Layer {
        /// Lower corner (m).
        min: [f64; 2],
        /// Upper corner (m).
        max: [f64; 2],
        /// Layer thickness λ (m).
        thickness: f64,
        /// Triangle spacing (m); default: thickness-independent, set by the caller.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        spacing: Option<f64>,
    },
    /// Flat shapes (letters) bounded by closed polygons (even–odd fill, so inner rings are
    /// holes), laid as a sheet of the given thickness.
    Polygons {
        /// Closed rings of canvas points (m); the last point joins the first.
        polygons: Vec<Vec<[f64; 2]>>,
        /// Layer thickness λ (m).
        thickness: f64,
        /// Triangle spacing (m).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        spacing: Option<f64>,
    },
    /// Flat shapes from a greyscale mask image (dark = paint by default), stretched over the
    /// canvas rectangle `[min, max]`, laid as a sheet of the given thickness.
    Mask {
        /// Image file (PNG), relative to the file that names it.
        path: String,
        /// Lower corner of the image on the canvas (m).
        min: [f64; 2],
        /// Upper corner (m).
        max: [f64; 2],
        /// Layer thickness λ (m).
        thickness: f64,
        /// Luminance (0–1) below which a pixel is paint; default 0.5.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        threshold: Option<f64>,
        /// Paint where the image is light instead of dark.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        invert: bool,
        /// Triangle spacing (m).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        spacing: Option<f64>,
    },
}
