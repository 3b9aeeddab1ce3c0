//! `furrow verify`: closed-form cases with errors against tolerances.

use std::process::ExitCode;

use anyhow::Result;
use furrow_core::verify::CaseResult;

/// Runs the named case of the registry (or all).
fn run_cases(case: Option<&str>, quick: bool) -> Result<Vec<CaseResult>> {
    furrow_brushes::verify::run(case, quick).map_err(anyhow::Error::msg)
}

/// Runs the cases; exit code 1 if any fails.
pub fn run(quick: bool, json: bool, case: Option<&str>) -> Result<ExitCode> {
    let results = run_cases(case, quick)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&results)?);
    } else {
        println!(
            "{:<34} {:>6} {:>12} {:>12}  detail",
            "case", "result", "error", "tolerance"
        );
        for r in &results {
            println!(
                "{:<34} {:>6} {:>12.4e} {:>12.4e}  {}",
                r.case,
                if r.passed { "pass" } else { "FAIL" },
                r.error,
                r.tolerance,
                r.detail
            );
        }
        let failed = results.iter().filter(|r| !r.passed).count();
        println!("{} passed, {} failed", results.len() - failed, failed);
    }
    Ok(if results.iter().all(|r| r.passed) {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
