//! Structural invariants of a complex after remeshing, and the tet quality distribution.
//! Property tests and the `remesh-*` verification cases check these after every operation.

use std::collections::HashSet;

use super::editor::MeshEditor;
use super::quality::{tet_min_dihedral_deg, tet_quality};
use crate::complex::Complex;

/// Checks what [`Complex::validate`] checks (indices, repeated vertices, inverted tets,
/// degenerate triangles and segments, finite positive attributes) plus: no duplicate
/// element, free triangles are faces of no tet, free segments edges of no tet or triangle,
/// every tet face shared by at most two tets.
pub fn check_complex(c: &Complex) -> Result<(), String> {
    c.validate().map_err(|e| e.to_string())?;
    let mut tets: HashSet<[u32; 4]> = HashSet::new();
    let mut face_count: std::collections::HashMap<[u32; 3], u32> = Default::default();
    let mut edges: HashSet<[u32; 2]> = HashSet::new();
    for (t, tt) in c.tets.iter().enumerate() {
        let mut k = *tt;
        k.sort_unstable();
        if !tets.insert(k) {
            return Err(format!("tet {t} {tt:?} is a duplicate"));
        }
        for skip in 0..4 {
            let mut f = [0u32; 3];
            let mut n = 0;
            for (m, &v) in k.iter().enumerate() {
                if m != skip {
                    f[n] = v;
                    n += 1;
                }
            }
            let e = face_count.entry(f).or_insert(0);
            *e += 1;
            if *e > 2 {
                return Err(format!("face {f:?} is shared by more than two tets"));
            }
        }
        for i in 0..4 {
            for j in i + 1..4 {
                edges.insert([k[i], k[j]]);
            }
        }
    }
    let mut tris: HashSet<[u32; 3]> = HashSet::new();
    for (f, ff) in c.tris.iter().enumerate() {
        let mut k = *ff;
        k.sort_unstable();
        if face_count.contains_key(&k) {
            return Err(format!("free triangle {f} {ff:?} is a face of a tet"));
        }
        if !tris.insert(k) {
            return Err(format!("triangle {f} {ff:?} is a duplicate"));
        }
        edges.insert([k[0], k[1]]);
        edges.insert([k[1], k[2]]);
        edges.insert([k[0], k[2]]);
    }
    let mut segs: HashSet<[u32; 2]> = HashSet::new();
    for (s, ss) in c.segs.iter().enumerate() {
        let k = [ss[0].min(ss[1]), ss[0].max(ss[1])];
        if edges.contains(&k) {
            return Err(format!(
                "free segment {s} {ss:?} is an edge of a tet or triangle"
            ));
        }
        if !segs.insert(k) {
            return Err(format!("segment {s} {ss:?} is a duplicate"));
        }
    }
    Ok(())
}

/// Checks that the editor's per-particle incidence lists hold exactly the live elements.
pub fn check_incidence(ed: &MeshEditor) -> Result<(), String> {
    let c = &ed.complex;
    for i in 0..ed.len() as u32 {
        for &t in ed.tets_of(i) {
            if !ed.tet_alive(t) || !c.tets[t as usize].contains(&i) {
                return Err(format!(
                    "particle {i} lists tet {t}, which does not hold it"
                ));
            }
        }
        for &f in ed.tris_of(i) {
            if !ed.tri_alive(f) || !c.tris[f as usize].contains(&i) {
                return Err(format!(
                    "particle {i} lists triangle {f}, which does not hold it"
                ));
            }
        }
        for &s in ed.segs_of(i) {
            if !ed.seg_alive(s) || !c.segs[s as usize].contains(&i) {
                return Err(format!(
                    "particle {i} lists segment {s}, which does not hold it"
                ));
            }
        }
        if ed.is_dead(i) && !ed.is_point(i) {
            return Err(format!("absorbed particle {i} still has elements"));
        }
    }
    let live_tet_refs: usize = (0..c.tets.len() as u32)
        .filter(|&t| ed.tet_alive(t))
        .count()
        * 4;
    let listed: usize = (0..ed.len() as u32).map(|i| ed.tets_of(i).len()).sum();
    if live_tet_refs != listed {
        return Err(format!(
            "{live_tet_refs} tet-vertex references but {listed} listed"
        ));
    }
    let live_tri_refs: usize = (0..c.tris.len() as u32)
        .filter(|&f| ed.tri_alive(f))
        .count()
        * 3;
    let listed: usize = (0..ed.len() as u32).map(|i| ed.tris_of(i).len()).sum();
    if live_tri_refs != listed {
        return Err(format!(
            "{live_tri_refs} triangle-vertex references but {listed} listed"
        ));
    }
    let live_seg_refs: usize = (0..c.segs.len() as u32)
        .filter(|&s| ed.seg_alive(s))
        .count()
        * 2;
    let listed: usize = (0..ed.len() as u32).map(|i| ed.segs_of(i).len()).sum();
    if live_seg_refs != listed {
        return Err(format!(
            "{live_seg_refs} segment-vertex references but {listed} listed"
        ));
    }
    Ok(())
}

/// [`check_incidence`] and [`check_complex`] on the editor's current state.
pub fn check_editor(ed: &MeshEditor) -> Result<(), String> {
    check_incidence(ed)?;
    check_complex(&ed.snapshot())
}

/// The distribution of tet quality in a complex.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TetQualityStats {
    /// Number of tets.
    pub count: usize,
    /// Smallest dihedral angle over all tets (degrees).
    pub min_dihedral_deg: f64,
    /// Tets whose smallest dihedral angle lies in [0,1), [1,5), [5,10), [10,20), [20,30),
    /// [30,40), [40,50), [50,60), [60,70.53] degrees.
    pub dihedral_histogram: [usize; 9],
    /// Smallest and mean volume–length quality.
    pub min_quality: f64,
    /// Mean volume–length quality.
    pub mean_quality: f64,
}

/// Bin edges of [`TetQualityStats::dihedral_histogram`] (degrees).
pub const DIHEDRAL_BINS: [f64; 9] = [0.0, 1.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0];

/// Measures the tet quality distribution.
pub fn tet_quality_stats(c: &Complex) -> TetQualityStats {
    let mut s = TetQualityStats {
        count: c.tets.len(),
        min_dihedral_deg: f64::INFINITY,
        min_quality: f64::INFINITY,
        ..Default::default()
    };
    let mut sum = 0.0;
    for tt in &c.tets {
        let x0 = c.particles.x[tt[0] as usize];
        let p = tt.map(|v| x0 + c.edge(tt[0], v));
        let d = tet_min_dihedral_deg(p);
        let q = tet_quality(p);
        s.min_dihedral_deg = s.min_dihedral_deg.min(d);
        s.min_quality = s.min_quality.min(q);
        sum += q;
        let bin = DIHEDRAL_BINS.iter().rposition(|&e| d >= e).unwrap_or(0);
        s.dihedral_histogram[bin] += 1;
    }
    if s.count > 0 {
        s.mean_quality = sum / s.count as f64;
    }
    s
}
