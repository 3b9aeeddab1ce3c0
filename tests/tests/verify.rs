//! `furrow verify` end to end: the JSON report and case selection.

use furrow_tests::{TempDir, dir_entries, furrow_in};

#[test]
fn quick_json_rest_case() {
    let tmp = TempDir::new("quick_json_rest_case");
    let run = furrow_in(
        tmp.path(),
        &["verify", "--quick", "--json", "--case", "rest"],
        &[],
    );
    run.assert_success();
    let v: serde_json::Value = serde_json::from_str(&run.stdout)
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}):\n{run}"));
    let results = v.as_array().unwrap_or_else(|| panic!("not an array: {v}"));
    assert!(!results.is_empty(), "no results");
    for r in results {
        let o = r
            .as_object()
            .unwrap_or_else(|| panic!("not an object: {r}"));
        let mut keys: Vec<&str> = o.keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            ["case", "detail", "error", "passed", "tolerance"],
            "{r}"
        );
        let case = o["case"].as_str().expect("case is a string");
        assert!(
            case == "rest" || case.starts_with("rest/"),
            "--case rest ran {case}"
        );
        let (error, tolerance) = (
            o["error"].as_f64().expect("error is a number"),
            o["tolerance"].as_f64().expect("tolerance is a number"),
        );
        assert!(o["detail"].as_str().is_some_and(|d| !d.is_empty()), "{r}");
        // Exit code 0 means every case passed, and passed means error ≤ tolerance.
        assert_eq!(o["passed"].as_bool(), Some(true), "{r}");
        assert!(error <= tolerance, "{r}");
        assert!(tolerance > 0.0, "{r}");
    }
    assert!(dir_entries(tmp.path()).is_empty(), "verify wrote files");
}

#[test]
fn table_output_of_a_case() {
    let tmp = TempDir::new("table_output_of_a_case");
    let run = furrow_in(tmp.path(), &["verify", "--quick", "--case", "rest"], &[]);
    run.assert_success();
    assert!(run.stdout.contains("case"), "{run}");
    assert!(run.stdout.contains("rest"), "{run}");
    assert!(run.stdout.contains(" 0 failed"), "{run}");
}

#[test]
fn unknown_case_lists_the_known_ones() {
    let tmp = TempDir::new("unknown_case_lists_the_known_ones");
    let run = furrow_in(tmp.path(), &["verify", "--case", "no-such-case"], &[]);
    run.assert_failure();
    run.assert_stderr_contains(&["no-such-case"]);
    let known: Vec<&str> = furrow_brushes::verify::registry().map(|c| c.name).collect();
    assert!(
        known.len() >= 20,
        "the registry lists {} cases",
        known.len()
    );
    run.assert_stderr_contains(&known);
    assert!(run.stdout.is_empty(), "{run}");
}
