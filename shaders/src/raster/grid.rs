//! The raster grid: a rectangle of the canvas plane cut into `cols × rows` equal pixels, the
//! same grid as the image (docs/rendering.md §1).
//!
//! Pixel (col, row) covers `[x0 + col·Δx, x0 + (col+1)·Δx] × [y1 − (row+1)·Δy, y1 − row·Δy]`
//! with `Δx = (x1 − x0)/cols`, `Δy = (y1 − y0)/rows`: row 0 is the top (largest y), so the
//! canvas reads as seen from +z, x to the right and y up. Lengths in metres.

use super::RasterError;

/// `cols × rows` pixels over the canvas rectangle `[x0, x1] × [y0, y1]` (m).
///
/// The constructors check the values (`cols, rows ≥ 1`, finite corners, `x1 > x0`,
/// `y1 > y0`); [`RasterGrid::validate`] repeats the check for a grid built field by field.
///
/// ```
/// use furrow_shaders::raster::RasterGrid;
///
/// // 4 × 2 pixels of 1 cm over an 4 cm × 2 cm canvas.
/// let g = RasterGrid::covering(0.0, 0.0, 0.04, 0.02, 4, 2).unwrap();
/// assert_eq!((g.dx(), g.dy()), (0.01, 0.01));
/// // Row 0 is the top: its pixels span y ∈ [0.01, 0.02].
/// let (lo, hi) = g.pixel_rect(3, 0);
/// let near = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() + (a[1] - b[1]).abs() < 1e-15;
/// assert!(near(lo, [0.03, 0.01]) && near(hi, [0.04, 0.02]));
/// // A grid from a pixel size rounds the pixel count up and keeps the pixels square.
/// let h = RasterGrid::with_pixel_size(0.0, 0.0, 0.041, 0.02, 0.01).unwrap();
/// assert_eq!((h.cols, h.rows), (5, 2));
/// assert!((h.x1 - 0.05).abs() < 1e-15);
/// assert!(RasterGrid::covering(0.0, 0.0, 0.0, 1.0, 4, 4).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterGrid {
    /// Pixels per row (along x).
    pub cols: usize,
    /// Pixel rows (along −y; row 0 at y1).
    pub rows: usize,
    /// Left edge (m).
    pub x0: f64,
    /// Bottom edge (m).
    pub y0: f64,
    /// Right edge (m).
    pub x1: f64,
    /// Top edge (m).
    pub y1: f64,
}

impl RasterGrid {
    /// `cols × rows` pixels exactly covering `[x0, x1] × [y0, y1]`.
    pub fn covering(
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        cols: usize,
        rows: usize,
    ) -> Result<Self, RasterError> {
        let g = RasterGrid {
            cols,
            rows,
            x0,
            y0,
            x1,
            y1,
        };
        g.validate()?;
        Ok(g)
    }

    /// Square pixels of side `pixel` (m) from the corner `(x0, y0)`, enough of them to cover
    /// `[x0, x1] × [y0, y1]`: `cols = ⌈(x1 − x0)/pixel⌉`, likewise rows, and the far edges
    /// moved out to `x0 + cols·pixel`, `y0 + rows·pixel`.
    pub fn with_pixel_size(
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        pixel: f64,
    ) -> Result<Self, RasterError> {
        if !(pixel > 0.0 && pixel.is_finite()) {
            return Err(RasterError::Grid(format!(
                "the pixel size must be positive and finite, got {pixel}"
            )));
        }
        // Checks the rectangle before the counts are derived from it.
        Self::covering(x0, y0, x1, y1, 1, 1)?;
        let count = |len: f64| {
            let n = (len / pixel * (1.0 - 1e-12)).ceil().max(1.0);
            if n > 1e9 {
                Err(RasterError::Grid(format!(
                    "{len} m at pixel size {pixel} m needs {n:e} pixels per side (at most 1e9)"
                )))
            } else {
                Ok(n as usize)
            }
        };
        let (cols, rows) = (count(x1 - x0)?, count(y1 - y0)?);
        Self::covering(
            x0,
            y0,
            x0 + cols as f64 * pixel,
            y0 + rows as f64 * pixel,
            cols,
            rows,
        )
    }

    /// Checks `cols, rows ≥ 1`, finite corners, `x1 > x0`, `y1 > y0`.
    pub fn validate(&self) -> Result<(), RasterError> {
        if self.cols == 0 || self.rows == 0 {
            return Err(RasterError::Grid(format!(
                "needs at least one pixel per side, got {} × {}",
                self.cols, self.rows
            )));
        }
        let corners = [self.x0, self.y0, self.x1, self.y1];
        if !corners.iter().all(|v| v.is_finite()) {
            return Err(RasterError::Grid(format!(
                "corners must be finite, got {corners:?}"
            )));
        }
        if !(self.x1 > self.x0 && self.y1 > self.y0) {
            return Err(RasterError::Grid(format!(
                "needs x1 > x0 and y1 > y0, got [{}, {}] × [{}, {}]",
                self.x0, self.x1, self.y0, self.y1
            )));
        }
        if !(self.dx() > 0.0 && self.dy() > 0.0) {
            return Err(RasterError::Grid(
                "pixels are too small to represent".into(),
            ));
        }
        Ok(())
    }

    /// Pixel width Δx (m).
    pub fn dx(&self) -> f64 {
        (self.x1 - self.x0) / self.cols as f64
    }

    /// Pixel height Δy (m).
    pub fn dy(&self) -> f64 {
        (self.y1 - self.y0) / self.rows as f64
    }

    /// Pixel area Δx·Δy (m²).
    pub fn pixel_area(&self) -> f64 {
        self.dx() * self.dy()
    }

    /// Number of pixels.
    pub fn len(&self) -> usize {
        self.cols * self.rows
    }

    /// Whether the grid has no pixels (never, for a valid grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row-major index of pixel (col, row).
    #[inline]
    pub fn index(&self, col: usize, row: usize) -> usize {
        row * self.cols + col
    }

    /// The canvas rectangle `([xmin, ymin], [xmax, ymax])` of pixel (col, row) (m).
    pub fn pixel_rect(&self, col: usize, row: usize) -> ([f64; 2], [f64; 2]) {
        let (dx, dy) = (self.dx(), self.dy());
        (
            [self.x0 + col as f64 * dx, self.y1 - (row + 1) as f64 * dy],
            [self.x0 + (col + 1) as f64 * dx, self.y1 - row as f64 * dy],
        )
    }

    /// The centre of pixel (col, row) on the canvas (m).
    pub fn pixel_center(&self, col: usize, row: usize) -> [f64; 2] {
        [
            self.x0 + (col as f64 + 0.5) * self.dx(),
            self.y1 - (row as f64 + 0.5) * self.dy(),
        ]
    }

    /// Canvas point (m) → grid coordinates `(u, v)`: `u = (x − x0)/Δx` to the right,
    /// `v = (y1 − y)/Δy` down, so pixel (col, row) is the unit square `[col, col+1] ×
    /// [row, row+1]`.
    #[inline]
    pub fn to_grid(&self, p: [f64; 2]) -> [f64; 2] {
        [(p[0] - self.x0) / self.dx(), (self.y1 - p[1]) / self.dy()]
    }
}
