//! How a particle touches the kinematic solids after the contact pass, and the filter the
//! projection and the viscosity solve apply to its velocity.

use glam::{DMat3, DVec3};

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
        /// A second solid touched along a normal not parallel to `normal` (normal, velocity):
        /// a particle on the edge where two solids meet (two symmetry planes) slides only
        /// along that edge.
        second: Option<(DVec3, DVec3)>,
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
            ContactState::Stuck { normal, velocity } => ContactState::Sliding {
                normal,
                velocity,
                second: None,
            },
            other => other,
        }
    }

    /// The projection's contact filter (paper §7; docs/method.md §2): `v` with its normal velocity
    /// relative to each touched solid replaced by the solid's, and the projector onto the
    /// directions left free (identity when free, zero when stuck). Two normals are
    /// orthogonalised (Gram–Schmidt), so each constraint n_k · v = n_k · v_solid,k holds
    /// exactly afterwards.
    ///
    /// ```
    /// use furrow_core::contact::ContactState;
    /// use glam::DVec3;
    /// let edge = ContactState::Sliding {
    ///     normal: DVec3::X,
    ///     velocity: DVec3::ZERO,
    ///     second: Some((DVec3::Y, DVec3::ZERO)),
    /// };
    /// let (v, p) = edge.filter(DVec3::new(1.0, -2.0, 3.0));
    /// assert_eq!(v, DVec3::new(0.0, 0.0, 3.0));
    /// assert_eq!(p * DVec3::ONE, DVec3::Z);
    /// ```
    pub fn filter(self, v: DVec3) -> (DVec3, DMat3) {
        match self {
            ContactState::Free => (v, DMat3::IDENTITY),
            ContactState::Stuck { velocity, .. } => (velocity, DMat3::ZERO),
            ContactState::Sliding {
                normal,
                velocity,
                second,
            } => {
                let outer = |a: DVec3| DMat3::from_cols(a * a.x, a * a.y, a * a.z);
                let mut v = v - (v - velocity).dot(normal) * normal;
                let mut free = DMat3::IDENTITY - outer(normal);
                if let Some((n2, v2)) = second {
                    let along = n2 - n2.dot(normal) * normal;
                    let beta = along.length();
                    if beta > 0.0 {
                        // n₂ = α n + β e: the constraint n₂ · v = n₂ · v₂ with n · v fixed
                        // sets e · v.
                        let e = along / beta;
                        let target = (n2.dot(v2) - n2.dot(normal) * normal.dot(velocity)) / beta;
                        v -= (v.dot(e) - target) * e;
                        free -= outer(e);
                    }
                }
                (v, free)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filter_holds_two_oblique_walls_and_their_motion() {
        // Walls at 60° to each other, both moving: afterwards each constraint
        // n_k · v = n_k · v_k holds, and the velocity along their edge is untouched.
        let n1 = DVec3::X;
        let n2 = DVec3::new(0.5, 0.75f64.sqrt(), 0.0);
        let (v1, v2) = (DVec3::new(0.3, -0.1, 0.2), DVec3::new(-0.2, 0.4, 0.0));
        let state = ContactState::Sliding {
            normal: n1,
            velocity: v1,
            second: Some((n2, v2)),
        };
        let v = DVec3::new(1.0, -2.0, 3.0);
        let (f, free) = state.filter(v);
        assert!((f.dot(n1) - v1.dot(n1)).abs() < 1e-15);
        assert!((f.dot(n2) - v2.dot(n2)).abs() < 1e-15);
        assert_eq!(f.z, 3.0);
        assert!((free * DVec3::Z - DVec3::Z).length() < 1e-15);
        assert!((free * n1).length() < 1e-15 && (free * n2).length() < 1e-15);
    }
}
