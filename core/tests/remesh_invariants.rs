//! The `remesh-invariants` property tests (quick variant): random complexes under random
//! smooth velocity fields, every remeshing operation checked for structure, incidence, mass
//! and momentum, every pass for lineage and Σ ρW = Σ m after the thickness update.

use furrow_core::verify::remesh_invariants;

#[test]
fn remesh_invariants_quick() {
    let results = remesh_invariants::case(true);
    assert!(!results.is_empty(), "remesh-invariants produced no result");
    let mut failures = Vec::new();
    for r in &results {
        println!(
            "{:<30} {} error {:.4e} tolerance {:.4e}: {}",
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
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
