//! Viscosity-scaled Coulomb friction against kinematic solids (paper §7, after Bridson, Fedkiw
//! & Anderson 2002 and Zhu & Bridson 2005).

use glam::DVec3;

use super::resolve::ContactSettings;

/// Per-particle friction coefficient against solids:
/// `clamp(base · μ / μ_ref, 0, max_friction)`.
///
/// Paper §7 states that "friction and viscosity have the same underlying cause" and that,
/// whereas Bridson et al. 2002 use a constant coefficient, the paper **scales the friction
/// coefficient by the local viscosity** of the fluid touching the solid, so that runny fluid
/// slides off an incline while viscous fluid sticks (Fig. 4, top). The paper gives no formula;
/// the **linear** scaling with a reference viscosity `settings.mu_ref` and the clamp are our
/// choice (docs/method.md §6). `base` is the material's `friction` (μ_f0), `viscosity` the
/// particle's current dynamic viscosity in Pa·s. A NaN product yields 0 (no friction).
pub fn friction_coefficient(base: f64, viscosity: f64, settings: &ContactSettings) -> f64 {
    (base * viscosity / settings.mu_ref)
        .max(0.0)
        .min(settings.max_friction)
}

/// Result of one friction/collision velocity update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionOutcome {
    /// The new particle velocity.
    pub velocity: DVec3,
    /// Whether the particle was approaching the solid (normal velocity removed).
    pub approaching: bool,
    /// Whether friction removed all relative tangential velocity (static friction: the particle
    /// now moves with the solid).
    pub stuck: bool,
}

/// Bridson et al. 2002 inelastic collision + Coulomb friction for one particle:
///
/// 1. `v_rel = v − v_solid`, `v_N = v_rel · n`.
/// 2. If `v_N < 0` (approaching): the normal part of `v_rel` is removed, `Δv_N = −v_N`, and the
///    tangential part is scaled `v_T ← max(0, 1 − μ_f Δv_N / |v_T|) v_T`. If
///    `μ_f Δv_N ≥ |v_T|` the particle sticks (static friction, automatic in the formula).
/// 3. `v = v_solid + v_T` (the relative normal velocity is now 0).
///
/// Separating or resting particles (`v_N ≥ 0`) are left unchanged. `n` must be the solid's
/// outward unit normal.
pub fn apply_friction(v: DVec3, v_solid: DVec3, n: DVec3, mu_f: f64) -> FrictionOutcome {
    apply_friction_with_gap(v, v_solid, n, mu_f, 0.0)
}

/// [`apply_friction`] for a particle a gap away from the solid: it may still approach at
/// `allowed` (m/s, ≥ 0; the gap over the step, so that it lands on the surface at the end
/// of the step), and only the approach beyond that is removed, with the Coulomb friction of
/// that normal impulse. A particle resting on a solid, pushed out to just above it at the
/// end of one step, is then still held in the next (a speculative contact).
pub fn apply_friction_with_gap(
    v: DVec3,
    v_solid: DVec3,
    n: DVec3,
    mu_f: f64,
    allowed: f64,
) -> FrictionOutcome {
    let v_rel = v - v_solid;
    let v_n = v_rel.dot(n);
    let dv_n = -v_n - allowed;
    if dv_n.is_nan() || dv_n <= 0.0 {
        return FrictionOutcome {
            velocity: v,
            approaching: false,
            stuck: false,
        };
    }
    let v_t = v_rel - n * v_n;
    let vt_len = v_t.length();
    let limit = mu_f.max(0.0) * dv_n;
    let (v_t_new, stuck) = if vt_len <= limit {
        (DVec3::ZERO, true)
    } else {
        (v_t * (1.0 - limit / vt_len), false)
    };
    FrictionOutcome {
        velocity: v_solid + v_t_new - n * allowed,
        approaching: true,
        stuck,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliding_and_sticking() {
        let n = DVec3::Y;
        let v = DVec3::new(1.0, -0.1, 0.0);
        let out = apply_friction(v, DVec3::ZERO, n, 0.5);
        assert!(out.approaching && !out.stuck);
        assert!((out.velocity - DVec3::new(0.95, 0.0, 0.0)).length() < 1e-15);
        let out = apply_friction(v, DVec3::ZERO, n, 20.0);
        assert!(out.stuck);
        assert_eq!(out.velocity, DVec3::ZERO);
        // Frictionless: tangential velocity kept, normal removed.
        let out = apply_friction(v, DVec3::ZERO, n, 0.0);
        assert_eq!(out.velocity, DVec3::new(1.0, 0.0, 0.0));
        // Separating: untouched.
        let away = DVec3::new(1.0, 0.3, 0.0);
        assert_eq!(apply_friction(away, DVec3::ZERO, n, 20.0).velocity, away);
        // Relative to a moving solid: stuck particle takes the solid's velocity.
        let vs = DVec3::new(0.2, 0.0, -0.3);
        let out = apply_friction(vs + v, vs, n, 20.0);
        assert!((out.velocity - vs).length() < 1e-15);
    }

    #[test]
    fn viscosity_scaled_coefficient() {
        let s = ContactSettings {
            margin: 0.0,
            mu_ref: 2.0,
            max_friction: 3.0,
        };
        assert_eq!(friction_coefficient(0.5, 2.0, &s), 0.5);
        assert_eq!(friction_coefficient(0.5, 1e-3, &s), 0.5 * 1e-3 / 2.0);
        assert_eq!(friction_coefficient(0.5, 1e3, &s), 3.0);
        assert_eq!(friction_coefficient(0.5, f64::NAN, &s), 0.0);
        assert_eq!(friction_coefficient(-0.5, 1.0, &s), 0.0);
    }
}
