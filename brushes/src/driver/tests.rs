//! Tests of the brush driver.

use super::*;
use crate::stroke::{BrushSpec, Canvas, Channel, Simulation, Stroke, Tilt, Wait};
use furrow_core::scene::spec::MaterialSpec;

const G: DriverGeometry = DriverGeometry {
    bristle_length: 0.02,
    max_press_depth: 0.005,
    lift_height: 0.01,
    lift_time: 0.05,
    min_ferrule_height: 0.002,
};

fn sample(t: f64, x: f64, y: f64, p: f64, tilt: Tilt, twist: f64) -> Sample {
    Sample {
        t,
        x,
        y,
        pressure: Some(p),
        tilt: Some(tilt),
        twist: Some(twist),
    }
}

fn stroke(brush: Option<&str>, samples: Vec<Sample>) -> Event {
    Event::Stroke(Stroke {
        brush: brush.map(str::to_string),
        reported: vec![Channel::Pressure, Channel::Tilt, Channel::Twist],
        samples,
    })
}

fn file(events: Vec<Event>) -> StrokeFile {
    StrokeFile {
        canvas: Canvas {
            width: 0.1,
            height: 0.05,
            friction: 1.0,
        },
        simulation: Simulation::default(),
        materials: vec![MaterialSpec {
            name: "paint".into(),
            preset: Some("brush-paint".into()),
            ..serde_json::from_str(r#"{"name": "x"}"#).unwrap()
        }],
        paint_material: "paint".into(),
        seed: 0,
        pigments: vec!["white".into()],
        brushes: ["b1", "b2"]
            .iter()
            .map(|id| BrushSpec {
                id: id.to_string(),
                preset: "round".into(),
                overrides: Default::default(),
            })
            .collect(),
        events,
    }
}

fn two_strokes() -> StrokeFile {
    let up = Tilt::UPRIGHT;
    file(vec![
        stroke(
            None,
            vec![
                sample(0.2, 0.01, 0.02, 0.1, Tilt::Xy { x: 20.0, y: -10.0 }, 350.0),
                sample(0.25, 0.02, 0.02, 0.6, up, 10.0),
                sample(0.3, 0.03, 0.025, 0.9, Tilt::Xy { x: -30.0, y: 5.0 }, 40.0),
            ],
        ),
        Event::Wait(Wait { duration: 0.2 }),
        stroke(
            Some("b2"),
            vec![
                sample(0.6, 0.05, 0.03, 0.3, up, 0.0),
                sample(0.7, 0.07, 0.01, 0.4, Tilt::Xy { x: 0.0, y: 45.0 }, 90.0),
            ],
        ),
    ])
}

/// The pose a sample prescribes, computed from the formulas of the module docs.
fn expected(p: &Sample, g: &DriverGeometry) -> (DVec3, DVec3, DVec3) {
    let a = p.tilt.map_or(DVec3::Z, |t| t.axis());
    let press = p.pressure.unwrap_or(DEFAULT_PRESSURE) * g.max_press_depth;
    let h = (g.bristle_length * a.z - press).max(g.min_ferrule_height.min(g.bristle_length * a.z));
    let pos = DVec3::new(p.x, p.y, 0.0) + a * (h / a.z);
    let tw = p.twist.unwrap_or(0.0).to_radians();
    let x = DQuat::from_rotation_arc(DVec3::Z, a) * DVec3::new(tw.cos(), tw.sin(), 0.0);
    (pos, a, x)
}

#[test]
fn poses_at_sample_times_are_the_samples() {
    let f = two_strokes();
    let d = BrushDriver::new(&f, G).unwrap();
    for e in &f.events {
        let Event::Stroke(s) = e else { continue };
        for p in &s.samples {
            let pose = d.pose(p.t);
            let (pos, axis, x) = expected(p, &G);
            assert!((pose.position - pos).length() < 1e-15, "{pose:?} vs {pos}");
            assert!((pose.axis() - axis).length() < 1e-12);
            assert!((pose.orientation * DVec3::X - x).length() < 1e-12);
            assert_eq!(pose.pressure, p.pressure.unwrap());
            assert!(pose.in_contact);
        }
    }
}

#[test]
fn poses_are_continuous_across_stroke_ends_and_lifts() {
    let f = two_strokes();
    // A longer second brush: the lift path blends the two geometries.
    let long = DriverGeometry {
        bristle_length: 0.03,
        ..G
    };
    let mixed = BrushDriver::with_geometries(&f, vec![G, long]).unwrap();
    let p = mixed.pose(0.6);
    assert!((p.position.z - (0.03 - 0.3 * G.max_press_depth)).abs() < 1e-15);
    for d in [BrushDriver::new(&f, G).unwrap(), mixed] {
        assert_continuous(&d);
    }
    let d = BrushDriver::new(&f, G).unwrap();
    // Lifted mid-gap: tips lift_height above the canvas, no pressure.
    let mid = d.pose(0.45);
    assert!(!mid.in_contact);
    assert_eq!(mid.pressure, 0.0);
    let tips = mid.position - mid.axis() * G.bristle_length;
    assert!((tips.z - G.lift_height).abs() < 1e-12, "{tips}");
}

/// Poses just before, at and just after every breakpoint agree to O(ε).
fn assert_continuous(d: &BrushDriver) {
    let mut t = -1.0;
    let mut count = 0;
    while let Some(b) = d.next_breakpoint(t) {
        let eps = 1e-9;
        let (a, m, c) = (d.pose(b - eps), d.pose(b), d.pose(b + eps));
        for (p, q) in [(a, m), (m, c)] {
            assert!(
                (p.position - q.position).length() < 1e-6,
                "at {b}: {p:?} {q:?}"
            );
            assert!(
                p.orientation.dot(q.orientation).abs() > 1.0 - 1e-9,
                "at {b}"
            );
            assert!((p.pressure - q.pressure).abs() < 1e-6);
        }
        t = b;
        count += 1;
    }
    // Keys: 5 samples, 1 hover, 2 in the gap, 1 final lift; the events fall on them.
    assert_eq!(count, 9);
}

#[test]
fn a_replay_loop_landing_on_breakpoints_sees_every_event_once() {
    let f = two_strokes();
    let d = BrushDriver::new(&f, G).unwrap();
    let (mut t, max_dt) = (0.0, 0.013);
    let (mut seen, mut visited) = (Vec::new(), vec![t]);
    while t < d.duration() {
        let next = d
            .next_breakpoint(t)
            .map_or(t + max_dt, |b| b.min(t + max_dt));
        seen.extend_from_slice(d.events_between(t, next));
        t = next;
        visited.push(t);
    }
    seen.extend_from_slice(d.events_between(t, f64::INFINITY));
    assert_eq!(seen, d.timeline().entries());
    assert_eq!(seen.len(), 5);
    // The stepper landed exactly on every sample time.
    for s in [0.2, 0.25, 0.3, 0.6, 0.7] {
        assert!(visited.contains(&s), "{s} not in {visited:?}");
    }
}

#[test]
fn hovers_before_the_first_stroke_and_lifts_after_the_last() {
    let f = two_strokes();
    let d = BrushDriver::new(&f, G).unwrap();
    let first = match &f.events[0] {
        Event::Stroke(s) => s.samples[0].clone(),
        _ => unreachable!(),
    };
    for t in [-1.0, 0.0, 0.1, 0.2 - G.lift_time] {
        let pose = d.pose(t);
        let tips = pose.position - pose.axis() * G.bristle_length;
        assert!((tips - DVec3::new(first.x, first.y, G.lift_height)).length() < 1e-12);
        assert!(!pose.in_contact);
    }
    let after = d.pose(10.0);
    let tips = after.position - after.axis() * G.bristle_length;
    assert!((tips - DVec3::new(0.07, 0.01, G.lift_height)).length() < 1e-12);
    assert_eq!(after.active_brush, 1);
}

#[test]
fn pressure_sets_the_ferrule_height() {
    let up = Tilt::UPRIGHT;
    let t30 = Tilt::Xy { x: 0.0, y: 30.0 };
    let f = file(vec![stroke(
        None,
        vec![
            sample(0.0, 0.05, 0.02, 0.0, up, 0.0),
            sample(0.1, 0.05, 0.02, 1.0, up, 0.0),
            sample(0.2, 0.05, 0.02, 0.5, t30, 0.0),
            sample(0.3, 0.05, 0.02, 1.0, Tilt::Xy { x: 85.0, y: 0.0 }, 0.0),
        ],
    )]);
    let d = BrushDriver::new(&f, G).unwrap();
    let (l, dp) = (G.bristle_length, G.max_press_depth);
    // p = 0: tips just touch, ferrule L above the contact point.
    assert!((d.pose(0.0).position - DVec3::new(0.05, 0.02, l)).length() < 1e-15);
    // p = 1 upright: L − d.
    assert!((d.pose(0.1).position.z - (l - dp)).abs() < 1e-15);
    // Halfway in time: linear in pressure.
    assert!((d.pose(0.05).position.z - (l - 0.5 * dp)).abs() < 1e-15);
    // Tilted 30°: L cos 30° − p d, on the axis through the contact point.
    let p = d.pose(0.2);
    let h = l * 30f64.to_radians().cos() - 0.5 * dp;
    assert!((p.position.z - h).abs() < 1e-15);
    let along = (p.position - DVec3::new(0.05, 0.02, 0.0)).normalize();
    assert!((along - t30.axis()).length() < 1e-12);
    // 85°: L cos 85° = 1.74 mm < h_min = 2 mm, so no press at all (tips touch).
    let p = d.pose(0.3);
    assert!((p.position.z - l * 85f64.to_radians().cos()).abs() < 1e-15);
}

#[test]
fn press_depth_is_clamped_to_the_minimum_ferrule_height() {
    let mut g = G;
    g.max_press_depth = 0.019;
    let f = file(vec![stroke(
        None,
        vec![sample(
            0.0,
            0.0,
            0.0,
            1.0,
            Tilt::Xy { x: 60.0, y: 0.0 },
            0.0,
        )],
    )]);
    let p = BrushDriver::new(&f, g).unwrap().pose(0.0);
    // L cos 60° − d = 0.01 − 0.019 < 0: the ferrule stops at h_min.
    assert!((p.position.z - g.min_ferrule_height).abs() < 1e-15);
}

#[test]
fn tilt_and_twist_conventions() {
    let cases = [
        (Tilt::Xy { x: 30.0, y: 0.0 }, DVec3::X),
        (
            Tilt::AltitudeAzimuth {
                altitude: 60.0,
                azimuth: 0.0,
            },
            DVec3::X,
        ),
        (Tilt::Xy { x: 0.0, y: 30.0 }, DVec3::Y),
        (
            Tilt::AltitudeAzimuth {
                altitude: 60.0,
                azimuth: 90.0,
            },
            DVec3::Y,
        ),
    ];
    for (tilt, lean) in cases {
        let f = file(vec![stroke(
            None,
            vec![sample(0.0, 0.04, 0.03, 0.0, tilt, 0.0)],
        )]);
        let p = BrushDriver::new(&f, G).unwrap().pose(0.0);
        // The handle leans toward `lean` by 30° from the normal...
        let a = p.axis();
        assert!((a.dot(lean) - 0.5).abs() < 1e-12, "{tilt:?}: {a}");
        assert!((a.z - 30f64.to_radians().cos()).abs() < 1e-12);
        // ...so the tips, down the axis from the ferrule, are on the −lean side of it,
        // exactly on the sample point at zero pressure.
        let tips = p.position - a * G.bristle_length;
        assert!((tips - DVec3::new(0.04, 0.03, 0.0)).length() < 1e-15);
        assert!((tips - p.position).dot(lean) < 0.0);
    }
    // x/y and altitude/azimuth forms give the same rotation.
    let q = |t: Tilt| {
        let f = file(vec![stroke(None, vec![sample(0.0, 0.0, 0.0, 0.0, t, 0.0)])]);
        BrushDriver::new(&f, G).unwrap().pose(0.0).orientation
    };
    let (a, b) = (
        q(Tilt::Xy { x: 30.0, y: 0.0 }),
        q(Tilt::AltitudeAzimuth {
            altitude: 60.0,
            azimuth: 0.0,
        }),
    );
    assert!(a.dot(b).abs() > 1.0 - 1e-15);
    // Twist 90° upright: local +x turns to canvas +y (counter-clockwise from above).
    let f = file(vec![stroke(
        None,
        vec![sample(0.0, 0.0, 0.0, 0.0, Tilt::UPRIGHT, 90.0)],
    )]);
    let p = BrushDriver::new(&f, G).unwrap().pose(0.0);
    assert!((p.orientation * DVec3::X - DVec3::Y).length() < 1e-15);
    assert!((p.orientation * DVec3::NEG_Z - DVec3::NEG_Z).length() < 1e-15);
}

#[test]
fn twist_takes_the_short_way_round() {
    let up = Tilt::UPRIGHT;
    let f = file(vec![stroke(
        None,
        vec![
            sample(0.0, 0.0, 0.0, 0.5, up, 350.0),
            sample(1.0, 0.0, 0.0, 0.5, up, 10.0),
        ],
    )]);
    let d = BrushDriver::new(&f, G).unwrap();
    let x = d.pose(0.5).orientation * DVec3::X;
    // Halfway from 350° to 10° is 0°, not 180°.
    assert!((x - DVec3::X).length() < 1e-12, "{x}");
}

#[test]
fn brushes_events_and_breakpoints_follow_the_timeline() {
    let f = two_strokes();
    let d = BrushDriver::new(&f, G).unwrap();
    assert_eq!(d.pose(0.59).active_brush, 0);
    assert_eq!(d.pose(0.6).active_brush, 1);
    assert_eq!(d.duration(), 0.7);
    let evs = d.events_between(0.55, 0.65);
    let actions: Vec<_> = evs.iter().map(|e| (e.time, e.event, e.action)).collect();
    use crate::stroke::Action;
    assert_eq!(
        actions,
        vec![
            (0.6, 2, Action::BrushChange { brush: 1 }),
            (0.6, 2, Action::StrokeStart { brush: 1 }),
        ]
    );
    assert_eq!(d.next_breakpoint(0.2), Some(0.25));
    assert_eq!(d.next_breakpoint(0.7), Some(0.75));
    assert_eq!(d.next_breakpoint(0.75), None);
    // Every sample time is a breakpoint.
    for t in [0.2, 0.25, 0.3, 0.6, 0.7] {
        assert_eq!(d.next_breakpoint(t - 1e-12), Some(t));
    }
}

#[test]
fn a_stroke_starting_as_another_ends_jumps_to_it() {
    let up = Tilt::UPRIGHT;
    let f = file(vec![
        stroke(
            None,
            vec![
                sample(0.0, 0.0, 0.0, 0.0, up, 0.0),
                sample(0.1, 0.01, 0.0, 0.0, up, 0.0),
            ],
        ),
        stroke(None, vec![sample(0.1, 0.05, 0.0, 0.0, up, 0.0)]),
    ]);
    let d = BrushDriver::new(&f, G).unwrap();
    assert!((d.pose(0.1).position.x - 0.05).abs() < 1e-15);
    assert!((d.pose(0.1 - 1e-9).position.x - 0.01).abs() < 1e-9);
}

#[test]
fn poses_are_deterministic_and_stateless() {
    let f = two_strokes();
    let a = BrushDriver::new(&f, G).unwrap();
    let b = BrushDriver::new(&f.clone(), G).unwrap();
    let times: Vec<f64> = (0..2000).map(|i| i as f64 * 0.0005 - 0.05).collect();
    let forward: Vec<HandlePose> = times.iter().map(|&t| a.pose(t)).collect();
    let backward: Vec<HandlePose> = times.iter().rev().map(|&t| b.pose(t)).collect();
    for (p, q) in forward.iter().zip(backward.iter().rev()) {
        assert_eq!(
            p.position.to_array().map(f64::to_bits),
            q.position.to_array().map(f64::to_bits)
        );
        assert_eq!(
            p.orientation.to_array().map(f64::to_bits),
            q.orientation.to_array().map(f64::to_bits)
        );
        assert_eq!(p, q);
    }
}

#[test]
fn unreported_fields_take_defaults_and_no_strokes_hover() {
    let f = file(vec![Event::Stroke(Stroke {
        brush: None,
        reported: vec![],
        samples: vec![Sample {
            t: 0.0,
            x: 0.01,
            y: 0.02,
            pressure: None,
            tilt: None,
            twist: None,
        }],
    })]);
    let p = BrushDriver::new(&f, G).unwrap().pose(0.0);
    assert_eq!(p.pressure, DEFAULT_PRESSURE);
    assert!(
        (p.position - DVec3::new(0.01, 0.02, G.bristle_length - 0.5 * G.max_press_depth)).length()
            < 1e-15
    );
    assert!((p.orientation * DVec3::X - DVec3::X).length() < 1e-15);

    let idle = BrushDriver::new(&file(vec![]), G).unwrap().pose(1.0);
    assert!(
        (idle.position - DVec3::new(0.05, 0.025, G.bristle_length + G.lift_height)).length()
            < 1e-15
    );
    assert!(!idle.in_contact);
}

#[test]
fn bad_geometry_and_files_are_refused() {
    let f = two_strokes();
    let mut g = G;
    g.max_press_depth = 0.03;
    let e = BrushDriver::new(&f, g).unwrap_err();
    assert_eq!(
        e.to_string(),
        "geometry of brush `b1`: max_press_depth: must be in [0, bristle_length) m, got 0.03"
    );
    let e = BrushDriver::with_geometries(&f, vec![G]).unwrap_err();
    assert_eq!(
        e,
        DriverError::GeometryCount {
            given: 1,
            brushes: 2
        }
    );
    let mut nob = file(vec![]);
    nob.brushes.clear();
    assert_eq!(
        BrushDriver::new(&nob, G).unwrap_err(),
        DriverError::NoBrushes
    );
    let mut bad = two_strokes();
    bad.canvas.width = -1.0;
    assert!(matches!(
        BrushDriver::new(&bad, G),
        Err(DriverError::File(_))
    ));
}

#[test]
fn a_repeated_sample_time_is_a_jump_to_the_later_sample() {
    // Tablets report two samples at one timestamp; the later one holds from that time.
    let up = Tilt::UPRIGHT;
    let f = file(vec![stroke(
        Some("b1"),
        vec![
            sample(0.0, 0.01, 0.01, 0.2, up, 0.0),
            sample(0.01, 0.02, 0.01, 0.2, up, 0.0),
            sample(0.01, 0.03, 0.01, 0.6, up, 0.0),
            sample(0.02, 0.05, 0.01, 0.6, up, 0.0),
        ],
    )]);
    f.validate().unwrap();
    let d = BrushDriver::new(&f, G).unwrap();
    let tip_x = |t: f64| d.pose(t).position.x;
    assert!(
        (tip_x(0.005) - 0.015).abs() < 1e-12,
        "before the repeat: interpolated"
    );
    assert!(
        (tip_x(0.01) - 0.03).abs() < 1e-12,
        "at the repeated time: the later sample"
    );
    assert!(
        (tip_x(0.015) - 0.04).abs() < 1e-12,
        "after it: from the later sample on"
    );
    assert_eq!(d.pose(0.01).pressure, 0.6);
}
