//! Boundary-vertex snap (paper §8, after Da et al. 2014; docs/method.md §7): two
//! non-neighbouring boundary or codimensional vertices closer than `c_snap · h̄` become one
//! vertex, which glues elements across codimensions: a droplet is reabsorbed, a filament end
//! rejoins the sheet or volume it touches, two sheets that meet share a vertex.
//!
//! The merged particle takes the mass sum and mass-weighted momentum (exact) and sits at the
//! mass-weighted position, or at one of the two positions if the mean would invert or spoil a
//! tet, or turn over, spoil or fold a free triangle ([`FOLD_DEG`]) or shrink a segment to
//! nothing; a snap that would duplicate a tet, or that no position makes sound, is refused.
//! Duplicate or no-longer-maximal triangles and segments it creates are removed by the
//! cleanup that follows.
//!
//! A snap changes the measured volume Σ W_n: closing a gap between two surfaces moves each
//! vertex out of its own volume (the pour's landing stream gained about one particle's
//! volume per snap, 1 % of the whole in a step of 20 snaps), and an absorbed droplet's
//! m/ρ is no longer counted once its mass sits in a surface vertex. That change is given
//! back by moving the merged vertex and its neighbours along the gradient of the measured
//! volume ([`super::restore_volume`]) — the surface around the merge moves in or out by a
//! fraction of h — before the group's masses are rebalanced. Where that move would spoil a
//! tet the snap keeps its change, and the projection's volume correction removes it over
//! the following steps.

use glam::DVec3;

use super::editor::MeshEditor;
use super::quality::{tet_quality, tri_quality};
use super::restore_volume::{restore_measured_volume, volume_excess};
use super::spatial_hash::close_pairs;

/// Smallest fraction of its quality a tet may keep when the surface moves to give back the
/// volume a snap made or lost.
const QUALITY_KEPT: f64 = 0.5;
/// A snap's volume change below this fraction of the merged particle's W_n is left alone.
const VOLUME_TOLERANCE: f64 = 1e-12;

/// Snaps every close non-adjacent boundary pair (greedily, closest first; a particle snaps
/// at most once per pass). Returns the number of snaps.
pub fn snap_pass(
    ed: &mut MeshEditor,
    c_snap: f64,
    min_quality: f64,
    after: &mut dyn FnMut(&MeshEditor, &'static str),
) -> usize {
    let n = ed.len() as u32;
    let boundary = ed.boundary_vertices();
    let ids: Vec<u32> = (0..n)
        .filter(|&i| !ed.is_dead(i) && boundary[i as usize])
        .collect();
    let hmax = ids
        .iter()
        .map(|&i| ed.complex.particles.length_scale[i as usize])
        .fold(0.0, f64::max);
    let pairs = close_pairs(
        &ed.complex.domain,
        &ids,
        &ed.complex.particles.x,
        // Meshing-space distance is at least the smallest metric scale times the real one.
        c_snap * hmax / ed.metric.min_element(),
    );
    let mut touched = vec![false; n as usize];
    let mut count = 0;
    for (_, i, j) in pairs {
        if touched[i as usize] || touched[j as usize] {
            continue;
        }
        let hbar = ed.mean_h(&[i, j]);
        // In the meshing space (the same bits as `d` when the metric is isotropic).
        let d = ed.medge(i, j).length();
        if d >= c_snap * hbar || ed.adjacent(i, j) {
            continue;
        }
        if try_snap(ed, i, j, min_quality) {
            touched[i as usize] = true;
            touched[j as usize] = true;
            count += 1;
            after(ed, "snap");
        }
    }
    count
}

/// Tries to merge `j` into `i`; returns whether it happened.
pub fn try_snap(ed: &mut MeshEditor, i: u32, j: u32, min_quality: f64) -> bool {
    let p = &ed.complex.particles;
    let (mi, mj) = (p.mass[i as usize], p.mass[j as usize]);
    let xi = ed.x(i);
    let e = ed.edge(i, j);
    // Duplicate tets would fold two volumes onto each other.
    for &t in ed.tets_of(j) {
        let tt = ed.complex.tets[t as usize];
        if ed.has_tet(tt.map(|v| if v == j { i } else { v })) {
            return false;
        }
    }
    // No face may end up in more than two tets (that would overlap two volumes).
    for &t in ed.tets_of(j) {
        let tt = ed.complex.tets[t as usize];
        let o: Vec<u32> = tt.iter().copied().filter(|&v| v != j).collect();
        for k in 0..3 {
            let (c, d) = (o[k], o[(k + 1) % 3]);
            if ed.face_tet_count(i, c, d) + ed.face_tet_count(j, c, d) > 2 {
                return false;
            }
        }
    }
    let candidates = [xi + (mj / (mi + mj)) * e, xi, xi + e];
    let valid = |ed: &MeshEditor, x: DVec3| -> bool {
        for &t in ed.tets_of(i).iter().chain(ed.tets_of(j)) {
            let tt = ed.complex.tets[t as usize];
            let m = ed.metric;
            let before = tet_quality(tt.map(|v| m * (xi + ed.edge(i, v))));
            let after = tet_quality(tt.map(|v| {
                m * if v == i || v == j {
                    x
                } else {
                    xi + ed.edge(i, v)
                }
            }));
            if !(after > 0.0) || after < min_quality.min(before) {
                return false;
            }
        }
        true
    };
    let Some(x) = candidates
        .into_iter()
        .find(|&x| valid(ed, x) && lower_valid(ed, i, j, x, min_quality))
    else {
        return false;
    };
    // Densities before, so the merged particle and its neighbours keep them.
    let mut group = ed.neighbours(i);
    group.extend(ed.neighbours(j));
    group.sort_unstable();
    group.dedup();
    ed.settle_thickness(&[i, j]);
    let mut densities = ed.densities(&group);
    let pair = {
        let w = ed.control_volume(i) + ed.control_volume(j);
        let m = mi + mj;
        if w > 0.0 { m / w } else { 0.0 }
    };
    densities.push((i, pair));
    let before = volume_error(ed, &group, &[i, j]);
    ed.replace_vertex(j, i);
    ed.absorb(i, j, x);
    ed.tidy_around(i);
    // The volume the merge made or lost, given back by moving the surface around it
    // before the masses are rebalanced (so the group's densities come back as they were).
    let live: Vec<u32> = std::iter::once(i)
        .chain(group.iter().copied())
        .filter(|&v| !ed.is_dead(v))
        .collect();
    ed.settle_thickness(&live);
    let movers: Vec<u32> = live
        .iter()
        .copied()
        .filter(|&v| !ed.tets_of(v).is_empty())
        .collect();
    let change = before - volume_error(ed, &group, &[i]);
    if change.abs() > VOLUME_TOLERANCE * (ed.control_volume(i) + f64::MIN_POSITIVE)
        && restore_measured_volume(ed, &movers, change, None, QUALITY_KEPT)
    {
        // The move changed the sheets' areas too: their thickness follows before the
        // rebalance reads their W_n.
        ed.settle_thickness(&live);
    }
    ed.rebalance(&densities);
    true
}

/// Whether merging `j` into `i` at `x` keeps the free triangles and segments around them
/// sound: no triangle turns over or degenerates (quality below half of `min(min_quality,
/// before)`), none duplicates another, no segment shrinks to nothing, and no two triangles
/// that then share an edge at the merged vertex lie folded onto each other (on one side of
/// that edge within [`FOLD_DEG`]) — the zipped fold two overlapping sheets make.
fn lower_valid(ed: &MeshEditor, i: u32, j: u32, x: DVec3, min_quality: f64) -> bool {
    let xi = ed.x(i);
    let m = ed.metric;
    let before = |v: u32| xi + ed.edge(i, v);
    let after = |v: u32| if v == i || v == j { x } else { before(v) };
    let mut tris: Vec<[u32; 3]> = Vec::new();
    for &f in ed.tris_of(i).iter().chain(ed.tris_of(j)) {
        let ff = ed.complex.tris[f as usize];
        if ff.contains(&i) && ff.contains(&j) {
            continue;
        }
        let old = ff.map(before);
        let new = ff.map(after);
        let n_old = (old[1] - old[0]).cross(old[2] - old[0]);
        let n_new = (new[1] - new[0]).cross(new[2] - new[0]);
        if !(n_old.dot(n_new) > 0.0)
            || tri_quality(new.map(|p| m * p))
                < 0.5 * min_quality.min(tri_quality(old.map(|p| m * p)))
        {
            return false;
        }
        let merged = ff.map(|v| if v == j { i } else { v });
        let mut key = merged;
        key.sort_unstable();
        if tris.iter().any(|t| {
            let mut k = *t;
            k.sort_unstable();
            k == key
        }) {
            continue;
        }
        tris.push(merged);
    }
    for &s in ed.segs_of(i).iter().chain(ed.segs_of(j)) {
        let ss = ed.complex.segs[s as usize];
        if ss.contains(&i) && ss.contains(&j) {
            continue;
        }
        let o = if ss[0] == i || ss[0] == j {
            ss[1]
        } else {
            ss[0]
        };
        if !((after(o) - x).length() > 0.0) {
            return false;
        }
    }
    // Pairs of triangles at the merged vertex sharing an edge (i, v).
    let cos_fold = FOLD_DEG.to_radians().cos();
    for (a, ta) in tris.iter().enumerate() {
        for tb in &tris[a + 1..] {
            for &v in ta.iter().filter(|&&v| v != i && tb.contains(&v)) {
                let third = |t: &[u32; 3]| {
                    *t.iter()
                        .find(|&&w| w != i && w != v)
                        .expect("three vertices")
                };
                let e = (after(v) - x).normalize_or_zero();
                let side = |w: u32| {
                    let d = after(w) - x;
                    d - e * d.dot(e)
                };
                let (da, db) = (side(third(ta)), side(third(tb)));
                let (la, lb) = (da.length(), db.length());
                if la > 0.0 && lb > 0.0 && da.dot(db) > cos_fold * la * lb {
                    return false;
                }
            }
        }
    }
    true
}

/// Two free triangles sharing an edge whose third vertices lie within this angle (degrees)
/// of each other about that edge are folded onto each other.
pub const FOLD_DEG: f64 = 20.0;

/// Σ (W_n − m/ρ) over the live particles of `group` and `extra` (each counted once).
fn volume_error(ed: &MeshEditor, group: &[u32], extra: &[u32]) -> f64 {
    let vs: Vec<u32> = extra
        .iter()
        .copied()
        .filter(|v| !group.contains(v))
        .chain(group.iter().copied())
        .collect();
    volume_excess(ed, &vs)
}
