//! Canvas paint set-ups (`furrow_core::scene::canvas_paint`): every kind builds a valid
//! complex whose mass is ρ × its measured volume (Eq. 4, the thickness update giving back λ
//! exactly); polygon fills have the even–odd area of their rings (holes, crossings); masks
//! reproduce the shape they were rasterised from; bad values name their key, in the API and
//! through a scene file.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use furrow_core::complex::volumes::ElementGeometry;
use furrow_core::complex::{Complex, ControlVolumes, DofMap, Incidence};
use furrow_core::scene::Scene;
use furrow_core::scene::build::ShapeAttributes;
use furrow_core::scene::canvas_paint::{CanvasPaint, add_canvas_paint};
use furrow_core::scene::polygon_fill::signed_area;
use glam::DVec3;

const RHO: f64 = 1200.0;

fn attr() -> ShapeAttributes {
    ShapeAttributes {
        material: 0,
        density: RHO,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: 0.0,
    }
}

fn build(paint: &CanvasPaint, z: f64, spacing: f64) -> Complex {
    let mut c = Complex::default();
    let r = add_canvas_paint(&mut c, paint, z, attr(), spacing, Path::new("."))
        .unwrap_or_else(|e| panic!("{}: {e}", paint.kind()));
    assert_eq!(r, 0..c.particles.len());
    c
}

/// The measure path of the simulator (geometry → incidence → DOFs → control volumes, then the
/// thickness update): returns Σ W_n (m³) and checks Σ m = ρ Σ W_n, ρ W_n = m_n per particle
/// and that the thickness update reproduces every particle's λ (relative 1e-12).
fn measured_volume(c: &Complex) -> f64 {
    c.validate().expect("valid complex");
    let geo = ElementGeometry::new(c).expect("no degenerate element");
    let inc = Incidence::new(c);
    let dofs = DofMap::new(c, &inc);
    let mut cv = ControlVolumes::new(c, &inc, &geo, &dofs);
    let p = &c.particles;
    for i in 0..p.len() {
        let rel = (RHO * cv.w[i] - p.mass[i]).abs() / p.mass[i];
        assert!(
            rel < 1e-12,
            "particle {i}: ρW {} vs m {}",
            RHO * cv.w[i],
            p.mass[i]
        );
    }
    let before = c.particles.thickness.clone();
    let mut after = c.clone();
    let deficit = cv.update_thickness(&mut after, &inc, &geo, &dofs, 0.0);
    for (i, (a, b)) in before.iter().zip(&after.particles.thickness).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * a.max(1e-300),
            "particle {i}: thickness {a} became {b}"
        );
    }
    let volume = cv.total_volume();
    assert!(
        deficit <= 1e-12 * volume,
        "thickness deficit {deficit:e} m³"
    );
    let mass = c.particles.total_mass();
    assert!(
        (mass - RHO * volume).abs() <= 1e-12 * mass,
        "Σm {mass} vs ρV {}",
        RHO * volume
    );
    volume
}

fn tri_areas(c: &Complex) -> f64 {
    c.tris
        .iter()
        .map(|&[a, b, d]| 0.5 * c.edge(a, b).cross(c.edge(a, d)).length())
        .sum()
}

/// Every triangle's normal is +z, every particle at `z`, and no two particles coincide.
fn flat_and_distinct(c: &Complex, z: f64, spacing: f64) {
    for &[a, b, d] in &c.tris {
        assert!(
            c.edge(a, b).cross(c.edge(a, d)).z > 0.0,
            "triangle not counter-clockwise"
        );
    }
    assert!(c.particles.x.iter().all(|x| x.z == z));
    let mut keys: Vec<(i64, i64)> = c
        .particles
        .x
        .iter()
        .map(|x| {
            (
                (x.x / (1e-6 * spacing)).round() as i64,
                (x.y / (1e-6 * spacing)).round() as i64,
            )
        })
        .collect();
    keys.sort_unstable();
    let n = keys.len();
    keys.dedup();
    assert_eq!(
        keys.len(),
        n,
        "duplicate vertices (closer than 1e-6 spacing)"
    );
}

/// The smallest triangle quality 4√3 A / Σ l² and the mean edge length.
fn quality_and_edge(c: &Complex) -> (f64, f64) {
    let mut q = f64::INFINITY;
    let mut sum = 0.0;
    for &[a, b, d] in &c.tris {
        let (e1, e2, e3) = (c.edge(a, b), c.edge(b, d), c.edge(d, a));
        let area = 0.5 * e1.cross(-e3).length();
        let l2 = e1.length_squared() + e2.length_squared() + e3.length_squared();
        q = q.min(4.0 * 3f64.sqrt() * area / l2);
        sum += e1.length() + e2.length() + e3.length();
    }
    (q, sum / (3 * c.tris.len()) as f64)
}

/// Whether the point lies inside some triangle of the sheet.
fn covered(c: &Complex, p: [f64; 2]) -> bool {
    c.tris.iter().any(|t| {
        let v = t.map(|i| c.particles.x[i as usize]);
        let side = |a: DVec3, b: DVec3| (b.x - a.x) * (p[1] - a.y) - (b.y - a.y) * (p[0] - a.x);
        side(v[0], v[1]) >= 0.0 && side(v[1], v[2]) >= 0.0 && side(v[2], v[0]) >= 0.0
    })
}

fn circle(c: [f64; 2], r: f64, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / n as f64;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

#[test]
fn glob_is_a_dome_on_the_canvas_and_flattens_with_height() {
    let z = 0.002;
    let r = 0.005;
    // Default cells from the spacing: 2r/s = 10.
    let round = CanvasPaint::Glob {
        center: [0.01, -0.02],
        radius: r,
        height: None,
        cells: None,
    };
    let c = build(&round, z, 1e-3);
    let v = measured_volume(&c);
    let zmin = c
        .particles
        .x
        .iter()
        .map(|x| x.z)
        .fold(f64::INFINITY, f64::min);
    let zmax = c
        .particles
        .x
        .iter()
        .map(|x| x.z)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(zmin, z, "the flat face stands on the canvas");
    assert!(
        (zmax - z - r).abs() < 1e-12,
        "top at the radius: {}",
        zmax - z
    );
    let half_ball = 2.0 / 3.0 * PI * r.powi(3);
    println!(
        "glob r = {r}, 10 cells: {} tets, volume {v:.4e} m³ vs half ball {half_ball:.4e} ({:+.1} %)",
        c.tets.len(),
        100.0 * (v / half_ball - 1.0)
    );
    assert!((v / half_ball - 1.0).abs() < 0.15, "lattice dome volume");
    // Length scale: 1.3 lattice cells.
    assert!((c.particles.length_scale[0] - 1.3 * 1e-3).abs() < 1e-15);
    // Few cells: the default is at least 4.
    assert!(!build(&round, z, 1.0).tets.is_empty());
    // Flattened to 40 %: every height and the volume scale by 0.4, masses stay ρV.
    let flat = CanvasPaint::Glob {
        center: [0.01, -0.02],
        radius: r,
        height: Some(0.4 * r),
        cells: Some(10),
    };
    let f = build(&flat, z, 123.0);
    let vf = measured_volume(&f);
    assert!((vf / v - 0.4).abs() < 1e-12, "volume ratio {}", vf / v);
    let fmax = f
        .particles
        .x
        .iter()
        .map(|x| x.z)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((fmax - z - 0.4 * r).abs() < 1e-12);
}

#[test]
fn layer_lies_on_the_canvas_with_exact_area_and_thickness() {
    let z = -0.001;
    let layer = CanvasPaint::Layer {
        min: [-0.02, 0.0],
        max: [0.03, 0.02],
        thickness: 5e-4,
        spacing: None,
    };
    let c = build(&layer, z, 2e-3);
    flat_and_distinct(&c, z, 2e-3);
    let v = measured_volume(&c);
    let area = 0.05 * 0.02;
    assert!((tri_areas(&c) - area).abs() < 1e-12 * area);
    assert!((v - 5e-4 * area).abs() < 1e-12 * v);
    assert_eq!(c.tris.len(), 2 * 25 * 10);
    assert!(c.particles.thickness.iter().all(|&t| t == 5e-4));
    // An explicit spacing overrides the default.
    let fine = CanvasPaint::Layer {
        min: [-0.02, 0.0],
        max: [0.03, 0.02],
        thickness: 5e-4,
        spacing: Some(1e-3),
    };
    assert_eq!(build(&fine, z, 2e-3).tris.len(), 2 * 50 * 20);
}

#[test]
fn letter_o_has_a_hole_and_the_exact_polygon_area() {
    let (outer, inner) = (circle([0.0, 0.0], 0.005, 64), circle([0.0, 0.0], 0.003, 48));
    let exact = signed_area(&outer) - signed_area(&inner);
    for s in [1e-3, 5e-4, 2.5e-4] {
        let o = CanvasPaint::Polygons {
            polygons: vec![outer.clone(), inner.clone()],
            thickness: 3e-4,
            spacing: Some(s),
        };
        let c = build(&o, 0.0, 1.0);
        flat_and_distinct(&c, 0.0, s);
        let v = measured_volume(&c);
        let area = tri_areas(&c);
        let (q, edge) = quality_and_edge(&c);
        println!(
            "O, spacing {s:e} m: {} triangles, area {area:.6e} vs polygon {exact:.6e} \
             (rel {:.1e}), min quality {q:.3}, mean edge {:.3} spacings",
            c.tris.len(),
            (area - exact).abs() / exact,
            edge / s
        );
        assert!((area - exact).abs() < 1e-9 * exact, "area");
        assert!((v - 3e-4 * area).abs() < 1e-12 * v);
        assert!(!covered(&c, [0.0, 0.0]), "the hole is painted");
        assert!(!covered(&c, [0.0025, 0.0]), "inside the hole, near its rim");
        assert!(covered(&c, [0.004, 0.0]), "the ring is not painted");
        assert!(q > 0.3, "min quality {q}");
        // The rings' own edges (0.49 and 0.39 mm) are kept, so the mean edge is about the
        // spacing only once the spacing is below them.
        if s < 3.9e-4 {
            assert!(
                (0.8..1.2).contains(&(edge / s)),
                "mean edge {} spacings",
                edge / s
            );
        }
    }
}

#[test]
fn crossing_rings_fill_even_odd_and_letters_keep_their_corners() {
    // Two overlapping squares: even–odd leaves their 1×1 overlap empty.
    let a = vec![[0.0, 0.0], [0.02, 0.0], [0.02, 0.02], [0.0, 0.02]];
    let b = vec![[0.01, 0.01], [0.03, 0.01], [0.03, 0.03], [0.01, 0.03]];
    let p = CanvasPaint::Polygons {
        polygons: vec![a, b],
        thickness: 1e-4,
        spacing: Some(1.5e-3),
    };
    let c = build(&p, 0.0, 1.0);
    measured_volume(&c);
    let area = tri_areas(&c);
    let exact = 2.0 * 4e-4 - 2.0 * 1e-4;
    assert!(
        (area - exact).abs() < 1e-9 * exact,
        "area {area} vs {exact}"
    );
    assert!(!covered(&c, [0.015, 0.015]));
    assert!(covered(&c, [0.005, 0.005]) && covered(&c, [0.025, 0.025]));
    // An "E" with a repeated closing point and sharp re-entrant corners: exact area, and
    // its corners are particles.
    let e = vec![
        [0.0, 0.0],
        [0.01, 0.0],
        [0.01, 0.002],
        [0.002, 0.002],
        [0.002, 0.004],
        [0.008, 0.004],
        [0.008, 0.006],
        [0.002, 0.006],
        [0.002, 0.008],
        [0.01, 0.008],
        [0.01, 0.01],
        [0.0, 0.01],
        [0.0, 0.0],
    ];
    let exact = signed_area(&e).abs();
    let p = CanvasPaint::Polygons {
        polygons: vec![e.clone()],
        thickness: 1e-4,
        spacing: None,
    };
    let c = build(&p, 0.0, 7e-4);
    measured_volume(&c);
    let (q, edge) = quality_and_edge(&c);
    println!(
        "E, spacing 7e-4 m: {} triangles, area rel error {:.1e}, min quality {q:.3}, mean edge {:.3} spacings",
        c.tris.len(),
        (tri_areas(&c) - exact).abs() / exact,
        edge / 7e-4
    );
    assert!((tri_areas(&c) - exact).abs() < 1e-9 * exact);
    for corner in &e {
        assert!(
            c.particles
                .x
                .iter()
                .any(|x| (x.x - corner[0]).abs() < 1e-15 && (x.y - corner[1]).abs() < 1e-15),
            "corner {corner:?} is not a vertex"
        );
    }
    assert!(q > 0.3, "min quality {q}");
}

/// Even–odd point-in-polygon over all rings.
fn inside(rings: &[Vec<[f64; 2]>], p: [f64; 2]) -> bool {
    let mut odd = false;
    for r in rings {
        for i in 0..r.len() {
            let (a, b) = (r[i], r[(i + 1) % r.len()]);
            if (a[1] > p[1]) != (b[1] > p[1])
                && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
            {
                odd = !odd;
            }
        }
    }
    odd
}

/// Rasterises rings given in the unit square (y up) into a `w × h` grey image, 8×8
/// supersamples per pixel: black (0) where painted, white (255) elsewhere.
fn raster(rings: &[Vec<[f64; 2]>], w: u32, h: u32) -> image::GrayImage {
    let ss = 8;
    image::GrayImage::from_fn(w, h, |i, j| {
        let mut hits = 0;
        for a in 0..ss {
            for b in 0..ss {
                let x = (i as f64 + (a as f64 + 0.5) / ss as f64) / w as f64;
                let y = 1.0 - (j as f64 + (b as f64 + 0.5) / ss as f64) / h as f64;
                hits += inside(rings, [x, y]) as u32;
            }
        }
        let cover = hits as f64 / (ss * ss) as f64;
        image::Luma([(255.0 * (1.0 - cover)).round() as u8])
    })
}

/// The letter "A" of `assets/masks/letter-a.png`, in the unit square: outline and counter.
fn letter_a() -> Vec<Vec<[f64; 2]>> {
    vec![
        vec![
            [0.0, 0.0],
            [0.22, 0.0],
            [0.30, 0.22],
            [0.70, 0.22],
            [0.78, 0.0],
            [1.0, 0.0],
            [0.62, 1.0],
            [0.38, 1.0],
        ],
        vec![[0.37, 0.38], [0.63, 0.38], [0.5, 0.74]],
    ]
}

fn asset_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/masks/letter-a.png")
}

/// Writes `assets/masks/letter-a.png` (run with `--ignored` after changing [`letter_a`]).
#[test]
#[ignore]
fn generate_letter_mask() {
    raster(&letter_a(), 96, 96)
        .save(asset_path())
        .expect("write the mask");
}

fn temp_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("furrow-canvas-paint-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

#[test]
fn letter_mask_reproduces_its_polygons() {
    let img = image::open(asset_path()).expect("asset").to_luma8();
    assert_eq!(
        img.as_raw(),
        raster(&letter_a(), 96, 96).as_raw(),
        "assets/masks/letter-a.png differs from its generator"
    );
    let size = 0.03;
    let exact =
        (signed_area(&letter_a()[0]).abs() - signed_area(&letter_a()[1]).abs()) * size * size;
    let m = CanvasPaint::Mask {
        path: "letter-a.png".into(),
        min: [0.0, 0.0],
        max: [size, size],
        thickness: 4e-4,
        threshold: None,
        invert: false,
        spacing: Some(5e-4),
    };
    let mut c = Complex::default();
    let dir = asset_path().parent().unwrap().to_path_buf();
    add_canvas_paint(&mut c, &m, 0.0, attr(), 1.0, &dir).expect("mask builds");
    flat_and_distinct(&c, 0.0, 5e-4);
    let v = measured_volume(&c);
    let area = tri_areas(&c);
    let (q, edge) = quality_and_edge(&c);
    println!(
        "letter-a.png over 3 cm, spacing 0.5 mm: {} triangles, area {area:.5e} vs polygon {exact:.5e} \
         ({:+.2} %), min quality {q:.3}, mean edge {:.3} spacings",
        c.tris.len(),
        100.0 * (area / exact - 1.0),
        edge / 5e-4
    );
    assert!((area / exact - 1.0).abs() < 0.01, "mask area");
    assert!((v - 4e-4 * area).abs() < 1e-12 * v);
    // The counter of the A is a hole, the crossbar and legs are paint, the notch is not.
    assert!(!covered(&c, [0.5 * size, 0.55 * size]), "counter");
    assert!(covered(&c, [0.5 * size, 0.3 * size]), "crossbar");
    assert!(covered(&c, [0.1 * size, 0.1 * size]), "left leg");
    assert!(
        !covered(&c, [0.5 * size, 0.1 * size]),
        "notch between the legs"
    );
    // Inverted, the paint is the background: the square less the letter.
    let inv = CanvasPaint::Mask {
        path: "letter-a.png".into(),
        min: [0.0, 0.0],
        max: [size, size],
        thickness: 4e-4,
        threshold: Some(0.5),
        invert: true,
        spacing: Some(5e-4),
    };
    let mut c = Complex::default();
    add_canvas_paint(&mut c, &inv, 0.0, attr(), 1.0, &dir).expect("inverted mask builds");
    measured_volume(&c);
    let bg = size * size - exact;
    let a = tri_areas(&c);
    println!(
        "inverted: area {a:.5e} vs {bg:.5e} ({:+.2} %)",
        100.0 * (a / bg - 1.0)
    );
    // Paint reaching the image border ends on the border.
    assert!((a / bg - 1.0).abs() < 0.01, "inverted area");
    assert!(covered(&c, [0.5 * size, 0.55 * size]));
}

#[test]
fn disk_mask_area_converges_with_resolution() {
    let dir = temp_dir();
    let ring = vec![circle([0.5, 0.5], 0.35, 256)];
    let exact = PI * 0.35 * 0.35 * 0.02 * 0.02;
    let mut errors = Vec::new();
    for px in [32u32, 128] {
        let file = dir.join(format!("disk-{px}.png"));
        raster(&ring, px, px).save(&file).expect("write");
        let m = CanvasPaint::Mask {
            path: file.display().to_string(),
            min: [0.0, 0.0],
            max: [0.02, 0.02],
            thickness: 1e-4,
            threshold: None,
            invert: false,
            spacing: Some(4e-4),
        };
        let mut c = Complex::default();
        add_canvas_paint(&mut c, &m, 0.0, attr(), 1.0, Path::new("/nonexistent"))
            .expect("absolute path ignores the base dir");
        measured_volume(&c);
        errors.push((tri_areas(&c) / exact - 1.0).abs());
    }
    println!(
        "disk mask area error: 32 px {:.2e}, 128 px {:.2e}",
        errors[0], errors[1]
    );
    assert!(errors[1] < 1e-3 && errors[0] < 1e-2, "{errors:?}");
}

#[test]
fn bad_values_name_their_key() {
    let dir = temp_dir();
    std::fs::write(dir.join("not-a.png"), b"hello").unwrap();
    raster(&[], 8, 8).save(dir.join("blank.png")).unwrap();
    let tri = vec![[0.0, 0.0], [0.01, 0.0], [0.0, 0.01]];
    let poly =
        |rings: Vec<Vec<[f64; 2]>>, thickness: f64, spacing: Option<f64>| CanvasPaint::Polygons {
            polygons: rings,
            thickness,
            spacing,
        };
    let mask = |path: &str, threshold: Option<f64>, min: [f64; 2]| CanvasPaint::Mask {
        path: path.into(),
        min,
        max: [0.01, 0.01],
        thickness: 1e-4,
        threshold,
        invert: false,
        spacing: None,
    };
    let glob = |radius: f64, height: Option<f64>, cells: Option<usize>| CanvasPaint::Glob {
        center: [0.0, 0.0],
        radius,
        height,
        cells,
    };
    let layer = |max: [f64; 2], thickness: f64, spacing: Option<f64>| CanvasPaint::Layer {
        min: [0.0, 0.0],
        max,
        thickness,
        spacing,
    };
    let cases: Vec<(CanvasPaint, &str, &str)> = vec![
        (glob(0.0, None, None), "radius", "positive"),
        (glob(f64::NAN, None, None), "radius", "positive"),
        (glob(0.01, Some(-1.0), None), "height", "positive"),
        (glob(0.01, None, Some(1)), "cells", "at least 2"),
        (glob(0.01, None, Some(100_000)), "cells", "tets"),
        (
            CanvasPaint::Glob {
                center: [f64::INFINITY, 0.0],
                radius: 0.01,
                height: None,
                cells: None,
            },
            "center",
            "finite",
        ),
        (layer([0.0, 0.01], 1e-4, None), "max", "exceed"),
        (layer([0.01, 0.01], 0.0, None), "thickness", "positive"),
        (layer([0.01, 0.01], 1e-4, Some(-1.0)), "spacing", "positive"),
        (layer([0.01, 0.01], 1e-4, Some(1e-7)), "spacing", "coarser"),
        (poly(vec![], 1e-4, None), "polygons", "at least one"),
        (
            poly(
                vec![tri.clone(), vec![[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]]],
                1e-4,
                None,
            ),
            "polygons[1]",
            "3 distinct",
        ),
        (
            poly(
                vec![tri.clone(), vec![[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]],
                1e-4,
                None,
            ),
            "polygons[1]",
            "zero area",
        ),
        (
            poly(
                vec![tri.clone(), vec![[0.0, 0.0], [1.0, f64::NAN], [2.0, 0.0]]],
                1e-4,
                None,
            ),
            "polygons[1][1]",
            "finite",
        ),
        (
            poly(vec![tri.clone()], -1e-4, None),
            "thickness",
            "positive",
        ),
        (
            poly(vec![tri.clone()], 1e-4, Some(0.0)),
            "spacing",
            "positive",
        ),
        (mask("missing.png", None, [0.0, 0.0]), "path", "missing.png"),
        (mask("not-a.png", None, [0.0, 0.0]), "path", "not-a.png"),
        (mask("blank.png", None, [0.0, 0.0]), "path", "no pixel"),
        (
            mask("blank.png", Some(1.5), [0.0, 0.0]),
            "threshold",
            "[0, 1]",
        ),
        (
            mask("blank.png", Some(f64::NAN), [0.0, 0.0]),
            "threshold",
            "[0, 1]",
        ),
        (mask("blank.png", None, [0.02, 0.0]), "max", "exceed"),
        (mask("blank.png", None, [f64::NAN, 0.0]), "min", "finite"),
    ];
    for (paint, key, says) in cases {
        let mut c = Complex::default();
        let e = add_canvas_paint(&mut c, &paint, 0.0, attr(), 1e-3, &dir)
            .expect_err(&format!("{paint:?} should fail"));
        assert_eq!(e.key, key, "{paint:?}: {e}");
        assert!(
            e.message.contains(says),
            "{key}: '{}' lacks '{says}'",
            e.message
        );
        assert!(c.particles.is_empty(), "{key}: the complex was touched");
    }
    // No spacing anywhere.
    let mut c = Complex::default();
    let e = add_canvas_paint(
        &mut c,
        &layer([0.01, 0.01], 1e-4, None),
        0.0,
        attr(),
        0.0,
        &dir,
    )
    .unwrap_err();
    assert_eq!(e.key, "spacing");
    let e = add_canvas_paint(
        &mut c,
        &glob(0.01, None, None),
        f64::NAN,
        attr(),
        1e-3,
        &dir,
    )
    .unwrap_err();
    assert_eq!(e.key, "canvas_z");
    assert_eq!(e.to_string(), format!("canvas_z: {}", e.message));
}

const SCENE_HEAD: &str = r#"
[simulation]
duration = 0.01
max_dt = 0.001

[[materials]]
name = "paint"
preset = "brush-paint"

[[solids]]
name = "canvas"
shape = "plane"
"#;

fn scene(shapes: &str) -> Result<furrow_core::step::Simulation, String> {
    static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let file = temp_dir().join(format!("scene-{n}.toml"));
    std::fs::write(&file, format!("{SCENE_HEAD}\n{shapes}")).unwrap();
    let mut s = Scene::load(&file).map_err(|e| e.to_string())?;
    s.build().map_err(|e| e.to_string())
}

#[test]
fn scenes_place_canvas_paint_and_name_bad_keys() {
    let dir = temp_dir();
    std::fs::copy(asset_path(), dir.join("letter.png")).unwrap();
    let sim = scene(
        r#"
[[shapes]]
kind = "canvas_paint"
material = "paint"
paint = { kind = "glob", center = [0.0, 0.0], radius = 0.004 }

[[shapes]]
kind = "canvas_paint"
material = "paint"
canvas_z = 0.0
paint = { kind = "layer", min = [0.01, 0], max = [0.03, 0.01], thickness = 5e-4 }

[[shapes]]
kind = "canvas_paint"
material = "paint"
length_scale = 1e-3
paint = { kind = "polygons", polygons = [[[-0.03, 0], [-0.02, 0], [-0.025, 0.01]]], thickness = 3e-4 }

[[shapes]]
kind = "canvas_paint"
material = "paint"
paint = { kind = "mask", path = "letter.png", min = [0, 0.02], max = [0.02, 0.04], thickness = 3e-4, spacing = 1e-3 }
"#,
    )
    .expect("scene builds");
    let c = &sim.complex;
    assert!(!c.tets.is_empty() && !c.tris.is_empty());
    // Glob: natural spacing = diameter / 12, h = 1.3 cells.
    assert!((c.particles.length_scale[0] - 1.3 * 0.008 / 12.0).abs() < 1e-15);
    assert!(c.particles.x.iter().all(|x| x.z >= 0.0));
    let bad = [
        (
            r#"paint = { kind = "polygons", polygons = [[[0, 0], [1, 0]]], thickness = 1e-4 }"#,
            "shapes[0].paint.polygons[0]",
        ),
        (
            r#"paint = { kind = "mask", path = "nope.png", min = [0, 0], max = [1, 1], thickness = 1e-4 }"#,
            "shapes[0].paint.path",
        ),
        (
            r#"paint = { kind = "glob", center = [0, 0], radius = -1.0 }"#,
            "shapes[0].paint.radius",
        ),
        (
            r#"paint = { kind = "layer", min = [0, 0], max = [1, 1], thickness = 1e-4, spacing = 0.1 }
canvas_z = nan"#,
            "shapes[0].canvas_z",
        ),
        ("", "shapes[0].paint"),
    ];
    for (paint, key) in bad {
        let e = scene(&format!(
            "[[shapes]]\nkind = \"canvas_paint\"\nmaterial = \"paint\"\n{paint}\n"
        ))
        .err()
        .expect(key);
        assert!(e.contains(&format!(": {key}: ")), "expected key {key}: {e}");
        if key.ends_with("path") {
            assert!(e.contains("nope.png"), "{e}");
        }
    }
    // Unknown keys inside the paint table are parse errors.
    let e = scene(
        "[[shapes]]\nkind = \"canvas_paint\"\nmaterial = \"paint\"\n\
         paint = { kind = \"glob\", center = [0, 0], radius = 0.01, colour = 3 }\n",
    )
    .err()
    .expect("unknown key");
    assert!(e.contains("colour"), "{e}");
}

#[test]
fn a_layer_on_the_canvas_stays_at_rest() {
    // The sheet's particles start in contact (φ = 0 < margin), so gravity's approach is
    // removed every step and viscosity-scaled friction holds them: nothing moves.
    let sim = scene(
        r#"
[[shapes]]
kind = "canvas_paint"
material = "paint"
paint = { kind = "layer", min = [0, 0], max = [0.02, 0.01], thickness = 5e-4, spacing = 2e-3 }
"#,
    );
    let mut sim = sim.expect("scene");
    let x0 = sim.complex.particles.x.clone();
    for _ in 0..20 {
        sim.step(1e-3).expect("step");
    }
    let moved = sim
        .complex
        .particles
        .x
        .iter()
        .zip(&x0)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    let vmax = sim
        .complex
        .particles
        .v
        .iter()
        .map(|v| v.length())
        .fold(0.0, f64::max);
    println!("layer at rest after 20 ms: max displacement {moved:.3e} m, max speed {vmax:.3e} m/s");
    assert!(
        moved < 1e-9 && vmax < 1e-9,
        "moved {moved:e} m, speed {vmax:e} m/s"
    );
}

#[test]
fn the_documented_example_builds() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/scene-format.md"),
    )
    .expect("docs/scene-format.md");
    let start = doc
        .find("```toml\n[[shapes]]\nkind = \"canvas_paint\"")
        .expect("the canvas_paint example");
    let block = &doc[start + 8..];
    let block = &block[..block.find("```").expect("closed block")];
    // Its mask path is relative to a scene in assets/scenes/.
    let root = temp_dir().join("doc");
    std::fs::create_dir_all(root.join("scenes")).unwrap();
    std::fs::create_dir_all(root.join("masks")).unwrap();
    std::fs::copy(asset_path(), root.join("masks/letter-a.png")).unwrap();
    let file = root.join("scenes/doc.toml");
    std::fs::write(&file, format!("{SCENE_HEAD}\n{block}")).unwrap();
    let mut s = Scene::load(&file).expect("parses");
    let sim = s.build().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.shapes.len(), 4);
    assert!(!sim.complex.tets.is_empty() && sim.complex.tris.len() > 100);
}
