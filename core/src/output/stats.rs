//! Per-frame statistics (one JSON object per line of `stats.jsonl`).

use std::collections::BTreeMap;

use serde::Serialize;

use crate::step::Simulation;

/// The statistics of one output frame.
#[derive(Clone, Debug, Serialize)]
pub struct FrameStats {
    /// Frame number (0 = initial state).
    pub frame: usize,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken so far.
    pub steps: u64,
    /// Particle count.
    pub particles: usize,
    /// Tet count.
    pub tets: usize,
    /// Free triangle count.
    pub triangles: usize,
    /// Free segment count.
    pub segments: usize,
    /// Droplet (isolated particle) count.
    pub points: usize,
    /// Total mass (kg).
    pub mass: f64,
    /// Mass the sources have emitted so far (kg).
    pub emitted_mass: f64,
    /// |mass − (initial mass + emitted)| / (initial mass + emitted): 0 up to rounding, since
    /// remeshing and emission move mass exactly.
    pub mass_error: f64,
    /// Remeshing operations since the previous frame.
    pub remesh: crate::mesh::RemeshReport,
    /// Total control volume Σ W_n (m³).
    pub volume: f64,
    /// The volume the mass should occupy, Σ m/ρ (m³); `volume` drifts from it only by the
    /// discretisation (compression the projection has not removed, remeshing).
    pub mass_volume: f64,
    /// Kinetic energy (J).
    pub kinetic_energy: f64,
    /// Wall-clock seconds per stage since the previous frame.
    pub stage_seconds: BTreeMap<String, f64>,
    /// Linear-solver iterations per stage since the previous frame (summed).
    pub solver_iterations: BTreeMap<String, usize>,
    /// Largest relative residual ‖b − Ax‖/‖b‖ any solve of each stage ended with since the
    /// previous frame.
    pub solver_residuals: BTreeMap<String, f64>,
    /// The distribution of Δt since the start and the rule that bound each step.
    pub dt: crate::step::DtSummary,
}

impl FrameStats {
    /// Collects statistics and resets the simulation's per-frame stage and solver counters.
    pub fn collect(sim: &mut Simulation, frame: usize, volume: f64) -> FrameStats {
        let (particles, tets, triangles, segments, points) =
            sim.complex.counts(&sim.topology().incidence);
        let stage_seconds = std::mem::take(&mut sim.stage_times)
            .entries
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect();
        let mut solver_iterations = BTreeMap::new();
        let mut solver_residuals: BTreeMap<String, f64> = BTreeMap::new();
        for r in std::mem::take(&mut sim.solve_stats).solves {
            *solver_iterations.entry(r.stage.to_string()).or_insert(0) += r.iterations;
            let e = solver_residuals.entry(r.stage.to_string()).or_insert(0.0);
            *e = e.max(r.relative_residual);
        }
        FrameStats {
            frame,
            time: sim.time,
            steps: sim.step_index,
            particles,
            tets,
            triangles,
            segments,
            points,
            mass: sim.complex.particles.total_mass(),
            emitted_mass: sim.emitted_mass,
            mass_error: {
                let expect = sim.initial_mass + sim.emitted_mass;
                (sim.complex.particles.total_mass() - expect).abs() / expect.max(f64::MIN_POSITIVE)
            },
            remesh: sim.take_remesh_report(),
            volume,
            mass_volume: {
                let p = &sim.complex.particles;
                p.mass.iter().zip(&p.density).map(|(m, r)| m / r).sum()
            },
            kinetic_energy: sim.complex.particles.kinetic_energy(),
            stage_seconds,
            solver_iterations,
            solver_residuals,
            dt: sim.dt_log.summary(),
        }
    }
}
