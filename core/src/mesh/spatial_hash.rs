//! A uniform-grid spatial hash for close-pair queries (vertex snap), periodic-aware.

use std::collections::HashMap;

use glam::DVec3;

use crate::complex::Domain;

/// Pairs `(i, j)`, `i < j`, of the given points closer than `radius` (minimum image in a
/// periodic domain), with their distance; sorted by distance, then indices, so the result is
/// deterministic.
pub fn close_pairs(domain: &Domain, ids: &[u32], x: &[DVec3], radius: f64) -> Vec<(f64, u32, u32)> {
    if ids.len() < 2 || !(radius > 0.0) {
        return Vec::new();
    }
    // Cells per periodic axis: whole cells of at least `radius`.
    let mut ncell = [0i64; 3];
    let mut size = [radius; 3];
    for k in 0..3 {
        let p = domain.period[k];
        if p > 0.0 {
            ncell[k] = ((p / radius).floor() as i64).max(1);
            size[k] = p / ncell[k] as f64;
        }
    }
    let key = |y: DVec3| -> [i64; 3] {
        let y = domain.wrap(y);
        let mut c = [0i64; 3];
        for k in 0..3 {
            c[k] = (y[k] / size[k]).floor() as i64;
            if ncell[k] > 0 {
                c[k] = c[k].rem_euclid(ncell[k]);
            }
        }
        c
    };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for &i in ids {
        grid.entry(key(x[i as usize])).or_default().push(i);
    }
    let r2 = radius * radius;
    let mut out = Vec::new();
    for &i in ids {
        let c = key(x[i as usize]);
        let mut visited: Vec<[i64; 3]> = Vec::with_capacity(27);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let mut n = [c[0] + dx, c[1] + dy, c[2] + dz];
                    for k in 0..3 {
                        if ncell[k] > 0 {
                            n[k] = n[k].rem_euclid(ncell[k]);
                        }
                    }
                    if visited.contains(&n) {
                        continue;
                    }
                    visited.push(n);
                    let Some(list) = grid.get(&n) else { continue };
                    for &j in list {
                        if j <= i {
                            continue;
                        }
                        let d2 = domain.delta(x[i as usize], x[j as usize]).length_squared();
                        if d2 < r2 {
                            out.push((d2.sqrt(), i, j));
                        }
                    }
                }
            }
        }
    }
    out.sort_by(super::by_key_then_ids);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_pairs_brute_force_finds_including_across_a_period() {
        let domain = Domain {
            period: [1.0, 0.0, 0.0],
        };
        let mut x = Vec::new();
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            x.push(DVec3::new(rnd(), rnd() * 0.5, rnd() * 0.5));
        }
        let ids: Vec<u32> = (0..x.len() as u32).collect();
        let r = 0.07;
        let got = close_pairs(&domain, &ids, &x, r);
        let mut want = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let d = domain.delta(x[i], x[j]).length();
                if d < r {
                    want.push((i as u32, j as u32));
                }
            }
        }
        let mut got_ij: Vec<(u32, u32)> = got.iter().map(|p| (p.1, p.2)).collect();
        got_ij.sort_unstable();
        assert_eq!(got_ij, want);
        assert!(
            want.iter()
                .any(|&(i, j)| (x[i as usize].x - x[j as usize].x).abs() > 0.5)
        );
    }
}
