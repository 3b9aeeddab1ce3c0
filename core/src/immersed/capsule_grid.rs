//! A uniform grid over capsules, for the nearest-capsule queries of the coupling stages.
//!
//! Each capsule is entered in every cell its bounding box (grown by a reach) overlaps; a
//! query looks in the one cell of its point and returns candidates in capsule order, so the
//! answers do not depend on hash order or thread count.

use std::collections::HashMap;

use glam::DVec3;

use super::Capsule;

/// Closest point of a capsule's axis to a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisPoint {
    /// Index of the capsule.
    pub capsule: u32,
    /// Parameter along the axis, 0 at `a`, 1 at `b`.
    pub s: f64,
    /// The closest axis point (m).
    pub point: DVec3,
    /// Distance from the query point to the axis (m).
    pub distance: f64,
}

/// Closest point of segment `a`–`b` to `x`: (parameter s ∈ [0, 1], point).
pub fn closest_on_segment(a: DVec3, b: DVec3, x: DVec3) -> (f64, DVec3) {
    let e = b - a;
    let ee = e.length_squared();
    let s = if ee > 0.0 {
        ((x - a).dot(e) / ee).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (s, a + s * e)
}

/// Capsules binned on a uniform grid.
#[derive(Clone, Debug, Default)]
pub struct CapsuleGrid {
    cell: f64,
    bins: HashMap<[i64; 3], Vec<u32>>,
}

impl CapsuleGrid {
    /// Bins `capsules`, each grown by its radius plus `reach` (m), on cells of about the
    /// largest grown capsule size (at least the reach).
    pub fn new(capsules: &[Capsule], reach: f64) -> Self {
        let grown = |c: &Capsule| c.radius + reach;
        let cell = capsules
            .iter()
            .map(|c| (c.b - c.a).abs().max_element().max(2.0 * grown(c)))
            .fold(0.0, f64::max);
        let mut grid = CapsuleGrid {
            cell: if cell > 0.0 { cell } else { 1.0 },
            bins: HashMap::new(),
        };
        for (k, c) in capsules.iter().enumerate() {
            let r = DVec3::splat(grown(c));
            let lo = grid.key(c.a.min(c.b) - r);
            let hi = grid.key(c.a.max(c.b) + r);
            for i in lo[0]..=hi[0] {
                for j in lo[1]..=hi[1] {
                    for l in lo[2]..=hi[2] {
                        grid.bins.entry([i, j, l]).or_default().push(k as u32);
                    }
                }
            }
        }
        grid
    }

    fn key(&self, x: DVec3) -> [i64; 3] {
        let q = (x / self.cell).floor();
        [q.x as i64, q.y as i64, q.z as i64]
    }

    /// Capsules whose grown bounding box may contain `x`, in capsule order.
    pub fn candidates(&self, x: DVec3) -> &[u32] {
        self.bins.get(&self.key(x)).map_or(&[], |v| v.as_slice())
    }

    /// The capsule whose surface is nearest to `x` among those whose grown box contains it
    /// (smallest `distance − radius`, ties to the lower index), if any is within `reach`
    /// of its surface.
    pub fn nearest(&self, capsules: &[Capsule], x: DVec3, reach: f64) -> Option<AxisPoint> {
        let mut best: Option<(f64, AxisPoint)> = None;
        for &k in self.candidates(x) {
            let c = &capsules[k as usize];
            let (s, point) = closest_on_segment(c.a, c.b, x);
            let distance = (x - point).length();
            let gap = distance - c.radius;
            if gap < reach && best.is_none_or(|(g, _)| gap < g) {
                best = Some((
                    gap,
                    AxisPoint {
                        capsule: k,
                        s,
                        point,
                        distance,
                    },
                ));
            }
        }
        best.map(|(_, p)| p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cap(a: [f64; 3], b: [f64; 3], r: f64) -> Capsule {
        Capsule {
            a: DVec3::from(a),
            b: DVec3::from(b),
            va: DVec3::ZERO,
            vb: DVec3::ZERO,
            radius: r,
        }
    }

    #[test]
    fn nearest_matches_brute_force() {
        let caps: Vec<Capsule> = (0..20)
            .map(|k| {
                let f = k as f64;
                cap(
                    [0.01 * f, 0.003 * (f * 1.7).sin(), 0.0],
                    [0.01 * f + 0.008, 0.004, 0.002 * (f * 0.3).cos()],
                    1e-4 + 1e-5 * f,
                )
            })
            .collect();
        let reach = 5e-4;
        let grid = CapsuleGrid::new(&caps, reach);
        for q in 0..2000 {
            let t = q as f64;
            let x = DVec3::new(
                0.21 * (0.5 + 0.5 * (t * 0.37).sin()) - 0.005,
                0.006 * (t * 0.91).cos(),
                0.003 * (t * 1.3).sin(),
            );
            let brute = caps
                .iter()
                .enumerate()
                .filter_map(|(k, c)| {
                    let (_, p) = closest_on_segment(c.a, c.b, x);
                    let gap = (x - p).length() - c.radius;
                    (gap < reach).then_some((gap, k as u32))
                })
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let got = grid.nearest(&caps, x, reach).map(|p| p.capsule);
            assert_eq!(got, brute.map(|b| b.1), "query {q} at {x}");
        }
    }
}
