//! Tests of the fluid source: validation, layouts, the emitted meshes, the mass rule and
//! its control-volume identity, shape schedules, chopping independence and integration
//! hooks (remap, gaps, refused joins).

use std::collections::HashMap;
use std::f64::consts::PI;

use glam::DVec3;

use super::outlet::{Band, Section, disk_rings, frame};
use super::*;
use crate::complex::mutation::Lineage;
use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, ControlVolumes, DofMap, Incidence};

const RHO: f64 = 1200.0;
/// Spacing (m).
const H: f64 = 1e-3;
/// Exit speed (m/s): a layer every H/U = 5 ms.
const U: f64 = 0.2;

fn disk(radius: f64) -> OutletShape {
    OutletShape::Disk { radius }
}
fn slot(width: f64, thickness: f64) -> OutletShape {
    OutletShape::Slot { width, thickness }
}
fn round(diameter: f64) -> OutletShape {
    OutletShape::Round { diameter }
}
fn key(time: f64, shape: OutletShape) -> OutletKey {
    OutletKey { time, shape }
}

/// A nozzle pointing down from 10 cm above the origin.
fn source(keys: Vec<OutletKey>) -> Source {
    Source {
        name: "nozzle".into(),
        material: 2,
        density: RHO,
        temperature: 20.0,
        position: DVec3::new(0.0, 0.0, 0.1),
        direction: DVec3::NEG_Z,
        speed: U,
        spacing: H,
        start: 0.0,
        stop: f64::INFINITY,
        keys,
        state: EmitState::default(),
    }
}

/// The time at which `layers` spacings and a half have flowed (no layer is due then).
fn after_layers(layers: f64) -> f64 {
    (layers + 0.5) * H / U
}

/// Free flight, what the simulator would do to the emitted fluid between calls.
fn drift(c: &mut Complex, dt: f64) {
    for i in 0..c.particles.len() {
        let v = c.particles.v[i];
        c.particles.x[i] += v * dt;
    }
}

/// Emits over consecutive intervals of `times`, the fluid already in `c` (as it is at
/// `times[0]`) drifting over each interval before the call, as a simulation step would.
fn run(s: &mut Source, c: &mut Complex, times: &[f64]) -> EmitReport {
    let mut total = EmitReport::default();
    for w in times.windows(2) {
        drift(c, w[1] - w[0]);
        total += s.emit(c, w[0], w[1]);
    }
    total
}

fn steps(t_end: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| t_end * i as f64 / n as f64).collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Incidence and control volumes W_n (Eq. 4) of the complex.
fn control_volumes(c: &Complex) -> (Incidence, ControlVolumes) {
    let inc = Incidence::new(c);
    let geo = ElementGeometry::new(c).expect("emitted elements are not degenerate");
    let dofs = DofMap::new(c, &inc);
    let cv = ControlVolumes::new(c, &inc, &geo, &dofs);
    (inc, cv)
}

/// The largest relative |ρ W_n − m_n| over particles; also checks Σ ρ W_n against Σ m.
fn identity_error(c: &Complex) -> f64 {
    let (_, cv) = control_volumes(c);
    let p = &c.particles;
    let total_w: f64 = (0..p.len()).map(|i| p.density[i] * cv.w[i]).sum();
    assert!(rel(total_w, p.total_mass()) < 1e-9, "Σ ρW vs Σ m");
    (0..p.len())
        .map(|i| rel(p.density[i] * cv.w[i], p.mass[i]))
        .fold(0.0, f64::max)
}

#[test]
fn validation_errors_name_the_bad_field() {
    let ok = source(vec![key(0.0, disk(3e-3)), key(1.0, slot(4e-3, 2e-4))]);
    assert_eq!(ok.validate(), Ok(()));
    type Edit = fn(&mut Source);
    let cases: Vec<(&str, Edit)> = vec![
        ("density", |s| s.density = 0.0),
        ("speed", |s| s.speed = -1.0),
        ("spacing", |s| s.spacing = f64::NAN),
        ("temperature", |s| s.temperature = f64::INFINITY),
        ("position", |s| s.position.y = f64::NAN),
        ("direction", |s| s.direction = DVec3::ZERO),
        ("direction", |s| s.direction = DVec3::new(0.0, 0.0, -2.0)),
        ("direction", |s| s.direction.x = f64::NAN),
        ("start", |s| s.start = f64::NEG_INFINITY),
        ("stop", |s| (s.start, s.stop) = (1.0, 0.5)),
        ("stop", |s| s.stop = f64::NAN),
        ("keys", |s| s.keys.clear()),
        ("keys[1].time", |s| s.keys[1].time = -1.0),
        ("keys[1].time", |s| s.keys[1].time = 0.0),
        ("keys[0].time", |s| s.keys[0].time = f64::NAN),
        ("keys[0].shape.radius", |s| s.keys[0].shape = disk(-1e-3)),
        ("keys[0].shape.radius", |s| s.keys[0].shape = disk(0.4e-3)),
        ("keys[0].shape.radius", |s| s.keys[0].shape = disk(1.0)),
        ("keys[1].shape.width", |s| s.keys[1].shape = slot(0.0, 1e-4)),
        ("keys[1].shape.width", |s| {
            s.keys[1].shape = slot(0.4e-3, 1e-4)
        }),
        ("keys[1].shape.thickness", |s| {
            s.keys[1].shape = slot(4e-3, -1.0)
        }),
        ("keys[1].shape.diameter", |s| s.keys[1].shape = round(0.0)),
    ];
    for (field, edit) in cases {
        let mut s = ok.clone();
        edit(&mut s);
        let e = s.validate().expect_err(field);
        assert_eq!(e.field, field, "{e}");
        let message = e.to_string();
        assert!(
            message.starts_with(&format!("source 'nozzle': {field}: ")),
            "{message}"
        );
        if !s.keys.is_empty() {
            let mut c = Complex::default();
            assert_eq!(s.emit(&mut c, 0.0, 1.0), EmitReport::default(), "{field}");
            assert!(c.particles.is_empty());
        }
    }
}

#[test]
fn outlet_frame_is_right_handed_with_the_documented_slot_axis() {
    // A nozzle pointing down: the slot lies along +x.
    let (e1, e2) = frame(DVec3::NEG_Z);
    assert_eq!((e1, e2), (DVec3::X, DVec3::NEG_Y));
    // Pointing along x: the least aligned axis is y (ties go to the lower axis).
    assert_eq!(frame(DVec3::X).0, DVec3::Y);
    for d in [
        DVec3::Y,
        DVec3::Z,
        DVec3::new(1.0, 2.0, 3.0).normalize(),
        DVec3::new(-0.3, 0.1, -0.9).normalize(),
    ] {
        let (e1, e2) = frame(d);
        assert!((e1.length() - 1.0).abs() < 1e-15 && (e2.length() - 1.0).abs() < 1e-15);
        assert!(e1.dot(d).abs() < 1e-15 && e2.dot(d).abs() < 1e-15);
        assert!((e1.cross(e2) - d).length() < 1e-15);
    }
}

#[test]
fn disk_section_triangulates_a_polygon_of_area_pi_r_squared() {
    for (radius, rings) in [(0.5e-3, 1), (2.2e-3, 2), (3e-3, 3), (5.4e-3, 5)] {
        let section = Section::new(&disk(radius), H);
        assert_eq!(disk_rings(radius, H), rings);
        assert_eq!(section.points.len(), 1 + 3 * rings * (rings + 1));
        assert_eq!(section.triangles.len(), 6 * rings * rings);
        let mut area = 0.0;
        let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
        for &[a, b, c] in &section.triangles {
            let (pa, pb, pc) = (
                section.points[a as usize],
                section.points[b as usize],
                section.points[c as usize],
            );
            let signed = 0.5 * (pb - pa).perp_dot(pc - pa);
            assert!(signed > 0.0, "counter-clockwise");
            area += signed;
            for (p, q) in [(a, b), (b, c), (c, a)] {
                // Each oriented edge once (consistent orientation)...
                assert!(edges.insert((p, q), 1).is_none());
            }
        }
        // ... interior edges in both directions, the 6R boundary edges in one.
        let boundary = edges.keys().filter(|&&(p, q)| !edges.contains_key(&(q, p)));
        assert_eq!(boundary.count(), 6 * rings);
        assert!(rel(area, PI * radius * radius) < 1e-13, "area {area}");
    }
}

#[test]
fn disk_source_emits_a_valid_conforming_column_with_exact_mass() {
    let radius = 3e-3;
    let mut s = source(vec![key(0.0, disk(radius))]);
    let mut c = Complex::default();
    let t = after_layers(20.0);
    let report = s.emit(&mut c, 0.0, t);
    c.validate().expect("valid complex");
    let (rings, layers, bands) = (3, 21, 20);
    let n = 1 + 3 * rings * (rings + 1);
    let per_band = 3 * 6 * rings * rings;
    assert_eq!((report.layers, report.pieces), (layers, 1));
    assert_eq!(report.particles, layers * n);
    assert_eq!(
        (report.tets, report.tris, report.segs),
        (bands * per_band, 0, 0)
    );
    assert_eq!(c.tets.len(), report.tets);

    // Every tet positive; every face in one tet (the surface) or two (interior): the
    // surface is the two end caps and two triangles per boundary edge per band.
    let mut volume = 0.0;
    let mut faces: HashMap<[u32; 3], usize> = HashMap::new();
    for (i, t) in c.tets.iter().enumerate() {
        let v = c.tet_signed_volume(i);
        assert!(v > 0.0);
        volume += v;
        for skip in 0..4 {
            let mut f = [0; 3];
            let mut k = 0;
            for (j, &p) in t.iter().enumerate() {
                if j != skip {
                    f[k] = p;
                    k += 1;
                }
            }
            f.sort_unstable();
            *faces.entry(f).or_default() += 1;
        }
    }
    assert!(faces.values().all(|&m| m == 1 || m == 2));
    let surface = faces.values().filter(|&&m| m == 1).count();
    assert_eq!(surface, 2 * 6 * rings * rings + bands * 2 * 6 * rings);

    // Volume: r_eff = radius exactly (the 6R-gon has area π r²), length (layers − 1)·H.
    let column = PI * radius * radius * bands as f64 * H;
    assert!(
        rel(volume, column) < 1e-12,
        "volume error {:e}",
        rel(volume, column)
    );
    let mass = c.particles.total_mass();
    assert!(
        rel(mass, RHO * volume) < 1e-12,
        "mass error {:e}",
        rel(mass, RHO * volume)
    );
    assert!(rel(report.mass, mass) < 1e-12);
    assert!(rel(report.mass, RHO * report.volume) < 1e-12);
    assert!(rel(report.volume, column) < 1e-12);

    // Layer k left at k·H/U and is in free flight: its centre is H·(t·U/H − k) below the
    // outlet; every particle moves at U along the direction, λ = 0, h = H.
    for k in 0..layers {
        let centre = c.particles.x[k * n];
        let expect = s.position + s.direction * U * (t - k as f64 * H / U);
        assert!((centre - expect).length() < 1e-15, "layer {k}");
    }
    let p = &c.particles;
    assert!(p.v.iter().all(|&v| v == DVec3::new(0.0, 0.0, -U)));
    assert!(p.thickness.iter().all(|&l| l == 0.0));
    assert!(p.length_scale.iter().all(|&h| h == H) && p.material.iter().all(|&m| m == 2));
    assert!(p.temperature.iter().all(|&x| x == 20.0) && p.density.iter().all(|&r| r == RHO));
}

#[test]
fn masses_satisfy_the_control_volume_identity_for_every_shape() {
    for shape in [disk(2e-3), slot(5e-3, 2e-4), round(5e-4)] {
        let mut s = source(vec![key(0.0, shape)]);
        let mut c = Complex::default();
        let section = Section::new(&shape, H);
        let n = section.points.len();

        // A lone first layer: droplets holding the shares of the band that will join it.
        let t1 = after_layers(0.0);
        s.emit(&mut c, 0.0, t1);
        let (inc, _) = control_volumes(&c);
        assert_eq!(c.particles.len(), n);
        assert!((0..n).all(|i| inc.is_point(i)));
        let first = c.particles.mass.clone();
        let next = Band::new(&shape, &section, H, RHO, 1);
        assert_eq!(first, next.share[..n].to_vec());

        // The band forms: measured at the actual positions (here the nominal ones up to
        // rounding, nothing having moved but free flight), the first layer's mass changes
        // only by rounding.
        let r = run(&mut s, &mut c, &[t1, after_layers(1.0)]);
        assert_eq!((r.layers, r.pieces), (1, 0), "{shape:?}");
        assert_eq!(r.tets + r.tris + r.segs, next.measure.len());
        for (m, f) in c.particles.mass[..n].iter().zip(&first) {
            assert!(rel(*m, *f) < 1e-12, "{shape:?}: {m} vs {f}");
        }
        assert!(identity_error(&c) < 1e-9, "{shape:?} after one band");

        // Fully formed bands: m = ρ W_n for every particle, including the leading layer,
        // which holds exactly its downstream band's share until the next layer arrives.
        let t = [after_layers(1.0), after_layers(4.0)];
        assert_eq!(run(&mut s, &mut c, &t).pieces, 0);
        let err = identity_error(&c);
        assert!(err < 1e-9, "{shape:?}: {err:e}");
        let lead: Vec<usize> = s.last_layer().iter().map(|&p| p as usize).collect();
        let band = Band::new(&shape, &section, H, RHO, 5);
        let held: Vec<f64> = lead.iter().map(|&i| c.particles.mass[i]).collect();
        let downstream = Band::new(&shape, &section, H, RHO, 4);
        for (h, d) in held.iter().zip(&downstream.share[n..]) {
            assert!(rel(*h, *d) < 1e-12, "downstream share {h} vs {d}");
        }
        let r = run(&mut s, &mut c, &[t[1], after_layers(5.0)]);
        assert_eq!(r.pieces, 0);
        for (j, &i) in lead.iter().enumerate() {
            let want = held[j] + band.share[j];
            assert!(rel(c.particles.mass[i], want) < 1e-12, "upstream share");
        }
        assert!(identity_error(&c) < 1e-9);
    }
}

/// The Figure 3 schedule: a disk, then a slot, then a fine nozzle, stopping at 0.1525 s.
fn figure3() -> Source {
    let mut s = source(vec![
        key(0.0, disk(2e-3)),
        key(0.0525, slot(4e-3, 3e-4)),
        key(0.1025, round(6e-4)),
    ]);
    s.stop = 0.1525;
    s
}

#[test]
fn a_narrowing_outlet_emits_tets_then_triangles_then_segments() {
    let mut s = figure3();
    let mut c = Complex::default();
    let report = run(&mut s, &mut c, &steps(0.2, 200));
    c.validate().expect("valid complex");
    // Layers every 5 ms: 11 disk layers (0–50 ms), 10 slot layers, 10 round ones.
    assert_eq!((report.layers, report.pieces), (31, 3));
    assert_eq!(report.particles, 11 * 19 + 10 * 5 + 10);
    assert_eq!(c.tets.len(), 10 * 72);
    assert_eq!(c.tris.len(), 9 * 8);
    assert_eq!(c.segs.len(), 9);
    assert_eq!((report.tets, report.tris, report.segs), (720, 72, 9));

    // Each piece has its own thickness, and the pieces follow one another in index order.
    let p = &c.particles;
    let of = |elems: Vec<u32>| {
        let lo = elems.iter().min().copied().unwrap_or(0);
        let hi = elems.iter().max().copied().unwrap_or(0);
        let lambda: Vec<f64> = elems.iter().map(|&i| p.thickness[i as usize]).collect();
        (lo, hi, lambda)
    };
    let (_, tet_hi, tet_l) = of(c.tets.iter().flatten().copied().collect());
    let (tri_lo, tri_hi, tri_l) = of(c.tris.iter().flatten().copied().collect());
    let (seg_lo, _, seg_l) = of(c.segs.iter().flatten().copied().collect());
    assert!(tet_hi < tri_lo && tri_hi < seg_lo);
    assert!(tet_l.iter().all(|&l| l == 0.0));
    assert!(tri_l.iter().all(|&l| l == 3e-4));
    assert!(seg_l.iter().all(|&l| l == 6e-4));
    assert!(identity_error(&c) < 1e-9);

    // Mass: the three pieces' bands (each shape change leaves one band unmeshed).
    let bands = [
        (disk(2e-3), 10.0),
        (slot(4e-3, 3e-4), 9.0),
        (round(6e-4), 9.0),
    ];
    let volume: f64 = bands.iter().map(|(s, k)| s.area() * k * H).sum();
    assert!(rel(report.volume, volume) < 1e-12);
    assert!(rel(c.particles.total_mass(), RHO * volume) < 1e-12);
    assert!(rel(report.mass, c.particles.total_mass()) < 1e-12);

    // Nothing after stop.
    let before = c.particles.len();
    assert_eq!(s.emit(&mut c, 0.2, 1.0), EmitReport::default());
    assert_eq!(c.particles.len(), before);
}

#[test]
fn emission_does_not_depend_on_how_time_is_chopped() {
    let t_end = 0.16;
    let mut one = figure3();
    let mut c1 = Complex::default();
    let r1 = one.emit(&mut c1, 0.0, t_end);
    // Uneven calls: tiny ones first (most place nothing), then ones spanning two layers.
    let times: Vec<f64> = (0..=60)
        .map(|i| t_end * (i as f64 / 60.0).powi(2))
        .collect();
    let mut many = figure3();
    let mut c2 = Complex::default();
    let r2 = run(&mut many, &mut c2, &times);
    assert_eq!(c1.particles.len(), c2.particles.len());
    assert_eq!(
        (r1.particles, r1.layers, r1.pieces),
        (r2.particles, r2.layers, r2.pieces)
    );
    assert_eq!(
        (c1.tets.clone(), c1.tris.clone()),
        (c2.tets.clone(), c2.tris.clone())
    );
    assert_eq!(c1.segs, c2.segs);
    // Masses agree particle by particle to rounding (bands are measured at positions that
    // differ by rounding between the two ways of stepping); totals too.
    for (a, b) in c1.particles.mass.iter().zip(&c2.particles.mass) {
        assert!(rel(*a, *b) < 1e-12, "{a} vs {b}");
    }
    assert!(rel(r1.mass, r2.mass) < 1e-12 && rel(r1.volume, r2.volume) < 1e-12);
    assert!(rel(c1.particles.total_mass(), c2.particles.total_mass()) < 1e-12);
    // Free flight in one call puts particles where drifting between calls does.
    for (a, b) in c1.particles.x.iter().zip(&c2.particles.x) {
        assert!((*a - *b).length() < 1e-14);
    }
}

#[test]
fn the_same_calls_give_the_same_bits() {
    let emit = || {
        let mut s = figure3();
        s.direction = DVec3::new(0.3, -0.2, -1.0).normalize();
        let mut c = Complex::default();
        run(&mut s, &mut c, &steps(0.16, 37));
        c
    };
    let (a, b) = (emit(), emit());
    let bits = |c: &Complex| {
        let p = &c.particles;
        let x: Vec<[u64; 3]> = p.x.iter().map(|x| x.to_array().map(f64::to_bits)).collect();
        let m: Vec<u64> = p.mass.iter().map(|m| m.to_bits()).collect();
        (x, m)
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!((a.tets, a.tris, a.segs), (b.tets, b.tris, b.segs));
}

#[test]
fn flow_starts_at_start_and_is_not_emitted_twice() {
    let mut s = source(vec![key(0.0, disk(1e-3))]);
    s.start = 0.1;
    let mut c = Complex::default();
    assert_eq!(
        s.emit(&mut c, 0.0, 0.1).layers,
        0,
        "nothing has flowed at start"
    );
    assert_eq!(
        s.emit(&mut c, 0.1, 0.1 + 1e-6).layers,
        1,
        "the front leaves at start"
    );
    assert_eq!(
        s.emit(&mut c, 0.1, 0.1 + 1e-6).layers,
        0,
        "a repeated call adds nothing"
    );
    assert_eq!(s.emit(&mut c, 0.2, 0.1).layers, 0, "t1 < t0");
    // Overlapping calls place each layer once. Layer 0 was not moved since (no drift), so
    // layer 1 lands downstream of it and cannot join it; layers 2 and 3 join layer 1.
    let r = s.emit(&mut c, 0.1, 0.1 + after_layers(3.0));
    assert_eq!((r.layers, r.pieces, r.tets), (3, 1, 2 * 18));
    c.validate().expect("valid");
    // A source with stop = start never flows.
    let mut s = source(vec![key(0.0, disk(1e-3))]);
    s.stop = s.start;
    assert_eq!(s.emit(&mut c, -1.0, 1.0), EmitReport::default());
}

#[test]
fn skipped_time_and_displaced_layers_start_new_pieces() {
    // A caller that skips time skips the layers that flowed meanwhile.
    let mut s = source(vec![key(0.0, disk(1e-3))]);
    let mut c = Complex::default();
    run(&mut s, &mut c, &steps(after_layers(3.0), 7));
    let r = s.emit(&mut c, after_layers(10.0), after_layers(12.0));
    assert_eq!((r.layers, r.pieces), (2, 1));
    assert_eq!(s.layers_emitted(), 13);

    // Fluid pushed back upstream of the outlet: the band would invert, so it is not made.
    let mut s = source(vec![key(0.0, disk(1e-3))]);
    let mut c = Complex::default();
    let t = [0.0, after_layers(3.0), after_layers(4.0)];
    run(&mut s, &mut c, &t[..2]);
    for &i in s.last_layer() {
        c.particles.x[i as usize].z += 2.0 * H;
    }
    let r = s.emit(&mut c, t[1], t[2]);
    assert_eq!((r.layers, r.pieces, r.tets), (1, 1, 0));
    c.validate().expect("no inverted tet");
}

#[test]
fn remap_follows_compaction_and_detaches_when_the_newest_layer_loses_a_particle() {
    let mut s = source(vec![key(0.0, disk(1e-3))]);
    let mut c = Complex::default();
    run(&mut s, &mut c, &steps(after_layers(2.0), 5));
    // Remove one particle of the oldest layer (dropping its tets), as remeshing might.
    let compact = |c: &mut Complex, gone: u32| {
        let mut keep = vec![true; c.particles.len()];
        keep[gone as usize] = false;
        let mut lineage = Lineage::identity(keep.len());
        let map = c.particles.retain(&keep, &mut lineage);
        c.tets.retain(|t| !t.contains(&gone));
        for t in &mut c.tets {
            *t = t.map(|p| map[p as usize]);
        }
        map
    };
    let newest: Vec<u32> = s.last_layer().to_vec();
    let map = compact(&mut c, 0);
    s.remap(&map);
    assert_eq!(
        s.last_layer(),
        newest.iter().map(|&p| p - 1).collect::<Vec<_>>()
    );
    let (t0, t1) = (after_layers(2.0), after_layers(3.0));
    drift(&mut c, t1 - t0);
    let r = s.emit(&mut c, t0, t1);
    assert_eq!((r.layers, r.pieces, r.tets), (1, 0, 18));
    c.validate().expect("valid after remap");

    // Now lose a particle of the newest layer: the next layer starts a new piece.
    let gone = s.last_layer()[3];
    let map = compact(&mut c, gone);
    s.remap(&map);
    assert!(s.last_layer().is_empty());
    let (t0, t1) = (after_layers(3.0), after_layers(4.0));
    drift(&mut c, t1 - t0);
    let r = s.emit(&mut c, t0, t1);
    assert_eq!((r.layers, r.pieces, r.tets), (1, 1, 0));
    c.validate().expect("valid");
}
