//! Keeps the complex's element lists *maximal and unique* after edits: a free triangle that
//! has become a face of a tet, a free segment that has become an edge of a tet or triangle,
//! and duplicates of either are removed; so are triangles and segments that have collapsed
//! to zero measure. Tets are never removed here (operations refuse to make bad ones).

use std::collections::HashSet;

use super::editor::MeshEditor;

/// Counts of what [`cleanup`] removed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CleanupCounts {
    /// Free triangles removed (face of a tet, duplicate, or zero area).
    pub triangles: usize,
    /// Free segments removed (edge of a higher element, duplicate, or zero length).
    pub segments: usize,
}

fn key3(mut f: [u32; 3]) -> [u32; 3] {
    f.sort_unstable();
    f
}

fn key2(s: [u32; 2]) -> [u32; 2] {
    [s[0].min(s[1]), s[0].max(s[1])]
}

/// Removes non-maximal, duplicate and degenerate free triangles and segments. Asks the
/// editor's incidence whether a triangle is a tet face or a segment an edge of a higher
/// element, so the cost follows the number of free triangles and segments, not of tets.
pub fn cleanup(ed: &mut MeshEditor) -> CleanupCounts {
    let mut counts = CleanupCounts::default();
    let mut seen_tri: HashSet<[u32; 3]> = HashSet::new();
    for f in 0..ed.complex.tris.len() as u32 {
        if !ed.tri_alive(f) {
            continue;
        }
        let ff = ed.complex.tris[f as usize];
        let k = key3(ff);
        let area = ed.edge(ff[0], ff[1]).cross(ed.edge(ff[0], ff[2])).length();
        if ed.face_in_tet(ff[0], ff[1], ff[2]) || !seen_tri.insert(k) || !(area > 0.0) {
            ed.remove_tri(f);
            counts.triangles += 1;
        }
    }
    let mut seen_seg: HashSet<[u32; 2]> = HashSet::new();
    for s in 0..ed.complex.segs.len() as u32 {
        if !ed.seg_alive(s) {
            continue;
        }
        let ss = ed.complex.segs[s as usize];
        let k = key2(ss);
        if ed.edge_in_higher(ss[0], ss[1])
            || !seen_seg.insert(k)
            || !(ed.edge(ss[0], ss[1]).length() > 0.0)
        {
            ed.remove_seg(s);
            counts.segments += 1;
        }
    }
    counts
}
