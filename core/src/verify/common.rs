//! Shared set-up for verification cases.

use glam::DVec3;

use crate::complex::{Complex, Domain};
use crate::contact::{ContactSettings, Solid};
use crate::rheology::{Material, ViscosityLaw};
use crate::scene::build::ShapeAttributes;
use crate::solve::{PreconditionerKind, SolveSettings};
use crate::step::{Settings, Simulation};

/// Settings for a verification run: no gravity, pure FLIP (a closed form is measured
/// without the PIC blend's damping), tight solves with every preconditioner rebuilt every
/// step, no CFL limit but `max_dt`, friction clamped only far above any case's coefficient;
/// the rest as [`Settings::default`].
pub fn settings(max_dt: f64) -> Settings {
    Settings {
        gravity: DVec3::ZERO,
        cfl: 1e9,
        max_dt,
        flip: 1.0,
        solver: SolveSettings {
            relative_tolerance: 1e-10,
            max_iterations: 5000,
            preconditioner: PreconditionerKind::IncompleteCholesky,
            ..SolveSettings::default()
        },
        min_thickness: 1e-9,
        preconditioner_reuse: 0,
        contact: ContactSettings {
            margin: 0.0,
            mu_ref: 1.0,
            max_friction: 1e9,
        },
        ..Settings::default()
    }
}

/// A Newtonian material with density ρ, viscosity μ and conductivity κ.
pub fn newtonian(mu: f64, density: f64, conductivity: f64) -> Material {
    let mut m = Material::new("fluid", density, ViscosityLaw::Newtonian { mu });
    m.conductivity = conductivity;
    m
}

/// Particle attributes for material 0.
pub fn attr(density: f64, h: f64) -> ShapeAttributes {
    ShapeAttributes {
        material: 0,
        density,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: h,
    }
}

/// An empty complex in a domain.
pub fn complex(domain: Domain) -> Complex {
    Complex {
        domain,
        ..Default::default()
    }
}

/// Builds a simulation with one material and the given solids.
pub fn simulation(c: Complex, m: Material, solids: Vec<Solid>, s: Settings) -> Simulation {
    Simulation::new(c, vec![m], solids, s)
}

/// Least-squares slope and intercept of y against x.
pub fn fit_line(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// Observed orders of convergence between successive (h, error) pairs; returns the minimum.
pub fn observed_order(h: &[f64], err: &[f64]) -> f64 {
    h.windows(2)
        .zip(err.windows(2))
        .map(|(h, e)| (e[0] / e[1]).ln() / (h[0] / h[1]).ln())
        .fold(f64::INFINITY, f64::min)
}

/// Cost figures of one verification run (for `furrow bench`).
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct RunFigures {
    /// Time steps taken.
    pub steps: u64,
    /// Linear-solver iterations, all solves.
    pub iterations: usize,
    /// Matrix–vector-product equivalents, all solves.
    pub matvec_equivalents: f64,
    /// Wall-clock seconds of the stepping (reporting only; nothing in the simulation reads it).
    pub seconds: f64,
}

impl RunFigures {
    /// Adds up the solver records the simulation has collected so far.
    pub fn collect(sim: &Simulation, seconds: f64) -> Self {
        RunFigures {
            steps: sim.step_index,
            iterations: sim.solve_stats.solves.iter().map(|r| r.iterations).sum(),
            matvec_equivalents: sim
                .solve_stats
                .solves
                .iter()
                .map(|r| r.matvec_equivalents)
                .sum(),
            seconds,
        }
    }
}
