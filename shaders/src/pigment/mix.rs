//! Spectral mixing and layering, per band (`docs/rendering.md` §3; paper §9): two-constant
//! Kubelka–Munk mixing of unnormalised concentrations, masstone R∞, a finite layer over a
//! ground (Kubelka 1948) and the Saunderson (1942) surface.

use super::km;
use super::spectrum::{BANDS, Spectrum};

/// Two-constant KM mix: `K = Σ c_i K_i`, `S = Σ c_i S_i`. Concentrations are the stroke
/// format's unnormalised per-particle channels (c = 1 is the pigment as tabulated, so a
/// channel vector of 1 + 1 is a denser paint than 0.5 + 0.5 but the same colour in masstone).
/// Extra concentrations beyond the tables (or tables beyond the concentrations) are ignored.
pub fn mix_ks(c: &[f64], k: &[Spectrum], s: &[Spectrum]) -> (Spectrum, Spectrum) {
    let mut km = [0.0; BANDS];
    let mut sm = [0.0; BANDS];
    for ((ci, ki), si) in c.iter().zip(k).zip(s) {
        for b in 0..BANDS {
            km[b] += ci * ki[b];
            sm[b] += ci * si[b];
        }
    }
    (km, sm)
}

/// Masstone R∞(λ) of a mix (an opaque layer).
pub fn masstone(k: &Spectrum, s: &Spectrum) -> Spectrum {
    std::array::from_fn(|b| km::r_infinity(k[b], s[b]))
}

/// Reflectance of a layer of thickness `h` (m) over `ground` (Kubelka 1948, finite
/// thickness, with the limits of `docs/rendering.md` §3).
pub fn layer(k: &Spectrum, s: &Spectrum, h: f64, ground: &Spectrum) -> Spectrum {
    std::array::from_fn(|b| km::layer_reflectance(k[b], s[b], h, ground[b]))
}

/// The paint surface of `docs/rendering.md` §3 and its defaults (§6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// External (Fresnel) reflectance of the binder, default 0.04 (n = 1.5).
    pub k1: f64,
    /// Internal diffuse reflectance at the surface, default 0.6.
    pub k2: f64,
    /// Thickness (m) at which the paint fully covers the canvas, default 5 µm.
    pub coverage_height: f64,
}

impl Default for Surface {
    fn default() -> Self {
        Surface {
            k1: 0.04,
            k2: 0.6,
            coverage_height: 5e-6,
        }
    }
}

impl Surface {
    /// Diffuse body reflectance ρ(λ) of body reflectance `r` under a layer `h` thick with
    /// wetness `w` ∈ [0, 1]: coverage α = smoothstep(0, h_c, h), then
    /// [`km::saunderson_body`] with k1' = α k1, k2' = α k2. h = 0 gives ρ = r exactly.
    pub fn body(&self, r: &Spectrum, h: f64, wetness: f64) -> Spectrum {
        let alpha = km::coverage(h, self.coverage_height);
        let (k1p, k2p) = (alpha * self.k1, alpha * self.k2);
        std::array::from_fn(|b| km::saunderson_body(r[b], k1p, k2p, wetness))
    }
}

/// The whole per-pixel body of `docs/rendering.md` §3: mix, layer over the ground, surface.
pub fn paint_reflectance(
    c: &[f64],
    k: &[Spectrum],
    s: &[Spectrum],
    h: f64,
    ground: &Spectrum,
    surface: &Surface,
    wetness: f64,
) -> Spectrum {
    let (km, sm) = mix_ks(c, k, s);
    surface.body(&layer(&km, &sm, h, ground), h, wetness)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saunderson_forms_agree_and_invert() {
        for r in [0.0, 0.05, 0.3, 0.7, 0.95] {
            let (k1, k2) = (0.04, 0.6);
            // Matte body form (w = 0) is the measured form.
            let m = km::saunderson_measured(r, k1, k2);
            assert!((km::saunderson_body(r, k1, k2, 0.0) - m).abs() < 1e-15);
            // Wet: the specular k1 leaves the diffuse part.
            assert!((km::saunderson_body(r, k1, k2, 1.0) - (m - k1)).abs() < 1e-15);
            assert!((km::saunderson_inverse(m, k1, k2) - r).abs() < 1e-13);
        }
        // k1 = k2 = 0 is no interface at all.
        assert_eq!(km::saunderson_measured(0.42, 0.0, 0.0), 0.42);
    }

    #[test]
    fn bare_canvas_is_the_ground_exactly() {
        let g: Spectrum = std::array::from_fn(|i| 0.5 + 0.01 * i as f64);
        let k = [[1e4; BANDS]];
        let s = [[1e5; BANDS]];
        let rho = paint_reflectance(&[1.0], &k, &s, 0.0, &g, &Surface::default(), 0.3);
        assert_eq!(rho, g);
    }

    #[test]
    fn coverage_ramp_is_smoothstep() {
        assert_eq!(km::coverage(0.0, 5e-6), 0.0);
        assert_eq!(km::coverage(5e-6, 5e-6), 1.0);
        assert!((km::coverage(2.5e-6, 5e-6) - 0.5).abs() < 1e-15);
        assert_eq!(km::coverage(1e-9, 0.0), 1.0);
    }

    #[test]
    fn mixing_is_linear_in_concentrations() {
        let k = [[1.0; BANDS], [3.0; BANDS]];
        let s = [[10.0; BANDS], [20.0; BANDS]];
        let (km_, sm) = mix_ks(&[0.5, 2.0], &k, &s);
        assert_eq!(km_[7], 6.5);
        assert_eq!(sm[7], 45.0);
        // Scaling all concentrations keeps the masstone.
        let (k2, s2) = mix_ks(&[1.0, 4.0], &k, &s);
        let (a, b) = (masstone(&km_, &sm), masstone(&k2, &s2));
        assert!((a[3] - b[3]).abs() < 1e-15);
    }
}
