//! The per-pixel pieces of `docs/rendering.md` §3–§5 that are not Kubelka–Munk itself:
//! coverage, the Saunderson surface, the canvas weave, diffuse and specular factors.

use std::f64::consts::PI;

/// `smoothstep(e0, e1, x) = t²(3 − 2t)`, `t = clamp((x − e0)/(e1 − e0), 0, 1)` (GLSL/WGSL's).
pub fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Coverage α = smoothstep(0, h_c, h) of paint of thickness `h` (§3).
pub fn coverage(h: f64, coverage_height: f64) -> f64 {
    smoothstep(0.0, coverage_height, h)
}

/// Saunderson's surface correction of a body reflectance `r` (§3), with the coverage already
/// folded into `k1`, `k2` (`k1' = α k1`, `k2' = α k2`):
/// `ρ = (1 − k1)(1 − k2) R / (1 − k2 R) + (1 − w) k1`. `k1 = k2 = 0` returns `r` exactly.
///
/// ```
/// use furrow_core::render::surface::saunderson_body;
/// assert_eq!(saunderson_body(0.37, 0.0, 0.0, 1.0), 0.37);
/// // A dry surface scatters k1 diffusely, a wet one sends it into the highlight.
/// assert!(saunderson_body(0.37, 0.04, 0.6, 0.0) > saunderson_body(0.37, 0.04, 0.6, 1.0));
/// ```
pub fn saunderson_body(r: f64, k1: f64, k2: f64, wetness: f64) -> f64 {
    (1.0 - k1) * (1.0 - k2) * r / (1.0 - k2 * r) + (1.0 - wetness) * k1
}

/// Canvas weave height at (x, y) (§5):
/// `A · max(½(1 + sin u)|cos(v/2)|, ½(1 − sin u)|sin(v/2)|)`, `u = 2πx/P`, `v = 2πy/P`.
pub fn weave(x: f64, y: f64, period: f64, amplitude: f64) -> f64 {
    if amplitude == 0.0 {
        return 0.0;
    }
    let su = (2.0 * PI * x / period).sin();
    let half_v = PI * y / period;
    let along_y = 0.5 * (1.0 + su) * half_v.cos().abs();
    let along_x = 0.5 * (1.0 - su) * half_v.sin().abs();
    amplitude * along_y.max(along_x)
}

/// Diffuse factor `d = a + (1 − a) max(n·l, 0)/l_z` (§4), written as
/// `1 − (1 − a)(1 − max(n·l, 0)/l_z)` so that a flat pixel (n·l = l_z) gives exactly 1.
pub fn diffuse_factor(n_dot_l: f64, light_z: f64, ambient: f64) -> f64 {
    1.0 - (1.0 - ambient) * (1.0 - n_dot_l.max(0.0) / light_z)
}

/// Blinn–Phong specular intensity `s = w α k_s max(n·h, 0)^p` (§4); exactly 0 when dry, bare
/// or facing away from the half vector.
pub fn specular(n_dot_half: f64, wetness: f64, alpha: f64, strength: f64, exponent: f64) -> f64 {
    let scale = wetness * alpha * strength;
    if scale > 0.0 && n_dot_half > 0.0 {
        scale * n_dot_half.powf(exponent)
    } else {
        0.0
    }
}
