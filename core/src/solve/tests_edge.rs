//! Edge-case tests of the solver module: IC(0) shift fallback, invalid input,
//! batch solves, degenerate sizes, weakly coupled and singular matrices.

use super::precond::Ic0;
use super::tests::{KINDS, direct_solution, rand_vec, rel_diff, settings};
use super::*;

#[test]
fn ic0_falls_back_to_manteuffel_shift_on_kershaw_matrix() {
    // Kershaw's SPD matrix: plain IC(0) hits a negative pivot (−5).
    let rows = [
        [3.0, -2.0, 0.0, 2.0],
        [-2.0, 3.0, -2.0, 0.0],
        [0.0, -2.0, 3.0, -2.0],
        [2.0, 0.0, -2.0, 3.0],
    ];
    let t: Vec<(u32, u32, f64)> = (0..4)
        .flat_map(|i| (0..4).map(move |j| (i, j)))
        .filter(|&(i, j)| rows[i as usize][j as usize] != 0.0)
        .map(|(i, j)| (i, j, rows[i as usize][j as usize]))
        .collect();
    let a = SymmetricCsr::from_triplets_full(4, t).expect("symmetric");
    let ic = Ic0::new(&a, false).expect("shifted IC(0) succeeds");
    assert!(ic.shift() >= 1e-3, "shift {}", ic.shift());
    let solver =
        PcgSolver::new(&a, settings(PreconditionerKind::IncompleteCholesky, 1e-12)).expect("SPD");
    let b = [1.0, 2.0, 3.0, 4.0];
    let mut x = [0.0; 4];
    let rep = solver.solve(&b, &mut x).expect("converges");
    assert!(
        rep.relative_residual <= 1e-12 && rep.iterations <= 8,
        "{rep:?}"
    );
    assert!(rel_diff(&x, &direct_solution(&a, &b)) < 1e-10);
}

#[test]
fn invalid_inputs_are_reported() {
    let a = grid_laplacian_3d(8, 8, 8, 0.0);
    let solver = PcgSolver::new(&a, settings(PreconditionerKind::Jacobi, 1e-6)).expect("SPD");
    let mut x = vec![0.0; a.n()];
    let short = vec![1.0; a.n() - 1];
    assert!(matches!(
        solver.solve(&short, &mut x),
        Err(SolveError::DimensionMismatch { .. })
    ));
    let mut b = vec![1.0; a.n()];
    b[7] = f64::INFINITY;
    assert!(matches!(
        solver.solve(&b, &mut x),
        Err(SolveError::NonFinite { .. })
    ));
    // Negative diagonal: every preconditioner refuses.
    let neg = SymmetricCsr::from_triplets(2, vec![(0, 0, 1.0), (1, 1, -1.0)]).expect("valid");
    for kind in KINDS {
        assert!(matches!(
            PcgSolver::new(&neg, settings(kind, 1e-6)),
            Err(SolveError::NotPositiveDefinite { .. })
        ));
    }
    // Indefinite with positive diagonal: CG breakdown and direct pivot failure.
    let indef =
        SymmetricCsr::from_triplets(2, vec![(0, 0, 1.0), (1, 1, 1.0), (0, 1, 2.0)]).expect("valid");
    let s = PcgSolver::new(&indef, settings(PreconditionerKind::Jacobi, 1e-6)).expect("diag > 0");
    let mut x2 = [0.0; 2];
    assert!(matches!(
        s.solve(&[1.0, -1.0], &mut x2),
        Err(SolveError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        DirectSolver::new().factor(&indef),
        Err(SolveError::NotPositiveDefinite { .. })
    ));
}

#[test]
fn batch_solve_equals_sequential_solves() {
    let a = tet_grid_laplacian_3d(14, 0.2, true);
    let solver = PcgSolver::new(&a, settings(PreconditionerKind::Amg, 1e-8)).expect("SPD");
    let bs: Vec<Vec<f64>> = (0..3).map(|k| rand_vec(a.n(), 10 + k)).collect();
    let mut xs: Vec<Vec<f64>> = vec![vec![0.0; a.n()]; 3];
    let brefs: Vec<&[f64]> = bs.iter().map(|b| b.as_slice()).collect();
    let mut xrefs: Vec<&mut [f64]> = xs.iter_mut().map(|x| x.as_mut_slice()).collect();
    let reps = solver
        .solve_batch(&brefs, &mut xrefs)
        .expect("same lengths");
    for (k, rep) in reps.into_iter().enumerate() {
        rep.expect("converges");
        let mut x = vec![0.0; a.n()];
        solver.solve(&bs[k], &mut x).expect("converges");
        assert_eq!(x, xs[k]);
    }
}

#[test]
fn degenerate_sizes_and_weakly_coupled_matrices() {
    // n = 0 and n = 1.
    let empty = SymmetricCsr::from_triplets(0, Vec::new()).expect("valid");
    let one = SymmetricCsr::from_triplets(1, vec![(0, 0, 4.0)]).expect("valid");
    for kind in KINDS {
        let s = PcgSolver::new(&empty, settings(kind, 1e-10)).expect("empty is fine");
        let rep = s.solve(&[], &mut []).expect("trivial");
        assert_eq!(rep.iterations, 0);
        let s = PcgSolver::new(&one, settings(kind, 1e-10)).expect("SPD");
        let mut x = [0.0];
        s.solve(&[2.0], &mut x).expect("converges");
        assert!((x[0] - 0.5).abs() < 1e-14);
    }
    let mut d = DirectSolver::new();
    d.factor(&empty).expect("empty factor");
    d.solve(&[], &mut []).expect("empty solve");
    // Mass-dominated heat-like matrix: every coupling is weak, AMG cannot
    // coarsen and must not factor the 8000-unknown level directly.
    let a = grid_laplacian_3d(20, 20, 20, 200.0);
    let s = PcgSolver::new(&a, settings(PreconditionerKind::Amg, 1e-10)).expect("SPD");
    assert!(
        s.preconditioner_summary().contains("Gauss–Seidel"),
        "{}",
        s.preconditioner_summary()
    );
    let b = rand_vec(a.n(), 7);
    let mut x = vec![0.0; a.n()];
    let rep = s.solve(&b, &mut x).expect("converges");
    assert!(rep.iterations < 15, "{rep:?}");
    assert!(rel_diff(&x, &direct_solution(&a, &b)) < 1e-9);
}

#[test]
fn singular_neumann_laplacian_with_consistent_rhs() {
    // Graph Laplacian of a 16³ grid (diagonal = degree): null space = constants.
    let (nx, n) = (16usize, 16usize * 16 * 16);
    let id = |x: usize, y: usize, z: usize| (x + nx * (y + nx * z)) as u32;
    let mut t = Vec::new();
    for z in 0..nx {
        for y in 0..nx {
            for x in 0..nx {
                for (dx, dy, dz) in [(1, 0, 0), (0, 1, 0), (0, 0, 1)] {
                    let (u, v, w) = (x + dx, y + dy, z + dz);
                    if u < nx && v < nx && w < nx {
                        let (i, j) = (id(x, y, z), id(u, v, w));
                        t.extend([(i, i, 1.0), (j, j, 1.0), (i, j, -1.0)]);
                    }
                }
            }
        }
    }
    let a = SymmetricCsr::from_triplets(n, t).expect("valid");
    let mut b = rand_vec(n, 8);
    let mean = b.iter().sum::<f64>() / n as f64;
    b.iter_mut().for_each(|v| *v -= mean);
    for kind in KINDS {
        let s = PcgSolver::new(&a, settings(kind, 1e-8)).expect("semi-definite is accepted");
        let mut x = vec![0.0; n];
        let rep = s
            .solve(&b, &mut x)
            .unwrap_or_else(|e| panic!("{kind:?}: {e} ({})", s.preconditioner_summary()));
        assert!(rep.relative_residual <= 1e-8, "{kind:?}: {rep:?}");
    }
}
