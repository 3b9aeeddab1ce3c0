//! Material records ([`Material`]) and the default viscosity clamp
//! ([`DEFAULT_VISCOSITY_CLAMP`]).

use super::validate::sig2;
use super::{Behaviour, RheologyError, ViscosityLaw};
use serde::{Deserialize, Serialize};

// ---------------------------------------------------------------------------------------------
// Material
// ---------------------------------------------------------------------------------------------

fn default_friction() -> f64 {
    0.5
}

/// Default viscosity clamp `[1e-5, 1e9]` Pa·s (docs/method.md §3).
pub const DEFAULT_VISCOSITY_CLAMP: (f64, f64) = (1.0e-5, 1.0e9);

fn default_clamp() -> (f64, f64) {
    DEFAULT_VISCOSITY_CLAMP
}

/// A fluid material: density, viscosity law and the auxiliary constants of paper §3 and §7.
///
/// TOML example:
///
/// ```toml
/// name = "brush-paint"
/// density = 1000.0
/// behaviour = "thinning"          # optional declared label, checked by validate()
/// friction = 0.5                  # optional, default 0.5
/// viscosity_clamp = [1e-5, 1e9]   # optional
/// [law]
/// model = "carreau-yasuda"
/// mu0 = 40.0
/// mu_inf = 2.0
/// lambda = 1.0
/// alpha = 1.0
/// n = 0.4
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name used in messages and scene files.
    pub name: String,
    /// Density ρ, kg/m³ (> 0).
    pub density: f64,
    /// Viscosity law μ(γ̇) (dynamic viscosity, Pa·s).
    #[serde(alias = "rheology")]
    pub law: ViscosityLaw,
    /// `c` in the temperature factor `e^{−cT}` (paper §3, after Reynolds 1886), 1/K. Default 0.
    #[serde(default)]
    pub temperature_coefficient: f64,
    /// Thermal conductivity κ, W/(m·K), in the paper's heat equation `ρ DT/Dt = ∇·(κ∇T)` (§3;
    /// note the paper has no heat capacity, so the diffusivity is κ/ρ). Default 0.
    #[serde(default)]
    pub conductivity: f64,
    /// Base friction coefficient μ_f0 against kinematic solids before the viscosity scaling of
    /// paper §7 (see `crate::contact::friction_coefficient`). Default 0.5.
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// `(min, max)` clamp applied to the final viscosity, Pa·s (docs/method.md §3). `max` may be
    /// `+inf`. Default [`DEFAULT_VISCOSITY_CLAMP`].
    #[serde(default = "default_clamp")]
    pub viscosity_clamp: (f64, f64),
    /// Declared behaviour (serde name `behaviour`); when present, [`Material::validate`] warns if
    /// it disagrees with the computed [`Material::behaviour`].
    #[serde(default, rename = "behaviour", skip_serializing_if = "Option::is_none")]
    pub expect: Option<Behaviour>,
}

impl Material {
    /// A material with the given name, density and law and default auxiliary constants
    /// (no temperature dependence, no conduction, friction 0.5, default clamp, no label).
    pub fn new(name: impl Into<String>, density: f64, law: ViscosityLaw) -> Self {
        Material {
            name: name.into(),
            density,
            law,
            temperature_coefficient: 0.0,
            conductivity: 0.0,
            friction: default_friction(),
            viscosity_clamp: DEFAULT_VISCOSITY_CLAMP,
            expect: None,
        }
    }

    /// Sets the declared behaviour label.
    pub fn with_behaviour(mut self, behaviour: Behaviour) -> Self {
        self.expect = Some(behaviour);
        self
    }

    /// Dynamic viscosity (Pa·s) at a shear rate (paper convention, 1/s) and temperature `T`:
    /// `clamp(μ_law(γ̇) · e^{−cT}, min, max)` (paper §3; clamp per docs/method.md §3).
    ///
    /// With `temperature_coefficient == 0` the temperature is ignored entirely (so a NaN or
    /// infinite temperature field does not matter). A NaN shear rate (or temperature, when
    /// c ≠ 0) gives NaN rather than being clamped away, so upstream bugs stay visible.
    pub fn viscosity(&self, shear_rate: f64, temperature: f64) -> f64 {
        let mut mu = self.law.viscosity(shear_rate);
        if self.temperature_coefficient != 0.0 {
            mu *= (-self.temperature_coefficient * temperature).exp();
        }
        if mu.is_nan() {
            return mu;
        }
        let (lo, hi) = self.viscosity_clamp;
        mu.max(lo).min(hi)
    }

    /// Behaviour computed from the law's curve (temperature and clamp ignored).
    pub fn behaviour(&self) -> Behaviour {
        self.law.behaviour()
    }

    /// Validates the material. Returns warnings, or an error naming the material, the parameter
    /// and the offending value.
    ///
    /// Rejects: non-finite or negative parameters, density ≤ 0, a bad clamp, and any law with
    /// μ ≤ 0 somewhere on γ̇ ∈ [0, ∞) (see [`ViscosityLaw::validate`]). Warns: declared
    /// behaviour that disagrees with the computed one, a clamp that cuts into the law's range,
    /// and the suspicious parameter patterns listed in [`ViscosityLaw::validate`].
    pub fn validate(&self) -> Result<Vec<String>, RheologyError> {
        let name = self.name.as_str();
        let bad =
            |parameter: &'static str, value: f64, reason: &str| RheologyError::InvalidParameter {
                material: name.to_string(),
                parameter,
                value,
                reason: reason.to_string(),
            };
        let mut warnings = Vec::new();
        if name.trim().is_empty() {
            warnings.push("a material has an empty name".to_string());
        }
        if !self.density.is_finite() || self.density <= 0.0 {
            return Err(bad(
                "density",
                self.density,
                "density must be a finite number > 0 kg/m³",
            ));
        }
        if self.density < 1.0 || self.density > 1.0e5 {
            warnings.push(format!(
                "material '{name}': density {} kg/m³ is far from liquid values (~1000); SI units are expected",
                self.density
            ));
        }
        for (parameter, value, what) in [
            (
                "temperature_coefficient",
                self.temperature_coefficient,
                "c in e^(-cT) must be finite and >= 0 (viscosity falls with temperature)",
            ),
            (
                "conductivity",
                self.conductivity,
                "thermal conductivity must be finite and >= 0 W/(m·K)",
            ),
            (
                "friction",
                self.friction,
                "the base friction coefficient must be finite and >= 0",
            ),
        ] {
            if !value.is_finite() || value < 0.0 {
                return Err(bad(parameter, value, what));
            }
        }
        let (lo, hi) = self.viscosity_clamp;
        if !lo.is_finite() || lo <= 0.0 {
            return Err(bad(
                "viscosity_clamp.min",
                lo,
                "the lower viscosity clamp must be finite and > 0 Pa·s",
            ));
        }
        if hi.is_nan() || hi < lo {
            return Err(bad(
                "viscosity_clamp.max",
                hi,
                "the upper viscosity clamp must be >= the lower one (it may be +inf)",
            ));
        }

        warnings.extend(self.law.validate(name)?);

        let mu_lo = self.law.low_shear_viscosity();
        let mu_hi = self.law.high_shear_limit();
        let (range_lo, range_hi) = (mu_lo.min(mu_hi), mu_lo.max(mu_hi));
        if range_lo < lo || range_hi > hi {
            warnings.push(format!(
                "material '{name}': viscosity_clamp [{lo}, {hi}] Pa·s cuts the law's range [{}, {}] Pa·s",
                sig2(range_lo),
                sig2(range_hi)
            ));
        }

        let computed = self.behaviour();
        if let Some(declared) = self.expect
            && !Behaviour::is_compatible_declaration(declared, computed)
        {
            warnings.push(format!(
                    "material '{name}': declared behaviour '{declared}' but the {} curve is {computed} \
                     (mu goes from {} Pa·s at zero shear to {} Pa·s at high shear); check for swapped \
                     mu0/mu_inf or a misprinted n (the paper's §10 values have both problems, see the \
                     rheology module docs)",
                    self.law.model_name(),
                    sig2(mu_lo),
                    sig2(mu_hi)
                ));
        }
        Ok(warnings)
    }
}
