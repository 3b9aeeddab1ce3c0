//! Paint set on the canvas before (or between) strokes: globs of tets, layers of triangle
//! sheets with a thickness, and flat shapes (letters) from a polygon list or a mask image.
//! Scene files (`[[shapes]] kind = "canvas_paint"`) and stroke files (`place_paint` events)
//! share this one description.
//!
//! The canvas is the plane z = `canvas_z` with +z on the paint side; every coordinate here is
//! in metres on that plane.
//!
//! [`add_canvas_paint`] meshes one [`CanvasPaint`] into a [`Complex`]:
//!
//! | kind | elements | method |
//! |---|---|---|
//! | `glob` | tets | the Kuhn lattice dome of [`build::add_tet_dome`] (flat face on the canvas), z scaled by `height/radius` |
//! | `layer` | triangles | the structured sheet of [`build::add_sheet`], ⌈side/spacing⌉ quads per side |
//! | `polygons` | triangles | constrained Delaunay triangulation of the even–odd fill, refined to the spacing ([`super::polygon_fill`]) |
//! | `mask` | triangles | the image's outline traced at the threshold (marching squares), resampled at the spacing, then filled like `polygons` ([`super::mask`]) |
//!
//! **Where a sheet sits.** A `layer`, `polygons` or `mask` sheet is placed with its particles
//! *on* the canvas plane, z = `canvas_z`, not at its geometric mid-surface z = `canvas_z` +
//! λ/2. The core's contact treats every particle as a point (`crate::contact::resolve_contacts`:
//! a particle is in contact when its signed distance φ to the solid is below the contact
//! margin, 1e-3 of the meshing length scale by default, and friction acts only then); it
//! does not offset codimensional particles by their half thickness. A sheet at λ/2 would
//! therefore start out of contact: it would fall λ/2 freely (√(λ/g) ≈ 7 ms for λ = 0.5 mm),
//! hit the canvas at √(gλ) ≈ 7 cm/s, lose that normal velocity inelastically, and from then
//! on rest at z = `canvas_z` anyway, with no friction during the fall. Placing it on the
//! plane gives the state the model would settle into, at rest and in frictional contact from
//! the first step. The control volume of Eq. 4, λ·A, has no vertical position in the model;
//! whoever turns the particles into a height field should read a sheet particle in contact
//! with the canvas as paint covering `[canvas_z, canvas_z + λ]`. (A thickness-aware contact,
//! φ − λ/2 for codimensional particles, would make the mid-surface placement right; the core
//! does not have one.)
//!
//! **Masses.** Every particle's mass is ρ times its rest control volume (Eq. 4): ρ·ΣV_t/4 over
//! its tets, or ρ·λ·ΣA_f/3 over its triangles, so the thickness update (docs/method.md §1)
//! gives back exactly the thickness λ and Σ m = ρ × (measured volume).
//!
//! **Spacing.** Sheets are meshed at `spacing` (default: the caller's `default_spacing`); a
//! glob's lattice has `cells` cubes per diameter (default round(2·radius/default_spacing),
//! at least 4). A scene without `length_scale` uses [`CanvasPaint::natural_spacing`]. The
//! particles' meshing length scale h is the caller's `attr.length_scale`, or, when that is
//! not positive, the one the mesh was built at: [`LATTICE_H`] cells for a glob (as for the
//! other tet shapes), the spacing for a sheet.

use std::ops::Range;
use std::path::Path;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::build::{self, ShapeAttributes};
use super::mask::{self, MaskImage};
use super::polygon_fill::{self, SheetMesh};
use super::spec::LATTICE_H;
use crate::complex::Complex;

/// One piece of paint placed on the canvas.
///
/// JSON: `{"kind": "glob", "center": [0.02, 0.03], "radius": 0.004}`,
/// `{"kind": "layer", "min": [0, 0], "max": [0.05, 0.02], "thickness": 5e-4}`,
/// `{"kind": "polygons", "polygons": [[[0,0],[0.01,0],[0.005,0.01]]], "thickness": 5e-4}`,
/// `{"kind": "mask", "path": "letters.png", "min": [0, 0], "max": [0.08, 0.03],
///   "thickness": 5e-4}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum CanvasPaint {
    /// A dome (half ball) of tets standing on the canvas.
    Glob {
        /// Centre on the canvas (m).
        center: [f64; 2],
        /// Radius (m).
        radius: f64,
        /// Height (m); default = radius (a half ball). A smaller height flattens the dome.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        height: Option<f64>,
        /// Lattice cells per diameter; default from the spacing of the paint's length scale.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cells: Option<usize>,
    },
    /// A rectangular layer: a triangle sheet of the given thickness lying on the canvas.
    Layer {
        /// Lower corner (m).
        min: [f64; 2],
        /// Upper corner (m).
        max: [f64; 2],
        /// Layer thickness λ (m).
        thickness: f64,
        /// Triangle spacing (m); default: thickness-independent, set by the caller.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        spacing: Option<f64>,
    },
    /// Flat shapes (letters) bounded by closed polygons (even–odd fill, so inner rings are
    /// holes), laid as a sheet of the given thickness.
    Polygons {
        /// Closed rings of canvas points (m); the last point joins the first.
        polygons: Vec<Vec<[f64; 2]>>,
        /// Layer thickness λ (m).
        thickness: f64,
        /// Triangle spacing (m).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        spacing: Option<f64>,
    },
    /// Flat shapes from a greyscale mask image (dark = paint by default), stretched over the
    /// canvas rectangle `[min, max]`, laid as a sheet of the given thickness.
    Mask {
        /// Image file (PNG), relative to the file that names it.
        path: String,
        /// Lower corner of the image on the canvas (m).
        min: [f64; 2],
        /// Upper corner (m).
        max: [f64; 2],
        /// Layer thickness λ (m).
        thickness: f64,
        /// Luminance (0–1) below which a pixel is paint; default 0.5.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        threshold: Option<f64>,
        /// Paint where the image is light instead of dark.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        invert: bool,
        /// Triangle spacing (m).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        spacing: Option<f64>,
    },
}

/// Most elements (tets or triangles) one piece of paint may create. More is rejected with an
/// error naming the spacing or cell count, rather than a build that exhausts memory.
pub const MAX_ELEMENTS: f64 = 5.0e6;

/// Lattice cells across a glob's diameter, and sheet spacings across the shorter side of
/// its bounding rectangle, in [`CanvasPaint::natural_spacing`].
pub const NATURAL_GLOB_CELLS: f64 = 12.0;
/// See [`NATURAL_GLOB_CELLS`].
pub const NATURAL_SHEET_DIVISIONS: f64 = 24.0;

/// A piece of paint that cannot be built: `key` is the path of the offending value relative
/// to the paint object (`radius`, `polygons[2][0]`, `path`, `spacing`; `canvas_z` for the
/// call's own plane height), `message` says what is wrong and, for files, names the path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct CanvasPaintError {
    /// Path of the value relative to the paint object.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

fn err(key: impl Into<String>, message: impl Into<String>) -> CanvasPaintError {
    CanvasPaintError {
        key: key.into(),
        message: message.into(),
    }
}

fn positive(key: &str, v: f64) -> Result<f64, CanvasPaintError> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(err(
            key,
            format!("must be a positive finite length, got {v}"),
        ))
    }
}

fn finite2(key: &str, p: [f64; 2]) -> Result<(), CanvasPaintError> {
    if p.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(err(key, format!("must be finite, got {p:?}")))
    }
}

/// Checks a canvas rectangle: finite corners, `max > min` on both axes.
fn rect(min: [f64; 2], max: [f64; 2]) -> Result<[f64; 2], CanvasPaintError> {
    finite2("min", min)?;
    finite2("max", max)?;
    if !(max[0] > min[0] && max[1] > min[1]) {
        return Err(err(
            "max",
            format!("must exceed min on both axes, got min {min:?}, max {max:?}"),
        ));
    }
    Ok([max[0] - min[0], max[1] - min[1]])
}

/// The spacing a sheet is meshed at: its own, else the caller's default.
fn spacing(given: Option<f64>, default: f64) -> Result<f64, CanvasPaintError> {
    match given {
        Some(s) => positive("spacing", s),
        None if default > 0.0 && default.is_finite() => Ok(default),
        None => Err(err(
            "spacing",
            format!(
                "not given, and the default spacing {default} m is not a positive finite length"
            ),
        )),
    }
}

fn too_many(key: &str, estimate: f64, what: &str) -> Result<(), CanvasPaintError> {
    if estimate > MAX_ELEMENTS {
        Err(err(
            key,
            format!(
                "would make about {estimate:.3e} {what} (at most {MAX_ELEMENTS:e}); use a coarser spacing"
            ),
        ))
    } else {
        Ok(())
    }
}

impl CanvasPaint {
    /// The kind as written in files (`glob`, `layer`, `polygons`, `mask`).
    pub fn kind(&self) -> &'static str {
        match self {
            CanvasPaint::Glob { .. } => "glob",
            CanvasPaint::Layer { .. } => "layer",
            CanvasPaint::Polygons { .. } => "polygons",
            CanvasPaint::Mask { .. } => "mask",
        }
    }

    /// The canvas rectangle the paint's own values span (m): a glob's bounding square, a
    /// layer's or mask's `[min, max]`, the polygons' bounding box. `None` without points.
    pub fn bounds(&self) -> Option<([f64; 2], [f64; 2])> {
        match self {
            CanvasPaint::Glob { center, radius, .. } => Some((
                [center[0] - radius, center[1] - radius],
                [center[0] + radius, center[1] + radius],
            )),
            CanvasPaint::Layer { min, max, .. } | CanvasPaint::Mask { min, max, .. } => {
                Some((*min, *max))
            }
            CanvasPaint::Polygons { polygons, .. } => {
                let mut pts = polygons.iter().flatten();
                let first = *pts.next()?;
                Some(pts.fold((first, first), |(lo, hi), p| {
                    (
                        [lo[0].min(p[0]), lo[1].min(p[1])],
                        [hi[0].max(p[0]), hi[1].max(p[1])],
                    )
                }))
            }
        }
    }

    /// A mesh spacing from the paint's own size, for callers with no length scale of their
    /// own (a scene shape without `length_scale`): a glob's diameter / [`NATURAL_GLOB_CELLS`]
    /// (12 cells, like the demo dome), a sheet's shorter bounding side /
    /// [`NATURAL_SHEET_DIVISIONS`]. `None` when the values give no positive finite size (the
    /// build then names the bad key).
    pub fn natural_spacing(&self) -> Option<f64> {
        let s = match self {
            CanvasPaint::Glob { radius, .. } => 2.0 * radius / NATURAL_GLOB_CELLS,
            _ => {
                let (lo, hi) = self.bounds()?;
                (hi[0] - lo[0]).min(hi[1] - lo[1]) / NATURAL_SHEET_DIVISIONS
            }
        };
        (s > 0.0 && s.is_finite()).then_some(s)
    }
}

/// Meshes `paint` on the canvas plane z = `canvas_z` into `c` and returns the indices of the
/// particles it added.
///
/// `attr` gives material, density ρ, velocity, temperature and meshing length scale (a
/// non-positive `attr.length_scale` is replaced by the one the mesh was built at, see the
/// module docs). `default_spacing` (m) is used where the paint gives no `spacing` (sheets)
/// or no `cells` (globs). `base_dir` resolves a relative mask `path` (the directory of the
/// file that names it).
///
/// Every value is checked before anything is added, so on an error `c` is unchanged:
/// lengths (radius, height, thickness, spacing) positive and finite, points finite,
/// `min < max` on both axes, rings with ≥ 3 distinct points and non-zero area, `cells ≥ 2`,
/// threshold in [0, 1], the mask a readable PNG with some paint in it, and at most
/// [`MAX_ELEMENTS`] elements.
pub fn add_canvas_paint(
    c: &mut Complex,
    paint: &CanvasPaint,
    canvas_z: f64,
    attr: ShapeAttributes,
    default_spacing: f64,
    base_dir: &Path,
) -> Result<Range<usize>, CanvasPaintError> {
    if !canvas_z.is_finite() {
        return Err(err("canvas_z", format!("must be finite, got {canvas_z}")));
    }
    let first = c.particles.len();
    let mut a = attr;
    let own_h = !(attr.length_scale > 0.0 && attr.length_scale.is_finite());
    match paint {
        CanvasPaint::Glob {
            center,
            radius,
            height,
            cells,
        } => {
            finite2("center", *center)?;
            let r = positive("radius", *radius)?;
            let h = match height {
                Some(h) => positive("height", *h)?,
                None => r,
            };
            let n = match cells {
                Some(n) if *n < 2 => {
                    return Err(err("cells", format!("must be at least 2, got {n}")));
                }
                Some(n) => *n as f64,
                None => {
                    let s = spacing(None, default_spacing).map_err(|e| err("cells", e.message))?;
                    (2.0 * r / s).round().max(4.0)
                }
            };
            // Half the n×n×n/2 lattice box is kept in proportion π/6, 6 tets per cube.
            too_many("cells", std::f64::consts::PI / 2.0 * n.powi(3), "tets")?;
            let n = n as usize;
            let cell = 2.0 * r / n as f64;
            if own_h {
                a.length_scale = LATTICE_H * cell * (h / r).min(1.0);
            }
            let centre = DVec3::new(center[0], center[1], canvas_z);
            build::add_tet_dome(c, centre, r, n, a);
            if h != r {
                // Scaling z by k scales every tet volume, hence every lattice mass, by k.
                let k = h / r;
                for x in &mut c.particles.x[first..] {
                    x.z = canvas_z + (x.z - canvas_z) * k;
                }
                for m in &mut c.particles.mass[first..] {
                    *m *= k;
                }
            }
        }
        CanvasPaint::Layer {
            min,
            max,
            thickness,
            spacing: own,
        } => {
            let d = rect(*min, *max)?;
            let t = positive("thickness", *thickness)?;
            let s = spacing(*own, default_spacing)?;
            let n = d.map(|d| (d / s).round().max(1.0));
            too_many("spacing", 2.0 * n[0] * n[1], "triangles")?;
            let n = n.map(|n| n as usize);
            if own_h {
                a.length_scale = (d[0] / n[0] as f64).min(d[1] / n[1] as f64);
            }
            build::add_sheet(
                c,
                DVec3::new(min[0], min[1], canvas_z),
                DVec3::new(d[0], 0.0, 0.0),
                DVec3::new(0.0, d[1], 0.0),
                n,
                [false, false],
                t,
                a,
            );
        }
        CanvasPaint::Polygons {
            polygons,
            thickness,
            spacing: own,
        } => {
            if polygons.is_empty() {
                return Err(err("polygons", "needs at least one ring"));
            }
            let mut rings = Vec::with_capacity(polygons.len());
            let (mut area, mut perimeter) = (0.0, 0.0);
            for (k, ring) in polygons.iter().enumerate() {
                for (i, p) in ring.iter().enumerate() {
                    finite2(&format!("polygons[{k}][{i}]"), *p)?;
                }
                let key = format!("polygons[{k}]");
                let r = polygon_fill::dedup_ring(ring);
                if r.len() < 3 {
                    return Err(err(
                        key,
                        format!(
                            "a ring needs at least 3 distinct points, got {} of {}",
                            r.len(),
                            ring.len()
                        ),
                    ));
                }
                let len: f64 = (0..r.len())
                    .map(|i| {
                        let (p, q) = (r[i], r[(i + 1) % r.len()]);
                        ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt()
                    })
                    .sum();
                let ar = polygon_fill::signed_area(&r).abs();
                if !(ar > 1e-12 * len * len) {
                    return Err(err(
                        key,
                        format!("the ring has zero area ({ar:e} m²): its points are collinear"),
                    ));
                }
                area += ar;
                perimeter += len;
                rings.push(r);
            }
            let t = positive("thickness", *thickness)?;
            let s = spacing(*own, default_spacing)?;
            too_many(
                "spacing",
                polygon_fill::estimated_triangles(area, perimeter, s),
                "triangles",
            )?;
            let mesh = polygon_fill::triangulate(&rings, s).map_err(|m| err("polygons", m))?;
            if own_h {
                a.length_scale = s;
            }
            push_sheet(c, &mesh, canvas_z, t, a);
        }
        CanvasPaint::Mask {
            path,
            min,
            max,
            thickness,
            threshold,
            invert,
            spacing: own,
        } => {
            let d = rect(*min, *max)?;
            let t = positive("thickness", *thickness)?;
            let threshold = threshold.unwrap_or(0.5);
            if !(0.0..=1.0).contains(&threshold) {
                return Err(err(
                    "threshold",
                    format!("must lie in [0, 1], got {threshold}"),
                ));
            }
            let s = spacing(*own, default_spacing)?;
            too_many(
                "spacing",
                polygon_fill::estimated_triangles(d[0] * d[1], 2.0 * (d[0] + d[1]), s),
                "triangles",
            )?;
            let file = base_dir.join(path);
            let img = MaskImage::load(&file).map_err(|m| err("path", m))?;
            if img.paint_pixels(threshold, *invert) == 0 {
                return Err(err(
                    "path",
                    format!(
                        "'{}' has no pixel {} luminance {threshold}: nothing to paint",
                        file.display(),
                        if *invert { "above" } else { "below" }
                    ),
                ));
            }
            let rings = mask::canvas_rings(&img, threshold, *invert, *min, *max, s);
            if rings.is_empty() {
                return Err(err(
                    "spacing",
                    format!(
                        "every painted feature of '{}' is smaller than about the spacing {s} m",
                        file.display()
                    ),
                ));
            }
            let mesh = polygon_fill::triangulate(&rings, s)
                .map_err(|m| err("path", format!("'{}': {m}", file.display())))?;
            if own_h {
                a.length_scale = s;
            }
            push_sheet(c, &mesh, canvas_z, t, a);
        }
    }
    Ok(first..c.particles.len())
}

/// Adds a planar sheet mesh at height `z` with thickness λ, each particle's mass ρλ·ΣA_f/3
/// (the rule of [`build::add_sheet`]).
fn push_sheet(c: &mut Complex, mesh: &SheetMesh, z: f64, thickness: f64, a: ShapeAttributes) {
    let base = c.particles.len() as u32;
    for p in &mesh.points {
        c.particles.push(
            DVec3::new(p[0], p[1], z),
            a.velocity,
            0.0,
            a.density,
            thickness,
            a.temperature,
            a.length_scale,
            a.material,
        );
    }
    for t in &mesh.tris {
        let [p, q, r] = t.map(|i| base + i);
        c.tris.push([p, q, r]);
        let area = 0.5 * c.edge(p, q).cross(c.edge(p, r)).length();
        for w in [p, q, r] {
            c.particles.mass[w as usize] += a.density * thickness * area / 3.0;
        }
    }
}
