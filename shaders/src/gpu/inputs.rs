//! The f32 inputs of one GPU render: its scalar parameters, built from the same height
//! field, spectra and [`ShadeSettings`] the CPU reference reads, and the slices it shades.

use crate::shade::{HeightField, ShadeSettings, SpectralInputs};

/// Scalar parameters of a render (the meaning, units and defaults of `docs/rendering.md`
/// §1, §6; [`GpuCanvasParams::new`] fills them from a height field and [`ShadeSettings`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GpuCanvasParams {
    pub cols: u32,
    pub rows: u32,
    /// Pigment count P (may be 0).
    pub pigments: u32,
    /// Wavelength bands N (36 normally).
    pub bands: u32,
    /// Pixel size (m).
    pub dx: f32,
    pub dy: f32,
    /// `[x0, y1]`: canvas x of the left edge and y of the top edge (m), for the weave phase.
    pub origin: [f64; 2],
    /// Direction toward the light (any length; z > 0), normalised here.
    pub light: [f32; 3],
    pub ambient: f32,
    pub wetness: f32,
    pub k1: f32,
    pub k2: f32,
    /// h_c (m).
    pub coverage_height: f32,
    /// k_s.
    pub specular_strength: f32,
    /// p.
    pub specular_exponent: f32,
    /// P (m).
    pub weave_period: f32,
    /// A (m); 0 turns the weave off.
    pub weave_amplitude: f32,
}

impl GpuCanvasParams {
    /// The parameters of shading `field` with `spectra` under `settings`, in f32.
    pub fn new(field: &HeightField, spectra: &SpectralInputs, settings: &ShadeSettings) -> Self {
        let st = settings;
        GpuCanvasParams {
            cols: field.cols as u32,
            rows: field.rows as u32,
            pigments: spectra.pigments() as u32,
            bands: spectra.bands as u32,
            dx: field.dx as f32,
            dy: field.dy as f32,
            origin: field.origin,
            light: st.light.map(|x| x as f32),
            ambient: st.ambient as f32,
            wetness: st.wetness as f32,
            k1: st.k1 as f32,
            k2: st.k2 as f32,
            coverage_height: st.coverage_height as f32,
            specular_strength: st.specular_strength as f32,
            specular_exponent: st.specular_exponent as f32,
            weave_period: st.weave_period as f32,
            weave_amplitude: st.weave_amplitude as f32,
        }
    }
}

/// Everything one render reads. Layouts as in `furrow_shaders::shade`:
/// `height[row · cols + col]` (row 0 = top), `pigment[pixel · pigments + i]`,
/// `k[i · bands + j]`, `s` likewise, `ground[j]`, `rgb_weights[c · bands + j]` (3 × bands).
#[derive(Clone, Copy, Debug)]
pub struct GpuCanvasInputs<'a> {
    pub params: GpuCanvasParams,
    pub height: &'a [f32],
    pub pigment: &'a [f32],
    pub k: &'a [f32],
    pub s: &'a [f32],
    pub ground: &'a [f32],
    pub rgb_weights: &'a [f32],
}
