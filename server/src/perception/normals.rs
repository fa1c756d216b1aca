//! Surface normals by PCA of each point's k nearest neighbours (paper V: "a k-d tree algorithm
//! processes the point cloud to estimate local surface normals"), oriented up (+z of the input frame).
//!
//! The neighbourhoods come from `knn` (grid-batched, exact, with the kiddo tree as fallback).
//! The normal is the eigenvector of the neighbourhood covariance with the smallest eigenvalue: the
//! eigenvalue by Newton's method on the characteristic polynomial, the eigenvector as the largest
//! cross product of two rows of A − λI. That is several times cheaper than a general solver; the
//! tests check it against nalgebra's `SymmetricEigen`.

use nalgebra::{Matrix3, Point3, Unit, UnitVector3, Vector3};
use serde::{Deserialize, Serialize};

use super::knn;

/// Normal estimation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NormalsConfig {
    /// Neighbours per point, the point itself included (at least 3).
    pub k: usize,
    /// Points farther than this are never neighbours, m; none: two grid cells, about 2.8 × the
    /// cloud's typical k-th-neighbour distance (see `knn`). A point with fewer than three
    /// neighbours within it gets +z.
    pub max_radius_m: Option<f64>,
}

impl Default for NormalsConfig {
    fn default() -> Self {
        Self { k: 10, max_radius_m: None }
    }
}

/// One unit normal per point, z ≥ 0. Points whose neighbourhood is degenerate (fewer than three
/// distinct points) get +z.
pub fn estimate_normals(points: &[Point3<f64>], cfg: &NormalsConfig) -> Vec<UnitVector3<f64>> {
    let mut normals = vec![Vector3::z_axis(); points.len()];
    knn::for_each_knn(points, cfg.k, cfg.max_radius_m, |i, _, offsets| {
        normals[i] = scatter(offsets.iter().copied(), offsets.len())
            .and_then(|c| smallest_eigenvector(&c))
            .map_or(Vector3::z_axis(), orient_up);
    });
    normals
}

/// Covariance (unnormalised scatter) of the indexed points about their mean; `None` below 3 points.
pub fn covariance(points: &[Point3<f64>], idx: &[usize]) -> Option<Matrix3<f64>> {
    let o = points[*idx.first()?].coords;
    scatter(idx.iter().map(|&i| points[i].coords - o), idx.len())
}

/// Scatter matrix Σ (d − d̄)(d − d̄)ᵀ of `n` offsets from any common origin (one pass; the origin
/// should be near the points so the sums stay small); `None` below 3 points.
pub fn scatter(offsets: impl Iterator<Item = Vector3<f64>>, n: usize) -> Option<Matrix3<f64>> {
    if n < 3 {
        return None;
    }
    let (mut s, mut xx, mut xy, mut xz, mut yy, mut yz, mut zz) = (Vector3::zeros(), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for d in offsets {
        s += d;
        xx += d.x * d.x;
        xy += d.x * d.y;
        xz += d.x * d.z;
        yy += d.y * d.y;
        yz += d.y * d.z;
        zz += d.z * d.z;
    }
    let m = s / n as f64;
    Some(Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz) - s * m.transpose())
}

/// Smallest eigenvalue of a symmetric positive semi-definite 3×3 matrix. Newton's method on the
/// characteristic polynomial p(λ) = det(A − λI) from λ = 0: p is positive, decreasing and convex
/// on [0, λ_min], so the iterates rise monotonically to λ_min (quadratically for a plane-like
/// neighbourhood, where λ_min ≪ λ_mid). Cheaper than the trigonometric closed form (acos, cos).
pub fn smallest_eigenvalue(a: &Matrix3<f64>) -> f64 {
    let c2 = a.trace();
    let c1 = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)] + a[(0, 0)] * a[(2, 2)] - a[(0, 2)] * a[(2, 0)]
        + a[(1, 1)] * a[(2, 2)]
        - a[(1, 2)] * a[(2, 1)];
    let c0 = a.determinant();
    if c0 <= 0.0 || c1 <= 0.0 {
        return 0.0; // singular: a zero eigenvalue (rank ≤ 2)
    }
    let mut lambda = 0.0;
    for _ in 0..64 {
        let p = ((-lambda + c2) * lambda - c1) * lambda + c0;
        let dp = (-3.0 * lambda + 2.0 * c2) * lambda - c1;
        if dp >= 0.0 {
            break; // past the root's basin (only for a numerically indefinite input)
        }
        let step = p / dp;
        lambda -= step;
        if step.abs() <= 1e-15 * c2 {
            break;
        }
    }
    lambda.max(0.0)
}

/// Flips `n` into the upper half space (z ≥ 0).
pub fn orient_up(n: UnitVector3<f64>) -> UnitVector3<f64> {
    if n.z < 0.0 { -n } else { n }
}

/// Unit eigenvector of the smallest eigenvalue of a symmetric 3×3 matrix; `None` for the zero matrix.
/// When the two smallest eigenvalues coincide (points on a line) the choice is free: the most
/// vertical direction perpendicular to the line is returned.
pub fn smallest_eigenvector(a: &Matrix3<f64>) -> Option<UnitVector3<f64>> {
    let scale = a.amax();
    if !scale.is_finite() || scale <= 0.0 {
        return None;
    }
    let a = a / scale;
    let lambda = smallest_eigenvalue(&a);
    let m = a - Matrix3::identity() * lambda;
    let rows = [m.row(0).transpose(), m.row(1).transpose(), m.row(2).transpose()];
    let crosses = [rows[0].cross(&rows[1]), rows[0].cross(&rows[2]), rows[1].cross(&rows[2])];
    let best = crosses.iter().max_by(|x, y| x.norm_squared().total_cmp(&y.norm_squared()))?;
    let row_scale = rows.iter().map(|r| r.norm_squared()).fold(0.0, f64::max);
    if best.norm_squared() > 1e-12 * row_scale * row_scale {
        return Some(Unit::new_normalize(*best));
    }
    // Rank ≤ 1: the null space is the plane perpendicular to the dominant row (the line direction).
    let line = rows.iter().max_by(|x, y| x.norm_squared().total_cmp(&y.norm_squared()))?;
    if line.norm_squared() < 1e-24 {
        return Some(Vector3::z_axis()); // isotropic: every direction is an eigenvector
    }
    let line = line.normalize();
    let up = Vector3::z() - line * line.z;
    Some(if up.norm_squared() > 1e-12 { Unit::new_normalize(up) } else { Vector3::x_axis() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn matches_nalgebra_symmetric_eigen() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..2000 {
            let pts: Vec<Point3<f64>> = (0..8)
                .map(|_| Point3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-0.1..0.1)))
                .collect();
            let idx: Vec<usize> = (0..pts.len()).collect();
            let c = covariance(&pts, &idx).unwrap();
            let ours = smallest_eigenvector(&c).unwrap();
            let eig = c.symmetric_eigen();
            let (imin, _) = eig.eigenvalues.argmin();
            let reference = eig.eigenvectors.column(imin).normalize();
            assert!(ours.dot(&reference).abs() > 1.0 - 1e-6, "{ours:?} vs {reference:?}");
        }
    }

    #[test]
    fn smallest_eigenvalue_by_hand_and_against_nalgebra() {
        let d = Matrix3::from_diagonal(&Vector3::new(3.0, 0.5, 2.0));
        assert!((smallest_eigenvalue(&d) - 0.5).abs() < 1e-12);
        assert_eq!(smallest_eigenvalue(&Matrix3::from_diagonal(&Vector3::new(1.0, 0.0, 2.0))), 0.0);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..1000 {
            let m = Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let a = m * m.transpose();
            let reference = a.symmetric_eigen().eigenvalues.min();
            assert!((smallest_eigenvalue(&a) - reference).abs() < 1e-9 * a.trace(), "{a}");
        }
    }

    #[test]
    fn plane_normal_is_recovered_and_oriented_up() {
        // Points on the plane z = 0.5 x (normal ∝ (−0.5, 0, 1)).
        let pts: Vec<Point3<f64>> =
            (0..5).flat_map(|i| (0..5).map(move |j| Point3::new(i as f64, j as f64, 0.5 * i as f64))).collect();
        let normals = estimate_normals(&pts, &NormalsConfig { k: 9, max_radius_m: None });
        let expect = Vector3::new(-0.5, 0.0, 1.0).normalize();
        for n in normals {
            assert!((n.into_inner() - expect).norm() < 1e-6, "f32 offsets");
        }
    }

    #[test]
    fn degenerate_neighbourhoods() {
        assert!(smallest_eigenvector(&Matrix3::zeros()).is_none());
        let diag = smallest_eigenvector(&Matrix3::from_diagonal(&Vector3::new(3.0, 1.0, 2.0))).unwrap();
        assert!((diag.y.abs() - 1.0).abs() < 1e-12, "{diag:?}");
        // Points along x: any normal ⟂ x is valid; the vertical one is chosen.
        let line: Vec<Point3<f64>> = (0..5).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
        let c = covariance(&line, &[0, 1, 2, 3, 4]).unwrap();
        assert!((smallest_eigenvector(&c).unwrap().into_inner() - Vector3::z()).norm() < 1e-9);
        // Too few or identical points: +z.
        let two = [Point3::origin(), Point3::new(1.0, 0.0, 0.0)];
        assert_eq!(estimate_normals(&two, &NormalsConfig::default())[0], Vector3::z_axis());
        let same = [Point3::new(1.0, 2.0, 3.0); 4];
        assert_eq!(estimate_normals(&same, &NormalsConfig::default())[0], Vector3::z_axis());
    }
}
