//! Even–odd fill of closed rings on the canvas as a triangle sheet: the mesher behind
//! [`super::canvas_paint::CanvasPaint::Polygons`] and [`super::canvas_paint::CanvasPaint::Mask`].
//!
//! # Method
//!
//! A **constrained Delaunay triangulation with Ruppert/Chew refinement** (the `spade` crate,
//! exact orientation and in-circle predicates):
//!
//! 1. Every ring edge is split into ⌈ℓ/s⌉ equal pieces (s the spacing), keeping every input
//!    point, so the boundary is sampled at ≤ s and corners stay exact.
//! 2. The pieces are inserted as constraint edges. Rings that cross one another (or
//!    themselves) are split at the crossings, so the constraints form a planar graph.
//! 3. Faces are classified by the parity of the constraint edges crossed on the way from the
//!    outside — exactly the **even–odd rule** — and the inside is refined until every
//!    triangle has all angles ≥ [`MIN_ANGLE_DEG`] (except at input corners sharper than that,
//!    which refinement cannot change) and area ≤ [`MAX_AREA`]·s². Refinement may split
//!    constraint edges further but never moves the boundary.
//!
//! Why not a clipped lattice: keeping lattice triangles whose centroid is inside makes a
//! staircase with an area error of O(perimeter·s), and snapping its vertices onto the edges
//! produces slivers at corners; the constrained triangulation represents the polygon
//! **exactly**, so the sheet's area equals the even–odd area of the rings up to rounding
//! (≈ 1e-13 relative) at any spacing, and it never has duplicate vertices (spade merges
//! coincident insertions) or degenerate triangles (exact predicates; checked again after the
//! map back to metres).
//!
//! The triangulation runs in *spacing units* (coordinates `(p − p_min)/s`), so its
//! parameters are scale-free and far from the predicates' under/overflow limits.
//!
//! Limitation: two rings that share a stretch of edge exactly (not just a point) have that
//! stretch inserted once, so crossing it flips the parity once instead of twice; give such
//! shapes as one ring.

use std::collections::HashSet;

use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};

/// Smallest angle (degrees) the refinement enforces away from sharp input corners. 25°
/// keeps Ruppert's algorithm safely terminating (it is guaranteed below ≈ 20.7°, and in
/// practice up to ≈ 30°) while giving triangles of quality ≥ ≈ 0.5.
pub const MIN_ANGLE_DEG: f64 = 25.0;

/// Largest triangle area in units of s². An equilateral triangle of side s has area
/// 0.433 s²; refinement splits every triangle above this bound, so areas end between about a
/// quarter of it and it, and the mean edge length comes out close to s (measured 0.92–0.95 s
/// on the letter shapes of `core/tests/canvas_paint.rs`, where the input edges are ≥ s).
pub const MAX_AREA: f64 = 0.55;

/// Triangles smaller than this (units of s²) are not refined for their angles: near input
/// corners sharper than [`MIN_ANGLE_DEG`] refinement would otherwise cascade.
pub const MIN_REFINE_AREA: f64 = 0.02;

/// A planar triangle mesh in canvas coordinates (m): counter-clockwise triangles.
#[derive(Clone, Debug, Default)]
pub struct SheetMesh {
    /// Vertices (m).
    pub points: Vec<[f64; 2]>,
    /// Counter-clockwise triangles (normal +z) over `points`.
    pub tris: Vec<[u32; 3]>,
}

impl SheetMesh {
    /// Total area (m²).
    pub fn area(&self) -> f64 {
        self.tris.iter().map(|t| self.tri_area(t)).sum()
    }

    /// Signed area of one triangle (m², positive = counter-clockwise).
    pub fn tri_area(&self, t: &[u32; 3]) -> f64 {
        let [a, b, c] = t.map(|i| self.points[i as usize]);
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    }

    /// The smallest triangle quality `4√3 A / Σ l²` (1 = equilateral, 0 = flat).
    pub fn min_quality(&self) -> f64 {
        self.tris
            .iter()
            .map(|t| {
                let p = t.map(|i| self.points[i as usize]);
                let l2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
                let sum = l2(p[0], p[1]) + l2(p[1], p[2]) + l2(p[2], p[0]);
                4.0 * 3f64.sqrt() * self.tri_area(t) / sum
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Mean edge length over triangles (m; interior edges counted twice).
    pub fn mean_edge(&self) -> f64 {
        let mut sum = 0.0;
        for t in &self.tris {
            for k in 0..3 {
                let a = self.points[t[k] as usize];
                let b = self.points[t[(k + 1) % 3] as usize];
                sum += ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
            }
        }
        sum / (3 * self.tris.len()).max(1) as f64
    }
}

/// Shoelace signed area of a closed ring (m², positive = counter-clockwise).
pub fn signed_area(ring: &[[f64; 2]]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        * 0.5
}

/// The ring without consecutive repeated points (nor a last point repeating the first).
pub fn dedup_ring(ring: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(ring.len());
    for &p in ring {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    out
}

/// Rough triangle count of filling `area` (m²) at spacing `s` (m), for size limits.
pub fn estimated_triangles(area: f64, perimeter: f64, s: f64) -> f64 {
    area / (0.5 * MAX_AREA * s * s) + 2.0 * perimeter / s
}

/// The rings with every proper crossing between two edges (of different rings, or
/// non-adjacent edges of one ring) inserted as a vertex into **both** edges, at one computed
/// point. Letting the triangulator split crossing constraints itself puts the crossing
/// vertex slightly off one of the two lines (rounding), which can leave a sliver of area
/// ~1e-15 s² between it and the resampled pieces of that line; inserting it first, and
/// resampling the pieces on either side of it, cannot. Touching (a vertex on an edge) and
/// collinear overlaps are left to the triangulator. Edges are swept by their x extent, so
/// the cost is about O(E log E + crossings) for rings that are not pathological.
pub fn split_at_crossings(rings: &[Vec<[f64; 2]>]) -> Vec<Vec<[f64; 2]>> {
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let sub = |a: [f64; 2], b: [f64; 2]| [a[0] - b[0], a[1] - b[1]];
    // (ring, edge) → crossings (t along the edge, point).
    let mut edges: Vec<(usize, usize, [f64; 2], [f64; 2])> = Vec::new();
    for (r, ring) in rings.iter().enumerate() {
        for e in 0..ring.len() {
            edges.push((r, e, ring[e], ring[(e + 1) % ring.len()]));
        }
    }
    let mut order: Vec<usize> = (0..edges.len()).collect();
    let xmin = |k: usize| edges[k].2[0].min(edges[k].3[0]);
    let xmax = |k: usize| edges[k].2[0].max(edges[k].3[0]);
    order.sort_by(|&a, &b| xmin(a).total_cmp(&xmin(b)).then(a.cmp(&b)));
    // Per ring, per edge: the crossings as (parameter along the edge, point).
    type Crossings = Vec<(f64, [f64; 2])>;
    let mut hits: Vec<Vec<Crossings>> = rings.iter().map(|r| vec![Vec::new(); r.len()]).collect();
    const EPS: f64 = 1e-12;
    for (i, &a) in order.iter().enumerate() {
        let (ra, ea, p1, p2) = edges[a];
        for &b in &order[i + 1..] {
            if xmin(b) > xmax(a) {
                break;
            }
            let (rb, eb, q1, q2) = edges[b];
            let n = rings[ra].len();
            if ra == rb && (ea == eb || (ea + 1) % n == eb || (eb + 1) % n == ea) {
                continue;
            }
            if p1[1].max(p2[1]) < q1[1].min(q2[1]) || q1[1].max(q2[1]) < p1[1].min(p2[1]) {
                continue;
            }
            let (dp, dq) = (sub(p2, p1), sub(q2, q1));
            let d = cross(dp, dq);
            if d == 0.0 {
                continue;
            }
            let w = sub(q1, p1);
            let t = cross(w, dq) / d;
            let u = cross(w, dp) / d;
            if t > EPS && t < 1.0 - EPS && u > EPS && u < 1.0 - EPS {
                let x = [p1[0] + t * dp[0], p1[1] + t * dp[1]];
                hits[ra][ea].push((t, x));
                hits[rb][eb].push((u, x));
            }
        }
    }
    rings
        .iter()
        .zip(hits)
        .map(|(ring, mut h)| {
            let mut out = Vec::with_capacity(ring.len());
            for (e, &p) in ring.iter().enumerate() {
                out.push(p);
                h[e].sort_by(|a, b| a.0.total_cmp(&b.0));
                out.extend(h[e].iter().map(|&(_, x)| x));
            }
            dedup_ring(&out)
        })
        .collect()
}

/// Triangulates the even–odd fill of `rings` (each closed, ≥ 3 distinct points, canvas
/// metres) at spacing `s` (m). Errors (a message) when nothing is inside or refinement did
/// not finish.
pub fn triangulate(rings: &[Vec<[f64; 2]>], s: f64) -> Result<SheetMesh, String> {
    let rings = split_at_crossings(rings);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in rings.iter().flatten() {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let to_units = |p: [f64; 2]| Point2::new((p[0] - lo[0]) / s, (p[1] - lo[1]) / s);
    let mut cdt: ConstrainedDelaunayTriangulation<Point2<f64>> =
        ConstrainedDelaunayTriangulation::new();
    let mut boundary = 0usize;
    let mut perimeter = 0.0;
    for ring in &rings {
        let n = ring.len();
        let mut handles = Vec::new();
        for i in 0..n {
            let (a, b) = (to_units(ring[i]), to_units(ring[(i + 1) % n]));
            let len = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
            perimeter += len;
            let pieces = (len - 1e-9).ceil().max(1.0) as usize;
            for k in 0..pieces {
                let t = k as f64 / pieces as f64;
                let p = Point2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
                handles.push(
                    cdt.insert(p)
                        .map_err(|e| format!("cannot insert {p:?}: {e}"))?,
                );
            }
        }
        boundary += handles.len();
        for i in 0..handles.len() {
            let (a, b) = (handles[i], handles[(i + 1) % handles.len()]);
            if a != b {
                cdt.add_constraint_and_split(a, b, |p| p);
            }
        }
    }
    let width = (hi[0] - lo[0]) / s;
    let height = (hi[1] - lo[1]) / s;
    let budget = 20.0 * width * height / MAX_AREA + 10.0 * boundary as f64 + 1000.0;
    let params = RefinementParameters::<f64>::new()
        .exclude_outer_faces(true)
        .with_angle_limit(AngleLimit::from_deg(MIN_ANGLE_DEG))
        .with_max_allowed_area(MAX_AREA)
        .with_min_required_area(MIN_REFINE_AREA)
        .with_max_additional_vertices(budget as usize);
    let result = cdt.refine(params);
    if !result.refinement_complete {
        return Err(format!(
            "the mesh refinement did not finish within {} extra vertices (perimeter {:.0} \
             spacings); sharp or tiny features may need a finer spacing",
            budget as usize, perimeter
        ));
    }
    let outside: HashSet<_> = result.excluded_faces.into_iter().collect();
    let mut index = vec![u32::MAX; cdt.num_vertices()];
    let mut mesh = SheetMesh::default();
    for face in cdt.inner_faces() {
        if outside.contains(&face.fix()) {
            continue;
        }
        let tri = face.vertices().map(|v| {
            let k = v.fix().index();
            if index[k] == u32::MAX {
                index[k] = mesh.points.len() as u32;
                let q = v.position();
                mesh.points.push([lo[0] + q.x * s, lo[1] + q.y * s]);
            }
            index[k]
        });
        mesh.tris.push(tri);
    }
    if mesh.tris.is_empty() {
        return Err("the rings enclose no area".into());
    }
    // Exact predicates make every face counter-clockwise in spacing units; the map back to
    // metres rounds, so check again (a failure here would be a rounding collapse).
    for t in &mesh.tris {
        if !(mesh.tri_area(t) > 1e-9 * s * s) {
            return Err(format!(
                "a triangle of area {:e} m² came out degenerate",
                mesh.tri_area(t)
            ));
        }
    }
    Ok(mesh)
}
