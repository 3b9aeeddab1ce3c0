//! `furrow simulate`: run a scene and write frames (VTK) and `stats.jsonl`.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result};
use furrow_core::output::lineage::lineage_json;
use furrow_core::output::{FrameStats, write_atomic, write_vtk};
use furrow_core::scene::Scene;
use furrow_core::scene::spec::DEMO_SCENE;

/// Runs the scene (or the embedded demo) into `out`.
pub fn run(
    scene: Option<&Path>,
    out: &Path,
    duration: Option<f64>,
    frames: bool,
    quiet: bool,
) -> Result<ExitCode> {
    let mut scene = match scene {
        Some(p) => Scene::load(p)?,
        None => Scene::parse(DEMO_SCENE, "<embedded demo scene assets/scenes/demo.toml>")?,
    };
    if let Some(d) = duration {
        if !(d > 0.0 && d.is_finite()) {
            anyhow::bail!("--duration must be a positive number of seconds, got {d}");
        }
        scene.simulation.duration = d;
    }
    let mut sim = scene.build()?;
    for w in &scene.warnings {
        eprintln!("furrow: warning: {}: {w}", scene.file);
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create output directory {}", out.display()))?;
    let duration = scene.simulation.duration;
    let interval = scene.simulation.frame_interval;
    let n_frames = (duration / interval - 1e-9).ceil() as usize;
    let mut lines = String::new();
    let tracks_lineage = sim.settings.remesh.is_some() || !sim.sources.is_empty();
    sim.track_lineage = tracks_lineage;
    let mut previous_particles = sim.complex.particles.len();
    let stats_path = out.join("stats.jsonl");
    let mut emit = |sim: &mut furrow_core::step::Simulation, frame: usize| -> Result<FrameStats> {
        let volume = sim.volume()?;
        let stats = FrameStats::collect(sim, frame, volume);
        lines.push_str(&serde_json::to_string(&stats)?);
        lines.push('\n');
        write_atomic(&stats_path, lines.as_bytes())
            .with_context(|| format!("cannot write {}", stats_path.display()))?;
        if frames {
            let p = out.join(format!("frame_{frame:05}.vtk"));
            write_vtk(sim, &p).with_context(|| format!("cannot write {}", p.display()))?;
        }
        let lineage = sim.take_lineage();
        if tracks_lineage && frame > 0 {
            let p = out.join(format!("parents_{frame:05}.json"));
            let text = lineage_json(frame, previous_particles, &lineage);
            write_atomic(&p, text.as_bytes())
                .with_context(|| format!("cannot write {}", p.display()))?;
        }
        previous_particles = sim.complex.particles.len();
        Ok(stats)
    };
    sim.evaluate_rheology()?;
    let first = emit(&mut sim, 0)?;
    if !quiet {
        eprintln!(
            "furrow: {} — {} particles, {} tets, {} triangles, {} segments; stages: {}",
            scene.file, first.particles, first.tets, first.triangles, first.segments, sim.plan
        );
    }
    for frame in 1..=n_frames {
        let t_frame = (frame as f64 * interval).min(duration);
        while sim.time < t_frame * (1.0 - 1e-12) {
            sim.step(t_frame - sim.time)?;
        }
        let s = emit(&mut sim, frame)?;
        if !quiet {
            eprintln!(
                "frame {frame:4}/{n_frames}  t = {:.4} s  steps {:6}  KE {:.3e} J  volume {:.6e} m³",
                s.time, s.steps, s.kinetic_energy, s.volume
            );
        }
    }
    if !quiet {
        eprintln!("furrow: wrote {} frames to {}", n_frames + 1, out.display());
    }
    Ok(ExitCode::SUCCESS)
}
