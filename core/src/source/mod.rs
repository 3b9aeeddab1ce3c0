//! Fluid sources (emitters) whose outlet changes shape over time, as in Figure 3 of the
//! paper: a source pours paint while its outlet narrows from a volume (tets) to a sheet
//! (free triangles) to a filament (free segments).
//!
//! # Timing
//!
//! Fluid crosses the outlet plane (through [`Source::position`], normal
//! [`Source::direction`]) at [`Source::speed`] during `[start, stop]`. Its flowed length by
//! time t is ℓ(t) = speed · clamp(t − start, 0, stop − start). Layers of particles are placed
//! at flowed lengths k · spacing, k = 0, 1, 2, …: layer 0 is the fluid front, leaving at
//! `start`; layer k leaves at t_k = start + k · spacing / speed. A call
//! [`Source::emit`]`(complex, t0, t1)` places every layer that has left by t1 and was not
//! placed before (the count is a pure function of t1, so the amount emitted does not depend
//! on how time is chopped into calls). Each layer is placed on the outlet plane already
//! advanced by the distance speed · (t1 − t_k) it has flowed since leaving, with velocity
//! speed · direction, i.e. in free flight; the simulator moves it from then on. A call whose
//! t0 lies past layers that were never placed (the caller skipped time) skips them and starts
//! a new piece.
//!
//! # Layout
//!
//! The outlet frame is (e1, e2, d), right-handed, d the normalised direction and e1 the
//! projection onto the outlet plane of the world axis least aligned with d (ties go to x,
//! then y, then z): a nozzle pointing down (−z) has e1 = +x, e2 = −y. Cross-sections (all
//! deterministic, see [`outlet`]):
//! - [`OutletShape::Disk`]: R = round(radius/spacing) hexagonal rings (ring j has 6j points
//!   at equal angles; lattice connectivity), scaled so that the triangulated 6R-gon has area
//!   exactly π radius² (its corners lie slightly outside `radius`): the effective radius of
//!   the emitted column is `radius` itself;
//! - [`OutletShape::Slot`]: round(width/spacing) + 1 points evenly across `width` along e1;
//! - [`OutletShape::Round`]: one point at the centre.
//!
//! # Pieces and elements
//!
//! Consecutive layers with the same shape (equal by value) are joined into a band: Disk →
//! each cross-section triangle's prism split into 3 positive tets, the quad diagonals chosen
//! by the layer-local vertex order so neighbouring prisms share faces conformingly; Slot →
//! 2 triangles per quad, diagonals alternating like [`crate::scene::build::add_sheet`]; Round
//! → one segment. A layer with a different shape than the one before starts a new piece,
//! *not* connected to the old one: the vertex snap of remeshing (built elsewhere) joins the
//! pieces later. The band between two pieces is never meshed, so each shape change emits
//! one band (area × spacing) less than the flux. A band is also not joined (a new piece
//! starts) when the previous layer no longer fits it: one of its particles was removed
//! ([`Source::remap`]) or has no mass, or some element of the band would measure less than
//! 1/10 or more than 10 times its nominal measure in the current positions (the fluid at the
//! outlet was pushed back or torn away).
//!
//! # Mass rule
//!
//! Every band's mass is ρ times its volume *as measured when it is created* (the new layer at
//! the outlet, the previous layer where it has flown to since): the fluid between them left
//! the outlet and was stretched on the way (gravity accelerates the stream), and giving it
//! the mass of that geometry keeps ρW_n = m from the start, so the projection has no volume
//! error to correct. (The nominal flux ρ · area · speed would leave a freshly stretched
//! stream under-dense by the stretch, about 13 % in the pour scene.) Each element adds its
//! per-vertex share of Eq. 4 — ρ V_t/4 (tets), ρ λ A_f/3 (triangles), ρ (π/4) λ² L_s/2
//! (segments) — to its vertices when the band is created. The first layer of a piece has no
//! elements yet: it is given, provisionally, the shares of the nominal band behind it, and
//! that band, when created, adds the difference between its measured shares and the
//! provisional ones. So at every moment
//! - every particle in elements has m = ρ W_n of its elements as they were created, and a
//!   lone first layer is droplets (points, W = m/ρ);
//! - Σ m added = ρ × emitted volume, the emitted volume being Σ of the band volumes plus the
//!   provisional volume of a first layer still alone (reported in [`EmitReport`], additive
//!   over calls); a piece of K layers holds ρ · area · (K − 1) · spacing when nothing moved
//!   between emissions.
//!
//! Emitted particles have thickness λ = 0 (Disk), the slot thickness (Slot) or the diameter
//! (Round), meshing length scale = spacing, and the source's material, density and
//! temperature.
//!
//! # Integration
//!
//! The source remembers the particle indices of its newest layer: after any compaction of
//! the particles ([`crate::complex::Particles::retain`]) call [`Source::remap`] with the
//! old → new map, or [`Source::detach`]. New particles are appended with
//! [`crate::complex::Particles::push`] (zero channels); lineage entries for them are the
//! caller's. Periodic domains are not supported: positions are wrapped with
//! [`crate::complex::Domain::wrap`], but a layout straddling a periodic face is not handled.
//!
//! ```
//! use furrow_core::complex::Complex;
//! use furrow_core::source::{EmitState, OutletKey, OutletShape, Source};
//! use glam::DVec3;
//!
//! // A nozzle 10 cm up pouring down: a 2 mm column, then a sheet, then a filament.
//! let key = |time, shape| OutletKey { time, shape };
//! let mut source = Source {
//!     name: "nozzle".into(),
//!     material: 0,
//!     density: 1200.0,
//!     temperature: 20.0,
//!     position: DVec3::new(0.0, 0.0, 0.1),
//!     direction: DVec3::NEG_Z,
//!     speed: 0.2,
//!     spacing: 1e-3,
//!     start: 0.0,
//!     stop: 0.15,
//!     keys: vec![
//!         key(0.0, OutletShape::Disk { radius: 2e-3 }),
//!         key(0.05, OutletShape::Slot { width: 4e-3, thickness: 3e-4 }),
//!         key(0.1, OutletShape::Round { diameter: 6e-4 }),
//!     ],
//!     state: EmitState::default(),
//! };
//! source.validate().expect("a valid source");
//! let mut complex = Complex::default();
//! let (dt, mut emitted) = (1e-3, 0.0);
//! for step in 0..200 {
//!     let (t0, t1) = (step as f64 * dt, (step + 1) as f64 * dt);
//!     // The simulation step moves the fluid from t0 to t1 (free flight here) ...
//!     for i in 0..complex.particles.len() {
//!         let v = complex.particles.v[i];
//!         complex.particles.x[i] += v * dt;
//!     }
//!     // ... then the source adds what flowed meanwhile.
//!     emitted += source.emit(&mut complex, t0, t1).mass;
//! }
//! complex.validate().expect("a valid complex");
//! assert!(!complex.tets.is_empty() && !complex.tris.is_empty() && !complex.segs.is_empty());
//! assert!((complex.particles.total_mass() - emitted).abs() <= 1e-12 * emitted);
//! ```

mod emit;
pub mod outlet;
#[cfg(test)]
mod tests;
mod validate;

use std::f64::consts::PI;

use glam::DVec3;

/// Largest number of particles one layer may have (a Disk of about 577 rings, a Slot of a
/// million points): beyond it a single layer would exhaust memory long before the solve.
pub const MAX_LAYER_PARTICLES: f64 = 1.0e6;

/// The cross-section of the outlet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OutletShape {
    /// A round nozzle emitting a volume: a disk cross-section of this radius (m); emits tets.
    Disk { radius: f64 },
    /// A slot emitting a sheet: a line cross-section of this width (m) emitting free triangles
    /// with thickness λ = `thickness` (m).
    Slot { width: f64, thickness: f64 },
    /// A fine nozzle emitting a filament: one point emitting free segments of diameter
    /// `diameter` (m).
    Round { diameter: f64 },
}

impl OutletShape {
    /// The thickness λ of the particles it emits (m): 0, the slot thickness or the diameter.
    pub fn thickness(&self) -> f64 {
        match *self {
            OutletShape::Disk { .. } => 0.0,
            OutletShape::Slot { thickness, .. } => thickness,
            OutletShape::Round { diameter } => diameter,
        }
    }

    /// Cross-section area (m²): π r², width · thickness, or (π/4) d². The emitted volume per
    /// unit of flowed length; the emitted bands reproduce it exactly (up to rounding).
    pub fn area(&self) -> f64 {
        match *self {
            OutletShape::Disk { radius } => PI * radius * radius,
            OutletShape::Slot { width, thickness } => width * thickness,
            OutletShape::Round { diameter } => 0.25 * PI * diameter * diameter,
        }
    }
}

/// One entry of the outlet's schedule: `shape` holds from `time` (s) until the next key's
/// time. The first key's shape also holds before its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutletKey {
    /// When this shape takes over (s).
    pub time: f64,
    /// The outlet's cross-section from then on.
    pub shape: OutletShape,
}

/// A fluid source. Build it with a struct literal and `state: EmitState::default()`, then
/// [`Source::validate`] it; [`Source::emit`] does nothing for an invalid source.
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    /// Name, used in error messages.
    pub name: String,
    /// Material index of the emitted particles.
    pub material: u16,
    /// Density ρ of the emitted fluid (kg/m³).
    pub density: f64,
    /// Temperature of the emitted fluid.
    pub temperature: f64,
    /// Outlet centre (m).
    pub position: DVec3,
    /// Unit flow direction (the outlet plane's normal).
    pub direction: DVec3,
    /// Exit speed (m/s).
    pub speed: f64,
    /// Particle spacing of the emitted mesh, along and across the flow, and the meshing
    /// length scale h of the emitted particles (m).
    pub spacing: f64,
    /// When the flow starts (s).
    pub start: f64,
    /// When the flow stops (s); `f64::INFINITY` for a source that never stops.
    pub stop: f64,
    /// The outlet's schedule, strictly increasing in time, at least one key.
    pub keys: Vec<OutletKey>,
    /// What the source remembers between calls (opaque).
    pub state: EmitState,
}

/// The emission state of a [`Source`]: how many layers have left the outlet, and the newest
/// layer (its particles, shape and provisional mass) that the next layer joins.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EmitState {
    /// Index k of the next layer to place.
    next_layer: u64,
    /// The newest placed layer, if the next one may join it.
    last: Option<LastLayer>,
}

/// The newest layer of the current piece.
#[derive(Clone, Debug, PartialEq)]
struct LastLayer {
    /// Its layer index k.
    layer: u64,
    /// The shape it was placed with.
    shape: OutletShape,
    /// Its particles, in layer-local order.
    particles: Vec<u32>,
    /// Mass already credited to each particle for the band behind it (the provisional mass
    /// of a piece's first layer; zero otherwise), kg.
    pending: Vec<f64>,
}

/// What one [`Source::emit`] call added.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EmitReport {
    /// Particles appended.
    pub particles: usize,
    /// Tets appended.
    pub tets: usize,
    /// Free triangles appended.
    pub tris: usize,
    /// Free segments appended.
    pub segs: usize,
    /// Mass added to the complex (kg): Σ of every mass increment written.
    pub mass: f64,
    /// Volume emitted (m³): nominal volumes of the new bands, plus provisional volumes of new
    /// lone first layers, minus those of first layers that got their band. mass = ρ · volume.
    pub volume: f64,
    /// Layers placed.
    pub layers: usize,
    /// New pieces started (layers not joined to the one before).
    pub pieces: usize,
}

impl std::ops::AddAssign for EmitReport {
    fn add_assign(&mut self, o: EmitReport) {
        self.particles += o.particles;
        self.tets += o.tets;
        self.tris += o.tris;
        self.segs += o.segs;
        self.mass += o.mass;
        self.volume += o.volume;
        self.layers += o.layers;
        self.pieces += o.pieces;
    }
}

/// Why a [`Source`] was rejected: the source, the field (`speed`, `keys[1].shape.radius`,
/// …) and what is wrong with it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("source '{name}': {field}: {message}")]
pub struct SourceError {
    /// The source's name.
    pub name: String,
    /// The offending field, spelled as in the struct.
    pub field: String,
    /// What is wrong, with the value.
    pub message: String,
}

impl Source {
    /// The outlet shape at time `t`: that of the last key with `time ≤ t`, or of the first
    /// key before it.
    ///
    /// # Panics
    /// If `keys` is empty, which [`Source::validate`] rejects ([`Source::emit`] checks).
    pub fn shape_at(&self, t: f64) -> &OutletShape {
        let after = self.keys.partition_point(|k| k.time <= t);
        &self.keys[after.saturating_sub(1)].shape
    }

    /// Index k of the next layer to leave the outlet (= layers that have left so far, placed
    /// or skipped).
    pub fn layers_emitted(&self) -> u64 {
        self.state.next_layer
    }

    /// Particles of the newest layer, which the next layer joins (empty when detached).
    pub fn last_layer(&self) -> &[u32] {
        self.state.last.as_ref().map_or(&[], |l| &l.particles)
    }

    /// Forgets the newest layer: the next layer starts a new piece.
    pub fn detach(&mut self) {
        self.state.last = None;
    }

    /// Forgets everything: the source emits again from its start.
    pub fn reset(&mut self) {
        self.state = EmitState::default();
    }

    /// Follows a compaction of the particles: `old_to_new[i]` is particle i's new index, or
    /// `u32::MAX` if it was removed (the map [`crate::complex::Particles::retain`] returns).
    /// If a particle of the newest layer was removed (or is outside the map) the source
    /// detaches.
    pub fn remap(&mut self, old_to_new: &[u32]) {
        let Some(last) = self.state.last.as_mut() else {
            return;
        };
        for p in &mut last.particles {
            match old_to_new.get(*p as usize) {
                Some(&n) if n != u32::MAX => *p = n,
                _ => {
                    self.state.last = None;
                    return;
                }
            }
        }
    }
}
