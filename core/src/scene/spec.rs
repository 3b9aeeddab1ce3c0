//! The scene file's schema (serde) and its conversion into a [`Simulation`].

use std::path::Path;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::build::{self, ShapeAttributes};
use super::canvas_paint::{self, CanvasPaint};
use crate::complex::{Complex, Domain};
use crate::contact::{AxisAngle, BasePose, ContactSettings, Path as SolidPath, Solid, SolidShape};
use crate::rheology::{self, Material, ViscosityLaw};
use crate::solve::{PreconditionerKind, SolveSettings};
use crate::step::{Settings, Simulation, SolverPath};

/// A scene-file problem, with the file and the key or line it concerns.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read: {cause}")]
    Io { file: String, cause: std::io::Error },
    /// TOML syntax or schema error (toml reports line, column and key).
    #[error("{file}: {message}")]
    Parse { file: String, message: String },
    /// A value is out of range or inconsistent.
    #[error("{file}: {key}: {message}")]
    Invalid {
        file: String,
        key: String,
        message: String,
    },
}

/// The largest coordinate or size a scene may hold (m): furrow simulates paint, not
/// landscapes.
pub const MAX_EXTENT: f64 = 100.0;
/// The largest initial speed of a shape (m/s).
pub const MAX_SPEED: f64 = 1e3;

/// `[simulation]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated duration (s).
    pub duration: f64,
    /// Time between output frames (s).
    #[serde(default = "d_frame")]
    pub frame_interval: f64,
    /// CFL number.
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// Largest time step (s).
    #[serde(default = "d_max_dt")]
    pub max_dt: f64,
    /// Gravity (m/s²).
    #[serde(default = "d_gravity")]
    pub gravity: [f64; 3],
    /// FLIP fraction of the PIC/FLIP blend.
    #[serde(default = "d_flip")]
    pub flip: f64,
    /// "iterative" or "direct".
    #[serde(default = "d_solver")]
    pub solver: String,
    /// "ic0", "jacobi" or "amg".
    #[serde(default = "d_precond")]
    pub preconditioner: String,
    /// Relative residual tolerance of the linear solves.
    #[serde(default = "d_tol")]
    pub tolerance: f64,
    /// Steps a preconditioner may be reused while its matrix keeps its sparsity pattern
    /// (0 = rebuild every step).
    #[serde(default = "d_precond_reuse")]
    pub preconditioner_reuse: u32,
    /// Iteration cap of the linear solves.
    #[serde(default = "d_maxit")]
    pub max_iterations: usize,
    /// Smallest thickness λ (m).
    #[serde(default = "d_min_thickness")]
    pub min_thickness: f64,
    /// Periods of a periodic box (m); 0 = open along that axis.
    #[serde(default)]
    pub period: [f64; 3],
    /// Reference viscosity of the friction scaling (Pa·s).
    #[serde(default = "d_mu_ref")]
    pub friction_reference_viscosity: f64,
    /// Largest friction coefficient.
    #[serde(default = "d_max_friction")]
    pub max_friction: f64,
    /// Fraction of each particle's volume error the projection removes per step (at most
    /// 5 % of the particle's volume per step).
    #[serde(default = "d_volume_correction")]
    pub volume_correction: f64,
    /// Contact margin (m): a particle closer than this to a solid is in contact. Default:
    /// 1e-3 × the smallest meshing length scale.
    pub contact_margin: Option<f64>,
}
fn d_frame() -> f64 {
    0.05
}
fn d_cfl() -> f64 {
    Settings::default().cfl
}
fn d_max_dt() -> f64 {
    Settings::default().max_dt
}
fn d_gravity() -> [f64; 3] {
    Settings::default().gravity.to_array()
}
fn d_flip() -> f64 {
    Settings::default().flip
}
fn d_solver() -> String {
    "iterative".into()
}
fn d_precond() -> String {
    "ic0".into()
}
fn d_tol() -> f64 {
    Settings::default().solver.relative_tolerance
}
fn d_precond_reuse() -> u32 {
    Settings::default().preconditioner_reuse
}
fn d_maxit() -> usize {
    Settings::default().solver.max_iterations
}
fn d_min_thickness() -> f64 {
    Settings::default().min_thickness
}
fn d_mu_ref() -> f64 {
    Settings::default().contact.mu_ref
}
fn d_volume_correction() -> f64 {
    Settings::default().volume_correction
}
fn d_max_friction() -> f64 {
    Settings::default().contact.max_friction
}

/// `[[materials]]`: a preset, or a viscosity law with its parameters.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Name shapes refer to.
    pub name: String,
    /// A preset name (`furrow_core::rheology::preset_names`); other keys override it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Viscosity law: "newtonian" (mu), "carreau-yasuda" (mu0, mu_inf, lambda, alpha, n) or
    /// "bingham" (mu0, mu_inf, gamma_c, q, optional tau0). Overrides a preset's law.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Newtonian viscosity (Pa·s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
    /// Low-shear viscosity μ0 (Pa·s); also accepted as `mu_low_shear`.
    #[serde(alias = "mu_low_shear")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu0: Option<f64>,
    /// High-shear viscosity μ∞ (Pa·s); also accepted as `mu_high_shear`.
    #[serde(alias = "mu_high_shear")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_inf: Option<f64>,
    /// Carreau–Yasuda Λ (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lambda: Option<f64>,
    /// Carreau–Yasuda α.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Carreau–Yasuda n.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n: Option<f64>,
    /// Bingham critical shear rate γ̇c (1/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma_c: Option<f64>,
    /// Bingham exponent q.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<f64>,
    /// Bingham τ0 (defaults to the continuous value).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tau0: Option<f64>,
    /// Density (kg/m³).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// c of e^(−cT).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_coefficient: Option<f64>,
    /// Thermal conductivity κ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conductivity: Option<f64>,
    /// Base friction coefficient μ_f0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
}

/// `[[shapes]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeSpec {
    /// "block", "ball", "dome", "sheet", "filament" or "canvas_paint".
    pub kind: String,
    /// Material name.
    pub material: String,
    /// block: corners.
    pub min: Option<[f64; 3]>,
    /// block: corners.
    pub max: Option<[f64; 3]>,
    /// ball: centre.
    pub center: Option<[f64; 3]>,
    /// ball: radius (m).
    pub radius: Option<f64>,
    /// Cells per axis: block `[nx, ny, nz]`; ball one number per diameter; sheet `[nu, nv]`;
    /// filament one number.
    pub cells: Option<toml::Value>,
    /// sheet: corner; filament: polyline points.
    pub origin: Option<[f64; 3]>,
    /// sheet: edge vectors.
    pub u: Option<[f64; 3]>,
    /// sheet: edge vectors.
    pub v: Option<[f64; 3]>,
    /// filament: points of the polyline.
    pub points: Option<Vec<[f64; 3]>>,
    /// filament: closed loop.
    #[serde(default)]
    pub closed: bool,
    /// sheet thickness or filament diameter λ (m).
    pub thickness: Option<f64>,
    /// Initial velocity (m/s).
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Initial temperature.
    #[serde(default)]
    pub temperature: f64,
    /// Meshing length scale (m); defaults to the lattice spacing. canvas_paint: also the
    /// default mesh spacing (else `CanvasPaint::natural_spacing`).
    pub length_scale: Option<f64>,
    /// canvas_paint: the paint, an inline table `{ kind = "glob" | "layer" | "polygons" |
    /// "mask", ... }` (see `super::canvas_paint::CanvasPaint`).
    pub paint: Option<CanvasPaint>,
    /// canvas_paint: height of the canvas plane z (m); default 0.
    pub canvas_z: Option<f64>,
}

/// `[[solids]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolidSpec {
    /// Name.
    pub name: String,
    /// "plane", "sphere", "box", "cylinder" or "mesh".
    pub shape: String,
    /// plane normal (fluid side).
    pub normal: Option<[f64; 3]>,
    /// plane offset along the normal (m).
    #[serde(default)]
    pub offset: f64,
    /// sphere/cylinder radius.
    pub radius: Option<f64>,
    /// box half extents.
    pub half_extents: Option<[f64; 3]>,
    /// cylinder half height.
    pub half_height: Option<f64>,
    /// mesh vertices.
    pub vertices: Option<Vec<[f64; 3]>>,
    /// mesh triangles.
    pub triangles: Option<Vec<[u32; 3]>>,
    /// Position of the solid's frame at t = 0.
    #[serde(default)]
    pub position: [f64; 3],
    /// Orientation of the solid's frame at t = 0: `rotation = { axis = [0, 0, 1], angle = 0.3 }`
    /// (radians, right-handed).
    pub rotation: Option<AxisAngle>,
    /// Constant velocity (m/s) of a linear path (shorthand for `path = { linear = ... }`).
    pub velocity: Option<[f64; 3]>,
    /// A prescribed path: `"static"`, `{ linear = { velocity = [..] } }`,
    /// `{ rotating = { axis = [..], angular_velocity = .., center = [..] } }` (rad/s), or
    /// `{ keyframes = [[t, [x, y, z]], ...] }` (piecewise-linear translation, times
    /// increasing).
    pub path: Option<SolidPath>,
    /// Multiplies the material friction.
    #[serde(default = "d_one")]
    pub friction_scale: f64,
}
fn d_one() -> f64 {
    1.0
}

/// A whole scene file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// `[simulation]`.
    pub simulation: SimulationSpec,
    /// `[[materials]]`.
    #[serde(default)]
    pub materials: Vec<MaterialSpec>,
    /// `[[shapes]]`.
    #[serde(default)]
    pub shapes: Vec<ShapeSpec>,
    /// `[[solids]]`.
    #[serde(default)]
    pub solids: Vec<SolidSpec>,
    /// `[remesh]` (adaptive meshing; absent = fixed topology).
    #[serde(default)]
    pub remesh: Option<super::remesh_spec::RemeshSpec>,
    /// `[[sources]]` (fluid emitters).
    #[serde(default)]
    pub sources: Vec<super::remesh_spec::SourceSpec>,
    /// Where the scene came from (for messages).
    #[serde(skip)]
    pub file: String,
    /// Warnings found while building (e.g. a thinning label on a thickening set).
    #[serde(skip)]
    pub warnings: Vec<String>,
}

/// Default meshing length scale of a tet lattice shape, in lattice cells: the Kuhn lattice's
/// longest edge (the cube diagonal, √3 cells) then sits just under the default split
/// threshold (4/3 · 1.3 = 1.733) and its shortest (1 cell) above the collapse threshold.
pub const LATTICE_H: f64 = 1.3;

/// The demo scene compiled into the binary (`assets/scenes/demo.toml`).
pub const DEMO_SCENE: &str = include_str!("../../../assets/scenes/demo.toml");

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

impl Scene {
    /// Reads and parses a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|cause| SceneError::Io {
            file: file.clone(),
            cause,
        })?;
        Scene::parse(&text, &file)
    }

    /// Parses scene text; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<Scene, SceneError> {
        let mut s: Scene = toml::from_str(text).map_err(|e| SceneError::Parse {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        s.file = file.to_string();
        Ok(s)
    }

    fn invalid(&self, key: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            file: self.file.clone(),
            key: key.into(),
            message: message.into(),
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, SceneError> {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, format!("must be a positive finite number, got {v}")))
        }
    }

    /// Builds the materials, validating each law (μ ≤ 0 anywhere is an error).
    pub fn materials(&mut self) -> Result<Vec<Material>, SceneError> {
        let mut out = Vec::new();
        let specs = self.materials.clone();
        for (k, m) in specs.iter().enumerate() {
            let key = format!("materials[{k}]");
            let law = self.law(&key, m)?;
            let mut mat = match (&m.preset, &law) {
                (Some(p), _) => {
                    let mut mat = rheology::preset(p).ok_or_else(|| {
                        self.invalid(
                            format!("{key}.preset"),
                            format!(
                                "unknown preset '{p}'; known: {}",
                                rheology::preset_names().join(", ")
                            ),
                        )
                    })?;
                    if let Some(law) = &law {
                        mat.law = law.clone();
                        // The preset's declared behaviour described its own law.
                        mat.expect = None;
                    }
                    mat
                }
                (None, Some(law)) => Material::new(&m.name, 1000.0, law.clone()),
                (None, None) => {
                    return Err(
                        self.invalid(&key, "give either `preset` or `model` with its parameters")
                    );
                }
            };
            mat.name = m.name.clone();
            if let Some(d) = m.density {
                mat.density = self.positive(&format!("{key}.density"), d)?;
            }
            if let Some(c) = m.temperature_coefficient {
                mat.temperature_coefficient = c;
            }
            if let Some(c) = m.conductivity {
                mat.conductivity = c;
            }
            if let Some(f) = m.friction {
                mat.friction = f;
            }
            let warnings = mat
                .validate()
                .map_err(|e| self.invalid(&key, e.to_string()))?;
            self.warnings.extend(warnings);
            if out.iter().any(|o: &Material| o.name == mat.name) {
                return Err(self.invalid(
                    format!("{key}.name"),
                    format!("duplicate material '{}'", mat.name),
                ));
            }
            out.push(mat);
        }
        Ok(out)
    }

    fn law(&self, key: &str, m: &MaterialSpec) -> Result<Option<ViscosityLaw>, SceneError> {
        let given: Vec<(&str, bool)> = vec![
            ("mu", m.mu.is_some()),
            ("mu0", m.mu0.is_some()),
            ("mu_inf", m.mu_inf.is_some()),
            ("lambda", m.lambda.is_some()),
            ("alpha", m.alpha.is_some()),
            ("n", m.n.is_some()),
            ("gamma_c", m.gamma_c.is_some()),
            ("q", m.q.is_some()),
            ("tau0", m.tau0.is_some()),
        ];
        let Some(model) = &m.model else {
            if let Some((name, _)) = given.iter().find(|g| g.1) {
                return Err(self.invalid(
                    format!("{key}.{name}"),
                    "a viscosity parameter needs `model` (newtonian, carreau-yasuda or bingham); \
                     to change a preset's law, give `model` and all its parameters",
                ));
            }
            return Ok(None);
        };
        let allowed: &[&str] = match model.as_str() {
            "newtonian" => &["mu"],
            "carreau-yasuda" => &["mu0", "mu_inf", "lambda", "alpha", "n"],
            "bingham" => &["mu0", "mu_inf", "gamma_c", "q", "tau0"],
            _ => &[],
        };
        if !allowed.is_empty() {
            if let Some((name, _)) = given.iter().find(|g| g.1 && !allowed.contains(&g.0)) {
                return Err(self.invalid(
                    format!("{key}.{name}"),
                    format!(
                        "`{name}` is not a parameter of model '{model}' (it takes {})",
                        allowed.join(", ")
                    ),
                ));
            }
        }
        let get = |name: &str, v: Option<f64>| {
            v.ok_or_else(|| {
                self.invalid(
                    format!("{key}.{name}"),
                    format!("model '{model}' needs `{name}`"),
                )
            })
        };
        Ok(Some(match model.as_str() {
            "newtonian" => ViscosityLaw::Newtonian {
                mu: get("mu", m.mu)?,
            },
            "carreau-yasuda" => ViscosityLaw::CarreauYasuda {
                mu0: get("mu0", m.mu0)?,
                mu_inf: get("mu_inf", m.mu_inf)?,
                lambda: get("lambda", m.lambda)?,
                alpha: get("alpha", m.alpha)?,
                n: get("n", m.n)?,
            },
            "bingham" => ViscosityLaw::Bingham {
                mu0: get("mu0", m.mu0)?,
                mu_inf: get("mu_inf", m.mu_inf)?,
                gamma_c: get("gamma_c", m.gamma_c)?,
                q: m.q.unwrap_or(1.0),
                tau0: m.tau0,
            },
            o => {
                return Err(self.invalid(
                    format!("{key}.model"),
                    format!("unknown model '{o}' (newtonian, carreau-yasuda, bingham)"),
                ));
            }
        }))
    }

    /// Builds the whole simulation.
    pub fn build(&mut self) -> Result<Simulation, SceneError> {
        let materials = self.materials()?;
        let s = self.simulation.clone();
        self.positive("simulation.duration", s.duration)?;
        self.positive("simulation.frame_interval", s.frame_interval)?;
        self.positive("simulation.cfl", s.cfl)?;
        self.positive("simulation.max_dt", s.max_dt)?;
        self.positive("simulation.tolerance", s.tolerance)?;
        if s.tolerance >= 1.0 {
            return Err(self.invalid(
                "simulation.tolerance",
                format!(
                    "a relative residual tolerance must be < 1, got {}",
                    s.tolerance
                ),
            ));
        }
        if s.max_iterations == 0 {
            return Err(self.invalid("simulation.max_iterations", "must be at least 1"));
        }
        if !s.gravity.iter().all(|g| g.is_finite()) {
            return Err(self.invalid(
                "simulation.gravity",
                format!("must be finite, got {:?}", s.gravity),
            ));
        }
        if !(s.min_thickness >= 0.0 && s.min_thickness.is_finite()) {
            return Err(self.invalid(
                "simulation.min_thickness",
                format!("must be ≥ 0 m, got {}", s.min_thickness),
            ));
        }
        let volume_correction = s.volume_correction;
        if !(0.0..=1.0).contains(&volume_correction) {
            return Err(self.invalid(
                "simulation.volume_correction",
                format!("must lie in [0, 1], got {volume_correction}"),
            ));
        }
        if s.duration / s.frame_interval > 1e6 {
            return Err(self.invalid(
                "simulation.frame_interval",
                format!(
                    "{} s gives more than a million frames over {} s",
                    s.frame_interval, s.duration
                ),
            ));
        }
        if !(0.0..=1.0).contains(&s.flip) {
            return Err(self.invalid(
                "simulation.flip",
                format!("must lie in [0, 1], got {}", s.flip),
            ));
        }
        let solver_path = match s.solver.as_str() {
            "iterative" => SolverPath::Iterative,
            "direct" => SolverPath::Direct,
            o => {
                return Err(self.invalid(
                    "simulation.solver",
                    format!("'{o}' is not 'iterative' or 'direct'"),
                ));
            }
        };
        let preconditioner = match s.preconditioner.as_str() {
            "ic0" => PreconditionerKind::IncompleteCholesky,
            "jacobi" => PreconditionerKind::Jacobi,
            "amg" => PreconditionerKind::Amg,
            o => {
                return Err(self.invalid(
                    "simulation.preconditioner",
                    format!("'{o}' is not 'ic0', 'jacobi' or 'amg'"),
                ));
            }
        };
        for (k, p) in s.period.iter().enumerate() {
            if !(*p >= 0.0 && p.is_finite()) {
                return Err(self.invalid(
                    format!("simulation.period[{k}]"),
                    format!("must be ≥ 0, got {p}"),
                ));
            }
        }
        let mut complex = Complex {
            domain: Domain { period: s.period },
            ..Default::default()
        };
        let shapes = self.shapes.clone();
        if shapes.is_empty() && self.sources.is_empty() {
            return Err(self.invalid("shapes", "the scene has no shapes and no sources"));
        }
        for (k, sh) in shapes.iter().enumerate() {
            self.add_shape(&mut complex, &materials, k, sh)?;
        }
        complex
            .validate()
            .map_err(|e| self.invalid("shapes", e.to_string()))?;
        let solids = self.solids()?;
        let mut sources = Vec::new();
        for (k, src) in self.sources.iter().enumerate() {
            sources.push(src.build(&self.file, k, &materials)?);
        }
        // Base meshing length scale per material: the smallest h its shapes were built with,
        // or its sources' spacing.
        let mut base = vec![f64::INFINITY; materials.len()];
        for i in 0..complex.particles.len() {
            let m = complex.particles.material[i] as usize;
            base[m] = base[m].min(complex.particles.length_scale[i]);
        }
        for src in &sources {
            let m = src.material as usize;
            base[m] = base[m].min(src.spacing);
        }
        let remesh = match &self.remesh {
            Some(spec) => spec.build(&self.file, base)?,
            None => None,
        };
        let margin_h = complex
            .particles
            .length_scale
            .iter()
            .copied()
            .chain(sources.iter().map(|s| s.spacing))
            .fold(f64::INFINITY, f64::min);
        let settings = Settings {
            gravity: v3(s.gravity),
            cfl: s.cfl,
            max_dt: s.max_dt,
            flip: s.flip,
            solver: SolveSettings {
                relative_tolerance: s.tolerance,
                max_iterations: s.max_iterations,
                preconditioner,
                ..SolveSettings::default()
            },
            solver_path,
            min_thickness: s.min_thickness,
            volume_correction,
            preconditioner_reuse: s.preconditioner_reuse,
            contact: ContactSettings {
                margin: s.contact_margin.unwrap_or(1e-3 * margin_h),
                mu_ref: s.friction_reference_viscosity,
                max_friction: s.max_friction,
            },
            remesh: remesh.as_ref().map(|r| r.0),
            length_scale: remesh.map(|r| r.1),
        };
        settings.contact.validate().map_err(|e| {
            let key = match &e {
                crate::contact::ContactError::InvalidSetting { setting, .. } => match *setting {
                    "margin" => "simulation.contact_margin",
                    "mu_ref" => "simulation.friction_reference_viscosity",
                    "max_friction" => "simulation.max_friction",
                    _ => "simulation",
                },
                _ => "simulation",
            };
            self.invalid(key, e.to_string())
        })?;
        Ok(Simulation::new(complex, materials, solids, settings).with_sources(sources))
    }

    /// The remesher's metric when remeshing is on, else (1, 1, 1) (see
    /// [`crate::mesh::RemeshSettings::metric`]).
    fn meshing_metric(&self) -> Result<DVec3, SceneError> {
        self.remesh
            .as_ref()
            .map_or(Ok(DVec3::ONE), |r| r.metric(&self.file))
    }

    /// Every position, size and speed of a shape within what a scene can hold
    /// ([`MAX_EXTENT`], [`MAX_SPEED`]), so that an absurd finite number (`1e308`) is named
    /// at its key before anything is built or written.
    fn shape_in_range(&self, key: &str, sh: &ShapeSpec) -> Result<(), SceneError> {
        let within = |name: String, v: f64, max: f64, unit: &str| {
            if v.is_finite() && v.abs() <= max {
                Ok(())
            } else {
                Err(self.invalid(
                    format!("{key}.{name}"),
                    format!("{v} {unit} is out of range: a scene lies within ±{max} {unit}"),
                ))
            }
        };
        let vector = |name: &str, v: &Option<[f64; 3]>, max: f64, unit: &str| {
            v.iter().try_for_each(|v| {
                (0..3).try_for_each(|i| within(format!("{name}[{i}]"), v[i], max, unit))
            })
        };
        for (name, v) in [
            ("min", &sh.min),
            ("max", &sh.max),
            ("center", &sh.center),
            ("origin", &sh.origin),
            ("u", &sh.u),
            ("v", &sh.v),
        ] {
            vector(name, v, MAX_EXTENT, "m")?;
        }
        for (j, p) in sh.points.iter().flatten().enumerate() {
            vector(&format!("points[{j}]"), &Some(*p), MAX_EXTENT, "m")?;
        }
        vector("velocity", &Some(sh.velocity), MAX_SPEED, "m/s")?;
        for (name, v) in [
            ("radius", sh.radius),
            ("thickness", sh.thickness),
            ("length_scale", sh.length_scale),
            ("canvas_z", sh.canvas_z),
        ] {
            if let Some(v) = v {
                within(name.to_string(), v, MAX_EXTENT, "m")?;
            }
        }
        Ok(())
    }

    fn add_shape(
        &self,
        c: &mut Complex,
        materials: &[Material],
        k: usize,
        sh: &ShapeSpec,
    ) -> Result<(), SceneError> {
        let key = format!("shapes[{k}]");
        self.shape_in_range(&key, sh)?;
        let mat = materials
            .iter()
            .position(|m| m.name == sh.material)
            .ok_or_else(|| {
                self.invalid(
                    format!("{key}.material"),
                    format!("no material named '{}'", sh.material),
                )
            })?;
        let need = |name: &str, v: Option<[f64; 3]>| {
            v.map(v3).ok_or_else(|| {
                self.invalid(
                    format!("{key}.{name}"),
                    format!("a '{}' shape needs `{name}`", sh.kind),
                )
            })
        };
        let cells_n = |dims: usize| -> Result<Vec<usize>, SceneError> {
            let bad = || {
                self.invalid(
                    format!("{key}.cells"),
                    format!("expected {dims} positive integer(s)"),
                )
            };
            let v = sh.cells.as_ref().ok_or_else(bad)?;
            let list: Vec<i64> = match v {
                toml::Value::Integer(i) => vec![*i; dims],
                toml::Value::Array(a) => a.iter().map(|x| x.as_integer().unwrap_or(0)).collect(),
                _ => return Err(bad()),
            };
            if list.len() != dims || list.iter().any(|&x| x <= 0 || x > 100_000) {
                return Err(bad());
            }
            Ok(list.into_iter().map(|x| x as usize).collect())
        };
        let mut attr = ShapeAttributes {
            material: mat as u16,
            density: materials[mat].density,
            velocity: v3(sh.velocity),
            temperature: sh.temperature,
            length_scale: 0.0,
        };
        match sh.kind.as_str() {
            "block" => {
                let (min, max) = (need("min", sh.min)?, need("max", sh.max)?);
                if !(max.cmpgt(min).all()) {
                    return Err(
                        self.invalid(format!("{key}.max"), "max must exceed min on every axis")
                    );
                }
                let n = cells_n(3)?;
                let cells = [n[0], n[1], n[2]];
                let h = (max - min) / DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
                // The cell's shortest side in the meshing space (`[remesh] metric`), so a
                // layer of flat cells meshed in its own metric starts within the thresholds.
                let m = self.meshing_metric()?;
                attr.length_scale = sh.length_scale.unwrap_or(LATTICE_H * (m * h).min_element());
                let period = c.domain.period;
                let periodic = [0, 1, 2].map(|a| {
                    period[a] > 0.0 && ((max[a] - min[a]) - period[a]).abs() < 1e-9 * period[a]
                });
                build::add_tet_block(c, min, max, cells, periodic, attr, &|_| true);
            }
            "ball" => {
                let center = need("center", sh.center)?;
                let r = self.positive(&format!("{key}.radius"), sh.radius.unwrap_or(-1.0))?;
                let n = cells_n(1)?[0];
                attr.length_scale = sh.length_scale.unwrap_or(
                    LATTICE_H * 2.0 * r / n as f64 * self.meshing_metric()?.min_element(),
                );
                build::add_tet_ball(c, center, r, n, attr);
            }
            "dome" => {
                let center = need("center", sh.center)?;
                let r = self.positive(&format!("{key}.radius"), sh.radius.unwrap_or(-1.0))?;
                let n = cells_n(1)?[0];
                attr.length_scale = sh.length_scale.unwrap_or(
                    LATTICE_H * 2.0 * r / n as f64 * self.meshing_metric()?.min_element(),
                );
                build::add_tet_dome(c, center, r, n, attr);
            }
            "sheet" => {
                let (o, u, v) = (
                    need("origin", sh.origin)?,
                    need("u", sh.u)?,
                    need("v", sh.v)?,
                );
                if u.cross(v).length() <= 0.0 {
                    return Err(self.invalid(format!("{key}.v"), "u and v must not be parallel"));
                }
                let n = cells_n(2)?;
                let t = self.positive(&format!("{key}.thickness"), sh.thickness.unwrap_or(-1.0))?;
                attr.length_scale = sh
                    .length_scale
                    .unwrap_or((u.length() / n[0] as f64).min(v.length() / n[1] as f64));
                build::add_sheet(c, o, u, v, [n[0], n[1]], [false, false], t, attr);
            }
            "filament" => {
                let pts: Vec<DVec3> = sh
                    .points
                    .clone()
                    .unwrap_or_default()
                    .into_iter()
                    .map(v3)
                    .collect();
                if pts.len() < 2 {
                    return Err(self.invalid(
                        format!("{key}.points"),
                        "a filament needs at least 2 points",
                    ));
                }
                let n = cells_n(1)?[0];
                let t = self.positive(&format!("{key}.thickness"), sh.thickness.unwrap_or(-1.0))?;
                let mut len: f64 = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
                if sh.closed {
                    len += (pts[0] - pts[pts.len() - 1]).length();
                }
                attr.length_scale = sh.length_scale.unwrap_or(len / n as f64);
                build::add_filament(c, &pts, n, t, sh.closed, attr);
            }
            "canvas_paint" => {
                let paint = sh.paint.as_ref().ok_or_else(|| {
                    self.invalid(
                        format!("{key}.paint"),
                        "a 'canvas_paint' shape needs `paint = { kind = \"glob\" | \"layer\" | \
                         \"polygons\" | \"mask\", ... }`",
                    )
                })?;
                let spacing = match sh.length_scale {
                    Some(h) => self.positive(&format!("{key}.length_scale"), h)?,
                    None => paint.natural_spacing().unwrap_or(f64::NAN),
                };
                attr.length_scale = sh.length_scale.unwrap_or(0.0);
                let base = Path::new(&self.file).parent().unwrap_or(Path::new(""));
                let z = sh.canvas_z.unwrap_or(0.0);
                canvas_paint::add_canvas_paint(c, paint, z, attr, spacing, base).map_err(|e| {
                    let sub = if e.key == "canvas_z" {
                        "canvas_z".to_string()
                    } else {
                        format!("paint.{}", e.key)
                    };
                    self.invalid(format!("{key}.{sub}"), e.message)
                })?;
            }
            other => {
                return Err(self.invalid(
                    format!("{key}.kind"),
                    format!(
                        "unknown shape kind '{other}' (block, ball, dome, sheet, filament, \
                         canvas_paint)"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn solids(&self) -> Result<Vec<Solid>, SceneError> {
        let mut out = Vec::new();
        for (k, s) in self.solids.iter().enumerate() {
            let key = format!("solids[{k}]");
            let pos = |name: &str, v: Option<f64>| {
                self.positive(&format!("{key}.{name}"), v.unwrap_or(-1.0))
            };
            let shape = match s.shape.as_str() {
                "plane" => SolidShape::Plane {
                    normal: v3(s.normal.unwrap_or([0.0, 0.0, 1.0])),
                    offset: s.offset,
                },
                "sphere" => SolidShape::Sphere {
                    radius: pos("radius", s.radius)?,
                },
                "box" => SolidShape::Box {
                    half_extents: v3(s.half_extents.ok_or_else(|| {
                        self.invalid(format!("{key}.half_extents"), "a box needs half_extents")
                    })?),
                },
                "cylinder" => SolidShape::Cylinder {
                    half_height: pos("half_height", s.half_height)?,
                    radius: pos("radius", s.radius)?,
                },
                "mesh" => SolidShape::TriMesh {
                    vertices: s
                        .vertices
                        .clone()
                        .unwrap_or_default()
                        .into_iter()
                        .map(v3)
                        .collect(),
                    indices: s.triangles.clone().unwrap_or_default(),
                    shell_half_thickness: crate::contact::DEFAULT_SHELL_HALF_THICKNESS,
                },
                o => {
                    return Err(
                        self.invalid(format!("{key}.shape"), format!("unknown solid shape '{o}'"))
                    );
                }
            };
            let path = match (s.velocity, &s.path) {
                (Some(_), Some(_)) => {
                    return Err(self.invalid(
                        format!("{key}.velocity"),
                        "give either `velocity` or `path`, not both",
                    ));
                }
                (Some(v), None) => SolidPath::Linear { velocity: v3(v) },
                (None, Some(p)) => p.clone(),
                (None, None) => SolidPath::Static,
            };
            let pose = BasePose {
                translation: v3(s.position),
                rotation: s.rotation,
            };
            let solid = Solid::new(s.name.clone(), shape)
                .with_pose(pose)
                .with_path(path)
                .with_friction_scale(s.friction_scale);
            solid
                .validate()
                .map_err(|e| self.invalid(&key, e.to_string()))?;
            out.push(solid);
        }
        Ok(out)
    }
}
