//! Canvas contact of a fiber (docs/method.md §9): the canvas is the plane z = 0 with normal
//! +z; a particle of radius r touches it when z ≤ r. Clamped particles follow the ferrule and
//! are left alone (the stroke driver keeps the ferrule above the canvas). Fiber–fiber
//! collisions are not modelled.
//!
//! # Inside the step (a deviation from a pure post-step push-out)
//! The usual treatment resolves contact after the step. Pushing only the penetrating particle back
//! up compresses its segment by the whole penetration of the step (a bristle pressed at
//! 0.25 m/s with Δt = 1 ms: 0.25 mm of a 1.1 mm segment, 20 % strain, every step), which the
//! next step has to undo: a stiff, energy-pumping artefact (measured: pressed presets stored
//! 10⁴ times the energy of their bent bristles). So the canvas acts *in* the implicit solve,
//! as a stiff one-sided spring: a particle below z = r feels f_z = κ (r − z) (N), energy
//! ½ κ (r − z)² (J), with κ = [`CANVAS_STIFFNESS`] × the axial stiffness E A / l0 of its
//! segment. The whole fiber responds to it within the step, the penetration under a load F is
//! F/κ (≈ 0.1 µm for a bristle pressed at several times its buckling load, far below its
//! radius), and its Hessian κ on the particle's z unknown keeps the matrix SPD.
//!
//! # Friction (Coulomb, implicit with a lagged normal force)
//! A stiff bristle is quasi-static at Δt = 1 ms (m/Δt² ≪ k): a frictionless solve slides a
//! pressed tip straight to its frictionless equilibrium, so a post-step velocity filter
//! (Bridson et al. 2002) cannot hold it, and moving it back afterwards stretches its segment
//! by the whole slide. Friction therefore enters the solve too: a particle that ended the
//! previous step pressing with canvas impulse λ = Δt κ (r − z) (N·s) gets the tangential force
//!
//! f_t = −μ (λ/Δt) v_t / √(|v_t|² + ε²),  ε = [`STICK_SPEED`],
//!
//! Coulomb's law with the sign function smoothed below ε (sliding: |f_t| → μ λ/Δt opposite
//! the motion; sticking: a stiff tangential damper that holds the particle to creep speeds
//! below ε). The normal impulse is lagged by one step (as in IPC's lagged friction, Li et
//! al. 2020): taking it from the current Newton iterate couples the transient penetrations
//! of unconverged iterates into huge friction forces and stalls the iteration, while with λ
//! fixed the step minimises one fixed potential ([`super::potential`]). A bristle that
//! lands therefore slides for its first contact step. In the matrix it adds its exact
//! Jacobian c (I − v_t v_tᵀ/s²) on the particle's x and y unknowns, c = μ λ / (Δt s),
//! s = √(|v_t|² + ε²) (N·s/m): positive definite, so J stays SPD. Over a step its impulse
//! is at most μ λ, the bound of Bridson's
//! v_t ← max(0, 1 − μ Δv_n/|v_t|) v_t with Δv_n = λ/m, which the safety net below uses.
//!
//! # Safety net
//! [`resolve_canvas`] then pushes every particle still below z = r (by F/κ) out to z = r with
//! Bridson's friction response on its velocity: the usual post-step treatment.

use glam::DVec3;

use super::chain::{CLAMPED, Fiber};

/// Canvas stiffness as a multiple of a particle's segment axial stiffness E A / l0.
pub const CANVAS_STIFFNESS: f64 = 10.0;

/// Canvas spring stiffness κ of free particle i (N/m).
pub fn canvas_stiffness(fiber: &Fiber, i: usize) -> f64 {
    CANVAS_STIFFNESS * fiber.edge_k[i - 1]
}

/// Depth (r − z)₊ of particle i at height z below its touching height (m).
pub fn depth(fiber: &Fiber, i: usize, z: f64) -> f64 {
    (fiber.radius[i] - z).max(0.0)
}

/// What the contact pass found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactStats {
    /// Particles touching the canvas after the pass.
    pub contacts: usize,
    /// Deepest penetration r − z found before the push-out (m; 0 when none).
    pub max_penetration: f64,
}

/// Pushes the free particles of `fiber` out of the canvas and applies friction with
/// coefficient `mu`.
pub fn resolve_canvas(fiber: &mut Fiber, mu: f64) -> ContactStats {
    let mut stats = ContactStats::default();
    for i in CLAMPED..fiber.len() {
        let r = fiber.radius[i];
        let depth = r - fiber.x[i].z;
        if depth < 0.0 {
            continue;
        }
        stats.contacts += 1;
        stats.max_penetration = stats.max_penetration.max(depth);
        fiber.x[i].z = r;
        fiber.v[i] = friction_response(fiber.v[i], mu);
    }
    stats
}

/// Tangential speed (m/s) below which friction holds a particle like a stiff damper.
pub const STICK_SPEED: f64 = 1e-5;

/// The friction damper c = μ λ / (Δt s) (N·s/m) and s² = |v_t|² + ε² (m²/s²) of a particle
/// with velocity `v`, given μ λ (`mu_impulse`, N·s) over the step `dt`.
pub fn friction_coefficient(v: DVec3, mu_impulse: f64, dt: f64) -> (f64, f64) {
    let s2 = v.x * v.x + v.y * v.y + STICK_SPEED * STICK_SPEED;
    (mu_impulse / (dt * s2.sqrt()), s2)
}

/// Coulomb friction on the tangential velocity of a particle whose normal velocity changed by
/// `dvn` ≥ 0 (m/s) against the canvas: the tangential change (m/s).
pub fn friction_change(v: DVec3, dvn: f64, mu: f64) -> DVec3 {
    let vt = DVec3::new(v.x, v.y, 0.0);
    let speed = vt.length();
    if speed == 0.0 {
        return DVec3::ZERO;
    }
    -(mu * dvn / speed).min(1.0) * vt
}

/// The Bridson-style velocity response of a particle touching the plane z = 0.
pub fn friction_response(v: DVec3, mu: f64) -> DVec3 {
    if v.z >= 0.0 {
        return v;
    }
    DVec3::new(v.x, v.y, 0.0) + friction_change(v, -v.z, mu)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fiber::test_support::bristle;
    use crate::fiber::{Integrator, integrate};

    /// A vertical bristle pressed 3 mm into the canvas, then its ferrule moved 2 mm sideways
    /// over 20 ms; returns how far the tip slid (m) and the deepest penetration (m).
    fn press_and_shift(mu: f64) -> (f64, f64) {
        let spec = crate::fiber::FiberSpec {
            friction: mu,
            ..bristle(12)
        };
        let dir = glam::DQuat::from_rotation_y(0.05) * DVec3::NEG_Z;
        let top = spec.length * dir.z.abs();
        let mut f = Fiber::straight(&spec, DVec3::new(0.0, 0.0, top), dir);
        let h = 0.5 * f.rest_length() * dir;
        let g = DVec3::new(0.0, 0.0, -9.81);
        let (mut tip0, mut deepest) = (DVec3::ZERO, 0.0f64);
        for k in 1..=60 {
            let t = k as f64 * 1e-3;
            let down = (3e-3 * t / 0.03).min(3e-3);
            let side = (2e-3 * (t - 0.04) / 0.02).clamp(0.0, 2e-3);
            let p = DVec3::new(side, 0.0, top - down);
            integrate::step(
                &mut f,
                1e-3,
                g,
                [p - h, p + h],
                &Integrator::BACKWARD_EULER,
                Some(mu),
            )
            .expect("step");
            for i in CLAMPED..f.len() {
                deepest = deepest.max(f.radius[i] - f.x[i].z);
            }
            resolve_canvas(&mut f, mu);
            if k == 40 {
                tip0 = f.x[f.len() - 1];
            }
        }
        ((f.x[f.len() - 1] - tip0).length(), deepest)
    }

    #[test]
    fn friction_holds_a_pressed_tip_and_frictionless_ones_slide() {
        let (stuck, depth) = press_and_shift(1.0);
        let (slid, _) = press_and_shift(0.0);
        assert!(stuck < 2e-5, "stuck tip moved {stuck} m");
        assert!(slid > 5e-4, "frictionless tip moved only {slid} m");
        // The canvas spring keeps the pressed bristle within a micrometre of the surface.
        assert!(depth < 1e-6, "penetration {depth} m");
    }

    #[test]
    fn safety_net_pushes_out_with_friction() {
        let mut f = Fiber::straight(&bristle(6), DVec3::new(0.0, 0.0, 0.03), DVec3::NEG_Z);
        let tip = f.len() - 1;
        f.x[tip].z = -1e-4;
        f.v[tip] = DVec3::new(1.0, 0.0, -0.5);
        let stats = resolve_canvas(&mut f, 0.5);
        assert_eq!(stats.contacts, 1);
        assert!((stats.max_penetration - (1e-4 + f.radius[tip])).abs() < 1e-15);
        assert_eq!(f.x[tip].z, f.radius[tip]);
        assert!((f.v[tip] - DVec3::new(0.75, 0.0, 0.0)).length() < 1e-15);
    }

    #[test]
    fn friction_slows_sliding_and_sticks_when_pressed_hard() {
        // Slides: |vt| = 1, μ Δvn = 0.25 → vt scaled by 0.75.
        let v = friction_response(DVec3::new(1.0, 0.0, -0.5), 0.5);
        assert!((v - DVec3::new(0.75, 0.0, 0.0)).length() < 1e-15);
        // Sticks: μ Δvn ≥ |vt|.
        assert_eq!(
            friction_response(DVec3::new(0.1, 0.1, -1.0), 0.5),
            DVec3::ZERO
        );
        // Leaving the canvas: untouched.
        let up = DVec3::new(0.3, 0.2, 0.1);
        assert_eq!(friction_response(up, 0.5), up);
    }
}
