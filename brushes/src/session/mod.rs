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
//! 4. paint moves between the fibers and the canvas ([`exchange`]): touching fibers lay down
//!    what they hold and pick up wet paint.
//!
//! Between steps the driver places paint and loads brushes ([`Session::place_paint`],
//! [`Session::load`]).
//!
//! **A loaded brush.** The coupling of the fluid to the fibers is one way (paper §11 leaves
//! two-way coupling to future work): paint does not push the bristles. What the brush holds
//! is a reservoir of paint per fiber ([`reservoir`]); a load is spread over the fibers, and
//! the exchange lays it along the stroke where fibers touch, so a stroke runs out, and a
//! clean brush dragged through wet paint carries it into the next stroke.
//!
//! [`Replay`]: crate::replay::Replay

mod exchange;
mod paint;
pub mod reservoir;
pub mod setup;

use std::collections::BTreeMap;
use std::path::PathBuf;

use furrow_core::step::{DtBound, DtRule, Simulation, StepError};

use crate::brush::{Brush, BrushError, BrushPreset, FerrulePose, PresetError};
use crate::driver::{DriverError, HandlePose};
use crate::stroke::{LoadBrush, StrokeError};

pub use exchange::{MAX_PICKUP_FRACTION, MIN_DEPOSIT_FILM};
pub use paint::{build_shape, shape_error};
pub use reservoir::{Parcel, Reservoir};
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
    /// Volume (m³) that placed paint and the paint it met exchanged as they joined: placed
    /// paint that landed on paint already there, and paint taken into a placed glob.
    pub landed_volume: f64,
    /// Joins between paint of two materials (the heavier's material is kept).
    pub mixed_materials: usize,
    /// Paint loaded onto brushes (m³).
    pub loaded_volume: f64,
    /// Mass of the paint loaded onto brushes (kg).
    pub loaded_mass: f64,
    /// Mass of the paint placed (kg).
    pub placed_mass: f64,
    /// Paint the fibers laid on the canvas (m³).
    pub laid_down_volume: f64,
    /// Paint the fibers picked up from the canvas (m³).
    pub picked_up_volume: f64,
    /// Canvas cells that received paint from a brush.
    pub deposits: u64,
    /// Paint on the brushes now, and on its way down (m³).
    pub on_brushes_volume: f64,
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
    /// The paint on each brush (by index into `presets`): a reservoir per fiber.
    pub reservoirs: Vec<Reservoir>,
    /// Each brush's fibers' lowest particles at the end of the last step, for those that
    /// touched (the slide of the next step is measured from there).
    fiber_tips: Vec<Vec<Option<glam::DVec3>>>,
    /// Paint laid down by fibers and not yet on the canvas, per canvas cell.
    deposits: BTreeMap<[i64; 2], Parcel>,
    /// What the session has to tell its user (paint that landed on paint), oldest first;
    /// drained by [`Session::take_notes`].
    notes: Vec<String>,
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
        let (pigments, materials) = (supply.pigments.len(), sim.materials.len());
        let reservoirs = presets
            .iter()
            .map(|p| Reservoir::clean(p.fibers.count, pigments, materials))
            .collect();
        Ok(Session {
            sim,
            presets,
            brush_ids,
            brush: (first, brush),
            clock,
            supply,
            name: name.to_string(),
            brush_stats: BrushStats::default(),
            reservoirs,
            fiber_tips: vec![Vec::new(); n],
            deposits: BTreeMap::new(),
            notes: Vec::new(),
        })
    }

    /// The notes since the last call (paint that landed on paint), oldest first.
    pub fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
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
        self.exchange_paint(dt)?;
        self.brush_stats.on_brushes_volume = self.paint_off_canvas().volume;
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
        self.fiber_tips[to].clear();
        Ok(())
    }

    /// Loads `brush` with `load` (`path` names the event in messages): the paint is spread
    /// over its fibers, on top of what they hold.
    pub fn load(&mut self, brush: usize, load: &LoadBrush, path: &str) -> Result<(), SessionError> {
        let mat = self.material_index(load.material.as_deref(), path)?;
        let rho = self.sim.materials[mat].density;
        let conc: Vec<f64> = self
            .supply
            .pigments
            .iter()
            .map(|p| load.pigments.get(p).copied().unwrap_or(0.0))
            .collect();
        let parcel = Parcel::of(rho * load.amount, rho, &conc, mat, self.sim.materials.len());
        self.reservoirs[brush].fill(&parcel);
        self.brush_stats.loaded_volume += parcel.volume;
        self.brush_stats.loaded_mass += parcel.mass;
        self.brush_stats.on_brushes_volume = self.paint_off_canvas().volume;
        Ok(())
    }

    /// The paint off the canvas: on every brush, and laid down but not yet on the canvas.
    pub fn paint_off_canvas(&self) -> Parcel {
        let mut all = Parcel::empty(self.supply.pigments.len(), self.sim.materials.len());
        for r in &self.reservoirs {
            for f in &r.fibers {
                all.add(f);
            }
        }
        for d in self.deposits.values() {
            all.add(d);
        }
        all
    }
}
