//! Edge collapse (paper §8; docs/method.md §7): particle `a` merges into particle `b`.
//!
//! The survivor takes the mass sum and the mass-weighted momentum (exact). Its position:
//! - `b`'s own when only `a` is on the boundary of nothing (an interior vertex moving onto a
//!   neighbour changes no volume);
//! - on two boundary vertices of tets, the point of the edge that keeps the total tet volume
//!   (the volume is affine in the merged vertex's position); where that point lies beyond
//!   an end, the clamped end moved along the volume gradient onto the volume-keeping plane
//!   (with [`CollapseLimits::off_edge`]; else the clamped end, which changes the volume);
//! - otherwise the mass-weighted mean.
//!
//! A collapse is refused when it would invert a tet, make the worst affected tet worse than
//! `min(quality floor, worst before)`, flip a triangle, create an edge longer than the split
//! threshold, duplicate an element, or break the link condition (which would pinch the
//! complex into a non-manifold shape). Elements containing both ends disappear; where the
//! image of one (the element with `a` dropped) is no longer part of anything, it stays as a
//! free element of one dimension less, so a collapsing fin becomes a sheet and a collapsing
//! sliver triangle a filament instead of vanishing — unless `drop_flaps` is set and the image
//! of a tet has all three vertices still in tets: that triangle would be a flap on the
//! remaining volume, and goes.

use glam::DVec3;

use super::editor::MeshEditor;
use super::quality::{tet_quality, tet_volume, tri_quality};

/// Largest relative change of the two stars' tet volume a collapse may make.
pub const MAX_COLLAPSE_VOLUME_CHANGE: f64 = 0.02;

/// Thresholds of one collapse.
#[derive(Clone, Copy, Debug)]
pub struct CollapseLimits {
    /// Split factor: no edge of the survivor may exceed `c_split · h̄` afterwards.
    pub c_split: f64,
    /// Quality floor of the tets the collapse creates (volume–length measure).
    pub min_quality: f64,
    /// Whether the image of a removed tet whose three vertices all keep tets is dropped
    /// instead of kept as a triangle ([`super::RemeshSettings::collapse_embedded_slivers`]).
    pub drop_flaps: bool,
    /// Whether a boundary collapse whose volume-keeping point lies beyond an end of the
    /// edge steps off the edge to keep the volume (only with [`super::Surroundings::Free`]).
    pub off_edge: bool,
}

fn sorted<const K: usize>(mut v: [u32; K]) -> [u32; K] {
    v.sort_unstable();
    v
}

/// Vertices c with a face (a, b, c) in a live tet or triangle.
fn edge_link(ed: &MeshEditor, a: u32, b: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for t in ed.edge_tets(a, b) {
        out.extend(
            ed.complex.tets[t as usize]
                .iter()
                .filter(|&&v| v != a && v != b),
        );
    }
    for f in ed.edge_tris(a, b) {
        out.extend(
            ed.complex.tris[f as usize]
                .iter()
                .filter(|&&v| v != a && v != b),
        );
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// Faces (edges of the link) {c, d} with a triangle (v, c, d) in a tet or free triangle of v,
/// c, d ≠ `other`.
fn opposite_edges(ed: &MeshEditor, v: u32, other: u32) -> Vec<[u32; 2]> {
    let mut out = Vec::new();
    for &t in ed.tets_of(v) {
        let tt = ed.complex.tets[t as usize];
        if tt.contains(&other) {
            continue;
        }
        let o: Vec<u32> = tt.iter().copied().filter(|&x| x != v).collect();
        for k in 0..3 {
            out.push(sorted([o[k], o[(k + 1) % 3]]));
        }
    }
    for &f in ed.tris_of(v) {
        let ff = ed.complex.tris[f as usize];
        if ff.contains(&other) {
            continue;
        }
        let o: Vec<u32> = ff.iter().copied().filter(|&x| x != v).collect();
        out.push(sorted([o[0], o[1]]));
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The link condition of edge (a, b): every common neighbour spans a face with the edge, and
/// every common link edge {c, d} spans a tet with it.
fn link_condition(ed: &MeshEditor, a: u32, b: u32) -> bool {
    let na = ed.neighbours(a);
    let nb = ed.neighbours(b);
    let lab = edge_link(ed, a, b);
    for c in &na {
        if *c != b && nb.binary_search(c).is_ok() && lab.binary_search(c).is_err() {
            return false;
        }
    }
    let ea = opposite_edges(ed, a, b);
    let eb = opposite_edges(ed, b, a);
    for e in &ea {
        if eb.binary_search(e).is_ok() && !ed.has_tet([a, b, e[0], e[1]]) {
            return false;
        }
    }
    true
}

/// The merged position (see the module documentation); `off_edge` lets it leave the edge
/// to keep the volume.
fn merged_position(
    ed: &MeshEditor,
    a: u32,
    b: u32,
    (a_bnd, b_bnd): (bool, bool),
    off_edge: bool,
) -> DVec3 {
    let (xa, e) = (ed.x(a), ed.edge(a, b));
    let p = &ed.complex.particles;
    let (ma, mb) = (p.mass[a as usize], p.mass[b as usize]);
    let mass_weighted = xa + (mb / (ma + mb)) * e;
    if !a_bnd && b_bnd {
        return ed.x(b);
    }
    if a_bnd && !b_bnd {
        return xa;
    }
    if !(a_bnd && b_bnd) || ed.tets_of(a).is_empty() || ed.tets_of(b).is_empty() {
        return mass_weighted;
    }
    // Σ volume of the surviving tets with the merged vertex at xa + q (q relative to xa) is
    // affine in q: V(q) = V(0) + g·q.
    let mut before = 0.0;
    let mut kept: Vec<[u32; 4]> = Vec::new();
    let mut seen: Vec<u32> = Vec::new();
    for &t in ed.tets_of(a).iter().chain(ed.tets_of(b)) {
        if seen.contains(&t) {
            continue;
        }
        seen.push(t);
        let tt = ed.complex.tets[t as usize];
        before += ed.tet_volume(tt);
        if !(tt.contains(&a) && tt.contains(&b)) {
            kept.push(tt);
        }
    }
    let volume_at = |q: DVec3| -> f64 {
        kept.iter()
            .map(|tt| {
                tet_volume(tt.map(|v| {
                    if v == a || v == b {
                        xa + q
                    } else {
                        xa + ed.edge(a, v)
                    }
                }))
            })
            .sum()
    };
    let v0 = volume_at(DVec3::ZERO);
    let beta = volume_at(e) - v0;
    if beta.abs() <= 1e-14 * before.abs().max(f64::MIN_POSITIVE) {
        return mass_weighted;
    }
    let s_free = (before - v0) / beta;
    let s = s_free.clamp(0.0, 1.0);
    let q = s * e;
    if s == s_free || !off_edge {
        return xa + q;
    }
    // The volume-keeping point fell off the edge: from the clamped end, step along the
    // volume gradient g onto the plane V = before (exact, V being affine).
    let d = e.length();
    let vq = volume_at(q);
    let g = DVec3::new(
        volume_at(q + DVec3::X * d) - vq,
        volume_at(q + DVec3::Y * d) - vq,
        volume_at(q + DVec3::Z * d) - vq,
    ) / d;
    let g2 = g.length_squared();
    if !(g2 > 0.0) {
        return xa + q;
    }
    xa + q + ((before - vq) / g2) * g
}

/// Whether collapsing edge (a, b) would leave a triangle image: a tet of the edge whose
/// faces opposite a and opposite b are both on the boundary (the merged face then lies in
/// no tet and becomes a free triangle, its vertices sheet vertices).
pub fn may_leave_sheet(ed: &MeshEditor, a: u32, b: u32) -> bool {
    ed.edge_tets(a, b).into_iter().any(|t| {
        let tt = ed.complex.tets[t as usize];
        let o: Vec<u32> = tt.iter().copied().filter(|&v| v != a && v != b).collect();
        ed.face_tet_count(a, o[0], o[1]) == 1 && ed.face_tet_count(b, o[0], o[1]) == 1
    })
}

/// Tries to merge `a` into `b`; returns whether it happened.
pub fn try_collapse_edge(ed: &mut MeshEditor, a: u32, b: u32, lim: &CollapseLimits) -> bool {
    if !link_condition(ed, a, b) {
        return false;
    }
    let (a_bnd, b_bnd) = (ed.is_boundary_vertex(a), ed.is_boundary_vertex(b));
    let p_new = merged_position(ed, a, b, (a_bnd, b_bnd), lim.off_edge);
    let xa = ed.x(a);
    // Positions relative to xa, with a and b at the merged point.
    let rel = |ed: &MeshEditor, v: u32| -> DVec3 {
        if v == a || v == b {
            ed.complex.domain.delta(xa, p_new)
        } else {
            ed.edge(a, v)
        }
    };
    // Lengths and qualities in the meshing space, volumes and orientations in real space.
    let m = ed.metric;
    let h_ab = 0.5
        * (ed.complex.particles.length_scale[a as usize]
            + ed.complex.particles.length_scale[b as usize]);
    // New edges stay below the split threshold.
    let mut others = ed.neighbours(a);
    others.extend(ed.neighbours(b));
    others.sort_unstable();
    others.dedup();
    for &v in &others {
        if v == a || v == b {
            continue;
        }
        let hbar = 0.5 * (h_ab + ed.complex.particles.length_scale[v as usize]);
        if (m * (rel(ed, v) - rel(ed, a))).length() > lim.c_split * hbar {
            return false;
        }
    }
    // Tets: no inversion, no loss of quality below the floor, no duplicates.
    let mut worst_before = f64::INFINITY;
    let mut worst_after = f64::INFINITY;
    let mut seen: Vec<u32> = Vec::new();
    let (mut vol_before, mut vol_after) = (0.0, 0.0);
    for &t in ed.tets_of(a).iter().chain(ed.tets_of(b)) {
        if seen.contains(&t) {
            continue;
        }
        seen.push(t);
        let tt = ed.complex.tets[t as usize];
        worst_before = worst_before.min(tet_quality(tt.map(|v| m * (xa + ed.edge(a, v)))));
        vol_before += tet_volume(tt.map(|v| xa + ed.edge(a, v)));
        if tt.contains(&a) && tt.contains(&b) {
            continue;
        }
        vol_after += tet_volume(tt.map(|v| rel(ed, v)));
        let q = tet_quality(tt.map(|v| m * rel(ed, v)));
        if !(q > 0.0) {
            return false;
        }
        worst_after = worst_after.min(q);
        if tt.contains(&a) && ed.has_tet(tt.map(|v| if v == a { b } else { v })) {
            return false;
        }
    }
    // A collapse whose merged point cannot keep the volume (an end without tets: the mass-
    // weighted mean) changes it; more than MAX_COLLAPSE_VOLUME_CHANGE of the stars' volume
    // is refused (the mass there could not keep its density).
    if (vol_after - vol_before).abs() > MAX_COLLAPSE_VOLUME_CHANGE * vol_before {
        return false;
    }
    if worst_after < lim.min_quality.min(worst_before) {
        return false;
    }
    // Triangles: no flip, no near-degenerate result, no duplicates.
    let mut seen_f: Vec<u32> = Vec::new();
    for &f in ed.tris_of(a).iter().chain(ed.tris_of(b)) {
        if seen_f.contains(&f) {
            continue;
        }
        seen_f.push(f);
        let ff = ed.complex.tris[f as usize];
        if ff.contains(&a) && ff.contains(&b) {
            continue;
        }
        let old = ff.map(|v| xa + ed.edge(a, v));
        let new = ff.map(|v| rel(ed, v));
        let n_old = (old[1] - old[0]).cross(old[2] - old[0]);
        let n_new = (new[1] - new[0]).cross(new[2] - new[0]);
        if !(n_old.dot(n_new) > 0.0)
            || tri_quality(new.map(|x| m * x))
                < 0.5 * lim.min_quality.min(tri_quality(old.map(|x| m * x)))
        {
            return false;
        }
        if ff.contains(&a) && ed.has_tri(ff.map(|v| if v == a { b } else { v })) {
            return false;
        }
    }
    for &s in ed.segs_of(a) {
        let ss = ed.complex.segs[s as usize];
        if ss.contains(&b) {
            continue;
        }
        let o = if ss[0] == a { ss[1] } else { ss[0] };
        if !ed.edge_segs(b, o).is_empty() {
            return false;
        }
    }
    // Densities before, so the ring and the survivor keep them (see `rebalance`).
    let ring: Vec<u32> = others
        .iter()
        .copied()
        .filter(|&v| v != a && v != b)
        .collect();
    ed.settle_thickness(&[a, b]);
    let mut densities = ed.densities(&ring);
    let pair = {
        let w = ed.control_volume(a) + ed.control_volume(b);
        let m = ed.complex.particles.mass[a as usize] + ed.complex.particles.mass[b as usize];
        if w > 0.0 { m / w } else { 0.0 }
    };
    densities.push((b, pair));
    // Apply: drop the elements of the edge, keeping their images where nothing else has them.
    let mut tri_images = Vec::new();
    let mut seg_images = Vec::new();
    for t in ed.edge_tets(a, b) {
        let tt = ed.complex.tets[t as usize];
        let o: Vec<u32> = tt.iter().copied().filter(|&v| v != a).collect();
        tri_images.push([o[0], o[1], o[2]]);
        ed.remove_tet(t);
    }
    for f in ed.edge_tris(a, b) {
        let ff = ed.complex.tris[f as usize];
        let o: Vec<u32> = ff.iter().copied().filter(|&v| v != a).collect();
        seg_images.push([o[0], o[1]]);
        ed.remove_tri(f);
    }
    for s in ed.edge_segs(a, b) {
        ed.remove_seg(s);
    }
    ed.replace_vertex(a, b);
    ed.absorb(b, a, p_new);
    for f in tri_images {
        // An image whose three vertices all keep tets would lie on (or in) the remaining
        // volume: a flap of sheet of almost no thickness over its surface, unsupported from
        // below, which the projection kicked to 0.75 m/s on the remeshed Huppert puddle.
        // With `drop_flaps` it is dropped (the volume check above bounded what that loses).
        if lim.drop_flaps && f.iter().all(|&v| !ed.tets_of(v).is_empty()) {
            continue;
        }
        if !ed.face_in_tet(f[0], f[1], f[2]) && !ed.has_tri(f) {
            ed.add_tri(f);
        }
    }
    for s in seg_images {
        if !ed.edge_in_higher(s[0], s[1]) && ed.edge_segs(s[0], s[1]).is_empty() {
            ed.add_seg(s);
        }
    }
    ed.tidy_around(b);
    ed.rebalance(&densities);
    true
}
