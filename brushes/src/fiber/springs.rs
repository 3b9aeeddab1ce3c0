//! Edge and bending springs of a fiber: energies, forces, dashpots and the linearisations
//! the semi-implicit step uses (paper §7; Selle, Lentine, Fedkiw 2008, "A mass spring model
//! for hair simulation").
//!
//! # Edge springs
//! Between particles e and e+1, with d = x_{e+1} − x_e, l = |d|, d̂ = d/l:
//! energy ½ k_e (l − l0)² (J), force on e: +k_e (l − l0) d̂, on e+1 the opposite. The
//! dashpot adds c_e ((v_{e+1} − v_e)·d̂) d̂ on e (PhysBAM `LINEAR_SPRINGS`). Its Hessian is
//! H_e = k d̂d̂ᵀ + k (1 − l0/l)(I − d̂d̂ᵀ); Selle's semi-implicit springs *freeze the direction*
//! d̂ for the step and keep only the rank-1 part k d̂d̂ᵀ ([`Tangent::FrozenDirection`]), which is
//! positive semi-definite whatever the state. [`Tangent::Consistent`] adds the transverse
//! (geometric) term where the edge is in tension and drops it in compression, where it is
//! negative: the exact Hessian of a stretched edge, and positive semi-definite always (the
//! usual definiteness fix).
//!
//! # Bending: a spring on the discrete curvature (deviation from Selle 2008)
//! Selle 2008 and PhysBAM bend with distance springs between particles i and i+2. For a
//! straight fiber those have *no linear stiffness* against a transverse deflection: moving
//! the middle particle sideways by u changes |x_{i+1} − x_{i−1}| only at O(u²), so the
//! linearised stiffness of a straight bristle is zero (PhysBAM adds altitude springs on
//! tetrahedra of four consecutive particles to fix this). Here bending is instead a spring on
//! the second difference b_i = x_{i−1} − 2x_i + x_{i+1} (m):
//!
//! E_b = Σ_i (E I_i / (2 l0³)) |b_i − R_i b_i⁰|²,
//!
//! which for |b_i| = l0² κ is the midpoint rule for ½ ∫ E I κ² ds. Brush fibers at rest are
//! straight (the fan's are splayed at the root but each one is straight), so the rest term
//! b⁰ = 0 and the rotation R_i drops out: the energy is *quadratic* in x, invariant under
//! rigid translations and rotations (rotating the fiber rotates every b_i, |b_i| unchanged),
//! its force −k_b Bᵀ b is linear and its Hessian k_b BᵀB ⊗ I₃ (B the stencil [1, −2, 1]) is
//! constant and positive semi-definite, so the implicit treatment of bending is exact. For an
//! equilateral chain |b_i| = 2 l0 sin(θ_i/2) with θ_i the turning angle, so the energy is
//! 2 E I sin²(θ/2)/l0 per particle: exact to O(θ²), softening past θ ≈ 90° per particle
//! (never reached at brush resolutions). It also penalises unequal neighbouring segment
//! lengths, which the much stiffer edge springs forbid anyway.

use glam::{DMat3, DVec3};

use super::chain::Fiber;

/// How the edge springs are linearised for the implicit step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tangent {
    /// Selle 2008: direction frozen, K_e = k d̂d̂ᵀ (always positive semi-definite).
    FrozenDirection,
    /// k d̂d̂ᵀ + k max(0, 1 − l0/l)(I − d̂d̂ᵀ): the exact Hessian in tension, still PSD.
    Consistent,
}

/// The linearised edge e: stiffness block K_e (N/m) and damping block C_e (N·s/m), both
/// acting as [[B, −B], [−B, B]] on particles (e, e+1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeBlock {
    /// Stiffness block (N/m).
    pub k: DMat3,
    /// Damping block (N·s/m).
    pub c: DMat3,
}

/// The bending stencil: b_i = x_{i−1} − 2x_i + x_{i+1}.
pub const STENCIL: [f64; 3] = [1.0, -2.0, 1.0];

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Second difference at interior particle i (m).
pub fn curvature_vector(x: &[DVec3], i: usize) -> DVec3 {
    x[i - 1] - 2.0 * x[i] + x[i + 1]
}

/// Edge (axial) energy Σ ½ k_e (l − l0)² (J).
pub fn edge_energy(f: &Fiber, x: &[DVec3]) -> f64 {
    (0..x.len() - 1)
        .map(|e| {
            let stretch = (x[e + 1] - x[e]).length() - f.rest_length;
            0.5 * f.edge_k[e] * stretch * stretch
        })
        .sum()
}

/// Bending energy Σ ½ k_b,i |b_i|² (J).
pub fn bend_energy(f: &Fiber, x: &[DVec3]) -> f64 {
    (1..x.len() - 1)
        .map(|i| 0.5 * f.bend_k[i] * curvature_vector(x, i).length_squared())
        .sum()
}

/// Adds the elastic forces −∇(edge + bending energy) at positions x (N) to `out`.
pub fn add_elastic_forces(f: &Fiber, x: &[DVec3], out: &mut [DVec3]) {
    for e in 0..x.len() - 1 {
        let d = x[e + 1] - x[e];
        let l = d.length();
        let force = f.edge_k[e] * (l - f.rest_length) * (d / l);
        out[e] += force;
        out[e + 1] -= force;
    }
    for i in 1..x.len() - 1 {
        let g = f.bend_k[i] * curvature_vector(x, i);
        for (a, w) in STENCIL.iter().enumerate() {
            out[i - 1 + a] -= *w * g;
        }
    }
}

/// Adds the damping forces at positions x, velocities v (N) to `out`: edge dashpots along
/// the current directions and Kelvin–Voigt bending damping −τ K_b v.
pub fn add_damping_forces(f: &Fiber, x: &[DVec3], v: &[DVec3], out: &mut [DVec3]) {
    for e in 0..x.len() - 1 {
        let dir = (x[e + 1] - x[e]).normalize();
        let force = f.edge_c[e] * (v[e + 1] - v[e]).dot(dir) * dir;
        out[e] += force;
        out[e + 1] -= force;
    }
    if f.bend_tau > 0.0 {
        for i in 1..x.len() - 1 {
            let g = f.bend_tau * f.bend_k[i] * curvature_vector(v, i);
            for (a, w) in STENCIL.iter().enumerate() {
                out[i - 1 + a] -= *w * g;
            }
        }
    }
}

/// The linearised edges at positions x.
pub fn edge_blocks(f: &Fiber, x: &[DVec3], tangent: Tangent) -> Vec<EdgeBlock> {
    (0..x.len() - 1)
        .map(|e| {
            let d = x[e + 1] - x[e];
            let l = d.length();
            let dir = d / l;
            let dd = outer(dir, dir);
            let mut k = f.edge_k[e] * dd;
            if tangent == Tangent::Consistent {
                let tension = (1.0 - f.rest_length / l).max(0.0);
                k += f.edge_k[e] * tension * (DMat3::IDENTITY - dd);
            }
            EdgeBlock {
                k,
                c: f.edge_c[e] * dd,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fiber::chain::FiberSpec;
    use crate::fiber::test_support::{bristle, perturbed};

    /// Adds K u to `out`, K the stiffness matrix of the linearised edges plus the exact bending
    /// Hessian (N for u in m, or N/s for u in m/s).
    fn add_stiffness_times(f: &Fiber, edges: &[EdgeBlock], u: &[DVec3], out: &mut [DVec3]) {
        for (e, b) in edges.iter().enumerate() {
            let y = b.k * (u[e] - u[e + 1]);
            out[e] += y;
            out[e + 1] -= y;
        }
        for i in 1..u.len() - 1 {
            let g = f.bend_k[i] * curvature_vector(u, i);
            for (a, w) in STENCIL.iter().enumerate() {
                out[i - 1 + a] += *w * g;
            }
        }
    }

    fn total_energy(f: &Fiber, x: &[DVec3]) -> f64 {
        edge_energy(f, x) + bend_energy(f, x)
    }

    #[test]
    fn elastic_force_is_minus_energy_gradient() {
        let f = Fiber::straight(&bristle(8), DVec3::ZERO, DVec3::NEG_Z);
        let x = perturbed(&f.x, 0.05 * f.rest_length, 3);
        let mut force = vec![DVec3::ZERO; x.len()];
        add_elastic_forces(&f, &x, &mut force);
        let h = 1e-9 * f.rest_length;
        let scale = force
            .iter()
            .map(|g| g.abs().max_element())
            .fold(0.0, f64::max);
        for i in 0..x.len() {
            for c in 0..3 {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[i][c] += h;
                xm[i][c] -= h;
                let fd = -(total_energy(&f, &xp) - total_energy(&f, &xm)) / (2.0 * h);
                assert!(
                    (fd - force[i][c]).abs() < 1e-5 * scale,
                    "particle {i} axis {c}: fd {fd} vs {}",
                    force[i][c]
                );
            }
        }
    }

    #[test]
    fn consistent_tangent_is_minus_force_jacobian() {
        let f = Fiber::straight(&bristle(6), DVec3::ZERO, DVec3::X);
        // Stretched by 3 % (every edge in tension, where the tangent is exact), then bent.
        let stretched: Vec<DVec3> = f.x.iter().map(|&p| 1.03 * p).collect();
        let x = perturbed(&stretched, 0.005 * f.rest_length, 5);
        let edges = edge_blocks(&f, &x, Tangent::Consistent);
        let h = 1e-7 * f.rest_length;
        for j in 0..x.len() {
            for c in 0..3 {
                let mut u = vec![DVec3::ZERO; x.len()];
                u[j][c] = 1.0;
                let mut ku = vec![DVec3::ZERO; x.len()];
                add_stiffness_times(&f, &edges, &u, &mut ku);
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j][c] += h;
                xm[j][c] -= h;
                let (mut fp, mut fm) = (vec![DVec3::ZERO; x.len()], vec![DVec3::ZERO; x.len()]);
                add_elastic_forces(&f, &xp, &mut fp);
                add_elastic_forces(&f, &xm, &mut fm);
                let scale = f.edge_k.iter().fold(0.0, |a: f64, &k| a.max(k));
                for i in 0..x.len() {
                    let fd = -(fp[i] - fm[i]) / (2.0 * h);
                    assert!(
                        (fd - ku[i]).abs().max_element() < 1e-6 * scale,
                        "K[{i}, {j}.{c}]: fd {fd} vs {}",
                        ku[i]
                    );
                }
            }
        }
    }

    #[test]
    fn bending_energy_vanishes_for_straight_and_rigidly_moved_fibers() {
        let spec = FiberSpec {
            tip_radius: 3e-5,
            ..bristle(12)
        };
        let f = Fiber::straight(
            &spec,
            DVec3::new(0.01, -0.02, 0.03),
            DVec3::new(1.0, 2.0, -2.0),
        );
        let scale = 0.5 * f.bend_k[1] * (0.1 * f.rest_length).powi(2);
        assert!(bend_energy(&f, &f.x) < 1e-20 * scale);
        assert!(edge_energy(&f, &f.x) < 1e-20 * scale);
        // A bent fiber keeps its bending energy under any rigid motion.
        let bent = perturbed(&f.x, 0.1 * f.rest_length, 9);
        let e0 = bend_energy(&f, &bent);
        let q = glam::DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 0.5).normalize(), 1.1);
        let moved: Vec<DVec3> = bent
            .iter()
            .map(|&p| q * p + DVec3::new(1.0, 2.0, 3.0))
            .collect();
        assert!((bend_energy(&f, &moved) - e0).abs() < 1e-9 * e0);
        // And a rigid rotation of the straight fiber stays energy-free.
        let turned: Vec<DVec3> = f.x.iter().map(|&p| q * p).collect();
        assert!(bend_energy(&f, &turned) < 1e-20 * scale);
    }

    #[test]
    fn damping_dissipates_and_ignores_rigid_translation() {
        let f = Fiber::straight(&bristle(8), DVec3::ZERO, DVec3::NEG_Z);
        let x = perturbed(&f.x, 0.05 * f.rest_length, 1);
        let v = perturbed(&vec![DVec3::ZERO; x.len()], 0.1, 2);
        let mut fd = vec![DVec3::ZERO; x.len()];
        add_damping_forces(&f, &x, &v, &mut fd);
        let power: f64 = fd.iter().zip(&v).map(|(a, b)| a.dot(*b)).sum();
        assert!(power < 0.0, "damping power {power}");
        let mut ft = vec![DVec3::ZERO; x.len()];
        add_damping_forces(&f, &x, &vec![DVec3::new(0.3, -0.2, 1.0); x.len()], &mut ft);
        assert!(ft.iter().all(|g| g.length() < 1e-15));
    }
}
