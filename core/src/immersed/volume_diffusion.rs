//! Gauss–Seidel volume diffusion out from under fibers (paper §7; docs/method.md §10).
//!
//! A sheet particle resting on a solid with a fiber over it keeps at most the film that fits
//! in the gap under the fiber: `m_min = m λ_gap/λ` with `λ_gap = max(gap, λ_floor)` (its area
//! share A = m/(ρλ) is unchanged). The excess `m − m_min` goes to its sheet neighbours
//! (other vertices of its triangles) with weights ∝ 1/|x_i − x_j|, a quarter weight for a
//! neighbour that is itself under a fiber (allowed: a later sweep passes it on). Sweeps run
//! in particle order and update masses in place (Gauss–Seidel), so the result is
//! deterministic. Every move goes through [`Particles::transfer`](crate::complex::Particles::transfer) (mass and momentum exact,
//! pigments and other attributes carried, parents recorded); each particle's thickness is
//! then `m/(ρA)` with its own unchanged A — the thickness update of Eq. 4 at fixed positions.
//!
//! Only pure sheet particles take part (no tet, no segment): moving mass into a tet vertex
//! would break its ρW = m, and filaments on the canvas are left to the projection.

use glam::DVec3;

use super::capsule_grid::{CapsuleGrid, closest_on_segment};
use super::{Capsule, ImmersedSettings};
use crate::complex::mutation::Lineage;
use crate::complex::{Complex, Incidence};
use crate::contact::ContactState;

/// What the diffusion did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DiffusionReport {
    /// Particles found under a fiber.
    pub under: usize,
    /// Mass moved (kg), summed over sweeps.
    pub moved: f64,
}

/// The film a fiber leaves under itself at particle `i` (m), if a fiber presses there:
/// the gap between the solid surface and the fiber's underside, where the fiber is over the
/// particle (its axis within a radius of the particle's normal line) and that gap is thinner
/// than the film.
fn gap_under(
    x: DVec3,
    ns: DVec3,
    film: f64,
    capsules: &[Capsule],
    grid: &CapsuleGrid,
) -> Option<f64> {
    let mut best: Option<f64> = None;
    for &k in grid.candidates(x) {
        let c = &capsules[k as usize];
        let (_, y) = closest_on_segment(c.a, c.b, x);
        let rel = y - x;
        let height = rel.dot(ns);
        let across = (rel - height * ns).length();
        if across >= c.radius {
            continue;
        }
        // Underside of the fiber's circular section above this point.
        let under = height - (c.radius * c.radius - across * across).sqrt();
        if under < film {
            let g = under.max(0.0);
            best = Some(best.map_or(g, |b: f64| b.min(g)));
        }
    }
    best
}

/// Runs `settings.diffusion_sweeps` sweeps. `lineage`, when kept, must have one entry per
/// particle; without it a scratch one is made, only if some particle is under a fiber.
pub fn diffuse_volume(
    c: &mut Complex,
    inc: &Incidence,
    contact: &[ContactState],
    capsules: &[Capsule],
    settings: &ImmersedSettings,
    lineage: Option<&mut Lineage>,
) -> DiffusionReport {
    let mut rep = DiffusionReport::default();
    if settings.diffusion_sweeps == 0 || capsules.is_empty() {
        return rep;
    }
    let n = c.particles.len();
    let is_sheet =
        |i: usize| !inc.tris(i).is_empty() && inc.tets(i).is_empty() && inc.segs(i).is_empty();
    let p = &c.particles;
    let reach = (0..n)
        .filter(|&i| is_sheet(i))
        .map(|i| p.thickness[i])
        .fold(0.0, f64::max);
    let grid = CapsuleGrid::new(capsules, reach);
    // Floor film per particle (None = no fiber over it), and the area share A = m/(ρλ).
    let mut floor: Vec<Option<f64>> = vec![None; n];
    let mut area = vec![0.0; n];
    for i in 0..n {
        if !is_sheet(i) || p.thickness[i] <= 0.0 || p.mass[i] <= 0.0 {
            continue;
        }
        area[i] = p.mass[i] / (p.density[i] * p.thickness[i]);
        let ns = match contact[i] {
            ContactState::Free => continue,
            ContactState::Sliding { normal, .. } | ContactState::Stuck { normal, .. } => normal,
        };
        if let Some(g) = gap_under(p.x[i], ns, p.thickness[i], capsules, &grid) {
            floor[i] = Some(g.max(settings.min_film));
        }
    }
    rep.under = floor.iter().filter(|f| f.is_some()).count();
    if rep.under == 0 {
        return rep;
    }
    let mut scratch;
    let lineage = match lineage {
        Some(l) => l,
        None => {
            scratch = Lineage::identity(n);
            &mut scratch
        }
    };
    let mut neighbours: Vec<u32> = Vec::new();
    let mut weights: Vec<f64> = Vec::new();
    for _ in 0..settings.diffusion_sweeps {
        for i in 0..n {
            let Some(film) = floor[i] else { continue };
            let p = &c.particles;
            let m_min = p.density[i] * area[i] * film;
            let excess = p.mass[i] - m_min;
            if excess <= 0.0 {
                continue;
            }
            neighbours.clear();
            weights.clear();
            for &f in inc.tris(i) {
                for &j in &c.tris[f as usize] {
                    let ju = j as usize;
                    if ju != i && area[ju] > 0.0 && !neighbours.contains(&j) {
                        neighbours.push(j);
                    }
                }
            }
            neighbours.sort_unstable();
            for &j in &neighbours {
                let ju = j as usize;
                let d = c.domain.delta(p.x[i], p.x[ju]).length().max(1e-300);
                let pref = if floor[ju].is_some() { 0.25 } else { 1.0 };
                weights.push(pref / d);
            }
            let total: f64 = weights.iter().sum();
            if !(total > 0.0) {
                continue;
            }
            for (&j, &w) in neighbours.iter().zip(&weights) {
                c.particles
                    .transfer(i as u32, j, excess * w / total, lineage);
            }
            rep.moved += excess;
        }
    }
    // Thickness from the new masses at the unchanged area shares.
    let p = &mut c.particles;
    for i in 0..n {
        if area[i] > 0.0 {
            p.thickness[i] = p.mass[i] / (p.density[i] * area[i]);
        }
    }
    rep
}
