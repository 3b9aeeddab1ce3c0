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
