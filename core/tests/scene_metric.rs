//! `[remesh] metric`: a block of flat cells meshed in its own metric gets the length scale
//! of its cells there and starts within every remeshing threshold.

use furrow_core::mesh::{RemeshReport, Surroundings, remesh};
use furrow_core::scene::Scene;

fn scene(metric: &str) -> String {
    format!(
        r#"
[simulation]
duration = 0.01

[remesh]
{metric}

[[materials]]
name = "paint"
preset = "honey"

[[shapes]]
kind = "block"
material = "paint"
min = [0.0, 0.0, 0.0]
max = [0.8, 0.8, 0.1]
cells = [8, 8, 4]
"#
    )
}

#[test]
fn a_flat_block_takes_its_length_scale_from_the_metric() {
    // Cells 0.1 × 0.1 × 0.025 m: in the space (1, 1, 4) they are 0.1 m cubes.
    let mut s = Scene::parse(&scene("metric = [1.0, 1.0, 4.0]"), "flat").expect("parses");
    let sim = s.build().expect("builds");
    for &h in &sim.complex.particles.length_scale {
        assert!((h - 1.3 * 0.1).abs() < 1e-12, "length scale {h}");
    }
    let settings = sim.settings.remesh.expect("remeshing on");
    let (_, _, report) = remesh(sim.complex.clone(), &settings, Surroundings::Free);
    assert_eq!(report, RemeshReport::default(), "{report:?}");

    // Isotropic, the length scale is the shortest side, 0.025 m: the 0.1 m edges split.
    let mut s = Scene::parse(&scene(""), "flat").expect("parses");
    let sim = s.build().expect("builds");
    for &h in &sim.complex.particles.length_scale {
        assert!((h - 1.3 * 0.025).abs() < 1e-12, "length scale {h}");
    }
    let (_, _, report) = remesh(
        sim.complex.clone(),
        &sim.settings.remesh.expect("on"),
        Surroundings::Free,
    );
    assert!(report.splits > 0, "{report:?}");
}

#[test]
fn a_bad_metric_stops_the_build_before_the_shapes_use_it() {
    let mut s = Scene::parse(&scene("metric = [1.0, 1.0, 0.0]"), "flat.toml").expect("parses");
    let e = s.build().err().expect("an error").to_string();
    assert!(
        e.contains("flat.toml") && e.contains("remesh.metric.z"),
        "{e}"
    );
}
