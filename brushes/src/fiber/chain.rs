//! One fiber: a chain of N + 1 particles joined by N segments (paper §7: "a collection of
//! segments using a mass-spring model", after Selle, Lentine and Fedkiw 2008).
//!
//! # Geometry along the fiber
//! Arc length s is measured from the ferrule face (s = 0) to the tip (s = L). Particle i
//! sits at s_i = (i − ½) l0 with l0 = L/(N − ½): particle 0 lies half a segment *inside* the
//! ferrule, particle 1 half a segment outside, and particle N is the tip. Particles 0 and 1
//! are kinematic (the ferrule clamps them); the clamp is then centred on the ferrule face,
//! which makes the discrete cantilever converge at second order in l0 (a clamp at particle 1
//! with particle 0 one segment behind it behaves like a beam half a segment longer, an O(l0)
//! error: checked by the `fiber-deflection` case).
//!
//! # Cross-section, mass and stiffness
//! The radius may taper linearly from `root_radius` at s = 0 to `tip_radius` at s = L.
//! Segment e (particles e, e+1) has the radius r_e at its midpoint, area A_e = π r_e², mass
//! m_e = ρ A_e l0 (kg), and axial spring stiffness k_e = E A_e / l0 (N/m). Each particle
//! carries half the mass of each adjacent segment (lumped mass). The bending stiffness at an
//! interior particle i is k_b,i = E I_i / l0³ (N/m) with I_i = π r_i⁴/4 (m⁴), so the bending
//! energy ½ k_b |x_{i−1} − 2x_i + x_{i+1}|² is the midpoint rule for ½ ∫ EI κ² ds
//! ([`super::springs`]).
//!
//! # Damping (documented model)
//! * Edges: PhysBAM-style axial dashpots, c_e = ζ_e · 2√(k_e m_red) (N·s/m), with
//!   m_red = (1/m_e + 1/m_{e+1})⁻¹ and ζ_e the `edge_damping_ratio` (1 = critical for the
//!   two-particle axial mode), acting on the relative velocity along the edge.
//! * Bending: Kelvin–Voigt (stiffness-proportional) damping, a dissipation potential
//!   ½ τ k_b |v_{i−1} − 2v_i + v_{i+1}|², i.e. C_b = τ K_b. This is a viscoelastic fiber
//!   material (σ = E ε + τ E ε̇). The retardation time τ = 2ζ/ω₁ (s) is chosen so that the
//!   *fundamental* clamped–free bending mode, ω₁ = β₁² √(E I /(ρ A)) / L² with β₁ = 1.8751
//!   (rad/s), has damping ratio ζ = `damping_ratio`; higher modes are damped more (ratio
//!   ζ ωₙ/ω₁), which is what a stiff bristle wants. For a tapered fiber ω₁ is evaluated with
//!   the mean of the root and tip radii (an estimate).

use glam::DVec3;

/// The beam constant β₁ of the first clamped–free bending mode (cos β cosh β = −1).
pub const BETA_1: f64 = 1.875_104_068_711_961;

/// Material and geometry of one fiber (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FiberSpec {
    /// Free length from the ferrule face to the tip, L (m).
    pub length: f64,
    /// Radius at the ferrule face (m).
    pub root_radius: f64,
    /// Radius at the tip (m); linear taper in between.
    pub tip_radius: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Young's modulus E (Pa).
    pub young_modulus: f64,
    /// Damping ratio ζ of the fundamental bending mode (Kelvin–Voigt damping; 0 = none).
    pub damping_ratio: f64,
    /// Damping ratio ζ_e of the axial edge dashpots (PhysBAM's overdamping fraction).
    pub edge_damping_ratio: f64,
    /// Coulomb friction coefficient μ against the canvas.
    pub friction: f64,
    /// Number of segments N (N + 1 particles, two of them clamped); at least 2.
    pub segments: usize,
}

impl FiberSpec {
    /// Rest segment length l0 = L/(N − ½) (m).
    pub fn rest_length(&self) -> f64 {
        self.length / (self.segments as f64 - 0.5)
    }

    /// Radius at arc length s (m), linear taper, clamped to [0, L].
    pub fn radius_at(&self, s: f64) -> f64 {
        let t = (s / self.length).clamp(0.0, 1.0);
        self.root_radius + (self.tip_radius - self.root_radius) * t
    }

    /// Fundamental clamped–free bending frequency ω₁ (rad/s), with the mean radius.
    pub fn fundamental_frequency(&self) -> f64 {
        let r = 0.5 * (self.root_radius + self.tip_radius);
        // √(EI/(ρA)) = (r/2) √(E/ρ) for a solid circular section.
        BETA_1 * BETA_1 * 0.5 * r * (self.young_modulus / self.density).sqrt()
            / (self.length * self.length)
    }
}

/// A fiber's state and its derived constants. Positions and velocities are public state;
/// the constants follow from the [`FiberSpec`] it was built from.
#[derive(Clone, Debug)]
pub struct Fiber {
    /// Particle positions (m).
    pub x: Vec<DVec3>,
    /// Particle velocities (m/s).
    pub v: Vec<DVec3>,
    pub(crate) spec: FiberSpec,
    pub(crate) rest_length: f64,
    pub(crate) mass: Vec<f64>,
    pub(crate) radius: Vec<f64>,
    pub(crate) segment_radius: Vec<f64>,
    pub(crate) edge_k: Vec<f64>,
    pub(crate) edge_c: Vec<f64>,
    pub(crate) bend_k: Vec<f64>,
    pub(crate) bend_tau: f64,
    /// Canvas normal impulse of each particle over the last step (N·s), for friction.
    pub(crate) canvas_impulse: Vec<f64>,
}

/// Number of kinematic (clamped) particles at the root of every fiber.
pub const CLAMPED: usize = 2;

impl Fiber {
    /// A straight fiber at rest: its ferrule-face point `root` (m) and unit direction `dir`
    /// toward the tip. The caller guarantees a valid spec (see `BrushPreset::validate`).
    pub fn straight(spec: &FiberSpec, root: DVec3, dir: DVec3) -> Fiber {
        let n = spec.segments;
        let l0 = spec.rest_length();
        let dir = dir.normalize();
        let s = |i: usize| (i as f64 - 0.5) * l0;
        let x: Vec<DVec3> = (0..=n).map(|i| root + dir * s(i)).collect();
        let radius: Vec<f64> = (0..=n).map(|i| spec.radius_at(s(i))).collect();
        let segment_radius: Vec<f64> = (0..n).map(|e| spec.radius_at(s(e) + 0.5 * l0)).collect();
        let area = |r: f64| std::f64::consts::PI * r * r;
        let seg_mass: Vec<f64> = segment_radius
            .iter()
            .map(|&r| spec.density * area(r) * l0)
            .collect();
        let mut mass = vec![0.0; n + 1];
        for (e, &m) in seg_mass.iter().enumerate() {
            mass[e] += 0.5 * m;
            mass[e + 1] += 0.5 * m;
        }
        let edge_k: Vec<f64> = segment_radius
            .iter()
            .map(|&r| spec.young_modulus * area(r) / l0)
            .collect();
        let edge_c = (0..n)
            .map(|e| {
                let m_red = 1.0 / (1.0 / mass[e] + 1.0 / mass[e + 1]);
                spec.edge_damping_ratio * 2.0 * (edge_k[e] * m_red).sqrt()
            })
            .collect();
        let bend_k = (0..=n)
            .map(|i| {
                if i == 0 || i == n {
                    0.0
                } else {
                    let r = radius[i];
                    let inertia = std::f64::consts::PI * r.powi(4) / 4.0;
                    spec.young_modulus * inertia / l0.powi(3)
                }
            })
            .collect();
        let omega = spec.fundamental_frequency();
        let bend_tau = if omega > 0.0 {
            2.0 * spec.damping_ratio / omega
        } else {
            0.0
        };
        Fiber {
            v: vec![DVec3::ZERO; n + 1],
            x,
            spec: *spec,
            rest_length: l0,
            mass,
            radius,
            segment_radius,
            edge_k,
            edge_c,
            bend_k,
            bend_tau,
            canvas_impulse: vec![0.0; n + 1],
        }
    }

    /// The spec it was built from.
    pub fn spec(&self) -> &FiberSpec {
        &self.spec
    }

    /// Number of particles N + 1.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Always false: a fiber has at least three particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Number of segments N.
    pub fn segments(&self) -> usize {
        self.x.len() - 1
    }

    /// Rest segment length l0 (m).
    pub fn rest_length(&self) -> f64 {
        self.rest_length
    }

    /// Lumped particle masses (kg).
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }

    /// Particle radii (m), used for canvas contact.
    pub fn radii(&self) -> &[f64] {
        &self.radius
    }

    /// Segment radii (m), at segment midpoints.
    pub fn segment_radii(&self) -> &[f64] {
        &self.segment_radius
    }

    /// Axial stiffness k_e = E A_e / l0 per segment (N/m).
    pub fn edge_stiffness(&self) -> &[f64] {
        &self.edge_k
    }

    /// Bending stiffness k_b,i = E I_i / l0³ per particle (N/m; 0 at the two ends).
    pub fn bend_stiffness(&self) -> &[f64] {
        &self.bend_k
    }

    /// Kelvin–Voigt retardation time τ of the bending damping (s).
    pub fn bend_retardation(&self) -> f64 {
        self.bend_tau
    }

    /// The point on the ferrule face where the fiber is clamped (midway between the two
    /// kinematic particles), m.
    pub fn clamp_point(&self) -> DVec3 {
        0.5 * (self.x[0] + self.x[1])
    }

    /// Largest particle speed (m/s).
    pub fn max_speed(&self) -> f64 {
        self.v.iter().map(|v| v.length()).fold(0.0, f64::max)
    }
}
