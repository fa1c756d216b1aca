//! Surface normals by PCA of each point's k nearest neighbours (paper V: "a k-d tree algorithm
//! processes the point cloud to estimate local surface normals"), oriented up (+z of the input frame).
//!
//! The normal is the eigenvector of the neighbourhood covariance with the smallest eigenvalue. It
//! is computed in closed form (trigonometric eigenvalues, cross product of two rows of A − λI),
//! which is several times faster than an iterative solver; the tests check it against nalgebra's
//! `SymmetricEigen`.

use nalgebra::{Matrix3, Point3, Unit, UnitVector3, Vector3};
use serde::{Deserialize, Serialize};

use super::tree::PointTree;

/// Normal estimation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NormalsConfig {
    /// Neighbours per point, the point itself included (at least 3).
    pub k: usize,
}

impl Default for NormalsConfig {
    fn default() -> Self {
        Self { k: 10 }
    }
}

/// One unit normal per point, z ≥ 0. Points whose neighbourhood is degenerate (fewer than three
/// distinct points) get +z.
pub fn estimate_normals(points: &[Point3<f64>], tree: &PointTree, cfg: &NormalsConfig) -> Vec<UnitVector3<f64>> {
    let mut nbr = Vec::with_capacity(cfg.k);
    points
        .iter()
        .map(|p| {
            tree.nearest(p, cfg.k, &mut nbr);
            covariance(points, &nbr).and_then(|c| smallest_eigenvector(&c)).map_or(Vector3::z_axis(), orient_up)
        })
        .collect()
}

/// Covariance (unnormalised scatter) of the indexed points about their mean; `None` below 3 points.
pub fn covariance(points: &[Point3<f64>], idx: &[usize]) -> Option<Matrix3<f64>> {
    if idx.len() < 3 {
        return None;
    }
    let mean = idx.iter().map(|&i| points[i].coords).sum::<Vector3<f64>>() / idx.len() as f64;
    let mut c = Matrix3::zeros();
    for &i in idx {
        let d = points[i].coords - mean;
        c += d * d.transpose();
    }
    Some(c)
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
    let off = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
    let lambda = if off < 1e-30 {
        a.diagonal().min()
    } else {
        let q = a.trace() / 3.0;
        let p2 = (a[(0, 0)] - q).powi(2) + (a[(1, 1)] - q).powi(2) + (a[(2, 2)] - q).powi(2) + 2.0 * off;
        let p = (p2 / 6.0).sqrt();
        let b = (a - Matrix3::identity() * q) / p;
        let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
        let phi = r.acos() / 3.0;
        q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos()
    };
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
    fn plane_normal_is_recovered_and_oriented_up() {
        // Points on the plane z = 0.5 x (normal ∝ (−0.5, 0, 1)).
        let pts: Vec<Point3<f64>> =
            (0..5).flat_map(|i| (0..5).map(move |j| Point3::new(i as f64, j as f64, 0.5 * i as f64))).collect();
        let tree = PointTree::new(&pts);
        let normals = estimate_normals(&pts, &tree, &NormalsConfig { k: 9 });
        let expect = Vector3::new(-0.5, 0.0, 1.0).normalize();
        for n in normals {
            assert!((n.into_inner() - expect).norm() < 1e-9);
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
        assert_eq!(estimate_normals(&two, &PointTree::new(&two), &NormalsConfig::default())[0], Vector3::z_axis());
        let same = [Point3::new(1.0, 2.0, 3.0); 4];
        assert_eq!(estimate_normals(&same, &PointTree::new(&same), &NormalsConfig::default())[0], Vector3::z_axis());
    }
}
