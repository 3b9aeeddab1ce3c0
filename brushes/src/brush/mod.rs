//! A brush: a preset, its fibers and the pose of its ferrule (paper §7). The ferrule is
//! kinematic: each step moves it from the current pose to a target pose, the clamped root
//! particles of every fiber follow, the fibers are stepped implicitly against the canvas
//! (z = 0) with friction ([`crate::fiber`]), and the brush hands the fluid one capsule per
//! fiber segment.
//!
//! Fibers are independent (no fiber–fiber collisions), so they are stepped in parallel with
//! rayon; each fiber's arithmetic is sequential and results are gathered in fiber order, so a
//! step is deterministic whatever the thread count.

pub mod layout;
pub mod preset;

use furrow_core::immersed::Capsule;
use glam::{DQuat, DVec3};
use rayon::prelude::*;
use thiserror::Error;

pub use layout::{Layout, Root};
pub use preset::{BrushPreset, FiberParams, PaintHold, PresetError};

use crate::fiber::contact::{ContactStats, resolve_canvas};
use crate::fiber::{Fiber, FiberEnergy, FiberError, Integrator, StepStats, integrate};

/// Speed above which a fiber particle is taken to have blown up (m/s). Pen strokes move a
/// ferrule at up to a few m/s and a flicked bristle tip at a few times that; 100 m/s is
/// never physical for a brush.
pub const SPEED_LIMIT: f64 = 100.0;

/// Where the ferrule is and how it is turned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FerrulePose {
    /// The ferrule point where the bristles are rooted: the centre of the ferrule face (m).
    pub position: DVec3,
    /// Brush-local → world rotation; local −z points from the ferrule toward the tips.
    pub orientation: DQuat,
}

impl FerrulePose {
    /// A vertical brush (tips straight down, −z) with its ferrule point at `position`.
    pub fn vertical(position: DVec3) -> Self {
        FerrulePose {
            position,
            orientation: DQuat::IDENTITY,
        }
    }

    /// A brush-local point in world coordinates (m).
    pub fn to_world(&self, local: DVec3) -> DVec3 {
        self.position + self.orientation * local
    }

    fn is_valid(&self) -> bool {
        self.position.is_finite()
            && self.orientation.is_finite()
            && self.orientation.length_squared() > 0.0
    }
}

/// A brush step (or construction) failed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum BrushError {
    /// The preset is invalid.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// A fiber went numerically wrong.
    #[error("brush fiber {fiber}: {cause}")]
    Fiber {
        /// Fiber index.
        fiber: usize,
        /// What went wrong, naming the particle.
        cause: FiberError,
    },
    /// The time step is not positive and finite.
    #[error("time step {0} s must be positive and finite")]
    BadTimeStep(f64),
    /// The integrator's θ is outside [½, 1], it allows no solve, or its tolerance is negative.
    #[error("integrator {0:?}: θ must lie in [0.5, 1], iterations ≥ 1, tolerance ≥ 0")]
    BadIntegrator(Integrator),
    /// The target pose is not finite or its rotation is zero.
    #[error("ferrule pose is not finite or has a zero rotation: {0:?}")]
    BadPose(FerrulePose),
}

/// What a brush step measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BrushStepReport {
    /// Fiber particles touching the canvas after the step.
    pub contacts: usize,
    /// Fibers with at least one particle on the canvas.
    pub fibers_in_contact: usize,
    /// Deepest canvas penetration left by the solve for the post-step push-out (m).
    pub max_penetration: f64,
    /// Largest particle speed after the step (m/s).
    pub max_speed: f64,
    /// Most linear solves a fiber needed ([`Integrator::iterations`] bounds it).
    pub max_iterations: usize,
    /// Fibers whose Newton corrections did not reach the tolerance (their step is the
    /// semi-implicit iterate reached, still stable).
    pub unconverged: usize,
}

/// A brush: preset, fibers and ferrule pose.
#[derive(Clone, Debug)]
pub struct Brush {
    preset: BrushPreset,
    pose: FerrulePose,
    roots: Vec<Root>,
    fibers: Vec<Fiber>,
    integrator: Integrator,
}

impl Brush {
    /// A brush at rest at `pose`: straight fibers rooted by the preset's layout.
    pub fn new(preset: &BrushPreset, pose: FerrulePose) -> Result<Brush, BrushError> {
        preset.validate(&preset.name)?;
        if !pose.is_valid() {
            return Err(BrushError::BadPose(pose));
        }
        let pose = FerrulePose {
            orientation: pose.orientation.normalize(),
            ..pose
        };
        let roots = preset.layout.roots(
            preset.fibers.count,
            preset.root_jitter,
            preset.direction_jitter,
            preset.seed,
        );
        let fibers = roots
            .iter()
            .map(|r| {
                Fiber::straight(
                    &preset.fiber_spec(r.length_factor),
                    pose.to_world(r.position),
                    pose.orientation * r.direction,
                )
            })
            .collect();
        Ok(Brush {
            preset: preset.clone(),
            pose,
            roots,
            fibers,
            integrator: Integrator::default(),
        })
    }

    /// The same brush stepped with another integrator (default: backward Euler); θ must lie
    /// in [½, 1] and at least one solve be allowed.
    pub fn with_integrator(mut self, integrator: Integrator) -> Result<Brush, BrushError> {
        let Integrator {
            theta, iterations, ..
        } = integrator;
        let tolerance_ok = integrator.tolerance.is_finite() && integrator.tolerance >= 0.0;
        if !(0.5..=1.0).contains(&theta) || iterations == 0 || !tolerance_ok {
            return Err(BrushError::BadIntegrator(integrator));
        }
        self.integrator = integrator;
        Ok(self)
    }

    /// Advances by `dt` (s) while the ferrule moves kinematically from the current pose to
    /// `target`, under `gravity` (m/s²). Root particles get the target positions and the
    /// mean velocities of their move; the free particles are stepped with the canvas in the
    /// solve, then any left below it are pushed out. A non-finite or runaway particle stops
    /// the step with an error naming the fiber and particle (the brush state is then not
    /// meaningful).
    pub fn step(
        &mut self,
        dt: f64,
        target: FerrulePose,
        gravity: DVec3,
    ) -> Result<BrushStepReport, BrushError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(BrushError::BadTimeStep(dt));
        }
        if !target.is_valid() {
            return Err(BrushError::BadPose(target));
        }
        let target = FerrulePose {
            orientation: target.orientation.normalize(),
            ..target
        };
        let integrator = self.integrator;
        let outcomes: Vec<Result<(StepStats, ContactStats), FiberError>> = self
            .fibers
            .par_iter_mut()
            .zip(self.roots.par_iter())
            .map(|(fiber, root)| {
                let half = 0.5 * fiber.rest_length() * root.direction;
                let ends = [
                    target.to_world(root.position - half),
                    target.to_world(root.position + half),
                ];
                let mu = fiber.spec().friction;
                let s = integrate::step(fiber, dt, gravity, ends, &integrator, Some(mu))?;
                let c = resolve_canvas(fiber, mu);
                fiber.check(SPEED_LIMIT)?;
                Ok((s, c))
            })
            .collect();
        self.pose = target;
        let mut report = BrushStepReport::default();
        for (i, o) in outcomes.into_iter().enumerate() {
            let (s, c) = o.map_err(|cause| BrushError::Fiber { fiber: i, cause })?;
            report.contacts += c.contacts;
            report.fibers_in_contact += usize::from(c.contacts > 0);
            report.max_penetration = report.max_penetration.max(c.max_penetration);
            report.max_iterations = report.max_iterations.max(s.iterations);
            report.unconverged += usize::from(!s.converged);
        }
        report.max_speed = self.max_speed();
        Ok(report)
    }

    /// One capsule per fiber segment, fiber by fiber (for the fluid coupling).
    pub fn capsules(&self) -> Vec<Capsule> {
        self.fibers.iter().flat_map(|f| f.capsules()).collect()
    }

    /// The fibers.
    pub fn fibers(&self) -> &[Fiber] {
        &self.fibers
    }

    /// The fiber roots in the brush-local frame.
    pub fn roots(&self) -> &[Root] {
        &self.roots
    }

    /// The preset it was built from.
    pub fn preset(&self) -> &BrushPreset {
        &self.preset
    }

    /// The current ferrule pose.
    pub fn pose(&self) -> FerrulePose {
        self.pose
    }

    /// Largest fiber particle speed (m/s).
    pub fn max_speed(&self) -> f64 {
        self.fibers.iter().map(Fiber::max_speed).fold(0.0, f64::max)
    }

    /// A CFL-like step bound: no particle travels more than `cfl` rest segment lengths in
    /// one step at the current speeds, Δt ≤ cfl · min l0 / max |v| (s; infinite at rest).
    /// The implicit step is stable beyond it; the bound keeps the capsules the fluid sees
    /// from skipping across paint elements.
    pub fn dt_limit(&self, cfl: f64) -> f64 {
        let l0 = self
            .fibers
            .iter()
            .map(Fiber::rest_length)
            .fold(f64::INFINITY, f64::min);
        let speed = self.max_speed();
        if speed > 0.0 {
            cfl * l0 / speed
        } else {
            f64::INFINITY
        }
    }

    /// Total energy of all fibers under `gravity` (J).
    pub fn energy(&self, gravity: DVec3) -> FiberEnergy {
        self.fibers
            .iter()
            .map(|f| f.energy(gravity))
            .fold(FiberEnergy::default(), |a, b| a + b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_brush_hangs_from_the_ferrule() {
        let preset = BrushPreset::named("round").unwrap();
        let pose = FerrulePose {
            position: DVec3::new(0.1, 0.2, 0.05),
            orientation: DQuat::from_rotation_y(0.3),
        };
        let brush = Brush::new(&preset, pose).unwrap();
        assert_eq!(brush.fibers().len(), preset.fibers.count);
        assert_eq!(
            brush.capsules().len(),
            preset.fibers.count * preset.fibers.segments
        );
        let axis = pose.orientation * DVec3::NEG_Z;
        for f in brush.fibers() {
            let tip = *f.x.last().unwrap();
            let reach = tip - f.clamp_point();
            assert!((reach.length() - preset.fibers.length).abs() < 1e-12);
            assert!(reach.angle_between(axis) <= preset.direction_jitter + 1e-9);
        }
        assert_eq!(brush.dt_limit(1.0), f64::INFINITY);
    }

    #[test]
    fn step_rejects_bad_input_and_moves_roots() {
        let preset = BrushPreset::named("flat").unwrap();
        let mut brush =
            Brush::new(&preset, FerrulePose::vertical(DVec3::new(0.0, 0.0, 0.05))).unwrap();
        let g = DVec3::new(0.0, 0.0, -9.81);
        assert_eq!(
            brush.step(0.0, brush.pose(), g),
            Err(BrushError::BadTimeStep(0.0))
        );
        let lax = Integrator {
            theta: 0.3,
            ..Integrator::default()
        };
        assert!(matches!(
            brush.clone().with_integrator(lax),
            Err(BrushError::BadIntegrator(_))
        ));
        let target = FerrulePose::vertical(DVec3::new(0.001, 0.0, 0.05));
        let r = brush.step(1e-3, target, g).unwrap();
        assert_eq!(r.contacts, 0);
        for (f, root) in brush.fibers().iter().zip(brush.roots()) {
            assert!((f.clamp_point() - target.to_world(root.position)).length() < 1e-15);
            assert!((f.v[0] - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-9);
        }
        assert!(brush.dt_limit(0.5).is_finite());
    }

    #[test]
    fn steps_are_deterministic_across_thread_counts() {
        let preset = BrushPreset::named("fan").unwrap();
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut b =
                    Brush::new(&preset, FerrulePose::vertical(DVec3::new(0.0, 0.0, 0.02))).unwrap();
                for k in 1..=20 {
                    let t = FerrulePose::vertical(DVec3::new(
                        1e-3 * k as f64,
                        0.0,
                        0.02 - 2e-4 * k as f64,
                    ));
                    b.step(1e-3, t, DVec3::new(0.0, 0.0, -9.81)).unwrap();
                }
                b.capsules()
            })
        };
        assert_eq!(run(1), run(3));
    }
}
