//! `furrow replay`: run a stroke file headlessly into a pigment-shaded canvas image (`-o`),
//! PNG frames (`--frames DIR --every N`), and/or the paint's VTK frames, the brush's fibers,
//! parent records and `stats.jsonl` (`--out DIR`, as `furrow simulate` does for scenes).
//! Everything is checked before anything is written: a malformed stroke file or request
//! exits non-zero with the place of the fault and leaves no output behind; every file is
//! written atomically.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result};
use furrow_brushes::replay::{self, Replay, ReplayOptions, output};
use furrow_brushes::session::PIGMENT_CHANNEL;
use furrow_shaders::shade::ShadeSettings;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};

use furrow_brushes::stroke::StrokeFile;
use furrow_core::output::lineage::lineage_json;
use furrow_core::output::{write_atomic, write_vtk};
use furrow_shaders::renderer::{self as render, CanvasRenderer, RenderRequest, RendererChoice};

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
    /// The final canvas image (PNG).
    pub image: Option<&'a Path>,
    /// PNG frames into this directory, every `every`-th output frame.
    pub png_frames: Option<&'a Path>,
    pub every: usize,
    /// Image width/height (pixels) or pixels per millimetre.
    pub width: Option<usize>,
    pub height: Option<usize>,
    pub scale: Option<f64>,
    pub renderer: RendererChoice,
    pub illuminant: &'a str,
    /// 16-bit PNGs.
    pub sixteen: bool,
    /// A pigment table (CSV) instead of the shipped set.
    pub pigment_table: Option<&'a Path>,
    /// Shading overrides.
    pub wetness: Option<f64>,
    pub weave: Option<f64>,
    /// σ (m) of the blur before shading; default half the paint spacing.
    pub smoothing: Option<f64>,
}

/// The progress bar on stderr: simulated time (µs) against the replay's end, with steps, the
/// simulation's speed and the time left; hidden with `--quiet` (and by indicatif when
/// stderr is not a terminal).
///
/// The time left is the simulated time still to run over the mean simulated seconds per
/// wall second since the start, so it changes as slowly as the replay's speed does (a
/// rate over the last few updates swung from minutes to years when Δt dipped for a few
/// steps).
fn progress_bar(end: f64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some((end * 1e6) as u64), ProgressDrawTarget::stderr());
    let rate = |st: &ProgressState| {
        let wall = st.elapsed().as_secs_f64();
        (wall > 0.0 && st.pos() > 0).then(|| st.pos() as f64 * 1e-6 / wall)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:32} {prefix}  {msg}  {speed}  {left}")
            .expect("a valid template")
            .with_key(
                "speed",
                move |st: &ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = match rate(st) {
                        Some(r) => write!(w, "{r:.3} sim-s/s"),
                        None => write!(w, "—"),
                    };
                },
            )
            .with_key(
                "left",
                move |st: &ProgressState, w: &mut dyn std::fmt::Write| {
                    let left = st.len().unwrap_or(0).saturating_sub(st.pos()) as f64 * 1e-6;
                    let _ = match rate(st) {
                        Some(r) => write!(w, "{} left", duration_text(left / r)),
                        None => write!(w, "time left: measuring"),
                    };
                },
            ),
    );
    bar
}

/// `42 s`, `3 min 20 s`, `2 h 05 min`, `more than 99 h`.
fn duration_text(seconds: f64) -> String {
    if seconds.is_nan() || seconds >= 99.0 * 3600.0 {
        return "more than 99 h".to_string();
    }
    let s = seconds.round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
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
    let wants_images = args.image.is_some() || args.png_frames.is_some();
    let mut renderer = if wants_images {
        if args.every == 0 {
            anyhow::bail!("--every must be at least 1");
        }
        let mut settings = ShadeSettings::default();
        if let Some(w) = args.wetness {
            settings.wetness = w;
        }
        if let Some(a) = args.weave {
            settings.weave_amplitude = a;
        }
        let canvas = [replay.file.canvas.width, replay.file.canvas.height];
        let size = render::image_size(canvas, args.width, args.height, args.scale)?;
        let r = CanvasRenderer::new(RenderRequest {
            pigments: &replay.file.pigments,
            file_name: &replay.file_name,
            canvas,
            size,
            pigment_table: args.pigment_table,
            illuminant: args.illuminant,
            settings,
            renderer: args.renderer,
            channel: PIGMENT_CHANNEL,
            smoothing: args.smoothing.unwrap_or(0.5 * replay.options.spacing),
            quiet: args.quiet,
        })?;
        Some(r)
    } else {
        None
    };
    for p in [args.image, args.stats].into_iter().flatten() {
        if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty())
            && !dir.is_dir()
        {
            anyhow::bail!(
                "cannot write {}: directory {} does not exist",
                p.display(),
                dir.display()
            );
        }
    }
    if let Some(dir) = args.png_frames {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create frame directory {}", dir.display()))?;
    }
    let out = args.out;
    if let Some(out) = out {
        std::fs::create_dir_all(out)
            .with_context(|| format!("cannot create output directory {}", out.display()))?;
    }
    let interval = replay.file.simulation.frame_interval;
    let n_frames = (end / interval - 1e-9).ceil().max(0.0) as usize;
    let mut lines = String::new();
    let mut previous_particles = replay.session.sim.complex.particles.len();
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
                write_vtk(&replay.session.sim, &p)
                    .with_context(|| format!("cannot write {}", p.display()))?;
                let p = out.join(format!("fibers_{frame:05}.vtk"));
                output::write_fibers(replay, &p)
                    .with_context(|| format!("cannot write {}", p.display()))?;
            }
            let lineage = replay.session.sim.take_lineage();
            if frame > 0 {
                let p = out.join(format!("parents_{frame:05}.json"));
                let text = lineage_json(frame, previous_particles, &lineage);
                write_atomic(&p, text.as_bytes())
                    .with_context(|| format!("cannot write {}", p.display()))?;
            }
        } else {
            replay.session.sim.take_lineage();
        }
        previous_particles = replay.session.sim.complex.particles.len();
        Ok(stats)
    };
    replay.session.sim.evaluate_rheology()?;
    let mut last = emit(&mut replay, 0)?;
    let bar = progress_bar(end, args.quiet);
    bar.println(format!(
        "furrow: {} — {:.3} s, {} brush(es), {} paint particles at the start{}",
        replay.file_name,
        end,
        replay.file.brushes.len(),
        last.paint.particles,
        renderer.as_ref().map_or(String::new(), |r| format!(
            ", images by {}",
            r.renderer_name()
        ))
    ));
    let mut png_frame = |replay: &Replay, frame: usize| -> Result<()> {
        if let (Some(dir), Some(r)) = (args.png_frames, renderer.as_mut())
            && frame.is_multiple_of(args.every)
        {
            let image = r.render(&replay.session.sim.complex)?;
            render::write_png(
                &dir.join(format!("frame_{frame:05}.png")),
                &image,
                args.sixteen,
            )?;
        }
        Ok(())
    };
    png_frame(&replay, 0)?;
    let notes = |replay: &mut Replay| {
        for note in replay.session.take_notes() {
            if !args.quiet {
                bar.suspend(|| eprintln!("furrow: {note}"));
            }
        }
    };
    notes(&mut replay);
    for frame in 1..=n_frames {
        let t = (frame as f64 * interval).min(end);
        replay.advance_to_with(t, |r| {
            bar.set_position((r.time() * 1e6) as u64);
            bar.set_prefix(format!("t = {:.4}/{end:.3} s", r.time()));
        })?;
        notes(&mut replay);
        last = emit(&mut replay, frame)?;
        png_frame(&replay, frame)?;
        let p = &last.paint;
        bar.set_message(format!(
            "step {}  tets {} tris {} segs {}",
            p.steps, p.tets, p.triangles, p.segments
        ));
    }
    bar.finish_and_clear();
    if let (Some(path), Some(r)) = (args.image, renderer.as_mut()) {
        let image = r.render(&replay.session.sim.complex)?;
        render::write_png(path, &image, args.sixteen)?;
        let (on, off) = r.last_volume;
        if !args.quiet {
            eprintln!(
                "furrow: wrote {} ({}×{}, paint volume on the canvas {:.4e} m³, off it {:.1e} m³)",
                path.display(),
                image.cols,
                image.rows,
                on,
                off
            );
        }
    }
    if !args.quiet {
        eprintln!("furrow: {}", dt_line(&last.paint.dt));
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

/// One line on the distribution of Δt and the rules that bound the steps.
fn dt_line(d: &furrow_core::step::DtSummary) -> String {
    let ms = |v: f64| format!("{:.3} ms", v * 1e3);
    let median_of = |v: Option<f64>| v.map_or("-".to_string(), ms);
    format!(
        "{} steps, Δt min {} median {} max {} (median {} with the brush in paint, {} without); bound by {}",
        d.steps,
        ms(d.min),
        ms(d.median),
        ms(d.max),
        median_of(d.median_contact),
        median_of(d.median_free),
        d.by_rule_text()
    )
}
