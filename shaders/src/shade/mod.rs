//! The CPU reference renderer of `docs/rendering.md`: canvas height field and pigment
//! concentrations to linear sRGB, in f64, one pure function per pixel (rayon over rows, so
//! the image is bit-identical whatever the thread count).
//!
//! The inputs are plain numbers: the raster ([`HeightField`]), the spectra folded with the
//! observer and illuminant ([`SpectralInputs`]), and the [`ShadeSettings`]. The GPU renderer
//! (`furrow_shaders::canvas`) implements the same formulas in WGSL.
//!
//! ```
//! use furrow_shaders::shade::{shade_cpu, HeightField, ShadeSettings, SpectralInputs};
//!
//! // One band, one pigment, a grey ground; W = identity on the band for each channel.
//! let spectra = SpectralInputs {
//!     bands: 1,
//!     k: vec![1.0e3],
//!     s: vec![1.0e4],
//!     ground: vec![0.5],
//!     rgb_weights: vec![1.0, 1.0, 1.0],
//! };
//! let (height, pigment) = (vec![0.0, 0.0], vec![1.0, 1.0]);
//! let field = HeightField {
//!     cols: 2, rows: 1, dx: 1e-4, dy: 1e-4, origin: [0.0, 1e-4],
//!     height: &height, pigment: &pigment,
//! };
//! let image = shade_cpu(&field, &spectra, &ShadeSettings::default()).unwrap();
//! // Bare, flat canvas shows W · R_g.
//! assert_eq!(image.rgb[0], [0.5, 0.5, 0.5]);
//! ```

pub mod encode;
pub mod settings;
pub mod surface;
#[cfg(test)]
mod tests;

use rayon::prelude::*;

pub use settings::ShadeSettings;

use crate::pigment::km;

/// Spectral data of a render, as plain numbers (`docs/rendering.md` §2–§3).
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralInputs {
    /// Number of wavelength bands N (36 for the standard 380–730 nm grid).
    pub bands: usize,
    /// Absorption K_i(λ) (1/m), pigment-major: `k[i · bands + j]`.
    pub k: Vec<f64>,
    /// Scattering S_i(λ) (1/m), laid out like `k`.
    pub s: Vec<f64>,
    /// Ground (bare canvas) reflectance R_g(λ), `bands` values in [0, 1].
    pub ground: Vec<f64>,
    /// RGB weights W (3 × N, row-major: `rgb_weights[c · bands + j]`), `rgb = W · R`.
    pub rgb_weights: Vec<f64>,
}

impl SpectralInputs {
    /// Number of pigments, `k.len() / bands`.
    pub fn pigments(&self) -> usize {
        self.k.len().checked_div(self.bands).unwrap_or(0)
    }

    /// `W · 𝟙`, the linear colour of a perfect white.
    pub fn white(&self) -> [f64; 3] {
        let w = &self.rgb_weights;
        let n = self.bands;
        std::array::from_fn(|c| w[c * n..(c + 1) * n].iter().sum())
    }

    /// Checks the shapes and ranges; the error names the bad field.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.bands;
        if n == 0 {
            return Err("bands must be positive".into());
        }
        if !self.k.len().is_multiple_of(n) {
            return Err(format!(
                "k has {} values, not a multiple of bands = {n}",
                self.k.len()
            ));
        }
        if self.s.len() != self.k.len() {
            return Err(format!(
                "s has {} values, k has {}",
                self.s.len(),
                self.k.len()
            ));
        }
        if self.ground.len() != n {
            return Err(format!(
                "ground has {} values, bands = {n}",
                self.ground.len()
            ));
        }
        if self.rgb_weights.len() != 3 * n {
            return Err(format!(
                "rgb_weights has {} values, 3 × bands = {}",
                self.rgb_weights.len(),
                3 * n
            ));
        }
        let bad = |v: &[f64], ok: &dyn Fn(f64) -> bool| v.iter().position(|&x| !ok(x));
        let nonneg = |x: f64| x >= 0.0 && x.is_finite();
        if let Some(i) = bad(&self.k, &nonneg) {
            return Err(format!(
                "k[{i}] = {} must be non-negative and finite",
                self.k[i]
            ));
        }
        if let Some(i) = bad(&self.s, &nonneg) {
            return Err(format!(
                "s[{i}] = {} must be non-negative and finite",
                self.s[i]
            ));
        }
        if let Some(i) = bad(&self.ground, &|x| (0.0..=1.0).contains(&x)) {
            return Err(format!(
                "ground[{i}] = {} must be in [0, 1]",
                self.ground[i]
            ));
        }
        if let Some(i) = bad(&self.rgb_weights, &|x: f64| x.is_finite()) {
            return Err(format!(
                "rgb_weights[{i}] = {} must be finite",
                self.rgb_weights[i]
            ));
        }
        Ok(())
    }
}

/// The raster a render shades (`docs/rendering.md` §1): `cols × rows` pixels of size
/// `dx × dy` (m); pixel (col, row) covers `[x0 + col·dx, x0 + (col+1)·dx] ×
/// [y1 − (row+1)·dy, y1 − row·dy]` with `origin = [x0, y1]`, so row 0 is the top (largest y).
/// Samples sit at the pixel centres.
#[derive(Clone, Copy, Debug)]
pub struct HeightField<'a> {
    pub cols: usize,
    pub rows: usize,
    pub dx: f64,
    pub dy: f64,
    /// `[x0, y1]`: the canvas x of the left edge and y of the top edge (the weave's phase).
    pub origin: [f64; 2],
    /// Paint thickness H (m) per pixel, row-major (`height[row · cols + col]`), ≥ 0.
    pub height: &'a [f64],
    /// Concentrations c_i ≥ 0 per pixel, pixel-major: `pigment[pixel · P + i]` with P the
    /// pigment count of the [`SpectralInputs`].
    pub pigment: &'a [f64],
}

impl HeightField<'_> {
    /// Checks the shapes against `pigments` and the values; the error names the bad field.
    pub fn validate(&self, pigments: usize) -> Result<(), String> {
        let pixels = self
            .cols
            .checked_mul(self.rows)
            .ok_or_else(|| format!("cols × rows overflows ({} × {})", self.cols, self.rows))?;
        if !(self.dx > 0.0 && self.dx.is_finite() && self.dy > 0.0 && self.dy.is_finite()) {
            return Err(format!(
                "dx, dy must be positive and finite, got {}, {}",
                self.dx, self.dy
            ));
        }
        if !(self.origin[0].is_finite() && self.origin[1].is_finite()) {
            return Err(format!("origin must be finite, got {:?}", self.origin));
        }
        if self.height.len() != pixels {
            return Err(format!(
                "height has {} values, cols × rows = {pixels}",
                self.height.len()
            ));
        }
        if self.pigment.len() != pixels * pigments {
            return Err(format!(
                "pigment has {} values, cols × rows × pigments = {}",
                self.pigment.len(),
                pixels * pigments
            ));
        }
        if let Some(i) = self
            .height
            .iter()
            .position(|&h| !(h >= 0.0 && h.is_finite()))
        {
            return Err(format!(
                "height[{i}] = {} must be non-negative and finite",
                self.height[i]
            ));
        }
        if let Some(i) = self
            .pigment
            .iter()
            .position(|&c| !(c >= 0.0 && c.is_finite()))
        {
            return Err(format!(
                "pigment[{i}] = {} must be non-negative and finite",
                self.pigment[i]
            ));
        }
        Ok(())
    }

    /// Canvas x of the centre of column `col`.
    pub fn x(&self, col: usize) -> f64 {
        self.origin[0] + (col as f64 + 0.5) * self.dx
    }

    /// Canvas y of the centre of row `row` (row 0 is the top).
    pub fn y(&self, row: usize) -> f64 {
        self.origin[1] - (row as f64 + 0.5) * self.dy
    }
}

/// A linear-sRGB image, row 0 at the top, `rgb[row · cols + col]`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearImage {
    pub cols: usize,
    pub rows: usize,
    pub rgb: Vec<[f64; 3]>,
}

/// Why a render was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShadeError {
    #[error("shade settings: {0}")]
    Settings(String),
    #[error("spectral inputs: {0}")]
    Spectra(String),
    #[error("height field: {0}")]
    Field(String),
}

/// Surface height `Z = H + weave` at a pixel centre (§4, §5).
fn surface_z(field: &HeightField, settings: &ShadeSettings, col: usize, row: usize) -> f64 {
    let w = surface::weave(
        field.x(col),
        field.y(row),
        settings.weave_period,
        settings.weave_amplitude,
    );
    field.height[row * field.cols + col] + w
}

/// `(∂Z/∂x, ∂Z/∂y)` at pixel (col, row): central differences, one-sided at the border (the
/// neighbour index clamped to the grid, the denominator the distance actually spanned); a
/// single column or row gives 0 (§4).
pub fn surface_gradient(
    field: &HeightField,
    settings: &ShadeSettings,
    col: usize,
    row: usize,
) -> (f64, f64) {
    let (left, right) = (col.saturating_sub(1), (col + 1).min(field.cols - 1));
    let (up, down) = (row.saturating_sub(1), (row + 1).min(field.rows - 1));
    let gx = if right > left {
        let dz = surface_z(field, settings, right, row) - surface_z(field, settings, left, row);
        dz / ((right - left) as f64 * field.dx)
    } else {
        0.0
    };
    // Rows grow toward −y: the upper neighbour has the larger y.
    let gy = if down > up {
        let dz = surface_z(field, settings, col, up) - surface_z(field, settings, col, down);
        dz / ((down - up) as f64 * field.dy)
    } else {
        0.0
    };
    (gx, gy)
}

/// The unit normal `normalize(−∂Z/∂x, −∂Z/∂y, 1)` at pixel (col, row).
pub fn surface_normal(
    field: &HeightField,
    settings: &ShadeSettings,
    col: usize,
    row: usize,
) -> [f64; 3] {
    let (gx, gy) = surface_gradient(field, settings, col, row);
    let n = (gx * gx + gy * gy + 1.0).sqrt();
    [-gx / n, -gy / n, 1.0 / n]
}

/// Diffuse albedo `W · ρ` of one pixel and its coverage α (§3).
pub fn pixel_albedo(
    h: f64,
    concentrations: &[f64],
    spectra: &SpectralInputs,
    settings: &ShadeSettings,
) -> ([f64; 3], f64) {
    let n = spectra.bands;
    let alpha = surface::coverage(h, settings.coverage_height);
    let (k1, k2) = (alpha * settings.k1, alpha * settings.k2);
    let mut albedo = [0.0; 3];
    for j in 0..n {
        let (mut k, mut s) = (0.0, 0.0);
        for (i, &c) in concentrations.iter().enumerate() {
            k += c * spectra.k[i * n + j];
            s += c * spectra.s[i * n + j];
        }
        let r = km::layer_reflectance(k, s, h, spectra.ground[j]);
        let rho = surface::saunderson_body(r, k1, k2, settings.wetness);
        for (c, a) in albedo.iter_mut().enumerate() {
            *a += spectra.rgb_weights[c * n + j] * rho;
        }
    }
    (albedo, alpha)
}

/// Shades the height field (`docs/rendering.md` §3–§5) to linear sRGB.
pub fn shade_cpu(
    field: &HeightField,
    spectra: &SpectralInputs,
    settings: &ShadeSettings,
) -> Result<LinearImage, ShadeError> {
    settings.validate().map_err(ShadeError::Settings)?;
    spectra.validate().map_err(ShadeError::Spectra)?;
    let pigments = spectra.pigments();
    field.validate(pigments).map_err(ShadeError::Field)?;

    let l = settings.light_direction();
    let half = {
        let v = [l[0], l[1], l[2] + 1.0];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / n, v[1] / n, v[2] / n]
    };
    let white = spectra.white();
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

    let mut rgb = vec![[0.0; 3]; field.cols * field.rows];
    rgb.par_chunks_mut(field.cols.max(1))
        .enumerate()
        .for_each(|(row, out)| {
            for (col, px) in out.iter_mut().enumerate() {
                let i = row * field.cols + col;
                let conc = &field.pigment[i * pigments..(i + 1) * pigments];
                let (albedo, alpha) = pixel_albedo(field.height[i], conc, spectra, settings);
                let normal = surface_normal(field, settings, col, row);
                let d = surface::diffuse_factor(dot(normal, l), l[2], settings.ambient);
                let s = surface::specular(
                    dot(normal, half),
                    settings.wetness,
                    alpha,
                    settings.specular_strength,
                    settings.specular_exponent,
                );
                *px = std::array::from_fn(|c| albedo[c] * d + s * white[c]);
            }
        });
    Ok(LinearImage {
        cols: field.cols,
        rows: field.rows,
        rgb,
    })
}
