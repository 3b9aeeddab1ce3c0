use furrow_core::mesh::*;
use furrow_core::verify::smooth_field::SmoothField;
use furrow_core::verify::remesh_soak::measured_volume;
use furrow_core::complex::Complex;
use furrow_core::scene::build::*;
use glam::DVec3;
#[test]
fn soak_trace() {
    let radius = 0.05; let cells = 16;
    let h = 2.0 * radius / cells as f64;
    let mut c = Complex::default();
    let attr = ShapeAttributes { material: 0, density: 1000.0, velocity: DVec3::ZERO, temperature: 0.0, length_scale: 1.3 * h };
    add_tet_ball(&mut c, DVec3::ZERO, radius, cells, attr);
    let omega = 1.0; let dt = 2.0*std::f64::consts::PI/200.0;
    let field = SmoothField::new(2015, 6, 2.0 * radius, 0.6 * radius * omega, omega);
    let v0 = measured_volume(&mut c.clone(), 0.0).unwrap();
    let mut t = 0.0;
    let mut tot = RemeshReport::default();
    for step in 0..400 {
        for x in c.particles.x.iter_mut() { *x = field.advect(*x, t, dt); }
        t += dt;
        let vb = measured_volume(&mut c.clone(), 0.0).unwrap();
        let (next, _l, r) = remesh(c, &RemeshSettings::default());
        c = next;
        let va = measured_volume(&mut c.clone(), 0.0).unwrap();
        tot.splits += r.splits; tot.collapses += r.collapses; tot.flips += r.flips; tot.snaps += r.snaps; tot.tets_flattened += r.tets_flattened;
        if false { println!("step {step} remesh dV {:.2e} {:?}", (va-vb)/v0, r); }
        let tv: f64 = (0..c.tets.len()).map(|t| c.tet_signed_volume(t)).sum();
        if step % 25 == 24 {
            println!("   tet-only drift {:.3e}", (tv - v0)/v0);
            println!("step {step}: n {} tets {} tris {} segs {} vol {:.4e} adv+remesh drift {:.3e} ops {:?}", c.particles.len(), c.tets.len(), c.tris.len(), c.segs.len(), va, (va-v0)/v0, tot);
            tot = RemeshReport::default();
        }
    }
}
