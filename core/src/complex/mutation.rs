//! The one mutation path for particle attributes (remeshing, snapping, sources).
//!
//! Every topological operation creates, merges or removes particles only through the
//! primitives here: [`Particles::split_off`] (a new particle takes given mass fractions of
//! existing ones), [`Particles::absorb`] (one particle takes all of another),
//! [`Particles::transfer`] (some mass moves between two particles) and
//! [`Particles::retain`] (compaction). Each destructures [`Particles`] exhaustively, so an
//! attribute added to the struct does not compile until it is handled here, and only here;
//! quantities added by later layers go in [`Channel`](super::Channel)s, which these primitives blend without
//! knowing what they are.
//!
//! Blending rules (weights w_k are mass fractions, Σ w_k = 1):
//! - mass is moved, never created: Σ m is exact through every primitive;
//! - velocity is the mass-weighted mean, so momentum Σ m v is exact up to rounding;
//! - thickness, temperature, F_e, F_p, meshing length scale and channels are mass-weighted
//!   means (intensive quantities);
//! - density combines by volume, 1/ρ = Σ w_k/ρ_k (so m/ρ is additive);
//! - material is the heaviest contributor's (ties: the lowest index).
//!
//! Each primitive also updates the [`Lineage`]: the parents (particles at the start of the
//! edit) of every particle, with weights, for the post-process recolouring of paper §9.

use glam::{DMat3, DVec3};

use super::Particles;

/// Where one particle came from: itself, or a weighted set of particles of the earlier state.
#[derive(Clone, Debug, PartialEq)]
pub enum Parents {
    /// The same particle as `index` in the earlier state, unmixed.
    Itself(u32),
    /// A mix: (earlier index, weight), weights summing to 1, indices increasing.
    Mixed(Vec<(u32, f64)>),
}

impl Parents {
    /// The (index, weight) pairs.
    pub fn pairs(&self) -> Vec<(u32, f64)> {
        match self {
            Parents::Itself(i) => vec![(*i, 1.0)],
            Parents::Mixed(v) => v.clone(),
        }
    }

    fn mix(parts: &[(&Parents, f64)]) -> Parents {
        let mut all: Vec<(u32, f64)> = Vec::new();
        for (p, w) in parts {
            match p {
                Parents::Itself(i) => all.push((*i, *w)),
                Parents::Mixed(v) => all.extend(v.iter().map(|&(i, x)| (i, x * w))),
            }
        }
        all.sort_by_key(|e| e.0);
        let mut merged: Vec<(u32, f64)> = Vec::with_capacity(all.len());
        for (i, w) in all {
            match merged.last_mut() {
                Some(last) if last.0 == i => last.1 += w,
                _ => merged.push((i, w)),
            }
        }
        merged.retain(|e| e.1 > 0.0);
        if merged.len() == 1 {
            Parents::Itself(merged[0].0)
        } else {
            Parents::Mixed(merged)
        }
    }
}

/// Parents of every current particle in terms of an earlier state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lineage {
    /// One entry per current particle.
    pub parents: Vec<Parents>,
}

impl Lineage {
    /// Every particle is its own parent.
    pub fn identity(n: usize) -> Self {
        Lineage {
            parents: (0..n as u32).map(Parents::Itself).collect(),
        }
    }

    /// Whether every particle is itself at the same index (nothing changed).
    pub fn is_identity(&self) -> bool {
        self.parents
            .iter()
            .enumerate()
            .all(|(k, p)| *p == Parents::Itself(k as u32))
    }

    /// The lineage of `self` (current in terms of middle) composed with `earlier` (middle in
    /// terms of first): current in terms of first.
    pub fn compose(&self, earlier: &Lineage) -> Lineage {
        Lineage {
            parents: self
                .parents
                .iter()
                .map(|p| match p {
                    Parents::Itself(i) => earlier.parents[*i as usize].clone(),
                    Parents::Mixed(v) => {
                        let parts: Vec<(&Parents, f64)> = v
                            .iter()
                            .map(|&(i, w)| (&earlier.parents[i as usize], w))
                            .collect();
                        Parents::mix(&parts)
                    }
                })
                .collect(),
        }
    }
}

/// The mass-weighted blend of the particles in `w` ((index, weight) with Σ weight = 1),
/// written into slot `dst` (which may be one of them). Position is not blended: the caller
/// gives it. Mass is not written.
fn blend_into(p: &mut Particles, w: &[(u32, f64)], dst: usize, x: DVec3) {
    let Particles {
        x: px,
        v,
        mass: _,
        density,
        thickness,
        temperature,
        fe,
        fp,
        length_scale,
        material,
        channels,
    } = p;
    let mut bv = DVec3::ZERO;
    let (mut inv_rho, mut lam, mut t, mut h) = (0.0, 0.0, 0.0, 0.0);
    let (mut bfe, mut bfp) = (DMat3::ZERO, DMat3::ZERO);
    let mut heaviest = (f64::NEG_INFINITY, 0u16);
    for &(k, wk) in w {
        let k = k as usize;
        bv += wk * v[k];
        inv_rho += wk / density[k];
        lam += wk * thickness[k];
        t += wk * temperature[k];
        h += wk * length_scale[k];
        bfe += wk * fe[k];
        bfp += wk * fp[k];
        if wk > heaviest.0 {
            heaviest = (wk, material[k]);
        }
    }
    for ch in channels.iter_mut() {
        let width = ch.width;
        let mut acc = vec![0.0; width];
        for &(k, wk) in w {
            for (a, &val) in acc
                .iter_mut()
                .zip(&ch.data[k as usize * width..(k as usize + 1) * width])
            {
                *a += wk * val;
            }
        }
        ch.data[dst * width..(dst + 1) * width].copy_from_slice(&acc);
    }
    px[dst] = x;
    v[dst] = bv;
    density[dst] = 1.0 / inv_rho;
    thickness[dst] = lam;
    temperature[dst] = t;
    length_scale[dst] = h;
    fe[dst] = bfe;
    fp[dst] = bfp;
    material[dst] = heaviest.1;
}

impl Particles {
    /// Creates a particle at `x` from fractions of existing particles: `sources` lists
    /// (particle, fraction of its mass that moves), fractions in [0, 1]. The new particle's
    /// mass is the moved mass, its attributes the mass-weighted blend of the moved parts;
    /// each source keeps the rest of its mass and all its intensive attributes, so mass and
    /// momentum are exact. Returns the new index (`lineage` grows by one entry).
    ///
    /// ```
    /// use furrow_core::complex::{Particles, mutation::Lineage};
    /// use glam::DVec3;
    /// let mut p = Particles::default();
    /// p.push(DVec3::ZERO, DVec3::X, 2.0, 1000.0, 0.0, 0.0, 0.1, 0);
    /// p.push(DVec3::Y, DVec3::ZERO, 2.0, 1000.0, 0.0, 0.0, 0.1, 0);
    /// let mut lineage = Lineage::identity(2);
    /// let m = p.split_off(&[(0, 0.25), (1, 0.25)], DVec3::Y * 0.5, &mut lineage);
    /// assert_eq!(p.total_mass(), 4.0);
    /// assert_eq!(p.momentum(), DVec3::X * 2.0);
    /// assert_eq!(p.v[m as usize], DVec3::X * 0.5);
    /// ```
    pub fn split_off(&mut self, sources: &[(u32, f64)], x: DVec3, lineage: &mut Lineage) -> u32 {
        let moved: Vec<f64> = sources
            .iter()
            .map(|&(k, r)| r.clamp(0.0, 1.0) * self.mass[k as usize])
            .collect();
        let total: f64 = moved.iter().sum();
        assert!(
            total > 0.0,
            "split_off moves no mass: {sources:?} masses {:?}",
            sources
                .iter()
                .map(|s| self.mass[s.0 as usize])
                .collect::<Vec<_>>()
        );
        let w: Vec<(u32, f64)> = sources
            .iter()
            .zip(&moved)
            .map(|(&(k, _), &m)| (k, m / total))
            .collect();
        // Grow every attribute by one slot (copying source 0), then overwrite by the blend.
        let first = sources[0].0 as usize;
        self.duplicate(first);
        let dst = self.len() - 1;
        blend_into(self, &w, dst, x);
        for (&(k, _), &m) in sources.iter().zip(&moved) {
            self.mass[k as usize] -= m;
        }
        self.mass[dst] = total;
        let parts: Vec<(&Parents, f64)> = w
            .iter()
            .map(|&(k, wk)| (&lineage.parents[k as usize], wk))
            .collect();
        let mixed = Parents::mix(&parts);
        lineage.parents.push(mixed);
        dst as u32
    }

    /// Particle `into` takes all of particle `from` (whose mass becomes 0; compaction with
    /// [`Particles::retain`] removes it later) and moves to `x`. Mass and momentum are exact.
    pub fn absorb(&mut self, into: u32, from: u32, x: DVec3, lineage: &mut Lineage) {
        let (i, j) = (into as usize, from as usize);
        let m = self.mass[i] + self.mass[j];
        assert!(m > 0.0, "absorb of two massless particles {i} {j}");
        let w = [(into, self.mass[i] / m), (from, self.mass[j] / m)];
        blend_into(self, &w, i, x);
        self.mass[i] = m;
        self.mass[j] = 0.0;
        let mixed = Parents::mix(&[(&lineage.parents[i], w[0].1), (&lineage.parents[j], w[1].1)]);
        lineage.parents[i] = mixed;
    }

    /// Moves `amount` kg (at most all but a sliver of its mass) from particle `from` to
    /// particle `to`: the moved part carries `from`'s velocity and intensive attributes, which
    /// `to` blends in by mass; `from` keeps its own. Mass and momentum are exact.
    pub fn transfer(&mut self, from: u32, to: u32, amount: f64, lineage: &mut Lineage) {
        let (i, j) = (from as usize, to as usize);
        let amount = amount.clamp(0.0, self.mass[i]);
        if !(amount > 0.0) {
            return;
        }
        let m = self.mass[j] + amount;
        let w = [(to, self.mass[j] / m), (from, amount / m)];
        let x = self.x[j];
        blend_into(self, &w, j, x);
        self.mass[j] = m;
        self.mass[i] -= amount;
        let mixed = Parents::mix(&[(&lineage.parents[j], w[0].1), (&lineage.parents[i], w[1].1)]);
        lineage.parents[j] = mixed;
    }

    /// Keeps the particles with `keep[i]`, in order; returns the old → new index map
    /// (`u32::MAX` for removed particles). The lineage is compacted the same way.
    pub fn retain(&mut self, keep: &[bool], lineage: &mut Lineage) -> Vec<u32> {
        let Particles {
            x,
            v,
            mass,
            density,
            thickness,
            temperature,
            fe,
            fp,
            length_scale,
            material,
            channels,
        } = self;
        fn keep_vec<T>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            v.retain(|_| *k.next().expect("keep has one flag per particle"));
        }
        keep_vec(x, keep);
        keep_vec(v, keep);
        keep_vec(mass, keep);
        keep_vec(density, keep);
        keep_vec(thickness, keep);
        keep_vec(temperature, keep);
        keep_vec(fe, keep);
        keep_vec(fp, keep);
        keep_vec(length_scale, keep);
        keep_vec(material, keep);
        for ch in channels.iter_mut() {
            let w = ch.width;
            let mut out = Vec::with_capacity(ch.data.len());
            for (i, &k) in keep.iter().enumerate() {
                if k {
                    out.extend_from_slice(&ch.data[i * w..(i + 1) * w]);
                }
            }
            ch.data = out;
        }
        keep_vec(&mut lineage.parents, keep);
        let mut remap = vec![u32::MAX; keep.len()];
        let mut next = 0u32;
        for (i, &k) in keep.iter().enumerate() {
            if k {
                remap[i] = next;
                next += 1;
            }
        }
        remap
    }

    /// Appends a copy of particle `i` (every attribute); used by [`Particles::split_off`].
    fn duplicate(&mut self, i: usize) {
        let Particles {
            x,
            v,
            mass,
            density,
            thickness,
            temperature,
            fe,
            fp,
            length_scale,
            material,
            channels,
        } = self;
        x.push(x[i]);
        v.push(v[i]);
        mass.push(mass[i]);
        density.push(density[i]);
        thickness.push(thickness[i]);
        temperature.push(temperature[i]);
        fe.push(fe[i]);
        fp.push(fp[i]);
        length_scale.push(length_scale[i]);
        material.push(material[i]);
        for ch in channels.iter_mut() {
            let w = ch.width;
            ch.data.extend_from_within(i * w..(i + 1) * w);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::complex::Channel;

    fn two() -> Particles {
        let mut p = Particles::default();
        p.channels.push(Channel {
            name: "pigment".into(),
            width: 2,
            data: Vec::new(),
            labels: Vec::new(),
        });
        p.push(
            DVec3::ZERO,
            DVec3::new(1.0, 0.0, 0.0),
            1.0,
            1000.0,
            1e-3,
            10.0,
            0.1,
            0,
        );
        p.push(
            DVec3::X,
            DVec3::new(0.0, 2.0, 0.0),
            3.0,
            500.0,
            3e-3,
            20.0,
            0.3,
            1,
        );
        p.channels[0].data = vec![1.0, 0.0, 0.0, 1.0];
        p
    }

    #[test]
    fn absorb_conserves_mass_momentum_and_volume() {
        let mut p = two();
        let mut lin = Lineage::identity(2);
        let (m0, q0) = (p.total_mass(), p.momentum());
        let vol0 = p.mass[0] / p.density[0] + p.mass[1] / p.density[1];
        p.absorb(0, 1, DVec3::X * 0.75, &mut lin);
        assert_eq!(p.total_mass(), m0);
        assert!((p.momentum() - q0).length() <= 1e-15 * q0.length());
        assert!((p.mass[0] / p.density[0] - vol0).abs() <= 1e-15 * vol0);
        assert_eq!(p.material[0], 1, "the heaviest contributor's material");
        assert_eq!(&p.channels[0].data[0..2], &[0.25, 0.75]);
        assert_eq!(lin.parents[0], Parents::Mixed(vec![(0, 0.25), (1, 0.75)]));
        let remap = p.retain(&[true, false], &mut lin);
        assert_eq!(remap, vec![0, u32::MAX]);
        assert_eq!(p.len(), 1);
        assert_eq!(p.channels[0].data.len(), 2);
        assert_eq!(lin.parents.len(), 1);
    }

    #[test]
    fn split_off_blends_every_attribute_and_records_parents() {
        let mut p = two();
        let mut lin = Lineage::identity(2);
        let m = p.split_off(&[(0, 0.5), (1, 0.5)], DVec3::X * 0.5, &mut lin) as usize;
        assert_eq!(p.mass, vec![0.5, 1.5, 2.0]);
        assert_eq!(p.temperature[m], 17.5);
        assert!((p.length_scale[m] - 0.25).abs() < 1e-15);
        assert_eq!(&p.channels[0].data[4..6], &[0.25, 0.75]);
        assert_eq!(lin.parents[m], Parents::Mixed(vec![(0, 0.25), (1, 0.75)]));
        // Composition: a later identity step keeps the parents.
        let later = Lineage::identity(3);
        assert_eq!(later.compose(&lin), lin);
    }
}
