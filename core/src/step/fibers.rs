//! The fiber coupling (paper §7): immersed-boundary forces, the target divergence of the
//! projection and the volume diffusion under the fibers.

use crate::immersed::{Immersed, ImmersedSettings};

use super::Simulation;

impl Simulation {
    /// Attaches the fiber coupling (paper §7): from now on each step applies the
    /// immersed-boundary forces of `immersed.capsules` (set them before every step), their
    /// target divergence in the projection and the volume diffusion under them.
    pub fn with_immersed(mut self, settings: ImmersedSettings) -> Self {
        self.immersed = Some(Immersed {
            settings,
            ..Immersed::default()
        });
        self.replan();
        self
    }

    pub(super) fn immersed_forces(&mut self, dt: f64) -> crate::immersed::IbReport {
        let Some(im) = &mut self.immersed else {
            return Default::default();
        };
        if im.capsules.is_empty() {
            im.drag.clear();
            return Default::default();
        }
        let grid = crate::immersed::capsule_grid::CapsuleGrid::new(&im.capsules, im.settings.band);
        let p = &mut self.complex.particles;
        crate::immersed::ib_forces::apply_ib_forces(
            &p.x,
            &mut p.v,
            &p.mass,
            &mut self.contact,
            &im.capsules,
            &grid,
            &im.settings,
            dt,
            &mut im.drag,
        )
    }

    /// The target divergence of the fibers, and the release of the films they press: a
    /// vertex of a pressed triangle that static friction held slides for the projection
    /// (the fiber's load makes the film flow; friction applies again next step).
    pub(super) fn fiber_target_divergence(&mut self, dt: f64) -> Option<Vec<f64>> {
        let im = self.immersed.as_ref()?;
        let r = crate::immersed::target_divergence::target_divergence(
            &self.complex,
            &self.topology.dofs,
            &self.contact,
            &im.capsules,
            &im.settings,
            dt,
        )?;
        for (f, tri) in self.complex.tris.iter().enumerate() {
            if r[self.topology.dofs.tri(f as u32) as usize] > 0.0 {
                for &i in tri {
                    let c = &mut self.contact[i as usize];
                    *c = c.released();
                }
            }
        }
        Some(r)
    }

    pub(super) fn fiber_volume_diffusion(&mut self) -> crate::immersed::DiffusionReport {
        let Some(im) = &self.immersed else {
            return Default::default();
        };
        let lineage = self.track_lineage.then_some(&mut self.lineage);
        crate::immersed::volume_diffusion::diffuse_volume(
            &mut self.complex,
            &self.topology.incidence,
            &self.contact,
            &im.capsules,
            &im.settings,
            lineage,
        )
    }
}
