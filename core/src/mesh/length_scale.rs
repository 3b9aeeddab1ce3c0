//! Per-particle meshing length scale rules (paper §8): "adaptivity comes from lowering h on
//! high-codimension particles (pizza) or near solids (knife)". Each step, before remeshing,
//! every particle's h is set from its material's base scale times the factor of its
//! codimension, times the near-solid factor when it lies within the given distance of a
//! solid's surface. The remesher's split and collapse thresholds use the edge means of h.

use crate::complex::{Complex, Incidence};
use crate::contact::Solid;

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
}

impl LengthScaleRules {
    /// Sets every particle's h from the rules at time `t`.
    pub fn apply(&self, c: &mut Complex, inc: &Incidence, solids: &[Solid], t: f64) {
        let p = &mut c.particles;
        for i in 0..p.len() {
            let Some(&base) = self.base.get(p.material[i] as usize) else {
                continue;
            };
            let mut h = base * self.codim_factor[inc.codimension(i) as usize];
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

    #[test]
    fn codimension_and_solid_factors_set_the_length_scale() {
        let mut c = Complex::default();
        let attr = ShapeAttributes {
            density: 1000.0,
            length_scale: 1.0,
            ..Default::default()
        };
        // A tet block on the floor z = 0, and a filament high above it.
        add_tet_block(
            &mut c,
            DVec3::ZERO,
            DVec3::splat(0.1),
            [2; 3],
            [false; 3],
            attr,
            &|_| true,
        );
        let n_block = c.particles.len();
        let pts = [DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.1, 0.0, 1.0)];
        add_filament(&mut c, &pts, 2, 1e-3, false, attr);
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
}
