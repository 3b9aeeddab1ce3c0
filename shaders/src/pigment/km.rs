//! Two-constant Kubelka–Munk reflectance, per band (paper §9; `docs/rendering.md` §3).
//!
//! Everything here is one band at a time: callers loop over [`super::spectrum::BANDS`].
//! K and S are absorption and scattering coefficients (1/m); thicknesses are in metres.
//!
//! ```
//! use furrow_shaders::pigment::km;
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

/// `smoothstep(e0, e1, x) = t²(3 − 2t)`, `t = clamp((x − e0)/(e1 − e0), 0, 1)`
/// (`docs/rendering.md` §3, the coverage ramp).
pub fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Paint coverage `α = smoothstep(0, h_c, h)` of a layer of thickness `h` (m): 0 on bare
/// canvas, 1 once the layer is `h_c` thick. `h_c ≤ 0` means a step at h = 0.
pub fn coverage(h: f64, h_c: f64) -> f64 {
    if h_c <= 0.0 {
        return if h > 0.0 { 1.0 } else { 0.0 };
    }
    smoothstep(0.0, h_c, h)
}

/// Saunderson (1942) correction, the full measured-reflectance form: the reflectance a
/// spectrophotometer sees from a body of internal reflectance `r` behind an interface with
/// external (specular) reflectance `k1` and internal diffuse reflectance `k2`:
/// `R_m = k1 + (1 − k1)(1 − k2) r / (1 − k2 r)`.
pub fn saunderson_measured(r: f64, k1: f64, k2: f64) -> f64 {
    k1 + (1.0 - k1) * (1.0 - k2) * r / (1.0 - k2 * r)
}

/// The inverse of [`saunderson_measured`]: the internal reflectance `r` behind a measured
/// `r_m`, `r = (r_m − k1) / ((1 − k1)(1 − k2) + k2 (r_m − k1))`. Measured tables are
/// reduced to KM with this before `K/S = (1 − r)²/(2r)`.
pub fn saunderson_inverse(r_m: f64, k1: f64, k2: f64) -> f64 {
    let d = r_m - k1;
    d / ((1.0 - k1) * (1.0 - k2) + k2 * d)
}

/// The diffuse body reflectance of `docs/rendering.md` §3 (Saunderson 1942, with the
/// specular part k1' split by wetness `w`): with `k1' = α k1`, `k2' = α k2`,
/// `ρ = (1 − k1')(1 − k2') R / (1 − k2' R) + (1 − w) k1'`. A wet surface (w = 1) sends k1'
/// into the specular lobe; a matte one (w = 0) scatters it diffusely, which is then exactly
/// [`saunderson_measured`] with k1', k2'. α = 0 (bare canvas) gives ρ = R.
pub fn saunderson_body(r: f64, k1p: f64, k2p: f64, wetness: f64) -> f64 {
    (1.0 - k1p) * (1.0 - k2p) * r / (1.0 - k2p * r) + (1.0 - wetness) * k1p
}

/// K/S of a masstone reflectance, the inverse of [`r_infinity`]: `K/S = (1 − R∞)² / (2 R∞)`.
pub fn k_over_s(r_inf: f64) -> f64 {
    (1.0 - r_inf) * (1.0 - r_inf) / (2.0 * r_inf)
}
