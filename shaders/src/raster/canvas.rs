//! The rasterised canvas: paint height and pigment concentrations per pixel.

use super::RasterGrid;

/// What [`super::rasterize`] makes of a complex: per pixel of `grid` (row-major, row 0 at the
/// top), the height of the paint column H (m) and the volume-weighted mean concentration of
/// each pigment channel component.
///
/// `height[i]` is the paint volume over pixel i divided by the pixel area, so
/// [`CanvasRaster::total_volume`] = Σ H × Δx Δy is the paint volume on the grid;
/// `volume_outside` is the paint that lies beyond the grid (lost from the image), and
/// `total_volume() + volume_outside = paint_volume` to rounding.
///
/// ```
/// use furrow_core::complex::Complex;
/// use furrow_shaders::raster::{RasterGrid, rasterize};
/// use glam::DVec3;
///
/// // One droplet of 1 mm³ in the middle of a 4 mm × 4 mm canvas.
/// let mut c = Complex::default();
/// c.particles.push(DVec3::new(2e-3, 2e-3, 0.0), DVec3::ZERO, 1e-6, 1000.0, 0.0, 0.0, 1e-3, 0);
/// let grid = RasterGrid::covering(0.0, 0.0, 4e-3, 4e-3, 32, 32).unwrap();
/// let r = rasterize(&c, None, &grid).unwrap();
/// assert!((r.total_volume() - 1e-9).abs() < 1e-9 * 1e-12);
/// assert_eq!(r.volume_outside, 0.0);
/// // The tallest column is at the centre, about the sphere's diameter 2 (3V/4π)^(1/3).
/// let d = 2.0 * (3e-9 / (4.0 * std::f64::consts::PI)).cbrt();
/// assert!((r.height_at(15, 15) - d).abs() < 0.1 * d);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CanvasRaster {
    /// The pixel grid.
    pub grid: RasterGrid,
    /// Paint height per pixel (m), row-major, row 0 at the top.
    pub height: Vec<f64>,
    /// Components per pixel in `pigment` (the channel's width; 0 without a channel).
    pub pigment_width: usize,
    /// Concentrations per pixel × `pigment_width` (pixel-major), averaged by paint volume in
    /// the column; 0 where there is no paint.
    pub pigment: Vec<f64>,
    /// Paint volume beyond the grid (m³): not in `height`.
    pub volume_outside: f64,
    /// Volume of all the paint rasterised (m³): Σ over elements of their volume (Eq. 4), plus
    /// m/ρ of each droplet.
    pub paint_volume: f64,
}

impl CanvasRaster {
    /// Paint volume on the grid, Σ H × Δx Δy (m³), summed in pixel order.
    pub fn total_volume(&self) -> f64 {
        self.height.iter().sum::<f64>() * self.grid.pixel_area()
    }

    /// Height of pixel (col, row) (m).
    pub fn height_at(&self, col: usize, row: usize) -> f64 {
        self.height[self.grid.index(col, row)]
    }

    /// Concentrations of pixel (col, row) (`pigment_width` values; empty without a channel).
    pub fn pigment_at(&self, col: usize, row: usize) -> &[f64] {
        let i = self.grid.index(col, row) * self.pigment_width;
        &self.pigment[i..i + self.pigment_width]
    }

    /// The largest height (m), 0 for a bare canvas.
    pub fn max_height(&self) -> f64 {
        self.height.iter().fold(0.0, |m, &h| m.max(h))
    }
}
