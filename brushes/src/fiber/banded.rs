//! Symmetric banded matrices and their LDLᵀ factorisation: the per-fiber linear solve of
//! the semi-implicit step ([`super::integrate`]).
//!
//! A fiber's system matrix couples particle i with i ± 1 (edge springs) and i ± 2 (the
//! bending stencil `x_{i−1} − 2x_i + x_{i+1}`), so in 3×3 blocks it is block-pentadiagonal
//! and in scalar unknowns (3 per particle) it has half-bandwidth [`HALF_BAND`] = 3·2 + 2 = 8.
//! The LDLᵀ factorisation of a symmetric positive definite band matrix keeps the band, costs
//! O(n p²) and needs no pivoting; it is exact arithmetic in a fixed order, so the solve is
//! deterministic. A non-positive pivot means the matrix is not positive definite and is
//! reported, never hidden.

/// Half-bandwidth (in scalar unknowns) of a fiber matrix: particles two apart, 3 unknowns each.
pub const HALF_BAND: usize = 8;

/// A symmetric n × n matrix with half-bandwidth [`HALF_BAND`], lower band stored row-wise:
/// entry (i, j), i ≥ j, i − j ≤ p, at `data[i·(p+1) + (i − j)]`.
#[derive(Clone, Debug)]
pub struct BandMatrix {
    n: usize,
    data: Vec<f64>,
}

/// The factorisation met a pivot that is not positive: the matrix is not SPD.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotPositiveDefinite {
    /// Scalar row of the failing pivot.
    pub row: usize,
    /// The pivot value.
    pub pivot: f64,
}

const W: usize = HALF_BAND + 1;

impl BandMatrix {
    /// The n × n zero matrix.
    pub fn zeros(n: usize) -> Self {
        BandMatrix {
            n,
            data: vec![0.0; n * W],
        }
    }

    /// Dimension.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the matrix is 0 × 0.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Entry (i, j) of the symmetric matrix (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > HALF_BAND {
            0.0
        } else {
            self.data[i * W + (i - j)]
        }
    }

    /// Adds `value` to entries (i, j) and (j, i) (once when i = j).
    ///
    /// # Panics
    /// If |i − j| exceeds the half-bandwidth (a programming error in the assembly).
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        assert!(i - j <= HALF_BAND, "entry ({i}, {j}) outside the band");
        self.data[i * W + (i - j)] += value;
    }

    /// y = A x.
    pub fn mul(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        for i in 0..self.n {
            y[i] += self.data[i * W] * x[i];
            for k in 1..W.min(i + 1) {
                let a = self.data[i * W + k];
                y[i] += a * x[i - k];
                y[i - k] += a * x[i];
            }
        }
        y
    }

    /// Factorises in place into L D Lᵀ (unit lower L in the strict band, D on the diagonal).
    pub fn factor(mut self) -> Result<LdlFactor, NotPositiveDefinite> {
        let n = self.n;
        let a = &mut self.data;
        for j in 0..n {
            // d_j = a_jj − Σ_k L_jk² d_k
            let mut d = a[j * W];
            for k in 1..W.min(j + 1) {
                let l = a[j * W + k];
                d -= l * l * a[(j - k) * W];
            }
            if !d.is_finite() || d <= 0.0 {
                return Err(NotPositiveDefinite { row: j, pivot: d });
            }
            a[j * W] = d;
            // L_ij = (a_ij − Σ_{k<j} L_ik L_jk d_k) / d_j for i in the band below j.
            for i in (j + 1)..n.min(j + W) {
                let mut s = a[i * W + (i - j)];
                let lo = i.saturating_sub(HALF_BAND);
                for k in lo..j {
                    s -= a[i * W + (i - k)] * a[j * W + (j - k)] * a[k * W];
                }
                a[i * W + (i - j)] = s / d;
            }
        }
        Ok(LdlFactor { m: self })
    }
}

/// A factorised band matrix, ready to solve.
#[derive(Clone, Debug)]
pub struct LdlFactor {
    m: BandMatrix,
}

impl LdlFactor {
    /// Solves A x = b in place (b becomes x).
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.m.n;
        let a = &self.m.data;
        // L y = b
        for i in 0..n {
            let mut s = b[i];
            for k in 1..W.min(i + 1) {
                s -= a[i * W + k] * b[i - k];
            }
            b[i] = s;
        }
        // D z = y
        for i in 0..n {
            b[i] /= a[i * W];
        }
        // Lᵀ x = z
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in 1..W.min(n - i) {
                s -= a[(i + k) * W + k] * b[i + k];
            }
            b[i] = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic SPD band matrix: diagonally dominant with band entries.
    fn sample(n: usize) -> BandMatrix {
        let mut m = BandMatrix::zeros(n);
        for i in 0..n {
            m.add(i, i, 20.0 + i as f64 * 0.1);
            for k in 1..=HALF_BAND.min(i) {
                m.add(i, i - k, ((i * 7 + k * 3) % 5) as f64 * 0.3 - 0.6);
            }
        }
        m
    }

    #[test]
    fn ldl_solves_a_band_system() {
        let n = 30;
        let m = sample(n);
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = m.mul(&x);
        m.clone().factor().expect("SPD").solve(&mut b);
        for (xi, bi) in x.iter().zip(&b) {
            assert!((xi - bi).abs() < 1e-12, "{xi} vs {bi}");
        }
    }

    #[test]
    fn indefinite_matrix_is_reported() {
        let mut m = BandMatrix::zeros(3);
        m.add(0, 0, 1.0);
        m.add(1, 1, 1.0);
        m.add(1, 0, 2.0);
        m.add(2, 2, 1.0);
        let e = m.factor().expect_err("indefinite");
        assert_eq!(e.row, 1);
        assert!(e.pivot < 0.0);
    }
}
