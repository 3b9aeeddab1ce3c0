//! The semi-implicit fiber step: a θ-scheme on linearised forces, after Selle, Lentine and
//! Fedkiw 2008 (semi-implicit springs with frozen directions; docs/method.md §9), so stiff
//! bristles take the fluid's Δt (1e-4 – 1e-3 s) without blowing up.
//!
//! # Derivation
//! Unknown: the velocity change Δv = v^{n+1} − v^n of every particle. The θ-scheme moves the
//! particles by
//!
//! Δx = x^{n+1} − x^n = Δt (v^n + θ Δv),                                           (1)
//!
//! and changes the momentum by the force at the intermediate state (x^n + θΔx, v^n + θΔv):
//!
//! M Δv = Δt f(x^n + θ Δx, v^n + θ Δv).                                             (2)
//!
//! Linearise the forces about x^n: f(x^n + θΔx, v) ≈ f_el(x^n) − θ K Δx + f_ext − C v,
//! where K ≈ −∂f_el/∂x is the stiffness (edge blocks with direction frozen at d̂^n, Selle's
//! rank-1 `k d̂d̂ᵀ`, plus the exact, constant bending Hessian K_b = k_b BᵀB ⊗ I₃) and C the
//! damping matrix (edge dashpots `c d̂d̂ᵀ` along d̂^n, plus τ K_b). Substituting (1) into (2):
//!
//! M Δv = Δt [f_el(x^n) + f_ext − C v^n − θ C Δv − θ Δt K v^n − θ² Δt K Δv],
//!
//! (M + θ Δt C + θ² Δt² K) Δv = Δt [f(x^n, v^n) − θ Δt K v^n],                       (3)
//!
//! with f(x^n, v^n) = f_el(x^n) + f_ext − C v^n the full force at the start of the step. M is
//! diagonal positive, C and K (frozen direction) positive semi-definite, so the matrix of (3)
//! is symmetric positive definite for any Δt, and one banded LDLᵀ solve per fiber
//! ([`super::banded`]) gives Selle's linearly implicit step ([`Integrator::SEMI_IMPLICIT`]).
//!
//! * θ = 1: backward Euler, first order, L-stable: unresolved
//!   stiff modes are damped rather than amplified. The brush default.
//! * θ = ½: the implicit midpoint rule (trapezoidal on the linearisation), second order and,
//!   for a linear undamped system, exactly energy conserving (checked by `fiber-energy`).
//!
//! # Newton iterations (an addition to Selle 2008)
//! (3) is one Newton step of the θ-scheme from the linearisation point x^n. Its error is the
//! O(|Δx|²) remainder of the frozen direction: an edge that turns by φ in a step is
//! stretched by ≈ φ²/2. A bristle's axial stiffness is ≈ 4 l0²/r² ≈ 10³ times its bending
//! stiffness, so at brush speeds and Δt = 1 ms (tips moving about one segment per step) that
//! spurious strain stores far more energy than the bending itself (measured: 10⁴ times the
//! bent-bristle energy for a preset dragged at 1 m/s). The default integrators therefore
//! solve the θ-scheme itself by Newton's method: iterate k linearises at its own intermediate
//! state x_k = x^n + θΔt(v^n + θΔv_k),
//!
//! J_k δ = −R(Δv_k),  R(Δv) = M Δv − Δt f(x_k, v^n + θΔv),  J_k = M + θΔt C + θ²Δt² K_k,
//!
//! with the canvas spring and friction of [`super::contact`] in f and J. The damping C keeps
//! the directions of x^n for the whole step (a model choice: it then has a quadratic
//! dissipation potential). Newton starts from the inertial predictor Δv₀ = 0 (a dragged or
//! sliding fiber is close to it); with [`Integrator::iterations`] = 1 the start is
//! Δv₀ = −v^n/θ (x₀ = x^n) instead, where the single iterate is exactly (3). For θ = 1 the
//! step is the minimiser of the incremental potential Φ of [`super::potential`] (R = ∇Φ), and
//! each Newton step is halved until Φ does not increase, so the iteration cannot diverge even
//! where a pressed bristle snaps through. Iterations stop when every position correction
//! θΔt|δ| is below [`Integrator::tolerance`] × l0. K uses the [`Tangent`] chosen (the
//! consistent one converges fastest); J_k is SPD either way, and a converged step does not
//! depend on it. An unconverged step (the iteration cap reached) is the last descent iterate,
//! bounded by Φ, and is reported in [`StepStats`], not hidden.
//!
//! # Clamped roots (Dirichlet rows)
//! Particles 0 and 1 follow the ferrule: over the step they move from x^n to their targets
//! x*, at the mean velocity v̄ = (x* − x^n)/Δt. By (1) this is Δv = (v̄ − v^n)/θ for them,
//! which is known; their columns move to the right-hand side and their rows drop out. After
//! the solve they are set to x^{n+1} = x*, v^{n+1} = v̄ (so the stored velocity of a root is
//! the mean velocity of its last step, which is also the velocity the intermediate state used).

use glam::DVec3;

use super::FiberError;
use super::assembly::{Assembly, assemble};
use super::banded::NotPositiveDefinite;
use super::chain::{CLAMPED, Fiber};
use super::contact::{canvas_stiffness, depth, friction_coefficient};
use super::potential::Potential;
use super::springs::{Tangent, add_damping_forces, add_elastic_forces, edge_blocks};

/// The time integrator: θ, edge linearisation and Newton iterations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integrator {
    /// θ ∈ [½, 1]: 1 = backward Euler, ½ = implicit midpoint.
    pub theta: f64,
    /// Edge-spring linearisation used in the matrix.
    pub tangent: Tangent,
    /// Most linear solves per step (1 = Selle's linearly implicit step).
    pub iterations: usize,
    /// Stop when every position correction is below this fraction of l0.
    pub tolerance: f64,
}

impl Integrator {
    /// Backward Euler (θ = 1), Newton to 1e-6 l0 (at most 20 solves): robust, the brush
    /// default.
    pub const BACKWARD_EULER: Integrator = Integrator {
        theta: 1.0,
        tangent: Tangent::Consistent,
        iterations: 20,
        tolerance: 1e-6,
    };
    /// Implicit midpoint (θ = ½), Newton to 1e-11 l0: second order, for the energy check.
    pub const MIDPOINT: Integrator = Integrator {
        theta: 0.5,
        tangent: Tangent::Consistent,
        iterations: 12,
        tolerance: 1e-11,
    };
    /// Selle's linearly implicit backward Euler: one solve, frozen directions (docs/method.md §9).
    pub const SEMI_IMPLICIT: Integrator = Integrator {
        theta: 1.0,
        tangent: Tangent::FrozenDirection,
        iterations: 1,
        tolerance: 0.0,
    };
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::BACKWARD_EULER
    }
}

/// What one step measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Linear solves done.
    pub iterations: usize,
    /// Whether the last position correction met the tolerance.
    pub converged: bool,
    /// The last full Newton step's largest position correction, as a fraction of l0.
    pub correction: f64,
}

/// Advances `fiber` by `dt` (s) under `gravity` (m/s²), with the two clamped particles
/// moving to `roots` (m) over the step (see the module doc for the scheme). With
/// `canvas = Some(μ)` the canvas z = 0 pushes back, with friction coefficient μ
/// ([`super::contact`]); `None` means no canvas.
pub fn step(
    fiber: &mut Fiber,
    dt: f64,
    gravity: DVec3,
    roots: [DVec3; CLAMPED],
    integrator: &Integrator,
    canvas: Option<f64>,
) -> Result<StepStats, FiberError> {
    let theta = integrator.theta;
    let n = fiber.len();
    let (x0, v0) = (fiber.x.clone(), fiber.v.clone());
    let v_bar: [DVec3; CLAMPED] = std::array::from_fn(|j| (roots[j] - x0[j]) / dt);
    let root_dv: [DVec3; CLAMPED] = std::array::from_fn(|j| (v_bar[j] - v0[j]) / theta);
    let external: Vec<DVec3> = fiber.mass.iter().map(|&m| m * gravity).collect();
    let damping = edge_blocks(fiber, &x0, Tangent::FrozenDirection);
    // Δv of every particle. One solve: Δv₀ = −v^n/θ linearises at x^n, which is (3).
    // Newton: start from the inertial predictor Δv₀ = 0 (x₀ = x^n + θΔt v^n), which a sliding
    // or dragged fiber is much closer to.
    let mut dv: Vec<DVec3> = if integrator.iterations > 1 {
        vec![DVec3::ZERO; n]
    } else {
        v0.iter().map(|v| -*v / theta).collect()
    };
    let mut stats = StepStats::default();
    let (mut x, mut vt) = (x0.clone(), vec![DVec3::ZERO; n]);
    // Friction with the normal impulses of the previous step, fixed for this one (contact
    // module doc): (particle, μ λ^n).
    let friction: Vec<(usize, f64)> = match canvas {
        Some(mu) => (CLAMPED..n)
            .filter(|&i| fiber.canvas_impulse[i] > 0.0)
            .map(|i| (i, mu * fiber.canvas_impulse[i]))
            .collect(),
        None => Vec::new(),
    };
    while stats.iterations < integrator.iterations.max(1) {
        for i in 0..n {
            vt[i] = v0[i] + theta * dv[i];
            x[i] = x0[i] + theta * dt * vt[i];
        }
        let mut force = external.clone();
        add_elastic_forces(fiber, &x, &mut force);
        add_damping_forces(fiber, &x0, &vt, &mut force);
        let known = std::array::from_fn(|j| root_dv[j] - dv[j]);
        let mut asm = assemble(fiber, &x, &dv, &force, &damping, known, dt, integrator);
        if canvas.is_some() {
            add_canvas_terms(&mut asm, fiber, &x, &vt, &friction, dt, theta);
        }
        let factor = asm
            .matrix
            .factor()
            .map_err(
                |NotPositiveDefinite { row, pivot }| FiberError::NotPositiveDefinite {
                    particle: CLAMPED + row / 3,
                    pivot,
                },
            )?;
        let mut delta = asm.rhs;
        factor.solve(&mut delta);
        stats.iterations += 1;
        for j in 0..CLAMPED {
            dv[j] += known[j];
        }
        let step: Vec<DVec3> = (0..n)
            .map(|i| {
                if i < CLAMPED {
                    DVec3::ZERO
                } else {
                    let o = 3 * (i - CLAMPED);
                    DVec3::new(delta[o], delta[o + 1], delta[o + 2])
                }
            })
            .collect();
        let alpha = if theta == 1.0 && integrator.iterations > 1 {
            let phi = Potential {
                fiber,
                x0: &x0,
                v0: &v0,
                dt,
                external: &external,
                damping: &damping,
                friction: &friction,
                canvas: canvas.is_some(),
            };
            line_search(&phi, &dv, &step)
        } else {
            1.0
        };
        let mut largest = 0.0f64;
        for i in CLAMPED..n {
            dv[i] += alpha * step[i];
            largest = largest.max(step[i].length());
        }
        // A Newton correction δ of Δv would move x^{n+1} by θΔt δ (the full step, not the
        // damped one: a short line-search step is no sign of convergence).
        stats.correction = theta * dt * largest / fiber.rest_length;
        stats.converged = stats.correction <= integrator.tolerance;
        if stats.converged {
            break;
        }
    }
    for i in CLAMPED..n {
        fiber.v[i] = v0[i] + dv[i];
        fiber.x[i] = x0[i] + dt * (v0[i] + theta * dv[i]);
    }
    if canvas.is_some() {
        for i in CLAMPED..n {
            let kappa = canvas_stiffness(fiber, i);
            fiber.canvas_impulse[i] = dt * kappa * depth(fiber, i, fiber.x[i].z);
        }
    }
    fiber.x[..CLAMPED].copy_from_slice(&roots);
    fiber.v[..CLAMPED].copy_from_slice(&v_bar);
    Ok(stats)
}

/// Adds the canvas spring where iterate `x` penetrates or the last step pressed (its Hessian
/// then keeps the Newton step from diving through the canvas), and the friction of the
/// contacts in `friction` (particle, μ λ^n) at the intermediate velocities `vt`.
fn add_canvas_terms(
    asm: &mut Assembly,
    fiber: &Fiber,
    x: &[DVec3],
    vt: &[DVec3],
    friction: &[(usize, f64)],
    dt: f64,
    theta: f64,
) {
    for i in CLAMPED..fiber.len() {
        let d = depth(fiber, i, x[i].z);
        if d > 0.0 || fiber.canvas_impulse[i] > 0.0 {
            asm.add_canvas(i, canvas_stiffness(fiber, i), d, dt, theta);
        }
    }
    for &(i, mu_lambda) in friction {
        let (c, s2) = friction_coefficient(vt[i], mu_lambda, dt);
        asm.add_friction(i, c, vt[i], s2, dt, theta);
    }
}

/// The largest α ∈ {1, ½, ¼, …, 2⁻¹²} with Φ(Δv + α δ) ≤ Φ(Δv) (the smallest when none is).
fn line_search(phi: &Potential, dv: &[DVec3], step: &[DVec3]) -> f64 {
    let base = phi.value(dv);
    let mut alpha = 1.0;
    let mut trial = dv.to_vec();
    for _ in 0..12 {
        for ((t, d), s) in trial.iter_mut().zip(dv).zip(step) {
            *t = *d + alpha * *s;
        }
        if phi.value(&trial) <= base {
            break;
        }
        alpha *= 0.5;
    }
    alpha
}
