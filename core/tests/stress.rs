//! Numerical stress test: film and drop scenes at CFL 1, 2, 5, 10 with viscosity ratios up
//! to 1e6 (μ0/μ∞ within a material, and between two materials in one body). Every run
//! must either finish with a finite state whose energy is bounded, or stop with an error
//! that names the step and the stage: never a panic, a NaN state or an energy blow-up.

use furrow_core::complex::{Complex, Domain};
use furrow_core::contact::{Solid, SolidShape};
use furrow_core::rheology::{Material, ViscosityLaw};
use furrow_core::scene::build::{self, ShapeAttributes};
use furrow_core::step::Simulation;
use furrow_core::verify::common;
use glam::DVec3;

const RHO: f64 = 1000.0;
const G: f64 = 9.81;

fn attr(material: u16, h: f64) -> ShapeAttributes {
    ShapeAttributes {
        material,
        density: RHO,
        velocity: DVec3::ZERO,
        temperature: 0.0,
        length_scale: h,
    }
}

fn canvas() -> Solid {
    Solid::new(
        "canvas",
        SolidShape::Plane {
            normal: DVec3::Z,
            offset: 0.0,
        },
    )
}

fn sticky(name: &str, law: ViscosityLaw) -> Material {
    let mut m = Material::new(name, RHO, law);
    m.friction = 1e6;
    m
}

fn thinning_1e6() -> ViscosityLaw {
    ViscosityLaw::CarreauYasuda {
        mu0: 50.0,
        mu_inf: 5e-5,
        lambda: 1.0,
        alpha: 2.0,
        n: 0.3,
    }
}

fn bingham_1e6() -> ViscosityLaw {
    ViscosityLaw::Bingham {
        mu0: 1e3,
        mu_inf: 1e-3,
        gamma_c: 0.5,
        q: 1.0,
        tau0: None,
    }
}

/// A periodic film on an incline (30°).
fn film(law: ViscosityLaw, cfl: f64) -> Simulation {
    let (h, nz) = (0.01, 6);
    let dx = h / nz as f64;
    let lx = 3.0 * dx;
    let mut c = Complex {
        domain: Domain {
            period: [lx, lx, 0.0],
        },
        ..Default::default()
    };
    build::add_tet_block(
        &mut c,
        DVec3::ZERO,
        DVec3::new(lx, lx, h),
        [3, 3, nz],
        [true, true, false],
        attr(0, dx),
        &|_| true,
    );
    let mut s = common::settings(0.05);
    let th = std::f64::consts::FRAC_PI_6;
    s.gravity = DVec3::new(G * th.sin(), 0.0, -G * th.cos());
    s.cfl = cfl;
    s.solver.relative_tolerance = 1e-8;
    s.contact.margin = 1e-6 * dx;
    s.contact.mu_ref = 1e-3;
    s.flip = 0.95;
    Simulation::new(c, vec![sticky("film", law)], vec![canvas()], s)
}

/// A dome of paint on the canvas; with `two`, the half x < 0 is a second material whose
/// viscosity is 1e6 times smaller.
fn drop(law: ViscosityLaw, two: bool, cfl: f64) -> Simulation {
    let mut c = Complex::default();
    build::add_tet_dome(&mut c, DVec3::ZERO, 0.01, 8, attr(0, 0.0025));
    let mut materials = vec![sticky("paint", law)];
    if two {
        materials.push(sticky("thin", ViscosityLaw::Newtonian { mu: 1e-2 }));
        for (m, x) in c.particles.material.iter_mut().zip(&c.particles.x) {
            if x.x < 0.0 {
                *m = 1;
            }
        }
    }
    let mut s = common::settings(0.02);
    s.gravity = DVec3::new(0.0, 0.0, -G);
    s.cfl = cfl;
    s.solver.relative_tolerance = 1e-8;
    s.contact.margin = 2.5e-6;
    s.contact.mu_ref = 1e-3;
    s.flip = 0.95;
    Simulation::new(c, materials, vec![canvas()], s)
}

/// Energy that may only decrease (up to explicit gravity's O(Δt²) gain): kinetic plus
/// potential, with potential counted from the work gravity did (periodic wraps make
/// positions unusable for it).
struct Ledger {
    start: f64,
    gravity_work: f64,
    slack: f64,
}

/// Runs `steps` steps; returns Ok(summary) or Err(message of the error that stopped it).
fn run(name: &str, mut sim: Simulation, steps: usize) -> Result<String, String> {
    let mass = sim.complex.particles.total_mass();
    let g = sim.settings.gravity;
    let mut ledger = Ledger {
        start: sim.complex.particles.kinetic_energy(),
        gravity_work: 0.0,
        slack: 0.0,
    };
    for _ in 0..steps {
        // Gravity's work over the step, from the momentum it sees (mass-weighted mean velocity).
        let p_before = sim.complex.particles.momentum();
        let dt = match sim.step(1.0) {
            Ok(dt) => dt,
            Err(e) => {
                let msg = e.to_string();
                assert!(
                    msg.contains("step ") && msg.contains("stage '"),
                    "{name}: error does not name the step and stage: {msg}"
                );
                return Err(msg);
            }
        };
        let p_after = sim.complex.particles.momentum();
        ledger.gravity_work += 0.5 * dt * g.dot(p_before + p_after);
        ledger.slack += mass * g.length_squared() * dt * dt;
        let p = &sim.complex.particles;
        for i in 0..p.len() {
            assert!(
                p.x[i].is_finite() && p.v[i].is_finite(),
                "{name}: non-finite state at particle {i} after step {} without an error",
                sim.step_index
            );
        }
        for t in 0..sim.complex.tets.len() {
            assert!(
                sim.complex.tet_signed_volume(t) > 0.0,
                "{name}: tet {t} inverted after step {} without an error",
                sim.step_index
            );
        }
        let ke = p.kinetic_energy();
        let bound = ledger.start
            + ledger.gravity_work
            + ledger.slack
            + 1e-3 * ledger.gravity_work.abs()
            + 1e-12;
        assert!(
            ke <= bound,
            "{name}: kinetic energy {ke:e} J exceeds the energy bound {bound:e} J after step {} (gravity work {:e} J)",
            sim.step_index,
            ledger.gravity_work
        );
    }
    Ok(format!(
        "{name}: {} steps to t = {:.4} s, KE {:.3e} J",
        sim.step_index,
        sim.time,
        sim.complex.particles.kinetic_energy()
    ))
}

#[test]
fn film_and_drop_at_high_cfl_and_viscosity_ratio() {
    let mut finished = 0;
    let mut stopped = Vec::new();
    for cfl in [1.0, 2.0, 5.0, 10.0] {
        let cases: Vec<(String, Simulation)> = vec![
            (
                format!("film thinning 1e6 cfl {cfl}"),
                film(thinning_1e6(), cfl),
            ),
            (
                format!("film bingham 1e6 cfl {cfl}"),
                film(bingham_1e6(), cfl),
            ),
            (
                format!("drop bingham 1e6 cfl {cfl}"),
                drop(bingham_1e6(), false, cfl),
            ),
            (
                format!("drop two materials 1e6 cfl {cfl}"),
                drop(ViscosityLaw::Newtonian { mu: 1e4 }, true, cfl),
            ),
        ];
        for (name, sim) in cases {
            match run(&name, sim, 40) {
                Ok(summary) => {
                    println!("finished  {summary}");
                    finished += 1;
                }
                Err(msg) => {
                    println!("stopped   {name}: {msg}");
                    stopped.push(name);
                }
            }
        }
    }
    println!(
        "{finished} finished, {} stopped with a named error",
        stopped.len()
    );
    // Not vacuous: the plastic (Bingham) bodies hold their shape at every CFL and must run
    // to the end; the runs that stop do so with a named error (checked in `run`).
    assert!(
        stopped.iter().all(|n| !n.contains("bingham")),
        "a Bingham run stopped: {stopped:?}"
    );
}
