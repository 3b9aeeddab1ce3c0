//! Mask images for [`super::canvas_paint::CanvasPaint::Mask`]: a PNG is read, each pixel's
//! luminance compared with a threshold, and the painted region's outline traced as closed
//! rings on the canvas, which [`super::polygon_fill`] then fills.
//!
//! * **Luminance** is the luma Y′ = 0.2126 R′ + 0.7152 G′ + 0.0722 B′ of the *stored*
//!   (gamma-encoded) channel values, 0 black, 1 white, after compositing alpha over white
//!   in the same encoded values (a transparent pixel is white: no paint unless `invert`).
//!   Encoded, not linearised: rasterisers store an anti-aliased edge's coverage linearly in
//!   the encoded value, so threshold 0.5 puts the outline where an edge pixel is half
//!   covered, i.e. on the drawn edge. (Thresholding linear luminance instead would put it
//!   where coverage is 26 % and grow every shape by ¼ pixel.) Greyscale, RGB, 8- and 16-bit
//!   PNGs all work.
//! * **Paint** is where Y < threshold (or Y > threshold with `invert`); a pixel exactly at the
//!   threshold is not paint.
//! * **Outline**: marching squares on the field f = threshold − Y (or Y − threshold) sampled
//!   at pixel centres, padded with one ring of "no paint" so every contour closes (the
//!   padding mirrors the value of the pixel next to it, so paint that reaches the image
//!   border ends exactly on the border, with ½-pixel chamfers at the image corners). The
//!   contour crosses a cell edge where f changes sign, at the linear-interpolation zero
//!   (clamped to 5–95 % of the edge, so neighbouring crossings never coincide). Saddle cells
//!   are resolved by the mean of their four corners. An anti-aliased mask thus gives a
//!   sub-pixel outline; a binary mask (0/1, threshold in between) gives the outline through
//!   the mid-points between pixel centres, i.e. the pixel boundary with each corner cut by
//!   a ½-pixel chamfer.
//! * **Placement**: the image covers the canvas rectangle `[min, max]`; image column i spans
//!   `min.x + [i, i+1]·(max.x − min.x)/W` and **row 0 is the top** (`max.y`), so the picture
//!   reads upright on a canvas with y up.
//! * **Resampling**: each traced ring is resampled uniformly by arc length at ≈ the spacing
//!   s, so boundary edges are ≈ s long whatever the pixel size (pixel-scale edges would set
//!   the CFL step). Rings shorter than 3 s or with |area| < s²/4 (specks smaller than about
//!   one spacing) are dropped; the outline moves by at most about the chord error of the
//!   resampling, O(s²·curvature), plus O(s) at sharp corners.

use std::collections::BTreeMap;
use std::path::Path;

use super::polygon_fill::signed_area;

/// Largest image accepted (pixels), 4096².
pub const MAX_PIXELS: u64 = 4096 * 4096;

/// A decoded mask: luminance per pixel, row-major from the top-left.
#[derive(Clone, Debug)]
pub struct MaskImage {
    /// Width (px).
    pub width: usize,
    /// Height (px).
    pub height: usize,
    /// Luma Y′ ∈ [0, 1] per pixel, alpha composited over white.
    pub luminance: Vec<f64>,
}

impl MaskImage {
    /// Reads a PNG file. The error message names the path and what went wrong.
    pub fn load(path: &Path) -> Result<MaskImage, String> {
        let bytes = std::fs::read(path)
            .map_err(|e| format!("cannot read mask image '{}': {e}", path.display()))?;
        let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .map_err(|e| format!("'{}' is not a readable PNG: {e}", path.display()))?;
        let (w, h) = (img.width() as usize, img.height() as usize);
        if w == 0 || h == 0 || (w as u64) * (h as u64) > MAX_PIXELS {
            return Err(format!(
                "'{}': {w} × {h} px; a mask must have between 1 and {MAX_PIXELS} pixels",
                path.display()
            ));
        }
        let rgba = img.to_rgba32f();
        let luminance = rgba
            .pixels()
            .map(|p| {
                let [r, g, b, a] = p.0;
                let c = |v: f32| v.clamp(0.0, 1.0) as f64;
                let y = 0.2126 * c(r) + 0.7152 * c(g) + 0.0722 * c(b);
                let a = a.clamp(0.0, 1.0) as f64;
                a * y + (1.0 - a)
            })
            .collect();
        Ok(MaskImage {
            width: w,
            height: h,
            luminance,
        })
    }

    /// The paint field f (> 0 = paint) of every pixel.
    pub fn field(&self, threshold: f64, invert: bool) -> Vec<f64> {
        self.luminance
            .iter()
            .map(|&y| if invert { y - threshold } else { threshold - y })
            .collect()
    }

    /// Number of paint pixels.
    pub fn paint_pixels(&self, threshold: f64, invert: bool) -> usize {
        self.field(threshold, invert)
            .iter()
            .filter(|&&f| f > 0.0)
            .count()
    }
}

/// Marching-squares outline of `f > 0` on a `w × h` grid of pixel centres (row-major, row
/// 0 first), in pixel-centre coordinates (centre of pixel (i, j) at (i, j), y down). Every
/// ring is closed (last point joins the first); rings come in a deterministic order.
pub fn trace(f: &[f64], w: usize, h: usize) -> Vec<Vec<[f64; 2]>> {
    // Outside the image, the negated value of the nearest pixel (−1 next to no paint): the
    // contour then crosses half-way, on the image border itself, wherever paint reaches it.
    let g = |i: i64, j: i64| -> f64 {
        let (ci, cj) = (i.clamp(0, w as i64 - 1), j.clamp(0, h as i64 - 1));
        let v = f[cj as usize * w + ci as usize];
        if (ci, cj) == (i, j) {
            v
        } else if v > 0.0 {
            -v
        } else {
            -1.0
        }
    };
    let stride = w as i64 + 2;
    // Edge ids: a horizontal edge from corner (i, j) to (i+1, j), a vertical one from (i, j)
    // to (i, j+1); corners run from -1 (the padding) to w or h.
    let hid = |i: i64, j: i64| (((j + 1) * stride + (i + 1)) * 2) as u64;
    let vid = |i: i64, j: i64| (((j + 1) * stride + (i + 1)) * 2 + 1) as u64;
    let crossing = |a: (i64, i64), b: (i64, i64)| -> [f64; 2] {
        let (ga, gb) = (g(a.0, a.1), g(b.0, b.1));
        let t = (ga / (ga - gb)).clamp(0.05, 0.95);
        [
            a.0 as f64 + t * (b.0 - a.0) as f64,
            a.1 as f64 + t * (b.1 - a.1) as f64,
        ]
    };
    let mut points: BTreeMap<u64, [f64; 2]> = BTreeMap::new();
    let mut links: BTreeMap<u64, Vec<u64>> = BTreeMap::new();
    for j in -1..h as i64 {
        for i in -1..w as i64 {
            let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let inside = c.map(|(x, y)| g(x, y) > 0.0);
            // Cell edges e0 (top), e1 (right), e2 (bottom), e3 (left) and their corners.
            let edges = [
                (hid(i, j), c[0], c[1]),
                (vid(i + 1, j), c[1], c[2]),
                (hid(i, j + 1), c[3], c[2]),
                (vid(i, j), c[0], c[3]),
            ];
            let cut: Vec<usize> = (0..4)
                .filter(|&k| {
                    let (a, b) = match k {
                        0 => (0, 1),
                        1 => (1, 2),
                        2 => (3, 2),
                        _ => (0, 3),
                    };
                    inside[a] != inside[b]
                })
                .collect();
            let pairs: Vec<(usize, usize)> = match cut.len() {
                0 => continue,
                2 => vec![(cut[0], cut[1])],
                _ => {
                    let centre = (0..4).map(|k| g(c[k].0, c[k].1)).sum::<f64>() / 4.0 > 0.0;
                    // The corners on the diagonal that the centre's side connects stay joined:
                    // cut off the other two corners.
                    if inside[0] == centre {
                        vec![(0, 1), (2, 3)] // cut off corners 1 and 3
                    } else {
                        vec![(3, 0), (1, 2)] // cut off corners 0 and 2
                    }
                }
            };
            for (a, b) in pairs {
                let (ea, eb) = (edges[a], edges[b]);
                points.entry(ea.0).or_insert_with(|| crossing(ea.1, ea.2));
                points.entry(eb.0).or_insert_with(|| crossing(eb.1, eb.2));
                links.entry(ea.0).or_default().push(eb.0);
                links.entry(eb.0).or_default().push(ea.0);
            }
        }
    }
    let mut rings = Vec::new();
    let mut visited: std::collections::BTreeSet<u64> = std::collections::BTreeSet::new();
    for &start in links.keys() {
        if visited.contains(&start) {
            continue;
        }
        let mut ring = vec![points[&start]];
        visited.insert(start);
        let (mut prev, mut cur) = (start, links[&start][0]);
        while cur != start {
            visited.insert(cur);
            ring.push(points[&cur]);
            let next = links[&cur]
                .iter()
                .copied()
                .find(|&n| n != prev)
                .unwrap_or(prev);
            prev = cur;
            cur = next;
        }
        rings.push(ring);
    }
    rings
}

/// Resamples a closed ring uniformly by arc length at about spacing `s` (same units);
/// `None` for a ring shorter than 3 s or of |area| < s²/4 after resampling.
pub fn resample(ring: &[[f64; 2]], s: f64) -> Option<Vec<[f64; 2]>> {
    let n = ring.len();
    let seg: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
        })
        .collect();
    let total: f64 = seg.iter().sum();
    let count = (total / s).round() as usize;
    if count < 3 {
        return None;
    }
    let step = total / count as f64;
    let mut out = Vec::with_capacity(count);
    let (mut k, mut acc) = (0usize, 0.0);
    for m in 0..count {
        let target = m as f64 * step;
        while k + 1 < n && acc + seg[k] < target {
            acc += seg[k];
            k += 1;
        }
        let t = if seg[k] > 0.0 {
            ((target - acc) / seg[k]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (ring[k], ring[(k + 1) % n]);
        out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
    }
    (signed_area(&out).abs() >= 0.25 * s * s).then_some(out)
}

/// The mask's painted region as canvas rings (m), resampled at spacing `s` (m), the image
/// stretched over `[min, max]` with row 0 at `max.y`.
pub fn canvas_rings(
    img: &MaskImage,
    threshold: f64,
    invert: bool,
    min: [f64; 2],
    max: [f64; 2],
    s: f64,
) -> Vec<Vec<[f64; 2]>> {
    let f = img.field(threshold, invert);
    let sx = (max[0] - min[0]) / img.width as f64;
    let sy = (max[1] - min[1]) / img.height as f64;
    trace(&f, img.width, img.height)
        .into_iter()
        .filter_map(|ring| {
            let canvas: Vec<[f64; 2]> = ring
                .iter()
                .map(|p| [min[0] + (p[0] + 0.5) * sx, max[1] - (p[1] + 0.5) * sy])
                .collect();
            resample(&canvas, s)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_square_traces_the_chamfered_pixel_boundary() {
        // A 3×2 block of paint in a 5×4 image: the outline runs through the mid-points between
        // pixel centres, so its area is 3·2 − 4 chamfers of ⅛ px² = 5.5 px².
        let (w, h) = (5, 4);
        let mut f = vec![-0.5; w * h];
        for j in 1..3 {
            for i in 1..4 {
                f[j * w + i] = 0.5;
            }
        }
        let rings = trace(&f, w, h);
        assert_eq!(rings.len(), 1);
        assert!((signed_area(&rings[0]).abs() - 5.5).abs() < 1e-12);
    }

    #[test]
    fn ring_with_hole_and_saddle() {
        // A 3×3 ring of paint around a clear centre gives an outer and an inner contour.
        let (w, h) = (5, 5);
        let mut f = vec![-0.5; w * h];
        for j in 1..4 {
            for i in 1..4 {
                if (i, j) != (2, 2) {
                    f[j * w + i] = 0.5;
                }
            }
        }
        let rings = trace(&f, w, h);
        assert_eq!(rings.len(), 2);
        // A checkerboard saddle closes without a dangling end.
        let f = vec![0.5, -0.5, -0.5, 0.5];
        let rings = trace(&f, 2, 2);
        let points: usize = rings.iter().map(|r| r.len()).sum();
        assert_eq!(points, 8);
    }
}
