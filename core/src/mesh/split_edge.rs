//! Edge split (paper §8; docs/method.md §7): a new particle at the midpoint of edge (a, b),
//! every incident tet, triangle and segment cut in two.
//!
//! Mass rule (exact and local): a midpoint split halves the elements around the edge, so a
//! and b each lose a known part of their control volume W (Eq. 4) — V_t/8 of each tet, λ A_f/6
//! of each triangle, (π/4) λ² L_s/4 of each segment — while every other vertex keeps its
//! share. The new particle takes the same fraction of each endpoint's *mass* as that endpoint
//! loses of its W, so ρW = m is preserved wherever it held, mass and momentum are exact, and
//! its attributes are the mass-weighted blend of the moved parts (parents {a, b}). The
//! endpoints' thickness is settled first ([`MeshEditor::settle_thickness`]), so λ is the one
//! their mass implies, not one left from before advection or from before a flattening.

use std::f64::consts::PI;

use super::editor::MeshEditor;

/// The measure of particle `a`'s control volume and the part of it that moves to the
/// midpoint when edge (a, b) is split, by codimension: ((W_tet, lost_tet), (area share,
/// lost area), (length share, lost length)).
fn shares(ed: &MeshEditor, a: u32, b: u32) -> [(f64, f64); 3] {
    let (mut w_v, mut w_a, mut w_l) = (0.0, 0.0, 0.0);
    let (mut l_v, mut l_a, mut l_l) = (0.0, 0.0, 0.0);
    for &t in ed.tets_of(a) {
        let v = ed.tet_volume(ed.complex.tets[t as usize]).abs();
        w_v += v / 4.0;
        if ed.complex.tets[t as usize].contains(&b) {
            l_v += v / 8.0;
        }
    }
    for &f in ed.tris_of(a) {
        let [i, j, k] = ed.complex.tris[f as usize];
        let area = 0.5 * ed.edge(i, j).cross(ed.edge(i, k)).length();
        w_a += area / 3.0;
        if ed.complex.tris[f as usize].contains(&b) {
            l_a += area / 6.0;
        }
    }
    for &s in ed.segs_of(a) {
        let [i, j] = ed.complex.segs[s as usize];
        let len = ed.edge(i, j).length();
        w_l += len / 2.0;
        if ed.complex.segs[s as usize].contains(&b) {
            l_l += len / 4.0;
        }
    }
    [(w_v, l_v), (w_a, l_a), (w_l, l_l)]
}

/// The fraction of particle `a`'s control volume W (at its settled thickness) that moves to
/// the midpoint when edge (a, b) is split; `None` where the edge carries none of a's volume
/// (a sheet or filament edge of zero thickness at a).
fn lost_fraction(ed: &MeshEditor, a: u32, b: u32) -> Option<f64> {
    let lam = ed.complex.particles.thickness[a as usize];
    let [(w_v, l_v), (w_a, l_a), (w_l, l_l)] = shares(ed, a, b);
    let c = 0.25 * PI * lam * lam;
    let w = w_v + lam * w_a + c * w_l;
    let lost = l_v + lam * l_a + c * l_l;
    (w > 0.0 && lost > 0.0).then(|| (lost / w).clamp(0.0, 1.0))
}

/// Of the measure share of its edge's codimension, the fraction of mass the midpoint of a
/// zero-thickness sheet or filament edge takes from each endpoint (see
/// `measure_fraction`).
pub const ZERO_THICKNESS_MASS_FRACTION: f64 = 1e-3;

/// Where neither endpoint has volume on the edge (a sheet or filament of zero thickness:
/// both endpoints' tet shares already exceed their m/ρ), the new particle still needs mass,
/// and whatever it takes comes out of the endpoints' tets and becomes new sheet volume
/// (m/ρ). It takes [`ZERO_THICKNESS_MASS_FRACTION`] of the measure share of the edge's
/// codimension from each endpoint: a thin sheet point, not a full share (a full share made
/// 1.2e-4 of the soak ball's volume in one split).
fn measure_fraction(ed: &MeshEditor, a: u32, b: u32) -> f64 {
    let [(w_v, l_v), (w_a, l_a), (w_l, l_l)] = shares(ed, a, b);
    for (l, w) in [(l_a, w_a), (l_l, w_l), (l_v, w_v)] {
        if l > 0.0 && w > 0.0 {
            return ZERO_THICKNESS_MASS_FRACTION * (l / w).clamp(0.0, 1.0);
        }
    }
    0.0
}

/// Splits edge (a, b) at its midpoint; returns the new particle. The edge must belong to at
/// least one live element.
pub fn split_edge(ed: &mut MeshEditor, a: u32, b: u32) -> u32 {
    ed.settle_thickness(&[a, b]);
    // An endpoint whose sheet has no thickness gives nothing (its mass belongs to its tets;
    // moving it into the sheet would make volume), unless neither endpoint has any.
    let (ra, rb) = match (lost_fraction(ed, a, b), lost_fraction(ed, b, a)) {
        (None, None) => (measure_fraction(ed, a, b), measure_fraction(ed, b, a)),
        (ra, rb) => (ra.unwrap_or(0.0), rb.unwrap_or(0.0)),
    };
    let xm = ed.x(a) + 0.5 * ed.edge(a, b);
    let tets = ed.edge_tets(a, b);
    let tris = ed.edge_tris(a, b);
    let segs = ed.edge_segs(a, b);
    let m = ed.split_off(&[(a, ra), (b, rb)], xm);
    for t in tets {
        let old = ed.complex.tets[t as usize];
        ed.remove_tet(t);
        ed.add_tet(old.map(|v| if v == b { m } else { v }));
        ed.add_tet(old.map(|v| if v == a { m } else { v }));
    }
    for f in tris {
        let old = ed.complex.tris[f as usize];
        ed.remove_tri(f);
        ed.add_tri(old.map(|v| if v == b { m } else { v }));
        ed.add_tri(old.map(|v| if v == a { m } else { v }));
    }
    for s in segs {
        let old = ed.complex.segs[s as usize];
        ed.remove_seg(s);
        ed.add_seg(old.map(|v| if v == b { m } else { v }));
        ed.add_seg(old.map(|v| if v == a { m } else { v }));
    }
    ed.settle_thickness(&[a, b, m]);
    m
}
