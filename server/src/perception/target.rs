//! Target selection (paper V): one object is expected in view; with several, the one nearest to
//! the robot (horizontal distance from the base to the cluster centroid) is taken and the choice
//! is reported.

use nalgebra::Point3;
use serde::Serialize;

/// Why a cluster was chosen as the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TargetReason {
    /// The only object in view (the paper's setting).
    OnlyObject,
    /// The nearest of several objects.
    NearestOfSeveral,
}

/// The chosen target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TargetChoice {
    /// Index into the cluster list.
    pub index: usize,
    /// Horizontal distance from the robot base to the centroid, m.
    pub distance_m: f64,
    pub reason: TargetReason,
    /// Number of candidate objects.
    pub candidates: usize,
}

/// Picks the centroid nearest to `p_robot` in xy; `None` without candidates.
pub fn select_target(centroids: &[Point3<f64>], p_robot: &Point3<f64>) -> Option<TargetChoice> {
    let dist = |c: &Point3<f64>| (c.xy() - p_robot.xy()).norm();
    let (index, distance_m) =
        centroids.iter().map(dist).enumerate().min_by(|a, b| a.1.total_cmp(&b.1))?;
    let reason = if centroids.len() == 1 { TargetReason::OnlyObject } else { TargetReason::NearestOfSeveral };
    Some(TargetChoice { index, distance_m, reason, candidates: centroids.len() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_in_xy_wins_and_is_reported() {
        let c = [Point3::new(2.0, 0.0, 0.0), Point3::new(0.5, 1.0, 5.0), Point3::new(-1.5, 0.0, 0.0)];
        let t = select_target(&c, &Point3::origin()).unwrap();
        assert_eq!((t.index, t.reason, t.candidates), (1, TargetReason::NearestOfSeveral, 3));
        assert!((t.distance_m - 1.25f64.sqrt()).abs() < 1e-12, "height is ignored");
        let only = select_target(&c[..1], &Point3::origin()).unwrap();
        assert_eq!((only.index, only.reason), (0, TargetReason::OnlyObject));
        assert!(select_target(&[], &Point3::origin()).is_none());
    }
}
