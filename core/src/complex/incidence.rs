//! Particle → element incidence, in compressed rows (rebuilt whenever topology changes).

use super::Complex;

/// For every particle, the tets, free triangles and free segments that contain it, each list
/// in increasing element order (so every loop over it is deterministic).
#[derive(Clone, Debug, Default)]
pub struct Incidence {
    tet_ptr: Vec<u32>,
    tet_idx: Vec<u32>,
    tri_ptr: Vec<u32>,
    tri_idx: Vec<u32>,
    seg_ptr: Vec<u32>,
    seg_idx: Vec<u32>,
}

fn build<const K: usize>(n: usize, elems: &[[u32; K]]) -> (Vec<u32>, Vec<u32>) {
    let mut ptr = vec![0u32; n + 1];
    for e in elems {
        for &v in e {
            ptr[v as usize + 1] += 1;
        }
    }
    for i in 0..n {
        ptr[i + 1] += ptr[i];
    }
    let mut fill = ptr.clone();
    let mut idx = vec![0u32; ptr[n] as usize];
    for (k, e) in elems.iter().enumerate() {
        for &v in e {
            idx[fill[v as usize] as usize] = k as u32;
            fill[v as usize] += 1;
        }
    }
    (ptr, idx)
}

impl Incidence {
    /// Builds incidence for the complex's current topology.
    pub fn new(c: &Complex) -> Self {
        let n = c.particles.len();
        let (tet_ptr, tet_idx) = build(n, &c.tets);
        let (tri_ptr, tri_idx) = build(n, &c.tris);
        let (seg_ptr, seg_idx) = build(n, &c.segs);
        Incidence {
            tet_ptr,
            tet_idx,
            tri_ptr,
            tri_idx,
            seg_ptr,
            seg_idx,
        }
    }

    /// Tets containing particle `i`.
    #[inline]
    pub fn tets(&self, i: usize) -> &[u32] {
        &self.tet_idx[self.tet_ptr[i] as usize..self.tet_ptr[i + 1] as usize]
    }

    /// Free triangles containing particle `i`.
    #[inline]
    pub fn tris(&self, i: usize) -> &[u32] {
        &self.tri_idx[self.tri_ptr[i] as usize..self.tri_ptr[i + 1] as usize]
    }

    /// Free segments containing particle `i`.
    #[inline]
    pub fn segs(&self, i: usize) -> &[u32] {
        &self.seg_idx[self.seg_ptr[i] as usize..self.seg_ptr[i + 1] as usize]
    }

    /// Whether particle `i` belongs to no element (a droplet).
    #[inline]
    pub fn is_point(&self, i: usize) -> bool {
        self.tets(i).is_empty() && self.tris(i).is_empty() && self.segs(i).is_empty()
    }

    /// The particle's codimension: 0 if it is in a tet, 1 if in a free triangle only (or a
    /// triangle and segments), 2 if in segments only, 3 for a droplet.
    pub fn codimension(&self, i: usize) -> u8 {
        if !self.tets(i).is_empty() {
            0
        } else if !self.tris(i).is_empty() {
            1
        } else if !self.segs(i).is_empty() {
            2
        } else {
            3
        }
    }
}
