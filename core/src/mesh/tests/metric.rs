//! The meshing-space metric (`RemeshSettings::metric`), for thin layers such as the
//! Huppert puddle.

use glam::DVec3;

use crate::complex::Complex;
use crate::mesh::{RemeshReport, RemeshSettings, Surroundings, remesh};
use crate::scene::build::{ShapeAttributes, add_tet_block};

/// A layer of cells 0.1 m wide and 0.025 m high (four times wider than high).
fn flat_layer() -> Complex {
    let mut c = Complex::default();
    let attr = ShapeAttributes {
        density: 1000.0,
        length_scale: 1.3 * 0.1,
        ..Default::default()
    };
    add_tet_block(
        &mut c,
        DVec3::ZERO,
        DVec3::new(0.8, 0.8, 0.1),
        [8, 8, 4],
        [false; 3],
        attr,
        &|_| true,
    );
    c
}

#[test]
fn a_flat_layer_meshed_in_its_own_metric_is_left_alone() {
    // In the space (1, 1, 4) the cells are cubes of the length scale's lattice: no edge is
    // past a threshold and no tet is poor, so nothing changes.
    let metric = RemeshSettings {
        metric: DVec3::new(1.0, 1.0, 4.0),
        ..Default::default()
    };
    let (c, _, report) = remesh(flat_layer(), &metric, Surroundings::Free);
    assert_eq!(report, RemeshReport::default(), "{report:?}");
    assert_eq!(c.tets.len(), flat_layer().tets.len());
    // Isotropic, the 0.025 m edges are below the collapse threshold 0.5 · 0.13 m.
    let (c, _, report) = remesh(flat_layer(), &RemeshSettings::default(), Surroundings::Free);
    assert!(report.collapses > 0, "{report:?}");
    c.validate().unwrap();
}

#[test]
fn the_metric_changes_decisions_not_masses() {
    // Stretched along x to twice its length, the layer splits in either space; the total
    // mass is exact and the particles' masses still sum to it in both.
    let stretch = |mut c: Complex| {
        for x in c.particles.x.iter_mut() {
            x.x *= 2.0;
        }
        c
    };
    let mass = flat_layer().particles.total_mass();
    for metric in [DVec3::ONE, DVec3::new(1.0, 1.0, 4.0)] {
        let s = RemeshSettings {
            metric,
            ..Default::default()
        };
        let (c, lineage, report) = remesh(stretch(flat_layer()), &s, Surroundings::Free);
        c.validate().unwrap();
        assert!(report.splits > 0, "{metric}: {report:?}");
        assert!(
            (c.particles.total_mass() - mass).abs() <= 1e-12 * mass,
            "{metric}"
        );
        assert_eq!(lineage.parents.len(), c.particles.len());
    }
}
