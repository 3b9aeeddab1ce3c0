//! Output: VTK frames that ParaView opens, per-frame statistics, atomic file writes.

pub mod atomic;
pub mod stats;
pub mod vtk;

pub use atomic::write_atomic;
pub use stats::FrameStats;
pub use vtk::write_vtk;
