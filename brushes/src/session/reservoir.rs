//! Paint on a brush: one reservoir per fiber, holding a parcel of paint (mass, volume,
//! pigment and the mass of each material in it).
//!
//! Paint moves between the canvas and a brush only as [`Parcel`]s, which are additive and
//! split by a fraction, so the paint on the brushes plus the paint on the canvas is exact.

/// A quantity of paint off the canvas: on a fiber, or on its way from a fiber to the canvas.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parcel {
    /// Mass (kg).
    pub mass: f64,
    /// Volume Σ m/ρ (m³).
    pub volume: f64,
    /// Σ m·c per pigment (kg times concentration; c = this / mass).
    pub pigment: Vec<f64>,
    /// Mass of each material in it (kg), by material index.
    pub materials: Vec<f64>,
}

impl Parcel {
    /// An empty parcel for `pigments` pigments and `materials` materials.
    pub fn empty(pigments: usize, materials: usize) -> Parcel {
        Parcel {
            mass: 0.0,
            volume: 0.0,
            pigment: vec![0.0; pigments],
            materials: vec![0.0; materials],
        }
    }

    /// `mass` kg of material `material` at density `density` with pigment concentrations
    /// `conc`.
    pub fn of(mass: f64, density: f64, conc: &[f64], material: usize, materials: usize) -> Parcel {
        let mut p = Parcel::empty(conc.len(), materials);
        p.mass = mass;
        p.volume = mass / density;
        for (a, c) in p.pigment.iter_mut().zip(conc) {
            *a = mass * c;
        }
        p.materials[material] = mass;
        p
    }

    /// Adds `other`.
    pub fn add(&mut self, other: &Parcel) {
        self.mass += other.mass;
        self.volume += other.volume;
        for (a, b) in self.pigment.iter_mut().zip(&other.pigment) {
            *a += b;
        }
        for (a, b) in self.materials.iter_mut().zip(&other.materials) {
            *a += b;
        }
    }

    /// Takes `fraction` ∈ [0, 1] of every quantity out and returns it (all of it at 1, so
    /// nothing is left by rounding).
    pub fn split(&mut self, fraction: f64) -> Parcel {
        if fraction >= 1.0 {
            let empty = Parcel::empty(self.pigment.len(), self.materials.len());
            return std::mem::replace(self, empty);
        }
        let f = fraction.max(0.0);
        let mut out = Parcel::empty(self.pigment.len(), self.materials.len());
        out.mass = f * self.mass;
        out.volume = f * self.volume;
        self.mass -= out.mass;
        self.volume -= out.volume;
        for (o, a) in out.pigment.iter_mut().zip(self.pigment.iter_mut()) {
            *o = f * *a;
            *a -= *o;
        }
        for (o, a) in out.materials.iter_mut().zip(self.materials.iter_mut()) {
            *o = f * *a;
            *a -= *o;
        }
        out
    }

    /// Pigment concentrations (0 for an empty parcel).
    pub fn concentrations(&self) -> Vec<f64> {
        self.pigment
            .iter()
            .map(|a| if self.mass > 0.0 { a / self.mass } else { 0.0 })
            .collect()
    }

    /// The material with the most mass in it (ties: the lowest index).
    pub fn material(&self) -> usize {
        let mut best = 0;
        for (k, &m) in self.materials.iter().enumerate() {
            if m > self.materials[best] {
                best = k;
            }
        }
        best
    }

    /// Density m / V (0 for an empty parcel).
    pub fn density(&self) -> f64 {
        if self.volume > 0.0 {
            self.mass / self.volume
        } else {
            0.0
        }
    }
}

/// The paint on one brush: a parcel per fiber.
#[derive(Clone, Debug, PartialEq)]
pub struct Reservoir {
    /// One parcel per fiber.
    pub fibers: Vec<Parcel>,
}

impl Reservoir {
    /// A clean brush of `fibers` fibers.
    pub fn clean(fibers: usize, pigments: usize, materials: usize) -> Reservoir {
        Reservoir {
            fibers: vec![Parcel::empty(pigments, materials); fibers],
        }
    }

    /// Spreads `load` equally over the fibers.
    pub fn fill(&mut self, load: &Parcel) {
        let n = self.fibers.len() as f64;
        let mut rest = load.clone();
        let count = self.fibers.len();
        for (k, f) in self.fibers.iter_mut().enumerate() {
            // The last fiber takes what is left, so the load is spread exactly.
            let share = if k + 1 == count {
                rest.split(1.0)
            } else {
                rest.split(1.0 / (n - k as f64))
            };
            f.add(&share);
        }
    }

    /// Total mass on the brush (kg).
    pub fn mass(&self) -> f64 {
        self.fibers.iter().map(|f| f.mass).sum()
    }

    /// Total volume on the brush (m³).
    pub fn volume(&self) -> f64 {
        self.fibers.iter().map(|f| f.volume).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_load_spread_over_fibers_and_split_back_is_exact() {
        let load = Parcel::of(3.3e-7, 1200.0, &[0.25, 0.75], 1, 2);
        let mut r = Reservoir::clean(7, 2, 2);
        r.fill(&load);
        assert_eq!(r.mass(), load.mass);
        let mut back = Parcel::empty(2, 2);
        for f in &mut r.fibers {
            let part = f.split(0.3);
            back.add(&part);
            back.add(&f.split(1.0));
        }
        assert!((back.mass - load.mass).abs() <= 1e-15 * load.mass);
        assert!((back.pigment[1] - load.pigment[1]).abs() <= 1e-15 * load.pigment[1]);
        assert_eq!(r.mass(), 0.0);
        assert_eq!(back.material(), 1);
        assert!((back.density() - 1200.0).abs() < 1e-9);
    }
}
