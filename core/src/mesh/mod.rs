//! Adaptive codimensional meshing (paper §8; docs/method.md §7): edge split and collapse with
//! thresholds from the mean of the incident particles' meshing length scales, tet flips for
//! quality, the boundary-vertex snap that merges elements across codimensions, and the
//! codimension transitions (tet → triangles → segments → droplets, back up by snapping).
//!
//! One pass of [`remesh`] runs after advection each step, in this order: rupture of thin
//! sheets and filaments; snap (which gives back the volume a merge makes or loses,
//! [`restore_volume`]); split; collapse; quality (flips, then collapse of the worst
//! edge, then flattening of what is still flat, except that a flat tet lying on the
//! volume's surface is removed and its volume given back to its neighbours
//! ([`remove_sliver`]) rather than left as a flap of sheet); cap triangles to segments; cleanup
//! (maximality and duplicates). Every operation is local, edits go through
//! [`editor::MeshEditor`], and particle attributes change only through the mutation path of
//! [`crate::complex::mutation`], which also records each particle's parents. The pass first
//! settles every sheet and filament particle's thickness to what its mass implies at the
//! advected positions, and each operation settles the particles it touches
//! ([`editor::MeshEditor::settle_thickness`]), so mass moves with the volume it stands for.
//!
//! ```
//! use furrow_core::mesh::{remesh, RemeshSettings, Surroundings};
//! use furrow_core::scene::build::{add_tet_block, ShapeAttributes};
//! use furrow_core::complex::Complex;
//! use glam::DVec3;
//!
//! let mut c = Complex::default();
//! let attr = ShapeAttributes { density: 1000.0, length_scale: 0.1, ..Default::default() };
//! add_tet_block(&mut c, DVec3::ZERO, DVec3::splat(0.4), [4; 3], [false; 3], attr, &|_| true);
//! // Stretch it to twice its length along x: edges grow past the split threshold.
//! for x in c.particles.x.iter_mut() { x.x *= 2.0; }
//! let mass = c.particles.total_mass();
//! let (c, lineage, report) = remesh(c, &RemeshSettings::default(), Surroundings::Free);
//! assert!(report.splits > 0);
//! c.validate().unwrap();
//! assert!((c.particles.total_mass() - mass).abs() <= 1e-12 * mass);
//! assert_eq!(lineage.parents.len(), c.particles.len());
//! ```

pub mod cleanup;
pub mod collapse_edge;
pub mod editor;
pub mod flip_tets;
pub mod invariants;
pub mod land_paint;
pub mod length_scale;
pub mod quality;
pub mod remove_sliver;
pub mod restore_volume;
pub mod snap_vertices;
pub mod spatial_hash;
pub mod split_edge;
pub mod transitions;

#[cfg(test)]
mod tests;

use crate::complex::Complex;
use crate::complex::mutation::Lineage;
use collapse_edge::CollapseLimits;
use editor::MeshEditor;

/// Thresholds of the remesher (docs/method.md §7; the paper gives none). Lengths are relative to
/// the mean meshing length scale h̄ of the particles involved, thicknesses absolute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RemeshSettings {
    /// Split an edge longer than `c_split · h̄`.
    pub c_split: f64,
    /// Collapse an edge shorter than `c_coll · h̄`.
    pub c_coll: f64,
    /// Snap two non-adjacent boundary vertices closer than `c_snap · h̄`.
    pub c_snap: f64,
    /// A tet with smallest altitude below `c_flat · h̄` (or a triangle likewise) is flat.
    pub c_flat: f64,
    /// A segment shorter than `c_drop ·` its mean diameter becomes one droplet.
    pub c_drop: f64,
    /// A free triangle with mean thickness below this ruptures (m); 0 = never.
    pub rupture_thickness: f64,
    /// A free segment with mean diameter below this ruptures (m); 0 = never.
    pub rupture_diameter: f64,
    /// Quality floor (volume–length measure) for tets that collapses and snaps create.
    pub min_quality: f64,
    /// Tets below this quality are improved by flips and collapses.
    pub improve_quality: f64,
    /// No tet with a dihedral angle below this (degrees) survives a pass: it is flattened.
    pub min_dihedral_deg: f64,
    /// Whether vertex snapping is on.
    pub snap: bool,
    /// Scale of x, y and z in the meshing space (1, 1, 1 = isotropic). Every decision of
    /// the remesher — edge lengths against h̄ (split, collapse, snap), tet and triangle
    /// quality, dihedral angles, altitudes — is measured on `metric ⊙ x`; the operations
    /// themselves (midpoints, merged positions, volumes, masses, thickness) stay in real
    /// space, and a diagonal linear map keeps midpoints midpoints and volume ratios. A
    /// thin layer meshed with `(1, 1, s)` keeps tets s times wider than high, as a
    /// lubrication flow asks (the Huppert puddle), at 1/s² of the isotropic count; length
    /// scales are then meshing-space lengths (horizontal ones, for this metric).
    pub metric: glam::DVec3,
    /// Keep a thin volume a volume (off by default; scene key
    /// `remesh.collapse_embedded_slivers`): a flat tet with at most one free face is
    /// collapsed, along any of its edges and making edges up to
    /// [`EMBEDDED_SLIVER_STRETCH`] times the split threshold, before it would be
    /// flattened, and a collapse drops the image of a removed tet whose vertices all keep
    /// tets instead of leaving it as a triangle. Either way the triangles would lie on or
    /// in the volume, unsupported from below, and the projection kicks them (on the
    /// remeshed Huppert puddle to 0.1–0.75 m/s, a thousand times the flow's speed). It is
    /// off by default because a glob dragged into sheets and filaments
    /// (`assets/strokes/glob-drag.json`) then takes minutes for its last frame instead of
    /// seconds, for reasons not yet understood.
    pub collapse_embedded_slivers: bool,
}

impl Default for RemeshSettings {
    fn default() -> Self {
        RemeshSettings {
            c_split: 4.0 / 3.0,
            c_coll: 0.5,
            c_snap: 0.3,
            c_flat: 0.15,
            c_drop: 1.0,
            rupture_thickness: 0.0,
            rupture_diameter: 0.0,
            min_quality: 0.1,
            improve_quality: 0.2,
            min_dihedral_deg: 1.0,
            snap: true,
            metric: glam::DVec3::ONE,
            collapse_embedded_slivers: false,
        }
    }
}

/// What one pass did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct RemeshReport {
    /// Edge splits.
    pub splits: usize,
    /// Edge collapses (length-driven and quality-driven).
    pub collapses: usize,
    /// Vertex snaps.
    pub snaps: usize,
    /// Tet flips (2–3 and 3–2).
    pub flips: usize,
    /// Tets turned into triangles.
    pub tets_flattened: usize,
    /// Surface slivers removed, their volume given back to their neighbours (instead of a
    /// flap of sheet on the volume's surface; see [`remove_sliver`]).
    pub slivers_removed: usize,
    /// Cap triangles turned into segments.
    pub triangles_thinned: usize,
    /// Triangles removed by sheet rupture.
    pub triangles_ruptured: usize,
    /// Segments removed by filament rupture.
    pub segments_ruptured: usize,
    /// Segments collapsed into droplets.
    pub droplets: usize,
    /// Non-maximal, duplicate or degenerate triangles and segments removed.
    pub cleaned: usize,
}

impl std::ops::AddAssign for RemeshReport {
    fn add_assign(&mut self, r: RemeshReport) {
        self.splits += r.splits;
        self.collapses += r.collapses;
        self.snaps += r.snaps;
        self.flips += r.flips;
        self.tets_flattened += r.tets_flattened;
        self.slivers_removed += r.slivers_removed;
        self.triangles_thinned += r.triangles_thinned;
        self.triangles_ruptured += r.triangles_ruptured;
        self.segments_ruptured += r.segments_ruptured;
        self.droplets += r.droplets;
        self.cleaned += r.cleaned;
    }
}

impl RemeshReport {
    /// Whether the topology changed.
    pub fn changed(&self) -> bool {
        *self != RemeshReport::default()
    }
}

/// Unique edges of the live elements with their meshing-space lengths, sorted by
/// (length, a, b).
fn edges(ed: &MeshEditor) -> Vec<(f64, u32, u32)> {
    // Each edge once, as (a, b) with a < b in (a, b) order, from every particle's own
    // incidence (one small sort per particle instead of one sort of every tet's six edges).
    let mut out: Vec<(f64, u32, u32)> = Vec::new();
    let mut ring: Vec<u32> = Vec::new();
    let c = &ed.complex;
    for a in 0..ed.len() as u32 {
        ring.clear();
        for &t in ed.tets_of(a) {
            ring.extend(c.tets[t as usize].iter().copied().filter(|&b| b > a));
        }
        for &f in ed.tris_of(a) {
            ring.extend(c.tris[f as usize].iter().copied().filter(|&b| b > a));
        }
        for &sg in ed.segs_of(a) {
            ring.extend(c.segs[sg as usize].iter().copied().filter(|&b| b > a));
        }
        ring.sort_unstable();
        ring.dedup();
        out.extend(ring.iter().map(|&b| (ed.medge(a, b).length(), a, b)));
    }
    out.sort_by(by_key_then_ids);
    out
}

/// Orders (key, a, b) by key, then by the particle indices, so ties break deterministically.
pub(crate) fn by_key_then_ids(x: &(f64, u32, u32), y: &(f64, u32, u32)) -> std::cmp::Ordering {
    x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2))
}

/// How much longer than the split threshold the edges made by collapsing a flat tet with at
/// most one free face may be (stage 5). At 1 such tets were left to the flattening on the
/// remeshed Huppert puddle (every edge's collapse made an edge just over the threshold).
pub const EMBEDDED_SLIVER_STRETCH: f64 = 2.0;

/// How many times stage 5 sweeps the tets for flat ones (a sweep after one that changed
/// nothing is skipped).
pub const FLAT_SWEEPS: usize = 3;

/// Tries to collapse edge (a, b) in the preferred direction (the survivor is the boundary
/// vertex, else the heavier, else the lower index), then the other.
fn collapse_either(ed: &mut MeshEditor, a: u32, b: u32, lim: &CollapseLimits) -> bool {
    let key = |ed: &MeshEditor, v: u32| {
        (
            ed.is_boundary_vertex(v),
            ed.complex.particles.mass[v as usize],
        )
    };
    let (ka, kb) = (key(ed, a), key(ed, b));
    let b_survives = (kb.0, kb.1) > (ka.0, ka.1) || ((kb.0, kb.1) == (ka.0, ka.1) && b < a);
    let (from, into) = if b_survives { (a, b) } else { (b, a) };
    collapse_edge::try_collapse_edge(ed, from, into, lim)
        || collapse_edge::try_collapse_edge(ed, into, from, lim)
}

/// What the remesher must know of the paint's surroundings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Surroundings {
    /// Nothing but the paint. A boundary collapse whose volume-keeping point lies beyond an
    /// end of its edge steps off the edge along the volume gradient and keeps its stars'
    /// volume exactly.
    #[default]
    Free,
    /// Kinematic solids are present. Such a collapse keeps its survivor at the clamped end
    /// and may change its stars' volume by up to
    /// [`collapse_edge::MAX_COLLAPSE_VOLUME_CHANGE`]: the off-edge step is along the
    /// surface normal, so it would push a vertex resting on a solid into it or lift it off.
    /// On the remeshed Huppert puddle the off-edge step left near-flat tets on the top
    /// surface that held Δt through the inversion guard.
    Solids,
}

/// One remeshing pass (see the module documentation). Returns the new complex, each new
/// particle's parents in the old one, and what was done.
pub fn remesh(
    complex: Complex,
    s: &RemeshSettings,
    around: Surroundings,
) -> (Complex, Lineage, RemeshReport) {
    remesh_observed(complex, s, around, &mut |_, _| {})
}

/// [`remesh`], calling `after(editor, operation)` after every single operation (property
/// tests check the invariants there).
pub fn remesh_observed(
    complex: Complex,
    s: &RemeshSettings,
    around: Surroundings,
    after: &mut dyn FnMut(&MeshEditor, &'static str),
) -> (Complex, Lineage, RemeshReport) {
    let mut ed = MeshEditor::new(complex);
    ed.metric = s.metric;
    // Thickness as the particles' mass implies it now (it was last set before advection).
    ed.settle_all_thickness();
    let mut r = RemeshReport::default();
    let lim = CollapseLimits {
        c_split: s.c_split,
        min_quality: s.min_quality,
        drop_flaps: s.collapse_embedded_slivers,
        off_edge: around == Surroundings::Free,
    };
    let thickness = |ed: &MeshEditor, vs: &[u32]| {
        vs.iter()
            .map(|&v| ed.complex.particles.thickness[v as usize])
            .sum::<f64>()
            / vs.len() as f64
    };

    // 1. Rupture of sheets and filaments thinner than their thresholds; short thick
    // segments become droplets.
    if s.rupture_thickness > 0.0 {
        for f in 0..ed.complex.tris.len() as u32 {
            if ed.tri_alive(f) && thickness(&ed, &ed.complex.tris[f as usize]) < s.rupture_thickness
            {
                transitions::rupture_triangle(&mut ed, f);
                r.triangles_ruptured += 1;
                after(&ed, "rupture triangle");
            }
        }
    }
    for sg in 0..ed.complex.segs.len() as u32 {
        if !ed.seg_alive(sg) {
            continue;
        }
        let [a, b] = ed.complex.segs[sg as usize];
        let d = thickness(&ed, &[a, b]);
        if s.rupture_diameter > 0.0 && d < s.rupture_diameter {
            ed.remove_seg(sg);
            r.segments_ruptured += 1;
            after(&ed, "rupture segment");
        } else if ed.edge(a, b).length() < s.c_drop * d && collapse_either(&mut ed, a, b, &lim) {
            r.droplets += 1;
            after(&ed, "droplet");
        }
    }

    // 2. Snap.
    if s.snap {
        r.snaps += snap_vertices::snap_pass(&mut ed, s.c_snap, s.min_quality, after);
    }

    // 3. Split long edges, the longest relative to their own h̄ first (h varies across the
    // complex, so absolute length would let one coarse edge hide every fine one).
    let mut long: Vec<(f64, u32, u32)> = edges(&ed)
        .into_iter()
        .map(|(len, a, b)| (len / ed.mean_h(&[a, b]), a, b))
        .filter(|e| e.0 > s.c_split)
        .collect();
    long.sort_by(|x, y| by_key_then_ids(&(-x.0, x.1, x.2), &(-y.0, y.1, y.2)));
    for (_, a, b) in long {
        if !ed.is_dead(a) && !ed.is_dead(b) && ed.adjacent(a, b) {
            split_edge::split_edge(&mut ed, a, b);
            r.splits += 1;
            after(&ed, "split");
        }
    }

    // 4. Collapse short edges, shortest first.
    for (_, a, b) in edges(&ed) {
        if ed.is_dead(a) || ed.is_dead(b) || !ed.adjacent(a, b) {
            continue;
        }
        let len = ed.medge(a, b).length();
        if len >= s.c_coll * ed.mean_h(&[a, b]) {
            continue;
        }
        if collapse_either(&mut ed, a, b, &lim) {
            r.collapses += 1;
            after(&ed, "collapse");
        }
    }

    // 5. Quality: flips, then collapse of the shortest edge, then flatten what is still flat.
    let n_tets = ed.complex.tets.len() as u32;
    for t in 0..n_tets {
        if !ed.tet_alive(t) || quality_of(&ed, t) >= s.improve_quality {
            continue;
        }
        if flip_tets::improve_tet(&mut ed, t) {
            r.flips += 1;
            after(&ed, "flip");
        }
    }
    for t in 0..ed.complex.tets.len() as u32 {
        if !ed.tet_alive(t) || quality_of(&ed, t) >= s.min_quality {
            continue;
        }
        let tt = ed.complex.tets[t as usize];
        let mut es: Vec<(f64, u32, u32)> = Vec::new();
        for i in 0..4 {
            for j in i + 1..4 {
                es.push((ed.medge(tt[i], tt[j]).length(), tt[i], tt[j]));
            }
        }
        es.sort_by(by_key_then_ids);
        // With `collapse_embedded_slivers`: a flat tet with at most one free face is not
        // where the volume has become thin (that is two free faces or more, below):
        // flattening it would leave triangles on or in the volume, in a crack or over its
        // surface, unsupported from below and kicked by the projection (the remeshed
        // Huppert puddle's rim, from 1.5 t0). Its collapse may make edges up to
        // EMBEDDED_SLIVER_STRETCH times the split threshold, which the next pass splits,
        // and every edge is tried.
        let embedded_flat = s.collapse_embedded_slivers
            && quality::tet_min_dihedral_deg(ed.mshape(tt)) < s.min_dihedral_deg
            && (0..4)
                .filter(|&k| {
                    let f = transitions::FACES[k].map(|i| tt[i]);
                    ed.face_tet_count(f[0], f[1], f[2]) == 1
                })
                .count()
                <= 1;
        let lim_q = CollapseLimits {
            c_split: if embedded_flat {
                EMBEDDED_SLIVER_STRETCH * s.c_split
            } else {
                s.c_split
            },
            min_quality: 0.0,
            drop_flaps: s.collapse_embedded_slivers,
            off_edge: around == Surroundings::Free,
        };
        let tried = if embedded_flat { 6 } else { 2 };
        for (_, a, b) in es.into_iter().take(tried) {
            if collapse_either(&mut ed, a, b, &lim_q) {
                r.collapses += 1;
                after(&ed, "quality collapse");
                break;
            }
        }
    }
    // A removal moves its neighbours' vertices, so a tet already passed may have fallen
    // under the dihedral floor: sweep again for those only while a sweep changed anything
    // (at most FLAT_SWEEPS), so that none survives the pass. The later sweeps leave the
    // thin-volume rule alone: it would eat one more layer of a thinning volume per sweep
    // (with it, the flat-stroke golden's tapering tail stayed a thick blob).
    for sweep in 0..FLAT_SWEEPS {
        let mut changed = false;
        for t in 0..ed.complex.tets.len() as u32 {
            if !ed.tet_alive(t) {
                continue;
            }
            let tt = ed.complex.tets[t as usize];
            let p = ed.mshape(tt);
            // A flat tet with two or more boundary faces is where the volume itself has become
            // thin: it turns into sheet. Elsewhere only the hopeless ones go (what flips and
            // collapses could not fix), since their faces are shared and deleting them loses
            // their (tiny) volume.
            let boundary_faces = || {
                (0..4)
                    .filter(|&k| {
                        let f: Vec<u32> = (0..4).filter(|&m| m != k).map(|m| tt[m]).collect();
                        ed.face_tet_count(f[0], f[1], f[2]) == 1
                    })
                    .count()
            };
            // The dihedral test only where quality is poor (a tet of volume–length quality
            // ≥ 0.5 has no dihedral angle near 1°; the soak test measures every angle).
            let flat = (quality::tet_quality(p) < 0.5
                && quality::tet_min_dihedral_deg(p) < s.min_dihedral_deg)
                || (sweep == 0
                    && quality::tet_min_altitude(p) < s.c_flat * ed.mean_h(&tt)
                    && boundary_faces() >= 2);
            if flat && remove_sliver::try_remove_surface_sliver(&mut ed, t) {
                r.slivers_removed += 1;
                changed = true;
                after(&ed, "remove surface sliver");
            } else if flat {
                transitions::flatten_tet(&mut ed, t);
                r.tets_flattened += 1;
                changed = true;
                after(&ed, "flatten tet");
            }
        }
        if !changed {
            break;
        }
    }

    // 6. Cap triangles (small altitude, no short edge) become segments.
    for f in 0..ed.complex.tris.len() as u32 {
        if !ed.tri_alive(f) {
            continue;
        }
        let ff = ed.complex.tris[f as usize];
        let p = ed.mshape(ff);
        let hbar = ed.mean_h(&ff);
        let shortest = (0..3)
            .map(|k| (p[(k + 1) % 3] - p[k]).length())
            .fold(f64::INFINITY, f64::min);
        if quality::tri_min_altitude(p) < s.c_flat * hbar && shortest >= s.c_coll * hbar {
            transitions::thin_triangle(&mut ed, f);
            r.triangles_thinned += 1;
            after(&ed, "thin triangle");
        }
    }

    // 7. Maximality and uniqueness.
    let cl = cleanup::cleanup(&mut ed);
    r.cleaned = cl.triangles + cl.segments;
    after(&ed, "cleanup");
    let (c, lineage) = ed.finish();
    (c, lineage, r)
}

fn quality_of(ed: &MeshEditor, t: u32) -> f64 {
    quality::tet_quality(ed.mshape(ed.complex.tets[t as usize]))
}
