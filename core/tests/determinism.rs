//! The same scene run inside rayon pools of one and two threads gives bit-identical
//! positions and velocities (every reduction in furrow-core is ordered, so the thread count
//! must not change a single bit).

use furrow_core::scene::Scene;

const DEMO: &str = include_str!("../../assets/scenes/demo.toml");

/// Runs `scene` for `steps` steps in a pool of `threads` threads and returns the bits of every
/// position and velocity component and of every step size.
fn run(scene: &str, steps: usize, threads: usize) -> (Vec<u64>, Vec<u64>, Vec<u64>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        assert_eq!(rayon::current_num_threads(), threads);
        let mut scene = Scene::parse(scene, "demo.toml").expect("scene parses");
        let mut sim = scene.build().expect("scene builds");
        let mut dts = Vec::with_capacity(steps);
        for _ in 0..steps {
            let dt = sim.step(f64::INFINITY).expect("step succeeds");
            dts.push(dt.to_bits());
        }
        let p = &sim.complex.particles;
        let x: Vec<u64> =
            p.x.iter()
                .flat_map(|x| x.to_array().map(f64::to_bits))
                .collect();
        let v: Vec<u64> =
            p.v.iter()
                .flat_map(|v| v.to_array().map(f64::to_bits))
                .collect();
        (x, v, dts)
    })
}

fn compare(scene: &str, steps: usize) -> usize {
    let (x1, v1, dt1) = run(scene, steps, 1);
    let (x2, v2, dt2) = run(scene, steps, 2);
    assert_eq!(dt1, dt2, "step sizes differ between 1 and 2 threads");
    assert_eq!(x1.len(), x2.len());
    let dx = x1.iter().zip(&x2).filter(|(a, b)| a != b).count();
    let dv = v1.iter().zip(&v2).filter(|(a, b)| a != b).count();
    assert!(
        dx == 0 && dv == 0,
        "{dx} of {} position and {dv} of {} velocity components differ between 1 and 2 threads",
        x1.len(),
        v1.len()
    );
    // The run did something: the glob moved under gravity.
    assert!(v1.iter().any(|&b| f64::from_bits(b) != 0.0));
    x1.len() / 3
}

/// The demo scene as shipped, 20 steps.
#[test]
fn demo_scene_is_bit_identical_on_one_and_two_threads() {
    compare(DEMO, 20);
}

/// The demo scene has 711 DOFs, fewer than one `REDUCTION_CHUNK` (4096), so every parallel
/// kernel runs as a single task there. The same scene refined to 24 cells (over 4096 DOFs)
/// makes the matrix-vector products and the ordered reductions split into several chunks.
#[test]
fn refined_demo_scene_is_bit_identical_on_one_and_two_threads() {
    let refined = DEMO.replace("cells = 12 ", "cells = 24 ");
    assert_ne!(refined, DEMO, "the demo scene's `cells = 12` line moved");
    let n = compare(&refined, 2);
    assert!(
        n > furrow_core::solve::REDUCTION_CHUNK,
        "only {n} particles: the refined scene no longer spans two reduction chunks"
    );
}

/// The demo with remeshing on, 40 steps (splits and collapses happen in these steps): the
/// remesher is serial and ordered, so the bits still do not depend on the thread count.
#[test]
fn remeshed_demo_is_bit_identical_on_one_and_two_threads() {
    let scene = DEMO.replace("[[solids]]", "[remesh]\n\n[[solids]]");
    let n = compare(&scene, 40);
    let plain = Scene::parse(DEMO, "demo.toml")
        .unwrap()
        .build()
        .unwrap()
        .complex
        .particles
        .len();
    assert!(n > plain, "remeshing added no particles ({n} vs {plain})");
}
