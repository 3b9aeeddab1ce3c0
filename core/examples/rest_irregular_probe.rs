//! Diagnostic: a periodic layer at rest on the canvas (the `rest` case's layer at the
//! Huppert puddle's height, viscosity and time step) with its particles jittered, to see
//! whether an irregular mesh keeps hydrostatic balance: any speed is spurious.
//! `cargo run --release -p furrow-core --example rest_irregular_probe -- JITTER [DT] [STEPS] [N] [LAYERS]`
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
    let mut c = common::complex(Domain {
        period: [lx, lx, 0.0],
    });
    build::add_tet_block(
        &mut c,
        DVec3::ZERO,
        DVec3::new(lx, lx, h),
        [n, n, layers],
        [true, true, false],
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
    let mut s = common::settings(dt);
    s.gravity = DVec3::new(0.0, 0.0, -9.81);
    s.contact.margin = 1e-6 * dx;
    s.contact.mu_ref = 1e-3;
    s.solver.relative_tolerance = 1e-9;
    let mut m = newtonian(10.0, 1000.0, 0.0);
    m.friction = 1e6;
    let mut sim = common::simulation(c, m, vec![canvas()], s);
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
        println!(
            "step {} dt {dt:.2e}: vmax {vmax:.3e} (|vz| {vz:.3e}, |vxy| {vxy:.3e}) m/s; g dt = {:.2e}",
            k + 1,
            9.81 * dt
        );
    }
}
