//! `furrow`: the command-line front end of the furrow painting simulator.
//!
//! - `furrow simulate [SCENE] --out DIR`: run a scene file (or the embedded demo) and write
//!   VTK frames and `stats.jsonl`.
//! - `furrow replay [STROKES] --out DIR [--stats FILE]`: replay a stroke file (or the
//!   embedded demo) headlessly: paint and fiber VTK frames, parents and `stats.jsonl`.
//! - `furrow verify [--quick] [--json] [--case NAME]`: the closed-form verification cases.
//! - `furrow bench [--json]`: work–precision tables, solver and stage timings.

mod bench;
mod replay;
mod simulate;
mod verify;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// furrow — a physically based painting simulator (codimensional non-Newtonian fluids).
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
    /// Replay a stroke file (JSON) headlessly and write VTK frames of the paint and the brush
    /// fibers and stats.jsonl; with no STROKES, replay the embedded demo.
    Replay {
        /// Stroke file; omitted = the embedded demo (assets/strokes/demo.json).
        strokes: Option<PathBuf>,
        /// Output directory (created if missing); default furrow-out unless --stats is given.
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
        /// Do not write VTK frames (statistics only).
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
        /// Only this part: "work-precision", "solvers" or "stages".
        #[arg(long)]
        only: Option<String>,
    },
}

fn main() -> ExitCode {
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
            out,
            stats,
            spacing,
            duration,
            no_frames,
            quiet,
        } => {
            let out = match (&out, &stats) {
                (None, None) => Some(PathBuf::from("furrow-out")),
                _ => out,
            };
            replay::run(replay::ReplayArgs {
                strokes: strokes.as_deref(),
                out: out.as_deref(),
                stats: stats.as_deref(),
                frames: !no_frames,
                spacing,
                duration,
                quiet,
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
