//! When each event happens, which brush is in the hand, and what a `reload` repeats.
//!
//! Rules (times in seconds from the start of the file):
//!
//! * A cursor starts at t = 0; the brush in the hand is `brushes[0]`.
//! * `stroke`: its samples carry absolute times, never decreasing (a repeated time is a
//!   jump: the later sample holds from it); the first must be at or
//!   after the cursor. The stroke happens over [first sample, last sample]; the cursor moves
//!   to the last sample. A stroke naming a `brush` takes that brush in the hand at its first
//!   sample.
//! * `wait`: happens over [cursor, cursor + duration]; the cursor moves to its end.
//! * `place_paint`, `load_brush`, `brush_change`, `reload`: instantaneous, at the cursor.
//!   `load_brush` and `reload` act on the brush in the hand; `reload` repeats that brush's
//!   latest `load_brush` (it is an error if it has none).
//! * The file lasts until the final cursor ([`Timeline::duration`]).

use super::error::{StrokeError, num};
use super::model::{Event, StrokeFile};

/// What a [`TimedEvent`] does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// A `place_paint` event (its content is `file.events[event]`).
    PlacePaint,
    /// A `load_brush` event for `brushes[brush]`.
    LoadBrush {
        /// Index into `brushes`.
        brush: usize,
    },
    /// A `reload`: `brushes[brush]` is loaded again as by the `load_brush` at
    /// `file.events[load]`.
    Reload {
        /// Index into `brushes`.
        brush: usize,
        /// Index into `events` of the `load_brush` repeated.
        load: usize,
    },
    /// `brushes[brush]` is now in the hand (only when it differs from the one before; from a
    /// `brush_change` event or a stroke naming its brush).
    BrushChange {
        /// Index into `brushes`.
        brush: usize,
    },
    /// The stroke `file.events[event]` touches down (its first sample).
    StrokeStart {
        /// Index into `brushes` of the brush painting it.
        brush: usize,
    },
    /// The stroke `file.events[event]` lifts off (its last sample).
    StrokeEnd {
        /// Index into `brushes`.
        brush: usize,
    },
}

/// An action at a time, caused by `file.events[event]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimedEvent {
    /// When (s).
    pub time: f64,
    /// Index into `file.events` of the event it comes from.
    pub event: usize,
    /// What happens.
    pub action: Action,
}

/// A stroke's time span and brush.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeSpan {
    /// Index into `file.events`.
    pub event: usize,
    /// Index into `brushes`.
    pub brush: usize,
    /// First sample time (s).
    pub start: f64,
    /// Last sample time (s); equals `start` for a one-sample stroke.
    pub end: f64,
}

/// The resolved timeline of a file: actions in time order (ties in file order).
#[derive(Clone, Debug, PartialEq)]
pub struct Timeline {
    entries: Vec<TimedEvent>,
    strokes: Vec<StrokeSpan>,
    /// (time, brush) of every [`Action::BrushChange`], in order.
    changes: Vec<(f64, usize)>,
    has_brushes: bool,
    duration: f64,
}

impl Timeline {
    /// Resolves `file`'s timeline, checking time order, brush ids and reloads. Assumes the
    /// static checks passed (finite times).
    pub(crate) fn build(file: &StrokeFile) -> Result<Timeline, StrokeError> {
        let mut entries = Vec::new();
        let mut strokes = Vec::new();
        let mut cursor = 0.0_f64;
        // Index of the event that set the cursor (for messages), if any.
        let mut cursor_from: Option<usize> = None;
        let mut brush: Option<usize> = if file.brushes.is_empty() {
            None
        } else {
            Some(0)
        };
        let mut last_load: Vec<Option<usize>> = vec![None; file.brushes.len()];

        for (i, e) in file.events.iter().enumerate() {
            let at = |action| TimedEvent {
                time: cursor,
                event: i,
                action,
            };
            let here = |path: &str, message: String| {
                StrokeError::new(path, message).under(&format!("events[{i}]"))
            };
            let need_brush = |brush: Option<usize>| {
                brush.ok_or_else(|| {
                    here(
                        "",
                        format!(
                            "a {} event needs a brush, but `brushes` is empty",
                            e.type_name()
                        ),
                    )
                })
            };
            match e {
                Event::PlacePaint(_) => entries.push(at(Action::PlacePaint)),
                Event::LoadBrush(_) => {
                    let b = need_brush(brush)?;
                    last_load[b] = Some(i);
                    entries.push(at(Action::LoadBrush { brush: b }));
                }
                Event::Reload => {
                    let b = need_brush(brush)?;
                    let load = last_load[b].ok_or_else(|| {
                        here(
                            "",
                            format!(
                                "reload: brush `{}` has no earlier load_brush to repeat",
                                file.brushes[b].id
                            ),
                        )
                    })?;
                    entries.push(at(Action::Reload { brush: b, load }));
                }
                Event::BrushChange(c) => {
                    need_brush(brush)?;
                    let b = brush_index(file, &c.brush).map_err(|m| here("brush", m))?;
                    if brush != Some(b) {
                        entries.push(at(Action::BrushChange { brush: b }));
                    }
                    brush = Some(b);
                }
                Event::Wait(w) => {
                    cursor += w.duration;
                    cursor_from = Some(i);
                }
                Event::Stroke(s) => {
                    let mut b = need_brush(brush)?;
                    if let Some(id) = &s.brush {
                        b = brush_index(file, id).map_err(|m| here("brush", m))?;
                    }
                    let Some(first) = s.samples.first() else {
                        return Err(here("samples", "a stroke needs at least one sample".into()));
                    };
                    if first.t < cursor {
                        let before = match cursor_from {
                            Some(j) => format!(
                                "events[{j}] ({}) ends at {} s",
                                file.events[j].type_name(),
                                num(cursor)
                            ),
                            None => format!("the file starts at {} s", num(cursor)),
                        };
                        return Err(here(
                            "samples[0].t",
                            format!("time goes backwards ({} s, but {before})", num(first.t)),
                        ));
                    }
                    for k in 1..s.samples.len() {
                        let (t0, t1) = (s.samples[k - 1].t, s.samples[k].t);
                        if t1 < t0 {
                            return Err(here(
                                &format!("samples[{k}].t"),
                                format!(
                                    "time goes backwards ({} s after {} s at samples[{}])",
                                    num(t1),
                                    num(t0),
                                    k - 1
                                ),
                            ));
                        }
                    }
                    let end = s.samples[s.samples.len() - 1].t;
                    if brush != Some(b) {
                        entries.push(TimedEvent {
                            time: first.t,
                            event: i,
                            action: Action::BrushChange { brush: b },
                        });
                    }
                    brush = Some(b);
                    entries.push(TimedEvent {
                        time: first.t,
                        event: i,
                        action: Action::StrokeStart { brush: b },
                    });
                    entries.push(TimedEvent {
                        time: end,
                        event: i,
                        action: Action::StrokeEnd { brush: b },
                    });
                    strokes.push(StrokeSpan {
                        event: i,
                        brush: b,
                        start: first.t,
                        end,
                    });
                    cursor = end;
                    cursor_from = Some(i);
                }
            }
        }
        let changes = entries
            .iter()
            .filter_map(|e| match e.action {
                Action::BrushChange { brush } => Some((e.time, brush)),
                _ => None,
            })
            .collect();
        Ok(Timeline {
            entries,
            strokes,
            changes,
            has_brushes: !file.brushes.is_empty(),
            duration: cursor,
        })
    }

    /// Every action, in time order (ties in file order).
    pub fn entries(&self) -> &[TimedEvent] {
        &self.entries
    }

    /// The actions with `t0 ≤ time < t1`, in order. A replay stepping over [tₙ, tₙ₊₁)
    /// applies `between(tₙ, tₙ₊₁)` before the step; `between(t, f64::INFINITY)` gives the
    /// rest.
    pub fn between(&self, t0: f64, t1: f64) -> &[TimedEvent] {
        let a = self.entries.partition_point(|e| e.time < t0);
        let b = self.entries.partition_point(|e| e.time < t1).max(a);
        &self.entries[a..b]
    }

    /// The strokes in order.
    pub fn strokes(&self) -> &[StrokeSpan] {
        &self.strokes
    }

    /// End of the last event (s): the final cursor; 0 for a file without strokes or waits.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Index into `brushes` of the brush in the hand at time `t` (a change at time τ counts
    /// from τ on); `None` when the file has no brushes.
    pub fn brush_at(&self, t: f64) -> Option<usize> {
        if !self.has_brushes {
            return None;
        }
        let upto = self.changes.partition_point(|c| c.0 <= t);
        Some(upto.checked_sub(1).map_or(0, |k| self.changes[k].1))
    }
}

/// Index of brush `id`, or a message listing the known ids.
fn brush_index(file: &StrokeFile, id: &str) -> Result<usize, String> {
    file.brush_index(id).ok_or_else(|| {
        let ids: Vec<&str> = file.brushes.iter().map(|b| b.id.as_str()).collect();
        format!(
            "unknown brush `{id}`; the file's brushes are {}",
            ids.join(", ")
        )
    })
}

/// The final cursor of `events` by the rules above, for any file, valid or not.
pub(crate) fn duration(events: &[Event]) -> f64 {
    events.iter().fold(0.0_f64, |cursor, e| match e {
        Event::Wait(w) => cursor + w.duration,
        Event::Stroke(s) => s.samples.last().map_or(cursor, |p| cursor.max(p.t)),
        _ => cursor,
    })
}
