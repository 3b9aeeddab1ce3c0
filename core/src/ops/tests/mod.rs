//! Unit tests of the codimensional operators (docs/method.md §2): the identities of the pressure
//! gradient G, the zero-flux gradients G_N and Diffusion, D = −Gᵀ, the hand-checked filament
//! projection, the planar sheet projection, the particle ↔ DOF transfers, the assembly and its
//! Dirichlet elimination, the heat step and the thickness update. Every test asserts a stated
//! tolerance and prints the measured figure when it fails. Shared fixtures live here; the
//! tests are grouped by operator in the submodules.

// Index loops read more plainly than iterator chains in the dense reference computations.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use glam::{DMat3, DVec3};

use super::gradient::GradientKind;
use super::{ParticleGradient, ParticleMetric, Transfer, assemble_normal_matrix};
use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, ControlVolumes, DofKind, DofMap, Domain, Incidence, geometry};
use crate::scene::build::{self, ShapeAttributes};
use crate::solve::DirectSolver;
use crate::step::{Simulation, SolverPath, heat, pressure};
use crate::verify::common::{self, newtonian};

pub(super) const RHO: f64 = 1000.0;

/// A small linear congruential generator (Knuth's MMIX constants): reproducible random
/// numbers without a `rand` dependency.
pub(super) struct Lcg(u64);

impl Lcg {
    fn new(seed: u64) -> Self {
        Lcg(seed ^ 0x9e37_79b9_7f4a_7c15)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−1, 1).
    fn sym(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }

    fn vec3(&mut self) -> DVec3 {
        DVec3::new(self.sym(), self.sym(), self.sym())
    }
}

pub(super) fn attr(h: f64) -> ShapeAttributes {
    common::attr(RHO, h)
}

/// Topology and geometry of a complex at its current positions and thickness (no thickness
/// update).
pub(super) struct Measured {
    inc: Incidence,
    geo: ElementGeometry,
    dofs: DofMap,
    cv: ControlVolumes,
}

pub(super) fn measured(c: &Complex) -> Measured {
    c.validate().expect("test complex is valid");
    let inc = Incidence::new(c);
    let geo = ElementGeometry::new(c).expect("test complex is not degenerate");
    let dofs = DofMap::new(c, &inc);
    let cv = ControlVolumes::new(c, &inc, &geo, &dofs);
    Measured { inc, geo, dofs, cv }
}

pub(super) fn gradient(kind: GradientKind, c: &Complex, m: &Measured) -> ParticleGradient {
    ParticleGradient::new(kind, c, &m.inc, &m.geo, &m.dofs)
}

/// Σ_m |g_{i,m}|: the scale a row sum is compared with.
pub(super) fn row_abs(g: &ParticleGradient, i: usize) -> f64 {
    g.row(i).1.iter().map(|c| c.length()).sum()
}

/// A 3×3×3-cell tet block on [0,1]³ with every particle moved randomly by up to 0.1 h (so
/// the mesh is not a lattice); returns the complex and which particles are interior (not on
/// the block's boundary).
pub(super) fn jittered_tet_block(seed: u64) -> (Complex, Vec<bool>) {
    let n = 3;
    let h = 1.0 / n as f64;
    let mut c = common::complex(Domain::OPEN);
    build::add_tet_block(
        &mut c,
        DVec3::ZERO,
        DVec3::ONE,
        [n; 3],
        [false; 3],
        attr(h),
        &|_| true,
    );
    let interior: Vec<bool> = c
        .particles
        .x
        .iter()
        .map(|x| {
            x.to_array()
                .iter()
                .all(|&v| v > 0.5 * h && v < 1.0 - 0.5 * h)
        })
        .collect();
    let mut rng = Lcg::new(seed);
    for x in c.particles.x.iter_mut() {
        *x += 0.1 * h * rng.vec3();
    }
    (c, interior)
}

/// The plane of the test sheets: origin and two (non-orthogonal) edge vectors.
const SHEET_ORIGIN: DVec3 = DVec3::new(0.1, -0.2, 0.3);
const SHEET_U: DVec3 = DVec3::new(1.0, 0.2, 0.1);
const SHEET_V: DVec3 = DVec3::new(-0.1, 0.8, 0.3);

/// A planar, tilted 4×4-cell sheet of thickness 0.01 whose particles are moved randomly
/// *within the plane* by up to 0.1 cell; returns the interior flags (not on the rim).
pub(super) fn jittered_sheet(c: &mut Complex, seed: u64) -> Vec<bool> {
    sheet_with_jitter(c, seed, 0.1)
}

/// The test sheet with in-plane jitter of `jitter` cells (0: a regular sheet of uniform
/// thickness).
pub(super) fn sheet_with_jitter(c: &mut Complex, seed: u64, jitter: f64) -> Vec<bool> {
    let n = 4;
    let base = c.particles.len();
    build::add_sheet(
        c,
        SHEET_ORIGIN,
        SHEET_U,
        SHEET_V,
        [n, n],
        [false, false],
        0.01,
        attr(0.25),
    );
    let mut interior = vec![false; c.particles.len()];
    let mut rng = Lcg::new(seed);
    for a in 0..=n {
        for b in 0..=n {
            let i = base + a * (n + 1) + b;
            interior[i] = a > 0 && a < n && b > 0 && b < n;
            c.particles.x[i] +=
                (jitter / n as f64) * (rng.sym() * SHEET_U.normalize() + rng.sym() * SHEET_V);
        }
    }
    interior
}

/// The unit normal of the test sheets' plane.
pub(super) fn sheet_normal() -> DVec3 {
    SHEET_U.cross(SHEET_V).normalize()
}

/// A straight filament of 6 segments with uneven lengths (particles moved along the line),
/// diameter 0.02; returns the interior flags (not an end).
pub(super) fn jittered_filament(c: &mut Complex, seed: u64) -> (Vec<bool>, DVec3) {
    let n = 6;
    let base = c.particles.len();
    let a = DVec3::new(-0.3, 0.4, 1.5);
    let dir = DVec3::new(1.0, -0.5, 0.25);
    build::add_filament(c, &[a, a + dir], n, 0.02, false, attr(0.2));
    let t = dir.normalize();
    let step = dir.length() / n as f64;
    let mut rng = Lcg::new(seed);
    let mut interior = vec![false; c.particles.len()];
    for k in 0..=n {
        let i = base + k;
        interior[i] = k > 0 && k < n;
        c.particles.x[i] += 0.2 * step * rng.sym() * t;
    }
    (interior, t)
}

/// Tets, a sheet and a filament that share no particles, plus one droplet; every particle gets
/// a random thickness (so λ-weighting is exercised).
pub(super) fn mixed_complex(seed: u64) -> Complex {
    let (mut c, _) = jittered_tet_block(seed);
    jittered_sheet(&mut c, seed + 1);
    jittered_filament(&mut c, seed + 2);
    c.particles.push(
        DVec3::new(5.0, 5.0, 5.0),
        DVec3::ZERO,
        1e-3,
        RHO,
        0.0,
        0.0,
        0.1,
        0,
    );
    let mut rng = Lcg::new(seed + 3);
    for l in c.particles.thickness.iter_mut() {
        if *l > 0.0 {
            *l *= 1.0 + 0.3 * rng.sym();
        }
    }
    // Masses consistent with the jittered geometry and thickness (m = ρ W), so the thickness
    // update of `Simulation::measure` keeps these thicknesses.
    let w = measured(&c).cv.w;
    for (m, (w, rho)) in c
        .particles
        .mass
        .iter_mut()
        .zip(w.iter().zip(&c.particles.density))
    {
        *m = rho * w;
    }
    c
}

/// The position of DOF d: the particle (tet vertex), the barycentre (triangle) or the
/// midpoint (segment).
pub(super) fn dof_position(c: &Complex, dofs: &DofMap, d: usize) -> DVec3 {
    let x = &c.particles.x;
    match dofs.kind(d) {
        DofKind::TetVertex(i) => x[i as usize],
        DofKind::Triangle(f) => {
            c.tris[f as usize]
                .iter()
                .map(|&v| x[v as usize])
                .sum::<DVec3>()
                / 3.0
        }
        DofKind::Segment(s) => {
            c.segs[s as usize]
                .iter()
                .map(|&v| x[v as usize])
                .sum::<DVec3>()
                / 2.0
        }
    }
}

pub(super) fn linear_field(c: &Complex, dofs: &DofMap, a: DVec3, p0: f64) -> Vec<f64> {
    (0..dofs.len)
        .map(|d| p0 + a.dot(dof_position(c, dofs, d)))
        .collect()
}

pub(super) fn rel(a: DVec3, b: DVec3) -> f64 {
    (a - b).length() / b.length().max(f64::MIN_POSITIVE)
}

// ---------------------------------------------------------------------------------------
// Pressure gradient G: row sums.
// ---------------------------------------------------------------------------------------

/// Checks Σ_m g_{i,m} = 0 (relative to Σ|g_{i,m}|, 1e-12) at interior particles and
/// ≥ 1e-3 Σ|g_{i,m}| at every boundary particle; returns (worst interior, smallest boundary).
pub(super) fn check_pressure_row_sums(c: &Complex, interior: &[bool], what: &str) -> (f64, f64) {
    let m = measured(c);
    let g = gradient(GradientKind::Pressure, c, &m);
    let (mut worst_in, mut least_out) = (0.0f64, f64::INFINITY);
    for i in 0..c.particles.len() {
        if m.inc.is_point(i) {
            continue;
        }
        let r = g.row_sum(i).length() / row_abs(&g, i);
        if interior[i] {
            worst_in = worst_in.max(r);
        } else {
            least_out = least_out.min(r);
        }
    }
    assert!(
        worst_in <= 1e-12,
        "{what}: interior row sum of G is {worst_in:e} of Σ|g| (tolerance 1e-12)"
    );
    assert!(
        least_out >= 1e-3,
        "{what}: a boundary row sum of G is only {least_out:e} of Σ|g| (free surface missing)"
    );
    (worst_in, least_out)
}

// ---------------------------------------------------------------------------------------
// Pressure projection: a hand-checked 1-D filament and a planar sheet.
// ---------------------------------------------------------------------------------------
pub(super) const DT: f64 = 1e-3;

mod assembly;
mod gradients;
mod projection;
mod volume_correction;
mod walls;
