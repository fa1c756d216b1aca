//! Input cloud cleaning (paper V, first step): drop non-finite points and count them, keep an
//! optional crop box, and optionally voxel-downsample (one centroid per occupied voxel).
//!
//! The cloud is in the robot's base frame: x forward, y left, z up, metres.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use super::hash::{KeyMap, floor_i64};

/// An axis-aligned box, input frame, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CropBox {
    /// Lower corner (x, y, z), m.
    pub min: [f64; 3],
    /// Upper corner (x, y, z), m.
    pub max: [f64; 3],
}

impl CropBox {
    /// Is `p` inside the box (bounds included)?
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min[i] && p[i] <= self.max[i])
    }
}

/// Cleaning settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CleanConfig {
    /// Keep only points inside this box (none: keep all).
    pub crop: Option<CropBox>,
    /// Voxel edge for downsampling, m (none: no downsampling). The default, 3 cm, averages the
    /// L1's 1 cm range noise away where its returns crowd at the robot's feet; without it those
    /// normals scatter past the ground test and DBSCAN chains the noise into one big object.
    pub voxel_m: Option<f64>,
}

impl Default for CleanConfig {
    fn default() -> Self {
        Self { crop: None, voxel_m: Some(0.03) }
    }
}

/// A cleaned cloud and what cleaning removed.
#[derive(Debug, Clone, Default)]
pub struct CleanCloud {
    /// Finite points kept, input frame, m.
    pub points: Vec<Point3<f64>>,
    /// Points in the input.
    pub input_points: usize,
    /// Points dropped for a non-finite coordinate.
    pub dropped_non_finite: usize,
    /// Finite points dropped by the crop box.
    pub dropped_crop: usize,
}

/// Drops non-finite points, applies the crop box, then the voxel grid.
pub fn clean(raw: &[Point3<f64>], cfg: &CleanConfig) -> CleanCloud {
    let finite: Vec<Point3<f64>> = raw.iter().filter(|p| p.iter().all(|c| c.is_finite())).copied().collect();
    let dropped_non_finite = raw.len() - finite.len();
    let kept: Vec<Point3<f64>> = match &cfg.crop {
        Some(b) => finite.iter().filter(|p| b.contains(p)).copied().collect(),
        None => finite.clone(),
    };
    let dropped_crop = finite.len() - kept.len();
    let points = match cfg.voxel_m {
        Some(v) if v > 0.0 => voxel_downsample(&kept, v),
        _ => kept,
    };
    CleanCloud { points, input_points: raw.len(), dropped_non_finite, dropped_crop }
}

/// One point per occupied voxel of edge `voxel_m`: the centroid of the points in it. Voxels come out
/// in the order their first point appears, so the result is deterministic. Points too far out for a
/// packed voxel key (beyond ±2²⁰ voxels) are kept as they are.
pub fn voxel_downsample(points: &[Point3<f64>], voxel_m: f64) -> Vec<Point3<f64>> {
    const BITS: u32 = 21;
    const BIAS: i64 = 1 << (BITS - 1);
    let pack = |p: &Point3<f64>| -> Option<u64> {
        let c = [p.x, p.y, p.z].map(|v| floor_i64(v / voxel_m) + BIAS);
        c.iter().all(|v| (0..1 << BITS).contains(v)).then(|| ((c[0] as u64) << (2 * BITS)) | ((c[1] as u64) << BITS) | c[2] as u64)
    };
    let mut slot_of: KeyMap<usize> = KeyMap::with_capacity_and_hasher(points.len() / 2, Default::default());
    let mut sums: Vec<(Vector3<f64>, f64)> = Vec::with_capacity(points.len() / 2);
    for p in points {
        let slot = match pack(p) {
            Some(key) => *slot_of.entry(key).or_insert_with(|| {
                sums.push((Vector3::zeros(), 0.0));
                sums.len() - 1
            }),
            None => {
                sums.push((Vector3::zeros(), 0.0));
                sums.len() - 1
            }
        };
        sums[slot].0 += p.coords;
        sums[slot].1 += 1.0;
    }
    sums.into_iter().map(|(s, n)| Point3::from(s / n)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_points_are_dropped_and_counted() {
        let raw = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(f64::NAN, 0.0, 0.0),
            Point3::new(0.0, f64::INFINITY, 0.0),
            Point3::new(1.0, 2.0, 3.0),
        ];
        let c = clean(&raw, &CleanConfig { voxel_m: None, ..CleanConfig::default() });
        assert_eq!((c.input_points, c.dropped_non_finite, c.points.len()), (4, 2, 2));
    }

    #[test]
    fn crop_box_keeps_inside_points() {
        let raw = [Point3::new(0.5, 0.5, 0.5), Point3::new(2.0, 0.0, 0.0), Point3::new(1.0, 1.0, 1.0)];
        let cfg = CleanConfig { crop: Some(CropBox { min: [0.0; 3], max: [1.0; 3] }), voxel_m: None };
        let c = clean(&raw, &cfg);
        assert_eq!(c.points, vec![raw[0], raw[2]]);
        assert_eq!(c.dropped_crop, 1);
    }

    #[test]
    fn voxel_grid_averages_each_voxel() {
        let raw = [
            Point3::new(0.01, 0.01, 0.0),
            Point3::new(0.03, 0.05, 0.0),
            Point3::new(0.5, 0.0, 0.0),
            Point3::new(-0.01, 0.0, 0.0),
        ];
        let out = voxel_downsample(&raw, 0.1);
        assert_eq!(out.len(), 3);
        assert!((out[0] - Point3::new(0.02, 0.03, 0.0)).norm() < 1e-12);
        assert_eq!(out[1], raw[2]);
        assert_eq!(out[2], raw[3], "negative coordinates fall in their own voxel");
        let far = [Point3::new(1e9, 0.0, 0.0), Point3::new(1e9, 0.0, 0.0)];
        assert_eq!(voxel_downsample(&far, 0.1).len(), 2, "unpackable points are kept");
    }

    #[test]
    fn empty_input_is_empty_output() {
        let c = clean(&[], &CleanConfig { crop: None, voxel_m: Some(0.05) });
        assert!(c.points.is_empty());
        assert_eq!(c.input_points, 0);
    }
}
