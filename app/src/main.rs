//! `furrow`: the command-line front end of the furrow painting simulator.
//!
//! - `furrow simulate [SCENE] --out DIR`: run a scene file (or the embedded demo) and write
//!   VTK frames and `stats.jsonl`.
//! - `furrow verify [--quick] [--json] [--case NAME]`: the closed-form verification cases.
//! - `furrow bench [--json]`: work–precision tables, solver and stage timings.

mod bench;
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
