//! Shapes of kinematic solids and their signed distance in the solid's local frame.
//!
//! Sign convention used everywhere in `crate::contact`: the signed distance φ is **negative
//! inside the solid** and positive in the region where fluid may live; the returned normal is
//! the **outward** unit normal of the solid (pointing into the fluid side), i.e. the direction
//! of increasing φ.
//!
//! Box, sphere, cylinder and triangle-mesh queries go through parry3d-f64's
//! `PointQuery::project_local_point` / `distance_to_local_point` (parry's `Cuboid`, `Ball`,
//! `Cylinder`, `TriMesh`); the plane is closed form.

use std::collections::HashMap;
use std::fmt;

use glam::DVec3;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{Ball, Cuboid, Cylinder, TriMesh, TriMeshFlags};
use serde::{Deserialize, Serialize};

use super::ContactError;

/// Default half-thickness (m) of the shell given to an **open** triangle mesh: 0.1 mm.
pub const DEFAULT_SHELL_HALF_THICKNESS: f64 = 1.0e-4;

fn default_shell() -> f64 {
    DEFAULT_SHELL_HALF_THICKNESS
}

/// Below this fraction of the shape's size, a point counts as lying *on* the surface and the
/// normal is found from the shape's features (finite differences or the triangle normal)
/// instead of from the point-to-projection direction.
const ON_SURFACE_FRACTION: f64 = 1.0e-10;

/// Geometry of a kinematic solid, in its local frame (see `crate::contact::BasePose`).
///
/// Serde: internally tagged by `type`, kebab-case, e.g. TOML
/// `shape = { type = "sphere", radius = 0.05 }`,
/// `shape = { type = "plane", normal = [0, 1, 0], offset = 0.0 }`,
/// `shape = { type = "tri-mesh", vertices = [[...], ...], indices = [[0, 1, 2], ...] }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SolidShape {
    /// Half-space bounded by the plane `n̂·x = offset` with `n̂ = normal/|normal|`. **Fluid lives
    /// where `n̂·x > offset`**; the solid is `n̂·x < offset`. So φ = `n̂·x − offset` and the
    /// outward normal is `n̂`; `offset` is the plane's signed distance from the local origin
    /// along `n̂` (in metres, independent of `|normal|`). A canvas at y = 0 with fluid above is
    /// `Plane { normal: (0, 1, 0), offset: 0 }`.
    Plane {
        /// Outward normal (any non-zero length).
        normal: DVec3,
        /// Signed distance of the plane from the local origin along the unit normal, m.
        offset: f64,
    },
    /// Axis-aligned (in the local frame) box centred at the local origin (parry `Cuboid`).
    Box {
        /// Half side lengths, m (all > 0).
        half_extents: DVec3,
    },
    /// Ball centred at the local origin (parry `Ball`).
    Sphere {
        /// Radius, m (> 0).
        radius: f64,
    },
    /// Solid cylinder centred at the local origin with its **axis along local y**, as in parry.
    Cylinder {
        /// Half the length along y, m (> 0).
        half_height: f64,
        /// Radius, m (> 0).
        radius: f64,
    },
    /// Triangle mesh (parry `TriMesh`). Vertices that coincide exactly are merged first.
    ///
    /// * **Closed** mesh (every edge shared by exactly two triangles with opposite
    ///   orientations, non-zero enclosed volume): a true signed distance, negative inside, using
    ///   parry's angle-weighted pseudo-normals for the inside test. The winding may be either way:
    ///   inward-wound meshes are flipped so that normals point out.
    /// * **Open** mesh (anything else: a canvas sheet, a half-pipe): there is no inside, so the
    ///   mesh is treated as a thin shell, φ = (unsigned distance) − `shell_half_thickness`, with
    ///   the normal pointing away from the nearest surface point (to whichever side the point is).
    TriMesh {
        /// Vertex positions, m.
        vertices: Vec<DVec3>,
        /// Triangles as vertex indices.
        indices: Vec<[u32; 3]>,
        /// Half-thickness of the shell used for open meshes, m (≥ 0; default
        /// [`DEFAULT_SHELL_HALF_THICKNESS`]). Ignored for closed meshes.
        #[serde(default = "default_shell")]
        shell_half_thickness: f64,
    },
}

/// A triangle mesh made ready for queries: merged vertices, consistent outward winding when
/// closed, and parry's BVH. Built once per [`super::Solid`] and cached.
#[derive(Clone)]
pub struct PreparedMesh {
    mesh: TriMesh,
    closed: bool,
    shell_half_thickness: f64,
    scale: f64,
}

impl fmt::Debug for PreparedMesh {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PreparedMesh")
            .field("vertices", &self.mesh.vertices().len())
            .field("triangles", &self.mesh.indices().len())
            .field("closed", &self.closed)
            .field("shell_half_thickness", &self.shell_half_thickness)
            .finish()
    }
}

impl PreparedMesh {
    /// Whether the mesh was recognised as closed (true signed distance) rather than open
    /// (shell).
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Builds the query structure. Assumes the mesh passed [`SolidShape::validate`]; returns
    /// `None` if it is unusable (empty, bad indices, non-finite, or all triangles degenerate).
    pub fn new(
        vertices: &[DVec3],
        indices: &[[u32; 3]],
        shell_half_thickness: f64,
    ) -> Option<Self> {
        if indices.is_empty() || vertices.iter().any(|v| !v.is_finite()) {
            return None;
        }
        // Merge exactly coincident vertices (so per-face vertex copies still form a closed mesh).
        let mut canon: HashMap<[u64; 3], u32> = HashMap::new();
        let mut merged: Vec<DVec3> = Vec::new();
        let mut remap = Vec::with_capacity(vertices.len());
        for v in vertices {
            let key = [
                (v.x + 0.0).to_bits(),
                (v.y + 0.0).to_bits(),
                (v.z + 0.0).to_bits(),
            ];
            let id = *canon.entry(key).or_insert_with(|| {
                merged.push(*v);
                (merged.len() - 1) as u32
            });
            remap.push(id);
        }
        let mut tris: Vec<[u32; 3]> = Vec::with_capacity(indices.len());
        for t in indices {
            if t.iter().any(|&i| i as usize >= vertices.len()) {
                return None;
            }
            let m = [
                remap[t[0] as usize],
                remap[t[1] as usize],
                remap[t[2] as usize],
            ];
            if m[0] == m[1] || m[1] == m[2] || m[0] == m[2] {
                continue;
            }
            tris.push(m);
        }
        if tris.is_empty() {
            return None;
        }
        // Closed and consistently oriented iff every directed edge appears once and its
        // reverse appears once.
        let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
        for t in &tris {
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        let mut closed = directed
            .iter()
            .all(|(&(a, b), &c)| c == 1 && directed.get(&(b, a)) == Some(&1));
        if closed {
            let volume: f64 = tris
                .iter()
                .map(|t| {
                    let (a, b, c) = (
                        merged[t[0] as usize],
                        merged[t[1] as usize],
                        merged[t[2] as usize],
                    );
                    a.dot(b.cross(c)) / 6.0
                })
                .sum();
            if volume < 0.0 {
                for t in &mut tris {
                    t.swap(1, 2);
                }
            } else if volume == 0.0 {
                closed = false;
            }
        }
        let (lo, hi) = merged.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(*v), hi.max(*v)),
        );
        let scale = (hi - lo).length().max(f64::MIN_POSITIVE);
        let flags = if closed {
            TriMeshFlags::ORIENTED
        } else {
            TriMeshFlags::empty()
        };
        let mesh = TriMesh::with_flags(merged, tris, flags).ok()?;
        Some(PreparedMesh {
            mesh,
            closed,
            shell_half_thickness,
            scale,
        })
    }

    /// Signed distance and outward normal at a local-frame point (see [`SolidShape`]).
    pub fn signed_distance(&self, p: DVec3) -> (f64, DVec3) {
        let proj = self.mesh.project_local_point(p, false);
        let diff = p - proj.point;
        let d = diff.length();
        let tri_normal = || {
            self.mesh
                .triangle(proj.subshape)
                .normal()
                .unwrap_or(DVec3::Y)
        };
        if self.closed {
            let sign = if proj.is_inside { -1.0 } else { 1.0 };
            let n = if d > ON_SURFACE_FRACTION * self.scale {
                diff * (sign / d)
            } else {
                tri_normal()
            };
            (sign * d, n)
        } else {
            let n = if d > ON_SURFACE_FRACTION * self.scale {
                diff / d
            } else {
                tri_normal()
            };
            (d - self.shell_half_thickness, n)
        }
    }
}

impl SolidShape {
    /// Short name as used in files.
    pub fn kind(&self) -> &'static str {
        match self {
            SolidShape::Plane { .. } => "plane",
            SolidShape::Box { .. } => "box",
            SolidShape::Sphere { .. } => "sphere",
            SolidShape::Cylinder { .. } => "cylinder",
            SolidShape::TriMesh { .. } => "tri-mesh",
        }
    }

    /// A unit cube `[-½, ½]³` scaled by `size`, as a closed, outward-wound 12-triangle mesh.
    pub fn cube_mesh(size: f64) -> SolidShape {
        let h = 0.5 * size;
        let vertices = (0..8)
            .map(|i| {
                DVec3::new(
                    if i & 1 == 0 { -h } else { h },
                    if i & 2 == 0 { -h } else { h },
                    if i & 4 == 0 { -h } else { h },
                )
            })
            .collect();
        // Outward winding (counter-clockwise seen from outside).
        let indices = vec![
            [0, 2, 3],
            [0, 3, 1], // z = -h
            [4, 5, 7],
            [4, 7, 6], // z = +h
            [0, 1, 5],
            [0, 5, 4], // y = -h
            [2, 6, 7],
            [2, 7, 3], // y = +h
            [0, 4, 6],
            [0, 6, 2], // x = -h
            [1, 3, 7],
            [1, 7, 5], // x = +h
        ];
        SolidShape::TriMesh {
            vertices,
            indices,
            shell_half_thickness: DEFAULT_SHELL_HALF_THICKNESS,
        }
    }

    /// Checks the shape's parameters; `solid` names the owner in error messages.
    ///
    /// Rejected: non-finite values; zero plane normal; non-positive radius, half-height or
    /// half-extent; an empty mesh, out-of-range indices, degenerate (zero-area) triangles, or a
    /// negative shell thickness.
    pub fn validate(&self, solid: &str) -> Result<(), ContactError> {
        let non_finite = |what: &'static str| ContactError::NonFinite {
            solid: solid.to_string(),
            what,
        };
        let positive = |what: &'static str, value: f64| -> Result<(), ContactError> {
            if !value.is_finite() {
                Err(non_finite(what))
            } else if value <= 0.0 {
                Err(ContactError::NonPositiveDimension {
                    solid: solid.to_string(),
                    what,
                    value,
                })
            } else {
                Ok(())
            }
        };
        match self {
            SolidShape::Plane { normal, offset } => {
                if !normal.is_finite() {
                    return Err(non_finite("plane normal"));
                }
                if !offset.is_finite() {
                    return Err(non_finite("plane offset"));
                }
                if normal.length() == 0.0 {
                    return Err(ContactError::ZeroVector {
                        solid: solid.to_string(),
                        what: "plane normal",
                    });
                }
            }
            SolidShape::Box { half_extents } => {
                positive("box half_extents.x", half_extents.x)?;
                positive("box half_extents.y", half_extents.y)?;
                positive("box half_extents.z", half_extents.z)?;
            }
            SolidShape::Sphere { radius } => positive("sphere radius", *radius)?,
            SolidShape::Cylinder {
                half_height,
                radius,
            } => {
                positive("cylinder half_height", *half_height)?;
                positive("cylinder radius", *radius)?;
            }
            SolidShape::TriMesh {
                vertices,
                indices,
                shell_half_thickness,
            } => {
                if vertices.is_empty() || indices.is_empty() {
                    return Err(ContactError::EmptyMesh {
                        solid: solid.to_string(),
                        vertices: vertices.len(),
                        triangles: indices.len(),
                    });
                }
                if vertices.iter().any(|v| !v.is_finite()) {
                    return Err(non_finite("mesh vertex"));
                }
                if !shell_half_thickness.is_finite() || *shell_half_thickness < 0.0 {
                    return Err(ContactError::InvalidParameter {
                        solid: solid.to_string(),
                        what: "shell_half_thickness",
                        value: *shell_half_thickness,
                        reason: "must be finite and >= 0 m",
                    });
                }
                for (k, t) in indices.iter().enumerate() {
                    for &i in t {
                        if i as usize >= vertices.len() {
                            return Err(ContactError::BadIndex {
                                solid: solid.to_string(),
                                triangle: k,
                                index: i,
                                vertices: vertices.len(),
                            });
                        }
                    }
                    let (a, b, c) = (
                        vertices[t[0] as usize],
                        vertices[t[1] as usize],
                        vertices[t[2] as usize],
                    );
                    let twice_area = (b - a).cross(c - a).length();
                    if twice_area.is_nan() || twice_area == 0.0 {
                        return Err(ContactError::DegenerateTriangle {
                            solid: solid.to_string(),
                            triangle: k,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Characteristic size for tolerances (m).
    fn scale(&self) -> f64 {
        match self {
            SolidShape::Plane { .. } => 1.0,
            SolidShape::Box { half_extents } => half_extents.min_element(),
            SolidShape::Sphere { radius } => *radius,
            SolidShape::Cylinder {
                half_height,
                radius,
            } => half_height.min(*radius),
            SolidShape::TriMesh { .. } => 1.0,
        }
    }

    /// Signed distance only (local frame) for the analytic shapes, via parry's
    /// `distance_to_local_point(p, solid = false)`, which is negative inside.
    fn analytic_distance(&self, p: DVec3) -> f64 {
        match self {
            SolidShape::Plane { normal, offset } => normal.normalize().dot(p) - offset,
            SolidShape::Box { half_extents } => {
                Cuboid::new(*half_extents).distance_to_local_point(p, false)
            }
            SolidShape::Sphere { radius } => Ball::new(*radius).distance_to_local_point(p, false),
            SolidShape::Cylinder {
                half_height,
                radius,
            } => Cylinder::new(*half_height, *radius).distance_to_local_point(p, false),
            SolidShape::TriMesh { .. } => f64::INFINITY,
        }
    }

    /// Normal by central differences of the signed distance (used only for points lying on the
    /// surface, where the projection direction is undefined). Falls back to local +y where the
    /// gradient vanishes.
    fn fd_normal(&self, p: DVec3) -> DVec3 {
        let h = 1.0e-6 * self.scale();
        let g = DVec3::new(
            self.analytic_distance(p + DVec3::X * h) - self.analytic_distance(p - DVec3::X * h),
            self.analytic_distance(p + DVec3::Y * h) - self.analytic_distance(p - DVec3::Y * h),
            self.analytic_distance(p + DVec3::Z * h) - self.analytic_distance(p - DVec3::Z * h),
        );
        g.try_normalize().unwrap_or(DVec3::Y)
    }

    /// Signed distance φ (negative inside) and outward unit normal at a **local-frame** point.
    ///
    /// `mesh` must be the [`PreparedMesh`] of a `TriMesh` shape (ignored otherwise); without it a
    /// mesh reports `(+∞, +y)`, i.e. "no contact".
    pub fn local_signed_distance(&self, p: DVec3, mesh: Option<&PreparedMesh>) -> (f64, DVec3) {
        let (proj_point, inside) = match self {
            SolidShape::Plane { normal, offset } => {
                let n = normal.normalize();
                return (n.dot(p) - offset, n);
            }
            SolidShape::Sphere { radius } => {
                let r = p.length();
                let n = if r > ON_SURFACE_FRACTION * radius {
                    p / r
                } else {
                    DVec3::Y
                };
                let phi = Ball::new(*radius).distance_to_local_point(p, false);
                return (phi, n);
            }
            SolidShape::Box { half_extents } => {
                let proj = Cuboid::new(*half_extents).project_local_point(p, false);
                (proj.point, proj.is_inside)
            }
            SolidShape::Cylinder {
                half_height,
                radius,
            } => {
                let proj = Cylinder::new(*half_height, *radius).project_local_point(p, false);
                (proj.point, proj.is_inside)
            }
            SolidShape::TriMesh { .. } => {
                return match mesh {
                    Some(m) => m.signed_distance(p),
                    None => (f64::INFINITY, DVec3::Y),
                };
            }
        };
        let diff = p - proj_point;
        let d = diff.length();
        let sign = if inside { -1.0 } else { 1.0 };
        let n = if d > ON_SURFACE_FRACTION * self.scale() {
            diff * (sign / d)
        } else {
            self.fd_normal(p)
        };
        (sign * d, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sdf_box(p: DVec3, b: DVec3) -> f64 {
        let q = p.abs() - b;
        q.max(DVec3::ZERO).length() + q.max_element().min(0.0)
    }

    fn sdf_cylinder(p: DVec3, h: f64, r: f64) -> f64 {
        let dr = (p.x * p.x + p.z * p.z).sqrt() - r;
        let da = p.y.abs() - h;
        dr.max(da).min(0.0) + (dr.max(0.0).powi(2) + da.max(0.0).powi(2)).sqrt()
    }

    /// Deterministic sample points in [-a, a]^3 (a tiny LCG; no external RNG).
    fn samples(a: f64, n: usize) -> Vec<DVec3> {
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        (0..n)
            .map(|_| DVec3::new(next(), next(), next()) * a)
            .collect()
    }

    fn check_normal(shape: &SolidShape, mesh: Option<&PreparedMesh>, p: DVec3) {
        let (phi, n) = shape.local_signed_distance(p, mesh);
        assert!((n.length() - 1.0).abs() < 1e-12);
        // Moving a little along the normal increases phi by about that much (away from kinks).
        let e = 1e-7;
        let (phi2, _) = shape.local_signed_distance(p + n * e, mesh);
        assert!(phi2 > phi, "{p}: {phi} -> {phi2}");
    }

    #[test]
    fn sphere_box_cylinder_plane_match_closed_form() {
        let sphere = SolidShape::Sphere { radius: 0.3 };
        let bx = SolidShape::Box {
            half_extents: DVec3::new(0.2, 0.4, 0.1),
        };
        let cyl = SolidShape::Cylinder {
            half_height: 0.25,
            radius: 0.15,
        };
        let plane = SolidShape::Plane {
            normal: DVec3::new(0.0, 2.0, 0.0),
            offset: 0.1,
        };
        for p in samples(0.6, 400) {
            let (phi, n) = sphere.local_signed_distance(p, None);
            assert!((phi - (p.length() - 0.3)).abs() < 1e-14);
            assert!((n - p.normalize()).length() < 1e-12);
            let (phi, _) = bx.local_signed_distance(p, None);
            assert!(
                (phi - sdf_box(p, DVec3::new(0.2, 0.4, 0.1))).abs() < 1e-14,
                "{p}"
            );
            let (phi, _) = cyl.local_signed_distance(p, None);
            assert!((phi - sdf_cylinder(p, 0.25, 0.15)).abs() < 1e-14, "{p}");
            let (phi, n) = plane.local_signed_distance(p, None);
            assert!((phi - (p.y - 0.1)).abs() < 1e-15);
            assert_eq!(n, DVec3::Y);
            check_normal(&bx, None, p);
            check_normal(&cyl, None, p);
        }
        // Known normals.
        let (phi, n) = bx.local_signed_distance(DVec3::new(0.0, 0.0, 0.05), None);
        assert!((phi + 0.05).abs() < 1e-15 && (n - DVec3::Z).length() < 1e-12);
        let (phi, n) = cyl.local_signed_distance(DVec3::new(0.0, 0.0, 0.5), None);
        assert!((phi - 0.35).abs() < 1e-14 && (n - DVec3::Z).length() < 1e-12);
        // Exactly on a face: finite-difference fallback normal.
        let (phi, n) = bx.local_signed_distance(DVec3::new(0.2, 0.1, 0.0), None);
        assert!(phi.abs() < 1e-15 && (n - DVec3::X).length() < 1e-9, "{n}");
        let (phi, n) = sphere.local_signed_distance(DVec3::ZERO, None);
        assert!((phi + 0.3).abs() < 1e-15 && n.is_finite());
    }

    #[test]
    fn cube_trimesh_agrees_with_box() {
        let shape = SolidShape::cube_mesh(1.0);
        let SolidShape::TriMesh {
            vertices, indices, ..
        } = &shape
        else {
            unreachable!()
        };
        assert_eq!(indices.len(), 12);
        let mesh = PreparedMesh::new(vertices, indices, 0.0).unwrap();
        assert!(mesh.is_closed());
        let bx = SolidShape::Box {
            half_extents: DVec3::splat(0.5),
        };
        let mut pts = samples(1.2, 600);
        // Near faces, edges and corners, both sides.
        pts.extend([
            DVec3::new(0.49, 0.0, 0.0),
            DVec3::new(0.51, 0.3, -0.2),
            DVec3::new(0.6, 0.6, 0.0),
            DVec3::new(0.45, 0.45, 0.1),
            DVec3::new(0.7, 0.7, 0.7),
            DVec3::new(-0.48, -0.49, -0.47),
            DVec3::new(0.1, 0.1, 0.0),
        ]);
        for p in pts {
            let (pm, nm) = shape.local_signed_distance(p, Some(&mesh));
            let (pb, nb) = bx.local_signed_distance(p, None);
            assert!((pm - pb).abs() < 1e-12, "{p}: mesh {pm} box {pb}");
            if pb.abs() > 1e-6 {
                // Normals agree except at ties between equidistant faces (inside, on diagonals).
                let tie = pb < 0.0 && {
                    let q = (p.abs() - DVec3::splat(0.5)).abs();
                    let mut v = [q.x, q.y, q.z];
                    v.sort_by(f64::total_cmp);
                    v[1] - v[0] < 1e-9
                };
                if !tie {
                    assert!((nm - nb).length() < 1e-9, "{p}: {nm} vs {nb}");
                }
            }
        }
        // Inward winding is detected and flipped.
        let flipped: Vec<[u32; 3]> = indices.iter().map(|t| [t[0], t[2], t[1]]).collect();
        let m2 = PreparedMesh::new(vertices, &flipped, 0.0).unwrap();
        assert!(m2.is_closed());
        assert!((m2.signed_distance(DVec3::ZERO).0 + 0.5).abs() < 1e-12);
    }

    #[test]
    fn open_mesh_is_a_shell() {
        // A single square sheet in the y = 0 plane.
        let vertices = vec![
            DVec3::new(-1.0, 0.0, -1.0),
            DVec3::new(1.0, 0.0, -1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(-1.0, 0.0, 1.0),
        ];
        let indices = vec![[0, 2, 1], [0, 3, 2]];
        let mesh = PreparedMesh::new(&vertices, &indices, 0.01).unwrap();
        assert!(!mesh.is_closed());
        let (phi, n) = mesh.signed_distance(DVec3::new(0.2, 0.5, 0.1));
        assert!((phi - 0.49).abs() < 1e-14 && (n - DVec3::Y).length() < 1e-12);
        let (phi, n) = mesh.signed_distance(DVec3::new(0.2, -0.005, 0.1));
        assert!((phi + 0.005).abs() < 1e-14 && (n + DVec3::Y).length() < 1e-12);
        let (phi, n) = mesh.signed_distance(DVec3::new(0.2, 0.0, 0.1));
        assert!((phi + 0.01).abs() < 1e-14 && n.y.abs() > 0.999);
    }

    #[test]
    fn validation_errors() {
        let bad = [
            SolidShape::Sphere { radius: 0.0 },
            SolidShape::Sphere { radius: -1.0 },
            SolidShape::Cylinder {
                half_height: 1.0,
                radius: f64::NAN,
            },
            SolidShape::Box {
                half_extents: DVec3::new(1.0, 0.0, 1.0),
            },
            SolidShape::Plane {
                normal: DVec3::ZERO,
                offset: 0.0,
            },
            SolidShape::TriMesh {
                vertices: vec![],
                indices: vec![],
                shell_half_thickness: 0.0,
            },
            SolidShape::TriMesh {
                vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
                indices: vec![[0, 1, 3]],
                shell_half_thickness: 0.0,
            },
            SolidShape::TriMesh {
                vertices: vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0],
                indices: vec![[0, 1, 2]],
                shell_half_thickness: 0.0,
            },
        ];
        for s in bad {
            let e = s.validate("thing").unwrap_err();
            assert!(e.to_string().contains("'thing'"), "{e}");
        }
        assert!(SolidShape::cube_mesh(1.0).validate("cube").is_ok());
    }
}
