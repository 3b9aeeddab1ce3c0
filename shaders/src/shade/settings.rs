//! Shading settings of `docs/rendering.md` §6 (everything but the illuminant and the ground,
//! which reach the renderer folded into [`super::SpectralInputs`]).

use serde::{Deserialize, Serialize};

/// The knobs of the shading model, with the defaults of `docs/rendering.md` §6.
///
/// Missing fields take their defaults when deserialised; unknown fields are an error.
///
/// ```
/// use furrow_shaders::shade::ShadeSettings;
///
/// let s: ShadeSettings = toml::from_str("wetness = 0.0\nweave_amplitude = 3e-5").unwrap();
/// assert_eq!(s.ambient, 0.3);
/// assert!(s.validate().is_ok());
/// let bad = ShadeSettings { k2: 1.0, ..ShadeSettings::default() };
/// assert!(bad.validate().unwrap_err().contains("k2"));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShadeSettings {
    /// Direction toward the light (any length, normalised by the renderers); z > 0.
    pub light: [f64; 3],
    /// Ambient fraction a of the diffuse factor, in [0, 1] (§4).
    pub ambient: f64,
    /// Wetness w in [0, 1]: 1 sends the surface reflection k1 into the specular lobe, 0 is
    /// matte (§3, §4).
    pub wetness: f64,
    /// Saunderson external surface reflectance k1, in [0, 1) (§3).
    pub k1: f64,
    /// Saunderson internal diffuse reflectance k2, in [0, 1) (§3).
    pub k2: f64,
    /// Coverage height h_c (m) over which the surface terms fade in, > 0 (§3).
    pub coverage_height: f64,
    /// Specular strength k_s ≥ 0 (§4).
    pub specular_strength: f64,
    /// Blinn–Phong exponent p ≥ 0 (§4).
    pub specular_exponent: f64,
    /// Canvas weave period P (m), > 0 (§5).
    pub weave_period: f64,
    /// Canvas weave amplitude A (m), ≥ 0; 0 turns the weave off (§5).
    pub weave_amplitude: f64,
}

impl Default for ShadeSettings {
    fn default() -> Self {
        Self {
            light: [-0.35, 0.45, 0.82],
            ambient: 0.3,
            wetness: 1.0,
            k1: 0.04,
            k2: 0.6,
            coverage_height: 5e-6,
            specular_strength: 0.5,
            specular_exponent: 60.0,
            weave_period: 8e-4,
            weave_amplitude: 0.0,
        }
    }
}

impl ShadeSettings {
    /// The unit direction toward the light, `normalize(light)`.
    pub fn light_direction(&self) -> [f64; 3] {
        let [x, y, z] = self.light;
        let n = (x * x + y * y + z * z).sqrt();
        [x / n, y / n, z / n]
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        let [lx, ly, lz] = self.light;
        if !(lx.is_finite() && ly.is_finite() && lz.is_finite()) {
            return Err(format!("light must be finite, got {:?}", self.light));
        }
        if !(lz > 0.0) {
            return Err(format!(
                "light must point up from the canvas (z > 0, non-zero), got {:?}",
                self.light
            ));
        }
        let unit = |name: &str, v: f64| {
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(format!("{name} must be in [0, 1], got {v}"))
            }
        };
        let below_one = |name: &str, v: f64| {
            if (0.0..1.0).contains(&v) {
                Ok(())
            } else {
                Err(format!("{name} must be in [0, 1), got {v}"))
            }
        };
        let positive = |name: &str, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(format!("{name} must be positive and finite, got {v}"))
            }
        };
        let non_negative = |name: &str, v: f64| {
            if v >= 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(format!("{name} must be non-negative and finite, got {v}"))
            }
        };
        unit("ambient", self.ambient)?;
        unit("wetness", self.wetness)?;
        below_one("k1", self.k1)?;
        below_one("k2", self.k2)?;
        positive("coverage_height", self.coverage_height)?;
        non_negative("specular_strength", self.specular_strength)?;
        non_negative("specular_exponent", self.specular_exponent)?;
        positive("weave_period", self.weave_period)?;
        non_negative("weave_amplitude", self.weave_amplitude)?;
        Ok(())
    }
}
