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
//! four vertices along the gradient of the measured volume of the surviving tets: each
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
use super::quality::{tet_quality, tet_volume};
use super::transitions::{FACES, cover_sides};

/// Newton iterations on the volume (each gains about the move's relative size squared).
const NEWTON_ITERATIONS: usize = 4;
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
    // The surviving tets around the sliver's vertices, positions about x0.
    let mut star: Vec<u32> = tt
        .iter()
        .flat_map(|&v| ed.tets_of(v).iter().copied())
        .filter(|&s| s != t)
        .collect();
    star.sort_unstable();
    star.dedup();
    // What the measured volume (Σ W_n after the thickness update) sees of a tet: the
    // quarters of its vertices whose W_n is its geometry — tet-only particles, and sheet or
    // filament particles whose tet share already exceeds m/ρ (λ = 0). A sheet particle with
    // λ > 0 keeps W_n = m/ρ whatever its tets do, so its share needs no giving back.
    // The particles whose elements the move changes: the sliver's vertices and their
    // neighbours (every vertex of the star among them).
    let mut group: Vec<u32> = tt
        .iter()
        .flat_map(|&v| ed.neighbours(v).into_iter().chain([v]))
        .collect();
    group.sort_unstable();
    group.dedup();
    ed.settle_thickness(&group);
    let geometric = |ed: &MeshEditor, v: u32| {
        (ed.tris_of(v).is_empty() && ed.segs_of(v).is_empty())
            || ed.complex.particles.thickness[v as usize] <= 0.0
    };
    let weight =
        |ed: &MeshEditor, s: [u32; 4]| s.iter().filter(|&&v| geometric(ed, v)).count() as f64 / 4.0;
    let weights: Vec<f64> = star
        .iter()
        .map(|&s| weight(ed, ed.complex.tets[s as usize]))
        .collect();
    let shape = |moved: &[DVec3; 4], s: u32| -> [DVec3; 4] {
        ed.complex.tets[s as usize].map(|v| match tt.iter().position(|&w| w == v) {
            Some(k) => moved[k],
            None => x0 + ed.edge(tt[0], v),
        })
    };
    let measured = |moved: &[DVec3; 4]| {
        star.iter()
            .zip(&weights)
            .map(|(&s, &w)| w * tet_volume(shape(moved, s)))
            .sum::<f64>()
    };
    let lost = weight(ed, tt) * v_s;
    let target = measured(&p) + lost;
    let mut moved = p;
    if lost > 0.0 {
        for _ in 0..NEWTON_ITERATIONS {
            let mut g = [DVec3::ZERO; 4];
            for (&s, &w) in star.iter().zip(&weights) {
                let q = shape(&moved, s);
                let ids = ed.complex.tets[s as usize];
                for (k, gk) in g.iter_mut().enumerate() {
                    if let Some(j) = ids.iter().position(|&v| v == tt[k]) {
                        *gk += w * volume_gradient(q, j);
                    }
                }
            }
            let g2: f64 = g.iter().map(|v| v.length_squared()).sum();
            if !(g2 > 0.0) {
                return false;
            }
            let step = (target - measured(&moved)) / g2;
            for (m, gk) in moved.iter_mut().zip(g) {
                *m += step * gk;
            }
        }
        if !((measured(&moved) - target).abs() <= 1e-9 * lost + 1e-13 * target.abs()) {
            return false;
        }
    }
    let m = ed.metric;
    let valid = star.iter().all(|&s| {
        let before = tet_quality(shape(&p, s).map(|x| m * x));
        let after = tet_quality(shape(&moved, s).map(|x| m * x));
        after > 0.0 && after >= QUALITY_KEPT * before
    });
    if !valid {
        return false;
    }
    ed.remove_tet(t);
    for (k, &v) in tt.iter().enumerate() {
        let x = ed.complex.domain.wrap(moved[k]);
        ed.complex.particles.x[v as usize] = x;
    }
    // The codimensional particles whose elements moved re-solve their thickness.
    ed.settle_thickness(&group);
    true
}

/// ∂V/∂x_j of the signed volume of tet `q` (positions): (1/6) (x_c − x_a) × (x_b − x_a)
/// for the even permutation (j, a, b, c) of (0, 1, 2, 3).
fn volume_gradient(q: [DVec3; 4], j: usize) -> DVec3 {
    const EVEN: [[usize; 4]; 4] = [[0, 1, 2, 3], [1, 0, 3, 2], [2, 3, 0, 1], [3, 2, 1, 0]];
    let [_, a, b, c] = EVEN[j];
    (q[c] - q[a]).cross(q[b] - q[a]) / 6.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gradient against central differences of the volume, for every vertex.
    #[test]
    fn the_volume_gradient_matches_finite_differences() {
        let q = [
            DVec3::new(0.1, -0.2, 0.05),
            DVec3::new(1.0, 0.1, 0.0),
            DVec3::new(0.2, 0.9, 0.1),
            DVec3::new(0.3, 0.2, 1.1),
        ];
        for j in 0..4 {
            let g = volume_gradient(q, j);
            for axis in 0..3 {
                let mut e = DVec3::ZERO;
                e[axis] = 1e-6;
                let (mut a, mut b) = (q, q);
                a[j] += e;
                b[j] -= e;
                let fd = (tet_volume(a) - tet_volume(b)) / 2e-6;
                assert!(
                    (fd - g[axis]).abs() < 1e-9,
                    "vertex {j} axis {axis}: {fd} vs {}",
                    g[axis]
                );
            }
        }
    }
}
