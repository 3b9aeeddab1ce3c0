//! Diagnostic: steps the Huppert scene and prints, per step, Δt, counts, the centre height,
//! the front and the remesh report.
//! `cargo run --release -p furrow-core --example huppert_probe -- CELLS LAYERS TFACTOR [remesh]`
//!
//! `QUARTER=1` runs the isotropic quarter puddle of `huppert-remeshed` instead (CELLS is
//! ignored).
use furrow_core::verify::huppert::{huppert_quarter_simulation, huppert_simulation};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let cells: usize = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(16);
    let layers: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    let tf: f64 = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(8.0);
    let getf = |k: &str| std::env::var(k).ok().and_then(|s| s.parse::<f64>().ok());
    let remesh = a.get(4).map(|_| {
        let mut r = furrow_core::mesh::RemeshSettings::default();
        if let Some(v) = getf("C_FLAT") {
            r.c_flat = v;
        }
        if let Some(v) = getf("MIN_DIH") {
            r.min_dihedral_deg = v;
        }
        if let Some(v) = getf("SNAP") {
            r.snap = v > 0.0;
        }
        r
    });
    let quarter = std::env::var("QUARTER").is_ok();
    if std::env::var("FIT").is_ok() {
        let clock = std::time::Instant::now();
        let disk: Option<f64> = getf("DISK");
        let run = if let Some(r0) = getf("ANISO") {
            furrow_core::verify::huppert::run_huppert_of(r0, cells, layers, tf)
        } else if let Some(r0) = disk {
            furrow_core::verify::huppert::run_huppert_disk(r0, layers, tf, remesh)
        } else if quarter {
            furrow_core::verify::huppert::run_huppert_remeshed(
                layers,
                tf,
                remesh.unwrap_or_default(),
            )
        } else {
            furrow_core::verify::huppert::run_huppert_with(cells, layers, tf, None, remesh)
        };
        match run {
            Ok(r) => println!("{} | {:.1} s", r.detail, clock.elapsed().as_secs_f64()),
            Err(e) => println!("error: {e} | {:.1} s", clock.elapsed().as_secs_f64()),
        }
        return;
    }
    let every: u64 = std::env::var("EVERY")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let (mut sim, t0) = if let Some(r0) = getf("DISK") {
        furrow_core::verify::huppert::huppert_disk_simulation(r0, layers, remesh)
    } else if quarter {
        huppert_quarter_simulation(layers, remesh)
    } else {
        huppert_simulation(cells, layers, tf, None, remesh)
    };
    if let Some(m) = getf("MARGIN") {
        sim.settings.contact.margin = m;
    }
    if let Some(vc) = getf("VC") {
        sim.settings.volume_correction = vc;
    }
    if let Some(h) = getf("LS") {
        sim.complex
            .particles
            .length_scale
            .iter_mut()
            .for_each(|l| *l = h);
    }
    if let Some(n) = std::env::var("DTDIV")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
    {
        sim.settings.max_dt = t0 / n;
    }
    let v = sim.volume().unwrap() * if quarter { 4.0 } else { 1.0 };
    let t_end = tf * t0;
    let mut first = true;
    while sim.time < t_end * (1.0 - 1e-12) {
        let limit = if first {
            sim.settings.max_dt
        } else {
            t_end - sim.time
        };
        first = false;
        let t_before = sim.time;
        if let Err(e) = sim.step(limit) {
            println!("error: {e}");
            break;
        }
        let p = &sim.complex.particles;
        let hc = p.x.iter().map(|x| x.z).fold(0.0, f64::max);
        let rn = (4.0 * v / (3.0 * std::f64::consts::PI * hc)).sqrt();
        let front =
            p.x.iter()
                .map(|x| (x.x * x.x + x.y * x.y).sqrt())
                .fold(0.0, f64::max);
        let base =
            p.x.iter()
                .filter(|x| x.z < 1e-5)
                .map(|x| (x.x * x.x + x.y * x.y).sqrt())
                .fold(0.0, f64::max);
        let vmax = p.v.iter().map(|v| v.length()).fold(0.0, f64::max);
        // r_N from the radial second moment: for the similarity profile Σ m r²/Σ m = (3/7) r_N².
        let m2 =
            p.x.iter()
                .zip(&p.mass)
                .map(|(x, m)| m * (x.x * x.x + x.y * x.y))
                .sum::<f64>()
                / p.mass.iter().sum::<f64>();
        let rm = (7.0 / 3.0 * m2).sqrt();
        if std::env::var("TOP").is_ok() {
            let (k, x) =
                p.x.iter()
                    .enumerate()
                    .max_by(|a, b| a.1.z.total_cmp(&b.1.z))
                    .expect("particles");
            println!(
                "  top p{k} x {:.3e} y {:.3e} z {:.5e} v {:?} contact {:?}",
                x.x, x.y, x.z, p.v[k], sim.contact[k]
            );
        }
        if let Some(bin) = getf("PROFILE") {
            // Top height in bins of r: on the plane x = 0, on y = 0, and off both.
            let mut rows = [[0.0f64; 12]; 3];
            for x in &p.x {
                let r = (x.x * x.x + x.y * x.y).sqrt();
                let b = (r / bin) as usize;
                let set = if x.x.abs() < 1e-7 {
                    0
                } else if x.y.abs() < 1e-7 {
                    1
                } else {
                    2
                };
                if b < 12 {
                    rows[set][b] = rows[set][b].max(x.z);
                }
            }
            for (name, row) in ["x=0", "y=0", "off"].iter().zip(rows) {
                let cells: Vec<String> = row.iter().map(|z| format!("{:.3}", z * 1e3)).collect();
                println!("  top mm {name}: {}", cells.join(" "));
            }
        }
        if let Some(th) = getf("SPIKE") {
            let c = &sim.complex;
            let mut shown = 0;
            for i in 0..c.particles.len() {
                let v = c.particles.v[i];
                if v.length() > th && shown < 3 {
                    shown += 1;
                    let x = c.particles.x[i];
                    let nt = c.tets.iter().filter(|t| t.contains(&(i as u32))).count();
                    let nf = c.tris.iter().filter(|t| t.contains(&(i as u32))).count();
                    let ns = c.segs.iter().filter(|t| t.contains(&(i as u32))).count();
                    println!(
                        "  spike p{i} r {:.4e} z {:.4e} |v| {:.2e} v {:?} thick {:.2e} mass {:.2e} tets {nt} tris {nf} segs {ns} contact {:?}",
                        (x.x * x.x + x.y * x.y).sqrt(),
                        x.z,
                        v.length(),
                        v,
                        c.particles.thickness[i],
                        c.particles.mass[i],
                        sim.contact[i]
                    );
                }
            }
        }
        if sim.time - t_before < 1e-6 * t0 {
            let c = &sim.complex;
            let mut worst = (f64::INFINITY, 0);
            for (t, tet) in c.tets.iter().enumerate() {
                let q =
                    furrow_core::mesh::quality::tet_quality(tet.map(|i| c.particles.x[i as usize]));
                if q < worst.0 {
                    worst = (q, t);
                }
            }
            let tet = c.tets[worst.1];
            println!("stall: worst tet {} quality {:.2e}", worst.1, worst.0);
            for &i in &tet {
                let x = c.particles.x[i as usize];
                println!(
                    "  p{i} r {:.4e} z {:.4e} v {:?} contact {:?}",
                    (x.x * x.x + x.y * x.y).sqrt(),
                    x.z,
                    c.particles.v[i as usize],
                    sim.contact[i as usize]
                );
            }
            break;
        }
        if sim.step_index % every == 0 {
            let r = &sim.remesh_report;
            println!(
                "{:5} t/t0 {:.4} dt {:.2e} n {} tets {} tris {} segs {} hc {:.4e} rN {:.4e} rM {:.4e} front {:.4e} base {:.4e} vmax {:.2e} | split {} coll {} snap {} flip {} flat {}",
                sim.step_index,
                sim.time / t0,
                sim.time - t_before,
                p.len(),
                sim.complex.tets.len(),
                sim.complex.tris.len(),
                sim.complex.segs.len(),
                hc,
                rn,
                rm,
                front,
                base,
                vmax,
                r.splits,
                r.collapses,
                r.snaps,
                r.flips,
                r.tets_flattened
            );
        }
    }
}
