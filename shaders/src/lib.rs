//! # furrow-shaders
//!
//! The GPU side of furrow's renderer (Kubelka–Munk pigment shading of the canvas height
//! field, paper §9; `docs/rendering.md`): [`canvas`] holds the WGSL compute shader and its
//! headless wgpu driver. The CPU reference of the same model is `furrow_core::render`; the
//! tests compare the two with FLIP.
//!
//! This crate does not depend on furrow-core: its inputs are plain slices and numbers.

pub mod canvas;
