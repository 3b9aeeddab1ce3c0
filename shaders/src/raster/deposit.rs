//! Depositing footprints on the pixel grid, exactly: each pixel receives the integral of each
//! footprint's linear column over the pixel ∩ triangle.
//!
//! Work is in grid coordinates (`u` right, `v` down, pixel (col, row) the unit square at
//! (col, row), [`super::RasterGrid::to_grid`]), where the integral of a column (m) over a
//! pixel is directly that pixel's height contribution (m). Per row a triangle is clipped to
//! the row's slab; a pixel wholly inside the triangle takes the column at its centre (exact
//! for a linear column), a pixel on the edge the integral over the triangle clipped to it
//! ([`Poly`]).
//!
//! Parallel and deterministic: the rows are cut into fixed bands of [`BAND_ROWS`]; each band
//! reads every prim that reaches it, in prim order, and writes only its own rows, so the
//! result does not depend on the thread count.
//!
//! ```
//! use furrow_shaders::raster::deposit::Prim;
//!
//! // A tent over the grid triangle (0,0), (2,0), (0,2), column 3 mm at the right angle.
//! let p = Prim::new([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]], [3e-3, 0.0, 0.0], 0).unwrap();
//! assert!((p.total() - 2.0 * 1e-3).abs() < 1e-18);
//! let (h, _) = p.band(0, 2, 2, &[]);
//! let s: f64 = h.iter().sum();
//! assert!((s - p.total()).abs() < 1e-18);
//! // The tent is symmetric about u = v, so pixels (col 1, row 0) and (col 0, row 1) agree.
//! assert!((h[1] - h[2]).abs() < 1e-18);
//! ```

use super::clip::Poly;

/// Rows per parallel band.
pub const BAND_ROWS: usize = 8;

/// A footprint in grid coordinates, ready to deposit: corners `p` (counter-clockwise in
/// `(u, v)`), column `f` (m) at the corners, its gradient `g` (m per grid unit), the element
/// it came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prim {
    /// Corners (grid units).
    pub p: [[f64; 2]; 3],
    /// Column thickness at the corners (m).
    pub f: [f64; 3],
    /// Gradient of the column (m per grid unit).
    pub g: [f64; 2],
    /// Index of the element (its pigment row).
    pub element: u32,
}

impl Prim {
    /// A prim from grid-space corners and corner columns; `None` for a triangle with no
    /// area to rounding (it holds no paint).
    pub fn new(p: [[f64; 2]; 3], f: [f64; 3], element: u32) -> Option<Prim> {
        let (mut p, mut f) = (p, f);
        let e = |p: &[[f64; 2]; 3], i: usize| [p[i][0] - p[0][0], p[i][1] - p[0][1]];
        let mut det = {
            let (e1, e2) = (e(&p, 1), e(&p, 2));
            e1[0] * e2[1] - e2[0] * e1[1]
        };
        if det < 0.0 {
            p.swap(1, 2);
            f.swap(1, 2);
            det = -det;
        }
        let (e1, e2) = (e(&p, 1), e(&p, 2));
        let scale = (e1[0] * e1[0] + e1[1] * e1[1]).max(e2[0] * e2[0] + e2[1] * e2[1]);
        if !(det > 1e-12 * scale) || !det.is_finite() {
            return None;
        }
        let (d1, d2) = (f[1] - f[0], f[2] - f[0]);
        let g = [
            (d1 * e2[1] - d2 * e1[1]) / det,
            (d2 * e1[0] - d1 * e2[0]) / det,
        ];
        Some(Prim { p, f, g, element })
    }

    /// The column at grid point q (m).
    #[inline]
    pub fn at(&self, q: [f64; 2]) -> f64 {
        self.f[0] + self.g[0] * (q[0] - self.p[0][0]) + self.g[1] * (q[1] - self.p[0][1])
    }

    /// Area (grid units²).
    pub fn area(&self) -> f64 {
        let [a, b, c] = self.p;
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))
    }

    /// `∫ column` over the whole triangle (m × grid units²): volume / pixel area.
    pub fn total(&self) -> f64 {
        self.area() * (self.f[0] + self.f[1] + self.f[2]) / 3.0
    }

    /// Multiplies the column by `k`.
    pub fn scale(&mut self, k: f64) {
        self.f = self.f.map(|v| v * k);
        self.g = self.g.map(|v| v * k);
    }

    fn poly(&self) -> Poly {
        Poly::from_points(&self.p)
    }

    /// `∫ column` over the part inside the grid `[0, cols] × [0, rows]`.
    pub fn inside(&self, cols: usize, rows: usize) -> f64 {
        let (ulo, uhi) = self.poly().range(0);
        let (vlo, vhi) = self.poly().range(1);
        if ulo >= 0.0 && vlo >= 0.0 && uhi <= cols as f64 && vhi <= rows as f64 {
            return self.total();
        }
        let q = self.poly().clip_box([0.0, 0.0], [cols as f64, rows as f64]);
        q.integrate(self.p[0], self.f[0], self.g)
    }

    /// The rows `[first, end)` of a `rows`-row grid that the triangle touches.
    pub fn row_span(&self, rows: usize) -> (usize, usize) {
        let (lo, hi) = self.poly().range(1);
        span(lo, hi, rows)
    }

    /// Deposits the prim on rows `[r0, r1)` of a grid `cols` wide: returns the band's height
    /// contributions (row-major, `(r1 − r0) × cols`) and, when `pigment` is not empty, the
    /// height × pigment contributions (`× pigment.len()`).
    pub fn band(&self, r0: usize, r1: usize, cols: usize, pigment: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let w = pigment.len();
        let mut h = vec![0.0; (r1 - r0) * cols];
        let mut c = vec![0.0; (r1 - r0) * cols * w];
        self.deposit(r0, r1, cols, &mut h, &mut c, pigment);
        (h, c)
    }

    /// Adds the prim's pixel integrals on rows `[r0, r1)` into the band buffers `h` (height,
    /// `(r1 − r0) × cols`) and `c` (height × `pigment`, pixel-major).
    pub fn deposit(
        &self,
        r0: usize,
        r1: usize,
        cols: usize,
        h: &mut [f64],
        c: &mut [f64],
        pigment: &[f64],
    ) {
        let w = pigment.len();
        let tri = self.poly();
        let (first, end) = self.row_span(r1);
        // Edge functions E_k(q) = (p_{k+1} − p_k) × (q − p_k) ≥ 0 inside (counter-clockwise);
        // a pixel is wholly inside when E_k at its centre exceeds ½(|Δu| + |Δv|) for all k.
        let edges = [0, 1, 2].map(|k| {
            let (a, b) = (self.p[k], self.p[(k + 1) % 3]);
            let d = [b[0] - a[0], b[1] - a[1]];
            (a, d, 0.5 * (d[0].abs() + d[1].abs()))
        });
        let interior = |q: [f64; 2]| {
            edges
                .iter()
                .all(|&(a, d, m)| d[0] * (q[1] - a[1]) - d[1] * (q[0] - a[0]) >= m)
        };
        for row in first.max(r0)..end {
            let y = row as f64;
            let slab = tri.clip(1, y, false).clip(1, y + 1.0, true);
            if slab.is_empty() {
                continue;
            }
            let (ulo, uhi) = slab.range(0);
            let (c0, c1) = span(ulo, uhi, cols);
            for col in c0..c1 {
                let x = col as f64;
                let centre = [x + 0.5, y + 0.5];
                let v = if interior(centre) {
                    self.at(centre)
                } else {
                    let corner = [x, y];
                    slab.clip(0, x, false).clip(0, x + 1.0, true).integrate(
                        corner,
                        self.at(corner),
                        self.g,
                    )
                };
                if v == 0.0 {
                    continue;
                }
                let i = (row - r0) * cols + col;
                h[i] += v;
                for (ck, &pk) in c[i * w..(i + 1) * w].iter_mut().zip(pigment) {
                    *ck += v * pk;
                }
            }
        }
    }
}

/// The cells `[first, end)` of `0..n` that the interval `[lo, hi]` overlaps.
fn span(lo: f64, hi: f64, n: usize) -> (usize, usize) {
    if !(hi > 0.0) || !(lo < n as f64) {
        return (0, 0);
    }
    let first = lo.floor().max(0.0) as usize;
    let end = (hi.ceil() as usize).min(n);
    (first.min(end), end)
}
