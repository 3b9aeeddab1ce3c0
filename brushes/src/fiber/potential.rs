//! The incremental potential of a backward-Euler fiber step (θ = 1), the merit function of
//! the Newton line search in [`super::integrate`].
//!
//! With x = x^n + Δt (v^n + Δv) and v = v^n + Δv, the residual R of the step is the gradient
//! (with respect to Δv) of
//!
//! Φ(Δv) = ½ Δvᵀ M Δv + E_el(x) + Σ_i ½ κ_i (r_i − z_i)₊² − f_extᵀ x + (Δt/2) vᵀ C₀ v
//!         + Δt Σ_c (μ λ_c/Δt)(s_c − ε)  (J),
//!
//! where the third term is the canvas spring, C₀ is the damping matrix with the edge
//! directions of x^n (the damping is frozen for the step, so it has this quadratic
//! potential) and the last sum is the smoothed Coulomb dissipation of the canvas contacts c,
//! s_c = √(|v_t|² + ε²), with their normal impulses λ_c lagged from the previous step
//! ([`super::contact`]), so Φ is one fixed function for the whole step. Each term is the discrete
//! counterpart of a force in R: ∂Φ/∂Δv = M Δv − Δt f = R. A Newton step with the positive
//! definite J is then a descent direction of Φ, and halving it until Φ decreases makes the
//! iteration converge from any start — the guarantee plain Newton lacks when a pressed
//! bristle snaps through or its tip changes between sticking and sliding.

use glam::DVec3;

use super::chain::{CLAMPED, Fiber};
use super::contact::{STICK_SPEED, canvas_stiffness, depth};
use super::springs::{EdgeBlock, bend_energy, curvature_vector, edge_energy};

/// The data of Φ for one step.
pub(crate) struct Potential<'a> {
    pub fiber: &'a Fiber,
    pub x0: &'a [DVec3],
    pub v0: &'a [DVec3],
    pub dt: f64,
    /// Nodal external forces (N).
    pub external: &'a [DVec3],
    /// Edge damping blocks at x^n.
    pub damping: &'a [EdgeBlock],
    /// Canvas contacts: (particle, μ λ (N·s)).
    pub friction: &'a [(usize, f64)],
    /// Whether the canvas spring acts.
    pub canvas: bool,
}

impl Potential<'_> {
    /// Φ(Δv) (J).
    pub fn value(&self, dv: &[DVec3]) -> f64 {
        let f = self.fiber;
        let dt = self.dt;
        let v: Vec<DVec3> = self.v0.iter().zip(dv).map(|(a, b)| *a + *b).collect();
        let x: Vec<DVec3> = self.x0.iter().zip(&v).map(|(a, b)| *a + dt * *b).collect();
        let inertia: f64 = f
            .mass
            .iter()
            .zip(dv)
            .map(|(m, d)| 0.5 * m * d.length_squared())
            .sum();
        let external: f64 = self.external.iter().zip(&x).map(|(g, p)| g.dot(*p)).sum();
        let edges: f64 = self
            .damping
            .iter()
            .enumerate()
            .map(|(e, b)| {
                let r = v[e + 1] - v[e];
                r.dot(b.c * r)
            })
            .sum();
        let bends: f64 = (1..v.len() - 1)
            .map(|i| f.bend_k[i] * curvature_vector(&v, i).length_squared())
            .sum();
        let friction: f64 = self
            .friction
            .iter()
            .map(|&(i, mu_lambda)| {
                let s = (v[i].x * v[i].x + v[i].y * v[i].y + STICK_SPEED * STICK_SPEED).sqrt();
                mu_lambda * (s - STICK_SPEED)
            })
            .sum();
        let canvas: f64 = if self.canvas {
            (CLAMPED..x.len())
                .map(|i| 0.5 * canvas_stiffness(f, i) * depth(f, i, x[i].z).powi(2))
                .sum()
        } else {
            0.0
        };
        inertia + edge_energy(f, &x) + bend_energy(f, &x) + canvas - external
            + 0.5 * dt * (edges + f.bend_tau * bends)
            + friction
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fiber::assembly::assemble;
    use crate::fiber::contact::friction_coefficient;
    use crate::fiber::springs::{Tangent, add_damping_forces, add_elastic_forces, edge_blocks};
    use crate::fiber::test_support::{bristle, perturbed};
    use crate::fiber::{CLAMPED, Integrator};

    /// ∂Φ/∂Δv = R = −(right-hand side of the iterate), canvas and friction included.
    #[test]
    fn potential_gradient_is_the_residual() {
        let spec = bristle(8);
        let mut f = Fiber::straight(&spec, DVec3::new(0.0, 0.0, 0.0172), DVec3::NEG_Z);
        f.x = perturbed(&f.x, 0.05 * f.rest_length(), 3);
        f.v = perturbed(&vec![DVec3::ZERO; f.len()], 0.2, 4);
        let (x0, v0) = (f.x.clone(), f.v.clone());
        let dt = 1e-3;
        let external: Vec<DVec3> = f
            .mass
            .iter()
            .map(|m| *m * DVec3::new(0.0, 0.0, -9.81))
            .collect();
        let damping = edge_blocks(&f, &x0, Tangent::FrozenDirection);
        let mut dv = perturbed(&vec![DVec3::ZERO; f.len()], 0.3, 5);
        for d in dv.iter_mut().take(CLAMPED) {
            *d = DVec3::ZERO;
        }
        let x: Vec<DVec3> = (0..f.len()).map(|i| x0[i] + dt * (v0[i] + dv[i])).collect();
        let vt: Vec<DVec3> = (0..f.len()).map(|i| v0[i] + dv[i]).collect();
        let mut force = external.clone();
        add_elastic_forces(&f, &x, &mut force);
        add_damping_forces(&f, &x0, &vt, &mut force);
        let integ = Integrator::BACKWARD_EULER;
        let mut asm = assemble(
            &f,
            &x,
            &dv,
            &force,
            &damping,
            [DVec3::ZERO; CLAMPED],
            dt,
            &integ,
        );
        // The lower particles are in the canvas, with friction.
        let mut friction = Vec::new();
        for i in CLAMPED..f.len() {
            let d = depth(&f, i, x[i].z);
            if d > 0.0 {
                let kappa = canvas_stiffness(&f, i);
                asm.add_canvas(i, kappa, d, dt, 1.0);
                let (c, s2) = friction_coefficient(vt[i], 0.4 * dt * kappa * d, dt);
                asm.add_friction(i, c, vt[i], s2, dt, 1.0);
                friction.push((i, 0.4 * dt * kappa * d));
            }
        }
        assert!(!friction.is_empty(), "{friction:?}");
        let phi = Potential {
            fiber: &f,
            x0: &x0,
            v0: &v0,
            dt,
            external: &external,
            damping: &damping,
            friction: &friction,
            canvas: true,
        };
        let h = 1e-7;
        for i in CLAMPED..f.len() {
            for c in 0..3 {
                let (mut p, mut m) = (dv.clone(), dv.clone());
                p[i][c] += h;
                m[i][c] -= h;
                let fd = (phi.value(&p) - phi.value(&m)) / (2.0 * h);
                let r = -asm.rhs[3 * (i - CLAMPED) + c];
                assert!(
                    (fd - r).abs() < 1e-6 * r.abs().max(1e-12),
                    "particle {i}.{c}: fd {fd:e} vs R {r:e}"
                );
            }
        }
    }
}
