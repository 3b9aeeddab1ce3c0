//! Smoothing a raster below the mesh resolution (docs/rendering.md §1).
//!
//! The raster of a Lagrangian complex is piecewise linear per element: a glob of tets shows
//! each tet's tent, and the shading's normals turn that into facets no paint has. The paint
//! surface is smooth below the meshing length scale h, so before shading, the height H and
//! the pigment volume H·c are blurred with a Gaussian of standard deviation σ (default h/2)
//! and c is recovered as (H·c)/H.
//!
//! The blur is a *scatter*: every pixel spreads its volume over the pixels within 3σ, with
//! weights normalised over those inside the grid, so Σ H (and Σ H·c) is unchanged to
//! rounding — the volume conservation of the raster survives. Separable (rows, then
//! columns), each row or column in parallel and in a fixed order: bit-identical for any
//! thread count.
//!
//! ```
//! use furrow_shaders::raster::{CanvasRaster, RasterGrid};
//!
//! let grid = RasterGrid::covering(0.0, 0.0, 1e-2, 1e-2, 32, 32).unwrap();
//! let mut height = vec![0.0; 32 * 32];
//! height[16 * 32 + 16] = 1e-3; // one spike
//! let pigment = vec![1.0; 32 * 32];
//! let r = CanvasRaster {
//!     grid, height, pigment_width: 1, pigment, volume_outside: 0.0, paint_volume: 0.0,
//! };
//! let s = r.smoothed(6e-4);
//! assert!((s.total_volume() - r.total_volume()).abs() < 1e-15 * r.total_volume().max(1.0));
//! assert!(s.height_at(16, 16) < 0.2e-3 && s.height_at(17, 16) > 0.0);
//! ```

use rayon::prelude::*;

use super::CanvasRaster;

/// The normalised 1-D Gaussian taps of standard deviation `sigma_px` pixels, out to 3σ.
fn taps(sigma_px: f64) -> Vec<f64> {
    let r = (3.0 * sigma_px).ceil() as usize;
    let w: Vec<f64> = (0..=2 * r)
        .map(|k| {
            let d = k as f64 - r as f64;
            (-0.5 * d * d / (sigma_px * sigma_px)).exp()
        })
        .collect();
    let sum: f64 = w.iter().sum();
    w.into_iter().map(|x| x / sum).collect()
}

/// Scatters each of `lines` (each `len` long, `count` of them, stride 1) along itself with
/// `taps`, renormalised at the ends so each line keeps its sum.
fn blur_lines(data: &[f64], len: usize, taps: &[f64]) -> Vec<f64> {
    let r = taps.len() / 2;
    let mut out = vec![0.0; data.len()];
    out.par_chunks_mut(len)
        .zip(data.par_chunks(len))
        .for_each(|(o, d)| {
            for (i, &v) in d.iter().enumerate() {
                if v == 0.0 {
                    continue;
                }
                let lo = i.saturating_sub(r);
                let hi = (i + r).min(len - 1);
                let k0 = lo + r - i;
                let w = &taps[k0..k0 + (hi - lo + 1)];
                let norm: f64 = w.iter().sum();
                for (oj, &wk) in o[lo..=hi].iter_mut().zip(w) {
                    *oj += v * wk / norm;
                }
            }
        });
    out
}

/// Transposes a `rows × cols` row-major array.
fn transpose(data: &[f64], rows: usize, cols: usize) -> Vec<f64> {
    let mut t = vec![0.0; data.len()];
    t.par_chunks_mut(rows).enumerate().for_each(|(c, col)| {
        for (r, x) in col.iter_mut().enumerate() {
            *x = data[r * cols + c];
        }
    });
    t
}

/// A 2-D separable scatter blur of one `rows × cols` field.
fn blur(field: &[f64], rows: usize, cols: usize, tx: &[f64], ty: &[f64]) -> Vec<f64> {
    let h = blur_lines(field, cols, tx);
    let t = transpose(&h, rows, cols);
    let v = blur_lines(&t, rows, ty);
    transpose(&v, cols, rows)
}

impl CanvasRaster {
    /// This raster blurred with a Gaussian of standard deviation `sigma` (m), conserving
    /// Σ H and Σ H·c (module docs). `sigma ≤ 0` (or below a tenth of a pixel) returns a
    /// copy.
    pub fn smoothed(&self, sigma: f64) -> CanvasRaster {
        let g = &self.grid;
        let (sx, sy) = (sigma / g.dx(), sigma / g.dy());
        if !(sx >= 0.1 && sy >= 0.1) {
            return self.clone();
        }
        let (rows, cols, p) = (g.rows, g.cols, self.pigment_width);
        let (tx, ty) = (taps(sx), taps(sy));
        let height = blur(&self.height, rows, cols, &tx, &ty);
        let mut pigment = vec![0.0; self.pigment.len()];
        for k in 0..p {
            let hc: Vec<f64> = (0..rows * cols)
                .map(|i| self.height[i] * self.pigment[i * p + k])
                .collect();
            let b = blur(&hc, rows, cols, &tx, &ty);
            for i in 0..rows * cols {
                if height[i] > 0.0 {
                    pigment[i * p + k] = (b[i] / height[i]).max(0.0);
                }
            }
        }
        CanvasRaster {
            grid: *g,
            height,
            pigment_width: p,
            pigment,
            volume_outside: self.volume_outside,
            paint_volume: self.paint_volume,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::RasterGrid;
    use super::*;

    fn raster(cols: usize, rows: usize) -> CanvasRaster {
        let grid =
            RasterGrid::covering(0.0, 0.0, cols as f64 * 1e-4, rows as f64 * 1e-4, cols, rows)
                .unwrap();
        let n = cols * rows;
        // A lumpy field with two pigments, paint touching the borders.
        let height: Vec<f64> = (0..n)
            .map(|i| {
                let (c, r) = ((i % cols) as f64, (i / cols) as f64);
                if (c + r) as usize % 7 == 0 {
                    0.0
                } else {
                    1e-4 * (1.0 + (0.3 * c).sin() * (0.2 * r).cos())
                }
            })
            .collect();
        let pigment: Vec<f64> = (0..n).flat_map(|i| [(i % 3) as f64, 1.0]).collect();
        CanvasRaster {
            grid,
            height,
            pigment_width: 2,
            pigment,
            volume_outside: 0.0,
            paint_volume: 0.0,
        }
    }

    #[test]
    fn blur_conserves_paint_and_pigment_volume() {
        let r = raster(37, 23);
        let s = r.smoothed(3e-4);
        let v0 = r.total_volume();
        assert!((s.total_volume() - v0).abs() < 1e-13 * v0);
        for k in 0..2 {
            let pv = |x: &CanvasRaster| -> f64 {
                (0..x.height.len())
                    .map(|i| x.height[i] * x.pigment[i * 2 + k])
                    .sum()
            };
            assert!((pv(&s) - pv(&r)).abs() < 1e-13 * pv(&r));
        }
        // A uniform concentration stays uniform where there is paint.
        assert!(
            s.pigment
                .chunks(2)
                .all(|c| c[1] == 0.0 || (c[1] - 1.0).abs() < 1e-12)
        );
    }

    #[test]
    fn blur_is_the_same_for_one_and_two_threads() {
        let r = raster(64, 40);
        let run = |n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
                .install(|| r.smoothed(2.5e-4))
        };
        let (a, b) = (run(1), run(2));
        assert_eq!(a.height, b.height);
        assert_eq!(a.pigment, b.pigment);
    }

    #[test]
    fn zero_sigma_is_the_identity() {
        let r = raster(8, 8);
        let s = r.smoothed(0.0);
        assert_eq!(s.height, r.height);
    }
}
