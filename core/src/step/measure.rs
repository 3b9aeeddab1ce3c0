//! Stage 2's measurements: element geometry, control volumes and the thickness update, and
//! the operators every later stage of the step shares.

use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, ControlVolumes};
use crate::ops::gradient::GradientKind;
use crate::ops::{ParticleGradient, Transfer};

use super::{Simulation, StepError, viscosity};

/// Everything the stages of one step share, measured after advection.
pub struct Frame {
    /// Element measures and gradients.
    pub geometry: ElementGeometry,
    /// Control volumes W_n and W_D.
    pub volumes: ControlVolumes,
    /// The zero-flux gradient G_N (particle rows).
    pub gn: ParticleGradient,
    /// The diffusion operator of the implicit solves (codim particle rows + tet rows).
    pub diffusion: ParticleGradient,
    /// DOF ↔ particle transfers.
    pub transfer: Transfer,
}

impl Frame {
    /// The metric of the diffusion operator for a per-particle coefficient (μ or κ):
    /// `coef_i/(ρ_i W^codim_i)` on particle rows (W^codim = W − tet share) and
    /// `coef_t/(ρ_t V_t)` on tet rows, with coef_t and ρ_t the vertex means.
    /// `tet_coef`, when given, replaces the vertex mean on tet rows.
    pub fn diffusion_metric(
        &self,
        c: &Complex,
        coef: &[f64],
        tet_coef: Option<&[f64]>,
    ) -> Vec<f64> {
        let p = &c.particles;
        let cv = &self.volumes;
        let mut m: Vec<f64> = (0..p.len())
            .map(|i| {
                let w = cv.w[i] - cv.tet_share[i];
                if w > 0.0 {
                    coef[i] / (p.density[i] * w)
                } else {
                    0.0
                }
            })
            .collect();
        for (t, tet) in c.tets.iter().enumerate() {
            let k: f64 = match tet_coef {
                Some(tc) => tc[t],
                None => tet.iter().map(|&v| coef[v as usize]).sum::<f64>() / 4.0,
            };
            let rho: f64 = tet.iter().map(|&v| p.density[v as usize]).sum::<f64>() / 4.0;
            m.push(k / (rho * self.geometry.tet_vol[t]));
        }
        m
    }
}

impl Simulation {
    /// Evaluates the rheology (shear rate and viscosity per particle) from the current
    /// velocities without stepping, so the initial state's output carries real viscosities.
    pub fn evaluate_rheology(&mut self) -> Result<(), StepError> {
        if self.plan.viscosity {
            let frame = self.measure()?;
            viscosity::update_viscosity(self, &frame);
        }
        Ok(())
    }

    /// Measures the complex at the current positions and updates thickness (a geometry
    /// error names the stage 'measure'). Public so tests and output can inspect the same
    /// quantities.
    pub fn measure(&mut self) -> Result<Frame, StepError> {
        self.measure_at("measure")
    }

    /// [`Simulation::measure`] naming `stage` in a geometry error (an element the stage
    /// before it left degenerate or inverted).
    pub(super) fn measure_at(&mut self, stage: &'static str) -> Result<Frame, StepError> {
        let (geometry, volumes) = self.measure_volumes(stage)?;
        let inc = &self.topology.incidence;
        let dofs = &self.topology.dofs;
        let gn = ParticleGradient::new(GradientKind::Neumann, &self.complex, inc, &geometry, dofs);
        let diffusion =
            ParticleGradient::new(GradientKind::Diffusion, &self.complex, inc, &geometry, dofs);
        let transfer = Transfer::new(&self.complex, inc, &geometry, dofs, &volumes);
        Ok(Frame {
            geometry,
            volumes,
            gn,
            diffusion,
            transfer,
        })
    }

    /// Total control volume Σ W_n at the current positions (m³).
    pub fn volume(&mut self) -> Result<f64, StepError> {
        Ok(self.measure_volumes("measure")?.1.total_volume())
    }

    /// Element geometry and control volumes after the thickness update (the part of
    /// [`Simulation::measure`] that volumes need, without the operators).
    fn measure_volumes(
        &mut self,
        stage: &'static str,
    ) -> Result<(ElementGeometry, ControlVolumes), StepError> {
        let geometry = ElementGeometry::new(&self.complex).map_err(|e| StepError::Geometry {
            step: self.step_index,
            time: self.time,
            stage,
            what: e.to_string(),
        })?;
        let inc = &self.topology.incidence;
        let dofs = &self.topology.dofs;
        let mut volumes = ControlVolumes::new(&self.complex, inc, &geometry, dofs);
        volumes.update_thickness(
            &mut self.complex,
            inc,
            &geometry,
            dofs,
            self.settings.min_thickness,
        );
        Ok((geometry, volumes))
    }
}
