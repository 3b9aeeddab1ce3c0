//! `furrow bench --only replay`: every stroke file of the corpus (`assets/strokes/`) replayed
//! to its end, with its particles, steps, the Δt distribution and which rule bound the
//! steps, and the wall seconds per simulated second. The full bench replays at the default
//! paint spacing (0.5 mm); `--quick` at 1 mm and without the two largest files.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use furrow_brushes::replay::{ReplayOptions, load};
use serde::Serialize;

/// The corpus, in the order of the table; `true` marks the files the quick bench skips.
const FILES: &[(&str, bool)] = &[
    ("demo.json", false),
    ("flat-stroke.json", false),
    ("round-dab.json", false),
    ("two-pigment-mix.json", false),
    ("letters-drag.json", false),
    ("glob-drag.json", false),
    ("glaze.json", false),
    ("wet-on-wet.json", false),
    ("round-word.json", false),
    ("studio.json", true),
    ("minimal.json", true),
];

/// One corpus file's replay.
#[derive(Serialize)]
pub struct CorpusRow {
    pub file: String,
    pub spacing: f64,
    pub particles: usize,
    pub steps: u64,
    pub simulated_seconds: f64,
    pub dt_min: f64,
    pub dt_median: f64,
    pub dt_p90: f64,
    /// Median Δt while a brush touches paint, and without (s).
    pub dt_median_contact: Option<f64>,
    pub dt_median_free: Option<f64>,
    /// "rule steps, ..." of the rules that bound a step.
    pub bound_by: String,
    pub wall_seconds: f64,
    pub wall_per_simulated_second: f64,
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/strokes")
}

/// Replays the corpus (module docs).
pub fn corpus_rows(quick: bool, out: &mut Vec<CorpusRow>) -> Result<()> {
    let spacing = if quick { 1e-3 } else { 5e-4 };
    for &(name, large) in FILES {
        if quick && large {
            continue;
        }
        let path = corpus_dir().join(name);
        let options = ReplayOptions {
            spacing,
            ..ReplayOptions::default()
        };
        let mut replay = load(&path, options).with_context(|| {
            format!(
                "bench: the corpus file {} (run from a checkout)",
                path.display()
            )
        })?;
        let end = replay.duration();
        let t0 = Instant::now();
        replay.session.sim.evaluate_rheology()?;
        replay.advance_to(end)?;
        let wall = t0.elapsed().as_secs_f64();
        let sim = &replay.session.sim;
        let dt = sim.dt_log.summary();
        eprintln!("bench: {name} replayed in {wall:.1} s");
        out.push(CorpusRow {
            file: name.into(),
            spacing,
            particles: sim.complex.particles.len(),
            steps: sim.step_index,
            simulated_seconds: end,
            dt_min: dt.min,
            dt_median: dt.median,
            dt_p90: dt.p90,
            dt_median_contact: dt.median_contact,
            dt_median_free: dt.median_free,
            bound_by: dt.by_rule_text(),
            wall_seconds: wall,
            wall_per_simulated_second: wall / end,
        });
    }
    Ok(())
}

/// The corpus table (Markdown).
pub fn print(rows: &[CorpusRow]) {
    if rows.is_empty() {
        return;
    }
    println!("## Replay of the corpus (assets/strokes/)\n");
    println!(
        "| file | spacing (mm) | particles | steps | Δt min / median / p90 (ms) | median Δt in paint / free (ms) | bound by | wall s | wall s per simulated s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let ms = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{:.3}", 1e3 * v));
    for r in rows {
        println!(
            "| {} | {} | {} | {} | {:.3} / {:.3} / {:.3} | {} / {} | {} | {:.1} | {:.1} |",
            r.file,
            1e3 * r.spacing,
            r.particles,
            r.steps,
            1e3 * r.dt_min,
            1e3 * r.dt_median,
            1e3 * r.dt_p90,
            ms(r.dt_median_contact),
            ms(r.dt_median_free),
            r.bound_by,
            r.wall_seconds,
            r.wall_per_simulated_second
        );
    }
    println!();
}
