//! Brush presets: the schema of `assets/brushes/*.toml`, loading (compiled-in or from a
//! file), validation, and JSON overrides. Units are SI throughout (m, kg/m³, Pa, rad); the
//! format is described in `docs/brushes.md`.

use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use thiserror::Error;

use super::layout::Layout;
use crate::fiber::FiberSpec;

/// The compiled-in presets: (name, TOML text).
pub const BUILTIN: &[(&str, &str)] = &[
    ("round", include_str!("../../../assets/brushes/round.toml")),
    ("flat", include_str!("../../../assets/brushes/flat.toml")),
    (
        "filbert",
        include_str!("../../../assets/brushes/filbert.toml"),
    ),
    ("fan", include_str!("../../../assets/brushes/fan.toml")),
];

/// Segments per fiber accepted by validation (two are clamped; more than 64 buys nothing
/// at brush scale).
pub const SEGMENTS: std::ops::RangeInclusive<usize> = 3..=64;

/// A brush preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrushPreset {
    /// Preset name.
    pub name: String,
    /// One line for humans.
    #[serde(default)]
    pub description: String,
    /// The fibers (all alike except for the layout's length factor).
    pub fibers: FiberParams,
    /// Ferrule shape and root layout.
    pub layout: Layout,
    /// Root jitter as a fraction of the mean root spacing (0 = the regular layout).
    #[serde(default)]
    pub root_jitter: f64,
    /// Largest random tilt of a fiber's direction from the layout's (rad).
    #[serde(default)]
    pub direction_jitter: f64,
    /// Seed of the root and direction jitter.
    #[serde(default)]
    pub seed: u64,
    /// Deepest the ferrule face may be pressed toward the canvas below the touching height,
    /// i.e. how much of the fiber length full pen pressure bends away (m).
    pub max_press_depth: f64,
    /// How the brush holds, lays down and picks up paint (docs/brushes.md, "Paint on the
    /// brush"); defaults: [`PaintHold::default`].
    #[serde(default)]
    pub paint: PaintHold,
}

/// How a brush holds and gives paint: each fiber carries a reservoir of paint, the brush's
/// `capacity` shared equally; a fiber touching the canvas or paint lays down a share of what
/// it holds per length of stroke (and per time pressed), and a fiber in wet paint fills a
/// share of its free capacity per length of stroke (docs/brushes.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PaintHold {
    /// Paint the whole brush holds when full (m³): pickup stops there (a load may exceed it).
    pub capacity: f64,
    /// Stroke length along which a touching fiber lays down 1 − 1/e (63 %) of its paint (m).
    pub deposit_length: f64,
    /// Time a touching fiber held still takes to lay down 63 % of its paint (s).
    pub deposit_time: f64,
    /// Stroke length along which a fiber in wet paint fills 63 % of its free capacity (m).
    pub pickup_length: f64,
}

impl Default for PaintHold {
    /// 20 mm³, 5 cm, 2 s, 2 cm: a round brush of medium size with oil paint.
    fn default() -> Self {
        PaintHold {
            capacity: 2e-8,
            deposit_length: 0.05,
            deposit_time: 2.0,
            pickup_length: 0.02,
        }
    }
}

/// The fiber parameters of a preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FiberParams {
    /// Number of fibers: a simulation choice (each is coupled to the fluid), smaller than
    /// the hundreds to thousands of a real brush.
    pub count: usize,
    /// Free length from the ferrule face to the tip (m).
    pub length: f64,
    /// Radius at the ferrule (m).
    pub root_radius: f64,
    /// Radius at the tip (m).
    pub tip_radius: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Young's modulus (Pa).
    pub young_modulus: f64,
    /// Damping ratio of the fundamental bending mode (Kelvin–Voigt).
    pub damping_ratio: f64,
    /// Damping ratio of the axial edge dashpots (1 = critical).
    pub edge_damping_ratio: f64,
    /// Coulomb friction coefficient against the canvas.
    pub friction: f64,
    /// Segments per fiber.
    pub segments: usize,
}

/// A preset could not be found, read or accepted. Every message names where.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PresetError {
    /// No compiled-in preset of that name.
    #[error("unknown brush preset '{name}'; known presets: {known}")]
    UnknownName {
        /// The name asked for.
        name: String,
        /// The known names, comma separated.
        known: String,
    },
    /// The file could not be read.
    #[error("{path}: cannot read: {message}")]
    Io {
        /// File path.
        path: String,
        /// OS message.
        message: String,
    },
    /// The TOML did not parse into the schema (the message has the line and key).
    #[error("{source_name}: {message}")]
    Parse {
        /// File path or preset name.
        source_name: String,
        /// Parser message.
        message: String,
    },
    /// An override names a key the schema does not have.
    #[error("{path}: unknown key; known keys: {known}")]
    UnknownKey {
        /// Dotted path of the key.
        path: String,
        /// Known keys at that level.
        known: String,
    },
    /// A value has the wrong type or is out of range.
    #[error("{path}: {message}")]
    BadValue {
        /// Dotted path of the value.
        path: String,
        /// What is wrong.
        message: String,
    },
}

impl BrushPreset {
    /// The names of the compiled-in presets.
    pub fn names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    /// A compiled-in preset by name.
    pub fn named(name: &str) -> Result<BrushPreset, PresetError> {
        let (_, text) =
            BUILTIN
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| PresetError::UnknownName {
                    name: name.to_string(),
                    known: Self::names().join(", "),
                })?;
        Self::from_toml(text, name)
    }

    /// Parses and validates preset TOML; `source_name` names it in errors.
    pub fn from_toml(text: &str, source_name: &str) -> Result<BrushPreset, PresetError> {
        let preset: BrushPreset = toml::from_str(text).map_err(|e| PresetError::Parse {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        preset.validate(source_name)?;
        Ok(preset)
    }

    /// Loads and validates a preset file.
    pub fn load(path: &Path) -> Result<BrushPreset, PresetError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| PresetError::Io {
            path: name.clone(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text, &name)
    }

    /// This preset with a JSON object of overrides merged in, e.g.
    /// `{"fibers": {"count": 60}, "max_press_depth": 0.004}`. Objects merge key by key; a
    /// `layout` override whose `shape` differs replaces the layout whole. `path` is where
    /// the object sits in the caller's file; an unknown key or a bad value is reported as
    /// `path.key` (dotted). The result is validated.
    pub fn with_overrides(
        &self,
        overrides: &Map<String, Value>,
        path: &str,
    ) -> Result<BrushPreset, PresetError> {
        let mut value = serde_json::to_value(self).map_err(|e| PresetError::BadValue {
            path: path.to_string(),
            message: e.to_string(),
        })?;
        let Value::Object(base) = &mut value else {
            unreachable!("a preset serialises to an object")
        };
        merge(base, overrides, path)?;
        let preset: BrushPreset =
            serde_json::from_value(value).map_err(|e| PresetError::BadValue {
                path: path.to_string(),
                message: e.to_string(),
            })?;
        preset.validate(path)?;
        Ok(preset)
    }

    /// Checks every value; errors name `source.key`.
    pub fn validate(&self, source: &str) -> Result<(), PresetError> {
        let bad = |key: &str, message: String| PresetError::BadValue {
            path: format!("{source}.{key}"),
            message,
        };
        let f = &self.fibers;
        if f.count == 0 {
            return Err(bad("fibers.count", "must be at least 1".into()));
        }
        if !SEGMENTS.contains(&f.segments) {
            return Err(bad(
                "fibers.segments",
                format!(
                    "{} is outside {}..={}",
                    f.segments,
                    SEGMENTS.start(),
                    SEGMENTS.end()
                ),
            ));
        }
        for (key, v) in [
            ("fibers.length", f.length),
            ("fibers.root_radius", f.root_radius),
            ("fibers.tip_radius", f.tip_radius),
            ("fibers.density", f.density),
            ("fibers.young_modulus", f.young_modulus),
            ("max_press_depth", self.max_press_depth),
            ("paint.capacity", self.paint.capacity),
            ("paint.deposit_length", self.paint.deposit_length),
            ("paint.deposit_time", self.paint.deposit_time),
            ("paint.pickup_length", self.paint.pickup_length),
        ] {
            positive(v).map_err(|m| bad(key, m))?;
        }
        for (key, v) in [
            ("fibers.damping_ratio", f.damping_ratio),
            ("fibers.edge_damping_ratio", f.edge_damping_ratio),
            ("fibers.friction", f.friction),
            ("root_jitter", self.root_jitter),
            ("direction_jitter", self.direction_jitter),
        ] {
            non_negative(v).map_err(|m| bad(key, m))?;
        }
        if f.root_radius.max(f.tip_radius) * 4.0 > f.length / f.segments as f64 {
            return Err(bad(
                "fibers.segments",
                format!(
                    "segments of {:.3e} m are shorter than 4 fiber radii: use fewer",
                    f.length / f.segments as f64
                ),
            ));
        }
        if self.direction_jitter > 0.5 {
            return Err(bad(
                "direction_jitter",
                format!("{} rad is more than 0.5 rad", self.direction_jitter),
            ));
        }
        if self.max_press_depth >= f.length {
            return Err(bad(
                "max_press_depth",
                format!("must be less than the fiber length {} m", f.length),
            ));
        }
        self.validate_layout(source)
    }

    fn validate_layout(&self, source: &str) -> Result<(), PresetError> {
        let bad = |key: &str, message: String| PresetError::BadValue {
            path: format!("{source}.layout.{key}"),
            message,
        };
        let dims: Vec<(&str, f64)> = match self.layout {
            Layout::Round { radius } => vec![("radius", radius)],
            Layout::Flat { width, thickness } => vec![("width", width), ("thickness", thickness)],
            Layout::Filbert {
                width,
                thickness,
                tip_rounding,
            } => {
                if !(0.0..1.0).contains(&tip_rounding) {
                    return Err(bad(
                        "tip_rounding",
                        format!("{tip_rounding} is outside [0, 1)"),
                    ));
                }
                vec![("width", width), ("thickness", thickness)]
            }
            Layout::Fan {
                width,
                thickness,
                splay,
            } => {
                if !(0.0..std::f64::consts::PI).contains(&splay) {
                    return Err(bad("splay", format!("{splay} rad is outside [0, π)")));
                }
                vec![("width", width), ("thickness", thickness)]
            }
        };
        for (key, v) in dims {
            positive(v).map_err(|m| bad(key, m))?;
        }
        Ok(())
    }

    /// The fiber spec of a fiber with the given length factor (from its root).
    pub fn fiber_spec(&self, length_factor: f64) -> FiberSpec {
        let f = &self.fibers;
        FiberSpec {
            length: f.length * length_factor,
            root_radius: f.root_radius,
            tip_radius: f.tip_radius,
            density: f.density,
            young_modulus: f.young_modulus,
            damping_ratio: f.damping_ratio,
            edge_damping_ratio: f.edge_damping_ratio,
            friction: f.friction,
            segments: f.segments,
        }
    }
}

fn positive(v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{v} must be positive and finite"))
    }
}

fn non_negative(v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("{v} must be non-negative and finite"))
    }
}

/// Merges `over` into `base`, checking keys and value kinds against the base.
fn merge(
    base: &mut Map<String, Value>,
    over: &Map<String, Value>,
    path: &str,
) -> Result<(), PresetError> {
    for (key, value) in over {
        let here = format!("{path}.{key}");
        if !base.contains_key(key) {
            return Err(PresetError::UnknownKey {
                path: here,
                known: base.keys().cloned().collect::<Vec<_>>().join(", "),
            });
        }
        let slot = base.get_mut(key).expect("checked above");
        match (&mut *slot, value) {
            (Value::Object(b), Value::Object(o)) => {
                let reshaped =
                    matches!((b.get("shape"), o.get("shape")), (Some(s), Some(t)) if s != t);
                if reshaped {
                    serde_json::from_value::<Layout>(value.clone()).map_err(|e| {
                        PresetError::BadValue {
                            path: here.clone(),
                            message: e.to_string(),
                        }
                    })?;
                    *slot = value.clone();
                } else {
                    merge(b, o, &here)?;
                }
            }
            (b, o) => {
                let expected = kind(b);
                let fits = match expected {
                    "a non-negative integer" => o.is_u64(),
                    "a number" => o.is_number(),
                    _ => expected == kind(o),
                };
                if !fits {
                    return Err(PresetError::BadValue {
                        path: here,
                        message: format!("expected {expected}, got {o}"),
                    });
                }
                *slot = value.clone();
            }
        }
    }
    Ok(())
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(n) if n.is_u64() => "a non-negative integer",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn obj(v: Value) -> Map<String, Value> {
        match v {
            Value::Object(m) => m,
            _ => panic!("not an object"),
        }
    }

    #[test]
    fn every_builtin_loads_and_is_valid() {
        for name in BrushPreset::names() {
            let p = BrushPreset::named(name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(p.name, name);
            p.validate(name).expect("valid");
            // Physically plausible bristles (SI).
            let f = &p.fibers;
            assert!((2e9..=6e9).contains(&f.young_modulus), "{name}");
            assert!((2.5e-5..=1.5e-4).contains(&f.root_radius), "{name}");
            assert!((0.01..=0.03).contains(&f.length), "{name}");
            assert!((40..=150).contains(&f.count), "{name}");
        }
    }

    #[test]
    fn unknown_name_lists_the_known_ones() {
        let e = BrushPreset::named("rigger").unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown brush preset 'rigger'; known presets: round, flat, filbert, fan"
        );
    }

    #[test]
    fn overrides_merge_and_errors_name_the_key() {
        let base = BrushPreset::named("round").unwrap();
        let p = base
            .with_overrides(
                &obj(json!({"fibers": {"count": 12, "friction": 0.1}, "max_press_depth": 0.002})),
                "stroke.brush",
            )
            .unwrap();
        assert_eq!(p.fibers.count, 12);
        assert_eq!(p.fibers.friction, 0.1);
        assert_eq!(p.max_press_depth, 0.002);
        assert_eq!(p.fibers.length, base.fibers.length);

        let e = base
            .with_overrides(&obj(json!({"fibers": {"stiffness": 1.0}})), "s.brush")
            .unwrap_err();
        assert!(
            matches!(&e, PresetError::UnknownKey { path, .. } if path == "s.brush.fibers.stiffness"),
            "{e}"
        );
        assert!(e.to_string().contains("young_modulus"), "{e}");

        let e = base
            .with_overrides(&obj(json!({"fibers": {"count": -3}})), "s")
            .unwrap_err();
        assert!(
            matches!(&e, PresetError::BadValue { path, .. } if path == "s.fibers.count"),
            "{e}"
        );
        let e = base
            .with_overrides(&obj(json!({"fibers": {"length": "long"}})), "s")
            .unwrap_err();
        assert!(
            matches!(&e, PresetError::BadValue { path, .. } if path == "s.fibers.length"),
            "{e}"
        );
        let e = base
            .with_overrides(&obj(json!({"fibers": {"length": -0.01}})), "s")
            .unwrap_err();
        assert!(
            matches!(&e, PresetError::BadValue { path, .. } if path == "s.fibers.length"),
            "{e}"
        );
        let e = base
            .with_overrides(&obj(json!({"layout": {"radius": 0.0}})), "s")
            .unwrap_err();
        assert!(
            matches!(&e, PresetError::BadValue { path, .. } if path == "s.layout.radius"),
            "{e}"
        );
    }

    #[test]
    fn layout_override_can_change_the_shape() {
        let base = BrushPreset::named("round").unwrap();
        let p = base
            .with_overrides(
                &obj(json!({"layout": {"shape": "flat", "width": 0.01, "thickness": 0.002}})),
                "s",
            )
            .unwrap();
        assert_eq!(
            p.layout,
            Layout::Flat {
                width: 0.01,
                thickness: 0.002
            }
        );
        let e = base
            .with_overrides(
                &obj(json!({"layout": {"shape": "flat", "width": 0.01}})),
                "s",
            )
            .unwrap_err();
        assert!(
            matches!(&e, PresetError::BadValue { path, message } if path == "s.layout" && message.contains("thickness")),
            "{e}"
        );
    }

    #[test]
    fn bad_toml_names_the_file_and_key() {
        let text = BrushPreset::named("round").map(|_| BUILTIN[0].1).unwrap();
        let e =
            BrushPreset::from_toml(&text.replace("friction", "fricton"), "my.toml").unwrap_err();
        let m = e.to_string();
        assert!(m.starts_with("my.toml: ") && m.contains("fricton"), "{m}");
        let e = BrushPreset::load(Path::new("/nonexistent/brush.toml")).unwrap_err();
        assert!(matches!(e, PresetError::Io { .. }));
    }
}
