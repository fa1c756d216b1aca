//! `felis replay FILE.mcap --bind ADDR:PORT`: serves the operator console from a recording instead
//! of the live simulator (issue 9 "Replay": play, pause, seek, speed; the console shows that it is
//! a replay and disables robot commands). Same hub, routes and WebSocket protocol as `felis serve`
//! (issue 7), so the console needs nothing else: only the source of the frames changes.
//!
//! The file is read once with `record::reader` (bad files: a clear error, or a partial replay whose
//! warnings go to the console in every [`ReplayStatus`]); every message of ours is decoded up front
//! into a [`ReplayEvent`]. A thread drives `record::reader::Player` on a 20 ms wall tick: it applies
//! the events the playhead passed to a [`ReplayModel`] (latest joints, pose, forces, FSM state,
//! perception), and publishes telemetry on each tick that passed a message (50 Hz of wall time at
//! 0.25× and faster; every 0.5 s while paused), the newest cloud, the scene when perception changed
//! and the replay status. Seeking rebuilds the model from the start up to the new playhead (the
//! events are already decoded, so this is a pass over plain structs).
//!
//! The 3D robot: when the recording's `felis.trial` metadata names a scenario this build has, the
//! world is rebuilt from scenario + seed (deterministic, the same world bit for bit) and the recorded
//! base pose, joint angles and rock pose are put into it (MuJoCo forward kinematics) to place every
//! geom; otherwise the robot is drawn as its trunk and four feet, with a warning.
//!
//! Robot commands (FSM requests, velocity, mission, world reset) are refused with
//! [`REPLAY_REFUSAL`]; every verdict in the telemetry is `Refusal::Replay`.

use std::path::Path;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use felis_shared::modes::{Mode, Request, RequestVerdict, Refusal};
use felis_shared::protocol::{
    BaseGoal, ClusterBox, Command, ContactPoint, ControlStatus, GeomInfo, GeomRole, Hello, LabelSource, MissionMetrics, MissionStage,
    Outcome, PointCloud, PointLabel, Pose, Rates, ReplayControl, ReplayStatus, Reply, RobotState, Scene, ServerMsg, Shape, SlopeArrow, SplineView,
    Telemetry, Terrain, TraceSample, Traces, MAX_WARNINGS, REPLAY_SPEED_RANGE,
};
use foxglove::messages as fg;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::hub::{self, ApiPose, ApiState, ApiVerdict, Hub, PendingCommand, lock};
use super::model::{self, DrawModel};
use crate::record::reader::{self, Decoded, Player, RecordedMessage, Recording};
use crate::record::samples::{BaseTwist, ControlState, FootForces, JointStates, ObjectFeatures, TargetBasePose, TargetFootPoses, WorldPose};
use crate::record::Topic;
use crate::sim::{Scenario, World};

/// Why robot commands are refused in a replay.
pub const REPLAY_REFUSAL: &str = "replay of a recording: robot commands are disabled (there is no robot; use play, pause, seek, speed)";
/// Wall period of the replay thread, s.
pub const TICK_S: f64 = 0.02;
/// Telemetry period while paused, s (so late consoles still see the state).
const PAUSED_TELEMETRY_S: f64 = 0.5;
/// Replay status period while playing, s.
const STATUS_S: f64 = 0.2;
/// Replay status period while paused, s.
const PAUSED_STATUS_S: f64 = 1.0;

/// Why a recording cannot be replayed at all.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The file cannot be read as MCAP (empty, not MCAP, cut inside the header).
    #[error(transparent)]
    Read(#[from] reader::ReadError),
    /// Nothing in it the console can show.
    #[error("{file}: nothing the console can replay ({why}){}", warnings_suffix(.warnings))]
    NothingToReplay {
        /// The file.
        file: String,
        /// Why.
        why: String,
        /// The reader's warnings.
        warnings: Vec<String>,
    },
}

fn warnings_suffix(w: &[String]) -> String {
    if w.is_empty() { String::new() } else { format!("; warnings: {}", w.join("; ")) }
}

/// The feet and the rock of one `/tf` message.
#[derive(Debug, Clone, PartialEq)]
pub struct TfFrames {
    /// Base pose in the world.
    pub base: WorldPose,
    /// Foot centres, world frame (SDK leg order), when all four were present.
    pub feet_w: Option<[[f64; 3]; 4]>,
    /// Rock pose.
    pub rock: Option<WorldPose>,
}

/// One decoded message the console can use.
#[derive(Debug, Clone, PartialEq)]
// The largest variant, `Joints`, is also the most frequent; boxing it would allocate per message.
#[allow(clippy::large_enum_variant)]
pub enum ReplayEvent {
    /// `/joint_states`.
    Joints(JointStates),
    /// `/foot_forces`.
    Feet(FootForces),
    /// `/odom/truth` (or `/odom/estimate` when there is no truth).
    Odom(WorldPose),
    /// `/odom/truth/twist`.
    Twist(BaseTwist),
    /// `/tf`.
    Tf(TfFrames),
    /// `/control/state`.
    Control(ControlState),
    /// `/mission/phase` (phase name).
    Mission(felis_shared::mission::Phase),
    /// `/lidar/points` (decoded when published: the message index).
    Lidar,
    /// `/perception/points` (decoded when published).
    PerceptionPoints,
    /// `/affordance/object`.
    Object(ObjectFeatures),
    /// `/affordance/target_base_pose`.
    BasePose(TargetBasePose),
    /// `/affordance/target_foot_poses`.
    FootPoses(TargetFootPoses),
}

fn pose_of(p: &Option<fg::Pose>) -> Option<WorldPose> {
    let p = p.as_ref()?;
    let (t, q) = (p.position?, p.orientation?);
    Some(WorldPose { p_w: [t.x, t.y, t.z], q_wxyz: [q.w, q.x, q.y, q.z] })
}

fn tf_frames(f: &fg::FrameTransforms) -> Option<TfFrames> {
    let find = |parent: &str, child: &str| f.transforms.iter().find(|t| t.parent_frame_id == parent && t.child_frame_id == child);
    let to_pose = |t: &fg::FrameTransform| {
        let (p, q) = (t.translation?, t.rotation?);
        Some(WorldPose { p_w: [p.x, p.y, p.z], q_wxyz: [q.w, q.x, q.y, q.z] })
    };
    let base = to_pose(find("world", "base")?)?;
    let rot = quat(&base.q_wxyz);
    let p_base = Vector3::from(base.p_w);
    let mut feet_w = [[0.0; 3]; 4];
    let mut all = true;
    for (i, name) in crate::go2::FOOT_NAMES.iter().enumerate() {
        match find("base", name).and_then(|t| t.translation) {
            Some(v) => {
                let w = p_base + rot * Vector3::new(v.x, v.y, v.z);
                feet_w[i] = [w.x, w.y, w.z];
            }
            None => all = false,
        }
    }
    let rock = find("world", "rock").and_then(to_pose);
    Some(TfFrames { base, feet_w: all.then_some(feet_w), rock })
}

fn quat(q: &[f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// Why a recorded message gives no replay event.
#[derive(Debug, thiserror::Error)]
pub enum EventError {
    /// The payload does not decode as the topic's schema.
    #[error(transparent)]
    Decode(#[from] reader::DecodeError),
    /// It decoded as another kind of message than the topic carries.
    #[error("expected {0}")]
    Unexpected(&'static str),
    /// A transform tree without the base's pose in the world.
    #[error("no world → base transform")]
    NoBaseTransform,
    /// A pose missing its position or orientation.
    #[error("pose without position or orientation")]
    IncompletePose,
    /// JSON that is not the topic's sample type.
    #[error("{0}")]
    Fields(#[from] serde_json::Error),
}

/// Why the replay refuses a console's control.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// Seek to NaN or infinity.
    #[error("seek time is not finite")]
    SeekNotFinite,
    /// A speed outside [`REPLAY_SPEED_RANGE`].
    #[error("speed {x} is outside {lo}–{hi}× real time")]
    Speed {
        /// The speed asked for.
        x: f32,
        /// Slowest allowed.
        lo: f32,
        /// Fastest allowed.
        hi: f32,
    },
}

/// Decodes one message into an event (`Ok(None)`: a topic the console does not use).
pub fn event_of(m: &RecordedMessage) -> Result<Option<ReplayEvent>, EventError> {
    let Some(topic) = m.topic else { return Ok(None) };
    let json = |d: Decoded| match d {
        Decoded::Json(v) => Ok(v),
        _ => Err(EventError::Unexpected("a JSON message")),
    };
    fn typed<T: serde::de::DeserializeOwned>(v: serde_json::Value) -> Result<T, EventError> {
        Ok(serde_json::from_value(v)?)
    }
    Ok(Some(match topic {
        Topic::LidarPoints => ReplayEvent::Lidar,
        Topic::PerceptionPoints => ReplayEvent::PerceptionPoints,
        Topic::Tf => match reader::decode(topic, &m.data)? {
            Decoded::Frames(f) => match tf_frames(&f) {
                Some(t) => ReplayEvent::Tf(t),
                None => return Err(EventError::NoBaseTransform),
            },
            _ => return Err(EventError::Unexpected("frame transforms")),
        },
        Topic::OdomTruth | Topic::OdomEstimate => match reader::decode(topic, &m.data)? {
            Decoded::Pose(p) => match pose_of(&p.pose) {
                Some(p) => ReplayEvent::Odom(p),
                None => return Err(EventError::IncompletePose),
            },
            _ => return Err(EventError::Unexpected("a pose")),
        },
        Topic::JointStates => ReplayEvent::Joints(typed(json(reader::decode(topic, &m.data)?)?)?),
        Topic::FootForces => ReplayEvent::Feet(typed(json(reader::decode(topic, &m.data)?)?)?),
        Topic::BaseTwist => ReplayEvent::Twist(typed(json(reader::decode(topic, &m.data)?)?)?),
        Topic::ControlState => ReplayEvent::Control(typed(json(reader::decode(topic, &m.data)?)?)?),
        Topic::MissionPhase => ReplayEvent::Mission(typed::<crate::record::samples::PhaseChange>(json(reader::decode(topic, &m.data)?)?)?.phase),
        Topic::AffordanceObject => ReplayEvent::Object(typed(json(reader::decode(topic, &m.data)?)?)?),
        Topic::AffordanceBasePose => ReplayEvent::BasePose(typed(json(reader::decode(topic, &m.data)?)?)?),
        Topic::AffordanceFootPoses => ReplayEvent::FootPoses(typed(json(reader::decode(topic, &m.data)?)?)?),
        Topic::PerceptionScene | Topic::PolicyObservation | Topic::PolicyAction | Topic::TrialMetrics | Topic::EstimateState => return Ok(None),
    }))
}

/// A recording ready to replay: its messages, their events, its world.
pub struct ReplaySource {
    /// File name for the console.
    pub file: String,
    /// Closed properly.
    pub complete: bool,
    /// Scenario and seed from `felis.trial` (empty / 0 when absent).
    pub scenario: String,
    /// See `scenario`.
    pub seed: u64,
    /// Raw messages (clouds are decoded from them when published).
    pub messages: Vec<RecordedMessage>,
    /// One event per message (`None`: not used or not decodable).
    pub events: Vec<Option<ReplayEvent>>,
    /// Everything odd, for the console (at most [`MAX_WARNINGS`]).
    pub warnings: Vec<String>,
    /// The rebuilt world, when the scenario is known.
    pub world: Option<World>,
}

impl ReplaySource {
    /// Reads and decodes `path`.
    pub fn load(path: &Path) -> Result<Self, ReplayError> {
        let rec = Recording::open(path)?;
        let file = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
        Self::from_recording(&rec, &file)
    }

    /// Decodes a recording already read.
    pub fn from_recording(rec: &Recording, file: &str) -> Result<Self, ReplayError> {
        let scan = rec.scan(true);
        let mut warnings = scan.summary.warnings.clone();
        let mut failures = std::collections::BTreeMap::<String, (u64, String)>::new();
        // The console shows truth where the recording has it; the estimate's pose only stands in.
        let has_truth = scan.messages.iter().any(|m| m.topic == Some(Topic::OdomTruth));
        let events: Vec<Option<ReplayEvent>> = scan
            .messages
            .iter()
            .map(|m| match event_of(m) {
                Ok(Some(ReplayEvent::Odom(_))) if has_truth && m.topic == Some(Topic::OdomEstimate) => None,
                Ok(e) => e,
                Err(e) => {
                    let f = failures.entry(m.topic_name.clone()).or_insert_with(|| (0, e.to_string()));
                    f.0 += 1;
                    None
                }
            })
            .collect();
        for (topic, (n, e)) in failures {
            warnings.push(format!("{topic}: {n} messages not shown ({e})"));
        }
        let state_events = events.iter().flatten().filter(|e| matches!(e, ReplayEvent::Odom(_) | ReplayEvent::Tf(_) | ReplayEvent::Joints(_))).count();
        if state_events == 0 {
            let why = if scan.messages.is_empty() {
                "no messages".to_string()
            } else if !scan.summary.felis {
                "a foreign MCAP: no Felis channel".to_string()
            } else {
                "no robot pose or joint state (/odom/truth, /tf, /joint_states)".to_string()
            };
            return Err(ReplayError::NothingToReplay { file: file.into(), why, warnings });
        }
        let trial = scan.summary.metadata.get("felis.trial");
        let scenario = trial.and_then(|t| t.get("scenario")).cloned().unwrap_or_default();
        let seed = trial.and_then(|t| t.get("seed")).and_then(|s| s.parse().ok()).unwrap_or(0);
        let world = match Scenario::load(&scenario) {
            Ok(sc) => match crate::sim::world::settle_rock(sc.draw(seed)).and_then(World::new) {
                Ok(w) => Some(w),
                Err(e) => {
                    warnings.push(format!("the world of scenario {scenario} seed {seed} could not be rebuilt ({e}): the robot is drawn as its trunk and feet"));
                    None
                }
            },
            Err(e) => {
                warnings.push(format!("scenario `{scenario}` is not in this build ({e}): the robot is drawn as its trunk and feet, no rock, level terrain"));
                None
            }
        };
        if warnings.len() > MAX_WARNINGS {
            let more = warnings.len() - (MAX_WARNINGS - 1);
            warnings.truncate(MAX_WARNINGS - 1);
            warnings.push(format!("… and {more} more warnings (felis replay FILE --summary lists them)"));
        }
        Ok(Self { file: file.into(), complete: scan.summary.complete, scenario, seed, messages: scan.messages, events, warnings, world })
    }
}

/// What the playhead has passed: the latest value of everything the console shows.
#[derive(Debug, Clone, Default)]
pub struct ReplayModel {
    /// Latest joint states.
    pub joints: Option<JointStates>,
    /// Latest foot forces.
    pub feet: Option<FootForces>,
    /// Latest base pose.
    pub odom: Option<WorldPose>,
    /// Latest twist.
    pub twist: Option<BaseTwist>,
    /// Latest transform tree.
    pub tf: Option<TfFrames>,
    /// Latest FSM state.
    pub control: Option<ControlState>,
    /// Latest mission phase.
    pub mission: Option<felis_shared::mission::Phase>,
    /// Message index of the newest cloud not yet published.
    pub pending_lidar: Option<usize>,
    /// Message index of the newest perception cloud.
    pub perception_points: Option<usize>,
    /// Latest object features.
    pub object: Option<ObjectFeatures>,
    /// Latest target base pose.
    pub base_pose: Option<TargetBasePose>,
    /// Latest foot targets.
    pub foot_poses: Option<TargetFootPoses>,
    /// Perception changed since the scene was last published.
    pub scene_dirty: bool,
    /// First rock position seen.
    pub rock_start: Option<[f64; 3]>,
    /// Largest FR-leg/rock force so far.
    pub peak_fr_n: f64,
}

impl ReplayModel {
    /// Applies message `i`'s event.
    pub fn apply(&mut self, i: usize, ev: &ReplayEvent) {
        match ev {
            ReplayEvent::Joints(j) => self.joints = Some(j.clone()),
            ReplayEvent::Feet(f) => {
                self.peak_fr_n = self.peak_fr_n.max(f.fr_rock_n);
                self.feet = Some(f.clone());
            }
            ReplayEvent::Odom(p) => self.odom = Some(*p),
            ReplayEvent::Twist(t) => self.twist = Some(t.clone()),
            ReplayEvent::Tf(t) => {
                if let Some(r) = &t.rock {
                    self.rock_start.get_or_insert(r.p_w);
                }
                self.tf = Some(t.clone());
            }
            ReplayEvent::Control(c) => self.control = Some(c.clone()),
            ReplayEvent::Mission(p) => self.mission = Some(*p),
            ReplayEvent::Lidar => self.pending_lidar = Some(i),
            ReplayEvent::PerceptionPoints => {
                self.perception_points = Some(i);
                self.scene_dirty = true;
            }
            ReplayEvent::Object(o) => {
                self.object = Some(o.clone());
                self.scene_dirty = true;
            }
            ReplayEvent::BasePose(b) => {
                self.base_pose = Some(b.clone());
                self.scene_dirty = true;
            }
            ReplayEvent::FootPoses(f) => {
                self.foot_poses = Some(f.clone());
                self.scene_dirty = true;
            }
        }
    }

    /// The base pose (odometry, else `/tf`).
    pub fn base(&self) -> Option<WorldPose> {
        self.odom.or(self.tf.as_ref().map(|t| t.base))
    }

    /// The recorded mode (Idle before any control state).
    pub fn mode(&self) -> Mode {
        self.control.as_ref().map_or(Mode::Idle, |c| c.mode)
    }

    /// The scene of the latest perception run (`points`: the perception cloud's x, y, z, cluster, label).
    pub fn scene(&self, revision: u32, points: Option<&[([f32; 3], i32, u8)]>, time_s: f64) -> Scene {
        let f3 = |p: &[f64; 3]| p.map(|v| v as f32);
        let mut clusters: Vec<ClusterBox> = Vec::new();
        if let Some(pts) = points {
            let mut by: std::collections::BTreeMap<i32, (ClusterBox, [f64; 3])> = std::collections::BTreeMap::new();
            for (p, c, label) in pts {
                if *c < 0 {
                    continue;
                }
                let e = by.entry(*c).or_insert_with(|| {
                    (ClusterBox { aabb_min: *p, aabb_max: *p, centroid: [0.0; 3], points: 0, height_m: None, is_target: false }, [0.0; 3])
                });
                for k in 0..3 {
                    e.0.aabb_min[k] = e.0.aabb_min[k].min(p[k]);
                    e.0.aabb_max[k] = e.0.aabb_max[k].max(p[k]);
                    e.1[k] += p[k] as f64;
                }
                e.0.points += 1;
                e.0.is_target |= *label == 2;
            }
            for (_, (mut b, sum)) in by {
                b.centroid = sum.map(|s| (s / b.points.max(1) as f64) as f32);
                if b.is_target {
                    b.height_m = self.object.as_ref().and_then(|o| o.height_m).map(|h| h as f32);
                }
                clusters.push(b);
            }
            clusters.sort_by_key(|c| std::cmp::Reverse(c.points));
        }
        if clusters.is_empty()
            && let Some(o) = &self.object
        {
            clusters.push(ClusterBox {
                aabb_min: f3(&o.aabb_min_w),
                aabb_max: f3(&o.aabb_max_w),
                centroid: f3(&o.centroid_w),
                points: o.points as u32,
                height_m: o.height_m.map(|h| h as f32),
                is_target: true,
            });
        }
        let goal = self.base_pose.as_ref().map(|b| BaseGoal {
            p_w: f3(&b.p_goal_w),
            yaw_w: b.yaw_goal_w as f32,
            push_heading_w: b.push_heading_w as f32,
            from_slope: b.heading_source == "slope",
        });
        let (contacts, chosen, spline) = match &self.foot_poses {
            Some(f) => (
                f.contacts.iter().map(|c| ContactPoint { strategy: c.strategy, p_w: f3(&c.p_w) }).take(16).collect(),
                Some(f.strategy),
                Some(SplineView {
                    samples_w: f.spline_w.iter().take(protocol_max_list()).map(f3).collect(),
                    waypoints_w: f.waypoints_w.map(|w| f3(&w)),
                    duration_s: f.duration_s as f32,
                }),
            ),
            None => (Vec::new(), None, None),
        };
        // The slope arrow from the recorded object's local ground (files written before these
        // fields existed have none).
        let slope = self.object.as_ref().and_then(|o| {
            Some(SlopeArrow {
                origin: f3(&o.ground_origin_w?),
                ascent_dir_xy: o.ascent_dir_xy.map(|d| [d[0] as f32, d[1] as f32]),
                slope_rad: o.local_slope_deg?.to_radians() as f32,
                normal: f3(&o.ground_normal_w?),
            })
        });
        Scene {
            revision,
            cloud_time_s: time_s,
            cloud_points: points.map_or(0, |p| p.len() as u32),
            clusters,
            slope,
            goal,
            contacts,
            chosen,
            spline,
            perception_ms: 0.0,
            note: Some("replayed from a recording".into()),
        }
    }
}

fn protocol_max_list() -> usize {
    felis_shared::protocol::MAX_LIST
}

/// The console's cloud of a recorded `/lidar/points` (truth labels) or `/perception/points`.
pub fn console_cloud(m: &RecordedMessage, origin: [f32; 3]) -> Option<PointCloud> {
    let topic = m.topic?;
    let Ok(Decoded::Cloud(c)) = reader::decode(topic, &m.data) else { return None };
    let pts = reader::cloud_points(&c);
    let points: Vec<[f32; 3]> = pts.iter().map(|p| p.0).collect();
    let (labels, source): (Vec<PointLabel>, LabelSource) = if topic == Topic::LidarPoints {
        let l = pts
            .iter()
            .map(|p| match p.2 {
                0 => PointLabel::Ground,
                1 => PointLabel::Object,
                2 => PointLabel::Noise,
                _ => PointLabel::Unlabelled,
            })
            .collect();
        (l, LabelSource::Truth)
    } else {
        let l = pts
            .iter()
            .map(|p| match p.2 {
                0 => PointLabel::Ground,
                2 | 3 => PointLabel::Object,
                1 => PointLabel::Noise,
                _ => PointLabel::Unlabelled,
            })
            .collect();
        (l, LabelSource::Perceived)
    };
    Some(PointCloud::quantise(reader::secs(m.log_time_ns), origin, &points, &labels, source))
}

/// How the robot is drawn.
enum Body {
    /// The rebuilt world and its drawable geoms.
    World(Box<World>, DrawModel),
    /// Trunk box and four foot spheres.
    Simple(Vec<GeomInfo>),
}

impl Body {
    fn new(world: Option<World>) -> Self {
        match world {
            Some(w) => {
                let draw = DrawModel::of(&w);
                Body::World(Box::new(w), draw)
            }
            None => {
                let mut g = vec![GeomInfo { name: "trunk".into(), shape: Shape::Box { half: [0.19, 0.047, 0.057] }, rgba: [0.75, 0.75, 0.8, 1.0], role: GeomRole::Robot }];
                for (i, name) in crate::go2::FOOT_NAMES.iter().enumerate() {
                    let role = if i == crate::go2::FR_FOOT { GeomRole::FrFoot } else { GeomRole::Leg };
                    g.push(GeomInfo { name: (*name).into(), shape: Shape::Sphere { r: 0.022 }, rgba: [0.3, 0.3, 0.35, 1.0], role });
                }
                Body::Simple(g)
            }
        }
    }

    fn geoms(&self) -> Vec<GeomInfo> {
        match self {
            Body::World(_, d) => d.geoms.clone(),
            Body::Simple(g) => g.clone(),
        }
    }

    fn terrain(&self) -> Terrain {
        match self {
            Body::World(w, _) => model::terrain_of(w),
            Body::Simple(_) => Terrain { slope_rad: 0.0, ascent_azimuth_rad: 0.0 },
        }
    }

    fn poses(&mut self, m: &ReplayModel) -> Vec<Pose> {
        let base = m.base().unwrap_or(WorldPose { p_w: [0.0; 3], q_wxyz: [1.0, 0.0, 0.0, 0.0] });
        let pose = |p: &WorldPose| Pose { p: p.p_w.map(|v| v as f32), q_wxyz: p.q_wxyz.map(|v| v as f32) };
        match self {
            Body::World(w, draw) => {
                let ids = w.ids().clone();
                let data = w.data_mut();
                let qpos = data.qpos_mut();
                qpos[ids.base_qpos..ids.base_qpos + 3].copy_from_slice(&base.p_w);
                qpos[ids.base_qpos + 3..ids.base_qpos + 7].copy_from_slice(&base.q_wxyz);
                if let Some(j) = &m.joints {
                    for (k, &a) in ids.joint_qpos.iter().enumerate() {
                        qpos[a] = j.q[k];
                    }
                }
                if let (Some(rock), Some(r)) = (ids.rock, m.tf.as_ref().and_then(|t| t.rock)) {
                    qpos[rock.qpos..rock.qpos + 3].copy_from_slice(&r.p_w);
                    qpos[rock.qpos + 3..rock.qpos + 7].copy_from_slice(&r.q_wxyz);
                }
                data.forward();
                draw.poses(w)
            }
            Body::Simple(_) => {
                let mut out = vec![pose(&base)];
                let feet = m.tf.as_ref().and_then(|t| t.feet_w).unwrap_or([base.p_w; 4]);
                out.extend(feet.iter().map(|f| Pose { p: f.map(|v| v as f32), q_wxyz: [1.0, 0.0, 0.0, 0.0] }));
                out
            }
        }
    }
}

/// Options of a replay.
#[derive(Debug, Clone)]
pub struct ReplayOptions {
    /// Start playing at once.
    pub play: bool,
    /// Initial speed.
    pub speed: f64,
    /// Loop at the end.
    pub repeat: bool,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        Self { play: true, speed: 1.0, repeat: false }
    }
}

/// The replay thread's state.
pub struct ReplayLoop {
    hub: Arc<Hub>,
    src: ReplaySource,
    order: Vec<usize>,
    player: Player,
    model: ReplayModel,
    body: Body,
    opts: ReplayOptions,
    scene_revision: u32,
    telemetry_frames: u64,
    current_speed: f64,
}

fn now_unix_us() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_micros() as u64)
}

impl ReplayLoop {
    /// Prepares a replay of `src` into `hub` (which must be fresh: the loop takes its command queue).
    pub fn new(hub: Arc<Hub>, mut src: ReplaySource, opts: ReplayOptions) -> anyhow::Result<Self> {
        let mut player = Player::new(&src.messages);
        let speed = opts.speed.clamp(REPLAY_SPEED_RANGE.0 as f64, REPLAY_SPEED_RANGE.1 as f64);
        player.set_speed(speed);
        if opts.play {
            player.play();
        }
        let mut order: Vec<usize> = (0..src.messages.len()).collect();
        order.sort_by_key(|&i| src.messages[i].log_time_ns);
        let body = Body::new(src.world.take());
        let s = Self {
            hub,
            order,
            player,
            model: ReplayModel::default(),
            body,
            opts,
            scene_revision: 0,
            telemetry_frames: 0,
            current_speed: speed,
            src,
        };
        s.publish_hello();
        s.publish_status();
        Ok(s)
    }

    fn publish_hello(&self) {
        let mut capabilities = vec![
            format!("REPLAY of {} (scenario {}, seed {})", self.src.file, self.src.scenario, self.src.seed),
            "robot commands: disabled (a recording)".to_string(),
        ];
        if matches!(self.body, Body::Simple(_)) {
            capabilities.push("robot drawn as trunk + feet (world not rebuilt)".into());
        }
        let hello = Hello {
            server_version: env!("CARGO_PKG_VERSION").to_string(),
            scenario: self.src.scenario.clone(),
            seed: self.src.seed,
            world_revision: 0,
            terrain: self.body.terrain(),
            geoms: self.body.geoms(),
            rates: Rates { control_hz: 200.0, telemetry_hz: (1.0 / TICK_S) as f32, cloud_hz: 10.0, perception_hz: 0.0 },
            capabilities,
        };
        if let Some(f) = hub::encode(&ServerMsg::Hello(hello)) {
            self.hub.hello.send_replace(Some(f));
        }
    }

    /// The replay's status now.
    pub fn status(&self) -> ReplayStatus {
        let (a, b) = self.player.range_ns();
        ReplayStatus {
            file: self.src.file.clone(),
            start_s: reader::secs(a),
            end_s: reader::secs(b),
            position_s: reader::secs(self.player.position_ns()),
            playing: self.player.is_playing(),
            speed: self.speed(),
            complete: self.src.complete,
            warnings: self.src.warnings.clone(),
        }
    }

    fn speed(&self) -> f32 {
        self.current_speed as f32
    }

    fn publish_status(&self) {
        if let Some(f) = hub::encode(&ServerMsg::Replay(self.status())) {
            self.hub.replay.send_replace(Some(f));
        }
    }

    /// Rebuilds the model from the start up to the playhead (after a seek).
    fn rebuild_model(&mut self) {
        let t = self.player.position_ns();
        self.model = ReplayModel::default();
        for &i in &self.order {
            if self.src.messages[i].log_time_ns >= t {
                break;
            }
            if let Some(ev) = &self.src.events[i] {
                self.model.apply(i, ev);
            }
        }
        lock(&self.hub.traces).clear();
        self.hub.publish_msg(&ServerMsg::Traces(Traces { samples: Vec::new() }));
    }

    fn control(&mut self, c: ReplayControl) -> Result<(), ControlError> {
        match c {
            ReplayControl::Play => {
                if self.player.at_end() {
                    let (a, _) = self.player.range_ns();
                    self.player.seek(a);
                    self.rebuild_model();
                }
                self.player.play();
            }
            ReplayControl::Pause => self.player.pause(),
            ReplayControl::Seek { t_s } => {
                if !t_s.is_finite() {
                    return Err(ControlError::SeekNotFinite);
                }
                self.player.seek(crate::record::writer::to_ns(t_s));
                self.rebuild_model();
            }
            ReplayControl::Speed { x } => {
                let (lo, hi) = REPLAY_SPEED_RANGE;
                if !(x.is_finite() && (lo..=hi).contains(&x)) {
                    return Err(ControlError::Speed { x, lo, hi });
                }
                self.player.set_speed(x as f64);
                self.current_speed = x as f64;
            }
        }
        Ok(())
    }

    fn drain_commands(&mut self, commands: &std::sync::mpsc::Receiver<PendingCommand>) -> bool {
        let mut changed = false;
        while let Ok(PendingCommand { id, cmd, reply }) = commands.try_recv() {
            let outcome = match cmd {
                Command::Replay(c) => match self.control(c) {
                    Ok(()) => {
                        changed = true;
                        Outcome::Accepted(self.model.mode())
                    }
                    Err(why) => Outcome::Refused(why.to_string()),
                },
                Command::Request(_)
                | Command::Velocity { .. }
                | Command::MissionStart
                | Command::MissionAbort
                | Command::ResetScenario { .. }
                | Command::TakeControl
                | Command::ReleaseControl
                | Command::AnswerTakeover { .. } => Outcome::Refused(REPLAY_REFUSAL.into()),
            };
            if let Some(f) = hub::encode(&ServerMsg::Reply(Reply { id, outcome })) {
                reply.try_send(f).ok();
            }
        }
        // A kill on the kill lane: a recording has no robot to kill.
        for (id, reply) in self.hub.take_kills().unwrap_or_default() {
            if let Some(f) = hub::encode(&ServerMsg::Reply(Reply { id, outcome: Outcome::Refused(REPLAY_REFUSAL.into()) })) {
                reply.try_send(f).ok();
            }
        }
        changed
    }

    /// Runs until the hub says stop.
    pub fn run(mut self) {
        let Some(commands) = self.hub.take_commands() else {
            tracing::error!("the command queue was already taken; replay not started");
            return;
        };
        let mut last = Instant::now();
        let mut last_telemetry = f64::NEG_INFINITY;
        let mut last_status = f64::NEG_INFINITY;
        let started = Instant::now();
        let mut first = true;
        let mut was_playing = self.player.is_playing();
        while !self.hub.stopping() {
            let now = Instant::now();
            let dt = now.duration_since(last).as_secs_f64();
            last = now;
            let wall_s = started.elapsed().as_secs_f64();
            let changed = self.drain_commands(&commands);
            let passed: Vec<usize> = self.player.advance(dt).into_owned();
            for &i in &passed {
                if let Some(ev) = &self.src.events[i] {
                    self.model.apply(i, ev);
                }
            }
            if self.player.at_end() && self.opts.repeat {
                let (a, _) = self.player.range_ns();
                self.player.seek(a);
                self.rebuild_model();
                self.player.play();
            }
            let playing = self.player.is_playing();
            if first || changed || !passed.is_empty() || wall_s - last_telemetry >= PAUSED_TELEMETRY_S {
                self.publish_frame();
                last_telemetry = wall_s;
            }
            let period = if playing { STATUS_S } else { PAUSED_STATUS_S };
            if first || changed || playing != was_playing || wall_s - last_status >= period {
                self.publish_status();
                last_status = wall_s;
            }
            first = false;
            was_playing = playing;
            let spent = now.elapsed().as_secs_f64();
            std::thread::sleep(Duration::from_secs_f64((TICK_S - spent).max(0.001)));
        }
        tracing::info!(frames = self.telemetry_frames, "replay thread stopped");
    }

    /// Publishes telemetry, the newest cloud and the scene when it changed.
    fn publish_frame(&mut self) {
        let t_s = reader::secs(self.player.position_ns());
        let base = self.model.base();
        let origin = base.map_or([0.0; 3], |b| b.p_w.map(|v| v as f32));
        if let Some(i) = self.model.pending_lidar.take()
            && let Some(c) = console_cloud(&self.src.messages[i], origin)
        {
            self.hub.publish_msg(&ServerMsg::Cloud(c));
        }
        if self.model.scene_dirty {
            self.model.scene_dirty = false;
            self.scene_revision = self.scene_revision.wrapping_add(1);
            let msg = self.model.perception_points.map(|i| &self.src.messages[i]);
            let pts = msg.and_then(|m| match reader::decode(Topic::PerceptionPoints, &m.data) {
                Ok(Decoded::Cloud(c)) => Some(reader::cloud_points(&c)),
                _ => None,
            });
            if let Some(m) = msg
                && let Some(c) = console_cloud(m, origin)
            {
                self.hub.publish_msg(&ServerMsg::Cloud(c));
            }
            let scene = self.model.scene(self.scene_revision, pts.as_deref(), msg.map_or(t_s, |m| reader::secs(m.log_time_ns)));
            *lock(&self.hub.goal) = scene.goal;
            if let Some(f) = hub::encode(&ServerMsg::Scene(scene)) {
                self.hub.scene.send_replace(Some(f));
            }
        }
        let telemetry = self.telemetry(t_s);
        self.hub.push_trace(TraceSample {
            time_s: t_s,
            fr_foot_w: telemetry.robot.feet_w[crate::go2::FR_FOOT],
            fr_force_n: telemetry.robot.fr_foot_force_n,
            foot_target_err_m: None,
            vx: [telemetry.robot.v_base_b[0], 0.0],
        });
        let api = ApiState {
            scenario: self.src.scenario.clone(),
            seed: self.src.seed,
            world_revision: 0,
            tick: telemetry.tick,
            time_s: t_s,
            mode: telemetry.control.mode,
            allowed_requests: telemetry
                .control
                .allowed
                .iter()
                .map(|v| ApiVerdict { request: v.request, allowed: v.is_allowed(), reason: v.refusal.as_ref().map(|r| r.to_string()) })
                .collect(),
            mission_phase: telemetry.mission_stage.phase(),
            mission_stage: telemetry.mission_stage.label(),
            mission: telemetry.metrics.clone(),
            mission_preset: None,
            robot_pose: ApiPose {
                p: telemetry.robot.base.p,
                q_wxyz: telemetry.robot.base.q_wxyz,
                yaw_rad: base.map_or(0.0, |b| model::yaw_of(&b.q_wxyz) as f32),
            },
            last_fault: telemetry.control.last_fault.clone(),
            control_loop: *lock(&self.hub.loop_stats),
            clients: self.hub.client_count() as u32,
            lease: self.hub.lease_status(),
            replay: Some(self.status()),
            recording: None,
            robot: crate::robot::LinkHealth { kind: "replay", ..Default::default() },
        };
        *lock(&self.hub.api_state) = Some(api);
        self.hub.publish_msg(&ServerMsg::Telemetry(telemetry));
        self.telemetry_frames += 1;
    }

    fn telemetry(&mut self, t_s: f64) -> Telemetry {
        let m = &self.model;
        let f32s = |a: &[f64; 3]| a.map(|v| v as f32);
        let base = m.base().unwrap_or(WorldPose { p_w: [0.0; 3], q_wxyz: [1.0, 0.0, 0.0, 0.0] });
        let feet_w = m.tf.as_ref().and_then(|t| t.feet_w).map_or([f32s(&base.p_w); 4], |f| f.map(|p| f32s(&p)));
        let mode = m.mode();
        let robot = RobotState {
            base: Pose { p: f32s(&base.p_w), q_wxyz: base.q_wxyz.map(|v| v as f32) },
            v_base_b: m.twist.as_ref().map_or([0.0; 3], |t| f32s(&t.v_b)),
            w_base_b: m.twist.as_ref().map_or([0.0; 3], |t| f32s(&t.w_b)),
            cmd_vel: [0.0; 3],
            q: m.joints.as_ref().map_or([0.0; 12], |j| j.q.map(|v| v as f32)),
            dq: m.joints.as_ref().map_or([0.0; 12], |j| j.dq.map(|v| v as f32)),
            foot_force: m.feet.as_ref().map_or([0.0; 4], |f| f.normal_n.map(|v| v as f32)),
            fr_foot_force_n: m.feet.as_ref().map_or(0.0, |f| f.fr_rock_n as f32),
            feet_w,
            fr_foot_target_w: None,
            geom_poses: Vec::new(),
        };
        let goal = m.base_pose.as_ref();
        let metrics = MissionMetrics {
            goal_distance_m: goal.map(|g| (g.p_goal_w[0] - base.p_w[0]).hypot(g.p_goal_w[1] - base.p_w[1]) as f32),
            goal_heading_err_rad: goal.map(|g| crate::sim::scenario::wrap_angle(g.yaw_goal_w - model::yaw_of(&base.q_wxyz)) as f32),
            rock_displacement_m: match (m.rock_start, m.tf.as_ref().and_then(|t| t.rock)) {
                (Some(a), Some(b)) => Some((a[0] - b.p_w[0]).hypot(a[1] - b.p_w[1]) as f32),
                _ => None,
            },
            peak_fr_force_n: m.peak_fr_n as f32,
            foot_target_err_m: None,
            awaiting: None,
            failure: None,
        };
        let control = ControlStatus {
            mode,
            allowed: Request::BY_PRIORITY.iter().map(|&r| RequestVerdict { request: r, refusal: Some(Refusal::Replay) }).collect(),
            last_fault: m.control.as_ref().and_then(|c| c.last_fault.clone()),
            good_stand: false,
            walking_ready: false,
            pedipulation_ready: false,
            autonomy_armed: false,
        };
        let mission_stage = m.mission.map_or(MissionStage::Unavailable, MissionStage::At);
        let mut robot = robot;
        robot.geom_poses = self.body.poses(&self.model);
        Telemetry {
            tick: (self.player.position_ns() / 5_000_000),
            time_s: t_s,
            sent_unix_us: now_unix_us(),
            robot,
            control,
            mission_stage,
            metrics,
        }
    }
}

/// Starts the replay thread of `src` into `hub`.
pub fn spawn(hub: Arc<Hub>, src: ReplaySource, opts: ReplayOptions) -> anyhow::Result<JoinHandle<()>> {
    let replay = ReplayLoop::new(hub, src, opts)?;
    Ok(std::thread::Builder::new().name("felis-replay".into()).spawn(move || replay.run())?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clouds_with_bad_strides_give_no_points() {
        let c = fg::PointCloud { point_stride: 2, fields: vec![], data: vec![0; 10].into(), ..Default::default() };
        assert!(reader::cloud_points(&c).is_empty());
    }
}
