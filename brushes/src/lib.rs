//! # furrow-brushes
//!
//! Brushes for furrow (paper §7): stroke files, mass-spring brush fibers (Selle et al. 2008),
//! and the headless replay that drives them through paint. It talks to the simulator only
//! through furrow-core's public coupling interface (`furrow_core::immersed`: capsules,
//! immersed-boundary forces, target divergence, volume diffusion); core never depends on it.
//!
//! - [`stroke`]: stroke files (versioned JSON of pen samples and brush/paint events),
//!   strict parsing with JSON-path errors, writing, version migration, the event timeline.
//! - [`driver`]: the brush handle's pose at any simulation time, interpolated from a stroke
//!   file's samples (pressure → press depth, tilt and twist → orientation, lifts between
//!   strokes).
//! - [`fiber`]: one bristle as a mass-spring chain (edge springs, curvature bending
//!   springs), its semi-implicit step and canvas contact.
//! - [`brush`]: presets (`assets/brushes/*.toml`), root layouts per ferrule shape, a brush
//!   stepping its fibers to a ferrule pose.
//! - [`session`]: a painting session — the paint, the brush in the hand, one Δt per step.
//! - [`replay`]: a stroke file replayed into a session: driver → fibers → capsules → paint step.
//! - [`verify`]: the brush cases of `furrow verify`.
pub mod brush;
pub mod driver;
pub mod fiber;
pub mod replay;
pub mod rng;
pub mod session;
pub mod stroke;
pub mod verify;
