//! Two-constant Kubelka–Munk reflectance, per band (paper §9; `docs/rendering.md` §3).
//!
//! Everything here is one band at a time: callers loop over [`super::spectrum::BANDS`].
//! K and S are absorption and scattering coefficients (1/m); thicknesses are in metres.
//!
//! ```
//! use furrow_core::pigment::km;
//!
//! // An opaque layer shows its masstone R∞ whatever the ground.
//! let (k, s) = (2.0e3, 4.0e4);
//! let thick = km::layer_reflectance(k, s, 5e-3, 0.0);
//! assert!((thick - km::r_infinity(k, s)).abs() < 1e-12);
//! // A vanishing layer shows the ground.
//! assert_eq!(km::layer_reflectance(k, s, 0.0, 0.8), 0.8);
//! ```

/// Masstone reflectance R∞ = a − √(a² − 1), a = 1 + K/S, of an infinitely thick layer.
/// `s = 0` (no scatter) gives 0; `k = 0` gives 1.
pub fn r_infinity(k: f64, s: f64) -> f64 {
    if s <= 0.0 {
        return 0.0;
    }
    let a = 1.0 + k / s;
    // a − √(a²−1) = 1 / (a + √(a²−1)): no cancellation for large a.
    1.0 / (a + (a * a - 1.0).max(0.0).sqrt())
}

/// Reflectance of a layer of thickness `h` with coefficients `k`, `s` over a ground of
/// reflectance `ground` (Kubelka 1948):
/// `R = (1 − R_g (a − b coth β)) / (a − R_g + b coth β)`, `a = 1 + K/S`, `b = √(a²−1)`,
/// `β = b S h`, with the limits of `docs/rendering.md` §3 (h = 0, no scatter, β > 20).
pub fn layer_reflectance(k: f64, s: f64, h: f64, ground: f64) -> f64 {
    if h <= 0.0 || (k <= 0.0 && s <= 0.0) {
        return ground;
    }
    if s < 1e-9 * k.max(1.0) {
        // A clear, absorbing film: light crosses it twice.
        return ground * (-2.0 * k * h).exp();
    }
    let a = 1.0 + k / s;
    let b = (a * a - 1.0).max(0.0).sqrt();
    let beta = b * s * h;
    // b·coth β, with coth β = 1/β + β/3 + O(β³) where tanh loses digits (and b → 0 works).
    let b_coth = if beta > 20.0 {
        b
    } else if beta < 1e-4 {
        1.0 / (s * h) + b * beta / 3.0
    } else {
        b / beta.tanh()
    };
    (1.0 - ground * (a - b_coth)) / (a - ground + b_coth)
}
