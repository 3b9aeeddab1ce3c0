//! Paint events of a replay: paint placed on the canvas (with its pigments), and a brush
//! load deposited where the brush touches down.

use furrow_core::complex::Complex;
use furrow_core::scene::build::ShapeAttributes;
use furrow_core::scene::canvas_paint::{CanvasPaint, CanvasPaintError, add_canvas_paint};
use glam::DVec3;

use super::setup::PIGMENT_CHANNEL;
use super::{Replay, ReplayError, ReplayOptions};
use crate::stroke::{Action, Event, LoadBrush, Pigments, StrokeFile};

/// A paint shape's fault, located in the file: `file: events[k].shape.<key>: message`.
fn shape_error(file: &str, path: &str, e: CanvasPaintError) -> ReplayError {
    ReplayError::Setup(format!("{file}: {path}.shape.{}: {}", e.key, e.message))
}

/// Adds `shape` to `c` at the replay's spacing (the canvas is z = 0).
fn build(
    options: &ReplayOptions,
    c: &mut Complex,
    shape: &CanvasPaint,
    attr: ShapeAttributes,
) -> Result<std::ops::Range<usize>, CanvasPaintError> {
    add_canvas_paint(c, shape, 0.0, attr, options.spacing, &options.base_dir)
}

/// Builds every `place_paint` shape still to come once on a scratch complex, so a bad shape
/// (a mask that cannot be read, a degenerate polygon) stops the replay before anything is
/// written rather than when its time comes.
pub fn preflight(replay: &Replay) -> Result<(), ReplayError> {
    let entries = replay.driver.timeline().entries();
    for ev in &entries[replay.applied..] {
        let (Action::PlacePaint, Event::PlacePaint(pp)) =
            (ev.action, &replay.file.events[ev.event])
        else {
            continue;
        };
        let attr = ShapeAttributes {
            density: 1000.0,
            length_scale: replay.options.spacing,
            ..Default::default()
        };
        build(&replay.options, &mut Complex::default(), &pp.shape, attr)
            .map_err(|e| shape_error(&replay.file_name, &StrokeFile::event_path(ev.event), e))?;
    }
    Ok(())
}

/// Places `shape` of `material` (default: the file's paint material) with `pigments` on the
/// canvas; `path` names the event in messages. Returns the volume placed (m³).
pub fn place(
    replay: &mut Replay,
    shape: &CanvasPaint,
    material: Option<&str>,
    pigments: &Pigments,
    path: &str,
) -> Result<f64, ReplayError> {
    let name = material.unwrap_or(&replay.file.paint_material);
    let file = replay.file_name.clone();
    let mat = replay
        .sim
        .materials
        .iter()
        .position(|m| m.name == name)
        .ok_or_else(|| {
            ReplayError::Setup(format!(
                "{file}: {path}.material: no material named '{name}'"
            ))
        })?;
    let attr = ShapeAttributes {
        material: mat as u16,
        density: replay.sim.materials[mat].density,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: replay.options.spacing,
    };
    let options = &replay.options;
    let range = replay
        .sim
        .add_material(|c| build(options, c, shape, attr))?
        .map_err(|e| shape_error(&file, path, e))?;
    // Pigment concentrations of the new particles, in the file's pigment order.
    let conc: Vec<f64> = replay
        .file
        .pigments
        .iter()
        .map(|p| pigments.get(p).copied().unwrap_or(0.0))
        .collect();
    let p = &mut replay.sim.complex.particles;
    let ch = p
        .channels
        .iter_mut()
        .find(|c| c.name == PIGMENT_CHANNEL)
        .expect("the replay's complex has a pigment channel");
    let w = ch.width;
    for i in range.clone() {
        ch.data[i * w..(i + 1) * w].copy_from_slice(&conc);
    }
    Ok(range.map(|i| p.mass[i] / p.density[i]).sum())
}

/// Deposits a brush load at canvas point `at`: a half ball of the load's volume
/// (`V = ⅔πr³`). Returns the volume placed (m³).
pub fn deposit_load(
    replay: &mut Replay,
    load: &LoadBrush,
    at: [f64; 2],
    path: &str,
) -> Result<f64, ReplayError> {
    let radius = (3.0 * load.amount / (2.0 * std::f64::consts::PI)).cbrt();
    let shape = CanvasPaint::Glob {
        center: at,
        radius,
        height: None,
        cells: None,
    };
    place(
        replay,
        &shape,
        load.material.as_deref(),
        &load.pigments,
        path,
    )
}
