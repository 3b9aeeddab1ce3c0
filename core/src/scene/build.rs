//! Initial shapes: tet blocks and balls, triangle sheets, segment filaments (docs/method.md §1).
//! Each particle's mass is ρ times its rest control volume (Eq. 4), so the thickness update
//! reproduces the initial thickness exactly.

use std::f64::consts::PI;

use glam::DVec3;

use crate::complex::Complex;

/// Common per-shape particle attributes.
#[derive(Clone, Copy, Debug, Default)]
pub struct ShapeAttributes {
    /// Material index.
    pub material: u16,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Initial velocity.
    pub velocity: DVec3,
    /// Initial temperature.
    pub temperature: f64,
    /// Meshing length scale h (m).
    pub length_scale: f64,
}

/// The 6-tet (Kuhn) subdivision of a unit cube, corners indexed by bits (x, y, z). All six
/// tets share the main diagonal 0–7, so neighbouring cubes match face to face.
const KUHN: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 3, 2, 7],
    [0, 2, 6, 7],
    [0, 6, 4, 7],
    [0, 4, 5, 7],
    [0, 5, 1, 7],
];

/// Adds a block of tets filling `[min, max]` with `cells` cubes per axis. Axes flagged in
/// `periodic` wrap (the block must span the domain period along them). `keep` can drop
/// cells (for balls and masks); it receives the cell centre.
pub fn add_tet_block(
    c: &mut Complex,
    min: DVec3,
    max: DVec3,
    cells: [usize; 3],
    periodic: [bool; 3],
    attr: ShapeAttributes,
    keep: &dyn Fn(DVec3) -> bool,
) {
    add_tet_lattice(c, min, max, cells, periodic, attr, keep, false);
}

/// [`add_tet_block`] with each cell's Kuhn split reflected along every axis in which the
/// cell's index is odd, so the lattice is mirror-symmetric about every lattice plane (the
/// cells still match face to face: a reflection keeps the diagonal of the faces it maps).
/// A plain Kuhn lattice is not: the half of a vertex's star on one side of a lattice plane
/// holds 8 tets on one side of the orthogonal plane and 4 on the other, so at a wall (a
/// symmetry plane) the pressure gradient is a lopsided difference and a hydrostatic tank
/// with a no-slip floor is not at rest. Periodic axes need an even number of cells.
///
/// ```
/// use furrow_core::complex::Complex;
/// use furrow_core::scene::build::{ShapeAttributes, add_mirrored_tet_block};
/// use glam::DVec3;
/// let mut c = Complex::default();
/// let attr = ShapeAttributes { density: 1000.0, length_scale: 1.0, ..Default::default() };
/// add_mirrored_tet_block(&mut c, DVec3::ZERO, DVec3::ONE, [2, 2, 2], [false; 3], attr, &|_| true);
/// assert_eq!((c.particles.len(), c.tets.len()), (27, 48));
/// ```
#[allow(clippy::too_many_arguments)]
pub fn add_mirrored_tet_block(
    c: &mut Complex,
    min: DVec3,
    max: DVec3,
    cells: [usize; 3],
    periodic: [bool; 3],
    attr: ShapeAttributes,
    keep: &dyn Fn(DVec3) -> bool,
) {
    for k in 0..3 {
        assert!(
            !periodic[k] || cells[k].is_multiple_of(2),
            "a mirrored lattice wraps only over an even number of cells"
        );
    }
    add_tet_lattice(c, min, max, cells, periodic, attr, keep, true);
}

#[allow(clippy::too_many_arguments)]
fn add_tet_lattice(
    c: &mut Complex,
    min: DVec3,
    max: DVec3,
    cells: [usize; 3],
    periodic: [bool; 3],
    attr: ShapeAttributes,
    keep: &dyn Fn(DVec3) -> bool,
    mirrored: bool,
) {
    let h = (max - min) / DVec3::new(cells[0] as f64, cells[1] as f64, cells[2] as f64);
    let nodes = [0, 1, 2].map(|k| if periodic[k] { cells[k] } else { cells[k] + 1 });
    let mut index = vec![u32::MAX; nodes[0] * nodes[1] * nodes[2]];
    let node_id = |i: usize, j: usize, k: usize| {
        let w = |a: usize, ax: usize| if periodic[ax] { a % cells[ax] } else { a };
        (w(i, 0) * nodes[1] + w(j, 1)) * nodes[2] + w(k, 2)
    };
    let mut tets = Vec::new();
    for i in 0..cells[0] {
        for j in 0..cells[1] {
            for k in 0..cells[2] {
                let centre = min + h * DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5);
                if !keep(centre) {
                    continue;
                }
                let corner =
                    |b: usize| node_id(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1));
                let flip = if mirrored {
                    (i & 1) | ((j & 1) << 1) | ((k & 1) << 2)
                } else {
                    0
                };
                for t in KUHN {
                    tets.push(t.map(|b| corner(b ^ flip)));
                }
            }
        }
    }
    // Create only the particles that are used, in lattice order.
    let mut used = vec![false; index.len()];
    for t in &tets {
        for &v in t {
            used[v] = true;
        }
    }
    for i in 0..nodes[0] {
        for j in 0..nodes[1] {
            for k in 0..nodes[2] {
                let id = (i * nodes[1] + j) * nodes[2] + k;
                if used[id] {
                    let x = min + h * DVec3::new(i as f64, j as f64, k as f64);
                    index[id] = c.particles.push(
                        x,
                        attr.velocity,
                        0.0,
                        attr.density,
                        0.0,
                        attr.temperature,
                        attr.length_scale,
                        attr.material,
                    );
                }
            }
        }
    }
    let first_tet = c.tets.len();
    for t in tets {
        let mut tet = t.map(|v| index[v]);
        if c.domain
            .delta(
                c.particles.x[tet[0] as usize],
                c.particles.x[tet[1] as usize],
            )
            .dot(
                c.domain
                    .delta(
                        c.particles.x[tet[0] as usize],
                        c.particles.x[tet[2] as usize],
                    )
                    .cross(c.domain.delta(
                        c.particles.x[tet[0] as usize],
                        c.particles.x[tet[3] as usize],
                    )),
            )
            < 0.0
        {
            tet.swap(2, 3);
        }
        c.tets.push(tet);
    }
    let vol = h.x * h.y * h.z / 6.0;
    for t in first_tet..c.tets.len() {
        for &v in &c.tets[t] {
            c.particles.mass[v as usize] += attr.density * vol / 4.0;
        }
    }
}

/// Adds a ball of tets: the lattice cubes (`cells` per diameter) whose centres lie inside
/// the sphere (a staircase surface at the lattice resolution).
pub fn add_tet_ball(
    c: &mut Complex,
    center: DVec3,
    radius: f64,
    cells: usize,
    attr: ShapeAttributes,
) {
    let r = DVec3::splat(radius);
    add_tet_block(
        c,
        center - r,
        center + r,
        [cells; 3],
        [false; 3],
        attr,
        &|x| (x - center).length() <= radius,
    );
}

/// Adds a dome (a half ball) of tets on the plane z = `center.z`: the lattice cubes
/// (`cells` per diameter) of the upper half ball, flat face down. A glob of paint sitting on
/// the canvas, and the initial state of the Huppert spreading case.
pub fn add_tet_dome(
    c: &mut Complex,
    center: DVec3,
    radius: f64,
    cells: usize,
    attr: ShapeAttributes,
) {
    let half = cells.div_ceil(2).max(1);
    let lo = center - DVec3::new(radius, radius, 0.0);
    let hi = center + DVec3::new(radius, radius, radius * half as f64 * 2.0 / cells as f64);
    add_tet_block(c, lo, hi, [cells, cells, half], [false; 3], attr, &|x| {
        (x - center).length() <= radius
    });
}

/// Adds a puddle of tets on the plane z = 0 over the disk of radius `radius` centred on the
/// z axis, whose top follows `height(r)` (clamped below by `min_height`): a lattice of
/// `cells` columns per diameter and `layers` layers, each column's z scaled by its height.
/// Masses are recomputed from the mapped tets. Used for the Huppert spreading case, whose
/// initial state is the similarity profile itself.
#[allow(clippy::too_many_arguments)]
pub fn add_tet_puddle(
    c: &mut Complex,
    radius: f64,
    cells: usize,
    layers: usize,
    height: &dyn Fn(f64) -> f64,
    min_height: f64,
    attr: ShapeAttributes,
) {
    let r = DVec3::new(radius, radius, 0.0);
    add_mapped_puddle(
        c,
        -r,
        r,
        [cells, layers],
        radius,
        height,
        min_height,
        attr,
        false,
    );
}

/// The quarter x ≥ 0, y ≥ 0 of [`add_tet_puddle`]'s puddle, for runs with symmetry planes
/// on x = 0 and y = 0: `cells` columns per radius, on the mirrored lattice
/// ([`add_mirrored_tet_block`]) so the stars of the particles on the planes are balanced.
/// Its faces on the two planes lie exactly on them.
#[allow(clippy::too_many_arguments)]
pub fn add_tet_quarter_puddle(
    c: &mut Complex,
    radius: f64,
    cells: usize,
    layers: usize,
    height: &dyn Fn(f64) -> f64,
    min_height: f64,
    attr: ShapeAttributes,
) {
    let r = DVec3::new(radius, radius, 0.0);
    add_mapped_puddle(
        c,
        DVec3::ZERO,
        r,
        [cells, layers],
        radius,
        height,
        min_height,
        attr,
        true,
    );
}

/// The lattice of the puddles over `[lo, hi]` in x and y, columns whose centre lies within
/// `radius` of the z axis, lifted to `height(r)` and given the masses of the mapped tets.
#[allow(clippy::too_many_arguments)]
fn add_mapped_puddle(
    c: &mut Complex,
    lo: DVec3,
    hi: DVec3,
    [cells, layers]: [usize; 2],
    radius: f64,
    height: &dyn Fn(f64) -> f64,
    min_height: f64,
    attr: ShapeAttributes,
    mirrored: bool,
) {
    let first_particle = c.particles.len();
    let first_tet = c.tets.len();
    add_tet_lattice(
        c,
        lo,
        hi + DVec3::Z,
        [cells, cells, layers],
        [false; 3],
        attr,
        &|x| (x.x * x.x + x.y * x.y).sqrt() <= radius,
        mirrored,
    );
    for x in &mut c.particles.x[first_particle..] {
        let rr = (x.x * x.x + x.y * x.y).sqrt();
        x.z *= height(rr).max(min_height);
    }
    for m in &mut c.particles.mass[first_particle..] {
        *m = 0.0;
    }
    for t in first_tet..c.tets.len() {
        let v = c.tet_signed_volume(t);
        for &p in &c.tets[t] {
            c.particles.mass[p as usize] += attr.density * v / 4.0;
        }
    }
}

/// Adds a rectangular sheet of free triangles in the plane spanned by `u` and `v` from
/// `origin`, `cells` quads per side, thickness λ. Directions flagged in `periodic` wrap
/// around (the edge vector must span the domain period).
#[allow(clippy::too_many_arguments)]
pub fn add_sheet(
    c: &mut Complex,
    origin: DVec3,
    u: DVec3,
    v: DVec3,
    cells: [usize; 2],
    periodic: [bool; 2],
    thickness: f64,
    attr: ShapeAttributes,
) {
    let base = c.particles.len() as u32;
    let nu = if periodic[0] { cells[0] } else { cells[0] + 1 };
    let nv = if periodic[1] { cells[1] } else { cells[1] + 1 };
    for a in 0..nu {
        for b in 0..nv {
            let x = origin + u * (a as f64 / cells[0] as f64) + v * (b as f64 / cells[1] as f64);
            c.particles.push(
                x,
                attr.velocity,
                0.0,
                attr.density,
                thickness,
                attr.temperature,
                attr.length_scale,
                attr.material,
            );
        }
    }
    let id = |a: usize, b: usize| base + ((a % nu) * nv + (b % nv)) as u32;
    let first = c.tris.len();
    for a in 0..cells[0] {
        for b in 0..cells[1] {
            // Alternate the diagonal so the mesh has no preferred direction.
            if (a + b) % 2 == 0 {
                c.tris.push([id(a, b), id(a + 1, b), id(a + 1, b + 1)]);
                c.tris.push([id(a, b), id(a + 1, b + 1), id(a, b + 1)]);
            } else {
                c.tris.push([id(a, b), id(a + 1, b), id(a, b + 1)]);
                c.tris.push([id(a + 1, b), id(a + 1, b + 1), id(a, b + 1)]);
            }
        }
    }
    for f in first..c.tris.len() {
        let [p, q, r] = c.tris[f];
        let area = 0.5 * c.edge(p, q).cross(c.edge(p, r)).length();
        for w in [p, q, r] {
            c.particles.mass[w as usize] += attr.density * thickness * area / 3.0;
        }
    }
}

/// Adds a filament of `cells` free segments through `points` (a polyline, resampled
/// uniformly by arc length), diameter λ. `closed` joins the last point to the first.
pub fn add_filament(
    c: &mut Complex,
    points: &[DVec3],
    cells: usize,
    diameter: f64,
    closed: bool,
    attr: ShapeAttributes,
) {
    let base = c.particles.len() as u32;
    let mut poly = points.to_vec();
    if closed {
        poly.push(points[0]);
    }
    let seglen: Vec<f64> = poly.windows(2).map(|w| (w[1] - w[0]).length()).collect();
    let total: f64 = seglen.iter().sum();
    let count = if closed { cells } else { cells + 1 };
    for n in 0..count {
        let mut s = total * n as f64 / cells as f64;
        let mut k = 0;
        while k + 1 < seglen.len() && s > seglen[k] {
            s -= seglen[k];
            k += 1;
        }
        let t = if seglen[k] > 0.0 {
            (s / seglen[k]).min(1.0)
        } else {
            0.0
        };
        let x = poly[k] + (poly[k + 1] - poly[k]) * t;
        c.particles.push(
            x,
            attr.velocity,
            0.0,
            attr.density,
            diameter,
            attr.temperature,
            attr.length_scale,
            attr.material,
        );
    }
    for n in 0..cells {
        let a = base + n as u32;
        let b = if closed {
            base + ((n + 1) % cells) as u32
        } else {
            a + 1
        };
        c.segs.push([a, b]);
        let l = c.edge(a, b).length();
        let m = attr.density * 0.25 * PI * diameter * diameter * l / 2.0;
        c.particles.mass[a as usize] += m;
        c.particles.mass[b as usize] += m;
    }
}
