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
    #[error("{0}")]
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
mod tests {
    use super::*;
    use crate::stroke::{BrushSpec, Canvas, Channel, Simulation, Stroke, Tilt, Wait};
    use furrow_core::scene::spec::MaterialSpec;

    const G: DriverGeometry = DriverGeometry {
        bristle_length: 0.02,
        max_press_depth: 0.005,
        lift_height: 0.01,
        lift_time: 0.05,
        min_ferrule_height: 0.002,
    };

    fn sample(t: f64, x: f64, y: f64, p: f64, tilt: Tilt, twist: f64) -> Sample {
        Sample {
            t,
            x,
            y,
            pressure: Some(p),
            tilt: Some(tilt),
            twist: Some(twist),
        }
    }

    fn stroke(brush: Option<&str>, samples: Vec<Sample>) -> Event {
        Event::Stroke(Stroke {
            brush: brush.map(str::to_string),
            reported: vec![Channel::Pressure, Channel::Tilt, Channel::Twist],
            samples,
        })
    }

    fn file(events: Vec<Event>) -> StrokeFile {
        StrokeFile {
            canvas: Canvas {
                width: 0.1,
                height: 0.05,
                friction: 1.0,
            },
            simulation: Simulation::default(),
            materials: vec![MaterialSpec {
                name: "paint".into(),
                preset: Some("brush-paint".into()),
                ..serde_json::from_str(r#"{"name": "x"}"#).unwrap()
            }],
            paint_material: "paint".into(),
            seed: 0,
            pigments: vec!["white".into()],
            brushes: ["b1", "b2"]
                .iter()
                .map(|id| BrushSpec {
                    id: id.to_string(),
                    preset: "round".into(),
                    overrides: Default::default(),
                })
                .collect(),
            events,
        }
    }

    fn two_strokes() -> StrokeFile {
        let up = Tilt::UPRIGHT;
        file(vec![
            stroke(
                None,
                vec![
                    sample(0.2, 0.01, 0.02, 0.1, Tilt::Xy { x: 20.0, y: -10.0 }, 350.0),
                    sample(0.25, 0.02, 0.02, 0.6, up, 10.0),
                    sample(0.3, 0.03, 0.025, 0.9, Tilt::Xy { x: -30.0, y: 5.0 }, 40.0),
                ],
            ),
            Event::Wait(Wait { duration: 0.2 }),
            stroke(
                Some("b2"),
                vec![
                    sample(0.6, 0.05, 0.03, 0.3, up, 0.0),
                    sample(0.7, 0.07, 0.01, 0.4, Tilt::Xy { x: 0.0, y: 45.0 }, 90.0),
                ],
            ),
        ])
    }

    /// The pose a sample prescribes, computed from the formulas of the module docs.
    fn expected(p: &Sample, g: &DriverGeometry) -> (DVec3, DVec3, DVec3) {
        let a = p.tilt.map_or(DVec3::Z, |t| t.axis());
        let press = p.pressure.unwrap_or(DEFAULT_PRESSURE) * g.max_press_depth;
        let h =
            (g.bristle_length * a.z - press).max(g.min_ferrule_height.min(g.bristle_length * a.z));
        let pos = DVec3::new(p.x, p.y, 0.0) + a * (h / a.z);
        let tw = p.twist.unwrap_or(0.0).to_radians();
        let x = DQuat::from_rotation_arc(DVec3::Z, a) * DVec3::new(tw.cos(), tw.sin(), 0.0);
        (pos, a, x)
    }

    #[test]
    fn poses_at_sample_times_are_the_samples() {
        let f = two_strokes();
        let d = BrushDriver::new(&f, G).unwrap();
        for e in &f.events {
            let Event::Stroke(s) = e else { continue };
            for p in &s.samples {
                let pose = d.pose(p.t);
                let (pos, axis, x) = expected(p, &G);
                assert!((pose.position - pos).length() < 1e-15, "{pose:?} vs {pos}");
                assert!((pose.axis() - axis).length() < 1e-12);
                assert!((pose.orientation * DVec3::X - x).length() < 1e-12);
                assert_eq!(pose.pressure, p.pressure.unwrap());
                assert!(pose.in_contact);
            }
        }
    }

    #[test]
    fn poses_are_continuous_across_stroke_ends_and_lifts() {
        let f = two_strokes();
        // A longer second brush: the lift path blends the two geometries.
        let long = DriverGeometry {
            bristle_length: 0.03,
            ..G
        };
        let mixed = BrushDriver::with_geometries(&f, vec![G, long]).unwrap();
        let p = mixed.pose(0.6);
        assert!((p.position.z - (0.03 - 0.3 * G.max_press_depth)).abs() < 1e-15);
        for d in [BrushDriver::new(&f, G).unwrap(), mixed] {
            assert_continuous(&d);
        }
        let d = BrushDriver::new(&f, G).unwrap();
        // Lifted mid-gap: tips lift_height above the canvas, no pressure.
        let mid = d.pose(0.45);
        assert!(!mid.in_contact);
        assert_eq!(mid.pressure, 0.0);
        let tips = mid.position - mid.axis() * G.bristle_length;
        assert!((tips.z - G.lift_height).abs() < 1e-12, "{tips}");
    }

    /// Poses just before, at and just after every breakpoint agree to O(ε).
    fn assert_continuous(d: &BrushDriver) {
        let mut t = -1.0;
        let mut count = 0;
        while let Some(b) = d.next_breakpoint(t) {
            let eps = 1e-9;
            let (a, m, c) = (d.pose(b - eps), d.pose(b), d.pose(b + eps));
            for (p, q) in [(a, m), (m, c)] {
                assert!(
                    (p.position - q.position).length() < 1e-6,
                    "at {b}: {p:?} {q:?}"
                );
                assert!(
                    p.orientation.dot(q.orientation).abs() > 1.0 - 1e-9,
                    "at {b}"
                );
                assert!((p.pressure - q.pressure).abs() < 1e-6);
            }
            t = b;
            count += 1;
        }
        // Keys: 5 samples, 1 hover, 2 in the gap, 1 final lift; the events fall on them.
        assert_eq!(count, 9);
    }

    #[test]
    fn a_replay_loop_landing_on_breakpoints_sees_every_event_once() {
        let f = two_strokes();
        let d = BrushDriver::new(&f, G).unwrap();
        let (mut t, max_dt) = (0.0, 0.013);
        let (mut seen, mut visited) = (Vec::new(), vec![t]);
        while t < d.duration() {
            let next = d
                .next_breakpoint(t)
                .map_or(t + max_dt, |b| b.min(t + max_dt));
            seen.extend_from_slice(d.events_between(t, next));
            t = next;
            visited.push(t);
        }
        seen.extend_from_slice(d.events_between(t, f64::INFINITY));
        assert_eq!(seen, d.timeline().entries());
        assert_eq!(seen.len(), 5);
        // The stepper landed exactly on every sample time.
        for s in [0.2, 0.25, 0.3, 0.6, 0.7] {
            assert!(visited.contains(&s), "{s} not in {visited:?}");
        }
    }

    #[test]
    fn hovers_before_the_first_stroke_and_lifts_after_the_last() {
        let f = two_strokes();
        let d = BrushDriver::new(&f, G).unwrap();
        let first = match &f.events[0] {
            Event::Stroke(s) => s.samples[0].clone(),
            _ => unreachable!(),
        };
        for t in [-1.0, 0.0, 0.1, 0.2 - G.lift_time] {
            let pose = d.pose(t);
            let tips = pose.position - pose.axis() * G.bristle_length;
            assert!((tips - DVec3::new(first.x, first.y, G.lift_height)).length() < 1e-12);
            assert!(!pose.in_contact);
        }
        let after = d.pose(10.0);
        let tips = after.position - after.axis() * G.bristle_length;
        assert!((tips - DVec3::new(0.07, 0.01, G.lift_height)).length() < 1e-12);
        assert_eq!(after.active_brush, 1);
    }

    #[test]
    fn pressure_sets_the_ferrule_height() {
        let up = Tilt::UPRIGHT;
        let t30 = Tilt::Xy { x: 0.0, y: 30.0 };
        let f = file(vec![stroke(
            None,
            vec![
                sample(0.0, 0.05, 0.02, 0.0, up, 0.0),
                sample(0.1, 0.05, 0.02, 1.0, up, 0.0),
                sample(0.2, 0.05, 0.02, 0.5, t30, 0.0),
                sample(0.3, 0.05, 0.02, 1.0, Tilt::Xy { x: 85.0, y: 0.0 }, 0.0),
            ],
        )]);
        let d = BrushDriver::new(&f, G).unwrap();
        let (l, dp) = (G.bristle_length, G.max_press_depth);
        // p = 0: tips just touch, ferrule L above the contact point.
        assert!((d.pose(0.0).position - DVec3::new(0.05, 0.02, l)).length() < 1e-15);
        // p = 1 upright: L − d.
        assert!((d.pose(0.1).position.z - (l - dp)).abs() < 1e-15);
        // Halfway in time: linear in pressure.
        assert!((d.pose(0.05).position.z - (l - 0.5 * dp)).abs() < 1e-15);
        // Tilted 30°: L cos 30° − p d, on the axis through the contact point.
        let p = d.pose(0.2);
        let h = l * 30f64.to_radians().cos() - 0.5 * dp;
        assert!((p.position.z - h).abs() < 1e-15);
        let along = (p.position - DVec3::new(0.05, 0.02, 0.0)).normalize();
        assert!((along - t30.axis()).length() < 1e-12);
        // 85°: L cos 85° = 1.74 mm < h_min = 2 mm, so no press at all (tips touch).
        let p = d.pose(0.3);
        assert!((p.position.z - l * 85f64.to_radians().cos()).abs() < 1e-15);
    }

    #[test]
    fn press_depth_is_clamped_to_the_minimum_ferrule_height() {
        let mut g = G;
        g.max_press_depth = 0.019;
        let f = file(vec![stroke(
            None,
            vec![sample(
                0.0,
                0.0,
                0.0,
                1.0,
                Tilt::Xy { x: 60.0, y: 0.0 },
                0.0,
            )],
        )]);
        let p = BrushDriver::new(&f, g).unwrap().pose(0.0);
        // L cos 60° − d = 0.01 − 0.019 < 0: the ferrule stops at h_min.
        assert!((p.position.z - g.min_ferrule_height).abs() < 1e-15);
    }

    #[test]
    fn tilt_and_twist_conventions() {
        let cases = [
            (Tilt::Xy { x: 30.0, y: 0.0 }, DVec3::X),
            (
                Tilt::AltitudeAzimuth {
                    altitude: 60.0,
                    azimuth: 0.0,
                },
                DVec3::X,
            ),
            (Tilt::Xy { x: 0.0, y: 30.0 }, DVec3::Y),
            (
                Tilt::AltitudeAzimuth {
                    altitude: 60.0,
                    azimuth: 90.0,
                },
                DVec3::Y,
            ),
        ];
        for (tilt, lean) in cases {
            let f = file(vec![stroke(
                None,
                vec![sample(0.0, 0.04, 0.03, 0.0, tilt, 0.0)],
            )]);
            let p = BrushDriver::new(&f, G).unwrap().pose(0.0);
            // The handle leans toward `lean` by 30° from the normal...
            let a = p.axis();
            assert!((a.dot(lean) - 0.5).abs() < 1e-12, "{tilt:?}: {a}");
            assert!((a.z - 30f64.to_radians().cos()).abs() < 1e-12);
            // ...so the tips, down the axis from the ferrule, are on the −lean side of it,
            // exactly on the sample point at zero pressure.
            let tips = p.position - a * G.bristle_length;
            assert!((tips - DVec3::new(0.04, 0.03, 0.0)).length() < 1e-15);
            assert!((tips - p.position).dot(lean) < 0.0);
        }
        // x/y and altitude/azimuth forms give the same rotation.
        let q = |t: Tilt| {
            let f = file(vec![stroke(None, vec![sample(0.0, 0.0, 0.0, 0.0, t, 0.0)])]);
            BrushDriver::new(&f, G).unwrap().pose(0.0).orientation
        };
        let (a, b) = (
            q(Tilt::Xy { x: 30.0, y: 0.0 }),
            q(Tilt::AltitudeAzimuth {
                altitude: 60.0,
                azimuth: 0.0,
            }),
        );
        assert!(a.dot(b).abs() > 1.0 - 1e-15);
        // Twist 90° upright: local +x turns to canvas +y (counter-clockwise from above).
        let f = file(vec![stroke(
            None,
            vec![sample(0.0, 0.0, 0.0, 0.0, Tilt::UPRIGHT, 90.0)],
        )]);
        let p = BrushDriver::new(&f, G).unwrap().pose(0.0);
        assert!((p.orientation * DVec3::X - DVec3::Y).length() < 1e-15);
        assert!((p.orientation * DVec3::NEG_Z - DVec3::NEG_Z).length() < 1e-15);
    }

    #[test]
    fn twist_takes_the_short_way_round() {
        let up = Tilt::UPRIGHT;
        let f = file(vec![stroke(
            None,
            vec![
                sample(0.0, 0.0, 0.0, 0.5, up, 350.0),
                sample(1.0, 0.0, 0.0, 0.5, up, 10.0),
            ],
        )]);
        let d = BrushDriver::new(&f, G).unwrap();
        let x = d.pose(0.5).orientation * DVec3::X;
        // Halfway from 350° to 10° is 0°, not 180°.
        assert!((x - DVec3::X).length() < 1e-12, "{x}");
    }

    #[test]
    fn brushes_events_and_breakpoints_follow_the_timeline() {
        let f = two_strokes();
        let d = BrushDriver::new(&f, G).unwrap();
        assert_eq!(d.pose(0.59).active_brush, 0);
        assert_eq!(d.pose(0.6).active_brush, 1);
        assert_eq!(d.duration(), 0.7);
        let evs = d.events_between(0.55, 0.65);
        let actions: Vec<_> = evs.iter().map(|e| (e.time, e.event, e.action)).collect();
        use crate::stroke::Action;
        assert_eq!(
            actions,
            vec![
                (0.6, 2, Action::BrushChange { brush: 1 }),
                (0.6, 2, Action::StrokeStart { brush: 1 }),
            ]
        );
        assert_eq!(d.next_breakpoint(0.2), Some(0.25));
        assert_eq!(d.next_breakpoint(0.7), Some(0.75));
        assert_eq!(d.next_breakpoint(0.75), None);
        // Every sample time is a breakpoint.
        for t in [0.2, 0.25, 0.3, 0.6, 0.7] {
            assert_eq!(d.next_breakpoint(t - 1e-12), Some(t));
        }
    }

    #[test]
    fn a_stroke_starting_as_another_ends_jumps_to_it() {
        let up = Tilt::UPRIGHT;
        let f = file(vec![
            stroke(
                None,
                vec![
                    sample(0.0, 0.0, 0.0, 0.0, up, 0.0),
                    sample(0.1, 0.01, 0.0, 0.0, up, 0.0),
                ],
            ),
            stroke(None, vec![sample(0.1, 0.05, 0.0, 0.0, up, 0.0)]),
        ]);
        let d = BrushDriver::new(&f, G).unwrap();
        assert!((d.pose(0.1).position.x - 0.05).abs() < 1e-15);
        assert!((d.pose(0.1 - 1e-9).position.x - 0.01).abs() < 1e-9);
    }

    #[test]
    fn poses_are_deterministic_and_stateless() {
        let f = two_strokes();
        let a = BrushDriver::new(&f, G).unwrap();
        let b = BrushDriver::new(&f.clone(), G).unwrap();
        let times: Vec<f64> = (0..2000).map(|i| i as f64 * 0.0005 - 0.05).collect();
        let forward: Vec<HandlePose> = times.iter().map(|&t| a.pose(t)).collect();
        let backward: Vec<HandlePose> = times.iter().rev().map(|&t| b.pose(t)).collect();
        for (p, q) in forward.iter().zip(backward.iter().rev()) {
            assert_eq!(
                p.position.to_array().map(f64::to_bits),
                q.position.to_array().map(f64::to_bits)
            );
            assert_eq!(
                p.orientation.to_array().map(f64::to_bits),
                q.orientation.to_array().map(f64::to_bits)
            );
            assert_eq!(p, q);
        }
    }

    #[test]
    fn unreported_fields_take_defaults_and_no_strokes_hover() {
        let f = file(vec![Event::Stroke(Stroke {
            brush: None,
            reported: vec![],
            samples: vec![Sample {
                t: 0.0,
                x: 0.01,
                y: 0.02,
                pressure: None,
                tilt: None,
                twist: None,
            }],
        })]);
        let p = BrushDriver::new(&f, G).unwrap().pose(0.0);
        assert_eq!(p.pressure, DEFAULT_PRESSURE);
        assert!(
            (p.position - DVec3::new(0.01, 0.02, G.bristle_length - 0.5 * G.max_press_depth))
                .length()
                < 1e-15
        );
        assert!((p.orientation * DVec3::X - DVec3::X).length() < 1e-15);

        let idle = BrushDriver::new(&file(vec![]), G).unwrap().pose(1.0);
        assert!(
            (idle.position - DVec3::new(0.05, 0.025, G.bristle_length + G.lift_height)).length()
                < 1e-15
        );
        assert!(!idle.in_contact);
    }

    #[test]
    fn bad_geometry_and_files_are_refused() {
        let f = two_strokes();
        let mut g = G;
        g.max_press_depth = 0.03;
        let e = BrushDriver::new(&f, g).unwrap_err();
        assert_eq!(
            e.to_string(),
            "geometry of brush `b1`: max_press_depth: must be in [0, bristle_length) m, got 0.03"
        );
        let e = BrushDriver::with_geometries(&f, vec![G]).unwrap_err();
        assert_eq!(
            e,
            DriverError::GeometryCount {
                given: 1,
                brushes: 2
            }
        );
        let mut nob = file(vec![]);
        nob.brushes.clear();
        assert_eq!(
            BrushDriver::new(&nob, G).unwrap_err(),
            DriverError::NoBrushes
        );
        let mut bad = two_strokes();
        bad.canvas.width = -1.0;
        assert!(matches!(
            BrushDriver::new(&bad, G),
            Err(DriverError::File(_))
        ));
    }
}
