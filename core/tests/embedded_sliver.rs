//! `[remesh] collapse_embedded_slivers`: the scene key reaches the remesher, and the flat
//! tets inside a volume are then collapsed, so the volume stays a volume; without it one is
//! flattened into triangles inside the volume. Mass is exact either way.

use furrow_core::complex::Complex;
use furrow_core::mesh::{RemeshReport, RemeshSettings, Surroundings, remesh};
use furrow_core::scene::Scene;
use glam::DVec3;

fn scene(key: &str) -> String {
    format!(
        r#"
[simulation]
duration = 0.01

[remesh]
{key}

[[materials]]
name = "paint"
preset = "honey"

[[shapes]]
kind = "block"
material = "paint"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.1]
cells = 2
"#
    )
}

/// The tet P Q R A split into four around S, which lies 1e-3 above the face P Q R: the tet
/// P Q R S is a sliver (dihedral angles well under 1°) with one free face, P Q R, and a tet
/// on each of its other three.
fn embedded_sliver() -> Complex {
    let mut c = Complex::default();
    let h = 0.5;
    for x in [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(1.0 / 3.0, 1.0 / 3.0, 1.0),
        DVec3::new(1.0 / 3.0, 1.0 / 3.0, 1e-3),
    ] {
        // Masses that stand for the volume: ρ Σ V / 5 each.
        c.particles
            .push(x, DVec3::ZERO, 1000.0 / 30.0, 1000.0, 0.0, 0.0, h, 0);
    }
    let (p, q, r, a, s) = (0, 1, 2, 3, 4);
    for t in [[p, q, r, s], [p, q, s, a], [q, r, s, a], [r, p, s, a]] {
        c.tets.push(t);
    }
    // Orient every tet positively.
    for t in 0..c.tets.len() {
        if c.tet_signed_volume(t) < 0.0 {
            c.tets[t].swap(0, 1);
        }
    }
    c
}

fn tet_volume(c: &Complex) -> f64 {
    (0..c.tets.len()).map(|t| c.tet_signed_volume(t)).sum()
}

fn run(settings: &RemeshSettings) -> (Complex, RemeshReport) {
    let (c, _, report) = remesh(embedded_sliver(), settings, Surroundings::Free);
    (c, report)
}

#[test]
fn the_scene_key_collapses_embedded_slivers_instead_of_flattening_them() {
    let on = Scene::parse(&scene("collapse_embedded_slivers = true"), "on.toml")
        .expect("parses")
        .build()
        .expect("builds")
        .settings
        .remesh
        .expect("remeshing on");
    let off = Scene::parse(&scene(""), "off.toml")
        .expect("parses")
        .build()
        .expect("builds")
        .settings
        .remesh
        .expect("remeshing on");
    assert!(on.collapse_embedded_slivers && !off.collapse_embedded_slivers);

    let c0 = embedded_sliver();
    let (m0, v0) = (c0.particles.total_mass(), tet_volume(&c0));
    let (c_on, r_on) = run(&on);
    let (c_off, r_off) = run(&off);
    println!("on: {r_on:?}\noff: {r_off:?}");
    for (c, what) in [(&c_on, "on"), (&c_off, "off")] {
        c.validate().unwrap_or_else(|e| panic!("{what}: {e}"));
        let m = c.particles.total_mass();
        assert!(
            (m - m0).abs() <= 1e-12 * m0,
            "{what}: mass {m} against {m0}"
        );
    }
    // With the key the slivers inside the volume are collapsed: it stays a volume, of the
    // same tet volume.
    assert!(
        c_on.tris.is_empty() && c_on.segs.is_empty(),
        "on: the volume became a sheet: {r_on:?}"
    );
    assert!(
        r_on.tets_flattened == 0 && r_on.collapses > r_off.collapses,
        "on: {r_on:?}"
    );
    let v = tet_volume(&c_on);
    assert!(
        (v - v0).abs() < 1e-3 * v0,
        "on: tet volume {v} against {v0}"
    );
    // Without it one is flattened into triangles inside the volume.
    assert!(
        r_off.tets_flattened >= 1 && !c_off.tris.is_empty(),
        "off: {r_off:?}"
    );
}
