//! [`Source::validate`]: every check names the field it concerns.

use super::outlet::layer_size;
use super::{MAX_LAYER_PARTICLES, OutletShape, Source, SourceError};

/// How far the direction's length may be from 1.
const UNIT_TOLERANCE: f64 = 1e-9;

impl Source {
    /// Checks the configuration: positive finite density, speed and spacing; finite
    /// temperature and position; a unit direction; finite `start` and `stop ≥ start` (`stop`
    /// may be +∞); keys non-empty, with finite, strictly increasing times; positive finite
    /// shape sizes; a Disk radius and a Slot width of at least spacing/2 (so the cross-section
    /// has a ring, or two points); at most [`MAX_LAYER_PARTICLES`] per layer.
    pub fn validate(&self) -> Result<(), SourceError> {
        let err = |field: &str, message: String| SourceError {
            name: self.name.clone(),
            field: field.to_string(),
            message,
        };
        let positive = |field: &str, value: f64, unit: &str| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(err(
                    field,
                    format!("must be positive and finite (got {value} {unit})"),
                ))
            }
        };
        positive("density", self.density, "kg/m³")?;
        positive("speed", self.speed, "m/s")?;
        positive("spacing", self.spacing, "m")?;
        if !self.temperature.is_finite() {
            return Err(err(
                "temperature",
                format!("must be finite (got {})", self.temperature),
            ));
        }
        if !self.position.is_finite() {
            return Err(err(
                "position",
                format!("must be finite (got {:?})", self.position),
            ));
        }
        let d = self.direction;
        if !d.is_finite() {
            return Err(err("direction", format!("must be finite (got {d:?})")));
        }
        let len = d.length();
        if !(len > 0.0) {
            return Err(err("direction", "must be non-zero (got 0)".to_string()));
        }
        if (len - 1.0).abs() > UNIT_TOLERANCE {
            return Err(err(
                "direction",
                format!("must be a unit vector (got {d:?}, length {len})"),
            ));
        }
        if !self.start.is_finite() {
            return Err(err(
                "start",
                format!("must be finite (got {} s)", self.start),
            ));
        }
        if !(self.stop >= self.start) {
            return Err(err(
                "stop",
                format!(
                    "must be at least start = {} s (got {} s)",
                    self.start, self.stop
                ),
            ));
        }
        if self.keys.is_empty() {
            return Err(err(
                "keys",
                "must hold at least one outlet shape".to_string(),
            ));
        }
        for (i, key) in self.keys.iter().enumerate() {
            if !key.time.is_finite() {
                return Err(err(
                    &format!("keys[{i}].time"),
                    format!("must be finite (got {} s)", key.time),
                ));
            }
            if i > 0 && !(key.time > self.keys[i - 1].time) {
                return Err(err(
                    &format!("keys[{i}].time"),
                    format!(
                        "keys must be strictly increasing in time (got {} s after {} s)",
                        key.time,
                        self.keys[i - 1].time
                    ),
                ));
            }
            self.validate_shape(i, &key.shape)?;
        }
        Ok(())
    }

    /// The checks of one key's shape.
    fn validate_shape(&self, i: usize, shape: &OutletShape) -> Result<(), SourceError> {
        let err = |what: &str, message: String| SourceError {
            name: self.name.clone(),
            field: format!("keys[{i}].shape.{what}"),
            message,
        };
        let positive = |what: &str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(err(
                    what,
                    format!("must be positive and finite (got {value} m)"),
                ))
            }
        };
        let wide = |what: &str, value: f64, needs: &str| {
            if value >= 0.5 * self.spacing {
                Ok(())
            } else {
                Err(err(
                    what,
                    format!(
                        "{value} m is below spacing/2 = {} m: the {needs}",
                        0.5 * self.spacing
                    ),
                ))
            }
        };
        let (what, size) = match *shape {
            OutletShape::Disk { radius } => {
                positive("radius", radius)?;
                wide("radius", radius, "disk would have no ring of particles")?;
                ("radius", radius)
            }
            OutletShape::Slot { width, thickness } => {
                positive("width", width)?;
                positive("thickness", thickness)?;
                wide("width", width, "slot would have fewer than two points")?;
                ("width", width)
            }
            OutletShape::Round { diameter } => {
                positive("diameter", diameter)?;
                ("diameter", diameter)
            }
        };
        let n = layer_size(shape, self.spacing);
        if !(n <= MAX_LAYER_PARTICLES) {
            return Err(err(
                what,
                format!(
                    "{size} m at spacing {} m gives {n:.3e} particles per layer, more than \
                     {MAX_LAYER_PARTICLES:.0e}",
                    self.spacing
                ),
            ));
        }
        Ok(())
    }
}
