//! Headless replay of a stroke file (DESIGN "data flow of the main job"): the driver gives
//! the handle pose at each simulation time, the brush's fibers step to it, their capsules
//! act on the paint through core's coupling interface, and the paint steps; paint events
//! place paint on the canvas at their times. Nothing reads a clock: the same file and
//! options give the same bits.
//!
//! One step, from time t to t + Δt:
//! 1. Δt = min(the paint's CFL step, the brush's CFL step, `max_dt`, the next frame time − t)
//!    (a fixed `simulation.dt` replaces the first three);
//! 2. the brush in the hand steps to the driver's pose at t + Δt (fibers, canvas contact);
//! 3. its fiber segments become the step's capsules, and the paint steps (IB forces,
//!    target divergence, volume diffusion among its stages);
//! 4. the timeline's events in [t, t + Δt) happen: paint is placed, the brush is loaded or
//!    changed.
//!
//! **A loaded brush.** The coupling is one way (paper §11 leaves two-way coupling to future
//! work), so fibers cannot hold paint. A `load_brush` (or `reload`) therefore deposits its
//! volume as a glob (a half ball of that volume) on the canvas under the tips where that
//! brush's next stroke touches down, at that moment — what a loaded brush does on its first
//! touch — and the stroke then drags it.

pub mod output;
pub mod paint;
pub mod setup;

use std::path::{Path, PathBuf};

use furrow_core::step::{Simulation, StepError};
use glam::DVec3;

use crate::brush::{Brush, BrushError, BrushPreset, FerrulePose, PresetError};
use crate::driver::{BrushDriver, DriverError, DriverGeometry};
use crate::stroke::{Action, Event, LoadBrush, StrokeError, StrokeFile};

/// Options of a replay that are not in the stroke file (resolution and coupling).
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayOptions {
    /// Paint meshing length scale (m): lattice spacing of placed paint and the remesher's
    /// base length. Default 0.5 mm.
    pub spacing: f64,
    /// Sheet rupture thickness of the remesher (m). Default 2 µm.
    pub rupture_thickness: f64,
    /// Band width of the immersed-boundary delta outside a fiber (m); `None` = the paint
    /// spacing. Peskin's delta spans the fluid's own resolution: a band much narrower than
    /// the particle spacing lets a fiber (radius ~75 µm) slip between paint particles
    /// 0.5 mm apart untouched (measured: at most 142 of 2,000 glob particles touched while a
    /// flat brush crossed the globs with a 50 µm band).
    pub ib_band: Option<f64>,
    /// κΔt of the implicit fiber drag ([`furrow_core::immersed::ImmersedSettings::implicit_drag`]).
    /// Default 5: without it the viscosity of thick paint smooths the fibers' explicit push
    /// away and a brush barely carries pigment; at 20 a round brush pressed into a dab
    /// (`assets/strokes/round-dab.json`) blew up at t = 0.2 s, at 2 and 5 it runs through.
    pub implicit_drag: f64,
    /// Directory relative paths in the file (mask images) are resolved against.
    pub base_dir: PathBuf,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        ReplayOptions {
            spacing: 5e-4,
            rupture_thickness: 2e-6,
            ib_band: None,
            implicit_drag: 5.0,
            base_dir: PathBuf::from("."),
        }
    }
}

/// Why a replay could not be set up or could not go on.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The stroke file is invalid.
    #[error("{0}")]
    File(#[from] StrokeError),
    /// A brush preset or override is invalid (the message names `brushes[k]...`).
    #[error("{file}: {path}{source}")]
    Preset {
        file: String,
        /// `brushes[k].preset: ` for an unknown preset; empty when the error names its key.
        path: String,
        source: PresetError,
    },
    /// The driver refused the brush geometry.
    #[error("{0}")]
    Driver(#[from] DriverError),
    /// The simulator could not be set up (materials, paint shapes).
    #[error("{0}")]
    Setup(String),
    /// A paint step failed (names the step and stage).
    #[error("paint: {0}")]
    Step(#[from] StepError),
    /// A brush step failed.
    #[error("brush '{brush}' at t = {time:.6} s: {source}")]
    Brush {
        brush: String,
        time: f64,
        source: BrushError,
    },
}

/// A replay in progress.
pub struct Replay {
    /// The stroke file.
    pub file: StrokeFile,
    /// Name used in messages.
    pub file_name: String,
    /// Options.
    pub options: ReplayOptions,
    /// The paint.
    pub sim: Simulation,
    /// The resolved preset of each brush of the file.
    pub presets: Vec<BrushPreset>,
    /// The brush in the hand (index into `file.brushes`) and its fibers.
    pub brush: (usize, Brush),
    /// The handle's poses.
    pub driver: BrushDriver,
    /// Pending loads per brush (deposited at that brush's next stroke start).
    pending_load: Vec<Option<LoadBrush>>,
    /// Timeline entries applied so far.
    applied: usize,
    /// Brush steps taken and the sum of their report figures.
    pub brush_stats: BrushStats,
}

/// Brush figures accumulated over the replay.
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

fn ferrule(pose: &crate::driver::HandlePose) -> FerrulePose {
    FerrulePose {
        position: pose.position,
        orientation: pose.orientation,
    }
}

impl Replay {
    /// Sets up the replay of `file` (validated), before anything happens.
    pub fn new(
        file: StrokeFile,
        file_name: &str,
        options: ReplayOptions,
    ) -> Result<Replay, ReplayError> {
        file.validate().map_err(|e| e.in_file(file_name))?;
        if !(options.spacing > 0.0 && options.spacing.is_finite()) {
            return Err(ReplayError::Setup(format!(
                "the paint spacing must be a positive length, got {} m",
                options.spacing
            )));
        }
        let mut presets = Vec::new();
        for (k, b) in file.brushes.iter().enumerate() {
            let preset = BrushPreset::named(&b.preset)
                .map_err(|source| ReplayError::Preset {
                    file: file_name.to_string(),
                    path: format!("brushes[{k}].preset: "),
                    source,
                })?
                .with_overrides(&b.overrides, &StrokeFile::overrides_path(k))
                .map_err(|source| ReplayError::Preset {
                    file: file_name.to_string(),
                    path: String::new(),
                    source,
                })?;
            presets.push(preset);
        }
        let geometries = presets
            .iter()
            .map(|p| DriverGeometry::new(p.fibers.length, p.max_press_depth))
            .collect();
        let driver = BrushDriver::with_geometries(&file, geometries)?;
        let sim = setup::build_simulation(&file, file_name, &options)?;
        let pose = driver.pose(0.0);
        let first = pose.active_brush;
        let brush =
            Brush::new(&presets[first], ferrule(&pose)).map_err(|source| ReplayError::Brush {
                brush: file.brushes[first].id.clone(),
                time: 0.0,
                source,
            })?;
        let n = file.brushes.len();
        let mut replay = Replay {
            file,
            file_name: file_name.to_string(),
            options,
            sim,
            presets,
            brush: (first, brush),
            driver,
            pending_load: vec![None; n],
            applied: 0,
            brush_stats: BrushStats::default(),
        };
        replay.sim.track_lineage = true;
        paint::preflight(&replay)?;
        // Events at t = 0 (paint placed before anything moves).
        replay.apply_events(0.0)?;
        Ok(replay)
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.sim.time
    }

    /// The file's duration (s).
    pub fn duration(&self) -> f64 {
        self.driver.duration()
    }

    /// One step of at most `dt_limit` (s); returns the Δt taken.
    pub fn step(&mut self, dt_limit: f64) -> Result<f64, ReplayError> {
        let t0 = self.sim.time;
        self.apply_events(t0)?;
        let next_event = self
            .driver
            .timeline()
            .entries()
            .get(self.applied)
            .map_or(f64::INFINITY, |e| e.time - t0);
        let dt_limit = if next_event > 0.0 {
            dt_limit.min(next_event)
        } else {
            dt_limit
        };
        let s = &self.file.simulation;
        let dt = match s.dt {
            Some(fixed) => fixed,
            None => self
                .sim
                .cfl_dt()
                .min(self.brush.1.dt_limit(s.cfl))
                .min(s.max_dt),
        }
        .min(dt_limit);
        let t1 = t0 + dt;
        let pose = self.driver.pose(t1);
        if pose.active_brush != self.brush.0 {
            self.change_brush(pose.active_brush, t0)?;
        }
        let gravity = self.sim.settings.gravity;
        let (bi, brush) = &mut self.brush;
        let rep = brush
            .step(dt, ferrule(&pose), gravity)
            .map_err(|source| ReplayError::Brush {
                brush: self.file.brushes[*bi].id.clone(),
                time: t1,
                source,
            })?;
        let bs = &mut self.brush_stats;
        bs.steps += 1;
        bs.max_speed = bs.max_speed.max(rep.max_speed);
        bs.max_penetration = bs.max_penetration.max(rep.max_penetration);
        bs.fibers_in_contact = rep.fibers_in_contact;
        if let Some(im) = &mut self.sim.immersed {
            im.capsules = brush.capsules();
        }
        let taken = self.sim.step(dt)?;
        debug_assert_eq!(taken, dt);
        if let Some(im) = &self.sim.immersed {
            self.brush_stats.paint_touched = im.last.forces.touched;
        }
        Ok(dt)
    }

    /// Runs to time `t` (s).
    pub fn advance_to(&mut self, t: f64) -> Result<(), ReplayError> {
        self.advance_to_with(t, |_| {})
    }

    /// Runs to time `t` (s), calling `after_step` after every step (progress reporting).
    pub fn advance_to_with(
        &mut self,
        t: f64,
        mut after_step: impl FnMut(&Replay),
    ) -> Result<(), ReplayError> {
        while self.sim.time < t * (1.0 - 1e-12) {
            let left = t - self.sim.time;
            self.step(left)?;
            after_step(self);
        }
        Ok(())
    }

    fn change_brush(&mut self, to: usize, time: f64) -> Result<(), ReplayError> {
        let pose = self.brush.1.pose();
        let brush = Brush::new(&self.presets[to], pose).map_err(|source| ReplayError::Brush {
            brush: self.file.brushes[to].id.clone(),
            time,
            source,
        })?;
        self.brush = (to, brush);
        Ok(())
    }

    /// The timeline's actions at times ≤ `t` not applied yet, in order.
    fn apply_events(&mut self, t: f64) -> Result<(), ReplayError> {
        let entries = self.driver.timeline().entries();
        let end = self.applied
            + entries[self.applied..]
                .iter()
                .take_while(|e| e.time <= t)
                .count();
        let events: Vec<_> = entries[self.applied..end].to_vec();
        self.applied = end;
        for ev in events {
            match ev.action {
                Action::PlacePaint => {
                    let Event::PlacePaint(pp) = &self.file.events[ev.event] else {
                        unreachable!("the timeline names a place_paint event");
                    };
                    let pp = pp.clone();
                    let path = StrokeFile::event_path(ev.event);
                    let v =
                        paint::place(self, &pp.shape, pp.material.as_deref(), &pp.pigments, &path)?;
                    self.brush_stats.placed_volume += v;
                }
                Action::LoadBrush { brush } => {
                    let Event::LoadBrush(lb) = &self.file.events[ev.event] else {
                        unreachable!("the timeline names a load_brush event");
                    };
                    self.pending_load[brush] = Some(lb.clone());
                }
                Action::Reload { brush, load } => {
                    let Event::LoadBrush(lb) = &self.file.events[load] else {
                        unreachable!("a reload repeats a load_brush event");
                    };
                    self.pending_load[brush] = Some(lb.clone());
                }
                Action::StrokeStart { brush } => {
                    if let Some(load) = self.pending_load[brush].take() {
                        let tips = self.driver.pose(ev.time);
                        let at = tip_point(&tips, self.presets[brush].fibers.length);
                        let path = StrokeFile::event_path(ev.event);
                        let v = paint::deposit_load(self, &load, at, &path)?;
                        self.brush_stats.placed_volume += v;
                    }
                }
                Action::BrushChange { .. } | Action::StrokeEnd { .. } => {}
            }
        }
        Ok(())
    }
}

/// Where the straight bristles' tips point on the canvas for a pose: the handle axis through
/// the ferrule point, `length` down from it, projected onto z = 0.
fn tip_point(pose: &crate::driver::HandlePose, length: f64) -> [f64; 2] {
    let tip = pose.position + pose.orientation * DVec3::new(0.0, 0.0, -length);
    [tip.x, tip.y]
}

/// Loads a stroke file from disk and sets up its replay (relative paths in it resolve
/// against its directory).
pub fn load(path: &Path, mut options: ReplayOptions) -> Result<Replay, ReplayError> {
    let file = StrokeFile::load(path)?;
    options.base_dir = path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    Replay::new(file, &path.display().to_string(), options)
}
