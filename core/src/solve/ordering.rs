//! Reverse Cuthill–McKee ordering (deterministic).

use super::SymmetricCsr;
use std::collections::VecDeque;

/// Computes a reverse Cuthill–McKee permutation of the graph of `a`.
///
/// Returns `(perm, inv)` with `perm[new] = old` and `inv[old] = new`. Each
/// connected component is started from a pseudo-peripheral vertex (George–Liu
/// iteration from its lowest-index minimum-degree vertex) and traversed
/// breadth-first, visiting neighbours by increasing degree with ties broken by
/// index; the whole ordering is reversed at the end. Purely sequential and
/// deterministic.
pub(super) fn reverse_cuthill_mckee(a: &SymmetricCsr) -> (Vec<usize>, Vec<usize>) {
    let n = a.n();
    let degree: Vec<usize> = (0..n).map(|i| a.row(i).0.len()).collect();
    let mut visited = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut level = vec![usize::MAX; n];
    let mut queue = VecDeque::new();
    let mut nbrs: Vec<usize> = Vec::new();
    // Vertices sorted by (degree, index) so each component starts at a low degree.
    let mut by_degree: Vec<usize> = (0..n).collect();
    by_degree.sort_by_key(|&i| (degree[i], i));
    for &seed in &by_degree {
        if visited[seed] {
            continue;
        }
        let root = pseudo_peripheral(a, seed, &degree, &mut level);
        visited[root] = true;
        queue.push_back(root);
        while let Some(v) = queue.pop_front() {
            order.push(v);
            nbrs.clear();
            nbrs.extend(
                a.row(v)
                    .0
                    .iter()
                    .map(|&j| j as usize)
                    .filter(|&j| j != v && !visited[j]),
            );
            nbrs.sort_by_key(|&j| (degree[j], j));
            for &j in &nbrs {
                visited[j] = true;
                queue.push_back(j);
            }
        }
    }
    order.reverse();
    let mut inv = vec![0usize; n];
    for (new, &old) in order.iter().enumerate() {
        inv[old] = new;
    }
    (order, inv)
}

/// George–Liu pseudo-peripheral vertex search inside the component of `start`.
/// `level` is scratch (reset on exit for the visited vertices).
fn pseudo_peripheral(
    a: &SymmetricCsr,
    start: usize,
    degree: &[usize],
    level: &mut [usize],
) -> usize {
    let mut root = start;
    let mut ecc = 0usize;
    for _ in 0..8 {
        let (last_level, touched) = bfs_levels(a, root, level);
        // Candidate: minimum-degree vertex of the last level (ties by index).
        let cand = touched
            .iter()
            .copied()
            .filter(|&v| level[v] == last_level)
            .min_by_key(|&v| (degree[v], v))
            .unwrap_or(root);
        for &v in &touched {
            level[v] = usize::MAX;
        }
        if last_level <= ecc && ecc > 0 {
            break;
        }
        ecc = last_level;
        if cand == root {
            break;
        }
        root = cand;
    }
    root
}

/// Breadth-first level structure from `root`; returns the depth of the last
/// level and the list of reached vertices.
fn bfs_levels(a: &SymmetricCsr, root: usize, level: &mut [usize]) -> (usize, Vec<usize>) {
    let mut touched = vec![root];
    level[root] = 0;
    let mut head = 0;
    let mut depth = 0;
    while head < touched.len() {
        let v = touched[head];
        head += 1;
        depth = depth.max(level[v]);
        for &j in a.row(v).0 {
            let j = j as usize;
            if level[j] == usize::MAX {
                level[j] = level[v] + 1;
                touched.push(j);
            }
        }
    }
    (depth, touched)
}
