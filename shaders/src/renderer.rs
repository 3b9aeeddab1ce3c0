//! Canvas images of the paint (`docs/rendering.md`): rasterise the paint complex, look up
//! the pigments, shade with the CPU reference or the GPU, and write an sRGB PNG (8 or 16
//! bits) atomically. The replay and the painter's view both render through this.
//!
//! Everything that can be wrong with a request (size, illuminant, pigment names, shading
//! settings, a GPU asked for and absent) is found by [`CanvasRenderer::new`], before the
//! simulation runs.

use std::io::Cursor;
use std::path::Path;

use furrow_core::complex::Complex;
use furrow_core::output::write_atomic;

use crate::gpu::{GpuCanvasRenderer, GpuError};
use crate::pigment::{Illuminant, PigmentError, PigmentSet, color, rgb_weights};
use crate::raster::{CanvasRaster, RasterError, RasterGrid, rasterize};
use crate::shade::{HeightField, ShadeError, ShadeSettings, SpectralInputs, shade_cpu};

/// Why a canvas image could not be made.
#[derive(Debug, thiserror::Error)]
pub enum CanvasError {
    /// A request that cannot be met (its message names the option or key).
    #[error("{0}")]
    Request(String),
    /// The pigments could not be loaded or looked up (`context` names the file and key).
    #[error("{context}: {cause}")]
    Pigment {
        context: String,
        cause: PigmentError,
    },
    /// The paint could not be rasterised.
    #[error(transparent)]
    Raster(#[from] RasterError),
    /// The CPU shading refused its inputs.
    #[error(transparent)]
    Shade(#[from] ShadeError),
    /// The GPU failed.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// The PNG could not be encoded.
    #[error("PNG encoding failed: {0}")]
    Png(image::ImageError),
    /// The image could not be written.
    #[error("cannot write {path}: {cause}")]
    Write { path: String, cause: std::io::Error },
}

// By hand rather than `#[from]`: the message holds the encoder's, which a source would
// repeat in an error chain.
impl From<image::ImageError> for CanvasError {
    fn from(e: image::ImageError) -> Self {
        CanvasError::Png(e)
    }
}

type Result<T> = std::result::Result<T, CanvasError>;

fn bail<T>(message: String) -> Result<T> {
    Err(CanvasError::Request(message))
}

/// Default image resolution: pixels per millimetre of canvas.
pub const DEFAULT_SCALE: f64 = 16.0;

/// Largest image side accepted (pixels).
pub const MAX_SIDE: usize = 16384;

/// Which renderer shades the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RendererChoice {
    /// A hardware GPU when one is found, else the CPU reference (a software adapter such
    /// as lavapipe is no faster than it; said on stderr).
    Auto,
    /// The CPU reference (deterministic, bit-identical for any thread count).
    Cpu,
    /// The GPU (wgpu); an error when no adapter is found.
    Gpu,
}

/// The image size for a canvas of `width × height` metres: `--width/--height` in pixels
/// (one of them alone keeps the canvas aspect), or `--scale` pixels per millimetre.
pub fn image_size(
    canvas: [f64; 2],
    width: Option<usize>,
    height: Option<usize>,
    scale: Option<f64>,
) -> Result<(usize, usize)> {
    let aspect = canvas[1] / canvas[0];
    let side = |what: &str, v: usize| -> Result<usize> {
        if v == 0 || v > MAX_SIDE {
            return bail(format!(
                "--{what} must be between 1 and {MAX_SIDE} pixels, got {v}"
            ));
        }
        Ok(v)
    };
    let from = |v: f64| (v.round() as usize).clamp(1, MAX_SIDE);
    match (width, height, scale) {
        (Some(_), _, Some(_)) | (_, Some(_), Some(_)) => {
            bail("--scale cannot be combined with --width or --height".to_string())
        }
        (Some(w), Some(h), None) => Ok((side("width", w)?, side("height", h)?)),
        (Some(w), None, None) => Ok((side("width", w)?, from(w as f64 * aspect))),
        (None, Some(h), None) => Ok((from(h as f64 / aspect), side("height", h)?)),
        (None, None, s) => {
            let s = s.unwrap_or(DEFAULT_SCALE);
            if !(s > 0.0 && s.is_finite()) {
                return bail(format!(
                    "--scale must be a positive number of pixels per millimetre, got {s}"
                ));
            }
            let (w, h) = (canvas[0] * 1e3 * s, canvas[1] * 1e3 * s);
            if w > MAX_SIDE as f64 || h > MAX_SIDE as f64 {
                return bail(format!(
                    "--scale {s} gives a {w:.0} × {h:.0} image; the largest side is {MAX_SIDE}"
                ));
            }
            Ok((from(w), from(h)))
        }
    }
}

/// An sRGB image ready to encode: linear RGB per pixel, row 0 at the top.
pub struct Image {
    pub cols: usize,
    pub rows: usize,
    pub rgb: Vec<[f64; 3]>,
}

/// Renders canvas images of one stroke file at one size.
pub struct CanvasRenderer {
    grid: RasterGrid,
    channel: String,
    spectra: SpectralInputs,
    settings: ShadeSettings,
    gpu: Option<GpuCanvasRenderer>,
    smoothing: f64,
    /// Figures of the last raster (volume on the grid, volume off it).
    pub last_volume: (f64, f64),
}

/// What a render request names, checked by [`CanvasRenderer::new`].
pub struct RenderRequest<'a> {
    /// The stroke file's pigment names (channel order) and where they came from.
    pub pigments: &'a [String],
    pub file_name: &'a str,
    /// Canvas extent (m).
    pub canvas: [f64; 2],
    /// Image size (pixels).
    pub size: (usize, usize),
    /// A user pigment table (CSV) instead of the shipped set.
    pub pigment_table: Option<&'a Path>,
    pub illuminant: &'a str,
    pub settings: ShadeSettings,
    pub renderer: RendererChoice,
    /// Name of the complex's pigment channel.
    pub channel: &'a str,
    /// σ (m) of the blur below the mesh resolution before shading (`raster::smooth`).
    pub smoothing: f64,
    pub quiet: bool,
}

impl CanvasRenderer {
    /// Checks the request and opens the GPU if one is wanted.
    pub fn new(req: RenderRequest) -> Result<Self> {
        let set = match req.pigment_table {
            Some(p) => PigmentSet::load_csv(p).map_err(|cause| CanvasError::Pigment {
                context: format!("--pigments {}", p.display()),
                cause,
            })?,
            None => PigmentSet::default_set(),
        };
        let set = set
            .subset(req.pigments)
            .map_err(|cause| CanvasError::Pigment {
                context: format!("{}: `pigments`", req.file_name),
                cause,
            })?;
        let illuminant =
            Illuminant::from_name(req.illuminant).map_err(|cause| CanvasError::Pigment {
                context: "--illuminant".to_string(),
                cause,
            })?;
        if !(req.smoothing >= 0.0 && req.smoothing.is_finite()) {
            return bail(format!(
                "--smoothing must be a length ≥ 0 in metres, got {}",
                req.smoothing
            ));
        }
        req.settings
            .validate()
            .map_err(|e| CanvasError::Request(format!("shading settings: {e}")))?;
        let grid = RasterGrid::covering(
            0.0,
            0.0,
            req.canvas[0],
            req.canvas[1],
            req.size.0,
            req.size.1,
        )?;
        let spectra = spectral_inputs(&set, illuminant);
        let gpu = match req.renderer {
            RendererChoice::Cpu => None,
            RendererChoice::Gpu => Some(GpuCanvasRenderer::new()?),
            RendererChoice::Auto => match GpuCanvasRenderer::new() {
                Ok(g) if !g.is_software() => Some(g),
                Ok(g) => {
                    if !req.quiet {
                        eprintln!(
                            "furrow: rendering on the CPU (the only adapter, {}, is software)",
                            g.adapter()
                        );
                    }
                    None
                }
                Err(e) => {
                    if !req.quiet {
                        eprintln!("furrow: rendering on the CPU ({e})");
                    }
                    None
                }
            },
        };
        Ok(CanvasRenderer {
            grid,
            channel: req.channel.to_string(),
            spectra,
            settings: req.settings,
            gpu,
            smoothing: req.smoothing,
            last_volume: (0.0, 0.0),
        })
    }

    /// Which renderer shades: "cpu" or the GPU adapter's name.
    pub fn renderer_name(&self) -> String {
        match &self.gpu {
            Some(g) => format!("gpu ({})", g.adapter()),
            None => "cpu".to_string(),
        }
    }

    /// Rasterises `complex` onto the canvas grid and smooths it below the mesh resolution.
    pub fn raster(&self, complex: &Complex) -> Result<CanvasRaster> {
        let r = rasterize(complex, Some(&self.channel), &self.grid)?;
        Ok(r.smoothed(self.smoothing))
    }

    /// Rasterises and shades `complex`.
    pub fn render(&mut self, complex: &Complex) -> Result<Image> {
        let raster = self.raster(complex)?;
        self.last_volume = (raster.total_volume(), raster.volume_outside);
        self.shade(&raster)
    }

    /// Shades a raster of this renderer's grid.
    pub fn shade(&self, raster: &CanvasRaster) -> Result<Image> {
        let g = &raster.grid;
        let (cols, rows) = (g.cols, g.rows);
        let field = HeightField {
            cols,
            rows,
            dx: g.dx(),
            dy: g.dy(),
            origin: [g.x0, g.y1],
            height: &raster.height,
            pigment: &raster.pigment,
        };
        match &self.gpu {
            None => {
                let img = shade_cpu(&field, &self.spectra, &self.settings)?;
                Ok(Image {
                    cols,
                    rows,
                    rgb: img.rgb,
                })
            }
            Some(gpu) => {
                let out = gpu.shade(&field, &self.spectra, &self.settings)?;
                Ok(Image {
                    cols,
                    rows,
                    rgb: out
                        .iter()
                        .map(|p| [p[0] as f64, p[1] as f64, p[2] as f64])
                        .collect(),
                })
            }
        }
    }
}

/// The renderers' spectral inputs from a pigment set under an illuminant.
pub fn spectral_inputs(set: &PigmentSet, illuminant: Illuminant) -> SpectralInputs {
    let w = rgb_weights(illuminant);
    SpectralInputs {
        bands: crate::pigment::BANDS,
        k: set.k.iter().flatten().copied().collect(),
        s: set.s.iter().flatten().copied().collect(),
        ground: set.ground.to_vec(),
        rgb_weights: w.iter().flatten().copied().collect(),
    }
}

/// Encodes `image` as an sRGB PNG (8 or 16 bits per channel).
pub fn encode_png(image: &Image, sixteen: bool) -> Result<Vec<u8>> {
    let (w, h) = (image.cols as u32, image.rows as u32);
    let mut bytes = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(Cursor::new(&mut bytes));
    if sixteen {
        let data: Vec<u16> = image
            .rgb
            .iter()
            .flat_map(|p| p.map(color::quantize_16))
            .collect();
        let buf = image::ImageBuffer::<image::Rgb<u16>, _>::from_raw(w, h, data)
            .expect("the buffer holds cols × rows pixels");
        buf.write_with_encoder(encoder)?;
    } else {
        let data: Vec<u8> = image
            .rgb
            .iter()
            .flat_map(|p| p.map(color::quantize_8))
            .collect();
        let buf =
            image::RgbImage::from_raw(w, h, data).expect("the buffer holds cols × rows pixels");
        buf.write_with_encoder(encoder)?;
    }
    Ok(bytes)
}

/// Writes `image` to `path` as PNG, atomically (a temporary file renamed into place).
pub fn write_png(path: &Path, image: &Image, sixteen: bool) -> Result<()> {
    let bytes = encode_png(image, sixteen)?;
    write_atomic(path, &bytes).map_err(|cause| CanvasError::Write {
        path: path.display().to_string(),
        cause,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_from_scale_width_or_height_keeps_the_aspect() {
        let c = [0.04, 0.02];
        assert_eq!(image_size(c, None, None, None).unwrap(), (640, 320));
        assert_eq!(image_size(c, None, None, Some(10.0)).unwrap(), (400, 200));
        assert_eq!(image_size(c, Some(100), None, None).unwrap(), (100, 50));
        assert_eq!(image_size(c, None, Some(100), None).unwrap(), (200, 100));
        assert_eq!(image_size(c, Some(30), Some(40), None).unwrap(), (30, 40));
        assert!(image_size(c, Some(0), None, None).is_err());
        assert!(image_size(c, Some(10), None, Some(1.0)).is_err());
        assert!(image_size(c, None, None, Some(f64::NAN)).is_err());
        assert!(image_size(c, None, None, Some(1e6)).is_err());
    }

    #[test]
    fn png_round_trips_8_and_16_bits() {
        let image = Image {
            cols: 2,
            rows: 1,
            rgb: vec![[0.0, 0.5, 1.0], [0.2, 0.2, 0.2]],
        };
        for sixteen in [false, true] {
            let bytes = encode_png(&image, sixteen).unwrap();
            let back = image::load_from_memory(&bytes).unwrap();
            assert_eq!((back.width(), back.height()), (2, 1));
            let px = back.to_rgb16();
            let want = |u: f64| {
                if sixteen {
                    color::quantize_16(u)
                } else {
                    color::quantize_8(u) as u16 * 257
                }
            };
            assert_eq!(px.get_pixel(0, 0).0, [want(0.0), want(0.5), want(1.0)]);
        }
    }
}
