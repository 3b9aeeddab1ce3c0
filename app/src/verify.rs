//! `furrow verify`: closed-form cases with errors against tolerances.

use std::process::ExitCode;

use anyhow::Result;
use furrow_core::verify::{self, Case, CaseResult};

/// Every case: the simulator's (furrow-core) then the brushes' (furrow-brushes).
fn all_cases() -> Vec<&'static Case> {
    verify::CASES
        .iter()
        .chain(furrow_brushes::verify::CASES)
        .collect()
}

/// Runs the named case (or all).
fn run_cases(case: Option<&str>, quick: bool) -> Result<Vec<CaseResult>> {
    let cases = all_cases();
    match case {
        None => Ok(cases.iter().flat_map(|c| (c.run)(quick)).collect()),
        Some(n) => match cases.iter().find(|c| c.name == n) {
            Some(c) => Ok((c.run)(quick)),
            None => anyhow::bail!(
                "unknown case '{n}'; known cases: {}",
                cases.iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
            ),
        },
    }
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
