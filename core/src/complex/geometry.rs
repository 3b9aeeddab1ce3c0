//! Element measures and hat-function gradients (docs/method.md §1–2).
//!
//! Every formula works on edge vectors produced by a [`Domain`], so the same code serves an
//! open domain and a periodic box (used by the film verification case).

use glam::DVec3;

/// The space the particles live in: open, or periodic along some axes.
///
/// Periodicity is only consulted when an edge vector is formed (`delta`), so element
/// geometry, gradients and every operator built on them are periodic for free.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Domain {
    /// Period along x, y, z (`0` = not periodic).
    pub period: [f64; 3],
}

impl Domain {
    /// An open (non-periodic) domain.
    pub const OPEN: Domain = Domain { period: [0.0; 3] };

    /// The edge vector `b − a`, wrapped to the minimum image along periodic axes.
    ///
    /// ```
    /// use furrow_core::complex::Domain;
    /// use glam::DVec3;
    /// let d = Domain { period: [1.0, 0.0, 0.0] };
    /// let e = d.delta(DVec3::new(0.95, 0.0, 0.0), DVec3::new(0.05, 2.0, 0.0));
    /// assert!((e - DVec3::new(0.1, 2.0, 0.0)).length() < 1e-12);
    /// ```
    #[inline]
    pub fn delta(&self, a: DVec3, b: DVec3) -> DVec3 {
        let mut d = b - a;
        for k in 0..3 {
            let p = self.period[k];
            if p > 0.0 {
                d[k] -= p * (d[k] / p).round();
            }
        }
        d
    }

    /// Wraps a position back into the periodic box `[0, period)` along periodic axes.
    #[inline]
    pub fn wrap(&self, mut x: DVec3) -> DVec3 {
        for k in 0..3 {
            let p = self.period[k];
            if p > 0.0 {
                x[k] -= p * (x[k] / p).floor();
            }
        }
        x
    }

    /// Whether any axis is periodic.
    pub fn is_periodic(&self) -> bool {
        self.period.iter().any(|&p| p > 0.0)
    }
}

/// Signed volume of tet `(a, b, c, d)`: `det[b−a, c−a, d−a] / 6`.
#[inline]
pub fn tet_signed_volume(e1: DVec3, e2: DVec3, e3: DVec3) -> f64 {
    e1.dot(e2.cross(e3)) / 6.0
}

/// Hat-function gradients of a tet from its vertex positions relative to vertex 0
/// (`r[0] = 0`). Returns `(∇φ_0..∇φ_3, |V|)`. `∇φ_i = n / ((x_i − x_j)·n)` with `n`
/// the normal of the opposite face; computed here through the inverse edge matrix, which is
/// the same thing and orientation-free. Returns `None` for a degenerate tet.
pub fn tet_gradients(r: [DVec3; 4]) -> Option<([DVec3; 4], f64)> {
    let e1 = r[1] - r[0];
    let e2 = r[2] - r[0];
    let e3 = r[3] - r[0];
    let det = e1.dot(e2.cross(e3));
    if !(det.abs() > 0.0) || !det.is_finite() {
        return None;
    }
    // Rows of the inverse of [e1 e2 e3] are the gradients of φ_1, φ_2, φ_3.
    let g1 = e2.cross(e3) / det;
    let g2 = e3.cross(e1) / det;
    let g3 = e1.cross(e2) / det;
    let g0 = -(g1 + g2 + g3);
    Some(([g0, g1, g2, g3], det.abs() / 6.0))
}

/// In-plane hat-function gradients of a triangle from positions relative to vertex 0, and its
/// area. `∇φ_i = r/|r|²` with `r` the altitude vector from the opposite edge.
pub fn tri_gradients(r: [DVec3; 3]) -> Option<([DVec3; 3], f64)> {
    let e1 = r[1] - r[0];
    let e2 = r[2] - r[0];
    let n = e1.cross(e2);
    let nn = n.length_squared();
    if !(nn > 0.0) || !nn.is_finite() {
        return None;
    }
    // ∇φ_1 = (n × e2)·(-1)/|n|² ... derived from φ_1(e1)=1, φ_1(e2)=0, in-plane.
    let g1 = e2.cross(n) / nn;
    let g2 = n.cross(e1) / nn;
    let g0 = -(g1 + g2);
    Some(([g0, g1, g2], 0.5 * nn.sqrt()))
}

/// Unit normal of a triangle (positions relative to vertex 0).
pub fn tri_normal(r: [DVec3; 3]) -> DVec3 {
    (r[1] - r[0]).cross(r[2] - r[0]).normalize_or_zero()
}

/// Hat gradients of a segment `(a, b)` with `e = b − a`: `∇φ_a = −e/L²`, `∇φ_b = e/L²`, and `L`.
pub fn seg_gradients(e: DVec3) -> Option<([DVec3; 2], f64)> {
    let ll = e.length_squared();
    if !(ll > 0.0) || !ll.is_finite() {
        return None;
    }
    Some(([-e / ll, e / ll], ll.sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tet_gradients_sum_to_zero_and_reproduce_linear_fields() {
        let r = [
            DVec3::ZERO,
            DVec3::new(1.0, 0.1, 0.0),
            DVec3::new(0.2, 0.9, 0.1),
            DVec3::new(0.1, 0.3, 1.2),
        ];
        let (g, v) = tet_gradients(r).unwrap();
        let s: DVec3 = g.iter().copied().sum();
        assert!(s.length() < 1e-14);
        let a = DVec3::new(0.3, -1.2, 2.0);
        let grad: DVec3 = (0..4).map(|i| g[i] * a.dot(r[i])).sum();
        assert!((grad - a).length() < 1e-13);
        let expect = (r[1]).dot(r[2].cross(r[3])).abs() / 6.0;
        assert!((v - expect).abs() < 1e-15);
    }

    #[test]
    fn tri_gradients_are_in_plane_and_give_area_derivative() {
        let r = [
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.1),
            DVec3::new(0.5, 1.5, -0.2),
        ];
        let (g, area) = tri_gradients(r).unwrap();
        let n = tri_normal(r);
        let s: DVec3 = g.iter().copied().sum();
        assert!(s.length() < 1e-14);
        for gi in g {
            assert!(gi.dot(n).abs() < 1e-14);
        }
        // ∂A/∂x_i = A ∇φ_i, checked by finite differences.
        let h = 1e-6;
        for i in 0..3 {
            for k in 0..3 {
                let mut rp = r;
                rp[i][k] += h;
                let mut rm = r;
                rm[i][k] -= h;
                let ap = tri_gradients(rp).unwrap().1;
                let am = tri_gradients(rm).unwrap().1;
                let fd = (ap - am) / (2.0 * h);
                assert!((fd - area * g[i][k]).abs() < 1e-8, "i={i} k={k}");
            }
        }
    }

    #[test]
    fn periodic_delta_takes_minimum_image() {
        let d = Domain {
            period: [1.0, 0.0, 0.0],
        };
        let e = d.delta(DVec3::new(0.95, 0.0, 0.0), DVec3::new(0.05, 2.0, 0.0));
        assert!((e - DVec3::new(0.1, 2.0, 0.0)).length() < 1e-14);
    }
}
