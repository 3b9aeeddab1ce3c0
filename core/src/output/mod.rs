//! Output: VTK frames that ParaView opens, per-frame statistics, particle parents, atomic
//! file writes.

pub mod atomic;
pub mod lineage;
pub mod stats;
pub mod vtk;

pub use atomic::write_atomic;
pub use stats::FrameStats;
pub use vtk::write_vtk;
