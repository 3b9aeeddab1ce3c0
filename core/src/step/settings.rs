//! What a simulation is told: time-integration and solver settings, and which stages a
//! scene builds.

use glam::DVec3;

use crate::complex::Complex;
use crate::contact::{ContactSettings, Solid};
use crate::mesh::RemeshSettings;
use crate::mesh::length_scale::LengthScaleRules;
use crate::rheology::Material;
use crate::solve::SolveSettings;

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

impl StagePlan {
    /// The optional stages, with whether this plan builds each.
    pub fn stages(&self) -> [(&'static str, bool); 5] {
        [
            ("viscosity", self.viscosity),
            ("heat", self.heat),
            ("contact", self.contact),
            ("pressure", self.pressure),
            ("fibers", self.immersed),
        ]
    }
}

impl std::fmt::Display for StagePlan {
    /// `viscosity, contact, pressure (heat, fibers skipped)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let pick = |on: bool| {
            self.stages()
                .iter()
                .filter(|s| s.1 == on)
                .map(|s| s.0)
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (built, skipped) = (pick(true), pick(false));
        let built = if built.is_empty() {
            "advection only".to_string()
        } else {
            built
        };
        if skipped.is_empty() {
            write!(f, "{built}")
        } else {
            write!(f, "{built} ({skipped} skipped)")
        }
    }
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

impl Default for Settings {
    /// The painting defaults that scene files and stroke files start from: Earth's gravity,
    /// CFL 2 capped at 10 ms, a PIC/FLIP blend of 0.95 (pure FLIP keeps the particles'
    /// noise; verification cases, which measure against closed forms, ask for 1.0), IC(0)
    /// CG to a relative residual of 1e-6 with a preconditioner reused for up to 5 steps,
    /// thickness floored at 0.1 µm, the whole volume error corrected each step, no
    /// contact margin and friction clamped at 1e6 ([`ContactSettings::default`]), a fixed
    /// topology.
    fn default() -> Self {
        Settings {
            gravity: DVec3::new(0.0, 0.0, -9.81),
            cfl: 2.0,
            max_dt: 0.01,
            flip: 0.95,
            solver: SolveSettings::default(),
            solver_path: SolverPath::Iterative,
            min_thickness: 1e-7,
            contact: ContactSettings::default(),
            preconditioner_reuse: 5,
            volume_correction: 1.0,
            remesh: None,
            length_scale: None,
        }
    }
}

/// Which stages a scene needs, from its materials, solids and elements.
pub(super) fn plan_for(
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
