//! Mass-spring brush fibers (paper §7; Selle, Lentine, Fedkiw 2008; docs/method.md §9).
//!
//! A fiber is a chain of particles with axial edge springs and a bending spring on the
//! discrete curvature ([`springs`]), stepped by a semi-implicit θ-scheme with its two root
//! particles clamped to the ferrule ([`integrate`]), held above the canvas with Coulomb
//! friction ([`contact`]). It hands the fluid a list of capsules (one per segment,
//! [`Fiber::capsules`]) through furrow-core's coupling interface. Units are SI.
//!
//! Map: [`chain`] (particles, masses, stiffness, damping constants), [`springs`] (energies,
//! forces, linearisations), [`assembly`] (the linear system of a Newton iterate), [`banded`]
//! (the per-fiber LDLᵀ), [`integrate`] (the step), [`contact`] (canvas constraint, friction).

// Index loops over several parallel per-particle arrays read more plainly than zipped
// iterators (the same allowance as furrow-core's).
#![allow(clippy::needless_range_loop)]

pub mod assembly;
pub mod banded;
pub mod chain;
pub mod contact;
pub mod integrate;
pub mod potential;
pub mod springs;

use furrow_core::immersed::Capsule;
use glam::DVec3;
use thiserror::Error;

pub use chain::{CLAMPED, Fiber, FiberSpec};
pub use integrate::{Integrator, StepStats};
pub use springs::Tangent;

/// Numerical trouble in one fiber; the brush adds which fiber.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FiberError {
    /// A position or velocity is not finite.
    #[error("particle {particle}: non-finite {what}")]
    NonFinite {
        /// Particle index (0 = inside the ferrule, N = tip).
        particle: usize,
        /// "position" or "velocity".
        what: &'static str,
    },
    /// A particle moves faster than any bristle in a painting stroke can: the step blew up.
    #[error("particle {particle}: speed {speed:.3e} m/s exceeds the limit {limit:.3e} m/s")]
    TooFast {
        /// Particle index.
        particle: usize,
        /// Its speed (m/s).
        speed: f64,
        /// The limit (m/s).
        limit: f64,
    },
    /// The implicit matrix lost positive definiteness (only possible with the consistent
    /// tangent in compression, or with non-finite input).
    #[error("implicit matrix not positive definite at particle {particle} (pivot {pivot:.3e})")]
    NotPositiveDefinite {
        /// Particle whose pivot failed.
        particle: usize,
        /// The pivot.
        pivot: f64,
    },
}

/// Energy of a fiber (J).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FiberEnergy {
    /// ½ Σ m |v|².
    pub kinetic: f64,
    /// Edge plus bending spring energy.
    pub elastic: f64,
    /// −Σ m g·x (zero at the origin).
    pub gravitational: f64,
}

impl FiberEnergy {
    /// Kinetic + elastic + gravitational (J).
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic + self.gravitational
    }

    /// Kinetic + elastic (J): the part that bounds a blow-up.
    pub fn mechanical(&self) -> f64 {
        self.kinetic + self.elastic
    }
}

impl std::ops::Add for FiberEnergy {
    type Output = FiberEnergy;
    fn add(self, o: FiberEnergy) -> FiberEnergy {
        FiberEnergy {
            kinetic: self.kinetic + o.kinetic,
            elastic: self.elastic + o.elastic,
            gravitational: self.gravitational + o.gravitational,
        }
    }
}

impl Fiber {
    /// Kinetic, elastic and gravitational energy under `gravity` (m/s²), all particles.
    pub fn energy(&self, gravity: DVec3) -> FiberEnergy {
        let kinetic = self
            .mass
            .iter()
            .zip(&self.v)
            .map(|(m, v)| 0.5 * m * v.length_squared())
            .sum();
        let gravitational = -self
            .mass
            .iter()
            .zip(&self.x)
            .map(|(m, x)| m * gravity.dot(*x))
            .sum::<f64>();
        FiberEnergy {
            kinetic,
            elastic: springs::edge_energy(self, &self.x) + springs::bend_energy(self, &self.x),
            gravitational,
        }
    }

    /// One capsule per segment for the fluid coupling: ends and end velocities at the end of
    /// the step, radius at the segment midpoint. The first segment straddles the ferrule
    /// face; its capsule starts at the clamp point on the face, so no capsule reaches into
    /// the ferrule.
    pub fn capsules(&self) -> Vec<Capsule> {
        (0..self.segments())
            .map(|e| {
                let (a, va) = if e == 0 {
                    (self.clamp_point(), 0.5 * (self.v[0] + self.v[1]))
                } else {
                    (self.x[e], self.v[e])
                };
                Capsule {
                    a,
                    b: self.x[e + 1],
                    va,
                    vb: self.v[e + 1],
                    radius: self.segment_radius[e],
                }
            })
            .collect()
    }

    /// Checks every particle: finite position and velocity, speed at most `speed_limit`.
    pub fn check(&self, speed_limit: f64) -> Result<(), FiberError> {
        for (i, (x, v)) in self.x.iter().zip(&self.v).enumerate() {
            if !x.is_finite() {
                return Err(FiberError::NonFinite {
                    particle: i,
                    what: "position",
                });
            }
            if !v.is_finite() {
                return Err(FiberError::NonFinite {
                    particle: i,
                    what: "velocity",
                });
            }
            let speed = v.length();
            if speed > speed_limit {
                return Err(FiberError::TooFast {
                    particle: i,
                    speed,
                    limit: speed_limit,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use glam::DVec3;

    use super::FiberSpec;

    /// A nylon bristle: 18 mm, 75 µm radius, 3 GPa, with `segments` segments.
    pub fn bristle(segments: usize) -> FiberSpec {
        FiberSpec {
            length: 0.018,
            root_radius: 7.5e-5,
            tip_radius: 7.5e-5,
            density: 1140.0,
            young_modulus: 3.0e9,
            damping_ratio: 0.3,
            edge_damping_ratio: 1.0,
            friction: 0.4,
            segments,
        }
    }

    /// `x` plus a deterministic pseudo-random offset of size up to `amp` per component.
    pub fn perturbed(x: &[DVec3], amp: f64, seed: u64) -> Vec<DVec3> {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        x.iter()
            .map(|&p| p + amp * DVec3::new(next(), next(), next()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::assembly::system_matrix;
    use super::integrate;
    use super::test_support::{bristle, perturbed};
    use super::*;

    #[test]
    fn implicit_matrix_is_spd() {
        let mut f = Fiber::straight(&bristle(10), DVec3::ZERO, DVec3::NEG_Z);
        f.x = perturbed(&f.x, 0.2 * f.rest_length(), 4);
        for dt in [1e-5, 1e-4, 1e-3] {
            let a = system_matrix(&f, dt, &Integrator::BACKWARD_EULER);
            let n = a.len();
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(a[i][j], a[j][i], "symmetric at ({i}, {j})");
                }
            }
            // Positive: xᵀ A x > 0 for a batch of deterministic vectors, and LDLᵀ succeeds.
            for seed in 0..20 {
                let u = perturbed(&vec![DVec3::ZERO; n / 3], 1.0, seed);
                let flat: Vec<f64> = u.iter().flat_map(|p| p.to_array()).collect();
                let q: f64 = (0..n)
                    .map(|i| flat[i] * (0..n).map(|j| a[i][j] * flat[j]).sum::<f64>())
                    .sum();
                assert!(q > 0.0);
            }
            let mut g = f.clone();
            integrate::step(
                &mut g,
                dt,
                DVec3::ZERO,
                [f.x[0], f.x[1]],
                &Integrator::BACKWARD_EULER,
                None,
            )
            .expect("SPD solve");
        }
    }

    #[test]
    fn straight_fiber_without_gravity_stays_at_rest() {
        let mut f = Fiber::straight(&bristle(12), DVec3::new(0.0, 0.0, 0.02), DVec3::NEG_Z);
        let x0 = f.x.clone();
        for _ in 0..50 {
            integrate::step(
                &mut f,
                1e-3,
                DVec3::ZERO,
                [x0[0], x0[1]],
                &Integrator::BACKWARD_EULER,
                None,
            )
            .expect("step");
        }
        for (a, b) in f.x.iter().zip(&x0) {
            assert!((*a - *b).length() < 1e-15);
        }
        assert_eq!(f.capsules().len(), 12);
    }

    #[test]
    fn newton_and_semi_implicit_steps_agree_to_second_order() {
        // One step of a plucked fiber: the linearly implicit step (3) and the converged
        // backward Euler step differ by the O(Δx²) linearisation remainder.
        let spec = bristle(10);
        let mut base = Fiber::straight(&spec, DVec3::ZERO, DVec3::X);
        base.x = perturbed(&base.x, 0.02 * base.rest_length(), 7);
        base.x[0] = Fiber::straight(&spec, DVec3::ZERO, DVec3::X).x[0];
        base.x[1] = Fiber::straight(&spec, DVec3::ZERO, DVec3::X).x[1];
        let roots = [base.x[0], base.x[1]];
        let gap = |dt: f64| {
            let (mut a, mut b) = (base.clone(), base.clone());
            integrate::step(
                &mut a,
                dt,
                DVec3::ZERO,
                roots,
                &Integrator::SEMI_IMPLICIT,
                None,
            )
            .unwrap();
            let s = integrate::step(
                &mut b,
                dt,
                DVec3::ZERO,
                roots,
                &Integrator::BACKWARD_EULER,
                None,
            )
            .unwrap();
            assert!(s.converged);
            let moved =
                a.x.iter()
                    .zip(&base.x)
                    .map(|(p, q)| (*p - *q).length())
                    .fold(0.0, f64::max);
            let diff =
                a.x.iter()
                    .zip(&b.x)
                    .map(|(p, q)| (*p - *q).length())
                    .fold(0.0, f64::max);
            (diff, moved)
        };
        let (d1, m1) = gap(2e-7);
        let (d2, _) = gap(1e-7);
        assert!(d1 < 0.1 * m1, "{d1} vs step {m1}");
        assert!(d1 / d2 > 3.0, "difference ratio {} for Δt halved", d1 / d2);
    }

    #[test]
    fn check_names_the_particle() {
        let mut f = Fiber::straight(&bristle(5), DVec3::ZERO, DVec3::NEG_Z);
        f.v[3].y = f64::NAN;
        assert_eq!(
            f.check(10.0),
            Err(FiberError::NonFinite {
                particle: 3,
                what: "velocity"
            })
        );
    }
}
