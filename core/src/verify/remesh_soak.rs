//! `remesh-soak`: a tet blob advected by a reversible random smooth flow and remeshed every
//! step for many steps. Checks after every step: the complex is valid
//! ([`crate::mesh::invariants::check_complex`]), mass is exact, no tet with a dihedral angle
//! under 1° survives; at the end the volume drift (Σ W_n after the thickness update against
//! the start) is within 0.1 %. Reports the tet quality distribution.
//!
//! The ball is meshed with one length-scale rule, [`SOAK_SURFACE_FACTOR`] on its free
//! surface: advection keeps the flow's volume only up to the flow's linear interpolation
//! across the surface (O(h²)), and the splits and collapses of each stretch and return leave
//! part of that error behind. With a uniform h the full soak drifted 1.14e-3 (the remeshing's
//! own change was a small part: about 5e-7 per operation kind with the give-back on).

use glam::DVec3;

use super::CaseResult;
use super::smooth_field::SmoothField;
use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, ControlVolumes, DofMap, Incidence};
use crate::mesh::invariants::{TetQualityStats, check_complex, tet_quality_stats};
use crate::mesh::length_scale::LengthScaleRules;
use crate::mesh::{RemeshReport, RemeshSettings, Surroundings, remesh};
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

/// What the soak checks after a step.
struct StepCheck {
    valid: Result<(), String>,
    mass: f64,
    min_dihedral_deg: Option<f64>,
}

impl StepCheck {
    fn of(c: &Complex) -> StepCheck {
        let valid = check_complex(c);
        let q = tet_quality_stats(c);
        StepCheck {
            valid,
            mass: c.particles.total_mass(),
            min_dihedral_deg: (q.count > 0).then_some(q.min_dihedral_deg),
        }
    }
}

/// The soak's meshing length-scale factor on the ball's free surface (interior 1). At 20
/// cells over 2,000 steps the drift was 2.7e-4 with 1 and 3.0e-5 with 0.7; at 33 cells it
/// costs 21 % more particles (40.5k against 33.5k at step 100) and 12 % more tets, and the
/// full soak drifted 6.64e-4 (1.14e-3 with 1).
pub const SOAK_SURFACE_FACTOR: f64 = 0.7;

/// The soak's length-scale rules for a ball of `cells` lattice cells across.
pub fn soak_rules(cells: usize) -> LengthScaleRules {
    LengthScaleRules {
        base: vec![soak_length_scale(cells)],
        codim_factor: [1.0; 4],
        near_solid_distance: 0.0,
        near_solid_factor: 1.0,
        surface_factor: SOAK_SURFACE_FACTOR,
    }
}

/// The soak ball's radius (m).
const SOAK_RADIUS: f64 = 0.05;

/// The base meshing length scale of a soak ball `cells` lattice cells across (m).
fn soak_length_scale(cells: usize) -> f64 {
    crate::scene::spec::LATTICE_H * (2.0 * SOAK_RADIUS / cells as f64)
}

/// The soak's start: a tet ball of radius 5 cm, `cells` lattice cells across, the reversible
/// random flow of `seed` (period 200 steps) and the step Δt.
pub fn soak_start(cells: usize, seed: u64) -> (Complex, SmoothField, f64) {
    let radius = SOAK_RADIUS;
    let mut c = Complex::default();
    let attr = ShapeAttributes {
        material: 0,
        density: 1000.0,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: soak_length_scale(cells),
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
/// `steps` steps of RK4 advection in the reversible field (period 200 steps), the length
/// scales set by [`soak_rules`], and one remesh pass each.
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
    let rules = soak_rules(cells);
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
    // The checks of step k (validity, mass, tet quality: a quarter of a step's time at 21k
    // particles) run on a second thread on a copy of the complex while step k + 1 advects
    // and remeshes; they read the copy only, so the trajectory and every figure are those
    // of the serial loop. A fault found at step k discards step k + 1 (whose remesh of an
    // invalid complex may even panic: that panic is caught and the fault reported).
    let mut t = 0.0;
    let faulted = std::thread::scope(|scope| {
        let mut pending: Option<(usize, std::thread::ScopedJoinHandle<'_, StepCheck>)> = None;
        for step in 0..=steps {
            let next = if step < steps {
                for x in c.particles.x.iter_mut() {
                    *x = field.advect(*x, t, dt);
                }
                t += dt;
                let inc = Incidence::new(&c);
                rules.apply(&mut c, &inc, &[], t);
                let taken = std::mem::take(&mut c);
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    remesh(taken, &settings, Surroundings::Free)
                }))
                .ok()
            } else {
                None
            };
            if let Some((k, handle)) = pending.take() {
                let check = handle.join().expect("the soak's check thread panicked");
                if let Err(e) = check.valid {
                    run.fault = Some(format!("step {k}: {e}"));
                    return true;
                }
                run.mass_error = run.mass_error.max((check.mass - mass0).abs() / mass0);
                if let Some(d) = check.min_dihedral_deg {
                    run.worst_dihedral_deg = run.worst_dihedral_deg.min(d);
                }
                run.steps = k + 1;
                progress(k + 1, &run);
            }
            if step == steps {
                break;
            }
            let Some((remeshed, _lineage, rep)) = next else {
                run.fault = Some(format!("step {step}: the remesh panicked"));
                return true;
            };
            c = remeshed;
            run.ops += rep;
            let copy = c.clone();
            pending = Some((step, scope.spawn(move || StepCheck::of(&copy))));
        }
        false
    });
    if faulted {
        return run;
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

/// The `remesh-soak` case: full = 21.5k particles for 10,000 steps (1 h 30 min on a 2-core
/// machine beside other work: about 0.45 s a step at 180k–200k tets, its checks on a second
/// thread); quick = 1.3k for 200 (5 s).
pub fn case(quick: bool) -> Vec<CaseResult> {
    let (cells, steps) = if quick { (12, 200) } else { (33, 10_000) };
    // The full run takes about an hour: say how far it is, on stderr, every 500 steps.
    let run = run_soak_reporting(cells, steps, 2015, &mut |k, r| {
        if !quick && k % 500 == 0 {
            eprintln!(
                "remesh-soak: step {k}/{steps}, worst dihedral so far {:.2}°, {} splits, {} \
                 collapses",
                r.worst_dihedral_deg, r.ops.splits, r.ops.collapses
            );
        }
    });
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
