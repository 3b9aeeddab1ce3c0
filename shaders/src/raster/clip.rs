//! Exact clipping of small convex polygons against axis-aligned lines, and the exact
//! integral of a linear function over the result: the arithmetic under every pixel value.
//!
//! A triangle clipped by the four sides of a pixel has at most 7 vertices; [`Poly`] holds 8.
//!
//! ```
//! use furrow_shaders::raster::clip::Poly;
//!
//! // The unit right triangle, clipped to the slab 0 ≤ u ≤ 0.5, has area 3/8.
//! let tri = Poly::from_points(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
//! let half = tri.clip(0, 0.0, false).clip(0, 0.5, true);
//! assert!((half.integrate([0.0, 0.0], 1.0, [0.0, 0.0]) - 0.375).abs() < 1e-15);
//! // ∫ u over the whole triangle is 1/6.
//! assert!((tri.integrate([0.0, 0.0], 0.0, [1.0, 0.0]) - 1.0 / 6.0).abs() < 1e-15);
//! ```

/// Most vertices a [`Poly`] holds (a triangle clipped by four lines has at most 7).
pub const MAX_VERTICES: usize = 8;

/// A convex polygon in the plane, vertices in order (either orientation).
#[derive(Clone, Copy, Debug)]
pub struct Poly {
    /// Vertices; only the first `len` are meaningful.
    pub v: [[f64; 2]; MAX_VERTICES],
    /// Number of vertices.
    pub len: usize,
}

impl Poly {
    /// A polygon from at most [`MAX_VERTICES`] points.
    pub fn from_points(p: &[[f64; 2]]) -> Self {
        let mut v = [[0.0; 2]; MAX_VERTICES];
        v[..p.len()].copy_from_slice(p);
        Poly { v, len: p.len() }
    }

    /// Whether fewer than 3 vertices remain (nothing with area).
    pub fn is_empty(&self) -> bool {
        self.len < 3
    }

    /// The part on one side of the line `p[axis] = at`: `p[axis] ≥ at` when `upper` is false
    /// (the line is a lower bound), `p[axis] ≤ at` when it is true (Sutherland–Hodgman).
    pub fn clip(&self, axis: usize, at: f64, upper: bool) -> Poly {
        let mut out = Poly {
            v: [[0.0; 2]; MAX_VERTICES],
            len: 0,
        };
        if self.len == 0 {
            return out;
        }
        let side = |p: &[f64; 2]| if upper { at - p[axis] } else { p[axis] - at };
        let mut push = |p: [f64; 2]| {
            if out.len < MAX_VERTICES {
                out.v[out.len] = p;
                out.len += 1;
            }
        };
        for i in 0..self.len {
            let a = self.v[i];
            let b = self.v[(i + 1) % self.len];
            let (sa, sb) = (side(&a), side(&b));
            if sa >= 0.0 {
                push(a);
            }
            if (sa >= 0.0) != (sb >= 0.0) {
                let t = sa / (sa - sb);
                let mut p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                // The crossing lies on the line exactly.
                p[axis] = at;
                push(p);
            }
        }
        out
    }

    /// The part inside the box `[lo, hi]`.
    pub fn clip_box(&self, lo: [f64; 2], hi: [f64; 2]) -> Poly {
        self.clip(0, lo[0], false)
            .clip(0, hi[0], true)
            .clip(1, lo[1], false)
            .clip(1, hi[1], true)
    }

    /// Range of coordinate `axis` over the vertices, `(min, max)`.
    pub fn range(&self, axis: usize) -> (f64, f64) {
        self.v[..self.len]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[axis]), hi.max(p[axis]))
            })
    }

    /// `∫ f dA` over the polygon for the linear `f(p) = f0 + g·(p − origin)`, exactly (up to
    /// rounding): area × f(centroid) from the shoelace sums, taken relative to `origin` so
    /// that small polygons far from the coordinate origin keep their digits. The absolute
    /// area is used, so the orientation does not matter.
    pub fn integrate(&self, origin: [f64; 2], f0: f64, g: [f64; 2]) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        let (mut a2, mut mx, mut my) = (0.0, 0.0, 0.0);
        let rel = |p: [f64; 2]| [p[0] - origin[0], p[1] - origin[1]];
        let mut prev = rel(self.v[self.len - 1]);
        for i in 0..self.len {
            let p = rel(self.v[i]);
            let cr = prev[0] * p[1] - p[0] * prev[1];
            a2 += cr;
            mx += (prev[0] + p[0]) * cr;
            my += (prev[1] + p[1]) * cr;
            prev = p;
        }
        // A = a2/2, A·c = (mx, my)/6; the sign of a2 carries the orientation.
        let v = 0.5 * a2 * f0 + (g[0] * mx + g[1] * my) / 6.0;
        if a2 < 0.0 { -v } else { v }
    }
}
