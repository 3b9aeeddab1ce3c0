//! `remesh-soak`: a tet blob advected by a reversible random smooth flow and remeshed every
//! step for many steps. Checks after every step: the complex is valid
//! ([`crate::mesh::invariants::check_complex`]), mass is exact, no tet with a dihedral angle
//! under 1° survives; at the end the volume drift (Σ W_n after the thickness update against
//! the start) is within 0.1 %. Reports the tet quality distribution.

use glam::DVec3;

use super::CaseResult;
use super::smooth_field::SmoothField;
use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, ControlVolumes, DofMap, Incidence};
use crate::mesh::invariants::{TetQualityStats, check_complex, tet_quality_stats};
use crate::mesh::{RemeshReport, RemeshSettings, remesh};
use crate::scene::build::{ShapeAttributes, add_tet_ball};

/// Σ W_n after the thickness update (m³), as the simulator measures volume.
pub fn measured_volume(c: &mut Complex, min_thickness: f64) -> Result<f64, String> {
    let inc = Incidence::new(c);
    let geo = ElementGeometry::new(c).map_err(|e| e.to_string())?;
    let dofs = DofMap::new(c, &inc);
    let mut cv = ControlVolumes::new(c, &inc, &geo, &dofs);
    cv.update_thickness(c, &inc, &geo, &dofs, min_thickness);
    Ok(cv.total_volume())
}

/// What a soak run measured.
#[derive(Clone, Debug)]
pub struct SoakRun {
    /// Particles at the start.
    pub particles: usize,
    /// Steps completed.
    pub steps: usize,
    /// The first invalid state met, naming the step.
    pub fault: Option<String>,
    /// |V_end − V_0| / V_0.
    pub volume_drift: f64,
    /// Largest relative mass change seen.
    pub mass_error: f64,
    /// Smallest dihedral angle of any tet at the end of any step (degrees).
    pub worst_dihedral_deg: f64,
    /// Quality distribution at the end.
    pub quality: TetQualityStats,
    /// Operation totals over the run.
    pub ops: RemeshReport,
    /// Final (tets, triangles, segments, points).
    pub counts: (usize, usize, usize, usize),
}

/// The soak's start: a tet ball of radius 5 cm, `cells` lattice cells across, the reversible
/// random flow of `seed` (period 200 steps) and the step Δt.
pub fn soak_start(cells: usize, seed: u64) -> (Complex, SmoothField, f64) {
    let radius = 0.05;
    let h = 2.0 * radius / cells as f64;
    let mut c = Complex::default();
    let attr = ShapeAttributes {
        material: 0,
        density: 1000.0,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: crate::scene::spec::LATTICE_H * h,
    };
    add_tet_ball(&mut c, DVec3::ZERO, radius, cells, attr);
    let period_steps = 200.0;
    let omega = 1.0;
    let dt = 2.0 * std::f64::consts::PI / omega / period_steps;
    // Peak displacement speed/ω ≈ 0.6 R: strong stretching, bounded.
    let field = SmoothField::new(seed, 6, 2.0 * radius, 0.6 * radius * omega, omega);
    (c, field, dt)
}

/// Runs the soak: a ball of `cells` lattice cells across its diameter (radius 5 cm),
/// `steps` steps of RK4 advection in the reversible field (period 200 steps) plus one
/// remesh pass each.
pub fn run_soak(cells: usize, steps: usize, seed: u64) -> SoakRun {
    run_soak_reporting(cells, steps, seed, &mut |_, _| {})
}

/// [`run_soak`], calling `progress(step, run so far)` after every step (long runs print
/// their progress).
pub fn run_soak_reporting(
    cells: usize,
    steps: usize,
    seed: u64,
    progress: &mut dyn FnMut(usize, &SoakRun),
) -> SoakRun {
    let (mut c, field, dt) = soak_start(cells, seed);
    let particles = c.particles.len();
    let settings = RemeshSettings::default();
    let mass0 = c.particles.total_mass();
    let mut run = SoakRun {
        particles,
        steps: 0,
        fault: None,
        volume_drift: f64::INFINITY,
        mass_error: 0.0,
        worst_dihedral_deg: f64::INFINITY,
        quality: TetQualityStats::default(),
        ops: RemeshReport::default(),
        counts: (0, 0, 0, 0),
    };
    let v0 = match measured_volume(&mut c, 0.0) {
        Ok(v) => v,
        Err(e) => {
            run.fault = Some(format!("initial state: {e}"));
            return run;
        }
    };
    let mut t = 0.0;
    for step in 0..steps {
        for x in c.particles.x.iter_mut() {
            *x = field.advect(*x, t, dt);
        }
        t += dt;
        let (next, _lineage, rep) = remesh(c, &settings);
        c = next;
        run.ops += rep;
        if let Err(e) = check_complex(&c) {
            run.fault = Some(format!("step {step}: {e}"));
            return run;
        }
        let mass = c.particles.total_mass();
        run.mass_error = run.mass_error.max((mass - mass0).abs() / mass0);
        let q = tet_quality_stats(&c);
        if q.count > 0 {
            run.worst_dihedral_deg = run.worst_dihedral_deg.min(q.min_dihedral_deg);
        }
        run.steps = step + 1;
        progress(step + 1, &run);
    }
    match measured_volume(&mut c, 0.0) {
        Ok(v) => run.volume_drift = (v - v0).abs() / v0,
        Err(e) => run.fault = Some(format!("final state: {e}")),
    }
    run.quality = tet_quality_stats(&c);
    let inc = Incidence::new(&c);
    let (_, nt, nf, ns, np) = c.counts(&inc);
    run.counts = (nt, nf, ns, np);
    run
}

/// The `remesh-soak` case: full = 21.5k particles for 10,000 steps (about 1.5 hours on one
/// thread: 0.52 s a step at 160k–180k tets); quick = 1.3k for 200 (4 s).
pub fn case(quick: bool) -> Vec<CaseResult> {
    let (cells, steps) = if quick { (12, 200) } else { (33, 10_000) };
    let run = run_soak(cells, steps, 2015);
    let q = &run.quality;
    let detail = format!(
        "{} particles, {}/{} steps; volume drift {:.3e} (≤ 1e-3); mass error {:.1e}; worst \
         dihedral after any step {:.2}° (≥ 1°); final tets {} tris {} segs {} points {}; \
         final min dihedral {:.2}°, quality min {:.3} mean {:.3}, dihedral histogram \
         [0,1,5,10,20,30,40,50,60]° {:?}; ops: {} splits, {} collapses, {} snaps, {} flips, \
         {} tets flattened, {} surface slivers removed, {} triangles thinned{}",
        run.particles,
        run.steps,
        steps,
        run.volume_drift,
        run.mass_error,
        run.worst_dihedral_deg,
        run.counts.0,
        run.counts.1,
        run.counts.2,
        run.counts.3,
        q.min_dihedral_deg,
        q.min_quality,
        q.mean_quality,
        q.dihedral_histogram,
        run.ops.splits,
        run.ops.collapses,
        run.ops.snaps,
        run.ops.flips,
        run.ops.tets_flattened,
        run.ops.slivers_removed,
        run.ops.triangles_thinned,
        run.fault
            .as_ref()
            .map(|f| format!("; FAULT: {f}"))
            .unwrap_or_default()
    );
    let structural = run.fault.is_none()
        && run.steps == steps
        && run.mass_error <= 1e-12
        && run.worst_dihedral_deg >= 1.0;
    vec![
        CaseResult::new(
            "remesh-soak/structure",
            if structural { 0.0 } else { f64::INFINITY },
            0.0,
            detail.clone(),
        ),
        CaseResult::new(
            "remesh-soak/volume",
            run.volume_drift,
            1e-3,
            format!(
                "volume drift {:.3e} over {} steps",
                run.volume_drift, run.steps
            ),
        ),
    ]
}
