//! Degrees of freedom of the codimensional solves (paper §4): one scalar DOF at every tet
//! vertex (the particle itself), one at every free triangle's barycentre, one at every free
//! segment's centre. Points (droplets) carry none.
//!
//! Ordering: tet-vertex DOFs first in particle order, then triangles, then segments. The
//! ordering is a pure function of the topology, so every assembled matrix is deterministic.

use super::{Complex, Incidence};

/// What a DOF stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DofKind {
    /// The DOF of a tet vertex (holds the particle index).
    TetVertex(u32),
    /// The DOF of a free triangle (holds the triangle index).
    Triangle(u32),
    /// The DOF of a free segment (holds the segment index).
    Segment(u32),
}

/// Index maps between particles/elements and DOFs.
#[derive(Clone, Debug, Default)]
pub struct DofMap {
    /// `particle_dof[i]` is the tet-vertex DOF of particle i, or `u32::MAX` if it is in no tet.
    pub particle_dof: Vec<u32>,
    /// The particle of each tet-vertex DOF.
    pub dof_particle: Vec<u32>,
    /// Number of tet-vertex DOFs; triangle DOFs start here.
    pub tri_base: usize,
    /// First segment DOF.
    pub seg_base: usize,
    /// Total number of DOFs.
    pub len: usize,
}

impl DofMap {
    /// Builds the DOF numbering for the current topology.
    pub fn new(c: &Complex, inc: &Incidence) -> Self {
        let n = c.particles.len();
        let mut particle_dof = vec![u32::MAX; n];
        let mut dof_particle = Vec::new();
        for (i, d) in particle_dof.iter_mut().enumerate() {
            if !inc.tets(i).is_empty() {
                *d = dof_particle.len() as u32;
                dof_particle.push(i as u32);
            }
        }
        let tri_base = dof_particle.len();
        let seg_base = tri_base + c.tris.len();
        DofMap {
            particle_dof,
            dof_particle,
            tri_base,
            seg_base,
            len: seg_base + c.segs.len(),
        }
    }

    /// The DOF of triangle `f`.
    #[inline]
    pub fn tri(&self, f: u32) -> u32 {
        (self.tri_base + f as usize) as u32
    }

    /// The DOF of segment `s`.
    #[inline]
    pub fn seg(&self, s: u32) -> u32 {
        (self.seg_base + s as usize) as u32
    }

    /// Number of tet-vertex DOFs.
    pub fn tet_len(&self) -> usize {
        self.tri_base
    }

    /// What DOF `d` stands for.
    pub fn kind(&self, d: usize) -> DofKind {
        if d < self.tri_base {
            DofKind::TetVertex(self.dof_particle[d])
        } else if d < self.seg_base {
            DofKind::Triangle((d - self.tri_base) as u32)
        } else {
            DofKind::Segment((d - self.seg_base) as u32)
        }
    }
}
