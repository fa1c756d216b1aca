//! Ground/object split (paper V): the median of all normals is the reference ground normal; a
//! point whose normal has cosine similarity above a threshold (0.88 in the paper) to it is ground,
//! every other point belongs to an object resting on the surface.
//!
//! The median is taken per component and renormalised (robust to the object's normals as long as
//! most points are ground, which is the paper's premise).

use nalgebra::{Unit, UnitVector3, Vector3};
use serde::{Deserialize, Serialize};

/// Ground segmentation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SegmentConfig {
    /// A point is ground when cos(normal, reference normal) exceeds this (paper: 0.88, about 28°).
    pub ground_cosine: f64,
}

impl Default for SegmentConfig {
    fn default() -> Self {
        Self { ground_cosine: 0.88 }
    }
}

/// The split of a cloud into ground and object points.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundSplit {
    /// Reference ground normal (median of all normals), input frame.
    pub n_ground_ref: UnitVector3<f64>,
    /// Per point: is it ground?
    pub is_ground: Vec<bool>,
}

impl GroundSplit {
    /// Number of ground points.
    pub fn ground_count(&self) -> usize {
        self.is_ground.iter().filter(|&&g| g).count()
    }
}

/// Component-wise median of the normals, renormalised; +z for an empty or cancelling set.
pub fn median_normal(normals: &[UnitVector3<f64>]) -> UnitVector3<f64> {
    if normals.is_empty() {
        return Vector3::z_axis();
    }
    let mut column = Vec::with_capacity(normals.len());
    let mut median = [0.0; 3];
    for (axis, m) in median.iter_mut().enumerate() {
        column.clear();
        column.extend(normals.iter().map(|n| n[axis]));
        let mid = column.len() / 2;
        let (_, upper, _) = column.select_nth_unstable_by(mid, f64::total_cmp);
        *m = *upper;
        if column.len() % 2 == 0 {
            let lower = column[..mid].iter().copied().fold(f64::NEG_INFINITY, f64::max);
            *m = 0.5 * (*m + lower);
        }
    }
    Unit::try_new(Vector3::from(median), 1e-9).unwrap_or(Vector3::z_axis())
}

/// Splits points into ground and object by the cosine of their normal to the median normal.
pub fn segment_ground(normals: &[UnitVector3<f64>], cfg: &SegmentConfig) -> GroundSplit {
    let n_ground_ref = median_normal(normals);
    let is_ground = normals.iter().map(|n| n.dot(&n_ground_ref) > cfg.ground_cosine).collect();
    GroundSplit { n_ground_ref, is_ground }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(x: f64, y: f64, z: f64) -> UnitVector3<f64> {
        Unit::new_normalize(Vector3::new(x, y, z))
    }

    #[test]
    fn median_ignores_a_minority_of_object_normals() {
        let mut normals = vec![unit(0.1, 0.0, 1.0); 7];
        normals.extend([unit(1.0, 0.0, 0.0), unit(0.0, -1.0, 0.2), unit(-1.0, 0.0, 0.1)]);
        assert!((median_normal(&normals).into_inner() - unit(0.1, 0.0, 1.0).into_inner()).norm() < 1e-12);
    }

    #[test]
    fn median_of_even_count_averages_the_middle_pair() {
        let m = median_normal(&[unit(0.0, 0.0, 1.0), unit(1.0, 0.0, 1.0)]);
        let (x, z) = (0.5 * (0.0 + 0.5f64.sqrt()), 0.5 * (1.0 + 0.5f64.sqrt()));
        assert!((m.into_inner() - unit(x, 0.0, z).into_inner()).norm() < 1e-12);
        assert_eq!(median_normal(&[]), Vector3::z_axis());
    }

    #[test]
    fn threshold_splits_at_the_configured_cosine() {
        // 25° is ground at cos > 0.88 (28.4°), 30° is not.
        let tilt = |deg: f64| unit(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
        let normals = [vec![Vector3::z_axis(); 5], vec![tilt(25.0), tilt(30.0), tilt(90.0)]].concat();
        let split = segment_ground(&normals, &SegmentConfig::default());
        assert_eq!(split.is_ground, [vec![true; 5], vec![true, false, false]].concat());
        assert_eq!(split.ground_count(), 6);
        let strict = segment_ground(&normals, &SegmentConfig { ground_cosine: 0.95 });
        assert!(!strict.is_ground[5]);
    }
}
