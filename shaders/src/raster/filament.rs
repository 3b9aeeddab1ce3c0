//! A free segment (a filament of diameter λ) seen along z.
//!
//! Its volume is the W-consistent one of Eq. 4: each end n holds `(π/4) λ_n² · L/2`, so
//! `V = L · (π/4) · mean(λ²)` (the DOF volume of [`furrow_core::complex::ControlVolumes`]). Seen
//! from above it is a [`strip`] of width mean(λ) along the projected segment, with a column
//! proportional to the local cross-section λ², linear from end to end; the rasteriser rescales
//! it to V (which also supplies the `L / L_proj` of a tilted filament). A filament seen
//! end-on is lengthened to a square of side λ about its projected midpoint, so it never
//! collapses to a point.
//!
//! ```
//! use furrow_shaders::raster::filament::filament_footprints;
//! use glam::DVec3;
//!
//! // 1 cm of 1 mm filament along x: V = π/4 · 1e-6 · 1e-2.
//! let (v, fp) = filament_footprints([DVec3::ZERO, DVec3::new(0.01, 0.0, 0.0)], [1e-3; 2]);
//! assert!((v - std::f64::consts::FRAC_PI_4 * 1e-8).abs() < 1e-22);
//! assert_eq!(fp.len(), 2);
//! ```

use std::f64::consts::FRAC_PI_4;

use glam::DVec3;

use super::footprint::{Footprint, strip};

/// The filament volume `L (π/4) mean(λ²)` (m³) and its footprints, for end positions `x` (m)
/// and diameters `lambda` (m).
pub fn filament_footprints(x: [DVec3; 2], lambda: [f64; 2]) -> (f64, Vec<Footprint>) {
    let len = (x[1] - x[0]).length();
    let q = lambda.map(|l| l * l);
    let volume = len * FRAC_PI_4 * 0.5 * (q[0] + q[1]);
    let width = 0.5 * (lambda[0] + lambda[1]);
    let fp = strip([x[0].x, x[0].y], [x[1].x, x[1].y], width, q[0], q[1]);
    (volume, fp.to_vec())
}
