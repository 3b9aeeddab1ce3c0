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
