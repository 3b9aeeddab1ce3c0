//! Pigments and colour: Kubelka–Munk mixing and reflectance to sRGB (paper §9), the CPU
//! reference of `docs/rendering.md` §2–§3.
//!
//! - [`spectrum`]: the 36-band grid (380–730 nm), CIE 1931 2° observer, illuminants.
//! - [`color`]: reflectance → XYZ → linear sRGB, sRGB encoding, the renderers' RGB weights.
//! - [`km`]: per-band Kubelka–Munk (R∞, finite layer; Kubelka 1948) and Saunderson (1942).
//! - [`mix`]: spectral mixing `K = Σ cᵢKᵢ`, `S = Σ cᵢSᵢ`, layers, the paint surface.
//! - [`set`]: named pigment tables, the shipped set (`assets/pigments/`), CSV loading.
//!
//! ```
//! use furrow_shaders::pigment::{color, Illuminant, PigmentSet};
//!
//! let set = PigmentSet::default_set().subset(&["phthalo_blue", "cadmium_yellow"])?;
//! // One part blue, one part yellow (unnormalised concentrations, channel order).
//! let r = set.masstone(&[1.0, 1.0]);
//! let w = color::rgb_weights(Illuminant::D65);
//! let rgb = color::apply_weights(&w, &r).map(color::quantize_8);
//! assert!(rgb[1] > rgb[0] && rgb[1] > rgb[2]); // green
//! # Ok::<(), furrow_shaders::pigment::PigmentError>(())
//! ```

pub mod color;
pub mod error;
pub mod km;
pub mod mix;
pub mod set;
pub mod spectrum;

pub use color::rgb_weights;
pub use error::PigmentError;
pub use mix::Surface;
pub use set::PigmentSet;
pub use spectrum::{BANDS, Illuminant, Spectrum};

#[cfg(test)]
mod set_tests;
#[cfg(test)]
mod shipped_tests;
