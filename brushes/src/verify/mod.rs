//! Verification cases of the brush fibers, in the form of furrow-core's cases
//! ([`furrow_core::verify::Case`], [`furrow_core::verify::CaseResult`]), for `furrow verify` to list beside
//! core's. `quick` variants run in the cargo test suite.
//!
//! * `fiber-deflection` ([`deflection`]): static cantilever sag under gravity against
//!   w L⁴ / (8 E I), with the discrete convergence at N = 10, 20, 40.
//! * `fiber-energy` ([`energy`], [`drag`]): energy conservation to the integrator's order
//!   (θ = ½ and θ = 1), monotone loss with damping, and every brush preset dragged over the
//!   canvas at up to 1 m/s with Δt = 1 ms without blowing up.
//! * `furrow-profile` ([`furrow`]): a flat brush dragged through a uniform layer leaves
//!   troughs under its fibers and ridges beside them; mass exact, volume drift ≤ 0.5 %.

pub mod deflection;
pub mod drag;
pub mod energy;
pub mod furrow;

use furrow_core::verify::Case;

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
];
