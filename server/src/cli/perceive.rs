//! `felis perceive`: runs perception (paper V) and the pose affordance (paper III-C, Algorithms 1
//! and 2) on a PCD or PLY cloud in the base frame and prints the target, slope, base-pose goal,
//! contact points and push spline, as one JSON object (`--json`) or a short summary.
//!
//! Bad input never panics: an unreadable, non-cloud or truncated file is an error (exit status 1);
//! an empty, all-NaN or object-free cloud is a well-formed answer with `"target": null`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use nalgebra::{Point3, Vector3};
use serde::Serialize;

use crate::affordance::base_pose::{HeadingSource, PushSense};
use crate::affordance::pipeline::{self, PipelineConfig, PipelineRun, Timings};
use crate::affordance::{Strategy, RobotPose};
use crate::perception::cloud::CropBox;
use crate::perception::io::read_cloud;
use crate::perception::target::TargetChoice;

/// Arguments of `felis perceive`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Point cloud in the base frame (x forward, y left, z up, m): PCD (ascii, binary,
    /// binary_compressed) or PLY (ascii, binary); the format is read from the content.
    #[arg(long)]
    pub cloud: PathBuf,
    /// Print one JSON object instead of a summary.
    #[arg(long)]
    pub json: bool,
    /// TOML config with [perception.*] and [affordance.*] tables; the flags below override it.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Contact point feeding the spline: closest-to-base, closest-to-foot or centre.
    #[arg(long)]
    pub strategy: Option<Strategy>,
    /// Ground when cos(normal, median normal) exceeds this (paper: 0.88).
    #[arg(long)]
    pub ground_cosine: Option<f64>,
    /// DBSCAN radius, m.
    #[arg(long)]
    pub eps: Option<f64>,
    /// DBSCAN core-point count (the point itself included).
    #[arg(long)]
    pub min_pts: Option<usize>,
    /// Smaller clusters are dropped.
    #[arg(long)]
    pub min_cluster_points: Option<usize>,
    /// Clusters lower than this above their local ground are dropped, m.
    #[arg(long)]
    pub min_cluster_height: Option<f64>,
    /// Neighbours per normal.
    #[arg(long)]
    pub normals_k: Option<usize>,
    /// Voxel downsampling edge, m.
    #[arg(long)]
    pub voxel: Option<f64>,
    /// Crop box "xmin,ymin,zmin,xmax,ymax,zmax", m.
    #[arg(long, value_parser = parse_crop)]
    pub crop: Option<CropBox>,
    /// Margin around the target's footprint for the slope, m.
    #[arg(long)]
    pub footprint_margin: Option<f64>,
    /// Push down or up the slope: downhill (paper) or uphill.
    #[arg(long, value_parser = parse_push_sense)]
    pub push_sense: Option<PushSense>,
}

fn parse_crop(s: &str) -> Result<CropBox, String> {
    let v: Vec<f64> = s.split(',').map(|w| w.trim().parse::<f64>().map_err(|e| format!("`{w}`: {e}"))).collect::<Result<_, _>>()?;
    match v.as_slice() {
        [a, b, c, d, e, f] => Ok(CropBox { min: [*a, *b, *c], max: [*d, *e, *f] }),
        _ => Err(format!("expected 6 comma-separated numbers, got {}", v.len())),
    }
}

fn parse_push_sense(s: &str) -> Result<PushSense, String> {
    match s {
        "downhill" => Ok(PushSense::Downhill),
        "uphill" => Ok(PushSense::Uphill),
        other => Err(format!("`{other}`: expected downhill or uphill")),
    }
}

impl Args {
    /// The config file (or defaults) with the flags applied, validated.
    pub fn config(&self) -> Result<PipelineConfig> {
        let mut cfg = match &self.config {
            Some(path) => {
                let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
                PipelineConfig::from_toml_str(&text).with_context(|| format!("config {}", path.display()))?
            }
            None => PipelineConfig::default(),
        };
        let (p, a) = (&mut cfg.perception, &mut cfg.affordance);
        let set = |dst: &mut f64, v: Option<f64>| v.into_iter().for_each(|v| *dst = v);
        set(&mut p.segment.ground_cosine, self.ground_cosine);
        set(&mut p.dbscan.eps_m, self.eps);
        set(&mut p.slope.footprint_margin_m, self.footprint_margin);
        self.min_pts.into_iter().for_each(|v| p.dbscan.min_pts = v);
        self.min_cluster_points.into_iter().for_each(|v| p.dbscan.min_cluster_points = v);
        if self.min_cluster_height.is_some() {
            p.dbscan.min_cluster_height_m = self.min_cluster_height;
        }
        self.normals_k.into_iter().for_each(|v| p.normals.k = v);
        if self.voxel.is_some() {
            p.clean.voxel_m = self.voxel;
        }
        if self.crop.is_some() {
            p.clean.crop = self.crop;
        }
        self.strategy.into_iter().for_each(|v| a.contact.strategy = v);
        self.push_sense.into_iter().for_each(|v| a.base_pose.push_sense = v);
        cfg.validate()?;
        Ok(cfg)
    }
}

/// An axis-aligned box in the JSON.
#[derive(Debug, Serialize)]
pub struct BoxReport {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

/// A PCA-oriented box in the JSON.
#[derive(Debug, Serialize)]
pub struct ObbReport {
    pub centre: [f64; 3],
    pub half_extents: [f64; 3],
    /// The three box axes (unit vectors), major first.
    pub axes: [[f64; 3]; 3],
}

/// One cluster in the JSON (input frame, m).
#[derive(Debug, Serialize)]
pub struct ClusterReport {
    /// Mean of the cluster's points.
    pub centroid: [f64; 3],
    /// Axis-aligned bounding box.
    pub bbox: BoxReport,
    pub obb: ObbReport,
    /// Axis-aligned edge lengths.
    pub extent: [f64; 3],
    /// Point count.
    pub points: usize,
    /// Highest point above the local ground (null without ground around it).
    pub height_m: Option<f64>,
    /// Horizontal distance from the robot base to the centroid.
    pub distance_m: f64,
}

/// A planar pose in the JSON (m, m, rad).
#[derive(Debug, Serialize)]
pub struct GoalReport {
    pub x: f64,
    pub y: f64,
    pub yaw: f64,
}

/// The JSON object `felis perceive --json` prints.
#[derive(Debug, Serialize)]
pub struct PerceiveReport {
    /// Points in the file.
    pub points: usize,
    /// Points dropped for a non-finite coordinate.
    pub dropped_points: usize,
    /// Points after cleaning (crop, voxel grid).
    pub kept_points: usize,
    pub ground_points: usize,
    pub object_points: usize,
    /// Reference ground normal (median normal).
    pub ground_normal: [f64; 3],
    pub clusters: Vec<ClusterReport>,
    /// Index into `clusters`; null when there is no object.
    pub target: Option<usize>,
    /// Why the target was chosen (only object, or nearest of several).
    pub target_choice: Option<TargetChoice>,
    /// Local slope under the target, degrees.
    pub slope_deg: Option<f64>,
    /// Unit [x, y] of steepest ascent under the target (null on level ground).
    pub slope_dir: Option<[f64; 2]>,
    /// Pushing heading ψ, degrees, and where it came from (slope or bearing).
    pub push_heading_deg: Option<f64>,
    pub heading_source: Option<HeadingSource>,
    /// Base-pose goal in the input (base) frame: x, y in m, yaw in rad.
    pub base_goal: Option<GoalReport>,
    /// Base-pose goal in the world of Algorithm 1 (the input frame with the robot at its origin).
    pub base_goal_world: Option<GoalReport>,
    /// The strategy whose point feeds the spline.
    pub strategy: Strategy,
    /// Contact point per strategy, input frame.
    pub contact_point: Option<BTreeMap<&'static str, [f64; 3]>>,
    /// p_push after clamping: x, y in the goal base frame, z above ground.
    pub push_point: Option<[f64; 3]>,
    /// Push spline sampled evenly over [0, T] (x, y goal base frame, z above ground); empty without a target.
    pub spline: Vec<[f64; 3]>,
    /// Time between spline samples, s.
    pub spline_dt_s: Option<f64>,
    /// WP0..WP3: start, T/3, 2T/3, end.
    pub waypoints: Vec<[f64; 3]>,
    /// Wall time per stage, ms.
    pub timings_ms: Timings,
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn parr(p: &Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

impl PerceiveReport {
    /// Builds the report of a pipeline run.
    pub fn new(run: &PipelineRun, cfg: &PipelineConfig, robot: &RobotPose) -> Self {
        let p = &run.perception;
        let clusters = p
            .clusters
            .iter()
            .map(|c| {
                let f = &c.features;
                ClusterReport {
                    centroid: parr(&f.centroid),
                    bbox: BoxReport { min: parr(&f.aabb.min), max: parr(&f.aabb.max) },
                    obb: ObbReport {
                        centre: parr(&f.obb.centre),
                        half_extents: arr(&f.obb.half_extents),
                        axes: std::array::from_fn(|k| arr(&f.obb.axes.column(k).into_owned())),
                    },
                    extent: arr(&f.aabb.extent()),
                    points: f.point_count,
                    height_m: c.height_m,
                    distance_m: (f.centroid - robot.p_w).xy().norm(),
                }
            })
            .collect();
        let ground = p.target_cluster().and_then(|c| c.ground);
        let plan = run.plan.as_ref();
        let n = cfg.affordance.spline_samples;
        let ground_points = p.ground_points();
        Self {
            points: p.cloud.input_points,
            dropped_points: p.cloud.dropped_non_finite,
            kept_points: p.cloud.points.len(),
            ground_points,
            object_points: p.cloud.points.len() - ground_points,
            ground_normal: arr(&p.n_ground_ref),
            clusters,
            target: p.target.map(|t| t.index),
            target_choice: p.target,
            slope_deg: ground.map(|g| g.slope_rad().to_degrees()),
            slope_dir: ground.and_then(|g| g.ascent_dir_xy()).map(|d| [d.x, d.y]),
            push_heading_deg: plan.map(|pl| pl.push_heading_w.to_degrees()),
            heading_source: plan.map(|pl| pl.heading_source),
            base_goal: plan.map(|pl| GoalReport { x: pl.goal.p_goal_b.x, y: pl.goal.p_goal_b.y, yaw: pl.goal.yaw_goal_b }),
            base_goal_world: plan.map(|pl| GoalReport { x: pl.goal.p_goal_w.x, y: pl.goal.p_goal_w.y, yaw: pl.goal.yaw_goal_w }),
            strategy: cfg.affordance.contact.strategy,
            contact_point: plan.map(|pl| pl.contacts.iter().map(|(s, q)| (s.name(), parr(q))).collect()),
            push_point: plan.map(|pl| arr(&pl.p_push_b)),
            spline: plan.map_or_else(Vec::new, |pl| pl.spline.samples(n).iter().map(arr).collect()),
            spline_dt_s: plan.filter(|_| n >= 2).map(|pl| pl.spline.duration_s() / (n - 1) as f64),
            waypoints: plan.map_or_else(Vec::new, |pl| pl.spline.waypoints().iter().map(arr).collect()),
            timings_ms: run.timings,
        }
    }

    /// A few lines for a person.
    pub fn summary(&self, cloud: &str) -> String {
        let mut s = format!(
            "{cloud}: {} points ({} non-finite dropped, {} kept), {} ground, {} object(s)\n",
            self.points,
            self.dropped_points,
            self.kept_points,
            self.ground_points,
            self.clusters.len()
        );
        let (Some(t), Some(choice)) = (self.target, &self.target_choice) else {
            s += "no target: no object in view\n";
            return s + &self.timing_line();
        };
        let c = &self.clusters[t];
        let why = if choice.candidates == 1 { "the only object".to_string() } else { format!("nearest of {}", choice.candidates) };
        s += &format!(
            "target #{t} ({why}) at {:.2} m: centroid ({:.3}, {:.3}, {:.3}), {:.2} × {:.2} × {:.2} m, {} points\n",
            choice.distance_m, c.centroid[0], c.centroid[1], c.centroid[2], c.extent[0], c.extent[1], c.extent[2], c.points
        );
        match (self.slope_deg, self.slope_dir) {
            (Some(deg), Some(d)) => s += &format!("slope {deg:.2}°, rising toward {:.1}°\n", d[1].atan2(d[0]).to_degrees()),
            (Some(deg), None) => s += &format!("slope {deg:.2}° (level)\n"),
            _ => s += "slope unknown (no ground around the target)\n",
        }
        if let (Some(g), Some(h)) = (&self.base_goal, self.push_heading_deg) {
            s += &format!("base goal: x {:.3} m, y {:.3} m, yaw {:.1}° (base frame); push heading {h:.1}°\n", g.x, g.y, g.yaw.to_degrees());
        }
        if let (Some(cp), Some(pp)) = (&self.contact_point, self.push_point) {
            if let Some(q) = cp.get(self.strategy.name()) {
                s += &format!("contact ({}): ({:.3}, {:.3}, {:.3}); push point at the goal: ({:.3}, {:.3}, {:.3})\n", self.strategy, q[0], q[1], q[2], pp[0], pp[1], pp[2]);
            }
            s += &format!("spline: {} samples; WP0..WP3", self.spline.len());
            for w in &self.waypoints {
                s += &format!(" ({:.3}, {:.3}, {:.3})", w[0], w[1], w[2]);
            }
            s += "\n";
        }
        s + &self.timing_line()
    }

    fn timing_line(&self) -> String {
        let t = &self.timings_ms;
        format!(
            "timings: normals {:.2} ms, segmentation {:.2}, clustering {:.2}, slope {:.2}, affordance {:.2}, total {:.2} ms\n",
            t.normals, t.segmentation, t.clustering, t.slope, t.affordance, t.total
        )
    }
}

/// Fails if any number in `value` is missing where a number belongs (serde_json writes NaN and ±∞
/// as null): the only nulls allowed are the report's optional fields.
fn check_finite(value: &serde_json::Value, path: &str, nullable: bool) -> Result<()> {
    use serde_json::Value;
    match value {
        Value::Null if !nullable => bail!("internal error: non-finite value at {path}"),
        Value::Array(items) => items.iter().enumerate().try_for_each(|(i, v)| check_finite(v, &format!("{path}[{i}]"), false)),
        Value::Object(map) => map.iter().try_for_each(|(k, v)| {
            // Optional fields are Option<…> in the report; everything else must be a value.
            let optional = matches!(
                k.as_str(),
                "target" | "target_choice" | "slope_deg" | "slope_dir" | "push_heading_deg" | "heading_source" | "base_goal"
                    | "base_goal_world" | "contact_point" | "push_point" | "spline_dt_s" | "height_m"
            );
            check_finite(v, &format!("{path}.{k}"), optional)
        }),
        _ => Ok(()),
    }
}

/// Runs `felis perceive`.
pub fn run(args: Args) -> Result<()> {
    let cfg = args.config()?;
    let raw = read_cloud(&args.cloud)?;
    let robot = RobotPose::default();
    let run = pipeline::run(&raw, &robot, &cfg)?;
    let report = PerceiveReport::new(&run, &cfg, &robot);
    if args.json {
        let value = serde_json::to_value(&report)?;
        check_finite(&value, "$", false)?;
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        print!("{}", report.summary(&args.cloud.display().to_string()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::synthetic::{self, SceneSpec};

    fn report_of(raw: &[Point3<f64>]) -> PerceiveReport {
        let cfg = PipelineConfig::default();
        let run = pipeline::run(raw, &RobotPose::default(), &cfg).unwrap();
        PerceiveReport::new(&run, &cfg, &RobotPose::default())
    }

    #[test]
    fn report_of_a_rock_is_complete_and_finite() {
        let raw = synthetic::generate(&SceneSpec::rock_on_slope(8000, 3)).points;
        let r = report_of(&raw);
        let v = serde_json::to_value(&r).unwrap();
        check_finite(&v, "$", false).unwrap();
        assert_eq!(v["target"], 0);
        assert_eq!(v["contact_point"].as_object().unwrap().len(), 3);
        assert_eq!(v["spline"].as_array().unwrap().len(), 41);
        assert_eq!(v["waypoints"].as_array().unwrap().len(), 4);
        for k in ["normals", "segmentation", "clustering", "slope", "affordance"] {
            assert!(v["timings_ms"][k].as_f64().is_some(), "{k}");
        }
        let s = r.summary("x.pcd");
        assert!(s.contains("target #0") && s.contains("base goal"), "{s}");
    }

    #[test]
    fn report_without_target_is_well_formed() {
        let r = report_of(&[Point3::new(f64::NAN, 0.0, 0.0); 5]);
        let v = serde_json::to_value(&r).unwrap();
        check_finite(&v, "$", false).unwrap();
        assert_eq!((v["points"].as_u64(), v["dropped_points"].as_u64()), (Some(5), Some(5)));
        assert!(v["target"].is_null() && v["base_goal"].is_null());
        assert!(r.summary("x.pcd").contains("no target"));
    }

    #[test]
    fn check_finite_catches_nan() {
        let v = serde_json::json!({"clusters": [{"centroid": [1.0, null, 2.0], "height_m": null}], "target": null});
        assert!(check_finite(&v, "$", false).unwrap_err().to_string().contains("$.clusters[0].centroid[1]"));
        let ok = serde_json::json!({"clusters": [{"height_m": null}], "target": null});
        assert!(check_finite(&ok, "$", false).is_ok());
    }

    #[test]
    fn crop_and_sense_parse() {
        assert_eq!(parse_crop("0,-1,-2,3,1,0.5").unwrap(), CropBox { min: [0.0, -1.0, -2.0], max: [3.0, 1.0, 0.5] });
        assert!(parse_crop("1,2,3").is_err() && parse_crop("a,b,c,d,e,f").is_err());
        assert_eq!(parse_push_sense("uphill"), Ok(PushSense::Uphill));
        assert!(parse_push_sense("sideways").is_err());
    }
}
