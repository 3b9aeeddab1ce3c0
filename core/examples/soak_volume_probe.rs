//! Diagnostic: the remesh soak with the measured volume (Σ W_n as the thickness update
//! leaves it) booked per operation kind, to find which operation leaks volume.
//! `cargo run --release -p furrow-core --example soak_volume_probe -- CELLS STEPS EVERY`
use std::collections::BTreeMap;

use furrow_core::mesh::editor::MeshEditor;
use furrow_core::mesh::{RemeshSettings, remesh_observed};
use furrow_core::verify::remesh_soak::measured_volume;

/// Σ W_n of the editor's live state, as `update_thickness` with no floor would leave it:
/// tet-only particles their tet share, codimensional ones max(m/ρ, tet share), points m/ρ.
fn editor_volume(ed: &MeshEditor) -> f64 {
    let (g, x) = editor_split(ed);
    g + x
}

/// (Σ tet shares, Σ over codimensional particles and points of W − tet share).
fn editor_split(ed: &MeshEditor) -> (f64, f64) {
    per_particle(ed)
        .iter()
        .fold((0.0, 0.0), |(g, x), p| (g + p.0, x + p.1))
}

/// Per particle: (tet share, codim volume max(0, m/ρ − share) or m/ρ for a point, λ, codim?).
fn per_particle(ed: &MeshEditor) -> Vec<(f64, f64, f64, bool)> {
    let c = &ed.complex;
    (0..ed.len() as u32)
        .map(|i| {
            if ed.is_dead(i) {
                return (0.0, 0.0, 0.0, false);
            }
            let share: f64 = ed
                .tets_of(i)
                .iter()
                .map(|&t| ed.tet_volume(c.tets[t as usize]).abs() / 4.0)
                .sum();
            let m_rho = c.particles.mass[i as usize] / c.particles.density[i as usize];
            let lam = c.particles.thickness[i as usize];
            if ed.is_point(i) {
                (0.0, m_rho, lam, true)
            } else if !ed.tris_of(i).is_empty() || !ed.segs_of(i).is_empty() {
                (share, (m_rho - share).max(0.0), lam, true)
            } else {
                (share, 0.0, lam, false)
            }
        })
        .collect()
}

fn main() {
    let watch: Option<String> = std::env::var("WATCH").ok();
    let mut printed = 0usize;
    let a: Vec<String> = std::env::args().collect();
    let cells: usize = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(16);
    let steps: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let every: usize = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(100);
    let (mut c, field, dt) = furrow_core::verify::remesh_soak::soak_start(cells, 2015);
    let settings = RemeshSettings {
        // NOKEEP=1: operations keep their counting-rule change (as before they gave it back).
        give_back_volume: std::env::var("NOKEEP").is_err(),
        ..RemeshSettings::default()
    };
    let v0 = measured_volume(&mut c, 0.0).unwrap();
    // SURF=f: the surface length-scale rule with factor f, applied every step (FAST only).
    let surf: Option<f64> = std::env::var("SURF").ok().and_then(|s| s.parse().ok());
    let clock = std::time::Instant::now();
    // kind -> (count, signed sum, abs sum) of relative volume changes.
    let mut book: BTreeMap<&'static str, (usize, f64, f64)> = BTreeMap::new();
    // kind -> (signed geometric change, signed codim-excess change).
    let mut book2: BTreeMap<&'static str, (f64, f64)> = BTreeMap::new();
    let mut t = 0.0;
    let mut split = (0.0, 0.0);
    let mut split_gx = (0.0, 0.0);
    let mut split_ops = furrow_core::mesh::RemeshReport::default();
    for step in 0..steps {
        if std::env::var("SPLIT").is_ok() {
            // Per step: the advection's and the remesh's volume change, summed.
            let v_a = measured_volume(&mut c.clone(), 0.0).unwrap();
            for x in c.particles.x.iter_mut() {
                *x = field.advect(*x, t, dt);
            }
            t += dt;
            let v_b = measured_volume(&mut c.clone(), 0.0).unwrap();
            let gx_b = editor_split(&MeshEditor::new(c.clone()));
            let (next, _, rep) = furrow_core::mesh::remesh(c, &settings);
            c = next;
            let v_c = measured_volume(&mut c.clone(), 0.0).unwrap();
            let gx_c = editor_split(&MeshEditor::new(c.clone()));
            split.0 += (v_b - v_a) / v0;
            split.1 += (v_c - v_b) / v0;
            // The remesh's change split into tet geometry and codimensional excess.
            split_gx.0 += (gx_c.0 - gx_b.0) / v0;
            split_gx.1 += (gx_c.1 - gx_b.1) / v0;
            split_ops += rep;
            if every > 0 && (step + 1) % every == 0 {
                println!(
                    "step {}: drift {:+.3e} advect {:+.3e} remesh {:+.3e} (tets {:+.3e} codim {:+.3e}) ops {:?}",
                    step + 1,
                    (v_c - v0) / v0,
                    split.0,
                    split.1,
                    split_gx.0,
                    split_gx.1,
                    split_ops
                );
            }
            continue;
        }
        if std::env::var("FAST").is_ok() {
            // Only the drift every `every` steps (no per-operation book).
            for x in c.particles.x.iter_mut() {
                *x = field.advect(*x, t, dt);
            }
            t += dt;
            if let Some(f) = surf {
                let rules = furrow_core::mesh::length_scale::LengthScaleRules {
                    surface_factor: f,
                    ..furrow_core::verify::remesh_soak::soak_rules(cells)
                };
                let inc = furrow_core::complex::Incidence::new(&c);
                rules.apply(&mut c, &inc, &[], t);
            }
            c = furrow_core::mesh::remesh(c, &settings).0;
            if every > 0 && (step + 1) % every == 0 {
                let v = measured_volume(&mut c.clone(), 0.0).unwrap();
                println!(
                    "step {}: drift {:+.3e} particles {} tets {} {:.1} s",
                    step + 1,
                    (v - v0) / v0,
                    c.particles.len(),
                    c.tets.len(),
                    clock.elapsed().as_secs_f64()
                );
            }
            continue;
        }
        let before = MeshEditor::new(c.clone());
        let vb = editor_volume(&before);
        drop(before);
        for x in c.particles.x.iter_mut() {
            *x = field.advect(*x, t, dt);
        }
        t += dt;
        if std::env::var("THICK").is_ok() {
            // As the simulator does once a step: the thickness update before remeshing.
            measured_volume(&mut c, 0.0).unwrap();
        }
        let ed = MeshEditor::new(c.clone());
        let mut last = editor_volume(&ed);
        drop(ed);
        let e = book.entry("advect").or_default();
        e.0 += 1;
        e.1 += (last - vb) / v0;
        e.2 += ((last - vb) / v0).abs();
        if std::env::var("NOREMESH").is_ok() {
            if every > 0 && (step + 1) % every == 0 {
                let v = measured_volume(&mut c.clone(), 0.0).unwrap();
                println!("step {}: drift {:+.3e}", step + 1, (v - v0) / v0);
            }
            continue;
        }
        let mut lastgx = editor_split(&MeshEditor::new(c.clone()));
        let mut lastpp = if watch.is_some() {
            per_particle(&MeshEditor::new(c.clone()))
        } else {
            Vec::new()
        };
        let (next, _, _) = remesh_observed(c, &settings, &mut |ed, op| {
            let gx = editor_split(ed);
            if let Some(w) = &watch {
                let pp = per_particle(ed);
                if op == w.as_str()
                    && ((gx.0 + gx.1 - lastgx.0 - lastgx.1) / v0).abs() > 1e-6
                    && printed < 12
                {
                    printed += 1;
                    println!(
                        "step {step} {op}: codim change {:+.3e} total {:+.3e}",
                        (gx.1 - lastgx.1) / v0,
                        (gx.0 + gx.1 - lastgx.0 - lastgx.1) / v0
                    );
                    for (i, now) in pp.iter().enumerate() {
                        let before = lastpp.get(i).copied().unwrap_or((0.0, 0.0, 0.0, false));
                        if (now.1 - before.1).abs() > 1e-12
                            || (now.0 - before.0).abs() > 1e-12
                            || i >= lastpp.len()
                        {
                            let m = ed.complex.particles.mass[i] / 1000.0;
                            println!(
                                "   p{i}: share {:.3e}->{:.3e} codim {:.3e}->{:.3e} (m/rho now {:.3e}) lam {:.2e}->{:.2e} {}->{} tris {} segs {} tets {}",
                                before.0,
                                now.0,
                                before.1,
                                now.1,
                                m,
                                before.2,
                                now.2,
                                before.3,
                                now.3,
                                ed.tris_of(i as u32).len(),
                                ed.segs_of(i as u32).len(),
                                ed.tets_of(i as u32).len()
                            );
                        }
                    }
                }
                lastpp = pp;
            }
            let e2 = book2.entry(op).or_default();
            e2.0 += (gx.0 - lastgx.0) / v0;
            e2.1 += (gx.1 - lastgx.1) / v0;
            lastgx = gx;
            let v = editor_volume(ed);
            let e = book.entry(op).or_default();
            e.0 += 1;
            e.1 += (v - last) / v0;
            e.2 += ((v - last) / v0).abs();
            last = v;
        });
        c = next;
        if every > 0 && (step + 1) % every == 0 {
            let v = measured_volume(&mut c.clone(), 0.0).unwrap();
            println!(
                "step {}: drift {:+.3e} (editor measure {:+.3e})",
                step + 1,
                (v - v0) / v0,
                (last - v0) / v0
            );
            for (k, (n, s, ab)) in &book {
                let (g, x) = book2.get(k).copied().unwrap_or_default();
                println!(
                    "  {k:18} n {n:8} signed {s:+.3e} abs {ab:.3e}  geometric {g:+.3e} codim {x:+.3e}"
                );
            }
        }
    }
}
