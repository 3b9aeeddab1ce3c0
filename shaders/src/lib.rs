//! # furrow-shaders
//!
//! The WGSL sources of furrow's renderer (Kubelka–Munk pigment shading of the canvas height
//! field, paper §9), exposed as strings and validated by naga in tests, so the offscreen and
//! on-screen renderers and the CPU reference share one shading model.
//!
//! This crate is empty until the rendering issue lands: nothing here pretends to work yet.
