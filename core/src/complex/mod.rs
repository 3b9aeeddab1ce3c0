//! The simplicial complex: particles (struct of arrays) joined into tetrahedra, free triangles
//! and free segments; isolated particles are droplets (paper §4; docs/method.md §1).
//!
//! Only *maximal* simplices are stored: the triangle list holds free triangles (never faces of
//! a tet), the segment list free segments (never edges of a triangle or tet).

pub mod dofs;
pub mod geometry;
pub mod incidence;
pub mod mutation;
pub mod volumes;

use glam::{DMat3, DVec3};

pub use dofs::{DofKind, DofMap};
pub use geometry::Domain;
pub use incidence::Incidence;
pub use volumes::ControlVolumes;

/// Per-particle state, one vector per attribute (struct of arrays).
#[derive(Clone, Debug, Default)]
pub struct Particles {
    /// Position x (m).
    pub x: Vec<DVec3>,
    /// Velocity v (m/s).
    pub v: Vec<DVec3>,
    /// Mass m (kg). Never changes in fixed topology; remeshing moves it exactly.
    pub mass: Vec<f64>,
    /// Density ρ (kg/m³) of the particle's material (constant density, paper §5).
    pub density: Vec<f64>,
    /// Thickness λ (m): sheet thickness on triangles, filament *diameter* on segments (Eq. 4).
    pub thickness: Vec<f64>,
    /// Temperature T (the unit of the material's temperature coefficient c).
    pub temperature: Vec<f64>,
    /// Elastic part F_e of the deformation gradient F = F_e F_p (paper §3).
    pub fe: Vec<DMat3>,
    /// Plastic part F_p.
    pub fp: Vec<DMat3>,
    /// Meshing length scale h (m) (paper §8).
    pub length_scale: Vec<f64>,
    /// Index into the scene's material table.
    pub material: Vec<u16>,
    /// Extra per-particle quantities added by later layers (pigment concentrations, ...):
    /// each is blended by mass weight through the one mutation path of [`mutation`], so
    /// remeshing carries them without knowing what they are.
    pub channels: Vec<Channel>,
}

/// A named per-particle quantity of fixed width, stored particle-major
/// (`data[i*width..(i+1)*width]` belongs to particle i). Remeshing blends it by mass weight,
/// which is right for any intensive quantity (a concentration, a colour weight).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Channel {
    /// What it is ("pigment", ...).
    pub name: String,
    /// Values per particle.
    pub width: usize,
    /// The values.
    pub data: Vec<f64>,
    /// Names of the `width` components (the pigments of a pigment channel), for output; when
    /// empty the components are numbered.
    pub labels: Vec<String>,
}

impl Channel {
    /// The name of component `k`: its label, or its number.
    pub fn label(&self, k: usize) -> String {
        self.labels.get(k).cloned().unwrap_or_else(|| k.to_string())
    }
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Appends one particle at rest with identity deformation gradients; returns its index.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        x: DVec3,
        v: DVec3,
        mass: f64,
        density: f64,
        thickness: f64,
        temperature: f64,
        length_scale: f64,
        material: u16,
    ) -> u32 {
        self.x.push(x);
        self.v.push(v);
        self.mass.push(mass);
        self.density.push(density);
        self.thickness.push(thickness);
        self.temperature.push(temperature);
        self.fe.push(DMat3::IDENTITY);
        self.fp.push(DMat3::IDENTITY);
        self.length_scale.push(length_scale);
        self.material.push(material);
        for ch in &mut self.channels {
            ch.data.extend(std::iter::repeat_n(0.0, ch.width));
        }
        (self.x.len() - 1) as u32
    }

    /// Total mass Σ m (summed in index order).
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// Total momentum Σ m v.
    pub fn momentum(&self) -> DVec3 {
        self.mass.iter().zip(&self.v).map(|(&m, &v)| m * v).sum()
    }

    /// Kinetic energy Σ ½ m |v|².
    pub fn kinetic_energy(&self) -> f64 {
        self.mass
            .iter()
            .zip(&self.v)
            .map(|(&m, &v)| 0.5 * m * v.length_squared())
            .sum()
    }
}

/// Particles and the maximal simplices that join them.
#[derive(Clone, Debug, Default)]
pub struct Complex {
    /// Space the complex lives in (open or periodic).
    pub domain: Domain,
    /// The particles.
    pub particles: Particles,
    /// Tetrahedra (volumes).
    pub tets: Vec<[u32; 4]>,
    /// Free triangles (sheets).
    pub tris: Vec<[u32; 3]>,
    /// Free segments (filaments).
    pub segs: Vec<[u32; 2]>,
}

/// A structural fault found by [`Complex::validate`].
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ComplexError {
    /// An element refers to a particle index that does not exist.
    #[error("{kind} {element} refers to particle {particle}, but there are only {count} particles")]
    BadIndex {
        kind: &'static str,
        element: usize,
        particle: u32,
        count: usize,
    },
    /// An element repeats a vertex.
    #[error("{kind} {element} repeats a vertex ({vertices})")]
    RepeatedVertex {
        kind: &'static str,
        element: usize,
        vertices: String,
    },
    /// An element has zero or inverted measure.
    #[error("{kind} {element} is degenerate or inverted (signed measure {measure:e})")]
    Degenerate {
        kind: &'static str,
        element: usize,
        measure: f64,
    },
    /// A particle attribute is not finite or not positive where it must be.
    #[error("particle {particle}: {what}")]
    BadParticle { particle: usize, what: String },
}

impl Complex {
    /// Counts of (particles, tets, triangles, segments, points). A point is a particle that
    /// belongs to no element (a droplet).
    pub fn counts(&self, inc: &Incidence) -> (usize, usize, usize, usize, usize) {
        let points = (0..self.particles.len())
            .filter(|&i| inc.is_point(i))
            .count();
        (
            self.particles.len(),
            self.tets.len(),
            self.tris.len(),
            self.segs.len(),
            points,
        )
    }

    /// Edge vector `x_b − x_a` (minimum image in a periodic domain).
    #[inline]
    pub fn edge(&self, a: u32, b: u32) -> DVec3 {
        self.domain
            .delta(self.particles.x[a as usize], self.particles.x[b as usize])
    }

    /// The shortest edge of any element (tets, triangles, segments), or `None` without
    /// elements. The CFL condition uses it: an anisotropic element is as fragile as its
    /// shortest side.
    pub fn min_edge_length(&self) -> Option<f64> {
        let mut m = f64::INFINITY;
        let mut edge = |a: u32, b: u32| m = m.min(self.edge(a, b).length_squared());
        for t in &self.tets {
            for i in 0..4 {
                for j in i + 1..4 {
                    edge(t[i], t[j]);
                }
            }
        }
        for f in &self.tris {
            edge(f[0], f[1]);
            edge(f[1], f[2]);
            edge(f[2], f[0]);
        }
        for s in &self.segs {
            edge(s[0], s[1]);
        }
        m.is_finite().then(|| m.sqrt())
    }

    /// Signed volume of tet `t` (positive for the orientation the complex was built with).
    pub fn tet_signed_volume(&self, t: usize) -> f64 {
        let [a, b, c, d] = self.tets[t];
        geometry::tet_signed_volume(self.edge(a, b), self.edge(a, c), self.edge(a, d))
    }

    /// Checks indices, repeated vertices, inverted tets, degenerate triangles and segments,
    /// and finite positive particle attributes.
    pub fn validate(&self) -> Result<(), ComplexError> {
        let n = self.particles.len();
        let p = &self.particles;
        for i in 0..n {
            let bad = |what: String| ComplexError::BadParticle { particle: i, what };
            if !p.x[i].is_finite() || !p.v[i].is_finite() {
                return Err(bad(format!(
                    "non-finite position {:?} or velocity {:?}",
                    p.x[i], p.v[i]
                )));
            }
            if !(p.mass[i] > 0.0 && p.mass[i].is_finite()) {
                return Err(bad(format!("mass {} is not positive", p.mass[i])));
            }
            if !(p.density[i] > 0.0 && p.density[i].is_finite()) {
                return Err(bad(format!("density {} is not positive", p.density[i])));
            }
            if !(p.thickness[i] >= 0.0 && p.thickness[i].is_finite()) {
                return Err(bad(format!("thickness {} is negative", p.thickness[i])));
            }
        }
        fn check<const K: usize>(
            kind: &'static str,
            elems: &[[u32; K]],
            n: usize,
        ) -> Result<(), ComplexError> {
            for (e, vs) in elems.iter().enumerate() {
                for &v in vs {
                    if v as usize >= n {
                        return Err(ComplexError::BadIndex {
                            kind,
                            element: e,
                            particle: v,
                            count: n,
                        });
                    }
                }
                for a in 0..K {
                    for b in a + 1..K {
                        if vs[a] == vs[b] {
                            return Err(ComplexError::RepeatedVertex {
                                kind,
                                element: e,
                                vertices: format!("{vs:?}"),
                            });
                        }
                    }
                }
            }
            Ok(())
        }
        check("tet", &self.tets, n)?;
        check("triangle", &self.tris, n)?;
        check("segment", &self.segs, n)?;
        for t in 0..self.tets.len() {
            let v = self.tet_signed_volume(t);
            if !(v > 0.0) {
                return Err(ComplexError::Degenerate {
                    kind: "tet",
                    element: t,
                    measure: v,
                });
            }
        }
        for (f, &[a, b, c]) in self.tris.iter().enumerate() {
            let area = 0.5 * self.edge(a, b).cross(self.edge(a, c)).length();
            if !(area > 0.0) {
                return Err(ComplexError::Degenerate {
                    kind: "triangle",
                    element: f,
                    measure: area,
                });
            }
        }
        for (s, &[a, b]) in self.segs.iter().enumerate() {
            let l = self.edge(a, b).length();
            if !(l > 0.0) {
                return Err(ComplexError::Degenerate {
                    kind: "segment",
                    element: s,
                    measure: l,
                });
            }
        }
        Ok(())
    }
}
