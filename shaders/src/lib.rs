//! # furrow-shaders
//!
//! The canvas library of furrow: how paint on the canvas becomes a picture
//! (`docs/rendering.md`). The replay and the painter's view both draw through it.
//!
//! - [`pigment`]: spectral Kubelka–Munk pigments (absorption K and scattering S per
//!   wavelength band), mixing, illuminants and sRGB.
//! - [`raster`]: the paint complex seen from above, per canvas pixel: paint height and
//!   pigment concentrations, volume-exact.
//! - [`shade`]: the CPU reference shading of a height field (f64, deterministic), and its
//!   one settings type, [`shade::ShadeSettings`].
//! - [`gpu`]: the same shading in WGSL (`gpu/canvas.wgsl`) with its headless wgpu driver,
//!   reading the same inputs and settings.
//! - [`renderer`]: a canvas renderer for a request (size, pigments, illuminant, CPU or GPU),
//!   checked before the simulation runs, and PNG output.
//!
//! It reads the simulator's paint complex (furrow-core) and knows nothing of brushes or
//! windows.

// `!(x > 0.0)` rejects NaN along with non-positive values; index loops over several
// parallel arrays read more plainly than zipped iterators.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod gpu;
pub mod pigment;
pub mod raster;
pub mod renderer;
pub mod shade;
