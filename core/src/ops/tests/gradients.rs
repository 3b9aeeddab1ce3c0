//! G, G_N and the diffusion operator: row sums, linear fields, D = −Gᵀ.

// Index loops read more plainly than iterator chains in the dense reference computations.
#![allow(clippy::needless_range_loop)]

#[allow(unused_imports)]
use super::*;

#[test]
fn pressure_gradient_rows_sum_to_zero_inside_tet_block() {
    let (c, interior) = jittered_tet_block(1);
    assert!(interior.iter().any(|&b| b));
    check_pressure_row_sums(&c, &interior, "tet block");
}

#[test]
fn pressure_gradient_rows_sum_to_zero_inside_planar_sheet() {
    let mut c = common::complex(Domain::OPEN);
    let interior = jittered_sheet(&mut c, 2);
    check_pressure_row_sums(&c, &interior, "sheet");
}

#[test]
fn pressure_gradient_rows_sum_to_zero_inside_straight_filament() {
    let mut c = common::complex(Domain::OPEN);
    let (interior, _) = jittered_filament(&mut c, 3);
    check_pressure_row_sums(&c, &interior, "filament");
}

// ---------------------------------------------------------------------------------------
// G_N and Diffusion: constants and linear fields.
// ---------------------------------------------------------------------------------------

#[test]
fn neumann_and_diffusion_gradients_annihilate_constants_on_every_row() {
    let c = mixed_complex(4);
    let m = measured(&c);
    for kind in [GradientKind::Neumann, GradientKind::Diffusion] {
        let g = gradient(kind, &c, &m);
        let ones = vec![1.0; m.dofs.len];
        let gp = g.apply(&ones);
        assert_eq!(gp.len(), g.rows());
        for (i, v) in gp.iter().enumerate() {
            let scale = row_abs(&g, i);
            assert!(
                v.length() <= 1e-12 * scale,
                "{kind:?}: row {i} gives |G·1| = {:e} against Σ|g| = {scale:e}",
                v.length()
            );
        }
    }
}

#[test]
fn neumann_gradient_reproduces_linear_fields() {
    // Tets: at every tet particle (the tet part is the strong gradient). Sheet and filament:
    // at interior particles, where G_N = G is the weak gradient of Eq. 4; it gives the
    // in-plane (sheet) or axial (filament) part of a.
    let (mut c, _) = jittered_tet_block(5);
    let sheet_interior = jittered_sheet(&mut c, 6);
    let (fil_interior, t) = jittered_filament(&mut c, 7);
    let m = measured(&c);
    let gn = gradient(GradientKind::Neumann, &c, &m);
    let gp = gradient(GradientKind::Pressure, &c, &m);
    let a = DVec3::new(0.7, -1.3, 2.1);
    let p = linear_field(&c, &m.dofs, a, 4.2);
    let grad = gn.apply(&p);
    let weak = gp.apply(&p);
    let n = sheet_normal();
    let (mut worst_tet, mut worst_sheet, mut worst_fil) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..c.particles.len() {
        let w = m.cv.w[i];
        match m.inc.codimension(i) {
            0 => worst_tet = worst_tet.max(rel(grad[i] / w, a)),
            1 if sheet_interior[i] => {
                let a_par = a - a.dot(n) * n;
                worst_sheet = worst_sheet.max(rel(grad[i] / w, a_par));
                // G_N = G at interior particles (docs/method.md §2).
                assert!(
                    rel(grad[i], weak[i]) <= 1e-10,
                    "sheet particle {i}: G_N ≠ G"
                );
            }
            2 if fil_interior[i] => {
                let a_ax = a.dot(t) * t;
                worst_fil = worst_fil.max(rel(grad[i] / w, a_ax));
                assert!(
                    rel(grad[i], weak[i]) <= 1e-10,
                    "filament particle {i}: G_N ≠ G"
                );
            }
            _ => {}
        }
    }
    assert!(
        worst_tet <= 1e-10 && worst_sheet <= 1e-10 && worst_fil <= 1e-10,
        "G_N p / W vs a: tets {worst_tet:e}, sheet {worst_sheet:e}, filament {worst_fil:e} \
         (tolerance 1e-10 relative)"
    );
}

#[test]
fn neumann_gradient_reproduces_linear_fields_at_sheet_rim() {
    // The rim least-squares fit (sheet particles with ≥ 3 triangles and no segment) is
    // documented as exact for linear fields: G_N p / W = a_∥ there too.
    let mut c = common::complex(Domain::OPEN);
    let interior = jittered_sheet(&mut c, 8);
    let m = measured(&c);
    let gn = gradient(GradientKind::Neumann, &c, &m);
    let a = DVec3::new(-0.4, 1.1, 0.9);
    let p = linear_field(&c, &m.dofs, a, -1.0);
    let grad = gn.apply(&p);
    let n = sheet_normal();
    let a_par = a - a.dot(n) * n;
    let mut checked = 0;
    let mut worst = 0.0f64;
    for i in 0..c.particles.len() {
        if !interior[i] && m.inc.tris(i).len() >= 3 {
            worst = worst.max(rel(grad[i] / m.cv.w[i], a_par));
            checked += 1;
        }
    }
    assert!(
        checked >= 4,
        "only {checked} rim particles with ≥ 3 triangles"
    );
    assert!(
        worst <= 1e-10,
        "rim G_N p / W vs a_∥: {worst:e} over {checked} particles (tolerance 1e-10)"
    );
}

#[test]
fn diffusion_tet_rows_are_volume_times_gradient() {
    let (c, _) = jittered_tet_block(9);
    let m = measured(&c);
    let g = gradient(GradientKind::Diffusion, &c, &m);
    assert_eq!(g.rows(), c.particles.len() + c.tets.len());
    let a = DVec3::new(1.5, 0.25, -0.8);
    let p = linear_field(&c, &m.dofs, a, 7.0);
    let gp = g.apply(&p);
    let mut worst = 0.0f64;
    for t in 0..c.tets.len() {
        worst = worst.max(rel(gp[g.tet_row(t)], m.geo.tet_vol[t] * a));
    }
    // The particle rows of a pure-tet particle carry no tet part.
    for i in 0..c.particles.len() {
        assert!(
            g.row(i).0.is_empty(),
            "tet particle {i} has a Diffusion particle row"
        );
    }
    assert!(
        worst <= 1e-10,
        "Diffusion tet row vs V_t a: {worst:e} (tolerance 1e-10 relative)"
    );
}

// ---------------------------------------------------------------------------------------
// D = −Gᵀ against an independent divergence.
// ---------------------------------------------------------------------------------------

#[test]
fn divergence_is_minus_pressure_gradient_transpose() {
    let c = mixed_complex(10);
    let m = measured(&c);
    let g = gradient(GradientKind::Pressure, &c, &m);
    let mut rng = Lcg::new(11);
    let v: Vec<DVec3> = (0..c.particles.len()).map(|_| rng.vec3()).collect();
    let gtv = g.apply_transpose(&v);
    let x = &c.particles.x;
    let lam = &c.particles.thickness;
    // Reference divergence (docs/method.md §2), element by element, from geometry's gradients.
    let mut div = vec![0.0; m.dofs.len];
    let mut scale = vec![0.0; m.dofs.len];
    for tet in &c.tets {
        let x0 = x[tet[0] as usize];
        let r = tet.map(|v| x[v as usize] - x0);
        let (grad, vol) = geometry::tet_gradients(r).unwrap();
        let terms: Vec<f64> = (0..4).map(|j| v[tet[j] as usize].dot(grad[j])).collect();
        for &vm in tet {
            let d = m.dofs.particle_dof[vm as usize] as usize;
            div[d] += vol / 4.0 * terms.iter().sum::<f64>();
            scale[d] += vol / 4.0 * terms.iter().map(|t| t.abs()).sum::<f64>();
        }
    }
    for (f, tri) in c.tris.iter().enumerate() {
        let x0 = x[tri[0] as usize];
        let (grad, area) = geometry::tri_gradients(tri.map(|v| x[v as usize] - x0)).unwrap();
        let d = m.dofs.tri(f as u32) as usize;
        // Element thickness: the mean λ of the vertices (the DOF volume W_D = λ̄ A_f).
        let lbar = tri.iter().map(|&t| lam[t as usize]).sum::<f64>() / 3.0;
        for j in 0..3 {
            let k = tri[j] as usize;
            let term = lbar * area * grad[j].dot(v[k]);
            div[d] += term;
            scale[d] += term.abs();
        }
    }
    for (s, seg) in c.segs.iter().enumerate() {
        let e = x[seg[1] as usize] - x[seg[0] as usize];
        let (grad, len) = geometry::seg_gradients(e).unwrap();
        let d = m.dofs.seg(s as u32) as usize;
        // Element cross-section: (π/4) mean(λ²) (the DOF volume W_D / L_s).
        let l2 = seg.iter().map(|&t| lam[t as usize].powi(2)).sum::<f64>() / 2.0;
        for j in 0..2 {
            let k = seg[j] as usize;
            let term = 0.25 * PI * l2 * len * grad[j].dot(v[k]);
            div[d] += term;
            scale[d] += term.abs();
        }
    }
    let mut worst = 0.0f64;
    for d in 0..m.dofs.len {
        assert!(scale[d] > 0.0, "DOF {d} has no divergence stencil");
        worst = worst.max((-gtv[d] - div[d]).abs() / scale[d]);
    }
    assert!(
        worst <= 1e-12,
        "−Gᵀv vs Σ (V/4) v·∇φ (and codim forms): {worst:e} (tolerance 1e-12 of Σ|terms|)"
    );
    // And apply_transpose is the transpose of apply: v·(G p) = p·(Gᵀ v).
    let p: Vec<f64> = (0..m.dofs.len).map(|_| rng.sym()).collect();
    let gp = g.apply(&p);
    let lhs: f64 = v.iter().zip(&gp).map(|(a, b)| a.dot(*b)).sum();
    let rhs: f64 = p.iter().zip(&gtv).map(|(a, b)| a * b).sum();
    let mag: f64 = v.iter().zip(&gp).map(|(a, b)| a.dot(*b).abs()).sum();
    assert!(
        (lhs - rhs).abs() <= 1e-12 * mag,
        "v·Gp = {lhs:e} but p·Gᵀv = {rhs:e}"
    );
}
