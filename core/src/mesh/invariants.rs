//! Structural invariants of a complex after remeshing, and the tet quality distribution.
//! Property tests and the `remesh-*` verification cases check these after every operation.

use super::editor::MeshEditor;
use super::quality::{tet_min_dihedral_deg, tet_quality};
use crate::complex::Complex;

/// Checks what [`Complex::validate`] checks (indices, repeated vertices, inverted tets,
/// degenerate triangles and segments, finite positive attributes) plus: no duplicate
/// element, free triangles are faces of no tet, free segments edges of no tet or triangle,
/// every tet face shared by at most two tets.
pub fn check_complex(c: &Complex) -> Result<(), String> {
    c.validate().map_err(|e| e.to_string())?;
    // Sorted key lists rather than hash sets: the soak test runs this after every step on
    // ~180k tets, and one sort of the faces is several times cheaper than hashing them.
    let sorted = |mut k: [u32; 4]| {
        k.sort_unstable();
        k
    };
    let mut tets: Vec<([u32; 4], usize)> = c
        .tets
        .iter()
        .enumerate()
        .map(|(t, tt)| (sorted(*tt), t))
        .collect();
    tets.sort_unstable();
    if let Some(w) = tets.windows(2).find(|w| w[0].0 == w[1].0) {
        let t = w[1].1;
        return Err(format!("tet {t} {:?} is a duplicate", c.tets[t]));
    }
    let mut faces: Vec<[u32; 3]> = Vec::with_capacity(4 * tets.len());
    // Edges are only needed to check free segments.
    let want_edges = !c.segs.is_empty();
    let mut edges: Vec<[u32; 2]> = Vec::new();
    for (k, _) in &tets {
        faces.extend([
            [k[1], k[2], k[3]],
            [k[0], k[2], k[3]],
            [k[0], k[1], k[3]],
            [k[0], k[1], k[2]],
        ]);
        if want_edges {
            for i in 0..4 {
                for j in i + 1..4 {
                    edges.push([k[i], k[j]]);
                }
            }
        }
    }
    faces.sort_unstable();
    if let Some(w) = faces.windows(3).find(|w| w[0] == w[2]) {
        return Err(format!("face {:?} is shared by more than two tets", w[0]));
    }
    let mut tris: Vec<([u32; 3], usize)> = Vec::with_capacity(c.tris.len());
    for (f, ff) in c.tris.iter().enumerate() {
        let mut k = *ff;
        k.sort_unstable();
        if faces.binary_search(&k).is_ok() {
            return Err(format!("free triangle {f} {ff:?} is a face of a tet"));
        }
        tris.push((k, f));
        if want_edges {
            edges.extend([[k[0], k[1]], [k[1], k[2]], [k[0], k[2]]]);
        }
    }
    tris.sort_unstable();
    if let Some(w) = tris.windows(2).find(|w| w[0].0 == w[1].0) {
        let f = w[1].1;
        return Err(format!("triangle {f} {:?} is a duplicate", c.tris[f]));
    }
    edges.sort_unstable();
    edges.dedup();
    let mut segs: Vec<([u32; 2], usize)> = Vec::with_capacity(c.segs.len());
    for (s, ss) in c.segs.iter().enumerate() {
        let k = [ss[0].min(ss[1]), ss[0].max(ss[1])];
        if edges.binary_search(&k).is_ok() {
            return Err(format!(
                "free segment {s} {ss:?} is an edge of a tet or triangle"
            ));
        }
        segs.push((k, s));
    }
    segs.sort_unstable();
    if let Some(w) = segs.windows(2).find(|w| w[0].0 == w[1].0) {
        let s = w[1].1;
        return Err(format!("segment {s} {:?} is a duplicate", c.segs[s]));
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

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::check_complex;
    use crate::complex::Complex;
    use crate::scene::build::add_tet_block;

    /// A 2×1×1 block of Kuhn tets (12 tets), valid.
    fn block() -> Complex {
        let mut c = Complex::default();
        let attr = crate::verify::common::attr(1000.0, 1.0);
        add_tet_block(
            &mut c,
            DVec3::ZERO,
            DVec3::new(2.0, 1.0, 1.0),
            [2, 1, 1],
            [false; 3],
            attr,
            &|_| true,
        );
        c
    }

    fn add(c: &mut Complex, x: DVec3) -> u32 {
        c.particles
            .push(x, DVec3::ZERO, 1.0, 1000.0, 0.1, 0.0, 1.0, 0)
    }

    fn expect(c: &Complex, what: &str) {
        match check_complex(c) {
            Ok(()) => panic!("check_complex accepted a complex with {what}"),
            Err(e) => assert!(e.contains(what), "expected '{what}', got '{e}'"),
        }
    }

    #[test]
    fn accepts_a_valid_block() {
        assert_eq!(check_complex(&block()), Ok(()));
    }

    /// Regression for the sort-based rewrite (it replaced hash sets): every invariant must
    /// still be caught.
    #[test]
    fn catches_every_broken_invariant() {
        let mut c = block();
        let t = c.tets[3];
        c.tets.push([t[1], t[0], t[3], t[2]]);
        expect(&c, "is a duplicate");

        let mut c = block();
        let t = c.tets[0];
        let f = [t[0], t[1], t[2]];
        c.tris.push(f);
        expect(&c, "is a face of a tet");

        let mut c = block();
        let e = [c.tets[0][0], c.tets[0][1]];
        c.segs.push(e);
        expect(&c, "is an edge of a tet or triangle");

        let mut c = block();
        let n = c.particles.len() as u32;
        add(&mut c, DVec3::new(5.0, 0.0, 0.0));
        add(&mut c, DVec3::new(6.0, 0.0, 0.0));
        add(&mut c, DVec3::new(5.0, 1.0, 0.0));
        c.tris.push([n, n + 1, n + 2]);
        c.tris.push([n + 2, n, n + 1]);
        expect(&c, "triangle 1");

        let mut c = block();
        let n = c.particles.len() as u32;
        add(&mut c, DVec3::new(5.0, 0.0, 0.0));
        add(&mut c, DVec3::new(6.0, 0.0, 0.0));
        c.segs.push([n, n + 1]);
        c.segs.push([n + 1, n]);
        expect(&c, "segment 1");

        // A third tet on an interior face: a point above the face shared by two tets.
        let mut c = block();
        let (mut shared, mut count) = (None, std::collections::BTreeMap::new());
        for tt in &c.tets {
            let mut k = *tt;
            k.sort_unstable();
            for skip in 0..4 {
                let f: Vec<u32> = (0..4).filter(|&m| m != skip).map(|m| k[m]).collect();
                *count.entry(f).or_insert(0) += 1;
            }
        }
        for (f, n) in count {
            if n == 2 {
                shared = Some(f);
                break;
            }
        }
        let f = shared.expect("an interior face");
        let n = c.particles.len() as u32;
        add(&mut c, DVec3::new(0.37, 0.61, 2.9));
        let mut tet = [f[0], f[1], f[2], n];
        let x = |i: u32| c.particles.x[i as usize];
        let v = (x(tet[1]) - x(tet[0])).dot((x(tet[2]) - x(tet[0])).cross(x(tet[3]) - x(tet[0])));
        if v < 0.0 {
            tet.swap(0, 1);
        }
        c.tets.push(tet);
        expect(&c, "shared by more than two tets");
    }
}
