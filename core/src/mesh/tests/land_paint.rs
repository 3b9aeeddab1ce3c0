//! Paint placed on paint joins it ([`crate::mesh::land_paint`]): what broke was that a layer
//! on a layer was two coplanar sheets and a glob on a layer stood with its base inside it.

use std::path::Path;

use glam::{DVec2, DVec3};

use crate::complex::{Channel, Complex, Incidence};
use crate::mesh::land_paint::{LandingReport, land_paint};
use crate::scene::build::ShapeAttributes;
use crate::scene::canvas_paint::{CanvasPaint, add_canvas_paint};

const RHO: f64 = 1200.0;
const SPACING: f64 = 5e-4;

fn attr(material: u16) -> ShapeAttributes {
    ShapeAttributes {
        material,
        density: RHO,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: SPACING,
    }
}

/// An empty complex with a two-component pigment channel.
fn canvas() -> Complex {
    let mut c = Complex::default();
    c.particles.channels.push(Channel {
        name: "pigment".into(),
        width: 2,
        data: Vec::new(),
        labels: vec!["a".into(), "b".into()],
    });
    c
}

/// Adds `paint` with pigment `pigment` (one component set to 1).
fn add(c: &mut Complex, paint: &CanvasPaint, pigment: usize, material: u16) {
    let r = add_canvas_paint(c, paint, 0.0, attr(material), SPACING, Path::new(".")).unwrap();
    let ch = &mut c.particles.channels[0];
    for i in r {
        ch.data[2 * i..2 * i + 2].copy_from_slice(&[0.0, 0.0]);
        ch.data[2 * i + pigment] = 1.0;
    }
}

/// Σ m·c per pigment component.
fn pigment_mass(c: &Complex) -> [f64; 2] {
    let p = &c.particles;
    let mut s = [0.0; 2];
    for i in 0..p.len() {
        for (k, sk) in s.iter_mut().enumerate() {
            *sk += p.mass[i] * p.channels[0].data[2 * i + k];
        }
    }
    s
}

fn volume(c: &Complex) -> f64 {
    (0..c.particles.len())
        .map(|i| c.particles.mass[i] / c.particles.density[i])
        .sum()
}

/// Projected area of the free triangles, and how many of them cover the canvas point `q`.
fn tri_area(c: &Complex) -> f64 {
    c.tris
        .iter()
        .map(|f| {
            let [a, b, d] = f.map(|v| c.particles.x[v as usize].truncate());
            0.5 * (b - a).perp_dot(d - a).abs()
        })
        .sum()
}

fn covering(c: &Complex, q: DVec2) -> usize {
    c.tris
        .iter()
        .filter(|f| {
            let [a, b, d] = f.map(|v| c.particles.x[v as usize].truncate());
            let s = [
                (b - a).perp_dot(q - a),
                (d - b).perp_dot(q - b),
                (a - d).perp_dot(q - d),
            ];
            s.iter().all(|&x| x > 0.0) || s.iter().all(|&x| x < 0.0)
        })
        .count()
}

/// Builds `first`, then `second` on top of it, and lands the second; checks that mass,
/// volume (Σ m/ρ) and each pigment's mass are exact and the result is a valid complex.
fn place_on(first: &[CanvasPaint], second: &CanvasPaint) -> (Complex, Complex, LandingReport) {
    let mut c = canvas();
    for (k, p) in first.iter().enumerate() {
        add(&mut c, p, k % 2, 0);
    }
    let n0 = c.particles.len();
    let before = c.clone();
    add(&mut c, second, 1, 1);
    let (m, v, pig) = (c.particles.total_mass(), volume(&c), pigment_mass(&c));
    let (joined, lineage, rep) = land_paint(c.clone(), n0);
    joined.validate().unwrap();
    assert_eq!(lineage.parents.len(), joined.particles.len());
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(joined.particles.total_mass(), m) < 1e-13, "mass");
    assert!(rel(volume(&joined), v) < 1e-13, "volume Σ m/ρ");
    let pj = pigment_mass(&joined);
    for k in 0..2 {
        assert!(
            rel(pj[k], pig[k]) < 1e-12,
            "pigment {k}: {} against {}",
            pj[k],
            pig[k]
        );
    }
    (before, joined, rep)
}

fn layer(x0: f64, x1: f64, t: f64) -> CanvasPaint {
    CanvasPaint::Layer {
        min: [x0, 0.0],
        max: [x1, 6e-3],
        thickness: t,
        spacing: None,
    }
}

/// Mean thickness of the sheet particles whose x lies in `[a, b]` (and away from the
/// layer's long edges).
fn mean_thickness(c: &Complex, a: f64, b: f64) -> f64 {
    let inc = Incidence::new(c);
    let (mut s, mut n) = (0.0, 0);
    for i in 0..c.particles.len() {
        let x = c.particles.x[i];
        if !inc.tris(i).is_empty() && x.x > a && x.x < b && x.y > 1e-3 && x.y < 5e-3 {
            s += c.particles.thickness[i];
            n += 1;
        }
    }
    assert!(n > 0, "no sheet particles in [{a}, {b}]");
    s / n as f64
}

/// A second layer overlapping half of the first (on a lattice offset by half a spacing, so
/// no vertices coincide) thickens the first where they overlap: one sheet, covering each
/// canvas point once, as thick as the two layers together.
#[test]
fn a_layer_on_a_layer_thickens_it_instead_of_lying_inside_it() {
    let (before, c, rep) = place_on(&[layer(0.0, 10e-3, 3e-4)], &layer(5.25e-3, 15.25e-3, 2e-4));
    assert!(rep.landed > 0 && rep.taken == 0, "{rep:?}");
    // The overlap is 4.75 mm of the 10 mm second layer.
    let overlap = 4.75e-3 * 6e-3 * 2e-4;
    assert!(
        (rep.landed_volume - overlap).abs() < 0.1 * overlap,
        "landed {:e} m³ of the {overlap:e} m³ that overlaps",
        rep.landed_volume
    );
    let union = 15.25e-3 * 6e-3;
    let area = tri_area(&c);
    assert!(
        (area - union).abs() < 0.02 * union,
        "projected sheet area {area:e} m² against the union's {union:e} m² (before: {:e})",
        tri_area(&before) + 10e-3 * 6e-3
    );
    for k in 0..40 {
        let q = DVec2::new(0.2e-3 + k as f64 * 0.375e-3, 3.1e-3);
        let n = covering(&c, q);
        assert!(n <= 1, "canvas point {q} under {n} triangles");
    }
    let t_overlap = mean_thickness(&c, 6e-3, 9e-3);
    assert!(
        (t_overlap - 5e-4).abs() < 0.05 * 5e-4,
        "overlap {t_overlap:e} m thick, not the 5e-4 m of both layers"
    );
    assert!((mean_thickness(&c, 1e-3, 4e-3) - 3e-4).abs() < 1e-9);
    assert!((mean_thickness(&c, 11e-3, 14e-3) - 2e-4).abs() < 1e-9);
}

/// A glob set down on a layer takes the layer under its base into its volume: no sheet is
/// left inside the glob, and the glob carries the layer's paint there.
#[test]
fn a_glob_set_on_a_layer_takes_the_layer_under_it() {
    let r = 2e-3;
    let glob = CanvasPaint::Glob {
        center: [5e-3, 3e-3],
        radius: r,
        height: None,
        cells: None,
    };
    let (before, c, rep) = place_on(&[layer(0.0, 10e-3, 3e-4)], &glob);
    assert!(rep.taken > 0 && rep.landed == 0, "{rep:?}");
    // The layer under the glob's base, and under that base widened by a spacing (the
    // sheet particles' own areas reach half a spacing beyond them, and a particle up to a
    // quarter spacing outside a tet lands in it).
    let base: f64 = c
        .tets
        .iter()
        .flat_map(|t| {
            [
                [t[0], t[1], t[2]],
                [t[0], t[1], t[3]],
                [t[0], t[2], t[3]],
                [t[1], t[2], t[3]],
            ]
        })
        .filter(|f| f.iter().all(|&v| c.particles.x[v as usize].z.abs() < 1e-12))
        .map(|f| {
            let [a, b, d] = f.map(|v| c.particles.x[v as usize].truncate());
            0.5 * (b - a).perp_dot(d - a).abs()
        })
        .sum();
    let wide = base
        + 2.0 * (std::f64::consts::PI * base).sqrt() * SPACING
        + std::f64::consts::PI * SPACING * SPACING;
    assert!(
        rep.taken_volume > 3e-4 * base && rep.taken_volume < 3e-4 * wide,
        "took {:e} m³; the layer under the glob's base holds {:e} m³, under it widened {:e} m³",
        rep.taken_volume,
        3e-4 * base,
        3e-4 * wide
    );
    for k in 0..16 {
        let a = k as f64 * std::f64::consts::TAU / 16.0;
        // The stitch to the sheet around reaches at most about a spacing inside the rim.
        for rr in [0.0, 0.3 * r, 0.6 * r] {
            let q = DVec2::new(5.037e-3 + rr * a.cos(), 3.051e-3 + rr * a.sin());
            assert_eq!(covering(&c, q), 0, "a sheet is left under the glob at {q}");
        }
    }
    assert_eq!(covering(&before, DVec2::new(5.037e-3, 3.051e-3)), 1);
    // The sheet around the glob is still there, and stitched to it.
    let inc = Incidence::new(&c);
    let stitched = (0..c.particles.len())
        .filter(|&i| !inc.tets(i).is_empty() && !inc.tris(i).is_empty())
        .count();
    assert!(
        stitched > 8,
        "{stitched} glob particles hold the sheet around it"
    );
    let (full, band) = (
        10e-3 * 6e-3,
        2.0 * (std::f64::consts::PI * base).sqrt() * SPACING,
    );
    let area = tri_area(&c);
    assert!(
        area > full - wide && area < full - base + band,
        "sheet area {area:e} m² left of {full:e} m² around a base of {base:e} m²"
    );
}

/// Paint placed beside paint lands nowhere and changes nothing.
#[test]
fn paint_beside_paint_is_left_as_it_is() {
    let (_, c, rep) = place_on(&[layer(0.0, 5e-3, 3e-4)], &layer(6e-3, 10e-3, 2e-4));
    assert_eq!(rep, LandingReport::default());
    assert!((tri_area(&c) - 9e-3 * 6e-3).abs() < 1e-9 * 9e-3 * 6e-3);
}

/// Three glazes of two pigments stacked exactly on one another (the same lattice) make one
/// sheet three layers thick, each canvas point under one triangle.
#[test]
fn three_coincident_glazes_make_one_sheet() {
    let g = layer(0.0, 6e-3, 1e-4);
    let mut c = canvas();
    let mut n0 = 0;
    for k in 0..3 {
        add(&mut c, &g, k % 2, 0);
        let (joined, _, rep) = land_paint(c, n0);
        assert_eq!(
            rep.landed,
            if k == 0 { 0 } else { 169 },
            "glaze {k}: {rep:?}"
        );
        c = joined;
        n0 = c.particles.len();
    }
    let one = 13 * 13;
    assert_eq!(
        c.particles.len(),
        one,
        "three glazes on one lattice: one sheet's particles"
    );
    assert!((mean_thickness(&c, 1e-3, 5e-3) - 3e-4).abs() < 1e-12);
    let q = DVec2::new(2.1e-3, 3.3e-3);
    assert_eq!(covering(&c, q), 1);
    let pm = pigment_mass(&c);
    assert!(
        (pm[0] / pm[1] - 2.0).abs() < 1e-12,
        "pigments {pm:?}: two glazes of a, one of b"
    );
}
