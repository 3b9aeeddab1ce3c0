//! Deterministic dense vector kernels.
//!
//! Every reduction here follows one fixed recipe: split the index range into
//! consecutive chunks of [`REDUCTION_CHUNK`] entries, sum each chunk
//! sequentially (four interleaved accumulators in a fixed pattern, combined in
//! a fixed order), then fold the chunk partials left to right. The chunking is
//! independent of the rayon thread count, so results are bit-identical on any
//! pool size; rayon only decides which thread computes which chunk.

use rayon::prelude::*;

/// Chunk length of all ordered reductions (and of the fused element-wise
/// kernels that also produce a reduction).
pub const REDUCTION_CHUNK: usize = 4096;

/// Sequential dot product of one chunk: four accumulators over `i mod 4`,
/// combined as `(s0 + s1) + (s2 + s3)`, then the tail. Fixed order.
#[inline]
pub(super) fn chunk_dot(a: &[f64], b: &[f64]) -> f64 {
    let n4 = a.len() / 4 * 4;
    let (mut s0, mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0, 0.0);
    let mut i = 0;
    while i < n4 {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
        i += 4;
    }
    let mut s = (s0 + s1) + (s2 + s3);
    for k in n4..a.len() {
        s += a[k] * b[k];
    }
    s
}

/// Folds per-chunk partial sums left to right.
#[inline]
pub(super) fn fold_partials(partials: &[f64]) -> f64 {
    partials.iter().fold(0.0, |s, &p| s + p)
}

/// Ordered, thread-count-independent dot product `aᵀ b`.
///
/// # Panics
/// If the lengths differ (programming error).
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "dot: length mismatch");
    if a.len() <= REDUCTION_CHUNK {
        return fold_partials(&[chunk_dot(a, b)]);
    }
    let partials: Vec<f64> = a
        .par_chunks(REDUCTION_CHUNK)
        .zip(b.par_chunks(REDUCTION_CHUNK))
        .map(|(x, y)| chunk_dot(x, y))
        .collect();
    fold_partials(&partials)
}

/// Euclidean norm `sqrt(dot(a, a))`, same ordering guarantee as [`dot`].
pub fn norm2(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Runs `f(chunk_index, chunk)` over the `REDUCTION_CHUNK`-sized chunks of
/// `out` (in parallel; `f` fills its chunk and returns a sequentially computed
/// partial sum) and folds the partials in chunk order.
pub(super) fn chunked_map_reduce<F>(out: &mut [f64], f: F) -> f64
where
    F: Fn(usize, &mut [f64]) -> f64 + Sync + Send,
{
    if out.len() <= REDUCTION_CHUNK {
        return fold_partials(&[f(0, out)]);
    }
    let partials: Vec<f64> = out
        .par_chunks_mut(REDUCTION_CHUNK)
        .enumerate()
        .map(|(c, chunk)| f(c, chunk))
        .collect();
    fold_partials(&partials)
}

/// Fused CG update: `x += α p`, `r −= α q`, returns `‖r‖²` (ordered).
pub(super) fn cg_update(alpha: f64, p: &[f64], q: &[f64], x: &mut [f64], r: &mut [f64]) -> f64 {
    let n = x.len();
    assert!(
        p.len() == n && q.len() == n && r.len() == n,
        "cg_update: length mismatch"
    );
    let body = |xc: &mut [f64], rc: &mut [f64], pc: &[f64], qc: &[f64]| -> f64 {
        for i in 0..xc.len() {
            xc[i] += alpha * pc[i];
            rc[i] -= alpha * qc[i];
        }
        chunk_dot(rc, rc)
    };
    if n <= REDUCTION_CHUNK {
        return fold_partials(&[body(x, r, p, q)]);
    }
    let partials: Vec<f64> = x
        .par_chunks_mut(REDUCTION_CHUNK)
        .zip(r.par_chunks_mut(REDUCTION_CHUNK))
        .zip(
            p.par_chunks(REDUCTION_CHUNK)
                .zip(q.par_chunks(REDUCTION_CHUNK)),
        )
        .map(|((xc, rc), (pc, qc))| body(xc, rc, pc, qc))
        .collect();
    fold_partials(&partials)
}

/// `p = z + β p` (element-wise, parallel, deterministic).
pub(super) fn xpby(z: &[f64], beta: f64, p: &mut [f64]) {
    assert_eq!(z.len(), p.len(), "xpby: length mismatch");
    p.par_chunks_mut(REDUCTION_CHUNK)
        .zip(z.par_chunks(REDUCTION_CHUNK))
        .for_each(|(pc, zc)| {
            for i in 0..pc.len() {
                pc[i] = zc[i] + beta * pc[i];
            }
        });
}

/// `true` if every entry is finite.
pub(super) fn all_finite(a: &[f64]) -> bool {
    a.par_chunks(REDUCTION_CHUNK)
        .all(|c| c.iter().all(|v| v.is_finite()))
}

/// Deterministic hash of an index to `[0, 1)` (splitmix64 finalizer); used for
/// reproducible pseudo-random start vectors and fixtures.
pub(super) fn unit_hash(i: u64) -> f64 {
    let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}
