//! The recorder and the dataset (paper I, contribution 4; paper IV "dataset of open-world
//! pedipulation"): every trial as one MCAP file that Foxglove Studio opens as it is, a trial index
//! (`trials.csv`, one row per trial) the paper's tables are built from, and the reading API behind
//! `felis replay`.
//!
//! Any run loop records through one API: [`Recorder::start`] (folder, [`TrialMeta`]) →
//! [`Recorder::record`] (time, a typed [`Sample`]) from the loop → [`Recorder::finish`] (the
//! [`TrialMetrics`]). Recording never blocks a real-time loop: samples go through a bounded channel
//! to a background writer thread, which encodes them (protobuf for Foxglove's well-known schemas,
//! JSON for our own) and writes lz4-compressed MCAP chunks. A full channel drops the sample and
//! counts it ([`Overflow::Drop`], the default); runs on a simulated clock may ask to wait instead
//! ([`Overflow::Block`]) so that a faster-than-real-time run loses nothing and stays deterministic.
//! The writer closes a chunk and flushes it to the OS every second of recorded time, so a crash or
//! a kill leaves a file readers open up to the last whole chunk. An unwritable folder fails
//! `start`; a write error later (disk full) stops the writer, is logged once and comes back in the
//! [`RecordingReport`] as `Unrecorded { reason }`: the run goes on either way.
//!
//! Modules: `topics` (the table below, schemas), `samples` (what a loop hands over), `encode`
//! (samples → Foxglove / JSON messages, the 3D scene), `writer` (the recorder), `reader` (reading a
//! file back, summary, bad-file handling, a replay clock), `index` (the trial CSV), `tap` (the
//! per-tick sampling of a simulated robot at the documented rates), `rrd_map` (topics → Rerun
//! entities, as data) and `rrd` (feature `rerun`: the `.rrd` file of `felis export-rrd`).
//!
//! # Topics
//!
//! Times are the run's clock (simulated time from 0 in `felis sim`) in nanoseconds, as MCAP
//! `log_time` and `publish_time`. Frames: `world` (z up), `base` (the trunk: x forward, y left),
//! `FR_foot` … `RL_foot` (foot sphere centres), `rock`. Joint vectors are in Unitree SDK order (FR,
//! FL, RR, RL × hip, thigh, calf); foot vectors in SDK leg order (FR, FL, RR, RL).
//!
//! | topic | schema (encoding) | frame | rate in `felis sim --record` | content |
//! | --- | --- | --- | --- | --- |
//! | `/tf` | `foxglove.FrameTransforms` (protobuf) | world → base → 4 feet; world → rock | 50 Hz | truth poses |
//! | `/odom/truth` | `foxglove.PoseInFrame` (protobuf) | world | 200 Hz | base pose, ground truth |
//! | `/odom/estimate` | `foxglove.PoseInFrame` (protobuf) | world | 200 Hz on the estimate (`--state estimate`) | base pose, state estimate |
//! | `/odom/estimate/state` | `felis.EstimateState` (json) | world / base | with `/odom/estimate` | estimated v in base (m/s), ground height (m), contact probability and stance per foot, position and velocity σ |
//! | `/lidar/points` | `foxglove.PointCloud` (protobuf) | world | LiDAR rate (10 Hz) | x, y, z float32; `hit` uint8: 0 terrain, 1 rock, 2 other |
//! | `/perception/points` | `foxglove.PointCloud` (protobuf) | world | per perception run | cleaned cloud; `label` uint8: 0 ground, 1 object not clustered, 2 target cluster, 3 other cluster; `cluster` int32 (−1 none) |
//! | `/perception/scene` | `foxglove.SceneUpdate` (protobuf) | world | per perception run | cluster boxes, slope arrow, goal sphere + heading arrow, push heading, contact points, spline line, waypoints |
//! | `/joint_states` | `felis.JointStates` (json) | SDK order | 200 Hz | q, dq, τ (rad, rad/s, N·m); command q, dq, kp, kd, τ_ff when known |
//! | `/foot_forces` | `felis.FootForces` (json) | world | 200 Hz | normal force per foot (N), force vectors, FR-leg/rock force (N) |
//! | `/odom/truth/twist` | `felis.BaseTwist` (json) | world / base | 200 Hz | v in world and base (m/s), ω base (rad/s), projected gravity |
//! | `/control/state` | `felis.ControlState` (json) | — | on change + 1 Hz | FSM mode (go2_rl_ws label), previous mode, fault this tick, last fault |
//! | `/mission/phase` | `felis.MissionPhase` (json) | — | on change (missions) | mission phase and detail |
//! | `/policy/observation` | `felis.PolicyVector` (json) | — | per policy step (missions: 50 Hz, navigation 12.5 Hz) | policy name, observation vector |
//! | `/policy/action` | `felis.PolicyVector` (json) | — | per policy step | policy name, raw action vector |
//! | `/affordance/object` | `felis.ObjectFeatures` (json) | world | per perception run | target's centroid, box, extent, points, height, local slope and its arrow |
//! | `/affordance/target_base_pose` | `felis.TargetBasePose` (json) | world and robot base | per perception run | Algorithm 1 goal, push heading |
//! | `/affordance/target_foot_poses` | `felis.TargetFootPoses` (json) | goal base frame and world | per perception run | contact points per strategy, p_push, Algorithm 2 waypoints and spline |
//! | `/trial/metrics` | `felis.TrialMetrics` (json) | world | once, at finish | the trial's index row |
//!
//! Our own schemas carry `felis.schema_version` in their channel metadata (now
//! [`SCHEMA_VERSION`]); a reader meeting another version warns and leaves that channel undecoded.
//! The file's `felis.trial` metadata record holds the trial meta; `felis.recorder` (written at
//! finish) the recorder's counts (dropped samples, overflow policy).

pub mod encode;
pub mod index;
pub mod reader;
#[cfg(feature = "rerun")]
pub mod rrd;
pub mod rrd_map;
pub mod samples;
pub mod tap;
pub mod topics;
pub mod writer;

pub use index::{TrialIndex, TrialRow};
pub use reader::{ReadError, Recording, RecordingSummary};
pub use samples::{Sample, TrialMeta, TrialMetrics};
pub use topics::{SCHEMA_VERSION, Topic};
pub use writer::{Overflow, RecordHandle, Recorder, RecorderOptions, RecordingReport, RecordingStatus};

/// Errors of the recorder.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The folder or file cannot be created or written.
    #[error("cannot record to {path}: {source}")]
    Io {
        /// The folder or file.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The MCAP writer refused (I/O underneath, or a bad record).
    #[error("MCAP writer: {0}")]
    Mcap(#[from] mcap::McapError),
    /// The background writer thread could not be started.
    #[error("cannot start the recorder thread: {0}")]
    Thread(std::io::Error),
}
