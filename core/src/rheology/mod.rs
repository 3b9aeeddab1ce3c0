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
//! brush's n = 4 as n = 0.4 (docs/method.md §3). The [`preset`]s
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

mod law;
mod material;
mod presets;
mod validate;

#[cfg(test)]
mod tests;

pub use law::{Behaviour, ViscosityLaw};
pub use material::{DEFAULT_VISCOSITY_CLAMP, Material};
pub use presets::{preset, preset_names, try_preset};
pub use validate::RheologyError;

use glam::DMat3;
use std::f64::consts::SQRT_2;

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
///
/// ```
/// use furrow_core::rheology::shear_rate;
/// use glam::{DMat3, DVec3};
/// // Simple shear u = (2 y, 0, 0): ∂u/∂y = (2, 0, 0) is column y.
/// let j = DMat3::from_cols(DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0), DVec3::ZERO);
/// assert!((shear_rate(j) - 2.0 * 2f64.sqrt()).abs() < 1e-12);
/// ```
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
