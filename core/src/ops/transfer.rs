//! Particle ↔ DOF transfers (docs/method.md §2) with the PIC/FLIP blend of Zhu & Bridson 2005
//! (paper §4: "the results are interpolated back to the particles using the PIC-FLIP scheme").
//!
//! - particle → DOF: a tet DOF takes its particle's value; a triangle DOF the λ-weighted mean
//!   of its vertices; a segment DOF the λ²-weighted mean (mass-consistent interpolation).
//! - DOF → particle: weights `w_{i,m}` = (the share of W_i that comes from DOF m's element)/W_i,
//!   which sum to one: V_i for the tet DOF, λ_i A_f/3 per triangle, (π/4)λ_i² L_s/2 per segment.
//!   With these weights Σ_i m_i Δv_i = ρ Σ_m W_D,m Δu_m, so a momentum-conserving DOF update
//!   stays momentum-conserving on particles.

use std::f64::consts::PI;

use crate::complex::volumes::{ControlVolumes, ElementGeometry};
use crate::complex::{Complex, DofMap, Incidence};

/// Precomputed transfer weights for one topology and geometry.
#[derive(Clone, Debug, Default)]
pub struct Transfer {
    /// Per DOF: (particle, weight) pairs of the particle → DOF interpolation (weights sum to 1).
    to_dof_ptr: Vec<u32>,
    to_dof: Vec<(u32, f64)>,
    /// Per particle: (DOF, weight) pairs of the DOF → particle transfer (weights sum to 1).
    to_particle_ptr: Vec<u32>,
    to_particle: Vec<(u32, f64)>,
    /// Number of DOFs.
    pub n_dofs: usize,
}

impl Transfer {
    /// Builds both weight tables.
    pub fn new(
        c: &Complex,
        inc: &Incidence,
        geo: &ElementGeometry,
        dofs: &DofMap,
        cv: &ControlVolumes,
    ) -> Self {
        let lam = &c.particles.thickness;
        let mut t = Transfer {
            n_dofs: dofs.len,
            ..Default::default()
        };
        t.to_dof_ptr.push(0);
        for &i in &dofs.dof_particle {
            t.to_dof.push((i, 1.0));
            t.to_dof_ptr.push(t.to_dof.len() as u32);
        }
        let push_weighted = |t: &mut Transfer, vs: &[u32], w: &[f64]| {
            let s: f64 = w.iter().sum();
            for (&v, &wv) in vs.iter().zip(w) {
                let wv = if s > 0.0 {
                    wv / s
                } else {
                    1.0 / vs.len() as f64
                };
                t.to_dof.push((v, wv));
            }
            t.to_dof_ptr.push(t.to_dof.len() as u32);
        };
        for tri in &c.tris {
            let w: Vec<f64> = tri.iter().map(|&v| lam[v as usize]).collect();
            push_weighted(&mut t, tri, &w);
        }
        for seg in &c.segs {
            let w: Vec<f64> = seg.iter().map(|&v| lam[v as usize].powi(2)).collect();
            push_weighted(&mut t, seg, &w);
        }
        t.to_particle_ptr.push(0);
        for i in 0..c.particles.len() {
            let start = t.to_particle.len();
            if !inc.tets(i).is_empty() {
                t.to_particle.push((dofs.particle_dof[i], cv.tet_share[i]));
            }
            for &f in inc.tris(i) {
                t.to_particle
                    .push((dofs.tri(f), lam[i] * geo.tri_area[f as usize] / 3.0));
            }
            for &s in inc.segs(i) {
                let w = 0.25 * PI * lam[i] * lam[i] * geo.seg_len[s as usize] / 2.0;
                t.to_particle.push((dofs.seg(s), w));
            }
            let entries = &mut t.to_particle[start..];
            let s: f64 = entries.iter().map(|e| e.1).sum();
            let k = entries.len() as f64;
            for e in entries.iter_mut() {
                e.1 = if s > 0.0 { e.1 / s } else { 1.0 / k };
            }
            t.to_particle_ptr.push(t.to_particle.len() as u32);
        }
        t
    }

    /// Interpolates a particle scalar to the DOFs.
    pub fn to_dofs(&self, q: &[f64]) -> Vec<f64> {
        (0..self.n_dofs)
            .map(|d| {
                let r = self.to_dof_ptr[d] as usize..self.to_dof_ptr[d + 1] as usize;
                self.to_dof[r].iter().map(|&(i, w)| w * q[i as usize]).sum()
            })
            .collect()
    }

    /// The DOF → particle entries of particle i.
    #[inline]
    pub fn particle_weights(&self, i: usize) -> &[(u32, f64)] {
        &self.to_particle[self.to_particle_ptr[i] as usize..self.to_particle_ptr[i + 1] as usize]
    }

    /// The particles DOF d interpolates (its element's vertices, or its tet particle).
    #[inline]
    pub fn dof_particles(&self, d: usize) -> impl Iterator<Item = &u32> {
        self.to_dof[self.to_dof_ptr[d] as usize..self.to_dof_ptr[d + 1] as usize]
            .iter()
            .map(|(i, _)| i)
    }

    /// Whether particle i receives anything from DOFs (false for droplets).
    pub fn has_dofs(&self, i: usize) -> bool {
        !self.particle_weights(i).is_empty()
    }

    /// Applies a DOF update to a particle scalar with the PIC/FLIP blend:
    /// `q_i ← α (q_i + Σ w (new − old)) + (1 − α) Σ w new`. Particles without DOFs are left
    /// alone. In tet-only regions PIC and FLIP coincide (one DOF, weight 1, old = q_i).
    pub fn to_particles(&self, q: &mut [f64], old: &[f64], new: &[f64], flip: f64) {
        for (i, qi) in q.iter_mut().enumerate() {
            let ws = self.particle_weights(i);
            if ws.is_empty() {
                continue;
            }
            let mut pic = 0.0;
            let mut delta = 0.0;
            for &(d, w) in ws {
                pic += w * new[d as usize];
                delta += w * (new[d as usize] - old[d as usize]);
            }
            *qi = flip * (*qi + delta) + (1.0 - flip) * pic;
        }
    }

    /// Adds `Σ_m w_{i,m} Δ_m` to each particle's value (a pure FLIP increment, used for
    /// explicit force updates computed on DOFs).
    pub fn add_increment(&self, q: &mut [f64], delta: &[f64]) {
        for (i, qi) in q.iter_mut().enumerate() {
            *qi += self
                .particle_weights(i)
                .iter()
                .map(|&(d, w)| w * delta[d as usize])
                .sum::<f64>();
        }
    }
}
