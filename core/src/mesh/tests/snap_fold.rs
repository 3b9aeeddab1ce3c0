//! Regression: the snap zipped two overlapping sheets into a fold. Its validity check
//! covered tets only, so a free triangle merged onto a neighbour lying in its own plane, on
//! the same side of their new shared edge, passed.

use glam::DVec3;

use crate::complex::Complex;
use crate::mesh::editor::MeshEditor;
use crate::mesh::snap_vertices::try_snap;

/// Sheet A is the triangle (i, v, a); sheet B the triangle (j, v, b), j 2 cm from i. Merging
/// j into i makes (i, v) an edge of both.
fn two_sheets(b: DVec3) -> MeshEditor {
    let mut c = Complex::default();
    let p = &mut c.particles;
    let mut add = |x: DVec3| p.push(x, DVec3::ZERO, 1e-3, 1000.0, 1e-3, 0.0, 1.0, 0);
    let i = add(DVec3::ZERO);
    let v = add(DVec3::X);
    let a = add(DVec3::new(0.5, 0.8, 0.0));
    let j = add(DVec3::new(0.02, 0.0, 0.0));
    let bb = add(b);
    c.tris = vec![[i, v, a], [j, v, bb]];
    MeshEditor::new(c)
}

#[test]
fn a_snap_that_would_fold_two_sheets_onto_each_other_is_refused() {
    // b on a's side of the edge: after the merge the two triangles overlap in their plane.
    let mut ed = two_sheets(DVec3::new(0.5, 0.6, 0.0));
    assert!(!try_snap(&mut ed, 0, 3, 0.1), "the fold was made");
    assert_eq!(
        ed.complex.particles.mass[3], 1e-3,
        "a refused snap moved mass"
    );
    // b across the edge: the merge makes one flat sheet of two triangles, and goes ahead.
    let mut ed = two_sheets(DVec3::new(0.5, -0.6, 0.0));
    assert!(try_snap(&mut ed, 0, 3, 0.1), "a sound merge was refused");
    assert!(ed.is_dead(3));
}
