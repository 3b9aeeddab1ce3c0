//! Codimension down-transitions (docs/method.md §7): a flat tet becomes triangles, a cap
//! triangle becomes segments, a sheet thinner than its rupture thickness tears into rims and
//! filaments, a filament thinner than its rupture diameter breaks into droplets.
//!
//! No particle's mass changes here: mass, momentum and every attribute stay on the
//! particles, and the volume moves to the new elements through the thickness update
//! (docs/method.md §1), which solves ρ W_n(λ) = m; it is done for the element's vertices
//! right away ([`MeshEditor::settle_thickness`]), so later operations in the pass see the new
//! sheet's λ. Up-transitions are the vertex snap.

use glam::DVec3;

use super::editor::MeshEditor;

/// Outward faces of a positively oriented tet, face k opposite vertex k.
pub(crate) const FACES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

/// The two sides of a flat tet at `p` (positively oriented): its faces (indices into
/// [`FACES`]) split by whether their outward normal agrees with the largest face's.
pub(crate) fn cover_sides(p: [DVec3; 4]) -> [Vec<usize>; 2] {
    let normals: Vec<DVec3> = FACES
        .iter()
        .map(|f| (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]))
        .collect();
    let big = (0..4)
        .max_by(|&i, &j| normals[i].length().total_cmp(&normals[j].length()))
        .expect("four faces");
    let (pos, neg): (Vec<usize>, Vec<usize>) =
        (0..4).partition(|&k| normals[k].dot(normals[big]) > 0.0);
    [pos, neg]
}

/// Replaces tet `t` by a cover of its faces projected on the plane of its largest face (2
/// faces for a quad-like sliver, 3 for a cap over an interior vertex): the side with more
/// faces that no other tet has, else the larger, skipping faces that surviving tets or
/// existing triangles already have. Returns the triangles added.
pub fn flatten_tet(ed: &mut MeshEditor, t: u32) -> usize {
    let tt = ed.complex.tets[t as usize];
    let x0 = ed.x(tt[0]);
    let p: [DVec3; 4] = tt.map(|v| x0 + ed.edge(tt[0], v));
    let [pos, neg] = cover_sides(p);
    // Either side covers the flat tet. Take the one with more faces free to become
    // triangles (faces of no other tet): a boundary wedge whose other side lies on the
    // neighbouring tets would otherwise leave no sheet, and its volume would be lost.
    let free = |side: &[usize]| {
        side.iter()
            .filter(|&&k| {
                let f = FACES[k].map(|i| tt[i]);
                ed.face_tet_count(f[0], f[1], f[2]) == 1 && !ed.has_tri(f)
            })
            .count()
    };
    let (fp, fn_) = (free(&pos), free(&neg));
    let cover = if fn_ > fp || (fn_ == fp && neg.len() > pos.len()) {
        neg
    } else {
        pos
    };
    ed.remove_tet(t);
    let mut added = 0;
    for k in cover {
        let f = FACES[k].map(|i| tt[i]);
        if !ed.face_in_tet(f[0], f[1], f[2]) && !ed.has_tri(f) {
            ed.add_tri(f);
            added += 1;
        }
    }
    ed.settle_thickness(&tt);
    added
}

/// Replaces free triangle `f` by its two shorter edges as free segments (unless other
/// elements already have them). Returns the segments added.
pub fn thin_triangle(ed: &mut MeshEditor, f: u32) -> usize {
    let ff = ed.complex.tris[f as usize];
    let len = |k: usize| ed.edge(ff[k], ff[(k + 1) % 3]).length();
    let longest = (0..3)
        .max_by(|&i, &j| len(i).total_cmp(&len(j)))
        .expect("three edges");
    ed.remove_tri(f);
    let mut added = 0;
    for k in 0..3 {
        if k == longest {
            continue;
        }
        let (a, b) = (ff[k], ff[(k + 1) % 3]);
        if !ed.edge_in_higher(a, b) && ed.edge_segs(a, b).is_empty() {
            ed.add_seg([a, b]);
            added += 1;
        }
    }
    ed.settle_thickness(&ff);
    added
}

/// Sheet rupture: removes free triangle `f`; its edges that no longer belong to any tet or
/// triangle become free segments (rims and filaments). Returns the segments added.
pub fn rupture_triangle(ed: &mut MeshEditor, f: u32) -> usize {
    let ff = ed.complex.tris[f as usize];
    ed.remove_tri(f);
    let mut added = 0;
    for k in 0..3 {
        let (a, b) = (ff[k], ff[(k + 1) % 3]);
        if !ed.edge_in_higher(a, b) && ed.edge_segs(a, b).is_empty() {
            ed.add_seg([a, b]);
            added += 1;
        }
    }
    ed.settle_thickness(&ff);
    added
}
