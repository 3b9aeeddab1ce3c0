//! Issue 4, paper Figure 8: `assets/strokes/glob-drag.json` — two globs of different pigments,
//! one flat-brush drag through both. The replay's statistics must show tets becoming
//! triangles and segments, and the pigment of each glob must be carried along the stroke
//! (+x). Run at 1 mm paint spacing (the whole file in well under a minute; at the default
//! 0.5 mm it takes over ten minutes here).
//!
//! Thresholds: some frame has ≥ 1 triangle and ≥ 1 segment; mass error ≤ 1e-12 relative;
//! volume drift ≤ 0.5 %; each pigment's centroid moves ≥ 3 mm in +x over the 28 mm stroke
//! (measured: 12.1 mm and 10.7 mm; 847 triangles, 9 segments at the end; drift 2.5e-5).

use furrow_tests::{TempDir, furrow_in, parse_vtk, read_stats, workspace_root};

/// Centroid x (m) of each pigment channel, weighted by concentration; the VTK arrays are
/// named after the file's pigments.
fn pigment_centroids_x(vtk: &furrow_tests::Vtk) -> [f64; 2] {
    ["ultramarine", "cadmium_yellow"].map(|name| {
        let c = vtk.scalar(&format!("pigment_{name}"));
        let w: f64 = c.iter().sum();
        c.iter()
            .zip(&vtk.points)
            .map(|(c, p)| c * p[0])
            .sum::<f64>()
            / w
    })
}

#[test]
fn glob_drag_turns_tets_into_sheets_and_filaments_and_carries_both_pigments() {
    let tmp = TempDir::new("glob-drag");
    let out = tmp.join("out");
    let strokes = workspace_root().join("assets/strokes/glob-drag.json");
    let args = [
        "replay",
        strokes.to_str().unwrap(),
        "--spacing",
        "0.001",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ];
    furrow_in(tmp.path(), &args, &[]).assert_success();
    let stats = read_stats(&out.join("stats.jsonl"));
    let max = |key: &str| stats.iter().map(|s| s.uint(key)).max().unwrap();
    assert!(max("triangles") >= 1, "no frame has triangles");
    assert!(max("segments") >= 1, "no frame has segments");
    let last = stats.last().unwrap();
    assert!(
        last.num("mass_error").abs() <= 1e-12,
        "mass error {}",
        last.num("mass_error")
    );
    let drift = (last.num("volume") - last.num("mass_volume")) / last.num("mass_volume");
    assert!(drift.abs() <= 5e-3, "volume drift {drift}");
    let frame = |k: usize| {
        let p = out.join(format!("frame_{k:05}.vtk"));
        parse_vtk(
            &std::fs::read_to_string(&p).unwrap(),
            &p.display().to_string(),
        )
    };
    let before = pigment_centroids_x(&frame(0));
    let after = pigment_centroids_x(&frame(stats.len() - 1));
    for k in 0..2 {
        let moved = after[k] - before[k];
        eprintln!(
            "pigment {k}: centroid moved {:.2} mm along the stroke",
            moved * 1e3
        );
        assert!(
            moved >= 3e-3,
            "pigment {k} carried only {:.2} mm",
            moved * 1e3
        );
    }
}
