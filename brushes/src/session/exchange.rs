//! Paint between the brush and the canvas, after each step (docs/brushes.md, "Paint on the
//! brush").
//!
//! A fiber **touches** when its lowest particle's surface is within [`TOUCH_GAP`] of the
//! canvas, or paint lies within that gap of its capsules (a paint particle stands for the
//! paint about it: half its meshing length scale around it, and a sheet or filament
//! particle's thickness above it). Over a step in which it touches and its lowest particle slides Δs along
//! the canvas:
//!
//! - it **lays down** the fraction `1 − exp(−(Δs/L_d + Δt/τ_d))` of the paint it holds
//!   (`deposit_length` L_d, `deposit_time` τ_d), at the canvas cell under that particle;
//! - in wet paint (sheets, filaments and droplets; not tets, whose ρW = m the mass taken
//!   would break) it **picks up** the share `(1 − V_f/(C/N))⁺ (1 − exp(−Δs/L_p))` of each
//!   paint particle touching it (capacity C shared by its N fibers, its own volume V_f,
//!   `pickup_length` L_p; at most [`MAX_PICKUP_FRACTION`] of a particle in one step): the
//!   film under a bristle splits between bristle and canvas, less as the bristle fills.
//!
//! What is laid down collects per cell of the canvas lattice at the paint spacing h, and goes
//! on the canvas as a sheet of that cell ([`CanvasPaint::Layer`]) once it is a film of
//! [`MIN_DEPOSIT_FILM`], or when the brush touches nothing any more. Placed paint lands on
//! the paint that is there ([`furrow_core::mesh::land_paint`]): on wet paint it joins it, on
//! bare canvas the cell's sheet is stitched to the cells beside it (their shared edges
//! coincide). Mass, volume and every pigment's mass are exact: paint on the brushes, paint
//! on its way down and paint on the canvas add up to what was placed and loaded.

use std::collections::BTreeMap;

use furrow_core::immersed::capsule_grid::CapsuleGrid;
use furrow_core::scene::build::ShapeAttributes;
use furrow_core::scene::canvas_paint::{CanvasPaint, add_canvas_paint};
use furrow_core::step::MAX_TAKEN_FRACTION;
use glam::DVec3;

use super::reservoir::Parcel;
use super::setup::{pigment_channel, pigment_channel_mut};
use super::{Session, SessionError};

/// Most of its mass a paint particle gives to the brush in one step.
pub const MAX_PICKUP_FRACTION: f64 = 0.2;
const _: () = assert!(MAX_PICKUP_FRACTION <= MAX_TAKEN_FRACTION);

/// Film thickness (m) a canvas cell's collected deposit must reach before it goes on the
/// canvas (everything collected goes down when the brush lifts).
pub const MIN_DEPOSIT_FILM: f64 = 2e-5;

/// Farthest (m) a paint particle's paint reaches from it, for the touch test.
const MAX_REACH: f64 = 2e-3;

/// Gap (m) within which a fiber's surface touches the canvas or the top of the paint (the
/// immersed coupling's band is wider: it spans the paint's resolution).
pub const TOUCH_GAP: f64 = 5e-5;

impl Session {
    /// The exchange of paint between the brush in the hand and the canvas after a step of
    /// `dt` (module docs).
    pub(super) fn exchange_paint(&mut self, dt: f64) -> Result<(), SessionError> {
        let (bi, brush) = (self.brush.0, &self.brush.1);
        let hold = brush.preset().paint.clone();
        let band = TOUCH_GAP;
        let fibers = brush.fibers();
        let nf = fibers.len();
        // Capsules fiber by fiber, and which fiber owns each.
        let mut capsules = Vec::new();
        let mut owner = Vec::new();
        for (f, fiber) in fibers.iter().enumerate() {
            let c = fiber.capsules();
            owner.extend(std::iter::repeat_n(f, c.len()));
            capsules.extend(c);
        }
        // Paint particles touching each fiber (nearest fiber only): a particle stands for
        // the paint about it, half its meshing length scale around it and, for a sheet or
        // filament particle, its thickness above it.
        let mut in_paint: Vec<Vec<usize>> = vec![Vec::new(); nf];
        if !capsules.is_empty() {
            let p = &self.sim.complex.particles;
            let around = |i: usize| (0.5 * p.length_scale[i] + p.thickness[i]).min(MAX_REACH);
            let widest = (0..p.len()).map(around).fold(0.0, f64::max);
            let grid = CapsuleGrid::new(&capsules, band + widest);
            let inc = &self.sim.topology().incidence;
            for (i, &x) in p.x.iter().enumerate() {
                // Tet particles give nothing: their ρW = m would break (as in the volume
                // diffusion); a brush drawing a glob out into sheets picks those up.
                if !inc.tets(i).is_empty() {
                    continue;
                }
                if let Some(ap) = grid.nearest(&capsules, x, band + widest) {
                    let c = &capsules[ap.capsule as usize];
                    if ap.distance - c.radius - around(i) <= band {
                        in_paint[owner[ap.capsule as usize]].push(i);
                    }
                }
            }
        }
        let spacing = self.supply.spacing;
        let res = &mut self.reservoirs[bi];
        let prev = &mut self.fiber_tips[bi];
        prev.resize(nf, None);
        let mut touching_any = false;
        let mut taken: Vec<(usize, f64)> = Vec::new();
        let (w, nm) = (self.supply.pigments.len(), self.sim.materials.len());
        for (f, fiber) in fibers.iter().enumerate() {
            let (k, low) = fiber
                .x
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.z.total_cmp(&b.1.z))
                .map(|(k, x)| (k, *x))
                .expect("a fiber has particles");
            let radius = fiber.segment_radius[k.min(fiber.segment_radius.len() - 1)];
            let on_canvas = low.z - radius <= band;
            let touching = on_canvas || !in_paint[f].is_empty();
            let slide = match (prev[f], touching) {
                (Some(p), true) => (low - p).truncate().length(),
                _ => 0.0,
            };
            prev[f] = touching.then_some(low);
            if !touching {
                continue;
            }
            touching_any = true;
            // Lay down.
            let parcel = &mut res.fibers[f];
            if parcel.mass > 0.0 {
                let frac = 1.0 - (-(slide / hold.deposit_length + dt / hold.deposit_time)).exp();
                let down = parcel.split(frac);
                if down.mass > 0.0 {
                    let cell = [
                        (low.x / spacing).floor() as i64,
                        (low.y / spacing).floor() as i64,
                    ];
                    self.deposits
                        .entry(cell)
                        .or_insert_with(|| Parcel::empty(w, nm))
                        .add(&down);
                }
            }
            // Pick up: the same share of every paint particle touching the fiber.
            let fill = res.fibers[f].volume / (hold.capacity / nf as f64);
            if fill < 1.0 && slide > 0.0 && !in_paint[f].is_empty() {
                let share = ((1.0 - fill) * (1.0 - (-slide / hold.pickup_length).exp()))
                    .min(MAX_PICKUP_FRACTION);
                let p = &self.sim.complex.particles;
                let ch = pigment_channel(p);
                let mut got = Parcel::empty(w, nm);
                for &i in &in_paint[f] {
                    let kg = share * p.mass[i];
                    if kg > 0.0 {
                        let conc = &ch.data[i * w..(i + 1) * w];
                        got.add(&Parcel::of(
                            kg,
                            p.density[i],
                            conc,
                            p.material[i] as usize,
                            nm,
                        ));
                        taken.push((i, kg));
                    }
                }
                self.brush_stats.picked_up_volume += got.volume;
                res.fibers[f].add(&got);
            }
        }
        if !taken.is_empty() {
            self.sim.take_material(&taken)?;
        }
        self.flush_deposits(!touching_any)
    }

    /// Puts the collected deposits on the canvas: the cells holding a film of at least
    /// [`MIN_DEPOSIT_FILM`], or every cell when `all`.
    pub fn flush_deposits(&mut self, all: bool) -> Result<(), SessionError> {
        let h = self.supply.spacing;
        let ready: Vec<[i64; 2]> = self
            .deposits
            .iter()
            .filter(|(_, p)| all || p.volume >= MIN_DEPOSIT_FILM * h * h)
            .map(|(k, _)| *k)
            .collect();
        if ready.is_empty() {
            return Ok(());
        }
        let cells: BTreeMap<[i64; 2], Parcel> = ready
            .iter()
            .map(|k| (*k, self.deposits.remove(k).expect("a listed cell")))
            .collect();
        let w = self.supply.pigments.len();
        let base = self.supply.base_dir.clone();
        let (file, time) = (self.name.clone(), self.sim.time);
        let (built, landing) = self.sim.add_material(|c| {
            for (key, parcel) in &cells {
                let (x0, y0) = (key[0] as f64 * h, key[1] as f64 * h);
                let shape = CanvasPaint::Layer {
                    min: [x0, y0],
                    max: [x0 + h, y0 + h],
                    thickness: parcel.volume / (h * h),
                    spacing: Some(h),
                };
                let attr = ShapeAttributes {
                    material: parcel.material() as u16,
                    density: parcel.density(),
                    velocity: DVec3::ZERO,
                    temperature: 0.0,
                    length_scale: h,
                };
                let range = add_canvas_paint(c, &shape, 0.0, attr, h, &base).map_err(|e| {
                    SessionError::Setup(format!(
                        "{file}: at t = {time} s, the brush's deposit in the canvas cell at \
                         ({x0}, {y0}) m: {e}"
                    ))
                })?;
                // Exactly the parcel's mass (the sheet's masses are ρλA/3 to rounding).
                let p = &mut c.particles;
                let built: f64 = range.clone().map(|i| p.mass[i]).sum();
                for i in range.clone() {
                    p.mass[i] *= parcel.mass / built;
                }
                let conc = parcel.concentrations();
                let ch = pigment_channel_mut(p);
                for i in range {
                    ch.data[i * w..(i + 1) * w].copy_from_slice(&conc);
                }
            }
            Ok::<(), SessionError>(())
        })?;
        built?;
        let bs = &mut self.brush_stats;
        for parcel in cells.values() {
            bs.laid_down_volume += parcel.volume;
        }
        bs.deposits += cells.len() as u64;
        bs.mixed_materials += landing.mixed_materials;
        Ok(())
    }
}
