//! What a run loop hands the recorder: one typed [`Sample`] per call, owning its data (it crosses
//! to the writer thread), plus the trial's [`TrialMeta`] and [`TrialMetrics`] (paper IV dataset:
//! object features, target base poses, target foot poses, base odometry, joint positions, contact
//! forces). The JSON channels serialise these structs as they are; `topics` holds their schemas.

use std::collections::BTreeMap;

use felis_shared::modes::Mode;
use nalgebra::{Point3, Rotation2, Vector3};
use serde::{Deserialize, Serialize};

use super::topics::Topic;
use crate::affordance::PipelineRun;
use crate::control::TickReport;
use crate::control::supervisor::Fault;
use crate::go2::{NUM_FEET, NUM_JOINTS};
use crate::robot::LowCmd;
use crate::sim::Truth;
use crate::sim::lidar::{HitObject, LidarScan};

/// Who the trial is and where it ran; written as the file's `felis.trial` metadata record.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TrialMeta {
    /// Scenario name (`assets/scenarios/NAME.toml`) or a free label for a real-robot trial.
    pub scenario: String,
    /// Seed of the world's random draws.
    pub seed: u64,
    /// `sim` or `robot`.
    pub source: String,
    /// The command that ran the trial (`sim`, `mission`, `serve`).
    pub command: String,
    /// Terrain slope of the world, degrees (truth; `None` on the real robot).
    pub slope_deg: Option<f64>,
    /// Anything else worth keeping (key → value).
    pub extra: BTreeMap<String, String>,
}

impl TrialMeta {
    /// The metadata record's key/value map.
    pub fn to_metadata(&self) -> BTreeMap<String, String> {
        let mut m = self.extra.clone();
        m.insert("scenario".into(), self.scenario.clone());
        m.insert("seed".into(), self.seed.to_string());
        m.insert("source".into(), self.source.clone());
        m.insert("command".into(), self.command.clone());
        if let Some(s) = self.slope_deg {
            m.insert("slope_deg".into(), s.to_string());
        }
        m.insert("felis_version".into(), env!("CARGO_PKG_VERSION").into());
        m.insert("schema_version".into(), super::SCHEMA_VERSION.to_string());
        m
    }
}

/// Joint states, SDK order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointStates {
    /// Joint positions, rad.
    pub q: [f64; NUM_JOINTS],
    /// Joint velocities, rad/s.
    pub dq: [f64; NUM_JOINTS],
    /// Joint torques (applied in sim, estimated on the robot), N·m.
    pub tau: [f64; NUM_JOINTS],
    /// The command in force, when the loop knows it.
    pub cmd: Option<JointCommand>,
}

/// The per-motor command (`LowCmd`), SDK order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointCommand {
    /// Motor enabled.
    pub enabled: [bool; NUM_JOINTS],
    /// Position targets, rad.
    pub q: [f64; NUM_JOINTS],
    /// Velocity targets, rad/s.
    pub dq: [f64; NUM_JOINTS],
    /// Stiffness, N·m/rad.
    pub kp: [f64; NUM_JOINTS],
    /// Damping, N·m·s/rad.
    pub kd: [f64; NUM_JOINTS],
    /// Feed-forward torque, N·m.
    pub tau_ff: [f64; NUM_JOINTS],
}

impl From<&LowCmd> for JointCommand {
    fn from(c: &LowCmd) -> Self {
        Self { enabled: c.enabled, q: c.q, dq: c.dq, kp: c.kp, kd: c.kd, tau_ff: c.tau }
    }
}

impl JointStates {
    /// From the simulator's truth and the command in force.
    pub fn from_truth(t: &Truth, cmd: Option<&LowCmd>) -> Self {
        Self { q: t.q, dq: t.dq, tau: t.tau, cmd: cmd.map(JointCommand::from) }
    }
}

/// Contact forces of the feet and of the front-right leg on the rock.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FootForces {
    /// Normal force per foot (FR, FL, RR, RL), N: what the Go2's foot sensors report.
    pub normal_n: [f64; NUM_FEET],
    /// Contact force per foot, world frame, N (truth; zeros when unknown).
    pub force_w: [[f64; 3]; NUM_FEET],
    /// Magnitude of the contact force between the front-right leg and the rock, N.
    pub fr_rock_n: f64,
}

impl FootForces {
    /// From the simulator's truth.
    pub fn from_truth(t: &Truth) -> Self {
        Self { normal_n: t.foot_force, force_w: t.foot_force_w, fr_rock_n: t.fr_rock_force_n }
    }
}

/// A pose in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WorldPose {
    /// Position, world frame, m.
    pub p_w: [f64; 3],
    /// Orientation, world frame, quaternion (w, x, y, z).
    pub q_wxyz: [f64; 4],
}

/// Which base odometry a pose is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum OdomSource {
    /// Simulator ground truth (or motion capture).
    Truth,
    /// The state estimator's output.
    Estimate,
}

/// The state estimator's view beside its pose (`/odom/estimate/state`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EstimateState {
    /// Estimated base velocity, base frame, m/s.
    pub v_b: [f64; 3],
    /// Estimated ground height under the base, world frame, m.
    pub ground_z_m: f64,
    /// Contact probability per foot (FR, FL, RR, RL).
    pub contact_probability: [f64; NUM_FEET],
    /// Stance decision per foot.
    pub stance: [bool; NUM_FEET],
    /// Standard deviations of the position and velocity errors (largest axis), m and m/s.
    pub position_std_m: f64,
    pub velocity_std_mps: f64,
}

impl EstimateState {
    /// From the estimate and the estimator's diagnostics.
    pub fn new(s: &crate::robot::BaseState, d: &crate::robot::EstimateHealth) -> Self {
        Self { v_b: s.v_base_b, ground_z_m: s.ground_z_m, contact_probability: d.contact_probability, stance: d.stance, position_std_m: d.position_std_m, velocity_std_mps: d.velocity_std_mps }
    }
}

/// Base velocities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaseTwist {
    /// Linear velocity, world frame, m/s.
    pub v_w: [f64; 3],
    /// Linear velocity, base frame, m/s.
    pub v_b: [f64; 3],
    /// Angular velocity, base frame, rad/s.
    pub w_b: [f64; 3],
    /// Gravity direction in the base frame (unit).
    pub gravity_b: [f64; 3],
}

impl BaseTwist {
    /// From the simulator's truth.
    pub fn from_truth(t: &Truth) -> Self {
        Self { v_w: t.v_base_w, v_b: t.v_base_b, w_b: t.w_base_b, gravity_b: t.g_proj_b }
    }
}

/// The transform tree of one instant: world → base → feet, world → rock.
#[derive(Debug, Clone, PartialEq)]
pub struct Frames {
    /// Base pose in the world.
    pub base: WorldPose,
    /// Foot sphere centres, world frame, m (published in the base frame, rotation identity).
    pub feet_w: [[f64; 3]; NUM_FEET],
    /// Rock pose, when the world has one.
    pub rock: Option<WorldPose>,
}

impl Frames {
    /// From the simulator's truth.
    pub fn from_truth(t: &Truth) -> Self {
        let rock = match (t.p_rock_w, t.q_rock_w) {
            (Some(p_w), Some(q_wxyz)) => Some(WorldPose { p_w, q_wxyz }),
            _ => None,
        };
        Self { base: WorldPose { p_w: t.p_base_w, q_wxyz: t.q_base_w }, feet_w: t.p_feet_w, rock }
    }
}

/// A LiDAR cloud with the truth label of each point.
#[derive(Debug, Clone, PartialEq)]
pub struct Cloud {
    /// Frame of the points (`world` for the simulator's deskewed clouds).
    pub frame: String,
    /// Points, m.
    pub points: Vec<[f32; 3]>,
    /// Per point: 0 terrain, 1 rock, 2 other (see [`hit_label`]).
    pub hits: Vec<u8>,
}

/// The `hit` field value of a return.
pub fn hit_label(h: HitObject) -> u8 {
    match h {
        HitObject::Terrain => 0,
        HitObject::Rock => 1,
        HitObject::Other => 2,
    }
}

impl Cloud {
    /// The world-frame points of a simulated scan.
    pub fn world_from_scan(scan: &LidarScan) -> Self {
        Self { frame: "world".into(), points: scan.points_w.clone(), hits: scan.hits.iter().map(|h| hit_label(*h)).collect() }
    }
}

/// A fault as recorded: the console protocol's type (same fields, same JSON), so a recorded
/// fault and a streamed one are one thing.
pub use felis_shared::protocol::FaultInfo;

impl From<&Fault> for FaultInfo {
    fn from(f: &Fault) -> Self {
        Self { time_s: f.time_s, cause: f.cause.to_string(), from: f.from, to: f.to }
    }
}

/// The FSM's state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlState {
    /// Mode now.
    pub mode: Mode,
    /// go2_rl_ws `controller_mode` string of `mode`.
    pub label: String,
    /// Mode before this tick.
    pub prev_mode: Mode,
    /// The fault that switched the mode this tick.
    pub fault: Option<FaultInfo>,
    /// The most recent fault.
    pub last_fault: Option<FaultInfo>,
    /// What drives the mode: `controller` (the FSM) or `fixed-stand` (a PD hold, no FSM).
    pub driver: String,
}

impl ControlState {
    /// From a controller tick.
    pub fn from_tick(r: &TickReport, last_fault: Option<&Fault>) -> Self {
        Self {
            mode: r.mode,
            label: r.mode.label().into(),
            prev_mode: r.prev_mode,
            fault: r.fault.as_ref().map(FaultInfo::from),
            last_fault: last_fault.map(FaultInfo::from),
            driver: "controller".into(),
        }
    }

    /// A constant mode held without the FSM (`felis sim` holds StandPos with the stand gains).
    pub fn fixed(mode: Mode) -> Self {
        Self { mode, label: mode.label().into(), prev_mode: mode, fault: None, last_fault: None, driver: "fixed-stand".into() }
    }
}

/// A mission phase change.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhaseChange {
    /// The phase entered (its snake_case name in the JSON).
    pub phase: felis_shared::mission::Phase,
    /// Free detail.
    pub detail: String,
}

/// A policy's observation or action vector, as the policy saw or produced it (`f32`, the ONNX
/// tensors' type; written with the shortest decimal that reads back to the same `f32`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolicyVector {
    /// Policy name (`locomotion`, `navigation`, `pedipulation`).
    pub policy: String,
    /// The vector, in the policy's own order (Isaac Lab order for joints).
    pub values: Vec<f32>,
}

impl PolicyVector {
    /// `values` of policy `policy`.
    pub fn new(policy: &str, values: &[f32]) -> Self {
        Self { policy: policy.into(), values: values.to_vec() }
    }
}

/// The perceived target object (paper IV "object features").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectFeatures {
    /// Index among the clusters.
    pub cluster: usize,
    /// Centroid, world frame, m.
    pub centroid_w: [f64; 3],
    /// Axis-aligned box, world frame, m.
    pub aabb_min_w: [f64; 3],
    /// See `aabb_min_w`.
    pub aabb_max_w: [f64; 3],
    /// Axis-aligned extent, m.
    pub extent_m: [f64; 3],
    /// Oriented box centre, world frame, m.
    pub obb_centre_w: [f64; 3],
    /// Oriented box axes (columns), world frame.
    pub obb_axes_w: [[f64; 3]; 3],
    /// Oriented box half extents, m.
    pub obb_half_extents_m: [f64; 3],
    /// Points in the cluster.
    pub points: usize,
    /// Highest point above the local ground, m.
    pub height_m: Option<f64>,
    /// Slope of the local ground under the object, degrees.
    pub local_slope_deg: Option<f64>,
    /// The slope arrow's foot: the centroid projected onto the local ground, world frame, m.
    #[serde(default)]
    pub ground_origin_w: Option<[f64; 3]>,
    /// Unit ascent (uphill) direction of the local ground, world xy (`None` on level ground).
    #[serde(default)]
    pub ascent_dir_xy: Option<[f64; 2]>,
    /// Unit normal of the local ground, world frame.
    #[serde(default)]
    pub ground_normal_w: Option<[f64; 3]>,
    /// Distance from the robot to the centroid, m.
    pub distance_m: f64,
    /// Clusters that were candidates.
    pub candidates: usize,
}

/// Algorithm 1's base-pose goal (paper III-C "target base pose").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetBasePose {
    /// Goal position, world frame, m.
    pub p_goal_w: [f64; 3],
    /// Goal yaw, world frame, rad.
    pub yaw_goal_w: f64,
    /// Goal position in the robot's base frame at planning time (x, y), m.
    pub p_goal_b: [f64; 2],
    /// Goal yaw relative to the robot at planning time, rad.
    pub yaw_goal_b: f64,
    /// Push heading ψ, world frame, rad.
    pub push_heading_w: f64,
    /// Where ψ came from (`slope`, or a fallback).
    pub heading_source: String,
}

/// A contact point of one strategy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactPoint {
    /// Strategy.
    pub strategy: felis_shared::mission::Strategy,
    /// Point, world frame, m.
    pub p_w: [f64; 3],
}

/// Target foot poses: contacts, p_push and Algorithm 2's trajectory (paper III-C).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetFootPoses {
    /// Strategy feeding the spline.
    pub strategy: felis_shared::mission::Strategy,
    /// Every strategy's contact point.
    pub contacts: Vec<ContactPoint>,
    /// p_push after clamping: x, y in the goal base frame, z above the ground, m.
    pub p_push_b: [f64; 3],
    /// WP0..WP3 in the goal base frame (x, y; z above the ground), m.
    pub waypoints_b: [[f64; 3]; 4],
    /// WP0..WP3 in the world frame, m.
    pub waypoints_w: [[f64; 3]; 4],
    /// The spline sampled evenly over its duration, goal base frame, m.
    pub spline_b: Vec<[f64; 3]>,
    /// The same samples in the world frame, m.
    pub spline_w: Vec<[f64; 3]>,
    /// T, s.
    pub duration_s: f64,
}

/// One cluster's oriented box, for the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ClusterBox {
    /// Box centre, world frame, m.
    pub centre_w: [f64; 3],
    /// Box axes (columns), world frame.
    pub axes_w: [[f64; 3]; 3],
    /// Half extents, m.
    pub half_extents_m: [f64; 3],
    /// Points in it.
    pub points: usize,
    /// Is it the target.
    pub target: bool,
}

/// What perception and the affordance found on one cloud.
#[derive(Debug, Clone, PartialEq)]
pub struct PerceptionSnapshot {
    /// Frame of everything below (`world`).
    pub frame: String,
    /// Cleaned points, m.
    pub points: Vec<[f32; 3]>,
    /// Per point: 0 ground, 1 object not clustered, 2 target cluster, 3 other cluster.
    pub labels: Vec<u8>,
    /// Per point: cluster index or −1.
    pub cluster_of: Vec<i32>,
    /// Clusters, largest first.
    pub clusters: Vec<ClusterBox>,
    /// The target's features.
    pub object: Option<ObjectFeatures>,
    /// The base-pose goal.
    pub base_pose: Option<TargetBasePose>,
    /// The foot targets.
    pub foot: Option<TargetFootPoses>,
}

/// Spline samples kept in `/affordance/target_foot_poses` and drawn in the scene.
pub const SPLINE_SAMPLES: usize = 41;

fn arr(p: &Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

fn varr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

impl PerceptionSnapshot {
    /// Extracts what is recorded from a pipeline run on a cloud in frame `frame` (the cloud's frame
    /// is the world of Algorithm 1).
    pub fn from_run(run: &PipelineRun, frame: &str) -> Self {
        let p = &run.perception;
        let target = p.target.map(|t| t.index);
        let n = p.cloud.points.len();
        let mut labels: Vec<u8> = p.is_ground.iter().map(|&g| if g { 0 } else { 1 }).collect();
        labels.resize(n, 1);
        let mut cluster_of = vec![-1i32; n];
        for (ci, c) in p.clusters.iter().enumerate() {
            for &i in &c.indices {
                if i < n {
                    cluster_of[i] = ci as i32;
                    labels[i] = if Some(ci) == target { 2 } else { 3 };
                }
            }
        }
        let clusters = p
            .clusters
            .iter()
            .enumerate()
            .map(|(ci, c)| {
                let o = &c.features.obb;
                ClusterBox {
                    centre_w: arr(&o.centre),
                    axes_w: std::array::from_fn(|k| varr(&o.axes.column(k).into_owned())),
                    half_extents_m: varr(&o.half_extents),
                    points: c.features.point_count,
                    target: Some(ci) == target,
                }
            })
            .collect();
        let object = match (p.target, p.target_cluster()) {
            (Some(choice), Some(c)) => {
                let f = &c.features;
                Some(ObjectFeatures {
                    cluster: choice.index,
                    centroid_w: arr(&f.centroid),
                    aabb_min_w: arr(&f.aabb.min),
                    aabb_max_w: arr(&f.aabb.max),
                    extent_m: varr(&f.aabb.extent()),
                    obb_centre_w: arr(&f.obb.centre),
                    obb_axes_w: std::array::from_fn(|k| varr(&f.obb.axes.column(k).into_owned())),
                    obb_half_extents_m: varr(&f.obb.half_extents),
                    points: f.point_count,
                    height_m: c.height_m,
                    local_slope_deg: c.ground.map(|g| g.slope_rad().to_degrees()),
                    ground_origin_w: c.ground.map(|g| [f.centroid.x, f.centroid.y, g.z_at(f.centroid.x, f.centroid.y)]),
                    ascent_dir_xy: c.ground.and_then(|g| g.ascent_dir_xy()).map(|d| [d.x, d.y]),
                    ground_normal_w: c.ground.map(|g| varr(&g.n_ground.into_inner())),
                    distance_m: choice.distance_m,
                    candidates: choice.candidates,
                })
            }
            _ => None,
        };
        let (base_pose, foot) = match &run.plan {
            Some(plan) => {
                let g = &plan.goal;
                let base_pose = TargetBasePose {
                    p_goal_w: varr(&g.p_goal_w),
                    yaw_goal_w: g.yaw_goal_w,
                    p_goal_b: [g.p_goal_b.x, g.p_goal_b.y],
                    yaw_goal_b: g.yaw_goal_b,
                    push_heading_w: plan.push_heading_w,
                    heading_source: serde_json::to_value(plan.heading_source)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_owned))
                        .unwrap_or_else(|| format!("{:?}", plan.heading_source)),
                };
                // Goal base frame → world: rotate x, y by the goal yaw about the goal; z is above the
                // target's local ground (its lowest point when the ground is unknown), as plan() uses.
                let cluster = p.clusters.get(plan.target);
                let floor_z = cluster.map_or(0.0, |c| c.features.aabb.min.z);
                let ground = cluster.and_then(|c| c.ground);
                let rot = Rotation2::new(g.yaw_goal_w);
                let to_world = |v: &Vector3<f64>| {
                    let xy = rot * v.xy() + g.p_goal_w.xy();
                    let z0 = ground.map_or(floor_z, |gr| gr.z_at(xy.x, xy.y));
                    [xy.x, xy.y, z0 + v.z]
                };
                let wps = plan.spline.waypoints();
                let samples = plan.spline.samples(SPLINE_SAMPLES);
                let foot = TargetFootPoses {
                    strategy: plan.strategy,
                    contacts: plan.contacts.iter().map(|(s, p)| ContactPoint { strategy: *s, p_w: arr(p) }).collect(),
                    p_push_b: varr(&plan.p_push_b),
                    waypoints_b: wps.map(|w| varr(&w)),
                    waypoints_w: wps.map(|w| to_world(&w)),
                    spline_b: samples.iter().map(varr).collect(),
                    spline_w: samples.iter().map(to_world).collect(),
                    duration_s: plan.spline.duration_s(),
                };
                (Some(base_pose), Some(foot))
            }
            None => (None, None),
        };
        Self {
            frame: frame.into(),
            points: p.cloud.points.iter().map(|q| [q.x as f32, q.y as f32, q.z as f32]).collect(),
            labels,
            cluster_of,
            clusters,
            object,
            base_pose,
            foot,
        }
    }
}

/// Everything a trial's index row holds besides the file (fields a run does not produce stay
/// `None`: they are written empty, never guessed).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TrialMetrics {
    /// Scenario.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Recorded seconds of the run's clock.
    pub duration_s: Option<f64>,
    /// Terrain slope of the world, degrees (truth).
    pub slope_deg: Option<f64>,
    /// Slope perception measured under the target, degrees.
    pub perceived_slope_deg: Option<f64>,
    /// Target object extent (axis-aligned), m.
    pub object_extent_m: Option<[f64; 3]>,
    /// Target object centroid, world frame, m.
    pub object_centroid_w: Option<[f64; 3]>,
    /// Points on the target object.
    pub object_points: Option<usize>,
    /// Target base pose (x, y, yaw), world frame, m and rad.
    pub target_base_pose: Option<[f64; 3]>,
    /// Base pose reached when navigation ended (x, y, yaw), world frame.
    pub achieved_base_pose: Option<[f64; 3]>,
    /// Contact strategy.
    pub strategy: Option<String>,
    /// The strategy's contact point, world frame, m.
    pub contact_point_w: Option<[f64; 3]>,
    /// Foot tracking error at WP0..WP3, m (paper Table III).
    pub waypoint_errors_m: Option<[f64; 4]>,
    /// Largest FR-leg/rock contact force over the trial, N.
    pub max_force_n: Option<f64>,
    /// Rock displacement over the trial (start → end), m.
    pub displacement_m: Option<f64>,
    /// Push efficiency (as the mission defines it).
    pub efficiency: Option<f64>,
    /// How the trial ended: `done` or `failed` (`None`: a run that is not a mission).
    #[serde(default)]
    pub outcome: Option<String>,
    /// Why a failed trial stopped: `<phase>: <reason>`.
    #[serde(default)]
    pub failure: Option<String>,
}

impl TrialMetrics {
    /// Fills the perception-derived fields from a snapshot.
    pub fn with_perception(mut self, s: &PerceptionSnapshot) -> Self {
        if let Some(o) = &s.object {
            self.perceived_slope_deg = o.local_slope_deg;
            self.object_extent_m = Some(o.extent_m);
            self.object_centroid_w = Some(o.centroid_w);
            self.object_points = Some(o.points);
        }
        if let Some(b) = &s.base_pose {
            self.target_base_pose = Some([b.p_goal_w[0], b.p_goal_w[1], b.yaw_goal_w]);
        }
        if let Some(f) = &s.foot {
            self.strategy = Some(f.strategy.name().to_string());
            self.contact_point_w = f.contacts.iter().find(|c| c.strategy == f.strategy).map(|c| c.p_w);
        }
        self
    }
}

/// One thing to record at one time.
#[derive(Debug, Clone, PartialEq)]
// The largest variant, `Joints`, is also the most frequent (every control tick): boxing it would
// allocate per tick to shrink the rare ones.
#[allow(clippy::large_enum_variant)]
pub enum Sample {
    /// `/joint_states`.
    Joints(JointStates),
    /// `/foot_forces`.
    Feet(FootForces),
    /// `/odom/truth` or `/odom/estimate`.
    Odometry(OdomSource, WorldPose),
    /// `/odom/truth/twist`.
    Twist(BaseTwist),
    /// `/odom/estimate/state`.
    Estimate(EstimateState),
    /// `/tf`.
    Frames(Frames),
    /// `/lidar/points`.
    Lidar(Cloud),
    /// `/control/state`.
    Control(ControlState),
    /// `/mission/phase`.
    Mission(PhaseChange),
    /// `/policy/observation`.
    Observation(PolicyVector),
    /// `/policy/action`.
    Action(PolicyVector),
    /// `/perception/points`, `/perception/scene` and the three `/affordance/*` topics.
    Perception(Box<PerceptionSnapshot>),
    /// `/trial/metrics` (normally written by `Recorder::finish`).
    Metrics(Box<TrialMetrics>),
}

impl Sample {
    /// The topics this sample is written to.
    pub fn topics(&self) -> &'static [Topic] {
        use Topic::*;
        match self {
            Sample::Joints(_) => &[JointStates],
            Sample::Feet(_) => &[FootForces],
            Sample::Odometry(OdomSource::Truth, _) => &[OdomTruth],
            Sample::Odometry(OdomSource::Estimate, _) => &[OdomEstimate],
            Sample::Twist(_) => &[BaseTwist],
            Sample::Estimate(_) => &[EstimateState],
            Sample::Frames(_) => &[Tf],
            Sample::Lidar(_) => &[LidarPoints],
            Sample::Control(_) => &[ControlState],
            Sample::Mission(_) => &[MissionPhase],
            Sample::Observation(_) => &[PolicyObservation],
            Sample::Action(_) => &[PolicyAction],
            Sample::Perception(_) => &[PerceptionPoints, PerceptionScene, AffordanceObject, AffordanceBasePose, AffordanceFootPoses],
            Sample::Metrics(_) => &[TrialMetrics],
        }
    }
}
