//! Diagnostic: a periodic layer at rest on the canvas (the `rest` case's layer at the
//! Huppert puddle's height, viscosity and time step) with its particles jittered, to see
//! whether an irregular mesh keeps hydrostatic balance: any speed is spurious.
//! `cargo run --release -p furrow-core --example rest_irregular_probe -- JITTER [DT] [STEPS] [N] [LAYERS]`
//!
//! `WALLS=1`: not periodic, a tank with frictionless walls on its four sides instead
//! (`WALLS=x`: walls on x = 0 and x = L, periodic in y); `MIRROR=1` builds the mirrored
//! lattice; `MU` sets the viscosity; `TOL`, `DIRECT` the pressure solve; `CHECK_G` checks the
//! gradient on the hydrostatic pressure; `DIV`, `STATES` print the divergence and the
//! particles by the wall after each step.
#![allow(clippy::needless_range_loop)]
use furrow_core::complex::Domain;
use furrow_core::scene::build;
use furrow_core::verify::common::{self, attr, newtonian};
use furrow_core::verify::film::canvas;
use furrow_core::verify::smooth_field::SplitMix;
use glam::DVec3;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |k: usize, d: f64| a.get(k).and_then(|s| s.parse().ok()).unwrap_or(d);
    let jitter = arg(1, 0.2);
    let dt = arg(2, 0.57);
    let steps = arg(3, 5.0) as usize;
    let n = arg(4, 6.0) as usize;
    let layers = arg(5, 6.0) as usize;
    let h = 2e-3;
    let dz = h / layers as f64;
    let dx = dz * 2.0;
    let lx = n as f64 * dx;
    let walls = std::env::var("WALLS").is_ok();
    // WALLS=x: walls on x = 0 and x = L only, periodic in y.
    let x_only = std::env::var("WALLS").is_ok_and(|w| w == "x");
    let mut c = common::complex(if walls {
        Domain {
            period: [0.0, if x_only { lx } else { 0.0 }, 0.0],
        }
    } else {
        Domain {
            period: [lx, lx, 0.0],
        }
    });
    let block = if std::env::var("MIRROR").is_ok() {
        build::add_mirrored_tet_block
    } else {
        build::add_tet_block
    };
    block(
        &mut c,
        DVec3::ZERO,
        DVec3::new(lx, lx, h),
        [n, n, layers],
        [!walls, !walls || x_only, false],
        attr(1000.0, dx),
        &|_| true,
    );
    let mut rng = SplitMix::new(7);
    for x in c.particles.x.iter_mut() {
        x.x += jitter * dx * rng.range(-0.5, 0.5);
        x.y += jitter * dx * rng.range(-0.5, 0.5);
        if x.z > 1e-9 && x.z < h - 1e-9 {
            x.z += jitter * dz * rng.range(-0.5, 0.5);
        }
    }
    // Rest masses: m = ρ W at the jittered positions (no volume correction pull).
    {
        use furrow_core::complex::volumes::ElementGeometry;
        use furrow_core::complex::{ControlVolumes, DofMap, Incidence};
        let inc = Incidence::new(&c);
        let geo = ElementGeometry::new(&c).expect("geometry");
        let dofs = DofMap::new(&c, &inc);
        let cv = ControlVolumes::new(&c, &inc, &geo, &dofs);
        if std::env::var("KEEP_MASS").is_err() {
            for (m, w) in c.particles.mass.iter_mut().zip(&cv.w) {
                *m = 1000.0 * w;
            }
        }
    }
    if std::env::var("CHECK_G").is_ok() {
        // W⁻¹ G q for the linear hydrostatic q = g Δt (h − z): −g Δt ẑ up to normal parts at
        // the walls if G is consistent there.
        use furrow_core::complex::volumes::ElementGeometry;
        use furrow_core::complex::{ControlVolumes, DofMap, Incidence};
        use furrow_core::ops::ParticleGradient;
        use furrow_core::ops::gradient::GradientKind;
        let inc = Incidence::new(&c);
        let geo = ElementGeometry::new(&c).expect("geometry");
        let dofs = DofMap::new(&c, &inc);
        let cv = ControlVolumes::new(&c, &inc, &geo, &dofs);
        let g = ParticleGradient::new(GradientKind::Pressure, &c, &inc, &geo, &dofs);
        let q: Vec<f64> = (0..dofs.len)
            .map(|d| {
                let i = dofs.dof_particle[d] as usize;
                9.81 * dt * (h - c.particles.x[i].z)
            })
            .collect();
        let gq = g.apply(&q);
        let mut worst = [0.0f64; 3];
        for i in 0..c.particles.len() {
            let e = gq[i] / cv.w[i] + DVec3::new(0.0, 0.0, 9.81 * dt);
            let x = c.particles.x[i];
            let on_wall = x.x < 1e-12 || x.x > lx - 1e-12;
            let k = if x.z < 1e-12 {
                0
            } else if on_wall {
                1
            } else {
                2
            };
            let tangential = if on_wall {
                DVec3::new(0.0, e.y, e.z)
            } else {
                e
            };
            let t = if k == 0 { 0.0 } else { tangential.length() };
            worst[k] = worst[k].max(t);
            if t > 1e-6 && std::env::var("CHECK_G").is_ok_and(|v| v == "all") {
                println!("  p{i} at {x:?}: error {e:?}");
            }
        }
        println!(
            "W⁻¹Gq + gΔt ẑ, largest free part: walls {:.3e}, interior {:.3e} m/s",
            worst[1], worst[2]
        );
        return;
    }
    let mut s = common::settings(dt);
    s.gravity = DVec3::new(0.0, 0.0, -9.81);
    s.contact.margin = 1e-6 * dx;
    s.contact.mu_ref = 1e-3;
    s.solver.relative_tolerance = std::env::var("TOL")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1e-9);
    if std::env::var("DIRECT").is_ok() {
        s.solver_path = furrow_core::step::SolverPath::Direct;
    }
    let mu = std::env::var("MU")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10.0);
    let mut m = newtonian(mu, 1000.0, 0.0);
    m.friction = 1e6;
    let mut solids = vec![canvas()];
    if walls {
        use furrow_core::contact::{Solid, SolidShape};
        for (normal, offset) in [
            (DVec3::X, 0.0),
            (-DVec3::X, -lx),
            (DVec3::Y, 0.0),
            (-DVec3::Y, -lx),
        ]
        .into_iter()
        .take(if x_only { 2 } else { 4 })
        {
            solids.push(
                Solid::new("wall", SolidShape::Plane { normal, offset })
                    .with_friction_scale(0.0)
                    .with_viscous_wall(),
            );
        }
    }
    let mut sim = common::simulation(c, m, solids, s);
    for k in 0..steps {
        if let Err(e) = sim.step(dt) {
            println!("error: {e}");
            return;
        }
        let p = &sim.complex.particles;
        let vmax = p.v.iter().map(|v| v.length()).fold(0.0, f64::max);
        let vz = p.v.iter().map(|v| v.z.abs()).fold(0.0, f64::max);
        let vxy =
            p.v.iter()
                .map(|v| (v.x * v.x + v.y * v.y).sqrt())
                .fold(0.0, f64::max);
        for r in &sim.solve_stats.solves {
            println!(
                "  solve {} iterations {} residual {:.2e}",
                r.stage, r.iterations, r.relative_residual
            );
        }
        sim.solve_stats.solves.clear();
        if std::env::var("DIV").is_ok() {
            use furrow_core::complex::volumes::ElementGeometry;
            use furrow_core::complex::{DofMap, Incidence};
            use furrow_core::ops::ParticleGradient;
            use furrow_core::ops::gradient::GradientKind;
            let c = &sim.complex;
            let inc = Incidence::new(c);
            let geo = ElementGeometry::new(c).expect("geometry");
            let dofs = DofMap::new(c, &inc);
            let g = ParticleGradient::new(GradientKind::Pressure, c, &inc, &geo, &dofs);
            let d = g.apply_transpose(&c.particles.v);
            let worst = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
            let scale: f64 = geo.tet_vol.iter().sum::<f64>() / dofs.len as f64 * 9.81 * dt / dx;
            println!("  max |D v| {worst:.3e} m³/s (W g Δt / dx = {scale:.3e})");
        }
        if std::env::var("STATES").is_ok() {
            for i in 0..p.len() {
                let x = p.x[i];
                if x.y.abs() < 1e-12 && x.x < 2.5 * dx {
                    println!(
                        "  p{i} x {:.2e} z {:.2e} v {:?} {:?}",
                        x.x, x.z, p.v[i], sim.contact[i]
                    );
                }
            }
        }
        if let Some((k, v)) =
            p.v.iter()
                .enumerate()
                .max_by(|a, b| a.1.length().total_cmp(&b.1.length()))
        {
            println!(
                "  fastest p{k} at {:?} v {:?} contact {:?}",
                p.x[k], v, sim.contact[k]
            );
        }
        println!(
            "step {} dt {dt:.2e}: vmax {vmax:.3e} (|vz| {vz:.3e}, |vxy| {vxy:.3e}) m/s; g dt = {:.2e}",
            k + 1,
            9.81 * dt
        );
    }
}
