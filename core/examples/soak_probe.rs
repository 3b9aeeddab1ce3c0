//! Diagnostic: runs the remesh soak for a given size and number of steps and prints the
//! report and the wall time per step (for profiling the remesher).
//! `cargo run --release -p furrow-core --example soak_probe -- CELLS STEPS`
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let cells: usize = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(33);
    let steps: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(20);
    let clock = std::time::Instant::now();
    let every: usize = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
    let run =
        furrow_core::verify::remesh_soak::run_soak_reporting(cells, steps, 2015, &mut |k, r| {
            if every > 0 && k % every == 0 {
                println!(
                    "step {k}: {:.1} s, mass error {:.1e}, worst dihedral {:.2}°, {:?}",
                    clock.elapsed().as_secs_f64(),
                    r.mass_error,
                    r.worst_dihedral_deg,
                    r.ops
                );
            }
        });
    let s = clock.elapsed().as_secs_f64();
    println!(
        "{} particles, {} steps, fault {:?}, drift {:.3e}, worst dihedral {:.2}, counts {:?}: {:.2} s ({:.3} s/step)",
        run.particles,
        run.steps,
        run.fault,
        run.volume_drift,
        run.worst_dihedral_deg,
        run.counts,
        s,
        s / steps as f64
    );
}
