//! `furrow simulate` end to end: the embedded demo and small scene files, checking
//! `stats.jsonl` and the VTK frames against each other.

use std::path::Path;

use furrow_tests::{StatsLine, TempDir, dir_entries, furrow_in, parse_vtk, read_stats, simulate};

/// The keys every `stats.jsonl` line must carry (there may be more, e.g. `steps`).
const STATS_KEYS: &[&str] = &[
    "frame",
    "time",
    "particles",
    "tets",
    "triangles",
    "segments",
    "points",
    "mass",
    "volume",
    "kinetic_energy",
    "stage_seconds",
    "solver_iterations",
];

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// Checks the structure of `out/stats.jsonl` and of every frame it announces; returns the lines.
fn check_output(out: &Path, frames: bool, duration: f64) -> Vec<StatsLine> {
    let stats = read_stats(&out.join("stats.jsonl"));
    assert!(
        stats.len() >= 2,
        "expected at least 2 frames, got {stats:?}"
    );
    let mut prev_time = -1.0;
    for (k, s) in stats.iter().enumerate() {
        for key in STATS_KEYS {
            assert!(
                s.json.contains_key(*key),
                "line {k} has no {key}: {}",
                s.raw
            );
        }
        assert_eq!(s.uint("frame"), k as u64, "frames are numbered 0, 1, ...");
        for key in ["stage_seconds", "solver_iterations"] {
            let obj = s.json[key]
                .as_object()
                .unwrap_or_else(|| panic!("line {k}: {key} is not an object: {}", s.raw));
            for (stage, v) in obj {
                assert!(
                    v.as_f64().is_some_and(|x| x >= 0.0),
                    "line {k}: {key}.{stage} = {v}"
                );
                if key == "solver_iterations" {
                    assert!(v.is_u64(), "line {k}: iterations must be integers: {v}");
                }
            }
        }
        let t = s.num("time");
        assert!(t > prev_time, "line {k}: time {t} after {prev_time}");
        prev_time = t;
        for key in ["particles", "tets", "triangles", "segments", "points"] {
            s.uint(key);
        }
        assert!(s.uint("particles") > 0);
        assert!(s.num("mass") > 0.0 && s.num("volume") > 0.0);
        assert!(s.num("kinetic_energy") >= 0.0);
        // Mass is conserved bit for bit: compare the written text, not parsed values.
        assert_eq!(
            s.raw_field("mass"),
            stats[0].raw_field("mass"),
            "mass changed at frame {k}"
        );
        assert_eq!(s.num("mass").to_bits(), stats[0].num("mass").to_bits());
    }
    assert_eq!(stats[0].num("time"), 0.0, "frame 0 is the initial state");
    assert!(
        stats[0].json["stage_seconds"]
            .as_object()
            .unwrap()
            .is_empty(),
        "nothing ran before frame 0"
    );
    let last = stats.last().unwrap().num("time");
    assert!(
        close(last, duration, 1e-9),
        "last frame at t = {last}, duration {duration}"
    );

    let entries = dir_entries(out);
    assert!(
        !entries.iter().any(|e| e.ends_with(".tmp")),
        "temporary files left behind: {entries:?}"
    );
    let vtks: Vec<&String> = entries.iter().filter(|e| e.ends_with(".vtk")).collect();
    if !frames {
        assert!(vtks.is_empty(), "--no-frames wrote {vtks:?}");
        return stats;
    }
    assert_eq!(
        vtks.len(),
        stats.len(),
        "one VTK file per stats line: {entries:?}"
    );
    for s in &stats {
        let name = format!("frame_{:05}.vtk", s.uint("frame"));
        let path = out.join(&name);
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        assert!(text.starts_with("# vtk DataFile Version"), "{name}");
        let vtk = parse_vtk(&text, &name);
        let n = s.uint("particles") as usize;
        assert_eq!(vtk.points.len(), n, "{name}: POINTS vs particles");
        assert_eq!(vtk.count_type(10), s.uint("tets") as usize, "{name}: tets");
        assert_eq!(vtk.count_type(5), s.uint("triangles") as usize, "{name}");
        assert_eq!(vtk.count_type(3), s.uint("segments") as usize, "{name}");
        assert_eq!(vtk.count_type(1), s.uint("points") as usize, "{name}");
        // The per-particle fields add up to the frame's totals.
        let masses = vtk.scalar("mass");
        assert_eq!(masses.len(), n);
        let mass: f64 = masses.iter().sum();
        assert!(close(mass, s.num("mass"), 1e-13), "{name}: Σm = {mass}");
        assert_eq!(vtk.velocity.len(), n, "{name}: velocity vectors");
        let ke: f64 = masses
            .iter()
            .zip(&vtk.velocity)
            .map(|(m, v)| 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
            .sum();
        let ke_stats = s.num("kinetic_energy");
        assert!(
            close(ke, ke_stats, 1e-12) || (ke_stats == 0.0 && ke == 0.0),
            "{name}: ½Σm|v|² = {ke} vs kinetic_energy {ke_stats}"
        );
        for field in ["thickness", "viscosity", "shear_rate", "codimension"] {
            assert_eq!(vtk.scalar(field).len(), n, "{name}: {field}");
        }
    }
    stats
}

#[test]
fn demo_scene_writes_stats_and_frames() {
    let tmp = TempDir::new("demo_scene_writes_stats_and_frames");
    let out = tmp.join("out");
    let run = furrow_in(
        tmp.path(),
        &[
            "simulate",
            "--duration",
            "0.05",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    run.assert_success();
    assert!(
        run.stderr.contains("demo"),
        "progress names the scene: {run}"
    );
    let stats = check_output(&out, true, 0.05);
    // The demo: a dome of tets (brush-paint) on a plane; frame_interval 0.05 s.
    assert_eq!(stats.len(), 2, "frames at t = 0 and 0.05 s");
    let s0 = &stats[0];
    assert!(s0.uint("tets") > 0, "the demo is a tet dome");
    assert_eq!(
        s0.uint("triangles") + s0.uint("segments") + s0.uint("points"),
        0
    );
    // Mass = ρ · volume for a freshly meshed shape (brush-paint: ρ = 1000 kg/m³).
    assert!(
        close(s0.num("mass"), 1000.0 * s0.num("volume"), 1e-9),
        "{}",
        s0.raw
    );
    // Gravity has set the paint moving and the solves ran.
    let s1 = &stats[1];
    assert!(s1.num("kinetic_energy") > 0.0, "{}", s1.raw);
    assert!(s1.uint("steps") > 0);
    let iters = s1.json["solver_iterations"].as_object().unwrap();
    assert!(!iters.is_empty(), "no linear solves recorded: {}", s1.raw);
    // Nothing was written outside --out (the working directory holds only `out`).
    assert_eq!(dir_entries(tmp.path()), vec!["out".to_string()]);
}

#[test]
fn quiet_and_no_frames() {
    let tmp = TempDir::new("quiet_and_no_frames");
    let out = tmp.join("out");
    let run = furrow_in(
        tmp.path(),
        &[
            "simulate",
            "--duration",
            "0.05",
            "--no-frames",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    run.assert_success();
    assert!(run.stderr.is_empty(), "--quiet printed: {run}");
    assert!(
        run.stdout.is_empty(),
        "simulate prints nothing on stdout: {run}"
    );
    let stats = check_output(&out, false, 0.05);
    assert_eq!(dir_entries(&out), vec!["stats.jsonl".to_string()]);
    assert_eq!(stats.len(), 2);
}

/// A small block of Newtonian fluid resting on a plane, from a scene file.
const BLOCK_SCENE: &str = r#"
[simulation]
duration = 0.02
frame_interval = 0.01
max_dt = 0.005

[[materials]]
name = "syrup"
model = "newtonian"
mu = 2.0          # Pa·s
density = 1200.0  # kg/m³

[[shapes]]
kind = "block"
material = "syrup"
min = [-0.005, -0.005, 0.0]
max = [0.005, 0.005, 0.004]
cells = [4, 4, 2]

[[solids]]
name = "floor"
shape = "plane"
normal = [0.0, 0.0, 1.0]
"#;

#[test]
fn newtonian_block_scene_file() {
    let tmp = TempDir::new("newtonian_block_scene_file");
    let scene = tmp.write("block.toml", BLOCK_SCENE);
    let out = tmp.join("out");
    let run = simulate(&tmp, &scene, &out);
    run.assert_success();
    assert!(run.stderr.contains("block.toml"), "{run}");
    let stats = check_output(&out, true, 0.02);
    assert_eq!(stats.len(), 3, "frames at 0, 0.01, 0.02 s");
    let s0 = &stats[0];
    // A 4×4×2 lattice: 5·5·3 nodes, 6 Kuhn tets per cube.
    assert_eq!(s0.uint("particles"), 75);
    assert_eq!(s0.uint("tets"), 4 * 4 * 2 * 6);
    // 1 cm × 1 cm × 4 mm of ρ = 1200 kg/m³.
    let volume = 0.01 * 0.01 * 0.004;
    assert!(close(s0.num("volume"), volume, 1e-9), "{}", s0.raw);
    assert!(close(s0.num("mass"), 1200.0 * volume, 1e-12), "{}", s0.raw);
    // The lattice corners are the particle positions of frame 0.
    let vtk = parse_vtk(
        &std::fs::read_to_string(out.join("frame_00000.vtk")).unwrap(),
        "frame_00000.vtk",
    );
    let (lo, hi) = vtk
        .points
        .iter()
        .fold(([f64::MAX; 3], [f64::MIN; 3]), |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
            )
        });
    for a in 0..3 {
        assert!(close(lo[a], [-0.005, -0.005, 0.0][a], 1e-12) || lo[a].abs() < 1e-15);
        assert!(close(hi[a], [0.005, 0.005, 0.004][a], 1e-12));
    }
    // The floor holds the fluid: nothing sinks through z = 0 by more than a sliver.
    let last = stats.len() - 1;
    let vtk = parse_vtk(
        &std::fs::read_to_string(out.join(format!("frame_{last:05}.vtk"))).unwrap(),
        "last frame",
    );
    let zmin = vtk.points.iter().map(|p| p[2]).fold(f64::MAX, f64::min);
    // Newtonian: every particle carries μ = 2 Pa·s once the rheology stage has run.
    let mu = vtk.scalar("viscosity");
    assert!(mu.iter().all(|&m| m == 2.0), "viscosities {mu:?}");
    assert!(zmin > -1e-4, "fluid fell through the floor: z_min = {zmin}");
}

/// Every shape kind in one scene, with presets and a model override, over a sphere and a box.
const MIXED_SCENE: &str = r#"
[simulation]
duration = 0.01
frame_interval = 0.005
max_dt = 0.0025
gravity = [0.0, 0.0, -9.81]

[[materials]]
name = "honey"
preset = "honey"

[[materials]]
name = "paint"
preset = "brush-paint"

[[materials]]
name = "mayo"
model = "bingham"
mu0 = 1000.0
mu_inf = 1.0
gamma_c = 1.0
q = 2.0
density = 920.0

[[shapes]]
kind = "ball"
material = "honey"
center = [0.0, 0.0, 0.02]
radius = 0.004
cells = 4

[[shapes]]
kind = "dome"
material = "paint"
center = [0.03, 0.0, 0.0]
radius = 0.004
cells = 4

[[shapes]]
kind = "sheet"
material = "mayo"
origin = [-0.03, -0.005, 0.01]
u = [0.01, 0.0, 0.0]
v = [0.0, 0.01, 0.0]
cells = [3, 2]
thickness = 0.001

[[shapes]]
kind = "filament"
material = "honey"
points = [[0.0, 0.03, 0.01], [0.01, 0.03, 0.01], [0.01, 0.04, 0.01]]
cells = 5
thickness = 0.001

[[solids]]
name = "canvas"
shape = "plane"

[[solids]]
name = "pebble"
shape = "sphere"
radius = 0.002
position = [0.0, 0.0, 0.01]

[[solids]]
name = "brick"
shape = "box"
half_extents = [0.002, 0.002, 0.002]
position = [0.05, 0.05, 0.002]
"#;

#[test]
fn every_shape_kind_in_one_scene() {
    let tmp = TempDir::new("every_shape_kind_in_one_scene");
    let scene = tmp.write("mixed.toml", MIXED_SCENE);
    let out = tmp.join("out");
    let run = simulate(&tmp, &scene, &out);
    run.assert_success();
    assert!(!run.stderr.contains("warning"), "unexpected warning: {run}");
    let stats = check_output(&out, true, 0.01);
    let s0 = &stats[0];
    // Sheet: 3×2 quads, 2 triangles each; filament: 5 segments.
    assert_eq!(s0.uint("triangles"), 12, "{}", s0.raw);
    assert_eq!(s0.uint("segments"), 5, "{}", s0.raw);
    assert!(s0.uint("tets") > 0);
    // Ball and dome tets, sheet (4·3 nodes) and filament (6 nodes) particles.
    assert!(s0.uint("particles") > 12 + 6);
}

#[test]
fn duration_flag_overrides_scene() {
    let tmp = TempDir::new("duration_flag_overrides_scene");
    let scene = tmp.write("block.toml", BLOCK_SCENE);
    let out = tmp.join("out");
    furrow_in(
        tmp.path(),
        &[
            "simulate",
            scene.to_str().unwrap(),
            "--duration",
            "0.005",
            "--no-frames",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    )
    .assert_success();
    // 0.005 s with frames every 0.01 s: the initial frame and one (short) final frame.
    let stats = check_output(&out, false, 0.005);
    assert_eq!(stats.len(), 2);
}

/// A remeshed scene: the demo glob with `[remesh]`, 0.1 s. Mass stays exact through the
/// remeshing (`mass_error`), the stats count the operations, and every frame after the first
/// has a `parents_NNNNN.json` with one entry per particle, indices into the previous frame's
/// particles and weights summing to 1.
#[test]
fn remeshed_scene_writes_parents_and_stays_exact() {
    let tmp = TempDir::new("remeshed_scene_writes_parents_and_stays_exact");
    let demo = include_str!("../../assets/scenes/demo.toml")
        .replace("duration = 0.5 ", "duration = 0.1 ")
        .replace("[[solids]]", "[remesh]\n\n[[solids]]");
    let scene = tmp.write("remeshed.toml", &demo);
    let out = tmp.join("out");
    let run = simulate(&tmp, &scene, &out);
    run.assert_success();
    let stats = read_stats(&out.join("stats.jsonl"));
    assert_eq!(stats.len(), 3, "frames at 0, 0.05, 0.1 s");
    let mut splits = 0;
    for (f, s) in stats.iter().enumerate() {
        assert!(s.num("mass_error") <= 1e-12, "{}", s.raw);
        splits += s.json["remesh"]["splits"].as_u64().expect("remesh.splits");
        if f == 0 {
            assert!(!out.join("parents_00000.json").exists());
            continue;
        }
        let text = std::fs::read_to_string(out.join(format!("parents_{f:05}.json"))).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).expect("parents file is JSON");
        let parents = v["parents"].as_array().expect("parents array");
        assert_eq!(
            parents.len() as u64,
            s.uint("particles"),
            "one entry per particle"
        );
        let prev = stats[f - 1].uint("particles");
        assert_eq!(v["previous_particles"].as_u64(), Some(prev));
        for p in parents {
            if let Some(i) = p.as_u64() {
                assert!(i < prev);
            } else {
                let pairs = p.as_array().expect("an index or a list of pairs");
                let sum: f64 = pairs.iter().map(|q| q[1].as_f64().unwrap()).sum();
                assert!(pairs.iter().all(|q| q[0].as_u64().unwrap() < prev));
                assert!((sum - 1.0).abs() < 1e-12, "weights sum to {sum}");
            }
        }
    }
    assert!(splits > 0, "the spreading glob was remeshed");
}
