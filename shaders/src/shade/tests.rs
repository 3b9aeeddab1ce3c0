use super::*;

const BANDS: usize = 6;

/// Two pigments over a warm ground; W sums rows of a smooth 3 × 6 matrix.
fn spectra() -> SpectralInputs {
    let k1: Vec<f64> = (0..BANDS).map(|j| 2.0e4 * (1.0 + j as f64)).collect();
    let k2: Vec<f64> = (0..BANDS).map(|j| 5.0e4 / (1.0 + j as f64)).collect();
    let s1 = vec![3.0e4; BANDS];
    let s2: Vec<f64> = (0..BANDS).map(|j| 1.0e4 + 2.0e3 * j as f64).collect();
    let mut w = Vec::new();
    for c in 0..3 {
        for j in 0..BANDS {
            let centre = [4.5, 2.5, 0.5][c];
            w.push(0.2 * (-(j as f64 - centre).powi(2) / 2.0).exp());
        }
    }
    SpectralInputs {
        bands: BANDS,
        k: [k1, k2].concat(),
        s: [s1, s2].concat(),
        ground: (0..BANDS).map(|j| 0.7 + 0.03 * j as f64).collect(),
        rgb_weights: w,
    }
}

struct Scene {
    cols: usize,
    rows: usize,
    height: Vec<f64>,
    pigment: Vec<f64>,
}

impl Scene {
    fn new(cols: usize, rows: usize, h: impl Fn(usize, usize) -> f64) -> Self {
        let mut height = Vec::new();
        let mut pigment = Vec::new();
        for row in 0..rows {
            for col in 0..cols {
                height.push(h(col, row));
                pigment.extend([0.6, 0.3 + 0.01 * col as f64]);
            }
        }
        Self {
            cols,
            rows,
            height,
            pigment,
        }
    }

    fn field(&self) -> HeightField<'_> {
        HeightField {
            cols: self.cols,
            rows: self.rows,
            dx: 1e-4,
            dy: 2e-4,
            origin: [0.01, 0.02],
            height: &self.height,
            pigment: &self.pigment,
        }
    }
}

fn dry() -> ShadeSettings {
    ShadeSettings {
        wetness: 0.0,
        ..ShadeSettings::default()
    }
}

#[test]
fn defaults_are_those_of_the_spec_and_valid() {
    let s = ShadeSettings::default();
    assert!(s.validate().is_ok());
    let l = s.light_direction();
    let n = (0.35f64 * 0.35 + 0.45 * 0.45 + 0.82 * 0.82).sqrt();
    assert!((l[0] + 0.35 / n).abs() < 1e-15 && (l[2] - 0.82 / n).abs() < 1e-15);
    assert_eq!((s.ambient, s.wetness, s.k1, s.k2), (0.3, 1.0, 0.04, 0.6));
    assert_eq!(
        (s.coverage_height, s.specular_strength, s.specular_exponent),
        (5e-6, 0.5, 60.0)
    );
    assert_eq!((s.weave_period, s.weave_amplitude), (8e-4, 0.0));
    let round: ShadeSettings = toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
    assert_eq!(round, s);
}

#[test]
fn validation_names_the_bad_field() {
    let d = ShadeSettings::default;
    let cases: Vec<(ShadeSettings, &str)> = vec![
        (
            ShadeSettings {
                light: [0.0, 0.0, 0.0],
                ..d()
            },
            "light",
        ),
        (
            ShadeSettings {
                light: [0.3, 0.1, -0.5],
                ..d()
            },
            "light",
        ),
        (
            ShadeSettings {
                light: [f64::NAN, 0.0, 1.0],
                ..d()
            },
            "light",
        ),
        (
            ShadeSettings {
                ambient: 1.5,
                ..d()
            },
            "ambient",
        ),
        (
            ShadeSettings {
                wetness: -0.1,
                ..d()
            },
            "wetness",
        ),
        (ShadeSettings { k1: 1.0, ..d() }, "k1"),
        (
            ShadeSettings {
                k2: f64::NAN,
                ..d()
            },
            "k2",
        ),
        (
            ShadeSettings {
                coverage_height: 0.0,
                ..d()
            },
            "coverage_height",
        ),
        (
            ShadeSettings {
                specular_strength: -1.0,
                ..d()
            },
            "specular_strength",
        ),
        (
            ShadeSettings {
                specular_exponent: f64::INFINITY,
                ..d()
            },
            "specular_exponent",
        ),
        (
            ShadeSettings {
                weave_period: 0.0,
                ..d()
            },
            "weave_period",
        ),
        (
            ShadeSettings {
                weave_amplitude: -1e-5,
                ..d()
            },
            "weave_amplitude",
        ),
    ];
    for (s, field) in cases {
        let err = s.validate().unwrap_err();
        assert!(err.starts_with(field), "{field}: {err}");
    }
    assert!(
        toml::from_str::<ShadeSettings>("wetnes = 1.0").is_err(),
        "unknown fields are refused"
    );
}

#[test]
fn inputs_are_checked() {
    let sc = Scene::new(3, 2, |_, _| 1e-4);
    let mut sp = spectra();
    sp.ground.pop();
    let err = shade_cpu(&sc.field(), &sp, &dry()).unwrap_err();
    assert!(
        matches!(err, ShadeError::Spectra(ref m) if m.contains("ground")),
        "{err}"
    );
    let mut bad = Scene::new(3, 2, |_, _| 1e-4);
    bad.pigment.pop();
    let err = shade_cpu(&bad.field(), &spectra(), &dry()).unwrap_err();
    assert!(
        matches!(err, ShadeError::Field(ref m) if m.contains("pigment")),
        "{err}"
    );
    bad = Scene::new(3, 2, |_, _| -1e-4);
    let err = shade_cpu(&bad.field(), &spectra(), &dry()).unwrap_err();
    assert!(
        matches!(err, ShadeError::Field(ref m) if m.contains("height")),
        "{err}"
    );
}

#[test]
fn flat_dry_layer_shows_exactly_its_albedo() {
    let sc = Scene::new(4, 3, |_, _| 2e-5);
    let f = sc.field();
    let (sp, st) = (spectra(), dry());
    let image = shade_cpu(&f, &sp, &st).unwrap();
    for (i, px) in image.rgb.iter().enumerate() {
        let (albedo, alpha) = pixel_albedo(2e-5, &sc.pigment[2 * i..2 * i + 2], &sp, &st);
        assert_eq!(alpha, 1.0);
        assert_eq!(*px, albedo, "pixel {i}");
    }
}

#[test]
fn flat_wet_layer_adds_the_white_highlight() {
    let sc = Scene::new(2, 2, |_, _| 2e-5);
    let (sp, st) = (spectra(), ShadeSettings::default());
    let image = shade_cpu(&sc.field(), &sp, &st).unwrap();
    let l = st.light_direction();
    let hz = (l[2] + 1.0) / (l[0] * l[0] + l[1] * l[1] + (l[2] + 1.0).powi(2)).sqrt();
    let s = 1.0 * 1.0 * 0.5 * hz.powf(60.0);
    assert!(s > 1e-3);
    let (albedo, _) = pixel_albedo(2e-5, &sc.pigment[0..2], &sp, &st);
    let white = sp.white();
    for c in 0..3 {
        assert!((image.rgb[0][c] - (albedo[c] + s * white[c])).abs() < 1e-15);
    }
}

#[test]
fn bare_canvas_is_w_times_ground() {
    let sc = Scene::new(3, 3, |_, _| 0.0);
    let sp = spectra();
    // Wet: no paint, so no highlight either.
    let image = shade_cpu(&sc.field(), &sp, &ShadeSettings::default()).unwrap();
    let expect: [f64; 3] = std::array::from_fn(|c| {
        (0..BANDS)
            .map(|j| sp.rgb_weights[c * BANDS + j] * sp.ground[j])
            .sum()
    });
    for px in &image.rgb {
        assert_eq!(*px, expect);
    }
}

#[test]
fn slopes_toward_the_light_are_brighter_and_away_darker() {
    // Default light comes from −x, +y. A ramp rising in +x faces −x (toward the light).
    let flat = Scene::new(5, 5, |_, _| 5e-5);
    let toward = Scene::new(5, 5, |c, _| 5e-5 + 2e-5 * c as f64);
    let away = Scene::new(5, 5, |c, _| 5e-5 + 2e-5 * (4 - c) as f64);
    let (sp, st) = (spectra(), dry());
    let lum = |sc: &Scene| {
        let img = shade_cpu(&sc.field(), &sp, &st).unwrap();
        let p = img.rgb[2 * 5 + 2];
        p[0] + p[1] + p[2]
    };
    let (f, t, a) = (lum(&flat), lum(&toward), lum(&away));
    assert!(t > f && f > a, "toward {t}, flat {f}, away {a}");
    // y: rows grow toward −y, so a height rising with the row index faces +y (the light).
    let toward_y = Scene::new(5, 5, |_, r| 5e-5 + 2e-5 * r as f64);
    assert!(lum(&toward_y) > f);
}

#[test]
fn specular_needs_wet_paint() {
    let bump = |c: usize, r: usize| {
        3e-5 * (-(((c as f64 - 3.0).powi(2) + (r as f64 - 3.0).powi(2)) / 4.0)).exp()
    };
    let sc = Scene::new(7, 7, bump);
    let sp = spectra();
    let wet = shade_cpu(
        &sc.field(),
        &sp,
        &ShadeSettings {
            wetness: 1.0,
            ..dry()
        },
    )
    .unwrap();
    let dry_img = shade_cpu(&sc.field(), &sp, &dry()).unwrap();
    let f = sc.field();
    let st = ShadeSettings::default();
    for row in 0..7 {
        for col in 0..7 {
            let i = row * 7 + col;
            let (albedo, alpha) =
                pixel_albedo(sc.height[i], &sc.pigment[2 * i..2 * i + 2], &sp, &st);
            let n = surface_normal(&f, &st, col, row);
            let l = st.light_direction();
            let d =
                surface::diffuse_factor(n[0] * l[0] + n[1] * l[1] + n[2] * l[2], l[2], st.ambient);
            // Wet: strictly more than the diffuse part, by the highlight.
            assert!(wet.rgb[i][1] > albedo[1] * d, "wet pixel {i}");
            assert!(alpha > 0.0);
        }
    }
    // Dry (w = 0): exactly the diffuse part (with k1 scattered diffusely).
    let st0 = dry();
    for row in 0..7 {
        for col in 0..7 {
            let i = row * 7 + col;
            let (albedo, _) = pixel_albedo(sc.height[i], &sc.pigment[2 * i..2 * i + 2], &sp, &st0);
            let n = surface_normal(&f, &st0, col, row);
            let l = st0.light_direction();
            let d =
                surface::diffuse_factor(n[0] * l[0] + n[1] * l[1] + n[2] * l[2], l[2], st0.ambient);
            assert_eq!(dry_img.rgb[i], albedo.map(|a| a * d));
        }
    }
    // Bare (h = 0), wet: no highlight, even on a weave-tilted surface.
    let bare = Scene::new(7, 7, |_, _| 0.0);
    let st = ShadeSettings {
        weave_amplitude: 5e-5,
        ..ShadeSettings::default()
    };
    let img = shade_cpu(&bare.field(), &sp, &st).unwrap();
    let ground: [f64; 3] = std::array::from_fn(|c| {
        (0..BANDS)
            .map(|j| sp.rgb_weights[c * BANDS + j] * sp.ground[j])
            .sum()
    });
    let f = bare.field();
    for row in 0..7 {
        for col in 0..7 {
            let n = surface_normal(&f, &st, col, row);
            let l = st.light_direction();
            let d =
                surface::diffuse_factor(n[0] * l[0] + n[1] * l[1] + n[2] * l[2], l[2], st.ambient);
            assert_eq!(img.rgb[row * 7 + col], ground.map(|g| g * d));
        }
    }
}

#[test]
fn weave_off_gives_flat_normals_and_on_tilts_them() {
    let sc = Scene::new(9, 9, |_, _| 1e-5);
    let f = sc.field();
    let off = ShadeSettings::default();
    let on = ShadeSettings {
        weave_amplitude: 4e-5,
        ..off.clone()
    };
    let mut tilted = 0;
    for row in 0..9 {
        for col in 0..9 {
            let n = surface_normal(&f, &off, col, row);
            assert_eq!(n[2], 1.0);
            assert_eq!(n[0].abs() + n[1].abs(), 0.0);
            if surface_normal(&f, &on, col, row)[2] < 0.999 {
                tilted += 1;
            }
        }
    }
    assert!(tilted > 20, "the weave tilts most normals ({tilted} of 81)");
    // The weave is P-periodic in x and y, and lies in [0, A].
    let (p, a) = (8e-4, 4e-5);
    for i in 0..50 {
        let (x, y) = (0.013 + 3.1e-5 * i as f64, 0.4 - 2.3e-5 * i as f64);
        let w = surface::weave(x, y, p, a);
        assert!((0.0..=a).contains(&w));
        assert!((surface::weave(x + p, y, p, a) - w).abs() < 1e-15);
        assert!((surface::weave(x, y + p, p, a) - w).abs() < 1e-15);
    }
}

#[test]
fn border_differences_are_one_sided() {
    // Z = x² + 3 y² (in pixel units scaled): central differences are exact for quadratics in
    // the interior; at the border the one-sided difference is the secant.
    let (cols, rows) = (5, 4);
    let (dx, dy) = (1e-4, 2e-4);
    let sc = Scene::new(cols, rows, |c, r| {
        let (x, y) = ((c as f64 + 0.5) * dx, -(r as f64 + 0.5) * dy);
        1e-3 * (x * x / (dx * dx) + 3.0 * y * y / (dy * dy)) * 1e-3
    });
    let f = sc.field();
    let st = ShadeSettings::default();
    let z = |c: usize, r: usize| sc.height[r * cols + c];
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-9);
    // Left border: (Z1 − Z0)/dx; right border: (Z4 − Z3)/dx; interior: (Z[c+1] − Z[c−1])/2dx.
    let (gx, _) = surface_gradient(&f, &st, 0, 1);
    assert!(close(gx, (z(1, 1) - z(0, 1)) / dx));
    let (gx, _) = surface_gradient(&f, &st, 4, 1);
    assert!(close(gx, (z(4, 1) - z(3, 1)) / dx));
    let (gx, _) = surface_gradient(&f, &st, 2, 1);
    assert!(close(gx, (z(3, 1) - z(1, 1)) / (2.0 * dx)));
    // Top border (row 0, largest y): (Z[row 0] − Z[row 1]) / dy; bottom: (Z[2] − Z[3]) / dy.
    let (_, gy) = surface_gradient(&f, &st, 2, 0);
    assert!(close(gy, (z(2, 0) - z(2, 1)) / dy));
    let (_, gy) = surface_gradient(&f, &st, 2, 3);
    assert!(close(gy, (z(2, 2) - z(2, 3)) / dy));
    let (_, gy) = surface_gradient(&f, &st, 2, 1);
    assert!(close(gy, (z(2, 0) - z(2, 2)) / (2.0 * dy)));
    // A single column or row has no x or y slope.
    let line = Scene::new(1, 3, |_, r| 1e-5 * r as f64);
    let (gx, gy) = surface_gradient(&line.field(), &st, 0, 1);
    assert_eq!(gx, 0.0);
    assert!(close(gy, -1e-5 / dy));
}

#[test]
fn bit_identical_across_thread_counts() {
    let sc = Scene::new(37, 23, |c, r| {
        let (x, y) = (c as f64 - 18.0, r as f64 - 11.0);
        4e-4 * (-(x * x + y * y) / 60.0).exp() + 2e-5 * (c as f64 * 0.7).sin().abs()
    });
    let st = ShadeSettings {
        weave_amplitude: 3e-5,
        ..ShadeSettings::default()
    };
    let sp = spectra();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| shade_cpu(&sc.field(), &sp, &st).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert!(
        one.rgb
            .iter()
            .flatten()
            .zip(two.rgb.iter().flatten())
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    assert!(one.rgb.iter().flatten().all(|v| v.is_finite() && *v >= 0.0));
}

#[test]
fn encoding_is_row_major_rgb() {
    let image = LinearImage {
        cols: 2,
        rows: 1,
        rgb: vec![[0.0, 0.18, 1.0], [0.5, 2.0, -1.0]],
    };
    assert_eq!(image.to_srgb8(), vec![0, 118, 255, 188, 255, 0]);
    assert_eq!(image.to_srgb16()[2], 65535);
}
