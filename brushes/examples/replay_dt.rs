//! Diagnostic: which limit sets the replay's Δt, step by step.
//! `cargo run --release -p furrow-brushes --example replay_dt -- FILE [FROM_TIME]`
use furrow_brushes::replay::{self, ReplayOptions};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = std::path::Path::new(&args[1]);
    let from: f64 = args.get(2).map_or(0.0, |s| s.parse().unwrap());
    let mut options = ReplayOptions::default();
    if let Ok(v) = std::env::var("SPACING") {
        options.spacing = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("DRAG") {
        options.implicit_drag = v.parse().unwrap();
    }
    let mut r = replay::load(path, options).expect("loads");
    if std::env::var("NO_REUSE").is_ok() {
        r.sim.settings.preconditioner_reuse = 0;
    }
    if std::env::var("DIRECT").is_ok() {
        r.sim.settings.solver_path = furrow_core::step::SolverPath::Direct;
    }
    let end = r.duration();
    let mut n = 0usize;
    while r.time() < end {
        let sim = &r.sim;
        let p = &sim.complex.particles;
        let (imax, vmax) =
            p.v.iter()
                .enumerate()
                .map(|(i, v)| (i, v.length()))
                .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        let hmin = sim.complex.min_edge_length().unwrap_or(f64::NAN);
        let (z, codim) = (p.x[imax].z, sim.topology().incidence.codimension(imax));
        let cfl = sim.cfl_dt();
        let brush = r.brush.1.dt_limit(r.file.simulation.cfl);
        let dt = match r.step(1.0) {
            Ok(dt) => dt,
            Err(e) => {
                println!("error: {e}");
                return;
            }
        };
        n += 1;
        if r.time() >= from && (n % 10 == 0 || std::env::var("EVERY").is_ok()) {
            println!(
                "t {:.5} dt {:.2e} cfl {:.2e} brush {:.2e} vmax {:.3} (particle {imax} at z {:.2e}, codim {}) hmin {:.2e}",
                r.time(),
                dt,
                cfl,
                brush,
                vmax,
                z,
                codim,
                hmin
            );
        }
    }
}
