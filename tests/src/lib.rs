//! Helpers for the end-to-end tests of the `furrow` command (`tests/tests/*.rs`).
//!
//! # Which binary is tested
//!
//! `env!("CARGO_BIN_EXE_furrow")` only exists in tests of the package that defines the binary
//! (`furrow-app`), and a bin-only package cannot be a dependency, so [`furrow_bin`] finds the
//! executable itself:
//!
//! 1. `FURROW_BIN`, if set (it must name an existing file);
//! 2. otherwise the most recently modified of `furrow` in `target/release` and `target/debug`
//!    of the workspace, and in the profile directory that holds the running test executable
//!    (which follows `CARGO_TARGET_DIR`).
//!
//! If none exists the tests **fail** and say to run `cargo build --release -p furrow-app`.
//! `cargo test --workspace` does not (re)build `target/<profile>/furrow` by itself (it only
//! builds the bin's unit-test harness), so a binary older than its sources would silently test
//! old code: when cargo's dep-info file (`furrow.d`) sits next to the binary, every source it
//! lists must exist and be no newer than the binary, or the tests fail and say to rebuild.
//! `FURROW_ALLOW_STALE=1` turns that failure into a warning.

use std::ffi::OsStr;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant, SystemTime};

/// The longest a single `furrow` invocation may run before the test fails.
pub const RUN_TIMEOUT: Duration = Duration::from_secs(300);

/// The workspace root (the parent of this crate's directory).
pub fn workspace_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .map(Path::to_path_buf)
        .unwrap_or(here)
        .canonicalize()
        .expect("workspace root")
}

fn exe_name() -> String {
    format!("furrow{}", std::env::consts::EXE_SUFFIX)
}

fn modified(p: &Path) -> Option<SystemTime> {
    std::fs::metadata(p).ok()?.modified().ok()
}

/// Candidate locations of the built binary, most recently modified first.
fn candidates() -> Vec<PathBuf> {
    let mut dirs = vec![
        workspace_root().join("target").join("release"),
        workspace_root().join("target").join("debug"),
    ];
    // The running test is target/<profile>/deps/<test>-<hash>; its profile directory
    // follows CARGO_TARGET_DIR and custom profiles.
    if let Ok(exe) = std::env::current_exe()
        && let Some(profile_dir) = exe.parent().and_then(Path::parent)
    {
        dirs.push(profile_dir.to_path_buf());
    }
    let mut found: Vec<(SystemTime, PathBuf)> = Vec::new();
    for d in dirs {
        let p = d.join(exe_name());
        if let (true, Some(t)) = (p.is_file(), modified(&p)) {
            let canon = p.canonicalize().unwrap_or(p);
            if !found.iter().any(|(_, q)| *q == canon) {
                found.push((t, canon));
            }
        }
    }
    found.sort_by_key(|f| std::cmp::Reverse(f.0));
    found.into_iter().map(|(_, p)| p).collect()
}

/// Splits the first rule of a make-style dep-info file into its prerequisites.
fn dep_info_sources(text: &str) -> Vec<PathBuf> {
    let line = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    // "target: a b c" — the target itself may contain escaped spaces, so split at ": ".
    let Some(idx) = line
        .find(": ")
        .or_else(|| line.strip_suffix(':').map(|s| s.len()))
    else {
        return Vec::new();
    };
    let deps = &line[(idx + 1).min(line.len())..];
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = deps.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek().is_some_and(|n| *n == ' ' || *n == '\\') => {
                cur.push(chars.next().unwrap_or(' '));
            }
            c if c.is_whitespace() => {
                if !cur.is_empty() {
                    out.push(PathBuf::from(std::mem::take(&mut cur)));
                }
            }
            c => cur.push(c),
        }
    }
    if !cur.is_empty() {
        out.push(PathBuf::from(cur));
    }
    out
}

/// Problems that make `bin` older than its sources, per its `furrow.d` (empty if none, or if
/// there is no dep-info file).
pub fn staleness(bin: &Path) -> Vec<String> {
    let dep_info = bin.with_file_name("furrow.d");
    let (Ok(text), Some(built)) = (std::fs::read_to_string(&dep_info), modified(bin)) else {
        return Vec::new();
    };
    let root = workspace_root();
    let mut problems = Vec::new();
    for src in dep_info_sources(&text) {
        let src = if src.is_relative() {
            root.join(src)
        } else {
            src
        };
        match modified(&src) {
            None => problems.push(format!("{} no longer exists", src.display())),
            Some(t) if t > built => {
                problems.push(format!("{} is newer than the binary", src.display()))
            }
            Some(_) => {}
        }
    }
    problems
}

/// The `furrow` executable under test (see the crate docs). Panics with instructions when it
/// cannot be found or is stale.
pub fn furrow_bin() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let bin = match std::env::var_os("FURROW_BIN") {
            Some(p) => {
                let p = PathBuf::from(p);
                assert!(
                    p.is_file(),
                    "FURROW_BIN={} does not name an existing file",
                    p.display()
                );
                p
            }
            None => candidates().into_iter().next().unwrap_or_else(|| {
                panic!(
                    "\n\nthe `furrow` binary was not found in {}/target/{{release,debug}} (nor \
                     next to this test's profile directory).\nBuild it first:\n\n    cargo build \
                     --release -p furrow-app\n\nor point FURROW_BIN at it. (`cargo test` alone \
                     does not build target/<profile>/furrow.)\n",
                    workspace_root().display()
                )
            }),
        };
        let stale = staleness(&bin);
        if !stale.is_empty() {
            let msg = format!(
                "\n\nthe `furrow` binary {} is older than its sources:\n  {}\nRebuild it:\n\n    \
                 cargo build --release -p furrow-app   (or without --release for target/debug)\n\n\
                 (set FURROW_ALLOW_STALE=1 to test it anyway.)\n",
                bin.display(),
                stale.join("\n  ")
            );
            if std::env::var_os("FURROW_ALLOW_STALE").is_some_and(|v| v != "0") {
                eprintln!("warning: {msg}");
            } else {
                panic!("{msg}");
            }
        }
        eprintln!("furrow-tests: testing {}", bin.display());
        bin
    })
}

/// A scratch directory under the system temp dir, unique per process and test name, removed
/// when dropped.
pub struct TempDir {
    path: PathBuf,
}

impl TempDir {
    /// Creates (fresh) `<tmp>/furrow-tests-<pid>-<name>`.
    pub fn new(name: &str) -> TempDir {
        let safe: String = name
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect();
        let path = std::env::temp_dir().join(format!("furrow-tests-{}-{safe}", std::process::id()));
        if path.exists() {
            std::fs::remove_dir_all(&path).expect("remove old temp dir");
        }
        std::fs::create_dir_all(&path).expect("create temp dir");
        TempDir { path }
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `self.path().join(rel)`.
    pub fn join(&self, rel: impl AsRef<Path>) -> PathBuf {
        self.path.join(rel)
    }

    /// Writes a file in the directory and returns its path.
    pub fn write(&self, rel: &str, text: &str) -> PathBuf {
        let p = self.join(rel);
        std::fs::write(&p, text).expect("write temp file");
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// The outcome of one `furrow` invocation.
#[derive(Debug)]
pub struct Run {
    /// What was run (for messages).
    pub command: String,
    /// Exit status.
    pub status: ExitStatus,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

impl Run {
    /// Panics with the whole output unless the command exited 0.
    pub fn assert_success(&self) -> &Run {
        assert!(self.status.success(), "`{}` failed:\n{self}", self.command);
        self
    }

    /// Panics unless the command exited non-zero (and was not killed by a signal).
    pub fn assert_failure(&self) -> &Run {
        assert!(
            self.status.code().is_some_and(|c| c != 0),
            "`{}` should have failed with a non-zero exit code:\n{self}",
            self.command
        );
        self
    }

    /// Panics unless stderr contains every one of `needles`.
    pub fn assert_stderr_contains(&self, needles: &[&str]) -> &Run {
        for n in needles {
            assert!(
                self.stderr.contains(n),
                "stderr of `{}` should mention {n:?}:\n{self}",
                self.command
            );
        }
        self
    }
}

impl std::fmt::Display for Run {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "status: {}\n--- stdout ---\n{}\n--- stderr ---\n{}",
            self.status, self.stdout, self.stderr
        )
    }
}

fn drain(mut r: impl Read + Send + 'static) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut buf = Vec::new();
        let _ = r.read_to_end(&mut buf);
        String::from_utf8_lossy(&buf).into_owned()
    })
}

/// `furrow simulate SCENE --out OUT`, run in the temp dir, with no extra environment.
pub fn simulate(tmp: &TempDir, scene: &Path, out: &Path) -> Run {
    furrow_in(
        tmp.path(),
        &[
            OsStr::new("simulate"),
            scene.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
        &[],
    )
}

/// Runs `furrow args...` in `cwd` with extra environment variables, failing the test if it
/// runs longer than [`RUN_TIMEOUT`].
pub fn furrow_in<S: AsRef<OsStr>>(cwd: &Path, args: &[S], envs: &[(&str, &str)]) -> Run {
    let bin = furrow_bin();
    let command = std::iter::once("furrow".to_string())
        .chain(
            args.iter()
                .map(|a| a.as_ref().to_string_lossy().into_owned()),
        )
        .collect::<Vec<_>>()
        .join(" ");
    let mut cmd = Command::new(bin);
    cmd.args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in envs {
        cmd.env(k, v);
    }
    let mut child = cmd
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", bin.display()));
    let out = drain(child.stdout.take().expect("stdout"));
    let err = drain(child.stderr.take().expect("stderr"));
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait for furrow") {
            break s;
        }
        if start.elapsed() > RUN_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("`{command}` ran longer than {RUN_TIMEOUT:?}; killed");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Run {
        command,
        status,
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
    }
}

/// Names of the entries of a directory (sorted); empty if it does not exist.
pub fn dir_entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// One line of `stats.jsonl`: its text and its parsed object.
#[derive(Clone, Debug)]
pub struct StatsLine {
    /// The raw line (without the newline).
    pub raw: String,
    /// The parsed JSON object.
    pub json: serde_json::Map<String, serde_json::Value>,
}

impl StatsLine {
    /// An unsigned integer field.
    pub fn uint(&self, key: &str) -> u64 {
        self.json
            .get(key)
            .and_then(serde_json::Value::as_u64)
            .unwrap_or_else(|| panic!("stats field {key} is not an unsigned integer: {}", self.raw))
    }

    /// A number field.
    pub fn num(&self, key: &str) -> f64 {
        self.json
            .get(key)
            .and_then(serde_json::Value::as_f64)
            .unwrap_or_else(|| panic!("stats field {key} is not a number: {}", self.raw))
    }

    /// The literal text of a top-level scalar field, as written (for bit-exact comparisons
    /// that do not depend on the JSON parser's float rounding).
    pub fn raw_field(&self, key: &str) -> &str {
        let pat = format!("\"{key}\":");
        let start = self
            .raw
            .find(&pat)
            .unwrap_or_else(|| panic!("no {key} in {}", self.raw))
            + pat.len();
        let rest = &self.raw[start..];
        let end = rest.find([',', '}']).unwrap_or(rest.len());
        rest[..end].trim()
    }

    /// The raw line without the `"stage_seconds":{...}` member (wall-clock times).
    pub fn without_wall_clock(&self) -> String {
        remove_object_member(&self.raw, "stage_seconds")
    }
}

/// Removes `"key":{...}` (a flat object member) and one adjacent comma from a JSON line.
pub fn remove_object_member(line: &str, key: &str) -> String {
    let pat = format!("\"{key}\":{{");
    let Some(start) = line.find(&pat) else {
        panic!("no object member {key} in {line}");
    };
    let close = line[start..]
        .find('}')
        .unwrap_or_else(|| panic!("unterminated {key} in {line}"))
        + start
        + 1;
    let (mut a, mut b) = (start, close);
    if line[b..].starts_with(',') {
        b += 1;
    } else if line[..a].ends_with(',') {
        a -= 1;
    }
    format!("{}{}", &line[..a], &line[b..])
}

/// Reads and parses `stats.jsonl`: every line must be a JSON object.
pub fn read_stats(path: &Path) -> Vec<StatsLine> {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    assert!(
        text.ends_with('\n'),
        "{} does not end with a newline",
        path.display()
    );
    text.lines()
        .enumerate()
        .map(|(k, raw)| {
            let v: serde_json::Value = serde_json::from_str(raw).unwrap_or_else(|e| {
                panic!("{} line {}: not JSON ({e}): {raw}", path.display(), k + 1)
            });
            let serde_json::Value::Object(json) = v else {
                panic!(
                    "{} line {}: not a JSON object: {raw}",
                    path.display(),
                    k + 1
                );
            };
            StatsLine {
                raw: raw.to_string(),
                json,
            }
        })
        .collect()
}

/// The parts of a legacy-VTK unstructured grid the tests check.
#[derive(Clone, Debug, Default)]
pub struct Vtk {
    /// `POINTS n`.
    pub points: Vec<[f64; 3]>,
    /// Cells as index lists.
    pub cells: Vec<Vec<usize>>,
    /// `CELL_TYPES`.
    pub cell_types: Vec<u8>,
    /// `POINT_DATA n` scalar fields by name.
    pub point_scalars: Vec<(String, Vec<f64>)>,
    /// `VECTORS velocity`.
    pub velocity: Vec<[f64; 3]>,
    /// `SCALARS codimension_color float 3` (one RGB per cell).
    pub cell_colors: Vec<[f64; 3]>,
}

impl Vtk {
    /// A point scalar by name.
    pub fn scalar(&self, name: &str) -> &[f64] {
        self.point_scalars
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
            .unwrap_or_else(|| panic!("no point scalar {name}"))
    }

    /// How many cells have VTK type `ty` (10 tet, 5 triangle, 3 line, 1 vertex).
    pub fn count_type(&self, ty: u8) -> usize {
        self.cell_types.iter().filter(|&&t| t == ty).count()
    }
}

/// Parses (and checks the structure of) an ASCII legacy-VTK unstructured grid as furrow writes
/// it. Panics with `name` and the line on any inconsistency.
pub fn parse_vtk(text: &str, name: &str) -> Vtk {
    let mut lines = text.lines().enumerate().peekable();
    let mut next = |what: &str| -> (usize, &str) {
        lines
            .next()
            .map(|(k, l)| (k + 1, l))
            .unwrap_or_else(|| panic!("{name}: file ends while reading {what}"))
    };
    let (_, l) = next("header");
    assert!(
        l.starts_with("# vtk DataFile Version"),
        "{name}: first line is {l:?}"
    );
    next("title");
    let (_, l) = next("format");
    assert_eq!(l, "ASCII", "{name}: format line");
    let (_, l) = next("dataset");
    assert_eq!(l, "DATASET UNSTRUCTURED_GRID", "{name}: dataset line");
    let header = |l: &str, k: usize, key: &str| -> Vec<String> {
        let w: Vec<String> = l.split_whitespace().map(str::to_string).collect();
        assert!(
            w.first().is_some_and(|f| f == key),
            "{name} line {k}: expected {key}, got {l:?}"
        );
        w
    };
    let count = |w: &[String], k: usize| -> usize {
        w.get(1)
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("{name} line {k}: bad count in {w:?}"))
    };
    let floats = |l: &str, k: usize, n: usize| -> Vec<f64> {
        let v: Vec<f64> = l
            .split_whitespace()
            .map(|s| {
                s.parse::<f64>()
                    .unwrap_or_else(|e| panic!("{name} line {k}: {s:?}: {e}"))
            })
            .collect();
        assert_eq!(v.len(), n, "{name} line {k}: expected {n} numbers: {l:?}");
        assert!(
            v.iter().all(|x| x.is_finite()),
            "{name} line {k}: non-finite {l:?}"
        );
        v
    };
    let mut vtk = Vtk::default();
    let (k, l) = next("POINTS");
    let w = header(l, k, "POINTS");
    let n = count(&w, k);
    assert_eq!(
        w.get(2).map(String::as_str),
        Some("double"),
        "{name} line {k}"
    );
    for _ in 0..n {
        let (k, l) = next("point coordinates");
        let v = floats(l, k, 3);
        vtk.points.push([v[0], v[1], v[2]]);
    }
    let (k, l) = next("CELLS");
    let w = header(l, k, "CELLS");
    let m = count(&w, k);
    let size: usize = w
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{name} line {k}: bad CELLS size"));
    let mut total = 0;
    for _ in 0..m {
        let (k, l) = next("cells");
        let v: Vec<usize> = l
            .split_whitespace()
            .map(|s| s.parse().unwrap_or_else(|e| panic!("{name} line {k}: {e}")))
            .collect();
        assert!(
            !v.is_empty() && v[0] == v.len() - 1,
            "{name} line {k}: cell {l:?}"
        );
        assert!(
            v[1..].iter().all(|&i| i < n),
            "{name} line {k}: index out of range (n = {n}): {l:?}"
        );
        total += v.len();
        vtk.cells.push(v[1..].to_vec());
    }
    assert_eq!(total, size, "{name}: CELLS size");
    let (k, l) = next("CELL_TYPES");
    let w = header(l, k, "CELL_TYPES");
    assert_eq!(count(&w, k), m, "{name} line {k}: CELL_TYPES count");
    for c in 0..m {
        let (k, l) = next("cell types");
        let t: u8 = l
            .trim()
            .parse()
            .unwrap_or_else(|e| panic!("{name} line {k}: {e}"));
        let expect = match vtk.cells[c].len() {
            4 => 10,
            3 => 5,
            2 => 3,
            1 => 1,
            other => panic!("{name}: cell {c} has {other} vertices"),
        };
        assert_eq!(t, expect, "{name} line {k}: type of cell {c}");
        vtk.cell_types.push(t);
    }
    // CELL_DATA (one int per cell), then POINT_DATA.
    let (k, l) = next("CELL_DATA");
    let w = header(l, k, "CELL_DATA");
    assert_eq!(count(&w, k), m, "{name} line {k}: CELL_DATA count");
    let mut in_point_data = false;
    while let Some((k0, l)) = lines.next() {
        let k = k0 + 1;
        let w: Vec<&str> = l.split_whitespace().collect();
        match w.first().copied() {
            Some("POINT_DATA") => {
                assert_eq!(
                    w.get(1).and_then(|s| s.parse::<usize>().ok()),
                    Some(n),
                    "{name} line {k}: POINT_DATA count"
                );
                in_point_data = true;
            }
            Some("SCALARS") => {
                let field = w.get(1).unwrap_or(&"").to_string();
                let components: usize = w.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
                let (_, lut) = lines.next().expect("LOOKUP_TABLE");
                assert!(lut.starts_with("LOOKUP_TABLE"), "{name} line {}", k + 1);
                let len = if in_point_data { n } else { m };
                let mut vals = Vec::with_capacity(len);
                for c in 0..len {
                    let (k1, l) = lines
                        .next()
                        .unwrap_or_else(|| panic!("{name}: {field} ends early"));
                    let v = floats(l, k1 + 1, components);
                    if field == "codimension_color" {
                        assert!(
                            !in_point_data,
                            "{name} line {k}: cell colours in POINT_DATA"
                        );
                        // Green tets, blue triangles, red segments, white droplets.
                        let expect = match vtk.cell_types[c] {
                            10 => [0.0, 1.0, 0.0],
                            5 => [0.0, 0.0, 1.0],
                            3 => [1.0, 0.0, 0.0],
                            _ => [1.0, 1.0, 1.0],
                        };
                        assert_eq!(
                            [v[0], v[1], v[2]],
                            expect,
                            "{name} line {}: colour of cell {c}",
                            k1 + 1
                        );
                        vtk.cell_colors.push([v[0], v[1], v[2]]);
                    } else {
                        vals.push(v[0]);
                    }
                }
                if in_point_data {
                    vtk.point_scalars.push((field, vals));
                }
            }
            Some("VECTORS") => {
                assert!(in_point_data, "{name} line {k}: VECTORS before POINT_DATA");
                for _ in 0..n {
                    let (k1, l) = lines
                        .next()
                        .unwrap_or_else(|| panic!("{name}: VECTORS end early"));
                    let v = floats(l, k1 + 1, 3);
                    if w.get(1) == Some(&"velocity") {
                        vtk.velocity.push([v[0], v[1], v[2]]);
                    }
                }
            }
            None => {}
            Some(other) => panic!("{name} line {k}: unexpected {other:?}"),
        }
    }
    assert!(in_point_data, "{name}: no POINT_DATA");
    vtk
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dep_info_parsing() {
        let d = "/t/furrow: /a/b.rs /c\\ d/e.rs\n\n/a/b.rs:\n";
        assert_eq!(
            dep_info_sources(d),
            vec![PathBuf::from("/a/b.rs"), PathBuf::from("/c d/e.rs")]
        );
        assert!(dep_info_sources("").is_empty());
    }

    #[test]
    fn remove_member() {
        let l = r#"{"a":1,"stage_seconds":{"x":0.1,"y":2},"b":{}}"#;
        assert_eq!(
            remove_object_member(l, "stage_seconds"),
            r#"{"a":1,"b":{}}"#
        );
        let l = r#"{"a":1,"stage_seconds":{}}"#;
        assert_eq!(remove_object_member(l, "stage_seconds"), r#"{"a":1}"#);
    }

    #[test]
    fn raw_fields() {
        let s = StatsLine {
            raw: r#"{"frame":0,"mass":0.002187500000000001,"x":{}}"#.into(),
            json: Default::default(),
        };
        assert_eq!(s.raw_field("mass"), "0.002187500000000001");
        assert_eq!(s.raw_field("frame"), "0");
    }
}
