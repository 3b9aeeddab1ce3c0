//! Unit tests of the codimensional operators (BRIEF §15): the identities of the pressure
//! gradient G, the zero-flux gradients G_N and Diffusion, D = −Gᵀ, the hand-checked filament
//! projection, the planar sheet projection, the particle ↔ DOF transfers, the assembly and its
//! Dirichlet elimination, the heat step and the thickness update. Every test asserts a stated
//! tolerance and prints the measured figure when it fails.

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

const RHO: f64 = 1000.0;

/// A small linear congruential generator (Knuth's MMIX constants): reproducible random
/// numbers without a `rand` dependency.
struct Lcg(u64);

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

fn attr(h: f64) -> ShapeAttributes {
    common::attr(RHO, h)
}

/// Topology and geometry of a complex at its current positions and thickness (no thickness
/// update).
struct Measured {
    inc: Incidence,
    geo: ElementGeometry,
    dofs: DofMap,
    cv: ControlVolumes,
}

fn measured(c: &Complex) -> Measured {
    c.validate().expect("test complex is valid");
    let inc = Incidence::new(c);
    let geo = ElementGeometry::new(c).expect("test complex is not degenerate");
    let dofs = DofMap::new(c, &inc);
    let cv = ControlVolumes::new(c, &inc, &geo, &dofs);
    Measured { inc, geo, dofs, cv }
}

fn gradient(kind: GradientKind, c: &Complex, m: &Measured) -> ParticleGradient {
    ParticleGradient::new(kind, c, &m.inc, &m.geo, &m.dofs)
}

/// Σ_m |g_{i,m}|: the scale a row sum is compared with.
fn row_abs(g: &ParticleGradient, i: usize) -> f64 {
    g.row(i).1.iter().map(|c| c.length()).sum()
}

/// A 3×3×3-cell tet block on [0,1]³ with every particle moved randomly by up to 0.1 h (so
/// the mesh is not a lattice); returns the complex and which particles are interior (not on
/// the block's boundary).
fn jittered_tet_block(seed: u64) -> (Complex, Vec<bool>) {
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
fn jittered_sheet(c: &mut Complex, seed: u64) -> Vec<bool> {
    sheet_with_jitter(c, seed, 0.1)
}

/// The test sheet with in-plane jitter of `jitter` cells (0: a regular sheet of uniform
/// thickness).
fn sheet_with_jitter(c: &mut Complex, seed: u64, jitter: f64) -> Vec<bool> {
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
fn sheet_normal() -> DVec3 {
    SHEET_U.cross(SHEET_V).normalize()
}

/// A straight filament of 6 segments with uneven lengths (particles moved along the line),
/// diameter 0.02; returns the interior flags (not an end).
fn jittered_filament(c: &mut Complex, seed: u64) -> (Vec<bool>, DVec3) {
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
fn mixed_complex(seed: u64) -> Complex {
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
fn dof_position(c: &Complex, dofs: &DofMap, d: usize) -> DVec3 {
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

fn linear_field(c: &Complex, dofs: &DofMap, a: DVec3, p0: f64) -> Vec<f64> {
    (0..dofs.len)
        .map(|d| p0 + a.dot(dof_position(c, dofs, d)))
        .collect()
}

fn rel(a: DVec3, b: DVec3) -> f64 {
    (a - b).length() / b.length().max(f64::MIN_POSITIVE)
}

// ---------------------------------------------------------------------------------------
// Pressure gradient G: row sums.
// ---------------------------------------------------------------------------------------

/// Checks Σ_m g_{i,m} = 0 (relative to Σ|g_{i,m}|, 1e-12) at interior particles and
/// ≥ 1e-3 Σ|g_{i,m}| at every boundary particle; returns (worst interior, smallest boundary).
fn check_pressure_row_sums(c: &Complex, interior: &[bool], what: &str) -> (f64, f64) {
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

#[test]
fn pressure_gradient_rows_sum_to_zero_inside_tet_block() {
    let (c, interior) = jittered_tet_block(1);
    assert!(interior.iter().any(|&b| b));
    check_pressure_row_sums(&c, &interior, "tet block");
}

#[test]
fn pressure_gradient_rows_sum_to_zero_inside_planar_sheet() {
    let mut c = common::complex(Domain::OPEN);
    let interior = jittered_sheet(&mut c, 2);
    check_pressure_row_sums(&c, &interior, "sheet");
}

#[test]
fn pressure_gradient_rows_sum_to_zero_inside_straight_filament() {
    let mut c = common::complex(Domain::OPEN);
    let (interior, _) = jittered_filament(&mut c, 3);
    check_pressure_row_sums(&c, &interior, "filament");
}

// ---------------------------------------------------------------------------------------
// G_N and Diffusion: constants and linear fields.
// ---------------------------------------------------------------------------------------

#[test]
fn neumann_and_diffusion_gradients_annihilate_constants_on_every_row() {
    let c = mixed_complex(4);
    let m = measured(&c);
    for kind in [GradientKind::Neumann, GradientKind::Diffusion] {
        let g = gradient(kind, &c, &m);
        let ones = vec![1.0; m.dofs.len];
        let gp = g.apply(&ones);
        assert_eq!(gp.len(), g.rows());
        for (i, v) in gp.iter().enumerate() {
            let scale = row_abs(&g, i);
            assert!(
                v.length() <= 1e-12 * scale,
                "{kind:?}: row {i} gives |G·1| = {:e} against Σ|g| = {scale:e}",
                v.length()
            );
        }
    }
}

#[test]
fn neumann_gradient_reproduces_linear_fields() {
    // Tets: at every tet particle (the tet part is the strong gradient). Sheet and filament:
    // at interior particles, where G_N = G is the weak gradient of Eq. 4; it gives the
    // in-plane (sheet) or axial (filament) part of a.
    let (mut c, _) = jittered_tet_block(5);
    let sheet_interior = jittered_sheet(&mut c, 6);
    let (fil_interior, t) = jittered_filament(&mut c, 7);
    let m = measured(&c);
    let gn = gradient(GradientKind::Neumann, &c, &m);
    let gp = gradient(GradientKind::Pressure, &c, &m);
    let a = DVec3::new(0.7, -1.3, 2.1);
    let p = linear_field(&c, &m.dofs, a, 4.2);
    let grad = gn.apply(&p);
    let weak = gp.apply(&p);
    let n = sheet_normal();
    let (mut worst_tet, mut worst_sheet, mut worst_fil) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..c.particles.len() {
        let w = m.cv.w[i];
        match m.inc.codimension(i) {
            0 => worst_tet = worst_tet.max(rel(grad[i] / w, a)),
            1 if sheet_interior[i] => {
                let a_par = a - a.dot(n) * n;
                worst_sheet = worst_sheet.max(rel(grad[i] / w, a_par));
                // G_N = G at interior particles (BRIEF §4.3).
                assert!(
                    rel(grad[i], weak[i]) <= 1e-10,
                    "sheet particle {i}: G_N ≠ G"
                );
            }
            2 if fil_interior[i] => {
                let a_ax = a.dot(t) * t;
                worst_fil = worst_fil.max(rel(grad[i] / w, a_ax));
                assert!(
                    rel(grad[i], weak[i]) <= 1e-10,
                    "filament particle {i}: G_N ≠ G"
                );
            }
            _ => {}
        }
    }
    assert!(
        worst_tet <= 1e-10 && worst_sheet <= 1e-10 && worst_fil <= 1e-10,
        "G_N p / W vs a: tets {worst_tet:e}, sheet {worst_sheet:e}, filament {worst_fil:e} \
         (tolerance 1e-10 relative)"
    );
}

#[test]
fn neumann_gradient_reproduces_linear_fields_at_sheet_rim() {
    // The rim least-squares fit (sheet particles with ≥ 3 triangles and no segment) is
    // documented as exact for linear fields: G_N p / W = a_∥ there too.
    let mut c = common::complex(Domain::OPEN);
    let interior = jittered_sheet(&mut c, 8);
    let m = measured(&c);
    let gn = gradient(GradientKind::Neumann, &c, &m);
    let a = DVec3::new(-0.4, 1.1, 0.9);
    let p = linear_field(&c, &m.dofs, a, -1.0);
    let grad = gn.apply(&p);
    let n = sheet_normal();
    let a_par = a - a.dot(n) * n;
    let mut checked = 0;
    let mut worst = 0.0f64;
    for i in 0..c.particles.len() {
        if !interior[i] && m.inc.tris(i).len() >= 3 {
            worst = worst.max(rel(grad[i] / m.cv.w[i], a_par));
            checked += 1;
        }
    }
    assert!(
        checked >= 4,
        "only {checked} rim particles with ≥ 3 triangles"
    );
    assert!(
        worst <= 1e-10,
        "rim G_N p / W vs a_∥: {worst:e} over {checked} particles (tolerance 1e-10)"
    );
}

#[test]
fn diffusion_tet_rows_are_volume_times_gradient() {
    let (c, _) = jittered_tet_block(9);
    let m = measured(&c);
    let g = gradient(GradientKind::Diffusion, &c, &m);
    assert_eq!(g.rows(), c.particles.len() + c.tets.len());
    let a = DVec3::new(1.5, 0.25, -0.8);
    let p = linear_field(&c, &m.dofs, a, 7.0);
    let gp = g.apply(&p);
    let mut worst = 0.0f64;
    for t in 0..c.tets.len() {
        worst = worst.max(rel(gp[g.tet_row(t)], m.geo.tet_vol[t] * a));
    }
    // The particle rows of a pure-tet particle carry no tet part.
    for i in 0..c.particles.len() {
        assert!(
            g.row(i).0.is_empty(),
            "tet particle {i} has a Diffusion particle row"
        );
    }
    assert!(
        worst <= 1e-10,
        "Diffusion tet row vs V_t a: {worst:e} (tolerance 1e-10 relative)"
    );
}

// ---------------------------------------------------------------------------------------
// D = −Gᵀ against an independent divergence.
// ---------------------------------------------------------------------------------------

#[test]
fn divergence_is_minus_pressure_gradient_transpose() {
    let c = mixed_complex(10);
    let m = measured(&c);
    let g = gradient(GradientKind::Pressure, &c, &m);
    let mut rng = Lcg::new(11);
    let v: Vec<DVec3> = (0..c.particles.len()).map(|_| rng.vec3()).collect();
    let gtv = g.apply_transpose(&v);
    let x = &c.particles.x;
    let lam = &c.particles.thickness;
    // Reference divergence (BRIEF §4.2), element by element, from geometry's gradients.
    let mut div = vec![0.0; m.dofs.len];
    let mut scale = vec![0.0; m.dofs.len];
    for tet in &c.tets {
        let x0 = x[tet[0] as usize];
        let r = tet.map(|v| x[v as usize] - x0);
        let (grad, vol) = geometry::tet_gradients(r).unwrap();
        let terms: Vec<f64> = (0..4).map(|j| v[tet[j] as usize].dot(grad[j])).collect();
        for &vm in tet {
            let d = m.dofs.particle_dof[vm as usize] as usize;
            div[d] += vol / 4.0 * terms.iter().sum::<f64>();
            scale[d] += vol / 4.0 * terms.iter().map(|t| t.abs()).sum::<f64>();
        }
    }
    for (f, tri) in c.tris.iter().enumerate() {
        let x0 = x[tri[0] as usize];
        let (grad, area) = geometry::tri_gradients(tri.map(|v| x[v as usize] - x0)).unwrap();
        let d = m.dofs.tri(f as u32) as usize;
        // Element thickness: the mean λ of the vertices (the DOF volume W_D = λ̄ A_f).
        let lbar = tri.iter().map(|&t| lam[t as usize]).sum::<f64>() / 3.0;
        for j in 0..3 {
            let k = tri[j] as usize;
            let term = lbar * area * grad[j].dot(v[k]);
            div[d] += term;
            scale[d] += term.abs();
        }
    }
    for (s, seg) in c.segs.iter().enumerate() {
        let e = x[seg[1] as usize] - x[seg[0] as usize];
        let (grad, len) = geometry::seg_gradients(e).unwrap();
        let d = m.dofs.seg(s as u32) as usize;
        // Element cross-section: (π/4) mean(λ²) (the DOF volume W_D / L_s).
        let l2 = seg.iter().map(|&t| lam[t as usize].powi(2)).sum::<f64>() / 2.0;
        for j in 0..2 {
            let k = seg[j] as usize;
            let term = 0.25 * PI * l2 * len * grad[j].dot(v[k]);
            div[d] += term;
            scale[d] += term.abs();
        }
    }
    let mut worst = 0.0f64;
    for d in 0..m.dofs.len {
        assert!(scale[d] > 0.0, "DOF {d} has no divergence stencil");
        worst = worst.max((-gtv[d] - div[d]).abs() / scale[d]);
    }
    assert!(
        worst <= 1e-12,
        "−Gᵀv vs Σ (V/4) v·∇φ (and codim forms): {worst:e} (tolerance 1e-12 of Σ|terms|)"
    );
    // And apply_transpose is the transpose of apply: v·(G p) = p·(Gᵀ v).
    let p: Vec<f64> = (0..m.dofs.len).map(|_| rng.sym()).collect();
    let gp = g.apply(&p);
    let lhs: f64 = v.iter().zip(&gp).map(|(a, b)| a.dot(*b)).sum();
    let rhs: f64 = p.iter().zip(&gtv).map(|(a, b)| a * b).sum();
    let mag: f64 = v.iter().zip(&gp).map(|(a, b)| a.dot(*b).abs()).sum();
    assert!(
        (lhs - rhs).abs() <= 1e-12 * mag,
        "v·Gp = {lhs:e} but p·Gᵀv = {rhs:e}"
    );
}

// ---------------------------------------------------------------------------------------
// Pressure projection: the 1-D filament of BRIEF §4.2 and a planar sheet.
// ---------------------------------------------------------------------------------------

const DT: f64 = 1e-3;

/// Three particles at x = 0, 1, 2 (two segments of length L = 1) with unit cross-section
/// (π λ²/4 = 1) and velocities (0, 1, 2) along the filament, projected once with
/// viscosity `mu` on every particle. Returns (velocities before, after, masses).
fn filament_projection(mu: f64) -> (Vec<DVec3>, Vec<DVec3>, Vec<f64>) {
    let mut c = common::complex(Domain::OPEN);
    let diameter = (4.0 / PI).sqrt();
    let dir = DVec3::new(0.6, 0.0, 0.8); // unit
    build::add_filament(
        &mut c,
        &[DVec3::ZERO, 2.0 * dir],
        2,
        diameter,
        false,
        attr(1.0),
    );
    for (k, v) in c.particles.v.iter_mut().enumerate() {
        *v = k as f64 * dir;
    }
    let mut sim = common::simulation(c, newtonian(mu, RHO, 0.0), vec![], common::settings(DT));
    sim.viscosity = vec![mu; 3];
    let before = sim.complex.particles.v.clone();
    let frame = sim.measure().unwrap();
    for s in 0..2 {
        assert!((frame.geometry.seg_len[s] - 1.0).abs() < 1e-14);
        assert!((frame.volumes.dof[s] - 1.0).abs() < 1e-12);
    }
    pressure::project(&mut sim, &frame, DT).unwrap();
    let after = sim.complex.particles.v.clone();
    (before, after, sim.complex.particles.mass.clone())
}

fn momentum(m: &[f64], v: &[DVec3]) -> DVec3 {
    m.iter().zip(v).map(|(&m, &v)| m * v).sum()
}

#[test]
fn filament_projection_incompressible_gives_uniform_velocity() {
    // Huge μ: C = ρ W_D/(Δt μ) = 1e-14 ≪ A ~ 3, the literal incompressible reading.
    let (before, after, mass) = filament_projection(1e20);
    let dir = before[1];
    let mut worst = 0.0f64;
    for v in &after {
        worst = worst.max((*v - dir).length());
    }
    assert!(
        worst <= 1e-10,
        "projected filament velocities {after:?}, expected (1,1,1) along the filament \
         (error {worst:e}, tolerance 1e-10)"
    );
    let (p0, p1) = (momentum(&mass, &before), momentum(&mass, &after));
    assert!(
        (p1 - p0).length() <= 1e-12 * p0.length(),
        "momentum {p0:?} → {p1:?}"
    );
}

#[test]
fn filament_projection_intermediate_viscosity_matches_hand_solution() {
    // With C on the diagonal, (C + A) q = Gᵀv gives q = −a/(C + 2a) on both segments and
    // v = (2a/(C+2a), 1, 2 − 2a/(C+2a)). μ = ρ/(2Δt) makes C = ρ W_D/(Δt μ) = 2a (a = 1):
    // v = (1/2, 1, 3/2).
    let (before, after, mass) = filament_projection(RHO / (2.0 * DT));
    let dir = before[1];
    let expect = [0.5, 1.0, 1.5];
    for (k, v) in after.iter().enumerate() {
        assert!(
            (*v - expect[k] * dir).length() <= 1e-10,
            "particle {k}: {v:?}, expected {} along the filament",
            expect[k]
        );
    }
    let (p0, p1) = (momentum(&mass, &before), momentum(&mass, &after));
    assert!((p1 - p0).length() <= 1e-12 * p0.length());
}

#[test]
fn filament_projection_inviscid_leaves_stretching_untouched() {
    // Tiny μ: C = ρ W_D/(Δt μ) = 1e15, so the projection barely acts and the filament is free
    // to stretch (it thins instead).
    let (before, after, mass) = filament_projection(1e-9);
    let worst = before
        .iter()
        .zip(&after)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-9,
        "an almost inviscid filament's stretching changed by {worst:e} (tolerance 1e-9)"
    );
    let (p0, p1) = (momentum(&mass, &before), momentum(&mass, &after));
    assert!((p1 - p0).length() <= 1e-12 * p0.length());
}

struct SheetProjection {
    before: Vec<DVec3>,
    after: Vec<DVec3>,
    mass: Vec<f64>,
    /// ‖Gᵀv‖ before and after.
    divergence: (f64, f64),
}

/// Projects a stretching, shearing and bending planar sheet (tets none) once with a huge
/// viscosity (C → 0, incompressible).
fn sheet_projection(jitter: f64) -> SheetProjection {
    let mut c = common::complex(Domain::OPEN);
    sheet_with_jitter(&mut c, 12, jitter);
    let n = sheet_normal();
    let (e1, e2) = (SHEET_U.normalize(), n.cross(SHEET_U.normalize()));
    let mut rng = Lcg::new(13);
    for (v, x) in c.particles.v.iter_mut().zip(&c.particles.x) {
        let r = *x - SHEET_ORIGIN;
        let (s, t) = (r.dot(e1), r.dot(e2));
        // In-plane stretching + shear + noise, and a non-uniform normal motion.
        let in_plane = (0.8 * s + 0.3 * t + 0.2 * rng.sym()) * e1 + (0.5 * t - 0.2 * s) * e2;
        *v = in_plane + (0.4 + s * s - 0.7 * t) * n;
    }
    let before = c.particles.v.clone();
    let mut sim = common::simulation(c, newtonian(1e20, RHO, 0.0), vec![], common::settings(DT));
    sim.viscosity = vec![1e20; before.len()];
    let frame = sim.measure().unwrap();
    let g = ParticleGradient::new(
        GradientKind::Pressure,
        &sim.complex,
        &sim.topology().incidence,
        &frame.geometry,
        &sim.topology().dofs,
    );
    let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let d0 = norm(&g.apply_transpose(&before));
    pressure::project(&mut sim, &frame, DT).unwrap();
    let after = sim.complex.particles.v.clone();
    let d1 = norm(&g.apply_transpose(&after));
    SheetProjection {
        before,
        after,
        mass: sim.complex.particles.mass.clone(),
        divergence: (d0, d1),
    }
}

#[test]
fn planar_sheet_projection_removes_in_plane_divergence_only() {
    let r = sheet_projection(0.1);
    let n = sheet_normal();
    let (d0, d1) = r.divergence;
    assert!(
        d0 > 1e-3,
        "the test velocity has no in-plane divergence ({d0:e})"
    );
    assert!(
        d1 <= 1e-8 * d0,
        "in-plane divergence ‖Gᵀv‖ {d0:e} → {d1:e} (tolerance 1e-8 relative)"
    );
    let worst_normal = r
        .before
        .iter()
        .zip(&r.after)
        .map(|(a, b)| (a.dot(n) - b.dot(n)).abs())
        .fold(0.0, f64::max);
    assert!(
        worst_normal <= 1e-12,
        "normal velocity changed by {worst_normal:e} (tolerance 1e-12)"
    );
    let changed = r
        .before
        .iter()
        .zip(&r.after)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    assert!(changed > 1e-3, "the projection did nothing ({changed:e})");
}

#[test]
fn planar_sheet_projection_conserves_momentum_at_uniform_thickness() {
    // A regular sheet keeps its uniform thickness, so every column of G sums to zero.
    let r = sheet_projection(0.0);
    let (p0, p1) = (momentum(&r.mass, &r.before), momentum(&r.mass, &r.after));
    assert!(r.divergence.1 <= 1e-8 * r.divergence.0);
    assert!(
        (p1 - p0).length() <= 1e-12 * p0.length(),
        "momentum {p0:?} → {p1:?}"
    );
}

/// A sheet or filament whose thickness is not uniform (jittered, then the thickness update),
/// translating uniformly, projected once with viscosity `mu`. Returns (λ range, max |v − u|/|u|,
/// |Δ(Σ m v)|/|Σ m v|).
fn translating_codim_projection(sheet: bool, mu: f64) -> ((f64, f64), f64, f64) {
    let mut c = common::complex(Domain::OPEN);
    if sheet {
        jittered_sheet(&mut c, 30);
    } else {
        jittered_filament(&mut c, 31);
    }
    let u = DVec3::new(0.3, -0.2, 0.5);
    c.particles.v.iter_mut().for_each(|v| *v = u);
    let mut sim = common::simulation(c, newtonian(mu, RHO, 0.0), vec![], common::settings(DT));
    sim.viscosity = vec![mu; sim.complex.particles.len()];
    let frame = sim.measure().unwrap();
    let lam = &sim.complex.particles.thickness;
    let range = lam
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, &l| (a.0.min(l), a.1.max(l)));
    let p0 = sim.complex.particles.momentum();
    pressure::project(&mut sim, &frame, DT).unwrap();
    let p = &sim.complex.particles;
    let worst = p.v.iter().map(|v| (*v - u).length()).fold(0.0, f64::max);
    (
        range,
        worst / u.length(),
        (p.momentum() - p0).length() / p0.length(),
    )
}

/// A uniform translation has no divergence, so the projection must leave it alone (Galilean
/// invariance), and the pressure forces of an isolated body must sum to zero (momentum).
/// Both fail where the thickness λ varies: the codim coefficients of G use the *particle's*
/// λ_i (BRIEF §4.2), so a column of G sums to `−A_f Σ_j λ_j ∇φ_j^f = −A_f ∇λ` (sheet) or
/// `−L_s (π/4) ∇(λ²)` (filament), and `D u = A_f u·∇λ ≠ 0` for a constant u. Measured
/// (λ varying by ±20 %): incompressible limit, max |Δv|/|u| = 7.1e-2 (sheet) and 1.7e-1
/// (filament); μ = 10 Pa·s, Δt = 1e-3 s: 1.4e-4 per step. See the report of the ops tests.
#[test]
fn codim_projection_leaves_uniform_translation_unchanged() {
    let mut failures = Vec::new();
    for sheet in [true, false] {
        for mu in [1e20, 10.0] {
            let ((lmin, lmax), dv, dp) = translating_codim_projection(sheet, mu);
            let what = if sheet { "sheet" } else { "filament" };
            assert!(
                lmax > 1.1 * lmin,
                "{what}: thickness is uniform, nothing tested"
            );
            if dv > 1e-12 || dp > 1e-12 {
                failures.push(format!(
                    "{what}, μ = {mu:e}, λ ∈ [{lmin:.4e}, {lmax:.4e}]: max |v − u|/|u| = {dv:.3e}, \
                     momentum drift {dp:.3e} (tolerance 1e-12)"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------
// Transfers.
// ---------------------------------------------------------------------------------------

/// The mixed complex measured by a Simulation (so the thickness update makes m = ρ W).
fn measured_simulation(seed: u64) -> (Simulation, crate::step::Frame) {
    let c = mixed_complex(seed);
    let mut sim = common::simulation(c, newtonian(1.0, RHO, 0.0), vec![], common::settings(DT));
    let frame = sim.measure().unwrap();
    (sim, frame)
}

#[test]
fn transfer_weights_sum_to_one_and_constants_round_trip() {
    let (sim, frame) = measured_simulation(14);
    let tr: &Transfer = &frame.transfer;
    let inc = &sim.topology().incidence;
    let np = sim.complex.particles.len();
    for i in 0..np {
        let s: f64 = tr.particle_weights(i).iter().map(|e| e.1).sum();
        if inc.is_point(i) {
            assert!(!tr.has_dofs(i), "droplet {i} has DOF weights");
        } else {
            assert!((s - 1.0).abs() <= 1e-14, "particle {i}: weights sum to {s}");
        }
    }
    let k = 2.75;
    let q = vec![k; np];
    let qd = tr.to_dofs(&q);
    for (d, v) in qd.iter().enumerate() {
        assert!((v - k).abs() <= 1e-14 * k, "DOF {d}: constant {k} → {v}");
    }
    for flip in [0.0, 0.95, 1.0] {
        let mut back = vec![k; np];
        tr.to_particles(&mut back, &qd, &qd, flip);
        let mut pic = vec![-1.0; np];
        tr.to_particles(&mut pic, &qd, &qd, 0.0);
        for i in 0..np {
            assert!(
                (back[i] - k).abs() <= 1e-14 * k,
                "flip {flip}: {} ",
                back[i]
            );
            if tr.has_dofs(i) {
                assert!((pic[i] - k).abs() <= 1e-14 * k, "PIC: {}", pic[i]);
            }
        }
    }
}

#[test]
fn transfer_increment_conserves_momentum() {
    let (sim, frame) = measured_simulation(15);
    let tr = &frame.transfer;
    let p = &sim.complex.particles;
    let mut rng = Lcg::new(16);
    let delta: Vec<f64> = (0..tr.n_dofs).map(|_| rng.sym()).collect();
    let mut dv = vec![0.0; p.len()];
    tr.add_increment(&mut dv, &delta);
    let lhs: f64 = p.mass.iter().zip(&dv).map(|(m, d)| m * d).sum();
    let rho_dof = tr.to_dofs(&p.density);
    let rhs: f64 = (0..tr.n_dofs)
        .map(|d| rho_dof[d] * frame.volumes.dof[d] * delta[d])
        .sum();
    let mag: f64 = (0..tr.n_dofs)
        .map(|d| (rho_dof[d] * frame.volumes.dof[d] * delta[d]).abs())
        .sum();
    assert!(
        (lhs - rhs).abs() <= 1e-12 * mag,
        "Σ m Δv = {lhs:e}, Σ ρ W_D Δu = {rhs:e} (difference {:e}, scale {mag:e})",
        lhs - rhs
    );
}

// ---------------------------------------------------------------------------------------
// Assembly.
// ---------------------------------------------------------------------------------------

/// Dense `diag(d) + s Gᵀ M G` straight from the rows, for comparison.
fn dense_normal(
    g: &ParticleGradient,
    m: &dyn Fn(usize, DVec3) -> DVec3,
    s: f64,
    d: &[f64],
) -> Vec<Vec<f64>> {
    let n = g.n_dofs;
    let mut a = vec![vec![0.0; n]; n];
    for (k, &v) in d.iter().enumerate() {
        a[k][k] += v;
    }
    for i in 0..g.rows() {
        let (ds, cs) = g.row(i);
        for (&p, &gp) in ds.iter().zip(cs) {
            for (&q, &gq) in ds.iter().zip(cs) {
                a[p as usize][q as usize] += s * m(i, gp).dot(gq);
            }
        }
    }
    a
}

#[test]
fn assembled_matrices_are_exactly_symmetric_and_correct() {
    let c = mixed_complex(17);
    let m = measured(&c);
    let mut rng = Lcg::new(18);
    // Pressure: tensor metric (random SPD blocks); Diffusion: scalar metric plus W_D.
    let tensors: Vec<DMat3> = (0..c.particles.len())
        .map(|i| {
            let u = rng.vec3();
            let w = m.cv.w[i].max(1e-30);
            DMat3::from_diagonal(DVec3::splat(1.0 / w))
                + DMat3::from_cols(u * u.x, u * u.y, u * u.z) * (0.5 / w)
        })
        .collect();
    let gp = gradient(GradientKind::Pressure, &c, &m);
    let gd = gradient(GradientKind::Diffusion, &c, &m);
    let scalars: Vec<f64> = (0..gd.rows()).map(|_| 0.5 + rng.unit()).collect();
    let zero = vec![0.0; m.dofs.len];
    let cases = [
        (
            assemble_normal_matrix(&gp, ParticleMetric::Tensor(&tensors), 1.0, &zero, None),
            dense_normal(&gp, &|i, g| tensors[i] * g, 1.0, &zero),
        ),
        (
            assemble_normal_matrix(&gd, ParticleMetric::Scalar(&scalars), 0.3, &m.cv.dof, None),
            dense_normal(&gd, &|i, g| scalars[i] * g, 0.3, &m.cv.dof),
        ),
    ];
    for (k, (nm, dense)) in cases.iter().enumerate() {
        let a = &nm.matrix;
        let n = a.n();
        assert_eq!(n, m.dofs.len);
        let amax = dense.iter().flatten().fold(0.0f64, |x, y| x.max(y.abs()));
        for i in 0..n {
            let (cols, _) = a.row(i);
            for &j in cols {
                let j = j as usize;
                assert!(
                    a.find(j, i).is_some(),
                    "case {k}: ({i},{j}) stored, ({j},{i}) not"
                );
                assert_eq!(
                    a.get(i, j).to_bits(),
                    a.get(j, i).to_bits(),
                    "case {k}: A[{i}][{j}] = {:e} ≠ A[{j}][{i}] = {:e}",
                    a.get(i, j),
                    a.get(j, i)
                );
            }
            for j in 0..n {
                let e = (a.get(i, j) - dense[i][j]).abs();
                assert!(
                    e <= 1e-12 * amax,
                    "case {k}: A[{i}][{j}] = {:e}, dense reference {:e}",
                    a.get(i, j),
                    dense[i][j]
                );
            }
        }
    }
}

/// Gaussian elimination with partial pivoting on a dense copy.
fn dense_solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            if f != 0.0 {
                for j in k..n {
                    a[i][j] -= f * a[k][j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x
}

#[test]
fn dirichlet_elimination_matches_full_system_with_fixed_rows_replaced() {
    let c = mixed_complex(19);
    let m = measured(&c);
    let g = gradient(GradientKind::Diffusion, &c, &m);
    let mut rng = Lcg::new(20);
    let metric: Vec<f64> = (0..g.rows()).map(|_| 1.0 + rng.unit()).collect();
    let n = m.dofs.len;
    let fixed: Vec<bool> = (0..n).map(|d| d % 5 == 2).collect();
    let nfix = fixed.iter().filter(|&&f| f).count();
    assert!(nfix > 3 && nfix < n);
    let b: Vec<f64> = (0..n).map(|d| m.cv.dof[d] * rng.sym()).collect();
    // Dirichlet values at fixed DOFs only; the free entries are NaN, which must never be read.
    let xf: Vec<f64> = (0..n)
        .map(|d| if fixed[d] { rng.sym() } else { f64::NAN })
        .collect();
    let s = 0.05;
    let nm = assemble_normal_matrix(
        &g,
        ParticleMetric::Scalar(&metric),
        s,
        &m.cv.dof,
        Some(&fixed),
    );
    let mut rhs = b.clone();
    nm.eliminate_rhs(&mut rhs, &xf);
    let mut direct = DirectSolver::new();
    direct.factor(&nm.matrix).expect("eliminated matrix is SPD");
    let mut x = vec![0.0; n];
    direct.solve(&rhs, &mut x).unwrap();
    // Reference: the full matrix with the fixed rows replaced by identity rows.
    let full = assemble_normal_matrix(&g, ParticleMetric::Scalar(&metric), s, &m.cv.dof, None);
    let mut dense: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| full.matrix.get(i, j)).collect())
        .collect();
    let mut bref = b.clone();
    for d in 0..n {
        if fixed[d] {
            dense[d] = (0..n).map(|j| if j == d { 1.0 } else { 0.0 }).collect();
            bref[d] = xf[d];
        }
    }
    let xref = dense_solve(dense, bref);
    let xmax = xref.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let worst = x
        .iter()
        .zip(&xref)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-10 * xmax,
        "eliminated solution differs from the full system's by {worst:e} (max |x| {xmax:e})"
    );
    for d in 0..n {
        if fixed[d] {
            assert_eq!(x[d], xf[d], "fixed DOF {d} moved");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Viscosity (BRIEF §15): a rigid translation is unchanged.
// ---------------------------------------------------------------------------------------

#[test]
fn viscosity_step_leaves_rigid_translation_unchanged() {
    use crate::step::viscosity;
    let mut c = mixed_complex(25);
    let u = DVec3::new(-0.4, 0.9, 0.2);
    c.particles.v.iter_mut().for_each(|v| *v = u);
    let mut sim = common::simulation(c, newtonian(50.0, RHO, 0.0), vec![], common::settings(DT));
    assert!(sim.plan.viscosity);
    let frame = sim.measure().unwrap();
    viscosity::update_viscosity(&mut sim, &frame);
    viscosity::apply_viscosity(&mut sim, &frame, DT).unwrap();
    let worst = sim
        .complex
        .particles
        .v
        .iter()
        .map(|v| (*v - u).length())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-12 * u.length(),
        "a rigid translation changed by {worst:e} in the viscosity step (tolerance 1e-12)"
    );
}

// ---------------------------------------------------------------------------------------
// Heat.
// ---------------------------------------------------------------------------------------

fn heat_simulation(c: Complex, kappa: f64, path: SolverPath) -> Simulation {
    let mut s = common::settings(0.01);
    s.solver_path = path;
    common::simulation(c, newtonian(0.0, RHO, kappa), vec![], s)
}

#[test]
fn heat_step_keeps_constant_temperature() {
    let mut c = mixed_complex(21);
    c.particles.temperature.iter_mut().for_each(|t| *t = 3.25);
    let mut sim = heat_simulation(c, 1e4, SolverPath::Iterative);
    assert!(sim.plan.heat);
    let frame = sim.measure().unwrap();
    heat::solve_heat(&mut sim, &frame, 0.01).unwrap();
    let worst = sim
        .complex
        .particles
        .temperature
        .iter()
        .map(|t| (t - 3.25).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-12 * 3.25,
        "constant T moved by {worst:e} (tolerance 1e-12 relative)"
    );
}

#[test]
fn heat_step_conserves_energy_with_insulated_boundaries() {
    let mut c = common::complex(Domain::OPEN);
    build::add_tet_ball(&mut c, DVec3::new(0.1, 0.0, -0.2), 1.0, 6, attr(1.0 / 3.0));
    let t0: Vec<f64> = c
        .particles
        .x
        .iter()
        .map(|x| 1.0 + x.x + 0.5 * x.y * x.y - 0.3 * x.z * x.x)
        .collect();
    c.particles.temperature = t0.clone();
    // Diffusivity κ/ρ = 10 m²/s over Δt = 0.01 s: a diffusion length of 0.3, about one cell.
    let mut sim = heat_simulation(c, 1e4, SolverPath::Direct);
    let frame = sim.measure().unwrap();
    let dofs = &sim.topology().dofs;
    let energy = |t: &[f64]| -> (f64, f64) {
        let mut s = 0.0;
        let mut a = 0.0;
        for (d, &i) in dofs.dof_particle.iter().enumerate() {
            s += frame.volumes.dof[d] * t[i as usize];
            a += (frame.volumes.dof[d] * t[i as usize]).abs();
        }
        (s, a)
    };
    let (e0, mag) = energy(&t0);
    heat::solve_heat(&mut sim, &frame, 0.01).unwrap();
    let t1 = sim.complex.particles.temperature.clone();
    let dofs = &sim.topology().dofs;
    let mut e1 = 0.0;
    for (d, &i) in dofs.dof_particle.iter().enumerate() {
        e1 += frame.volumes.dof[d] * t1[i as usize];
    }
    let moved = t0
        .iter()
        .zip(&t1)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        moved > 1e-3,
        "the heat step did nothing (max |ΔT| {moved:e})"
    );
    assert!(
        (e1 - e0).abs() <= 1e-10 * mag,
        "Σ W_D T {e0:.15e} → {e1:.15e} (relative change {:e}, tolerance 1e-10)",
        (e1 - e0).abs() / mag
    );
}

// ---------------------------------------------------------------------------------------
// Thickness update.
// ---------------------------------------------------------------------------------------

#[test]
fn thickness_update_conserves_particle_volume_after_random_motion() {
    let mut c = common::complex(Domain::OPEN);
    jittered_sheet(&mut c, 22);
    let first_fil = c.particles.len();
    jittered_filament(&mut c, 23);
    // A free segment joining a sheet corner to the filament's first particle, so two particles
    // have both triangle and segment shares (the quadratic branch with b > 0 and a > 0).
    c.segs.push([0, first_fil as u32]);
    let mut rng = Lcg::new(24);
    for x in c.particles.x.iter_mut() {
        *x += 0.02 * rng.vec3();
    }
    let m = measured(&c);
    let mut cv = m.cv.clone();
    let deficit = cv.update_thickness(&mut c, &m.inc, &m.geo, &m.dofs, 1e-12);
    let p = &c.particles;
    let total_m = p.total_mass();
    let total_rw: f64 = (0..p.len()).map(|i| p.density[i] * cv.w[i]).sum();
    let worst = (0..p.len())
        .map(|i| (p.density[i] * cv.w[i] - p.mass[i]).abs() / p.mass[i])
        .fold(0.0, f64::max);
    assert!(
        (total_rw - total_m).abs() <= 1e-12 * total_m,
        "Σ ρ W = {total_rw:.15e}, Σ m = {total_m:.15e}"
    );
    assert!(worst <= 1e-12, "worst particle |ρW − m|/m = {worst:e}");
    assert!(
        deficit <= 1e-12 * total_m / RHO,
        "unrepresented volume {deficit:e}"
    );
    // The motion did change the geometry (so the thickness really was re-derived).
    let changed = p
        .thickness
        .iter()
        .filter(|&&l| (l - 0.01).abs() > 1e-6 && (l - 0.02).abs() > 1e-6)
        .count();
    assert!(changed > p.len() / 2, "only {changed} thicknesses changed");
}
