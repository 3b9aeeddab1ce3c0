//! The per-pixel pieces of `docs/rendering.md` §3–§5 that are not Kubelka–Munk itself:
//! coverage, the Saunderson surface, the canvas weave, diffuse and specular factors.

use std::f64::consts::PI;

// Coverage and the Saunderson body reflectance (§3) are the pigment module's, so the CPU
// renderer and the pigment tests use one definition.
pub use crate::pigment::km::{coverage, saunderson_body, smoothstep};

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
