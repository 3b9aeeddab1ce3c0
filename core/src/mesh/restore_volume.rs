//! Volume-restoring vertex move: after an operation that changed the measured volume
//! Σ W_n (a snap that closes a gap, a droplet absorbed into a surface), its vertices are
//! moved along the gradient of the measured volume until the change is given back.
//!
//! The measured volume M counts a tet's quarter at each vertex whose W_n is its geometry
//! (tet-only particles, and sheet or filament particles at λ = 0); a sheet particle with
//! λ > 0 keeps W_n = m/ρ through the thickness update whatever its tets do, so moving it
//! gives nothing (as in [`super::remove_sliver`]). Each tet's volume is linear in any one
//! vertex, so Newton's iteration on a common step s (x_v ← x_v + s ∂M/∂x_v) reaches the
//! target to rounding in a few iterations. The gradient of an interior vertex is (nearly)
//! zero — its star's volume does not depend on it — so the move falls on the surface
//! vertices, along their area-weighted normals: a gap-closing snap that swelled the volume
//! pulls the surrounding surface in, an absorbed droplet pushes it out. Masses, momenta and
//! every other attribute stay on the particles. A move that would invert a tet or leave it
//! less than `quality_kept` of its quality is refused and nothing moves.

use glam::DVec3;

use super::editor::MeshEditor;
use super::quality::{tet_quality, tet_volume};

/// Newton iterations on the volume (each gains about the move's relative size squared).
const NEWTON_ITERATIONS: usize = 4;

/// Whether particle `v`'s W_n is its geometry (see the module docs).
pub fn is_geometric(ed: &MeshEditor, v: u32) -> bool {
    (ed.tris_of(v).is_empty() && ed.segs_of(v).is_empty())
        || ed.complex.particles.thickness[v as usize] <= 0.0
}

/// Moves `movers` (live vertices, thickness settled) along ∂M/∂x so that the measured
/// volume M of their tets changes by `change` (m³); returns whether it did (nothing moves
/// when it returns false). Tet `exclude` is left out of M (a tet about to be removed).
///
/// ```
/// use furrow_core::complex::Complex;
/// use furrow_core::mesh::editor::MeshEditor;
/// use furrow_core::mesh::restore_volume::restore_measured_volume;
/// use glam::DVec3;
///
/// let mut c = Complex::default();
/// for x in [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
///     c.particles.push(DVec3::from_array(x), DVec3::ZERO, 1.0, 1000.0, 0.0, 0.0, 1.0, 0);
/// }
/// c.tets.push([0, 1, 2, 3]);
/// let mut ed = MeshEditor::new(c);
/// let v0 = ed.tet_volume([0, 1, 2, 3]);
/// assert!(restore_measured_volume(&mut ed, &[0, 1, 2, 3], 0.01 * v0, None, 0.5));
/// assert!((ed.tet_volume([0, 1, 2, 3]) - 1.01 * v0).abs() < 1e-12 * v0);
/// ```
pub fn restore_measured_volume(
    ed: &mut MeshEditor,
    movers: &[u32],
    change: f64,
    exclude: Option<u32>,
    quality_kept: f64,
) -> bool {
    if change == 0.0 {
        return true;
    }
    let Some(&base) = movers.first() else {
        return false;
    };
    let x0 = ed.x(base);
    let mut star: Vec<u32> = movers
        .iter()
        .flat_map(|&v| ed.tets_of(v).iter().copied())
        .filter(|&s| Some(s) != exclude)
        .collect();
    star.sort_unstable();
    star.dedup();
    if star.is_empty() {
        return false;
    }
    // Positions about the first mover (periodic domains), movers first.
    let mut ids: Vec<u32> = movers.to_vec();
    for &s in &star {
        for v in ed.complex.tets[s as usize] {
            if !ids.contains(&v) {
                ids.push(v);
            }
        }
    }
    let index = |v: u32| ids.iter().position(|&w| w == v).expect("a star vertex");
    let tets: Vec<[usize; 4]> = star
        .iter()
        .map(|&s| ed.complex.tets[s as usize].map(index))
        .collect();
    let weights: Vec<f64> = star
        .iter()
        .map(|&s| {
            let t = ed.complex.tets[s as usize];
            t.iter().filter(|&&v| is_geometric(ed, v)).count() as f64 / 4.0
        })
        .collect();
    let start: Vec<DVec3> = ids.iter().map(|&v| x0 + ed.edge(base, v)).collect();
    let measured = |x: &[DVec3]| {
        tets.iter()
            .zip(&weights)
            .map(|(t, &w)| w * tet_volume(t.map(|k| x[k])))
            .sum::<f64>()
    };
    let target = measured(&start) + change;
    let mut x = start.clone();
    let n = movers.len();
    for _ in 0..NEWTON_ITERATIONS {
        let mut g = vec![DVec3::ZERO; n];
        for (t, &w) in tets.iter().zip(&weights) {
            let q = t.map(|k| x[k]);
            for (j, &k) in t.iter().enumerate() {
                if k < n {
                    g[k] += w * volume_gradient(q, j);
                }
            }
        }
        let g2: f64 = g.iter().map(|v| v.length_squared()).sum();
        if !(g2 > 0.0) {
            return false;
        }
        let step = (target - measured(&x)) / g2;
        for (xk, gk) in x.iter_mut().zip(g) {
            *xk += step * gk;
        }
    }
    if !((measured(&x) - target).abs() <= 1e-9 * change.abs() + 1e-13 * target.abs()) {
        return false;
    }
    let m = ed.metric;
    let valid = tets.iter().all(|t| {
        let before = tet_quality(t.map(|k| m * start[k]));
        let after = tet_quality(t.map(|k| m * x[k]));
        after > 0.0 && after >= quality_kept * before
    });
    if !valid {
        return false;
    }
    for (k, &v) in movers.iter().enumerate() {
        ed.complex.particles.x[v as usize] = ed.complex.domain.wrap(x[k]);
    }
    true
}

/// Σ (W_n − m/ρ) over the live particles of `vs` (each listed once), with their thickness
/// as last settled: the measured volume's excess over what the masses stand for.
pub fn volume_excess(ed: &MeshEditor, vs: &[u32]) -> f64 {
    let p = &ed.complex.particles;
    vs.iter()
        .filter(|&&v| !ed.is_dead(v))
        .map(|&v| ed.control_volume(v) - p.mass[v as usize] / p.density[v as usize])
        .sum()
}

/// ∂V/∂x_j of the signed volume of tet `q` (positions): (1/6) (x_c − x_a) × (x_b − x_a)
/// for the even permutation (j, a, b, c) of (0, 1, 2, 3).
fn volume_gradient(q: [DVec3; 4], j: usize) -> DVec3 {
    const EVEN: [[usize; 4]; 4] = [[0, 1, 2, 3], [1, 0, 3, 2], [2, 3, 0, 1], [3, 2, 1, 0]];
    let [_, a, b, c] = EVEN[j];
    (q[c] - q[a]).cross(q[b] - q[a]) / 6.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gradient against central differences of the volume, for every vertex.
    #[test]
    fn the_volume_gradient_matches_finite_differences() {
        let q = [
            DVec3::new(0.1, -0.2, 0.05),
            DVec3::new(1.0, 0.1, 0.0),
            DVec3::new(0.2, 0.9, 0.1),
            DVec3::new(0.3, 0.2, 1.1),
        ];
        for j in 0..4 {
            let g = volume_gradient(q, j);
            for axis in 0..3 {
                let mut e = DVec3::ZERO;
                e[axis] = 1e-6;
                let (mut a, mut b) = (q, q);
                a[j] += e;
                b[j] -= e;
                let fd = (tet_volume(a) - tet_volume(b)) / 2e-6;
                assert!(
                    (fd - g[axis]).abs() < 1e-9,
                    "vertex {j} axis {axis}: {fd} vs {}",
                    g[axis]
                );
            }
        }
    }
}
