//! Assembly of one Newton iterate of the θ-scheme ([`super::integrate`]) over the free
//! particles of a fiber: the matrix J = M + θΔt C + θ²Δt² K (kg) and the right-hand side
//! −R = Δt f − M Δv (N·s), with the clamped particles' known velocity changes moved to the
//! right-hand side (Dirichlet rows). Scalar unknown 3(i − 2) + c is component c of particle i.

use glam::{DMat3, DVec3};

use super::Integrator;
use super::banded::BandMatrix;
use super::chain::{CLAMPED, Fiber};
use super::springs::{EdgeBlock, STENCIL, edge_blocks};

/// The linear system of one iterate.
pub(crate) struct Assembly {
    pub matrix: BandMatrix,
    pub rhs: Vec<f64>,
    /// Known corrections of the clamped particles' Δv (m/s).
    known: [DVec3; CLAMPED],
}

impl Assembly {
    fn new(free: usize, known: [DVec3; CLAMPED]) -> Self {
        Assembly {
            matrix: BandMatrix::zeros(3 * free),
            rhs: vec![0.0; 3 * free],
            known,
        }
    }

    /// Adds the 3×3 block `b` at particles (i, j), i ≥ j — and its transpose at (j, i) when
    /// i ≠ j. Couplings to clamped particles go to the right-hand side.
    fn add_block(&mut self, i: usize, j: usize, b: DMat3) {
        match (i >= CLAMPED, j >= CLAMPED) {
            (true, true) => {
                let (fi, fj) = (i - CLAMPED, j - CLAMPED);
                for r in 0..3 {
                    for c in 0..3 {
                        let (a, bb) = (3 * fi + r, 3 * fj + c);
                        // Once per symmetric pair: the diagonal block adds its lower part.
                        if i != j || a >= bb {
                            self.matrix.add(a, bb, b.col(c)[r]);
                        }
                    }
                }
            }
            (true, false) => self.sub_rhs(i, b * self.known[j]),
            (false, true) => self.sub_rhs(j, b.transpose() * self.known[i]),
            (false, false) => {}
        }
    }

    /// Adds the smoothed Coulomb friction of a canvas contact on free particle i: the force
    /// −c v_t on its tangential (x, y) intermediate velocity (times Δt, in the right-hand side)
    /// and θΔt times its exact Jacobian c (I − v_t v_tᵀ/s²), s² = |v_t|² + ε², which is
    /// positive definite (eigenvalues c and c ε²/s²).
    pub fn add_friction(&mut self, i: usize, c: f64, vt: DVec3, s2: f64, dt: f64, theta: f64) {
        let o = 3 * (i - CLAMPED);
        let w = theta * dt * c;
        for a in 0..2 {
            self.rhs[o + a] -= dt * c * vt[a];
            for b in 0..=a {
                let id = if a == b { 1.0 } else { 0.0 };
                self.matrix.add(o + a, o + b, w * (id - vt[a] * vt[b] / s2));
            }
        }
    }

    /// Adds the canvas spring of free particle i, stiffness `kappa` (N/m), penetrating by
    /// `depth` (m) at the intermediate state: Δt κ depth to the z right-hand side and θ²Δt² κ
    /// to the z diagonal.
    pub fn add_canvas(&mut self, i: usize, kappa: f64, depth: f64, dt: f64, theta: f64) {
        let o = 3 * (i - CLAMPED) + 2;
        self.rhs[o] += dt * kappa * depth;
        self.matrix.add(o, o, theta * theta * dt * dt * kappa);
    }

    fn sub_rhs(&mut self, i: usize, y: DVec3) {
        let o = 3 * (i - CLAMPED);
        for c in 0..3 {
            self.rhs[o + c] -= y[c];
        }
    }
}

/// Assembles the iterate at intermediate state `x` with current velocity changes `dv` and
/// total nodal forces `force` (N) there; stiffness from `x`, damping blocks `damping` (frozen
/// at x^n); `known` are the clamped particles' prescribed corrections.
#[allow(clippy::too_many_arguments)]
pub(crate) fn assemble(
    fiber: &Fiber,
    x: &[DVec3],
    dv: &[DVec3],
    force: &[DVec3],
    damping: &[EdgeBlock],
    known: [DVec3; CLAMPED],
    dt: f64,
    integrator: &Integrator,
) -> Assembly {
    let theta = integrator.theta;
    let stiffness = edge_blocks(fiber, x, integrator.tangent);
    let mut asm = Assembly::new(fiber.len() - CLAMPED, known);
    for i in CLAMPED..fiber.len() {
        let r = dt * force[i] - fiber.mass[i] * dv[i];
        for c in 0..3 {
            asm.rhs[3 * (i - CLAMPED) + c] = r[c];
        }
        asm.add_block(i, i, DMat3::from_diagonal(DVec3::splat(fiber.mass[i])));
    }
    let (c_scale, k_scale) = (theta * dt, theta * theta * dt * dt);
    for (e, (k, c)) in stiffness.iter().zip(damping).enumerate() {
        let blk = k_scale * k.k + c_scale * c.c;
        asm.add_block(e, e, blk);
        asm.add_block(e + 1, e + 1, blk);
        asm.add_block(e + 1, e, -blk);
    }
    let bend = k_scale + c_scale * fiber.bend_tau;
    for i in 1..fiber.len() - 1 {
        let kb = bend * fiber.bend_k[i];
        for a in 0..3 {
            for b in 0..=a {
                let w = kb * STENCIL[a] * STENCIL[b];
                asm.add_block(i - 1 + a, i - 1 + b, DMat3::from_diagonal(DVec3::splat(w)));
            }
        }
    }
    asm
}

/// The matrix J for the free particles of `fiber` at its current state, without canvas:
/// dense, row-major, 3(N − 1) × 3(N − 1).
#[cfg(test)]
pub(crate) fn system_matrix(fiber: &Fiber, dt: f64, integrator: &Integrator) -> Vec<Vec<f64>> {
    let n = fiber.len();
    let zero = vec![DVec3::ZERO; n];
    let damping = edge_blocks(fiber, &fiber.x, super::Tangent::FrozenDirection);
    let known = [DVec3::ZERO; CLAMPED];
    let asm = assemble(
        fiber, &fiber.x, &zero, &zero, &damping, known, dt, integrator,
    );
    let m = 3 * (n - CLAMPED);
    (0..m)
        .map(|i| (0..m).map(|j| asm.matrix.get(i, j)).collect())
        .collect()
}
