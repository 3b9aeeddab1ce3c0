//! `[remesh]` and `[[sources]]` of the scene file: adaptive meshing settings, meshing
//! length-scale rules and fluid sources whose outlet changes shape over time.

use glam::DVec3;
use serde::Deserialize;

use super::spec::SceneError;
use crate::mesh::RemeshSettings;
use crate::mesh::length_scale::LengthScaleRules;
use crate::rheology::Material;
use crate::source::{EmitState, OutletKey, OutletShape, Source};

/// `[remesh]`: present = remeshing on (unless `enabled = false`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RemeshSpec {
    /// Whether to remesh (default true when the table is present).
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Split factor (edge longer than c_split · h̄).
    pub c_split: Option<f64>,
    /// Collapse factor.
    pub c_collapse: Option<f64>,
    /// Snap factor (0 turns snapping off).
    pub c_snap: Option<f64>,
    /// Flatness factor of tets and triangles.
    pub c_flat: Option<f64>,
    /// Droplet factor of segments.
    pub c_drop: Option<f64>,
    /// Sheet rupture thickness (m).
    pub rupture_thickness: Option<f64>,
    /// Filament rupture diameter (m).
    pub rupture_diameter: Option<f64>,
    /// Quality floor for collapses and snaps.
    pub min_quality: Option<f64>,
    /// Length-scale factor on sheet particles.
    pub sheet_factor: Option<f64>,
    /// Length-scale factor on filament particles.
    pub filament_factor: Option<f64>,
    /// Finer within this distance of any solid (m).
    pub near_solid_distance: Option<f64>,
    /// Length-scale factor near solids.
    pub near_solid_factor: Option<f64>,
    /// Length-scale factor on the free surface of the tet region.
    pub surface_factor: Option<f64>,
    /// Scale of x, y, z in the meshing space (default [1, 1, 1]; see
    /// [`RemeshSettings::metric`]): `[1, 1, 4]` meshes a thin layer with tets 4 times wider
    /// than high. Length scales are meshing-space lengths.
    pub metric: Option<[f64; 3]>,
    /// Keep a thin volume a volume (default false; see
    /// [`RemeshSettings::collapse_embedded_slivers`]).
    #[serde(default)]
    pub collapse_embedded_slivers: bool,
}

fn yes() -> bool {
    true
}

/// One `[[sources.outlet]]` key.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutletSpec {
    /// From this time on (s).
    pub time: f64,
    /// "disk" (volume), "slot" (sheet) or "round" (filament).
    pub shape: String,
    /// Disk radius (m).
    pub radius: Option<f64>,
    /// Slot width (m).
    pub width: Option<f64>,
    /// Slot thickness or round diameter (m).
    pub thickness: Option<f64>,
    /// Round diameter (m).
    pub diameter: Option<f64>,
}

/// `[[sources]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourceSpec {
    /// Name for messages.
    pub name: String,
    /// Material name.
    pub material: String,
    /// Outlet centre (m).
    pub position: [f64; 3],
    /// Flow direction (normalised here).
    pub direction: [f64; 3],
    /// Exit speed (m/s).
    pub speed: f64,
    /// Particle spacing of the emitted mesh = its meshing length scale (m).
    pub spacing: f64,
    /// Start time (s).
    #[serde(default)]
    pub start: f64,
    /// Stop time (s).
    pub stop: f64,
    /// Temperature of the emitted fluid.
    #[serde(default)]
    pub temperature: f64,
    /// Outlet shape keys, by time.
    pub outlet: Vec<OutletSpec>,
}

fn invalid(file: &str, key: String, message: String) -> SceneError {
    SceneError::Invalid {
        file: file.to_string(),
        key,
        message,
    }
}

fn check(
    file: &str,
    key: &str,
    v: Option<f64>,
    lo: f64,
    hi: f64,
) -> Result<Option<f64>, SceneError> {
    match v {
        Some(x) if !(x >= lo && x <= hi) => Err(invalid(
            file,
            format!("remesh.{key}"),
            format!("must lie in [{lo}, {hi}], got {x}"),
        )),
        other => Ok(other),
    }
}

impl RemeshSpec {
    /// `metric`, validated (each axis in [0.01, 100]); (1, 1, 1) when absent or when
    /// remeshing is off. The shapes' default length scales need it before [`Self::build`].
    pub fn metric(&self, file: &str) -> Result<DVec3, SceneError> {
        match self.metric {
            Some(m) if self.enabled => {
                for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                    check(file, &format!("metric.{axis}"), Some(m[k]), 0.01, 100.0)?;
                }
                Ok(DVec3::from_array(m))
            }
            _ => Ok(DVec3::ONE),
        }
    }

    /// The remesher settings and length-scale rules; `base` is each material's base length
    /// scale (m).
    pub fn build(
        &self,
        file: &str,
        base: Vec<f64>,
    ) -> Result<Option<(RemeshSettings, LengthScaleRules)>, SceneError> {
        if !self.enabled {
            return Ok(None);
        }
        let d = RemeshSettings::default();
        let c_split = check(file, "c_split", self.c_split, 1.01, 10.0)?.unwrap_or(d.c_split);
        let c_coll = check(file, "c_collapse", self.c_collapse, 0.0, 0.99)?.unwrap_or(d.c_coll);
        if c_coll * 2.0 >= c_split {
            return Err(invalid(
                file,
                "remesh.c_collapse".into(),
                format!(
                    "must be below half of c_split ({c_split}), or a split edge would collapse \
                     at once; got {c_coll}"
                ),
            ));
        }
        let c_snap = check(file, "c_snap", self.c_snap, 0.0, 1.0)?.unwrap_or(d.c_snap);
        let s = RemeshSettings {
            c_split,
            c_coll,
            c_snap,
            snap: c_snap > 0.0,
            c_flat: check(file, "c_flat", self.c_flat, 0.0, 1.0)?.unwrap_or(d.c_flat),
            c_drop: check(file, "c_drop", self.c_drop, 0.0, 100.0)?.unwrap_or(d.c_drop),
            rupture_thickness: check(file, "rupture_thickness", self.rupture_thickness, 0.0, 1.0)?
                .unwrap_or(d.rupture_thickness),
            rupture_diameter: check(file, "rupture_diameter", self.rupture_diameter, 0.0, 1.0)?
                .unwrap_or(d.rupture_diameter),
            min_quality: check(file, "min_quality", self.min_quality, 0.0, 0.5)?
                .unwrap_or(d.min_quality),
            ..d
        };
        let s = RemeshSettings {
            metric: self.metric(file)?,
            collapse_embedded_slivers: self.collapse_embedded_slivers,
            ..s
        };
        let sheet = check(file, "sheet_factor", self.sheet_factor, 0.01, 100.0)?.unwrap_or(1.0);
        let fil = check(file, "filament_factor", self.filament_factor, 0.01, 100.0)?.unwrap_or(1.0);
        let rules = LengthScaleRules {
            base,
            codim_factor: [1.0, sheet, fil, fil],
            near_solid_distance: check(
                file,
                "near_solid_distance",
                self.near_solid_distance,
                0.0,
                1e3,
            )?
            .unwrap_or(0.0),
            near_solid_factor: check(
                file,
                "near_solid_factor",
                self.near_solid_factor,
                0.01,
                100.0,
            )?
            .unwrap_or(1.0),
            surface_factor: check(file, "surface_factor", self.surface_factor, 0.01, 100.0)?
                .unwrap_or(1.0),
        };
        Ok(Some((s, rules)))
    }
}

impl SourceSpec {
    /// The source, validated (`k` is its index in `[[sources]]`).
    pub fn build(
        &self,
        file: &str,
        k: usize,
        materials: &[Material],
    ) -> Result<Source, SceneError> {
        let key = format!("sources[{k}]");
        let mat = materials
            .iter()
            .position(|m| m.name == self.material)
            .ok_or_else(|| {
                invalid(
                    file,
                    format!("{key}.material"),
                    format!("no material named '{}'", self.material),
                )
            })?;
        let dir = DVec3::from_array(self.direction);
        if !(dir.length() > 0.0) || !dir.is_finite() {
            return Err(invalid(
                file,
                format!("{key}.direction"),
                format!("must be a non-zero finite vector, got {:?}", self.direction),
            ));
        }
        let mut keys = Vec::new();
        for (j, o) in self.outlet.iter().enumerate() {
            let okey = format!("{key}.outlet[{j}]");
            let need = |name: &str, v: Option<f64>| {
                v.ok_or_else(|| {
                    invalid(
                        file,
                        format!("{okey}.{name}"),
                        format!("a '{}' outlet needs `{name}`", o.shape),
                    )
                })
            };
            let shape = match o.shape.as_str() {
                "disk" => OutletShape::Disk {
                    radius: need("radius", o.radius)?,
                },
                "slot" => OutletShape::Slot {
                    width: need("width", o.width)?,
                    thickness: need("thickness", o.thickness)?,
                },
                "round" => OutletShape::Round {
                    diameter: need("diameter", o.diameter.or(o.thickness))?,
                },
                other => {
                    return Err(invalid(
                        file,
                        format!("{okey}.shape"),
                        format!("unknown outlet shape '{other}' (disk, slot, round)"),
                    ));
                }
            };
            keys.push(OutletKey {
                time: o.time,
                shape,
            });
        }
        let src = Source {
            name: self.name.clone(),
            material: mat as u16,
            density: materials[mat].density,
            temperature: self.temperature,
            position: DVec3::from_array(self.position),
            direction: dir.normalize(),
            speed: self.speed,
            spacing: self.spacing,
            start: self.start,
            stop: self.stop,
            keys,
            state: EmitState::default(),
        };
        src.validate()
            .map_err(|e| invalid(file, key.clone(), e.to_string()))?;
        Ok(src)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> RemeshSpec {
        toml::from_str(text).expect("a [remesh] table")
    }

    #[test]
    fn the_metric_reaches_the_settings() {
        let (s, _) = spec("metric = [1.0, 1.0, 4.0]")
            .build("scene.toml", vec![1e-3])
            .unwrap()
            .expect("remeshing on");
        assert_eq!(s.metric, DVec3::new(1.0, 1.0, 4.0));
        let (d, _) = spec("").build("scene.toml", vec![1e-3]).unwrap().unwrap();
        assert_eq!(d.metric, DVec3::ONE);
    }

    #[test]
    fn a_bad_metric_names_its_axis() {
        let e = spec("metric = [1.0, 0.0, 4.0]")
            .build("scene.toml", vec![1e-3])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("scene.toml") && e.contains("remesh.metric.y"),
            "{e}"
        );
    }

    #[test]
    fn the_surface_factor_reaches_the_rules_and_is_checked() {
        let (_, r) = spec("surface_factor = 0.7")
            .build("scene.toml", vec![1e-3])
            .unwrap()
            .unwrap();
        assert_eq!(r.surface_factor, 0.7);
        let (_, d) = spec("").build("scene.toml", vec![1e-3]).unwrap().unwrap();
        assert_eq!(d.surface_factor, 1.0);
        let e = spec("surface_factor = 0.0")
            .build("scene.toml", vec![1e-3])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("scene.toml") && e.contains("surface_factor"),
            "{e}"
        );
    }
}
