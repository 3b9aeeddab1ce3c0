//! Closed-form verification cases (`furrow verify`, docs/verification.md). Each case builds its
//! own small scene, runs it, and measures an error against a tolerance; `quick` variants run
//! in the cargo test suite, so CI enforces them.

pub mod common;
pub mod film;
pub mod friction;
pub mod friction_hold;
pub mod heat;
pub mod huppert;
pub mod pour_codims;
pub mod profile;
pub mod remesh_invariants;
pub mod remesh_soak;
pub mod rest;
pub mod smooth_field;
pub mod trouton;

use serde::Serialize;

/// The outcome of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseResult {
    /// Case name.
    pub case: String,
    /// Whether `error ≤ tolerance` (and every sub-check held).
    pub passed: bool,
    /// The measured error (the case's own metric, documented in `detail`).
    pub error: f64,
    /// The tolerance it is compared with.
    pub tolerance: f64,
    /// What was measured, with the figures.
    pub detail: String,
}

impl CaseResult {
    /// A result that passes when `error ≤ tolerance`.
    pub fn new(case: &str, error: f64, tolerance: f64, detail: String) -> Self {
        CaseResult {
            case: case.to_string(),
            passed: error.is_finite() && error <= tolerance,
            error,
            tolerance,
            detail,
        }
    }

    /// A case that could not run (a step failed): it fails with the message.
    pub fn failed(case: &str, tolerance: f64, message: String) -> Self {
        CaseResult {
            case: case.to_string(),
            passed: false,
            error: f64::INFINITY,
            tolerance,
            detail: message,
        }
    }
}

/// A verification case: its name and how to run it.
pub struct Case {
    /// The name `--case` selects.
    pub name: &'static str,
    /// Runs it (`quick` = the small variant used by the test suite).
    pub run: fn(bool) -> Vec<CaseResult>,
}

/// The simulator's cases, in the order `furrow verify` runs them (the brushes' follow, in
/// `furrow_brushes::verify::registry`).
pub const CASES: &[Case] = &[
    Case {
        name: "heat-tet",
        run: heat::heat_tet,
    },
    Case {
        name: "heat-sheet",
        run: heat::heat_sheet,
    },
    Case {
        name: "heat-filament",
        run: heat::heat_filament,
    },
    Case {
        name: "trouton-filament",
        run: trouton::trouton_filament,
    },
    Case {
        name: "trouton-sheet",
        run: trouton::trouton_sheet,
    },
    Case {
        name: "film-newtonian",
        run: film::film_newtonian,
    },
    Case {
        name: "film-carreau",
        run: film::film_carreau,
    },
    Case {
        name: "film-bingham",
        run: film::film_bingham,
    },
    Case {
        name: "film-slip",
        run: film::film_slip,
    },
    Case {
        name: "rest",
        run: rest::rest,
    },
    Case {
        name: "huppert",
        run: huppert::huppert,
    },
    Case {
        name: "huppert-remeshed",
        run: huppert::huppert_remeshed,
    },
    Case {
        name: "conservation",
        run: rest::conservation,
    },
    Case {
        name: "remesh-invariants",
        run: remesh_invariants::case,
    },
    Case {
        name: "remesh-soak",
        run: remesh_soak::case,
    },
    Case {
        name: "pour-codims",
        run: pour_codims::case,
    },
    Case {
        name: "friction-slide-stick",
        run: friction::case,
    },
    Case {
        name: "friction-hold",
        run: friction_hold::case,
    },
];
