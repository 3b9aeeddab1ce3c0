//! `furrow replay`: run a stroke file headlessly and write the paint's VTK frames, the
//! brush's fibers, parent records and `stats.jsonl` (as `furrow simulate` does for scenes).
//! Everything is checked before anything is written: a malformed stroke file exits non-zero
//! with the JSON path of the fault and leaves no output behind.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result};
use furrow_brushes::replay::{self, Replay, ReplayOptions, output};
use furrow_brushes::stroke::StrokeFile;
use furrow_core::output::lineage::lineage_json;
use furrow_core::output::{write_atomic, write_vtk};

/// The stroke file compiled into the binary (`assets/strokes/demo.json`).
pub const DEMO_STROKES: &str = include_str!("../../assets/strokes/demo.json");

/// What `furrow replay` was asked to do.
pub struct ReplayArgs<'a> {
    /// Stroke file; `None` = the embedded demo.
    pub strokes: Option<&'a Path>,
    /// Output directory of frames and stats.
    pub out: Option<&'a Path>,
    /// Write the final statistics alone to this file.
    pub stats: Option<&'a Path>,
    /// Write VTK frames (else statistics only).
    pub frames: bool,
    /// Paint spacing (m).
    pub spacing: Option<f64>,
    /// Stop at this time (s) instead of the file's end.
    pub duration: Option<f64>,
    /// Print nothing but errors.
    pub quiet: bool,
}

/// Runs the replay.
pub fn run(args: ReplayArgs) -> Result<ExitCode> {
    let mut options = ReplayOptions::default();
    if let Some(h) = args.spacing {
        if !(h > 0.0 && h.is_finite()) {
            anyhow::bail!("--spacing must be a positive length in metres, got {h}");
        }
        options.spacing = h;
    }
    let mut replay = match args.strokes {
        Some(p) => replay::load(p, options)?,
        None => {
            let name = "<embedded demo assets/strokes/demo.json>";
            let file = StrokeFile::parse(DEMO_STROKES, name)?;
            Replay::new(file, name, options)?
        }
    };
    let end = match args.duration {
        Some(d) if !(d > 0.0 && d.is_finite()) => {
            anyhow::bail!("--duration must be a positive number of seconds, got {d}")
        }
        Some(d) => d.min(replay.duration()),
        None => replay.duration(),
    };
    let out = args.out;
    if let Some(out) = out {
        std::fs::create_dir_all(out)
            .with_context(|| format!("cannot create output directory {}", out.display()))?;
    }
    let interval = replay.file.simulation.frame_interval;
    let n_frames = (end / interval - 1e-9).ceil().max(0.0) as usize;
    let mut lines = String::new();
    let mut previous_particles = replay.sim.complex.particles.len();
    let mut emit = |replay: &mut Replay, frame: usize| -> Result<output::ReplayStats> {
        let stats = output::collect(replay, frame)?;
        if let Some(out) = out {
            lines.push_str(&serde_json::to_string(&stats)?);
            lines.push('\n');
            let sp = out.join("stats.jsonl");
            write_atomic(&sp, lines.as_bytes())
                .with_context(|| format!("cannot write {}", sp.display()))?;
            if args.frames {
                let p = out.join(format!("frame_{frame:05}.vtk"));
                write_vtk(&replay.sim, &p)
                    .with_context(|| format!("cannot write {}", p.display()))?;
                let p = out.join(format!("fibers_{frame:05}.vtk"));
                output::write_fibers(replay, &p)
                    .with_context(|| format!("cannot write {}", p.display()))?;
            }
            let lineage = replay.sim.take_lineage();
            if frame > 0 {
                let p = out.join(format!("parents_{frame:05}.json"));
                let text = lineage_json(frame, previous_particles, &lineage);
                write_atomic(&p, text.as_bytes())
                    .with_context(|| format!("cannot write {}", p.display()))?;
            }
        } else {
            replay.sim.take_lineage();
        }
        previous_particles = replay.sim.complex.particles.len();
        Ok(stats)
    };
    replay.sim.evaluate_rheology()?;
    let mut last = emit(&mut replay, 0)?;
    if !args.quiet {
        eprintln!(
            "furrow: {} — {:.3} s, {} brush(es), {} paint particles at the start",
            replay.file_name,
            end,
            replay.file.brushes.len(),
            last.paint.particles
        );
    }
    for frame in 1..=n_frames {
        let t = (frame as f64 * interval).min(end);
        replay.advance_to(t)?;
        last = emit(&mut replay, frame)?;
        if !args.quiet {
            let p = &last.paint;
            eprintln!(
                "frame {frame:4}/{n_frames}  t = {:.4} s  steps {:6}  tets {} tris {} segs {}  \
                 touched {}",
                p.time, p.steps, p.tets, p.triangles, p.segments, last.coupling.touched
            );
        }
    }
    if let Some(path) = args.stats {
        let text = serde_json::to_string_pretty(&last)? + "\n";
        write_atomic(path, text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if !args.quiet
        && let Some(out) = out
    {
        eprintln!("furrow: wrote {} frames to {}", n_frames + 1, out.display());
    }
    Ok(ExitCode::SUCCESS)
}
