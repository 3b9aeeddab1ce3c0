//! The simulator a stroke file paints into: its materials, the canvas as a kinematic
//! plane, time-stepping and solver settings, remeshing and the fiber coupling — built from
//! the file's header and the replay options, before any paint is placed.

use furrow_core::complex::{Channel, Complex};
use furrow_core::contact::{ContactSettings, Solid, SolidShape};
use furrow_core::immersed::ImmersedSettings;
use furrow_core::mesh::RemeshSettings;
use furrow_core::mesh::length_scale::LengthScaleRules;
use furrow_core::rheology::Material;
use furrow_core::scene::Scene;
use furrow_core::solve::SolveSettings;
use furrow_core::step::{Settings, Simulation};
use glam::DVec3;

use super::SessionError;
use crate::replay::ReplayOptions;
use crate::stroke::StrokeFile;

/// Name of the per-particle channel holding pigment concentrations (one value per pigment of
/// the file, in its order).
pub const PIGMENT_CHANNEL: &str = "pigment";

/// The pigment channel of a session's particles.
pub fn pigment_channel(p: &furrow_core::complex::Particles) -> &furrow_core::complex::Channel {
    p.channels
        .iter()
        .find(|c| c.name == PIGMENT_CHANNEL)
        .expect("a session's complex has a pigment channel")
}

/// The pigment channel of a session's particles, to write.
pub fn pigment_channel_mut(
    p: &mut furrow_core::complex::Particles,
) -> &mut furrow_core::complex::Channel {
    p.channels
        .iter_mut()
        .find(|c| c.name == PIGMENT_CHANNEL)
        .expect("a session's complex has a pigment channel")
}

/// The file's materials as simulator materials (validated by core's scene rules; errors name
/// `materials[k].<key>`).
pub fn materials(file: &StrokeFile, file_name: &str) -> Result<Vec<Material>, SessionError> {
    let simulation = serde_json::from_value(serde_json::json!({ "duration": 1.0 }))
        .expect("a duration alone is a complete [simulation]");
    let mut scene = Scene {
        simulation,
        materials: file.materials.clone(),
        shapes: Vec::new(),
        solids: Vec::new(),
        remesh: None,
        sources: Vec::new(),
        file: file_name.to_string(),
        warnings: Vec::new(),
    };
    scene
        .materials()
        .map_err(|e| SessionError::Setup(e.to_string()))
}

/// An empty simulator for `file`: no paint yet (events place it), the canvas plane z = 0 with
/// the file's friction, and the coupling stages attached.
pub fn build_simulation(
    file: &StrokeFile,
    file_name: &str,
    options: &ReplayOptions,
) -> Result<Simulation, SessionError> {
    let materials = materials(file, file_name)?;
    let s = &file.simulation;
    let h = options.spacing;
    let settings = Settings {
        gravity: DVec3::from_array(s.gravity),
        cfl: s.cfl,
        max_dt: s.dt.unwrap_or(s.max_dt),
        solver: SolveSettings {
            relative_tolerance: s.tolerance,
            max_iterations: s.max_iterations,
            ..SolveSettings::default()
        },
        contact: ContactSettings {
            margin: 1e-3 * h,
            ..ContactSettings::default()
        },
        remesh: s.remesh.then(|| RemeshSettings {
            rupture_thickness: options.rupture_thickness,
            ..RemeshSettings::default()
        }),
        length_scale: s.remesh.then(|| LengthScaleRules {
            base: vec![h; materials.len()],
            codim_factor: [1.0, 1.0, 1.0, 1.0],
            near_solid_distance: 0.0,
            near_solid_factor: 1.0,
            surface_factor: 1.0,
        }),
        ..Settings::default()
    };
    let mut canvas = Solid::new(
        "canvas",
        SolidShape::Plane {
            normal: DVec3::Z,
            offset: 0.0,
        },
    );
    canvas.friction_scale = file.canvas.friction;
    let mut complex = Complex::default();
    complex.particles.channels.push(Channel {
        name: PIGMENT_CHANNEL.to_string(),
        width: file.pigments.len(),
        data: Vec::new(),
        labels: file.pigments.clone(),
    });
    let sim = Simulation::new(complex, materials, vec![canvas], settings).with_immersed(
        ImmersedSettings {
            band: options.ib_band.unwrap_or(h),
            implicit_drag: options.implicit_drag,
            ..ImmersedSettings::default()
        },
    );
    Ok(sim)
}
