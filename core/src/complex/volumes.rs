//! Element geometry cache, control volumes W_n (Eq. 4) and the thickness update that keeps
//! each particle's volume equal to m/ρ (docs/method.md §1).

use std::f64::consts::PI;

use glam::DVec3;

use super::{Complex, DofMap, Incidence, geometry};

/// Per-element measures and hat-function gradients for the current positions.
#[derive(Clone, Debug, Default)]
pub struct ElementGeometry {
    /// Hat gradients of each tet's four vertices.
    pub tet_grad: Vec<[DVec3; 4]>,
    /// Tet volumes (positive).
    pub tet_vol: Vec<f64>,
    /// In-plane hat gradients of each free triangle.
    pub tri_grad: Vec<[DVec3; 3]>,
    /// Triangle areas.
    pub tri_area: Vec<f64>,
    /// Triangle unit normals.
    pub tri_normal: Vec<DVec3>,
    /// Hat gradients of each free segment's two ends.
    pub seg_grad: Vec<[DVec3; 2]>,
    /// Segment lengths.
    pub seg_len: Vec<f64>,
    /// Segment unit tangents (from vertex 0 to vertex 1).
    pub seg_tangent: Vec<DVec3>,
}

/// A degenerate or inverted element met while measuring the complex.
#[derive(Debug, thiserror::Error)]
#[error("{kind} {index} is degenerate or inverted (vertices {vertices})")]
pub struct DegenerateElement {
    /// "tet", "triangle" or "segment".
    pub kind: &'static str,
    /// Element index.
    pub index: usize,
    /// Its vertex list.
    pub vertices: String,
}

impl ElementGeometry {
    /// Measures every element. An inverted tet (negative signed volume) is an error: the
    /// caller reports it with the step and stage.
    pub fn new(c: &Complex) -> Result<Self, DegenerateElement> {
        let mut g = ElementGeometry::default();
        g.tet_grad.reserve(c.tets.len());
        for (t, &tet) in c.tets.iter().enumerate() {
            let [a, b, cc, d] = tet;
            let r = [DVec3::ZERO, c.edge(a, b), c.edge(a, cc), c.edge(a, d)];
            let signed = geometry::tet_signed_volume(r[1], r[2], r[3]);
            let res = if signed > 0.0 {
                geometry::tet_gradients(r)
            } else {
                None
            };
            let Some((grad, vol)) = res else {
                return Err(DegenerateElement {
                    kind: "tet",
                    index: t,
                    vertices: format!("{tet:?}"),
                });
            };
            g.tet_grad.push(grad);
            g.tet_vol.push(vol);
        }
        for (f, &tri) in c.tris.iter().enumerate() {
            let [a, b, cc] = tri;
            let r = [DVec3::ZERO, c.edge(a, b), c.edge(a, cc)];
            let Some((grad, area)) = geometry::tri_gradients(r) else {
                return Err(DegenerateElement {
                    kind: "triangle",
                    index: f,
                    vertices: format!("{tri:?}"),
                });
            };
            g.tri_grad.push(grad);
            g.tri_area.push(area);
            g.tri_normal.push(geometry::tri_normal(r));
        }
        for (s, &seg) in c.segs.iter().enumerate() {
            let e = c.edge(seg[0], seg[1]);
            let Some((grad, len)) = geometry::seg_gradients(e) else {
                return Err(DegenerateElement {
                    kind: "segment",
                    index: s,
                    vertices: format!("{seg:?}"),
                });
            };
            g.seg_grad.push(grad);
            g.seg_len.push(len);
            g.seg_tangent.push(e / len);
        }
        Ok(g)
    }
}

/// Per-particle shares of Eq. 4 and the resulting control volumes, plus DOF volumes.
#[derive(Clone, Debug, Default)]
pub struct ControlVolumes {
    /// V_n = Σ_{t∋n} V_t/4.
    pub tet_share: Vec<f64>,
    /// A_n = Σ_{f∋n} A_f/3.
    pub tri_share: Vec<f64>,
    /// L_n = Σ_{s∋n} L_s/2.
    pub seg_share: Vec<f64>,
    /// W_n = V_n + λ_n A_n + (π/4) λ_n² L_n (Eq. 4); for a point, m/ρ.
    pub w: Vec<f64>,
    /// DOF control volumes W_D (docs/method.md §1): V_m for a tet vertex, A_f λ̄_f for a
    /// triangle, L_s (π/4) mean(λ²) for a segment. Σ W_D = Σ W_n.
    pub dof: Vec<f64>,
}

impl ControlVolumes {
    /// Computes shares from the geometry and control volumes from the current thickness.
    pub fn new(c: &Complex, inc: &Incidence, geo: &ElementGeometry, dofs: &DofMap) -> Self {
        let n = c.particles.len();
        let mut cv = ControlVolumes {
            tet_share: vec![0.0; n],
            tri_share: vec![0.0; n],
            seg_share: vec![0.0; n],
            w: vec![0.0; n],
            dof: vec![0.0; dofs.len],
        };
        for i in 0..n {
            cv.tet_share[i] = inc
                .tets(i)
                .iter()
                .map(|&t| geo.tet_vol[t as usize] / 4.0)
                .sum();
            cv.tri_share[i] = inc
                .tris(i)
                .iter()
                .map(|&f| geo.tri_area[f as usize] / 3.0)
                .sum();
            cv.seg_share[i] = inc
                .segs(i)
                .iter()
                .map(|&s| geo.seg_len[s as usize] / 2.0)
                .sum();
        }
        cv.refresh(c, inc, geo, dofs);
        cv
    }

    /// Recomputes W_n and W_D from the shares and the current thickness.
    pub fn refresh(&mut self, c: &Complex, inc: &Incidence, geo: &ElementGeometry, dofs: &DofMap) {
        let p = &c.particles;
        for i in 0..p.len() {
            let l = p.thickness[i];
            self.w[i] = if inc.is_point(i) {
                p.mass[i] / p.density[i]
            } else {
                self.tet_share[i] + l * self.tri_share[i] + 0.25 * PI * l * l * self.seg_share[i]
            };
        }
        for (d, &i) in dofs.dof_particle.iter().enumerate() {
            self.dof[d] = self.tet_share[i as usize];
        }
        for (f, tri) in c.tris.iter().enumerate() {
            let lbar = tri.iter().map(|&i| p.thickness[i as usize]).sum::<f64>() / 3.0;
            self.dof[dofs.tri(f as u32) as usize] = geo.tri_area[f] * lbar;
        }
        for (s, seg) in c.segs.iter().enumerate() {
            let l2 = seg
                .iter()
                .map(|&i| p.thickness[i as usize].powi(2))
                .sum::<f64>()
                / 2.0;
            self.dof[dofs.seg(s as u32) as usize] = geo.seg_len[s] * 0.25 * PI * l2;
        }
    }

    /// The thickness update (docs/method.md §1): for each particle with triangle or segment
    /// incidence, solve ρ W_n(λ) = m for λ ≥ `min_thickness`. Returns the total volume that
    /// could not be represented (tet share already above m/ρ, or λ clamped), in m³.
    pub fn update_thickness(
        &mut self,
        c: &mut Complex,
        inc: &Incidence,
        geo: &ElementGeometry,
        dofs: &DofMap,
        min_thickness: f64,
    ) -> f64 {
        let mut deficit = 0.0;
        let p = &mut c.particles;
        for i in 0..p.len() {
            let a = 0.25 * PI * self.seg_share[i];
            let b = self.tri_share[i];
            if a <= 0.0 && b <= 0.0 {
                continue;
            }
            let cc = self.tet_share[i] - p.mass[i] / p.density[i];
            let mut l = thickness_root(a, b, cc);
            if !(l >= min_thickness) {
                l = min_thickness;
            }
            p.thickness[i] = l;
            let w = self.tet_share[i] + l * b + a * l * l;
            deficit += (w - p.mass[i] / p.density[i]).abs();
        }
        self.refresh(c, inc, geo, dofs);
        deficit
    }

    /// Σ W_n (m³), summed in index order.
    pub fn total_volume(&self) -> f64 {
        self.w.iter().sum()
    }
}

/// The thickness λ that solves a λ² + b λ + c = 0 (docs/method.md §1): W_n(λ) = m/ρ with
/// `a` = (π/4) × the particle's segment length share, `b` its triangle area share and
/// `c` = tet share − m/ρ (c ≤ 0 for a physical state). The stable root, unclamped: it is
/// negative (or zero) where the tet share alone already exceeds m/ρ.
pub fn thickness_root(a: f64, b: f64, c: f64) -> f64 {
    if a > 0.0 {
        let disc = (b * b - 4.0 * a * c).max(0.0);
        if b > 0.0 {
            -2.0 * c / (b + disc.sqrt())
        } else {
            (-c / a).max(0.0).sqrt()
        }
    } else {
        -c / b
    }
}
