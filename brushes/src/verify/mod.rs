//! Verification cases of the brush fibers, in the form of furrow-core's cases
//! ([`furrow_core::verify::Case`], [`furrow_core::verify::CaseResult`]), and the one
//! registry of every case ([`registry`]: core's, then the brushes'), which `furrow verify`,
//! the quick cargo tests (`brushes/tests/verify_quick.rs`, one test per case) and the
//! command-line tests all iterate over. What each case checks: `docs/verification.md`.
//!
//! * `fiber-deflection` ([`deflection`]): static cantilever sag under gravity against
//!   w L⁴ / (8 E I), with the discrete convergence at N = 10, 20, 40.
//! * `fiber-energy` ([`energy`], [`drag`]): energy conservation to the integrator's order
//!   (θ = ½ and θ = 1), monotone loss with damping, and every brush preset dragged over the
//!   canvas at up to 1 m/s with Δt = 1 ms without blowing up.
//! * `furrow-profile` ([`furrow`]): a flat brush dragged through a uniform layer leaves
//!   troughs under its fibers and ridges beside them; mass exact, volume drift ≤ 0.5 %.
//! * `stress-sessions` ([`stress`]): seeded random painting sessions (spiking pressures,
//!   pens up to 1 m/s, repeated sample times, reloads, layers, brush changes) replay to the
//!   end with mass exact and volume drift ≤ 0.5 %.

pub mod deflection;
pub mod drag;
pub mod energy;
pub mod furrow;
pub mod stress;

use furrow_core::verify::{Case, CaseResult};

/// Every verification case, in the order `furrow verify` runs them: the simulator's
/// ([`furrow_core::verify::CASES`]), then the brushes' ([`CASES`]).
pub fn registry() -> impl Iterator<Item = &'static Case> {
    furrow_core::verify::CASES.iter().chain(CASES)
}

/// Runs the named case of the [`registry`] (or every case when `None`); `quick` selects
/// the small variants. An unknown name is an error that lists the known ones.
pub fn run(name: Option<&str>, quick: bool) -> Result<Vec<CaseResult>, String> {
    match name {
        None => Ok(registry().flat_map(|c| (c.run)(quick)).collect()),
        Some(n) => registry()
            .find(|c| c.name == n)
            .map(|c| (c.run)(quick))
            .ok_or_else(|| {
                format!(
                    "unknown case '{n}'; known cases: {}",
                    registry().map(|c| c.name).collect::<Vec<_>>().join(", ")
                )
            }),
    }
}

/// The brush cases, in the order they run.
pub const CASES: &[Case] = &[
    Case {
        name: "fiber-deflection",
        run: deflection::fiber_deflection,
    },
    Case {
        name: "fiber-energy",
        run: energy::fiber_energy,
    },
    Case {
        name: "furrow-profile",
        run: furrow::furrow_profile,
    },
    Case {
        name: "stress-sessions",
        run: stress::stress_sessions,
    },
];
