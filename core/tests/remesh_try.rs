use furrow_core::mesh::*;
use furrow_core::verify::smooth_field::SmoothField;
use furrow_core::complex::Complex;
use furrow_core::scene::build::*;
use glam::DVec3;
fn tetvol(ed: &editor::MeshEditor) -> f64 {
    let c = &ed.complex; let mut v = 0.0;
    for t in 0..c.tets.len() as u32 { if ed.tet_alive(t) { v += ed.tet_volume(c.tets[t as usize]); } }
    v
}
#[test]
fn soak_try() {
    let radius = 0.05; let cells = 10;
    let h = 2.0 * radius / cells as f64;
    let mut c = Complex::default();
    let attr = ShapeAttributes { material: 0, density: 1000.0, velocity: DVec3::ZERO, temperature: 0.0, length_scale: 1.3*h };
    add_tet_ball(&mut c, DVec3::ZERO, radius, cells, attr);
    let omega = 1.0; let dt = 2.0*std::f64::consts::PI/200.0;
    let field = SmoothField::new(2015, 6, 2.0 * radius, 0.6 * radius * omega, omega);
    let mut t = 0.0;
    let mut counts: std::collections::BTreeMap<&'static str, (usize, f64)> = Default::default();
    for _step in 0..60 {
        for x in c.particles.x.iter_mut() { *x = field.advect(*x, t, dt); }
        t += dt;
        let mut last = None;
        let (next, _l, _r) = remesh_observed(c, &RemeshSettings::default(), &mut |ed, op| {
            let v = tetvol(ed);
            if let Some(l) = last { let d: f64 = v - l; if d.abs() > 1e-13 { let e = counts.entry(op).or_insert((0, 0.0)); e.0 += 1; e.1 += d; } }
            last = Some(v);
        });
        c = next;
    }
    println!("{counts:?}");
}
