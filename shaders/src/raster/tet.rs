//! A tetrahedron seen along z: its column thickness (the length of the vertical line through
//! it) is a tent over its projected footprint.
//!
//! The column thickness is piecewise linear, zero on the boundary of the footprint (the
//! convex hull of the four projected vertices) and largest at one *apex* point, so it is the
//! fan of triangles from the apex to the hull edges:
//!
//! - one projected vertex inside the triangle of the other three: the apex is that vertex,
//!   its column the vertical distance to the opposite face; 3 footprints;
//! - four projected vertices in convex position: the apex is where the projected diagonals
//!   (the two edges that do not share a vertex and cross in projection) meet, its column the
//!   vertical gap between those edges there; 4 footprints.
//!
//! Either way `∫ column dA = A_hull · t_apex / 3 = V` (a cone over the hull), which the
//! rasteriser then enforces to rounding. A near-vertical sliver keeps a bounded apex column
//! (at most the tet's own height), so nothing blows up; a tet whose projection is ambiguous
//! to rounding gives `None` and is deposited as a droplet of the same volume.
//!
//! ```
//! use furrow_shaders::raster::tet::tet_footprints;
//! use glam::DVec3;
//!
//! // The corner tet of a unit cube: volume 1/6, apex (0, 0) with column 1.
//! let x = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
//! let fp = tet_footprints(x).unwrap();
//! assert_eq!(fp.len(), 3);
//! let v: f64 = fp.iter().map(|f| f.volume()).sum();
//! assert!((v - 1.0 / 6.0).abs() < 1e-15);
//! ```

use glam::DVec3;

use super::footprint::Footprint;

/// Twice the signed area of the projected triangle (a, b, c).
#[inline]
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
}

/// The tent of tet `x` (positions in m) as 3 or 4 footprints; `None` when the projection is
/// too degenerate to classify.
pub fn tet_footprints(x: [DVec3; 4]) -> Option<Vec<Footprint>> {
    let p = x.map(|v| [v.x, v.y]);
    let z = x.map(|v| v.z);
    // One vertex inside (or on) the projected triangle of the other three.
    const OTHERS: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];
    for (i, &[j, k, l]) in OTHERS.iter().enumerate() {
        let s = orient(p[j], p[k], p[l]);
        if !(s != 0.0) {
            continue;
        }
        let (wl, wj, wk) = (
            orient(p[j], p[k], p[i]) / s,
            orient(p[k], p[l], p[i]) / s,
            orient(p[l], p[j], p[i]) / s,
        );
        if wj >= 0.0 && wk >= 0.0 && wl >= 0.0 {
            let t = (z[i] - (wj * z[j] + wk * z[k] + wl * z[l])).abs();
            let fan = |a: usize, b: usize| Footprint {
                p: [p[i], p[a], p[b]],
                f: [t, 0.0, 0.0],
            };
            return Some(vec![fan(j, k), fan(k, l), fan(l, j)]);
        }
    }
    // Convex position: the pair of opposite edges whose projections cross.
    for [a, b, c, d] in [[0, 1, 2, 3], [0, 2, 1, 3], [0, 3, 1, 2]] {
        let (oc, od) = (orient(p[a], p[b], p[c]), orient(p[a], p[b], p[d]));
        let (oa, ob) = (orient(p[c], p[d], p[a]), orient(p[c], p[d], p[b]));
        if !(oc * od < 0.0 && oa * ob < 0.0) {
            continue;
        }
        let s = oa / (oa - ob);
        let u = oc / (oc - od);
        let apex = [
            p[a][0] + s * (p[b][0] - p[a][0]),
            p[a][1] + s * (p[b][1] - p[a][1]),
        ];
        let t = ((z[a] + s * (z[b] - z[a])) - (z[c] + u * (z[d] - z[c]))).abs();
        let fan = |m: usize, n: usize| Footprint {
            p: [apex, p[m], p[n]],
            f: [t, 0.0, 0.0],
        };
        // Hull order alternates the two diagonals: a, c, b, d.
        return Some(vec![fan(a, c), fan(c, b), fan(b, d), fan(d, a)]);
    }
    None
}
