//! Scene files build kinematic solids with their prescribed poses and paths.

use furrow_core::scene::Scene;
use glam::DVec3;

const SCENE: &str = r#"
[simulation]
duration = 0.01

[[materials]]
name = "paint"
preset = "honey"

[[shapes]]
kind = "ball"
material = "paint"
center = [0.0, 0.0, 0.5]
radius = 0.01
cells = 4

[[solids]]
name = "drum"
shape = "cylinder"
radius = 0.2
half_height = 0.5
rotation = { axis = [1.0, 0.0, 0.0], angle = 1.5707963267948966 }
path = { rotating = { axis = [0.0, 0.0, 1.0], angular_velocity = 3.0, center = [0.0, 0.0, 0.0] } }

[[solids]]
name = "scraper"
shape = "box"
half_extents = [0.1, 0.1, 0.1]
position = [1.0, 0.0, 0.0]
path = { keyframes = [[0.0, [0.0, 0.0, 0.0]], [2.0, [-0.5, 0.0, 0.0]]] }
"#;

#[test]
fn rotating_and_keyframed_solids_move_as_prescribed() {
    let mut scene = Scene::parse(SCENE, "scene_solids").expect("parses");
    let sim = scene.build().expect("builds");
    let drum = &sim.solids[0];
    // The cylinder's axis (local y) is turned onto z: a point 0.3 m out along x is outside
    // by 0.1 m whatever its height.
    let (phi, n) = drum.signed_distance(DVec3::new(0.3, 0.0, 0.4), 0.0);
    assert!((phi - 0.1).abs() < 1e-9, "distance {phi}");
    assert!((n - DVec3::X).length() < 1e-9, "normal {n:?}");
    // Rotating at 3 rad/s about z: the surface point (0.2, 0, 0) moves at ω × r = (0, 0.6, 0).
    let v = drum.point_velocity(DVec3::new(0.2, 0.0, 0.0), 0.5);
    assert!(
        (v - DVec3::new(0.0, 0.6, 0.0)).length() < 1e-12,
        "velocity {v:?}"
    );
    // The keyframed box moves from x = 1 to x = 0.5 over 2 s: at t = 1 it is at x = 0.75.
    let scraper = &sim.solids[1];
    let (phi, _) = scraper.signed_distance(DVec3::new(0.75, 0.0, 0.0), 1.0);
    assert!(
        (phi + 0.1).abs() < 1e-9,
        "box centre should be 0.1 m inside, got {phi}"
    );
    let v = scraper.point_velocity(DVec3::new(0.75, 0.0, 0.0), 1.0);
    assert!(
        (v - DVec3::new(-0.25, 0.0, 0.0)).length() < 1e-12,
        "velocity {v:?}"
    );
}

#[test]
fn velocity_and_path_together_are_rejected_naming_the_key() {
    let text = SCENE.replace(
        "position = [1.0, 0.0, 0.0]",
        "position = [1.0, 0.0, 0.0]\nvelocity = [1.0, 0.0, 0.0]",
    );
    let mut scene = Scene::parse(&text, "scene_solids").expect("parses");
    let err = scene.build().err().expect("rejected").to_string();
    assert!(err.contains("solids[1].velocity"), "{err}");
}
