//! `furrow simulate` is deterministic: the same run twice, and with 1 or 2 rayon threads, gives
//! byte-identical VTK frames and identical `stats.jsonl` apart from wall-clock `stage_seconds`.

use std::path::{Path, PathBuf};

use furrow_tests::{TempDir, dir_entries, furrow_in, read_stats};

/// Runs the demo for 0.05 s into `tmp/<name>` with the given environment.
fn demo(tmp: &TempDir, name: &str, envs: &[(&str, &str)]) -> PathBuf {
    let out = tmp.join(name);
    furrow_in(
        tmp.path(),
        &[
            "simulate",
            "--duration",
            "0.05",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
        envs,
    )
    .assert_success();
    out
}

/// Panics unless `a` and `b` hold the same frames and statistics.
fn same_output(a: &Path, b: &Path, what: &str) {
    let (ea, eb) = (dir_entries(a), dir_entries(b));
    assert_eq!(ea, eb, "{what}: different files");
    let vtks: Vec<&String> = ea.iter().filter(|e| e.ends_with(".vtk")).collect();
    assert!(vtks.len() >= 2, "{what}: expected frames, got {ea:?}");
    for f in vtks {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        if x != y {
            let line = x
                .split(|&c| c == b'\n')
                .zip(y.split(|&c| c == b'\n'))
                .position(|(p, q)| p != q)
                .map_or(0, |k| k + 1);
            panic!("{what}: {f} differs (first at line {line})");
        }
    }
    let (sa, sb) = (
        read_stats(&a.join("stats.jsonl")),
        read_stats(&b.join("stats.jsonl")),
    );
    assert_eq!(sa.len(), sb.len(), "{what}: stats line count");
    for (k, (x, y)) in sa.iter().zip(&sb).enumerate() {
        let (x, y) = (x.without_wall_clock(), y.without_wall_clock());
        assert!(!x.contains("stage_seconds"));
        assert_eq!(x, y, "{what}: stats line {k} differs");
    }
}

#[test]
fn repeated_runs_are_identical() {
    let tmp = TempDir::new("repeated_runs_are_identical");
    let a = demo(&tmp, "a", &[]);
    let b = demo(&tmp, "b", &[]);
    same_output(&a, &b, "two default runs");
}

#[test]
fn thread_count_does_not_change_results() {
    let tmp = TempDir::new("thread_count_does_not_change_results");
    let one = demo(&tmp, "one", &[("RAYON_NUM_THREADS", "1")]);
    let two = demo(&tmp, "two", &[("RAYON_NUM_THREADS", "2")]);
    let four = demo(&tmp, "four", &[("RAYON_NUM_THREADS", "4")]);
    same_output(&one, &two, "RAYON_NUM_THREADS=1 vs 2");
    same_output(&one, &four, "RAYON_NUM_THREADS=1 vs 4");
}
