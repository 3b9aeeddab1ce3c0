//! Unit tests of the solver module: required behaviour (assembly, accuracy
//! against the direct solver, warm start, non-convergence, determinism,
//! symbolic reuse, IC(0) vs Jacobi). Run with `cargo test --release`.

use super::*;

pub(super) const KINDS: [PreconditionerKind; 3] = [
    PreconditionerKind::Jacobi,
    PreconditionerKind::IncompleteCholesky,
    PreconditionerKind::Amg,
];

pub(super) fn settings(kind: PreconditionerKind, tol: f64) -> SolveSettings {
    SolveSettings {
        relative_tolerance: tol,
        preconditioner: kind,
        max_iterations: 5000,
        ..Default::default()
    }
}

/// Deterministic pseudo-random vector in [-1, 1).
pub(super) fn rand_vec(n: usize, seed: u64) -> Vec<f64> {
    (0..n as u64)
        .map(|i| 2.0 * vector::unit_hash(i ^ (seed << 40)) - 1.0)
        .collect()
}

pub(super) fn rel_diff(x: &[f64], y: &[f64]) -> f64 {
    let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    norm2(&d) / norm2(y)
}

pub(super) fn direct_solution(a: &SymmetricCsr, b: &[f64]) -> Vec<f64> {
    let mut d = DirectSolver::new();
    d.factor(a).expect("test matrix is SPD");
    let mut x = vec![0.0; a.n()];
    let rep = d.solve(b, &mut x).expect("direct solve");
    assert!(
        rep.relative_residual < 1e-12,
        "direct residual {}",
        rep.relative_residual
    );
    x
}

#[test]
fn triplet_assembly_sums_duplicates_and_is_symmetric() {
    // One triangle, duplicates in both orientations, plus one missing diagonal.
    let t = vec![
        (0, 0, 2.0),
        (0, 1, -1.0),
        (1, 0, -0.5),
        (1, 1, 2.0),
        (0, 0, 1.0),
        (2, 1, 3.0),
    ];
    let a = SymmetricCsr::from_triplets(3, t).expect("valid triplets");
    assert_eq!(a.n(), 3);
    assert_eq!(a.nnz(), 7); // (0,0) (0,1) (1,0) (1,1) (1,2) (2,1) (2,2 explicit zero)
    assert_eq!(a.get(0, 0), 3.0);
    assert_eq!(a.get(0, 1), -1.5);
    assert_eq!(a.get(1, 0), -1.5);
    assert_eq!(a.get(1, 2), 3.0);
    assert_eq!(a.get(2, 1), 3.0);
    assert_eq!(a.diagonal(), vec![3.0, 2.0, 0.0]);
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!(a.get(i, j).to_bits(), a.get(j, i).to_bits());
        }
    }
    // Summation in original order: ((1e16 + 1) − 1e16) = 0 in f64.
    let b = SymmetricCsr::from_triplets(1, vec![(0, 0, 1e16), (0, 0, 1.0), (0, 0, -1e16)])
        .expect("valid");
    assert_eq!(b.get(0, 0), 0.0);
    // Full-storage variant agrees with the mirrored one.
    let full = vec![
        (0, 0, 3.0),
        (0, 1, -1.5),
        (1, 0, -1.5),
        (1, 1, 2.0),
        (1, 2, 3.0),
        (2, 1, 3.0),
    ];
    assert_eq!(
        SymmetricCsr::from_triplets_full(3, full).expect("symmetric"),
        a
    );
    // Errors: asymmetric full input, out-of-range index, NaN.
    let asym = SymmetricCsr::from_triplets_full(2, vec![(0, 1, 1.0), (1, 0, 2.0)]);
    assert!(matches!(asym, Err(SolveError::InvalidMatrix { .. })));
    let missing = SymmetricCsr::from_triplets_full(2, vec![(0, 1, 1.0)]);
    assert!(matches!(missing, Err(SolveError::InvalidMatrix { .. })));
    assert!(matches!(
        SymmetricCsr::from_triplets(2, vec![(0, 2, 1.0)]),
        Err(SolveError::InvalidMatrix { .. })
    ));
    assert!(matches!(
        SymmetricCsr::from_triplets(2, vec![(0, 0, f64::NAN)]),
        Err(SolveError::NonFinite { .. })
    ));
    // matvec against a dense reference.
    let mut y = vec![0.0; 3];
    a.matvec(&[1.0, 2.0, 3.0], &mut y);
    assert_eq!(y, vec![3.0 - 3.0, -1.5 + 4.0 + 9.0, 6.0]);
}

#[test]
fn cg_matches_direct_on_1d_2d_3d_and_tet_problems() {
    let problems = [
        ("1d", grid_laplacian_3d(2000, 1, 1, 0.1)),
        ("2d", grid_laplacian_3d(60, 60, 1, 0.1)),
        ("3d", grid_laplacian_3d(16, 16, 16, 0.1)),
        ("tet", tet_grid_laplacian_3d(12, 0.2, true)),
    ];
    for (name, a) in &problems {
        let b = rand_vec(a.n(), 1);
        let xd = direct_solution(a, &b);
        for kind in KINDS {
            let solver = PcgSolver::new(a, settings(kind, 1e-10)).expect("SPD");
            let mut x = vec![0.0; a.n()];
            let rep = solver.solve(&b, &mut x).expect("converges");
            assert!(
                rep.converged && rep.relative_residual <= 1e-10,
                "{name} {kind:?}: {rep:?}"
            );
            let err = rel_diff(&x, &xd);
            assert!(
                err < 1e-8,
                "{name} {kind:?}: relative difference to direct {err:e}"
            );
            assert_eq!(rep.matvecs, rep.iterations + 2, "{name} {kind:?}: {rep:?}");
        }
    }
}

#[test]
fn warm_start_from_exact_solution_takes_zero_iterations() {
    let a = grid_laplacian_3d(12, 12, 12, 0.0);
    let x_true = rand_vec(a.n(), 2);
    let mut b = vec![0.0; a.n()];
    a.matvec(&x_true, &mut b);
    for kind in KINDS {
        let solver = PcgSolver::new(&a, settings(kind, 1e-6)).expect("SPD");
        let mut x = x_true.clone();
        let rep = solver.solve(&b, &mut x).expect("already converged");
        assert_eq!((rep.iterations, rep.matvecs), (0, 1), "{kind:?}");
        assert!(rep.relative_residual < 1e-14);
        assert_eq!(x, x_true, "x must be left untouched");
        // b = 0 gives x = 0 without any work.
        let mut x = x_true.clone();
        let rep = solver.solve(&vec![0.0; a.n()], &mut x).expect("trivial");
        assert_eq!(
            (rep.iterations, rep.matvecs, rep.relative_residual),
            (0, 0, 0.0)
        );
        assert!(x.iter().all(|&v| v == 0.0));
    }
}

#[test]
fn too_few_iterations_returns_not_converged() {
    let a = grid_laplacian_3d(16, 16, 16, 0.0);
    let b = rand_vec(a.n(), 3);
    for kind in KINDS {
        let s = SolveSettings {
            max_iterations: 2,
            ..settings(kind, 1e-10)
        };
        let solver = PcgSolver::new(&a, s).expect("SPD");
        let mut x = vec![0.0; a.n()];
        match solver.solve(&b, &mut x) {
            Err(SolveError::NotConverged {
                iterations,
                relative_residual,
            }) => {
                assert_eq!(iterations, 2, "{kind:?}");
                assert!(
                    relative_residual > 1e-10 && relative_residual < 1.0,
                    "{kind:?}"
                );
            }
            other => panic!("{kind:?}: expected NotConverged, got {other:?}"),
        }
    }
}

#[test]
fn results_are_bit_identical_for_1_2_and_3_threads() {
    // Several reduction chunks / smoother blocks, shuffled mesh numbering.
    let problems = [
        grid_laplacian_3d(22, 22, 22, 0.0),
        tet_grid_laplacian_3d(24, 0.2, true),
    ];
    for a in &problems {
        let b = rand_vec(a.n(), 4);
        for kind in KINDS {
            let run = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .expect("pool");
                pool.install(|| {
                    let solver = PcgSolver::new(a, settings(kind, 1e-8)).expect("SPD");
                    let mut x = vec![0.0; a.n()];
                    let rep = solver.solve(&b, &mut x).expect("converges");
                    (
                        x.iter().map(|v| v.to_bits()).collect::<Vec<u64>>(),
                        rep,
                        dot(&x, &b).to_bits(),
                    )
                })
            };
            let one = run(1);
            assert_eq!(one, run(2), "{kind:?}: 1 vs 2 threads differ");
            assert_eq!(one, run(3), "{kind:?}: 1 vs 3 threads differ");
        }
    }
}

#[test]
fn direct_solver_reuses_symbolic_factorization() {
    let a1 = grid_laplacian_3d(10, 10, 10, 0.1);
    let a2 = grid_laplacian_3d(10, 10, 10, 2.0); // same pattern, new values
    let a3 = grid_laplacian_3d(20, 50, 1, 0.1); // same n, different pattern
    assert!(a1.same_pattern(&a2) && !a1.same_pattern(&a3));
    let b = rand_vec(a1.n(), 5);
    let mut d = DirectSolver::new();
    let mut x = vec![0.0; a1.n()];
    assert!(matches!(
        d.solve(&b, &mut x),
        Err(SolveError::Factorization { .. })
    ));
    for (a, reused) in [
        (&a1, false),
        (&a2, true),
        (&a2, true),
        (&a3, false),
        (&a1, false),
    ] {
        d.factor(a).expect("SPD");
        assert_eq!(d.symbolic_reused(), reused);
        let rep = d.solve(&b, &mut x).expect("solve");
        assert!(rep.relative_residual < 1e-13, "{rep:?}");
        // Independent check of the answer with CG.
        let solver = PcgSolver::new(a, settings(PreconditionerKind::IncompleteCholesky, 1e-12))
            .expect("SPD");
        let mut xc = vec![0.0; a.n()];
        solver.solve(&b, &mut xc).expect("converges");
        assert!(rel_diff(&x, &xc) < 1e-9);
    }
}

#[test]
fn ic0_and_amg_need_fewer_iterations_than_jacobi_on_30_cubed_grid() {
    let a = grid_laplacian_3d(30, 30, 30, 0.0);
    let b = rand_vec(a.n(), 6);
    let iters = |kind| {
        let solver = PcgSolver::new(&a, settings(kind, 1e-6)).expect("SPD");
        let mut x = vec![0.0; a.n()];
        solver.solve(&b, &mut x).expect("converges").iterations
    };
    let (jac, ic, amg) = (iters(KINDS[0]), iters(KINDS[1]), iters(KINDS[2]));
    assert!(ic < jac, "IC(0) {ic} vs Jacobi {jac}");
    assert!(
        2 * ic < jac,
        "IC(0) {ic} should at least halve Jacobi {jac}"
    );
    assert!(amg < ic, "AMG {amg} vs IC(0) {ic}");
}
