//! `pour-codims`: the paper's Figure 3 scene (`assets/scenes/pour-sphere.toml`): sources
//! pour a shear-thinning, a shear-thickening and a Bingham fluid onto spheres while their
//! outlets narrow from a volume to a sheet to a filament. Checks: tets, triangles and
//! segments are each present at some frame; mass exact (Σ m = emitted, 1e-12 relative);
//! volume drift |Σ W_n − Σ m/ρ| / Σ m/ρ ≤ 0.5 % at every frame (the frames of `stats.jsonl`,
//! as the issue states it). The largest drift after any step is reported beside it: snaps
//! and landings make transients between frames that the volume correction removes within
//! some ten steps.
//!
//! The full case runs the scene as shipped; the quick one keeps the thinning source only,
//! with a coarser spacing and the outlet schedule compressed into 0.15 s.

use super::CaseResult;
use crate::scene::Scene;

/// The scene file.
pub const POUR_SCENE: &str = include_str!("../../../assets/scenes/pour-sphere.toml");

/// Per-frame figures of a pour run.
#[derive(Clone, Debug, Default)]
pub struct PourRun {
    /// (time, tets, triangles, segments, points) per frame.
    pub counts: Vec<(f64, usize, usize, usize, usize)>,
    /// Largest relative mass error.
    pub mass_error: f64,
    /// Largest relative volume drift at a frame (what the case checks).
    pub volume_drift: f64,
    /// Largest relative volume drift after any step (reported: transients between frames).
    pub volume_drift_steps: f64,
    /// Remeshing seconds / step seconds.
    pub remesh_share: f64,
    /// Steps.
    pub steps: u64,
}

/// The pour scene as shipped, or (`quick`) reduced to the thinning source with a coarser
/// spacing and the outlet schedule compressed into 0.15 s.
pub fn pour_scene(quick: bool) -> Result<Scene, String> {
    let mut scene =
        Scene::parse(POUR_SCENE, "assets/scenes/pour-sphere.toml").map_err(|e| e.to_string())?;
    if quick {
        scene.sources.truncate(1);
        let s = &mut scene.sources[0];
        s.spacing = 0.003;
        s.stop = 0.12;
        s.outlet[1].time = 0.04;
        s.outlet[2].time = 0.08;
        scene.simulation.duration = 0.15;
        scene.simulation.frame_interval = 0.01;
    }
    Ok(scene)
}

/// Runs the pour scene (`quick` = reduced) to its end.
pub fn run_pour(quick: bool) -> Result<PourRun, String> {
    let mut scene = pour_scene(quick)?;
    let mut sim = scene.build().map_err(|e| e.to_string())?;
    let mut run = PourRun::default();
    let (duration, interval) = (scene.simulation.duration, scene.simulation.frame_interval);
    let n_frames = (duration / interval - 1e-9).ceil() as usize;
    let (mut remesh_s, mut total_s) = (0.0, 0.0);
    for frame in 1..=n_frames {
        let t_frame = (frame as f64 * interval).min(duration);
        while sim.time < t_frame * (1.0 - 1e-12) {
            sim.step(t_frame - sim.time).map_err(|e| e.to_string())?;
            let volume = sim.volume().map_err(|e| e.to_string())?;
            let p = &sim.complex.particles;
            let mass_volume: f64 = p.mass.iter().zip(&p.density).map(|(m, r)| m / r).sum();
            if mass_volume > 0.0 {
                run.volume_drift_steps = run
                    .volume_drift_steps
                    .max((volume - mass_volume).abs() / mass_volume);
            }
        }
        let volume = sim.volume().map_err(|e| e.to_string())?;
        let p = &sim.complex.particles;
        let mass_volume: f64 = p.mass.iter().zip(&p.density).map(|(m, r)| m / r).sum();
        let expect = sim.initial_mass + sim.emitted_mass;
        if expect > 0.0 {
            run.mass_error = run.mass_error.max((p.total_mass() - expect).abs() / expect);
            run.volume_drift = run
                .volume_drift
                .max((volume - mass_volume).abs() / mass_volume);
        }
        let (_, nt, nf, ns, np) = sim.complex.counts(&sim.topology().incidence);
        run.counts.push((sim.time, nt, nf, ns, np));
        let times = std::mem::take(&mut sim.stage_times);
        remesh_s += times
            .entries
            .iter()
            .filter(|e| e.0 == "remesh")
            .map(|e| e.1)
            .sum::<f64>();
        total_s += times.total();
    }
    run.remesh_share = if total_s > 0.0 {
        remesh_s / total_s
    } else {
        0.0
    };
    run.steps = sim.step_index;
    Ok(run)
}

/// The `pour-codims` case.
pub fn case(quick: bool) -> Vec<CaseResult> {
    match run_pour(quick) {
        Ok(run) => {
            let any = |k: usize| {
                run.counts.iter().any(|c| match k {
                    0 => c.1 > 0,
                    1 => c.2 > 0,
                    _ => c.3 > 0,
                })
            };
            let max = |f: fn(&(f64, usize, usize, usize, usize)) -> usize| {
                run.counts.iter().map(f).max().unwrap_or(0)
            };
            let detail = format!(
                "{} frames, {} steps; most tets {}, triangles {}, segments {}, points {}; mass \
                 error {:.1e}; volume drift {:.2e} at the frames (≤ 5e-3), {:.2e} after any \
                 step (reported); remeshing {:.1} % of step time",
                run.counts.len(),
                run.steps,
                max(|c| c.1),
                max(|c| c.2),
                max(|c| c.3),
                max(|c| c.4),
                run.mass_error,
                run.volume_drift,
                run.volume_drift_steps,
                100.0 * run.remesh_share
            );
            let all = any(0) && any(1) && any(2) && run.mass_error <= 1e-12;
            vec![CaseResult::new(
                "pour-codims",
                if all { run.volume_drift } else { f64::INFINITY },
                5e-3,
                detail,
            )]
        }
        Err(e) => vec![CaseResult::failed("pour-codims", 5e-3, e)],
    }
}
