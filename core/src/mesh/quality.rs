//! Element quality measures used by the remesher and reported by the soak test.

use glam::DVec3;

/// Signed volume of the tet `(p0, p1, p2, p3)`.
#[inline]
pub fn tet_volume(p: [DVec3; 4]) -> f64 {
    (p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0])) / 6.0
}

/// The volume–length quality `6√2 V / l_rms³`: 1 for the regular tet, 0 for a flat one,
/// negative when inverted. Scale-free and smooth, so the remesher compares it before and
/// after an operation.
pub fn tet_quality(p: [DVec3; 4]) -> f64 {
    let mut l2 = 0.0;
    for i in 0..4 {
        for j in i + 1..4 {
            l2 += (p[j] - p[i]).length_squared();
        }
    }
    let lrms = (l2 / 6.0).sqrt();
    if !(lrms > 0.0) {
        return 0.0;
    }
    6.0 * std::f64::consts::SQRT_2 * tet_volume(p) / (lrms * lrms * lrms)
}

/// The smallest of the tet's six dihedral angles, in degrees (0 for a flat tet).
pub fn tet_min_dihedral_deg(p: [DVec3; 4]) -> f64 {
    // Face k is opposite vertex k; its outward normal n_k. The dihedral angle at the edge
    // shared by faces k and l is π − angle(n_k, n_l).
    const FACES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];
    let normals: Vec<DVec3> = FACES
        .iter()
        .map(|f| (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]))
        .collect();
    let mut min = 180.0f64;
    for k in 0..4 {
        for l in k + 1..4 {
            let (a, b) = (normals[k], normals[l]);
            let denom = a.length() * b.length();
            if !(denom > 0.0) {
                return 0.0;
            }
            let cos = (a.dot(b) / denom).clamp(-1.0, 1.0);
            let angle = 180.0 - cos.acos().to_degrees();
            min = min.min(angle);
        }
    }
    if tet_volume(p) <= 0.0 { 0.0 } else { min }
}

/// The tet's smallest altitude, 3V / (largest face area).
pub fn tet_min_altitude(p: [DVec3; 4]) -> f64 {
    const FACES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];
    let amax = FACES
        .iter()
        .map(|f| 0.5 * (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]).length())
        .fold(0.0, f64::max);
    if amax > 0.0 {
        3.0 * tet_volume(p).abs() / amax
    } else {
        0.0
    }
}

/// The triangle's smallest altitude, 2A / (longest edge).
pub fn tri_min_altitude(p: [DVec3; 3]) -> f64 {
    let a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
    let lmax = [(p[1] - p[0]), (p[2] - p[1]), (p[0] - p[2])]
        .iter()
        .map(|e| e.length())
        .fold(0.0, f64::max);
    if lmax > 0.0 { 2.0 * a / lmax } else { 0.0 }
}

/// The triangle's quality `4√3 A / Σ l²`: 1 for equilateral, 0 for flat.
pub fn tri_quality(p: [DVec3; 3]) -> f64 {
    let a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
    let l2 = (p[1] - p[0]).length_squared()
        + (p[2] - p[1]).length_squared()
        + (p[0] - p[2]).length_squared();
    if l2 > 0.0 {
        4.0 * 3f64.sqrt() * a / l2
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn regular() -> [DVec3; 4] {
        [
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(-1.0, 1.0, -1.0),
            DVec3::new(-1.0, -1.0, 1.0),
        ]
    }

    #[test]
    fn regular_tet_measures() {
        let p = regular();
        assert!(tet_volume(p) > 0.0);
        assert!((tet_quality(p) - 1.0).abs() < 1e-12);
        // Regular tet dihedral angle: arccos(1/3) = 70.5288°.
        assert!((tet_min_dihedral_deg(p) - (1.0f64 / 3.0).acos().to_degrees()).abs() < 1e-9);
        // Altitude of a regular tet of edge a is a √(2/3); here a = 2√2.
        let a = 2.0 * 2f64.sqrt();
        assert!((tet_min_altitude(p) - a * (2.0f64 / 3.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn sliver_has_small_dihedral_and_quality() {
        // Four nearly coplanar points at the corners of a square, lifted alternately.
        let e = 1e-3;
        let p = [
            DVec3::new(0.0, 0.0, e),
            DVec3::new(1.0, 0.0, -e),
            DVec3::new(1.0, 1.0, e),
            DVec3::new(0.0, 1.0, -e),
        ];
        let p = if tet_volume(p) < 0.0 {
            [p[1], p[0], p[2], p[3]]
        } else {
            p
        };
        assert!(tet_min_dihedral_deg(p) < 1.0);
        assert!(tet_quality(p) < 0.01);
        assert!(tri_quality([DVec3::ZERO, DVec3::X, DVec3::new(0.5, 1e-6, 0.0)]) < 1e-5);
    }
}
