//! Paint put on the canvas by a session: paint placed with its pigments, and a brush load
//! deposited where the brush touches down.

use furrow_core::complex::Complex;
use furrow_core::scene::build::ShapeAttributes;
use furrow_core::scene::canvas_paint::{CanvasPaint, CanvasPaintError, add_canvas_paint};
use glam::DVec3;

use super::setup::PIGMENT_CHANNEL;
use super::{PaintSupply, Session, SessionError};
use crate::stroke::{LoadBrush, Pigments};

/// A paint shape's fault, located in the file: `file: events[k].shape.<key>: message`.
pub fn shape_error(file: &str, path: &str, e: CanvasPaintError) -> SessionError {
    SessionError::Setup(format!("{file}: {path}.shape.{}: {}", e.key, e.message))
}

/// Adds `shape` to `c` at the supply's spacing (the canvas is z = 0).
pub fn build_shape(
    supply: &PaintSupply,
    c: &mut Complex,
    shape: &CanvasPaint,
    attr: ShapeAttributes,
) -> Result<std::ops::Range<usize>, CanvasPaintError> {
    add_canvas_paint(c, shape, 0.0, attr, supply.spacing, &supply.base_dir)
}

impl Session {
    /// Places `shape` of `material` (default: the supply's material) with `pigments` on the
    /// canvas; `path` names the event in messages. Returns the volume placed (m³).
    pub fn place_paint(
        &mut self,
        shape: &CanvasPaint,
        material: Option<&str>,
        pigments: &Pigments,
        path: &str,
    ) -> Result<f64, SessionError> {
        let v = self.place(shape, material, pigments, path)?;
        self.brush_stats.placed_volume += v;
        Ok(v)
    }

    fn place(
        &mut self,
        shape: &CanvasPaint,
        material: Option<&str>,
        pigments: &Pigments,
        path: &str,
    ) -> Result<f64, SessionError> {
        let name = material.unwrap_or(&self.supply.default_material);
        let file = &self.name;
        let mat = self
            .sim
            .materials
            .iter()
            .position(|m| m.name == name)
            .ok_or_else(|| {
                SessionError::Setup(format!(
                    "{file}: {path}.material: no material named '{name}'"
                ))
            })?;
        let attr = ShapeAttributes {
            material: mat as u16,
            density: self.sim.materials[mat].density,
            velocity: DVec3::ZERO,
            temperature: 0.0,
            length_scale: self.supply.spacing,
        };
        let supply = &self.supply;
        let range = self
            .sim
            .add_material(|c| build_shape(supply, c, shape, attr))?
            .map_err(|e| shape_error(file, path, e))?;
        // Pigment concentrations of the new particles, in the supply's pigment order.
        let conc: Vec<f64> = supply
            .pigments
            .iter()
            .map(|p| pigments.get(p).copied().unwrap_or(0.0))
            .collect();
        let p = &mut self.sim.complex.particles;
        let ch = p
            .channels
            .iter_mut()
            .find(|c| c.name == PIGMENT_CHANNEL)
            .expect("a session's complex has a pigment channel");
        let w = ch.width;
        for i in range.clone() {
            ch.data[i * w..(i + 1) * w].copy_from_slice(&conc);
        }
        Ok(range.map(|i| p.mass[i] / p.density[i]).sum())
    }

    /// Deposits a brush load at canvas point `at`: a half ball of the load's volume
    /// (`V = ⅔πr³`). Returns the volume placed (m³).
    pub(super) fn deposit_load(
        &mut self,
        load: &LoadBrush,
        at: [f64; 2],
        path: &str,
    ) -> Result<f64, SessionError> {
        let radius = (3.0 * load.amount / (2.0 * std::f64::consts::PI)).cbrt();
        let shape = CanvasPaint::Glob {
            center: at,
            radius,
            height: None,
            cells: None,
        };
        self.place(&shape, load.material.as_deref(), &load.pigments, path)
    }
}
