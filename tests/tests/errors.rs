//! Bad input to `furrow simulate`: each case exits non-zero, names the file and the offending
//! key or line on stderr, and writes nothing into `--out` (nor anywhere else).

use furrow_tests::{TempDir, dir_entries, furrow_in, simulate};

/// A valid scene, the base that each case breaks in one place.
const GOOD: &str = r#"[simulation]
duration = 0.01
cfl = 2.0

[[materials]]
name = "paint"
preset = "brush-paint"

[[shapes]]
kind = "ball"
material = "paint"
center = [0.0, 0.0, 0.01]
radius = 0.004
cells = 4

[[solids]]
name = "canvas"
shape = "plane"
"#;

/// Runs `furrow simulate SCENE --out DIR` on `text` and checks the common failure contract;
/// `needles` must all appear on stderr. Returns stderr.
fn rejects(test: &str, text: &str, needles: &[&str]) -> String {
    let tmp = TempDir::new(test);
    let scene = tmp.write("scene.toml", text);
    let out = tmp.join("out");
    let run = simulate(&tmp, &scene, &out);
    run.assert_failure();
    run.assert_stderr_contains(&[scene.to_str().unwrap()]);
    run.assert_stderr_contains(needles);
    assert!(
        run.stderr.contains("error"),
        "stderr should say it is an error: {run}"
    );
    assert!(
        dir_entries(&out).is_empty(),
        "a rejected scene wrote into --out: {:?}",
        dir_entries(&out)
    );
    assert!(
        !out.exists(),
        "a rejected scene still created the --out directory"
    );
    assert_eq!(
        dir_entries(tmp.path()),
        vec!["scene.toml".to_string()],
        "nothing else may be written"
    );
    run.stderr
}

#[test]
fn the_base_scene_is_valid() {
    let tmp = TempDir::new("the_base_scene_is_valid");
    let scene = tmp.write("scene.toml", GOOD);
    let out = tmp.join("out");
    furrow_in(
        tmp.path(),
        &[
            "simulate",
            scene.to_str().unwrap(),
            "--no-frames",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    )
    .assert_success();
    assert_eq!(dir_entries(&out), vec!["stats.jsonl".to_string()]);
}

#[test]
fn missing_scene_file() {
    let tmp = TempDir::new("missing_scene_file");
    let scene = tmp.join("no-such-scene.toml");
    let out = tmp.join("out");
    let run = simulate(&tmp, &scene, &out);
    run.assert_failure();
    run.assert_stderr_contains(&[scene.to_str().unwrap(), "cannot read"]);
    assert!(!out.exists());
    assert!(dir_entries(tmp.path()).is_empty());
}

#[test]
fn toml_syntax_error_names_the_line() {
    // Line 5 opens an array table that is never closed.
    let text = GOOD.replacen("[[materials]]", "[[materials]", 1);
    assert_eq!(text.lines().nth(4), Some("[[materials]"));
    rejects("toml_syntax_error_names_the_line", &text, &["line 5"]);
}

#[test]
fn unknown_key_in_materials() {
    // `viscosity` is not a key; it lands on line 8.
    let text = GOOD.replacen(
        "preset = \"brush-paint\"\n",
        "preset = \"brush-paint\"\nviscosity = 3\n",
        1,
    );
    assert_eq!(text.lines().nth(7), Some("viscosity = 3"));
    rejects(
        "unknown_key_in_materials",
        &text,
        &["viscosity", "line 8", "unknown field"],
    );
}

#[test]
fn wrong_type_names_the_line() {
    let text = GOOD.replacen("cfl = 2.0", "cfl = \"fast\"", 1);
    rejects("wrong_type_names_the_line", &text, &["line 3", "cfl"]);
}

#[test]
fn negative_radius() {
    let text = GOOD.replacen("radius = 0.004", "radius = -0.004", 1);
    rejects("negative_radius", &text, &["shapes[0].radius", "-0.004"]);
}

#[test]
fn unknown_material_in_shape() {
    let text = GOOD.replacen("material = \"paint\"", "material = \"pant\"", 1);
    rejects(
        "unknown_material_in_shape",
        &text,
        &["shapes[0].material", "pant"],
    );
}

#[test]
fn papers_misprinted_brush_paint_is_rejected() {
    let text = GOOD.replacen(
        "preset = \"brush-paint\"\n",
        "model = \"carreau-yasuda\"\nmu0 = 2.0\nmu_inf = 40.0\nlambda = 1.0\nalpha = 1.0\nn = 4.0\n",
        1,
    );
    let err = rejects(
        "papers_misprinted_brush_paint_is_rejected",
        &text,
        &["materials[0]", "negative viscosity", "paint"],
    );
    // The message explains the misprint and the consistent reading.
    assert!(err.contains("swapped"), "{err}");
    assert!(err.contains("0.4"), "{err}");
}

#[test]
fn unknown_preset() {
    let text = GOOD.replacen("\"brush-paint\"", "\"ketchup\"", 1);
    rejects(
        "unknown_preset",
        &text,
        &["materials[0].preset", "ketchup", "brush-paint", "honey"],
    );
}

#[test]
fn negative_cfl() {
    let text = GOOD.replacen("cfl = 2.0", "cfl = -1", 1);
    rejects("negative_cfl", &text, &["simulation.cfl", "-1"]);
}

/// More validation, each in one place of the base scene: (what, replace, with, needles).
#[test]
fn other_invalid_values() {
    let cases: &[(&str, &str, &str, &[&str])] = &[
        (
            "zero duration",
            "duration = 0.01",
            "duration = 0.0",
            &["simulation.duration"],
        ),
        (
            "flip outside [0, 1]",
            "cfl = 2.0",
            "flip = 1.5",
            &["simulation.flip", "1.5"],
        ),
        (
            "unknown solver",
            "cfl = 2.0",
            "solver = \"magic\"",
            &["simulation.solver", "magic"],
        ),
        (
            "unknown preconditioner",
            "cfl = 2.0",
            "preconditioner = \"ilu\"",
            &["simulation.preconditioner", "ilu"],
        ),
        (
            "negative period",
            "cfl = 2.0",
            "period = [0.0, -1.0, 0.0]",
            &["simulation.period[1]"],
        ),
        (
            "unknown key in [simulation]",
            "cfl = 2.0",
            "cfl_number = 2.0",
            &["cfl_number", "line 3"],
        ),
        ("no duration", "duration = 0.01\n", "", &["duration"]),
        (
            "unknown model",
            "preset = \"brush-paint\"",
            "model = \"power-law\"",
            &["materials[0].model", "power-law"],
        ),
        (
            "model without its parameter",
            "preset = \"brush-paint\"",
            "model = \"newtonian\"",
            &["materials[0].mu"],
        ),
        (
            "neither preset nor model",
            "preset = \"brush-paint\"\n",
            "",
            &["materials[0]", "preset"],
        ),
        (
            "zero Newtonian viscosity",
            "preset = \"brush-paint\"",
            "model = \"newtonian\"\nmu = 0.0",
            &["materials[0]", "mu"],
        ),
        (
            "negative density",
            "preset = \"brush-paint\"",
            "preset = \"brush-paint\"\ndensity = -1000.0",
            &["materials[0].density"],
        ),
        (
            "unknown shape kind",
            "kind = \"ball\"",
            "kind = \"cube\"",
            &["shapes[0].kind", "cube"],
        ),
        (
            "ball without a centre",
            "center = [0.0, 0.0, 0.01]\n",
            "",
            &["shapes[0].center"],
        ),
        (
            "bad cell count",
            "cells = 4",
            "cells = 0",
            &["shapes[0].cells"],
        ),
        (
            "unknown solid shape",
            "shape = \"plane\"",
            "shape = \"torus\"",
            &["solids[0].shape", "torus"],
        ),
        (
            "zero plane normal",
            "shape = \"plane\"",
            "shape = \"plane\"\nnormal = [0.0, 0.0, 0.0]",
            &["solids[0]", "canvas", "normal"],
        ),
        (
            "sphere without a radius",
            "shape = \"plane\"",
            "shape = \"sphere\"",
            &["solids[0].radius"],
        ),
        (
            "box without half extents",
            "shape = \"plane\"",
            "shape = \"box\"",
            &["solids[0].half_extents"],
        ),
        (
            "empty mesh",
            "shape = \"plane\"",
            "shape = \"mesh\"",
            &["solids[0]", "empty"],
        ),
        (
            "unknown top-level table",
            "[simulation]",
            "[output]\nevery = 1\n\n[simulation]",
            &["output", "line 1"],
        ),
    ];
    let mut failures = Vec::new();
    for (k, (what, from, to, needles)) in cases.iter().enumerate() {
        assert!(GOOD.contains(from), "case {what}: base has no {from:?}");
        let text = GOOD.replacen(from, to, 1);
        let r = std::panic::catch_unwind(|| {
            rejects(&format!("other_invalid_values_{k}"), &text, needles);
        });
        if let Err(e) = r {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(format!("case '{what}': {msg}"));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n\n"));
}

/// Regression: absurd finite coordinates passed validation, and the run failed in its first
/// solve after frame 0 had been written.
#[test]
fn absurd_finite_coordinates_are_named_before_anything_is_written() {
    rejects(
        "absurd_center",
        &GOOD.replace("center = [0.0, 0.0, 0.01]", "center = [1e308, 0.0, 0.01]"),
        &["shapes[0].center[0]", "out of range"],
    );
    rejects(
        "absurd_radius",
        &GOOD.replace("radius = 0.004", "radius = 1e300"),
        &["shapes[0].radius", "out of range"],
    );
}

#[test]
fn no_shapes() {
    let end = GOOD.find("[[shapes]]").unwrap();
    let start = GOOD.find("[[solids]]").unwrap();
    let text = format!("{}{}", &GOOD[..end], &GOOD[start..]);
    rejects("no_shapes", &text, &["shapes", "no shapes"]);
}

#[test]
fn bad_duration_argument() {
    let tmp = TempDir::new("bad_duration_argument");
    // As a separate word, clap sees `-3` as an unknown flag.
    let run = furrow_in(tmp.path(), &["simulate", "--duration", "-3"], &[]);
    run.assert_failure();
    run.assert_stderr_contains(&["-3"]);
    // Attached, it reaches the program, which rejects it.
    let run = furrow_in(tmp.path(), &["simulate", "--duration=-3"], &[]);
    run.assert_failure();
    run.assert_stderr_contains(&["--duration", "-3"]);
    for bad in ["0", "nan", "inf", "soon"] {
        let run = furrow_in(tmp.path(), &["simulate", &format!("--duration={bad}")], &[]);
        run.assert_failure();
        run.assert_stderr_contains(&["duration"]);
    }
    // None of these wrote the default output directory `furrow-out` (or anything else).
    assert!(
        dir_entries(tmp.path()).is_empty(),
        "{:?}",
        dir_entries(tmp.path())
    );
}

#[test]
fn bad_command_lines() {
    let tmp = TempDir::new("bad_command_lines");
    for args in [
        &["frobnicate"][..],
        &["simulate", "--frames"],
        &["simulate", "a.toml", "b.toml"],
        &["verify", "--case"],
        &[],
    ] {
        let run = furrow_in(tmp.path(), args, &[]);
        run.assert_failure();
        assert!(!run.stderr.is_empty(), "no message for {args:?}");
    }
    assert!(dir_entries(tmp.path()).is_empty());
}
