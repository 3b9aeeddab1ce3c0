//! Golden canvas images (issue 5): each stroke file is replayed headlessly with the CPU
//! renderer and compared with its image in `tests/golden/` by FLIP (nv-flip), mean and 99th
//! percentile against the thresholds in [`CASES`].
//!
//! - A failure writes `tests/golden/out/NAME.actual.png` and `NAME.diff.png` (the FLIP error
//!   map, magma) and names them.
//! - `UPDATE_GOLDEN=1 cargo test --release -p furrow-tests --test golden` rewrites the
//!   goldens from the current build (review the pictures before committing them).
//!
//! The replays run at 1 mm paint spacing and 200 px wide so the set stays quick in CI; the
//! same files at the default 0.5 mm are the examples in `assets/strokes/`. The CPU renderer
//! and the simulation are deterministic, so on the same build the FLIP error is 0; the
//! thresholds leave room for another compiler's floating-point contractions, not for a
//! changed picture.

use std::path::{Path, PathBuf};

use furrow_tests::{TempDir, furrow_in, workspace_root};

/// One golden case: name, stroke file (relative to the workspace), extra arguments, FLIP
/// mean threshold, FLIP 99th-percentile threshold.
struct Case {
    name: &'static str,
    strokes: &'static str,
    args: &'static [&'static str],
    mean: f32,
    p99: f32,
}

const COMMON: &[&str] = &["--renderer", "cpu", "--width", "200", "-q"];

/// The coarse paint spacing of the golden replays (m).
const COARSE: &[&str] = &["--spacing", "0.001"];

const CASES: &[Case] = &[
    // A single flat-brush stroke of loaded cadmium red on bare canvas.
    Case {
        name: "flat-stroke",
        strokes: "assets/strokes/flat-stroke.json",
        args: COARSE,
        mean: 0.01,
        p99: 0.1,
    },
    // A round-brush dab of ultramarine, pressed with a pressure ramp and lifted.
    Case {
        name: "round-dab",
        strokes: "assets/strokes/round-dab.json",
        args: COARSE,
        mean: 0.01,
        p99: 0.1,
    },
    // Two pigments (cadmium yellow, ultramarine) mixed by a zigzag of a round brush.
    Case {
        name: "two-pigment-mix",
        strokes: "assets/strokes/two-pigment-mix.json",
        args: COARSE,
        mean: 0.01,
        p99: 0.1,
    },
    // Paper Figure 8: two globs dragged through by a flat brush.
    Case {
        name: "glob-drag",
        strokes: "assets/strokes/glob-drag.json",
        args: COARSE,
        mean: 0.01,
        p99: 0.1,
    },
    // Paper Figure 11: a painted letter A dragged through by a flat brush.
    Case {
        name: "letters-drag",
        strokes: "assets/strokes/letters-drag.json",
        args: COARSE,
        mean: 0.01,
        p99: 0.1,
    },
    // The painting corpus: three glazes of three pigments, one body where they overlap.
    Case {
        name: "glaze",
        strokes: "assets/strokes/glaze.json",
        args: COARSE,
        mean: 0.01,
        p99: 0.1,
    },
    // Wet on wet: a white-loaded flat brush blends a yellow and a blue layer at their seam.
    Case {
        name: "wet-on-wet",
        strokes: "assets/strokes/wet-on-wet.json",
        args: COARSE,
        mean: 0.01,
        p99: 0.1,
    },
    // A loaded round brush writes "hi".
    Case {
        name: "round-word",
        strokes: "assets/strokes/round-word.json",
        args: COARSE,
        mean: 0.01,
        p99: 0.1,
    },
    // The embedded demo (two painted shapes, a flat-brush drag, a round-brush dab), dry paint
    // on a woven canvas, at the default spacing.
    Case {
        name: "demo-dry-weave",
        strokes: "assets/strokes/demo.json",
        args: &["--wetness", "0", "--weave", "3e-5"],
        mean: 0.01,
        p99: 0.1,
    },
];

fn golden_dir() -> PathBuf {
    workspace_root().join("tests").join("golden")
}

fn load_rgb8(path: &Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
        .to_rgb8();
    (img.width(), img.height(), img.into_raw())
}

fn run_case(case: &Case) {
    let tmp = TempDir::new(&format!("golden-{}", case.name));
    let actual = tmp.join("actual.png");
    let strokes = workspace_root().join(case.strokes);
    let mut args: Vec<String> = vec![
        "replay".into(),
        strokes.to_string_lossy().into_owned(),
        "-o".into(),
        actual.to_string_lossy().into_owned(),
    ];
    args.extend(COMMON.iter().chain(case.args).map(|s| s.to_string()));
    let run = furrow_in(tmp.path(), &args, &[]);
    run.assert_success();
    let golden = golden_dir().join(format!("{}.png", case.name));
    if std::env::var_os("UPDATE_GOLDEN").is_some_and(|v| v != "0") {
        std::fs::copy(&actual, &golden).expect("write the golden");
        eprintln!("golden {}: updated {}", case.name, golden.display());
        return;
    }
    assert!(
        golden.is_file(),
        "golden {} is missing: {} (UPDATE_GOLDEN=1 writes it)",
        case.name,
        golden.display()
    );
    let (w, h, want) = load_rgb8(&golden);
    let (aw, ah, got) = load_rgb8(&actual);
    let out = golden_dir().join("out");
    let keep_actual = |why: &str| -> String {
        std::fs::create_dir_all(&out).expect("create tests/golden/out");
        let a = out.join(format!("{}.actual.png", case.name));
        std::fs::copy(&actual, &a).expect("keep the actual image");
        format!(
            "golden {}: {why}; actual image written to {}",
            case.name,
            a.display()
        )
    };
    assert!(
        (aw, ah) == (w, h),
        "{}",
        keep_actual(&format!("size {aw}×{ah}, golden {w}×{h}"))
    );
    let reference = nv_flip::FlipImageRgb8::with_data(w, h, &want);
    let test = nv_flip::FlipImageRgb8::with_data(w, h, &got);
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&error);
    let (mean, p99) = (pool.mean(), pool.get_percentile(0.99, false));
    eprintln!(
        "golden {}: FLIP mean {mean:.5} (≤ {}), p99 {p99:.5} (≤ {})",
        case.name, case.mean, case.p99
    );
    if mean > case.mean || p99 > case.p99 {
        let msg = keep_actual(&format!(
            "FLIP mean {mean:.5} (threshold {}), p99 {p99:.5} (threshold {})",
            case.mean, case.p99
        ));
        let diff = out.join(format!("{}.diff.png", case.name));
        let map = error.apply_color_lut(&nv_flip::magma_lut());
        image::RgbImage::from_raw(w, h, map.to_vec())
            .expect("diff size")
            .save(&diff)
            .expect("write the diff image");
        panic!("{msg}; FLIP error map in {}", diff.display());
    }
}

#[test]
fn golden_flat_stroke() {
    run_case(&CASES[0]);
}

#[test]
fn golden_round_dab() {
    run_case(&CASES[1]);
}

#[test]
fn golden_two_pigment_mix() {
    run_case(&CASES[2]);
}

#[test]
fn golden_glob_drag() {
    run_case(&CASES[3]);
}

#[test]
fn golden_letters_drag() {
    run_case(&CASES[4]);
}

#[test]
fn golden_glaze() {
    run_case(&CASES[5]);
}

#[test]
fn golden_wet_on_wet() {
    run_case(&CASES[6]);
}

#[test]
fn golden_round_word() {
    run_case(&CASES[7]);
}

#[test]
fn golden_demo_dry_weave() {
    run_case(&CASES[8]);
}

/// Issue 5: "one stroke file gives byte-identical PNGs across two runs and across
/// RAYON_NUM_THREADS=1 and 2 (CPU renderer)".
#[test]
fn replay_png_is_byte_identical_across_runs_and_thread_counts() {
    let tmp = TempDir::new("golden-determinism");
    let strokes = workspace_root().join("assets/strokes/two-pigment-mix.json");
    let mut images = Vec::new();
    for (k, threads) in ["1", "2", "2"].iter().enumerate() {
        let png = tmp.join(format!("run{k}.png"));
        let mut args: Vec<String> = vec![
            "replay".into(),
            strokes.to_string_lossy().into_owned(),
            "-o".into(),
            png.to_string_lossy().into_owned(),
            "--png16".into(),
        ];
        args.extend(COMMON.iter().chain(COARSE).map(|s| s.to_string()));
        furrow_in(tmp.path(), &args, &[("RAYON_NUM_THREADS", threads)]).assert_success();
        images.push(std::fs::read(&png).expect("read the PNG"));
    }
    assert!(
        images[0] == images[1],
        "1 and 2 threads gave different PNG bytes"
    );
    assert!(
        images[1] == images[2],
        "two runs with 2 threads gave different PNG bytes"
    );
}
