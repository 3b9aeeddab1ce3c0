//! Assembly of the codimensional Poisson matrices `diag(d) + s · Gᵀ M G` (paper Eq. 6, §4;
//! docs/method.md §2, §4) and Dirichlet elimination that keeps them SPD.

use glam::{DMat3, DVec3};

use super::ParticleGradient;
use crate::solve::{SolveError, SymmetricCsr};

/// The per-particle metric M between gradient vectors.
#[derive(Clone, Copy, Debug)]
pub enum ParticleMetric<'a> {
    /// `M_i = s_i I` (viscosity μ_i/W_i, heat κ_i/W_i, pressure 1/W_i).
    Scalar(&'a [f64]),
    /// `M_i` a symmetric 3×3 block (pressure with a contact-normal filter, elasticity F_s/W_i).
    Tensor(&'a [DMat3]),
}

impl ParticleMetric<'_> {
    #[inline]
    fn apply(&self, i: usize, g: DVec3) -> DVec3 {
        match self {
            ParticleMetric::Scalar(s) => s[i] * g,
            ParticleMetric::Tensor(m) => m[i] * g,
        }
    }

    #[inline]
    fn is_zero(&self, i: usize) -> bool {
        match self {
            ParticleMetric::Scalar(s) => s[i] == 0.0,
            ParticleMetric::Tensor(m) => m[i] == DMat3::ZERO,
        }
    }
}

/// A matrix with some DOFs eliminated as Dirichlet values.
pub struct NormalMatrix {
    /// The SPD matrix over all DOFs; fixed DOFs have identity rows and columns.
    pub matrix: SymmetricCsr,
    /// Couplings (free row, fixed column, value) moved to the right-hand side.
    pub fixed_coupling: Vec<(u32, u32, f64)>,
    /// Whether each DOF is fixed.
    pub fixed: Vec<bool>,
}

impl NormalMatrix {
    /// Turns a right-hand side for the full system into the one for the eliminated system,
    /// given the Dirichlet values `x_fixed` (read only at fixed DOFs).
    pub fn eliminate_rhs(&self, rhs: &mut [f64], x_fixed: &[f64]) {
        for &(a, b, v) in &self.fixed_coupling {
            rhs[a as usize] -= v * x_fixed[b as usize];
        }
        for (d, &f) in self.fixed.iter().enumerate() {
            if f {
                rhs[d] = x_fixed[d];
            }
        }
    }
}

/// Collects the upper triangle of a symmetric matrix with Dirichlet DOFs eliminated: an
/// entry in a fixed row or column goes to the right-hand-side coupling list instead, and
/// each fixed DOF gets an identity row. Entries are kept in the order they are added, so the
/// assembled matrix is bit-identical from run to run.
pub struct TripletBuilder {
    n: usize,
    fixed: Vec<bool>,
    trip: Vec<(u32, u32, f64)>,
    coupling: Vec<(u32, u32, f64)>,
}

impl TripletBuilder {
    /// A builder for an `n × n` matrix; `fixed` marks Dirichlet DOFs (none if `None`).
    pub fn new(n: usize, fixed: Option<&[bool]>) -> Self {
        TripletBuilder {
            n,
            fixed: fixed.map(|f| f.to_vec()).unwrap_or_else(|| vec![false; n]),
            trip: Vec::new(),
            coupling: Vec::new(),
        }
    }

    /// Adds `v` to `A[a][b]` and, if `a ≠ b`, to `A[b][a]`. Give each unordered pair once.
    #[inline]
    pub fn add(&mut self, a: u32, b: u32, v: f64) {
        match (self.fixed[a as usize], self.fixed[b as usize]) {
            (false, false) => self.trip.push((a, b, v)),
            (false, true) => self.coupling.push((a, b, v)),
            (true, false) => self.coupling.push((b, a, v)),
            (true, true) => {}
        }
    }

    /// Finishes the matrix. A non-finite entry (a NaN viscosity, say) is an error for the
    /// caller to report with its step and stage.
    pub fn finish(mut self) -> Result<NormalMatrix, SolveError> {
        for (d, &f) in self.fixed.iter().enumerate() {
            if f {
                self.trip.push((d as u32, d as u32, 1.0));
            }
        }
        Ok(NormalMatrix {
            matrix: SymmetricCsr::from_triplets(self.n, self.trip)?,
            fixed_coupling: self.coupling,
            fixed: self.fixed,
        })
    }
}

/// Assembles `diag(d) + s · Gᵀ M G` over all DOFs, with DOFs marked in `fixed` eliminated
/// (identity row/column; their couplings kept in `fixed_coupling` for the right-hand side).
///
/// Triplets are produced particle by particle and merged in a stable order, so the matrix is
/// bit-identical from run to run.
pub fn assemble_normal_matrix(
    g: &ParticleGradient,
    metric: ParticleMetric<'_>,
    scale: f64,
    diag: &[f64],
    fixed: Option<&[bool]>,
) -> Result<NormalMatrix, SolveError> {
    let mut tb = TripletBuilder::new(g.n_dofs, fixed);
    for (d, &v) in diag.iter().enumerate() {
        if v != 0.0 {
            tb.add(d as u32, d as u32, v);
        }
    }
    for i in 0..g.rows() {
        if metric.is_zero(i) {
            continue;
        }
        let (ds, cs) = g.row(i);
        // Upper triangle only (entries sorted by DOF); `from_triplets` mirrors it, so the
        // matrix is exactly symmetric.
        for (ka, (&a, &ga)) in ds.iter().zip(cs).enumerate() {
            let mga = metric.apply(i, ga);
            for (&b, &gb) in ds[ka..].iter().zip(&cs[ka..]) {
                tb.add(a, b, scale * mga.dot(gb));
            }
        }
    }
    tb.finish()
}
