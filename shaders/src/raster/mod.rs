//! Rasterising the paint complex onto the canvas (docs/rendering.md §1): per pixel of a
//! [`RasterGrid`], the height of the paint column H (m) and the volume-weighted mean of a
//! per-particle channel (pigment concentrations).
//!
//! A canvas image sees the column of paint, so every element is projected along z onto the
//! canvas plane (the plane's height does not matter) and turned into [`footprint::Footprint`]s,
//! triangles of the plane carrying a linear column thickness:
//!
//! | element | volume (Eq. 4) | footprint |
//! |---|---|---|
//! | tet | its volume V | the tent of the vertical chord length, 3–4 triangles ([`tet`]) |
//! | free triangle | A · mean(λ) | the projected triangle, column λ/\|n_z\| ([`sheet`]) |
//! | free segment | L (π/4) mean(λ²) | a strip of width λ̄, column ∝ λ² ([`filament`]) |
//! | droplet (isolated particle) | m/ρ | the projected sphere, 2√(r² − d²) ([`droplet`]) |
//!
//! Each element's footprints are rescaled so that they hold exactly its volume, then
//! integrated exactly over every pixel ([`deposit`], by polygon clipping), so
//! `total_volume() + volume_outside = paint_volume` to rounding at any resolution; paint
//! beyond the grid is reported in [`CanvasRaster::volume_outside`]. For a complex whose
//! thicknesses satisfy ρ W_n = m_n (the thickness update of
//! [`furrow_core::complex::ControlVolumes`], and every freshly built canvas paint), `paint_volume`
//! is Σ m/ρ. Elements whose projection is degenerate to rounding (a sheet or filament seen
//! edge-on, a sliver tet) get a footprint widened to their thickness, or are laid as a
//! droplet of their volume: they never blow up.
//!
//! Each element carries one concentration vector, the volume-weighted mean of its vertices'
//! channel values (tet: plain mean, each vertex holding V/4; sheet: weights λ_n; filament:
//! weights λ_n²); a pixel's concentration is the mean of its elements' vectors weighted by
//! the volume each puts in the pixel, 0 where there is no paint.
//!
//! Deterministic and parallel (rayon): elements are measured in parallel into an ordered
//! list; pixel rows are cut into fixed bands that each read the footprints reaching them in
//! element order and write only their own rows. The result is bit-identical for any thread
//! count.
//!
//! Files: [`grid`] (the pixel grid), [`canvas`] (the result), [`footprint`] (the common
//! shape), [`tet`], [`sheet`], [`filament`], [`droplet`] (elements → footprints), [`clip`]
//! (polygon clipping and exact integrals), [`deposit`] (footprints → pixels), [`smooth`]
//! (the volume-conserving blur below the mesh resolution that shading uses).
//!
//! ```
//! use std::path::Path;
//! use furrow_core::complex::Complex;
//! use furrow_shaders::raster::{RasterGrid, rasterize};
//! use furrow_core::scene::build::ShapeAttributes;
//! use furrow_core::scene::canvas_paint::{CanvasPaint, add_canvas_paint};
//! use glam::DVec3;
//!
//! // A 2 mm glob of tets on the canvas, seen on a 64 × 64 grid of 5 mm.
//! let mut c = Complex::default();
//! let attr = ShapeAttributes {
//!     material: 0, density: 1200.0, velocity: DVec3::ZERO, temperature: 0.0, length_scale: 0.0,
//! };
//! let glob = CanvasPaint::Glob { center: [0.0, 0.0], radius: 2e-3, height: None, cells: Some(8) };
//! add_canvas_paint(&mut c, &glob, 0.0, attr, 1e-3, Path::new(".")).unwrap();
//! let grid = RasterGrid::covering(-2.5e-3, -2.5e-3, 2.5e-3, 2.5e-3, 64, 64).unwrap();
//! let r = rasterize(&c, None, &grid).unwrap();
//! let volume = c.particles.total_mass() / 1200.0;
//! assert!((r.total_volume() - volume).abs() < 1e-9 * volume);
//! // The dome is as tall as its radius at the centre.
//! assert!((r.height_at(32, 32) - 2e-3).abs() < 0.05 * 2e-3);
//! ```

pub mod canvas;
pub mod clip;
pub mod deposit;
pub mod droplet;
pub mod filament;
pub mod footprint;
pub mod grid;
pub mod sheet;
pub mod smooth;
pub mod tet;

#[cfg(test)]
mod tests;

use glam::DVec3;
use rayon::prelude::*;

pub use canvas::CanvasRaster;
pub use grid::RasterGrid;

use deposit::{BAND_ROWS, Prim};
use footprint::Footprint;
use furrow_core::complex::{Complex, Incidence};

/// Why a complex cannot be rasterised.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RasterError {
    /// The grid is invalid.
    #[error("raster grid: {0}")]
    Grid(String),
    /// The named channel does not exist.
    #[error("no channel named '{name}' (the complex has: {available})")]
    MissingChannel {
        /// The name asked for.
        name: String,
        /// The channels there are, comma-separated.
        available: String,
    },
    /// A channel's data does not fit its width and the particle count.
    #[error("channel '{name}' holds {len} values, not {width} per particle × {particles}")]
    ChannelLength {
        /// Channel name.
        name: String,
        /// Values stored.
        len: usize,
        /// Declared width.
        width: usize,
        /// Particle count.
        particles: usize,
    },
    /// An element refers to a particle that does not exist.
    #[error("{kind} {element} refers to particle {particle}, but there are only {count}")]
    BadIndex {
        /// "tet", "triangle" or "segment".
        kind: &'static str,
        /// Element index.
        element: usize,
        /// The particle index.
        particle: u32,
        /// Particle count.
        count: usize,
    },
    /// A particle attribute the raster needs is missing, not finite or out of range.
    #[error("particle {particle}: {what}")]
    BadParticle {
        /// Particle index.
        particle: usize,
        /// What is wrong.
        what: String,
    },
}

/// One element's share of the work: its volume, its prims, the volume that found no
/// footprint (0 but for pathological geometry), its concentration vector.
struct Element {
    volume: f64,
    prims: Vec<Prim>,
    lost: f64,
    pigment: Vec<f64>,
}

/// What an element is, by index into the complex.
#[derive(Clone, Copy)]
enum Kind {
    Tet(usize),
    Tri(usize),
    Seg(usize),
    Drop(usize),
}

/// Rasterises `complex` onto `grid`: the paint column height per pixel and, with `channel`,
/// the volume-weighted mean of that per-particle channel (see the module docs for the
/// method).
///
/// Errors: an invalid grid, a missing channel or one whose length does not match, an element
/// index out of range, a non-finite position, thickness or channel value, a negative
/// thickness, or a droplet without positive finite mass and density.
pub fn rasterize(
    complex: &Complex,
    channel: Option<&str>,
    grid: &RasterGrid,
) -> Result<CanvasRaster, RasterError> {
    grid.validate()?;
    check(complex)?;
    let p = &complex.particles;
    let n = p.len();
    let (width, values): (usize, &[f64]) = match channel {
        None => (0, &[]),
        Some(name) => {
            let Some(ch) = p.channels.iter().find(|ch| ch.name == name) else {
                return Err(RasterError::MissingChannel {
                    name: name.into(),
                    available: p
                        .channels
                        .iter()
                        .map(|ch| ch.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            };
            if ch.data.len() != n * ch.width {
                return Err(RasterError::ChannelLength {
                    name: name.into(),
                    len: ch.data.len(),
                    width: ch.width,
                    particles: n,
                });
            }
            if let Some(k) = ch.data.iter().position(|v| !v.is_finite()) {
                return Err(RasterError::BadParticle {
                    particle: k / ch.width,
                    what: format!("channel '{name}' value {} is not finite", ch.data[k]),
                });
            }
            (ch.width, &ch.data)
        }
    };
    let inc = Incidence::new(complex);
    let mut kinds: Vec<Kind> = (0..complex.tets.len()).map(Kind::Tet).collect();
    kinds.extend((0..complex.tris.len()).map(Kind::Tri));
    kinds.extend((0..complex.segs.len()).map(Kind::Seg));
    for i in 0..n {
        if inc.is_point(i) {
            let positive = |v: f64| v > 0.0 && v.is_finite();
            if !(positive(p.mass[i]) && positive(p.density[i])) {
                return Err(RasterError::BadParticle {
                    particle: i,
                    what: format!(
                        "a droplet needs positive finite mass and density, got {} kg, {} kg/m³",
                        p.mass[i], p.density[i]
                    ),
                });
            }
            kinds.push(Kind::Drop(i));
        }
    }

    let elements: Vec<Element> = kinds
        .par_iter()
        .enumerate()
        .map(|(e, &kind)| element(complex, kind, e as u32, grid, width, values))
        .collect();
    let paint_volume: f64 = elements.iter().map(|e| e.volume).sum();
    let lost: f64 = elements.iter().map(|e| e.lost).sum();
    let mut pigment = Vec::with_capacity(elements.len() * width);
    let mut prims = Vec::with_capacity(elements.iter().map(|e| e.prims.len()).sum());
    for e in elements {
        pigment.extend_from_slice(&e.pigment);
        prims.extend(e.prims);
    }
    let (cols, rows) = (grid.cols, grid.rows);
    let outside: Vec<f64> = prims
        .par_iter()
        .map(|q| (q.total() - q.inside(cols, rows)).max(0.0))
        .collect();
    let volume_outside = lost + outside.iter().sum::<f64>() * grid.pixel_area();

    // Bin the prims by band, each band's list in prim order.
    let bands = rows.div_ceil(BAND_ROWS);
    let spans: Vec<(usize, usize)> = prims
        .par_iter()
        .map(|q| {
            let (first, end) = q.row_span(rows);
            if first < end {
                (first / BAND_ROWS, (end - 1) / BAND_ROWS + 1)
            } else {
                (0, 0)
            }
        })
        .collect();
    let mut start = vec![0usize; bands + 1];
    for &(b0, b1) in &spans {
        for b in b0..b1 {
            start[b + 1] += 1;
        }
    }
    for b in 0..bands {
        start[b + 1] += start[b];
    }
    let mut fill = start.clone();
    let mut list = vec![0u32; start[bands]];
    for (k, &(b0, b1)) in spans.iter().enumerate() {
        for b in b0..b1 {
            list[fill[b]] = k as u32;
            fill[b] += 1;
        }
    }

    let parts: Vec<(Vec<f64>, Vec<f64>)> = (0..bands)
        .into_par_iter()
        .map(|b| {
            let (r0, r1) = (b * BAND_ROWS, ((b + 1) * BAND_ROWS).min(rows));
            let mut h = vec![0.0; (r1 - r0) * cols];
            let mut c = vec![0.0; h.len() * width];
            for &k in &list[start[b]..start[b + 1]] {
                let q = &prims[k as usize];
                let e = q.element as usize;
                q.deposit(
                    r0,
                    r1,
                    cols,
                    &mut h,
                    &mut c,
                    &pigment[e * width..(e + 1) * width],
                );
            }
            if width > 0 {
                for (hi, ci) in h.iter().zip(c.chunks_exact_mut(width)) {
                    let inv = if *hi > 0.0 { 1.0 / hi } else { 0.0 };
                    ci.iter_mut().for_each(|v| *v *= inv);
                }
            }
            (h, c)
        })
        .collect();
    let mut height = Vec::with_capacity(grid.len());
    let mut conc = Vec::with_capacity(grid.len() * width);
    for (h, c) in parts {
        height.extend(h);
        conc.extend(c);
    }
    Ok(CanvasRaster {
        grid: *grid,
        height,
        pigment_width: width,
        pigment: conc,
        volume_outside,
        paint_volume,
    })
}

/// Checks what the raster reads: attribute lengths, finite positions, finite non-negative
/// thickness, element indices.
fn check(c: &Complex) -> Result<(), RasterError> {
    let p = &c.particles;
    let n = p.len();
    for (what, len) in [
        ("mass", p.mass.len()),
        ("density", p.density.len()),
        ("thickness", p.thickness.len()),
    ] {
        if len != n {
            return Err(RasterError::BadParticle {
                particle: len.min(n),
                what: format!("{what} has {len} entries for {n} particles"),
            });
        }
    }
    for i in 0..n {
        if !p.x[i].is_finite() {
            return Err(RasterError::BadParticle {
                particle: i,
                what: format!("non-finite position {:?}", p.x[i]),
            });
        }
        if !(p.thickness[i] >= 0.0 && p.thickness[i].is_finite()) {
            return Err(RasterError::BadParticle {
                particle: i,
                what: format!("thickness {} is negative or not finite", p.thickness[i]),
            });
        }
    }
    fn indices<const K: usize>(
        kind: &'static str,
        elems: &[[u32; K]],
        n: usize,
    ) -> Result<(), RasterError> {
        for (element, vs) in elems.iter().enumerate() {
            if let Some(&particle) = vs.iter().find(|&&v| v as usize >= n) {
                return Err(RasterError::BadIndex {
                    kind,
                    element,
                    particle,
                    count: n,
                });
            }
        }
        Ok(())
    }
    indices("tet", &c.tets, n)?;
    indices("triangle", &c.tris, n)?;
    indices("segment", &c.segs, n)
}

/// Vertex positions of an element, unwrapped around its first vertex (minimum image).
fn positions<const K: usize>(c: &Complex, vs: [u32; K]) -> [DVec3; K] {
    let x0 = c.particles.x[vs[0] as usize];
    vs.map(|v| x0 + c.edge(vs[0], v))
}

/// The weighted mean of the vertices' channel rows (plain mean when the weights vanish).
fn mean_row(values: &[f64], width: usize, vs: &[u32], weights: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; width];
    if width == 0 {
        return out;
    }
    let total: f64 = weights.iter().sum();
    for (k, &v) in vs.iter().enumerate() {
        let w = if total > 0.0 {
            weights[k] / total
        } else {
            1.0 / vs.len() as f64
        };
        let row = &values[v as usize * width..(v as usize + 1) * width];
        for (o, &r) in out.iter_mut().zip(row) {
            *o += w * r;
        }
    }
    out
}

/// Measures one element: volume, normalised prims, concentration vector.
fn element(
    c: &Complex,
    kind: Kind,
    e: u32,
    grid: &RasterGrid,
    width: usize,
    values: &[f64],
) -> Element {
    let p = &c.particles;
    let (volume, footprints, centre, pigment) = match kind {
        Kind::Tet(t) => {
            let vs = c.tets[t];
            let x = positions(c, vs);
            let v = c.tet_signed_volume(t).abs();
            let centre = (x[0] + x[1] + x[2] + x[3]) / 4.0;
            let fp = tet::tet_footprints(x).unwrap_or_default();
            (v, fp, centre, mean_row(values, width, &vs, &[1.0; 4]))
        }
        Kind::Tri(f) => {
            let vs = c.tris[f];
            let x = positions(c, vs);
            let l = vs.map(|v| p.thickness[v as usize]);
            let (v, fp) = sheet::sheet_footprints(x, l);
            (
                v,
                fp,
                (x[0] + x[1] + x[2]) / 3.0,
                mean_row(values, width, &vs, &l),
            )
        }
        Kind::Seg(s) => {
            let vs = c.segs[s];
            let x = positions(c, vs);
            let l = vs.map(|v| p.thickness[v as usize]);
            let (v, fp) = filament::filament_footprints(x, l);
            let w = l.map(|l| l * l);
            (v, fp, (x[0] + x[1]) / 2.0, mean_row(values, width, &vs, &w))
        }
        Kind::Drop(i) => {
            let v = p.mass[i] / p.density[i];
            let fp = droplet::droplet_footprints(p.x[i], v);
            (v, fp, p.x[i], mean_row(values, width, &[i as u32], &[1.0]))
        }
    };
    let mut out = Element {
        volume,
        prims: Vec::new(),
        lost: 0.0,
        pigment,
    };
    if !(volume > 0.0) {
        return out;
    }
    let prims = normalised(&footprints, volume, e, grid).or_else(|| {
        normalised(
            &droplet::droplet_footprints(centre, volume),
            volume,
            e,
            grid,
        )
    });
    match prims {
        Some(prims) => out.prims = prims,
        None => out.lost = volume,
    }
    out
}

/// The footprints in grid coordinates, rescaled to hold `volume` (m³); `None` when they hold
/// nothing to rounding.
fn normalised(fp: &[Footprint], volume: f64, e: u32, grid: &RasterGrid) -> Option<Vec<Prim>> {
    let mut prims: Vec<Prim> = fp
        .iter()
        .filter_map(|f| Prim::new(f.p.map(|q| grid.to_grid(q)), f.f, e))
        .collect();
    let raw: f64 = prims.iter().map(|q| q.total()).sum::<f64>() * grid.pixel_area();
    let k = volume / raw;
    if !(raw > 0.0 && k.is_finite() && k > 0.0) {
        return None;
    }
    prims.iter_mut().for_each(|q| q.scale(k));
    Some(prims)
}
