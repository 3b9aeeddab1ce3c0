//! Qualitative curve shapes ([`Behaviour`]) and the viscosity laws μ(γ̇) ([`ViscosityLaw`]):
//! evaluation, limits, convention conversion and behaviour classification.

use super::validate::sweep_rates;
use serde::{Deserialize, Serialize};
use std::f64::consts::SQRT_2;
use std::fmt;

// ---------------------------------------------------------------------------------------------
// Behaviour
// ---------------------------------------------------------------------------------------------

/// Qualitative shape of a viscosity curve μ(γ̇).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Behaviour {
    /// μ does not depend on γ̇.
    Newtonian,
    /// μ decreases with γ̇ (no exact yield plateau).
    #[serde(alias = "shear-thinning")]
    Thinning,
    /// μ increases with γ̇.
    #[serde(alias = "shear-thickening")]
    Thickening,
    /// Exact high-viscosity plateau up to a critical shear rate, lower viscosity beyond it
    /// (regularised Bingham, paper Eq. 3).
    #[serde(alias = "bingham", alias = "yield-stress")]
    Plastic,
}

impl Behaviour {
    /// Lower-case name as used in input files.
    pub fn as_str(self) -> &'static str {
        match self {
            Behaviour::Newtonian => "newtonian",
            Behaviour::Thinning => "thinning",
            Behaviour::Thickening => "thickening",
            Behaviour::Plastic => "plastic",
        }
    }

    /// Whether a declared label is compatible with a computed behaviour. A plastic (yield-stress)
    /// fluid is also shear-thinning, so declaring `thinning` for a computed `plastic` curve is
    /// accepted; the reverse (declaring `plastic` for a curve with no yield plateau) is not.
    pub fn is_compatible_declaration(declared: Behaviour, computed: Behaviour) -> bool {
        declared == computed || (declared == Behaviour::Thinning && computed == Behaviour::Plastic)
    }
}

impl fmt::Display for Behaviour {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

// ---------------------------------------------------------------------------------------------
// Viscosity laws
// ---------------------------------------------------------------------------------------------

/// A viscosity law μ(γ̇), dynamic viscosity in Pa·s, shear rate in the paper's convention (1/s).
///
/// Deserialises from an internally tagged table, e.g. in TOML
///
/// ```toml
/// model = "carreau-yasuda"
/// mu0 = 40.0      # or mu_low_shear
/// mu_inf = 2.0    # or mu_high_shear
/// lambda = 1.0
/// alpha = 1.0
/// n = 0.4
/// ```
///
/// with `model` one of `newtonian`, `carreau-yasuda`, `bingham`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ViscosityLaw {
    /// Constant viscosity `μ` (Pa·s).
    Newtonian {
        /// Dynamic viscosity, Pa·s.
        mu: f64,
    },
    /// Carreau–Yasuda, paper Eq. 2:
    /// `μ(γ̇) = μ∞ + (μ0 − μ∞) (1 + (Λ γ̇)^α)^((n − 1)/α)`.
    ///
    /// μ(0) = μ0. n = 1 (or Λ = 0, or μ0 = μ∞) is Newtonian. For n < 1 the factor decays from 1
    /// to 0 and μ moves monotonically from μ0 to μ∞ (thinning when μ∞ < μ0). For n > 1 the factor
    /// grows without bound and μ moves from μ0 towards `sign(μ0 − μ∞)·∞` (thickening when
    /// μ0 > μ∞; **negative viscosity** when μ0 < μ∞, which is rejected). α = 2 is the
    /// Bird–Carreau special case.
    CarreauYasuda {
        /// Zero-shear (low-shear) viscosity μ0, Pa·s.
        #[serde(alias = "mu_low_shear")]
        mu0: f64,
        /// Infinite-shear (high-shear) viscosity μ∞, Pa·s.
        #[serde(alias = "mu_high_shear")]
        mu_inf: f64,
        /// Time constant Λ (s) scaling the shear rate.
        lambda: f64,
        /// Transition smoothness α (dimensionless, > 0).
        alpha: f64,
        /// Power-law index n (dimensionless, ≥ 0).
        n: f64,
    },
    /// Regularised Bingham plastic of Beverly & Tanner (1992), paper Eq. 3:
    /// `μ = μ0` for `γ̇ ≤ γ̇c`, else `μ = μ∞ + τ0 / γ̇^q`.
    ///
    /// μ is continuous at γ̇c iff `τ0 = γ̇c^q (μ0 − μ∞)` (the paper's "typical model" is the
    /// q = 1 case); that is the default when `tau0` is omitted. The exponent q is the paper's
    /// extra artist control.
    Bingham {
        /// Plateau ("rigid") viscosity below the critical shear rate, Pa·s.
        #[serde(alias = "mu_low_shear")]
        mu0: f64,
        /// Viscosity approached at high shear rate, Pa·s.
        #[serde(alias = "mu_high_shear")]
        mu_inf: f64,
        /// Critical shear rate γ̇c (1/s, > 0).
        gamma_c: f64,
        /// Exponent q (≥ 0).
        q: f64,
        /// τ0 in Pa·s^(1−q); `None` means the continuous value `γ̇c^q (μ0 − μ∞)`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        tau0: Option<f64>,
    },
}

impl ViscosityLaw {
    /// Name of the model as spelled in input files.
    pub fn model_name(&self) -> &'static str {
        match self {
            ViscosityLaw::Newtonian { .. } => "newtonian",
            ViscosityLaw::CarreauYasuda { .. } => "carreau-yasuda",
            ViscosityLaw::Bingham { .. } => "bingham",
        }
    }

    /// Dynamic viscosity (Pa·s) at a shear rate in the paper's convention (1/s).
    ///
    /// Implements Eq. 2 (Carreau–Yasuda) and Eq. 3 (Bingham / Beverly–Tanner) of the paper. A
    /// negative shear rate is taken by absolute value (γ̇ is a norm); NaN propagates, so that
    /// upstream bugs stay visible. No clamping and no temperature factor here: see
    /// [`Material::viscosity`](super::Material::viscosity).
    pub fn viscosity(&self, shear_rate: f64) -> f64 {
        let g = shear_rate.abs();
        match *self {
            ViscosityLaw::Newtonian { mu } => {
                if g.is_nan() {
                    f64::NAN
                } else {
                    mu
                }
            }
            ViscosityLaw::CarreauYasuda {
                mu0,
                mu_inf,
                lambda,
                alpha,
                n,
            } => {
                let factor = (1.0 + (lambda * g).powf(alpha)).powf((n - 1.0) / alpha);
                mu_inf + (mu0 - mu_inf) * factor
            }
            ViscosityLaw::Bingham { mu0, mu_inf, q, .. } => {
                let gamma_c = self.bingham_gamma_c();
                if g.is_nan() {
                    f64::NAN
                } else if g <= gamma_c {
                    mu0
                } else {
                    mu_inf + self.bingham_tau0().unwrap_or(0.0) / g.powf(q)
                }
            }
        }
    }

    fn bingham_gamma_c(&self) -> f64 {
        match *self {
            ViscosityLaw::Bingham { gamma_c, .. } => gamma_c,
            _ => f64::NAN,
        }
    }

    /// Effective τ0 of a Bingham law: the given value, or the continuous default
    /// `γ̇c^q (μ0 − μ∞)`. `None` for the other laws.
    pub fn bingham_tau0(&self) -> Option<f64> {
        match *self {
            ViscosityLaw::Bingham {
                mu0,
                mu_inf,
                gamma_c,
                q,
                tau0,
            } => Some(tau0.unwrap_or_else(|| gamma_c.powf(q) * (mu0 - mu_inf))),
            _ => None,
        }
    }

    /// μ(0), the low-shear viscosity.
    pub fn low_shear_viscosity(&self) -> f64 {
        self.viscosity(0.0)
    }

    /// lim μ(γ̇) as γ̇ → ∞ (may be ±∞ for thickening Carreau–Yasuda sets).
    pub fn high_shear_limit(&self) -> f64 {
        match *self {
            ViscosityLaw::Newtonian { mu } => mu,
            ViscosityLaw::CarreauYasuda {
                mu0,
                mu_inf,
                lambda,
                n,
                ..
            } => {
                if lambda == 0.0 || n == 1.0 || mu0 == mu_inf {
                    mu0
                } else if n < 1.0 {
                    mu_inf
                } else if mu0 > mu_inf {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                }
            }
            ViscosityLaw::Bingham { mu_inf, q, .. } => {
                if q == 0.0 {
                    mu_inf + self.bingham_tau0().unwrap_or(0.0)
                } else {
                    mu_inf
                }
            }
        }
    }

    /// Re-expresses a law whose parameters were fitted against the **engineering** shear rate
    /// `γ̇_e` (rheology literature, OpenFOAM) in furrow's paper convention `γ̇_p = √2 γ̇_e`, so
    /// that `converted.viscosity(√2 g) == self.viscosity(g)`.
    ///
    /// Carreau–Yasuda: `Λ_p = Λ_e / √2`. Bingham: `γ̇c_p = √2 γ̇c_e` and, if given,
    /// `τ0_p = τ0_e · 2^(q/2)` (the default continuous τ0 converts itself).
    pub fn from_engineering_convention(&self) -> ViscosityLaw {
        match *self {
            ViscosityLaw::Newtonian { mu } => ViscosityLaw::Newtonian { mu },
            ViscosityLaw::CarreauYasuda {
                mu0,
                mu_inf,
                lambda,
                alpha,
                n,
            } => ViscosityLaw::CarreauYasuda {
                mu0,
                mu_inf,
                lambda: lambda / SQRT_2,
                alpha,
                n,
            },
            ViscosityLaw::Bingham {
                mu0,
                mu_inf,
                gamma_c,
                q,
                tau0,
            } => ViscosityLaw::Bingham {
                mu0,
                mu_inf,
                gamma_c: gamma_c * SQRT_2,
                q,
                tau0: tau0.map(|t| t * 2f64.powf(0.5 * q)),
            },
        }
    }

    /// Qualitative behaviour computed from the curve.
    ///
    /// The curve is sampled at γ̇ = 0 and on a log grid 1e-9 … 1e12 1/s. If it varies by less
    /// than one part in 1e9 it is [`Behaviour::Newtonian`]. Otherwise the high-shear end is
    /// compared with μ(0): lower means [`Behaviour::Thinning`] (or [`Behaviour::Plastic`] for a
    /// Bingham law, whose curve has an exact plateau up to γ̇c), higher means
    /// [`Behaviour::Thickening`].
    pub fn behaviour(&self) -> Behaviour {
        if let ViscosityLaw::Newtonian { .. } = self {
            return Behaviour::Newtonian;
        }
        let mu_lo = self.viscosity(0.0);
        let mut min = mu_lo;
        let mut max = mu_lo;
        let mut last = mu_lo;
        for g in sweep_rates() {
            let mu = self.viscosity(g);
            if mu.is_nan() {
                continue;
            }
            min = min.min(mu);
            max = max.max(mu);
            last = mu;
        }
        let scale = min.abs().max(max.abs());
        if scale.is_nan() || scale == 0.0 || (max - min) <= 1e-9 * scale {
            return Behaviour::Newtonian;
        }
        if last < mu_lo {
            if matches!(self, ViscosityLaw::Bingham { .. }) {
                Behaviour::Plastic
            } else {
                Behaviour::Thinning
            }
        } else if last > mu_lo {
            Behaviour::Thickening
        } else if max > mu_lo {
            // Non-monotone curve that returns to μ(0): classify by its excursion.
            Behaviour::Thickening
        } else {
            Behaviour::Thinning
        }
    }
}
