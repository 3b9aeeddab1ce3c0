//! Pointwise rheology: viscosity laws, material records, presets and the shear-rate convention.
//!
//! This module implements the material models of Zhu, Lee, Quigley, Fedkiw, *Codimensional
//! Non-Newtonian Fluids* (SIGGRAPH 2015), §3:
//!
//! * the **Carreau–Yasuda** law (paper Eq. 2) for shear-thinning and shear-thickening fluids,
//! * the **Beverly–Tanner regularised Bingham** law (paper Eq. 3) for yield-stress ("plastic")
//!   fluids,
//! * the **temperature factor** `e^{−cT}` (paper §3, after Reynolds 1886),
//!
//! plus a plain Newtonian law. All viscosities are **dynamic** viscosities in Pa·s; shear rates
//! are in 1/s and follow the paper's convention (see [`SHEAR_RATE_CONVENTION`] and
//! [`shear_rate`]).
//!
//! # Paper misprint
//!
//! Every example in the paper's §10 lists μ∞ > μ0, which contradicts the paper's own text
//! (thinning needs μ∞ < μ0) and, for the brush paint (μ0 = 2, μ∞ = 40, n = 4), gives a negative
//! viscosity above γ̇ ≈ 0.017 1/s. The self-consistent reading swaps μ0 and μ∞ and reads the
//! brush's n = 4 as n = 0.4 (implementer's brief §6.2, verification notes §0). The [`preset`]s
//! use the consistent values, [`Material::validate`] rejects parameter sets that give μ ≤ 0
//! anywhere on γ̇ ∈ [0, ∞), and warns when a declared behaviour disagrees with the curve.
//!
//! | preset            | model          | paper's printed values                  | values used here                      |
//! |-------------------|----------------|-----------------------------------------|---------------------------------------|
//! | `mayonnaise`      | Bingham        | μ0=1, μ∞=1e3, γ̇c=1, q=2                 | μ0=1e3, μ∞=1, γ̇c=1, q=2               |
//! | `toothpaste`      | Bingham        | μ0=1, μ∞=2e3, γ̇c=20, q=1                | μ0=2e3, μ∞=1, γ̇c=20, q=1              |
//! | `cylinder-paint`  | Carreau–Yasuda | μ0=.2, μ∞=20, Λ=.05, α=.8, n=.2         | μ0=20, μ∞=.2, Λ=.05, α=.8, n=.2       |
//! | `pizza-cheese`    | Carreau–Yasuda | μ0=2, μ∞=4, Λ=1, α=1, n=.4              | μ0=4, μ∞=2, Λ=1, α=1, n=.4            |
//! | `brush-paint`     | Carreau–Yasuda | μ0=2, μ∞=40, Λ=1, α=1, n=4              | μ0=40, μ∞=2, Λ=1, α=1, n=0.4          |
//!
//! To avoid the ambiguity in input files, the serde field names `mu_low_shear` and
//! `mu_high_shear` are accepted as aliases of `mu0` and `mu_inf`.

use glam::DMat3;
use serde::{Deserialize, Serialize};
use std::f64::consts::SQRT_2;
use std::fmt;

// ---------------------------------------------------------------------------------------------
// Shear-rate convention
// ---------------------------------------------------------------------------------------------

/// The shear-rate convention used throughout furrow (paper §3).
pub const SHEAR_RATE_CONVENTION: &str = "furrow uses the paper's shear rate (Zhu et al. 2015, \
§3): gamma_dot = ||J + J^T||_F, the full Frobenius norm of the strain-rate tensor with no 1/2 \
factor, where J[k][l] = du_k/dx_l. In simple shear u = (g*y, 0, 0) this gives sqrt(2)*g, whereas \
rheology texts and OpenFOAM (sqrt(2)*mag(symm(grad U))) report g. Convert a literature \
(engineering) shear rate with paper_rate_from_engineering(g) = sqrt(2)*g, or a whole law with \
ViscosityLaw::from_engineering_convention.";

/// Shear rate of a velocity gradient in the paper's convention (§3): `γ̇ = ‖J + Jᵀ‖_F`.
///
/// `J[k][l] = ∂u_k/∂x_l`, i.e. `J · dx = du`. With glam's column-major storage this means
/// **column `l` is `∂u/∂x_l`**: build it as `DMat3::from_cols(du_dx, du_dy, du_dz)`, and
/// `m.col(l)[k]` is `∂u_k/∂x_l`. (The norm of the symmetric part is transpose-invariant, so
/// this particular function gives the same answer for either layout, but the rest of the
/// solver, e.g. `F ← (I + Δt J) F`, does depend on it.)
///
/// There is no ½ factor: in simple shear `u = (g y, 0, 0)` the result is `√2 · g`, not `g`
/// (see [`SHEAR_RATE_CONVENTION`]).
pub fn shear_rate(velocity_gradient: DMat3) -> f64 {
    let s = velocity_gradient + velocity_gradient.transpose();
    (s.x_axis.length_squared() + s.y_axis.length_squared() + s.z_axis.length_squared()).sqrt()
}

/// Converts an engineering (rheology-literature, OpenFOAM) shear rate to the paper's convention:
/// `γ̇_paper = √2 · γ̇_eng` (the simple-shear rate `g` becomes `√2 g`).
pub fn paper_rate_from_engineering(g: f64) -> f64 {
    g * SQRT_2
}

/// Inverse of [`paper_rate_from_engineering`]: `γ̇_eng = γ̇_paper / √2`.
pub fn engineering_rate_from_paper(g: f64) -> f64 {
    g / SQRT_2
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// Why a material or viscosity law was rejected. Every message names the material.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RheologyError {
    /// A single parameter is non-finite, negative, or otherwise out of its admissible range.
    #[error("material '{material}': parameter {parameter} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Material name.
        material: String,
        /// Parameter name as spelled in input files.
        parameter: &'static str,
        /// The offending value.
        value: f64,
        /// What is wrong and what would be admissible.
        reason: String,
    },
    /// The parameter set gives μ ≤ 0 (or μ → 0) somewhere on γ̇ ∈ [0, ∞).
    #[error("material '{material}': {message}")]
    NonPositiveViscosity {
        /// Material name.
        material: String,
        /// Explanation, including where the viscosity fails.
        message: String,
    },
    /// [`try_preset`] was asked for a name that is not a preset.
    #[error("unknown material preset '{name}'; known presets: {known}")]
    UnknownPreset {
        /// The requested name.
        name: String,
        /// Comma-separated list of valid names.
        known: String,
    },
}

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

/// Shear-rate grid for the numerical checks: 0, then a log grid from 1e-9 to 1e12 1/s.
fn sweep_rates() -> impl Iterator<Item = f64> {
    const PER_DECADE: i32 = 25;
    const LO: i32 = -9;
    const HI: i32 = 12;
    std::iter::once(0.0).chain(
        (0..=(HI - LO) * PER_DECADE).map(|k| 10f64.powf(LO as f64 + k as f64 / PER_DECADE as f64)),
    )
}

/// Formats a number with two significant digits, then prints it with Rust's shortest `Display`
/// (so 0.017249 becomes "0.017" and 2.0 becomes "2").
fn sig2(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let s = format!("{x:.1e}");
    s.parse::<f64>().map(|v| format!("{v}")).unwrap_or(s)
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
    /// [`Material::viscosity`].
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

    /// Checks the law's parameters. Returns warnings (non-fatal oddities) or an error naming
    /// `material`, the parameter and its value.
    ///
    /// Rejected: non-finite parameters; negative parameters; μ0 ≤ 0; α ≤ 0; γ̇c ≤ 0; and any
    /// set for which μ ≤ 0 somewhere on γ̇ ∈ [0, ∞) or μ → 0 as γ̇ → ∞. Positivity is decided
    /// analytically first:
    ///
    /// * Carreau–Yasuda: the factor `(1 + (Λγ̇)^α)^((n−1)/α)` runs monotonically from 1 to 0
    ///   (n < 1) or to ∞ (n > 1). So for n < 1, μ lies between μ0 and μ∞ and needs μ∞ > 0; for
    ///   n > 1 with μ0 < μ∞, μ → −∞ and crosses zero at
    ///   `γ̇* = ((μ∞/(μ∞ − μ0))^(α/(n−1)) − 1)^(1/α) / Λ`, which is reported.
    /// * Bingham: above γ̇c, μ runs monotonically from `μ∞ + τ0/γ̇c^q` to μ∞ (q > 0), so it needs
    ///   μ∞ > 0 and τ0 ≥ 0 when given.
    ///
    /// and then confirmed by a dense numerical sweep (0 plus 25 points per decade over
    /// 1e-9 … 1e12 1/s, plus both sides of γ̇c for Bingham).
    pub fn validate(&self, material: &str) -> Result<Vec<String>, RheologyError> {
        let mut warnings = Vec::new();
        let bad =
            |parameter: &'static str, value: f64, reason: &str| RheologyError::InvalidParameter {
                material: material.to_string(),
                parameter,
                value,
                reason: reason.to_string(),
            };
        let finite_nonneg = |parameter: &'static str, value: f64| -> Result<(), RheologyError> {
            if !value.is_finite() {
                Err(bad(parameter, value, "must be a finite number"))
            } else if value < 0.0 {
                Err(bad(parameter, value, "must not be negative"))
            } else {
                Ok(())
            }
        };
        let model = self.model_name();
        match *self {
            ViscosityLaw::Newtonian { mu } => {
                finite_nonneg("mu", mu)?;
                if mu <= 0.0 {
                    return Err(bad(
                        "mu",
                        mu,
                        "a Newtonian viscosity must be > 0 Pa·s (dynamic viscosity, not kinematic)",
                    ));
                }
            }
            ViscosityLaw::CarreauYasuda {
                mu0,
                mu_inf,
                lambda,
                alpha,
                n,
            } => {
                finite_nonneg("mu0", mu0)?;
                finite_nonneg("mu_inf", mu_inf)?;
                finite_nonneg("lambda", lambda)?;
                finite_nonneg("alpha", alpha)?;
                finite_nonneg("n", n)?;
                if mu0 <= 0.0 {
                    return Err(bad(
                        "mu0",
                        mu0,
                        "the zero-shear viscosity mu(0) = mu0 must be > 0 Pa·s",
                    ));
                }
                if alpha <= 0.0 {
                    return Err(bad(
                        "alpha",
                        alpha,
                        "alpha appears as a divisor in the exponent (n-1)/alpha of Eq. 2 and must be > 0",
                    ));
                }
                let constant = lambda == 0.0 || n == 1.0 || mu0 == mu_inf;
                if constant {
                    warnings.push(format!(
                        "material '{material}': carreau-yasuda with lambda={lambda}, n={n}, mu0={mu0}, \
                         mu_inf={mu_inf} is Newtonian (constant mu = {mu0} Pa·s); consider model = \"newtonian\""
                    ));
                } else if n < 1.0 {
                    if mu_inf <= 0.0 {
                        return Err(RheologyError::NonPositiveViscosity {
                            material: material.to_string(),
                            message: format!(
                                "carreau-yasuda with n={n} < 1 tends to mu_inf={mu_inf} at high shear rate; \
                                 the viscosity would vanish, so mu_inf must be > 0 Pa·s"
                            ),
                        });
                    }
                    if mu0 < mu_inf {
                        warnings.push(format!(
                            "material '{material}': carreau-yasuda with n={n} < 1 but mu0={mu0} < mu_inf={mu_inf}: \
                             the viscosity rises with shear rate (thickening), although n < 1 normally means \
                             thinning; the paper's §10 printed values have mu0 and mu_inf swapped (see the \
                             rheology module docs)"
                        ));
                    }
                } else if mu0 < mu_inf {
                    // n > 1, factor -> infinity, (mu0 - mu_inf) < 0: mu -> -infinity.
                    let f_star = mu_inf / (mu_inf - mu0);
                    let g_star = (f_star.powf(alpha / (n - 1.0)) - 1.0).powf(1.0 / alpha) / lambda;
                    let paper_brush = mu0 == 2.0 && mu_inf == 40.0 && n == 4.0;
                    let hint = if paper_brush {
                        "the paper's §10 values have mu0 and mu_inf swapped and n=4 is a misprint of 0.4 \
                         (see the rheology module docs / brief §6.2); use mu0=40, mu_inf=2, n=0.4"
                            .to_string()
                    } else {
                        "for thickening (n > 1) mu0 must exceed mu_inf; did you swap mu0 and mu_inf, or mean \
                         n < 1 (thinning)? The paper's §10 printed values have this swap (see the rheology \
                         module docs)"
                            .to_string()
                    };
                    return Err(RheologyError::NonPositiveViscosity {
                        material: material.to_string(),
                        message: format!(
                            "{model} with mu0={mu0} < mu_inf={mu_inf} and n={n} gives negative viscosity above \
                             shear rate {} 1/s; {hint}",
                            sig2(g_star)
                        ),
                    });
                }
            }
            ViscosityLaw::Bingham {
                mu0,
                mu_inf,
                gamma_c,
                q,
                tau0,
            } => {
                finite_nonneg("mu0", mu0)?;
                finite_nonneg("mu_inf", mu_inf)?;
                finite_nonneg("gamma_c", gamma_c)?;
                finite_nonneg("q", q)?;
                if let Some(t) = tau0 {
                    finite_nonneg("tau0", t)?;
                }
                if mu0 <= 0.0 {
                    return Err(bad(
                        "mu0",
                        mu0,
                        "the plateau viscosity mu0 (used for shear rate <= gamma_c) must be > 0 Pa·s",
                    ));
                }
                if gamma_c <= 0.0 {
                    return Err(bad(
                        "gamma_c",
                        gamma_c,
                        "the critical shear rate must be > 0 1/s (with gamma_c = 0 there is no rigid plateau)",
                    ));
                }
                let t0 = self.bingham_tau0().unwrap_or(0.0);
                let just_above = mu_inf + t0 / gamma_c.powf(q);
                if q > 0.0 && mu_inf <= 0.0 {
                    return Err(RheologyError::NonPositiveViscosity {
                        material: material.to_string(),
                        message: format!(
                            "bingham with q={q} > 0 tends to mu_inf={mu_inf} at high shear rate; the viscosity \
                             would vanish, so mu_inf must be > 0 Pa·s"
                        ),
                    });
                }
                if just_above <= 0.0 {
                    return Err(RheologyError::NonPositiveViscosity {
                        material: material.to_string(),
                        message: format!(
                            "bingham with mu_inf={mu_inf} and tau0={t0} gives mu = {just_above} just above \
                             gamma_c={gamma_c} 1/s; the viscosity must stay > 0"
                        ),
                    });
                }
                if let Some(t) = tau0 {
                    let continuous = gamma_c.powf(q) * (mu0 - mu_inf);
                    if (just_above - mu0).abs() > 1e-9 * mu0.abs().max(just_above.abs()) {
                        warnings.push(format!(
                            "material '{material}': bingham tau0={t} makes the viscosity jump at gamma_c={gamma_c} \
                             1/s from mu0={mu0} to {} Pa·s; the continuous value is tau0 = gamma_c^q (mu0 - mu_inf) \
                             = {continuous} (the default when tau0 is omitted)",
                            sig2(just_above)
                        ));
                    }
                }
                if mu0 < mu_inf {
                    warnings.push(format!(
                        "material '{material}': bingham with mu0={mu0} < mu_inf={mu_inf}: the fluid is runny at \
                         rest and stiffens above gamma_c, which is not a Bingham plastic; the paper's §10 printed \
                         values have mu0 and mu_inf swapped (see the rheology module docs)"
                    ));
                }
                if q == 0.0 {
                    warnings.push(format!(
                        "material '{material}': bingham with q=0 is piecewise constant (mu = mu_inf + tau0 above \
                         gamma_c); with the default tau0 it is Newtonian"
                    ));
                }
            }
        }

        // Second, independent check: dense numerical sweep.
        let mut rates: Vec<f64> = sweep_rates().collect();
        if let ViscosityLaw::Bingham { gamma_c, .. } = *self {
            rates.push(gamma_c);
            rates.push(gamma_c * (1.0 + 1e-12));
        }
        for g in rates {
            let mu = self.viscosity(g);
            if mu.is_nan() || mu <= 0.0 {
                return Err(RheologyError::NonPositiveViscosity {
                    material: material.to_string(),
                    message: format!(
                        "{model} parameters give mu({} 1/s) = {mu} Pa·s in the numerical sweep; the viscosity \
                         must be > 0 on the whole shear-rate range",
                        sig2(g)
                    ),
                });
            }
        }
        Ok(warnings)
    }
}

// ---------------------------------------------------------------------------------------------
// Material
// ---------------------------------------------------------------------------------------------

fn default_friction() -> f64 {
    0.5
}

/// Default viscosity clamp `[1e-5, 1e9]` Pa·s (brief §6.1: clamp μ to `[μ_min, μ_max]`).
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
    /// `(min, max)` clamp applied to the final viscosity, Pa·s (brief §6.1). `max` may be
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
    /// `clamp(μ_law(γ̇) · e^{−cT}, min, max)` (paper §3; clamp per brief §6.1).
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

// ---------------------------------------------------------------------------------------------
// Presets
// ---------------------------------------------------------------------------------------------

const PRESET_NAMES: &[&str] = &[
    "mayonnaise",
    "toothpaste",
    "cylinder-paint",
    "pizza-cheese",
    "brush-paint",
    "water-like",
    "honey",
];

/// Names accepted by [`preset`].
pub fn preset_names() -> &'static [&'static str] {
    PRESET_NAMES
}

/// Built-in materials.
///
/// The five paper materials (§10) use the **self-consistent** parameters: μ0 and μ∞ swapped
/// relative to the printed values, and the brush paint's n = 4 read as n = 0.4 (see the module
/// docs' table and brief §6.2). Shear rates are in the paper's convention (its parameters were
/// used with its own γ̇), so no conversion is applied. The paper gives no densities; values are
/// typical ones (1000 kg/m³ where nothing better is known).
///
/// * `mayonnaise` — Bingham μ0 = 1e3, μ∞ = 1, γ̇c = 1, q = 2; ρ ≈ 920 kg/m³ (oil-in-water
///   emulsion, mostly oil).
/// * `toothpaste` — Bingham μ0 = 2e3, μ∞ = 1, γ̇c = 20, q = 1 (τ0 = 20·1999, exactly
///   continuous); ρ ≈ 1300 kg/m³.
/// * `cylinder-paint` — Carreau–Yasuda μ0 = 20, μ∞ = 0.2, Λ = 0.05, α = 0.8, n = 0.2; thinning.
/// * `pizza-cheese` — Carreau–Yasuda μ0 = 4, μ∞ = 2, Λ = 1, α = 1, n = 0.4; thinning. Viscous
///   part only: the paper's cheese is also elastic with μe = 1.2e3 and β = 2 (§3, §6, §10),
///   which belong to the elasticity model, not to this record.
/// * `brush-paint` — Carreau–Yasuda μ0 = 40, μ∞ = 2, Λ = 1, α = 1, n = 0.4; thinning.
/// * `water-like` — Newtonian 1e-3 Pa·s, ρ = 998 kg/m³ (water at 20 °C).
/// * `honey` — Newtonian 1.0 Pa·s, ρ = 1420 kg/m³: warm honey; room-temperature honey is
///   several Pa·s.
pub fn preset(name: &str) -> Option<Material> {
    let m = match name {
        "mayonnaise" => Material::new(
            name,
            920.0,
            ViscosityLaw::Bingham {
                mu0: 1.0e3,
                mu_inf: 1.0,
                gamma_c: 1.0,
                q: 2.0,
                tau0: None,
            },
        )
        .with_behaviour(Behaviour::Plastic),
        "toothpaste" => Material::new(
            name,
            1300.0,
            ViscosityLaw::Bingham {
                mu0: 2.0e3,
                mu_inf: 1.0,
                gamma_c: 20.0,
                q: 1.0,
                tau0: None,
            },
        )
        .with_behaviour(Behaviour::Plastic),
        "cylinder-paint" => Material::new(
            name,
            1000.0,
            ViscosityLaw::CarreauYasuda {
                mu0: 20.0,
                mu_inf: 0.2,
                lambda: 0.05,
                alpha: 0.8,
                n: 0.2,
            },
        )
        .with_behaviour(Behaviour::Thinning),
        "pizza-cheese" => Material::new(
            name,
            1000.0,
            ViscosityLaw::CarreauYasuda {
                mu0: 4.0,
                mu_inf: 2.0,
                lambda: 1.0,
                alpha: 1.0,
                n: 0.4,
            },
        )
        .with_behaviour(Behaviour::Thinning),
        "brush-paint" => Material::new(
            name,
            1000.0,
            ViscosityLaw::CarreauYasuda {
                mu0: 40.0,
                mu_inf: 2.0,
                lambda: 1.0,
                alpha: 1.0,
                n: 0.4,
            },
        )
        .with_behaviour(Behaviour::Thinning),
        "water-like" => Material::new(name, 998.0, ViscosityLaw::Newtonian { mu: 1.0e-3 })
            .with_behaviour(Behaviour::Newtonian),
        "honey" => Material::new(name, 1420.0, ViscosityLaw::Newtonian { mu: 1.0 })
            .with_behaviour(Behaviour::Newtonian),
        _ => return None,
    };
    Some(m)
}

/// Like [`preset`], but an unknown name is an error listing the valid names.
pub fn try_preset(name: &str) -> Result<Material, RheologyError> {
    preset(name).ok_or_else(|| RheologyError::UnknownPreset {
        name: name.to_string(),
        known: PRESET_NAMES.join(", "),
    })
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
    }

    fn cy(mu0: f64, mu_inf: f64, lambda: f64, alpha: f64, n: f64) -> ViscosityLaw {
        ViscosityLaw::CarreauYasuda {
            mu0,
            mu_inf,
            lambda,
            alpha,
            n,
        }
    }

    #[test]
    fn simple_shear_gives_sqrt2_g() {
        let g = 3.7;
        // u = (g y, 0, 0): du/dy = (g, 0, 0) is column 1.
        let j = DMat3::from_cols(DVec3::ZERO, DVec3::new(g, 0.0, 0.0), DVec3::ZERO);
        assert_eq!(j.col(1)[0], g);
        assert!(close(shear_rate(j), SQRT_2 * g, 1e-15));
        assert!(close(shear_rate(j), paper_rate_from_engineering(g), 1e-15));
        assert!(close(engineering_rate_from_paper(shear_rate(j)), g, 1e-15));
        // Rigid rotation has zero shear rate.
        let w = DMat3::from_cols(
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(-1.0, 0.0, 0.0),
            DVec3::ZERO,
        );
        assert!(shear_rate(w).abs() < 1e-15);
        assert!(SHEAR_RATE_CONVENTION.contains("sqrt(2)"));
    }

    #[test]
    fn carreau_yasuda_basics() {
        let law = cy(20.0, 0.2, 0.05, 0.8, 0.2);
        assert_eq!(law.viscosity(0.0), 20.0);
        // n = 1 is Newtonian with mu0.
        let newt = cy(7.0, 1.0, 3.0, 2.0, 1.0);
        for g in [0.0, 1e-3, 1.0, 1e6] {
            assert_eq!(newt.viscosity(g), 7.0);
        }
        assert_eq!(newt.behaviour(), Behaviour::Newtonian);
        // Thinning tends to mu_inf.
        let mu_big = law.viscosity(1e12);
        assert!(close(mu_big, 0.2, 1e-6), "{mu_big}");
        assert!(law.viscosity(10.0) < law.viscosity(1.0));
        assert_eq!(law.behaviour(), Behaviour::Thinning);
        // A hand-computed value: mu(1) for the brush paint = 2 + 38 * 2^(-0.6).
        let brush = cy(40.0, 2.0, 1.0, 1.0, 0.4);
        assert!(close(
            brush.viscosity(1.0),
            2.0 + 38.0 * 2f64.powf(-0.6),
            1e-14
        ));
        // Thickening with mu0 > mu_inf.
        let thick = cy(2.0, 0.5, 1.0, 1.0, 2.0);
        assert_eq!(thick.behaviour(), Behaviour::Thickening);
        assert!(thick.validate("t").is_ok());
    }

    #[test]
    fn bingham_continuity_default_tau0() {
        for (q, gamma_c) in [(1.0, 20.0), (2.0, 1.0), (2.0, 3.5)] {
            let law = ViscosityLaw::Bingham {
                mu0: 1000.0,
                mu_inf: 1.0,
                gamma_c,
                q,
                tau0: None,
            };
            let below = law.viscosity(gamma_c);
            let above = law.viscosity(gamma_c * (1.0 + 1e-12));
            assert_eq!(below, 1000.0);
            assert!(close(above, below, 1e-9), "q={q}: {above} vs {below}");
            assert!(close(
                law.bingham_tau0().unwrap(),
                gamma_c.powf(q) * 999.0,
                1e-15
            ));
            assert!(close(law.viscosity(1e12), 1.0, 1e-6));
            assert_eq!(law.behaviour(), Behaviour::Plastic);
            assert!(law.validate("b").unwrap().is_empty());
        }
        // Toothpaste: tau0 = 20 * 1999 exactly.
        let tp = preset("toothpaste").unwrap();
        assert_eq!(tp.law.bingham_tau0(), Some(20.0 * 1999.0));
        // An explicit discontinuous tau0 warns.
        let jump = ViscosityLaw::Bingham {
            mu0: 1000.0,
            mu_inf: 1.0,
            gamma_c: 1.0,
            q: 1.0,
            tau0: Some(10.0),
        };
        let w = jump.validate("jumpy").unwrap();
        assert!(
            w.iter().any(|s| s.contains("jump") && s.contains("jumpy")),
            "{w:?}"
        );
    }

    #[test]
    fn temperature_factor_and_clamp() {
        let mut m = Material::new("hot", 1000.0, ViscosityLaw::Newtonian { mu: 2.0 });
        m.temperature_coefficient = 0.05;
        assert!(close(m.viscosity(1.0, 20.0), 2.0 * (-1.0f64).exp(), 1e-15));
        assert_eq!(m.viscosity(1.0, 0.0), 2.0);
        m.viscosity_clamp = (0.5, 1.5);
        assert_eq!(m.viscosity(0.0, 0.0), 1.5);
        assert_eq!(m.viscosity(0.0, 100.0), 0.5);
        let w = m.validate().unwrap();
        assert!(w.iter().any(|s| s.contains("viscosity_clamp")), "{w:?}");
        // c = 0 ignores the temperature entirely.
        let cold = Material::new("cold", 1000.0, ViscosityLaw::Newtonian { mu: 2.0 });
        assert_eq!(cold.viscosity(0.0, f64::INFINITY), 2.0);
        assert!(cold.viscosity(f64::NAN, 0.0).is_nan());
    }

    #[test]
    fn rejects_the_papers_printed_brush_paint() {
        let m = Material::new("brush-paint", 1000.0, cy(2.0, 40.0, 1.0, 1.0, 4.0));
        let err = m.validate().unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, RheologyError::NonPositiveViscosity { .. }));
        assert!(msg.contains("material 'brush-paint'"), "{msg}");
        assert!(msg.contains("mu0=2 < mu_inf=40 and n=4"), "{msg}");
        assert!(msg.contains("above shear rate 0.017 1/s"), "{msg}");
        assert!(msg.contains("misprint of 0.4"), "{msg}");
        // The brief's arithmetic: mu(1) = 40 - 38 * 8 < 0.
        assert!(close(m.law.viscosity(1.0), 40.0 - 38.0 * 8.0, 1e-14));
        // A generic swapped thickening set gets the generic hint.
        let msg2 = cy(1.0, 3.0, 1.0, 2.0, 1.5)
            .validate("x")
            .unwrap_err()
            .to_string();
        assert!(msg2.contains("swap"), "{msg2}");
    }

    #[test]
    fn rejects_bad_parameters() {
        let check = |law: ViscosityLaw, param: &str| {
            let e = law.validate("m").unwrap_err().to_string();
            assert!(e.contains("material 'm'") && e.contains(param), "{e}");
        };
        check(ViscosityLaw::Newtonian { mu: 0.0 }, "mu");
        check(ViscosityLaw::Newtonian { mu: f64::NAN }, "mu");
        check(cy(-1.0, 1.0, 1.0, 1.0, 0.5), "mu0");
        check(cy(10.0, 1.0, 1.0, 0.0, 0.5), "alpha");
        check(cy(10.0, 1.0, f64::INFINITY, 1.0, 0.5), "lambda");
        check(cy(10.0, 1.0, 1.0, 1.0, -0.5), "n");
        check(cy(10.0, 0.0, 1.0, 1.0, 0.5), "mu_inf=0");
        let bing = |mu0, mu_inf, gamma_c, q, tau0| ViscosityLaw::Bingham {
            mu0,
            mu_inf,
            gamma_c,
            q,
            tau0,
        };
        check(bing(100.0, 1.0, 0.0, 1.0, None), "gamma_c");
        check(bing(100.0, 1.0, 1.0, 1.0, Some(-3.0)), "tau0");
        check(bing(100.0, 0.0, 1.0, 1.0, None), "mu_inf=0");
        check(bing(100.0, 1.0, 1.0, -1.0, None), "q");
        let mut m = preset("honey").unwrap();
        m.density = 0.0;
        assert!(m.validate().unwrap_err().to_string().contains("density"));
        m.density = 1000.0;
        m.viscosity_clamp = (1.0, 0.5);
        assert!(
            m.validate()
                .unwrap_err()
                .to_string()
                .contains("viscosity_clamp.max")
        );
        m.viscosity_clamp = (1e-5, f64::INFINITY);
        assert!(m.validate().is_ok());
        m.friction = -0.1;
        assert!(m.validate().unwrap_err().to_string().contains("friction"));
    }

    #[test]
    fn warns_on_mislabelled_set() {
        // The paper's printed cylinder paint: n < 1 but mu0 < mu_inf, so it thickens.
        let m = Material::new(
            "cylinder-paint-printed",
            1000.0,
            cy(0.2, 20.0, 0.05, 0.8, 0.2),
        )
        .with_behaviour(Behaviour::Thinning);
        let w = m.validate().unwrap();
        assert_eq!(m.behaviour(), Behaviour::Thickening);
        assert!(
            w.iter().any(|s| s.contains("'cylinder-paint-printed'")
                && s.contains("declared behaviour 'thinning'")
                && s.contains("thickening")),
            "{w:?}"
        );
        // The paper's printed mayonnaise passes positivity but is not plastic.
        let mayo = Material::new(
            "mayo-printed",
            1000.0,
            ViscosityLaw::Bingham {
                mu0: 1.0,
                mu_inf: 1e3,
                gamma_c: 1.0,
                q: 2.0,
                tau0: None,
            },
        )
        .with_behaviour(Behaviour::Plastic);
        let w = mayo.validate().unwrap();
        assert_eq!(mayo.behaviour(), Behaviour::Thickening);
        assert!(
            w.iter().any(|s| s.contains("declared behaviour 'plastic'")),
            "{w:?}"
        );
        // A correctly labelled set gives no warning; thinning is accepted for a plastic curve.
        let ok = preset("mayonnaise")
            .unwrap()
            .with_behaviour(Behaviour::Thinning);
        assert!(ok.validate().unwrap().is_empty());
    }

    #[test]
    fn presets_validate_and_behave_as_labelled() {
        assert_eq!(preset_names().len(), 7);
        for name in preset_names() {
            let m = preset(name).unwrap();
            assert_eq!(&m.name, name);
            let w = m.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(w.is_empty(), "{name}: {w:?}");
            assert_eq!(Some(m.behaviour()), m.expect, "{name}");
            assert!(m.density > 0.0);
            // Low-shear viscosity is the plateau and the curve never goes up for these presets.
            let mu0 = m.law.low_shear_viscosity();
            let mut prev = mu0;
            for g in sweep_rates() {
                let mu = m.law.viscosity(g);
                assert!(mu > 0.0 && mu <= prev * (1.0 + 1e-12), "{name} at {g}");
                prev = mu;
            }
        }
        assert!(preset("ketchup").is_none());
        assert!(
            try_preset("ketchup")
                .unwrap_err()
                .to_string()
                .contains("brush-paint")
        );
    }

    #[test]
    fn engineering_conversion_of_laws() {
        let laws = [
            cy(20.0, 0.2, 0.05, 0.8, 0.2),
            ViscosityLaw::Bingham {
                mu0: 1e3,
                mu_inf: 1.0,
                gamma_c: 1.0,
                q: 2.0,
                tau0: None,
            },
            ViscosityLaw::Bingham {
                mu0: 1e3,
                mu_inf: 1.0,
                gamma_c: 1.0,
                q: 1.5,
                tau0: Some(500.0),
            },
        ];
        for law in laws {
            let p = law.from_engineering_convention();
            for g in [0.0, 0.3, 0.9, 1.1, 7.0, 300.0] {
                assert!(
                    close(
                        p.viscosity(paper_rate_from_engineering(g)),
                        law.viscosity(g),
                        1e-12
                    ),
                    "{law:?} at {g}"
                );
            }
        }
    }

    #[test]
    fn toml_round_trip() {
        let text = r#"
            name = "brush-paint"
            density = 1000
            behaviour = "shear-thinning"
            [law]
            model = "carreau-yasuda"
            mu_low_shear = 40
            mu_high_shear = 2.0
            lambda = 1.0
            alpha = 1.0
            n = 0.4
        "#;
        let m: Material = toml::from_str(text).unwrap();
        assert_eq!(m, preset("brush-paint").unwrap());
        let b: ViscosityLaw = toml::from_str(
            "model = \"bingham\"\nmu0 = 1000.0\nmu_inf = 1.0\ngamma_c = 1.0\nq = 2.0",
        )
        .unwrap();
        assert_eq!(b.bingham_tau0(), Some(999.0));
        let n: ViscosityLaw = toml::from_str("model = \"newtonian\"\nmu = 0.001").unwrap();
        assert_eq!(n, ViscosityLaw::Newtonian { mu: 1e-3 });
        // Typos are errors, not silently ignored.
        assert!(
            toml::from_str::<ViscosityLaw>("model = \"newtonian\"\nmu = 1.0\nn = 2.0").is_err()
        );
        assert!(
            toml::from_str::<Material>(
                "name = \"x\"\ndensity = 1.0\ncolour = 3\n[law]\nmodel = \"newtonian\"\nmu = 1.0"
            )
            .is_err()
        );
        assert!(toml::from_str::<ViscosityLaw>("model = \"newtonian\"\nmuu = 1.0").is_err());
        assert!(toml::from_str::<ViscosityLaw>("model = \"power-law\"\nmu = 1.0").is_err());
        let s = toml::to_string(&preset("toothpaste").unwrap()).unwrap();
        let back: Material = toml::from_str(&s).unwrap();
        assert_eq!(back, preset("toothpaste").unwrap());
    }
}
