//! Paint added where paint already lies joins it (docs/method.md §8): all paint on the
//! canvas is one complex, and a new piece does not overlap the paint it lands on.
//!
//! The rule is *lower codimension joins the body it lies in; between equals, new joins old*:
//!
//! - a new particle of a sheet, filament or droplet that lies in existing tets (within
//!   [`LANDING_REACH`] of its meshing length scale), or over an existing free triangle of
//!   the canvas paint (in the triangle's column, within that reach of its vertical extent),
//!   lands there;
//! - a new tet particle that lies in existing tets lands there;
//! - an existing sheet, filament or droplet particle that lies in a new tet is taken into it
//!   (a glob set down on a layer takes the layer under it).
//!
//! A particle that lands gives its mass to the host element's vertices in proportion to its
//! barycentric weights ([`crate::complex::Particles::transfer`], then
//! [`crate::complex::Particles::absorb`] into the nearest host vertex): mass, momentum and
//! every channel (pigment) are exact, the hosts blend velocity, temperature and the other
//! intensive attributes by mass, density by volume (m/ρ is additive), and a host keeps the
//! material of whichever is heavier. Its elements are rewired to that nearest host vertex,
//! which stitches the part of the new piece that lies on bare canvas to the paint it
//! overlaps. An element whose vertices all land is removed (its paint is in the host now);
//! so is one that rewiring would make degenerate, duplicate, inverted (a tet's orientation)
//! or folded (a free triangle whose normal turns over, the fold a plain vertex merge makes
//! when two sheets overlap in one plane).
//!
//! Sheets that land thicken the sheet under them (the thickness update reads the added
//! mass: λ grows by the new layer's thickness); mass that lands in tets is more mass than
//! their volume holds, and the projection's volume correction swells them to it over the
//! next steps.

use std::collections::HashMap;

use glam::{DVec2, DVec3};

use super::editor::MeshEditor;
use super::quality::tet_quality;
use crate::complex::Complex;
use crate::complex::mutation::Lineage;

/// How far outside a host element (in units of the landing particle's meshing length scale)
/// a particle still lands on it.
pub const LANDING_REACH: f64 = 0.25;

/// Smallest fraction of its quality (and area, for a triangle) that an element rewired by a
/// landing may keep; below it the element is removed.
const KEPT_SHAPE: f64 = 0.02;

/// What [`land_paint`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LandingReport {
    /// New particles that landed on existing paint and joined it.
    pub landed: usize,
    /// Their volume, Σ m/ρ (m³).
    pub landed_volume: f64,
    /// Existing sheet, filament or droplet particles taken into the new paint's tets.
    pub taken: usize,
    /// Their volume (m³).
    pub taken_volume: f64,
    /// Elements removed because their paint joined a host or rewiring would spoil them.
    pub elements_removed: usize,
    /// Joins between particles of different materials (the heavier's material is kept).
    pub mixed_materials: usize,
}

impl LandingReport {
    /// Whether the new paint touched existing paint at all.
    pub fn overlapped(&self) -> bool {
        self.landed + self.taken > 0
    }
}

/// A host element: a tet or a free triangle, by index.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Host {
    Tet(u32),
    Tri(u32),
}

/// Elements binned by their xy bounding boxes (columns of the canvas).
struct Columns {
    cell: f64,
    bins: HashMap<(i64, i64), Vec<Host>>,
}

impl Columns {
    fn key(&self, p: DVec2) -> (i64, i64) {
        (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        )
    }

    fn insert(&mut self, lo: DVec2, hi: DVec2, h: Host) {
        let (a, b) = (self.key(lo), self.key(hi));
        for i in a.0..=b.0 {
            for j in a.1..=b.1 {
                self.bins.entry((i, j)).or_default().push(h);
            }
        }
    }

    fn at(&self, p: DVec2) -> &[Host] {
        self.bins.get(&self.key(p)).map_or(&[], |v| v.as_slice())
    }
}

/// Lands the particles from `first_new` on (the paint of) the particles before it, and takes
/// existing lower-codimension paint into new tets (module docs). `complex` holds the
/// existing paint followed by the new piece, elements appended after the existing ones.
/// Returns the joined complex, the lineage of its particles (in terms of `complex`) and
/// what happened.
pub fn land_paint(complex: Complex, first_new: usize) -> (Complex, Lineage, LandingReport) {
    let nt0 = complex
        .tets
        .iter()
        .take_while(|t| all_old(t, first_new))
        .count();
    let nf0 = complex
        .tris
        .iter()
        .take_while(|f| all_old(f, first_new))
        .count();
    let mut ed = MeshEditor::new(complex);
    let mut rep = LandingReport::default();
    let n = ed.len();
    if first_new >= n || first_new == 0 {
        return finish(ed, rep);
    }
    let reach =
        |ed: &MeshEditor, i: u32| LANDING_REACH * ed.complex.particles.length_scale[i as usize];
    let cell = ed
        .complex
        .particles
        .length_scale
        .iter()
        .fold(0.0, |a: f64, &b| a.max(b))
        .max(1e-9);
    // Only elements whose columns meet the new paint's (widened by the largest reach) can
    // take part.
    let (mut near_lo, mut near_hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for i in first_new..n {
        let p = ed.complex.particles.x[i].truncate();
        near_lo = near_lo.min(p);
        near_hi = near_hi.max(p);
    }
    let widen = LANDING_REACH * cell;
    let (near_lo, near_hi) = (near_lo - DVec2::splat(widen), near_hi + DVec2::splat(widen));
    let columns = |ed: &MeshEditor, tets: std::ops::Range<usize>, tris: std::ops::Range<usize>| {
        let mut c = Columns {
            cell,
            bins: HashMap::new(),
        };
        let near = |lo: DVec2, hi: DVec2| lo.cmple(near_hi).all() && hi.cmpge(near_lo).all();
        for t in tets {
            let vs = ed.complex.tets[t];
            let (lo, hi) = bbox(ed, &vs);
            if near(lo, hi) {
                c.insert(lo, hi, Host::Tet(t as u32));
            }
        }
        for f in tris {
            let vs = ed.complex.tris[f];
            let (lo, hi) = bbox(ed, &vs);
            if near(lo, hi) {
                c.insert(lo, hi, Host::Tri(f as u32));
            }
        }
        c
    };
    let is_new = |i: u32| i as usize >= first_new;
    let in_tets: Vec<bool> = (0..n as u32).map(|i| !ed.tets_of(i).is_empty()).collect();

    // Existing sheet, filament and droplet particles inside the new tets.
    let new_tets = columns(&ed, nt0..ed.complex.tets.len(), 0..0);
    let mut taken = Vec::new();
    for i in 0..first_new as u32 {
        if in_tets[i as usize] {
            continue;
        }
        if let Some(j) = best_host(&ed, i, &new_tets, reach(&ed, i), &|_| true) {
            taken.push((i, j));
        }
    }
    // New particles on the existing paint: tet particles in existing tets, the others in
    // existing tets or over existing free triangles.
    let old = columns(&ed, 0..nt0, 0..nf0);
    let mut landed = Vec::new();
    for i in first_new as u32..n as u32 {
        let tet_particle = in_tets[i as usize];
        if let Some(j) = best_host(&ed, i, &old, reach(&ed, i), &|h| {
            !tet_particle || matches!(h, Host::Tet(_))
        }) {
            landed.push((i, j));
        }
    }
    let mut joins = vec![false; n];
    for &(i, _) in taken.iter().chain(&landed) {
        joins[i as usize] = true;
    }
    let mut touched = Vec::new();
    for (list, new_side) in [(&taken, false), (&landed, true)] {
        for (i, (host, w)) in list.iter() {
            let (i, host) = (*i, *host);
            let hv = host_vertices(&ed, host);
            if hv
                .iter()
                .any(|&v| ed.is_dead(v) || joins[v as usize] || is_new(v) == new_side)
            {
                continue;
            }
            let volume =
                ed.complex.particles.mass[i as usize] / ed.complex.particles.density[i as usize];
            let (target, removed, mixed) = join(&mut ed, i, &hv, w, &joins);
            rep.elements_removed += removed;
            rep.mixed_materials += mixed as usize;
            if new_side {
                rep.landed += 1;
                rep.landed_volume += volume;
            } else {
                rep.taken += 1;
                rep.taken_volume += volume;
            }
            touched.push(target);
            touched.extend(hv);
        }
    }
    let mut ring = ed.ring(&touched);
    ring.extend(touched);
    ring.sort_unstable();
    ring.dedup();
    ed.settle_thickness(&ring);
    finish(ed, rep)
}

fn finish(ed: MeshEditor, rep: LandingReport) -> (Complex, Lineage, LandingReport) {
    let (c, lin) = ed.finish();
    (c, lin, rep)
}

fn all_old<const K: usize>(e: &[u32; K], first_new: usize) -> bool {
    e.iter().all(|&v| (v as usize) < first_new)
}

fn bbox(ed: &MeshEditor, vs: &[u32]) -> (DVec2, DVec2) {
    let x0 = ed.x(vs[0]);
    vs.iter()
        .fold((x0.truncate(), x0.truncate()), |(lo, hi), &v| {
            let p = (x0 + ed.edge(vs[0], v)).truncate();
            (lo.min(p), hi.max(p))
        })
}

fn host_vertices(ed: &MeshEditor, h: Host) -> Vec<u32> {
    match h {
        Host::Tet(t) => ed.complex.tets[t as usize].to_vec(),
        Host::Tri(f) => ed.complex.tris[f as usize].to_vec(),
    }
}

/// The element of `cols` that particle `i` lies closest inside (within `reach`), with the
/// barycentric weights of `i` in it; among equals the highest (the top of the column).
fn best_host(
    ed: &MeshEditor,
    i: u32,
    cols: &Columns,
    reach: f64,
    allowed: &dyn Fn(Host) -> bool,
) -> Option<(Host, Vec<f64>)> {
    let x = ed.x(i);
    let mut best: Option<(f64, f64, Host, Vec<f64>)> = None;
    for &h in cols.at(x.truncate()) {
        if !allowed(h) {
            continue;
        }
        let alive = match h {
            Host::Tet(t) => ed.tet_alive(t),
            Host::Tri(f) => ed.tri_alive(f),
        };
        let hv = host_vertices(ed, h);
        if !alive || hv.contains(&i) {
            continue;
        }
        let Some((out, w, top)) = (match h {
            Host::Tet(_) => inside_tet(ed, i, &hv),
            Host::Tri(_) => over_triangle(ed, i, &hv),
        }) else {
            continue;
        };
        if out > reach {
            continue;
        }
        let better = match &best {
            None => true,
            Some((o, z, ..)) => out < *o || (out == *o && top > *z),
        };
        if better {
            best = Some((out, top, h, w));
        }
    }
    best.map(|(_, _, h, w)| (h, w))
}

/// How far particle `i` lies outside the tet `t` (0 inside; the largest distance beyond a
/// face plane), its barycentric weights clamped to the tet, and the tet's top height.
fn inside_tet(ed: &MeshEditor, i: u32, t: &[u32]) -> Option<(f64, Vec<f64>, f64)> {
    let p: Vec<DVec3> = t.iter().map(|&v| ed.edge(t[0], v)).collect();
    let q = ed.edge(t[0], i);
    let m = glam::DMat3::from_cols(p[1], p[2], p[3]);
    let det = m.determinant();
    if !(det.abs() > 0.0) {
        return None;
    }
    let b = m.inverse() * q;
    let bary = [1.0 - b.x - b.y - b.z, b.x, b.y, b.z];
    // Altitude of vertex k over its opposite face: 3V / area = |det| / |face normal|.
    let mut out: f64 = 0.0;
    for k in 0..4 {
        let o: Vec<DVec3> = (0..4).filter(|&j| j != k).map(|j| p[j]).collect();
        let nrm = (o[1] - o[0]).cross(o[2] - o[0]).length();
        if nrm > 0.0 {
            out = out.max(-bary[k] * det.abs() / nrm);
        }
    }
    let top = p.iter().map(|v| v.z).fold(f64::NEG_INFINITY, f64::max) + ed.x(t[0]).z;
    Some((out, clamped(&bary), top))
}

/// How far particle `i` lies outside the column of the free triangle `f` (in xy), or beyond
/// its vertical extent (the triangle's height there up to its thickness above), its
/// projected barycentric weights clamped to the triangle, and the triangle's top there.
fn over_triangle(ed: &MeshEditor, i: u32, f: &[u32]) -> Option<(f64, Vec<f64>, f64)> {
    let a = ed.edge(f[0], f[1]);
    let b = ed.edge(f[0], f[2]);
    let q = ed.edge(f[0], i);
    let det = a.x * b.y - a.y * b.x;
    let scale = a
        .truncate()
        .length_squared()
        .max(b.truncate().length_squared());
    if !(det.abs() > 1e-9 * scale) {
        return None;
    }
    let u = (q.x * b.y - q.y * b.x) / det;
    let v = (a.x * q.y - a.y * q.x) / det;
    let bary = [1.0 - u - v, u, v];
    let p2 = [DVec2::ZERO, a.truncate(), b.truncate()];
    let mut out: f64 = 0.0;
    for k in 0..3 {
        let (o0, o1) = (p2[(k + 1) % 3], p2[(k + 2) % 3]);
        let len = (o1 - o0).length();
        if len > 0.0 {
            out = out.max(-bary[k] * det.abs() / len);
        }
    }
    let w = clamped(&bary);
    let lam: f64 = f
        .iter()
        .zip(&w)
        .map(|(&v, &wk)| wk * ed.complex.particles.thickness[v as usize])
        .sum();
    let z = w[1] * a.z + w[2] * b.z;
    let above = q.z - z;
    let vertical = if above < 0.0 {
        -above
    } else {
        (above - lam).max(0.0)
    };
    Some((out.max(vertical), w, ed.x(f[0]).z + z + lam))
}

fn clamped(b: &[f64]) -> Vec<f64> {
    let c: Vec<f64> = b.iter().map(|&x| x.max(0.0)).collect();
    let s: f64 = c.iter().sum();
    c.iter().map(|&x| x / s).collect()
}

/// Particle `l` joins the host element with vertices `hv` at barycentric weights `w`: its
/// elements are rewired to the nearest host vertex (or removed, module docs), and its mass
/// goes to the host vertices. Returns that vertex, the elements removed and whether the
/// materials differed.
fn join(ed: &mut MeshEditor, l: u32, hv: &[u32], w: &[f64], joins: &[bool]) -> (u32, usize, bool) {
    let target = *hv
        .iter()
        .min_by(|&&a, &&b| {
            ed.edge(l, a)
                .length_squared()
                .total_cmp(&ed.edge(l, b).length_squared())
        })
        .expect("a host has vertices");
    let xl = ed.x(l);
    let pos = |ed: &MeshEditor, v: u32| {
        if v == l {
            xl + ed.edge(l, target)
        } else {
            xl + ed.edge(l, v)
        }
    };
    let before_pos = |ed: &MeshEditor, v: u32| xl + ed.edge(l, v);
    let all_join = |vs: &[u32]| vs.iter().all(|&v| v == l || joins[v as usize]);
    let mut removed = 0;
    for t in ed.tets_of(l).to_vec() {
        let tt = ed.complex.tets[t as usize];
        let keep = !all_join(&tt) && !tt.contains(&target) && {
            let before = tet_quality(tt.map(|v| before_pos(ed, v)));
            let after = tet_quality(tt.map(|v| pos(ed, v)));
            after > 0.0 && after >= KEPT_SHAPE * before
        };
        if !keep {
            ed.remove_tet(t);
            removed += 1;
        }
    }
    for f in ed.tris_of(l).to_vec() {
        let ff = ed.complex.tris[f as usize];
        let keep = !all_join(&ff) && !ff.contains(&target) && {
            let nb = normal(ff.map(|v| before_pos(ed, v)));
            let na = normal(ff.map(|v| pos(ed, v)));
            na.dot(nb) > 0.0 && na.length() >= KEPT_SHAPE * nb.length()
        };
        if !keep {
            ed.remove_tri(f);
            removed += 1;
        }
    }
    for s in ed.segs_of(l).to_vec() {
        let ss = ed.complex.segs[s as usize];
        if all_join(&ss) || ss.contains(&target) {
            ed.remove_seg(s);
            removed += 1;
        }
    }
    let p = &ed.complex.particles;
    let mixed = p.material[l as usize] != p.material[target as usize];
    let m = p.mass[l as usize];
    ed.replace_vertex(l, target);
    for (&h, &wk) in hv.iter().zip(w) {
        if h != target && wk > 0.0 {
            ed.transfer(l, h, wk * m);
        }
    }
    let xt = ed.x(target);
    ed.absorb(target, l, xt);
    removed += ed.tidy_around(target);
    (target, removed, mixed)
}

fn normal(p: [DVec3; 3]) -> DVec3 {
    (p[1] - p[0]).cross(p[2] - p[0])
}
