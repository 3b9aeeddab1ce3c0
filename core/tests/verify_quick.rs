//! The quick variants of every `furrow verify` case, one test each, so CI enforces the
//! closed-form tolerances (VERIFICATION.md). Each assertion prints the measured figures.

use furrow_core::verify::{self, CaseResult};

fn check(case: &str) {
    check_results(case, |_| true);
}

/// Checks the results of `case` whose name `keep` accepts (the rest are printed only).
fn check_results(case: &str, keep: fn(&str) -> bool) {
    let results: Vec<CaseResult> = verify::run(Some(case), true).expect("case exists");
    assert!(!results.is_empty(), "case {case} produced no result");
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
        if !r.passed && keep(&r.case) {
            failures.push(format!(
                "{}: error {:e} > tolerance {:e}: {}",
                r.case, r.error, r.tolerance, r.detail
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn heat_tet() {
    check("heat-tet");
}

#[test]
fn heat_sheet() {
    check("heat-sheet");
}

#[test]
fn heat_filament() {
    check("heat-filament");
}

#[test]
fn trouton_filament() {
    check("trouton-filament");
}

#[test]
fn trouton_sheet() {
    check("trouton-sheet");
}

#[test]
fn film_newtonian() {
    check("film-newtonian");
}

#[test]
fn film_carreau() {
    check("film-carreau");
}

#[test]
fn film_slip() {
    check("film-slip");
}

#[test]
fn film_bingham() {
    check("film-bingham");
}

#[test]
fn rest() {
    check("rest");
}

#[test]
fn conservation() {
    check("conservation");
}

#[test]
fn remesh_invariants() {
    check("remesh-invariants");
}

#[test]
fn remesh_soak() {
    check("remesh-soak");
}

#[test]
fn pour_codims() {
    check("pour-codims");
}

#[test]
fn friction_slide_stick() {
    check("friction-slide-stick");
}

#[test]
fn huppert() {
    check("huppert");
}

#[test]
fn huppert_remeshed() {
    check("huppert-remeshed");
}

#[test]
fn every_case_has_a_test() {
    let tested = [
        "heat-tet",
        "heat-sheet",
        "heat-filament",
        "trouton-filament",
        "trouton-sheet",
        "film-newtonian",
        "film-carreau",
        "film-bingham",
        "film-slip",
        "rest",
        "huppert",
        "huppert-remeshed",
        "conservation",
        "remesh-invariants",
        "remesh-soak",
        "pour-codims",
        "friction-slide-stick",
    ];
    for c in verify::CASES {
        assert!(
            tested.contains(&c.name),
            "verify case '{}' has no quick test in verify_quick.rs",
            c.name
        );
    }
}
