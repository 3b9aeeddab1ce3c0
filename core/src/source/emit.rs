//! [`Source::emit`]: placing layers, joining them into bands, and the mass rule (module docs
//! of [`crate::source`]).

use glam::DVec3;

use super::outlet::{Band, Section, frame};
use super::{EmitReport, LastLayer, Source};
use crate::complex::Complex;

impl Source {
    /// Emits what flowed through the outlet during (t0, t1] into `complex`; returns what was
    /// added. Layers k with t_k ≤ t1 not placed before are placed, advanced to where free
    /// flight puts them at t1; layers that left by t0 but were never placed are skipped (a
    /// gap in the flow: the next layer starts a new piece). Does nothing if the source is
    /// invalid, t0 or t1 is not finite, or t1 ≤ t0. The work is proportional to the number
    /// of layers flowed in the interval.
    pub fn emit(&mut self, complex: &mut Complex, t0: f64, t1: f64) -> EmitReport {
        let mut report = EmitReport::default();
        if !(t0.is_finite() && t1.is_finite() && t1 > t0) || self.validate().is_err() {
            return report;
        }
        let skipped_to = self.layers_by(t0);
        if skipped_to > self.state.next_layer {
            self.state.next_layer = skipped_to;
            self.state.last = None;
        }
        let end = self.layers_by(t1);
        for k in self.state.next_layer..end {
            self.place_layer(complex, k, t1, &mut report);
        }
        self.state.next_layer = self.state.next_layer.max(end);
        report
    }

    /// Number of layers that have left the outlet by time `t`: 0 before any flow, else
    /// floor(ℓ(t)/spacing) + 1 with ℓ(t) the flowed length (layer 0 leaves at `start`).
    fn layers_by(&self, t: f64) -> u64 {
        let flowed = self.speed * (t.min(self.stop) - self.start);
        if flowed > 0.0 {
            ((flowed / self.spacing).floor() as u64).saturating_add(1)
        } else {
            0
        }
    }

    /// Places layer `k` as it is at time `t1`, joined to the newest layer when it fits.
    fn place_layer(&mut self, c: &mut Complex, k: u64, t1: f64, report: &mut EmitReport) {
        let t_k = self.start + k as f64 * (self.spacing / self.speed);
        let shape = *self.shape_at(t_k);
        let section = Section::new(&shape, self.spacing);
        let n = section.points.len();
        let d = self.direction.normalize();
        let (e1, e2) = frame(d);
        let centre = self.position + d * (self.speed * (t1 - t_k)).max(0.0);
        let xs: Vec<DVec3> = section
            .points
            .iter()
            .map(|p| c.domain.wrap(centre + e1 * p.x + e2 * p.y))
            .collect();

        let previous = self.state.last.take().filter(|l| {
            l.layer + 1 == k
                && l.shape == shape
                && l.particles.iter().all(|&p| {
                    c.particles
                        .mass
                        .get(p as usize)
                        .is_some_and(|&m| m > 0.0 && m.is_finite())
                })
        });
        let band = previous.as_ref().and_then(|l| {
            let band = Band::new(&shape, &section, self.spacing, self.density, k);
            band.fits(c, &l.particles, &xs, self.density, shape.thickness())
        });

        let rho = self.density;
        let (masses, pending) = match (&previous, &band) {
            (Some(prev), Some(band)) => {
                // The previous layer gets the band's shares less what it already holds for it.
                for i in 0..n {
                    let add = band.share[i] - prev.pending[i];
                    c.particles.mass[prev.particles[i] as usize] += add;
                    report.mass += add;
                    report.volume -= prev.pending[i] / rho;
                }
                report.volume += band.volume;
                (band.share[n..].to_vec(), vec![0.0; n])
            }
            _ => {
                // A new piece: provisionally, the shares of the band that will join it.
                let next = Band::new(&shape, &section, self.spacing, rho, k + 1);
                let provisional = next.share[..n].to_vec();
                report.volume += provisional.iter().sum::<f64>() / rho;
                report.pieces += 1;
                (provisional.clone(), provisional)
            }
        };
        let lambda = shape.thickness();
        let v = self.speed * d;
        let particles: Vec<u32> = xs
            .iter()
            .zip(&masses)
            .map(|(&x, &m)| {
                report.mass += m;
                c.particles.push(
                    x,
                    v,
                    m,
                    rho,
                    lambda,
                    self.temperature,
                    self.spacing,
                    self.material,
                )
            })
            .collect();
        if let (Some(prev), Some(band)) = (&previous, &band) {
            let global = |v: u32| {
                let v = v as usize;
                if v < n {
                    prev.particles[v]
                } else {
                    particles[v - n]
                }
            };
            c.tets.extend(band.tets.iter().map(|t| t.map(global)));
            c.tris.extend(band.tris.iter().map(|f| f.map(global)));
            c.segs.extend(band.segs.iter().map(|s| s.map(global)));
            report.tets += band.tets.len();
            report.tris += band.tris.len();
            report.segs += band.segs.len();
        }
        report.particles += n;
        report.layers += 1;
        self.state.last = Some(LastLayer {
            layer: k,
            shape,
            particles,
            pending,
        });
    }
}
