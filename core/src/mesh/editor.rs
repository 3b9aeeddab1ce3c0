//! The mesh editor: a complex opened for local topological edits.
//!
//! Every remeshing operation goes through the small set of primitives here: add or remove a
//! tet, triangle or segment, replace a vertex in an element, and the particle primitives of
//! [`crate::complex::mutation`] (split off, absorb). The editor keeps per-particle incidence
//! up to date after each primitive, so local queries (the elements around an edge, whether a
//! face is on the boundary) are cheap, and it records every particle's parents. Removed
//! elements and absorbed particles are tombstones until [`MeshEditor::finish`] compacts them.

use glam::DVec3;

use crate::complex::mutation::Lineage;
use crate::complex::{Complex, geometry};

/// A complex being edited (see the module documentation).
#[derive(Clone)]
pub struct MeshEditor {
    /// The complex; element lists hold tombstones until [`MeshEditor::finish`].
    pub complex: Complex,
    /// Parents of every particle in terms of the complex the editor was opened on.
    pub lineage: Lineage,
    tet_alive: Vec<bool>,
    tri_alive: Vec<bool>,
    seg_alive: Vec<bool>,
    vtet: Vec<Vec<u32>>,
    vtri: Vec<Vec<u32>>,
    vseg: Vec<Vec<u32>>,
    dead: Vec<bool>,
    /// Scale of each axis in the meshing space (see [`super::RemeshSettings::metric`]).
    pub metric: DVec3,
}

fn incident<const K: usize>(n: usize, elems: &[[u32; K]]) -> Vec<Vec<u32>> {
    let mut v = vec![Vec::new(); n];
    for (e, el) in elems.iter().enumerate() {
        for &p in el {
            v[p as usize].push(e as u32);
        }
    }
    v
}

fn unlink(list: &mut Vec<u32>, e: u32) {
    if let Some(k) = list.iter().position(|&x| x == e) {
        list.swap_remove(k);
    }
}

/// Appends element `e` to one element list and links it from its vertices.
fn add<const K: usize>(
    elems: &mut Vec<[u32; K]>,
    alive: &mut Vec<bool>,
    incident: &mut [Vec<u32>],
    e: [u32; K],
) -> u32 {
    let id = elems.len() as u32;
    elems.push(e);
    alive.push(true);
    for &v in &e {
        incident[v as usize].push(id);
    }
    id
}

/// Marks element `id` of one list dead and unlinks it from its vertices (once).
fn remove<const K: usize>(
    elems: &[[u32; K]],
    alive: &mut [bool],
    incident: &mut [Vec<u32>],
    id: u32,
) {
    if std::mem::replace(&mut alive[id as usize], false) {
        for v in elems[id as usize] {
            unlink(&mut incident[v as usize], id);
        }
    }
}

impl MeshEditor {
    /// Opens `complex` for editing.
    pub fn new(complex: Complex) -> Self {
        let n = complex.particles.len();
        MeshEditor {
            lineage: Lineage::identity(n),
            tet_alive: vec![true; complex.tets.len()],
            tri_alive: vec![true; complex.tris.len()],
            seg_alive: vec![true; complex.segs.len()],
            vtet: incident(n, &complex.tets),
            vtri: incident(n, &complex.tris),
            vseg: incident(n, &complex.segs),
            dead: vec![false; n],
            complex,
            metric: DVec3::ONE,
        }
    }

    /// Number of particle slots (including absorbed ones).
    pub fn len(&self) -> usize {
        self.complex.particles.len()
    }

    /// Whether there are no particle slots.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether particle `i` has been absorbed into another.
    pub fn is_dead(&self, i: u32) -> bool {
        self.dead[i as usize]
    }

    /// Live tets containing `i` (unordered).
    pub fn tets_of(&self, i: u32) -> &[u32] {
        &self.vtet[i as usize]
    }

    /// Live free triangles containing `i`.
    pub fn tris_of(&self, i: u32) -> &[u32] {
        &self.vtri[i as usize]
    }

    /// Live free segments containing `i`.
    pub fn segs_of(&self, i: u32) -> &[u32] {
        &self.vseg[i as usize]
    }

    /// Whether `i` belongs to no element.
    pub fn is_point(&self, i: u32) -> bool {
        let i = i as usize;
        self.vtet[i].is_empty() && self.vtri[i].is_empty() && self.vseg[i].is_empty()
    }

    /// Whether tet `t` is live.
    pub fn tet_alive(&self, t: u32) -> bool {
        self.tet_alive[t as usize]
    }

    /// Whether triangle `f` is live.
    pub fn tri_alive(&self, f: u32) -> bool {
        self.tri_alive[f as usize]
    }

    /// Whether segment `s` is live.
    pub fn seg_alive(&self, s: u32) -> bool {
        self.seg_alive[s as usize]
    }

    /// Position of particle `i`.
    #[inline]
    pub fn x(&self, i: u32) -> DVec3 {
        self.complex.particles.x[i as usize]
    }

    /// Minimum-image vector from `a` to `b`.
    #[inline]
    pub fn edge(&self, a: u32, b: u32) -> DVec3 {
        self.complex.edge(a, b)
    }

    /// Edge (a, b) in the meshing space, `metric ⊙ edge(a, b)`: the vector the remesher's
    /// length decisions measure (split, collapse, snap).
    #[inline]
    pub fn medge(&self, a: u32, b: u32) -> DVec3 {
        self.metric * self.edge(a, b)
    }

    /// The element `vs` in the meshing space (positions `metric ⊙ x`, minimum-image about
    /// `vs[0]`): the shape whose quality, angles and altitudes the remesher judges.
    pub fn mshape<const K: usize>(&self, vs: [u32; K]) -> [DVec3; K] {
        let x0 = self.x(vs[0]);
        vs.map(|v| self.metric * (x0 + self.edge(vs[0], v)))
    }

    /// Mean meshing length scale of the given particles.
    pub fn mean_h(&self, vs: &[u32]) -> f64 {
        let h = &self.complex.particles.length_scale;
        vs.iter().map(|&v| h[v as usize]).sum::<f64>() / vs.len() as f64
    }

    /// Signed volume of the tet with vertices `t` (positions as stored).
    pub fn tet_volume(&self, t: [u32; 4]) -> f64 {
        geometry::tet_signed_volume(
            self.edge(t[0], t[1]),
            self.edge(t[0], t[2]),
            self.edge(t[0], t[3]),
        )
    }

    /// Adds a tet (the caller guarantees positive orientation); returns its index.
    pub fn add_tet(&mut self, t: [u32; 4]) -> u32 {
        add(
            &mut self.complex.tets,
            &mut self.tet_alive,
            &mut self.vtet,
            t,
        )
    }

    /// Adds a free triangle; returns its index.
    pub fn add_tri(&mut self, f: [u32; 3]) -> u32 {
        add(
            &mut self.complex.tris,
            &mut self.tri_alive,
            &mut self.vtri,
            f,
        )
    }

    /// Adds a free segment; returns its index.
    pub fn add_seg(&mut self, s: [u32; 2]) -> u32 {
        add(
            &mut self.complex.segs,
            &mut self.seg_alive,
            &mut self.vseg,
            s,
        )
    }

    /// Removes tet `t`.
    pub fn remove_tet(&mut self, t: u32) {
        remove(&self.complex.tets, &mut self.tet_alive, &mut self.vtet, t);
    }

    /// Removes triangle `f`.
    pub fn remove_tri(&mut self, f: u32) {
        remove(&self.complex.tris, &mut self.tri_alive, &mut self.vtri, f);
    }

    /// Removes segment `s`.
    pub fn remove_seg(&mut self, s: u32) {
        remove(&self.complex.segs, &mut self.seg_alive, &mut self.vseg, s);
    }

    /// Replaces vertex `old` by `new` in every element of `old` (elements that would then
    /// repeat a vertex are removed first by the caller). Incidence follows.
    pub fn replace_vertex(&mut self, old: u32, new: u32) {
        for t in std::mem::take(&mut self.vtet[old as usize]) {
            for v in self.complex.tets[t as usize].iter_mut() {
                if *v == old {
                    *v = new;
                }
            }
            self.vtet[new as usize].push(t);
        }
        for f in std::mem::take(&mut self.vtri[old as usize]) {
            for v in self.complex.tris[f as usize].iter_mut() {
                if *v == old {
                    *v = new;
                }
            }
            self.vtri[new as usize].push(f);
        }
        for s in std::mem::take(&mut self.vseg[old as usize]) {
            for v in self.complex.segs[s as usize].iter_mut() {
                if *v == old {
                    *v = new;
                }
            }
            self.vseg[new as usize].push(s);
        }
    }

    /// Creates a particle at `x` from mass fractions of `sources` (see
    /// [`crate::complex::Particles::split_off`]).
    pub fn split_off(&mut self, sources: &[(u32, f64)], x: DVec3) -> u32 {
        let x = self.complex.domain.wrap(x);
        let id = self
            .complex
            .particles
            .split_off(sources, x, &mut self.lineage);
        self.vtet.push(Vec::new());
        self.vtri.push(Vec::new());
        self.vseg.push(Vec::new());
        self.dead.push(false);
        id
    }

    /// Particle `into` absorbs particle `from` and moves to `x`; `from` must already have no
    /// elements (the caller rewrote or removed them).
    pub fn absorb(&mut self, into: u32, from: u32, x: DVec3) {
        debug_assert!(self.is_point(from), "absorbed particle still has elements");
        let x = self.complex.domain.wrap(x);
        self.complex
            .particles
            .absorb(into, from, x, &mut self.lineage);
        self.dead[from as usize] = true;
    }

    /// Moves `amount` kg from `from` to `to` (see [`crate::complex::Particles::transfer`]).
    pub fn transfer(&mut self, from: u32, to: u32, amount: f64) {
        self.complex
            .particles
            .transfer(from, to, amount, &mut self.lineage);
    }

    /// The thickness update (docs/method.md §1) of the particles `vs` at their current elements:
    /// each with triangle or segment incidence gets the λ ≥ 0 that solves ρ W_n(λ) = m
    /// (0 where its tet share alone exceeds m/ρ); tet-only particles and points are left
    /// as they are. An operation that measures control volumes with a stale λ — a sheet
    /// just made by flattening, a thickness last set before advection — would otherwise
    /// move mass by the wrong volume: mass from a tet into a sheet particle makes volume.
    pub fn settle_thickness(&mut self, vs: &[u32]) {
        for &i in vs {
            if self.is_dead(i) || self.is_point(i) {
                continue;
            }
            if self.tris_of(i).is_empty() && self.segs_of(i).is_empty() {
                continue;
            }
            let (share, b, l) = self.measure_shares(i);
            let pt = &mut self.complex.particles;
            let c = share - pt.mass[i as usize] / pt.density[i as usize];
            let lam =
                crate::complex::volumes::thickness_root(0.25 * std::f64::consts::PI * l, b, c);
            pt.thickness[i as usize] = if lam > 0.0 { lam } else { 0.0 };
        }
    }

    /// The thickness update of every live particle (see [`MeshEditor::settle_thickness`]).
    pub fn settle_all_thickness(&mut self) {
        let all: Vec<u32> = (0..self.len() as u32).collect();
        self.settle_thickness(&all);
    }

    /// The effective densities m/W of `group` (0 where W = 0), to pass to
    /// [`MeshEditor::rebalance`] after an operation. The group's thickness is settled
    /// first ([`MeshEditor::settle_thickness`]).
    pub fn densities(&mut self, group: &[u32]) -> Vec<(u32, f64)> {
        self.settle_thickness(group);
        group
            .iter()
            .map(|&v| {
                let w = self.control_volume(v);
                let r = if w > 0.0 {
                    self.complex.particles.mass[v as usize] / w
                } else {
                    0.0
                };
                (v, r)
            })
            .collect()
    }

    /// Moves mass within `group` so each particle's effective density m/W is what it was
    /// before the operation (`group` holds (particle, density before)), all scaled by one
    /// factor so the group's mass is exact. Where ρW = m held it holds again; an operation
    /// that changed the group's volume spreads the mismatch over the group. Mass moves
    /// through [`MeshEditor::transfer`] (momentum exact), greedily in group order, and no
    /// particle gives more than three quarters of its mass. The group's thickness is settled
    /// afterwards ([`MeshEditor::settle_thickness`]).
    pub fn rebalance(&mut self, group: &[(u32, f64)]) {
        self.move_mass_to_densities(group);
        let vs: Vec<u32> = group.iter().map(|&(v, _)| v).collect();
        self.settle_thickness(&vs);
    }

    /// The mass moves of [`MeshEditor::rebalance`].
    fn move_mass_to_densities(&mut self, group: &[(u32, f64)]) {
        let live: Vec<(u32, f64)> = group
            .iter()
            .copied()
            .filter(|&(v, r)| r > 0.0 && !self.is_dead(v))
            .collect();
        let mass = |ed: &MeshEditor, v: u32| ed.complex.particles.mass[v as usize];
        let want: Vec<f64> = live
            .iter()
            .map(|&(v, r)| r * self.control_volume(v))
            .collect();
        let total: f64 = live.iter().map(|&(v, _)| mass(self, v)).sum();
        let sum_want: f64 = want.iter().sum();
        if !(sum_want > 0.0) {
            return;
        }
        let k = total / sum_want;
        let mut surplus: Vec<f64> = live
            .iter()
            .zip(&want)
            .map(|(&(v, _), &w)| mass(self, v) - k * w)
            .collect();
        let mut budget: Vec<f64> = live.iter().map(|&(v, _)| 0.75 * mass(self, v)).collect();
        for d in 0..live.len() {
            for r in 0..live.len() {
                if surplus[d] <= 0.0 || budget[d] <= 0.0 {
                    break;
                }
                if surplus[r] >= 0.0 {
                    continue;
                }
                let amount = surplus[d].min(-surplus[r]).min(budget[d]);
                self.transfer(live[d].0, live[r].0, amount);
                surplus[d] -= amount;
                surplus[r] += amount;
                budget[d] -= amount;
            }
        }
    }

    /// Control volume W_n of Eq. 4 of particle `i` from its live elements and its current
    /// thickness (m/ρ for a point).
    pub fn control_volume(&self, i: u32) -> f64 {
        let p = &self.complex.particles;
        if self.is_point(i) {
            return p.mass[i as usize] / p.density[i as usize];
        }
        // Summed element by element, as the goldens' brush runs were made (a reordered sum
        // rounds differently, and those runs are chaotic).
        let lam = p.thickness[i as usize];
        let mut w = 0.0;
        for &t in self.tets_of(i) {
            w += self.tet_volume(self.complex.tets[t as usize]).abs() / 4.0;
        }
        for &f in self.tris_of(i) {
            let [a, b, c] = self.complex.tris[f as usize];
            w += lam * 0.5 * self.edge(a, b).cross(self.edge(a, c)).length() / 3.0;
        }
        for &s in self.segs_of(i) {
            let [a, b] = self.complex.segs[s as usize];
            w += 0.25 * std::f64::consts::PI * lam * lam * self.edge(a, b).length() / 2.0;
        }
        w
    }

    /// Particle `i`'s shares of its live elements' measures (Eq. 4): (Σ V_t/4, Σ A_f/3,
    /// Σ L_s/2), so that W_n = tet share + λ area share + (π/4) λ² length share (the
    /// thickness solve's coefficients).
    fn measure_shares(&self, i: u32) -> (f64, f64, f64) {
        let (mut v, mut a, mut l) = (0.0, 0.0, 0.0);
        for &t in self.tets_of(i) {
            v += self.tet_volume(self.complex.tets[t as usize]).abs() / 4.0;
        }
        for &f in self.tris_of(i) {
            let [p, q, r] = self.complex.tris[f as usize];
            a += 0.5 * self.edge(p, q).cross(self.edge(p, r)).length() / 3.0;
        }
        for &sg in self.segs_of(i) {
            let [p, q] = self.complex.segs[sg as usize];
            l += self.edge(p, q).length() / 2.0;
        }
        (v, a, l)
    }

    /// Live tets containing both `a` and `b`.
    pub fn edge_tets(&self, a: u32, b: u32) -> Vec<u32> {
        self.vtet[a as usize]
            .iter()
            .copied()
            .filter(|&t| self.complex.tets[t as usize].contains(&b))
            .collect()
    }

    /// Live triangles containing both `a` and `b`.
    pub fn edge_tris(&self, a: u32, b: u32) -> Vec<u32> {
        self.vtri[a as usize]
            .iter()
            .copied()
            .filter(|&f| self.complex.tris[f as usize].contains(&b))
            .collect()
    }

    /// Live segments joining `a` and `b`.
    pub fn edge_segs(&self, a: u32, b: u32) -> Vec<u32> {
        self.vseg[a as usize]
            .iter()
            .copied()
            .filter(|&s| self.complex.segs[s as usize].contains(&b))
            .collect()
    }

    /// Whether `a` and `b` share any live element.
    pub fn adjacent(&self, a: u32, b: u32) -> bool {
        self.vtet[a as usize]
            .iter()
            .any(|&t| self.complex.tets[t as usize].contains(&b))
            || self.vtri[a as usize]
                .iter()
                .any(|&f| self.complex.tris[f as usize].contains(&b))
            || self.vseg[a as usize]
                .iter()
                .any(|&s| self.complex.segs[s as usize].contains(&b))
    }

    /// The particles sharing an element with `a`, sorted, without `a`.
    pub fn neighbours(&self, a: u32) -> Vec<u32> {
        let mut out = Vec::new();
        for &t in &self.vtet[a as usize] {
            out.extend_from_slice(&self.complex.tets[t as usize]);
        }
        for &f in &self.vtri[a as usize] {
            out.extend_from_slice(&self.complex.tris[f as usize]);
        }
        for &s in &self.vseg[a as usize] {
            out.extend_from_slice(&self.complex.segs[s as usize]);
        }
        out.sort_unstable();
        out.dedup();
        out.retain(|&v| v != a);
        out
    }

    /// `vs` and every particle sharing an element with one of them, sorted, each once.
    pub fn ring(&self, vs: &[u32]) -> Vec<u32> {
        let mut out: Vec<u32> = vs
            .iter()
            .flat_map(|&v| self.neighbours(v).into_iter().chain([v]))
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Number of live tets having the face `{a, b, c}`.
    pub fn face_tet_count(&self, a: u32, b: u32, c: u32) -> usize {
        self.vtet[a as usize]
            .iter()
            .filter(|&&t| {
                let tt = &self.complex.tets[t as usize];
                tt.contains(&b) && tt.contains(&c)
            })
            .count()
    }

    /// Whether `a` lies on the boundary of the tet region (on a face of exactly one tet), or
    /// belongs to a triangle, a segment or nothing: the vertices that may snap (paper §8).
    pub fn is_boundary_vertex(&self, a: u32) -> bool {
        let i = a as usize;
        if !self.vtri[i].is_empty() || !self.vseg[i].is_empty() || self.vtet[i].is_empty() {
            return true;
        }
        self.vtet[i].iter().any(|&t| {
            let tt = self.complex.tets[t as usize];
            // The three other vertices, in the tet's order (no allocation: this runs for
            // every collapse candidate).
            let mut others = [0u32; 3];
            let mut n = 0;
            for &v in &tt {
                if v != a && n < 3 {
                    others[n] = v;
                    n += 1;
                }
            }
            (0..3).any(|k| {
                let (b, c) = (others[k], others[(k + 1) % 3]);
                self.face_tet_count(a, b, c) == 1
            })
        })
    }

    /// [`MeshEditor::is_boundary_vertex`] for every particle at once, from one sort of all
    /// tet faces (a face met once is on the boundary).
    pub fn boundary_vertices(&self) -> Vec<bool> {
        let live = (self.complex.tets.iter().enumerate())
            .filter(|&(t, _)| self.tet_alive[t])
            .map(|(_, tt)| *tt);
        let mut out = on_a_free_tet_face(self.len(), live);
        for (i, o) in out.iter_mut().enumerate() {
            *o |= !self.vtri[i].is_empty() || !self.vseg[i].is_empty() || self.vtet[i].is_empty();
        }
        out
    }

    /// Whether a live tet has exactly the vertex set of `t`.
    pub fn has_tet(&self, t: [u32; 4]) -> bool {
        let mut s = t;
        s.sort_unstable();
        self.vtet[t[0] as usize].iter().any(|&k| {
            let mut o = self.complex.tets[k as usize];
            o.sort_unstable();
            o == s
        })
    }

    /// Whether a live free triangle has exactly the vertex set of `f`.
    pub fn has_tri(&self, f: [u32; 3]) -> bool {
        let mut s = f;
        s.sort_unstable();
        self.vtri[f[0] as usize].iter().any(|&k| {
            let mut o = self.complex.tris[k as usize];
            o.sort_unstable();
            o == s
        })
    }

    /// Whether `{a, b}` is an edge of a live tet or free triangle (so not free).
    pub fn edge_in_higher(&self, a: u32, b: u32) -> bool {
        self.vtet[a as usize]
            .iter()
            .any(|&t| self.complex.tets[t as usize].contains(&b))
            || self.vtri[a as usize]
                .iter()
                .any(|&f| self.complex.tris[f as usize].contains(&b))
    }

    /// Whether `{a, b, c}` is a face of a live tet.
    pub fn face_in_tet(&self, a: u32, b: u32, c: u32) -> bool {
        self.face_tet_count(a, b, c) > 0
    }

    /// Removes the free triangles and segments of `v` that are no longer maximal (a face or
    /// edge of a higher element) or that duplicate another, after an edit around `v`.
    /// Returns how many were removed.
    pub fn tidy_around(&mut self, v: u32) -> usize {
        let mut removed = 0;
        let mut tris = self.vtri[v as usize].clone();
        tris.sort_unstable();
        for (k, &f) in tris.iter().enumerate() {
            let ff = self.complex.tris[f as usize];
            let mut key = ff;
            key.sort_unstable();
            let dup = tris[..k].iter().any(|&g| {
                self.tri_alive(g) && {
                    let mut o = self.complex.tris[g as usize];
                    o.sort_unstable();
                    o == key
                }
            });
            if dup || self.face_in_tet(ff[0], ff[1], ff[2]) {
                self.remove_tri(f);
                removed += 1;
            }
        }
        let mut segs = self.vseg[v as usize].clone();
        segs.sort_unstable();
        for (k, &s) in segs.iter().enumerate() {
            let [a, b] = self.complex.segs[s as usize];
            let dup = segs[..k].iter().any(|&g| {
                self.seg_alive(g) && {
                    let [c, d] = self.complex.segs[g as usize];
                    (c == a && d == b) || (c == b && d == a)
                }
            });
            if dup || self.edge_in_higher(a, b) {
                self.remove_seg(s);
                removed += 1;
            }
        }
        removed
    }

    /// The complex as it stands, compacted (for checks between operations).
    pub fn snapshot(&self) -> Complex {
        self.clone().finish().0
    }

    /// Compacts tombstones and returns the edited complex and the lineage of its particles
    /// (in terms of the complex the editor was opened on).
    pub fn finish(self) -> (Complex, Lineage) {
        let MeshEditor {
            mut complex,
            mut lineage,
            tet_alive,
            tri_alive,
            seg_alive,
            dead,
            ..
        } = self;
        let keep: Vec<bool> = dead.iter().map(|&d| !d).collect();
        let remap = complex.particles.retain(&keep, &mut lineage);
        fn compact<const K: usize>(elems: &mut Vec<[u32; K]>, alive: &[bool], remap: &[u32]) {
            let mut k = alive.iter();
            elems.retain(|_| *k.next().expect("one flag per element"));
            for e in elems.iter_mut() {
                for v in e.iter_mut() {
                    *v = remap[*v as usize];
                    debug_assert!(*v != u32::MAX, "a live element refers to a dead particle");
                }
            }
        }
        compact(&mut complex.tets, &tet_alive, &remap);
        compact(&mut complex.tris, &tri_alive, &remap);
        compact(&mut complex.segs, &seg_alive, &remap);
        (complex, lineage)
    }
}

/// Which of `n` particles lie on a face of exactly one of `tets` (the free surface of the
/// tet region), from one sort of every tet face.
pub fn on_a_free_tet_face(n: usize, tets: impl Iterator<Item = [u32; 4]>) -> Vec<bool> {
    let mut faces: Vec<[u32; 3]> = Vec::with_capacity(4 * tets.size_hint().0);
    for mut k in tets {
        k.sort_unstable();
        faces.extend([
            [k[1], k[2], k[3]],
            [k[0], k[2], k[3]],
            [k[0], k[1], k[3]],
            [k[0], k[1], k[2]],
        ]);
    }
    faces.sort_unstable();
    let mut out = vec![false; n];
    for run in faces.chunk_by(|a, b| a == b) {
        if run.len() == 1 {
            for &v in &run[0] {
                out[v as usize] = true;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::build::{ShapeAttributes, add_tet_block};

    #[test]
    fn boundary_vertices_agree_with_the_local_query() {
        let mut c = Complex::default();
        let attr = ShapeAttributes {
            density: 1000.0,
            length_scale: 0.1,
            ..Default::default()
        };
        add_tet_block(
            &mut c,
            DVec3::ZERO,
            DVec3::splat(0.3),
            [3; 3],
            [false; 3],
            attr,
            &|_| true,
        );
        let ed = MeshEditor::new(c);
        let all = ed.boundary_vertices();
        for i in 0..ed.len() as u32 {
            assert_eq!(all[i as usize], ed.is_boundary_vertex(i), "particle {i}");
        }
        // A 4×4×4 lattice has 2×2×2 interior points.
        assert_eq!(all.iter().filter(|&&b| !b).count(), 8);
    }
}
