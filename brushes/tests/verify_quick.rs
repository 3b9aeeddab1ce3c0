//! The quick variant of every `furrow verify` case, one test each, so CI enforces the
//! closed-form tolerances (`docs/verification.md`). The cases come from the one registry
//! ([`furrow_brushes::verify::registry`]): a case added there is tested here with no other
//! change. Each test prints the measured figures and fails on any result that misses its
//! tolerance (or on a case that produced no result).
//!
//! A custom harness (libtest-mimic) so the tests are made from the registry at run time; it
//! takes the usual arguments (a name filter, `--list`, `--test-threads`).

use furrow_brushes::verify::registry;
use libtest_mimic::{Arguments, Failed, Trial};

fn check(case: &'static furrow_core::verify::Case) -> Result<(), Failed> {
    let results = (case.run)(true);
    if results.is_empty() {
        return Err(format!("case {} produced no result", case.name).into());
    }
    let mut failures = Vec::new();
    for r in &results {
        println!(
            "{:<32} {} error {:.4e} tolerance {:.4e}: {}",
            r.case,
            if r.passed { "pass" } else { "FAIL" },
            r.error,
            r.tolerance,
            r.detail
        );
        if !r.passed {
            failures.push(format!(
                "{}: error {:e} > tolerance {:e}: {}",
                r.case, r.error, r.tolerance, r.detail
            ));
        }
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n").into())
    }
}

fn main() {
    let args = Arguments::from_args();
    let trials = registry()
        .map(|case| Trial::test(case.name, move || check(case)))
        .collect();
    libtest_mimic::run(&args, trials).exit();
}
