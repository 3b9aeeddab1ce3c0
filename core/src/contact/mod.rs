//! Kinematic solids: geometry, prescribed motion, collision and viscosity-scaled friction.
//!
//! Implements §7 of Zhu, Lee, Quigley, Fedkiw, *Codimensional Non-Newtonian Fluids*
//! (SIGGRAPH 2015), with the choices of docs/method.md §6:
//!
//! * Solids are **kinematic**: their motion is prescribed ([`Path`]) and they do not react to
//!   the fluid. Each has a [`SolidShape`] (plane, box, sphere, cylinder, triangle mesh; queries
//!   through parry3d-f64), a [`BasePose`] and a friction scale ([`Solid`]).
//! * Collision and friction follow Bridson, Fedkiw & Anderson 2002 / Zhu & Bridson 2005:
//!   penetrating particles are projected out, the approaching normal relative velocity is
//!   removed, and Coulomb friction proportional to that normal impulse reduces the tangential
//!   relative velocity, sticking the particle when it exceeds it ([`apply_friction`],
//!   [`resolve_contacts`]).
//! * The paper's twist: the **friction coefficient scales with the local viscosity**, so runny
//!   fluid slides and viscous fluid sticks ([`friction_coefficient`]; the linear law is ours).
//!
//! Conventions: SI units; signed distance φ negative inside a solid; normals are the solid's
//! outward unit normals (pointing into the fluid); times are absolute simulation times.
//!
//! In the time step (docs/method.md §11) this pass runs with the explicit forces (step 5) at the
//! positions after advection, and [`resolve_contacts`] records per-particle contact normals and
//! solid velocities for the pressure projection's normal-velocity filter (step 8).

mod friction;
mod path;
mod resolve;
mod shape;
mod solid;
mod state;

pub use friction::{
    FrictionOutcome, apply_friction, apply_friction_with_gap, friction_coefficient,
};
pub use path::{AxisAngle, BasePose, Path, RigidPose};
pub use resolve::{
    ContactReport, ContactSettings, PARALLEL_NORMALS, RESTING_GAP, SURFACE_EPSILON, Touching,
    resolve_contacts, resolve_contacts_slipping,
};
pub use shape::{DEFAULT_SHELL_HALF_THICKNESS, PreparedMesh, SolidShape};
pub use solid::Solid;
pub use state::ContactState;

/// Why a solid or the contact settings were rejected. Messages name the solid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// A length that must be positive is not (radius, half-height, half-extent).
    #[error("solid '{solid}': {what} = {value} must be > 0 m")]
    NonPositiveDimension {
        /// Solid name.
        solid: String,
        /// Which dimension.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A direction that must be non-zero is zero (plane normal, rotation axis).
    #[error("solid '{solid}': {what} is the zero vector; it needs a direction")]
    ZeroVector {
        /// Solid name.
        solid: String,
        /// Which vector.
        what: &'static str,
    },
    /// A NaN or infinite value.
    #[error("solid '{solid}': {what} is not finite")]
    NonFinite {
        /// Solid name.
        solid: String,
        /// Which quantity.
        what: &'static str,
    },
    /// A triangle mesh without vertices or triangles.
    #[error("solid '{solid}': triangle mesh is empty ({vertices} vertices, {triangles} triangles)")]
    EmptyMesh {
        /// Solid name.
        solid: String,
        /// Vertex count.
        vertices: usize,
        /// Triangle count.
        triangles: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "solid '{solid}': triangle {triangle} uses vertex index {index}, but the mesh has {vertices} vertices"
    )]
    BadIndex {
        /// Solid name.
        solid: String,
        /// Triangle number.
        triangle: usize,
        /// The bad index.
        index: u32,
        /// Vertex count.
        vertices: usize,
    },
    /// A triangle with zero area.
    #[error("solid '{solid}': triangle {triangle} is degenerate (zero area)")]
    DegenerateTriangle {
        /// Solid name.
        solid: String,
        /// Triangle number.
        triangle: usize,
    },
    /// The mesh passed the checks but parry could not build it.
    #[error("solid '{solid}': the triangle mesh could not be prepared for queries")]
    MeshBuild {
        /// Solid name.
        solid: String,
    },
    /// Keyframes empty, non-finite or not strictly increasing in time.
    #[error("solid '{solid}': bad keyframes: {reason}")]
    Keyframes {
        /// Solid name.
        solid: String,
        /// What is wrong.
        reason: String,
    },
    /// Another out-of-range scalar of a solid.
    #[error("solid '{solid}': {what} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Solid name.
        solid: String,
        /// Which parameter.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// Admissible range.
        reason: &'static str,
    },
    /// An out-of-range [`ContactSettings`] field.
    #[error("contact settings: {setting} = {value} is invalid: {reason}")]
    InvalidSetting {
        /// Field name.
        setting: &'static str,
        /// The offending value.
        value: f64,
        /// Admissible range.
        reason: &'static str,
    },
}
