//! Tests of stroke files: every error the reader reports, round trips of the examples and
//! of seeded random files, the migration chain and the schema's agreement with the types.

mod errors;
mod examples;
mod migrate;
mod mutations;
mod random;
mod roundtrip;
mod schema;

use serde_json::{Value, json};

/// A small valid file exercising every event type.
pub(super) fn base() -> Value {
    json!({
        "format": "furrow-strokes",
        "version": 1,
        "canvas": {"width": 0.1, "height": 0.05},
        "materials": [{"name": "paint", "preset": "brush-paint"}],
        "paint_material": "paint",
        "seed": 3,
        "pigments": ["white", "blue"],
        "brushes": [
            {"id": "b1", "preset": "flat"},
            {"id": "b2", "preset": "round", "overrides": {"stiffness": 2.0}}
        ],
        "events": [
            {"type": "place_paint",
             "shape": {"kind": "glob", "center": [0.02, 0.02], "radius": 0.004},
             "pigments": {"blue": 1.0}},
            {"type": "load_brush", "pigments": {"white": 0.5, "blue": 0.5}, "amount": 2e-8},
            {"type": "stroke", "reported": ["pressure", "tilt"], "samples": [
                {"t": 0.1, "x": 0.01, "y": 0.02, "pressure": 0.2, "tilt": {"x": 10.0, "y": 0.0}},
                {"t": 0.2, "x": 0.02, "y": 0.02, "pressure": 0.5, "tilt": {"x": 10.0, "y": 5.0}},
                {"t": 0.3, "x": 0.03, "y": 0.02, "pressure": 0.4,
                 "tilt": {"altitude": 70.0, "azimuth": 180.0}}
            ]},
            {"type": "wait", "duration": 0.5},
            {"type": "brush_change", "brush": "b2"},
            {"type": "load_brush", "pigments": {"white": 1.0}, "amount": 1e-8},
            {"type": "stroke", "samples": [
                {"t": 0.9, "x": 0.05, "y": 0.03},
                {"t": 1.0, "x": 0.06, "y": 0.03}
            ]},
            {"type": "reload"},
            {"type": "stroke", "brush": "b1", "reported": ["twist"], "samples": [
                {"t": 1.5, "x": 0.01, "y": 0.01, "twist": 350.0}
            ]}
        ]
    })
}
