//! Topology changes: paint added between steps, the 'remesh' stage (sources, length-scale
//! rules, one remeshing pass) and the per-particle caches that follow the lineage.

use crate::complex::Complex;
use crate::complex::Incidence;
use crate::complex::mutation::{Lineage, Parents};
use crate::contact::ContactState;
use crate::mesh::land_paint::{LandingReport, land_paint};
use crate::mesh::{RemeshReport, Surroundings};

use super::{Simulation, StepError};

/// Most of its mass a particle may give in one [`Simulation::take_material`].
pub const MAX_TAKEN_FRACTION: f64 = 0.5;

impl Simulation {
    /// Adds fluid from outside the time step (paint placed on the canvas between strokes):
    /// `add` may only append particles and elements. Paint added where paint already lies
    /// joins it ([`crate::mesh::land_paint`]): what lands is reported, and all paint stays
    /// one complex without overlapping volumes. Caches, topology and the stage plan follow;
    /// the added mass is counted in [`Simulation::emitted_mass`]. An invalid result is an
    /// error and nothing is kept.
    pub fn add_material<R>(
        &mut self,
        add: impl FnOnce(&mut Complex) -> R,
    ) -> Result<(R, LandingReport), StepError> {
        let n0 = self.complex.particles.len();
        let m0 = self.complex.particles.total_mass();
        let mut complex = self.complex.clone();
        let out = add(&mut complex);
        let appended = complex.particles.len() >= n0
            && complex.tets.starts_with(&self.complex.tets)
            && complex.tris.starts_with(&self.complex.tris)
            && complex.segs.starts_with(&self.complex.segs);
        let invalid = |what: String| StepError::Geometry {
            step: self.step_index,
            time: self.time,
            stage: "add material",
            what,
        };
        if !appended {
            return Err(invalid("added material changed existing elements".into()));
        }
        complex.validate().map_err(|e| invalid(e.to_string()))?;
        let n1 = complex.particles.len();
        let added = complex.particles.total_mass() - m0;
        let (complex, lin, report) = land_paint(complex, n0);
        complex.validate().map_err(|e| {
            invalid(format!(
                "after the new paint joined the paint under it: {e}"
            ))
        })?;
        self.complex = complex;
        self.emitted_mass += added;
        // The new particles have no parents; then the landing's mixes.
        self.viscosity.resize(n1, 0.0);
        self.shear_rate.resize(n1, 0.0);
        if self.track_lineage {
            self.lineage
                .parents
                .extend((n0..n1).map(|_| Parents::Mixed(Vec::new())));
        }
        self.follow_renumbered(&lin, n1);
        self.topology_changed();
        self.replan();
        Ok((out, report))
    }

    /// Takes paint off the canvas between steps (a brush picking it up): particle `i` of
    /// each `(i, kg)` loses that much mass, at most [`MAX_TAKEN_FRACTION`] of what it has;
    /// it keeps its velocity and intensive attributes (pigment concentrations), so the
    /// pigment taken is its concentration times the mass. Sheet and filament particles thin
    /// (the thickness update reads the mass), tets shrink through the projection's volume
    /// correction. The mass taken is subtracted from [`Simulation::emitted_mass`]. A bad
    /// amount is an error and nothing is taken.
    pub fn take_material(&mut self, taken: &[(usize, f64)]) -> Result<(), StepError> {
        let p = &self.complex.particles;
        for &(i, kg) in taken {
            let ok =
                i < p.len() && kg.is_finite() && kg >= 0.0 && kg <= MAX_TAKEN_FRACTION * p.mass[i];
            if !ok {
                return Err(StepError::Geometry {
                    step: self.step_index,
                    time: self.time,
                    stage: "take material",
                    what: format!(
                        "cannot take {kg:e} kg from particle {i} (of {}, mass {:e} kg)",
                        p.len(),
                        p.mass.get(i).copied().unwrap_or(f64::NAN)
                    ),
                });
            }
        }
        for &(i, kg) in taken {
            self.complex.particles.mass[i] -= kg;
            self.emitted_mass -= kg;
        }
        Ok(())
    }

    /// The lineage since the last call (and restarts it): every particle's parents among
    /// the particles of that earlier moment, for the post-process recolouring of paper §9.
    pub fn take_lineage(&mut self) -> Lineage {
        let n = self.complex.particles.len();
        std::mem::replace(&mut self.lineage, Lineage::identity(n))
    }

    /// The remeshing operations since the last call.
    pub fn take_remesh_report(&mut self) -> RemeshReport {
        std::mem::take(&mut self.remesh_report)
    }

    /// Stage 'remesh': sources emit, length scales follow the rules, one remeshing pass;
    /// then the per-particle caches follow the lineage and the topology is rebuilt.
    pub(super) fn remesh_stage(&mut self, t0: f64) -> Result<(), StepError> {
        let mut changed = false;
        let n0 = self.complex.particles.len();
        for src in &mut self.sources {
            let rep = src.emit(&mut self.complex, t0, self.time);
            self.emitted_mass += rep.mass;
            changed |= rep.particles > 0 || rep.tets + rep.tris + rep.segs > 0;
        }
        let n1 = self.complex.particles.len();
        // New source particles have no parents; caches grow with neutral values.
        if self.track_lineage {
            self.lineage
                .parents
                .extend((n0..n1).map(|_| Parents::Mixed(Vec::new())));
        }
        self.viscosity.resize(n1, 0.0);
        self.shear_rate.resize(n1, 0.0);
        if let Some(rs) = self.settings.remesh {
            if let Some(rules) = &self.settings.length_scale {
                // The rules need the codimension of what the sources just added.
                if changed {
                    self.topology.incidence = Incidence::new(&self.complex);
                }
                rules.apply(
                    &mut self.complex,
                    &self.topology.incidence,
                    &self.solids,
                    self.time,
                );
            }
            let complex = std::mem::take(&mut self.complex);
            let around = if self.solids.is_empty() {
                Surroundings::Free
            } else {
                Surroundings::Solids
            };
            let (complex, lin, rep) = crate::mesh::remesh(complex, &rs, around);
            self.complex = complex;
            self.remesh_report += rep;
            if rep.changed() {
                changed = true;
                self.follow_renumbered(&lin, n1);
            }
        }
        if changed {
            self.topology_changed();
            if let Err(e) = self.complex.validate() {
                return Err(StepError::Geometry {
                    step: self.step_index,
                    time: self.time,
                    stage: "remesh",
                    what: e.to_string(),
                });
            }
        }
        Ok(())
    }

    /// [`Simulation::follow`], and the sources and the lineage follow the renumbering of
    /// `lin` (whose parents index `n` particles): sources keep joining to their newest layer
    /// only if every particle of it is unmixed; otherwise they start a new piece.
    fn follow_renumbered(&mut self, lin: &Lineage, n: usize) {
        self.follow(lin);
        let mut map = vec![u32::MAX; n];
        for (k, p) in lin.parents.iter().enumerate() {
            if let Parents::Itself(i) = p {
                map[*i as usize] = k as u32;
            }
        }
        for src in &mut self.sources {
            src.remap(&map);
        }
        if self.track_lineage {
            self.lineage = lin.compose(&self.lineage);
        }
    }

    /// Carries the per-particle caches through a remesh: mass-weighted blends of the
    /// parents' values; contact states restart free (the contact stage sets them).
    pub(super) fn follow(&mut self, lin: &Lineage) {
        let blend = |old: &[f64]| -> Vec<f64> {
            lin.parents
                .iter()
                .map(|p| match p {
                    Parents::Itself(i) => old[*i as usize],
                    Parents::Mixed(v) => v.iter().map(|&(i, w)| w * old[i as usize]).sum(),
                })
                .collect()
        };
        self.viscosity = blend(&self.viscosity);
        self.shear_rate = blend(&self.shear_rate);
        self.contact = vec![ContactState::Free; lin.parents.len()];
    }
}
