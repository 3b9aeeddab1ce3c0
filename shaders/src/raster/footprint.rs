//! The one shape every element is turned into: a triangle of the canvas plane over which the
//! paint column thickness varies linearly.
//!
//! Tets, sheets, filaments and droplets each become a few [`Footprint`]s whose column
//! thickness, integrated over the plane, is the element's volume (the rasteriser rescales
//! them so that this holds to rounding). Lengths in metres: `p` on the canvas, `f` the
//! vertical extent of paint above each corner.
//!
//! ```
//! use furrow_shaders::raster::footprint::{Footprint, strip};
//!
//! // A tent of height 2 mm over a 1 cm² right triangle holds A·mean(f) = 0.5e-4 · 2e-3 / 3.
//! let t = Footprint { p: [[0.0, 0.0], [0.01, 0.0], [0.0, 0.01]], f: [2e-3, 0.0, 0.0] };
//! assert!((t.volume() - 0.5e-4 * 2e-3 / 3.0).abs() < 1e-20);
//! // A strip 1 cm long, 1 mm wide, 1 mm thick holds 1e-8 m³.
//! let s = strip([0.0, 0.0], [0.01, 0.0], 1e-3, 1e-3, 1e-3);
//! let v: f64 = s.iter().map(|t| t.volume()).sum();
//! assert!((v - 1e-8).abs() < 1e-22);
//! ```

/// A canvas triangle `p` (m) with the paint column thickness `f` (m) at its corners, linear
/// in between.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    /// Corners on the canvas (m).
    pub p: [[f64; 2]; 3],
    /// Column thickness at each corner (m).
    pub f: [f64; 3],
}

impl Footprint {
    /// Unsigned area on the canvas (m²).
    pub fn area(&self) -> f64 {
        let [a, b, c] = self.p;
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs()
    }

    /// Paint volume `∫ f dA = area × mean(f)` (m³).
    pub fn volume(&self) -> f64 {
        self.area() * (self.f[0] + self.f[1] + self.f[2]) / 3.0
    }
}

/// A rectangle of width `width` (m) centred on the canvas segment a → b, as two footprints,
/// with the column thickness going linearly from `fa` at the a end to `fb` at the b end.
///
/// A segment shorter than `width` (a filament or sheet seen end-on) is lengthened about its
/// midpoint to `width`, so the footprint never collapses; a zero-length one is laid along x.
pub fn strip(a: [f64; 2], b: [f64; 2], width: f64, fa: f64, fb: f64) -> [Footprint; 2] {
    let (mut d, len) = {
        let d = [b[0] - a[0], b[1] - a[1]];
        let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if l > 0.0 {
            ([d[0] / l, d[1] / l], l)
        } else {
            ([1.0, 0.0], 0.0)
        }
    };
    let half = 0.5 * len.max(width);
    let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
    let n = [-d[1] * 0.5 * width, d[0] * 0.5 * width];
    d = [d[0] * half, d[1] * half];
    let a0 = [mid[0] - d[0] - n[0], mid[1] - d[1] - n[1]];
    let a1 = [mid[0] - d[0] + n[0], mid[1] - d[1] + n[1]];
    let b0 = [mid[0] + d[0] - n[0], mid[1] + d[1] - n[1]];
    let b1 = [mid[0] + d[0] + n[0], mid[1] + d[1] + n[1]];
    [
        Footprint {
            p: [a0, b0, b1],
            f: [fa, fb, fb],
        },
        Footprint {
            p: [a0, b1, a1],
            f: [fa, fb, fa],
        },
    ]
}
