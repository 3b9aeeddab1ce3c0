//! # furrow-core
//!
//! The simulator of *Codimensional Non-Newtonian Fluids* (Zhu, Lee, Quigley, Fedkiw,
//! SIGGRAPH 2015): paint as particles joined into tetrahedra, triangles, segments and points
//! with per-particle thickness; Carreau–Yasuda and Bingham viscosity, temperature; one
//! codimensional Poisson machinery for pressure, viscosity and heat.
//!
//! core knows nothing of brushes, windows, GPUs or pixels. Units are SI throughout; viscosity is
//! dynamic (Pa·s).
//!
//! Map: [`complex`] (particles, elements, DOFs, control volumes), [`ops`] (G, G_N,
//! transfers, assembly), [`solve`] (PCG, preconditioners, direct Cholesky), [`rheology`]
//! (viscosity laws, presets), [`contact`] (kinematic solids, friction), [`step`] (the time
//! step as stages), [`scene`] (scene files), [`output`] (VTK frames, statistics), [`verify`]
//! (closed-form verification cases). Pigments, the canvas raster and shading live in the
//! canvas library, furrow-shaders.
//!
//! ```
//! use furrow_core::scene::{spec::DEMO_SCENE, Scene};
//!
//! // The embedded demo: a glob of shear-thinning paint on the canvas.
//! let mut scene = Scene::parse(DEMO_SCENE, "demo").expect("the demo parses");
//! let mut sim = scene.build().expect("the demo is valid");
//! let mass = sim.complex.particles.total_mass();
//! let volume = sim.volume().expect("measurable");
//! for _ in 0..5 {
//!     sim.step(1e-3).expect("a stable step");
//! }
//! // Mass is exact; volume drifts by far less than 0.1 %.
//! assert_eq!(sim.complex.particles.total_mass(), mass);
//! assert!((sim.volume().unwrap() - volume).abs() < 1e-3 * volume);
//! // Each stage reports its own time, and the solves their iterations.
//! assert!(sim.stage_times.entries.iter().any(|(stage, _)| *stage == "pressure"));
//! assert!(sim.solve_stats.solves.iter().all(|r| r.relative_residual <= 1e-6));
//! ```

// `!(x > 0.0)` is how this crate rejects NaN along with non-positive values; index loops
// over several parallel attribute arrays read more plainly than zipped iterators.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod complex;
pub mod contact;
pub mod immersed;
pub mod mesh;
pub mod ops;
pub mod output;
pub mod rheology;
pub mod scene;
pub mod solve;
pub mod source;
pub mod step;
pub mod verify;
