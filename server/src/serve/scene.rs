//! The console's view of perception and the affordance on the live LiDAR cloud (paper V "Vision",
//! paper III-C and Algorithms 1–2): two threads behind the control loop.
//!
//! - The **labeller** takes each 10 Hz cloud, labels every point from the latest perception run
//!   (ground / object / noise of the perceived point in the same 3 cm voxel; the cloud holds the last
//!   second of world-fixed returns, so most points were perceived as they are), quantises it and
//!   publishes it; every `1 / perception_hz` it hands a cloud to the perceiver if that one is idle.
//! - The **perceiver** (lowest CPU priority) runs `affordance::pipeline::run` on it (perception,
//!   then Algorithm 1's goal, the contact point of every strategy and Algorithm 2's spline), publishes
//!   the exactly labelled cloud and the scene primitives, and replaces the label model.
//!
//! The cloud is in the world frame and the robot pose fed to Algorithm 1 is the robot's
//! `BaseState` at the scan (`MissionRobot::base_state`: the estimate on a real robot).

use std::collections::HashMap;
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use felis_shared::protocol::{
    BaseGoal, ClusterBox, ContactPoint, LabelSource, PointCloud, PointLabel, Scene, ServerMsg, SlopeArrow, SplineView,
};
use nalgebra::{Point3, Quaternion, Rotation2, UnitQuaternion, Vector2};

use super::hub::{self, Hub, lock};
use crate::affordance::pipeline::{self, PipelineConfig, PipelineRun};
use crate::affordance::RobotPose;

/// A cloud on its way to the scene thread.
pub struct CloudJob {
    /// Sim time of the scan, s.
    pub time_s: f64,
    /// Points, world frame, m.
    pub points_w: Vec<[f32; 3]>,
    /// Base position, world frame, m.
    pub p_base_w: [f64; 3],
    /// Base orientation (w, x, y, z).
    pub q_base_w: [f64; 4],
    /// World revision it belongs to.
    pub world_revision: u32,
}

/// Voxel edge of the label model, m.
pub const LABEL_VOXEL_M: f32 = 0.03;

/// Labels of the latest perceived cloud, by voxel.
#[derive(Debug, Default)]
pub struct LabelModel {
    /// World revision it belongs to.
    pub world_revision: u32,
    voxels: HashMap<[i32; 3], PointLabel>,
}

fn voxel(p: &[f32; 3]) -> [i32; 3] {
    p.map(|v| (v / LABEL_VOXEL_M).floor() as i32)
}

/// Object outranks ground outranks noise when one voxel holds several.
fn rank(l: PointLabel) -> u8 {
    match l {
        PointLabel::Object => 3,
        PointLabel::Ground => 2,
        PointLabel::Noise => 1,
        PointLabel::Unlabelled => 0,
    }
}

impl LabelModel {
    /// The model of a labelled cloud.
    pub fn new(world_revision: u32, points: &[[f32; 3]], labels: &[PointLabel]) -> Self {
        let mut voxels: HashMap<[i32; 3], PointLabel> = HashMap::with_capacity(points.len());
        for (p, &l) in points.iter().zip(labels) {
            let e = voxels.entry(voxel(p)).or_insert(l);
            if rank(l) > rank(*e) {
                *e = l;
            }
        }
        Self { world_revision, voxels }
    }

    /// The label of a point (unlabelled where nothing was perceived).
    pub fn label(&self, p: &[f32; 3]) -> PointLabel {
        self.voxels.get(&voxel(p)).copied().unwrap_or(PointLabel::Unlabelled)
    }
}

/// Per-point labels of a perception run, over its cleaned cloud.
pub fn labels_of(run: &PipelineRun) -> Vec<PointLabel> {
    let p = &run.perception;
    let mut labels: Vec<PointLabel> =
        p.is_ground.iter().map(|&g| if g { PointLabel::Ground } else { PointLabel::Noise }).collect();
    for c in &p.clusters {
        for &i in &c.indices {
            if let Some(l) = labels.get_mut(i) {
                *l = PointLabel::Object;
            }
        }
    }
    labels
}

fn f3(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

/// The scene primitives of a perception run, world frame.
pub fn scene_of(run: &PipelineRun, cfg: &PipelineConfig, revision: u32, cloud_time_s: f64, perception_ms: f32) -> Scene {
    scene_for(run, run.plan.as_ref(), cfg, revision, cloud_time_s, perception_ms)
}

/// The scene primitives of a perception run with the plan `plan` (a live mission's adopted plan,
/// which may come from an earlier run than `run`), world frame.
pub fn scene_for(run: &PipelineRun, plan: Option<&crate::affordance::Plan>, cfg: &PipelineConfig, revision: u32, cloud_time_s: f64, perception_ms: f32) -> Scene {
    let p = &run.perception;
    let target = plan.map(|pl| pl.target).filter(|&t| t < p.clusters.len()).or(p.target.map(|t| t.index));
    let clusters = p
        .clusters
        .iter()
        .enumerate()
        .map(|(i, c)| ClusterBox {
            aabb_min: f3(&c.features.aabb.min),
            aabb_max: f3(&c.features.aabb.max),
            centroid: f3(&c.features.centroid),
            points: c.indices.len() as u32,
            height_m: c.height_m.map(|h| h as f32),
            is_target: Some(i) == target,
        })
        .collect();
    let cluster = target.and_then(|t| p.clusters.get(t));
    let ground_z = |x: f64, y: f64| {
        cluster.map_or(0.0, |c| c.ground.map_or(c.features.aabb.min.z, |g| g.z_at(x, y)))
    };
    let slope = cluster.and_then(|c| {
        let g = c.ground?;
        let o = c.features.centroid;
        let n = g.n_ground;
        Some(SlopeArrow {
            origin: [o.x as f32, o.y as f32, g.z_at(o.x, o.y) as f32],
            ascent_dir_xy: g.ascent_dir_xy().map(|d| [d.x as f32, d.y as f32]),
            slope_rad: g.slope_rad() as f32,
            normal: [n.x as f32, n.y as f32, n.z as f32],
        })
    });
    let mut scene = Scene {
        revision,
        cloud_time_s,
        cloud_points: p.cloud.points.len() as u32,
        clusters,
        slope,
        goal: None,
        contacts: Vec::new(),
        chosen: None,
        spline: None,
        perception_ms,
        note: None,
    };
    let Some(plan) = plan else {
        scene.note = Some(if p.clusters.is_empty() { "no object in the cloud".into() } else { "no plan for the target".into() });
        return scene;
    };
    let g = &plan.goal;
    let (gx, gy) = (g.p_goal_w.x, g.p_goal_w.y);
    scene.goal = Some(BaseGoal {
        p_w: [gx as f32, gy as f32, (ground_z(gx, gy) + cfg.affordance.contact.base_height_m) as f32],
        yaw_w: g.yaw_goal_w as f32,
        push_heading_w: plan.push_heading_w as f32,
        from_slope: plan.heading_source == crate::affordance::base_pose::HeadingSource::Slope,
    });
    scene.contacts = plan.contacts.iter().map(|(s, p)| ContactPoint { strategy: *s, p_w: f3(p) }).collect();
    scene.chosen = Some(plan.strategy);
    // The spline is x, y in the goal base frame (yaw only), z above the local ground.
    let rot = Rotation2::new(g.yaw_goal_w);
    let to_world = |v: &nalgebra::Vector3<f64>| {
        let xy = Vector2::new(gx, gy) + rot * Vector2::new(v.x, v.y);
        [xy.x as f32, xy.y as f32, (ground_z(xy.x, xy.y) + v.z) as f32]
    };
    let n = cfg.affordance.spline_samples.clamp(2, 512);
    let wp = plan.spline.waypoints();
    scene.spline = Some(SplineView {
        samples_w: plan.spline.samples(n).iter().map(to_world).collect(),
        waypoints_w: [to_world(&wp[0]), to_world(&wp[1]), to_world(&wp[2]), to_world(&wp[3])],
        duration_s: plan.spline.duration_s() as f32,
    });
    scene
}

/// Lowers the calling thread's CPU priority (Linux: per thread), so perception never competes with
/// the control loop.
fn lower_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: gettid and setpriority take plain integers and touch no memory of ours.
    unsafe {
        let tid = libc::syscall(libc::SYS_gettid) as libc::id_t;
        if libc::setpriority(libc::PRIO_PROCESS, tid, 19) != 0 {
            tracing::debug!("could not lower the perception thread's priority");
        }
    }
}

type SharedModel = Arc<Mutex<Option<Arc<LabelModel>>>>;

/// Starts the labeller and (unless `perception_hz` is 0) the perceiver.
pub fn spawn(hub: Arc<Hub>, clouds: Receiver<CloudJob>, perception_hz: f64) -> std::io::Result<Vec<JoinHandle<()>>> {
    let model: SharedModel = Arc::new(Mutex::new(None));
    let mut threads = Vec::new();
    let perceiver_tx = if perception_hz > 0.0 && perception_hz.is_finite() {
        let (tx, rx) = std::sync::mpsc::sync_channel::<CloudJob>(1);
        let (h, m) = (hub.clone(), model.clone());
        threads.push(std::thread::Builder::new().name("felis-perceive".into()).spawn(move || perceiver(h, rx, m))?);
        Some((tx, Duration::from_secs_f64(1.0 / perception_hz)))
    } else {
        None
    };
    threads.push(std::thread::Builder::new().name("felis-cloud".into()).spawn(move || labeller(hub, clouds, model, perceiver_tx))?);
    Ok(threads)
}

fn labeller(hub: Arc<Hub>, clouds: Receiver<CloudJob>, model: SharedModel, perceiver: Option<(SyncSender<CloudJob>, Duration)>) {
    let mut last_handed: Option<Instant> = None;
    let mut revision = 0;
    while !hub.stopping() {
        let job = match clouds.recv_timeout(Duration::from_millis(100)) {
            Ok(job) => job,
            Err(RecvTimeoutError::Timeout) => continue,
            Err(RecvTimeoutError::Disconnected) => break,
        };
        if job.world_revision != revision {
            revision = job.world_revision;
            last_handed = None;
        }
        let current = lock(&model).clone().filter(|m| m.world_revision == job.world_revision);
        let (labels, source) = match &current {
            Some(m) => (job.points_w.iter().map(|p| m.label(p)).collect::<Vec<_>>(), LabelSource::Carried),
            None => (vec![PointLabel::Unlabelled; job.points_w.len()], LabelSource::None),
        };
        let origin = job.p_base_w.map(|v| v as f32);
        hub.publish_msg(&ServerMsg::Cloud(PointCloud::quantise(job.time_s, origin, &job.points_w, &labels, source)));
        if let Some((tx, period)) = &perceiver
            && last_handed.is_none_or(|t| t.elapsed() >= *period)
        {
            match tx.try_send(job) {
                Ok(()) => last_handed = Some(Instant::now()),
                Err(TrySendError::Full(_)) => {}
                Err(TrySendError::Disconnected(_)) => break,
            }
        }
    }
}

fn perceiver(hub: Arc<Hub>, jobs: Receiver<CloudJob>, model: SharedModel) {
    lower_priority();
    let cfg = PipelineConfig::default();
    let mut revision = 0u32;
    while !hub.stopping() {
        let job = match jobs.recv_timeout(Duration::from_millis(100)) {
            Ok(job) => job,
            Err(RecvTimeoutError::Timeout) => continue,
            Err(RecvTimeoutError::Disconnected) => break,
        };
        let raw: Vec<Point3<f64>> = job.points_w.iter().map(|p| Point3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect();
        let q = job.q_base_w;
        let robot = RobotPose {
            p_w: Point3::from(job.p_base_w),
            q_w: UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
        };
        let started = Instant::now();
        let run = match pipeline::run(&raw, &robot, &cfg) {
            Ok(run) => run,
            Err(e) => {
                tracing::warn!(error = %e, "perception run failed");
                continue;
            }
        };
        let ms = started.elapsed().as_secs_f64() as f32 * 1e3;
        revision = revision.wrapping_add(1);
        let labels = labels_of(&run);
        let points: Vec<[f32; 3]> = run.perception.cloud.points.iter().map(f3).collect();
        *lock(&model) = Some(Arc::new(LabelModel::new(job.world_revision, &points, &labels)));
        let origin = job.p_base_w.map(|v| v as f32);
        hub.publish_msg(&ServerMsg::Cloud(PointCloud::quantise(job.time_s, origin, &points, &labels, LabelSource::Perceived)));
        {
            // `felis serve --record`: the run goes into the session's file (same world only).
            let mut tap = lock(&hub.perception_tap);
            if tap.handle.is_some() {
                tap.record(job.world_revision, job.time_s, crate::record::samples::PerceptionSnapshot::from_run(&run, "world"));
            }
        }
        let scene = scene_of(&run, &cfg, revision, job.time_s, ms);
        tracing::debug!(ms, clusters = scene.clusters.len(), goal = scene.goal.is_some(), "perceived");
        *lock(&hub.goal) = scene.goal;
        if let Some(frame) = hub::encode(&ServerMsg::Scene(scene)) {
            hub.scene.send_replace(Some(frame));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::synthetic::{self, SceneSpec};

    #[test]
    fn label_model_carries_labels_and_prefers_objects() {
        let pts = [[0.001, 0.001, 0.0], [0.002, 0.002, 0.0], [1.0, 1.0, 0.0]];
        let m = LabelModel::new(3, &pts, &[PointLabel::Ground, PointLabel::Object, PointLabel::Noise]);
        assert_eq!(m.label(&[0.01, 0.01, 0.01]), PointLabel::Object);
        assert_eq!(m.label(&[1.0, 1.0, 0.0]), PointLabel::Noise);
        assert_eq!(m.label(&[5.0, 5.0, 5.0]), PointLabel::Unlabelled);
    }

    #[test]
    fn synthetic_rock_gives_a_full_scene() {
        let spec = SceneSpec::rock_on_slope(8000, 3);
        let raw = synthetic::generate(&spec).points;
        let cfg = PipelineConfig::default();
        let run = pipeline::run(&raw, &RobotPose::default(), &cfg).unwrap();
        let labels = labels_of(&run);
        assert_eq!(labels.len(), run.perception.cloud.points.len());
        assert!(labels.contains(&PointLabel::Object) && labels.contains(&PointLabel::Ground));
        let scene = scene_of(&run, &cfg, 1, 0.0, 1.0);
        assert_eq!(scene.clusters.iter().filter(|c| c.is_target).count(), 1);
        assert!(scene.slope.is_some() && scene.goal.is_some());
        assert_eq!(scene.contacts.len(), 3);
        let sp = scene.spline.clone().unwrap();
        assert_eq!(sp.samples_w.len(), cfg.affordance.spline_samples);
        // WP0 and WP3 are the home position: the same point.
        let d: f32 = (0..3).map(|k| (sp.waypoints_w[0][k] - sp.waypoints_w[3][k]).powi(2)).sum::<f32>().sqrt();
        assert!(d < 1e-4);
        // The spline lies near the object (within a metre of the target's centroid).
        let c = scene.clusters.iter().find(|c| c.is_target).unwrap().centroid;
        assert!(sp.samples_w.iter().all(|p| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt() < 1.0));
        let frame = felis_shared::protocol::encode_server(&ServerMsg::Scene(scene)).unwrap();
        assert!(felis_shared::protocol::decode_server(&frame).is_ok());
    }
}
