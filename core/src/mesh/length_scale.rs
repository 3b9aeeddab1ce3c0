//! Per-particle meshing length scale rules (paper §8): "adaptivity comes from lowering h on
//! high-codimension particles (pizza) or near solids (knife)". Each step, before remeshing,
//! every particle's h is set from its material's base scale times the factor of its
//! codimension, times the near-solid factor when it lies within the given distance of a
//! solid's surface, times the surface factor when it is a tet particle on the free surface
//! of the tet region. The remesher's split and collapse thresholds use the edge means of h.
//!
//! Why a surface rule: advection keeps a divergence-free flow's volume only up to the
//! piecewise-linear interpolation of the flow on the mesh's surface,
//! d/dt Σ V = ∮ (u_I − u)·n dA = O(h²), and a split places its particle on the chord of a
//! curved image, so each split–collapse cycle leaves part of that error behind. Interior
//! particles move no volume across the surface; a finer h on the surface alone shrinks the
//! error as h² at the cost of particles near the surface only.

use crate::complex::{Complex, Incidence};
use crate::contact::Solid;
use crate::mesh::editor::on_a_free_tet_face;

/// Scene rules for the meshing length scale.
#[derive(Clone, Debug, PartialEq)]
pub struct LengthScaleRules {
    /// Base length scale of each material (m), indexed like the material table.
    pub base: Vec<f64>,
    /// Factor by codimension: tets (0), sheets (1), filaments (2), droplets (3).
    pub codim_factor: [f64; 4],
    /// Distance (m) from a solid's surface within which `near_solid_factor` applies.
    pub near_solid_distance: f64,
    /// Factor near solids (1 = none).
    pub near_solid_factor: f64,
    /// Factor on tet particles on the free surface of the tet region, on a face of exactly
    /// one tet (1 = none).
    pub surface_factor: f64,
}

impl LengthScaleRules {
    /// Sets every particle's h from the rules at time `t`.
    pub fn apply(&self, c: &mut Complex, inc: &Incidence, solids: &[Solid], t: f64) {
        let surface = if self.surface_factor != 1.0 {
            on_a_free_tet_face(c.particles.len(), c.tets.iter().copied())
        } else {
            Vec::new()
        };
        let p = &mut c.particles;
        for i in 0..p.len() {
            let Some(&base) = self.base.get(p.material[i] as usize) else {
                continue;
            };
            let codim = inc.codimension(i);
            let mut h = base * self.codim_factor[codim as usize];
            if codim == 0 && surface.get(i).copied().unwrap_or(false) {
                h *= self.surface_factor;
            }
            if self.near_solid_factor != 1.0 && self.near_solid_distance > 0.0 {
                let near = solids
                    .iter()
                    .any(|s| s.signed_distance(p.x[i], t).0 < self.near_solid_distance);
                if near {
                    h *= self.near_solid_factor;
                }
            }
            p.length_scale[i] = h;
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::contact::SolidShape;
    use crate::scene::build::{ShapeAttributes, add_filament, add_tet_block};

    /// A cube of `cells`³ lattice cells from the origin to `size`, and a two-point filament
    /// from `a` to `b`; returns the complex and the cube's particle count.
    fn block_and_filament(size: f64, cells: usize, a: DVec3, b: DVec3) -> (Complex, usize) {
        let mut c = Complex::default();
        let attr = ShapeAttributes {
            density: 1000.0,
            length_scale: 1.0,
            ..Default::default()
        };
        add_tet_block(
            &mut c,
            DVec3::ZERO,
            DVec3::splat(size),
            [cells; 3],
            [false; 3],
            attr,
            &|_| true,
        );
        let n_block = c.particles.len();
        add_filament(&mut c, &[a, b], 2, 1e-3, false, attr);
        (c, n_block)
    }

    #[test]
    fn codimension_and_solid_factors_set_the_length_scale() {
        // A tet block on the floor z = 0, and a filament high above it.
        let (mut c, n_block) =
            block_and_filament(0.1, 2, DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.1, 0.0, 1.0));
        let floor = Solid::new(
            "floor",
            SolidShape::Plane {
                normal: DVec3::Z,
                offset: 0.0,
            },
        );
        let rules = LengthScaleRules {
            base: vec![0.02],
            codim_factor: [1.0, 0.5, 0.25, 0.25],
            near_solid_distance: 0.01,
            near_solid_factor: 0.5,
            surface_factor: 1.0,
        };
        let inc = Incidence::new(&c);
        rules.apply(&mut c, &inc, &[floor], 0.0);
        let h = &c.particles.length_scale;
        for i in 0..n_block {
            let near = c.particles.x[i].z < 0.01;
            let want = if near { 0.01 } else { 0.02 };
            assert_eq!(h[i], want, "tet particle {i} at z = {}", c.particles.x[i].z);
        }
        assert!(
            h[n_block..].iter().all(|&x| x == 0.005),
            "filament: base × 1/4"
        );
    }

    #[test]
    fn the_surface_factor_refines_the_free_surface_only() {
        // A 3×3×3 block of unit cells (its 4×4×4 lattice points, 8 of them inside) and a
        // filament beside it, whose particles are codimension 2, not tet surface.
        let (mut c, n_block) = block_and_filament(
            3.0,
            3,
            DVec3::new(10.0, 0.0, 0.0),
            DVec3::new(11.0, 0.0, 0.0),
        );
        let rules = LengthScaleRules {
            base: vec![0.02],
            codim_factor: [1.0, 1.0, 0.25, 0.25],
            near_solid_distance: 0.0,
            near_solid_factor: 1.0,
            surface_factor: 0.5,
        };
        let inc = Incidence::new(&c);
        rules.apply(&mut c, &inc, &[], 0.0);
        let h = &c.particles.length_scale;
        let mut inside = 0;
        for i in 0..n_block {
            let x = c.particles.x[i];
            let interior = (0..3).all(|k| x[k] > 0.5 && x[k] < 2.5);
            inside += interior as usize;
            let want = if interior { 0.02 } else { 0.01 };
            assert_eq!(h[i], want, "block particle {i} at {x}");
        }
        assert_eq!(inside, 8, "the block's interior lattice points");
        assert!(
            h[n_block..].iter().all(|&x| x == 0.005),
            "filament: base × 1/4, no surface factor"
        );
    }
}
