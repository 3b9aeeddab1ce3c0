//! Tet flips for quality (docs/method.md §7): the
//! 2–3 flip (two tets sharing a face become three around the edge joining their apexes) and
//! the 3–2 flip (three tets around an interior edge become two sharing a face). Both keep the
//! region, hence the volume, exactly; particles do not move. The flip shifts control volume
//! between its five vertices, so mass follows (`MeshEditor::rebalance`) to keep each one's
//! density. A flip
//! is made only when it raises the worst volume–length quality of the tets involved.

use super::editor::MeshEditor;
use super::quality::tet_quality;

fn quality(ed: &MeshEditor, t: [u32; 4]) -> f64 {
    tet_quality(ed.mshape(t))
}

/// `t` reordered to positive orientation (swapping two vertices if needed).
fn oriented(ed: &MeshEditor, t: [u32; 4]) -> [u32; 4] {
    if ed.tet_volume(t) < 0.0 {
        [t[1], t[0], t[2], t[3]]
    } else {
        t
    }
}

/// Whether the new tets tile exactly the region of the old ones: their unsigned volumes
/// sum to the old total (to rounding). Fails when the cavity is not convex, where the new
/// tets would overlap or leave a gap.
fn same_region(ed: &MeshEditor, old: &[[u32; 4]], new: &[[u32; 4]]) -> bool {
    let v_old: f64 = old.iter().map(|&t| ed.tet_volume(t)).sum();
    let v_new: f64 = new.iter().map(|&t| ed.tet_volume(t).abs()).sum();
    (v_new - v_old).abs() <= 1e-10 * v_old
}

/// Tries the 2–3 flip of the face shared by tets `t1` and `t2`; returns whether it happened.
pub fn try_flip_23(ed: &mut MeshEditor, t1: u32, t2: u32) -> bool {
    let (a1, a2) = (ed.complex.tets[t1 as usize], ed.complex.tets[t2 as usize]);
    let shared: Vec<u32> = a1.iter().copied().filter(|v| a2.contains(v)).collect();
    if shared.len() != 3 {
        return false;
    }
    let d = *a1.iter().find(|v| !shared.contains(v)).expect("apex of t1");
    let e = *a2.iter().find(|v| !shared.contains(v)).expect("apex of t2");
    if ed.adjacent(d, e) {
        return false;
    }
    let old = quality(ed, a1).min(quality(ed, a2));
    let new: Vec<[u32; 4]> = (0..3)
        .map(|k| oriented(ed, [shared[k], shared[(k + 1) % 3], d, e]))
        .collect();
    let q_new = new
        .iter()
        .map(|&t| quality(ed, t))
        .fold(f64::INFINITY, f64::min);
    if !(q_new > old) || !same_region(ed, &[a1, a2], &new) {
        return false;
    }
    let densities = ed.densities(&[shared[0], shared[1], shared[2], d, e]);
    ed.remove_tet(t1);
    ed.remove_tet(t2);
    for t in new {
        ed.add_tet(t);
    }
    ed.tidy_around(d);
    ed.tidy_around(e);
    ed.rebalance(&densities);
    true
}

/// Tries the 3–2 flip of the interior edge (a, b) when exactly three tets surround it;
/// returns whether it happened.
pub fn try_flip_32(ed: &mut MeshEditor, a: u32, b: u32) -> bool {
    let tets = ed.edge_tets(a, b);
    if tets.len() != 3 {
        return false;
    }
    let mut ring: Vec<u32> = Vec::new();
    for &t in &tets {
        for &v in &ed.complex.tets[t as usize] {
            if v != a && v != b {
                ring.push(v);
            }
        }
    }
    ring.sort_unstable();
    // A closed ring of three: each ring vertex in exactly two of the tets.
    if ring.len() != 6 || ring[0] != ring[1] || ring[2] != ring[3] || ring[4] != ring[5] {
        return false;
    }
    let (c, d, e) = (ring[0], ring[2], ring[4]);
    if ed.face_tet_count(c, d, e) > 0 || ed.has_tri([c, d, e]) {
        return false;
    }
    let old = tets
        .iter()
        .map(|&t| quality(ed, ed.complex.tets[t as usize]))
        .fold(f64::INFINITY, f64::min);
    let new = [oriented(ed, [c, d, e, a]), oriented(ed, [c, d, e, b])];
    let q_new = quality(ed, new[0]).min(quality(ed, new[1]));
    let olds: Vec<[u32; 4]> = tets.iter().map(|&t| ed.complex.tets[t as usize]).collect();
    if !(q_new > old) || !same_region(ed, &olds, &new) {
        return false;
    }
    let densities = ed.densities(&[a, b, c, d, e]);
    for t in tets {
        ed.remove_tet(t);
    }
    for t in new {
        ed.add_tet(t);
    }
    for v in [c, d, e] {
        ed.tidy_around(v);
    }
    ed.rebalance(&densities);
    true
}

/// Tries every 3–2 flip of tet `t`'s edges and every 2–3 flip of its faces, stopping at the
/// first that improves quality; returns whether one happened.
pub fn improve_tet(ed: &mut MeshEditor, t: u32) -> bool {
    let tt = ed.complex.tets[t as usize];
    for i in 0..4 {
        for j in i + 1..4 {
            if try_flip_32(ed, tt[i], tt[j]) {
                return true;
            }
        }
    }
    for k in 0..4 {
        let f: Vec<u32> = (0..4).filter(|&m| m != k).map(|m| tt[m]).collect();
        let other = ed.tets_of(f[0]).iter().copied().find(|&o| {
            o != t && {
                let oo = ed.complex.tets[o as usize];
                oo.contains(&f[1]) && oo.contains(&f[2])
            }
        });
        if let Some(o) = other
            && try_flip_23(ed, t, o)
        {
            return true;
        }
    }
    false
}
