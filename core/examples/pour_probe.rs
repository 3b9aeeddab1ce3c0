//! Diagnostic: steps the pour scene (`assets/scenes/pour-sphere.toml`, paper Fig. 3) and
//! prints, per step, Δt, counts, the fastest particle and the pressure solve's iterations;
//! on a failure (or at `TEND`) it reports the worst elements and particles.
//!
//! `cargo run --release -p furrow-core --example pour_probe`
//!
//! Environment: `SOURCES=1,2` keeps only those sources (0-based); `CFL=…` and `MAXDT=…`
//! override the scene; `NOREMESH=1` turns remeshing off; `CSNAP=…` overrides the snap threshold; `TEND=…` stops early; `EVERY=n`
//! prints every n-th step; `VOL=1` adds the volume error of `pour-codims` to each printed
//! step (`OPS=1` also the remesh operations since the last printed step); `QUICK=1` runs the quick variant; `CASE=1` runs the
//! `pour-codims` verification case instead and prints its figures.
use furrow_core::complex::volumes::ElementGeometry;
use furrow_core::mesh::quality::{tet_min_altitude, tet_quality, tri_min_altitude};
use furrow_core::step::{ContactState, Simulation};
use furrow_core::verify::pour_codims::pour_scene;

fn env<T: std::str::FromStr>(k: &str) -> Option<T> {
    std::env::var(k).ok().and_then(|s| s.parse().ok())
}

fn main() {
    if std::env::var("CASE").is_ok() {
        // The verification case itself (full scene unless QUICK), with its figures.
        let clock = std::time::Instant::now();
        let quick = std::env::var("QUICK").is_ok();
        for r in furrow_core::verify::pour_codims::case(quick) {
            println!("{r:?}");
        }
        println!("wall {:.1} s", clock.elapsed().as_secs_f64());
        return;
    }
    let mut scene = pour_scene(std::env::var("QUICK").is_ok()).expect("scene");
    if let Ok(s) = std::env::var("SOURCES") {
        let keep: Vec<usize> = s.split(',').filter_map(|x| x.parse().ok()).collect();
        let all = std::mem::take(&mut scene.sources);
        scene.sources = all
            .into_iter()
            .enumerate()
            .filter(|(k, _)| keep.contains(k))
            .map(|(_, s)| s)
            .collect();
    }
    if let Some(c) = env("CFL") {
        scene.simulation.cfl = c;
    }
    if let Some(c) = env("MAXDT") {
        scene.simulation.max_dt = c;
    }
    if let Some(c) = env("VC") {
        scene.simulation.volume_correction = c;
    }
    if let (Some(c), Some(r)) = (env::<f64>("CSNAP"), scene.remesh.as_mut()) {
        r.c_snap = Some(c);
    }
    if std::env::var("NOREMESH").is_ok() {
        scene.remesh = None;
    }
    let t_end: f64 = env("TEND").unwrap_or(scene.simulation.duration);
    let every: u64 = env("EVERY").unwrap_or(1);
    // From this step on, print every step and describe the fastest particle.
    let detail_from: u64 = env("FROM").unwrap_or(u64::MAX);
    let stop_after: u64 = env("UNTIL").unwrap_or(u64::MAX);
    let mut sim = scene.build().expect("build");
    println!("remesh: {:?}", sim.settings.remesh.is_some());
    // From this step on, no volume correction (to isolate its part in a failure).
    let vc_off_from: u64 = env("VCOFF").unwrap_or(u64::MAX);
    let mut last_ops = sim.remesh_report;
    while sim.time < t_end * (1.0 - 1e-12) {
        if sim.step_index >= vc_off_from {
            sim.settings.volume_correction = 0.0;
        }
        let r = sim.step(t_end - sim.time);
        let stats = std::mem::take(&mut sim.solve_stats);
        let p = &sim.complex.particles;
        let (imax, vmax) =
            p.v.iter()
                .enumerate()
                .map(|(i, v)| (i, v.length()))
                .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        let detailed = sim.step_index >= detail_from;
        if sim.step_index % every == 0 || r.is_err() || detailed {
            // VOL=1: the volume error |Σ W − Σ m/ρ| / Σ m/ρ the `pour-codims` case checks.
            let drift = if std::env::var("VOL").is_ok() && r.is_ok() {
                let w = sim.volume().unwrap_or(f64::NAN);
                let q = &sim.complex.particles;
                let mv: f64 = q.mass.iter().zip(&q.density).map(|(m, r)| m / r).sum();
                format!(" drift {:+.2e}", (w - mv) / mv)
            } else {
                String::new()
            };
            let ops = if std::env::var("OPS").is_ok() {
                let r = sim.remesh_report;
                let d = |a: usize, b: usize| a - b;
                let o = last_ops;
                last_ops = r;
                format!(
                    " ops split {} coll {} snap {} flip {} flat {} thin {} drop {} clean {}",
                    d(r.splits, o.splits),
                    d(r.collapses, o.collapses),
                    d(r.snaps, o.snaps),
                    d(r.flips, o.flips),
                    d(r.tets_flattened, o.tets_flattened),
                    d(r.triangles_thinned, o.triangles_thinned),
                    d(r.droplets, o.droplets),
                    d(r.cleaned, o.cleaned)
                )
            } else {
                String::new()
            };
            // VOLSPLIT=1: Σ (W − m/ρ) over pure-tet, mixed (tet and sheet or filament) and
            // pure codimensional particles, relative to Σ m/ρ.
            let split = if std::env::var("VOLSPLIT").is_ok() && r.is_ok() {
                match sim.measure() {
                    Ok(frame) => {
                        let cv = &frame.volumes;
                        let q = &sim.complex.particles;
                        let mv: f64 = q.mass.iter().zip(&q.density).map(|(m, r)| m / r).sum();
                        let mut parts = [0.0f64; 3];
                        for i in 0..q.len() {
                            let e = cv.w[i] - q.mass[i] / q.density[i];
                            let codim = cv.tri_share[i] > 0.0 || cv.seg_share[i] > 0.0;
                            let k = match (cv.tet_share[i] > 0.0, codim) {
                                (true, false) => 0,
                                (true, true) => 1,
                                _ => 2,
                            };
                            parts[k] += e;
                        }
                        format!(
                            " tet {:+.2e} mixed {:+.2e} codim {:+.2e}",
                            parts[0] / mv,
                            parts[1] / mv,
                            parts[2] / mv
                        )
                    }
                    Err(_) => String::new(),
                }
            } else {
                String::new()
            };
            let drift = drift + &ops + &split;
            let p = &sim.complex.particles;
            let (_, nt, nf, ns, np) = sim.complex.counts(&sim.topology().incidence);
            let pr: Vec<String> = stats
                .solves
                .iter()
                .map(|s| {
                    format!(
                        "{}:{}/{:.0e}",
                        &s.stage[..3],
                        s.iterations,
                        s.relative_residual
                    )
                })
                .collect();
            println!(
                "step {} t {:.5} dt {:.2e} n {} tets {} tris {} segs {} pts {} vmax {:.3} (p{} mat {}){} {}",
                sim.step_index,
                sim.time,
                r.as_ref().copied().unwrap_or(f64::NAN),
                p.len(),
                nt,
                nf,
                ns,
                np,
                vmax,
                imax,
                p.material.get(imax).copied().unwrap_or(0),
                drift,
                pr.join(" ")
            );
        }
        if detailed {
            let (frame_ok, line) = describe(&mut sim, imax);
            if frame_ok {
                println!("    fastest: {line}");
            }
        }
        if let Err(e) = r {
            println!("error: {e}");
            report(&mut sim);
            return;
        }
        if sim.step_index >= stop_after {
            break;
        }
    }
    report(&mut sim);
}

/// One particle's figures (measuring the complex anew).
fn describe(sim: &mut Simulation, i: usize) -> (bool, String) {
    let Ok(frame) = sim.measure() else {
        return (false, String::new());
    };
    let p = &sim.complex.particles;
    let cv = &frame.volumes;
    let inc = &sim.topology().incidence;
    let rest = p.mass[i] / p.density[i];
    (
        true,
        format!(
            "p{i} mat {} x [{:.4} {:.4} {:.4}] v [{:.3} {:.3} {:.3}] W/rest {:.3} tets {} tris {} \
             segs {} λ {:.2e} μ {:.2e} γ̇ {:.2e} {:?}",
            p.material[i],
            p.x[i].x,
            p.x[i].y,
            p.x[i].z,
            p.v[i].x,
            p.v[i].y,
            p.v[i].z,
            cv.w[i] / rest,
            inc.tets(i).len(),
            inc.tris(i).len(),
            inc.segs(i).len(),
            p.thickness[i],
            sim.viscosity[i],
            sim.shear_rate[i],
            sim.contact[i]
        ),
    )
}

/// The worst elements and particles now.
fn report(sim: &mut Simulation) {
    let frame = match sim.measure() {
        Ok(f) => f,
        Err(e) => {
            println!("measure failed: {e}");
            return;
        }
    };
    let c = &sim.complex;
    let p = &c.particles;
    let geo: &ElementGeometry = &frame.geometry;
    let cv = &frame.volumes;
    let desc = |i: usize| {
        let rest = p.mass[i] / p.density[i];
        format!(
            "p{i} mat {} x [{:.4} {:.4} {:.4}] |v| {:.3} W {:.2e} rest {:.2e} (W/rest {:.3}) \
             V {:.2e} A {:.2e} L {:.2e} λ {:.2e} h {:.2e} μ {:.2e} γ̇ {:.2e} {}",
            p.material[i],
            p.x[i].x,
            p.x[i].y,
            p.x[i].z,
            p.v[i].length(),
            cv.w[i],
            rest,
            cv.w[i] / rest,
            cv.tet_share[i],
            cv.tri_share[i],
            cv.seg_share[i],
            p.thickness[i],
            p.length_scale[i],
            sim.viscosity.get(i).copied().unwrap_or(0.0),
            sim.shear_rate.get(i).copied().unwrap_or(0.0),
            match sim.contact.get(i) {
                Some(ContactState::Free) | None => "free",
                Some(ContactState::Sliding { .. }) => "sliding",
                Some(ContactState::Stuck { .. }) => "stuck",
            }
        )
    };
    // Worst tets by quality.
    let mut tq: Vec<(f64, usize)> = c
        .tets
        .iter()
        .enumerate()
        .map(|(t, tet)| (tet_quality(tet.map(|v| p.x[v as usize])), t))
        .collect();
    tq.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!("worst tets (quality, altitude, volume, vertex h):");
    for &(q, t) in tq.iter().take(6) {
        let tet = c.tets[t];
        let alt = tet_min_altitude(tet.map(|v| p.x[v as usize]));
        println!(
            "  tet {t} q {q:.3e} alt {alt:.2e} V {:.2e} verts {:?} h {:.2e}",
            geo.tet_vol[t], tet, p.length_scale[tet[0] as usize]
        );
    }
    let mut fq: Vec<(f64, usize)> = c
        .tris
        .iter()
        .enumerate()
        .map(|(f, tri)| {
            let alt = tri_min_altitude(tri.map(|v| p.x[v as usize]));
            (alt, f)
        })
        .collect();
    fq.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!("smallest triangle altitudes:");
    for &(a, f) in fq.iter().take(6) {
        println!(
            "  tri {f} alt {a:.2e} A {:.2e} verts {:?}",
            geo.tri_area[f], c.tris[f]
        );
    }
    let mut ws: Vec<(f64, usize)> = (0..p.len())
        .map(|i| (cv.w[i] / (p.mass[i] / p.density[i]), i))
        .collect();
    ws.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!("smallest W/rest:");
    for &(_, i) in ws.iter().take(8) {
        println!("  {}", desc(i));
    }
    println!("largest W/rest:");
    for &(_, i) in ws.iter().rev().take(4) {
        println!("  {}", desc(i));
    }
    let mut wabs: Vec<(f64, usize)> = (0..p.len()).map(|i| (cv.w[i], i)).collect();
    wabs.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!("smallest W:");
    for &(_, i) in wabs.iter().take(6) {
        println!("  {}", desc(i));
    }
    let mut vs: Vec<(f64, usize)> = (0..p.len()).map(|i| (p.v[i].length(), i)).collect();
    vs.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!("fastest:");
    for &(_, i) in vs.iter().take(8) {
        println!("  {}", desc(i));
    }
    let (mu_lo, mu_hi) = sim
        .viscosity
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, &m| (a.0.min(m), a.1.max(m)));
    let contacts = sim
        .contact
        .iter()
        .filter(|c| !matches!(c, ContactState::Free))
        .count();
    println!(
        "μ range {mu_lo:.2e} .. {mu_hi:.2e}; in contact {contacts}; dofs {}",
        sim.topology().dofs.len
    );
}
