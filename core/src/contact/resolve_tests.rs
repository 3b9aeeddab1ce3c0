//! Tests of the contact pass (`resolve.rs`).

use super::*;
use crate::contact::{BasePose, Path, SolidShape};

fn floor() -> Solid {
    Solid::new(
        "floor",
        SolidShape::Plane {
            normal: DVec3::Y,
            offset: 0.0,
        },
    )
}

#[test]
fn a_particle_on_the_edge_of_two_solids_touches_both() {
    let plane = |normal: DVec3| {
        Solid::new(
            "wall",
            SolidShape::Plane {
                normal,
                offset: 0.0,
            },
        )
    };
    let solids = [plane(DVec3::X), plane(DVec3::X * 2.0), plane(DVec3::Y)];
    let mut x = vec![DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 1.0)];
    let mut v = vec![DVec3::ZERO; 2];
    let mut touching = vec![Touching::default(); 2];
    resolve_contacts(
        &solids,
        0.0,
        &mut x,
        &mut v,
        &[0.0; 2],
        &mut touching,
        &ContactSettings {
            margin: 1e-9,
            ..ContactSettings::default()
        },
    );
    // On the edge: the first wall, then the nearest one not parallel to it (the second
    // solid is the same plane and is skipped).
    assert_eq!(touching[0].nearest, Some((DVec3::X, DVec3::ZERO)));
    assert_eq!(touching[0].second, Some((DVec3::Y, DVec3::ZERO)));
    // On one wall only.
    assert_eq!(touching[1].nearest, Some((DVec3::X, DVec3::ZERO)));
    assert_eq!(touching[1].second, None);
}

#[test]
fn moving_plane_pushes_particle() {
    let plane = floor().with_path(Path::Linear {
        velocity: DVec3::new(0.0, 1.0, 0.0),
    });
    // At t = 0.5 the plane is at y = 0.5; the particle at rest at y = 0.4 is inside.
    let mut x = vec![DVec3::new(0.3, 0.4, -0.2)];
    let mut v = vec![DVec3::ZERO];
    let mut normals = vec![Touching::default()];
    let r = resolve_contacts(
        &[plane],
        0.5,
        &mut x,
        &mut v,
        &[0.5],
        &mut normals,
        &ContactSettings::default(),
    );
    assert!((x[0].y - 0.5).abs() < 1e-8 && x[0].y > 0.5);
    assert_eq!((x[0].x, x[0].z), (0.3, -0.2));
    assert!((v[0] - DVec3::Y).length() < 1e-15);
    assert_eq!(normals[0].nearest, Some((DVec3::Y, DVec3::Y)));
    assert_eq!((r.contacts, r.pushed, r.approaching), (1, 1, 1));
    assert!((r.max_penetration - 0.1).abs() < 1e-12);
}

#[test]
fn friction_through_resolve() {
    let mut x = vec![
        DVec3::new(0.0, -1e-4, 0.0),
        DVec3::new(1.0, -1e-4, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
    ];
    let mut v = vec![DVec3::new(1.0, -0.1, 0.0); 3];
    let mut normals = vec![Touching::default(); 3];
    let r = resolve_contacts(
        &[floor()],
        0.0,
        &mut x,
        &mut v,
        &[0.5, 20.0, 0.5],
        &mut normals,
        &ContactSettings::default(),
    );
    assert!((v[0] - DVec3::new(0.95, 0.0, 0.0)).length() < 1e-15);
    assert_eq!(v[1], DVec3::ZERO);
    assert_eq!(v[2], DVec3::new(1.0, -0.1, 0.0));
    assert_eq!(normals[2].nearest, None);
    assert_eq!((r.contacts, r.stuck), (2, 1));
    // A solid's friction scale multiplies the coefficient: scale 0 makes it frictionless.
    let mut x = vec![DVec3::new(0.0, -1e-4, 0.0)];
    let mut v = vec![DVec3::new(1.0, -0.1, 0.0)];
    let mut normals = vec![Touching::default()];
    resolve_contacts(
        &[floor().with_friction_scale(0.0)],
        0.0,
        &mut x,
        &mut v,
        &[20.0],
        &mut normals,
        &ContactSettings::default(),
    );
    assert_eq!(v[0], DVec3::new(1.0, 0.0, 0.0));
}

#[test]
fn a_box_lying_on_a_frictionless_canvas_still_grips() {
    // Regression: friction was applied solid by solid, so the frictionless canvas (first
    // in slice order) took the whole normal impulse and a particle on the top of a
    // high-friction box lying in the canvas plane slid as if the box were not there.
    let canvas = floor().with_friction_scale(0.0);
    let brick = Solid::new(
        "brick",
        SolidShape::Box {
            half_extents: DVec3::new(1.0, 0.5, 1.0),
        },
    )
    .with_pose(BasePose::from_translation(DVec3::new(0.0, -0.5, 0.0)));
    for solids in [[canvas.clone(), brick.clone()], [brick, canvas]] {
        let mut x = vec![DVec3::new(0.0, -1e-4, 0.0), DVec3::new(3.0, -1e-4, 0.0)];
        let mut v = vec![DVec3::new(0.01, -0.1, 0.0); 2];
        let mut touching = vec![Touching::default(); 2];
        resolve_contacts(
            &solids,
            0.0,
            &mut x,
            &mut v,
            &[1.0, 1.0],
            &mut touching,
            &ContactSettings::default(),
        );
        assert_eq!(v[0], DVec3::ZERO, "on the box: static friction holds");
        assert_eq!(
            v[1],
            DVec3::new(0.01, 0.0, 0.0),
            "off it: the canvas lets it slide"
        );
    }
}

#[test]
fn margin_and_rotating_drum() {
    // Particle just outside a spinning cylinder (axis y): within the margin it is dragged
    // along with the surface velocity when friction is high.
    let drum = Solid::new(
        "drum",
        SolidShape::Cylinder {
            half_height: 1.0,
            radius: 0.5,
        },
    )
    .with_path(Path::Rotating {
        axis: DVec3::Y,
        angular_velocity: 2.0,
        center: DVec3::ZERO,
    });
    let settings = ContactSettings {
        margin: 0.01,
        ..ContactSettings::default()
    };
    let x0 = DVec3::new(0.505, 0.0, 0.0);
    let mut x = vec![x0];
    let mut v = vec![DVec3::new(-0.2, 0.0, 0.0)];
    let mut normals = vec![Touching::default()];
    let r = resolve_contacts(
        std::slice::from_ref(&drum),
        0.3,
        &mut x,
        &mut v,
        &[100.0],
        &mut normals,
        &settings,
    );
    assert_eq!(x[0], x0, "outside but within margin: not moved");
    let expected = DVec3::new(0.0, 2.0, 0.0).cross(x0);
    assert!((v[0] - expected).length() < 1e-12, "{} vs {expected}", v[0]);
    assert_eq!(r.stuck, 1);
    let (n, vs) = normals[0].nearest.unwrap();
    assert!((n - DVec3::X).length() < 1e-9 && (vs - expected).length() < 1e-12);
    // Outside the margin: nothing happens.
    let mut x = vec![DVec3::new(0.6, 0.0, 0.0)];
    let mut v = vec![DVec3::new(-0.2, 0.0, 0.0)];
    resolve_contacts(
        &[drum],
        0.3,
        &mut x,
        &mut v,
        &[100.0],
        &mut normals,
        &settings,
    );
    assert_eq!(v[0], DVec3::new(-0.2, 0.0, 0.0));
    assert_eq!(normals[0].nearest, None);
}

#[test]
fn wedge_between_two_solids_and_determinism() {
    let wall = Solid::new(
        "wall",
        SolidShape::Plane {
            normal: DVec3::X,
            offset: 0.0,
        },
    );
    let box_solid = Solid::new(
        "block",
        SolidShape::Box {
            half_extents: DVec3::splat(0.1),
        },
    )
    .with_pose(BasePose::from_translation(DVec3::new(0.5, -0.1, 0.0)));
    let solids = [floor(), wall, box_solid];
    let n = 200;
    let mk = || {
        let x: Vec<DVec3> = (0..n)
            .map(|k| {
                let s = k as f64 / n as f64;
                DVec3::new(
                    -0.01 + 0.7 * s,
                    0.02 - 0.05 * (7.0 * s).sin().abs(),
                    0.01 * s,
                )
            })
            .collect();
        let v: Vec<DVec3> = (0..n)
            .map(|k| DVec3::new(-0.3, -1.0, 0.1 * (k as f64).cos()))
            .collect();
        (x, v)
    };
    let (mut x1, mut v1) = mk();
    let (mut x2, mut v2) = mk();
    let mu: Vec<f64> = (0..n).map(|k| 0.1 + 0.01 * k as f64).collect();
    let mut c1 = vec![Touching::default(); n];
    let mut c2 = vec![Touching::default(); n];
    let s = ContactSettings::default();
    resolve_contacts(&solids, 0.0, &mut x1, &mut v1, &mu, &mut c1, &s);
    resolve_contacts(&solids, 0.0, &mut x2, &mut v2, &mu, &mut c2, &s);
    assert_eq!(x1, x2);
    assert_eq!(v1, v2);
    assert_eq!(c1, c2);
    for (k, p) in x1.iter().enumerate() {
        for solid in &solids {
            let (phi, nrm) = solid.signed_distance(*p, 0.0);
            assert!(
                phi > -1e-12,
                "particle {k} still inside {}: {phi}",
                solid.name
            );
            if phi < 1e-6 {
                assert!(
                    v1[k].dot(nrm) >= -1e-12,
                    "particle {k} approaching {}",
                    solid.name
                );
            }
        }
    }
}

#[test]
fn settings_validation() {
    assert!(ContactSettings::default().validate().is_ok());
    let bad = ContactSettings {
        mu_ref: 0.0,
        ..Default::default()
    };
    assert!(bad.validate().unwrap_err().to_string().contains("mu_ref"));
    let bad = ContactSettings {
        margin: -1.0,
        ..Default::default()
    };
    assert!(bad.validate().is_err());
}
