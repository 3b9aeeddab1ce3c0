//! Regression tests, each named after what broke: scene validation gaps and doubled error
//! causes found by the end-to-end tests (all fixed; these keep them fixed).

use furrow_tests::{TempDir, dir_entries, furrow_in, parse_vtk};

/// A valid scene with `XX` where the case inserts keys of `[simulation]` and `MAT` for the
/// keys of the one material.
const TEMPLATE: &str = r#"[simulation]
duration = 0.01
XX

[[materials]]
name = "paint"
MAT

[[shapes]]
kind = "ball"
material = "paint"
center = [0.0, 0.0, 0.004]
radius = 0.004
cells = 4

[[solids]]
name = "canvas"
shape = "plane"
"#;

fn scene(sim: &str, mat: &str) -> String {
    TEMPLATE.replace("XX", sim).replace("MAT", mat)
}

/// Runs the scene; returns (exit ok, stderr, viscosity of the last frame's first particle).
fn run(test: &str, text: &str) -> (bool, String, Option<f64>, bool) {
    let tmp = TempDir::new(test);
    let path = tmp.write("scene.toml", text);
    let out = tmp.join("out");
    let r = furrow_in(
        tmp.path(),
        &[
            "simulate",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    let last = dir_entries(&out).into_iter().rfind(|e| e.ends_with(".vtk"));
    let mu = last.map(|f| {
        let text = std::fs::read_to_string(out.join(&f)).unwrap();
        parse_vtk(&text, &f).scalar("viscosity")[0]
    });
    (r.status.success(), r.stderr, mu, out.exists())
}

#[test]
fn contact_settings_are_validated() {
    for (k, (line, key)) in [
        (
            "friction_reference_viscosity = 0.0",
            "friction_reference_viscosity",
        ),
        (
            "friction_reference_viscosity = -1.0",
            "friction_reference_viscosity",
        ),
        ("contact_margin = -1.0", "contact_margin"),
        ("max_friction = -1.0", "max_friction"),
    ]
    .iter()
    .enumerate()
    {
        let (ok, stderr, _, wrote) = run(
            &format!("contact_settings_are_validated_{k}"),
            &scene(line, "preset = \"honey\""),
        );
        assert!(!ok && !wrote, "`{line}` was accepted");
        assert!(stderr.contains(key), "`{line}`: {stderr}");
    }
}

#[test]
fn solver_settings_are_validated() {
    for (k, (line, key)) in [
        ("max_iterations = 0", "simulation.max_iterations"),
        ("min_thickness = -1.0", "simulation.min_thickness"),
        ("volume_correction = 5.0", "simulation.volume_correction"),
        ("gravity = [nan, 0.0, 0.0]", "simulation.gravity"),
    ]
    .iter()
    .enumerate()
    {
        let (ok, stderr, _, wrote) = run(
            &format!("solver_settings_are_validated_{k}"),
            &scene(line, "preset = \"honey\""),
        );
        assert!(
            !ok && !wrote,
            "`{line}` was accepted (or failed after writing)"
        );
        assert!(stderr.contains(key), "`{line}`: {stderr}");
    }
}

#[test]
fn preset_parameters_are_not_silently_ignored() {
    // honey is Newtonian 1 Pa·s; `mu = 5` must either apply or be rejected.
    let (ok, stderr, mu, _) = run(
        "preset_parameters_are_not_silently_ignored",
        &scene("", "preset = \"honey\"\nmu = 5.0"),
    );
    if ok {
        assert_eq!(mu, Some(5.0), "mu = 5 was ignored: {stderr}");
    } else {
        assert!(stderr.contains("materials[0].mu"), "{stderr}");
    }
}

#[test]
fn parameters_of_another_model_are_rejected() {
    let (ok, stderr, _, _) = run(
        "parameters_of_another_model_are_rejected",
        &scene("", "model = \"newtonian\"\nmu = 1.0\nlambda = -3.0"),
    );
    assert!(!ok, "lambda = -3 on a Newtonian material was accepted");
    assert!(stderr.contains("materials[0].lambda"), "{stderr}");
}

#[test]
fn model_override_of_a_preset_does_not_warn() {
    let (ok, stderr, mu, _) = run(
        "model_override_of_a_preset_does_not_warn",
        &scene(
            "",
            "preset = \"brush-paint\"\nmodel = \"newtonian\"\nmu = 3.0",
        ),
    );
    assert!(ok, "{stderr}");
    assert_eq!(mu, Some(3.0));
    assert!(!stderr.contains("warning"), "{stderr}");
}

#[test]
fn low_and_high_shear_aliases() {
    let (ok, stderr, _, _) = run(
        "low_and_high_shear_aliases",
        &scene(
            "",
            "model = \"carreau-yasuda\"\nmu_low_shear = 40.0\nmu_high_shear = 2.0\n\
             lambda = 1.0\nalpha = 1.0\nn = 0.4",
        ),
    );
    assert!(ok, "{stderr}");
}

#[test]
fn error_messages_do_not_repeat_the_cause() {
    let tmp = TempDir::new("error_messages_do_not_repeat_the_cause");
    let missing = tmp.join("missing.toml");
    let r = furrow_in(
        tmp.path(),
        &["simulate", missing.to_str().unwrap(), "--out", "o"],
        &[],
    );
    r.assert_failure();
    let cause = r.stderr.lines().next().unwrap_or_default();
    let once = "No such file or directory";
    assert!(
        cause.matches(once).count() <= 1,
        "the cause is printed twice: {cause}"
    );
}
