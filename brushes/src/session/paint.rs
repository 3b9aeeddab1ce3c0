//! Paint put on the canvas by a session: paint placed with its pigments.

use furrow_core::complex::Complex;
use furrow_core::mesh::land_paint::LandingReport;
use furrow_core::scene::build::ShapeAttributes;
use furrow_core::scene::canvas_paint::{CanvasPaint, CanvasPaintError, add_canvas_paint};
use glam::DVec3;

use super::setup::pigment_channel_mut;
use super::{PaintSupply, Session, SessionError};
use crate::stroke::Pigments;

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
    /// The index of material `name` (default: the supply's material); `path` names the event
    /// in the error for an unknown one.
    pub(super) fn material_index(
        &self,
        name: Option<&str>,
        path: &str,
    ) -> Result<usize, SessionError> {
        let name = name.unwrap_or(&self.supply.default_material);
        self.sim
            .materials
            .iter()
            .position(|m| m.name == name)
            .ok_or_else(|| {
                SessionError::Setup(format!(
                    "{}: {path}.material: no material named '{name}'",
                    self.name
                ))
            })
    }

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
        let mat = self.material_index(material, path)?;
        let file = &self.name;
        let attr = ShapeAttributes {
            material: mat as u16,
            density: self.sim.materials[mat].density,
            velocity: DVec3::ZERO,
            temperature: 0.0,
            length_scale: self.supply.spacing,
        };
        let supply = &self.supply;
        // Pigment concentrations of the new particles, in the supply's pigment order.
        let conc: Vec<f64> = supply
            .pigments
            .iter()
            .map(|p| pigments.get(p).copied().unwrap_or(0.0))
            .collect();
        let (volume, landing) = self.sim.add_material(|c| {
            let range = build_shape(supply, c, shape, attr)?;
            let p = &mut c.particles;
            let ch = pigment_channel_mut(p);
            let w = ch.width;
            for i in range.clone() {
                ch.data[i * w..(i + 1) * w].copy_from_slice(&conc);
            }
            Ok((
                range.clone().map(|i| p.mass[i] / p.density[i]).sum::<f64>(),
                range.map(|i| p.mass[i]).sum::<f64>(),
            ))
        })?;
        let (volume, mass) = volume.map_err(|e| shape_error(file, path, e))?;
        self.brush_stats.placed_mass += mass;
        if landing.overlapped() {
            let bs = &mut self.brush_stats;
            bs.landed_volume += landing.landed_volume + landing.taken_volume;
            bs.mixed_materials += landing.mixed_materials;
            self.notes
                .push(landing_note(path, shape.kind(), volume, &landing));
        }
        Ok(volume)
    }
}

/// The line a session reports when placed paint met paint already on the canvas.
fn landing_note(path: &str, kind: &str, volume: f64, l: &LandingReport) -> String {
    let mut s = format!("{path}: the {kind} ({volume:.3e} m³) met paint on the canvas:");
    if l.landed > 0 {
        s += &format!(
            " {:.3e} m³ of it ({} particles) landed on that paint and joined it;",
            l.landed_volume, l.landed
        );
    }
    if l.taken > 0 {
        s += &format!(
            " it took {:.3e} m³ of the paint under it ({} particles) into its volume;",
            l.taken_volume, l.taken
        );
    }
    if l.mixed_materials > 0 {
        s += &format!(
            " {} joins mixed two materials (each joined particle keeps the heavier's);",
            l.mixed_materials
        );
    }
    s.pop();
    s
}
