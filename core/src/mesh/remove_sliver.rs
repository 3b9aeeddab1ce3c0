//! Removal of a surface sliver: a flat tet whose faces on one side all lie on other tets.
//!
//! Flattening ([`super::transitions::flatten_tet`]) turns a flat tet into the triangles of
//! its free side, which keeps its volume in a sheet. Where the other side lies wholly on
//! neighbouring tets, that sheet would lie on the volume's own surface with (nearly) no
//! thickness: a flap whose vertices are all tet vertices. Flaps over-constrain the
//! projection (the sheet's membrane law asks an area-preserving surface of the volume) and,
//! having almost no mass of their own, were kicked to mm/s on the remeshed Huppert puddle's
//! top surface, which held its Δt at a few percent of the physical step.
//!
//! Such a tet is instead removed, and its volume V_s given back to the complex by moving its
//! four vertices along the gradient of the measured volume of the surviving tets
//! ([`super::restore_volume`]): each
//! tet's volume is linear in any one vertex, so Newton's iteration on the common step s
//! (x_v ← x_v + s ∂M/∂x_v) restores it to rounding in a few iterations. The measured volume
//! M counts a tet's quarter at each vertex whose W_n is its geometry (tet-only particles,
//! and sheet or filament particles at λ = 0); a sheet particle with λ > 0 keeps W_n = m/ρ
//! through the thickness update whatever its tets do, so its quarter of the sliver needs no
//! giving back, and moving it gives nothing. The moves are of
//! the order of the sliver's thickness. Masses, momenta and every other attribute stay on
//! the particles (the volume moves, as in every down-transition, through the thickness
//! update). A move that would invert a surviving tet or halve its quality is refused, and
//! the tet is flattened as before.

use glam::DVec3;

use super::editor::MeshEditor;
use super::restore_volume::{is_geometric, restore_measured_volume};
use super::transitions::{FACES, cover_sides};

/// Smallest fraction of its quality a surviving tet may keep after the move.
const QUALITY_KEPT: f64 = 0.5;

/// Removes tet `t` if it is a surface sliver (one side's faces all shared with other tets,
/// the other side with at least one face no other tet has, every vertex in another tet)
/// and the volume-restoring move is valid; returns whether it did.
pub fn try_remove_surface_sliver(ed: &mut MeshEditor, t: u32) -> bool {
    let tt = ed.complex.tets[t as usize];
    let x0 = ed.x(tt[0]);
    let p: [DVec3; 4] = tt.map(|v| x0 + ed.edge(tt[0], v));
    let shared = |k: usize| {
        let f = FACES[k].map(|i| tt[i]);
        ed.face_tet_count(f[0], f[1], f[2]) == 2
    };
    let sides = cover_sides(p);
    let backed = |side: &[usize]| side.iter().all(|&k| shared(k));
    let open = |side: &[usize]| side.iter().any(|&k| !shared(k));
    let surface = (backed(&sides[0]) && open(&sides[1])) || (backed(&sides[1]) && open(&sides[0]));
    // Every vertex must keep a tet: a cap over a vertex whose only tet this is (its small
    // faces free, its big face on the volume) is a bump of the surface, and flattening
    // keeps that vertex's volume in a sheet.
    if !surface || tt.iter().any(|&v| ed.tets_of(v).len() < 2) {
        return false;
    }
    let v_s = ed.tet_volume(tt);
    if !(v_s > 0.0) {
        return false;
    }
    // The particles whose elements the move changes: the sliver's vertices and their
    // neighbours (every vertex of the star among them).
    let group = ed.ring(&tt);
    ed.settle_thickness(&group);
    // What the measured volume loses with the sliver: the quarters of its vertices whose
    // W_n is its geometry; a sheet particle with λ > 0 keeps W_n = m/ρ whatever its tets
    // do, so its quarter needs no giving back.
    let geometric = tt.iter().filter(|&&v| is_geometric(ed, v)).count() as f64;
    let lost = geometric / 4.0 * v_s;
    if !restore_measured_volume(ed, &tt, lost, Some(t), QUALITY_KEPT) {
        return false;
    }
    ed.remove_tet(t);
    // The codimensional particles whose elements moved re-solve their thickness.
    ed.settle_thickness(&group);
    true
}
