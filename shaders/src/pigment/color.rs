//! Reflectance spectra to colour (`docs/rendering.md` §2): CIE XYZ under an illuminant,
//! linear sRGB (IEC 61966-2-1, no chromatic adaptation), the sRGB transfer curve and 8/16-bit
//! quantisation, and the folded 3 × N RGB-weight matrix W the renderers use (`rgb = W · R`).
//! CIELAB is here for tests and reports (perceptual lightness and hue).

use super::spectrum::{BANDS, CIE_X, CIE_Y, CIE_Z, Illuminant, Spectrum};

/// XYZ → linear sRGB, the IEC 61966-2-1 matrix exactly as `docs/rendering.md` §2 gives it.
pub const XYZ_TO_LINEAR_SRGB: [[f64; 3]; 3] = [
    [3.2406, -1.5372, -0.4986],
    [-0.9689, 1.8758, 0.0415],
    [0.0557, -0.2040, 1.0570],
];

/// The 3 × N matrix taking a reflectance spectrum to XYZ under `ill`:
/// `W_XYZ[c][λ] = I(λ) c̄(λ) / Σ_λ I(λ) ȳ(λ)`, so a perfect white (R ≡ 1) has Y = 1.
pub fn xyz_weights(ill: Illuminant) -> [Spectrum; 3] {
    let spd = ill.spd();
    let norm: f64 = (0..BANDS).map(|i| spd[i] * CIE_Y[i]).sum();
    let row = |cmf: &Spectrum| -> Spectrum { std::array::from_fn(|i| spd[i] * cmf[i] / norm) };
    [row(&CIE_X), row(&CIE_Y), row(&CIE_Z)]
}

/// `W · R` for any 3 × N weight matrix (XYZ or RGB weights).
pub fn apply_weights(w: &[Spectrum; 3], r: &Spectrum) -> [f64; 3] {
    w.map(|row| row.iter().zip(r).map(|(a, b)| a * b).sum())
}

/// CIE XYZ of reflectance `r` under `ill`, normalised so a perfect white has Y = 1.
pub fn reflectance_to_xyz(r: &Spectrum, ill: Illuminant) -> [f64; 3] {
    apply_weights(&xyz_weights(ill), r)
}

/// Linear sRGB of an XYZ colour (no clamping, no adaptation).
pub fn xyz_to_linear_srgb(xyz: [f64; 3]) -> [f64; 3] {
    XYZ_TO_LINEAR_SRGB.map(|m| m[0] * xyz[0] + m[1] * xyz[1] + m[2] * xyz[2])
}

/// **The RGB weights** W (3 × [`BANDS`]): `rgb_linear = W · R` for a reflectance spectrum
/// R under illuminant `ill`. This is all a renderer needs to know about observers and
/// illuminants (`docs/rendering.md` §2); `W · 𝟙` is the colour of a perfect white.
pub fn rgb_weights(ill: Illuminant) -> [[f64; BANDS]; 3] {
    let xyz = xyz_weights(ill);
    XYZ_TO_LINEAR_SRGB
        .map(|m| std::array::from_fn(|i| m[0] * xyz[0][i] + m[1] * xyz[1][i] + m[2] * xyz[2][i]))
}

/// Linear sRGB of reflectance `r` under `ill` (`rgb_weights(ill) · r`).
pub fn reflectance_to_linear_srgb(r: &Spectrum, ill: Illuminant) -> [f64; 3] {
    apply_weights(&rgb_weights(ill), r)
}

/// The sRGB transfer curve: u clamped to [0, 1], then `12.92 u` for u ≤ 0.0031308, else
/// `1.055 u^(1/2.4) − 0.055`. NaN encodes as 0.
pub fn srgb_encode(u: f64) -> f64 {
    let u = if u.is_nan() { 0.0 } else { u.clamp(0.0, 1.0) };
    if u <= 0.0031308 {
        12.92 * u
    } else {
        1.055 * u.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear value to an 8-bit sRGB code: `round(255 · srgb_encode(u))`.
pub fn quantize_8(u: f64) -> u8 {
    (255.0 * srgb_encode(u)).round() as u8
}

/// Linear value to a 16-bit sRGB code: `round(65535 · srgb_encode(u))`.
pub fn quantize_16(u: f64) -> u16 {
    (65535.0 * srgb_encode(u)).round() as u16
}

/// XYZ of the perfect white under `ill` (Y = 1): the CIELAB reference white.
pub fn white_xyz(ill: Illuminant) -> [f64; 3] {
    reflectance_to_xyz(&[1.0; BANDS], ill)
}

/// Chromaticity (x, y) = (X, Y) / (X + Y + Z).
pub fn chromaticity(xyz: [f64; 3]) -> [f64; 2] {
    let sum = xyz[0] + xyz[1] + xyz[2];
    [xyz[0] / sum, xyz[1] / sum]
}

/// CIE 1976 L*a*b* of `xyz` relative to the reference white `white` (CIE 015:2018 §8.2.1).
pub fn xyz_to_lab(xyz: [f64; 3], white: [f64; 3]) -> [f64; 3] {
    const D: f64 = 6.0 / 29.0;
    let f = |t: f64| {
        if t > D * D * D {
            t.cbrt()
        } else {
            t / (3.0 * D * D) + 4.0 / 29.0
        }
    };
    let [fx, fy, fz] = [0, 1, 2].map(|c| f(xyz[c] / white[c]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// CIELAB of reflectance `r` under `ill`, against that illuminant's own white.
pub fn reflectance_to_lab(r: &Spectrum, ill: Illuminant) -> [f64; 3] {
    xyz_to_lab(reflectance_to_xyz(r, ill), white_xyz(ill))
}

/// CIELAB hue angle h_ab in degrees, [0, 360).
pub fn hue_deg(lab: [f64; 3]) -> f64 {
    lab[2].atan2(lab[1]).to_degrees().rem_euclid(360.0)
}

/// CIELAB chroma C*_ab = √(a*² + b*²).
pub fn chroma(lab: [f64; 3]) -> f64 {
    lab[1].hypot(lab[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perfect_white_has_unit_y_under_every_illuminant() {
        for ill in Illuminant::ALL {
            let y = white_xyz(ill)[1];
            assert!((y - 1.0).abs() < 1e-12, "{ill}: Y = {y}");
        }
    }

    #[test]
    fn d65_white_point_and_srgb_white() {
        let w = white_xyz(Illuminant::D65);
        let [x, y] = chromaticity(w);
        assert!(
            (x - 0.3127).abs() < 2e-3 && (y - 0.3290).abs() < 2e-3,
            "xy = ({x}, {y})"
        );
        let rgb = reflectance_to_linear_srgb(&[1.0; BANDS], Illuminant::D65);
        for c in rgb {
            assert!((c - 1.0).abs() < 1e-3, "D65 white → {rgb:?}");
        }
    }

    #[test]
    fn other_white_points_are_where_cie_puts_them() {
        // CIE 015:2018 Table T.3 (2°): D50 (0.3457, 0.3585), A (0.4476, 0.4074), E (1/3, 1/3).
        for (ill, x0, y0) in [
            (Illuminant::D50, 0.3457, 0.3585),
            (Illuminant::A, 0.4476, 0.4074),
            (Illuminant::E, 1.0 / 3.0, 1.0 / 3.0),
        ] {
            let [x, y] = chromaticity(white_xyz(ill));
            assert!(
                (x - x0).abs() < 2e-3 && (y - y0).abs() < 2e-3,
                "{ill}: ({x}, {y})"
            );
        }
    }

    #[test]
    fn rgb_weights_equal_matrix_times_xyz() {
        let r: Spectrum = std::array::from_fn(|i| 0.1 + 0.8 * (i as f64 / 35.0));
        for ill in Illuminant::ALL {
            let a = apply_weights(&rgb_weights(ill), &r);
            let b = xyz_to_linear_srgb(reflectance_to_xyz(&r, ill));
            for c in 0..3 {
                assert!((a[c] - b[c]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn encoding_matches_the_spec_piecewise_curve() {
        assert_eq!(srgb_encode(-1.0), 0.0);
        assert_eq!(srgb_encode(2.0), 1.0 * 1.055 - 0.055);
        assert_eq!(srgb_encode(0.002), 12.92 * 0.002);
        assert!((srgb_encode(0.5) - (1.055 * 0.5f64.powf(1.0 / 2.4) - 0.055)).abs() < 1e-15);
        // The two branches meet (to the precision of the standard's constants).
        let t = 0.0031308;
        assert!((12.92 * t - (1.055 * f64::powf(t, 1.0 / 2.4) - 0.055)).abs() < 1e-6);
        assert_eq!(quantize_8(0.0), 0);
        assert_eq!(quantize_8(1.0), 255);
        assert_eq!(quantize_8(0.5), 188); // srgb(0.5) = 0.7354 → 187.5 → 188
        assert_eq!(quantize_16(1.0), 65535);
        assert_eq!(quantize_16(f64::NAN), 0);
    }

    #[test]
    fn lab_of_white_is_100_0_0() {
        let lab = reflectance_to_lab(&[1.0; BANDS], Illuminant::A);
        assert!((lab[0] - 100.0).abs() < 1e-12 && chroma(lab) < 1e-12);
    }
}
