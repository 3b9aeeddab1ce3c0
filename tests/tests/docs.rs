//! `docs/scene-format.md` against the binary: its example scenes run, its rejected example is
//! rejected, and it documents every key and preset the parser knows.

use furrow_tests::{TempDir, dir_entries, furrow_in, read_stats, simulate, workspace_root};

fn doc() -> String {
    let p = workspace_root().join("docs").join("scene-format.md");
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

/// The ```toml blocks of the document.
fn toml_blocks(doc: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur: Option<String> = None;
    for line in doc.lines() {
        match (&mut cur, line.trim_start()) {
            (None, l) if l.starts_with("```toml") => cur = Some(String::new()),
            (Some(_), l) if l.starts_with("```") => out.push(cur.take().unwrap()),
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            (None, _) => {}
        }
    }
    assert!(cur.is_none(), "unterminated code block");
    out
}

/// Whether a block is a whole scene (it has a `[simulation]` table).
fn is_scene(block: &str) -> bool {
    block.lines().any(|l| l.trim() == "[simulation]")
}

#[test]
fn complete_example_runs() {
    let doc = doc();
    let scenes: Vec<String> = toml_blocks(&doc)
        .into_iter()
        .filter(|b| is_scene(b))
        .collect();
    assert!(!scenes.is_empty(), "the document has no complete example");
    for (k, text) in scenes.iter().enumerate() {
        let tmp = TempDir::new(&format!("complete_example_runs_{k}"));
        let scene = tmp.write("example.toml", text);
        let out = tmp.join("out");
        let run = furrow_in(
            tmp.path(),
            &[
                "simulate",
                scene.to_str().unwrap(),
                "--no-frames",
                "--out",
                out.to_str().unwrap(),
            ],
            &[],
        );
        run.assert_success();
        assert!(!run.stderr.contains("warning"), "example {k} warns: {run}");
        let stats = read_stats(&out.join("stats.jsonl"));
        assert!(stats.len() >= 2, "{stats:?}");
        // The counts its comments promise: a 4×4 sheet and an 8-segment filament.
        if text.contains("32 triangles") {
            assert_eq!(stats[0].uint("triangles"), 32, "{}", stats[0].raw);
        }
        if text.contains("8 segments") {
            assert_eq!(stats[0].uint("segments"), 8, "{}", stats[0].raw);
        }
    }
}

#[test]
fn rejected_example_is_rejected() {
    let doc = doc();
    let block = toml_blocks(&doc)
        .into_iter()
        .find(|b| b.contains("rejected"))
        .expect("the misprinted brush-paint example");
    let text = format!(
        "[simulation]\nduration = 0.01\n\n{block}\n[[shapes]]\nkind = \"ball\"\n\
         material = \"paint\"\ncenter = [0.0, 0.0, 0.01]\nradius = 0.004\ncells = 4\n"
    );
    let tmp = TempDir::new("rejected_example_is_rejected");
    let scene = tmp.write("scene.toml", &text);
    let out = tmp.join("out");
    let run = simulate(&tmp, &scene, &out);
    run.assert_failure();
    run.assert_stderr_contains(&["materials[0]", "negative viscosity above shear rate 0.017"]);
    assert!(dir_entries(&out).is_empty());
}

/// The keys a table accepts, from the parser's own "unknown field" message.
fn accepted_keys(tmp: &TempDir, name: &str, text: &str) -> Vec<String> {
    let scene = tmp.write(&format!("{name}.toml"), text);
    let run = furrow_in(
        tmp.path(),
        &["simulate", scene.to_str().unwrap(), "--out", "out"],
        &[],
    );
    run.assert_failure();
    let list = run
        .stderr
        .split("expected one of ")
        .nth(1)
        .unwrap_or_else(|| panic!("no key list for {name}: {run}"));
    let keys: Vec<String> = list
        .lines()
        .next()
        .unwrap_or("")
        .split(", ")
        .map(|k| k.trim().trim_matches('`').to_string())
        .collect();
    assert!(keys.len() > 2, "{name}: {keys:?}");
    keys
}

#[test]
fn every_key_is_documented() {
    let doc = doc();
    let tmp = TempDir::new("every_key_is_documented");
    let min = "[simulation]\nduration = 1\n";
    for (table, text) in [
        ("top", format!("zzz = 1\n{min}")),
        ("simulation", format!("{min}zzz = 1\n")),
        ("materials", format!("{min}[[materials]]\nzzz = 1\n")),
        ("shapes", format!("{min}[[shapes]]\nzzz = 1\n")),
        ("solids", format!("{min}[[solids]]\nzzz = 1\n")),
    ] {
        for key in accepted_keys(&tmp, table, &text) {
            let documented = if table == "top" {
                doc.contains(&format!("[{key}]")) || doc.contains(&format!("[[{key}]]"))
            } else {
                doc.contains(&format!("`{key}`")) || doc.contains(&format!("`{key}`,"))
            };
            assert!(documented, "[{table}] key `{key}` is not documented");
        }
    }
}

#[test]
fn every_preset_is_documented_and_valid() {
    let doc = doc();
    let tmp = TempDir::new("every_preset_is_documented_and_valid");
    let scene = |preset: &str| {
        format!(
            "[simulation]\nduration = 0.005\n[[materials]]\nname = \"m\"\npreset = \"{preset}\"\n\
             [[shapes]]\nkind = \"ball\"\nmaterial = \"m\"\ncenter = [0.0, 0.0, 0.01]\n\
             radius = 0.004\ncells = 4\n"
        )
    };
    let p = tmp.write("unknown.toml", &scene("no-such-preset"));
    let run = furrow_in(tmp.path(), &["simulate", p.to_str().unwrap()], &[]);
    run.assert_failure();
    let known: Vec<String> = run
        .stderr
        .split("known: ")
        .nth(1)
        .unwrap_or_else(|| panic!("no preset list: {run}"))
        .trim()
        .split(", ")
        .map(str::to_string)
        .collect();
    assert_eq!(known.len(), 7, "{known:?}");
    for name in &known {
        assert!(
            doc.contains(&format!("| `{name}` |")),
            "preset {name} is not in the documented tables"
        );
        let p = tmp.write(&format!("{name}.toml"), &scene(name));
        let out = tmp.join(format!("out-{name}"));
        let run = furrow_in(
            tmp.path(),
            &[
                "simulate",
                p.to_str().unwrap(),
                "--no-frames",
                "--out",
                out.to_str().unwrap(),
            ],
            &[],
        );
        run.assert_success();
        assert!(
            !run.stderr.contains("warning"),
            "preset {name} warns: {run}"
        );
    }
}
