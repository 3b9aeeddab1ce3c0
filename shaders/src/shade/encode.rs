//! Linear sRGB to encoded sRGB, 8 and 16 bits (`docs/rendering.md` §2).

use super::LinearImage;

pub use crate::pigment::color::{quantize_8 as srgb8, quantize_16 as srgb16, srgb_encode};

impl LinearImage {
    /// Interleaved 8-bit sRGB, row 0 first (`cols · rows · 3` bytes, PNG order).
    pub fn to_srgb8(&self) -> Vec<u8> {
        self.rgb.iter().flatten().map(|&u| srgb8(u)).collect()
    }

    /// Interleaved 16-bit sRGB, row 0 first (`cols · rows · 3` samples).
    pub fn to_srgb16(&self) -> Vec<u16> {
        self.rgb.iter().flatten().map(|&u| srgb16(u)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transfer_function_endpoints_and_knee() {
        assert_eq!(srgb8(0.0), 0);
        assert_eq!(srgb8(1.0), 255);
        assert_eq!(srgb16(1.0), 65535);
        assert_eq!(srgb8(-3.0), 0);
        assert_eq!(srgb8(7.0), 255);
        assert_eq!(srgb8(f64::NAN), 0);
        // The two branches meet at the knee (continuity to ~1e-7).
        let k: f64 = 0.0031308;
        assert!((12.92 * k - (1.055 * k.powf(1.0 / 2.4) - 0.055)).abs() < 1e-6);
        // Middle grey 0.18 is sRGB 118 (the well-known value).
        assert_eq!(srgb8(0.18), 118);
        assert_eq!(srgb8(0.5), 188);
    }
}
