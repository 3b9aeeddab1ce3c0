//! A kinematic solid: shape + base pose + prescribed path + friction scale (paper §7).

use std::sync::{Arc, OnceLock};

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::ContactError;
use super::path::{BasePose, Path, RigidPose};
use super::shape::{PreparedMesh, SolidShape};

fn one() -> f64 {
    1.0
}

/// A kinematic (scripted, non-reacting) solid body the fluid collides with and rubs against.
///
/// World placement at time `t` is [`Path::pose_at`]`(pose, t)`; geometry is [`SolidShape`] in
/// the local frame. Signed distances are negative inside the solid.
///
/// Construct with [`Solid::new`] and the `with_*` builders, or deserialise, e.g. TOML:
///
/// ```toml
/// [[solid]]
/// name = "canvas"
/// shape = { type = "plane", normal = [0, 1, 0], offset = 0.0 }
/// [[solid]]
/// name = "knife"
/// shape = { type = "box", half_extents = [0.05, 0.002, 0.01] }
/// pose = { translation = [0, 0.02, 0] }
/// path = { linear = { velocity = [0.1, 0, 0] } }
/// friction_scale = 0.5
/// ```
///
/// Triangle meshes are preprocessed once (vertex merging, closedness test, parry BVH) and the
/// result is cached inside the solid on first use. **After editing `shape` in place, call
/// [`Solid::invalidate_cache`]** (or replace it with [`Solid::set_shape`]); otherwise queries
/// keep using the old mesh.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Solid {
    /// Name used in messages.
    pub name: String,
    /// Geometry in the local frame.
    pub shape: SolidShape,
    /// Placement at the start of the path (default identity).
    #[serde(default)]
    pub pose: BasePose,
    /// Prescribed motion (default static).
    #[serde(default)]
    pub path: Path,
    /// Multiplies the (viscosity-scaled) material friction coefficient for contacts with this
    /// solid; ≥ 0, default 1. 0 makes the solid frictionless.
    #[serde(default = "one")]
    pub friction_scale: f64,
    /// Whether the viscosity solve, not only the projection, holds the normal velocity of
    /// the tet particles sliding on this solid (a penalty, `step::viscosity::WALL_PENALTY`).
    /// Off by default; set from code (`with_viscous_wall`) for the symmetry planes of the
    /// verification scenes: without it the viscous solve sees the wall as a free surface and
    /// a tank between such walls is not at rest (see `ops::tests::walls`).
    #[serde(skip)]
    pub viscous_wall: bool,
    /// Navier slip length ℓ (m) of a [`Solid::viscous_wall`]: the viscosity solve puts the
    /// wall shear stress τ = (μ/ℓ) u_t on the tet particles sliding on it (u_t the velocity
    /// along the wall relative to it), instead of none. `None` (the default) is a
    /// frictionless wall in the solve; Coulomb friction and sticking are separate
    /// (`friction_scale`). Set from code ([`Solid::with_navier_slip`]).
    #[serde(skip)]
    pub slip_length: Option<f64>,
    #[serde(skip)]
    mesh_cache: OnceLock<Option<Arc<PreparedMesh>>>,
}

impl PartialEq for Solid {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.shape == other.shape
            && self.pose == other.pose
            && self.path == other.path
            && self.friction_scale == other.friction_scale
            && self.viscous_wall == other.viscous_wall
            && self.slip_length == other.slip_length
    }
}

impl Solid {
    /// A static solid at the identity pose with friction scale 1.
    pub fn new(name: impl Into<String>, shape: SolidShape) -> Self {
        Solid {
            name: name.into(),
            shape,
            pose: BasePose::default(),
            path: Path::Static,
            friction_scale: 1.0,
            viscous_wall: false,
            slip_length: None,
            mesh_cache: OnceLock::new(),
        }
    }

    /// Sets the base pose.
    pub fn with_pose(mut self, pose: BasePose) -> Self {
        self.pose = pose;
        self
    }

    /// Sets the path.
    pub fn with_path(mut self, path: Path) -> Self {
        self.path = path;
        self
    }

    /// Sets the friction scale.
    pub fn with_friction_scale(mut self, friction_scale: f64) -> Self {
        self.friction_scale = friction_scale;
        self
    }

    /// Makes the solid a wall in the viscosity solve too (see [`Solid::viscous_wall`]).
    pub fn with_viscous_wall(mut self) -> Self {
        self.viscous_wall = true;
        self
    }

    /// Makes the solid a Navier-slip wall of slip length `slip_length` (m): a viscous wall
    /// ([`Solid::with_viscous_wall`]) whose tangential traction on the tet particles
    /// sliding on it is (μ/ℓ) u_t, in the viscosity solve, instead of Coulomb friction, so
    /// a volume on it slides as far as its viscosity lets it and a contact line can move.
    /// ℓ → 0 is no-slip, ℓ → ∞ a free-slip wall. Sheet, filament and droplet particles,
    /// which that traction does not reach, keep the Coulomb friction (`friction_scale`).
    pub fn with_navier_slip(mut self, slip_length: f64) -> Self {
        self.viscous_wall = true;
        self.slip_length = Some(slip_length);
        self
    }

    /// Replaces the shape and drops the cached mesh data.
    pub fn set_shape(&mut self, shape: SolidShape) {
        self.shape = shape;
        self.invalidate_cache();
    }

    /// Drops the cached mesh data (needed after editing `shape` in place).
    pub fn invalidate_cache(&mut self) {
        self.mesh_cache = OnceLock::new();
    }

    /// The prepared mesh of a `TriMesh` shape (built on first use), or `None` for other shapes
    /// or an unusable mesh.
    pub fn prepared_mesh(&self) -> Option<&PreparedMesh> {
        self.mesh_cache
            .get_or_init(|| match &self.shape {
                SolidShape::TriMesh {
                    vertices,
                    indices,
                    shell_half_thickness,
                } => PreparedMesh::new(vertices, indices, *shell_half_thickness).map(Arc::new),
                _ => None,
            })
            .as_deref()
    }

    /// For a mesh: whether it was recognised as closed (signed distance) rather than open
    /// (shell). `None` for the other shapes.
    pub fn mesh_is_closed(&self) -> Option<bool> {
        self.prepared_mesh().map(PreparedMesh::is_closed)
    }

    /// Checks shape, pose, path and friction scale; for a mesh, also builds (and caches) the
    /// query structure.
    ///
    /// An invalid solid must not be simulated; queries on one give unspecified (but
    /// non-panicking) results, e.g. an empty mesh never reports contact.
    pub fn validate(&self) -> Result<(), ContactError> {
        self.check()?;
        if matches!(self.shape, SolidShape::TriMesh { .. }) && self.prepared_mesh().is_none() {
            return Err(ContactError::MeshBuild {
                solid: self.name.clone(),
            });
        }
        Ok(())
    }

    /// The checks of [`Solid::validate`] without building the mesh cache.
    pub fn check(&self) -> Result<(), ContactError> {
        let name = self.name.as_str();
        self.shape.validate(name)?;
        let non_finite = |what: &'static str| ContactError::NonFinite {
            solid: name.to_string(),
            what,
        };
        if !self.pose.translation.is_finite() {
            return Err(non_finite("pose translation"));
        }
        if let Some(r) = self.pose.rotation {
            if !r.axis.is_finite() || !r.angle.is_finite() {
                return Err(non_finite("pose rotation"));
            }
            if r.angle != 0.0 && r.axis.length() == 0.0 {
                return Err(ContactError::ZeroVector {
                    solid: name.to_string(),
                    what: "pose rotation axis",
                });
            }
        }
        match &self.path {
            Path::Static => {}
            Path::Linear { velocity } => {
                if !velocity.is_finite() {
                    return Err(non_finite("path velocity"));
                }
            }
            Path::Rotating {
                axis,
                angular_velocity,
                center,
            } => {
                if !axis.is_finite() || !angular_velocity.is_finite() || !center.is_finite() {
                    return Err(non_finite("rotating path"));
                }
                if axis.length() == 0.0 {
                    return Err(ContactError::ZeroVector {
                        solid: name.to_string(),
                        what: "rotating path axis",
                    });
                }
            }
            Path::Keyframes(keys) => {
                if keys.is_empty() {
                    return Err(ContactError::Keyframes {
                        solid: name.to_string(),
                        reason: "no keyframes (use path = \"static\")".to_string(),
                    });
                }
                for (k, (t, p)) in keys.iter().enumerate() {
                    if !t.is_finite() || !p.is_finite() {
                        return Err(ContactError::Keyframes {
                            solid: name.to_string(),
                            reason: format!("keyframe {k} is not finite"),
                        });
                    }
                    if k > 0 && *t <= keys[k - 1].0 {
                        return Err(ContactError::Keyframes {
                            solid: name.to_string(),
                            reason: format!(
                                "keyframe times must strictly increase, but key {k} has t = {t} after t = {}",
                                keys[k - 1].0
                            ),
                        });
                    }
                }
            }
        }
        if !self.friction_scale.is_finite() || self.friction_scale < 0.0 {
            return Err(ContactError::InvalidParameter {
                solid: name.to_string(),
                what: "friction_scale",
                value: self.friction_scale,
                reason: "must be finite and >= 0",
            });
        }
        if let Some(l) = self.slip_length
            && !(l.is_finite() && l > 0.0)
        {
            return Err(ContactError::InvalidParameter {
                solid: name.to_string(),
                what: "slip_length",
                value: l,
                reason: "must be finite and > 0",
            });
        }
        Ok(())
    }

    /// World pose at time `t`.
    pub fn pose_at(&self, t: f64) -> RigidPose {
        self.path.pose_at(&self.pose, t)
    }

    /// Rigid-body velocity (m/s) at world point `x` and time `t`: `v + ω × r` (see
    /// [`Path::point_velocity`]).
    pub fn point_velocity(&self, x: DVec3, t: f64) -> DVec3 {
        self.path.point_velocity(x, t)
    }

    /// Signed distance φ (m, negative inside) and outward world-space unit normal at world point
    /// `x` and time `t`.
    pub fn signed_distance(&self, x: DVec3, t: f64) -> (f64, DVec3) {
        self.signed_distance_at_pose(x, &self.pose_at(t))
    }

    /// As [`Solid::signed_distance`] with a precomputed pose (see [`Solid::pose_at`]), so that
    /// many particles can share one pose evaluation.
    pub fn signed_distance_at_pose(&self, x: DVec3, pose: &RigidPose) -> (f64, DVec3) {
        let p = pose.inverse_transform_point(x);
        let (phi, n) = self.shape.local_signed_distance(p, self.prepared_mesh());
        (phi, pose.transform_vector(n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solid_is_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<Solid>();
    }

    #[test]
    fn rotated_translated_box() {
        let s = Solid::new(
            "b",
            SolidShape::Box {
                half_extents: DVec3::new(1.0, 0.1, 0.1),
            },
        )
        .with_pose(BasePose::new(
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::Z,
            std::f64::consts::FRAC_PI_2,
        ));
        // The long axis now points along world y, centred at (0, 1, 0).
        let (phi, n) = s.signed_distance(DVec3::new(0.0, 2.5, 0.0), 0.0);
        assert!((phi - 0.5).abs() < 1e-12 && (n - DVec3::Y).length() < 1e-12);
        let (phi, n) = s.signed_distance(DVec3::new(0.3, 1.2, 0.0), 0.0);
        assert!((phi - 0.2).abs() < 1e-12 && (n - DVec3::X).length() < 1e-12);
    }

    #[test]
    fn mesh_cache_and_validation() {
        let mut s = Solid::new("cube", SolidShape::cube_mesh(2.0));
        assert!(s.validate().is_ok());
        assert_eq!(s.mesh_is_closed(), Some(true));
        assert!((s.signed_distance(DVec3::new(0.0, 3.0, 0.0), 0.0).0 - 2.0).abs() < 1e-12);
        s.set_shape(SolidShape::cube_mesh(4.0));
        assert!((s.signed_distance(DVec3::new(0.0, 3.0, 0.0), 0.0).0 - 1.0).abs() < 1e-12);
        let mut bad = Solid::new("wobbly", SolidShape::Sphere { radius: 1.0 })
            .with_path(Path::Keyframes(vec![(1.0, DVec3::ZERO), (0.5, DVec3::X)]));
        assert!(bad.validate().unwrap_err().to_string().contains("'wobbly'"));
        bad.path = Path::Rotating {
            axis: DVec3::ZERO,
            angular_velocity: 1.0,
            center: DVec3::ZERO,
        };
        assert!(matches!(
            bad.validate(),
            Err(ContactError::ZeroVector { .. })
        ));
        bad.path = Path::Static;
        bad.friction_scale = -1.0;
        assert!(bad.validate().is_err());
        bad.friction_scale = 1.0;
        for l in [0.0, -1e-5, f64::NAN, f64::INFINITY] {
            let slip = bad.clone().with_navier_slip(l);
            assert!(
                matches!(
                    slip.validate(),
                    Err(ContactError::InvalidParameter {
                        what: "slip_length",
                        ..
                    })
                ),
                "slip length {l} accepted"
            );
        }
        assert!(bad.clone().with_navier_slip(1e-5).validate().is_ok());
        // Empty mesh: error, and queries report no contact instead of panicking.
        let empty = Solid::new(
            "empty",
            SolidShape::TriMesh {
                vertices: vec![],
                indices: vec![],
                shell_half_thickness: 0.0,
            },
        );
        assert!(matches!(
            empty.validate(),
            Err(ContactError::EmptyMesh { .. })
        ));
        assert_eq!(empty.signed_distance(DVec3::ZERO, 0.0).0, f64::INFINITY);
    }

    #[test]
    fn toml_solid() {
        let text = r#"
            name = "knife"
            shape = { type = "box", half_extents = [0.05, 0.002, 0.01] }
            pose = { translation = [0, 0.02, 0], rotation = { axis = [0, 0, 1], angle = 0.0 } }
            path = { linear = { velocity = [0.1, 0, 0] } }
            friction_scale = 0.5
        "#;
        let s: Solid = toml::from_str(text).unwrap();
        s.validate().unwrap();
        assert_eq!(
            s.point_velocity(DVec3::ZERO, 3.0),
            DVec3::new(0.1, 0.0, 0.0)
        );
        let k: Solid = toml::from_str(
            "name = \"brush\"\nshape = { type = \"sphere\", radius = 0.01 }\npath = { keyframes = [[0.0, [0, 0, 0]], [1.0, [1, 0, 0]]] }",
        )
        .unwrap();
        assert!((k.pose_at(0.25).translation.x - 0.25).abs() < 1e-15);
        let back: Solid = toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
    }
}
