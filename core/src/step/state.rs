//! Small per-step records: contact state of a particle, stage timings.

use glam::DVec3;

/// How a particle touches the kinematic solids after the contact stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactState {
    /// Not in contact.
    Free,
    /// In contact and sliding: the normal velocity is the solid's; tangential motion is free.
    Sliding {
        /// Outward unit normal of the solid.
        normal: DVec3,
        /// The solid's velocity at the contact point.
        velocity: DVec3,
    },
    /// Static friction holds: the particle moves with the solid for the rest of the step
    /// (a Dirichlet value in the viscosity solve, fully filtered in the projection).
    Stuck {
        /// Outward unit normal of the solid.
        normal: DVec3,
        /// The solid's velocity at the contact point.
        velocity: DVec3,
    },
}

impl ContactState {
    /// The state with static friction let go: a stuck particle slides (keeping the solid's
    /// normal velocity); free and sliding ones are unchanged.
    pub fn released(self) -> ContactState {
        match self {
            ContactState::Stuck { normal, velocity } => ContactState::Sliding { normal, velocity },
            other => other,
        }
    }
}

/// Wall-clock seconds spent in each stage, in the order stages first ran.
#[derive(Clone, Debug, Default)]
pub struct StageTimes {
    /// (stage, seconds).
    pub entries: Vec<(&'static str, f64)>,
}

impl StageTimes {
    /// Adds time to a stage.
    pub fn add(&mut self, stage: &'static str, seconds: f64) {
        if let Some(e) = self.entries.iter_mut().find(|e| e.0 == stage) {
            e.1 += seconds;
        } else {
            self.entries.push((stage, seconds));
        }
    }

    /// Total seconds.
    pub fn total(&self) -> f64 {
        self.entries.iter().map(|e| e.1).sum()
    }
}
