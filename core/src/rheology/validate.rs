//! Validation of viscosity laws ([`ViscosityLaw::validate`]) and the error type
//! [`RheologyError`].

use super::ViscosityLaw;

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
    /// [`try_preset`](super::try_preset) was asked for a name that is not a preset.
    #[error("unknown material preset '{name}'; known presets: {known}")]
    UnknownPreset {
        /// The requested name.
        name: String,
        /// Comma-separated list of valid names.
        known: String,
    },
}

// ---------------------------------------------------------------------------------------------
// Numerical helpers
// ---------------------------------------------------------------------------------------------

/// Shear-rate grid for the numerical checks: 0, then a log grid from 1e-9 to 1e12 1/s.
pub(super) fn sweep_rates() -> impl Iterator<Item = f64> {
    const PER_DECADE: i32 = 25;
    const LO: i32 = -9;
    const HI: i32 = 12;
    std::iter::once(0.0).chain(
        (0..=(HI - LO) * PER_DECADE).map(|k| 10f64.powf(LO as f64 + k as f64 / PER_DECADE as f64)),
    )
}

/// Formats a number with two significant digits, then prints it with Rust's shortest `Display`
/// (so 0.017249 becomes "0.017" and 2.0 becomes "2").
pub(super) fn sig2(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let s = format!("{x:.1e}");
    s.parse::<f64>().map(|v| format!("{v}")).unwrap_or(s)
}

// ---------------------------------------------------------------------------------------------
// Validation of viscosity laws
// ---------------------------------------------------------------------------------------------

impl ViscosityLaw {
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
                         (see docs/method.md §3); use mu0=40, mu_inf=2, n=0.4"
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
