//! `furrow bench`: work–precision tables (error against wall time and solver work) for
//! `film-newtonian` and `huppert` over resolutions × CFL 1, 2, 5, 10; pressure and
//! viscosity solve cost on a ≥ 100k-particle tet blob for each preconditioner and the
//! direct path; and the per-stage breakdown of a step. Figures go to stdout (tables, or
//! JSON with `--json`); `docs/bench.md` records them with the machine.

use std::process::ExitCode;
use std::time::Instant;

use anyhow::Result;
use furrow_core::complex::{Complex, Domain};
use furrow_core::rheology::{Material, ViscosityLaw};
use furrow_core::scene::Scene;
use furrow_core::scene::build::{self, ShapeAttributes};
use furrow_core::scene::spec::DEMO_SCENE;
use furrow_core::solve::PreconditionerKind;
use furrow_core::step::{Simulation, SolverPath};
use furrow_core::verify::{common, film, huppert};
use glam::DVec3;
use serde::Serialize;

const CFLS: [f64; 4] = [1.0, 2.0, 5.0, 10.0];
/// Repetitions of every timed measurement; tables report the median.
const REPEATS: usize = 3;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs `f` REPEATS times (the simulation is deterministic, so only the wall time differs)
/// and returns the last result with its median wall time.
fn repeated<T>(
    f: impl Fn() -> Result<T, String>,
    seconds: impl Fn(&T) -> f64,
) -> Result<(T, f64), String> {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..REPEATS {
        let r = f()?;
        times.push(seconds(&r));
        last = Some(r);
    }
    Ok((last.expect("REPEATS > 0"), median(times)))
}

#[derive(Serialize)]
struct WorkPrecisionRow {
    case: &'static str,
    resolution: String,
    cfl: f64,
    error: Option<f64>,
    note: String,
    steps: u64,
    iterations: usize,
    matvec_equivalents: f64,
    seconds: f64,
}

#[derive(Serialize)]
struct SolverRow {
    path: String,
    particles: usize,
    stage: &'static str,
    solves: usize,
    iterations_per_solve: f64,
    matvec_equivalents_per_solve: f64,
    relative_residual: f64,
    stage_seconds: f64,
}

#[derive(Serialize)]
struct StageRow {
    scene: String,
    stage: String,
    seconds_per_step: f64,
    share: f64,
}

#[derive(Serialize)]
struct ReplayRow {
    /// "simulation" or "render cpu"/"render gpu (adapter)".
    part: String,
    /// Simulation steps per second of wall time (simulation rows).
    steps_per_second: Option<f64>,
    steps: Option<u64>,
    /// Milliseconds per image, raster + smoothing + shading (render rows).
    milliseconds: Option<f64>,
    size: String,
    seconds: f64,
}

#[derive(Serialize, Default)]
struct Report {
    machine: String,
    work_precision: Vec<WorkPrecisionRow>,
    solvers: Vec<SolverRow>,
    stages: Vec<StageRow>,
    replay: Vec<ReplayRow>,
    corpus: Vec<crate::bench_corpus::CorpusRow>,
}

/// Replay throughput of the embedded demo: simulation steps/s over the whole file, then the
/// final canvas rendered at 1024² by each renderer (median of REPEATS renders; the GPU row
/// only where an adapter is found).
fn replay_throughput(out: &mut Vec<ReplayRow>) -> Result<()> {
    use furrow_brushes::replay::{Replay, ReplayOptions};
    use furrow_brushes::session::PIGMENT_CHANNEL;
    use furrow_brushes::stroke::StrokeFile;
    use furrow_shaders::renderer::{CanvasRenderer, RenderRequest, RendererChoice};

    let name = "<embedded demo>";
    let file = StrokeFile::parse(crate::replay::DEMO_STROKES, name)?;
    let mut replay = Replay::new(file, name, ReplayOptions::default())?;
    let end = replay.duration();
    let t0 = Instant::now();
    replay.session.sim.evaluate_rheology()?;
    replay.advance_to(end)?;
    let seconds = t0.elapsed().as_secs_f64();
    let steps = replay.session.sim.step_index;
    out.push(ReplayRow {
        part: "simulation (demo, 0.5 mm)".into(),
        steps_per_second: Some(steps as f64 / seconds),
        steps: Some(steps),
        milliseconds: None,
        size: format!("{} particles", replay.session.sim.complex.particles.len()),
        seconds,
    });
    for choice in [RendererChoice::Cpu, RendererChoice::Gpu] {
        let request = RenderRequest {
            pigments: &replay.file.pigments,
            file_name: name,
            canvas: [replay.file.canvas.width, replay.file.canvas.height],
            size: (1024, 1024),
            pigment_table: None,
            illuminant: "d65",
            settings: furrow_shaders::shade::ShadeSettings::default(),
            renderer: choice,
            channel: PIGMENT_CHANNEL,
            smoothing: 0.5 * replay.options.spacing,
            quiet: true,
        };
        let mut renderer = match CanvasRenderer::new(request) {
            Ok(r) => r,
            Err(e) if choice == RendererChoice::Gpu => {
                eprintln!("bench: no GPU row ({e})");
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        if choice == RendererChoice::Cpu {
            // The renderer-independent part of a render: raster + smoothing (CPU, rayon).
            let mut times = Vec::new();
            for _ in 0..REPEATS {
                let t = Instant::now();
                renderer.raster(&replay.session.sim.complex)?;
                times.push(t.elapsed().as_secs_f64());
            }
            out.push(ReplayRow {
                part: "raster + smoothing (of the render rows)".into(),
                steps_per_second: None,
                steps: None,
                milliseconds: Some(1e3 * median(times.clone())),
                size: "1024×1024".into(),
                seconds: times.iter().sum(),
            });
        }
        let mut times = Vec::new();
        for _ in 0..REPEATS {
            let t = Instant::now();
            renderer.render(&replay.session.sim.complex)?;
            times.push(t.elapsed().as_secs_f64());
        }
        let ms = 1e3 * median(times.clone());
        out.push(ReplayRow {
            part: format!("render {}", renderer.renderer_name()),
            steps_per_second: None,
            steps: None,
            milliseconds: Some(ms),
            size: "1024×1024".into(),
            seconds: times.iter().sum(),
        });
    }
    Ok(())
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!(
        "{cpu}, {} threads (rayon), {} {}",
        rayon::current_num_threads(),
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

fn work_precision(quick: bool, out: &mut Vec<WorkPrecisionRow>) {
    let film_nz: &[usize] = if quick { &[4, 8, 16] } else { &[4, 8, 16, 32] };
    for &nz in film_nz {
        for cfl in CFLS {
            let r = repeated(
                || {
                    film::run_film(
                        ViscosityLaw::Newtonian { mu: 20.0 },
                        nz,
                        1000.0 * 1e-4 / 20.0,
                        Some(cfl),
                    )
                },
                |r| r.figures.seconds,
            );
            out.push(match r {
                Ok((r, seconds)) => WorkPrecisionRow {
                    case: "film-newtonian",
                    resolution: format!("{nz} layers"),
                    cfl,
                    error: Some(r.error),
                    note: "relative L2 velocity error vs Nusselt".into(),
                    steps: r.figures.steps,
                    iterations: r.figures.iterations,
                    matvec_equivalents: r.figures.matvec_equivalents,
                    seconds,
                },
                Err(e) => failed("film-newtonian", format!("{nz} layers"), cfl, e),
            });
        }
    }
    let hup: &[(usize, usize)] = if quick {
        &[(8, 4), (8, 8)]
    } else {
        &[(8, 4), (8, 8), (8, 12), (8, 16)]
    };
    for &(cells, layers) in hup {
        for cfl in CFLS {
            let r = repeated(
                || huppert::run_huppert(cells, layers, 8.0, Some(cfl)),
                |r| r.figures.seconds,
            );
            out.push(match r {
                Ok((r, seconds)) => WorkPrecisionRow {
                    case: "huppert",
                    resolution: format!("{cells} cells × {layers} layers"),
                    cfl,
                    error: Some((r.exponent - 0.125).abs()),
                    note: format!("|exponent − 1/8|; prefactor {:.4} (0.8939)", r.prefactor),
                    steps: r.figures.steps,
                    iterations: r.figures.iterations,
                    matvec_equivalents: r.figures.matvec_equivalents,
                    seconds,
                },
                Err(e) => failed(
                    "huppert",
                    format!("{cells} cells × {layers} layers"),
                    cfl,
                    e,
                ),
            });
        }
    }
}

fn failed(case: &'static str, resolution: String, cfl: f64, e: String) -> WorkPrecisionRow {
    WorkPrecisionRow {
        case,
        resolution,
        cfl,
        error: None,
        note: e,
        steps: 0,
        iterations: 0,
        matvec_equivalents: 0.0,
        seconds: 0.0,
    }
}

/// A swirling, falling tet ball of about `target` particles (no solids: a free blob).
fn blob(cells: usize, path: SolverPath, preconditioner: PreconditionerKind) -> Simulation {
    let rho = 1000.0;
    let mut c = Complex {
        domain: Domain::OPEN,
        ..Default::default()
    };
    let radius = 0.05;
    let attr = ShapeAttributes {
        material: 0,
        density: rho,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: 2.0 * radius / cells as f64,
    };
    build::add_tet_ball(&mut c, DVec3::ZERO, radius, cells, attr);
    for (v, x) in c.particles.v.iter_mut().zip(&c.particles.x) {
        // A rigid swirl plus a straining flow, so every solve has real work to do.
        *v = DVec3::new(-x.y, x.x, 0.0) * 2.0 + DVec3::new(x.x, -x.y, 0.0) * 1.0;
    }
    let mut s = common::settings(1e-3);
    s.gravity = DVec3::new(0.0, 0.0, -9.81);
    s.solver.relative_tolerance = 1e-6;
    s.solver.preconditioner = preconditioner;
    s.solver_path = path;
    s.flip = 0.95;
    let m = Material::new("blob", rho, ViscosityLaw::Newtonian { mu: 10.0 });
    Simulation::new(c, vec![m], vec![], s)
}

fn solvers(quick: bool, out: &mut Vec<SolverRow>, stages: &mut Vec<StageRow>) -> Result<()> {
    let cells = if quick { 30 } else { 58 };
    let paths: Vec<(String, SolverPath, PreconditionerKind)> = vec![
        (
            "pcg+jacobi".into(),
            SolverPath::Iterative,
            PreconditionerKind::Jacobi,
        ),
        (
            "pcg+ic0".into(),
            SolverPath::Iterative,
            PreconditionerKind::IncompleteCholesky,
        ),
        (
            "pcg+amg".into(),
            SolverPath::Iterative,
            PreconditionerKind::Amg,
        ),
        (
            "direct (faer Cholesky)".into(),
            SolverPath::Direct,
            PreconditionerKind::IncompleteCholesky,
        ),
    ];
    for (name, path, pre) in paths {
        let mut sim = blob(cells, path, pre);
        eprintln!(
            "bench: blob with {} particles, {} tets, {name} ...",
            sim.complex.particles.len(),
            sim.complex.tets.len()
        );
        // The first step warms the caches (warm starts, symbolic factorization); the next
        // REPEATS steps are measured (the direct path, minutes per step at full size, once).
        sim.step(1e-3)?;
        let repeats = if path == SolverPath::Direct {
            1
        } else {
            REPEATS
        };
        let mut per_stage: Vec<(&'static str, Vec<f64>)> = Vec::new();
        let mut records = Vec::new();
        for _ in 0..repeats {
            sim.stage_times = Default::default();
            sim.solve_stats = Default::default();
            sim.step(1e-3)?;
            for (stage, secs) in &sim.stage_times.entries {
                match per_stage.iter_mut().find(|e| e.0 == *stage) {
                    Some(e) => e.1.push(*secs),
                    None => per_stage.push((stage, vec![*secs])),
                }
            }
            records.extend(sim.solve_stats.solves.iter().copied());
        }
        let stage_median = |stage: &str| {
            per_stage
                .iter()
                .find(|e| e.0 == stage)
                .map(|e| median(e.1.clone()))
                .unwrap_or(0.0)
        };
        for stage in ["pressure", "viscosity"] {
            let recs: Vec<_> = records.iter().filter(|r| r.stage == stage).collect();
            let n = recs.len().max(1) as f64;
            out.push(SolverRow {
                path: name.clone(),
                particles: sim.complex.particles.len(),
                stage,
                solves: recs.len(),
                iterations_per_solve: recs.iter().map(|r| r.iterations).sum::<usize>() as f64 / n,
                matvec_equivalents_per_solve: recs
                    .iter()
                    .map(|r| r.matvec_equivalents)
                    .sum::<f64>()
                    / n,
                relative_residual: recs.iter().map(|r| r.relative_residual).fold(0.0, f64::max),
                stage_seconds: stage_median(stage),
            });
        }
        sim.stage_times.entries = per_stage
            .iter()
            .map(|(k, v)| (*k, median(v.clone())))
            .collect();
        if path == SolverPath::Iterative && pre == PreconditionerKind::IncompleteCholesky {
            push_stages(
                &format!(
                    "tet blob, {} particles, pcg+ic0",
                    sim.complex.particles.len()
                ),
                &sim,
                1,
                stages,
            );
        }
    }
    Ok(())
}

fn push_stages(scene: &str, sim: &Simulation, steps: u64, out: &mut Vec<StageRow>) {
    let total = sim.stage_times.total();
    for (stage, secs) in &sim.stage_times.entries {
        out.push(StageRow {
            scene: scene.to_string(),
            stage: stage.to_string(),
            seconds_per_step: secs / steps as f64,
            share: if total > 0.0 { secs / total } else { 0.0 },
        });
    }
}

fn demo_stages(out: &mut Vec<StageRow>) -> Result<()> {
    let mut scene = Scene::parse(DEMO_SCENE, "demo")?;
    let mut sim = scene.build()?;
    let start = Instant::now();
    let duration = scene.simulation.duration;
    while sim.time < duration * (1.0 - 1e-12) {
        sim.step(duration - sim.time)?;
    }
    let _ = start.elapsed();
    let steps = sim.step_index;
    push_stages(
        &format!(
            "embedded demo ({} particles), {steps} steps",
            sim.complex.particles.len()
        ),
        &sim,
        steps,
        out,
    );
    Ok(())
}

/// The pour scene (Figure 3) with remeshing: the remesh stage's share of the step (the paper
/// reports 6–41 % meshing; the aim here is ≤ 25 %). `quick` runs the reduced variant, the full
/// bench the scene as shipped to 0.3 s (all three outlet shapes).
fn pour_stages(quick: bool, out: &mut Vec<StageRow>) -> Result<()> {
    let mut scene =
        furrow_core::verify::pour_codims::pour_scene(quick).map_err(anyhow::Error::msg)?;
    if !quick {
        scene.simulation.duration = 0.3;
    }
    let mut sim = scene.build()?;
    let duration = scene.simulation.duration;
    while sim.time < duration * (1.0 - 1e-12) {
        sim.step(duration - sim.time)?;
    }
    let steps = sim.step_index;
    push_stages(
        &format!(
            "pour-sphere{} to {duration} s ({} particles at the end), {steps} steps",
            if quick { " (quick)" } else { "" },
            sim.complex.particles.len()
        ),
        &sim,
        steps,
        out,
    );
    Ok(())
}

/// Runs the benchmarks.
pub fn run(json: bool, quick: bool, only: Option<&str>) -> Result<ExitCode> {
    if let Some(o) = only {
        if !["work-precision", "solvers", "stages", "replay"].contains(&o) {
            anyhow::bail!(
                "--only must be 'work-precision', 'solvers', 'stages' or 'replay', got '{o}'"
            );
        }
    }
    let want = |part: &str| only.is_none_or(|o| o == part);
    let mut report = Report {
        machine: machine(),
        ..Default::default()
    };
    if want("work-precision") {
        work_precision(quick, &mut report.work_precision);
    }
    if want("stages") {
        demo_stages(&mut report.stages)?;
        pour_stages(quick, &mut report.stages)?;
    }
    if want("solvers") {
        solvers(quick, &mut report.solvers, &mut report.stages)?;
    }
    if want("replay") {
        replay_throughput(&mut report.replay)?;
        crate::bench_corpus::corpus_rows(quick, &mut report.corpus)?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "machine: {}; wall times are medians of {REPEATS} runs\n",
        report.machine
    );
    if !report.work_precision.is_empty() {
        println!("## Work–precision\n");
        println!(
            "| case | resolution | CFL | error | steps | solver iterations | matvec eq. | seconds | note |"
        );
        println!("|---|---|---|---|---|---|---|---|---|");
        for r in &report.work_precision {
            println!(
                "| {} | {} | {} | {} | {} | {} | {:.0} | {:.3} | {} |",
                r.case,
                r.resolution,
                r.cfl,
                r.error
                    .map(|e| format!("{e:.3e}"))
                    .unwrap_or_else(|| "—".into()),
                r.steps,
                r.iterations,
                r.matvec_equivalents,
                r.seconds,
                r.note
            );
        }
        println!();
    }
    if !report.solvers.is_empty() {
        println!(
            "## Solvers (swirling tet blob: median of {REPEATS} warm-started steps after a warm-up step, the direct path one step; relative residual 1e-6)\n"
        );
        println!(
            "| path | particles | stage | solves | iterations/solve | matvec eq./solve | max residual | stage seconds |"
        );
        println!("|---|---|---|---|---|---|---|---|");
        for r in &report.solvers {
            println!(
                "| {} | {} | {} | {} | {:.1} | {:.1} | {:.2e} | {:.3} |",
                r.path,
                r.particles,
                r.stage,
                r.solves,
                r.iterations_per_solve,
                r.matvec_equivalents_per_solve,
                r.relative_residual,
                r.stage_seconds
            );
        }
        println!();
    }
    if !report.replay.is_empty() {
        println!("## Replay throughput (embedded demo)\n");
        println!("| part | size | steps/s | ms per image | seconds |");
        println!("|---|---|---|---|---|");
        for r in &report.replay {
            println!(
                "| {} | {} | {} | {} | {:.2} |",
                r.part,
                r.size,
                r.steps_per_second.map_or("—".into(), |v| format!(
                    "{v:.1} ({} steps)",
                    r.steps.unwrap_or(0)
                )),
                r.milliseconds.map_or("—".into(), |v| format!("{v:.0}")),
                r.seconds
            );
        }
        println!();
    }
    crate::bench_corpus::print(&report.corpus);
    if !report.stages.is_empty() {
        println!("## Stage breakdown\n");
        println!("| scene | stage | seconds/step | share |");
        println!("|---|---|---|---|");
        for r in &report.stages {
            println!(
                "| {} | {} | {:.4} | {:.1} % |",
                r.scene,
                r.stage,
                r.seconds_per_step,
                100.0 * r.share
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
