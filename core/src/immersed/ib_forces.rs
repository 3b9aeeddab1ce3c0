//! Fiber → fluid immersed-boundary forces (paper §7; docs/method.md §10): explicit, one way.
//!
//! Each fluid particle within a band `h_IB` of a capsule's surface has its velocity relative
//! to the capsule, `u = v − w` (w interpolated along the axis), corrected with the smoothed
//! delta `δ(d) = ½(1 + cos(π max(0, d − r)/h_IB))` (= 1 inside the capsule):
//!
//! - the radial part approaching the axis is removed, `u ← u − δ min(0, u·n) n`, with n the
//!   unit vector from the axis to the particle, so paint is pushed aside and not run through;
//! - a particle inside the capsule is given at least the radial speed `δ (r − d)/τ`,
//!   `τ = max(Δt, r/max(|w|, 1 cm/s))`: out within the step, but never faster than the fiber
//!   moves, so the push-out cannot shrink the CFL step;
//! - the rest of u (along the axis and around it) is damped by `δ β_t`, the drag of the fiber
//!   on the paint it touches (β_t = [`ImmersedSettings::tangential_drag`]).
//!
//! A particle resting on a solid keeps that contact: the correction may not push it into the
//! solid (`(v − v_s)·n_s ≥ 0`), and a stuck particle the fiber touches is released to sliding
//! (the fiber shears the paint under it; its friction is still applied next step).
//!
//! **Implicit drag** ([`ImmersedSettings::implicit_drag`], κΔt > 0). An explicit velocity
//! change alone is smoothed away by the implicit viscosity of thick paint (μΔt/(ρh²) ≈ 160
//! for brush paint at h = 0.5 mm, Δt = 1 ms): a brush crossing two globs moved their pigment
//! centroids by 0.07 mm in 28 mm of stroke. So each touched particle also gets a drag weight
//! δκΔt and a target velocity (the corrected velocity with β_t = 1: the fiber's velocity less
//! the part leaving it), which the viscosity solve adds as `W κΔt δ (u − u_target)` — the
//! immersed-boundary force `f = ρWκδ(w − u)` taken implicitly, so it is stable for any κ.
//! (Holding the corrected velocity as a Dirichlet value instead, tried first, made the
//! pressure CG diverge within 0.31 s of the glob drag.)

use glam::DVec3;
use rayon::prelude::*;

use super::capsule_grid::CapsuleGrid;
use super::{Capsule, ImmersedSettings};
use crate::contact::ContactState;

/// Slowest push-out speed (m/s) of paint inside a fiber at rest.
pub const PUSH_OUT_FLOOR: f64 = 0.01;

/// What the immersed-boundary forces did in one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IbReport {
    /// Particles within the band of some capsule.
    pub touched: usize,
    /// Particles inside a capsule.
    pub inside: usize,
    /// Σ m |Δv| (kg m/s): the impulse magnitude the fibers gave.
    pub impulse: f64,
    /// Particles given an implicit drag toward the fiber.
    pub dragged: usize,
}

/// The smoothed delta of the band: 1 inside the capsule, a cosine to 0 over `band`.
pub fn smoothed_delta(distance: f64, radius: f64, band: f64) -> f64 {
    let out = distance - radius;
    if out <= 0.0 {
        1.0
    } else if out >= band {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI * out / band).cos())
    }
}

/// The corrected velocity of one particle at `x` with velocity `v` near capsule `c` (the
/// closest axis point `y` at parameter `s`, distance `d`).
#[allow(clippy::too_many_arguments)]
pub fn corrected_velocity(
    c: &Capsule,
    s: f64,
    y: DVec3,
    x: DVec3,
    v: DVec3,
    dt: f64,
    settings: &ImmersedSettings,
) -> DVec3 {
    let d = (x - y).length();
    let delta = smoothed_delta(d, c.radius, settings.band);
    if delta == 0.0 {
        return v;
    }
    let w = c.va + s * (c.vb - c.va);
    let mut u = v - w;
    let axis = (c.b - c.a).normalize_or_zero();
    // Radial direction; on the axis itself, the direction of the relative velocity across
    // the axis (or any perpendicular), so the push-out is defined.
    let mut n = (x - y) - (x - y).dot(axis) * axis;
    if n.length() <= 1e-12 * c.radius {
        n = u - u.dot(axis) * axis;
        if n.length() <= 1e-300 {
            n = axis.any_orthonormal_vector();
        } else {
            n = -n;
        }
    }
    let n = n.normalize();
    let un = u.dot(n);
    let mut rest = u - un * n;
    let mut un_new = un - delta * un.min(0.0);
    if d < c.radius {
        // Out over one step, but no faster than the fiber moves (or 1 cm/s for a fiber at
        // rest): a speed (r − d)/Δt would feed back into the CFL step and halve Δt every
        // step (measured: Δt fell from 1 ms to 20 µs within 0.03 s of the glob drag).
        let speed = w.length().max(PUSH_OUT_FLOOR);
        let tau = dt.max(c.radius / speed);
        un_new = un_new.max(delta * (c.radius - d) / tau);
    }
    rest *= 1.0 - delta * settings.tangential_drag;
    u = un_new * n + rest;
    w + u
}

/// Applies the forces to every particle (in parallel; each particle's result depends only
/// on itself, so the outcome is deterministic). `contact` states are updated as described
/// in the module documentation.
#[allow(clippy::too_many_arguments)]
pub fn apply_ib_forces(
    x: &[DVec3],
    v: &mut [DVec3],
    mass: &[f64],
    contact: &mut [ContactState],
    capsules: &[Capsule],
    grid: &CapsuleGrid,
    settings: &ImmersedSettings,
    dt: f64,
    drag: &mut Vec<(f64, DVec3)>,
) -> IbReport {
    let implicit = settings.implicit_drag > 0.0;
    let full = ImmersedSettings {
        tangential_drag: 1.0,
        ..*settings
    };
    let out: Vec<Option<(DVec3, bool, f64, DVec3)>> = (0..x.len())
        .into_par_iter()
        .map(|i| {
            let hit = grid.nearest(capsules, x[i], settings.band)?;
            let c = &capsules[hit.capsule as usize];
            let mut nv = corrected_velocity(c, hit.s, hit.point, x[i], v[i], dt, settings);
            let (normal, vs) = match contact[i] {
                ContactState::Free => (None, DVec3::ZERO),
                ContactState::Sliding {
                    normal, velocity, ..
                }
                | ContactState::Stuck { normal, velocity } => (Some(normal), velocity),
            };
            if let Some(ns) = normal {
                let into = (nv - vs).dot(ns);
                if into < 0.0 {
                    nv -= into * ns;
                }
            }
            let (weight, mut target) = if implicit {
                let delta = smoothed_delta(hit.distance, c.radius, settings.band);
                let t = corrected_velocity(c, hit.s, hit.point, x[i], v[i], dt, &full);
                (delta * settings.implicit_drag, t)
            } else {
                (0.0, nv)
            };
            if let Some(ns) = normal {
                let into = (target - vs).dot(ns);
                if into < 0.0 {
                    target -= into * ns;
                }
            }
            Some((nv, hit.distance < c.radius, weight, target))
        })
        .collect();
    drag.clear();
    if implicit {
        drag.resize(x.len(), (0.0, DVec3::ZERO));
    }
    // Fold in index order (deterministic impulse sum).
    let mut rep = IbReport::default();
    for (i, o) in out.into_iter().enumerate() {
        let Some((nv, inside, weight, target)) = o else {
            continue;
        };
        rep.touched += 1;
        rep.inside += inside as usize;
        rep.impulse += mass[i] * (nv - v[i]).length();
        v[i] = nv;
        contact[i] = contact[i].released();
        if weight > 0.0 {
            drag[i] = (weight, target);
            rep.dragged += 1;
        }
    }
    rep
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::immersed::capsule_grid::closest_on_segment;

    fn settings() -> ImmersedSettings {
        ImmersedSettings {
            band: 1e-4,
            tangential_drag: 0.5,
            ..ImmersedSettings::default()
        }
    }

    fn fiber(v: DVec3) -> Capsule {
        Capsule {
            a: DVec3::new(0.0, 0.0, 0.0),
            b: DVec3::new(1e-2, 0.0, 0.0),
            va: v,
            vb: v,
            radius: 1e-4,
        }
    }

    #[test]
    fn approaching_paint_is_pushed_aside_and_receding_paint_is_left() {
        let s = settings();
        let c = fiber(DVec3::new(0.0, 0.1, 0.0));
        // Paint ahead of the fiber (in +y), at rest: the fiber approaches it.
        let x = DVec3::new(5e-3, 1.5e-4, 0.0);
        let (sp, y) = closest_on_segment(c.a, c.b, x);
        let nv = corrected_velocity(&c, sp, y, x, DVec3::ZERO, 1e-3, &s);
        let delta = smoothed_delta(5e-5 + 1e-4, 1e-4, 1e-4);
        assert!((nv.y - delta * 0.1).abs() < 1e-15, "{nv}");
        // Paint behind it (in −y) moving away faster than the fiber: untouched radially.
        let x = DVec3::new(5e-3, -1.5e-4, 0.0);
        let (sp, y) = closest_on_segment(c.a, c.b, x);
        let v = DVec3::new(0.0, -0.2, 0.0);
        let nv = corrected_velocity(&c, sp, y, x, v, 1e-3, &s);
        assert!((nv - v).length() < 1e-15, "{nv}");
    }

    #[test]
    fn paint_inside_leaves_over_one_step_and_band_edge_is_untouched() {
        let s = settings();
        // A fiber sweeping along its axis at 0.1 m/s crosses its radius in 1 ms = Δt: the
        // paint inside leaves within the step.
        let c = fiber(DVec3::new(0.1, 0.0, 0.0));
        let x = DVec3::new(5e-3, 0.0, 4e-5);
        let (sp, y) = closest_on_segment(c.a, c.b, x);
        let dt = 1e-3;
        let nv = corrected_velocity(&c, sp, y, x, DVec3::ZERO, dt, &s);
        assert!((nv.z - (1e-4 - 4e-5) / dt).abs() < 1e-12, "{nv}");
        let x = DVec3::new(5e-3, 0.0, 2e-4 + 1e-9);
        let (sp, y) = closest_on_segment(c.a, c.b, x);
        let v = DVec3::new(0.3, -0.1, -0.2);
        assert_eq!(corrected_velocity(&c, sp, y, x, v, dt, &s), v);
    }

    /// Regression: the push-out speed (r − d)/Δt grew as Δt shrank, and through the CFL rule
    /// shrank Δt further (the glob drag's Δt fell 50× in 0.03 s, then the pressure CG failed).
    #[test]
    fn push_out_speed_does_not_grow_as_the_step_shrinks() {
        let s = settings();
        let c = fiber(DVec3::ZERO);
        let x = DVec3::new(5e-3, 0.0, 4e-5);
        let (sp, y) = closest_on_segment(c.a, c.b, x);
        let slow = corrected_velocity(&c, sp, y, x, DVec3::ZERO, 1e-3, &s).z;
        let fast = corrected_velocity(&c, sp, y, x, DVec3::ZERO, 1e-6, &s).z;
        assert_eq!(slow, fast);
        // A fiber at rest pushes out at (r − d)/(r / 1 cm/s).
        assert!(
            (slow - (1e-4 - 4e-5) / (1e-4 / PUSH_OUT_FLOOR)).abs() < 1e-15,
            "{slow}"
        );
    }

    #[test]
    fn particle_on_a_solid_is_not_pushed_into_it_and_is_released() {
        let s = settings();
        // A fiber just above a particle on the plane z = 0, moving down.
        let c = Capsule {
            a: DVec3::new(0.0, 0.0, 1.2e-4),
            b: DVec3::new(1e-2, 0.0, 1.2e-4),
            va: DVec3::new(0.0, 0.0, -0.05),
            vb: DVec3::new(0.0, 0.0, -0.05),
            radius: 1e-4,
        };
        let caps = [c];
        let grid = CapsuleGrid::new(&caps, s.band);
        let x = [DVec3::new(5e-3, 0.0, 0.0)];
        let mut v = [DVec3::ZERO];
        let mut contact = [ContactState::Stuck {
            normal: DVec3::Z,
            velocity: DVec3::ZERO,
        }];
        let mut drag = Vec::new();
        let rep = apply_ib_forces(
            &x,
            &mut v,
            &[1.0],
            &mut contact,
            &caps,
            &grid,
            &s,
            1e-3,
            &mut drag,
        );
        assert_eq!(rep.touched, 1);
        assert!(v[0].z >= 0.0, "{}", v[0]);
        assert!(matches!(contact[0], ContactState::Sliding { .. }));
    }
}
