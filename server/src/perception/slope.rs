//! Local terrain slope under an object (paper V: "the local terrain slope is estimated by averaging
//! the normal vectors of the ground points located within the bounding box's footprint").
//!
//! The footprint is the object's axis-aligned xy box grown by a margin. Normals that pass the
//! ground test but sit on the object's top (a rock's cap is as flat as the ground) would bias the
//! estimate and shorten the object, so ground points inside the object's own footprint that stand
//! more than `cap_height_m` above the footprint's median plane are handed back as object points.
//!
//! Two estimators of the footprint's plane normal: `mean-normal` is the paper's (the mean of the
//! per-point normals); `plane-fit` (default) fits a plane to the same ground points by PCA. The
//! mean of k-NN normals averages gradients measured over a few centimetres, so its error is about
//! σ / (r √N) with r the neighbourhood radius; the fit's baseline is the footprint itself. On the
//! 20k-point test scene (8°, 5 mm noise, 30 seeds) the slope error was 0.23° rms (worst 0.63°) with
//! `mean-normal` and 0.017° rms (worst 0.04°) with `plane-fit`; the tolerance is 0.5°.
//!
//! The same plane gives the object its foot back: object points within `base_band_m` of it are
//! ground whose neighbourhoods reached up the object (the caller reassigns them).
//!
//! Steepest ascent: for a plane with upward unit normal n, the height gradient is −(nₓ, n_y)/n_z,
//! so the unit ascent direction in xy is −(nₓ, n_y)/‖(nₓ, n_y)‖ and the slope angle is acos(n_z).

use nalgebra::{Point3, Unit, UnitVector2, UnitVector3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::cluster::Aabb;
use super::normals;

/// How the footprint's ground normal is estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SlopeMethod {
    /// PCA plane through the footprint's ground points.
    #[default]
    PlaneFit,
    /// Mean of the footprint's ground-point normals (paper V, literally).
    MeanNormal,
}

/// Slope estimation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlopeConfig {
    /// Normal estimator for the footprint.
    pub method: SlopeMethod,
    /// Margin around the object's xy box inside which ground points count, m.
    pub footprint_margin_m: f64,
    /// Fewer ground points than this in the footprint: no slope estimate.
    pub min_ground_points: usize,
    /// Ground points on the object's footprint this far above the local plane are object (its top),
    /// m; none disables the check (the paper's plain split).
    pub cap_height_m: Option<f64>,
    /// Footprint ground points farther than this from the first plane estimate (strays, outliers)
    /// are left out of the slope, m; none keeps them all.
    pub ground_band_m: Option<f64>,
    /// Object points lower than this above the local plane are ground, m (none keeps them): at an
    /// object's foot the ground's neighbourhoods reach up the object, their normals tilt past the
    /// ground test, and DBSCAN would count that ring of ground as part of the object. 0.03 m is
    /// three times the simulated L1's range noise (1 cm, `[lidar] range_noise_m`; the L1's own
    /// accuracy is ±2 cm): under the chin the rays fall steeply, noise lifts ground returns up to
    /// ~3 cm, and the 3 cm voxel grid keeps such a return alone in the voxel above the others. At
    /// 0.02 m those returns stayed object points beside the rock, and the closest-to-base contact
    /// point was one of them, up to 0.2 m in front of the rock (seed 64 of `default`).
    pub base_band_m: Option<f64>,
}

impl Default for SlopeConfig {
    fn default() -> Self {
        Self { method: SlopeMethod::PlaneFit, footprint_margin_m: 0.3, min_ground_points: 10, cap_height_m: Some(0.03), ground_band_m: Some(0.05), base_band_m: Some(0.03) }
    }
}

/// The local ground plane under an object, input frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LocalGround {
    /// Mean ground normal in the footprint, unit, z ≥ 0.
    pub n_ground: UnitVector3<f64>,
    /// A point on the local plane (mean of the footprint ground points), m.
    pub p_origin: Point3<f64>,
    /// Ground points averaged.
    pub ground_points: usize,
}

impl LocalGround {
    /// Slope angle to the input frame's xy plane, rad.
    pub fn slope_rad(&self) -> f64 {
        slope_of_normal(&self.n_ground).0
    }

    /// Unit direction of steepest ascent in xy; `None` on level ground.
    pub fn ascent_dir_xy(&self) -> Option<UnitVector2<f64>> {
        slope_of_normal(&self.n_ground).1
    }

    /// Signed height of `p` above the local plane (along its normal), m.
    pub fn height_of(&self, p: &Point3<f64>) -> f64 {
        (p - self.p_origin).dot(&self.n_ground)
    }

    /// z of the local plane at (x, y), m.
    pub fn z_at(&self, x: f64, y: f64) -> f64 {
        let n = self.n_ground;
        self.p_origin.z - (n.x * (x - self.p_origin.x) + n.y * (y - self.p_origin.y)) / n.z.max(1e-6)
    }
}

/// Slope angle (rad) and unit steepest-ascent direction in xy (none when level) of a plane with
/// upward normal `n`.
pub fn slope_of_normal(n: &Vector3<f64>) -> (f64, Option<UnitVector2<f64>>) {
    let n = n.normalize();
    let angle = n.z.clamp(-1.0, 1.0).acos();
    (angle, Unit::try_new(-Vector2::new(n.x, n.y), 1e-9))
}

/// What the footprint analysis found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FootprintGround {
    /// The local plane; `None` with too few ground points.
    pub ground: Option<LocalGround>,
    /// Ground-labelled points (indices into the cloud) that are really the object's top.
    pub caps: Vec<usize>,
}

/// Estimates the local ground under the object with box `aabb` from the cloud's ground points.
pub fn local_ground(
    points: &[Point3<f64>],
    normals: &[UnitVector3<f64>],
    is_ground: &[bool],
    aabb: &Aabb,
    cfg: &SlopeConfig,
) -> FootprintGround {
    let candidates: Vec<usize> =
        (0..points.len()).filter(|&i| is_ground[i] && aabb.footprint_contains(&points[i], cfg.footprint_margin_m)).collect();
    if candidates.len() < cfg.min_ground_points.max(1) {
        return FootprintGround::default();
    }
    // First plane: mean normal and median offset of all candidates (robust to a minority of tops
    // and strays); then sort candidates into object tops, plane inliers and strays.
    let n0 = Unit::try_new(candidates.iter().map(|&i| normals[i].into_inner()).sum(), 1e-9).unwrap_or(Vector3::z_axis());
    let mut offsets: Vec<f64> = candidates.iter().map(|&i| points[i].coords.dot(&n0)).collect();
    let mid = offsets.len() / 2;
    let d0 = *offsets.select_nth_unstable_by(mid, f64::total_cmp).1;
    let (mut caps, mut inliers) = (Vec::new(), Vec::new());
    for &i in &candidates {
        let h = points[i].coords.dot(&n0) - d0;
        if cfg.cap_height_m.is_some_and(|c| h > c) && aabb.footprint_contains(&points[i], 0.0) {
            caps.push(i);
        } else if cfg.ground_band_m.is_none_or(|b| h.abs() <= b) {
            inliers.push(i);
        }
    }
    if inliers.len() < cfg.min_ground_points.max(1) {
        return FootprintGround { ground: None, caps };
    }
    let n_ground = match cfg.method {
        SlopeMethod::MeanNormal => Unit::try_new(inliers.iter().map(|&i| normals[i].into_inner()).sum(), 1e-9),
        SlopeMethod::PlaneFit => normals::covariance(points, &inliers)
            .and_then(|c| normals::smallest_eigenvector(&c))
            .map(normals::orient_up),
    };
    let ground = n_ground.map(|n_ground| LocalGround {
        n_ground,
        p_origin: Point3::from(inliers.iter().map(|&i| points[i].coords).sum::<Vector3<f64>>() / inliers.len() as f64),
        ground_points: inliers.len(),
    });
    FootprintGround { ground, caps }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_and_ascent_of_a_hand_plane() {
        // z = 0.1 x: 5.71°, ascent +x; normal ∝ (−0.1, 0, 1).
        let (angle, dir) = slope_of_normal(&Vector3::new(-0.1, 0.0, 1.0));
        assert!((angle - 0.1f64.atan()).abs() < 1e-12);
        assert!((dir.unwrap().into_inner() - Vector2::new(1.0, 0.0)).norm() < 1e-12);
        // z = −0.2 y: ascent −y.
        let (_, dir) = slope_of_normal(&Vector3::new(0.0, 0.2, 1.0));
        assert!((dir.unwrap().into_inner() - Vector2::new(0.0, -1.0)).norm() < 1e-12);
        let (angle, dir) = slope_of_normal(&Vector3::z());
        assert_eq!((angle, dir), (0.0, None));
    }

    #[test]
    fn footprint_ground_rejects_caps_and_ignores_far_points() {
        // Plane z = 0.1 x on a 0.05 m grid, an object box [−0.1, 0.1]², and a flat "cap" 0.2 m up.
        let mut pts = Vec::new();
        for i in -20..=20 {
            for j in -20..=20 {
                let (x, y) = (i as f64 * 0.05, j as f64 * 0.05);
                pts.push(Point3::new(x, y, 0.1 * x));
            }
        }
        let plane = pts.len();
        for i in -2..=2 {
            for j in -2..=2 {
                pts.push(Point3::new(i as f64 * 0.04, j as f64 * 0.04, 0.2));
            }
        }
        let n_plane = Unit::new_normalize(Vector3::new(-0.1, 0.0, 1.0));
        let normals: Vec<_> = (0..pts.len()).map(|i| if i < plane { n_plane } else { Vector3::z_axis() }).collect();
        let is_ground = vec![true; pts.len()];
        let aabb = Aabb { min: Point3::new(-0.1, -0.1, 0.0), max: Point3::new(0.1, 0.1, 0.3) };
        let cfg = SlopeConfig { footprint_margin_m: 0.275, ..SlopeConfig::default() };
        let fg = local_ground(&pts, &normals, &is_ground, &aabb, &cfg);
        assert_eq!(fg.caps, (plane..pts.len()).collect::<Vec<_>>());
        let g = fg.ground.unwrap();
        assert!((g.n_ground.into_inner() - n_plane.into_inner()).norm() < 1e-12);
        assert_eq!(g.ground_points, 15 * 15, "footprint ±0.375 m on a 0.05 m grid");
        assert!(g.height_of(&Point3::new(0.3, 0.0, 0.03 + 0.5)).abs() > 0.49);
        assert!((g.z_at(0.3, 0.2) - 0.03).abs() < 1e-12);
        // Without the cap check the cap normals tilt the mean.
        let mean = local_ground(&pts, &normals, &is_ground, &aabb, &SlopeConfig { method: SlopeMethod::MeanNormal, ..cfg.clone() });
        assert_eq!(mean.caps, fg.caps);
        let n_mean = mean.ground.unwrap().n_ground;
        assert!((n_mean.into_inner() - g.n_ground.into_inner()).norm() < 1e-9, "both estimators agree on an exact plane");
        let plain = local_ground(
            &pts,
            &normals,
            &is_ground,
            &aabb,
            &SlopeConfig { cap_height_m: None, ground_band_m: None, method: SlopeMethod::MeanNormal, ..cfg.clone() },
        );
        assert!(plain.caps.is_empty());
        assert!(plain.ground.unwrap().slope_rad() < g.slope_rad());
        // No ground in the footprint: no estimate.
        let none = local_ground(&pts, &normals, &vec![false; pts.len()], &aabb, &cfg);
        assert_eq!(none, FootprintGround::default());
    }
}
