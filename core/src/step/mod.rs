//! The time step (paper §4, in order): advect; thickness; viscosity from shear rate; heat;
//! explicit forces (gravity, contact and friction); semi-implicit viscosity; pressure
//! projection. Each stage is timed; a stage the scene does not need is not built.
//!
//! Files by concern: [`settings`] (what a simulation is told, which stages it builds),
//! [`stats`] (errors, solve figures, stage times), [`cfl`] (the step the paint allows),
//! `remesh_stage` (topology changes), `contact_stage` and `fibers` (the contact pass and the
//! fiber coupling of stage 5), and one file per solve ([`viscosity`], [`pressure`],
//! [`heat`]).

mod cfl;
mod contact_stage;
pub mod dt_log;
mod fibers;
pub mod heat;
pub mod kinematics;
mod measure;
pub mod pressure;
mod remesh_stage;
pub use remesh_stage::MAX_TAKEN_FRACTION;
pub mod settings;
pub mod solver;
pub mod stats;
pub mod viscosity;

use std::time::Instant;

use crate::complex::mutation::Lineage;
use crate::complex::{Complex, DofMap, Incidence};
use crate::contact::{ContactState, Solid};
use crate::immersed::{Immersed, ImmersedReport};
use crate::mesh::RemeshReport;
use crate::rheology::Material;
use crate::solve::SolveError;
use crate::source::Source;

pub use cfl::INVERSION_GUARD;
pub use dt_log::{DtBound, DtLog, DtRule, DtSummary};
pub use measure::Frame;
pub use settings::{Settings, SolverPath, StagePlan};
pub use stats::{SolveRecord, SolveStats, StageTimes, StepError};

/// Topology-derived structures, rebuilt only when the topology changes.
#[derive(Clone, Debug, Default)]
pub struct Topology {
    /// Incidence lists.
    pub incidence: Incidence,
    /// DOF numbering.
    pub dofs: DofMap,
}

/// A running simulation.
pub struct Simulation {
    /// The particles and elements.
    pub complex: Complex,
    /// Material table (particles index it).
    pub materials: Vec<Material>,
    /// Kinematic solids.
    pub solids: Vec<Solid>,
    /// Settings.
    pub settings: Settings,
    /// The stages this scene builds.
    pub plan: StagePlan,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub step_index: u64,
    /// Cached per-particle viscosity μ (Pa·s) from the last step.
    pub viscosity: Vec<f64>,
    /// Cached per-particle shear rate γ̇ (1/s).
    pub shear_rate: Vec<f64>,
    /// Per-tet viscosity (Pa·s) from the tet's own P1 shear rate, used by the tet rows of
    /// the implicit viscosity solve.
    pub tet_viscosity: Vec<f64>,
    /// Contact state of each particle after the last step.
    pub contact: Vec<ContactState>,
    /// Wall-clock seconds per stage, accumulated since the last `take_stage_times`.
    pub stage_times: StageTimes,
    /// Solver statistics since the last `take_solve_stats`.
    pub solve_stats: SolveStats,
    /// Every step's Δt and the rule that bound it ([`Simulation::step`] logs its own; a
    /// caller that decides Δt and calls [`Simulation::advance`] logs its rule here).
    pub dt_log: DtLog,
    /// Fluid sources (emitters); they add particles and elements after advection.
    pub sources: Vec<Source>,
    /// Mass added since the start (kg): emitted by the sources, or placed with
    /// [`Simulation::add_material`].
    pub emitted_mass: f64,
    /// Mass at the start (kg).
    pub initial_mass: f64,
    /// Whether to keep [`Simulation::lineage`] (off by default: a long run that never takes
    /// it would accumulate ever larger ancestor sets).
    pub track_lineage: bool,
    /// Parents of every current particle in terms of the particles at the last
    /// [`Simulation::take_lineage`] (new source particles have no parents); kept only with
    /// `track_lineage`.
    pub lineage: Lineage,
    /// Remeshing operations since the last [`Simulation::take_remesh_report`].
    pub remesh_report: RemeshReport,
    /// Thin bodies (brush fibers) acting on the paint, if any.
    pub immersed: Option<Immersed>,
    topology: Topology,
    caches: solver::SolveCaches,
}

impl Simulation {
    /// Creates a simulation; the plan is derived from the materials, solids and complex.
    pub fn new(
        complex: Complex,
        materials: Vec<Material>,
        solids: Vec<Solid>,
        settings: Settings,
    ) -> Self {
        let plan = settings::plan_for(&complex, &materials, &solids, false, false);
        let n = complex.particles.len();
        let topology = Topology {
            incidence: Incidence::new(&complex),
            dofs: DofMap::default(),
        };
        let initial_mass = complex.particles.total_mass();
        let mut sim = Simulation {
            complex,
            materials,
            solids,
            settings,
            plan,
            time: 0.0,
            step_index: 0,
            viscosity: vec![0.0; n],
            shear_rate: vec![0.0; n],
            tet_viscosity: Vec::new(),
            contact: vec![ContactState::Free; n],
            stage_times: StageTimes::default(),
            solve_stats: SolveStats::default(),
            dt_log: DtLog::default(),
            sources: Vec::new(),
            emitted_mass: 0.0,
            initial_mass,
            track_lineage: false,
            lineage: Lineage::identity(n),
            remesh_report: RemeshReport::default(),
            immersed: None,
            topology,
            caches: solver::SolveCaches::default(),
        };
        sim.topology.dofs = DofMap::new(&sim.complex, &sim.topology.incidence);
        sim
    }

    /// The current topology structures.
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// Adds fluid sources; the stage plan then includes what their fluid needs.
    pub fn with_sources(mut self, sources: Vec<Source>) -> Self {
        self.sources = sources;
        self.replan();
        self
    }

    /// Re-derives the stage plan from the complex, materials, solids, sources and coupling.
    fn replan(&mut self) {
        self.plan = settings::plan_for(
            &self.complex,
            &self.materials,
            &self.solids,
            !self.sources.is_empty(),
            self.immersed.is_some(),
        );
    }

    /// Rebuilds incidence and DOFs after the topology changed, and sizes the per-particle
    /// caches to the particles (new ones neutral: μ = γ̇ = 0, free of contact).
    fn topology_changed(&mut self) {
        let n = self.complex.particles.len();
        self.viscosity.resize(n, 0.0);
        self.shear_rate.resize(n, 0.0);
        self.contact.resize(n, ContactState::Free);
        self.topology.incidence = Incidence::new(&self.complex);
        self.topology.dofs = DofMap::new(&self.complex, &self.topology.incidence);
    }

    /// Advances by one step of at most `dt_limit` seconds, as long as the paint allows
    /// ([`Simulation::cfl_dt`]); returns the Δt taken.
    pub fn step(&mut self, dt_limit: f64) -> Result<f64, StepError> {
        let bound = self.cfl_bound().min(DtBound::new(dt_limit, DtRule::End));
        self.advance(bound.dt)?;
        self.dt_log.push(bound.dt, bound.rule, false);
        Ok(bound.dt)
    }

    /// Advances by exactly `dt` seconds, whatever the CFL rule would allow: the caller has
    /// decided the step (a painting session's one Δt for paint and brush, or a fixed step
    /// from a file). `dt` must be positive and finite.
    pub fn advance(&mut self, dt: f64) -> Result<(), StepError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(StepError::TimeStep {
                step: self.step_index,
                time: self.time,
                dt,
            });
        }
        let mut clock = Instant::now();
        let mut lap = |times: &mut StageTimes, name: &'static str| {
            let now = Instant::now();
            times.add(name, (now - clock).as_secs_f64());
            clock = now;
        };

        // 1. Advect (explicit), move solids.
        let domain = self.complex.domain;
        for (x, v) in self
            .complex
            .particles
            .x
            .iter_mut()
            .zip(&self.complex.particles.v)
        {
            *x = domain.wrap(*x + dt * *v);
        }
        let t0 = self.time;
        self.time += dt;
        lap(&mut self.stage_times, "advect");

        // 1b. Sources and remeshing (topology changes here only).
        if self.settings.remesh.is_some() || !self.sources.is_empty() {
            self.remesh_stage(t0)?;
            lap(&mut self.stage_times, "remesh");
        }

        // 2. Thickness update on the fixed topology, then the shared operators.
        let mut frame = self.measure_at(if self.settings.remesh.is_some() {
            "advect and remesh"
        } else {
            "advect"
        })?;
        lap(&mut self.stage_times, "thickness");

        // 3. Viscosity from the shear rate of the current velocity.
        if self.plan.viscosity {
            viscosity::update_viscosity(self, &frame);
            lap(&mut self.stage_times, "rheology");
        }

        // 4. Heat.
        if self.plan.heat {
            heat::solve_heat(self, &frame, dt)?;
            lap(&mut self.stage_times, "heat");
        }

        // 5. Explicit forces: gravity, then contact and viscosity-scaled friction.
        let g = self.settings.gravity;
        for v in self.complex.particles.v.iter_mut() {
            *v += dt * g;
        }
        if self.plan.contact {
            let before = self.complex.particles.x.clone();
            self.resolve_contacts(dt);
            // Contact pushed penetrating particles out, which squashes their elements: the
            // solves must see the geometry as it now is, or the projection could not correct
            // the volume the push took until the next step.
            if before != self.complex.particles.x {
                frame = self.measure_at("contact")?;
            }
        }
        lap(&mut self.stage_times, "forces");

        // 5b. Fiber forces (immersed boundary, paper §7), after friction.
        let mut coupling = ImmersedReport::default();
        if self.plan.immersed {
            coupling.forces = self.immersed_forces(dt);
            lap(&mut self.stage_times, "fibers");
        }

        // 6. Semi-implicit viscosity.
        if self.plan.viscosity {
            viscosity::apply_viscosity(self, &frame, dt)?;
            lap(&mut self.stage_times, "viscosity");
        }

        // 7. Pressure projection.
        if self.plan.pressure {
            let target = self.fiber_target_divergence(dt);
            coupling.target_divergence = target.as_ref().map_or(0.0, |r| r.iter().sum());
            pressure::project_with_target(self, &frame, dt, target.as_deref())?;
            lap(&mut self.stage_times, "pressure");
        }

        // 8. Volume diffusion under fibers (paper §7).
        if self.plan.immersed {
            coupling.diffusion = self.fiber_volume_diffusion();
            lap(&mut self.stage_times, "volume diffusion");
            if let Some(im) = &mut self.immersed {
                im.last = coupling;
            }
        }

        self.check_finite("pressure")?;
        self.step_index += 1;
        Ok(())
    }

    /// The error for a system that could not be assembled (a non-finite coefficient).
    fn assembly_error(&self, stage: &'static str, cause: SolveError) -> StepError {
        StepError::Solve {
            step: self.step_index,
            time: self.time,
            stage,
            cause,
        }
    }

    fn check_finite(&self, stage: &'static str) -> Result<(), StepError> {
        let p = &self.complex.particles;
        for i in 0..p.len() {
            if !p.v[i].is_finite() || !p.x[i].is_finite() {
                return Err(StepError::NonFinite {
                    step: self.step_index,
                    time: self.time,
                    stage,
                    what: "velocity",
                    particle: i,
                });
            }
        }
        Ok(())
    }
}
