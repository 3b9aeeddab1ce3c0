//! Particle–solid collision and friction pass (paper §7; stage 5 of the time step,
//! docs/method.md §11).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::ContactError;
use super::friction::apply_friction_with_gap;
use super::solid::Solid;

/// Extra distance (m) beyond the surface to which penetrating particles are pushed, so that
/// they end strictly outside (φ = +1e-9 m, i.e. 1e-6 of a 1 mm element).
pub const SURFACE_EPSILON: f64 = 1.0e-9;

/// How far outside a solid (m, beyond the margin) a particle still rests on it: a particle
/// pushed out ends [`SURFACE_EPSILON`] above the surface, so in the next step it is outside;
/// within this gap, if it would cross the surface within the step, it is in contact
/// (see [`resolve_contacts_slipping`]). Far above the push-out distance and far below any
/// mesh spacing (a hundredth of the finest, 0.1 mm): a particle of a slumping body one
/// layer above the canvas, which at the large steps of slow viscous flow (0.65 s in the
/// Huppert puddle) would cross the canvas within a step, is not caught by it.
pub const RESTING_GAP: f64 = 1e-6;

/// Parameters of the contact pass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSettings {
    /// Contact proximity, m (≥ 0): particles with φ < margin get the collision/friction velocity
    /// update (only those with φ < 0 are also moved). Default 0.
    #[serde(default)]
    pub margin: f64,
    /// Reference viscosity μ_ref, Pa·s (> 0), at which the friction coefficient equals the
    /// material's base value (see `crate::contact::friction_coefficient`). Default 1 Pa·s.
    #[serde(default = "default_mu_ref")]
    pub mu_ref: f64,
    /// Upper clamp of the viscosity-scaled friction coefficient (≥ 0, may be +inf).
    /// Default 1e6, the value scene and stroke files use: the clamp only keeps the
    /// coefficient finite, so thick paint sticks on any slope short of vertical (a clamp of
    /// 10 would let paint of every viscosity slide on slopes steeper than about 84°).
    #[serde(default = "default_max_friction")]
    pub max_friction: f64,
}

fn default_mu_ref() -> f64 {
    1.0
}

fn default_max_friction() -> f64 {
    1e6
}

impl Default for ContactSettings {
    fn default() -> Self {
        ContactSettings {
            margin: 0.0,
            mu_ref: default_mu_ref(),
            max_friction: default_max_friction(),
        }
    }
}

impl ContactSettings {
    /// Rejects a negative or non-finite margin, a non-positive or non-finite `mu_ref`, and a
    /// negative or NaN `max_friction`.
    pub fn validate(&self) -> Result<(), ContactError> {
        let bad = |setting: &'static str, value: f64, reason: &'static str| {
            ContactError::InvalidSetting {
                setting,
                value,
                reason,
            }
        };
        if !self.margin.is_finite() || self.margin < 0.0 {
            return Err(bad("margin", self.margin, "must be finite and >= 0 m"));
        }
        if !self.mu_ref.is_finite() || self.mu_ref <= 0.0 {
            return Err(bad(
                "mu_ref",
                self.mu_ref,
                "must be a finite viscosity > 0 Pa·s",
            ));
        }
        if self.max_friction.is_nan() || self.max_friction < 0.0 {
            return Err(bad(
                "max_friction",
                self.max_friction,
                "must be >= 0 (may be +inf)",
            ));
        }
        Ok(())
    }
}

/// Counts from one [`resolve_contacts`] pass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactReport {
    /// Particles within the margin of at least one solid.
    pub contacts: usize,
    /// Particles that were inside a solid and were moved out.
    pub pushed: usize,
    /// Particles that were approaching a solid (normal velocity removed).
    pub approaching: usize,
    /// Particles whose relative tangential velocity friction removed entirely.
    pub stuck: usize,
    /// Deepest penetration found, m (0 if none).
    pub max_penetration: f64,
}

/// The solids a particle touches after [`resolve_contacts`], each as (outward unit normal,
/// the solid's velocity at the particle).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Touching {
    /// The contact with the smallest signed distance φ; `None` for a particle in contact with
    /// no solid.
    pub nearest: Option<(DVec3, DVec3)>,
    /// The contact with the smallest φ among those whose normal is not parallel to
    /// `nearest`'s (|n · n_nearest| < [`PARALLEL_NORMALS`]).
    pub second: Option<(DVec3, DVec3)>,
}

/// Two contact normals with |n₁ · n₂| at or above this are one constraint direction
/// (cos 1°).
pub const PARALLEL_NORMALS: f64 = 0.999_847_695_156_391_2;

/// Collision and friction of particles against kinematic solids (paper §7, Bridson et al.
/// 2002), at time `t` (the time the positions refer to, i.e. after advection).
///
/// For each particle and each solid **in slice order** (so a particle wedged between two
/// solids feels both, deterministically):
///
/// 1. `(φ, n) = solid.signed_distance(x, t)`; skip if `φ ≥ margin`.
/// 2. If `φ < 0`, push the particle out along the outward normal to the surface plus
///    [`SURFACE_EPSILON`]: `x += (−φ + ε) n`.
/// 3. Friction/collision velocity update [`apply_friction`] with the solid's rigid velocity at
///    the (corrected) position and `μ_f = friction_coefficients[i] · solid.friction_scale`
///    (the per-particle coefficients are already viscosity-scaled, see
///    `crate::contact::friction_coefficient`), once per constraint direction: solids
///    touched along parallel normals (|n₁ · n₂| ≥ [`PARALLEL_NORMALS`]) count as one, with
///    the largest μ_f among them and that solid's velocity.
///
/// `contacts[i]` receives, for the pressure projection's normal-velocity filter, the
/// `(n, v_solid)` of the contact with the smallest φ ([`Touching::nearest`]) and of the
/// nearest other one whose normal is not parallel to it ([`Touching::second`]: a particle
/// on the edge where two solids meet, such as two symmetry planes, is held by both).
///
/// Particles are independent, so the result does not depend on traversal order; the plain loop
/// could equally be a `par_iter_mut` over particles.
///
/// Note: Bridson friction acts only through the normal impulse Δv_N, so fluid resting on a
/// vertical wall with no approach velocity gets no friction; viscosity (not this pass) has to
/// hold it there.
///
/// # Panics
///
/// If the four per-particle slices do not have the same length.
pub fn resolve_contacts(
    solids: &[Solid],
    t: f64,
    positions: &mut [DVec3],
    velocities: &mut [DVec3],
    friction_coefficients: &[f64],
    contacts: &mut [Touching],
    settings: &ContactSettings,
) -> ContactReport {
    resolve_contacts_slipping(
        solids,
        t,
        positions,
        velocities,
        friction_coefficients,
        contacts,
        settings,
        None,
        0.0,
    )
}

/// [`resolve_contacts`] where the particles flagged in `slip_drag` (the tet particles,
/// whose tangential traction on a Navier-slip solid the viscosity solve applies; see
/// [`Solid::with_navier_slip`]) get no Coulomb friction from solids with a slip length.
/// The others (sheet, filament and droplet particles) keep it there.
///
/// With `lookahead` = Δt > 0 a particle outside the margin but within [`RESTING_GAP`] of the
/// surface that would cross it within the step (relative normal velocity below −φ/Δt) is
/// in contact too: only the approach beyond −φ/Δt is removed, with its friction
/// ([`apply_friction_with_gap`]).
/// Without it a particle resting on a solid alternates between steps: pushed out to just
/// above the surface ([`SURFACE_EPSILON`]), it is free in the next step, and a held
/// thread of paint lost its hold every other step (`friction-hold`).
#[allow(clippy::too_many_arguments)]
pub fn resolve_contacts_slipping(
    solids: &[Solid],
    t: f64,
    positions: &mut [DVec3],
    velocities: &mut [DVec3],
    friction_coefficients: &[f64],
    contacts: &mut [Touching],
    settings: &ContactSettings,
    slip_drag: Option<&[bool]>,
    lookahead: f64,
) -> ContactReport {
    let n = positions.len();
    assert_eq!(
        velocities.len(),
        n,
        "resolve_contacts: velocities.len() != positions.len()"
    );
    assert_eq!(
        friction_coefficients.len(),
        n,
        "resolve_contacts: friction_coefficients.len() != positions.len()"
    );
    assert_eq!(
        contacts.len(),
        n,
        "resolve_contacts: contacts.len() != positions.len()"
    );
    let poses: Vec<_> = solids.iter().map(|s| s.pose_at(t)).collect();
    let mut report = ContactReport::default();
    // (φ, normal, solid velocity, friction coefficient, allowed approach speed) of each
    // solid a particle touches.
    let mut touches: Vec<(f64, DVec3, DVec3, f64, f64)> = Vec::new();
    // Constraint directions: (normal, solid velocity, friction coefficient, allowed
    // approach speed).
    let mut directions: Vec<(DVec3, DVec3, f64, f64)> = Vec::new();
    for i in 0..n {
        let mut x = positions[i];
        let mut v = velocities[i];
        touches.clear();
        directions.clear();
        let (mut touched, mut pushed, mut approaching, mut stuck) = (false, false, false, false);
        let start = x;
        for (solid, pose) in solids.iter().zip(&poses) {
            let (phi, normal) = solid.signed_distance_at_pose(x, pose);
            if phi.is_nan() {
                continue;
            }
            // A particle pushed out of an earlier solid onto this one's surface (a box top
            // lying in the canvas plane) still touches it.
            let mut allowed = 0.0;
            if phi >= settings.margin
                && !(pushed && solid.signed_distance_at_pose(start, pose).0 < settings.margin)
            {
                // Outside: resting on it (within RESTING_GAP) and about to cross it within
                // the step.
                let gap = phi.max(0.0) / lookahead;
                if !(lookahead > 0.0
                    && phi < settings.margin + RESTING_GAP
                    && (v - solid.point_velocity(x, t)).dot(normal) < -gap)
                {
                    continue;
                }
                allowed = gap;
            }
            touched = true;
            if phi < 0.0 {
                x += normal * (-phi + SURFACE_EPSILON);
                pushed = true;
                report.max_penetration = report.max_penetration.max(-phi);
            }
            let v_solid = solid.point_velocity(x, t);
            let dragged = solid.slip_length.is_some() && slip_drag.is_some_and(|d| d[i]);
            let mu_f = if dragged {
                0.0
            } else {
                friction_coefficients[i] * solid.friction_scale
            };
            touches.push((phi, normal, v_solid, mu_f, allowed));
            // Solids touched along one direction (a box lying on the canvas, its top in
            // the canvas plane) are one constraint with the largest friction among them:
            // applied one after the other, the first would take the whole normal impulse
            // and leave the others none to grip with.
            match directions
                .iter_mut()
                .find(|d| d.0.dot(normal) >= PARALLEL_NORMALS)
            {
                Some(d) if mu_f > d.2 => *d = (d.0, v_solid, mu_f, d.3.min(allowed)),
                Some(d) => d.3 = d.3.min(allowed),
                None => directions.push((normal, v_solid, mu_f, allowed)),
            }
        }
        for &(normal, v_solid, mu_f, allowed) in &directions {
            let out = apply_friction_with_gap(v, v_solid, normal, mu_f, allowed);
            v = out.velocity;
            approaching |= out.approaching;
            stuck |= out.stuck;
        }
        positions[i] = x;
        velocities[i] = v;
        contacts[i] = nearest_two(&touches);
        report.contacts += touched as usize;
        report.pushed += pushed as usize;
        report.approaching += approaching as usize;
        report.stuck += stuck as usize;
    }
    report
}

/// The nearest contact and the nearest one not parallel to it, first in slice order on ties.
fn nearest_two(touches: &[(f64, DVec3, DVec3, f64, f64)]) -> Touching {
    let nearest_of = |keep: &dyn Fn(DVec3) -> bool| {
        let mut best: Option<(f64, DVec3, DVec3)> = None;
        for &(phi, n, vs, _, _) in touches {
            if keep(n) && best.is_none_or(|(b, _, _)| phi < b) {
                best = Some((phi, n, vs));
            }
        }
        best
    };
    let Some((_, n1, v1)) = nearest_of(&|_| true) else {
        return Touching::default();
    };
    let second = nearest_of(&|n| n.dot(n1).abs() < PARALLEL_NORMALS).map(|(_, n, v)| (n, v));
    Touching {
        nearest: Some((n1, v1)),
        second,
    }
}

#[cfg(test)]
#[path = "resolve_tests.rs"]
mod tests;
