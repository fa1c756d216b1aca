//! The perception pipeline of paper V, stage by stage: clean → normals → ground/object split →
//! DBSCAN → per-cluster local ground, slope and features → target. Each stage is timed.

use std::time::Instant;

use nalgebra::{Point3, UnitVector3};
use serde::{Deserialize, Serialize};

use super::ConfigError;
use super::cloud::{self, CleanCloud, CleanConfig};
use super::cluster::{self as cluster_geometry, Aabb, ClusterFeatures, ObjectCentre};
use super::dbscan::{self, DbscanConfig};
use super::normals::{self, NormalsConfig};
use super::segment::{self, SegmentConfig};
use super::slope::{self, LocalGround, SlopeConfig};
use super::target::{self, TargetChoice};

/// All perception settings (TOML table `[perception]`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PerceptionConfig {
    pub clean: CleanConfig,
    pub normals: NormalsConfig,
    pub segment: SegmentConfig,
    pub dbscan: DbscanConfig,
    pub slope: SlopeConfig,
    /// How each cluster's centre `o` is taken (`"view-completed"`, the default, or `"centroid"`).
    pub object_centre: ObjectCentre,
}

impl PerceptionConfig {
    /// Checks every value, naming the first bad key and why.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |key: &'static str, reason: &str| Err(ConfigError::Invalid { key, reason: reason.into() });
        if let Some(v) = self.clean.voxel_m
            && !(v.is_finite() && v > 0.0)
        {
            return bad("perception.clean.voxel_m", "must be a positive length in metres");
        }
        if let Some(b) = &self.clean.crop
            && !(0..3).all(|i| b.min[i].is_finite() && b.max[i].is_finite() && b.min[i] <= b.max[i])
        {
            return bad("perception.clean.crop", "min must be finite and ≤ max on every axis");
        }
        if self.normals.k < 3 {
            return bad("perception.normals.k", "a plane needs at least 3 neighbours");
        }
        if let Some(r) = self.normals.max_radius_m
            && !(r.is_finite() && r > 0.0)
        {
            return bad("perception.normals.max_radius_m", "must be a positive radius in metres");
        }
        if !(-1.0..=1.0).contains(&self.segment.ground_cosine) {
            return bad("perception.segment.ground_cosine", "a cosine lies in [-1, 1]");
        }
        if !(self.dbscan.eps_m.is_finite() && self.dbscan.eps_m > 0.0) {
            return bad("perception.dbscan.eps_m", "must be a positive radius in metres");
        }
        if let Some(h) = self.dbscan.min_cluster_height_m
            && !h.is_finite()
        {
            return bad("perception.dbscan.min_cluster_height_m", "must be a finite height in metres");
        }
        if self.dbscan.min_pts == 0 {
            return bad("perception.dbscan.min_pts", "a core point needs at least itself");
        }
        if !(self.slope.footprint_margin_m.is_finite() && self.slope.footprint_margin_m >= 0.0) {
            return bad("perception.slope.footprint_margin_m", "must be a length ≥ 0 in metres");
        }
        if let Some(h) = self.slope.cap_height_m
            && !(h.is_finite() && h > 0.0)
        {
            return bad("perception.slope.cap_height_m", "must be a positive height in metres");
        }
        if let Some(b) = self.slope.ground_band_m
            && !(b.is_finite() && b > 0.0)
        {
            return bad("perception.slope.ground_band_m", "must be a positive distance in metres");
        }
        if let Some(b) = self.slope.base_band_m
            && !b.is_finite()
        {
            return bad("perception.slope.base_band_m", "must be a finite height in metres");
        }
        Ok(())
    }
}

/// One object found in the cloud.
#[derive(Debug, Clone, PartialEq)]
pub struct Cluster {
    /// Indices into `Perception::cloud.points`.
    pub indices: Vec<usize>,
    pub features: ClusterFeatures,
    /// The object's centre `o` by `PerceptionConfig::object_centre`, input frame, m.
    pub centre: Point3<f64>,
    /// The ground plane under it; `None` with too little ground in its footprint.
    pub ground: Option<LocalGround>,
    /// Height of its highest point above the local ground, m.
    pub height_m: Option<f64>,
}

impl Cluster {
    /// The cluster's points.
    pub fn points(&self, cloud: &[Point3<f64>]) -> Vec<Point3<f64>> {
        self.indices.iter().map(|&i| cloud[i]).collect()
    }
}

/// Wall time per stage, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PerceptionTimings {
    pub clean_ms: f64,
    pub normals_ms: f64,
    pub segmentation_ms: f64,
    /// DBSCAN plus the per-cluster features.
    pub clustering_ms: f64,
    /// Local ground (slope, object tops) per cluster.
    pub slope_ms: f64,
}

/// Everything perception found.
#[derive(Debug, Clone)]
pub struct Perception {
    pub cloud: CleanCloud,
    /// One unit normal per cleaned point, z ≥ 0.
    pub normals: Vec<UnitVector3<f64>>,
    /// Reference ground normal (median of the normals).
    pub n_ground_ref: UnitVector3<f64>,
    /// Per cleaned point: ground? (after object tops were handed to their objects)
    pub is_ground: Vec<bool>,
    /// Objects, largest first.
    pub clusters: Vec<Cluster>,
    pub target: Option<TargetChoice>,
    pub timings: PerceptionTimings,
}

impl Perception {
    /// Number of ground points.
    pub fn ground_points(&self) -> usize {
        self.is_ground.iter().filter(|&&g| g).count()
    }

    /// The target cluster, if any.
    pub fn target_cluster(&self) -> Option<&Cluster> {
        self.target.and_then(|t| self.clusters.get(t.index))
    }
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Runs perception on a raw cloud (input frame = base frame); `p_robot` is the base position in
/// that frame (the origin for a base-frame cloud), used to pick the nearest object.
pub fn perceive(raw: &[Point3<f64>], p_robot: &Point3<f64>, cfg: &PerceptionConfig) -> Perception {
    let mut timings = PerceptionTimings::default();

    let t = Instant::now();
    let cloud = cloud::clean(raw, &cfg.clean);
    timings.clean_ms = ms_since(t);
    let pts = &cloud.points;

    let t = Instant::now();
    let normals = normals::estimate_normals(pts, &cfg.normals);
    timings.normals_ms = ms_since(t);

    let t = Instant::now();
    let split = segment::segment_ground(&normals, &cfg.segment);
    let mut is_ground = split.is_ground;
    timings.segmentation_ms = ms_since(t);

    let t = Instant::now();
    let object_idx: Vec<usize> = (0..pts.len()).filter(|&i| !is_ground[i]).collect();
    let object_pts: Vec<Point3<f64>> = object_idx.iter().map(|&i| pts[i]).collect();
    let labels = dbscan::dbscan(&object_pts, cfg.dbscan.eps_m, cfg.dbscan.min_pts);
    let groups: Vec<Vec<usize>> = dbscan::clusters_from_labels(&labels, cfg.dbscan.min_cluster_points)
        .into_iter()
        .map(|g| g.into_iter().map(|j| object_idx[j]).collect())
        .collect();
    timings.clustering_ms = ms_since(t);

    let t = Instant::now();
    let mut found = Vec::with_capacity(groups.len());
    for mut indices in groups {
        let Some(aabb) = Aabb::of(indices.iter().map(|&i| pts[i])) else { continue };
        let fg = slope::local_ground(pts, &normals, &is_ground, &aabb, &cfg.slope);
        // An object's top joins it only if it touches it (a stray point above the footprint does not).
        for i in dbscan::reachable(pts, &indices, &fg.caps, cfg.dbscan.eps_m) {
            if std::mem::replace(&mut is_ground[i], false) {
                indices.push(i);
            }
        }
        if let (Some(g), Some(band)) = (fg.ground, cfg.slope.base_band_m) {
            indices = without_foot(pts, &indices, &g, band, cfg.dbscan.eps_m, &mut is_ground);
        }
        found.push((indices, fg.ground));
    }
    timings.slope_ms = ms_since(t);

    let t = Instant::now();
    let clusters: Vec<Cluster> = found
        .into_iter()
        .filter_map(|(indices, ground)| {
            let points: Vec<Point3<f64>> = indices.iter().map(|&i| pts[i]).collect();
            let features = ClusterFeatures::of(&points)?;
            let height_m = ground.map(|g| points.iter().map(|p| g.height_of(p)).fold(f64::NEG_INFINITY, f64::max));
            let too_low = matches!((height_m, cfg.dbscan.min_cluster_height_m), (Some(h), Some(min)) if h < min);
            let centre = match cfg.object_centre {
                ObjectCentre::Centroid => features.centroid,
                ObjectCentre::ViewCompleted => cluster_geometry::view_completed_centre(&points, &features.centroid, p_robot),
            };
            (!too_low).then_some(Cluster { indices, features, centre, ground, height_m })
        })
        .collect();
    let centroids: Vec<Point3<f64>> = clusters.iter().map(|c| c.features.centroid).collect();
    let target = target::select_target(&centroids, p_robot);
    timings.clustering_ms += ms_since(t);

    Perception { cloud, normals, n_ground_ref: split.n_ground_ref, is_ground, clusters, target, timings }
}

/// A cluster without its foot: its points lower than `band_m` over the local plane `ground` become
/// ground, and of the rest only the largest part linked by links shorter than `eps_m` stays, so what
/// only that foot joined to the object (noisy ground beside it, a few cm up) is no longer part of it.
fn without_foot(pts: &[Point3<f64>], indices: &[usize], ground: &LocalGround, band_m: f64, eps_m: f64, is_ground: &mut [bool]) -> Vec<usize> {
    let above: Vec<usize> = indices
        .iter()
        .copied()
        .filter(|&i| {
            let on_ground = ground.height_of(&pts[i]) < band_m;
            is_ground[i] |= on_ground;
            !on_ground
        })
        .collect();
    dbscan::largest_connected(pts, &above, eps_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::synthetic::{self, Label, Obstacle, SceneSpec, Shape};
    use nalgebra::{Vector2, Vector3};

    fn run(spec: &SceneSpec) -> (synthetic::Scene, Perception) {
        let scene = synthetic::generate(spec);
        let p = perceive(&scene.points, &Point3::origin(), &PerceptionConfig::default());
        (scene, p)
    }

    /// Without the voxel grid every input point keeps its index, so the split can be scored per point.
    fn per_point() -> PerceptionConfig {
        let mut cfg = PerceptionConfig::default();
        cfg.clean.voxel_m = None;
        cfg
    }

    /// The paper's setting: one rock on an 8° slope rising toward 225°, noise and outliers; with
    /// the default voxel grid and point by point.
    #[test]
    fn rock_on_slope_slope_direction_centroid_and_split() {
        for seed in [1, 2, 3, 4, 19, 23] {
            let spec = SceneSpec::rock_on_slope(20_000, seed);
            let scene = synthetic::generate(&spec);
            let truth = scene.points_labelled(Label::Object(0));
            let c_true = Point3::from(truth.iter().map(|q| q.coords).sum::<Vector3<f64>>() / truth.len() as f64);
            for (name, cfg) in [("default", PerceptionConfig::default()), ("per point", per_point())] {
                let p = perceive(&scene.points, &Point3::origin(), &cfg);
                let sizes: Vec<usize> = p.clusters.iter().map(|c| c.indices.len()).collect();
                assert_eq!(p.clusters.len(), 1, "seed {seed} {name}: {sizes:?}");
                let rock = &p.clusters[0];
                let g = rock.ground.expect("ground around the rock");
                let slope_err = (g.slope_rad() - spec.slope_rad).abs().to_degrees();
                assert!(slope_err < 0.5, "seed {seed} {name}: slope off by {slope_err}°");
                let dir = g.ascent_dir_xy().unwrap();
                let dir_err = dir.dot(&spec.ascent_dir()).clamp(-1.0, 1.0).acos().to_degrees();
                assert!(dir_err < 5.0, "seed {seed} {name}: ascent direction off by {dir_err}°");
                let c_err = (rock.features.centroid - c_true).norm();
                assert!(c_err < 0.02, "seed {seed} {name}: centroid off by {c_err} m");
                let h = rock.height_m.unwrap();
                assert!(h > 0.12 && h < 0.2, "seed {seed} {name}: height {h}");
                assert_eq!(p.target.unwrap().index, 0);
                eprintln!("seed {seed} {name}: slope err {slope_err:.3}°, dir err {dir_err:.2}°, centroid err {c_err:.4} m, height {h:.3}");
                if name == "per point" {
                    // Split accuracy over the non-outlier points (no NaN, no voxel grid: same order).
                    let (mut right, mut total) = (0, 0);
                    for (i, l) in scene.labels.iter().enumerate() {
                        match l {
                            Label::Ground => right += usize::from(p.is_ground[i]),
                            Label::Object(_) => right += usize::from(!p.is_ground[i]),
                            Label::Outlier => continue,
                        }
                        total += 1;
                    }
                    let acc = right as f64 / total as f64;
                    assert!(acc > 0.97, "seed {seed}: split accuracy {acc}");
                }
            }
        }
    }

    /// The paper's estimator (mean of normals) is noisier: its error averaged over seeds stays small.
    #[test]
    fn mean_normal_slope_is_unbiased() {
        let mut cfg = PerceptionConfig::default();
        cfg.slope.method = crate::perception::slope::SlopeMethod::MeanNormal;
        let errs: Vec<f64> = (0..8)
            .map(|seed| {
                let spec = SceneSpec::rock_on_slope(20_000, 100 + seed);
                let p = perceive(&synthetic::generate(&spec).points, &Point3::origin(), &cfg);
                (p.clusters[0].ground.unwrap().slope_rad() - spec.slope_rad).to_degrees()
            })
            .collect();
        let mean_abs = errs.iter().map(|e| e.abs()).sum::<f64>() / errs.len() as f64;
        assert!(mean_abs < 0.4, "{errs:?}");
    }

    #[test]
    fn two_separated_rocks_are_two_clusters_and_the_nearer_is_the_target() {
        let rock = |x: f64, y: f64| Obstacle {
            centre_xy: Vector2::new(x, y),
            shape: Shape::Ellipsoid { semi_axes: Vector3::new(0.2, 0.15, 0.12) },
            yaw_rad: 0.3,
        };
        let spec = SceneSpec { obstacles: vec![rock(2.2, -0.6), rock(1.2, 0.5)], ..SceneSpec::rock_on_slope(20_000, 5) };
        let (scene, p) = run(&spec);
        assert_eq!(p.clusters.len(), 2);
        for k in 0..2 {
            let truth = scene.points_labelled(Label::Object(k));
            let c_true = Point3::from(truth.iter().map(|q| q.coords).sum::<Vector3<f64>>() / truth.len() as f64);
            let hit = p.clusters.iter().filter(|c| (c.features.centroid - c_true).norm() < 0.03).count();
            assert_eq!(hit, 1, "rock {k} found once");
        }
        let t = p.target.unwrap();
        assert!((p.clusters[t.index].features.centroid.x - 1.2).abs() < 0.1, "the nearer rock");
    }

    #[test]
    fn a_cluster_without_its_foot_drops_the_strays_only_the_foot_joined() {
        // Level ground. A body of 10 × 10 points 0.05–0.14 m up at x, y ∈ [0, 0.09]; its foot, a row
        // at 0.01 m running from the body out to x = 0.29; at its end three noisy ground returns
        // 0.025 m up (above a 0.02 m band). With the foot gone the strays are 0.16 m from the body.
        let mut pts: Vec<Point3<f64>> = (0..100).map(|i| Point3::new(0.01 * (i % 10) as f64, 0.01 * (i / 10) as f64, 0.05 + 0.01 * (i % 10) as f64)).collect();
        let foot: Vec<Point3<f64>> = (0..16).map(|i| Point3::new(0.10 + 0.0125 * i as f64, 0.0, 0.01)).collect();
        pts.extend(foot);
        pts.extend([Point3::new(0.25, 0.0, 0.025), Point3::new(0.27, 0.0, 0.025), Point3::new(0.29, 0.0, 0.025)]);
        let ground = LocalGround { n_ground: UnitVector3::new_normalize(nalgebra::Vector3::z()), p_origin: Point3::origin(), ground_points: 100 };
        let indices: Vec<usize> = (0..pts.len()).collect();
        let mut is_ground = vec![false; pts.len()];
        let kept = without_foot(&pts, &indices, &ground, 0.02, 0.05, &mut is_ground);
        assert_eq!(kept, (0..100).collect::<Vec<_>>(), "the body alone");
        assert!(is_ground[100..116].iter().all(|&g| g), "the foot is ground");
        assert!(!is_ground[116..].iter().any(|&g| g), "the strays are not ground, only not the object");
        // The band alone (no connectivity) would have kept them: they are above it.
        assert!(pts[116..].iter().all(|p| ground.height_of(p) > 0.02));
    }

    #[test]
    fn a_box_on_flat_ground_keeps_its_top() {
        let spec = SceneSpec {
            slope_rad: 0.0,
            obstacles: vec![Obstacle {
                centre_xy: Vector2::new(1.2, 0.0),
                shape: Shape::Box { half_extents: Vector3::new(0.15, 0.12, 0.1) },
                yaw_rad: 0.5,
            }],
            ..SceneSpec::rock_on_slope(20_000, 11)
        };
        let (scene, p) = run(&spec);
        assert_eq!(p.clusters.len(), 1);
        let truth = scene.points_labelled(Label::Object(0));
        let c_true = Point3::from(truth.iter().map(|q| q.coords).sum::<Vector3<f64>>() / truth.len() as f64);
        assert!((p.clusters[0].features.centroid - c_true).norm() < 0.02);
        assert!(p.clusters[0].ground.unwrap().slope_rad().to_degrees() < 0.5);
    }

    #[test]
    fn flat_ground_without_objects_has_no_target() {
        let spec = SceneSpec { obstacles: vec![], ..SceneSpec::rock_on_slope(5000, 4) };
        let (_, p) = run(&spec);
        assert!(p.clusters.is_empty());
        assert!(p.target.is_none());
    }

    #[test]
    fn degenerate_clouds_do_not_panic() {
        let cfg = PerceptionConfig::default();
        for raw in [
            vec![],
            vec![Point3::new(f64::NAN, 0.0, 0.0); 10],
            vec![Point3::new(1.0, 1.0, 1.0); 100],
            vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)],
            (0..200).map(|i| Point3::new(i as f64 * 0.01, 0.0, 0.0)).collect(),
        ] {
            let p = perceive(&raw, &Point3::origin(), &cfg);
            assert_eq!(p.normals.len(), p.cloud.points.len());
            assert!(p.clusters.iter().all(|c| c.features.centroid.iter().all(|v| v.is_finite())));
        }
    }

    #[test]
    fn validate_names_the_bad_key() {
        assert!(PerceptionConfig::default().validate().is_ok());
        let mut cfg = PerceptionConfig::default();
        cfg.dbscan.eps_m = 0.0;
        let err = cfg.validate().unwrap_err().to_string();
        assert!(err.contains("perception.dbscan.eps_m"), "{err}");
        let mut cfg = PerceptionConfig::default();
        cfg.normals.k = 2;
        assert!(cfg.validate().is_err());
    }
}
