//! A painting session: the paint (core's [`Simulation`]), the brush in the hand and its
//! fibers, and the one decision of Δt that both step by. Two drivers share it: [`Replay`]
//! drives it from a stroke file, and the interactive painter will drive it from live pen
//! input; whatever one shows, the other reproduces from the same samples.
//!
//! One step, from time t to t + Δt ([`Session::step`]):
//! 1. Δt = min(the paint's CFL step, the brush's CFL step, `max_dt`, the caller's limit); a
//!    fixed step ([`Clock::fixed`]) replaces the first three, for paint and brush alike;
//! 2. the brush in the hand steps to the hand's pose at t + Δt (fibers, canvas contact);
//! 3. its fiber segments become the step's capsules, and the paint advances by exactly the
//!    same Δt (IB forces, target divergence, volume diffusion among its stages).
//!
//! Between steps the driver places paint, loads brushes and touches down
//! ([`Session::place_paint`], [`Session::load`], [`Session::touch_down`]).
//!
//! **A loaded brush.** The coupling is one way (paper §11 leaves two-way coupling to future
//! work), so fibers cannot hold paint. A load is therefore deposited as a glob (a half ball
//! of its volume) on the canvas under the tips where that brush next touches down — what a
//! loaded brush does on its first touch — and the stroke then drags it.
//!
//! [`Replay`]: crate::replay::Replay

mod paint;
pub mod setup;

use std::path::PathBuf;

use furrow_core::step::{DtBound, DtRule, Simulation, StepError};

use crate::brush::{Brush, BrushError, BrushPreset, FerrulePose, PresetError};
use crate::driver::{DriverError, HandlePose};
use crate::stroke::{LoadBrush, StrokeError};

pub use paint::{build_shape, shape_error};
pub use setup::PIGMENT_CHANNEL;

/// Why a session (or the replay that drives it) could not be set up or could not go on.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    /// The stroke file is invalid.
    #[error(transparent)]
    File(#[from] StrokeError),
    /// A brush preset or override is invalid (the message names `brushes[k]...`).
    #[error("{file}: {path}{cause}")]
    Preset {
        file: String,
        /// `brushes[k].preset: ` for an unknown preset; empty when the error names its key.
        path: String,
        cause: PresetError,
    },
    /// The driver refused the brush geometry.
    #[error(transparent)]
    Driver(#[from] DriverError),
    /// The simulator could not be set up (materials, paint shapes).
    #[error("{0}")]
    Setup(String),
    /// A paint step failed (names the step and stage).
    #[error("paint: {0}")]
    Step(StepError),
    /// The step's Δt came out zero, negative or not finite: the rule that gave it names
    /// what ran away (a fiber or paint speed that blew up).
    #[error(
        "step {step} (t = {time:.6} s): the time step from the {rule} rule is {dt} s, not a positive finite time{hint}"
    )]
    TimeStep {
        step: u64,
        time: f64,
        rule: &'static str,
        dt: f64,
        hint: &'static str,
    },
    /// A brush step failed.
    #[error("brush '{brush}' at t = {time:.6} s: {cause}")]
    Brush {
        brush: String,
        time: f64,
        cause: BrushError,
    },
}

// By hand rather than `#[from]`: the message already holds the step error's, which a
// source would repeat in an error chain.
impl From<StepError> for SessionError {
    fn from(e: StepError) -> Self {
        SessionError::Step(e)
    }
}

/// How a session chooses Δt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    /// CFL number of the adaptive step (paint and brush).
    pub cfl: f64,
    /// Largest adaptive step (s).
    pub max_dt: f64,
    /// A fixed step (s) for paint and brush alike, instead of the CFL rule.
    pub fixed: Option<f64>,
}

/// What placed paint is made of and how finely it is meshed.
#[derive(Clone, Debug, PartialEq)]
pub struct PaintSupply {
    /// Paint meshing length scale (m): lattice spacing of placed paint.
    pub spacing: f64,
    /// The material placed paint is made of when an event names none.
    pub default_material: String,
    /// Pigment names, in the order of the particles' pigment channel.
    pub pigments: Vec<String>,
    /// Directory relative paths (mask images) are resolved against.
    pub base_dir: PathBuf,
}

/// Brush figures accumulated over a session.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct BrushStats {
    /// Steps.
    pub steps: u64,
    /// Largest fiber particle speed seen (m/s).
    pub max_speed: f64,
    /// Largest canvas penetration seen (m).
    pub max_penetration: f64,
    /// Fibers touching the canvas after the last step.
    pub fibers_in_contact: usize,
    /// Paint particles touched by fibers in the last step.
    pub paint_touched: usize,
    /// Paint volume placed (m³).
    pub placed_volume: f64,
}

/// A painting session in progress.
pub struct Session {
    /// The paint.
    pub sim: Simulation,
    /// The brushes that can be taken in hand: their presets and their ids (for messages).
    pub presets: Vec<BrushPreset>,
    /// Brush ids, in the order of `presets`.
    pub brush_ids: Vec<String>,
    /// The brush in the hand (index into `presets`) and its fibers.
    pub brush: (usize, Brush),
    /// How Δt is chosen.
    pub clock: Clock,
    /// What placed paint is made of.
    pub supply: PaintSupply,
    /// Name of the session's source (a stroke file) in messages.
    pub name: String,
    /// Brush figures so far.
    pub brush_stats: BrushStats,
    /// Pending loads per brush (deposited where that brush next touches down).
    pending_load: Vec<Option<LoadBrush>>,
}

/// The ferrule pose of a handle pose.
pub fn ferrule(pose: &HandlePose) -> FerrulePose {
    FerrulePose {
        position: pose.position,
        orientation: pose.orientation,
    }
}

impl Session {
    /// A session on `sim` with `brushes` to take in hand, brush `hand.0` in the hand at the
    /// pose `hand.1`; `name` names the session's source in messages.
    pub fn new(
        sim: Simulation,
        brushes: Vec<(String, BrushPreset)>,
        clock: Clock,
        supply: PaintSupply,
        name: &str,
        hand: (usize, FerrulePose),
    ) -> Result<Session, SessionError> {
        let (brush_ids, presets): (Vec<String>, Vec<BrushPreset>) = brushes.into_iter().unzip();
        let (first, pose) = hand;
        let brush = Brush::new(&presets[first], pose).map_err(|cause| SessionError::Brush {
            brush: brush_ids[first].clone(),
            time: sim.time,
            cause,
        })?;
        let n = presets.len();
        Ok(Session {
            sim,
            presets,
            brush_ids,
            brush: (first, brush),
            clock,
            supply,
            name: name.to_string(),
            brush_stats: BrushStats::default(),
            pending_load: vec![None; n],
        })
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.sim.time
    }

    /// The one Δt of the next step, at most `limit`: the fixed step, or the smallest of
    /// the paint's CFL step (and inversion guard), the brush's CFL step and `max_dt`; with
    /// the rule that set it.
    pub fn dt(&self, limit: DtBound) -> DtBound {
        match self.clock.fixed {
            Some(fixed) => DtBound::new(fixed, DtRule::Fixed),
            None => self
                .sim
                .cfl_bound()
                .min(DtBound::new(
                    self.brush.1.dt_limit(self.clock.cfl),
                    DtRule::FiberCfl,
                ))
                .min(DtBound::new(self.clock.max_dt, DtRule::MaxDt)),
        }
        .min(limit)
    }

    /// One step of at most `limit` (the caller's next event or end, with its rule), the
    /// hand at `pose_at(t)` for a time t; returns the Δt taken by paint and brush alike
    /// and the rule that set it (also logged in the simulation's [`DtLog`]).
    ///
    /// [`DtLog`]: furrow_core::step::DtLog
    pub fn step(
        &mut self,
        limit: DtBound,
        pose_at: impl Fn(f64) -> HandlePose,
    ) -> Result<DtBound, SessionError> {
        let bound = self.dt(limit);
        let dt = bound.dt;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(SessionError::TimeStep {
                step: self.sim.step_index,
                time: self.sim.time,
                rule: bound.rule.name(),
                dt,
                hint: match bound.rule {
                    DtRule::FiberCfl => {
                        ": a brush fiber's speed is not finite (the fibers blew up)"
                    }
                    DtRule::PaintCfl | DtRule::InversionGuard => {
                        ": a paint particle's speed is not finite (the paint blew up)"
                    }
                    _ => "",
                },
            });
        }
        let t0 = self.sim.time;
        let t1 = t0 + dt;
        let pose = pose_at(t1);
        if pose.active_brush != self.brush.0 {
            self.change_brush(pose.active_brush, t0)?;
        }
        let gravity = self.sim.settings.gravity;
        let (bi, brush) = &mut self.brush;
        let rep = brush
            .step(dt, ferrule(&pose), gravity)
            .map_err(|cause| SessionError::Brush {
                brush: self.brush_ids[*bi].clone(),
                time: t1,
                cause,
            })?;
        let bs = &mut self.brush_stats;
        bs.steps += 1;
        bs.max_speed = bs.max_speed.max(rep.max_speed);
        bs.max_penetration = bs.max_penetration.max(rep.max_penetration);
        bs.fibers_in_contact = rep.fibers_in_contact;
        if let Some(im) = &mut self.sim.immersed {
            im.capsules = brush.capsules();
        }
        self.sim.advance(dt)?;
        if let Some(im) = &self.sim.immersed {
            self.brush_stats.paint_touched = im.last.forces.touched;
        }
        let contact = self.brush_stats.paint_touched > 0;
        self.sim.dt_log.push(dt, bound.rule, contact);
        Ok(bound)
    }

    /// Takes brush `to` in the hand at the pose of the one put down.
    pub fn change_brush(&mut self, to: usize, time: f64) -> Result<(), SessionError> {
        let pose = self.brush.1.pose();
        let brush = Brush::new(&self.presets[to], pose).map_err(|cause| SessionError::Brush {
            brush: self.brush_ids[to].clone(),
            time,
            cause,
        })?;
        self.brush = (to, brush);
        Ok(())
    }

    /// Loads `brush` (it deposits the load where it next touches down).
    pub fn load(&mut self, brush: usize, load: LoadBrush) {
        self.pending_load[brush] = Some(load);
    }

    /// `brush` touches down with its tips over canvas point `at`: a pending load is
    /// deposited there (`path` names the event in messages). Returns the volume placed.
    pub fn touch_down(
        &mut self,
        brush: usize,
        at: [f64; 2],
        path: &str,
    ) -> Result<f64, SessionError> {
        match self.pending_load[brush].take() {
            Some(load) => {
                let v = self.deposit_load(&load, at, path)?;
                self.brush_stats.placed_volume += v;
                Ok(v)
            }
            None => Ok(0.0),
        }
    }
}
