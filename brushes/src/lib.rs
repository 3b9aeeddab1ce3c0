//! # furrow-brushes
//!
//! Brushes for furrow (paper §7): stroke files, mass-spring brush fibers (Selle et al. 2008),
//! the fiber → fluid immersed-boundary coupling, target-divergence furrows and volume
//! diffusion under fibers. It talks to the simulator only through furrow-core's public
//! coupling interface; core never depends on it.
//!
//! - [`stroke`]: stroke files (versioned JSON of pen samples and brush/paint events),
//!   strict parsing with JSON-path errors, writing, version migration, the event timeline.
//! - [`driver`]: the brush handle's pose at any simulation time, interpolated from a stroke
//!   file's samples (pressure → press depth, tilt and twist → orientation, lifts between
//!   strokes).
pub mod driver;
pub mod stroke;
