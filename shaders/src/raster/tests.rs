//! Raster tests: volume conservation per element kind and resolution, heights of uniform and
//! tilted layers and of a flattened dome, pigment means, determinism across thread counts,
//! degenerate (edge-on) elements and errors.

use std::f64::consts::{FRAC_PI_4, PI};
use std::path::Path;

use glam::DVec3;

use super::*;
use furrow_core::complex::Channel;
use furrow_core::scene::build::ShapeAttributes;
use furrow_core::scene::canvas_paint::{CanvasPaint, add_canvas_paint};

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

fn add(c: &mut Complex, paint: CanvasPaint, spacing: f64) {
    add_canvas_paint(c, &paint, 0.0, attr(), spacing, Path::new(".")).expect("paint builds");
}

fn glob(c: &mut Complex, center: [f64; 2], radius: f64, height: Option<f64>, cells: usize) {
    let paint = CanvasPaint::Glob {
        center,
        radius,
        height,
        cells: Some(cells),
    };
    add(c, paint, radius / 4.0);
}

fn layer(c: &mut Complex, min: [f64; 2], max: [f64; 2], thickness: f64, spacing: f64) {
    let paint = CanvasPaint::Layer {
        min,
        max,
        thickness,
        spacing: Some(spacing),
    };
    add(c, paint, spacing);
}

/// A polyline filament of diameter λ through `pts`, masses from Eq. 4 (ρ (π/4) λ² L/2 per
/// segment end).
fn filament(c: &mut Complex, pts: &[DVec3], lambda: f64) {
    let base = c.particles.len() as u32;
    for &x in pts {
        c.particles
            .push(x, DVec3::ZERO, 0.0, RHO, lambda, 0.0, 1e-3, 0);
    }
    for k in 0..pts.len() - 1 {
        let (a, b) = (base + k as u32, base + k as u32 + 1);
        c.segs.push([a, b]);
        let half = 0.5 * (pts[k + 1] - pts[k]).length() * FRAC_PI_4 * lambda * lambda * RHO;
        c.particles.mass[a as usize] += half;
        c.particles.mass[b as usize] += half;
    }
}

fn droplet(c: &mut Complex, x: DVec3, volume: f64) {
    c.particles
        .push(x, DVec3::ZERO, RHO * volume, RHO, 0.0, 0.0, 1e-3, 0);
}

/// Σ m/ρ (m³).
fn paint_volume(c: &Complex) -> f64 {
    let p = &c.particles;
    (0..p.len()).map(|i| p.mass[i] / p.density[i]).sum()
}

/// The three resolutions of the conservation tests over a rectangle.
fn grids(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<RasterGrid> {
    [(16, 16), (64, 64), (200, 100)]
        .iter()
        .map(|&(cx, ry)| RasterGrid::covering(x0, y0, x1, y1, cx, ry).unwrap())
        .collect()
}

/// Rasterises at every resolution and checks Σ H ΔxΔy + outside = Σ m/ρ (relative `tol`) and
/// `outside`; returns the worst relative error.
fn conserves(name: &str, c: &Complex, grids: &[RasterGrid], outside: bool, tol: f64) -> f64 {
    let v = paint_volume(c);
    let mut worst: f64 = 0.0;
    for g in grids {
        let r = rasterize(c, None, g).unwrap();
        let err = (r.total_volume() + r.volume_outside - v).abs() / v;
        eprintln!(
            "{name} {}×{}: Σm/ρ {v:.6e} m³, on grid {:.6e}, outside {:.3e}, relative error {err:.2e}",
            g.cols,
            g.rows,
            r.total_volume(),
            r.volume_outside
        );
        assert!(
            err <= tol,
            "{name} {}×{}: relative error {err:e}",
            g.cols,
            g.rows
        );
        assert!(r.height.iter().all(|h| h.is_finite() && *h >= -1e-18));
        if !outside {
            assert!(
                r.volume_outside <= 1e-12 * v,
                "{name}: {:e} m³ outside",
                r.volume_outside
            );
        }
        worst = worst.max(err);
    }
    worst
}

#[test]
fn raster_glob_of_tets_conserves_volume() {
    let mut c = Complex::default();
    glob(&mut c, [0.01, 0.02], 3e-3, None, 10);
    assert!(!c.tets.is_empty() && c.tris.is_empty());
    let g = grids(0.0065, 0.0165, 0.0135, 0.0235);
    conserves("glob", &c, &g, false, 1e-9);
}

#[test]
fn raster_triangle_layer_conserves_volume_and_is_flat() {
    let mut c = Complex::default();
    let lambda = 5e-4;
    layer(&mut c, [0.001, 0.002], [0.011, 0.007], lambda, 7e-4);
    conserves("layer", &c, &grids(0.0, 0.0, 0.012, 0.009), false, 1e-9);
    // Interior pixels (wholly inside the layer) have height λ.
    let g = RasterGrid::covering(0.0, 0.0, 0.012, 0.009, 120, 90).unwrap();
    let r = rasterize(&c, None, &g).unwrap();
    let mut interior = 0;
    for row in 0..g.rows {
        for col in 0..g.cols {
            let (lo, hi) = g.pixel_rect(col, row);
            if lo[0] >= 0.001 && hi[0] <= 0.011 && lo[1] >= 0.002 && hi[1] <= 0.007 {
                let h = r.height_at(col, row);
                assert!(
                    (h - lambda).abs() <= 1e-9 * lambda,
                    "pixel ({col}, {row}): {h}"
                );
                interior += 1;
            }
        }
    }
    assert!(interior > 4000, "{interior} interior pixels");
}

#[test]
fn raster_tilted_layer_has_column_lambda_over_cos() {
    // A layer tilted about x by 30° and by 75° (steep, λ half the spacing, still tiled):
    // the column through it is λ / cos θ.
    for deg in [30.0f64, 75.0] {
        let mut c = Complex::default();
        let lambda = 5e-4;
        layer(&mut c, [0.0, 0.0], [0.01, 0.01], lambda, 1e-3);
        let th = deg.to_radians();
        for x in &mut c.particles.x {
            let (y, z) = (x.y, x.z);
            x.y = y * th.cos() - z * th.sin();
            x.z = y * th.sin() + z * th.cos();
        }
        let g = RasterGrid::covering(-0.001, -0.001, 0.011, 0.011, 120, 120).unwrap();
        let r = rasterize(&c, None, &g).unwrap();
        let want = lambda / th.cos();
        let ymax = 0.01 * th.cos();
        let mut checked = 0;
        for row in 0..g.rows {
            for col in 0..g.cols {
                let (lo, hi) = g.pixel_rect(col, row);
                if lo[0] >= 0.0 && hi[0] <= 0.01 && lo[1] >= 0.0 && hi[1] <= ymax {
                    let h = r.height_at(col, row);
                    assert!(
                        (h - want).abs() <= 1e-9 * want,
                        "{deg}°: ({col}, {row}): {h} vs {want}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 500, "{deg}°: {checked} pixels");
        let v = paint_volume(&c);
        assert!((r.total_volume() - v).abs() <= 1e-9 * v);
    }
}

#[test]
fn raster_segment_conserves_volume() {
    let mut c = Complex::default();
    // A bent filament of 0.3 mm diameter, partly rising off the canvas.
    let pts = [
        DVec3::new(0.001, 0.001, 0.0),
        DVec3::new(0.004, 0.0015, 0.0),
        DVec3::new(0.006, 0.004, 0.001),
        DVec3::new(0.0065, 0.007, 0.0),
    ];
    filament(&mut c, &pts, 3e-4);
    conserves("segment", &c, &grids(0.0, 0.0, 0.008, 0.008), false, 1e-9);
}

#[test]
fn raster_droplets_conserve_volume_and_report_outside() {
    let mut c = Complex::default();
    droplet(&mut c, DVec3::new(0.002, 0.002, 0.0), 1e-9);
    // Smaller than every pixel of these grids.
    droplet(&mut c, DVec3::new(0.0051, 0.0033, 0.0), 1e-13);
    droplet(&mut c, DVec3::new(0.006, 0.006, 0.002), 4e-10);
    conserves("droplets", &c, &grids(0.0, 0.0, 0.008, 0.008), false, 1e-9);
    // One astride the right edge: half of it is outside.
    let mut d = Complex::default();
    droplet(&mut d, DVec3::new(0.008, 0.004, 0.0), 1e-9);
    for g in grids(0.0, 0.0, 0.008, 0.008) {
        let r = rasterize(&d, None, &g).unwrap();
        assert!((r.volume_outside - 0.5e-9).abs() < 1e-12 * 1e-9);
        assert!((r.total_volume() - 0.5e-9).abs() < 1e-12 * 1e-9);
    }
    conserves(
        "edge droplet",
        &d,
        &grids(0.0, 0.0, 0.008, 0.008),
        true,
        1e-9,
    );
}

fn mixed() -> Complex {
    let mut c = Complex::default();
    glob(&mut c, [0.004, 0.004], 2e-3, Some(1e-3), 8);
    layer(&mut c, [0.006, 0.001], [0.011, 0.005], 3e-4, 8e-4);
    filament(
        &mut c,
        &[
            DVec3::new(0.001, 0.008, 0.0),
            DVec3::new(0.005, 0.009, 0.0),
            DVec3::new(0.009, 0.0085, 0.0),
        ],
        2e-4,
    );
    droplet(&mut c, DVec3::new(0.01, 0.009, 0.0), 2e-10);
    droplet(&mut c, DVec3::new(0.002, 0.0015, 0.0), 5e-11);
    c.validate().unwrap();
    let n = c.particles.len();
    // Pigment: two components varying across the canvas.
    let data = (0..n)
        .flat_map(|i| {
            let x = c.particles.x[i];
            [x.x * 100.0, 1.0 + x.y * 50.0]
        })
        .collect();
    c.particles.channels.push(Channel {
        name: "pigment".into(),
        width: 2,
        data,
        labels: Vec::new(),
    });
    c
}

#[test]
fn raster_mixed_complex_conserves_volume_and_pigment() {
    let c = mixed();
    let inc = Incidence::new(&c);
    let (_, t, f, s, pts) = c.counts(&inc);
    assert!(t > 0 && f > 0 && s > 0 && pts == 2);
    conserves("mixed", &c, &grids(0.0, 0.0, 0.012, 0.01), false, 1e-9);
    // Pigment amount Σ H c ΔxΔy equals Σ (m/ρ) c: each element's vector weights its vertices
    // by their shares of its volume.
    let p = &c.particles;
    let ch = &p.channels[0];
    let want: Vec<f64> = (0..2)
        .map(|k| {
            (0..p.len())
                .map(|i| p.mass[i] / RHO * ch.data[2 * i + k])
                .sum()
        })
        .collect();
    for g in grids(0.0, 0.0, 0.012, 0.01) {
        let r = rasterize(&c, Some("pigment"), &g).unwrap();
        assert_eq!(r.pigment_width, 2);
        assert_eq!(r.pigment.len(), 2 * g.len());
        for k in 0..2 {
            let got: f64 = (0..g.len())
                .map(|i| r.height[i] * r.pigment[2 * i + k])
                .sum::<f64>()
                * g.pixel_area();
            let err = (got - want[k]).abs() / want[k];
            assert!(err < 1e-9, "{}×{} component {k}: {err:e}", g.cols, g.rows);
        }
        for (i, &h) in r.height.iter().enumerate() {
            if h == 0.0 {
                assert_eq!(&r.pigment[2 * i..2 * i + 2], &[0.0, 0.0]);
            }
        }
    }
}

#[test]
fn raster_flattened_glob_matches_its_dome() {
    // A glob flattened to h = r/2: the lattice dome approximates the half ellipsoid
    // z = h √(1 − d²/r²).
    let (r0, h) = (4e-3, 2e-3);
    let mut c = Complex::default();
    glob(&mut c, [0.0, 0.0], r0, Some(h), 20);
    let g = RasterGrid::covering(-5e-3, -5e-3, 5e-3, 5e-3, 100, 100).unwrap();
    let r = rasterize(&c, None, &g).unwrap();
    // Centre: the four pixels around the axis.
    let centre =
        (r.height_at(49, 49) + r.height_at(50, 49) + r.height_at(49, 50) + r.height_at(50, 50))
            / 4.0;
    eprintln!("dome centre {centre:e} m vs {h:e} m");
    assert!((centre - h).abs() < 0.03 * h, "centre {centre} vs {h}");
    // Mean height on the ring d ∈ [0.4, 0.6] r within a few % of the ellipsoid's.
    let (mut got, mut want, mut n) = (0.0, 0.0, 0);
    for row in 0..g.rows {
        for col in 0..g.cols {
            let [x, y] = g.pixel_center(col, row);
            let d = (x * x + y * y).sqrt() / r0;
            if (0.4..0.6).contains(&d) {
                got += r.height_at(col, row);
                want += h * (1.0 - d * d).sqrt();
                n += 1;
            }
        }
    }
    eprintln!(
        "dome ring d ∈ [0.4, 0.6] r: {:e} vs {:e} over {n} pixels",
        got / n as f64,
        want / n as f64
    );
    assert!((got - want).abs() < 0.05 * want);
    // Nothing beyond the radius, nothing taller than h.
    assert!(r.max_height() <= h * (1.0 + 1e-9));
}

#[test]
fn raster_two_halves_give_their_pigments() {
    // A layer whose left half (x < 5 mm) has pigment [1, 0] and right half [0, 1].
    let mut c = Complex::default();
    layer(&mut c, [0.0, 0.0], [0.01, 0.004], 5e-4, 5e-4);
    let n = c.particles.len();
    let data = (0..n)
        .flat_map(|i| {
            if c.particles.x[i].x < 0.005 - 1e-9 {
                [1.0, 0.0]
            } else {
                [0.0, 1.0]
            }
        })
        .collect();
    c.particles.channels.push(Channel {
        name: "pigment".into(),
        width: 2,
        data,
        labels: Vec::new(),
    });
    let g = RasterGrid::covering(0.0, 0.0, 0.01, 0.004, 100, 40).unwrap();
    let r = rasterize(&c, Some("pigment"), &g).unwrap();
    for row in 0..g.rows {
        for col in 0..g.cols {
            let [x, _] = g.pixel_center(col, row);
            let q = r.pigment_at(col, row);
            if x < 0.0045 - 0.5e-4 {
                assert!(
                    (q[0] - 1.0).abs() < 1e-12 && q[1].abs() < 1e-12,
                    "({col}, {row}) {q:?}"
                );
            } else if x > 0.005 + 0.5e-4 {
                assert!(
                    q[0].abs() < 1e-12 && (q[1] - 1.0).abs() < 1e-12,
                    "({col}, {row}) {q:?}"
                );
            } else {
                // The band of triangles joining the halves mixes them by volume.
                assert!((q[0] + q[1] - 1.0).abs() < 1e-12, "({col}, {row}) {q:?}");
            }
        }
    }
    // In the joining band [4.5, 5] mm, a triangle has one or two vertices on each side: the
    // pixel mix is the volume-weighted mean of 1/3 and 2/3, so strictly between.
    let q = r.pigment_at(47, 20);
    assert!(q[0] > 0.2 && q[0] < 0.8, "{q:?}");
    // Pigment amount: Σ H c ΔxΔy = Σ (m/ρ) c.
    let p = &c.particles;
    let want: f64 = (0..n)
        .map(|i| p.mass[i] / RHO * p.channels[0].data[2 * i])
        .sum();
    let got: f64 = (0..g.len())
        .map(|i| r.height[i] * r.pigment[2 * i])
        .sum::<f64>()
        * g.pixel_area();
    assert!((got - want).abs() < 1e-9 * want);
}

#[test]
fn raster_is_bit_identical_for_any_thread_count() {
    let c = mixed();
    let g = RasterGrid::covering(0.0, 0.0, 0.012, 0.01, 97, 83).unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| rasterize(&c, Some("pigment"), &g).unwrap())
    };
    let (a, b, d) = (run(1), run(2), run(3));
    let bits = |r: &CanvasRaster| {
        let mut v: Vec<u64> = r.height.iter().map(|h| h.to_bits()).collect();
        v.extend(r.pigment.iter().map(|h| h.to_bits()));
        v.push(r.volume_outside.to_bits());
        v.push(r.paint_volume.to_bits());
        v
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(bits(&a), bits(&d));
}

#[test]
fn raster_edge_on_elements_stay_bounded() {
    // A vertical sheet (the xz plane), a vertical filament and a near-vertical sliver tet.
    let mut c = Complex::default();
    let lambda = 2e-4;
    let h = 3e-3;
    let area = 0.5 * 4e-3 * h;
    let a = c.particles.push(
        DVec3::new(0.002, 0.005, 0.0),
        DVec3::ZERO,
        0.0,
        RHO,
        lambda,
        0.0,
        1e-3,
        0,
    );
    let b = c.particles.push(
        DVec3::new(0.006, 0.005, 0.0),
        DVec3::ZERO,
        0.0,
        RHO,
        lambda,
        0.0,
        1e-3,
        0,
    );
    let d = c.particles.push(
        DVec3::new(0.004, 0.005, h),
        DVec3::ZERO,
        0.0,
        RHO,
        lambda,
        0.0,
        1e-3,
        0,
    );
    c.tris.push([a, b, d]);
    for i in [a, b, d] {
        c.particles.mass[i as usize] = RHO * lambda * area / 3.0;
    }
    filament(
        &mut c,
        &[
            DVec3::new(0.008, 0.002, 0.0),
            DVec3::new(0.008, 0.002, 2e-3),
        ],
        3e-4,
    );
    // A tet nearly in the plane x = 0.003 (x spread 1e-6 m).
    let base = c.particles.len() as u32;
    for x in [
        DVec3::new(0.003, 0.008, 0.0),
        DVec3::new(0.003, 0.009, 0.0),
        DVec3::new(0.003, 0.0085, 1e-3),
        DVec3::new(0.003 + 1e-6, 0.0085, 0.4e-3),
    ] {
        c.particles
            .push(x, DVec3::ZERO, 0.0, RHO, 0.0, 0.0, 1e-3, 0);
    }
    c.tets.push([base, base + 1, base + 2, base + 3]);
    if c.tet_signed_volume(0) < 0.0 {
        c.tets[0].swap(0, 1);
    }
    let vt = c.tet_signed_volume(0);
    for k in 0..4 {
        c.particles.mass[(base + k) as usize] = RHO * vt / 4.0;
    }
    c.validate().unwrap();
    let worst = conserves("edge-on", &c, &grids(0.0, 0.0, 0.01, 0.01), false, 1e-9);
    assert!(worst < 1e-9);
    for g in grids(0.0, 0.0, 0.01, 0.01) {
        let r = rasterize(&c, None, &g).unwrap();
        // No column taller than the tallest element (3 mm) plus its thickness.
        assert!(
            r.max_height() < h + lambda,
            "{}×{}: {}",
            g.cols,
            g.rows,
            r.max_height()
        );
    }
}

#[test]
fn raster_errors_are_reported_not_panicked() {
    let mut c = mixed();
    let g = RasterGrid::covering(0.0, 0.0, 0.012, 0.01, 8, 8).unwrap();
    assert!(matches!(
        rasterize(&c, Some("glaze"), &g),
        Err(RasterError::MissingChannel { ref name, ref available }) if name == "glaze" && available == "pigment"
    ));
    let bad = RasterGrid { cols: 0, ..g };
    assert!(matches!(
        rasterize(&c, None, &bad),
        Err(RasterError::Grid(_))
    ));
    assert!(RasterGrid::covering(0.0, 0.0, f64::NAN, 1.0, 4, 4).is_err());
    assert!(RasterGrid::covering(0.0, 1.0, 1.0, 1.0, 4, 4).is_err());
    assert!(RasterGrid::with_pixel_size(0.0, 0.0, 1.0, 1.0, 0.0).is_err());
    c.particles.channels[0].data.pop();
    assert!(matches!(
        rasterize(&c, Some("pigment"), &g),
        Err(RasterError::ChannelLength { .. })
    ));
    let mut c = mixed();
    c.particles.x[3].y = f64::NAN;
    assert!(matches!(
        rasterize(&c, None, &g),
        Err(RasterError::BadParticle { particle: 3, .. })
    ));
    let mut c = mixed();
    c.particles.thickness[0] = -1.0;
    assert!(matches!(
        rasterize(&c, None, &g),
        Err(RasterError::BadParticle { particle: 0, .. })
    ));
    let mut c = mixed();
    c.segs.push([0, 1_000_000]);
    assert!(matches!(
        rasterize(&c, None, &g),
        Err(RasterError::BadIndex {
            kind: "segment",
            ..
        })
    ));
    let mut c = mixed();
    let last = c.particles.len() - 1;
    c.particles.mass[last] = 0.0;
    assert!(matches!(
        rasterize(&c, None, &g),
        Err(RasterError::BadParticle { .. })
    ));
    // A bare canvas is fine: zero height, zero pigment.
    let mut e = Complex::default();
    e.particles.channels.push(Channel {
        name: "pigment".into(),
        width: 3,
        data: vec![],
        labels: Vec::new(),
    });
    let r = rasterize(&e, Some("pigment"), &g).unwrap();
    assert!(r.height.iter().all(|&h| h == 0.0) && r.pigment.iter().all(|&q| q == 0.0));
    assert_eq!(
        (r.total_volume(), r.paint_volume, r.volume_outside),
        (0.0, 0.0, 0.0)
    );
    let _ = PI;
}
