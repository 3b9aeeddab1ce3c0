//! The measured volume Σ W_n (after the thickness update) through single operations on a
//! consistent state (m = ρ W_n everywhere). Each test is a leak the 10,000-step soak
//! (`remesh-soak`) found by booking its volume change per operation kind
//! (`core/examples/soak_volume_probe.rs`).

use glam::DVec3;

use crate::complex::Complex;
use crate::complex::volumes::ElementGeometry;
use crate::complex::{ControlVolumes, DofMap, Incidence};
use crate::mesh::editor::MeshEditor;
use crate::mesh::quality::tet_volume;
use crate::mesh::split_edge::split_edge;
use crate::mesh::transitions::{FACES, cover_sides, flatten_tet};

const RHO: f64 = 1000.0;

/// Σ W_n after the thickness update (λ ≥ 0), on a copy.
fn measured(c: &Complex) -> f64 {
    let mut c = c.clone();
    let inc = Incidence::new(&c);
    let geo = ElementGeometry::new(&c).expect("geometry");
    let dofs = DofMap::new(&c, &inc);
    let mut cv = ControlVolumes::new(&c, &inc, &geo, &dofs);
    cv.update_thickness(&mut c, &inc, &geo, &dofs, 0.0);
    cv.total_volume()
}

/// The measured volume before and after `op` edits `c`.
fn volume_through(c: Complex, op: impl FnOnce(&mut MeshEditor)) -> (f64, f64) {
    let before = measured(&c);
    let mut ed = MeshEditor::new(c);
    op(&mut ed);
    let (c, _) = ed.finish();
    (before, measured(&c))
}

fn add(c: &mut Complex, x: [f64; 3]) -> u32 {
    c.particles.push(
        DVec3::from_array(x) * 0.01,
        DVec3::ZERO,
        1.0,
        RHO,
        0.0,
        0.0,
        0.01,
        0,
    )
}

/// Per particle: (tet share, triangle area share) of Eq. 4.
fn shares(c: &Complex) -> Vec<(f64, f64)> {
    let p = &c.particles.x;
    let mut s = vec![(0.0, 0.0); c.particles.len()];
    for t in &c.tets {
        let v = tet_volume(t.map(|i| p[i as usize])).abs();
        for &i in t {
            s[i as usize].0 += v / 4.0;
        }
    }
    for f in &c.tris {
        let a = 0.5
            * (p[f[1] as usize] - p[f[0] as usize])
                .cross(p[f[2] as usize] - p[f[0] as usize])
                .length();
        for &i in f {
            s[i as usize].1 += a / 3.0;
        }
    }
    s
}

/// Gives every particle the mass of its volume with sheet thickness `lam(i)`, and sets
/// the thickness attribute to `stale` (as an advection or a flattening leaves it).
fn make_consistent(c: &mut Complex, lam: &dyn Fn(u32) -> f64, stale: f64) {
    for (i, (v, a)) in shares(c).into_iter().enumerate() {
        c.particles.mass[i] = RHO * (v + lam(i as u32) * a);
        c.particles.thickness[i] = stale;
    }
}

/// Two tets (0, 1, 2, 3) and (0, 3, 2, 5) sharing a face, with a free triangle (0, 1, 4)
/// on the edge to split: particle 0 has much of its tet volume away from edge (0, 1).
fn tets_with_fin() -> Complex {
    let mut c = Complex::default();
    for x in [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.5, -1.0, -0.3],
        [-1.0, 0.4, 0.4],
    ] {
        add(&mut c, x);
    }
    for mut t in [[0u32, 1, 2, 3], [0, 3, 2, 5]] {
        if tet_volume(t.map(|i| c.particles.x[i as usize])) < 0.0 {
            t.swap(2, 3);
        }
        c.tets.push(t);
    }
    c.tris.push([0, 1, 4]);
    c
}

/// Regression: a split read the thickness attribute as it stood, which after an advection
/// (or a flattening) is not the one the particle's mass implies. With a stale λ far above
/// the true one, endpoint 0 gave the midpoint half its mass, as if its sheet held most of
/// its volume; what it kept was less than ρ × its tet share, the thickness update could not
/// take volume back from the tets (λ ≥ 0), and volume was made. The thickness is now
/// settled first.
#[test]
fn split_with_a_stale_thickness_keeps_the_volume() {
    let mut c = tets_with_fin();
    make_consistent(&mut c, &|_| 1e-5, 5e-2);
    let (before, after) = volume_through(c, |ed| {
        split_edge(ed, 0, 1);
    });
    assert!(
        ((after - before) / before).abs() <= 1e-12,
        "volume {before:e} -> {after:e} m³"
    );
}

/// Two separate tets whose vertices 0 and 1 also hold a free triangle (0, 1, 2) that
/// carries no volume at 1 (its tet alone holds its mass); the sheet is `lam_at_0` thick at
/// 0 and 0.3 mm at 2.
fn zero_thickness_sheet(lam_at_0: f64) -> Complex {
    let mut c = Complex::default();
    for x in [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.5, 1.0, 0.0],
        [-0.5, -0.5, -0.5],
        [0.0, -1.0, -0.3],
        [-1.0, 0.0, -0.3],
        [1.5, -0.5, -0.5],
        [1.0, -1.0, -0.3],
        [2.0, 0.0, -0.3],
    ] {
        add(&mut c, x);
    }
    c.tets.push([0, 3, 4, 5]);
    c.tets.push([1, 6, 7, 8]);
    for t in &mut c.tets {
        let p = t.map(|i| c.particles.x[i as usize]);
        if tet_volume(p) < 0.0 {
            t.swap(2, 3);
        }
    }
    c.tris.push([0, 1, 2]);
    make_consistent(
        &mut c,
        &|i| match i {
            0 => lam_at_0,
            2 => 3e-4,
            _ => 0.0,
        },
        0.0,
    );
    c
}

/// Regression: splitting a sheet edge whose endpoints carry no sheet volume (λ = 0: their
/// tets hold all their mass) took half of each endpoint's mass into the midpoint by the
/// area measure; that mass left the tets, where it held no volume, and became sheet volume.
/// One such split made 1.2e-4 of the soak ball's volume. The midpoint now takes
/// [`super::super::split_edge::ZERO_THICKNESS_MASS_FRACTION`] of that: at most 0.1 % of the
/// endpoints' volume is made.
#[test]
fn split_of_a_zero_thickness_sheet_edge_makes_almost_no_volume() {
    let c = zero_thickness_sheet(0.0);
    let w01 = shares(&c)[0].0 + shares(&c)[1].0;
    let (before, after) = volume_through(c, |ed| {
        split_edge(ed, 0, 1);
    });
    let made = after - before;
    assert!(
        made.abs() <= 1e-3 * w01,
        "the split made {made:e} m³ against the endpoints' {w01:e} m³"
    );
}

/// Regression: with sheet volume at one endpoint only, the other (λ = 0) gave the
/// midpoint mass by the area measure too, making volume. It now gives nothing, and the
/// volume is exact.
#[test]
fn split_takes_nothing_from_an_endpoint_without_sheet_volume() {
    let (before, after) = volume_through(zero_thickness_sheet(2e-4), |ed| {
        split_edge(ed, 0, 1);
    });
    assert!(
        ((after - before) / before).abs() <= 1e-12,
        "volume {before:e} -> {after:e} m³"
    );
}

/// A quad-like sliver (0, 1, 2, 3) with a neighbour tet on each face of one of its two
/// sides (`side` 0 or 1, split by the normal of its largest face), the other side free.
fn sliver_with_neighbours_on(side: usize) -> Complex {
    let mut c = Complex::default();
    for x in [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.02],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.05],
    ] {
        add(&mut c, x);
    }
    let mut t = [0u32, 1, 2, 3];
    let pos = |t: &[u32; 4], c: &Complex| t.map(|i| c.particles.x[i as usize]);
    if tet_volume(pos(&t, &c)) < 0.0 {
        t.swap(2, 3);
    }
    let sides = cover_sides(pos(&t, &c));
    c.tets.push(t);
    for &k in &sides[side] {
        let f = FACES[k].map(|i| t[i]);
        let centre = f.iter().map(|&i| c.particles.x[i as usize]).sum::<DVec3>() / 3.0;
        let [p0, p1, p2] = f.map(|i| c.particles.x[i as usize]);
        let apex = centre + (p1 - p0).cross(p2 - p0).normalize() * 0.006;
        let a = add(&mut c, (apex / 0.01).to_array());
        // The outward normal of face k points at the apex: (f0, f1, f2, apex) is positive.
        c.tets.push([f[0], f[1], f[2], a]);
    }
    for tt in &c.tets {
        assert!(tet_volume(pos(tt, &c)) > 0.0, "test tet {tt:?} inverted");
    }
    make_consistent(&mut c, &|_| 0.0, 0.0);
    c
}

/// Regression: a flat boundary wedge took the larger side of its faces as the sheet it
/// becomes, even where those faces lie on the neighbouring tets (and so cannot be free
/// triangles): no triangle was made, its vertices stayed tet-only and its volume was lost
/// (−3.7e-4 of the soak ball over 1,000 steps at 16 cells). It now takes the side whose
/// faces are free; the volume moves into the sheet exactly, whichever side the neighbours
/// are on.
#[test]
fn flattening_a_wedge_keeps_its_volume_whichever_side_is_free() {
    for side in 0..2 {
        let mut added = 0;
        let (before, after) = volume_through(sliver_with_neighbours_on(side), |ed| {
            added = flatten_tet(ed, 0);
        });
        assert_eq!(added, 2, "neighbours on side {side}: triangles made");
        assert!(
            ((after - before) / before).abs() <= 1e-12,
            "neighbours on side {side}: volume {before:e} -> {after:e} m³"
        );
    }
}

/// Regression (the remeshed Huppert puddle): a flat tet lying on the volume's surface —
/// one side's faces all on neighbouring tets — became a flap of sheet on that surface with
/// almost no thickness, whose particles the projection kicked to mm/s. It is now removed
/// and its volume given back by moving its vertices: no triangle, the measured volume
/// exact, and every vertex moved by less than the sliver's own thickness.
#[test]
fn a_surface_sliver_is_removed_with_its_volume_given_back() {
    use crate::mesh::quality::tet_min_altitude;
    use crate::mesh::remove_sliver::try_remove_surface_sliver;
    for side in 0..2 {
        let c = sliver_with_neighbours_on(side);
        let x_before = c.particles.x.clone();
        let t0 = c.tets[0];
        let thickness = tet_min_altitude(t0.map(|i| c.particles.x[i as usize]));
        let mass = c.particles.total_mass();
        let mut removed = false;
        let mut after_c = None;
        let (before, after) = volume_through(c, |ed| {
            removed = try_remove_surface_sliver(ed, 0);
            after_c = Some(ed.snapshot());
        });
        assert!(removed, "neighbours on side {side}: not removed");
        let c = after_c.expect("snapshot");
        assert!(
            c.tris.is_empty(),
            "neighbours on side {side}: a flap was made"
        );
        assert!(
            ((after - before) / before).abs() <= 1e-12,
            "neighbours on side {side}: volume {before:e} -> {after:e} m³"
        );
        assert!((c.particles.total_mass() - mass).abs() <= 1e-15 * mass);
        for &i in &t0 {
            let moved = (c.particles.x[i as usize] - x_before[i as usize]).length();
            assert!(
                moved < thickness,
                "neighbours on side {side}: vertex {i} moved {moved:e} m, sliver {thickness:e} m thick"
            );
        }
    }
}

/// A flat tet with no neighbours is a sheet-to-be, not a surface sliver: it is left to the
/// flattening.
#[test]
fn a_lone_flat_tet_is_not_a_surface_sliver() {
    use crate::mesh::remove_sliver::try_remove_surface_sliver;
    let mut c = sliver_with_neighbours_on(0);
    c.tets.truncate(1);
    let mut ed = MeshEditor::new(c);
    assert!(!try_remove_surface_sliver(&mut ed, 0));
}

/// Regression (the quick soak): a cap over a vertex whose only tet it is — its three small
/// faces free, its big face on a neighbour — was removed as a surface sliver; the apex
/// became a droplet carrying m/ρ while its tet share was also given back (+2.3e-5 of the
/// ball's volume in one operation). Such a cap is left to the flattening.
#[test]
fn a_cap_over_a_lone_vertex_is_not_a_surface_sliver() {
    use crate::mesh::remove_sliver::try_remove_surface_sliver;
    let mut c = Complex::default();
    for x in [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.3, 0.3, 0.02],
        [0.3, 0.3, -0.6],
    ] {
        add(&mut c, x);
    }
    let pos = |t: &[u32; 4], c: &Complex| t.map(|i| c.particles.x[i as usize]);
    let mut cap = [0u32, 1, 2, 3];
    if tet_volume(pos(&cap, &c)) < 0.0 {
        cap.swap(1, 2);
    }
    let mut below = [0u32, 1, 2, 4];
    if tet_volume(pos(&below, &c)) < 0.0 {
        below.swap(1, 2);
    }
    c.tets.push(cap);
    c.tets.push(below);
    make_consistent(&mut c, &|_| 0.0, 0.0);
    let mut ed = MeshEditor::new(c);
    assert!(!try_remove_surface_sliver(&mut ed, 0));
    assert_eq!(ed.tets_of(3).len(), 1, "the apex keeps its tet");
}

/// Two tets whose apexes (3 and 4) face each other across a gap of a tenth of their
/// height, each with its base free; `droplet` replaces the upper tet by a point of that
/// mass fraction of the lower tet at the upper apex's place.
fn apexes_across_a_gap(droplet: Option<f64>) -> Complex {
    let mut c = Complex::default();
    let points = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.25, 0.25, 1.0],
        [0.25, 0.25, 1.1],
        [0.0, 0.0, 2.1],
        [1.0, 0.0, 2.1],
        [0.0, 1.0, 2.1],
    ];
    let n = if droplet.is_some() { 5 } else { 8 };
    for &x in &points[..n] {
        add(&mut c, x);
    }
    let tets: &[[u32; 4]] = if droplet.is_some() {
        &[[0, 1, 2, 3]]
    } else {
        &[[0, 1, 2, 3], [4, 5, 6, 7]]
    };
    for &t in tets {
        let mut t = t;
        if tet_volume(t.map(|i| c.particles.x[i as usize])) < 0.0 {
            t.swap(2, 3);
        }
        c.tets.push(t);
    }
    make_consistent(&mut c, &|_| 0.0, 0.0);
    if let Some(f) = droplet {
        let lower: f64 = (0..4).map(|i| c.particles.mass[i]).sum();
        c.particles.mass[4] = f * lower;
    }
    c
}

/// Snaps particle 4 into 3 and checks the measured volume is what it was, to 1e-12.
fn assert_snap_keeps_the_volume(c: Complex) {
    use crate::mesh::snap_vertices::try_snap;
    let mut snapped = false;
    let (before, after) = volume_through(c, |ed| {
        snapped = try_snap(ed, 3, 4, crate::mesh::RemeshSettings::default().min_quality);
    });
    assert!(snapped, "not snapped");
    assert!(
        ((after - before) / before).abs() <= 1e-12,
        "volume {before:e} -> {after:e} m³"
    );
}

/// Regression: a snap that closed a gap between two surfaces moved each vertex out of its
/// own volume, and the pour's landing stream gained about one particle's volume per snap
/// (1.1 % of the whole in a step of 20 snaps, still 6.7e-3 at a frame). The surface
/// around the merge now moves in to give the volume back.
#[test]
fn a_gap_closing_snap_keeps_the_volume() {
    use crate::mesh::snap_vertices::try_snap;
    let c = apexes_across_a_gap(None);
    let mass = c.particles.total_mass();
    let mut snapped = false;
    let mut after_c = None;
    let (before, after) = volume_through(c, |ed| {
        snapped = try_snap(ed, 3, 4, crate::mesh::RemeshSettings::default().min_quality);
        after_c = Some(ed.snapshot());
    });
    assert!(snapped, "not snapped");
    let c = after_c.expect("snapshot");
    assert_eq!(c.tets.len(), 2);
    assert!(
        ((after - before) / before).abs() <= 1e-12,
        "volume {before:e} -> {after:e} m³"
    );
    assert!((c.particles.total_mass() - mass).abs() <= 1e-15 * mass);
}

/// Regression: a droplet absorbed into a surface vertex stopped counting its m/ρ (its mass
/// went to a vertex whose W_n is its tets), so every droplet rejoin lost its volume. The
/// surface now moves out by it.
#[test]
fn an_absorbed_droplet_keeps_its_volume() {
    let c = apexes_across_a_gap(Some(0.05));
    assert_snap_keeps_the_volume(c);
}

/// Regression: the volume-restoring move shifts the vertex a sheet hangs from, which
/// changes the sheet's area; the rebalance then read the sheet particles' W_n at their
/// thickness from before the move, found them short of their density and moved tet mass
/// into them (1.7e-8 of the volume made here). The snap now settles the thickness of the
/// whole group after the merge and again after the move. The gap of
/// [`a_gap_closing_snap_keeps_the_volume`] with a sheet hanging from the upper apex.
#[test]
fn a_snap_beside_a_sheet_keeps_the_volume() {
    let mut c = apexes_across_a_gap(None);
    let a = add(&mut c, [1.5, 0.25, 1.1]);
    let b = add(&mut c, [1.5, 1.25, 1.1]);
    c.tris.push([4, a, b]);
    make_consistent(&mut c, &|i| if i == a || i == b { 3e-4 } else { 0.0 }, 0.0);
    assert_snap_keeps_the_volume(c);
}

/// Σ signed tet volume (m³).
fn tet_volume_sum(c: &Complex) -> f64 {
    c.tets
        .iter()
        .map(|t| tet_volume(t.map(|i| c.particles.x[i as usize])))
        .sum()
}

/// Regression: a collapse of two boundary vertices put the survivor at the point of the
/// edge that keeps the tet volume, clamped to the edge; where that point lay beyond an end
/// (the surface bent across the edge) the clamp made or lost up to 2 % of the two stars'
/// volume, and the 10,000-step soak drifted by 2.6e-3. The survivor now steps off
/// the clamped end along the volume gradient onto the volume-keeping plane. Every
/// boundary-edge collapse of a soak ball advected 20 steps (its surface bent by the flow)
/// keeps the tet volume to 1e-12, and the measured volume too where it leaves no free
/// triangle (a kept flap is a sheet with a volume of its own).
#[test]
fn boundary_collapses_keep_the_volume() {
    use crate::mesh::collapse_edge::{CollapseLimits, try_collapse_edge};
    use crate::verify::remesh_soak::soak_start;
    let (mut c, field, dt) = soak_start(8, 2015);
    let mut t = 0.0;
    for _ in 0..20 {
        for x in c.particles.x.iter_mut() {
            *x = field.advect(*x, t, dt);
        }
        t += dt;
    }
    let ed = MeshEditor::new(c.clone());
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for tt in &c.tets {
        for &a in tt {
            for &b in tt {
                if a != b && ed.is_boundary_vertex(a) && ed.is_boundary_vertex(b) {
                    edges.push((a, b));
                }
            }
        }
    }
    drop(ed);
    edges.sort_unstable();
    edges.dedup();
    // Any length, any quality: only the volume is under test.
    let lim = CollapseLimits {
        c_split: f64::INFINITY,
        min_quality: 0.0,
        drop_flaps: false,
        off_edge: true,
    };
    let v0 = tet_volume_sum(&c);
    let (mut done, mut without_flaps) = (0, 0);
    let (mut worst_tet, mut worst_measured) = (0.0f64, 0.0f64);
    for &(a, b) in &edges {
        let mut after_c = None;
        let (before, after) = volume_through(c.clone(), |ed| {
            if try_collapse_edge(ed, a, b, &lim) {
                after_c = Some(ed.snapshot());
            }
        });
        let Some(s) = after_c else { continue };
        done += 1;
        worst_tet = worst_tet.max(((tet_volume_sum(&s) - v0) / v0).abs());
        if s.tris.is_empty() {
            without_flaps += 1;
            worst_measured = worst_measured.max(((after - before) / before).abs());
        }
    }
    assert!(
        done >= 1000 && without_flaps >= 1000,
        "only {done} of {} collapses happened, {without_flaps} without a flap",
        edges.len()
    );
    assert!(
        worst_tet <= 1e-12,
        "worst relative tet volume change {worst_tet:e} over {done} collapses"
    );
    assert!(
        worst_measured <= 1e-12,
        "worst relative measured volume change {worst_measured:e} over {without_flaps} collapses"
    );
}
