//! Pen tilt as stroke files record it, and its conventions.
//!
//! The *handle axis* `a` is the unit vector, in the canvas frame (x, y on the canvas, +z
//! away from it on the paint side), pointing from the bristle tips up the handle. Upright
//! is `a = +z`. A tilt is written in one of two equivalent forms (degrees):
//!
//! * `{"x": θx, "y": θy}` (as W3C Pointer Events `tiltX`/`tiltY`, in canvas axes): θx is the
//!   angle between the plane y–z and the plane spanned by `a` and the y axis, positive when
//!   the top of the handle leans toward +x; θy likewise toward +y. Both in (−90°, 90°).
//!   `a = normalize(tan θx, tan θy, 1)`.
//! * `{"altitude": α, "azimuth": φ}`: α is the angle between `a` and the canvas plane, in
//!   (0°, 90°] (90° = upright); φ is the direction the top of the handle leans, measured in
//!   the canvas plane from +x toward +y, any finite value.
//!   `a = (cos α cos φ, cos α sin φ, sin α)`.
//!
//! So `{"x": 30, "y": 0}` and `{"altitude": 60, "azimuth": 0}` are the same pose: the handle
//! leans toward +x, and the bristle tips, below the ferrule along −a, lie on the −x side of
//! it. Recorders convert device conventions (screen y pointing down, radians) to these.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A pen tilt in one of its two written forms (degrees, see the module docs). The form is
/// kept as written so that files round-trip unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawTilt", into = "RawTilt")]
pub enum Tilt {
    /// `{"x": θx, "y": θy}`: lean toward +x and +y (degrees, each in (−90, 90)).
    Xy {
        /// θx (degrees).
        x: f64,
        /// θy (degrees).
        y: f64,
    },
    /// `{"altitude": α, "azimuth": φ}` (degrees; α in (0, 90], φ finite).
    AltitudeAzimuth {
        /// α: angle above the canvas plane (degrees); 90 = upright.
        altitude: f64,
        /// φ: lean direction from +x toward +y (degrees).
        azimuth: f64,
    },
}

impl Tilt {
    /// Upright: the handle along +z.
    pub const UPRIGHT: Tilt = Tilt::Xy { x: 0.0, y: 0.0 };

    /// The handle axis `a` (unit, canvas frame, from the tips up the handle; `a.z > 0` for
    /// every valid tilt).
    pub fn axis(&self) -> DVec3 {
        match *self {
            Tilt::Xy { x, y } => {
                DVec3::new(x.to_radians().tan(), y.to_radians().tan(), 1.0).normalize()
            }
            Tilt::AltitudeAzimuth { altitude, azimuth } => {
                let (sa, ca) = altitude.to_radians().sin_cos();
                let (sp, cp) = azimuth.to_radians().sin_cos();
                DVec3::new(ca * cp, ca * sp, sa)
            }
        }
    }

    /// The tilt angle γ between the handle axis and the canvas normal (radians, in [0, π/2)).
    pub fn angle_from_normal(&self) -> f64 {
        self.axis().z.clamp(-1.0, 1.0).acos()
    }
}

/// The JSON object of either form, read strictly and then sorted into a [`Tilt`].
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTilt {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    x: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    y: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    altitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    azimuth: Option<f64>,
}

impl TryFrom<RawTilt> for Tilt {
    type Error = String;

    fn try_from(raw: RawTilt) -> Result<Tilt, String> {
        const FORMS: &str = "a tilt is {\"x\": deg, \"y\": deg} or \
                             {\"altitude\": deg, \"azimuth\": deg}";
        match raw {
            RawTilt {
                x: Some(x),
                y: Some(y),
                altitude: None,
                azimuth: None,
            } => Ok(Tilt::Xy { x, y }),
            RawTilt {
                x: None,
                y: None,
                altitude: Some(altitude),
                azimuth: Some(azimuth),
            } => Ok(Tilt::AltitudeAzimuth { altitude, azimuth }),
            RawTilt {
                x: None,
                y: None,
                altitude: None,
                azimuth: None,
            } => Err(format!("empty tilt; {FORMS}")),
            RawTilt {
                x: None, y: None, ..
            } => Err(format!("`altitude` and `azimuth` go together; {FORMS}")),
            RawTilt {
                altitude: None,
                azimuth: None,
                ..
            } => Err(format!("`x` and `y` go together; {FORMS}")),
            _ => Err(format!("mixes the two forms; {FORMS}")),
        }
    }
}

impl From<Tilt> for RawTilt {
    fn from(t: Tilt) -> RawTilt {
        match t {
            Tilt::Xy { x, y } => RawTilt {
                x: Some(x),
                y: Some(y),
                ..RawTilt::default()
            },
            Tilt::AltitudeAzimuth { altitude, azimuth } => RawTilt {
                altitude: Some(altitude),
                azimuth: Some(azimuth),
                ..RawTilt::default()
            },
        }
    }
}
