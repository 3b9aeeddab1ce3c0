//! Bad stroke files given to `furrow replay`: each exits non-zero, names the file and the
//! JSON path of the fault on stderr, and writes nothing (no `--out` directory, no `--stats`
//! file). Issue: "a malformed stroke file (bad JSON, a missing field, a NaN coordinate, time
//! going backwards, an unknown preset) exits non-zero with the path of the fault and writes
//! nothing".

use std::path::Path;

use furrow_tests::{Run, TempDir, dir_entries, furrow_in};

/// `furrow replay FILE --out OUT --stats STATS [extra...]` in the test's directory.
fn replay(tmp: &TempDir, file: &Path, out: &Path, stats: &Path, extra: &[&str]) -> Run {
    let mut args = vec![
        "replay",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--stats",
        stats.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    furrow_in(tmp.path(), &args, &[])
}

/// A valid file, the base each case breaks in one place.
const GOOD: &str = r#"{
  "format": "furrow-strokes",
  "version": 1,
  "canvas": {"width": 0.02, "height": 0.02},
  "simulation": {"max_dt": 1e-3, "frame_interval": 0.01},
  "materials": [{"name": "paint", "preset": "brush-paint"}],
  "paint_material": "paint",
  "pigments": ["ultramarine"],
  "brushes": [{"id": "round", "preset": "round", "overrides": {"fibers": {"count": 12}}}],
  "events": [
    {"type": "place_paint",
     "shape": {"kind": "glob", "center": [0.01, 0.01], "radius": 0.0015},
     "pigments": {"ultramarine": 1.0}},
    {"type": "stroke", "samples": [
      {"t": 0.0, "x": 0.006, "y": 0.01},
      {"t": 0.01, "x": 0.007, "y": 0.01},
      {"t": 0.02, "x": 0.008, "y": 0.01}
    ]}
  ]
}"#;

fn rejects(test: &str, text: &str, needles: &[&str]) {
    let tmp = TempDir::new(test);
    let file = tmp.write("strokes.json", text);
    let out = tmp.join("out");
    let stats = tmp.join("final.json");
    let run = replay(&tmp, &file, &out, &stats, &[]);
    run.assert_failure();
    run.assert_stderr_contains(&["strokes.json"]);
    run.assert_stderr_contains(needles);
    // Regression: the message was printed twice (`X: X`), once as the error and once as
    // its source.
    assert_eq!(
        run.stderr.matches("strokes.json:").count(),
        1,
        "the fault is told once: {run}"
    );
    assert!(!out.exists(), "a rejected file created --out: {run}");
    assert!(!stats.exists(), "a rejected file wrote --stats: {run}");
    assert_eq!(
        dir_entries(tmp.path()),
        vec!["strokes.json".to_string()],
        "nothing else may be written"
    );
}

#[test]
fn the_base_file_replays_and_writes_frames_fibers_and_stats() {
    let tmp = TempDir::new("the_base_file_replays");
    let file = tmp.write("strokes.json", GOOD);
    let out = tmp.join("out");
    let stats = tmp.join("final.json");
    let run = replay(&tmp, &file, &out, &stats, &["--quiet"]);
    run.assert_success();
    let entries = dir_entries(&out);
    for name in [
        "stats.jsonl",
        "frame_00000.vtk",
        "fibers_00000.vtk",
        "frame_00002.vtk",
        "fibers_00002.vtk",
        "parents_00002.json",
    ] {
        assert!(
            entries.contains(&name.to_string()),
            "{name} missing: {entries:?}"
        );
    }
    let text = std::fs::read_to_string(&stats).unwrap();
    let last: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(last["brush"], "round");
    assert!(last["mass_error"].as_f64().unwrap() <= 1e-12, "{last}");
    let lines = std::fs::read_to_string(out.join("stats.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 3, "frames at 0, 0.01, 0.02 s");
    let fibers = std::fs::read_to_string(out.join("fibers_00002.vtk")).unwrap();
    // An unstructured grid of line cells (meshio reads no polydata), each cell naming its
    // fiber: 12 fibers.
    assert!(fibers.contains("DATASET UNSTRUCTURED_GRID"), "{fibers}");
    let ids: std::collections::BTreeSet<&str> = fibers
        .split("SCALARS fiber int 1\nLOOKUP_TABLE default\n")
        .nth(1)
        .and_then(|rest| rest.split("POINT_DATA").next())
        .expect("a fiber array")
        .lines()
        .collect();
    assert_eq!(ids.len(), 12, "12 fibers: {ids:?}");
}

/// Regression: a sample at x = 1e308 passed validation and failed only after files were
/// written to `--out`.
#[test]
fn an_absurd_coordinate_is_named_and_nothing_is_written() {
    rejects(
        "absurd_coordinate",
        &GOOD.replace(r#""x": 0.007"#, r#""x": 1e308"#),
        &["events[1].samples[1].x", "out of range"],
    );
}

#[test]
fn bad_json_names_line_and_column() {
    rejects(
        "bad_json",
        &GOOD.replace("\"version\": 1,", "\"version\": 1"),
        &["line"],
    );
}

#[test]
fn missing_field_names_it() {
    rejects(
        "missing_field",
        &GOOD.replace("\"paint_material\": \"paint\",", ""),
        &["paint_material"],
    );
}

#[test]
fn nan_coordinate_names_the_sample() {
    rejects(
        "nan_coordinate",
        &GOOD.replace("\"x\": 0.007", "\"x\": NaN"),
        &["events[1].samples[1]"],
    );
}

#[test]
fn time_going_backwards_names_the_sample() {
    rejects(
        "time_backwards",
        &GOOD.replace("\"t\": 0.02", "\"t\": 0.005"),
        &["events[1].samples[2].t"],
    );
}

#[test]
fn unknown_preset_names_the_brush() {
    rejects(
        "unknown_preset",
        &GOOD.replace("\"preset\": \"round\"", "\"preset\": \"sable\""),
        &["brushes[0].preset", "sable"],
    );
}

#[test]
fn unknown_override_names_its_key() {
    rejects(
        "unknown_override",
        &GOOD.replace("\"count\": 12", "\"cuont\": 12"),
        &["brushes[0].overrides.fibers.cuont"],
    );
}

#[test]
fn bad_paint_shape_names_the_event() {
    rejects(
        "bad_paint_shape",
        &GOOD.replace("\"radius\": 0.0015", "\"radius\": -0.0015"),
        &["events[0]", "radius"],
    );
}

#[test]
fn bad_paint_shape_later_in_the_file_is_caught_before_anything_is_written() {
    let later = GOOD.replace(
        "    ]}\n  ]\n}",
        "    ]},\n    {\"type\": \"place_paint\", \"shape\": {\"kind\": \"mask\", \"path\": \"missing.png\", \"min\": [0, 0], \"max\": [0.01, 0.01], \"thickness\": 1e-4}, \"pigments\": {\"ultramarine\": 1.0}}\n  ]\n}",
    );
    assert_ne!(later, GOOD, "the event was appended");
    rejects(
        "bad_paint_later",
        &later,
        &["events[2].shape", "missing.png"],
    );
}

/// Issue 5: image requests are checked before the simulation runs: a pigment the shipped set
/// does not have, an unknown illuminant, a bad size each exit non-zero naming the fault and
/// write no image.
#[test]
fn bad_image_requests_are_refused_before_anything_is_written() {
    let cases: [(&str, &str, &[&str], &[&str]); 3] = [
        (
            "pigment",
            &GOOD.replace("\"ultramarine\"", "\"unobtainium\""),
            &[],
            &["pigments", "unobtainium"],
        ),
        ("illuminant", GOOD, &["--illuminant", "f7"], &["f7", "d65"]),
        ("size", GOOD, &["--width", "0"], &["--width"]),
    ];
    for (name, text, extra, needles) in cases {
        let tmp = TempDir::new(&format!("replay-image-{name}"));
        let file = tmp.write("strokes.json", text);
        let png = tmp.join("canvas.png");
        let mut args = vec![
            "replay",
            file.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
            "--renderer",
            "cpu",
        ];
        args.extend_from_slice(extra);
        let run = furrow_in(tmp.path(), &args, &[]);
        run.assert_failure();
        run.assert_stderr_contains(needles);
        assert!(
            !png.exists(),
            "{name}: a refused request wrote the image: {run}"
        );
        assert_eq!(
            dir_entries(tmp.path()),
            vec!["strokes.json".to_string()],
            "{name}: {run}"
        );
    }
}
