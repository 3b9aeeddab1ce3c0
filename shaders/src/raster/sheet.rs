//! A free triangle (a sheet of thickness λ) seen along z.
//!
//! The sheet's volume is the W-consistent one of Eq. 4: each vertex n holds `λ_n · A/3` of
//! it, so `V = A · mean(λ)` with A the triangle's true area (what
//! [`furrow_core::complex::ControlVolumes`] gives its DOF, `A_f λ̄_f`). Seen from above, a slab of
//! normal thickness λ tilted to unit normal n has the vertical column `λ / |n_z|` over its
//! projected triangle: the footprint carries the corner thicknesses λ_i, and the rasteriser's
//! rescale to V supplies the `1/|n_z| = A / A_proj` factor.
//!
//! A nearly vertical sheet would concentrate its volume on a sliver. Inside a tiled sheet
//! `λ/|n_z|` over the projected triangles is exact however steep the sheet (the neighbours
//! tile the plane), so the footprint changes only when the widening of the true footprint by
//! the thickness, `λ̄ |n_xy|`, exceeds [`EDGE_ON`] times the projected triangle's own width
//! `2 A_proj / e_max` (for λ̄ ≈ half the spacing: tilts beyond about 80°). The sheet is then
//! laid as a [`strip`] of width `λ̄ |n_xy|` along its longest projected edge, through the
//! projected centroid, of uniform column: its column is bounded by about its own height.
//!
//! ```
//! use furrow_shaders::raster::sheet::sheet_footprints;
//! use glam::DVec3;
//!
//! // A right triangle of legs 1 cm tilted 60° about x, 1 mm thick: V = A λ.
//! let (s, c) = (60f64.to_radians().sin(), 60f64.to_radians().cos());
//! let x = [DVec3::ZERO, DVec3::new(0.01, 0.0, 0.0), DVec3::new(0.0, 0.01 * c, 0.01 * s)];
//! let (v, fp) = sheet_footprints(x, [1e-3; 3]);
//! assert!((v - 0.5e-4 * 1e-3).abs() < 1e-20);
//! // The footprint is the projected triangle with the corner thicknesses; the rescale to V
//! // makes its column λ / cos 60° = 2 mm.
//! let raw: f64 = fp.iter().map(|f| f.volume()).sum();
//! assert!((v / raw - 2.0).abs() < 1e-12);
//! ```

use glam::DVec3;

use super::footprint::{Footprint, strip};

/// How many times wider than the projected triangle the thickness must spread it before a
/// sheet is laid as a strip (see the module docs).
pub const EDGE_ON: f64 = 4.0;

/// The sheet volume `A · mean(λ)` (m³) and its footprints, for corner positions `x` (m) and
/// thicknesses `lambda` (m).
pub fn sheet_footprints(x: [DVec3; 3], lambda: [f64; 3]) -> (f64, Vec<Footprint>) {
    let n3 = (x[1] - x[0]).cross(x[2] - x[0]);
    let area = 0.5 * n3.length();
    let mean = (lambda[0] + lambda[1] + lambda[2]) / 3.0;
    let volume = area * mean;
    let p = x.map(|v| [v.x, v.y]);
    let tri = Footprint { p, f: lambda };
    let proj = tri.area();
    // Longest projected edge (k, k+1).
    let len = |a: [f64; 2], b: [f64; 2]| ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    let (k, e_max) = (0..3)
        .map(|k| (k, len(p[k], p[(k + 1) % 3])))
        .fold((0, -1.0), |best, e| if e.1 > best.1 { e } else { best });
    let nz = if area > 0.0 {
        (proj / area).min(1.0)
    } else {
        1.0
    };
    let widening = mean * (1.0 - nz * nz).max(0.0).sqrt();
    let width = if e_max > 0.0 { 2.0 * proj / e_max } else { 0.0 };
    if widening <= EDGE_ON * width {
        return (volume, vec![tri]);
    }
    // Edge-on: a strip along the longest projected edge, moved to the centroid.
    let (a, b) = (k, (k + 1) % 3);
    let c = [
        (p[0][0] + p[1][0] + p[2][0]) / 3.0,
        (p[0][1] + p[1][1] + p[2][1]) / 3.0,
    ];
    let m = [0.5 * (p[a][0] + p[b][0]), 0.5 * (p[a][1] + p[b][1])];
    let shift = [c[0] - m[0], c[1] - m[1]];
    let at = |q: [f64; 2]| [q[0] + shift[0], q[1] + shift[1]];
    (
        volume,
        strip(at(p[a]), at(p[b]), widening, mean, mean).to_vec(),
    )
}
