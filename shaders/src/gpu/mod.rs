//! The GPU canvas renderer: `canvas.wgsl` (a compute shader, one invocation per pixel) and
//! its headless wgpu driver. Same model as the CPU reference [`crate::shade`]
//! (`docs/rendering.md` §3–§5), in f32, reading the same inputs:
//! [`GpuCanvasRenderer::shade`] takes the height field, spectra and [`ShadeSettings`] that
//! [`crate::shade::shade_cpu`] takes. [`GpuCanvasInputs`] is the f32 layout underneath.

use std::sync::mpsc;

use wgpu::util::DeviceExt;

mod inputs;

use crate::shade::{HeightField, ShadeSettings, SpectralInputs};

pub use inputs::{GpuCanvasInputs, GpuCanvasParams};

/// The WGSL source of the canvas shader (entry point `shade`, workgroups of 8 × 8).
pub const CANVAS_WGSL: &str = include_str!("canvas.wgsl");

/// Workgroup edge of `canvas.wgsl` (`@workgroup_size(8, 8, 1)`).
pub const WORKGROUP: u32 = 8;

/// What went wrong on the GPU side.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter found ({tried}); a Vulkan, Metal, DX12 or GL driver is required, \
         e.g. the lavapipe software adapter on Debian: apt-get install mesa-vulkan-drivers libvulkan1"
    )]
    NoAdapter { tried: String },
    #[error("the adapter {adapter} refused a device: {reason}")]
    Device { adapter: String, reason: String },
    #[error("invalid canvas inputs: {0}")]
    Input(String),
    #[error("canvas too large for this device: {0}")]
    TooLarge(String),
    #[error("wgpu reported an error: {0}")]
    Wgpu(String),
    #[error("reading the image back failed: {0}")]
    Readback(String),
}

/// The uniform block of `canvas.wgsl` (`struct Params`): 24 four-byte scalars, 96 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniform {
    cols: u32,
    rows: u32,
    pigments: u32,
    bands: u32,
    row_base: u32,
    tile_rows: u32,
    height_row0: u32,
    _pad0: u32,
    dx: f32,
    dy: f32,
    phase_x: f32,
    phase_y: f32,
    light: [f32; 3],
    ambient: f32,
    wetness: f32,
    k1: f32,
    k2: f32,
    coverage_height: f32,
    specular_strength: f32,
    specular_exponent: f32,
    weave_period: f32,
    weave_amplitude: f32,
}

/// A headless wgpu device with the canvas pipeline built once and reused by every render.
pub struct GpuCanvasRenderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    info: wgpu::AdapterInfo,
    /// Largest storage binding used (bytes); images needing more are shaded in row bands.
    max_binding: u64,
    max_groups: u32,
}

impl GpuCanvasRenderer {
    /// Opens a headless adapter (no surface) and builds the pipeline. `WGPU_BACKEND` picks
    /// the backends when set; otherwise Vulkan/Metal/DX12 are tried first and GL only if they
    /// offer nothing (GL probing is noisy on headless machines). On each, any adapter is
    /// asked for, then a software fallback.
    pub fn new() -> Result<Self, GpuError> {
        let attempts = match wgpu::Backends::from_env() {
            Some(env) => vec![env],
            None => vec![wgpu::Backends::PRIMARY, wgpu::Backends::SECONDARY],
        };
        let mut tried = Vec::new();
        let mut adapter = None;
        'backends: for backends in attempts {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            desc.backends = backends;
            let instance = wgpu::Instance::new(desc);
            for fallback in [false, true] {
                let options = wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: fallback,
                    compatible_surface: None,
                    apply_limit_buckets: false,
                };
                match pollster::block_on(instance.request_adapter(&options)) {
                    Ok(a) => {
                        adapter = Some(a);
                        break 'backends;
                    }
                    Err(e) => tried.push(format!(
                        "{} adapter on {backends:?}: {e}",
                        if fallback {
                            "a fallback (software)"
                        } else {
                            "any"
                        }
                    )),
                }
            }
            let listed = pollster::block_on(instance.enumerate_adapters(backends));
            tried.push(format!(
                "{} adapter(s) enumerated on {backends:?}",
                listed.len()
            ));
        }
        let Some(adapter) = adapter else {
            return Err(GpuError::NoAdapter {
                tried: tried.join("; "),
            });
        };
        let info = adapter.get_info();
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("furrow canvas"),
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device {
            adapter: describe(&info),
            reason: e.to_string(),
        })?;

        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("canvas.wgsl"),
            source: wgpu::ShaderSource::Wgsl(CANVAS_WGSL.into()),
        });
        let storage = |binding: u32, read_only: bool| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let mut entries = vec![wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(size_of::<Uniform>() as u64),
            },
            count: None,
        }];
        entries.extend((1..=6).map(|b| storage(b, true)));
        entries.push(storage(7, false));
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("canvas bindings"),
            entries: &entries,
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("canvas"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("canvas shade"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("shade"),
            compilation_options: Default::default(),
            cache: None,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Wgpu(format!("building the canvas pipeline: {e}")));
        }
        let max_binding = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        Ok(Self {
            device,
            queue,
            layout,
            pipeline,
            info,
            max_binding,
            max_groups: limits.max_compute_workgroups_per_dimension,
        })
    }

    /// The adapter in use, e.g. `llvmpipe (LLVM 19.1.7, 256 bits) (Cpu, Vulkan)`.
    pub fn adapter(&self) -> String {
        describe(&self.info)
    }

    /// Whether the adapter is a software rasteriser on the CPU (lavapipe, WARP, SwiftShader):
    /// correct, but no faster than the CPU reference renderer.
    pub fn is_software(&self) -> bool {
        self.info.device_type == wgpu::DeviceType::Cpu
    }

    /// Caps the storage bindings at `bytes` (at most the device's limit), so images are
    /// shaded in smaller row bands; for testing the banding.
    pub fn with_max_binding_bytes(mut self, bytes: u64) -> Self {
        self.max_binding = self.max_binding.min(bytes).max(16);
        self
    }

    /// Shades `field` as [`crate::shade::shade_cpu`] does, on the GPU in f32; returns
    /// linear RGB (alpha 1) per pixel, row-major, row 0 = top.
    pub fn shade(
        &self,
        field: &HeightField,
        spectra: &SpectralInputs,
        settings: &ShadeSettings,
    ) -> Result<Vec<[f32; 4]>, GpuError> {
        let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
        let (height, pigment) = (f32s(field.height), f32s(field.pigment));
        let (k, s, ground, w) = (
            f32s(&spectra.k),
            f32s(&spectra.s),
            f32s(&spectra.ground),
            f32s(&spectra.rgb_weights),
        );
        self.render(&GpuCanvasInputs {
            params: GpuCanvasParams::new(field, spectra, settings),
            height: &height,
            pigment: &pigment,
            k: &k,
            s: &s,
            ground: &ground,
            rgb_weights: &w,
        })
    }

    /// Shades the canvas; returns linear RGB (alpha 1) per pixel, row-major, row 0 = top.
    pub fn render(&self, inputs: &GpuCanvasInputs) -> Result<Vec<[f32; 4]>, GpuError> {
        let p = &inputs.params;
        check(inputs)?;
        let (cols, rows) = (p.cols as u64, p.rows as u64);
        if cols == 0 || rows == 0 {
            return Ok(Vec::new());
        }
        // Rows per band: every per-row buffer within the binding limit, the dispatch within
        // the workgroup-count limit.
        let per_row = [cols * 16, cols * 4 * p.pigments as u64, cols * 4];
        let mut band = rows;
        for (i, bytes) in per_row.iter().enumerate() {
            if *bytes > 0 {
                // The height band carries one halo row above and below.
                let halo = if i == 2 { 2 } else { 0 };
                band = band.min((self.max_binding / bytes).saturating_sub(halo));
            }
        }
        band = band.min(self.max_groups as u64 * WORKGROUP as u64);
        let spectra = (p.pigments as u64) * (p.bands as u64) * 4;
        if band == 0
            || spectra > self.max_binding
            || cols.div_ceil(WORKGROUP as u64) > self.max_groups as u64
        {
            return Err(GpuError::TooLarge(format!(
                "{cols} × {rows} pixels, {} pigments × {} bands: one row or the spectra exceed \
                 the {} byte storage binding limit or {} workgroups",
                p.pigments, p.bands, self.max_binding, self.max_groups
            )));
        }

        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let result = self.render_bands(inputs, band as u32);
        let oom = pollster::block_on(oom.pop());
        let validation = pollster::block_on(scope.pop());
        if let Some(e) = oom.or(validation) {
            return Err(GpuError::Wgpu(e.to_string()));
        }
        result
    }

    fn render_bands(&self, inputs: &GpuCanvasInputs, band: u32) -> Result<Vec<[f32; 4]>, GpuError> {
        let p = &inputs.params;
        let (cols, rows, npig) = (p.cols as usize, p.rows as usize, p.pigments as usize);
        let device = &self.device;
        let init = |label: &str, data: &[f32], usage: wgpu::BufferUsages| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(padded(data).as_ref()),
                usage,
            })
        };
        let fixed = wgpu::BufferUsages::STORAGE;
        let k = init("K", inputs.k, fixed);
        let s = init("S", inputs.s, fixed);
        let ground = init("ground", inputs.ground, fixed);
        let weights = init("W", inputs.rgb_weights, fixed);

        let band_rows = band as usize;
        let banded = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let buffer = |label: &str, bytes: usize, usage: wgpu::BufferUsages| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: (bytes.max(16)).next_multiple_of(4) as u64,
                usage,
                mapped_at_creation: false,
            })
        };
        let height = buffer("height", cols * (band_rows + 2).min(rows) * 4, banded);
        let pigment = buffer("pigment", cols * band_rows * npig * 4, banded);
        let out_bytes = cols * band_rows * 16;
        let out = buffer(
            "rgb",
            out_bytes,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        );
        let staging = buffer(
            "rgb readback",
            out_bytes,
            wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        );
        let uniform = buffer(
            "params",
            size_of::<Uniform>(),
            wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        );
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("canvas"),
            layout: &self.layout,
            entries: &[&uniform, &height, &pigment, &k, &s, &ground, &weights, &out]
                .iter()
                .enumerate()
                .map(|(i, b)| wgpu::BindGroupEntry {
                    binding: i as u32,
                    resource: b.as_entire_binding(),
                })
                .collect::<Vec<_>>(),
        });

        let mut uniform_data = uniform_of(p);
        let mut image = Vec::with_capacity(cols * rows);
        let mut r0 = 0usize;
        while r0 < rows {
            let r1 = (r0 + band_rows).min(rows);
            let (h0, h1) = (r0.saturating_sub(1), (r1 + 1).min(rows));
            uniform_data.row_base = r0 as u32;
            uniform_data.tile_rows = (r1 - r0) as u32;
            uniform_data.height_row0 = h0 as u32;
            self.queue
                .write_buffer(&uniform, 0, bytemuck::bytes_of(&uniform_data));
            self.queue.write_buffer(
                &height,
                0,
                bytemuck::cast_slice(&inputs.height[h0 * cols..h1 * cols]),
            );
            let conc = &inputs.pigment[r0 * cols * npig..r1 * cols * npig];
            if !conc.is_empty() {
                self.queue
                    .write_buffer(&pigment, 0, bytemuck::cast_slice(conc));
            }
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("canvas"),
            });
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("canvas shade"),
                    timestamp_writes: None,
                });
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &bind, &[]);
                pass.dispatch_workgroups(
                    (cols as u32).div_ceil(WORKGROUP),
                    ((r1 - r0) as u32).div_ceil(WORKGROUP),
                    1,
                );
            }
            let bytes = ((r1 - r0) * cols * 16) as u64;
            encoder.copy_buffer_to_buffer(&out, 0, &staging, 0, bytes);
            self.queue.submit([encoder.finish()]);

            let slice = staging.slice(..bytes);
            let (tx, rx) = mpsc::channel();
            slice.map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
            device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            rx.recv()
                .map_err(|e| GpuError::Readback(e.to_string()))?
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            {
                let view = slice
                    .get_mapped_range()
                    .map_err(|e| GpuError::Readback(e.to_string()))?;
                image.extend_from_slice(bytemuck::cast_slice::<u8, [f32; 4]>(&view));
            }
            staging.unmap();
            r0 = r1;
        }
        Ok(image)
    }
}

fn describe(info: &wgpu::AdapterInfo) -> String {
    format!("{} ({:?}, {:?})", info.name, info.device_type, info.backend)
}

/// Storage bindings may not be empty: pad to at least four values.
fn padded(data: &[f32]) -> std::borrow::Cow<'_, [f32]> {
    if data.len() >= 4 {
        data.into()
    } else {
        let mut v = data.to_vec();
        v.resize(4, 0.0);
        v.into()
    }
}

fn uniform_of(p: &GpuCanvasParams) -> Uniform {
    let [lx, ly, lz] = p.light.map(f64::from);
    let n = (lx * lx + ly * ly + lz * lz).sqrt();
    // The weave phase of the edges, reduced in f64 so a canvas far from the origin keeps
    // its f32 precision.
    let period = p.weave_period as f64;
    let phase = |v: f64| (v / period).rem_euclid(1.0) as f32;
    Uniform {
        cols: p.cols,
        rows: p.rows,
        pigments: p.pigments,
        bands: p.bands,
        row_base: 0,
        tile_rows: 0,
        height_row0: 0,
        _pad0: 0,
        dx: p.dx,
        dy: p.dy,
        phase_x: phase(p.origin[0]),
        phase_y: phase(p.origin[1]),
        light: [(lx / n) as f32, (ly / n) as f32, (lz / n) as f32],
        ambient: p.ambient,
        wetness: p.wetness,
        k1: p.k1,
        k2: p.k2,
        coverage_height: p.coverage_height,
        specular_strength: p.specular_strength,
        specular_exponent: p.specular_exponent,
        weave_period: p.weave_period,
        weave_amplitude: p.weave_amplitude,
    }
}

/// Shapes and the values the shader relies on (finite, light above the canvas).
fn check(inputs: &GpuCanvasInputs) -> Result<(), GpuError> {
    let p = &inputs.params;
    let pixels = p.cols as usize * p.rows as usize;
    let (npig, bands) = (p.pigments as usize, p.bands as usize);
    let shape = |name: &str, got: usize, want: usize| {
        if got == want {
            Ok(())
        } else {
            Err(GpuError::Input(format!(
                "{name} has {got} values, expected {want}"
            )))
        }
    };
    shape("height", inputs.height.len(), pixels)?;
    shape("pigment", inputs.pigment.len(), pixels * npig)?;
    shape("k", inputs.k.len(), npig * bands)?;
    shape("s", inputs.s.len(), npig * bands)?;
    shape("ground", inputs.ground.len(), bands)?;
    shape("rgb_weights", inputs.rgb_weights.len(), 3 * bands)?;
    let [lx, ly, lz] = p.light;
    if !(lz > 0.0 && lx.is_finite() && ly.is_finite() && lz.is_finite()) {
        return Err(GpuError::Input(format!(
            "light must be finite with z > 0, got {:?}",
            p.light
        )));
    }
    let positive = [
        ("dx", p.dx),
        ("dy", p.dy),
        ("coverage_height", p.coverage_height),
        ("weave_period", p.weave_period),
    ];
    for (name, v) in positive {
        if !(v > 0.0 && v.is_finite()) {
            return Err(GpuError::Input(format!(
                "{name} must be positive and finite, got {v}"
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_matches_the_wgsl_struct() {
        // Every field of `struct Params` is a 4-byte scalar, in the order of `Uniform`.
        let body = CANVAS_WGSL
            .split("struct Params {")
            .nth(1)
            .unwrap()
            .split("};")
            .next()
            .unwrap();
        let fields: Vec<&str> = body
            .lines()
            .filter_map(|l| l.split("//").next().unwrap().trim().strip_suffix(','))
            .collect();
        assert_eq!(fields.len() * 4, size_of::<Uniform>());
        assert_eq!(size_of::<Uniform>() % 16, 0);
        assert!(
            fields
                .iter()
                .all(|f| f.ends_with(": u32") || f.ends_with(": f32")),
            "{fields:?}"
        );
        assert_eq!(fields[0], "cols: u32");
        assert_eq!(fields[23], "weave_amplitude: f32");
        assert!(CANVAS_WGSL.contains("@compute @workgroup_size(8, 8, 1)"));
    }

    #[test]
    fn inputs_are_checked_before_any_device_work() {
        let params = GpuCanvasParams {
            cols: 2,
            rows: 1,
            pigments: 1,
            bands: 2,
            dx: 1e-4,
            dy: 1e-4,
            origin: [0.0, 0.0],
            light: [0.0, 0.0, 1.0],
            ambient: 0.3,
            wetness: 1.0,
            k1: 0.04,
            k2: 0.6,
            coverage_height: 5e-6,
            specular_strength: 0.5,
            specular_exponent: 60.0,
            weave_period: 8e-4,
            weave_amplitude: 0.0,
        };
        let ok = GpuCanvasInputs {
            params,
            height: &[0.0; 2],
            pigment: &[1.0; 2],
            k: &[1.0; 2],
            s: &[1.0; 2],
            ground: &[0.5; 2],
            rgb_weights: &[0.1; 6],
        };
        assert!(check(&ok).is_ok());
        let err = check(&GpuCanvasInputs {
            rgb_weights: &[0.1; 5],
            ..ok
        })
        .unwrap_err();
        assert!(err.to_string().contains("rgb_weights"), "{err}");
        let bad = GpuCanvasParams { dx: 0.0, ..params };
        assert!(
            check(&GpuCanvasInputs { params: bad, ..ok })
                .unwrap_err()
                .to_string()
                .contains("dx")
        );
        // The weave phase of the edges is reduced in f64 (to the f32 period's precision).
        let far = uniform_of(&GpuCanvasParams {
            origin: [0.1 + 2e-4, -3e-4],
            ..params
        });
        assert!((far.phase_x - 0.25).abs() < 1e-4, "{}", far.phase_x);
        assert!((far.phase_y - 0.625).abs() < 1e-4, "{}", far.phase_y);
    }
}
