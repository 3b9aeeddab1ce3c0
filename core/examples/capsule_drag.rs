//! Experiment: one rigid capsule dragged along a paint layer on the canvas.
use furrow_core::immersed::{Capsule, ImmersedSettings};
use furrow_core::scene::Scene;
use glam::DVec3;

fn main() {
    let scene = r#"
[simulation]
duration = 0.1
cfl = 0.5
max_dt = 1e-3
[[materials]]
name = "paint"
preset = "brush-paint"
[[shapes]]
kind = "sheet"
material = "paint"
origin = [0.0, 0.0, 0.0]
u = [0.02, 0.0, 0.0]
v = [0.0, 0.01, 0.0]
cells = [80, 40]
thickness = 5e-4
[remesh]
rupture_thickness = 2e-6
[[solids]]
name = "canvas"
shape = "plane"
normal = [0.0, 0.0, 1.0]
"#;
    let mut sc = Scene::parse(scene, "drag").unwrap();
    let mut sim = sc
        .build()
        .unwrap()
        .with_immersed(ImmersedSettings::default());
    let r = 1e-4;
    let speed = 0.05;
    let m0 = sim.complex.particles.total_mass();
    let v0: f64 = sim
        .complex
        .particles
        .mass
        .iter()
        .zip(&sim.complex.particles.density)
        .map(|(m, r)| m / r)
        .sum();
    let mut t = 0.0;
    while t < 0.1 {
        let dt = sim.cfl_dt().min(0.25 * r / speed);
        let x0 = 0.002 + speed * (t + dt);
        let v = DVec3::new(speed, 0.0, 0.0);
        sim.immersed.as_mut().unwrap().capsules = (0..6)
            .map(|k| Capsule {
                a: DVec3::new(x0 + k as f64 * 1e-3, 0.005, r),
                b: DVec3::new(x0 + (k + 1) as f64 * 1e-3, 0.005, r),
                va: v,
                vb: v,
                radius: r,
            })
            .collect();
        let dt = sim.step(dt).unwrap();
        t += dt;
        if sim.step_index % 25 == 0 {
            let im = sim.immersed.as_ref().unwrap().last;
            let st = sim
                .solve_stats
                .solves
                .iter()
                .map(|s| (s.stage, s.iterations))
                .collect::<Vec<_>>();
            sim.solve_stats.solves.clear();
            let times: Vec<_> = sim
                .stage_times
                .entries
                .iter()
                .map(|(n, t)| format!("{n}:{t:.2}"))
                .collect();
            sim.stage_times = Default::default();
            let p = &sim.complex.particles;
            let (imax, vmax) =
                p.v.iter()
                    .enumerate()
                    .map(|(i, v)| (i, v.length()))
                    .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            println!(
                "  vmax {vmax:.3e} at {imax} x {:?} λ {:.3e} contact {:?}",
                p.x[imax], p.thickness[imax], sim.contact[imax]
            );
            let c = &sim.complex;
            println!(
                "  tris {} segs {} pts {}",
                c.tris.len(),
                c.segs.len(),
                c.particles.len()
            );
            println!(
                "step {} t {t:.4} dt {dt:.2e} {:?} {:?} {:?}",
                sim.step_index, im, st, times
            );
        }
    }
    let p = &sim.complex.particles;
    println!("mass err {:.2e}", (p.total_mass() - m0).abs() / m0);
    let vol = sim.volume().unwrap();
    println!("vol drift {:.2e}", (vol - v0) / v0);
    // Profile across y at x = 5 mm (behind the fiber start).
    let p = &sim.complex.particles;
    let mut prof: Vec<(f64, f64, f64)> = (0..p.len())
        .filter(|&i| (p.x[i].x - 0.005).abs() < 1.3e-4)
        .map(|i| (p.x[i].y, p.thickness[i], p.x[i].z))
        .collect();
    prof.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (y, l, z) in prof {
        if (y - 0.005).abs() < 1.5e-3 {
            println!("y {:.3} mm  λ {:.3} mm z {:.3e}", y * 1e3, l * 1e3, z);
        }
    }
}
