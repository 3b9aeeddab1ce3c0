//! `furrow`: the command-line front end of the furrow painting simulator.
//!
//! - `furrow simulate [SCENE] --out DIR`: run a scene file (or the embedded demo) and write
//!   VTK frames and `stats.jsonl`.
//! - `furrow replay [STROKES] [-o canvas.png] [--width W --height H | --scale S]
//!   [--renderer auto|cpu|gpu] [--illuminant NAME] [--frames DIR --every N] [--stats FILE]
//!   [--out DIR]`: replay a stroke file (or the embedded demo) headlessly into a
//!   pigment-shaded canvas image, PNG frames, and/or paint and fiber VTK frames, parents and
//!   `stats.jsonl`.
//! - `furrow verify [--quick] [--json] [--case NAME]`: the closed-form verification cases.
//! - `furrow bench [--json]`: work–precision tables, solver and stage timings.

mod bench;
mod bench_corpus;
mod replay;
mod simulate;
mod verify;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// furrow — a physically based painting simulator (codimensional non-Newtonian fluids).
/// `--renderer`: which renderer shades the images.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RendererArg {
    /// A hardware GPU when one is found, else the CPU reference (a software adapter such
    /// as lavapipe is no faster than it; said on stderr).
    Auto,
    /// The CPU reference (deterministic, bit-identical for any thread count).
    Cpu,
    /// The GPU (wgpu); an error when no adapter is found.
    Gpu,
}

impl From<RendererArg> for furrow_shaders::renderer::RendererChoice {
    fn from(a: RendererArg) -> Self {
        use furrow_shaders::renderer::RendererChoice as C;
        match a {
            RendererArg::Auto => C::Auto,
            RendererArg::Cpu => C::Cpu,
            RendererArg::Gpu => C::Gpu,
        }
    }
}

#[derive(Parser)]
#[command(name = "furrow", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene file (TOML) and write VTK frames and stats.jsonl; with no SCENE, run the
    /// embedded demo scene.
    Simulate {
        /// Scene file; omitted = the embedded demo (assets/scenes/demo.toml).
        scene: Option<PathBuf>,
        /// Output directory (created if missing).
        #[arg(long, short, default_value = "furrow-out")]
        out: PathBuf,
        /// Override the scene's duration (s).
        #[arg(long)]
        duration: Option<f64>,
        /// Do not write VTK frames (statistics only).
        #[arg(long)]
        no_frames: bool,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Replay a stroke file (JSON) headlessly into a pigment-shaded canvas image (and/or
    /// PNG frames, VTK frames and stats.jsonl); with no STROKES, replay the embedded demo.
    /// With no output named, writes canvas.png.
    Replay {
        /// Stroke file; omitted = the embedded demo (assets/strokes/demo.json).
        strokes: Option<PathBuf>,
        /// The final canvas image (PNG).
        #[arg(short = 'o', long = "output")]
        image: Option<PathBuf>,
        /// Image width in pixels (alone: the height follows the canvas aspect).
        #[arg(long)]
        width: Option<usize>,
        /// Image height in pixels (alone: the width follows the canvas aspect).
        #[arg(long)]
        height: Option<usize>,
        /// Pixels per millimetre of canvas (default 16).
        #[arg(long)]
        scale: Option<f64>,
        /// Which renderer shades the images.
        #[arg(long, value_enum, default_value = "auto")]
        renderer: RendererArg,
        /// Illuminant of the pigment shading: d65, d50, a or e.
        #[arg(long, default_value = "d65")]
        illuminant: String,
        /// Write PNG frames into this directory (created if missing).
        #[arg(long)]
        frames: Option<PathBuf>,
        /// With --frames: every N-th output frame (the file's frame_interval).
        #[arg(long, default_value_t = 1)]
        every: usize,
        /// 16-bit PNGs.
        #[arg(long)]
        png16: bool,
        /// Pigment table (CSV, see assets/pigments/README.md) instead of the shipped set.
        #[arg(long)]
        pigments: Option<PathBuf>,
        /// Wetness of the paint surface, 0 (dry, matte) to 1 (wet, glossy; default).
        #[arg(long)]
        wetness: Option<f64>,
        /// Canvas weave amplitude (m); 0 = smooth (default).
        #[arg(long)]
        weave: Option<f64>,
        /// σ (m) of the blur below the mesh resolution before shading (default: half the
        /// paint spacing; 0 = none).
        #[arg(long)]
        smoothing: Option<f64>,
        /// VTK frames, fibers, parents and stats.jsonl into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the final statistics alone (one JSON object) to this file.
        #[arg(long)]
        stats: Option<PathBuf>,
        /// Paint meshing length scale in metres (default 0.5 mm).
        #[arg(long)]
        spacing: Option<f64>,
        /// Stop at this simulated time (s) instead of the end of the file.
        #[arg(long)]
        duration: Option<f64>,
        /// With --out: statistics only, no VTK frames.
        #[arg(long)]
        no_frames: bool,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Run the closed-form verification cases and print errors against tolerances.
    Verify {
        /// Small, fast variants (the ones the test suite runs).
        #[arg(long)]
        quick: bool,
        /// Print one JSON array instead of a table.
        #[arg(long)]
        json: bool,
        /// Run only this case.
        #[arg(long)]
        case: Option<String>,
    },
    /// Work–precision and solver benchmarks.
    Bench {
        /// Print JSON instead of tables.
        #[arg(long)]
        json: bool,
        /// Smaller sizes (for a quick look; figures in docs/bench.md use the full run).
        #[arg(long)]
        quick: bool,
        /// Only this part: "work-precision", "solvers", "stages" or "replay".
        #[arg(long)]
        only: Option<String>,
    },
}

/// Keeps Mesa's Vulkan device-selection layer quiet on a machine with no display. The
/// layer (an implicit layer of Mesa's Vulkan drivers, lavapipe included) looks for a
/// Wayland display to pick the GPU that drives it, and without `XDG_RUNTIME_DIR` libwayland
/// prints `error: XDG_RUNTIME_DIR is invalid or not set in the environment.` for every
/// adapter request — though nothing is wrong, and there is no display to pick a GPU for.
/// The Vulkan loader skips the layer when `NODEVICE_SELECT=1`.
fn quiet_headless_vulkan() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("NODEVICE_SELECT").is_none()
    {
        // SAFETY: called first thing in `main`, before any other thread exists.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}

fn main() -> ExitCode {
    quiet_headless_vulkan();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate {
            scene,
            out,
            duration,
            no_frames,
            quiet,
        } => simulate::run(scene.as_deref(), &out, duration, !no_frames, quiet),
        Command::Replay {
            strokes,
            image,
            width,
            height,
            scale,
            renderer,
            illuminant,
            frames,
            every,
            png16,
            pigments,
            wetness,
            weave,
            smoothing,
            out,
            stats,
            spacing,
            duration,
            no_frames,
            quiet,
        } => {
            let image = match (&image, &frames, &out, &stats) {
                (None, None, None, None) => Some(PathBuf::from("canvas.png")),
                _ => image,
            };
            replay::run(replay::ReplayArgs {
                strokes: strokes.as_deref(),
                out: out.as_deref(),
                stats: stats.as_deref(),
                frames: !no_frames,
                spacing,
                duration,
                quiet,
                image: image.as_deref(),
                png_frames: frames.as_deref(),
                every,
                width,
                height,
                scale,
                renderer: renderer.into(),
                illuminant: &illuminant,
                sixteen: png16,
                pigment_table: pigments.as_deref(),
                wetness,
                weave,
                smoothing,
            })
        }
        Command::Verify { quick, json, case } => verify::run(quick, json, case.as_deref()),
        Command::Bench { json, quick, only } => bench::run(json, quick, only.as_deref()),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("furrow: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
