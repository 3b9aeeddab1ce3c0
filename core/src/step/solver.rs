//! The linear-solve front end shared by every stage: PCG (warm-started, preconditioned) or the
//! direct faer Cholesky path, with failures turned into errors that name the step and stage.

use super::{Simulation, SolverPath, StepError};
use crate::solve::{DirectSolver, PcgSolver, SolveReport, SymmetricCsr};

/// What the solves keep from one step to the next: warm starts, preconditioners kept for
/// reuse and direct factorizations.
#[derive(Default)]
pub struct SolveCaches {
    /// The last pressure solution (the next solve's first guess).
    pub(super) warm_pressure: Vec<f64>,
    /// The last viscosity solutions.
    pub(super) warm: super::viscosity::WarmStarts,
    /// Direct factorizations, per stage.
    pub(super) direct: DirectCache,
    /// Preconditioners kept for reuse, per stage: (stage, preconditioner, times reused).
    pub(super) preconditioners: Vec<(&'static str, crate::solve::SharedPreconditioner, u32)>,
}

/// One cached direct factorization per stage (their sparsity patterns differ), so the
/// symbolic factorization is reused while the topology holds.
#[derive(Default)]
pub struct DirectCache {
    solvers: Vec<(&'static str, DirectSolver)>,
}

enum Kind<'a> {
    Iterative(PcgSolver<'a>),
    Direct(DirectSolver),
}

/// A solver bound to one matrix for one stage; solves any number of right-hand sides.
pub struct Solver<'a> {
    kind: Kind<'a>,
    /// The matrix and settings, to rebuild a fresh preconditioner when a reused one fails.
    a: &'a SymmetricCsr,
    settings: crate::solve::SolveSettings,
    /// Whether the preconditioner was reused from an earlier step's matrix.
    reused: bool,
    /// A preconditioner built fresh after a reused one failed, for the stage's cache.
    rebuilt: Option<crate::solve::SharedPreconditioner>,
    stage: &'static str,
    step: u64,
    time: f64,
}

impl<'a> Solver<'a> {
    /// Prepares the preconditioner (iterative) or the factorization (direct) for `a`.
    /// `absolute_tolerance` is a residual floor (m³/s for pressure) below which the solve has
    /// converged whatever ‖b‖ is: the right-hand side's own rounding level, so a system whose
    /// right-hand side is pure rounding noise is not chased into it.
    pub fn new(
        sim: &mut Simulation,
        a: &'a SymmetricCsr,
        stage: &'static str,
        absolute_tolerance: f64,
    ) -> Result<Self, StepError> {
        let (step, time) = (sim.step_index, sim.time);
        let err = |cause| StepError::Solve {
            step,
            time,
            stage,
            cause,
        };
        let mut settings = sim.settings.solver;
        settings.absolute_tolerance = settings.absolute_tolerance.max(absolute_tolerance);
        let mut reused = false;
        let kind = match sim.settings.solver_path {
            SolverPath::Iterative => {
                let reuse = sim.settings.preconditioner_reuse;
                let cached = sim.caches.preconditioners.iter().position(|c| c.0 == stage);
                let pcg = match cached {
                    Some(k)
                        if sim.caches.preconditioners[k].2 < reuse
                            && sim.caches.preconditioners[k].1.matches(a) =>
                    {
                        sim.caches.preconditioners[k].2 += 1;
                        reused = true;
                        PcgSolver::with_shared(a, settings, &sim.caches.preconditioners[k].1)
                            .map_err(err)?
                    }
                    _ => {
                        let pcg = PcgSolver::new(a, settings).map_err(err)?;
                        if reuse > 0 {
                            if let Some(k) = cached {
                                sim.caches.preconditioners.swap_remove(k);
                            }
                            sim.caches.preconditioners.push((stage, pcg.share(), 0));
                        }
                        pcg
                    }
                };
                Kind::Iterative(pcg)
            }
            SolverPath::Direct => {
                let pos = sim.caches.direct.solvers.iter().position(|s| s.0 == stage);
                let mut d = match pos {
                    Some(k) => sim.caches.direct.solvers.swap_remove(k).1,
                    None => DirectSolver::new(),
                };
                d.factor(a).map_err(err)?;
                Kind::Direct(d)
            }
        };
        Ok(Solver {
            kind,
            a,
            settings,
            reused,
            rebuilt: None,
            stage,
            step,
            time,
        })
    }

    /// Solves `A x = b`, warm-started from the `x` passed in (iterative path). A solve that
    /// fails with a preconditioner reused from an earlier step is retried once, from the
    /// same start, with one built for this matrix (the pattern matched but the values had
    /// moved too far: measured, a brush pressing a dab made the pressure CG diverge to a
    /// residual of 3e4 with the stale one and converge with a fresh one).
    pub fn solve(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveReport, StepError> {
        let start = self.reused.then(|| x.to_vec());
        let mut r = match &self.kind {
            Kind::Iterative(s) => s.solve(b, x),
            Kind::Direct(d) => d.solve(b, x),
        };
        if let (Err(_), Some(start)) = (&r, start) {
            let fresh =
                PcgSolver::new(self.a, self.settings).map_err(|cause| StepError::Solve {
                    step: self.step,
                    time: self.time,
                    stage: self.stage,
                    cause,
                })?;
            x.copy_from_slice(&start);
            r = fresh.solve(b, x);
            self.rebuilt = Some(fresh.share());
            self.kind = Kind::Iterative(fresh);
            self.reused = false;
        }
        r.map_err(|cause| StepError::Solve {
            step: self.step,
            time: self.time,
            stage: self.stage,
            cause,
        })
    }

    /// Cost of one preconditioner application in matvecs (0 for the direct path).
    pub fn preconditioner_cost(&self) -> f64 {
        match &self.kind {
            Kind::Iterative(s) => s.preconditioner_cost(),
            Kind::Direct(_) => 0.0,
        }
    }

    /// Returns a direct factorization to the cache for reuse next step.
    pub fn finish(self, sim: &mut Simulation) {
        if let Some(p) = self.rebuilt
            && let Some(k) = sim
                .caches
                .preconditioners
                .iter()
                .position(|c| c.0 == self.stage)
        {
            sim.caches.preconditioners[k] = (self.stage, p, 0);
        }
        if let Kind::Direct(d) = self.kind {
            sim.caches.direct.solvers.push((self.stage, d));
        }
    }
}
