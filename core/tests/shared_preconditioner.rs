//! A preconditioner built for one matrix, reused for another of the same pattern (the lagged
//! preconditioner of `Settings::preconditioner_reuse`), still gives the exact solve; a
//! matrix of another pattern gets a fresh one.

use furrow_core::solve::{
    PcgSolver, PreconditionerKind, SolveSettings, SymmetricCsr, grid_laplacian_3d,
};

fn residual(a: &SymmetricCsr, x: &[f64], b: &[f64]) -> f64 {
    let mut ax = vec![0.0; x.len()];
    a.matvec(x, &mut ax);
    let r: f64 = ax
        .iter()
        .zip(b)
        .map(|(p, q)| (p - q).powi(2))
        .sum::<f64>()
        .sqrt();
    r / b.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[test]
fn reused_preconditioner_solves_a_drifted_matrix_exactly() {
    let settings = SolveSettings {
        relative_tolerance: 1e-10,
        preconditioner: PreconditionerKind::IncompleteCholesky,
        ..SolveSettings::default()
    };
    let a0 = grid_laplacian_3d(12, 12, 12, 0.1);
    // Same pattern, values drifted: a larger shift on the diagonal.
    let a1 = grid_laplacian_3d(12, 12, 12, 0.5);
    let shared = PcgSolver::new(&a0, settings).expect("builds").share();
    assert!(shared.matches(&a1));
    let b: Vec<f64> = (0..a1.n())
        .map(|i| ((i * 7919) % 13) as f64 - 6.0)
        .collect();
    let mut x_lagged = vec![0.0; a1.n()];
    let lagged = PcgSolver::with_shared(&a1, settings, &shared).expect("reuses");
    let r_lagged = lagged.solve(&b, &mut x_lagged).expect("converges");
    let mut x_fresh = vec![0.0; a1.n()];
    let r_fresh = PcgSolver::new(&a1, settings)
        .unwrap()
        .solve(&b, &mut x_fresh)
        .unwrap();
    assert!(residual(&a1, &x_lagged, &b) <= 1e-10 * 1.0001);
    let diff: f64 = x_lagged
        .iter()
        .zip(&x_fresh)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    let scale = x_fresh.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(
        diff <= 1e-8 * scale,
        "lagged and fresh solutions differ by {diff:e}"
    );
    println!(
        "iterations: fresh {}, lagged {}",
        r_fresh.iterations, r_lagged.iterations
    );
    // Another pattern: the shared preconditioner does not match and a fresh one is built.
    let other = grid_laplacian_3d(10, 12, 12, 0.1);
    assert!(!shared.matches(&other));
    let b2 = vec![1.0; other.n()];
    let mut x2 = vec![0.0; other.n()];
    PcgSolver::with_shared(&other, settings, &shared)
        .expect("falls back to a fresh build")
        .solve(&b2, &mut x2)
        .expect("converges");
    assert!(residual(&other, &x2, &b2) <= 1e-10 * 1.0001);
}
