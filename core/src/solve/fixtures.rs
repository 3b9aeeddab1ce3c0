//! Test and benchmark fixtures: SPD model problems with known structure.
//!
//! These are deterministic (no global RNG; pseudo-randomness comes from a fixed
//! integer hash) so that benchmark numbers and tests are reproducible.

use super::SymmetricCsr;
use super::vector::unit_hash;

/// **Benchmark fixture.** Finite-difference Laplacian on an `nx × ny × nz`
/// grid with homogeneous Dirichlet boundary conditions, plus `shift` on the
/// diagonal: off-diagonals `−1` to each axis neighbour, diagonal
/// `2·(number of axes with extent > 1) + shift`. Axes of extent 1 are treated
/// as absent, so `(n, 1, 1)` is the 1-D and `(n, m, 1)` the 2-D Laplacian.
/// SPD for every `shift ≥ 0` (condition number `O(h⁻²)` for `shift = 0`).
/// Unknown `(x, y, z)` has index `x + nx (y + ny z)`. Assembled through
/// [`SymmetricCsr::from_triplets`] (one triplet per edge).
///
/// # Panics
/// If `nx·ny·nz` exceeds `u32::MAX` or `shift` is not finite (fixture misuse).
pub fn grid_laplacian_3d(nx: usize, ny: usize, nz: usize, shift: f64) -> SymmetricCsr {
    let n = nx * ny * nz;
    let dims = [nx, ny, nz].iter().filter(|&&e| e > 1).count() as f64;
    let id = |x: usize, y: usize, z: usize| (x + nx * (y + ny * z)) as u32;
    let mut t = Vec::with_capacity(4 * n);
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                let i = id(x, y, z);
                t.push((i, i, 2.0 * dims + shift));
                if x + 1 < nx {
                    t.push((i, id(x + 1, y, z), -1.0));
                }
                if y + 1 < ny {
                    t.push((i, id(x, y + 1, z), -1.0));
                }
                if z + 1 < nz {
                    t.push((i, id(x, y, z + 1), -1.0));
                }
            }
        }
    }
    SymmetricCsr::from_triplets(n, t).expect("grid fixture: indices in range and finite shift")
}

/// **Benchmark fixture.** Linear (P1) finite-element stiffness matrix of the
/// unit cube meshed by `cells³` cubes, each split into 6 Kuhn tetrahedra, with
/// homogeneous Dirichlet conditions on the boundary (only the `(cells − 1)³`
/// interior vertices are unknowns). Interior vertices are displaced by up to
/// `jitter · h` per coordinate (pseudo-random, fixed), which makes the matrix
/// irregular and non-M (positive off-diagonals appear for obtuse angles). If
/// `shuffle`, the unknowns are numbered in a fixed pseudo-random order, as an
/// unstructured mesher might produce. Assembled element by element through
/// [`SymmetricCsr::from_triplets`] (duplicates summed).
pub fn tet_grid_laplacian_3d(cells: usize, jitter: f64, shuffle: bool) -> SymmetricCsr {
    let nv = cells + 1;
    let h = 1.0 / cells as f64;
    let vid = |x: usize, y: usize, z: usize| x + nv * (y + nv * z);
    let interior = |x: usize, y: usize, z: usize| {
        x > 0 && y > 0 && z > 0 && x < cells && y < cells && z < cells
    };
    let ni = cells.saturating_sub(1);
    let mut unknown = vec![u32::MAX; nv * nv * nv];
    let mut order: Vec<usize> = (0..ni * ni * ni).collect();
    if shuffle {
        order.sort_by(|&a, &b| unit_hash(a as u64 + 7).total_cmp(&unit_hash(b as u64 + 7)));
    }
    let mut pos = vec![[0.0f64; 3]; nv * nv * nv];
    let mut k = 0;
    for z in 0..nv {
        for y in 0..nv {
            for x in 0..nv {
                let v = vid(x, y, z);
                pos[v] = [x as f64 * h, y as f64 * h, z as f64 * h];
                if interior(x, y, z) {
                    unknown[v] = order[k] as u32;
                    k += 1;
                    for (c, p) in pos[v].iter_mut().enumerate() {
                        *p += jitter * h * (2.0 * unit_hash((3 * v + c) as u64) - 1.0);
                    }
                }
            }
        }
    }
    const PERMS: [[usize; 3]; 6] = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut t = Vec::with_capacity(ni * ni * ni * 30);
    for z in 0..cells {
        for y in 0..cells {
            for x in 0..cells {
                for perm in PERMS {
                    let mut c = [x, y, z];
                    let mut verts = [vid(x, y, z); 4];
                    for (s, &axis) in perm.iter().enumerate() {
                        c[axis] += 1;
                        verts[s + 1] = vid(c[0], c[1], c[2]);
                    }
                    add_tet(&pos, &verts, &unknown, &mut t);
                }
            }
        }
    }
    SymmetricCsr::from_triplets(ni * ni * ni, t).expect("tet fixture indices are in range")
}

/// Appends the P1 stiffness triplets of one tetrahedron (interior vertices only;
/// each off-diagonal pair once, `from_triplets` mirrors it).
fn add_tet(pos: &[[f64; 3]], v: &[usize; 4], unknown: &[u32], t: &mut Vec<(u32, u32, f64)>) {
    let p0 = pos[v[0]];
    let e: [[f64; 3]; 3] =
        std::array::from_fn(|k| std::array::from_fn(|c| pos[v[k + 1]][c] - p0[c]));
    // Rows of J⁻¹ (J has columns e_k) are the gradients of λ1..λ3.
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1])
        - e[1][0] * (e[0][1] * e[2][2] - e[0][2] * e[2][1])
        + e[2][0] * (e[0][1] * e[1][2] - e[0][2] * e[1][1]);
    let mut g = [[0.0; 3]; 4];
    for (k, gk) in [cross(e[1], e[2]), cross(e[2], e[0]), cross(e[0], e[1])]
        .iter()
        .enumerate()
    {
        g[k + 1] = gk.map(|c| c / det);
    }
    g[0] = std::array::from_fn(|c| -(g[1][c] + g[2][c] + g[3][c]));
    let vol = det.abs() / 6.0;
    for a in 0..4 {
        let ia = unknown[v[a]];
        if ia == u32::MAX {
            continue;
        }
        for b in a..4 {
            let ib = unknown[v[b]];
            if ib == u32::MAX {
                continue;
            }
            let kab = vol * (0..3).map(|c| g[a][c] * g[b][c]).sum::<f64>();
            t.push((ia, ib, kab));
        }
    }
}
