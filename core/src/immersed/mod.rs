//! Thin moving bodies immersed in the paint (paper §7): the coupling interface through which
//! something outside core (a brush's fibers) acts on the fluid. Core knows only capsules —
//! segments with a radius and end velocities — never what moves them.

use glam::DVec3;

/// A moving segment with a radius (one piece of a fiber), valid for one time step: its ends
/// at the end of the step and their velocities over it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// First end (m).
    pub a: DVec3,
    /// Second end (m).
    pub b: DVec3,
    /// Velocity of the first end (m/s).
    pub va: DVec3,
    /// Velocity of the second end (m/s).
    pub vb: DVec3,
    /// Radius (m).
    pub radius: f64,
}

pub mod capsule_grid;
pub mod ib_forces;
pub mod target_divergence;
pub mod volume_diffusion;

pub use ib_forces::IbReport;
pub use volume_diffusion::DiffusionReport;

/// Parameters of the fiber → fluid coupling (paper §7; docs/method.md §10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImmersedSettings {
    /// Width h_IB (m) of the band outside a capsule where the smoothed delta falls from 1 to 0.
    pub band: f64,
    /// β_t ∈ [0, 1]: fraction of the non-radial relative velocity removed inside a capsule.
    pub tangential_drag: f64,
    /// γ_div ∈ [0, 1] of the target divergence `γ_div V_disp/Δt` (0 = off).
    pub target_divergence: f64,
    /// Gauss–Seidel sweeps of the volume diffusion under fibers (0 = off).
    pub diffusion_sweeps: usize,
    /// Thinnest film (m) the diffusion leaves under a fiber pressed onto the solid.
    pub min_film: f64,
    /// κΔt of the implicit fiber drag (0 = off, the default): the viscosity solve adds
    /// `W_d κΔt δ_d (u_d − w_d)` to each DOF near a fiber, pulling the paint toward the
    /// fiber's velocity w_d (less the part leaving the fiber) inside the same SPD system as
    /// the viscous stress, so thick paint is carried rather than the explicit correction
    /// being smoothed away (see [`ib_forces`]). κΔt = 20 makes paint inside a fiber move at
    /// 95 % of the fiber's speed even with no viscosity to spread it.
    pub implicit_drag: f64,
}

impl Default for ImmersedSettings {
    /// h_IB = 50 µm, β_t = 0.5, γ_div = 1, 8 sweeps, 1 µm floor film, no implicit drag.
    fn default() -> Self {
        ImmersedSettings {
            band: 5e-5,
            tangential_drag: 0.5,
            target_divergence: 1.0,
            diffusion_sweeps: 8,
            min_film: 1e-6,
            implicit_drag: 0.0,
        }
    }
}

/// The immersed bodies of the current step and how they act.
#[derive(Clone, Debug, Default)]
pub struct Immersed {
    /// The capsules for the next step (set by whoever drives them before each step).
    pub capsules: Vec<Capsule>,
    /// Coupling parameters.
    pub settings: ImmersedSettings,
    /// What the last step's stages did.
    pub last: ImmersedReport,
    /// Per particle, for this step's viscosity solve: the implicit drag weight δκΔt and the
    /// velocity it pulls toward (empty when the implicit drag is off).
    pub drag: Vec<(f64, DVec3)>,
}

/// The coupling stages' figures for one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImmersedReport {
    /// Immersed-boundary forces.
    pub forces: IbReport,
    /// Σ target divergence over DOFs (m³/s).
    pub target_divergence: f64,
    /// Volume diffusion.
    pub diffusion: DiffusionReport,
}
