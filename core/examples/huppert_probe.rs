//! Diagnostic: steps the Huppert scene and prints, per step, Δt, counts, the centre height,
//! the front and the remesh report.
//! `cargo run --release -p furrow-core --example huppert_probe -- CELLS LAYERS TFACTOR [remesh]`
//!
//! `QUARTER=1` runs the isotropic quarter puddle of `huppert-remeshed` instead (CELLS is
//! ignored). `DISK=r0` runs the whole puddle of radius r0 (`STRETCH=s`: columns s times
//! wider than the layers, meshed in the space (1, 1, s)).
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
        if let Some(v) = getf("MINQ") {
            r.min_quality = v;
        }
        if let Some(v) = getf("IMPROVE") {
            r.improve_quality = v;
        }
        if let Some(v) = getf("C_COLL") {
            r.c_coll = v;
        }
        if let Some(v) = getf("C_SPLIT") {
            r.c_split = v;
        }
        if let Some(v) = getf("SNAP") {
            r.snap = v > 0.0;
        }
        if let Some(v) = getf("EMBEDDED") {
            r.collapse_embedded_slivers = v > 0.0;
        }
        r
    });
    let quarter = std::env::var("QUARTER").is_ok();
    let stretch = getf("STRETCH").unwrap_or(1.0);
    if std::env::var("FIT").is_ok() {
        let clock = std::time::Instant::now();
        let disk: Option<f64> = getf("DISK");
        if std::env::var("FIXED_END").is_ok() {
            match furrow_core::verify::huppert::fixed_topology_run(layers, getf("SLIP")) {
                Ok(r) => println!("fixed topology: {:.3} t0; {}", r.end, r.detail),
                Err(e) => println!("fixed topology: error: {e}"),
            }
            return;
        }
        let run = if std::env::var("CASE").is_ok() {
            furrow_core::verify::huppert::run_huppert_remeshed_disk(layers, tf, getf("SLIP"))
        } else if let Some(r0) = getf("ANISO") {
            furrow_core::verify::huppert::run_huppert_of(r0, cells, layers, tf)
        } else if let Some(r0) = disk {
            furrow_core::verify::huppert::run_huppert_disk(r0, layers, stretch, tf, remesh)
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
        furrow_core::verify::huppert::huppert_disk_simulation_slip(
            r0,
            layers,
            stretch,
            remesh,
            getf("SLIP"),
        )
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
    let mut last_dt = sim.settings.max_dt;
    while sim.time < t_end * (1.0 - 1e-12) {
        let mut limit = if first {
            sim.settings.max_dt
        } else {
            t_end - sim.time
        };
        if let Some(g) = getf("DTGROW") {
            limit = limit.min(g * last_dt);
        }
        first = false;
        let t_before = sim.time;
        if let (Some(s0), Some(r)) = (getf("GROW_STRETCH"), sim.settings.remesh.as_mut()) {
            // The meshing stretch follows the film's thinning, h ∝ t^(-1/4).
            r.metric.z = s0 * (sim.time / t0).powf(0.25);
        }
        if getf("REMESH_UNTIL").is_some_and(|n| sim.step_index as f64 >= n) {
            sim.settings.remesh = None;
        }
        match sim.step(limit) {
            Ok(dt) => last_dt = dt,
            Err(e) => {
                println!("error: {e}");
                break;
            }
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
        if std::env::var("LIMIT").is_ok() && sim.step_index % every == 0 {
            // What limits Δt: the shortest edge (CFL) and the inversion guard's element.
            let c = &sim.complex;
            let x = &c.particles.x;
            let v = &c.particles.v;
            let mut short = (f64::INFINITY, 0u32, 0u32);
            let mut guard = (f64::INFINITY, 0usize);
            for (t, tet) in c.tets.iter().enumerate() {
                for i in 0..4 {
                    for j in i + 1..4 {
                        let l = (x[tet[i] as usize] - x[tet[j] as usize]).length();
                        if l < short.0 {
                            short = (l, tet[i], tet[j]);
                        }
                    }
                }
                let alt = furrow_core::mesh::quality::tet_min_altitude(tet.map(|i| x[i as usize]));
                let mut rel = 0.0f64;
                for i in 0..4 {
                    for j in i + 1..4 {
                        rel = rel.max((v[tet[i] as usize] - v[tet[j] as usize]).length());
                    }
                }
                if rel > 0.0 && 0.5 * alt / rel < guard.0 {
                    guard = (0.5 * alt / rel, t);
                }
            }
            let rz = |i: u32| {
                let p = x[i as usize];
                format!(
                    "(r {:.4e} z {:.3e} {:?})",
                    (p.x * p.x + p.y * p.y).sqrt(),
                    p.z,
                    sim.contact[i as usize]
                )
            };
            println!(
                "  shortest edge {:.2e} {} {}",
                short.0,
                rz(short.1),
                rz(short.2)
            );
            // Local CFL (per tet: cfl · its shortest edge / its fastest vertex) and the
            // exact half-volume time of each tet under x + t v.
            let mut local = f64::INFINITY;
            let mut half = (f64::INFINITY, 0usize);
            for (t, tet) in c.tets.iter().enumerate() {
                let mut l = f64::INFINITY;
                let mut sp = 0.0f64;
                for i in 0..4 {
                    sp = sp.max(v[tet[i] as usize].length());
                    for j in i + 1..4 {
                        l = l.min((x[tet[i] as usize] - x[tet[j] as usize]).length());
                    }
                }
                if sp > 0.0 {
                    local = local.min(0.5 * l / sp);
                }
                let vol = |tt: f64| {
                    let p = tet.map(|i| x[i as usize] + tt * v[i as usize]);
                    (p[1] - p[0]).cross(p[2] - p[0]).dot(p[3] - p[0])
                };
                let v0 = vol(0.0);
                let mut tt = 1e-6;
                while tt < 10.0 {
                    if vol(tt) < 0.5 * v0 || vol(tt) > 2.0 * v0 {
                        if tt < half.0 {
                            half = (tt, t);
                        }
                        break;
                    }
                    tt *= 1.2;
                }
            }
            println!(
                "  local cfl dt {local:.2e}; half-volume dt {:.2e} (tet {})",
                half.0, half.1
            );
            if guard.0.is_finite() {
                let tet = c.tets[guard.1];
                let alt = furrow_core::mesh::quality::tet_min_altitude(tet.map(|i| x[i as usize]));
                let m = sim
                    .settings
                    .remesh
                    .as_ref()
                    .map_or(glam::DVec3::ONE, |r| r.metric);
                let mp = tet.map(|i| m * x[i as usize]);
                println!(
                    "  guard dt {:.2e} alt {:.2e} q {:.3} metric q {:.3} dih {:.2} deg at {}",
                    guard.0,
                    alt,
                    furrow_core::mesh::quality::tet_quality(tet.map(|i| x[i as usize])),
                    furrow_core::mesh::quality::tet_quality(mp),
                    furrow_core::mesh::quality::tet_min_dihedral_deg(mp),
                    tet.iter().map(|&i| rz(i)).collect::<Vec<_>>().join(" ")
                );
            }
        }
        if getf("PNG_AT").is_some_and(|n| sim.step_index as f64 == n) {
            // Side view of the rim: edges of the tets whose centroid lies within ±1 mm of the
            // plane y = 0 (x > 0), projected on (x, z); z drawn 4× larger. Fast particles red.
            let (w, h) = (1600u32, 800u32);
            let (x0, x1) = (
                getf("PNG_X0").unwrap_or(0.016),
                getf("PNG_X1").unwrap_or(0.024),
            );
            let zmax = h as f64 * (x1 - x0) / (4.0 * w as f64);
            let mut img = image::RgbImage::new(w, h);
            let c = &sim.complex;
            let px = |p: glam::DVec3| {
                (
                    (p.x - x0) / (x1 - x0) * w as f64,
                    h as f64 - 1.0 - p.z / zmax * h as f64,
                )
            };
            let mut line = |a: glam::DVec3, b: glam::DVec3, col: [u8; 3]| {
                let (pa, pb) = (px(a), px(b));
                let n = ((pb.0 - pa.0).abs().max((pb.1 - pa.1).abs()) as usize).max(1);
                for k in 0..=n {
                    let t = k as f64 / n as f64;
                    let (x, y) = (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1));
                    if x >= 0.0 && y >= 0.0 && (x as u32) < w && (y as u32) < h {
                        img.put_pixel(x as u32, y as u32, image::Rgb(col));
                    }
                }
            };
            let x = &c.particles.x;
            for tet in &c.tets {
                let m = tet.iter().map(|&i| x[i as usize]).sum::<glam::DVec3>() / 4.0;
                if m.y.abs() > 1e-3 || m.x < 0.0 {
                    continue;
                }
                for i in 0..4 {
                    for j in i + 1..4 {
                        line(x[tet[i] as usize], x[tet[j] as usize], [200, 200, 200]);
                    }
                }
            }
            for tri in &c.tris {
                let m = tri.iter().map(|&i| x[i as usize]).sum::<glam::DVec3>() / 3.0;
                if m.y.abs() > 1e-3 || m.x < 0.0 {
                    continue;
                }
                for i in 0..3 {
                    line(
                        x[tri[i] as usize],
                        x[tri[(i + 1) % 3] as usize],
                        [80, 120, 255],
                    );
                }
            }
            for (i, p) in x.iter().enumerate() {
                if p.y.abs() < 1e-3 && p.x > 0.0 && c.particles.v[i].length() > 3e-4 {
                    let (a, b) = px(*p);
                    for dx in -3i32..=3 {
                        for dy in -3i32..=3 {
                            let (u, v) = (a as i32 + dx, b as i32 + dy);
                            if u >= 0 && v >= 0 && (u as u32) < w && (v as u32) < h {
                                img.put_pixel(u as u32, v as u32, image::Rgb([255, 40, 40]));
                            }
                        }
                    }
                }
            }
            let path = std::env::var("PNG").unwrap_or_else(|_| "/tmp/rim.png".into());
            img.save(&path).expect("png");
            println!("  wrote {path}: z up to {zmax:.2e} m");
        }
        if getf("FRONT").is_some() && sim.step_index % every == 0 {
            // The particles beyond the contact line's radius less FRONT (m), by radius.
            let mut near: Vec<(f64, usize)> =
                p.x.iter()
                    .enumerate()
                    .map(|(i, x)| ((x.x * x.x + x.y * x.y).sqrt(), i))
                    .filter(|(r, _)| *r > base - getf("FRONT").unwrap_or(0.0))
                    .collect();
            near.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (r, i) in near.iter().rev().take(16) {
                let x = p.x[*i];
                println!(
                    "  front p{i} r {r:.4e} th {:.1} z {:.3e} v ({:.1e} {:.1e} {:.1e}) tets {} {:?}",
                    x.y.atan2(x.x).to_degrees(),
                    x.z,
                    p.v[*i].x,
                    p.v[*i].y,
                    p.v[*i].z,
                    sim.complex
                        .tets
                        .iter()
                        .filter(|t| t.contains(&(*i as u32)))
                        .count(),
                    sim.contact[*i]
                );
            }
        }
        if sim.step_index % every == 0 {
            let r = &sim.remesh_report;
            println!(
                "{:5} t/t0 {:.4} dt {:.2e} n {} tets {} tris {} segs {} hc {:.4e} rN {:.4e} rM {:.4e} front {:.4e} base {:.4e} vmax {:.2e} | split {} coll {} snap {} flip {} flat {} sliver {}",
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
                r.tets_flattened,
                r.slivers_removed
            );
        }
    }
}
