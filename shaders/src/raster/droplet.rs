//! A droplet (an isolated particle) seen along z: a sphere of the particle's volume m/ρ.
//!
//! The column of a sphere of radius r at distance d from its centre is `2√(r² − d²)`. It is
//! laid as a piecewise-linear interpolant on a fixed polar mesh (rings at
//! [`RINGS`] × r, [`SECTORS`] sectors), so a droplet smaller than a pixel still lands exactly
//! (the footprints are clipped like any other) and the rasteriser rescales it to m/ρ.
//!
//! ```
//! use furrow_shaders::raster::droplet::droplet_footprints;
//! use glam::DVec3;
//!
//! let fp = droplet_footprints(DVec3::ZERO, 1e-9);
//! // The polygonal interpolant holds a little less than the sphere; the rescale fixes that.
//! let v: f64 = fp.iter().map(|f| f.volume()).sum();
//! assert!(v < 1e-9 && v > 0.9e-9);
//! ```

use std::f64::consts::PI;

use glam::DVec3;

use super::footprint::Footprint;

/// Ring radii as fractions of the sphere radius (the last is the rim).
pub const RINGS: [f64; 4] = [0.5, 0.8, 0.95, 1.0];
/// Sectors around the centre.
pub const SECTORS: usize = 16;

/// Footprints of a sphere of volume `volume` (m³) centred over `centre` (m).
pub fn droplet_footprints(centre: DVec3, volume: f64) -> Vec<Footprint> {
    let r = (3.0 * volume / (4.0 * PI)).cbrt();
    let col = |frac: f64| 2.0 * r * (1.0 - frac * frac).max(0.0).sqrt();
    let at = |frac: f64, k: usize| {
        let a = 2.0 * PI * (k % SECTORS) as f64 / SECTORS as f64;
        [centre.x + frac * r * a.cos(), centre.y + frac * r * a.sin()]
    };
    let c = [centre.x, centre.y];
    let mut out = Vec::with_capacity(SECTORS * (2 * RINGS.len() - 1));
    for k in 0..SECTORS {
        out.push(Footprint {
            p: [c, at(RINGS[0], k), at(RINGS[0], k + 1)],
            f: [2.0 * r, col(RINGS[0]), col(RINGS[0])],
        });
        for w in RINGS.windows(2) {
            let (fi, fo) = (col(w[0]), col(w[1]));
            let (i0, i1, o0, o1) = (at(w[0], k), at(w[0], k + 1), at(w[1], k), at(w[1], k + 1));
            out.push(Footprint {
                p: [i0, o0, o1],
                f: [fi, fo, fo],
            });
            out.push(Footprint {
                p: [i0, o1, i1],
                f: [fi, fo, fi],
            });
        }
    }
    out
}
