//! Outlet geometry: the outlet frame, the cross-section layouts, and the *band* between two
//! consecutive layers (its elements, nominal measures and per-vertex mass shares of Eq. 4).
//!
//! Everything here is a pure function of the shape, the spacing and (for the slot's
//! alternating diagonals) the layer index, so the same inputs give the same bits.

use std::f64::consts::PI;

use glam::{DVec2, DVec3};

use super::OutletShape;
use crate::complex::{Complex, geometry};

/// A band is joined to the previous layer only if each of its elements measures between
/// these fractions of its nominal measure in the current positions.
pub const JOIN_RANGE: (f64, f64) = (0.1, 10.0);

/// The outlet frame (e1, e2) for the unit direction `d`: e1 is the projection onto the
/// outlet plane of the world axis least aligned with d (ties: x, then y, then z), e2 = d × e1,
/// so (e1, e2, d) is right-handed.
pub fn frame(d: DVec3) -> (DVec3, DVec3) {
    let a = d.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        DVec3::X
    } else if a.y <= a.z {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let e1 = (axis - d * axis.dot(d)).normalize();
    (e1, d.cross(e1))
}

/// Number of hexagonal rings of a Disk: round(radius/spacing), at least 1.
pub fn disk_rings(radius: f64, spacing: f64) -> usize {
    ((radius / spacing).round() as usize).max(1)
}

/// Number of points across a Slot: round(width/spacing) + 1, at least 2.
pub fn slot_points(width: f64, spacing: f64) -> usize {
    ((width / spacing).round() as usize).max(1) + 1
}

/// Particles per layer, in floating point (so absurd sizes do not overflow; validation
/// compares it with its limit before anything is allocated).
pub fn layer_size(shape: &OutletShape, spacing: f64) -> f64 {
    match *shape {
        OutletShape::Disk { radius } => {
            let r = (radius / spacing).round().max(1.0);
            1.0 + 3.0 * r * (r + 1.0)
        }
        OutletShape::Slot { width, .. } => (width / spacing).round().max(1.0) + 1.0,
        OutletShape::Round { .. } => 1.0,
    }
}

/// One layer's points in outlet coordinates (along e1, e2), and for a Disk its triangulation
/// (counter-clockwise about d).
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// Point positions relative to the outlet centre (m).
    pub points: Vec<DVec2>,
    /// Triangles of the Disk's cross-section (empty otherwise).
    pub triangles: Vec<[u32; 3]>,
}

impl Section {
    /// The layout of `shape` at particle spacing `spacing` (see the module docs of
    /// [`crate::source`]). The shape must be valid.
    pub fn new(shape: &OutletShape, spacing: f64) -> Section {
        match *shape {
            OutletShape::Disk { radius } => disk(radius, spacing),
            OutletShape::Slot { width, .. } => {
                let n = slot_points(width, spacing);
                let points = (0..n)
                    .map(|i| DVec2::new(width * (i as f64 / (n - 1) as f64 - 0.5), 0.0))
                    .collect();
                Section {
                    points,
                    triangles: Vec::new(),
                }
            }
            OutletShape::Round { .. } => Section {
                points: vec![DVec2::ZERO],
                triangles: Vec::new(),
            },
        }
    }
}

/// The Disk layout: R rings, ring j of 6j points at equal angles on radius j·a·f with
/// a = radius/R, connected like the hexagonal lattice (per sector and ring, j "up" triangles
/// on the outer ring and j − 1 "down" triangles on the inner one: 6R² in all). The scale
/// f = sqrt(θ / sin θ), θ = π/(3R), makes the area of the boundary 6R-gon (circumradius
/// ρ = R a f), 3R ρ² sin θ, equal π radius² exactly: the emitted column has the flux of the
/// nominal disk. The triangles are near-equilateral (edges a f radially, a f to 1.05 a f
/// along the rings).
fn disk(radius: f64, spacing: f64) -> Section {
    let r = disk_rings(radius, spacing);
    let theta = PI / (3 * r) as f64;
    let step = radius / r as f64 * (theta / theta.sin()).sqrt();
    let start = |j: usize| if j == 0 { 0 } else { 1 + 3 * j * (j - 1) };
    let mut points = vec![DVec2::ZERO];
    for j in 1..=r {
        let count = 6 * j;
        for i in 0..count {
            let phi = 2.0 * PI * i as f64 / count as f64;
            points.push(j as f64 * step * DVec2::new(phi.cos(), phi.sin()));
        }
    }
    let mut triangles = Vec::with_capacity(6 * r * r);
    for j in 1..=r {
        for s in 0..6 {
            let outer = |m: usize| (start(j) + (s * j + m) % (6 * j)) as u32;
            let inner = |m: usize| {
                if j == 1 {
                    0
                } else {
                    (start(j - 1) + (s * (j - 1) + m) % (6 * (j - 1))) as u32
                }
            };
            for m in 0..j {
                triangles.push([outer(m), outer(m + 1), inner(m)]);
            }
            for m in 0..j - 1 {
                triangles.push([inner(m), outer(m + 1), inner(m + 1)]);
            }
        }
    }
    Section { points, triangles }
}

/// The elements between the previous layer and a new one, in a combined numbering: vertex
/// v < n is point v of the previous layer, v ≥ n point v − n of the new layer.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// Points per layer.
    pub n: usize,
    /// Tets (Disk), positively oriented.
    pub tets: Vec<[u32; 4]>,
    /// Free triangles (Slot), normals along +e2.
    pub tris: Vec<[u32; 3]>,
    /// Free segments (Round), from the previous layer to the new one.
    pub segs: Vec<[u32; 2]>,
    /// Nominal measure of each element (volume, area or length), in the order of the one
    /// non-empty list above.
    pub measure: Vec<f64>,
    /// Mass share of each combined vertex (kg): Σ of ρ V_t/4, ρ λ A_f/3 or ρ (π/4) λ² L_s/2.
    pub share: Vec<f64>,
    /// Nominal volume of the band (m³): Σ V_t, Σ λ A_f or Σ (π/4) λ² L_s.
    pub volume: f64,
}

impl Band {
    /// The band that joins layer `layer − 1` to layer `layer` of `section` (both of `shape`),
    /// in the nominal geometry: the previous layer one spacing downstream of the new one.
    /// Fluid density `rho`.
    pub fn new(shape: &OutletShape, section: &Section, spacing: f64, rho: f64, layer: u64) -> Band {
        let n = section.points.len();
        // Combined vertex positions in the (e1, e2, d) frame.
        let pos = |v: u32| {
            let v = v as usize;
            let p = section.points[v % n];
            DVec3::new(p.x, p.y, if v < n { spacing } else { 0.0 })
        };
        let (prev, new) = (|i: u32| i, |i: u32| n as u32 + i);
        let mut band = Band {
            n,
            tets: Vec::new(),
            tris: Vec::new(),
            segs: Vec::new(),
            measure: Vec::new(),
            share: vec![0.0; 2 * n],
            volume: 0.0,
        };
        let lambda = shape.thickness();
        match *shape {
            OutletShape::Disk { .. } => {
                for tri in &section.triangles {
                    let mut s = *tri;
                    s.sort_unstable();
                    let [a, b, c] = s;
                    // Every quad (p < q) of the prism takes the diagonal prev(p)–new(q): the
                    // same choice in both prisms that share it, and never a cycle.
                    let split = [
                        [prev(a), prev(b), prev(c), new(c)],
                        [prev(a), prev(b), new(b), new(c)],
                        [prev(a), new(a), new(b), new(c)],
                    ];
                    for mut t in split {
                        let [p, q, r, w] = t.map(pos);
                        let mut vol = geometry::tet_signed_volume(q - p, r - p, w - p);
                        if vol < 0.0 {
                            t.swap(2, 3);
                            vol = -vol;
                        }
                        for &v in &t {
                            band.share[v as usize] += rho * vol / 4.0;
                        }
                        band.tets.push(t);
                        band.measure.push(vol);
                        band.volume += vol;
                    }
                }
            }
            OutletShape::Slot { .. } => {
                for i in 0..n as u32 - 1 {
                    let pair = if (i as u64 + layer).is_multiple_of(2) {
                        [
                            [prev(i), prev(i + 1), new(i + 1)],
                            [prev(i), new(i + 1), new(i)],
                        ]
                    } else {
                        [
                            [prev(i), prev(i + 1), new(i)],
                            [prev(i + 1), new(i + 1), new(i)],
                        ]
                    };
                    for mut f in pair {
                        let [p, q, r] = f.map(pos);
                        let normal = (q - p).cross(r - p);
                        if normal.y < 0.0 {
                            f.swap(1, 2);
                        }
                        let area = 0.5 * normal.length();
                        for &v in &f {
                            band.share[v as usize] += rho * lambda * area / 3.0;
                        }
                        band.tris.push(f);
                        band.measure.push(area);
                        band.volume += lambda * area;
                    }
                }
            }
            OutletShape::Round { .. } => {
                let length = spacing;
                let cross = 0.25 * PI * lambda * lambda;
                for v in [prev(0), new(0)] {
                    band.share[v as usize] += rho * cross * length / 2.0;
                }
                band.segs.push([prev(0), new(0)]);
                band.measure.push(length);
                band.volume += cross * length;
            }
        }
        band
    }

    /// The same band measured at the actual positions (`previous` particles in `c`, `new`
    /// positions), with shares and volume from those measures: the layer the band joins has
    /// flown on since it left the outlet (gravity stretches the stream), so its real volume
    /// differs from the nominal one, and mass follows the real volume so that ρW_n = m holds
    /// from the start.
    pub fn at_positions(
        &self,
        c: &Complex,
        previous: &[u32],
        new: &[DVec3],
        rho: f64,
        lambda: f64,
    ) -> Band {
        let x = |v: u32| {
            let v = v as usize;
            if v < self.n {
                c.particles.x[previous[v] as usize]
            } else {
                new[v - self.n]
            }
        };
        let d = |a: u32, b: u32| c.domain.delta(x(a), x(b));
        let mut band = Band {
            share: vec![0.0; 2 * self.n],
            measure: Vec::with_capacity(self.measure.len()),
            volume: 0.0,
            ..self.clone()
        };
        for &[a, b, cc, e] in &self.tets {
            let vol = geometry::tet_signed_volume(d(a, b), d(a, cc), d(a, e));
            for v in [a, b, cc, e] {
                band.share[v as usize] += rho * vol / 4.0;
            }
            band.measure.push(vol);
            band.volume += vol;
        }
        for &[a, b, cc] in &self.tris {
            let area = 0.5 * d(a, b).cross(d(a, cc)).length();
            for v in [a, b, cc] {
                band.share[v as usize] += rho * lambda * area / 3.0;
            }
            band.measure.push(area);
            band.volume += lambda * area;
        }
        let cross = 0.25 * PI * lambda * lambda;
        for &[a, b] in &self.segs {
            let length = d(a, b).length();
            for v in [a, b] {
                band.share[v as usize] += rho * cross * length / 2.0;
            }
            band.measure.push(length);
            band.volume += cross * length;
        }
        band
    }

    /// Whether the band fits the current positions: `previous` are the previous layer's
    /// particles in `c`, `new` the new layer's positions. Every element must measure within
    /// [`JOIN_RANGE`] of its nominal measure (tets by signed volume, so none is inverted).
    /// Returns the band measured there ([`Band::at_positions`]) when it fits.
    pub fn fits(
        &self,
        c: &Complex,
        previous: &[u32],
        new: &[DVec3],
        rho: f64,
        lambda: f64,
    ) -> Option<Band> {
        let actual = self.at_positions(c, previous, new, rho, lambda);
        actual
            .measure
            .iter()
            .zip(&self.measure)
            .all(|(&m, &nominal)| m >= JOIN_RANGE.0 * nominal && m <= JOIN_RANGE.1 * nominal)
            .then_some(actual)
    }
}
