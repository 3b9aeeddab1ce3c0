//! The brush driver: the pose of the brush handle at any simulation time, from a stroke
//! file's samples. It reads no clock: a pose is a pure function of the file, the brush
//! geometry and the time asked for.
//!
//! # Frames and conventions
//!
//! Canvas frame: the canvas is z = 0, paint side +z (see [`crate::stroke::Canvas`]). The
//! brush-local frame has its origin at the *ferrule point* (where the bristles are rooted),
//! local +z up the handle and local −z from the ferrule toward the bristle tips.
//! [`HandlePose::orientation`] maps brush-local to canvas: it is
//! `R = arc(ẑ → a) · Rz(twist)`, where `a` is the handle axis of the sample's tilt
//! ([`crate::stroke::tilt`]), `arc` the shortest rotation taking +z to `a`, and `Rz(twist)`
//! a right-handed rotation about local +z (counter-clockwise seen from the top of the
//! handle). Upright with twist 0, brush-local axes equal canvas axes; a flat brush's wide
//! side lies along local x.
//!
//! # Pressure → press depth
//!
//! A sample says where the bristle tips touch the canvas, c = (x, y, 0). With pressure p,
//! tilt angle γ between `a` and +z, bristle length L and press depth d (both from
//! [`DriverGeometry`]) the ferrule sits on the handle axis through c at height
//!
//! `h = max(L·cos γ − p·d, min(h_min, L·cos γ))`,  position = c + (h / cos γ)·a.
//!
//! So p = 0 puts the straight bristles' tips exactly on c; pressing lowers the ferrule along
//! the axis by p·d vertically, bending the bristles; `h_min` (`min_ferrule_height`) keeps a
//! steeply tilted, hard-pressed ferrule off the canvas (at tilts where L·cos γ < h_min no
//! pressing happens). A field a stroke does not report (`reported`) takes its default:
//! pressure [`DEFAULT_PRESSURE`], tilt upright, twist 0.
//!
//! # In time
//!
//! During a stroke (first to last sample) the pose interpolates the samples linearly in
//! time: the contact point, pressure and twist linearly (twist the shorter way round, so
//! 359° → 1° turns by 2°), the handle axis by spherical interpolation on the unit sphere
//! (it stays above the canvas), and the pose is then built from those as above, so the tips
//! keep to the interpolated contact point. Between strokes the brush is *lifted*: over
//! `lift_time` (at most a third of the gap) it rises to tips `lift_height` above the last
//! contact point with pressure falling to 0, moves with the tips on a straight line at that
//! height to above the next stroke's first contact point (the axis and twist interpolated
//! as above), and comes down over `lift_time` (at most a third of the gap). Before the first
//! stroke it hovers lifted above that stroke's first point (coming down over the last
//! `lift_time` before it), after the last it lifts over `lift_time` and stays. Poses are
//! continuous in time except where a stroke starts at the very instant the previous one
//! ends: there the pose jumps, and the pose at that instant is the new stroke's. A file with
//! no strokes hovers upright above the canvas centre.

use glam::{DQuat, DVec2, DVec3};

use crate::stroke::{Event, Sample, StrokeError, StrokeFile, TimedEvent, Timeline};

/// Pressure of samples whose stroke does not report pressure (a mouse): a moderate press.
pub const DEFAULT_PRESSURE: f64 = 0.5;

/// The brush measurements the driver needs (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriverGeometry {
    /// L: straight length from the ferrule point to the bristle tips (m), > 0.
    pub bristle_length: f64,
    /// d: vertical drop of the ferrule at pressure 1 (m), in [0, L).
    pub max_press_depth: f64,
    /// Height of the tips above the canvas when the brush is lifted between strokes (m), > 0.
    pub lift_height: f64,
    /// Time to lift off after a stroke and to come down before one (s), > 0; capped at a
    /// third of the gap between strokes.
    pub lift_time: f64,
    /// h_min: lowest ferrule height pressing may reach (m), in [0, L).
    pub min_ferrule_height: f64,
}

impl DriverGeometry {
    /// Geometry with the given length and press depth and the usual lift: tips 1 cm up,
    /// 50 ms to lift or lower, ferrule kept at least L/10 above the canvas.
    pub fn new(bristle_length: f64, max_press_depth: f64) -> DriverGeometry {
        DriverGeometry {
            bristle_length,
            max_press_depth,
            lift_height: 0.01,
            lift_time: 0.05,
            min_ferrule_height: 0.1 * bristle_length,
        }
    }

    /// Checks the ranges documented on the fields; the error names the field.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let l = self.bristle_length;
        let fields = [
            ("bristle_length", l, l > 0.0, "> 0 m"),
            (
                "max_press_depth",
                self.max_press_depth,
                self.max_press_depth >= 0.0 && self.max_press_depth < l,
                "in [0, bristle_length) m",
            ),
            (
                "lift_height",
                self.lift_height,
                self.lift_height > 0.0,
                "> 0 m",
            ),
            ("lift_time", self.lift_time, self.lift_time > 0.0, "> 0 s"),
            (
                "min_ferrule_height",
                self.min_ferrule_height,
                self.min_ferrule_height >= 0.0 && self.min_ferrule_height < l,
                "in [0, bristle_length) m",
            ),
        ];
        for (name, v, ok, range) in fields {
            if !(v.is_finite() && ok) {
                return Err((name, format!("must be {range}, got {v}")));
            }
        }
        Ok(())
    }
}

/// Why a driver could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriverError {
    /// The stroke file does not validate.
    #[error(transparent)]
    File(#[from] StrokeError),
    /// The file has no brushes.
    #[error("the stroke file has no brushes, so there is no brush to drive")]
    NoBrushes,
    /// Not one geometry per brush.
    #[error("{given} brush geometries given for {brushes} brushes")]
    GeometryCount {
        /// Geometries given.
        given: usize,
        /// Brushes in the file.
        brushes: usize,
    },
    /// A geometry value is out of range.
    #[error("geometry of brush `{brush}`: {field}: {message}")]
    Geometry {
        /// The brush id.
        brush: String,
        /// The [`DriverGeometry`] field.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
}

/// The brush handle at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandlePose {
    /// The ferrule point, where the bristles are rooted (m, canvas frame).
    pub position: DVec3,
    /// Brush-local → canvas rotation (local −z: ferrule → tips; local +z: up the handle).
    /// Unique up to the sign of the quaternion.
    pub orientation: DQuat,
    /// Pen pressure in [0, 1] that set the press depth (falls to 0 while lifting).
    pub pressure: f64,
    /// Whether the time lies within a stroke (from its first to its last sample).
    pub in_contact: bool,
    /// Index into the file's `brushes` of the brush in the hand.
    pub active_brush: usize,
}

impl HandlePose {
    /// The handle axis (unit, canvas frame, from the tips up the handle): `orientation · ẑ`.
    pub fn axis(&self) -> DVec3 {
        self.orientation * DVec3::Z
    }
}

/// The interpolated quantities of a pose, at a keyframe or between two.
#[derive(Clone, Copy, Debug)]
struct State {
    /// Point on the canvas below the tips (m).
    contact: DVec2,
    /// Handle axis, unit, z > 0.
    axis: DVec3,
    /// Twist (rad), unwrapped along the keyframes so neighbours differ by at most π.
    twist: f64,
    pressure: f64,
    /// Height of the tips above the contact point (m): 0 in strokes.
    lift: f64,
    /// L, d, h_min of the brush the keyframe belongs to.
    bristle_length: f64,
    press_depth: f64,
    min_height: f64,
}

impl State {
    fn lerp(&self, o: &State, s: f64) -> State {
        let l = |a: f64, b: f64| a + (b - a) * s;
        State {
            contact: self.contact + (o.contact - self.contact) * s,
            axis: slerp_unit(self.axis, o.axis, s),
            twist: l(self.twist, o.twist),
            pressure: l(self.pressure, o.pressure),
            lift: l(self.lift, o.lift),
            bristle_length: l(self.bristle_length, o.bristle_length),
            press_depth: l(self.press_depth, o.press_depth),
            min_height: l(self.min_height, o.min_height),
        }
    }

    fn lifted(&self, g: &DriverGeometry) -> State {
        State {
            pressure: 0.0,
            lift: g.lift_height,
            ..*self
        }
    }

    /// Ferrule position and orientation (module docs, "Pressure → press depth").
    fn place(&self) -> (DVec3, DQuat) {
        let a = self.axis;
        let touch = self.bristle_length * a.z;
        let h = (touch - self.pressure * self.press_depth).max(self.min_height.min(touch));
        let position = self.contact.extend(0.0) + a * (h / a.z) + DVec3::new(0.0, 0.0, self.lift);
        let orientation =
            DQuat::from_rotation_arc(DVec3::Z, a) * DQuat::from_rotation_z(self.twist);
        (position, orientation)
    }
}

/// Spherical interpolation of unit vectors (exact at s = 0 and s = 1).
fn slerp_unit(a: DVec3, b: DVec3, s: f64) -> DVec3 {
    if s == 0.0 {
        return a;
    }
    if s == 1.0 {
        return b;
    }
    let theta = a.cross(b).length().atan2(a.dot(b));
    if theta < 1e-9 {
        return (a + (b - a) * s).normalize();
    }
    let st = theta.sin();
    (a * ((1.0 - s) * theta).sin() / st + b * (s * theta).sin() / st).normalize()
}

/// `x` wrapped into (−π, π].
fn wrap_angle(x: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let r = x.rem_euclid(tau);
    if r > std::f64::consts::PI { r - tau } else { r }
}

/// A state at a time.
#[derive(Clone, Copy, Debug)]
struct Key {
    t: f64,
    state: State,
}

/// The handle pose of a stroke file at any time (see the module docs).
#[derive(Clone, Debug)]
pub struct BrushDriver {
    /// Keyframes, times non-decreasing (equal only where a stroke starts as another ends).
    keys: Vec<Key>,
    timeline: Timeline,
    geometry: Vec<DriverGeometry>,
    /// Sorted distinct key and event times.
    breakpoints: Vec<f64>,
}

impl BrushDriver {
    /// A driver using the same geometry for every brush of `file`.
    pub fn new(file: &StrokeFile, geometry: DriverGeometry) -> Result<BrushDriver, DriverError> {
        BrushDriver::with_geometries(file, vec![geometry; file.brushes.len()])
    }

    /// A driver with `geometries[i]` for `file.brushes[i]`.
    pub fn with_geometries(
        file: &StrokeFile,
        geometries: Vec<DriverGeometry>,
    ) -> Result<BrushDriver, DriverError> {
        let timeline = file.timeline()?;
        if file.brushes.is_empty() {
            return Err(DriverError::NoBrushes);
        }
        if geometries.len() != file.brushes.len() {
            return Err(DriverError::GeometryCount {
                given: geometries.len(),
                brushes: file.brushes.len(),
            });
        }
        for (g, b) in geometries.iter().zip(&file.brushes) {
            g.validate()
                .map_err(|(field, message)| DriverError::Geometry {
                    brush: b.id.clone(),
                    field,
                    message,
                })?;
        }
        let keys = keyframes(file, &timeline, &geometries);
        let mut breakpoints: Vec<f64> = keys
            .iter()
            .map(|k| k.t)
            .chain(timeline.entries().iter().map(|e| e.time))
            .collect();
        breakpoints.sort_by(f64::total_cmp);
        breakpoints.dedup();
        Ok(BrushDriver {
            keys,
            timeline,
            geometry: geometries,
            breakpoints,
        })
    }

    /// The handle pose at simulation time `t` (s). Before the first keyframe and after the
    /// last the pose holds still.
    pub fn pose(&self, t: f64) -> HandlePose {
        let state = self.state(t);
        let (position, orientation) = state.place();
        HandlePose {
            position,
            orientation,
            pressure: state.pressure,
            in_contact: self.in_contact(t),
            active_brush: self.timeline.brush_at(t).unwrap_or(0),
        }
    }

    fn state(&self, t: f64) -> State {
        let n = self.keys.partition_point(|k| k.t <= t);
        if n == 0 {
            return self.keys[0].state;
        }
        let k0 = &self.keys[n - 1];
        if n == self.keys.len() || k0.t == t {
            return k0.state;
        }
        let k1 = &self.keys[n];
        k0.state.lerp(&k1.state, (t - k0.t) / (k1.t - k0.t))
    }

    fn in_contact(&self, t: f64) -> bool {
        let strokes = self.timeline.strokes();
        let n = strokes.partition_point(|s| s.start <= t);
        n > 0 && t <= strokes[n - 1].end
    }

    /// The timeline actions with `t0 ≤ time < t1` (paint placed, loads, brush changes,
    /// stroke starts and ends), for a replay loop to apply before stepping over [t0, t1).
    pub fn events_between(&self, t0: f64, t1: f64) -> &[TimedEvent] {
        self.timeline.between(t0, t1)
    }

    /// The first sample, keyframe or event time strictly after `t`, if any: a stepper that
    /// shortens a step to land on it never steps across a kink of the pose or an event.
    pub fn next_breakpoint(&self, t: f64) -> Option<f64> {
        let n = self.breakpoints.partition_point(|&b| b <= t);
        self.breakpoints.get(n).copied()
    }

    /// The file's resolved timeline.
    pub fn timeline(&self) -> &Timeline {
        &self.timeline
    }

    /// The geometry of `brushes[brush]`.
    pub fn geometry(&self, brush: usize) -> &DriverGeometry {
        &self.geometry[brush]
    }

    /// End of the file's last event (s).
    pub fn duration(&self) -> f64 {
        self.timeline.duration()
    }
}

/// The state a sample prescribes, its twist unwrapped to within π of `prev_twist`.
fn sample_state(p: &Sample, g: &DriverGeometry, prev_twist: Option<f64>) -> State {
    let raw = p.twist.unwrap_or(0.0).to_radians();
    let twist = prev_twist.map_or(raw, |prev| prev + wrap_angle(raw - prev));
    State {
        contact: DVec2::new(p.x, p.y),
        axis: p.tilt.map_or(DVec3::Z, |t| t.axis()),
        twist,
        pressure: p.pressure.unwrap_or(DEFAULT_PRESSURE),
        lift: 0.0,
        bristle_length: g.bristle_length,
        press_depth: g.max_press_depth,
        min_height: g.min_ferrule_height,
    }
}

/// The keyframes of the whole file (module docs, "In time").
fn keyframes(file: &StrokeFile, timeline: &Timeline, geometry: &[DriverGeometry]) -> Vec<Key> {
    let mut keys: Vec<Key> = Vec::new();
    // Previous stroke's end: time, lifted state and geometry.
    let mut previous: Option<(f64, State, DriverGeometry)> = None;
    for span in timeline.strokes() {
        let Event::Stroke(stroke) = &file.events[span.event] else {
            continue;
        };
        let g = geometry[span.brush];
        let mut twist = keys.last().map(|k| k.state.twist);
        let samples: Vec<Key> = stroke
            .samples
            .iter()
            .map(|p| {
                let state = sample_state(p, &g, twist);
                twist = Some(state.twist);
                Key { t: p.t, state }
            })
            .collect();
        let first = samples[0];
        match previous {
            // Hover above the first point, coming down over the last `lift_time` before it.
            None => {
                let down = g.lift_time.min(first.t);
                if down > 0.0 {
                    keys.push(Key {
                        t: first.t - down,
                        state: first.state.lifted(&g),
                    });
                }
            }
            // Lift, travel, come down: lifting and lowering take at most a third of the gap
            // each, so the travel takes at least a third.
            Some((end, lifted, g_prev)) => {
                let gap = first.t - end;
                if gap > 0.0 {
                    keys.push(Key {
                        t: end + g_prev.lift_time.min(gap / 3.0),
                        state: lifted,
                    });
                    keys.push(Key {
                        t: first.t - g.lift_time.min(gap / 3.0),
                        state: first.state.lifted(&g),
                    });
                }
            }
        }
        keys.extend_from_slice(&samples);
        let last = samples[samples.len() - 1];
        previous = Some((last.t, last.state.lifted(&g), g));
    }
    match previous {
        Some((end, lifted, g)) => keys.push(Key {
            t: end + g.lift_time,
            state: lifted,
        }),
        None => {
            let g = geometry[0];
            let centre = DVec2::new(file.canvas.width, file.canvas.height) * 0.5;
            let hover = Sample {
                t: 0.0,
                x: centre.x,
                y: centre.y,
                pressure: Some(0.0),
                tilt: None,
                twist: None,
            };
            keys.push(Key {
                t: 0.0,
                state: sample_state(&hover, &g, None).lifted(&g),
            });
        }
    }
    keys
}

#[cfg(test)]
mod tests;
