//! The GPU canvas renderer agrees with the CPU reference (`docs/rendering.md`): a synthetic
//! scene (Gaussian bumps, a ridge/trough pattern, bare canvas, four smooth pigments, W from
//! Gaussian fits of the CIE 1931 CMFs under a 6504 K Planckian), shaded both ways, encoded to
//! 8-bit sRGB and compared with FLIP (mean ≤ 0.01, the threshold).
//!
//! These tests need a GPU adapter; lavapipe (software Vulkan) is enough:
//! `apt-get install mesa-vulkan-drivers libvulkan1`. Without one they fail, never skip.

use furrow_shaders::gpu::{GpuCanvasInputs, GpuCanvasParams, GpuCanvasRenderer};
use furrow_shaders::shade::{
    HeightField, LinearImage, ShadeSettings, SpectralInputs, encode, shade_cpu,
};

const BANDS: usize = 36;

fn renderer() -> GpuCanvasRenderer {
    match GpuCanvasRenderer::new() {
        Ok(r) => r,
        Err(e) => panic!(
            "\n\nthe CPU/GPU agreement tests need a GPU adapter and found none.\n{e}\n\
             On Debian, the lavapipe software adapter is enough: \
             apt-get install mesa-vulkan-drivers libvulkan1\n\n"
        ),
    }
}

fn wavelength(j: usize) -> f64 {
    380.0 + 10.0 * j as f64
}

/// Piecewise Gaussian of Wyman, Sloan & Shirley (2013).
fn g(l: f64, mu: f64, s1: f64, s2: f64) -> f64 {
    let s = if l < mu { s1 } else { s2 };
    (-0.5 * ((l - mu) / s).powi(2)).exp()
}

fn cmf(l: f64) -> [f64; 3] {
    [
        1.056 * g(l, 599.8, 37.9, 31.0) + 0.362 * g(l, 442.0, 16.0, 26.7)
            - 0.065 * g(l, 501.1, 20.4, 26.2),
        0.821 * g(l, 568.8, 46.9, 40.5) + 0.286 * g(l, 530.9, 16.3, 31.1),
        1.217 * g(l, 437.0, 11.8, 36.0) + 0.681 * g(l, 459.0, 26.0, 13.8),
    ]
}

/// W = M_sRGB · CMF · diag(I) / Σ I ȳ, with I a 6504 K Planckian.
fn rgb_weights() -> Vec<f64> {
    let planck = |l: f64| {
        let l = l * 1e-9;
        1.0 / (l.powi(5) * ((1.4388e-2 / (l * 6504.0)).exp() - 1.0))
    };
    let m = [
        [3.2406, -1.5372, -0.4986],
        [-0.9689, 1.8758, 0.0415],
        [0.0557, -0.2040, 1.0570],
    ];
    let norm: f64 = (0..BANDS)
        .map(|j| planck(wavelength(j)) * cmf(wavelength(j))[1])
        .sum();
    let mut w = vec![0.0; 3 * BANDS];
    for j in 0..BANDS {
        let xyz = cmf(wavelength(j));
        let i = planck(wavelength(j)) / norm;
        for c in 0..3 {
            w[c * BANDS + j] = i * (m[c][0] * xyz[0] + m[c][1] * xyz[1] + m[c][2] * xyz[2]);
        }
    }
    w
}

fn sigmoid(l: f64, centre: f64, width: f64) -> f64 {
    1.0 / (1.0 + (-(l - centre) / width).exp())
}

/// Four pigments with smooth spectra: a white, an ultramarine-like blue (absorbs long
/// wavelengths), a yellow (absorbs short ones), a red (absorbs the middle and short).
fn spectra() -> SpectralInputs {
    let mut k = Vec::new();
    let mut s = Vec::new();
    for p in 0..4 {
        for j in 0..BANDS {
            let l = wavelength(j);
            let (kk, ss) = match p {
                0 => (80.0 + 400.0 * (1.0 - sigmoid(l, 420.0, 12.0)), 6.0e4),
                1 => (2.0e3 + 9.0e4 * sigmoid(l, 520.0, 25.0), 1.5e4),
                2 => (1.0e5 * (1.0 - sigmoid(l, 500.0, 15.0)) + 500.0, 3.0e4),
                _ => (
                    6.0e4 * g(l, 520.0, 60.0, 35.0) + 1.0e3,
                    2.0e4 + 1.0e4 * sigmoid(l, 600.0, 40.0),
                ),
            };
            k.push(kk);
            s.push(ss);
        }
    }
    SpectralInputs {
        bands: BANDS,
        k,
        s,
        ground: (0..BANDS)
            .map(|j| 0.72 + 0.12 * sigmoid(wavelength(j), 470.0, 30.0))
            .collect(),
        rgb_weights: rgb_weights(),
    }
}

struct Scene {
    n: usize,
    dx: f64,
    height: Vec<f64>,
    pigment: Vec<f64>,
}

/// n × n pixels over a 1 cm square: Gaussian bumps up to 1 mm, a ridge/trough swirl, thin
/// feathered edges down to bare canvas, concentrations varying smoothly.
fn scene(n: usize) -> Scene {
    let dx = 0.01 / n as f64;
    let mut height = Vec::with_capacity(n * n);
    let mut pigment = Vec::with_capacity(n * n * 4);
    let bumps = [
        (0.3, 0.35, 0.12, 1.0e-3),
        (0.7, 0.6, 0.08, 6.0e-4),
        (0.45, 0.75, 0.05, 3.0e-4),
        (0.8, 0.2, 0.1, 2.0e-4),
    ];
    for row in 0..n {
        for col in 0..n {
            let (u, v) = (
                (col as f64 + 0.5) / n as f64,
                1.0 - (row as f64 + 0.5) / n as f64,
            );
            let mut h: f64 = bumps
                .iter()
                .map(|&(cx, cy, r, a)| {
                    a * (-((u - cx).powi(2) + (v - cy).powi(2)) / (2.0 * r * r)).exp()
                })
                .sum();
            // Ridges and troughs of a brushed band across the middle.
            let band = (-((v - 0.5 - 0.15 * (6.0 * u).sin()) / 0.12).powi(2)).exp();
            h += band * 1.5e-4 * (1.0 + (40.0 * u + 10.0 * v).sin());
            // Feather to bare canvas toward the lower left corner.
            let edge = ((u + v - 0.35) / 0.15).clamp(0.0, 1.0);
            h = (h * edge - 2.0e-6).max(0.0);
            height.push(h);
            let c = [
                0.5 + 0.5 * (3.0 * u).cos().powi(2),
                0.8 * sigmoid(u, 0.55, 0.08),
                0.9 * sigmoid(v, 0.6, 0.1) * (1.0 - u),
                0.6 * (-((u - 0.75).powi(2) + (v - 0.35).powi(2)) / 0.02).exp(),
            ];
            pigment.extend(c);
        }
    }
    Scene {
        n,
        dx,
        height,
        pigment,
    }
}

impl Scene {
    fn field(&self) -> HeightField<'_> {
        HeightField {
            cols: self.n,
            rows: self.n,
            dx: self.dx,
            dy: self.dx,
            origin: [0.123, 0.456],
            height: &self.height,
            pigment: &self.pigment,
        }
    }
}

/// The f32 layout under [`GpuCanvasRenderer::shade`], for the tests that edit it.
struct GpuData {
    params: GpuCanvasParams,
    height: Vec<f32>,
    pigment: Vec<f32>,
    k: Vec<f32>,
    s: Vec<f32>,
    ground: Vec<f32>,
    w: Vec<f32>,
}

fn f32s(v: &[f64]) -> Vec<f32> {
    v.iter().map(|&x| x as f32).collect()
}

fn gpu_data(f: &HeightField, sp: &SpectralInputs, st: &ShadeSettings) -> GpuData {
    GpuData {
        params: GpuCanvasParams::new(f, sp, st),
        height: f32s(f.height),
        pigment: f32s(f.pigment),
        k: f32s(&sp.k),
        s: f32s(&sp.s),
        ground: f32s(&sp.ground),
        w: f32s(&sp.rgb_weights),
    }
}

impl GpuData {
    fn inputs(&self) -> GpuCanvasInputs<'_> {
        GpuCanvasInputs {
            params: self.params,
            height: &self.height,
            pigment: &self.pigment,
            k: &self.k,
            s: &self.s,
            ground: &self.ground,
            rgb_weights: &self.w,
        }
    }
}

struct Agreement {
    flip_mean: f32,
    flip_max: f32,
    linear_max: f64,
}

fn compare(cpu: &LinearImage, gpu: &[[f32; 4]]) -> Agreement {
    assert_eq!(gpu.len(), cpu.rgb.len());
    let mut linear_max = 0.0f64;
    for (c, g) in cpu.rgb.iter().zip(gpu) {
        for k in 0..3 {
            assert!(g[k].is_finite(), "GPU produced a non-finite value");
            linear_max = linear_max.max((c[k] - g[k] as f64).abs());
        }
    }
    let gpu8: Vec<u8> = gpu
        .iter()
        .flat_map(|p| [p[0], p[1], p[2]])
        .map(|u| encode::srgb8(u as f64))
        .collect();
    let (w, h) = (cpu.cols as u32, cpu.rows as u32);
    let reference = nv_flip::FlipImageRgb8::with_data(w, h, &cpu.to_srgb8());
    let test = nv_flip::FlipImageRgb8::with_data(w, h, &gpu8);
    let error = nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let pool = nv_flip::FlipPool::from_image(&error);
    Agreement {
        flip_mean: pool.mean(),
        flip_max: pool.max_value(),
        linear_max,
    }
}

fn cases() -> Vec<(&'static str, ShadeSettings)> {
    let wet = ShadeSettings::default();
    let dry = ShadeSettings {
        wetness: 0.0,
        ..wet.clone()
    };
    let weave = |s: &ShadeSettings| ShadeSettings {
        weave_amplitude: 4e-5,
        ..s.clone()
    };
    vec![
        ("wet", wet.clone()),
        ("wet+weave", weave(&wet)),
        ("dry", dry.clone()),
        ("dry+weave", weave(&dry)),
    ]
}

#[test]
fn gpu_agrees_with_cpu_reference_under_flip() {
    let gpu = renderer();
    eprintln!("adapter: {}", gpu.adapter());
    let sc = scene(256);
    let sp = spectra();
    let mut failures = Vec::new();
    for (name, st) in cases() {
        let cpu = shade_cpu(&sc.field(), &sp, &st).expect("valid inputs");
        // The renderers' common entry: the same field, spectra and settings as the CPU's.
        let out = gpu.shade(&sc.field(), &sp, &st).expect("GPU render");
        let a = compare(&cpu, &out);
        eprintln!(
            "{name:10} FLIP mean {:.6} max {:.6}  linear max |Δ| {:.3e}",
            a.flip_mean, a.flip_max, a.linear_max
        );
        let agrees = a.flip_mean <= 0.01 && a.linear_max < 2e-3; // false on NaN too
        if !agrees {
            failures.push(name);
        }
    }
    assert!(failures.is_empty(), "CPU and GPU disagree in {failures:?}");
}

#[test]
fn the_scene_exercises_every_regime() {
    // Bare canvas, feathered edges within the coverage height, thick paint, and a visible
    // highlight; otherwise the agreement test proves less than it claims.
    let sc = scene(256);
    let bare = sc.height.iter().filter(|&&h| h == 0.0).count();
    let thin = sc.height.iter().filter(|&&h| h > 0.0 && h < 5e-6).count();
    let thick = sc.height.iter().filter(|&&h| h > 5e-4).count();
    assert!(
        bare > 1000 && thin > 50 && thick > 1000,
        "bare {bare}, thin {thin}, thick {thick}"
    );
    let cpu = shade_cpu(&sc.field(), &spectra(), &ShadeSettings::default()).unwrap();
    let brightest = cpu.rgb.iter().map(|p| p[1]).fold(0.0, f64::max);
    assert!(brightest > 0.9, "a highlight shows ({brightest})");
}

#[test]
fn banded_render_is_bit_identical_and_large_images_work() {
    let gpu = renderer();
    let sp = spectra();
    let st = ShadeSettings {
        weave_amplitude: 4e-5,
        ..ShadeSettings::default()
    };
    // 1024² in one go (16 MiB of output), then in bands of 100 rows.
    let sc = scene(1024);
    let data = gpu_data(&sc.field(), &sp, &st);
    let whole = gpu.render(&data.inputs()).expect("1024² render");
    assert_eq!(whole.len(), 1024 * 1024);
    let banded = renderer().with_max_binding_bytes(1024 * 16 * 100);
    let parts = banded.render(&data.inputs()).expect("banded render");
    assert!(
        whole
            .iter()
            .flatten()
            .zip(parts.iter().flatten())
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    // And it still matches the CPU.
    let cpu = shade_cpu(&sc.field(), &sp, &st).unwrap();
    let a = compare(&cpu, &whole);
    eprintln!(
        "1024² wet+weave FLIP mean {:.6} max {:.6} linear max {:.3e}",
        a.flip_mean, a.flip_max, a.linear_max
    );
    assert!(a.flip_mean <= 0.01);
}

#[test]
fn bad_inputs_are_refused() {
    let gpu = renderer();
    let sc = scene(8);
    let data = gpu_data(&sc.field(), &spectra(), &ShadeSettings::default());
    let mut inputs = data.inputs();
    inputs.height = &data.height[1..];
    let err = gpu.render(&inputs).unwrap_err().to_string();
    assert!(err.contains("height"), "{err}");
    let mut inputs = data.inputs();
    inputs.params.light = [0.0, 0.0, -1.0];
    assert!(
        gpu.render(&inputs)
            .unwrap_err()
            .to_string()
            .contains("light")
    );
    // No pigments at all, bare canvas: W · R_g everywhere.
    let mut inputs = data.inputs();
    inputs.params.pigments = 0;
    inputs.pigment = &[];
    inputs.k = &[];
    inputs.s = &[];
    let zero = vec![0.0f32; 64];
    inputs.height = &zero;
    let out = gpu.render(&inputs).unwrap();
    let sp = spectra();
    for (c, &got) in out[0][..3].iter().enumerate() {
        let expect: f64 = (0..BANDS)
            .map(|j| sp.rgb_weights[c * BANDS + j] * sp.ground[j])
            .sum();
        assert!((got as f64 - expect).abs() < 1e-5);
    }
}
