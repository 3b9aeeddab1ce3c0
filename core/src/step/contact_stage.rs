//! The contact part of stage 5: collision and viscosity-scaled friction against the
//! kinematic solids, and each particle's contact state for the solves.

use crate::contact::{self, ContactState};

use super::Simulation;

impl Simulation {
    pub(super) fn resolve_contacts(&mut self, dt: f64) {
        let p = &mut self.complex.particles;
        let mu_f: Vec<f64> = (0..p.len())
            .map(|i| {
                let m = &self.materials[p.material[i] as usize];
                contact::friction_coefficient(m.friction, self.viscosity[i], &self.settings.contact)
            })
            .collect();
        let mut touching = vec![contact::Touching::default(); p.len()];
        // On a Navier-slip solid the viscosity solve drags the tet particles; the others
        // keep the solid's Coulomb friction.
        let slip_drag: Option<Vec<bool>> = self
            .solids
            .iter()
            .any(|s| s.slip_length.is_some())
            .then(|| {
                (0..p.len())
                    .map(|i| self.topology.incidence.codimension(i) == 0)
                    .collect()
            });
        contact::resolve_contacts_slipping(
            &self.solids,
            self.time,
            &mut p.x,
            &mut p.v,
            &mu_f,
            &mut touching,
            &self.settings.contact,
            slip_drag.as_deref(),
            dt,
        );
        for (i, t) in touching.into_iter().enumerate() {
            self.contact[i] = match t.nearest {
                None => ContactState::Free,
                Some((normal, vs)) => {
                    let rel = p.v[i] - vs;
                    let vt = rel - rel.dot(normal) * normal;
                    // A tet particle on a Navier-slip solid slides whatever its speed:
                    // the viscosity solve, not a Dirichlet condition, sets it.
                    let slips = slip_drag.as_ref().is_some_and(|d| d[i]);
                    if !slips && vt.length() <= 1e-12 * (1.0 + vs.length()) {
                        p.v[i] = vs;
                        ContactState::Stuck {
                            normal,
                            velocity: vs,
                        }
                    } else {
                        ContactState::Sliding {
                            normal,
                            velocity: vs,
                            second: t.second,
                        }
                    }
                }
            };
        }
    }
}
