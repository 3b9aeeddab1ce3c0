//! The time step the paint allows: the CFL condition and, with remeshing, the inversion
//! guard.

use glam::DVec3;

use super::Simulation;
use super::dt_log::{DtBound, DtRule};

/// Fraction of a tet's smallest altitude its vertices may travel relative to each other in
/// one step when remeshing (see [`Simulation::cfl_dt`]).
pub const INVERSION_GUARD: f64 = 0.5;

impl Simulation {
    /// The time step the CFL condition allows now: `cfl · h / max |v|`, capped by `max_dt`
    /// (which also bounds the first step of a body starting from rest).
    ///
    /// h is the shortest element edge (the smallest meshing length scale when there are only
    /// droplets). With remeshing on, each element also gets the inversion guard: no vertex may travel, relative to the element's others, more than
    /// [`INVERSION_GUARD`] of its smallest altitude (tets, triangles) or length (segments) in
    /// one step. A short edge the remesher is about to collapse then limits Δt only if it
    /// is also being squeezed fast: taking the global shortest edge over the global fastest
    /// particle instead made a brush crossing a glob (10 µm edges at the fibers, paint at
    /// 5 cm/s) step at 30 µm and stall.
    pub fn cfl_dt(&self) -> f64 {
        self.cfl_bound().dt
    }

    /// [`Simulation::cfl_dt`] with the rule that sets it: the CFL condition, the
    /// inversion guard or `max_dt`.
    pub fn cfl_bound(&self) -> DtBound {
        let p = &self.complex.particles;
        let smallest_scale = || p.length_scale.iter().copied().fold(f64::INFINITY, f64::min);
        let hmin = self
            .complex
            .min_edge_length()
            .unwrap_or_else(smallest_scale);
        let vmax = p.v.iter().map(|v| v.length()).fold(0.0, f64::max);
        let max_dt = DtBound::new(self.settings.max_dt, DtRule::MaxDt);
        let mut dt = if vmax > 0.0 && hmin.is_finite() {
            max_dt.min(DtBound::new(
                self.settings.cfl * hmin / vmax,
                DtRule::PaintCfl,
            ))
        } else {
            max_dt
        };
        if self.settings.remesh.is_some() {
            let d = |x0: DVec3, i: u32| x0 + self.complex.domain.delta(x0, p.x[i as usize]);
            let rel = |vs: &[u32]| {
                let mut r = 0.0f64;
                for (k, &a) in vs.iter().enumerate() {
                    for &b in &vs[k + 1..] {
                        r = r.max((p.v[a as usize] - p.v[b as usize]).length());
                    }
                }
                r
            };
            let mut guard = |size: f64, rel: f64| {
                if rel > 0.0 {
                    dt = dt.min(DtBound::new(
                        INVERSION_GUARD * size / rel,
                        DtRule::InversionGuard,
                    ));
                }
            };
            for tet in &self.complex.tets {
                let x0 = p.x[tet[0] as usize];
                let alt = crate::mesh::quality::tet_min_altitude(tet.map(|v| d(x0, v)));
                guard(alt, rel(tet));
            }
            for tri in &self.complex.tris {
                let x0 = p.x[tri[0] as usize];
                let alt = crate::mesh::quality::tri_min_altitude(tri.map(|v| d(x0, v)));
                guard(alt, rel(tri));
            }
            for seg in &self.complex.segs {
                let x0 = p.x[seg[0] as usize];
                guard((d(x0, seg[1]) - x0).length(), rel(seg));
            }
        }
        dt
    }
}
