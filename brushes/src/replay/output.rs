//! What a replay writes per frame: the paint's VTK frame (as `furrow simulate`), the brush's
//! fibers as a VTK polyline file, parent records, and one `stats.jsonl` line with the paint
//! statistics of core plus the brush's figures.

use std::fmt::Write as _;
use std::path::Path;

use furrow_core::output::{FrameStats, write_atomic};
use serde::Serialize;

use super::Replay;
use crate::session::BrushStats;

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
    let volume = replay.session.sim.volume()?;
    let paint = FrameStats::collect(&mut replay.session.sim, frame, volume);
    let coupling = replay
        .session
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
        brush: replay.session.brush_ids[replay.session.brush.0].clone(),
        brush_stats: replay.session.brush_stats,
        coupling,
    })
}

/// The brush's fibers as a legacy-VTK unstructured grid of line cells, one per fiber
/// segment, with per-cell `fiber` (its index) and per-point `radius` (m) and `velocity`
/// (m/s). An unstructured grid, not polydata, so that meshio reads it as ParaView does.
pub fn fibers_vtk(replay: &Replay) -> String {
    let fibers = replay.session.brush.1.fibers();
    let n: usize = fibers.iter().map(|f| f.x.len()).sum();
    let mut s = String::new();
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(
        s,
        "furrow brush '{}' t = {:.9} s",
        replay.session.brush_ids[replay.session.brush.0], replay.session.sim.time
    );
    let _ = writeln!(s, "ASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS {n} double");
    for f in fibers {
        for x in &f.x {
            let _ = writeln!(s, "{:e} {:e} {:e}", x.x, x.y, x.z);
        }
    }
    let segments: usize = fibers.iter().map(|f| f.x.len().saturating_sub(1)).sum();
    let _ = writeln!(s, "CELLS {segments} {}", 3 * segments);
    let mut base = 0;
    for f in fibers {
        for k in 1..f.x.len() {
            let _ = writeln!(s, "2 {} {}", base + k - 1, base + k);
        }
        base += f.x.len();
    }
    let _ = writeln!(s, "CELL_TYPES {segments}");
    for _ in 0..segments {
        let _ = writeln!(s, "3");
    }
    let _ = writeln!(
        s,
        "CELL_DATA {segments}\nSCALARS fiber int 1\nLOOKUP_TABLE default"
    );
    for (i, f) in fibers.iter().enumerate() {
        for _ in 1..f.x.len() {
            let _ = writeln!(s, "{i}");
        }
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
