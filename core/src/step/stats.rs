//! What a simulation reports: the error that stops a run, solve figures, stage times.

use crate::solve::{SolveError, SolveReport};

/// A failure that stops the run, naming the step and the stage.
#[derive(Debug, thiserror::Error)]
pub enum StepError {
    /// A linear solve failed.
    #[error("step {step} (t = {time:.6} s), stage '{stage}': {cause}")]
    Solve {
        step: u64,
        time: f64,
        stage: &'static str,
        cause: SolveError,
    },
    /// A degenerate or inverted element.
    #[error("step {step} (t = {time:.6} s), stage '{stage}': {what}")]
    Geometry {
        step: u64,
        time: f64,
        stage: &'static str,
        what: String,
    },
    /// The step asked of [`super::Simulation::advance`] is not positive and finite.
    #[error("step {step} (t = {time:.6} s): the time step Δt = {dt} s is not positive and finite")]
    TimeStep { step: u64, time: f64, dt: f64 },
    /// A NaN or infinity appeared.
    #[error(
        "step {step} (t = {time:.6} s), stage '{stage}': non-finite {what} at particle {particle}"
    )]
    NonFinite {
        step: u64,
        time: f64,
        stage: &'static str,
        what: &'static str,
        particle: usize,
    },
}

/// One linear solve's figures.
#[derive(Clone, Copy, Debug)]
pub struct SolveRecord {
    /// The stage that solved ("pressure", "viscosity", "heat").
    pub stage: &'static str,
    /// CG iterations (0 for the direct path).
    pub iterations: usize,
    /// True relative residual at exit.
    pub relative_residual: f64,
    /// Work in matrix–vector-product equivalents: products with A plus preconditioner
    /// applications weighted by their cost (0 for the direct path).
    pub matvec_equivalents: f64,
}

/// Linear-solve statistics, per solve, since the last reset.
#[derive(Clone, Debug, Default)]
pub struct SolveStats {
    /// Every solve, in order.
    pub solves: Vec<SolveRecord>,
}

impl SolveStats {
    pub(super) fn record(
        &mut self,
        stage: &'static str,
        r: &SolveReport,
        preconditioner_cost: f64,
    ) {
        self.solves.push(SolveRecord {
            stage,
            iterations: r.iterations,
            relative_residual: r.relative_residual,
            matvec_equivalents: r.matvecs as f64 + r.iterations as f64 * preconditioner_cost,
        });
    }
}

/// Wall-clock seconds spent in each stage, in the order stages first ran.
#[derive(Clone, Debug, Default)]
pub struct StageTimes {
    /// (stage, seconds).
    pub entries: Vec<(&'static str, f64)>,
}

impl StageTimes {
    /// Adds time to a stage.
    pub fn add(&mut self, stage: &'static str, seconds: f64) {
        if let Some(e) = self.entries.iter_mut().find(|e| e.0 == stage) {
            e.1 += seconds;
        } else {
            self.entries.push((stage, seconds));
        }
    }

    /// Total seconds.
    pub fn total(&self) -> f64 {
        self.entries.iter().map(|e| e.1).sum()
    }
}
