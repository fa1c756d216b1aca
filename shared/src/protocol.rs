//! The console protocol: typed, versioned messages between `felis serve` and the operator console
//! (paper V "Sim-to-Real": the console's buttons replace the wireless controller's mode
//! confirmations; paper III-C / Algorithms 1–2: what the console draws — cloud, clusters, slope,
//! base-pose goal, contact points, push spline).
//!
//! One WebSocket binary frame carries one message: the two magic bytes `FL`, the protocol version
//! (postcard varint `u16`), then the postcard-encoded [`ServerMsg`] or [`ClientMsg`]. [`decode_server`]
//! and [`decode_client`] check, in order, the size limit, the magic, the version (a mismatch is a
//! [`ProtocolError::VersionMismatch`] naming both versions), the body and its invariants (lengths,
//! finiteness, counts); nothing here panics on bad input.
//!
//! Frames: positions are world frame (z up, metres) unless a name says otherwise; angles in radians;
//! times in seconds of controller (simulation) time unless named `*_unix_us`.

use serde::{Deserialize, Serialize};

pub use crate::mission::{MissionStage, Phase, Strategy};
use crate::modes::{Mode, Request, RequestVerdict};

/// Protocol version; bump on any change to a message's shape (v2: replay control and status,
/// truth-labelled clouds; v3: the live mission's phases, the confirmation it waits for and why it
/// failed; v4: the client's frame acknowledgements, [`ClientMsg::Ack`]; v5: the mission stage as
/// [`MissionStage`] over the one [`Phase`]; v6: the operator link — [`ClientMsg::Auth`],
/// [`ClientMsg::Heartbeat`], the lease commands, [`ServerMsg::Session`] and [`ServerMsg::Lease`]).
pub const PROTOCOL_VERSION: u16 = 6;
/// How often the operator's console sends [`ClientMsg::Heartbeat`], s.
pub const HEARTBEAT_PERIOD_S: f64 = 0.1;
/// No heartbeat from the lease holder for this long while the robot walks, pedipulates or a
/// mission runs: the server stops the robot (zero velocity, then Standing), s.
pub const DEADMAN_S: f64 = 0.5;
/// The link not back this long after the deadman stopped the robot: Damping, s.
pub const DEADMAN_DAMPING_S: f64 = 5.0;
/// How long the lease holder has to refuse a [`Command::TakeControl`] before it is granted, s.
pub const TAKEOVER_WAIT_S: f64 = 3.0;
/// Longest token and console name a client may send, bytes.
pub const MAX_TOKEN_BYTES: usize = 256;
/// See [`MAX_TOKEN_BYTES`].
pub const MAX_NAME_BYTES: usize = 64;
/// Frames the server lets a console that acknowledges ([`ClientMsg::Ack`]) be behind before it
/// drops stream frames (telemetry, clouds) for it: 4, about 65 ms of the stream, so the full
/// stream flows while acknowledgements come back within that. A console that acknowledges what it
/// has *processed* then sees recent state however slowly it draws, instead of a backlog queued in
/// the socket and the browser. Measured in headless Chromium on SwiftShader (1-3 drawn frames a
/// second, about one telemetry frame a second handed to the page): without acknowledgements the
/// page's state was 12-29 s old and growing; with them 4-9 s, not growing (`tests/browser`).
pub const ACK_WINDOW_FRAMES: u64 = 4;
/// First two bytes of every frame.
pub const MAGIC: [u8; 2] = *b"FL";
/// Largest server → client frame, bytes (a full cloud is about 0.2 MB).
pub const MAX_SERVER_FRAME_BYTES: usize = 4 * 1024 * 1024;
/// Largest client → server frame, bytes (commands are tiny).
pub const MAX_CLIENT_FRAME_BYTES: usize = 1024;
/// Most points in one [`PointCloud`].
pub const MAX_CLOUD_POINTS: usize = 65_536;
/// Most samples in a trace, a spline or a model list.
pub const MAX_LIST: usize = 8_192;
/// Cloud quantisation step, m (1 mm).
pub const CLOUD_QUANTUM_M: f32 = 0.001;
/// Most warnings in one [`ReplayStatus`].
pub const MAX_WARNINGS: usize = 64;
/// Bounds of an operator velocity command: |vx| m/s, |vy| m/s, |wz| rad/s (the ranges the
/// locomotion policy was trained on: Isaac Lab `UniformVelocityCommandCfg`, go2-facts §1.7).
pub const MAX_VELOCITY: [f32; 3] = [1.0, 1.0, 1.0];
/// Replay speeds accepted, × real time.
pub const REPLAY_SPEED_RANGE: (f32, f32) = (0.05, 20.0);

/// Why a frame was rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ProtocolError {
    /// The frame is larger than the limit for its direction.
    #[error("frame of {len} bytes exceeds the {max}-byte limit")]
    TooLarge {
        /// Frame length, bytes.
        len: usize,
        /// The limit, bytes.
        max: usize,
    },
    /// The frame does not start with the magic bytes `FL` (not a Felis frame: text, garbage).
    #[error("not a Felis frame (bad magic bytes)")]
    BadMagic,
    /// The peer speaks another protocol version: rebuild or reload the console.
    #[error("protocol version mismatch: frame is v{got}, this build speaks v{expected} (reload the console or rebuild it)")]
    VersionMismatch {
        /// Version in the frame.
        got: u16,
        /// [`PROTOCOL_VERSION`].
        expected: u16,
    },
    /// The body does not decode.
    #[error("malformed frame: {0}")]
    Malformed(String),
    /// Bytes left after the message.
    #[error("{0} trailing bytes after the message")]
    TrailingBytes(usize),
    /// The message decodes but breaks an invariant (lengths, counts, non-finite numbers).
    #[error("invalid message: {0}")]
    Invalid(String),
}

// ---------------------------------------------------------------------------------------------
// Shared geometry.

/// A rigid pose, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position, m.
    pub p: [f32; 3],
    /// Orientation, unit quaternion (w, x, y, z).
    pub q_wxyz: [f32; 4],
}

impl Pose {
    /// The identity pose at the origin.
    pub const IDENTITY: Pose = Pose { p: [0.0; 3], q_wxyz: [1.0, 0.0, 0.0, 0.0] };
}

/// A drawable primitive's shape, in its own frame (MuJoCo conventions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// Box with half extents (x, y, z), m.
    Box {
        /// Half extents, m.
        half: [f32; 3],
    },
    /// Sphere of radius r, m.
    Sphere {
        /// Radius, m.
        r: f32,
    },
    /// Capsule along local z: radius and half length of the cylinder part, m.
    Capsule {
        /// Radius, m.
        r: f32,
        /// Half length, m.
        half_len: f32,
    },
    /// Cylinder along local z: radius and half length, m.
    Cylinder {
        /// Radius, m.
        r: f32,
        /// Half length, m.
        half_len: f32,
    },
    /// Triangle mesh (the rock): vertices in the geom frame, m, and triangles as vertex indices.
    Mesh {
        /// Vertices, m.
        vertices: Vec<[f32; 3]>,
        /// Triangles.
        triangles: Vec<[u16; 3]>,
    },
}

/// What a drawable geom belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GeomRole {
    /// Robot trunk, head, hips, thighs.
    Robot,
    /// A lower leg or a foot.
    Leg,
    /// The front-right foot (the pedipulating one).
    FrFoot,
    /// The rock (the object pushed), ground truth from the simulator.
    Rock,
}

/// One drawable geom of the world model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeomInfo {
    /// Its name in the model (may be empty).
    pub name: String,
    /// Shape.
    pub shape: Shape,
    /// Colour, linear RGBA 0–1.
    pub rgba: [f32; 4],
    /// Role, for colouring and picking.
    pub role: GeomRole,
}

/// The terrain: a plane through the world origin (`felis` scenarios).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Terrain {
    /// Tilt, rad.
    pub slope_rad: f32,
    /// World azimuth of the steepest ascent, rad.
    pub ascent_azimuth_rad: f32,
}

impl Terrain {
    /// Terrain height at world (x, y), m.
    pub fn height(&self, x: f32, y: f32) -> f32 {
        self.slope_rad.tan() * (x * self.ascent_azimuth_rad.cos() + y * self.ascent_azimuth_rad.sin())
    }
}

// ---------------------------------------------------------------------------------------------
// Server → client.

/// Sent once on connect and again after a scenario reset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hello {
    /// `felis` version.
    pub server_version: String,
    /// Scenario name.
    pub scenario: String,
    /// World seed.
    pub seed: u64,
    /// Increments on every scenario reset (clients clear their traces when it changes).
    pub world_revision: u32,
    /// The terrain plane.
    pub terrain: Terrain,
    /// Drawable geoms, in the order of [`RobotState::geom_poses`].
    pub geoms: Vec<GeomInfo>,
    /// Nominal stream rates, Hz.
    pub rates: Rates,
    /// What of the pipeline runs on this server (e.g. "locomotion policy: none").
    pub capabilities: Vec<String>,
}

/// Nominal stream rates, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rates {
    /// Control loop.
    pub control_hz: f32,
    /// [`Telemetry`].
    pub telemetry_hz: f32,
    /// [`PointCloud`].
    pub cloud_hz: f32,
    /// Perception + affordance runs on the live cloud.
    pub perception_hz: f32,
}

/// The robot at one instant (sim ground truth for the pose; sensor values as the `LowState` gives them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    /// Base pose, world frame.
    pub base: Pose,
    /// Base linear velocity, base frame, m/s.
    pub v_base_b: [f32; 3],
    /// Base angular velocity, base frame, rad/s.
    pub w_base_b: [f32; 3],
    /// Velocity command in force (vx, vy base frame m/s, wz rad/s); zeros without one.
    pub cmd_vel: [f32; 3],
    /// Joint positions, SDK order, rad.
    pub q: [f32; 12],
    /// Joint velocities, SDK order, rad/s.
    pub dq: [f32; 12],
    /// Normal contact force per foot (FR, FL, RR, RL), N (`LowState.foot_force`).
    pub foot_force: [f32; 4],
    /// Contact force between the front-right lower leg / foot and the rock, N (the 25 N touch line).
    pub fr_foot_force_n: f32,
    /// Foot positions (FR, FL, RR, RL), world frame, m.
    pub feet_w: [[f32; 3]; 4],
    /// Commanded FR-foot target, world frame, m (pedipulation only; `None` otherwise).
    pub fr_foot_target_w: Option<[f32; 3]>,
    /// World pose of every drawable geom, in [`Hello::geoms`] order.
    pub geom_poses: Vec<Pose>,
}

/// A recorded fault.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaultInfo {
    /// Controller time, s.
    pub time_s: f64,
    /// Human-readable cause.
    pub cause: String,
    /// Mode the FSM wanted.
    pub from: Mode,
    /// Safe mode entered.
    pub to: Mode,
}

/// The FSM as the console needs it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlStatus {
    /// Current mode.
    pub mode: Mode,
    /// Every request (priority order) with its verdict for an operator now.
    pub allowed: Vec<RequestVerdict>,
    /// The most recent fault.
    pub last_fault: Option<FaultInfo>,
    /// Posture: every joint within 0.3 rad of StandPos.
    pub good_stand: bool,
    /// The locomotion policy has a fresh, valid action.
    pub walking_ready: bool,
    /// The pedipulation policy has a fresh, valid action.
    pub pedipulation_ready: bool,
    /// Autonomy requests are accepted.
    pub autonomy_armed: bool,
}

impl ControlStatus {
    /// The verdict for `request`, if listed.
    pub fn verdict(&self, request: Request) -> Option<&RequestVerdict> {
        self.allowed.iter().find(|v| v.request == request)
    }
}

/// Mission progress and measures, from what the server knows (sim truth where noted).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MissionMetrics {
    /// Horizontal distance base → base-pose goal, m (when a goal exists).
    pub goal_distance_m: Option<f32>,
    /// Heading error to the goal heading, rad (when a goal exists).
    pub goal_heading_err_rad: Option<f32>,
    /// Horizontal rock displacement since the world was reset, m (sim truth).
    pub rock_displacement_m: Option<f32>,
    /// Largest FR-foot / rock contact force since reset, N.
    pub peak_fr_force_n: f32,
    /// FR-foot distance to its commanded target, m (pedipulation only).
    pub foot_target_err_m: Option<f32>,
    /// The button the running mission waits for (Start: arm navigation, Pedipulate, Push).
    pub awaiting: Option<Request>,
    /// Why the last mission failed or was aborted.
    pub failure: Option<String>,
}

/// The 50 Hz stream: robot, FSM, mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Telemetry {
    /// Control tick index.
    pub tick: u64,
    /// Controller time, s.
    pub time_s: f64,
    /// Server wall clock when the frame was made, µs since the Unix epoch (latency measurement).
    pub sent_unix_us: u64,
    /// Robot.
    pub robot: RobotState,
    /// FSM.
    pub control: ControlStatus,
    /// Mission stage.
    pub mission_stage: MissionStage,
    /// Mission measures.
    pub metrics: MissionMetrics,
}

/// Per-point label from perception.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PointLabel {
    /// Ground (normal close to the reference ground normal).
    Ground,
    /// Part of an object cluster.
    Object,
    /// Neither: DBSCAN noise, or too sparse.
    Noise,
    /// Not perceived yet (no perception result covers it).
    Unlabelled,
}

/// Where a cloud's labels come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LabelSource {
    /// Perception ran on this very cloud.
    Perceived,
    /// Carried over from the latest perception run (nearest perceived point within 3 cm).
    Carried,
    /// No perception result yet.
    None,
    /// The simulator's truth labels (terrain / rock / other), from a recording's `/lidar/points`.
    Truth,
}

/// A LiDAR cloud, world frame, quantised to [`CLOUD_QUANTUM_M`] about `origin`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointCloud {
    /// Publication time, controller/sim time, s.
    pub time_s: f64,
    /// Quantisation origin, world frame, m.
    pub origin: [f32; 3],
    /// Points as integer millimetres from `origin`.
    pub points_mm: Vec<[i16; 3]>,
    /// One label per point.
    pub labels: Vec<PointLabel>,
    /// Where the labels come from.
    pub label_source: LabelSource,
    /// Points left out because they lay beyond ±32.767 m of `origin` or past [`MAX_CLOUD_POINTS`].
    pub dropped: u32,
}

impl PointCloud {
    /// Quantises world points about `origin` (points out of range or past the limit are dropped and counted).
    pub fn quantise(time_s: f64, origin: [f32; 3], points: &[[f32; 3]], labels: &[PointLabel], label_source: LabelSource) -> Self {
        let mut points_mm = Vec::with_capacity(points.len().min(MAX_CLOUD_POINTS));
        let mut out_labels = Vec::with_capacity(points_mm.capacity());
        let mut dropped = 0u32;
        for (i, p) in points.iter().enumerate() {
            let q = [0, 1, 2].map(|k| ((p[k] - origin[k]) / CLOUD_QUANTUM_M).round());
            let ok = q.iter().all(|v| v.is_finite() && *v >= i16::MIN as f32 && *v <= i16::MAX as f32);
            if !ok || points_mm.len() >= MAX_CLOUD_POINTS {
                dropped = dropped.saturating_add(1);
                continue;
            }
            points_mm.push(q.map(|v| v as i16));
            out_labels.push(labels.get(i).copied().unwrap_or(PointLabel::Unlabelled));
        }
        Self { time_s, origin, points_mm, labels: out_labels, label_source, dropped }
    }

    /// Point `i` in the world frame, m.
    pub fn point(&self, i: usize) -> [f32; 3] {
        let p = self.points_mm[i];
        [0, 1, 2].map(|k| self.origin[k] + p[k] as f32 * CLOUD_QUANTUM_M)
    }
}

/// A perceived object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClusterBox {
    /// Axis-aligned box, lower corner, m.
    pub aabb_min: [f32; 3],
    /// Axis-aligned box, upper corner, m.
    pub aabb_max: [f32; 3],
    /// Centroid, m.
    pub centroid: [f32; 3],
    /// Points in the cluster.
    pub points: u32,
    /// Height of its top above the local ground, m.
    pub height_m: Option<f32>,
    /// The target object (nearest to the robot).
    pub is_target: bool,
}

/// The local terrain slope under the target (paper III-C).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlopeArrow {
    /// Arrow foot (the target's centroid projected onto its local ground), m.
    pub origin: [f32; 3],
    /// Unit ascent direction, world xy (`None` on level ground).
    pub ascent_dir_xy: Option<[f32; 2]>,
    /// Slope, rad.
    pub slope_rad: f32,
    /// Local ground normal, unit, world frame.
    pub normal: [f32; 3],
}

/// The base-pose goal of Algorithm 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BaseGoal {
    /// Goal base position, world frame, m (z: the base height above the local ground).
    pub p_w: [f32; 3],
    /// Goal heading (yaw), world frame, rad.
    pub yaw_w: f32,
    /// Pushing heading ψ, world frame, rad.
    pub push_heading_w: f32,
    /// Whether ψ came from the slope (true) or the bearing to the object (level ground).
    pub from_slope: bool,
}

/// One contact point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactPoint {
    /// Strategy.
    pub strategy: Strategy,
    /// Point, world frame, m.
    pub p_w: [f32; 3],
}

/// The push spline of Algorithm 2, placed in the world at the goal pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SplineView {
    /// Samples evenly spaced over [0, T], world frame, m.
    pub samples_w: Vec<[f32; 3]>,
    /// WP0..WP3 (t = 0, T/3, 2T/3, T), world frame, m.
    pub waypoints_w: [[f32; 3]; 4],
    /// T, s.
    pub duration_s: f32,
}

/// Everything perception and the affordance found on one cloud (sent when it changes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Increments with each perception run.
    pub revision: u32,
    /// Time of the cloud it was computed from, s.
    pub cloud_time_s: f64,
    /// Points in that cloud.
    pub cloud_points: u32,
    /// Objects, largest first.
    pub clusters: Vec<ClusterBox>,
    /// Slope under the target.
    pub slope: Option<SlopeArrow>,
    /// Base-pose goal.
    pub goal: Option<BaseGoal>,
    /// Contact point per strategy.
    pub contacts: Vec<ContactPoint>,
    /// The strategy feeding the spline.
    pub chosen: Option<Strategy>,
    /// The push spline.
    pub spline: Option<SplineView>,
    /// Wall time of the run, ms.
    pub perception_ms: f32,
    /// Why there is no plan, when there is none.
    pub note: Option<String>,
}

/// A trace sample (foot trace, force trace).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TraceSample {
    /// Controller time, s.
    pub time_s: f64,
    /// FR foot, world frame, m.
    pub fr_foot_w: [f32; 3],
    /// FR foot / rock contact force, N.
    pub fr_force_n: f32,
    /// FR-foot target error, m (pedipulation only).
    pub foot_target_err_m: Option<f32>,
    /// Base forward velocity and its command, m/s.
    pub vx: [f32; 2],
}

/// Recent history, sent on connect so a late console shows traces at once (afterwards the console
/// appends from [`Telemetry`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Traces {
    /// Oldest first, at most [`MAX_LIST`].
    pub samples: Vec<TraceSample>,
}

/// Per-client and server counters (1 Hz).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Stats {
    /// Frames queued to this client.
    pub frames_sent: u64,
    /// Frames dropped for this client because its queue was full or it was more than
    /// [`ACK_WINDOW_FRAMES`] behind its acknowledgements.
    pub frames_dropped: u64,
    /// Frames this client sent that were rejected.
    pub frames_rejected: u64,
    /// Connected clients.
    pub clients: u32,
    /// Control ticks run.
    pub ticks: u64,
    /// Control ticks that woke more than one period late (overruns).
    pub overruns: u64,
    /// Median / 99th percentile tick lateness over the last second, µs.
    pub lateness_p50_us: f32,
    /// See `lateness_p50_us`.
    pub lateness_p99_us: f32,
    /// Clouds the labeller skipped because it was busy.
    pub clouds_skipped: u64,
}

/// The answer to a [`ClientMsg::Command`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reply {
    /// The command's id.
    pub id: u32,
    /// `Ok` with the mode after the command's tick, or the reason it was refused.
    pub outcome: Outcome,
}

/// A command's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    /// Applied; the mode after the tick it was applied in.
    Accepted(Mode),
    /// Refused, with the reason.
    Refused(String),
}

/// Where a replay stands (`felis replay FILE --bind`): sent on connect, on every change and at
/// 5 Hz while playing. A console that has one is showing a recording: robot commands are off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayStatus {
    /// The recording's file name.
    pub file: String,
    /// First and last message time of the recording, s (the run's clock).
    pub start_s: f64,
    /// See `start_s`.
    pub end_s: f64,
    /// Playhead, s.
    pub position_s: f64,
    /// Playing (false: paused, or stopped at the end).
    pub playing: bool,
    /// Speed, × real time.
    pub speed: f32,
    /// The file was closed properly (false: a cut or crashed recording, replayed up to the cut).
    pub complete: bool,
    /// What the reader found odd (missing channels, a cut file, undecodable messages).
    pub warnings: Vec<String>,
}

/// A console connection as the others see it (the lease holder, a console asking for control).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Operator {
    /// The server's id of the connection.
    pub client: u64,
    /// The name the console gave in [`ClientMsg::Auth`] (e.g. "browser console", "felis ctl").
    pub name: String,
    /// Its address as the server saw it.
    pub peer: String,
}

impl Operator {
    /// `console 3 (felis ctl, 127.0.0.1:5000)`.
    pub fn label(&self) -> String {
        format!("console {} ({}, {})", self.client, self.name, self.peer)
    }
}

/// The deadman's last trip: the lease holder's heartbeats stopped while the robot was active.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkLost {
    /// Trips since the server started (a console shows each new one).
    pub count: u32,
    /// Controller time of the last heartbeat the control loop saw, s.
    pub last_heartbeat_s: f64,
    /// Controller time of the trip, s.
    pub tripped_s: f64,
    /// What happened (who went silent, in which mode, what the robot did).
    pub message: String,
}

/// The operator lease: one console holds control, the others are spectators. Sent on every change
/// and on connect.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LeaseStatus {
    /// Who holds control (`None`: nobody; the first [`Command::TakeControl`] gets it at once).
    pub holder: Option<Operator>,
    /// A console asking to take control from the holder, granted unless the holder refuses
    /// within [`TAKEOVER_WAIT_S`].
    pub takeover: Option<Operator>,
    /// The deadman's last trip, if any.
    pub link_lost: Option<LinkLost>,
}

/// Where this connection stands: sent when the server has judged its [`ClientMsg::Auth`] (and on
/// connect, unauthenticated).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Session {
    /// This connection's id (compare with [`LeaseStatus::holder`]).
    pub client: u64,
    /// The token was right: robot commands are possible (with the lease).
    pub authenticated: bool,
    /// What the console may do, in words.
    pub message: String,
}

/// Server → client.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[allow(clippy::large_enum_variant)]
pub enum ServerMsg {
    /// Connection / world info.
    Hello(Hello),
    /// 50 Hz state.
    Telemetry(Telemetry),
    /// 10 Hz cloud.
    Cloud(PointCloud),
    /// Perception / affordance result, on change.
    Scene(Scene),
    /// History on connect.
    Traces(Traces),
    /// Counters, 1 Hz.
    Stats(Stats),
    /// Answer to a command.
    Reply(Reply),
    /// Answer to [`ClientMsg::Ping`].
    Pong {
        /// The ping's client timestamp, echoed.
        client_ms: f64,
    },
    /// A frame from this client was rejected (it stays connected).
    Error {
        /// What was wrong.
        message: String,
    },
    /// This server replays a recording; where the replay stands.
    Replay(ReplayStatus),
    /// This connection's id and authentication.
    Session(Session),
    /// The operator lease.
    Lease(LeaseStatus),
}

// ---------------------------------------------------------------------------------------------
// Client → server.

/// What the console asks for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// An FSM request, as an operator button press.
    Request(Request),
    /// Start the mission (issue 8).
    MissionStart,
    /// Abort the mission (issue 8).
    MissionAbort,
    /// Rebuild the world; `None` keeps the current seed.
    ResetScenario {
        /// New world seed.
        seed: Option<u64>,
    },
    /// Operator velocity command (wireless-stick override), base frame, within [`MAX_VELOCITY`]
    /// (larger values are refused, not clamped), accepted in Walking only, dropped after 0.5 s
    /// without a new one.
    Velocity {
        /// Forward, m/s.
        vx: f32,
        /// Left, m/s.
        vy: f32,
        /// Yaw rate, rad/s.
        wz: f32,
    },
    /// Replay transport (only a replay server accepts it).
    Replay(ReplayControl),
    /// Take the operator lease: granted at once when nobody holds it, else the holder is asked
    /// and it is granted unless refused within [`TAKEOVER_WAIT_S`].
    TakeControl,
    /// Give the lease up.
    ReleaseControl,
    /// The holder's answer to a pending takeover ([`LeaseStatus::takeover`]).
    AnswerTakeover {
        /// Hand control over (`false`: keep it).
        allow: bool,
    },
}

impl Command {
    /// Acts on the robot or its world: needs an authenticated console holding the lease (Kill:
    /// authenticated only, see [`Command::is_kill`]).
    pub fn needs_lease(&self) -> bool {
        matches!(self, Command::Request(_) | Command::MissionStart | Command::MissionAbort | Command::ResetScenario { .. } | Command::Velocity { .. })
    }

    /// The operator's kill: accepted from any authenticated console, on its own lane.
    pub fn is_kill(&self) -> bool {
        matches!(self, Command::Request(Request::Kill))
    }
}

/// Replay transport commands.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ReplayControl {
    /// Play from the playhead (from the start when at the end).
    Play,
    /// Pause.
    Pause,
    /// Move the playhead to this time of the run's clock, s (clamped to the recording).
    Seek {
        /// Target time, s.
        t_s: f64,
    },
    /// Playback speed, × real time, within [`REPLAY_SPEED_RANGE`].
    Speed {
        /// Speed factor.
        x: f32,
    },
}

/// Why a velocity command is refused, if it is: the same check on the server (authoritative)
/// and in the console (to disable its controls with the reason).
pub fn velocity_refusal(mode: Mode, v: [f32; 3]) -> Option<String> {
    if !v.iter().all(|x| x.is_finite()) {
        return Some("velocity command is not finite".into());
    }
    let names = ["vx", "vy", "wz"];
    for k in 0..3 {
        if v[k].abs() > MAX_VELOCITY[k] {
            let unit = if k == 2 { "rad/s" } else { "m/s" };
            return Some(format!("{} = {:.2} {unit} is beyond ±{:.1} {unit}", names[k], v[k], MAX_VELOCITY[k]));
        }
    }
    if mode != Mode::Walking {
        return Some(format!("velocity commands act in Walking only (now {})", mode.label()));
    }
    None
}

/// Client → server.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ClientMsg {
    /// A command, answered with a [`Reply`] carrying the same id.
    Command {
        /// Client-chosen id.
        id: u32,
        /// The command.
        cmd: Command,
    },
    /// Latency probe, answered with [`ServerMsg::Pong`].
    Ping {
        /// Client clock, ms.
        client_ms: f64,
    },
    /// Flow control: the console has processed this many server frames since it connected. A
    /// console that connects to `/ws?ack` sends these and the server keeps at most
    /// [`ACK_WINDOW_FRAMES`] unacknowledged; one on plain `/ws` gets every frame (as far as its
    /// queue allows).
    Ack {
        /// Frames processed, counting every frame of the connection.
        frames: u64,
    },
    /// The console's first message: the server's token (`felis serve` prints a URL carrying it
    /// in the fragment, `#token=…`) and a name the other consoles see. A wrong token closes the
    /// connection.
    Auth {
        /// The token, at most [`MAX_TOKEN_BYTES`].
        token: String,
        /// The console's name, at most [`MAX_NAME_BYTES`].
        name: String,
    },
    /// The lease holder's console is alive, every [`HEARTBEAT_PERIOD_S`] (the deadman,
    /// [`DEADMAN_S`]).
    Heartbeat,
}

/// The token in a console URL's fragment (`http://host:port/#token=abc` or `#abc&token=…`), if any.
pub fn token_from_url(url: &str) -> Option<String> {
    let (_, fragment) = url.split_once('#')?;
    fragment.split('&').find_map(|kv| kv.strip_prefix("token=")).filter(|t| !t.is_empty()).map(str::to_string)
}

// ---------------------------------------------------------------------------------------------
// Codec.

fn encode<T: Serialize>(msg: &T) -> Result<Vec<u8>, ProtocolError> {
    let mut out = Vec::with_capacity(64);
    out.extend_from_slice(&MAGIC);
    out = postcard::to_extend(&PROTOCOL_VERSION, out).map_err(|e| ProtocolError::Malformed(e.to_string()))?;
    postcard::to_extend(msg, out).map_err(|e| ProtocolError::Malformed(e.to_string()))
}

fn decode<T: for<'de> Deserialize<'de>>(frame: &[u8], max: usize) -> Result<T, ProtocolError> {
    if frame.len() > max {
        return Err(ProtocolError::TooLarge { len: frame.len(), max });
    }
    let body = frame.strip_prefix(&MAGIC[..]).ok_or(ProtocolError::BadMagic)?;
    let (got, body) = postcard::take_from_bytes::<u16>(body).map_err(|e| ProtocolError::Malformed(format!("version: {e}")))?;
    if got != PROTOCOL_VERSION {
        return Err(ProtocolError::VersionMismatch { got, expected: PROTOCOL_VERSION });
    }
    let (msg, rest) = postcard::take_from_bytes::<T>(body).map_err(|e| ProtocolError::Malformed(e.to_string()))?;
    if !rest.is_empty() {
        return Err(ProtocolError::TrailingBytes(rest.len()));
    }
    Ok(msg)
}

/// Encodes a server message into one frame; fails only if the frame would exceed
/// [`MAX_SERVER_FRAME_BYTES`].
pub fn encode_server(msg: &ServerMsg) -> Result<Vec<u8>, ProtocolError> {
    let out = encode(msg)?;
    if out.len() > MAX_SERVER_FRAME_BYTES {
        return Err(ProtocolError::TooLarge { len: out.len(), max: MAX_SERVER_FRAME_BYTES });
    }
    Ok(out)
}

/// Encodes a client message into one frame.
pub fn encode_client(msg: &ClientMsg) -> Result<Vec<u8>, ProtocolError> {
    let out = encode(msg)?;
    if out.len() > MAX_CLIENT_FRAME_BYTES {
        return Err(ProtocolError::TooLarge { len: out.len(), max: MAX_CLIENT_FRAME_BYTES });
    }
    Ok(out)
}

/// Decodes and validates a server frame.
pub fn decode_server(frame: &[u8]) -> Result<ServerMsg, ProtocolError> {
    let msg: ServerMsg = decode(frame, MAX_SERVER_FRAME_BYTES)?;
    validate_server(&msg)?;
    Ok(msg)
}

/// Decodes and validates a client frame.
pub fn decode_client(frame: &[u8]) -> Result<ClientMsg, ProtocolError> {
    let msg: ClientMsg = decode(frame, MAX_CLIENT_FRAME_BYTES)?;
    validate_client(&msg)?;
    Ok(msg)
}

/// A client frame as WebSocket text: the binary frame in lowercase hex. The browser console sends
/// its frames so, because ewebsock's binary send switches the socket's receive type to `Blob`,
/// after which every server frame reaches the page through an asynchronous `FileReader` read: in
/// headless Chromium that held the console's state 12-29 s behind the server.
pub fn client_frame_to_text(frame: &[u8]) -> String {
    frame.iter().map(|b| format!("{b:02x}")).collect()
}

/// The frame of a text WebSocket message: hex decoded when it is hex ([`client_frame_to_text`]),
/// else its bytes as they are (which then fail to decode as a frame, with the reason).
pub fn client_frame_from_text(text: &str) -> Vec<u8> {
    let hex = text.len().is_multiple_of(2) && !text.is_empty() && text.bytes().all(|c| c.is_ascii_hexdigit());
    if !hex {
        return text.as_bytes().to_vec();
    }
    (0..text.len()).step_by(2).filter_map(|i| u8::from_str_radix(&text[i..i + 2], 16).ok()).collect()
}

fn invalid(what: impl Into<String>) -> ProtocolError {
    ProtocolError::Invalid(what.into())
}

fn finite(what: &str, v: &[f32]) -> Result<(), ProtocolError> {
    if v.iter().all(|x| x.is_finite()) { Ok(()) } else { Err(invalid(format!("{what} is not finite"))) }
}

fn list(what: &str, len: usize, max: usize) -> Result<(), ProtocolError> {
    if len <= max { Ok(()) } else { Err(invalid(format!("{what} has {len} entries, at most {max} allowed"))) }
}

fn validate_server(msg: &ServerMsg) -> Result<(), ProtocolError> {
    match msg {
        ServerMsg::Hello(h) => {
            list("geoms", h.geoms.len(), MAX_LIST)?;
            for g in &h.geoms {
                if let Shape::Mesh { vertices, triangles } = &g.shape {
                    list("mesh vertices", vertices.len(), u16::MAX as usize)?;
                    list("mesh triangles", triangles.len(), MAX_LIST)?;
                    if triangles.iter().flatten().any(|&i| i as usize >= vertices.len()) {
                        return Err(invalid("mesh triangle index out of range"));
                    }
                }
            }
        }
        ServerMsg::Telemetry(t) => {
            finite("base pose", &t.robot.base.p)?;
            finite("base orientation", &t.robot.base.q_wxyz)?;
            list("geom poses", t.robot.geom_poses.len(), MAX_LIST)?;
            list("verdicts", t.control.allowed.len(), Request::BY_PRIORITY.len())?;
        }
        ServerMsg::Cloud(c) => {
            list("cloud", c.points_mm.len(), MAX_CLOUD_POINTS)?;
            if c.labels.len() != c.points_mm.len() {
                return Err(invalid(format!("cloud has {} points but {} labels", c.points_mm.len(), c.labels.len())));
            }
            finite("cloud origin", &c.origin)?;
        }
        ServerMsg::Scene(s) => {
            list("clusters", s.clusters.len(), MAX_LIST)?;
            list("contacts", s.contacts.len(), 16)?;
            if let Some(sp) = &s.spline {
                list("spline", sp.samples_w.len(), MAX_LIST)?;
            }
        }
        ServerMsg::Traces(t) => list("traces", t.samples.len(), MAX_LIST)?,
        ServerMsg::Replay(r) => {
            list("replay warnings", r.warnings.len(), MAX_WARNINGS)?;
            if !(r.start_s.is_finite() && r.end_s.is_finite() && r.position_s.is_finite() && r.speed.is_finite()) {
                return Err(invalid("replay times are not finite"));
            }
        }
        ServerMsg::Stats(_) | ServerMsg::Reply(_) | ServerMsg::Pong { .. } | ServerMsg::Error { .. } | ServerMsg::Session(_) | ServerMsg::Lease(_) => {}
    }
    Ok(())
}

fn validate_client(msg: &ClientMsg) -> Result<(), ProtocolError> {
    match msg {
        ClientMsg::Command { cmd: Command::Velocity { vx, vy, wz }, .. } => finite("velocity command", &[*vx, *vy, *wz]),
        ClientMsg::Command { cmd: Command::Replay(ReplayControl::Seek { t_s }), .. } if !t_s.is_finite() => Err(invalid("seek time is not finite")),
        ClientMsg::Command { cmd: Command::Replay(ReplayControl::Speed { x }), .. } if !x.is_finite() => Err(invalid("replay speed is not finite")),
        ClientMsg::Ping { client_ms } if !client_ms.is_finite() => Err(invalid("ping time is not finite")),
        ClientMsg::Auth { token, .. } if token.len() > MAX_TOKEN_BYTES => Err(invalid(format!("token longer than {MAX_TOKEN_BYTES} bytes"))),
        ClientMsg::Auth { name, .. } if name.len() > MAX_NAME_BYTES => Err(invalid(format!("name longer than {MAX_NAME_BYTES} bytes"))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::Refusal;

    fn telemetry() -> Telemetry {
        Telemetry {
            tick: 42,
            time_s: 0.21,
            sent_unix_us: 1_700_000_000_000_000,
            robot: RobotState {
                base: Pose { p: [0.1, -0.2, 0.3], q_wxyz: [1.0, 0.0, 0.0, 0.0] },
                v_base_b: [0.1, 0.0, 0.0],
                w_base_b: [0.0; 3],
                cmd_vel: [0.2, 0.0, 0.0],
                q: [0.5; 12],
                dq: [0.0; 12],
                foot_force: [38.0, 37.0, 36.0, 35.0],
                fr_foot_force_n: 12.5,
                feet_w: [[0.2, -0.1, 0.02]; 4],
                fr_foot_target_w: Some([0.3, -0.1, 0.05]),
                geom_poses: vec![Pose::IDENTITY; 27],
            },
            control: ControlStatus {
                mode: Mode::Standing,
                allowed: Request::BY_PRIORITY
                    .iter()
                    .map(|&r| RequestVerdict { request: r, refusal: (r == Request::Start).then_some(Refusal::NotGoodStand) })
                    .collect(),
                last_fault: Some(FaultInfo { time_s: 1.0, cause: "base tilt".into(), from: Mode::Walking, to: Mode::Damping }),
                good_stand: true,
                walking_ready: false,
                pedipulation_ready: false,
                autonomy_armed: false,
            },
            mission_stage: MissionStage::At(Phase::Pedipulate),
            metrics: MissionMetrics { goal_distance_m: Some(1.2), awaiting: Some(Request::Push), failure: Some("fell while pushing".into()), ..Default::default() },
        }
    }

    fn scene() -> Scene {
        Scene {
            revision: 3,
            cloud_time_s: 2.0,
            cloud_points: 20_000,
            clusters: vec![ClusterBox {
                aabb_min: [0.0; 3],
                aabb_max: [0.2; 3],
                centroid: [0.1; 3],
                points: 800,
                height_m: Some(0.15),
                is_target: true,
            }],
            slope: Some(SlopeArrow { origin: [0.1, 0.1, 0.0], ascent_dir_xy: Some([0.0, 1.0]), slope_rad: 0.14, normal: [0.0, -0.14, 0.99] }),
            goal: Some(BaseGoal { p_w: [0.5, 0.5, 0.27], yaw_w: 1.0, push_heading_w: 1.0, from_slope: true }),
            contacts: vec![
                ContactPoint { strategy: Strategy::ClosestToBase, p_w: [0.1, 0.2, 0.05] },
                ContactPoint { strategy: Strategy::Centre, p_w: [0.1, 0.1, 0.1] },
            ],
            chosen: Some(Strategy::ClosestToBase),
            spline: Some(SplineView { samples_w: vec![[0.0; 3]; 41], waypoints_w: [[0.0; 3]; 4], duration_s: 4.0 }),
            perception_ms: 45.0,
            note: None,
        }
    }

    fn all_server_msgs() -> Vec<ServerMsg> {
        let pts: Vec<[f32; 3]> = (0..500).map(|i| [i as f32 * 0.01, -1.0, 0.5]).collect();
        let labels: Vec<PointLabel> = (0..500).map(|i| if i % 3 == 0 { PointLabel::Object } else { PointLabel::Ground }).collect();
        vec![
            ServerMsg::Hello(Hello {
                server_version: "0.1.0".into(),
                scenario: "default".into(),
                seed: 1,
                world_revision: 0,
                terrain: Terrain { slope_rad: 0.1, ascent_azimuth_rad: 2.0 },
                geoms: vec![
                    GeomInfo { name: "trunk".into(), shape: Shape::Box { half: [0.19, 0.05, 0.06] }, rgba: [0.7; 4], role: GeomRole::Robot },
                    GeomInfo {
                        name: "rock".into(),
                        shape: Shape::Mesh { vertices: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], triangles: vec![[0, 1, 2]] },
                        rgba: [0.5; 4],
                        role: GeomRole::Rock,
                    },
                ],
                rates: Rates { control_hz: 200.0, telemetry_hz: 50.0, cloud_hz: 10.0, perception_hz: 2.0 },
                capabilities: vec!["locomotion policy: none".into()],
            }),
            ServerMsg::Telemetry(telemetry()),
            ServerMsg::Cloud(PointCloud::quantise(1.0, [0.0; 3], &pts, &labels, LabelSource::Perceived)),
            ServerMsg::Scene(scene()),
            ServerMsg::Traces(Traces {
                samples: vec![TraceSample { time_s: 0.0, fr_foot_w: [0.0; 3], fr_force_n: 0.0, foot_target_err_m: None, vx: [0.0; 2] }; 10],
            }),
            ServerMsg::Stats(Stats { frames_sent: 10, frames_dropped: 2, ..Default::default() }),
            ServerMsg::Reply(Reply { id: 7, outcome: Outcome::Refused("not a good stand yet".into()) }),
            ServerMsg::Reply(Reply { id: 8, outcome: Outcome::Accepted(Mode::Standing) }),
            ServerMsg::Pong { client_ms: 12.5 },
            ServerMsg::Error { message: "bad".into() },
            ServerMsg::Replay(ReplayStatus {
                file: "default_seed1_001.mcap".into(),
                start_s: 0.0,
                end_s: 10.0,
                position_s: 2.5,
                playing: true,
                speed: 2.0,
                complete: false,
                warnings: vec!["the file was not closed properly".into()],
            }),
            ServerMsg::Cloud(PointCloud::quantise(1.0, [0.0; 3], &pts, &labels, LabelSource::Truth)),
            ServerMsg::Session(Session { client: 3, authenticated: true, message: "operator".into() }),
            ServerMsg::Lease(LeaseStatus {
                holder: Some(Operator { client: 3, name: "browser console".into(), peer: "127.0.0.1:4000".into() }),
                takeover: Some(Operator { client: 4, name: "felis ctl".into(), peer: "127.0.0.1:4001".into() }),
                link_lost: Some(LinkLost { count: 1, last_heartbeat_s: 1.0, tripped_s: 1.5, message: "link lost".into() }),
            }),
        ]
    }

    #[test]
    fn every_server_message_round_trips() {
        for msg in all_server_msgs() {
            let frame = encode_server(&msg).unwrap();
            assert_eq!(&frame[..2], b"FL");
            assert_eq!(decode_server(&frame).unwrap(), msg);
        }
    }

    #[test]
    fn every_client_message_round_trips() {
        let mut msgs: Vec<ClientMsg> =
            Request::BY_PRIORITY.iter().map(|&r| ClientMsg::Command { id: r.rank() as u32, cmd: Command::Request(r) }).collect();
        msgs.extend([
            ClientMsg::Command { id: 100, cmd: Command::MissionStart },
            ClientMsg::Command { id: 101, cmd: Command::MissionAbort },
            ClientMsg::Command { id: 102, cmd: Command::ResetScenario { seed: Some(9) } },
            ClientMsg::Command { id: 103, cmd: Command::ResetScenario { seed: None } },
            ClientMsg::Command { id: 104, cmd: Command::Velocity { vx: 0.5, vy: 0.0, wz: -0.2 } },
            ClientMsg::Command { id: 105, cmd: Command::Replay(ReplayControl::Play) },
            ClientMsg::Command { id: 106, cmd: Command::Replay(ReplayControl::Pause) },
            ClientMsg::Command { id: 107, cmd: Command::Replay(ReplayControl::Seek { t_s: 3.5 }) },
            ClientMsg::Command { id: 108, cmd: Command::Replay(ReplayControl::Speed { x: 0.5 }) },
            ClientMsg::Ping { client_ms: 3.25 },
            ClientMsg::Ack { frames: 123_456 },
            ClientMsg::Heartbeat,
            ClientMsg::Command { id: 109, cmd: Command::TakeControl },
            ClientMsg::Command { id: 110, cmd: Command::ReleaseControl },
            ClientMsg::Command { id: 111, cmd: Command::AnswerTakeover { allow: false } },
        ]);
        for msg in msgs {
            let frame = encode_client(&msg).unwrap();
            assert!(frame.len() < 32, "{msg:?} is {} bytes", frame.len());
            assert_eq!(decode_client(&frame).unwrap(), msg);
        }
    }

    #[test]
    fn auth_carries_a_bounded_token_and_the_url_fragment_holds_it() {
        let msg = ClientMsg::Auth { token: "ab".repeat(32), name: "browser console".into() };
        assert_eq!(decode_client(&encode_client(&msg).unwrap()).unwrap(), msg);
        let long = ClientMsg::Auth { token: "a".repeat(MAX_TOKEN_BYTES + 1), name: String::new() };
        assert!(decode_client(&encode_client(&long).unwrap()).is_err());
        assert_eq!(token_from_url("http://127.0.0.1:8480/#token=abc123").as_deref(), Some("abc123"));
        assert_eq!(token_from_url("http://h:1/#x=1&token=t").as_deref(), Some("t"));
        assert_eq!(token_from_url("http://h:1/?token=t"), None, "the query is not where the token goes");
        assert_eq!(token_from_url("http://h:1/#token="), None);
        assert!(Command::Request(Request::Kill).is_kill() && Command::Request(Request::Kill).needs_lease());
        assert!(!Command::TakeControl.needs_lease() && !Command::Replay(ReplayControl::Play).needs_lease());
    }

    #[test]
    fn client_frames_travel_as_hex_text() {
        let frame = encode_client(&ClientMsg::Ack { frames: 300 }).unwrap();
        let text = client_frame_to_text(&frame);
        assert_eq!(text.len(), 2 * frame.len());
        assert_eq!(client_frame_from_text(&text), frame);
        assert_eq!(decode_client(&client_frame_from_text(&text)).unwrap(), ClientMsg::Ack { frames: 300 });
        assert_eq!(client_frame_to_text(&[0x00, 0xab, 0x7f]), "00ab7f");
        // Text that is not hex stays as it is and fails to decode, with the reason.
        assert_eq!(client_frame_from_text("hello"), b"hello".to_vec());
        assert_eq!(decode_client(&client_frame_from_text("hello")), Err(ProtocolError::BadMagic));
        assert_eq!(client_frame_from_text("abc"), b"abc".to_vec(), "odd length");
    }

    #[test]
    fn version_mismatch_is_named() {
        let mut frame = encode_client(&ClientMsg::Ping { client_ms: 1.0 }).unwrap();
        frame[2] = 1; // the version varint (one byte below 128): a v1 console meets this v2 build
        let err = decode_client(&frame).unwrap_err();
        assert_eq!(err, ProtocolError::VersionMismatch { got: 1, expected: PROTOCOL_VERSION });
        assert!(err.to_string().contains("v1") && err.to_string().contains(&format!("v{PROTOCOL_VERSION}")), "{err}");
    }

    #[test]
    fn garbage_is_rejected_without_panicking() {
        assert_eq!(decode_client(b""), Err(ProtocolError::BadMagic));
        assert_eq!(decode_client(b"hello"), Err(ProtocolError::BadMagic));
        assert!(matches!(decode_client(b"FL"), Err(ProtocolError::Malformed(_))));
        let v = PROTOCOL_VERSION as u8;
        assert!(matches!(decode_client(&[b'F', b'L', v]), Err(ProtocolError::Malformed(_))));
        assert!(matches!(decode_client(&[b'F', b'L', v, 0xff, 0xff, 0xff]), Err(ProtocolError::Malformed(_))));
        let mut frame = encode_client(&ClientMsg::Ping { client_ms: 1.0 }).unwrap();
        frame.push(0);
        assert_eq!(decode_client(&frame), Err(ProtocolError::TrailingBytes(1)));
        // Every truncation of every message is an error, never a panic.
        for msg in all_server_msgs() {
            let frame = encode_server(&msg).unwrap();
            for n in 0..frame.len() {
                assert!(decode_server(&frame[..n]).is_err(), "{msg:?} cut at {n}");
            }
        }
        // Pseudo-random bytes behind a valid header.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for len in 0..400 {
            let mut frame = vec![b'F', b'L', PROTOCOL_VERSION as u8];
            for _ in 0..len {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                frame.push(x as u8);
            }
            let _ = decode_server(&frame);
            let _ = decode_client(&frame);
        }
    }

    #[test]
    fn oversized_frames_are_rejected_before_decoding() {
        let big = vec![0u8; MAX_CLIENT_FRAME_BYTES + 1];
        assert_eq!(decode_client(&big), Err(ProtocolError::TooLarge { len: MAX_CLIENT_FRAME_BYTES + 1, max: MAX_CLIENT_FRAME_BYTES }));
        let big = vec![0u8; MAX_SERVER_FRAME_BYTES + 1];
        assert!(matches!(decode_server(&big), Err(ProtocolError::TooLarge { .. })));
    }

    #[test]
    fn invariants_are_checked() {
        let mut cloud = PointCloud::quantise(0.0, [0.0; 3], &[[1.0, 2.0, 3.0]], &[PointLabel::Ground], LabelSource::Carried);
        cloud.labels.clear();
        let frame = encode_server(&ServerMsg::Cloud(cloud)).unwrap();
        assert!(matches!(decode_server(&frame), Err(ProtocolError::Invalid(_))));
        let frame = encode_client(&ClientMsg::Command { id: 1, cmd: Command::Velocity { vx: f32::NAN, vy: 0.0, wz: 0.0 } }).unwrap();
        assert!(matches!(decode_client(&frame), Err(ProtocolError::Invalid(_))));
        let frame = encode_client(&ClientMsg::Command { id: 2, cmd: Command::Replay(ReplayControl::Seek { t_s: f64::NAN }) }).unwrap();
        assert!(matches!(decode_client(&frame), Err(ProtocolError::Invalid(_))));
        let warnings = vec![String::from("w"); MAX_WARNINGS + 1];
        let r = ReplayStatus { file: "f".into(), start_s: 0.0, end_s: 1.0, position_s: 0.0, playing: false, speed: 1.0, complete: true, warnings };
        assert!(matches!(decode_server(&encode_server(&ServerMsg::Replay(r)).unwrap()), Err(ProtocolError::Invalid(_))));
        let mut t = telemetry();
        t.robot.base.p[0] = f32::INFINITY;
        let frame = encode_server(&ServerMsg::Telemetry(t)).unwrap();
        assert!(matches!(decode_server(&frame), Err(ProtocolError::Invalid(_))));
    }

    #[test]
    fn cloud_quantisation_is_millimetric_and_drops_out_of_range() {
        let origin = [10.0, -5.0, 0.0];
        let pts = [[10.0012, -5.0, 0.5], [50.0, 0.0, 0.0], [f32::NAN, 0.0, 0.0], [9.0, -6.0, -0.25]];
        let c = PointCloud::quantise(0.5, origin, &pts, &[PointLabel::Object, PointLabel::Ground, PointLabel::Ground, PointLabel::Noise], LabelSource::Perceived);
        assert_eq!(c.points_mm.len(), 2);
        assert_eq!(c.dropped, 2);
        assert_eq!(c.points_mm[0], [1, 0, 500]);
        assert_eq!(c.labels, vec![PointLabel::Object, PointLabel::Noise]);
        let p = c.point(1);
        assert!((p[0] - 9.0).abs() < 1e-3 && (p[2] + 0.25).abs() < 1e-3);
    }

    #[test]
    fn a_full_cloud_fits_the_frame_limit() {
        let pts: Vec<[f32; 3]> = (0..MAX_CLOUD_POINTS).map(|i| [(i % 300) as f32 * 0.1 - 15.0, (i / 300) as f32 * 0.1 - 10.0, 0.3]).collect();
        let labels = vec![PointLabel::Ground; pts.len()];
        let c = PointCloud::quantise(0.0, [0.0; 3], &pts, &labels, LabelSource::Perceived);
        let frame = encode_server(&ServerMsg::Cloud(c)).unwrap();
        assert!(frame.len() <= MAX_SERVER_FRAME_BYTES);
        assert!(frame.len() < 8 * MAX_CLOUD_POINTS, "{} bytes", frame.len());
    }

    #[test]
    fn telemetry_frame_is_compact() {
        let frame = encode_server(&ServerMsg::Telemetry(telemetry())).unwrap();
        assert!(frame.len() < 1500, "{} bytes", frame.len());
    }

    #[test]
    fn velocity_commands_are_bounded_and_walking_only() {
        assert_eq!(velocity_refusal(Mode::Walking, [0.5, -0.3, 0.8]), None);
        assert_eq!(velocity_refusal(Mode::Walking, [-1.0, 1.0, -1.0]), None, "the bounds themselves are allowed");
        let why = velocity_refusal(Mode::Walking, [1.5, 0.0, 0.0]).unwrap();
        assert!(why.contains("vx") && why.contains("1.50"), "{why}");
        assert!(velocity_refusal(Mode::Walking, [0.0, 0.0, -1.01]).unwrap().contains("wz"));
        assert!(velocity_refusal(Mode::Walking, [f32::NAN, 0.0, 0.0]).unwrap().contains("not finite"));
        let why = velocity_refusal(Mode::Standing, [0.2, 0.0, 0.0]).unwrap();
        assert!(why.contains("Walking only") && why.contains("STANDING"), "{why}");
    }

    #[test]
    fn terrain_height_matches_the_plane() {
        let t = Terrain { slope_rad: 0.1, ascent_azimuth_rad: std::f32::consts::FRAC_PI_2 };
        assert!((t.height(0.0, 1.0) - 0.1f32.tan()).abs() < 1e-6);
        assert!(t.height(1.0, 0.0).abs() < 1e-6);
    }
}
