//! The time step (paper §4, in order): advect; thickness; viscosity from shear rate; heat;
//! explicit forces (gravity, contact and friction); semi-implicit viscosity; pressure
//! projection. Each stage is timed; a stage the scene does not need is not built.

pub mod heat;
pub mod kinematics;
pub mod pressure;
pub mod solver;
pub mod state;
pub mod viscosity;

use std::time::Instant;

use glam::DVec3;

use crate::complex::mutation::{Lineage, Parents};
use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, ControlVolumes, DofMap, Incidence};
use crate::contact::{self, ContactSettings, Solid};
use crate::immersed::{Immersed, ImmersedReport, ImmersedSettings};
use crate::mesh::length_scale::LengthScaleRules;
use crate::mesh::{RemeshReport, RemeshSettings};
use crate::ops::gradient::GradientKind;
use crate::ops::{ParticleGradient, Transfer};
use crate::rheology::Material;
use crate::solve::{SolveError, SolveReport, SolveSettings};
use crate::source::Source;

pub use state::{ContactState, StageTimes};

/// Which stages a scene needs (decided once from the scene; a stage not needed is not built).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StagePlan {
    /// Viscosity update and semi-implicit viscosity solve (any material with μ > 0).
    pub viscosity: bool,
    /// Heat solve (any material with conductivity > 0).
    pub heat: bool,
    /// Contact with kinematic solids.
    pub contact: bool,
    /// Pressure projection (there are tets, sheets or filaments).
    pub pressure: bool,
    /// Fiber coupling: immersed-boundary forces, target divergence, volume diffusion
    /// (something immersed is attached, [`Simulation::with_immersed`]).
    pub immersed: bool,
}

/// Direct (faer Cholesky) or iterative (PCG) linear solves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverPath {
    /// Preconditioned CG, warm-started.
    Iterative,
    /// Sparse Cholesky (reference).
    Direct,
}

/// Time-integration and solver settings.
#[derive(Clone, Debug)]
pub struct Settings {
    /// Gravity (m/s²).
    pub gravity: DVec3,
    /// CFL number: Δt = cfl · min h / max |v|.
    pub cfl: f64,
    /// Largest Δt (s).
    pub max_dt: f64,
    /// FLIP fraction of the PIC/FLIP blend.
    pub flip: f64,
    /// Solver settings shared by every solve.
    pub solver: SolveSettings,
    /// Iterative or direct.
    pub solver_path: SolverPath,
    /// Smallest thickness λ the thickness update may produce (m).
    pub min_thickness: f64,
    /// Contact parameters.
    pub contact: ContactSettings,
    /// How many later steps may reuse a stage's preconditioner while its matrix keeps the
    /// same sparsity pattern (0 = rebuild every step). CG is exact with any fixed SPD
    /// preconditioner; a lagged one only costs iterations as the values drift.
    pub preconditioner_reuse: u32,
    /// Fraction of each tet particle's volume error (W_n − m/ρ) the projection removes per
    /// step (0 = off, 1 = all).
    pub volume_correction: f64,
    /// Adaptive remeshing after advection (paper §8); `None` keeps the topology fixed.
    pub remesh: Option<RemeshSettings>,
    /// Meshing length scale rules applied before each remesh (`None` keeps each particle's h).
    pub length_scale: Option<LengthScaleRules>,
}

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
    fn record(&mut self, stage: &'static str, r: &SolveReport, preconditioner_cost: f64) {
        self.solves.push(SolveRecord {
            stage,
            iterations: r.iterations,
            relative_residual: r.relative_residual,
            matvec_equivalents: r.matvecs as f64 + r.iterations as f64 * preconditioner_cost,
        });
    }
}

/// Topology-derived structures, rebuilt only when the topology changes.
#[derive(Clone, Debug, Default)]
pub struct Topology {
    /// Incidence lists.
    pub incidence: Incidence,
    /// DOF numbering.
    pub dofs: DofMap,
}

/// Everything the stages of one step share, measured after advection.
pub struct Frame {
    /// Element measures and gradients.
    pub geometry: ElementGeometry,
    /// Control volumes W_n and W_D.
    pub volumes: ControlVolumes,
    /// The zero-flux gradient G_N (particle rows).
    pub gn: ParticleGradient,
    /// The diffusion operator of the implicit solves (codim particle rows + tet rows).
    pub diffusion: ParticleGradient,
    /// DOF ↔ particle transfers.
    pub transfer: Transfer,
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
    warm_pressure: Vec<f64>,
    warm: viscosity::WarmStarts,
    direct: solver::DirectCache,
    /// Preconditioners kept for reuse, per stage: (stage, preconditioner, times reused).
    precond_cache: Vec<(&'static str, crate::solve::SharedPreconditioner, u32)>,
}

/// Fraction of a tet's smallest altitude its vertices may travel relative to each other in
/// one step when remeshing (see [`Simulation::cfl_dt`]).
pub const INVERSION_GUARD: f64 = 0.5;

/// Which stages a scene needs, from its materials, solids and elements.
fn plan_for(
    complex: &Complex,
    materials: &[Material],
    solids: &[Solid],
    has_sources: bool,
    immersed: bool,
) -> StagePlan {
    let mut used = vec![has_sources; materials.len()];
    for &m in &complex.particles.material {
        if let Some(x) = used.get_mut(m as usize) {
            *x = true;
        }
    }
    let any = |f: &dyn Fn(&Material) -> bool| materials.iter().zip(&used).any(|(m, &u)| u && f(m));
    let has_elements = has_sources
        || !complex.tets.is_empty()
        || !complex.tris.is_empty()
        || !complex.segs.is_empty();
    StagePlan {
        viscosity: has_elements
            && any(&|m| m.viscosity(0.0, 0.0) > 0.0 || m.viscosity(1e3, 0.0) > 0.0),
        heat: has_elements && any(&|m| m.conductivity > 0.0),
        contact: !solids.is_empty(),
        pressure: has_elements,
        immersed,
    }
}

impl Frame {
    /// The metric of the diffusion operator for a per-particle coefficient (μ or κ):
    /// `coef_i/(ρ_i W^codim_i)` on particle rows (W^codim = W − tet share) and
    /// `coef_t/(ρ_t V_t)` on tet rows, with coef_t and ρ_t the vertex means.
    /// `tet_coef`, when given, replaces the vertex mean on tet rows.
    pub fn diffusion_metric(
        &self,
        c: &Complex,
        coef: &[f64],
        tet_coef: Option<&[f64]>,
    ) -> Vec<f64> {
        let p = &c.particles;
        let cv = &self.volumes;
        let mut m: Vec<f64> = (0..p.len())
            .map(|i| {
                let w = cv.w[i] - cv.tet_share[i];
                if w > 0.0 {
                    coef[i] / (p.density[i] * w)
                } else {
                    0.0
                }
            })
            .collect();
        for (t, tet) in c.tets.iter().enumerate() {
            let k: f64 = match tet_coef {
                Some(tc) => tc[t],
                None => tet.iter().map(|&v| coef[v as usize]).sum::<f64>() / 4.0,
            };
            let rho: f64 = tet.iter().map(|&v| p.density[v as usize]).sum::<f64>() / 4.0;
            m.push(k / (rho * self.geometry.tet_vol[t]));
        }
        m
    }
}

impl Simulation {
    /// Creates a simulation; the plan is derived from the materials, solids and complex.
    pub fn new(
        complex: Complex,
        materials: Vec<Material>,
        solids: Vec<Solid>,
        settings: Settings,
    ) -> Self {
        let plan = plan_for(&complex, &materials, &solids, false, false);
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
            sources: Vec::new(),
            emitted_mass: 0.0,
            initial_mass,
            track_lineage: false,
            lineage: Lineage::identity(n),
            remesh_report: RemeshReport::default(),
            immersed: None,
            topology,
            warm_pressure: Vec::new(),
            warm: viscosity::WarmStarts::default(),
            direct: solver::DirectCache::default(),
            precond_cache: Vec::new(),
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
        self.plan = plan_for(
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

    /// Attaches the fiber coupling (paper §7): from now on each step applies the
    /// immersed-boundary forces of `immersed.capsules` (set them before every step), their
    /// target divergence in the projection and the volume diffusion under them.
    pub fn with_immersed(mut self, settings: ImmersedSettings) -> Self {
        self.immersed = Some(Immersed {
            settings,
            ..Immersed::default()
        });
        self.replan();
        self
    }

    /// Adds fluid from outside the time step (paint placed on the canvas between strokes):
    /// `add` may only append particles and elements. The new particles have no parents;
    /// caches, topology and the stage plan follow; the added mass is counted in
    /// [`Simulation::emitted_mass`]. An invalid result is an error and nothing is kept.
    pub fn add_material<R>(&mut self, add: impl FnOnce(&mut Complex) -> R) -> Result<R, StepError> {
        let n0 = self.complex.particles.len();
        let m0 = self.complex.particles.total_mass();
        let mut complex = self.complex.clone();
        let out = add(&mut complex);
        let appended = complex.particles.len() >= n0
            && complex.tets.starts_with(&self.complex.tets)
            && complex.tris.starts_with(&self.complex.tris)
            && complex.segs.starts_with(&self.complex.segs);
        let invalid = |what: String| StepError::Geometry {
            step: self.step_index,
            time: self.time,
            stage: "add material",
            what,
        };
        if !appended {
            return Err(invalid("added material changed existing elements".into()));
        }
        complex.validate().map_err(|e| invalid(e.to_string()))?;
        self.complex = complex;
        let n1 = self.complex.particles.len();
        self.emitted_mass += self.complex.particles.total_mass() - m0;
        if self.track_lineage {
            self.lineage
                .parents
                .extend((n0..n1).map(|_| Parents::Mixed(Vec::new())));
        }
        self.topology_changed();
        self.replan();
        Ok(out)
    }

    /// The lineage since the last call (and restarts it): every particle's parents among
    /// the particles of that earlier moment, for the post-process recolouring of paper §9.
    pub fn take_lineage(&mut self) -> Lineage {
        let n = self.complex.particles.len();
        std::mem::replace(&mut self.lineage, Lineage::identity(n))
    }

    /// The remeshing operations since the last call.
    pub fn take_remesh_report(&mut self) -> RemeshReport {
        std::mem::take(&mut self.remesh_report)
    }

    /// Stage 'remesh': sources emit, length scales follow the rules, one remeshing pass;
    /// then the per-particle caches follow the lineage and the topology is rebuilt.
    fn remesh_stage(&mut self, t0: f64) -> Result<(), StepError> {
        let mut changed = false;
        let n0 = self.complex.particles.len();
        for src in &mut self.sources {
            let rep = src.emit(&mut self.complex, t0, self.time);
            self.emitted_mass += rep.mass;
            changed |= rep.particles > 0 || rep.tets + rep.tris + rep.segs > 0;
        }
        let n1 = self.complex.particles.len();
        // New source particles have no parents; caches grow with neutral values.
        if self.track_lineage {
            self.lineage
                .parents
                .extend((n0..n1).map(|_| Parents::Mixed(Vec::new())));
        }
        self.viscosity.resize(n1, 0.0);
        self.shear_rate.resize(n1, 0.0);
        if let Some(mut rs) = self.settings.remesh {
            // A collapse's off-edge step moves a vertex along the surface normal, into or
            // off a solid it may rest on (see `RemeshSettings::collapse_off_edge`); the
            // volume give-back moves vertices without moving mass, which the projection's
            // volume correction then kicks (see `RemeshSettings::give_back_volume`).
            rs.collapse_off_edge &= self.solids.is_empty();
            rs.give_back_volume &= self.solids.is_empty();
            if let Some(rules) = &self.settings.length_scale {
                // The rules need the codimension of what the sources just added.
                if changed {
                    self.topology.incidence = Incidence::new(&self.complex);
                }
                rules.apply(
                    &mut self.complex,
                    &self.topology.incidence,
                    &self.solids,
                    self.time,
                );
            }
            let complex = std::mem::take(&mut self.complex);
            let (complex, lin, rep) = crate::mesh::remesh(complex, &rs);
            self.complex = complex;
            self.remesh_report += rep;
            if rep.changed() {
                changed = true;
                self.follow(&lin);
                // Sources keep joining to their newest layer only if remeshing left every
                // particle of it unmixed; otherwise they start a new piece.
                let mut map = vec![u32::MAX; n1];
                for (k, p) in lin.parents.iter().enumerate() {
                    if let Parents::Itself(i) = p {
                        map[*i as usize] = k as u32;
                    }
                }
                for src in &mut self.sources {
                    src.remap(&map);
                }
                if self.track_lineage {
                    self.lineage = lin.compose(&self.lineage);
                }
            }
        }
        if changed {
            self.topology_changed();
            if let Err(e) = self.complex.validate() {
                return Err(StepError::Geometry {
                    step: self.step_index,
                    time: self.time,
                    stage: "remesh",
                    what: e.to_string(),
                });
            }
        }
        Ok(())
    }

    /// Carries the per-particle caches through a remesh: mass-weighted blends of the
    /// parents' values; contact states restart free (the contact stage sets them).
    fn follow(&mut self, lin: &Lineage) {
        let blend = |old: &[f64]| -> Vec<f64> {
            lin.parents
                .iter()
                .map(|p| match p {
                    Parents::Itself(i) => old[*i as usize],
                    Parents::Mixed(v) => v.iter().map(|&(i, w)| w * old[i as usize]).sum(),
                })
                .collect()
        };
        self.viscosity = blend(&self.viscosity);
        self.shear_rate = blend(&self.shear_rate);
        self.contact = vec![ContactState::Free; lin.parents.len()];
    }

    /// Evaluates the rheology (shear rate and viscosity per particle) from the current
    /// velocities without stepping, so the initial state's output carries real viscosities.
    pub fn evaluate_rheology(&mut self) -> Result<(), StepError> {
        if self.plan.viscosity {
            let frame = self.measure()?;
            viscosity::update_viscosity(self, &frame);
        }
        Ok(())
    }

    /// Measures the complex at the current positions and updates thickness (a geometry
    /// error names the stage 'measure'). Public so tests and output can inspect the same
    /// quantities.
    pub fn measure(&mut self) -> Result<Frame, StepError> {
        self.measure_at("measure")
    }

    /// [`Simulation::measure`] naming `stage` in a geometry error (an element the stage
    /// before it left degenerate or inverted).
    fn measure_at(&mut self, stage: &'static str) -> Result<Frame, StepError> {
        let (geometry, volumes) = self.measure_volumes(stage)?;
        let inc = &self.topology.incidence;
        let dofs = &self.topology.dofs;
        let gn = ParticleGradient::new(GradientKind::Neumann, &self.complex, inc, &geometry, dofs);
        let diffusion =
            ParticleGradient::new(GradientKind::Diffusion, &self.complex, inc, &geometry, dofs);
        let transfer = Transfer::new(&self.complex, inc, &geometry, dofs, &volumes);
        Ok(Frame {
            geometry,
            volumes,
            gn,
            diffusion,
            transfer,
        })
    }

    /// The time step the CFL condition allows now: `cfl · h / max |v|`, capped by `max_dt`
    /// (which also bounds the first step of a body starting from rest).
    ///
    /// h is the shortest element edge (the smallest meshing length scale when there are only
    /// droplets). With remeshing on, each element also gets the inversion guard: no vertex may travel, relative to the element's others, more than
    /// [`INVERSION_GUARD`] of its smallest altitude (tets, triangles) or length (segments) in
    /// one step. A short edge the remesher is about to collapse then limits Δt only if it
    /// is also being squeezed fast: taking the global shortest edge over the global fastest
    /// particle instead made a brush crossing a glob (10 µm edges at the fibers, paint at
    /// 5 cm/s) step at 30 µm and stall.
    pub fn cfl_dt(&self) -> f64 {
        let p = &self.complex.particles;
        let smallest_scale = || p.length_scale.iter().copied().fold(f64::INFINITY, f64::min);
        let hmin = self
            .complex
            .min_edge_length()
            .unwrap_or_else(smallest_scale);
        let vmax = p.v.iter().map(|v| v.length()).fold(0.0, f64::max);
        let mut dt = if vmax > 0.0 && hmin.is_finite() {
            (self.settings.cfl * hmin / vmax).min(self.settings.max_dt)
        } else {
            self.settings.max_dt
        };
        if self.settings.remesh.is_some() {
            let d = |x0: DVec3, i: u32| x0 + self.complex.domain.delta(x0, p.x[i as usize]);
            let rel = |vs: &[u32]| {
                let mut r = 0.0f64;
                for (k, &a) in vs.iter().enumerate() {
                    for &b in &vs[k + 1..] {
                        r = r.max((p.v[a as usize] - p.v[b as usize]).length());
                    }
                }
                r
            };
            let mut guard = |size: f64, rel: f64| {
                if rel > 0.0 {
                    dt = dt.min(INVERSION_GUARD * size / rel);
                }
            };
            for tet in &self.complex.tets {
                let x0 = p.x[tet[0] as usize];
                let alt = crate::mesh::quality::tet_min_altitude(tet.map(|v| d(x0, v)));
                guard(alt, rel(tet));
            }
            for tri in &self.complex.tris {
                let x0 = p.x[tri[0] as usize];
                let alt = crate::mesh::quality::tri_min_altitude(tri.map(|v| d(x0, v)));
                guard(alt, rel(tri));
            }
            for seg in &self.complex.segs {
                let x0 = p.x[seg[0] as usize];
                guard((d(x0, seg[1]) - x0).length(), rel(seg));
            }
        }
        dt
    }

    /// Advances by one step of at most `dt_limit` seconds; returns the Δt taken.
    pub fn step(&mut self, dt_limit: f64) -> Result<f64, StepError> {
        let dt = self.cfl_dt().min(dt_limit);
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
            self.resolve_contacts();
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
        Ok(dt)
    }

    fn resolve_contacts(&mut self) {
        let p = &mut self.complex.particles;
        let mu_f: Vec<f64> = (0..p.len())
            .map(|i| {
                let m = &self.materials[p.material[i] as usize];
                contact::friction_coefficient(m.friction, self.viscosity[i], &self.settings.contact)
            })
            .collect();
        let mut touching = vec![contact::Touching::default(); p.len()];
        // On a Navier-slip solid the viscosity solve drags the tet particles; the others
        // keep the solid's Coulomb friction.
        let slip_drag: Option<Vec<bool>> = self
            .solids
            .iter()
            .any(|s| s.slip_length.is_some())
            .then(|| {
                (0..p.len())
                    .map(|i| self.topology.incidence.codimension(i) == 0)
                    .collect()
            });
        contact::resolve_contacts_slipping(
            &self.solids,
            self.time,
            &mut p.x,
            &mut p.v,
            &mu_f,
            &mut touching,
            &self.settings.contact,
            slip_drag.as_deref(),
        );
        for (i, t) in touching.into_iter().enumerate() {
            self.contact[i] = match t.nearest {
                None => ContactState::Free,
                Some((normal, vs)) => {
                    let rel = p.v[i] - vs;
                    let vt = rel - rel.dot(normal) * normal;
                    // A tet particle on a Navier-slip solid slides whatever its speed:
                    // the viscosity solve, not a Dirichlet condition, sets it.
                    let slips = slip_drag.as_ref().is_some_and(|d| d[i]);
                    if !slips && vt.length() <= 1e-12 * (1.0 + vs.length()) {
                        p.v[i] = vs;
                        ContactState::Stuck {
                            normal,
                            velocity: vs,
                        }
                    } else {
                        ContactState::Sliding {
                            normal,
                            velocity: vs,
                            second: t.second,
                        }
                    }
                }
            };
        }
    }

    fn immersed_forces(&mut self, dt: f64) -> crate::immersed::IbReport {
        let Some(im) = &mut self.immersed else {
            return Default::default();
        };
        if im.capsules.is_empty() {
            im.drag.clear();
            return Default::default();
        }
        let grid = crate::immersed::capsule_grid::CapsuleGrid::new(&im.capsules, im.settings.band);
        let p = &mut self.complex.particles;
        crate::immersed::ib_forces::apply_ib_forces(
            &p.x,
            &mut p.v,
            &p.mass,
            &mut self.contact,
            &im.capsules,
            &grid,
            &im.settings,
            dt,
            &mut im.drag,
        )
    }

    /// The target divergence of the fibers, and the release of the films they press: a
    /// vertex of a pressed triangle that static friction held slides for the projection
    /// (the fiber's load makes the film flow; friction applies again next step).
    fn fiber_target_divergence(&mut self, dt: f64) -> Option<Vec<f64>> {
        let im = self.immersed.as_ref()?;
        let r = crate::immersed::target_divergence::target_divergence(
            &self.complex,
            &self.topology.dofs,
            &self.contact,
            &im.capsules,
            &im.settings,
            dt,
        )?;
        for (f, tri) in self.complex.tris.iter().enumerate() {
            if r[self.topology.dofs.tri(f as u32) as usize] > 0.0 {
                for &i in tri {
                    let c = &mut self.contact[i as usize];
                    *c = c.released();
                }
            }
        }
        Some(r)
    }

    fn fiber_volume_diffusion(&mut self) -> crate::immersed::DiffusionReport {
        let Some(im) = &self.immersed else {
            return Default::default();
        };
        let lineage = self.track_lineage.then_some(&mut self.lineage);
        crate::immersed::volume_diffusion::diffuse_volume(
            &mut self.complex,
            &self.topology.incidence,
            &self.contact,
            &im.capsules,
            &im.settings,
            lineage,
        )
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

    /// Total control volume Σ W_n at the current positions (m³).
    pub fn volume(&mut self) -> Result<f64, StepError> {
        Ok(self.measure_volumes("measure")?.1.total_volume())
    }

    /// Element geometry and control volumes after the thickness update (the part of
    /// [`Simulation::measure`] that volumes need, without the operators).
    fn measure_volumes(
        &mut self,
        stage: &'static str,
    ) -> Result<(ElementGeometry, ControlVolumes), StepError> {
        let geometry = ElementGeometry::new(&self.complex).map_err(|e| StepError::Geometry {
            step: self.step_index,
            time: self.time,
            stage,
            what: e.to_string(),
        })?;
        let inc = &self.topology.incidence;
        let dofs = &self.topology.dofs;
        let mut volumes = ControlVolumes::new(&self.complex, inc, &geometry, dofs);
        volumes.update_thickness(
            &mut self.complex,
            inc,
            &geometry,
            dofs,
            self.settings.min_thickness,
        );
        Ok((geometry, volumes))
    }
}
