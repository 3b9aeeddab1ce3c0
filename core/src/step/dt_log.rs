//! Which rule bound each step, and the distribution of Δt over a run.
//!
//! A step's Δt is the smallest of several limits: the paint's CFL condition, its inversion
//! guard (with remeshing), `max_dt`, and, in a painting session, the brush fibers' CFL
//! condition, the next event of the timeline or the end of the run; a fixed step replaces
//! them all. [`DtLog`] records every step with the rule that bound it, so a run that
//! slows down says why (`stats.jsonl`'s `dt` object, `furrow replay --stats`).

use std::collections::BTreeMap;

use serde::Serialize;

/// The rule that set a step's Δt.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DtRule {
    /// The paint's CFL condition, `cfl · h_min / max |v|`.
    PaintCfl,
    /// The inversion guard: an element's vertices may not travel more than
    /// [`INVERSION_GUARD`](super::INVERSION_GUARD) of its smallest altitude relative to
    /// each other.
    InversionGuard,
    /// The brush fibers' CFL condition.
    FiberCfl,
    /// The largest step allowed (`max_dt`).
    MaxDt,
    /// The next event of a painting session's timeline (a stroke starts or ends, paint is
    /// placed, a brush is loaded or changed).
    Event,
    /// The end of the run or of the frame the caller asked for.
    End,
    /// A fixed step given by the file.
    Fixed,
}

impl DtRule {
    /// The rule's name, as written in statistics.
    pub fn name(self) -> &'static str {
        match self {
            DtRule::PaintCfl => "paint_cfl",
            DtRule::InversionGuard => "inversion_guard",
            DtRule::FiberCfl => "fiber_cfl",
            DtRule::MaxDt => "max_dt",
            DtRule::Event => "event",
            DtRule::End => "end",
            DtRule::Fixed => "fixed",
        }
    }
}

/// A limit on the next step: a Δt and the rule it comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtBound {
    /// The largest Δt (s) this rule allows.
    pub dt: f64,
    /// The rule.
    pub rule: DtRule,
}

impl DtBound {
    /// A bound of `dt` seconds from `rule`.
    pub fn new(dt: f64, rule: DtRule) -> DtBound {
        DtBound { dt, rule }
    }

    /// The tighter of two bounds (`self` on a tie). A NaN Δt is the tightest of all, so
    /// that it reaches the check that stops the run instead of being skipped by `min`.
    pub fn min(self, other: DtBound) -> DtBound {
        if other.dt < self.dt || (other.dt.is_nan() && !self.dt.is_nan()) {
            other
        } else {
            self
        }
    }
}

/// One step as logged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoggedStep {
    /// Δt (s).
    pub dt: f64,
    /// The rule that bound it.
    pub rule: DtRule,
    /// Whether a brush touched paint in this step.
    pub contact: bool,
}

/// Every step of a run: its Δt, the rule that bound it and whether a brush touched paint.
#[derive(Clone, Debug, Default)]
pub struct DtLog {
    /// The steps, in order.
    pub steps: Vec<LoggedStep>,
}

/// The distribution of Δt over a run, as written in statistics.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct DtSummary {
    /// Steps logged.
    pub steps: usize,
    /// Smallest Δt (s); 0 when no step was taken.
    pub min: f64,
    /// 10th percentile of Δt (s).
    pub p10: f64,
    /// Median Δt (s).
    pub median: f64,
    /// 90th percentile of Δt (s).
    pub p90: f64,
    /// Largest Δt (s).
    pub max: f64,
    /// Median Δt of the steps in which a brush touched paint (s); `None` without such steps.
    pub median_contact: Option<f64>,
    /// Median Δt of the other steps (s); `None` without such steps.
    pub median_free: Option<f64>,
    /// Steps per binding rule (only rules that bound a step).
    pub by_rule: BTreeMap<&'static str, usize>,
}

impl DtSummary {
    /// The steps per binding rule as text: `"max_dt 334, paint_cfl 24"`.
    pub fn by_rule_text(&self) -> String {
        self.by_rule
            .iter()
            .map(|(r, n)| format!("{r} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The `q`-quantile (0 ≤ q ≤ 1) of sorted values, nearest rank; 0 for none.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let k = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[k]
}

fn median_of(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(quantile(&v, 0.5))
}

impl DtLog {
    /// Logs one step.
    pub fn push(&mut self, dt: f64, rule: DtRule, contact: bool) {
        self.steps.push(LoggedStep { dt, rule, contact });
    }

    /// The distribution of all steps logged so far.
    ///
    /// ```
    /// use furrow_core::step::dt_log::{DtLog, DtRule};
    /// let mut log = DtLog::default();
    /// log.push(1e-3, DtRule::MaxDt, false);
    /// log.push(4e-4, DtRule::FiberCfl, true);
    /// log.push(2e-4, DtRule::FiberCfl, true);
    /// let s = log.summary();
    /// assert_eq!((s.min, s.median, s.max), (2e-4, 4e-4, 1e-3));
    /// assert_eq!(s.median_free, Some(1e-3));
    /// assert_eq!(s.by_rule["fiber_cfl"], 2);
    /// ```
    pub fn summary(&self) -> DtSummary {
        let mut all: Vec<f64> = self.steps.iter().map(|s| s.dt).collect();
        all.sort_by(f64::total_cmp);
        let mut by_rule = BTreeMap::new();
        for s in &self.steps {
            *by_rule.entry(s.rule.name()).or_insert(0) += 1;
        }
        let part = |contact: bool| {
            median_of(
                self.steps
                    .iter()
                    .filter(|s| s.contact == contact)
                    .map(|s| s.dt)
                    .collect(),
            )
        };
        DtSummary {
            steps: all.len(),
            min: all.first().copied().unwrap_or(0.0),
            p10: quantile(&all, 0.1),
            median: quantile(&all, 0.5),
            p90: quantile(&all, 0.9),
            max: all.last().copied().unwrap_or(0.0),
            median_contact: part(true),
            median_free: part(false),
            by_rule,
        }
    }
}
