//! A seeded random smooth velocity field for remeshing tests: the curl of a sum of random
//! Fourier modes, so it is exactly divergence-free (a flow that keeps volume, so any volume
//! change in a soak is the remesher's or the time integrator's). Time-dependent phases keep
//! the flow from settling into fixed streamlines.
//!
//! The random numbers come from a small SplitMix64 written here (a few lines, seeded, the
//! same bits on every platform), not from a crate, so the test fields never change under a
//! dependency update.

use glam::DVec3;

/// SplitMix64: a seeded, portable pseudo-random sequence.
#[derive(Clone, Debug)]
pub struct SplitMix(u64);

impl SplitMix {
    /// A sequence from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }

    /// A random unit vector.
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = v.length();
            if l > 1e-3 && l <= 1.0 {
                return v / l;
            }
        }
    }
}

/// u(x, t) = cos(ωt) Σ_k (k × c_k) cos(k·x + φ_k) = cos(ωt) ∇ × Σ_k c_k sin(k·x + φ_k).
#[derive(Clone, Debug)]
pub struct SmoothField {
    modes: Vec<(DVec3, DVec3, f64)>,
    omega: f64,
}

impl SmoothField {
    /// `count` modes with wavelengths around `wavelength` (m), peak speed about `speed`
    /// (m/s), angular frequency `omega` (1/s; 0 = steady).
    pub fn new(seed: u64, count: usize, wavelength: f64, speed: f64, omega: f64) -> Self {
        let mut rng = SplitMix::new(seed);
        let mut modes = Vec::with_capacity(count);
        for _ in 0..count {
            let k = rng.unit() * (2.0 * std::f64::consts::PI / (wavelength * rng.range(0.7, 1.4)));
            let c = rng.unit() * (speed / (k.length() * (count as f64).sqrt()));
            let phase = rng.range(0.0, 2.0 * std::f64::consts::PI);
            modes.push((k, c, phase));
        }
        SmoothField { modes, omega }
    }

    /// The velocity at `x`, time `t`.
    pub fn velocity(&self, x: DVec3, t: f64) -> DVec3 {
        let spatial: DVec3 = self
            .modes
            .iter()
            .map(|&(k, c, p)| k.cross(c) * (k.dot(x) + p).cos())
            .sum();
        spatial * (self.omega * t).cos()
    }

    /// One classical RK4 step of dx/dt = u(x, t).
    pub fn advect(&self, x: DVec3, t: f64, dt: f64) -> DVec3 {
        let k1 = self.velocity(x, t);
        let k2 = self.velocity(x + 0.5 * dt * k1, t + 0.5 * dt);
        let k3 = self.velocity(x + 0.5 * dt * k2, t + 0.5 * dt);
        let k4 = self.velocity(x + dt * k3, t + dt);
        x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_is_divergence_free() {
        let f = SmoothField::new(7, 8, 0.1, 1.0, 3.0);
        let x = DVec3::new(0.013, -0.02, 0.031);
        let h = 1e-5;
        let mut div = 0.0;
        for k in 0..3 {
            let mut e = DVec3::ZERO;
            e[k] = h;
            div += (f.velocity(x + e, 0.4)[k] - f.velocity(x - e, 0.4)[k]) / (2.0 * h);
        }
        let scale = f.velocity(x, 0.4).length() / 0.1;
        assert!(div.abs() < 1e-6 * scale, "div {div}");
    }
}
