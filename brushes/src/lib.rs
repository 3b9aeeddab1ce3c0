//! # furrow-brushes
//!
//! Brushes for furrow (paper §7): stroke files, mass-spring brush fibers (Selle et al. 2008),
//! the fiber → fluid immersed-boundary coupling, target-divergence furrows and volume
//! diffusion under fibers. It talks to the simulator only through furrow-core's public
//! coupling interface; core never depends on it.
//!
//! This crate is empty until the brush issue lands: nothing here pretends to work yet.

pub mod brush;
pub mod fiber;
pub mod verify;
