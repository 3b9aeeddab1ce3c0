//! Rigid poses and prescribed motion paths of kinematic solids (paper §7: solids are
//! *kinematic*, i.e. their motion is scripted and does not react to the fluid).

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// A rotation given as a unit-free axis (normalised on use) and an angle in radians
/// (right-handed about the axis).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisAngle {
    /// Rotation axis; any non-zero length.
    pub axis: DVec3,
    /// Angle in radians.
    pub angle: f64,
}

impl AxisAngle {
    /// The rotation as a unit quaternion (identity for a zero axis or zero angle).
    pub fn to_quat(&self) -> DQuat {
        let len = self.axis.length();
        if len.is_nan() || len == 0.0 || self.angle == 0.0 {
            DQuat::IDENTITY
        } else {
            DQuat::from_axis_angle(self.axis / len, self.angle)
        }
    }
}

/// The base (time-zero) placement of a solid: `x_world = R · x_local + translation`.
///
/// TOML: `pose = { translation = [0.0, 0.1, 0.0], rotation = { axis = [0, 0, 1], angle = 0.3 } }`;
/// both fields are optional.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BasePose {
    /// Translation of the local origin, m.
    #[serde(default)]
    pub translation: DVec3,
    /// Optional rotation; `None` is the identity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<AxisAngle>,
}

impl BasePose {
    /// A pure translation.
    pub fn from_translation(translation: DVec3) -> Self {
        BasePose {
            translation,
            rotation: None,
        }
    }

    /// Translation plus rotation `angle` (radians) about `axis`.
    pub fn new(translation: DVec3, axis: DVec3, angle: f64) -> Self {
        BasePose {
            translation,
            rotation: Some(AxisAngle { axis, angle }),
        }
    }

    /// The pose as a [`RigidPose`].
    pub fn to_rigid(&self) -> RigidPose {
        RigidPose {
            rotation: self.rotation.map_or(DQuat::IDENTITY, |r| r.to_quat()),
            translation: self.translation,
        }
    }
}

/// A rigid transform `x_world = rotation · x_local + translation` (rotation a unit quaternion).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigidPose {
    /// Unit quaternion.
    pub rotation: DQuat,
    /// Translation, m.
    pub translation: DVec3,
}

impl Default for RigidPose {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl RigidPose {
    /// The identity transform.
    pub const IDENTITY: RigidPose = RigidPose {
        rotation: DQuat::IDENTITY,
        translation: DVec3::ZERO,
    };

    /// Local → world for a point.
    pub fn transform_point(&self, p: DVec3) -> DVec3 {
        self.rotation * p + self.translation
    }

    /// World → local for a point.
    pub fn inverse_transform_point(&self, x: DVec3) -> DVec3 {
        self.rotation.inverse() * (x - self.translation)
    }

    /// Local → world for a direction (rotation only).
    pub fn transform_vector(&self, v: DVec3) -> DVec3 {
        self.rotation * v
    }

    /// World → local for a direction (rotation only).
    pub fn inverse_transform_vector(&self, v: DVec3) -> DVec3 {
        self.rotation.inverse() * v
    }

    /// The same transform as parry's pose type (`glamx::DPose3`), for direct use with
    /// `parry3d_f64::query` functions.
    pub fn to_parry(&self) -> parry3d_f64::math::Pose {
        parry3d_f64::math::Pose::from_parts(self.translation, self.rotation)
    }
}

/// Prescribed motion of a kinematic solid, applied on top of its [`BasePose`]. Times are
/// absolute simulation times in seconds.
///
/// Serde uses external tagging, e.g. in TOML: `path = "static"`,
/// `path = { linear = { velocity = [0.1, 0, 0] } }`,
/// `path = { rotating = { axis = [0, 1, 0], angular_velocity = 3.0, center = [0, 0, 0] } }`,
/// `path = { keyframes = [[0.0, [0, 0.1, 0]], [1.0, [0.2, 0.1, 0]]] }`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Path {
    /// Never moves: pose = base pose, velocity 0.
    #[default]
    Static,
    /// Constant translation velocity (m/s): translation(t) = base translation + velocity·t.
    Linear {
        /// Velocity, m/s.
        velocity: DVec3,
    },
    /// Constant-rate rotation of the whole (base-posed) body about the world-space line through
    /// `center` with direction `axis` (normalised on use); `angular_velocity` in rad/s,
    /// right-handed. Point velocity `ω × (x − center)` with `ω = angular_velocity · â`.
    Rotating {
        /// Rotation axis (any non-zero length).
        axis: DVec3,
        /// Rate, rad/s.
        angular_velocity: f64,
        /// A point on the rotation axis, world space, m.
        center: DVec3,
    },
    /// Piecewise-linear translation through `(time, position)` keys (times strictly
    /// increasing). The position is **added to the base translation** (with the default zero
    /// base translation the keys are absolute positions of the local origin); the rotation stays
    /// the base rotation. Before the first key and after the last the solid rests at the end
    /// position with zero velocity. Inside a segment the velocity is the constant segment
    /// velocity; at a key time the segment that *starts* there is used (right-continuous).
    Keyframes(Vec<(f64, DVec3)>),
}

impl Path {
    /// Index `k` of the keyframe segment `[t_k, t_{k+1})` containing `t`, or `None` outside the
    /// keyed range.
    fn segment(keys: &[(f64, DVec3)], t: f64) -> Option<usize> {
        if keys.len() < 2 || t.is_nan() || t < keys[0].0 || t >= keys[keys.len() - 1].0 {
            return None;
        }
        // First key with time > t, minus one.
        let upper = keys.partition_point(|(tk, _)| *tk <= t);
        Some(upper - 1)
    }

    /// Keyframe offset at time `t` (zero for an empty key list).
    fn keyframe_offset(keys: &[(f64, DVec3)], t: f64) -> DVec3 {
        match keys {
            [] => DVec3::ZERO,
            [only] => only.1,
            _ => {
                if let Some(k) = Self::segment(keys, t) {
                    let (t0, p0) = keys[k];
                    let (t1, p1) = keys[k + 1];
                    let s = (t - t0) / (t1 - t0);
                    p0 + (p1 - p0) * s
                } else if t >= keys[keys.len() - 1].0 {
                    keys[keys.len() - 1].1
                } else {
                    keys[0].1
                }
            }
        }
    }

    /// Pose of the solid at time `t`, given its base pose.
    pub fn pose_at(&self, base: &BasePose, t: f64) -> RigidPose {
        let b = base.to_rigid();
        match self {
            Path::Static => b,
            Path::Linear { velocity } => RigidPose {
                rotation: b.rotation,
                translation: b.translation + *velocity * t,
            },
            Path::Rotating {
                axis,
                angular_velocity,
                center,
            } => {
                let r = AxisAngle {
                    axis: *axis,
                    angle: angular_velocity * t,
                }
                .to_quat();
                RigidPose {
                    rotation: (r * b.rotation).normalize(),
                    translation: *center + r * (b.translation - *center),
                }
            }
            Path::Keyframes(keys) => RigidPose {
                rotation: b.rotation,
                translation: b.translation + Self::keyframe_offset(keys, t),
            },
        }
    }

    /// Angular velocity vector ω (rad/s) of the rigid motion.
    pub fn angular_velocity(&self) -> DVec3 {
        match self {
            Path::Rotating {
                axis,
                angular_velocity,
                ..
            } => {
                let len = axis.length();
                if len > 0.0 {
                    *axis / len * *angular_velocity
                } else {
                    DVec3::ZERO
                }
            }
            _ => DVec3::ZERO,
        }
    }

    /// Velocity (m/s) at time `t` of the rigid velocity field of the solid evaluated at the
    /// world point `x`: `v + ω × (x − c)`. The point need not be on the solid; the result is
    /// the velocity a material point of the solid would have there.
    pub fn point_velocity(&self, x: DVec3, t: f64) -> DVec3 {
        match self {
            Path::Static => DVec3::ZERO,
            Path::Linear { velocity } => *velocity,
            Path::Rotating { center, .. } => self.angular_velocity().cross(x - *center),
            Path::Keyframes(keys) => match Self::segment(keys, t) {
                Some(k) => {
                    let (t0, p0) = keys[k];
                    let (t1, p1) = keys[k + 1];
                    (p1 - p0) / (t1 - t0)
                }
                None => DVec3::ZERO,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
        (a - b).length() <= tol
    }

    #[test]
    fn keyframe_interpolation() {
        let path = Path::Keyframes(vec![
            (0.0, DVec3::ZERO),
            (1.0, DVec3::new(1.0, 0.0, 0.0)),
            (3.0, DVec3::new(1.0, 2.0, 0.0)),
        ]);
        let base = BasePose::default();
        let at = |t| path.pose_at(&base, t).translation;
        assert!(close(at(-1.0), DVec3::ZERO, 0.0));
        assert!(close(at(0.5), DVec3::new(0.5, 0.0, 0.0), 1e-15));
        assert!(close(at(1.0), DVec3::new(1.0, 0.0, 0.0), 1e-15));
        assert!(close(at(2.0), DVec3::new(1.0, 1.0, 0.0), 1e-15));
        assert!(close(at(10.0), DVec3::new(1.0, 2.0, 0.0), 0.0));
        let x = DVec3::new(5.0, 5.0, 5.0);
        assert!(close(path.point_velocity(x, 0.5), DVec3::X, 1e-15));
        // Right-continuous at a key.
        assert!(close(path.point_velocity(x, 1.0), DVec3::Y, 1e-15));
        assert!(close(path.point_velocity(x, 2.9), DVec3::Y, 1e-15));
        assert_eq!(path.point_velocity(x, 3.0), DVec3::ZERO);
        assert_eq!(path.point_velocity(x, -0.1), DVec3::ZERO);
        // Offsets add to the base translation.
        let shifted = BasePose::from_translation(DVec3::new(0.0, 0.0, 7.0));
        assert!(close(
            path.pose_at(&shifted, 0.5).translation,
            DVec3::new(0.5, 0.0, 7.0),
            1e-15
        ));
    }

    #[test]
    fn rotating_point_velocity_is_omega_cross_r() {
        let center = DVec3::new(1.0, 0.0, 0.0);
        let path = Path::Rotating {
            axis: DVec3::new(0.0, 0.0, 2.0),
            angular_velocity: 3.0,
            center,
        };
        let base = BasePose::default();
        let x = DVec3::new(1.0, 2.0, 5.0);
        let omega = DVec3::new(0.0, 0.0, 3.0);
        assert!(close(
            path.point_velocity(x, 0.7),
            omega.cross(x - center),
            1e-15
        ));
        assert!(close(
            path.point_velocity(x, 0.7),
            DVec3::new(-6.0, 0.0, 0.0),
            1e-14
        ));
        // Pose after a quarter turn maps the local origin (at world origin) around the center.
        let t = std::f64::consts::FRAC_PI_2 / 3.0;
        let p = path.pose_at(&base, t);
        assert!(close(
            p.transform_point(DVec3::ZERO),
            DVec3::new(1.0, -1.0, 0.0),
            1e-14
        ));
        // Finite difference of the trajectory matches the point velocity.
        let local = DVec3::new(0.3, -0.2, 0.1);
        let h = 1e-6;
        let fd = (path.pose_at(&base, t + h).transform_point(local)
            - path.pose_at(&base, t - h).transform_point(local))
            / (2.0 * h);
        let v = path.point_velocity(p.transform_point(local), t);
        assert!(close(fd, v, 1e-8), "{fd} vs {v}");
    }

    #[test]
    fn linear_and_pose_round_trip() {
        let base = BasePose::new(DVec3::new(1.0, 2.0, 3.0), DVec3::Y, 0.4);
        let path = Path::Linear {
            velocity: DVec3::new(0.0, -1.0, 0.0),
        };
        let p = path.pose_at(&base, 2.0);
        assert!(close(p.translation, DVec3::new(1.0, 0.0, 3.0), 1e-15));
        let x = DVec3::new(0.3, 0.7, -1.1);
        assert!(close(
            p.inverse_transform_point(p.transform_point(x)),
            x,
            1e-14
        ));
        assert!(close(
            p.to_parry().transform_point(x),
            p.transform_point(x),
            1e-14
        ));
        assert_eq!(path.point_velocity(x, 5.0), DVec3::new(0.0, -1.0, 0.0));
    }
}
