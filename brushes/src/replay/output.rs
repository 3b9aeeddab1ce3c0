//! What a replay writes per frame: the paint's VTK frame (as `furrow simulate`), the brush's
//! fibers as a VTK polyline file, parent records, and one `stats.jsonl` line with the paint
//! statistics of core plus the brush's figures.

use std::fmt::Write as _;
use std::path::Path;

use furrow_core::output::{FrameStats, write_atomic};
use serde::Serialize;

use super::{BrushStats, Replay};

/// One line of a replay's `stats.jsonl`: core's frame statistics and the brush's.
#[derive(Clone, Debug, Serialize)]
pub struct ReplayStats {
    /// The paint (same keys as `furrow simulate`).
    #[serde(flatten)]
    pub paint: FrameStats,
    /// Id of the brush in the hand.
    pub brush: String,
    /// Brush figures so far.
    pub brush_stats: BrushStats,
    /// The fiber coupling's last step: particles touched, inside fibers, impulse (kg m/s),
    /// Σ target divergence (m³/s), particles under fibers and mass moved by the diffusion.
    pub coupling: Coupling,
}

/// The coupling figures of the last step.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Coupling {
    /// Paint particles within the IB band of a fiber.
    pub touched: usize,
    /// Paint particles inside a fiber.
    pub inside: usize,
    /// Σ m|Δv| of the IB forces (kg m/s).
    pub impulse: f64,
    /// Σ target divergence (m³/s).
    pub target_divergence: f64,
    /// Sheet particles under a fiber.
    pub under_fibers: usize,
    /// Mass the diffusion moved (kg).
    pub diffused_mass: f64,
}

/// Collects the statistics of frame `frame` (resets the per-frame counters).
pub fn collect(replay: &mut Replay, frame: usize) -> Result<ReplayStats, super::ReplayError> {
    let volume = replay.sim.volume()?;
    let paint = FrameStats::collect(&mut replay.sim, frame, volume);
    let coupling = replay
        .sim
        .immersed
        .as_ref()
        .map(|im| Coupling {
            touched: im.last.forces.touched,
            inside: im.last.forces.inside,
            impulse: im.last.forces.impulse,
            target_divergence: im.last.target_divergence,
            under_fibers: im.last.diffusion.under,
            diffused_mass: im.last.diffusion.moved,
        })
        .unwrap_or_default();
    Ok(ReplayStats {
        paint,
        brush: replay.file.brushes[replay.brush.0].id.clone(),
        brush_stats: replay.brush_stats,
        coupling,
    })
}

/// The brush's fibers as legacy-VTK polydata: one polyline per fiber, with per-point
/// `radius` (m) and `velocity` (m/s).
pub fn fibers_vtk(replay: &Replay) -> String {
    let fibers = replay.brush.1.fibers();
    let n: usize = fibers.iter().map(|f| f.x.len()).sum();
    let mut s = String::new();
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(
        s,
        "furrow brush '{}' t = {:.9} s",
        replay.file.brushes[replay.brush.0].id, replay.sim.time
    );
    let _ = writeln!(s, "ASCII\nDATASET POLYDATA\nPOINTS {n} double");
    for f in fibers {
        for x in &f.x {
            let _ = writeln!(s, "{:e} {:e} {:e}", x.x, x.y, x.z);
        }
    }
    let size: usize = fibers.iter().map(|f| f.x.len() + 1).sum();
    let _ = writeln!(s, "LINES {} {size}", fibers.len());
    let mut base = 0;
    for f in fibers {
        let _ = write!(s, "{}", f.x.len());
        for k in 0..f.x.len() {
            let _ = write!(s, " {}", base + k);
        }
        let _ = writeln!(s);
        base += f.x.len();
    }
    let _ = writeln!(
        s,
        "POINT_DATA {n}\nSCALARS radius double 1\nLOOKUP_TABLE default"
    );
    for f in fibers {
        for r in f.radii() {
            let _ = writeln!(s, "{r:e}");
        }
    }
    let _ = writeln!(s, "VECTORS velocity double");
    for f in fibers {
        for v in &f.v {
            let _ = writeln!(s, "{:e} {:e} {:e}", v.x, v.y, v.z);
        }
    }
    s
}

/// Writes the fibers of the current state to `path` atomically.
pub fn write_fibers(replay: &Replay, path: &Path) -> std::io::Result<()> {
    write_atomic(path, fibers_vtk(replay).as_bytes())
}
