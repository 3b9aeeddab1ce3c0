//! Target divergence under fibers pressing on codimension-1 paint lying on a solid (paper §7
//! after Losasso et al. 2008; docs/method.md §10).
//!
//! A triangle DOF whose three vertices touch a solid (the canvas) is a film of thickness λ̄
//! (the mean of its vertices') standing on the solid's surface: it fills the slab between the
//! surface and λ̄ above it along the contact normal. A capsule over the triangle displaces the
//! part of its circular cross-section inside that slab; summed along the capsule axis (sampled
//! at points spaced at most a quarter of the shortest of the radius and the triangle's size),
//! that is the displaced volume `V_f`. The projection then gets the target divergence
//! `r_f = γ_div Σ_k V_f,k / τ_k` (m³/s) on that DOF, `τ_k = max(Δt, r/|w_k|)` the time the
//! fiber (speed |w_k| at sample k) takes to move one radius: the film under a moving fiber is
//! pushed apart at the rate at which the fiber sweeps into it. The plain reading is
//! `γ V/Δt`; that asks for the whole displaced volume in one step, and where the film cannot
//! move that fast (it is held by friction or by its neighbours) the pressure velocities grow
//! like 1/Δt, the CFL step shrinks with them, and Δt collapses (measured: 5e-4 s → 3e-11 s
//! in 40 steps of a capsule dragged through a layer). A fiber at rest presses nothing
//! aside; the volume diffusion (docs/method.md §10) thins the film under it. Where no fiber
//! presses, `r_f = 0`.

use glam::DVec3;

use super::capsule_grid::CapsuleGrid;
use super::{Capsule, ImmersedSettings};
use crate::complex::{Complex, DofMap};
use crate::contact::ContactState;

/// Area of the part of a disk of radius `r` below a chord at height `p` above its lowest
/// point (`p` clamped to [0, 2r]): the circular segment `r² acos((r−p)/r) − (r−p)√(2rp − p²)`.
pub fn segment_area(r: f64, p: f64) -> f64 {
    let p = p.clamp(0.0, 2.0 * r);
    let c = r - p;
    r * r * (c / r).clamp(-1.0, 1.0).acos() - c * (2.0 * r * p - p * p).max(0.0).sqrt()
}

/// Cross-section area of a disk of radius `r` centred `height` above a surface that lies
/// inside the slab between the surface and `film` above it.
pub fn displaced_section(r: f64, height: f64, film: f64) -> f64 {
    let bottom = height - r;
    segment_area(r, film - bottom) - segment_area(r, -bottom)
}

/// Largest distance from a triangle's centroid to its corners (m).
fn max_triangle_extent(c: &Complex) -> f64 {
    let p = &c.particles;
    c.tris
        .iter()
        .map(|tri| {
            let x0 = p.x[tri[0] as usize];
            let xs = tri.map(|i| x0 + c.domain.delta(x0, p.x[i as usize]));
            let g = (xs[0] + xs[1] + xs[2]) / 3.0;
            xs.iter().map(|x| (*x - g).length()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Displacement rate per DOF, `Σ_k V_f,k/τ_k` (m³/s; see the module documentation), zero on
/// DOFs that are not films on a solid.
pub fn displacement_rates(
    c: &Complex,
    dofs: &DofMap,
    contact: &[ContactState],
    capsules: &[Capsule],
    dt: f64,
) -> Vec<f64> {
    let p = &c.particles;
    let grid = CapsuleGrid::new(capsules, max_triangle_extent(c));
    let mut vol = vec![0.0; dofs.len];
    let normal_of = |i: u32| match contact[i as usize] {
        ContactState::Free => None,
        ContactState::Sliding { normal, .. } | ContactState::Stuck { normal, .. } => Some(normal),
    };
    for (f, tri) in c.tris.iter().enumerate() {
        let Some(ns) = tri
            .iter()
            .map(|&i| normal_of(i))
            .try_fold(DVec3::ZERO, |acc, n| n.map(|n| acc + n))
        else {
            continue;
        };
        let ns = ns.normalize_or_zero();
        if ns == DVec3::ZERO {
            continue;
        }
        let x0 = p.x[tri[0] as usize];
        let xs = tri.map(|i| x0 + c.domain.delta(x0, p.x[i as usize]));
        let film: f64 = tri.iter().map(|&i| p.thickness[i as usize]).sum::<f64>() / 3.0;
        let centroid = (xs[0] + xs[1] + xs[2]) / 3.0;
        let size = (xs[1] - xs[0])
            .length()
            .min((xs[2] - xs[1]).length())
            .min((xs[0] - xs[2]).length());
        // The surface under the film: the plane through the vertices' mean height along ns.
        let surface = centroid.dot(ns);
        let mut total = 0.0;
        // Capsules near the triangle: the grid is grown by the largest triangle extent, so
        // every capsule crossing the triangle is a candidate at its centroid.
        let ext = xs
            .iter()
            .map(|x| (*x - centroid).length())
            .fold(0.0, f64::max);
        for &k in grid.candidates(centroid) {
            let cap = &capsules[k as usize];
            let len = (cap.b - cap.a).length();
            // Skip capsules whose axis is everywhere farther than the triangle's extent plus
            // the radius from the centroid.
            let (_, y) = super::capsule_grid::closest_on_segment(cap.a, cap.b, centroid);
            if (y - centroid).length() > ext + cap.radius {
                continue;
            }
            let spacing = 0.25 * cap.radius.min(size);
            let n = ((len / spacing).ceil() as usize).max(1);
            let dl = len / n as f64;
            // The section is taken across the axis, so a tilted axis displaces its slanted
            // section per unit footprint: weight by |axis × ns| (a vertical axis would
            // displace πr² per unit depth, not handled: fibers press sideways).
            let along = ((cap.b - cap.a) / len.max(1e-300)).cross(ns).length();
            for s in 0..n {
                let t = (s as f64 + 0.5) / n as f64;
                let y = cap.a + (cap.b - cap.a) * t;
                let height = y.dot(ns) - surface;
                if height - cap.radius >= film {
                    continue;
                }
                if !inside_triangle(y - height * ns, xs, ns) {
                    continue;
                }
                let speed = (cap.va + t * (cap.vb - cap.va)).length();
                if speed > 0.0 {
                    let tau = dt.max(cap.radius / speed);
                    total += displaced_section(cap.radius, height, film) * dl * along / tau;
                }
            }
        }
        if total > 0.0 {
            vol[dofs.tri(f as u32) as usize] = total;
        }
    }
    vol
}

fn inside_triangle(q: DVec3, xs: [DVec3; 3], n: DVec3) -> bool {
    (0..3).all(|k| {
        let a = xs[k];
        let b = xs[(k + 1) % 3];
        let c = xs[(k + 2) % 3];
        let side = (b - a).cross(q - a).dot(n);
        let ref_side = (b - a).cross(c - a).dot(n);
        side * ref_side >= 0.0
    })
}

/// The target divergence `r = γ_div Σ V/τ` per DOF, or `None` when no fiber presses.
pub fn target_divergence(
    c: &Complex,
    dofs: &DofMap,
    contact: &[ContactState],
    capsules: &[Capsule],
    settings: &ImmersedSettings,
    dt: f64,
) -> Option<Vec<f64>> {
    if settings.target_divergence <= 0.0 || capsules.is_empty() {
        return None;
    }
    let mut v = displacement_rates(c, dofs, contact, capsules, dt);
    if v.iter().all(|&x| x == 0.0) {
        return None;
    }
    for x in &mut v {
        *x *= settings.target_divergence;
    }
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_area_limits_and_half_disk() {
        let r = 2.0;
        assert_eq!(segment_area(r, 0.0), 0.0);
        assert!((segment_area(r, 2.0 * r) - std::f64::consts::PI * r * r).abs() < 1e-12);
        assert!((segment_area(r, r) - 0.5 * std::f64::consts::PI * r * r).abs() < 1e-12);
        // Derivative = chord length 2√(2rp − p²).
        let (p, h) = (0.7, 1e-6);
        let d = (segment_area(r, p + h) - segment_area(r, p - h)) / (2.0 * h);
        assert!((d - 2.0 * (2.0 * r * p - p * p).sqrt()).abs() < 1e-6);
    }

    #[test]
    fn displaced_section_cases() {
        let r = 1e-4;
        let pi = std::f64::consts::PI;
        // Fiber lying on the surface in a film thicker than it: the whole disk.
        assert!((displaced_section(r, r, 5e-4) - pi * r * r).abs() < 1e-20);
        // Fiber above the film: nothing.
        assert_eq!(displaced_section(r, 1e-3, 5e-4), 0.0);
        // Fiber lying on the surface in a film of exactly its radius: half the disk.
        assert!((displaced_section(r, r, r) - 0.5 * pi * r * r).abs() < 1e-20);
        // Fiber pressed half into the solid: the half above, within a thick film.
        assert!((displaced_section(r, 0.0, 1.0) - 0.5 * pi * r * r).abs() < 1e-20);
    }
}
