//! # furrow-core
//!
//! The simulator of *Codimensional Non-Newtonian Fluids* (Zhu, Lee, Quigley, Fedkiw,
//! SIGGRAPH 2015): paint as particles joined into tetrahedra, triangles, segments and points
//! with per-particle thickness; Carreau–Yasuda and Bingham viscosity, temperature; one
//! codimensional Poisson machinery for pressure, viscosity and heat.
//!
//! core knows nothing of brushes, windows or GPUs. Units are SI throughout; viscosity is
//! dynamic (Pa·s).
//!
//! Map: [`complex`] (particles, elements, DOFs, control volumes), [`ops`] (G, G_N,
//! transfers, assembly), [`solve`] (PCG, preconditioners, direct Cholesky), [`rheology`]
//! (viscosity laws, presets), [`contact`] (kinematic solids, friction), [`step`] (the time
//! step as stages), [`scene`] (scene files), [`output`] (VTK frames, statistics), [`verify`]
//! (closed-form verification cases).

// `!(x > 0.0)` is how this crate rejects NaN along with non-positive values; index loops
// over several parallel attribute arrays read more plainly than zipped iterators.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod complex;
pub mod contact;
pub mod ops;
pub mod output;
pub mod rheology;
pub mod scene;
pub mod solve;
pub mod step;
pub mod verify;
