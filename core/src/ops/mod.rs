//! The codimensional operators (paper §4; docs/method.md §2): the volume-weighted gradient G
//! of Eq. 4 with the free surface built in, the zero-flux gradient G_N for viscosity and heat, the
//! divergence D = −Gᵀ, the particle↔DOF transfers with a PIC/FLIP blend, and the assembly of
//! the Poisson-type matrices Gᵀ M G.

pub mod assemble;
pub mod gradient;
pub mod transfer;
pub mod viscous_stress;

pub use assemble::{ParticleMetric, assemble_normal_matrix};
pub use gradient::ParticleGradient;
pub use transfer::Transfer;
pub use viscous_stress::assemble_viscosity_system;

#[cfg(test)]
mod tests;
