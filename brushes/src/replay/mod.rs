//! Headless replay of a stroke file (the main job): a thin driver of a painting
//! [`Session`]. The file's driver gives the handle pose at each simulation time, the
//! session steps brush and paint by one Δt, and the timeline's events in [t, t + Δt) happen
//! after the step: paint is placed, the brush is loaded or changed, a loaded brush touches
//! down. Nothing reads a clock: the same file and options give the same bits.

pub mod output;

use std::path::{Path, PathBuf};

use crate::brush::BrushPreset;
use crate::driver::{BrushDriver, DriverGeometry};
use crate::session::{self, Clock, PaintSupply, Session};
use crate::stroke::{Action, Event, StrokeFile};
use furrow_core::step::{DtBound, DtRule};

pub use crate::session::{BrushStats, SessionError as ReplayError};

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

/// A replay in progress.
pub struct Replay {
    /// The stroke file.
    pub file: StrokeFile,
    /// Name used in messages.
    pub file_name: String,
    /// Options.
    pub options: ReplayOptions,
    /// The painting session the file drives.
    pub session: Session,
    /// The handle's poses.
    pub driver: BrushDriver,
    /// Timeline entries applied so far.
    applied: usize,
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
                .map_err(|cause| ReplayError::Preset {
                    file: file_name.to_string(),
                    path: format!("brushes[{k}].preset: "),
                    cause,
                })?
                .with_overrides(&b.overrides, &StrokeFile::overrides_path(k))
                .map_err(|cause| ReplayError::Preset {
                    file: file_name.to_string(),
                    path: String::new(),
                    cause,
                })?;
            presets.push(preset);
        }
        let geometries = presets
            .iter()
            .map(|p| DriverGeometry::new(p.fibers.length, p.max_press_depth))
            .collect();
        let driver = BrushDriver::with_geometries(&file, geometries)?;
        let mut sim = session::setup::build_simulation(&file, file_name, &options)?;
        sim.track_lineage = true;
        let pose = driver.pose(0.0);
        let s = &file.simulation;
        let clock = Clock {
            cfl: s.cfl,
            max_dt: s.max_dt,
            fixed: s.dt,
        };
        let supply = PaintSupply {
            spacing: options.spacing,
            default_material: file.paint_material.clone(),
            pigments: file.pigments.clone(),
            base_dir: options.base_dir.clone(),
        };
        let brushes = file
            .brushes
            .iter()
            .map(|b| b.id.clone())
            .zip(presets)
            .collect();
        let session = Session::new(
            sim,
            brushes,
            clock,
            supply,
            file_name,
            (pose.active_brush, session::ferrule(&pose)),
        )?;
        let mut replay = Replay {
            file,
            file_name: file_name.to_string(),
            options,
            session,
            driver,
            applied: 0,
        };
        replay.preflight()?;
        // Events at t = 0 (paint placed before anything moves).
        replay.apply_events(0.0)?;
        Ok(replay)
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.session.time()
    }

    /// The file's duration (s).
    pub fn duration(&self) -> f64 {
        self.driver.duration()
    }

    /// One step of at most `dt_limit` (s), also ending at the next event; returns the Δt
    /// taken and the rule that set it.
    ///
    /// A step never shrinks to a sliver to land on an event or on the end: an event within
    /// [`EVENT_SNAP`] of the step's start happens now, and a gap to the next event (or end)
    /// shorter than two steps is split into two equal steps, so a step cut by an event is
    /// at least half the step the rules allow (or [`EVENT_SNAP`], if events are closer).
    pub fn step(&mut self, dt_limit: f64) -> Result<DtBound, ReplayError> {
        let t0 = self.session.time();
        self.apply_events(t0 + EVENT_SNAP)?;
        let next_event = self
            .driver
            .timeline()
            .entries()
            .get(self.applied)
            .map_or(f64::INFINITY, |e| e.time - t0);
        let free = self.session.dt(DtBound::new(f64::INFINITY, DtRule::End));
        let limit =
            approach(free, dt_limit, DtRule::End).min(approach(free, next_event, DtRule::Event));
        let driver = &self.driver;
        self.session.step(limit, |t| driver.pose(t))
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
        while self.session.time() < t * (1.0 - 1e-12) {
            let left = t - self.session.time();
            self.step(left)?;
            after_step(self);
        }
        Ok(())
    }

    /// Builds every `place_paint` shape still to come once on a scratch complex, so a bad
    /// shape (a mask that cannot be read, a degenerate polygon) stops the replay before
    /// anything is written rather than when its time comes.
    fn preflight(&self) -> Result<(), ReplayError> {
        let entries = self.driver.timeline().entries();
        for ev in &entries[self.applied..] {
            let (Action::PlacePaint, Event::PlacePaint(pp)) =
                (ev.action, &self.file.events[ev.event])
            else {
                continue;
            };
            let attr = furrow_core::scene::build::ShapeAttributes {
                density: 1000.0,
                length_scale: self.options.spacing,
                ..Default::default()
            };
            session::build_shape(
                &self.session.supply,
                &mut furrow_core::complex::Complex::default(),
                &pp.shape,
                attr,
            )
            .map_err(|e| {
                session::shape_error(&self.file_name, &StrokeFile::event_path(ev.event), e)
            })?;
        }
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
            let path = StrokeFile::event_path(ev.event);
            match ev.action {
                Action::PlacePaint => {
                    let Event::PlacePaint(pp) = &self.file.events[ev.event] else {
                        unreachable!("the timeline names a place_paint event");
                    };
                    let pp = pp.clone();
                    self.session.place_paint(
                        &pp.shape,
                        pp.material.as_deref(),
                        &pp.pigments,
                        &path,
                    )?;
                }
                Action::LoadBrush { brush } => {
                    let Event::LoadBrush(lb) = &self.file.events[ev.event] else {
                        unreachable!("the timeline names a load_brush event");
                    };
                    let lb = lb.clone();
                    self.session.load(brush, &lb, &path)?;
                }
                Action::Reload { brush, load } => {
                    let Event::LoadBrush(lb) = &self.file.events[load] else {
                        unreachable!("a reload repeats a load_brush event");
                    };
                    let lb = lb.clone();
                    self.session.load(brush, &lb, &path)?;
                }
                Action::StrokeStart { .. }
                | Action::BrushChange { .. }
                | Action::StrokeEnd { .. } => {}
            }
        }
        Ok(())
    }
}

/// Events closer than this (s) to a step's start happen at that start, rather than a
/// sliver of a step being taken to reach them (the samples of a pen at 1 kHz are 1 ms
/// apart, so no recorded event moves by more than 1 % of its sample interval).
pub const EVENT_SNAP: f64 = 1e-5;

/// The limit a gap of `gap` seconds to an event or end (`rule`) puts on a step the rules
/// allow as `free`: the gap itself when one step reaches it, half the gap when two do (so
/// neither step is a sliver), no limit otherwise.
/// A fixed step is only ever cut, never halved.
fn approach(free: DtBound, gap: f64, rule: DtRule) -> DtBound {
    if gap <= free.dt || free.rule == DtRule::Fixed {
        DtBound::new(gap, rule)
    } else if gap < 2.0 * free.dt {
        DtBound::new(0.5 * gap, rule)
    } else {
        DtBound::new(f64::INFINITY, rule)
    }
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
