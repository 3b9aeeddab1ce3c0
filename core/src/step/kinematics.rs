//! Velocity gradients and shear rates at particles (docs/method.md §3).

use glam::{DMat3, DVec3};

use crate::complex::volumes::ElementGeometry;
use crate::complex::{Complex, Incidence};
use crate::ops::ParticleGradient;

/// The velocity gradient at each particle, as three gradient vectors `∇u_x, ∇u_y, ∇u_z`
/// (row k of J is `∇u_k`; `J[k][l] = ∂u_k/∂x_l`), from DOF velocities: `J_i[k,:] =
/// (G_N u_k)_i / W_i`.
pub fn velocity_gradients(
    gn: &ParticleGradient,
    dof_velocity: &[Vec<f64>; 3],
    w: &[f64],
) -> Vec<[DVec3; 3]> {
    let g: [Vec<DVec3>; 3] = [0, 1, 2].map(|k| gn.apply(&dof_velocity[k]));
    (0..gn.rows())
        .map(|i| {
            let inv = if w[i] > 0.0 { 1.0 / w[i] } else { 0.0 };
            [g[0][i] * inv, g[1][i] * inv, g[2][i] * inv]
        })
        .collect()
}

/// J as a matrix (`J.col(l) = ∂u/∂x_l`, so `J * a` is the directional derivative along a).
pub fn as_matrix(rows: &[DVec3; 3]) -> DMat3 {
    DMat3::from_cols(rows[0], rows[1], rows[2]).transpose()
}

/// Shear rate of Eq. 1's convention, `γ̇ = ‖∇u + ∇uᵀ‖_F`, measured on the *implied 3-D*
/// strain rate (docs/method.md §2–3):
/// - in a tet (codimension 0) J is the full 3-D gradient;
/// - on a sheet (codimension 1) J is the in-plane gradient; incompressibility makes the
///   normal strain rate −tr(D), which adds `(2 tr D)²` to ‖J+Jᵀ‖²;
/// - on a filament (codimension 2) the axial strain rate ε̇ = t·J t implies lateral rates
///   −ε̇/2 in both transverse directions, adding `2 ε̇²`.
///
/// In simple shear u = (γ̇₀ y, 0, 0) this gives √2 γ̇₀ (docs/method.md §3).
pub fn shear_rates(
    c: &Complex,
    inc: &Incidence,
    geo: &ElementGeometry,
    grads: &[[DVec3; 3]],
) -> Vec<f64> {
    (0..c.particles.len())
        .map(|i| {
            let j = as_matrix(&grads[i]);
            let s = j + j.transpose();
            let mut g2 = frob2(&s);
            match inc.codimension(i) {
                1 => {
                    let tr = j.x_axis.x + j.y_axis.y + j.z_axis.z;
                    g2 += 4.0 * tr * tr;
                }
                2 => {
                    let t = particle_tangent(inc, geo, i);
                    let e = t.dot(j * t);
                    g2 += 2.0 * e * e;
                }
                _ => {}
            }
            g2.sqrt()
        })
        .collect()
}

fn frob2(m: &DMat3) -> f64 {
    m.x_axis.length_squared() + m.y_axis.length_squared() + m.z_axis.length_squared()
}

/// The mean (sign-aligned) tangent of a filament particle's segments.
pub fn particle_tangent(inc: &Incidence, geo: &ElementGeometry, i: usize) -> DVec3 {
    let segs = inc.segs(i);
    let Some(&first) = segs.first() else {
        return DVec3::ZERO;
    };
    let t0 = geo.seg_tangent[first as usize];
    segs.iter()
        .map(|&s| {
            let t = geo.seg_tangent[s as usize];
            if t.dot(t0) < 0.0 { -t } else { t }
        })
        .sum::<DVec3>()
        .normalize_or_zero()
}
