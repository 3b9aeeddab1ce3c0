//! `remesh-invariants`: property tests of the remesher on random complexes under random
//! smooth velocity fields, checked after *every* operation of every pass.
//!
//! Each run builds a random complex from a seed ([`SplitMix`]): tet balls and blocks
//! (sometimes two blocks a sliver apart, so their faces snap together), free sheets (sometimes
//! a second copy stacked a sliver above, so the two merge), filaments (one end a sliver off a
//! tet or sheet vertex, some thick enough to turn into droplets) and droplets (most a sliver
//! off a surface vertex), each piece with its own density, material and meshing length scale
//! (coarser and finer than its lattice, so splits and collapses both happen). Particle
//! velocities come from a second smooth field plus a uniform drift, so momentum is
//! non-trivial. Each step advects the positions by RK4 in a strong divergence-free
//! [`SmoothField`] and runs one [`remesh_observed`] pass. After every operation:
//! - structure and incidence ([`check_editor`]): no duplicate, degenerate or inverted element,
//!   maximality, per-particle incidence equal to the live elements, one lineage entry per
//!   particle slot;
//! - Σ m against the start of the pass, 1e-12 relative;
//! - Σ m v against the start of the pass, 1e-12 relative to Σ m|v| (every operation conserves
//!   momentum: split, collapse and snap move mass through the mutation path; flips,
//!   transitions and cleanup must leave the particles bit for bit as they were, which is
//!   checked too).
//!
//! After every pass: the complex is valid, the report's counts equal the operations observed,
//! and the lineage has one entry per particle, `Mixed` weights positive, increasing indices
//! below the old particle count, summing to 1 (1e-12), and attributing to every old particle
//! exactly its mass (Σ_new m_new w_new,old = m_old). Then the thickness update runs (as the
//! simulator's step would) and Σ ρ_n W_n is compared with Σ m_n: on complexes of sheets,
//! filaments and droplets only, where every particle's W_n is set by the thickness solve, to
//! 1e-9 relative; on mixed complexes (whose pure-tet particles have a W_n fixed by geometry)
//! the figure is reported, and the part over particles without tets is checked to 1e-9.

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use glam::DVec3;

use super::CaseResult;
use super::smooth_field::{SmoothField, SplitMix};
use crate::complex::mutation::{Lineage, Parents};
use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, ControlVolumes, DofMap, Incidence};
use crate::mesh::editor::MeshEditor;
use crate::mesh::invariants::{check_complex, check_editor};
use crate::mesh::{RemeshReport, RemeshSettings, Surroundings, remesh_observed};
use crate::scene::build::{ShapeAttributes, add_filament, add_sheet, add_tet_ball, add_tet_block};

/// Tolerance on the relative change of Σ m over a pass.
const MASS_TOL: f64 = 1e-12;
/// Tolerance on |ΔΣ m v| / Σ m|v| over a pass.
const MOMENTUM_TOL: f64 = 1e-12;
/// Tolerance on |Σ ρW − Σ m| / Σ m after the thickness update (codimensional particles).
const RHO_W_TOL: f64 = 1e-9;
/// Tolerance on the lineage weight sums and the mass each old particle is attributed.
const LINEAGE_TOL: f64 = 1e-12;
/// Faults listed in full in the detail text (the rest are counted).
const FAULTS_SHOWN: usize = 6;

/// Operations that must not touch any particle. (A flip moves no particle but shifts
/// control volume between its five vertices, so it moves mass among them to keep their
/// densities: it is checked for unchanged positions only, and for exact mass and momentum
/// like every operation.)
const PARTICLE_FREE: [&str; 5] = [
    "flatten tet",
    "thin triangle",
    "cleanup",
    "rupture triangle",
    "rupture segment",
];

/// A vertex near which snapping partners are placed: position, outward direction, length
/// scale and thickness of its piece.
#[derive(Clone, Copy)]
struct Anchor {
    x: DVec3,
    dir: DVec3,
    h: f64,
    thickness: f64,
}

fn pick(rng: &mut SplitMix, n: u64) -> u64 {
    rng.next_u64() % n
}

fn attributes(rng: &mut SplitMix, h: f64) -> ShapeAttributes {
    ShapeAttributes {
        material: pick(rng, 4) as u16,
        density: rng.range(800.0, 1300.0),
        velocity: DVec3::ZERO,
        temperature: rng.range(0.0, 1.0),
        length_scale: h,
    }
}

/// A unit vector orthogonal to `u`.
fn orthogonal(rng: &mut SplitMix, u: DVec3) -> DVec3 {
    loop {
        let w = rng.unit();
        let v = w - u * u.dot(w);
        if v.length() > 0.3 {
            return v.normalize();
        }
    }
}

/// Boundary anchors of the particles `first..` of a tet piece: the extreme vertices along
/// random directions (on the convex hull, so on the boundary).
fn tet_anchors(c: &Complex, first: usize, h: f64, rng: &mut SplitMix, out: &mut Vec<Anchor>) {
    let xs = &c.particles.x[first..];
    let centre = xs.iter().copied().sum::<DVec3>() / xs.len() as f64;
    for _ in 0..3 {
        let d = rng.unit();
        let x = xs
            .iter()
            .copied()
            .max_by(|a, b| a.dot(d).total_cmp(&b.dot(d)))
            .expect("a tet piece has particles");
        let dir = (x - centre).try_normalize().unwrap_or(d);
        out.push(Anchor {
            x,
            dir,
            h,
            thickness: 0.0,
        });
    }
}

/// A random complex (see the module documentation); `tets` = include tet pieces.
fn random_complex(seed: u64, tets: bool) -> (Complex, RemeshSettings) {
    let mut rng = SplitMix::new(seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x5EED);
    let mut c = Complex::default();
    let mut anchors: Vec<Anchor> = Vec::new();
    let mut settings = RemeshSettings::default();

    if tets {
        let pieces = 1 + pick(&mut rng, 2) as usize;
        for k in 0..pieces {
            let centre = DVec3::new(-0.045 + 0.09 * k as f64, 0.0, 0.0)
                + DVec3::new(
                    rng.range(-0.005, 0.005),
                    rng.range(-0.01, 0.01),
                    rng.range(-0.01, 0.01),
                );
            let first = c.particles.len();
            if pick(&mut rng, 2) == 0 {
                let radius = rng.range(0.02, 0.03);
                let cells = 4 + pick(&mut rng, 3) as usize;
                let h = 2.0 * radius / cells as f64 * rng.range(0.45, 2.0);
                add_tet_ball(&mut c, centre, radius, cells, attributes(&mut rng, h));
                tet_anchors(&c, first, h, &mut rng, &mut anchors);
            } else {
                let cells = [0; 3].map(|_| 3 + pick(&mut rng, 2) as usize);
                let size = DVec3::new(
                    rng.range(0.025, 0.04),
                    rng.range(0.025, 0.04),
                    rng.range(0.025, 0.04),
                );
                let cell = size.x / cells[0] as f64;
                let h = cell * rng.range(0.45, 2.0);
                let a = attributes(&mut rng, h);
                let lo = centre - 0.5 * size;
                add_tet_block(&mut c, lo, lo + size, cells, [false; 3], a, &|_| true);
                tet_anchors(&c, first, h, &mut rng, &mut anchors);
                if pick(&mut rng, 2) == 0 {
                    // A twin block a sliver beyond the +x face, with the same lattice on
                    // that face: its face vertices snap onto the first block's.
                    let gap = 0.12 * h;
                    let lo2 = lo + DVec3::new(size.x + gap, 0.0, 0.0);
                    let a2 = attributes(&mut rng, h);
                    let first2 = c.particles.len();
                    add_tet_block(&mut c, lo2, lo2 + size, cells, [false; 3], a2, &|_| true);
                    tet_anchors(&c, first2, h, &mut rng, &mut anchors);
                }
            }
        }
    }

    let mut thinnest = f64::INFINITY;
    let sheets = if tets { 1 } else { 2 } + pick(&mut rng, 2) as usize;
    for _ in 0..sheets {
        let origin = DVec3::new(
            rng.range(-0.06, 0.03),
            rng.range(-0.06, 0.03),
            if tets {
                rng.range(0.035, 0.06)
            } else {
                rng.range(-0.05, 0.05)
            },
        );
        let u = rng.unit();
        let v = orthogonal(&mut rng, u);
        let (su, sv) = (rng.range(0.03, 0.06), rng.range(0.03, 0.06));
        let cells = [
            3 + pick(&mut rng, 7) as usize,
            3 + pick(&mut rng, 7) as usize,
        ];
        let edge = (su / cells[0] as f64).max(sv / cells[1] as f64);
        let h = edge * rng.range(0.45, 2.0);
        let thickness = edge * rng.range(0.03, 0.15);
        let first = c.particles.len();
        add_sheet(
            &mut c,
            origin,
            u * su,
            v * sv,
            cells,
            [false; 2],
            thickness,
            attributes(&mut rng, h),
        );
        let normal = u.cross(v);
        for _ in 0..3 {
            let k = first + pick(&mut rng, (c.particles.len() - first) as u64) as usize;
            let side = if pick(&mut rng, 2) == 0 { 1.0 } else { -1.0 };
            anchors.push(Anchor {
                x: c.particles.x[k],
                dir: normal * side,
                h,
                thickness,
            });
        }
        if pick(&mut rng, 3) == 0 {
            // A stacked copy a sliver above: the two sheets snap into one.
            let lift = normal * (0.12 * h);
            let a = attributes(&mut rng, h);
            add_sheet(
                &mut c,
                origin + lift,
                u * su,
                v * sv,
                cells,
                [false; 2],
                thickness,
                a,
            );
        }
        thinnest = thinnest.min(thickness);
    }

    if pick(&mut rng, 2) == 0 {
        // The thinnest sheet tears where it is stretched.
        settings.rupture_thickness = 0.85 * thinnest;
    }

    let filaments = 1 + pick(&mut rng, 2) as usize + usize::from(!tets);
    for _ in 0..filaments {
        let anchored = !anchors.is_empty() && pick(&mut rng, 3) != 0;
        let (start, dir, h) = if anchored {
            let a = anchors[pick(&mut rng, anchors.len() as u64) as usize];
            (a.x + a.dir * (0.12 * a.h), a.dir, a.h)
        } else {
            let x = DVec3::new(
                rng.range(-0.05, 0.05),
                rng.range(-0.05, 0.05),
                rng.range(-0.05, 0.05),
            );
            (x, rng.unit(), 0.0)
        };
        let bend = orthogonal(&mut rng, dir);
        let (l1, l2) = (rng.range(0.015, 0.035), rng.range(0.01, 0.03));
        let mid = start + dir * l1;
        let points = [
            start,
            mid,
            mid + (dir + bend * rng.range(-1.0, 1.0)).normalize() * l2,
        ];
        let total = l1 + l2;
        let ratio = rng.range(0.45, 2.0);
        let (cells, h) = if anchored {
            (((total / (h * ratio)).round() as usize).clamp(2, 14), h)
        } else {
            let cells = 4 + pick(&mut rng, 8) as usize;
            (cells, total / cells as f64 * ratio)
        };
        let seg = total / cells as f64;
        let diameter = if pick(&mut rng, 4) == 0 {
            // Thicker than long: its segments become droplets.
            seg * rng.range(1.1, 1.6)
        } else {
            seg * rng.range(0.05, 0.3)
        };
        let a = attributes(&mut rng, h);
        add_filament(&mut c, &points, cells, diameter, false, a);
        if pick(&mut rng, 4) == 0 {
            settings.rupture_diameter = settings.rupture_diameter.max(0.3 * diameter);
        }
    }

    let droplets = 2 + pick(&mut rng, 4) as usize;
    for _ in 0..droplets {
        let (x, h, thickness) = if !anchors.is_empty() && pick(&mut rng, 10) < 7 {
            let a = anchors[pick(&mut rng, anchors.len() as u64) as usize];
            (a.x + a.dir * (rng.range(0.05, 0.2) * a.h), a.h, a.thickness)
        } else {
            let x = DVec3::new(
                rng.range(-0.08, 0.08),
                rng.range(-0.08, 0.08),
                rng.range(-0.08, 0.08),
            );
            (x, rng.range(0.005, 0.015), 0.0)
        };
        let density = rng.range(800.0, 1300.0);
        let r = 0.2 * h;
        let mass = density * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let material = pick(&mut rng, 4) as u16;
        c.particles
            .push(x, DVec3::ZERO, mass, density, thickness, 0.5, h, material);
    }

    // Velocities: a smooth field plus a uniform drift.
    let vf = SmoothField::new(seed ^ 0x0DDB_A110, 4, 0.06, 0.5, 0.0);
    let drift = rng.unit() * rng.range(0.1, 0.5);
    for (v, &x) in c.particles.v.iter_mut().zip(&c.particles.x) {
        *v = drift + vf.velocity(x, 0.0);
    }
    (c, settings)
}

/// Per-operation-kind figures.
#[derive(Clone, Copy, Debug, Default)]
struct OpStat {
    count: usize,
    /// Largest |ΔΣm| / Σm of one operation.
    mass: f64,
    /// Largest |ΔΣmv| / Σm|v| of one operation.
    momentum: f64,
}

/// Everything one group of runs measured.
#[derive(Clone, Debug, Default)]
struct Stats {
    runs: usize,
    passes: usize,
    checks: usize,
    ops: BTreeMap<&'static str, OpStat>,
    report: RemeshReport,
    faults: Vec<String>,
    fault_count: usize,
    /// Largest |Σm − Σm_pass start| / Σm_pass start after any operation.
    mass: f64,
    /// Largest |Σmv − Σmv_pass start| / Σm|v| after any operation.
    momentum: f64,
    /// Largest |Σm_end − Σm_start| / Σm_start over whole runs.
    mass_run: f64,
    /// Largest |Σ w − 1| of a `Mixed` lineage entry.
    lineage_weights: f64,
    /// Largest |Σ_new m_new w − m_old| / m_old.
    lineage_mass: f64,
    /// Largest |Σ ρW − Σm| / Σm after the thickness update, all particles.
    rho_w: f64,
    /// The same over particles without tets.
    rho_w_codim: f64,
    /// Largest |ΔΣ ρW| / Σm over a pass itself (thickness as carried, before the update).
    rho_w_pass: f64,
    /// Largest volume the thickness update could not represent, relative to Σ m/ρ.
    deficit: f64,
    /// Steps whose advection had to be shortened to keep every tet positive.
    shortened: usize,
    /// Steps skipped because no shortened advection kept the complex valid.
    skipped: usize,
    particles_max: usize,
    /// Final (tets, triangles, segments, points) summed over runs.
    counts: (usize, usize, usize, usize),
}

impl Stats {
    fn fault(&mut self, f: String) {
        self.fault_count += 1;
        if self.faults.len() < FAULTS_SHOWN {
            self.faults.push(f);
        }
    }
}

/// Σ ρ_n W_n (kg) with the thickness as it stands (no update).
fn rho_w_sum(c: &Complex) -> Result<f64, String> {
    let inc = Incidence::new(c);
    let geo = ElementGeometry::new(c).map_err(|e| e.to_string())?;
    let dofs = DofMap::new(c, &inc);
    let cv = ControlVolumes::new(c, &inc, &geo, &dofs);
    Ok(c.particles
        .density
        .iter()
        .zip(&cv.w)
        .map(|(r, w)| r * w)
        .sum())
}

/// Σ ρ_n W_n before the thickness update (kg), then against Σ m_n after it (which it applies
/// to `c`): (Σ ρW before, all after, particles without tets after, unrepresented volume /
/// Σ m/ρ).
fn rho_w_errors(c: &mut Complex) -> Result<(f64, f64, f64, f64), String> {
    let inc = Incidence::new(c);
    let geo = ElementGeometry::new(c).map_err(|e| e.to_string())?;
    let dofs = DofMap::new(c, &inc);
    let mut cv = ControlVolumes::new(c, &inc, &geo, &dofs);
    let sums = |c: &Complex, cv: &ControlVolumes, codim_only: bool| {
        let p = &c.particles;
        let (mut rw, mut m) = (0.0, 0.0);
        for i in 0..p.len() {
            if codim_only && !inc.tets(i).is_empty() {
                continue;
            }
            rw += p.density[i] * cv.w[i];
            m += p.mass[i];
        }
        if m > 0.0 { (rw - m).abs() / m } else { 0.0 }
    };
    let before: f64 = c
        .particles
        .density
        .iter()
        .zip(&cv.w)
        .map(|(r, w)| r * w)
        .sum();
    let deficit = cv.update_thickness(c, &inc, &geo, &dofs, 0.0);
    let volume: f64 = (0..c.particles.len())
        .map(|i| c.particles.mass[i] / c.particles.density[i])
        .sum();
    Ok((
        before,
        sums(c, &cv, false),
        sums(c, &cv, true),
        deficit / volume,
    ))
}

/// Checks the lineage of one pass; returns (largest |Σw − 1|, largest relative error of the
/// mass attributed to an old particle).
fn check_lineage(lin: &Lineage, old_mass: &[f64], new_mass: &[f64]) -> Result<(f64, f64), String> {
    let n_old = old_mass.len();
    if lin.parents.len() != new_mass.len() {
        return Err(format!(
            "lineage has {} entries for {} particles",
            lin.parents.len(),
            new_mass.len()
        ));
    }
    let mut attributed = vec![0.0; n_old];
    let mut weight_err: f64 = 0.0;
    for (i, p) in lin.parents.iter().enumerate() {
        match p {
            Parents::Itself(k) => {
                if *k as usize >= n_old {
                    return Err(format!("particle {i}: parent {k} ≥ old count {n_old}"));
                }
                attributed[*k as usize] += new_mass[i];
            }
            Parents::Mixed(v) => {
                if v.len() < 2 {
                    return Err(format!("particle {i}: Mixed with {} parents", v.len()));
                }
                let mut sum = 0.0;
                for (n, &(k, w)) in v.iter().enumerate() {
                    if k as usize >= n_old {
                        return Err(format!("particle {i}: parent {k} ≥ old count {n_old}"));
                    }
                    if n > 0 && v[n - 1].0 >= k {
                        return Err(format!("particle {i}: parent indices not increasing {v:?}"));
                    }
                    if !(w > 0.0 && w.is_finite()) {
                        return Err(format!("particle {i}: weight {w} of parent {k}"));
                    }
                    sum += w;
                    attributed[k as usize] += new_mass[i] * w;
                }
                weight_err = weight_err.max((sum - 1.0).abs());
            }
        }
    }
    let mass_err = attributed
        .iter()
        .zip(old_mass)
        .map(|(&a, &m)| (a - m).abs() / m)
        .fold(0.0, f64::max);
    Ok((weight_err, mass_err))
}

/// One run: a random complex from `seed`, `steps` advect-and-remesh steps.
fn run(seed: u64, tets: bool, steps: usize, speed: f64, st: &mut Stats) {
    let (mut c, settings) = random_complex(seed, tets);
    let tag = |step: usize| {
        format!(
            "seed {seed} ({}) step {step}",
            if tets { "mixed" } else { "codim" }
        )
    };
    st.runs += 1;
    if let Err(e) = check_complex(&c) {
        st.fault(format!("{}: initial complex invalid: {e}", tag(0)));
        return;
    }
    // Start from the thickness the simulator would measure.
    if let Err(e) = rho_w_errors(&mut c) {
        st.fault(format!("{}: initial measurement: {e}", tag(0)));
        return;
    }
    let mass_start = c.particles.total_mass();
    // The flow: wavelength 8 cm, velocity gradients up to about 80 speed per metre, so
    // some 40 % strain per 10 ms step at 0.5 m/s; it reverses every 8 steps.
    let dt = 0.01;
    let field = SmoothField::new(
        seed ^ 0xF10A,
        6,
        0.08,
        speed,
        std::f64::consts::PI / (8.0 * dt),
    );
    let mut t = 0.0;
    for step in 0..steps {
        // Advect (3 RK4 substeps); halve the step while that would invert a tet, since an
        // invalid advected state is the test's doing, not the remesher's.
        let mut advected = None;
        let mut h = dt;
        for attempt in 0..5 {
            let mut next = c.clone();
            let sub = h / 3.0;
            for x in next.particles.x.iter_mut() {
                for k in 0..3 {
                    *x = field.advect(*x, t + k as f64 * sub, sub);
                }
            }
            if check_complex(&next).is_ok() {
                if attempt > 0 {
                    st.shortened += 1;
                }
                advected = Some(next);
                break;
            }
            h *= 0.5;
        }
        let Some(next) = advected else {
            st.skipped += 1;
            return;
        };
        t += h;
        c = next;

        let p = &c.particles;
        let m0 = p.total_mass();
        let q0 = p.momentum();
        let scale: f64 = p.mass.iter().zip(&p.v).map(|(&m, v)| m * v.length()).sum();
        let old_mass = p.mass.clone();
        let rho_w_start = match rho_w_sum(&c) {
            Ok(v) => v,
            Err(e) => {
                st.fault(format!("{}: advected state: {e}", tag(step)));
                return;
            }
        };
        let mut prev = (m0, q0, p.x.clone(), p.v.clone(), p.mass.clone());
        let mut observed: BTreeMap<&'static str, OpStat> = BTreeMap::new();
        let mut faults: Vec<String> = Vec::new();
        let (mut worst_m, mut worst_q, mut checks) = (0.0f64, 0.0f64, 0usize);
        let mut after = |ed: &MeshEditor, op: &'static str| {
            let p = &ed.complex.particles;
            let (m, q) = (p.total_mass(), p.momentum());
            let s = observed.entry(op).or_default();
            s.count += 1;
            s.mass = s.mass.max((m - prev.0).abs() / m0);
            s.momentum = s.momentum.max((q - prev.1).length() / scale);
            worst_m = worst_m.max((m - m0).abs() / m0);
            worst_q = worst_q.max((q - q0).length() / scale);
            checks += 1;
            let at = |what: String| format!("{} after {op} #{}: {what}", tag(step), s.count);
            if let Err(e) = check_editor(ed) {
                faults.push(at(e));
            }
            if ed.lineage.parents.len() != ed.len() {
                faults.push(at(format!(
                    "{} lineage entries for {} particle slots",
                    ed.lineage.parents.len(),
                    ed.len()
                )));
            }
            if PARTICLE_FREE.contains(&op) && (p.x != prev.2 || p.v != prev.3 || p.mass != prev.4) {
                faults.push(at("the operation changed particles".to_string()));
            }
            if op == "flip" && p.x != prev.2 {
                faults.push(at("the flip moved particles".to_string()));
            }
            prev = (m, q, p.x.clone(), p.v.clone(), p.mass.clone());
        };
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            remesh_observed(c, &settings, Surroundings::Free, &mut after)
        }));
        st.checks += checks;
        st.mass = st.mass.max(worst_m);
        st.momentum = st.momentum.max(worst_q);
        for (op, s) in &observed {
            let e = st.ops.entry(op).or_default();
            e.count += s.count;
            e.mass = e.mass.max(s.mass);
            e.momentum = e.momentum.max(s.momentum);
        }
        let stop = !faults.is_empty();
        for f in faults {
            st.fault(f);
        }
        let (next, lineage, rep) = match outcome {
            Ok(r) => r,
            Err(e) => {
                let msg = e
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                st.fault(format!("{}: the remesher panicked: {msg}", tag(step)));
                return;
            }
        };
        c = next;
        st.passes += 1;
        st.report += rep;
        let n = |op: &str| observed.get(op).map_or(0, |s| s.count);
        let expected = [
            ("split", rep.splits, n("split")),
            (
                "collapse",
                rep.collapses,
                n("collapse") + n("quality collapse"),
            ),
            ("snap", rep.snaps, n("snap")),
            ("flip", rep.flips, n("flip")),
            ("flatten tet", rep.tets_flattened, n("flatten tet")),
            (
                "remove surface sliver",
                rep.slivers_removed,
                n("remove surface sliver"),
            ),
            ("thin triangle", rep.triangles_thinned, n("thin triangle")),
            ("droplet", rep.droplets, n("droplet")),
            (
                "rupture triangle",
                rep.triangles_ruptured,
                n("rupture triangle"),
            ),
            (
                "rupture segment",
                rep.segments_ruptured,
                n("rupture segment"),
            ),
        ];
        for (op, reported, seen) in expected {
            if reported != seen {
                st.fault(format!(
                    "{}: report counts {reported} {op} but {seen} were observed",
                    tag(step)
                ));
            }
        }
        if let Err(e) = check_complex(&c) {
            st.fault(format!("{}: final complex: {e}", tag(step)));
            return;
        }
        match check_lineage(&lineage, &old_mass, &c.particles.mass) {
            Ok((w, m)) => {
                st.lineage_weights = st.lineage_weights.max(w);
                st.lineage_mass = st.lineage_mass.max(m);
            }
            Err(e) => st.fault(format!("{}: lineage: {e}", tag(step))),
        }
        match rho_w_errors(&mut c) {
            Ok((before, all, codim, deficit)) => {
                st.rho_w_pass = st.rho_w_pass.max((before - rho_w_start).abs() / m0);
                st.rho_w = st.rho_w.max(all);
                st.rho_w_codim = st.rho_w_codim.max(codim);
                st.deficit = st.deficit.max(deficit);
            }
            Err(e) => {
                st.fault(format!("{}: measurement: {e}", tag(step)));
                return;
            }
        }
        st.particles_max = st.particles_max.max(c.particles.len());
        if stop {
            return;
        }
    }
    st.mass_run = st
        .mass_run
        .max((c.particles.total_mass() - mass_start).abs() / mass_start);
    let inc = Incidence::new(&c);
    let (_, nt, nf, ns, np) = c.counts(&inc);
    st.counts.0 += nt;
    st.counts.1 += nf;
    st.counts.2 += ns;
    st.counts.3 += np;
}

fn ops_text(st: &Stats) -> String {
    let r = &st.report;
    format!(
        "{} splits, {} collapses, {} snaps, {} flips, {} tets flattened, {} surface slivers \
         removed, {} triangles thinned, {} droplets, {} triangles ruptured, {} segments ruptured, {} cleaned",
        r.splits,
        r.collapses,
        r.snaps,
        r.flips,
        r.tets_flattened,
        r.slivers_removed,
        r.triangles_thinned,
        r.droplets,
        r.triangles_ruptured,
        r.segments_ruptured,
        r.cleaned
    )
}

fn per_op_text(st: &Stats) -> String {
    st.ops
        .iter()
        .map(|(op, s)| {
            format!(
                "{op} ×{}: mass {:.1e}, momentum {:.1e}",
                s.count, s.mass, s.momentum
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn group_text(name: &str, st: &Stats, seeds: &[u64], steps: usize) -> String {
    format!(
        "{name}: {} runs (seeds {seeds:?}) × {steps} steps, {} passes, {} operations checked, \
         up to {} particles, final tets/tris/segs/points {}/{}/{}/{}, {} steps with shortened \
         advection, {} skipped; ops {}",
        st.runs,
        st.passes,
        st.checks,
        st.particles_max,
        st.counts.0,
        st.counts.1,
        st.counts.2,
        st.counts.3,
        st.shortened,
        st.skipped,
        ops_text(st)
    )
}

/// The `remesh-invariants` case: quick = 6 mixed and 6 codimensional seeds × 8 steps in a
/// flow of peak speed 0.6 m/s; full = 24 + 24 seeds × 16 steps at 1 m/s.
pub fn case(quick: bool) -> Vec<CaseResult> {
    let start = Instant::now();
    let (n_seeds, steps, speed) = if quick { (6u64, 8, 0.6) } else { (24, 16, 1.0) };
    let mixed_seeds: Vec<u64> = (1..=n_seeds).collect();
    let codim_seeds: Vec<u64> = (1001..1001 + n_seeds).collect();
    let mut mixed = Stats::default();
    for &s in &mixed_seeds {
        run(s, true, steps, speed, &mut mixed);
    }
    let mut codim = Stats::default();
    for &s in &codim_seeds {
        run(s, false, steps, speed, &mut codim);
    }
    let secs = start.elapsed().as_secs_f64();

    let mut both = mixed.clone();
    both.report += codim.report;
    let faults = mixed.fault_count + codim.fault_count;
    let mut coverage = Vec::new();
    for (op, n) in [
        ("splits", both.report.splits),
        ("collapses", both.report.collapses),
        ("snaps", both.report.snaps),
    ] {
        if n == 0 {
            coverage.push(op);
        }
    }
    let lineage_ok = mixed.lineage_weights.max(codim.lineage_weights) <= LINEAGE_TOL
        && mixed.lineage_mass.max(codim.lineage_mass) <= LINEAGE_TOL;
    let structure_error = (faults + coverage.len() + usize::from(!lineage_ok)) as f64;
    let fault_list: Vec<String> = mixed.faults.iter().chain(&codim.faults).cloned().collect();
    let structure = CaseResult::new(
        "remesh-invariants-structure",
        structure_error,
        0.0,
        format!(
            "faults (structure, incidence, lineage, particles touched by a particle-free op, \
             report vs observed, panics): {faults}{}; lineage: max |Σw−1| {:.1e}, max \
             attributed-mass error {:.1e} (≤ {LINEAGE_TOL:.0e}); ops missing from the run: \
             {coverage:?} (splits, collapses and snaps must all occur); {}; {}; flow peak \
             speed {speed} m/s; {:.2} s",
            if fault_list.is_empty() {
                String::new()
            } else {
                format!(" [{}]", fault_list.join(" | "))
            },
            mixed.lineage_weights.max(codim.lineage_weights),
            mixed.lineage_mass.max(codim.lineage_mass),
            group_text("mixed", &mixed, &mixed_seeds, steps),
            group_text("codim", &codim, &codim_seeds, steps),
            secs
        ),
    );
    let mass = CaseResult::new(
        "remesh-invariants-mass",
        mixed.mass.max(codim.mass),
        MASS_TOL,
        format!(
            "max |Σm − Σm(pass start)|/Σm after any operation: mixed {:.2e}, codim {:.2e}; over \
             whole runs {:.2e}",
            mixed.mass,
            codim.mass,
            mixed.mass_run.max(codim.mass_run)
        ),
    );
    let momentum = CaseResult::new(
        "remesh-invariants-momentum",
        mixed.momentum.max(codim.momentum),
        MOMENTUM_TOL,
        format!(
            "max |Σmv − Σmv(pass start)|/Σm|v| after any operation: mixed {:.2e}, codim \
             {:.2e}; per operation (largest change one operation made) — mixed: {}; codim: {}",
            mixed.momentum,
            codim.momentum,
            per_op_text(&mixed),
            per_op_text(&codim)
        ),
    );
    let rho_w_error = codim.rho_w.max(mixed.rho_w_codim);
    let volume = CaseResult::new(
        "remesh-invariants-volume",
        rho_w_error,
        RHO_W_TOL,
        format!(
            "max |ΣρW − Σm|/Σm after the thickness update (λ ≥ 0) following each pass: \
             sheets+filaments+droplets complexes {:.2e}; mixed complexes, particles without \
             tets {:.2e} (both ≤ {RHO_W_TOL:.0e}); mixed complexes, all particles {:.2e} \
             (reported only: pure-tet W is fixed by geometry), unrepresented volume (tet share \
             above m/ρ) up to {:.2e} of Σm/ρ; change of ΣρW/Σm over a pass itself (thickness as \
             the remesher carried it, before the update; droplets and filaments snapped into \
             sheets or tets lose their own W until the update): codim {:.2e}, mixed {:.2e}",
            codim.rho_w,
            mixed.rho_w_codim,
            mixed.rho_w,
            mixed.deficit.max(codim.deficit),
            codim.rho_w_pass,
            mixed.rho_w_pass
        ),
    );
    vec![structure, mass, momentum, volume]
}
