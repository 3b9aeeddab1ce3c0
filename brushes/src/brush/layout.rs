//! Where the fibers are rooted on the ferrule face, per ferrule shape.
//!
//! Brush-local frame: the ferrule face is the plane z = 0 through the ferrule point, and
//! local −z points toward the tips. Roots are laid out deterministically (a sunflower
//! spiral for round and elliptical ferrules, a centred grid for rectangular ones), then
//! optionally jittered by a seeded generator, so the same preset and seed always give the
//! same brush. Every root lies inside the ferrule shape.

use std::f64::consts::PI;

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// Ferrule shape and size (m; angles in rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase", deny_unknown_fields)]
pub enum Layout {
    /// Round brush: roots fill a disk.
    Round {
        /// Disk radius (m).
        radius: f64,
    },
    /// Flat (bright) brush: roots fill a width × thickness rectangle (width along local x).
    Flat {
        /// Width along local x (m).
        width: f64,
        /// Thickness along local y (m).
        thickness: f64,
    },
    /// Filbert: roots fill an ellipse, and fibers are shortened toward the sides so the
    /// tips form a rounded (elliptical) outline: L(x) = L (1 − q (1 − √(1 − (2x/w)²))).
    Filbert {
        /// Width along local x (m).
        width: f64,
        /// Thickness along local y (m).
        thickness: f64,
        /// Shortening q of the outermost fibers as a fraction of the length, in [0, 1).
        tip_rounding: f64,
    },
    /// Fan: a thin row of roots across the width, each fiber tilted about local y by an angle
    /// growing linearly from −splay/2 at one side to +splay/2 at the other, so the tips
    /// spread on an arc.
    Fan {
        /// Width along local x (m).
        width: f64,
        /// Thickness along local y (m).
        thickness: f64,
        /// Full splay angle (rad), in [0, π).
        splay: f64,
    },
}

/// One fiber's root in the brush-local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    /// Root point on the ferrule face (local m, z = 0).
    pub position: DVec3,
    /// Unit direction from the root toward the tip (local; −z unless splayed).
    pub direction: DVec3,
    /// Fraction of the preset length this fiber has (1 except for the filbert).
    pub length_factor: f64,
}

impl Layout {
    /// Whether the local point p (its x, y) lies inside the ferrule shape (boundary included).
    pub fn contains(&self, p: DVec3) -> bool {
        match *self {
            Layout::Round { radius } => p.x * p.x + p.y * p.y <= radius * radius,
            Layout::Flat { width, thickness }
            | Layout::Fan {
                width, thickness, ..
            } => p.x.abs() <= 0.5 * width && p.y.abs() <= 0.5 * thickness,
            Layout::Filbert {
                width, thickness, ..
            } => (2.0 * p.x / width).powi(2) + (2.0 * p.y / thickness).powi(2) <= 1.0,
        }
    }

    /// Area of the ferrule face (m²).
    pub fn area(&self) -> f64 {
        match *self {
            Layout::Round { radius } => PI * radius * radius,
            Layout::Flat { width, thickness }
            | Layout::Fan {
                width, thickness, ..
            } => width * thickness,
            Layout::Filbert {
                width, thickness, ..
            } => PI * 0.25 * width * thickness,
        }
    }

    /// The roots of `count` fibers; `jitter` moves each by up to ± jitter/2 of the mean
    /// spacing √(area/count) per axis, never outside the shape, and `tilt` turns each
    /// fiber's direction by up to `tilt` rad about a random axis in the face plane (real
    /// bristles are never parallel; a perfectly aligned bundle pressed straight down would
    /// only compress, never buckle). Both are seeded by `seed`.
    pub fn roots(&self, count: usize, jitter: f64, tilt: f64, seed: u64) -> Vec<Root> {
        let points = match *self {
            Layout::Round { radius } => sunflower(count, radius, radius),
            Layout::Filbert {
                width, thickness, ..
            } => sunflower(count, 0.5 * width, 0.5 * thickness),
            Layout::Flat { width, thickness }
            | Layout::Fan {
                width, thickness, ..
            } => grid(count, width, thickness),
        };
        let spacing = (self.area() / count.max(1) as f64).sqrt();
        let mut rng = SplitMix64(seed);
        points
            .into_iter()
            .map(|p| {
                let dx = (rng.unit() - 0.5) * jitter * spacing;
                let dy = (rng.unit() - 0.5) * jitter * spacing;
                let q = p + DVec3::new(dx, dy, 0.0);
                let position = if self.contains(q) { q } else { p };
                let azimuth = 2.0 * PI * rng.unit();
                let turn = DQuat::from_axis_angle(
                    DVec3::new(azimuth.cos(), azimuth.sin(), 0.0),
                    tilt * rng.unit(),
                );
                let root = self.root_at(position);
                Root {
                    direction: (turn * root.direction).normalize(),
                    ..root
                }
            })
            .collect()
    }

    fn root_at(&self, position: DVec3) -> Root {
        let (direction, length_factor) = match *self {
            Layout::Round { .. } | Layout::Flat { .. } => (DVec3::NEG_Z, 1.0),
            Layout::Filbert {
                width,
                tip_rounding,
                ..
            } => {
                let u = (2.0 * position.x / width).clamp(-1.0, 1.0);
                (
                    DVec3::NEG_Z,
                    1.0 - tip_rounding * (1.0 - (1.0 - u * u).sqrt()),
                )
            }
            Layout::Fan { width, splay, .. } => {
                let phi = 0.5 * splay * (2.0 * position.x / width).clamp(-1.0, 1.0);
                (DVec3::new(phi.sin(), 0.0, -phi.cos()), 1.0)
            }
        };
        Root {
            position,
            direction,
            length_factor,
        }
    }
}

/// `n` points of a sunflower (Vogel) spiral filling the ellipse with semi-axes (a, b):
/// r_k = √((k + ½)/n), angle k·golden angle, all strictly inside.
fn sunflower(n: usize, a: f64, b: f64) -> Vec<DVec3> {
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let r = ((k as f64 + 0.5) / n as f64).sqrt();
            let t = k as f64 * golden;
            DVec3::new(a * r * t.cos(), b * r * t.sin(), 0.0)
        })
        .collect()
}

/// `n` cell centres of a grid over the w × t rectangle with about square cells; a partial
/// last row is spread over the full width.
fn grid(n: usize, w: f64, t: f64) -> Vec<DVec3> {
    let cols = ((n as f64 * w / t).sqrt().round() as usize).clamp(1, n.max(1));
    let rows = n.div_ceil(cols);
    let mut out = Vec::with_capacity(n);
    for r in 0..rows {
        let in_row = cols.min(n - out.len());
        let y = -0.5 * t + (r as f64 + 0.5) * t / rows as f64;
        for c in 0..in_row {
            let x = -0.5 * w + (c as f64 + 0.5) * w / in_row as f64;
            out.push(DVec3::new(x, y, 0.0));
        }
    }
    out
}

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny seeded generator, enough for root jitter.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHAPES: [Layout; 4] = [
        Layout::Round { radius: 0.003 },
        Layout::Flat {
            width: 0.012,
            thickness: 0.002,
        },
        Layout::Filbert {
            width: 0.01,
            thickness: 0.003,
            tip_rounding: 0.3,
        },
        Layout::Fan {
            width: 0.03,
            thickness: 0.001,
            splay: 1.0,
        },
    ];

    #[test]
    fn layouts_give_the_count_inside_the_shape() {
        for shape in SHAPES {
            for n in [1, 7, 40, 97, 150] {
                for jitter in [0.0, 0.5] {
                    let roots = shape.roots(n, jitter, 0.05, 11);
                    assert_eq!(roots.len(), n, "{shape:?}");
                    for r in &roots {
                        assert!(shape.contains(r.position), "{shape:?}: {:?}", r.position);
                        assert_eq!(r.position.z, 0.0);
                        assert!((r.direction.length() - 1.0).abs() < 1e-15);
                        assert!(r.direction.z < 0.0);
                        assert!(r.length_factor > 0.0 && r.length_factor <= 1.0);
                    }
                }
            }
        }
    }

    #[test]
    fn layouts_are_deterministic_and_seeded() {
        let s = SHAPES[0];
        assert_eq!(s.roots(50, 0.5, 0.05, 3), s.roots(50, 0.5, 0.05, 3));
        assert_ne!(s.roots(50, 0.5, 0.05, 3), s.roots(50, 0.5, 0.05, 4));
        let tilted = s.roots(50, 0.0, 0.05, 3);
        assert!(
            tilted
                .iter()
                .all(|r| r.direction.angle_between(DVec3::NEG_Z) <= 0.05 + 1e-12)
        );
        assert!(
            tilted
                .iter()
                .any(|r| r.direction.angle_between(DVec3::NEG_Z) > 0.01)
        );
        // No two roots coincide.
        let r = SHAPES[1].roots(60, 0.0, 0.0, 0);
        for i in 0..r.len() {
            for j in 0..i {
                assert!((r[i].position - r[j].position).length() > 1e-6);
            }
        }
    }

    #[test]
    fn fan_splays_and_filbert_rounds() {
        let fan = SHAPES[3].roots(30, 0.0, 0.0, 0);
        let max_tilt = fan
            .iter()
            .map(|r| r.direction.x.asin().abs())
            .fold(0.0, f64::max);
        assert!(max_tilt > 0.4 && max_tilt <= 0.5 + 1e-12, "{max_tilt}");
        let fil = SHAPES[2].roots(80, 0.0, 0.0, 0);
        let shortest = fil.iter().map(|r| r.length_factor).fold(1.0, f64::min);
        assert!((0.7..0.9).contains(&shortest), "{shortest}");
    }
}
