//! `--record DIR` of `felis sim`, `felis mission` and `felis experiment` (issue 9).
//!
//! `felis sim`: records the stand run — joint states, foot forces, truth odometry, transforms,
//! labelled LiDAR clouds, the (fixed) FSM mode — then runs perception and the pose affordance
//! (paper III-C, V) on the last cloud and records the scene (cluster boxes, slope, goal, contacts,
//! spline, waypoints), so one file shows a whole scene in Foxglove.
//!
//! `felis mission` / `felis experiment`: [`record_mission`] records the whole trial through
//! `mission::record` (state, FSM, clouds, every perception run, phases, policy vectors) and
//! indexes it with the mission's Table III columns and outcome.
//!
//! Either way the trial's row is appended to `DIR/trials.csv`. A recorder that cannot start leaves
//! the run going, marked unrecorded in its report and its index row.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use felis_shared::modes::Mode;
use nalgebra::{Point3, UnitQuaternion};
use serde::Serialize;

use crate::affordance::RobotPose;
use crate::mission::{Mission, MissionReport};
use crate::affordance::pipeline::{self, PipelineConfig};
use crate::record::samples::{ControlState, PerceptionSnapshot};
use crate::record::tap::{NullSink, SimTap};
use crate::record::{RecordError, RecordHandle, Recorder, RecorderOptions, RecordingReport, Sample, TrialIndex, TrialMeta, TrialMetrics, TrialRow};
use crate::robot::LowCmd;
use crate::sim::lidar::LidarScan;
use crate::sim::{Scenario, Truth};

/// What a stand run shows an observer (the recorder of `--record`): each tick's truth with the
/// command in force, each published LiDAR cloud.
pub trait StandObserver {
    /// After each physics tick.
    fn tick(&mut self, truth: &Truth, cmd: &LowCmd);
    /// Each published cloud.
    fn scan(&mut self, scan: &LidarScan);
}

/// What `--record` did, for the run's report.
#[derive(Debug, Clone, Serialize)]
pub struct RecordSummary {
    /// The MCAP file (absent when the recorder could not start).
    pub file: Option<PathBuf>,
    /// The index the row went to.
    pub index: PathBuf,
    /// The index row was written.
    pub indexed: bool,
    /// The file is complete.
    pub recorded: bool,
    /// Why not, when not.
    pub unrecorded_reason: Option<String>,
    /// The recorder's report.
    pub report: Option<RecordingReport>,
    /// The trial's metrics as indexed.
    pub metrics: TrialMetrics,
}

/// A stand run being recorded.
pub struct SimRecording {
    dir: PathBuf,
    recorder: Option<Recorder>,
    handle: Option<RecordHandle>,
    start_error: Option<String>,
    tap: SimTap,
    control: ControlState,
    metrics: TrialMetrics,
    last_truth: Option<Truth>,
    last_scan: Option<LidarScan>,
}

impl SimRecording {
    /// Starts recording scenario `scenario` with `seed` into `dir`. Never fails: a recorder that
    /// cannot start is reported at the end and the run goes on.
    pub fn start(dir: &Path, scenario: &str, seed: u64, opts: RecorderOptions) -> Self {
        let slope_deg = Scenario::load(scenario).ok().map(|s| s.draw(seed).slope_rad.to_degrees());
        let meta = TrialMeta {
            scenario: scenario.into(),
            seed,
            source: "sim".into(),
            command: "felis sim".into(),
            slope_deg,
            extra: [("run".to_string(), "stand (PD hold of StandPos, stand gains)".to_string())].into(),
        };
        let metrics = TrialMetrics { scenario: scenario.into(), seed, slope_deg, ..TrialMetrics::default() };
        let (recorder, start_error) = match Recorder::start(dir, meta, opts) {
            Ok(r) => (Some(r), None),
            Err(e) => {
                tracing::error!(error = %e, "recorder did not start; the run goes on unrecorded");
                (None, Some(e.to_string()))
            }
        };
        let handle = recorder.as_ref().map(Recorder::handle);
        Self {
            dir: dir.to_path_buf(),
            recorder,
            handle,
            start_error,
            tap: SimTap::default(),
            control: ControlState::fixed(Mode::Standing),
            metrics,
            last_truth: None,
            last_scan: None,
        }
    }

    /// Perception on the last cloud, the metrics and `/trial/metrics`, the file closed, the row
    /// appended to the index.
    pub fn finish(mut self) -> RecordSummary {
        self.tap.fill(&mut self.metrics);
        if let (Some(scan), Some(truth)) = (&self.last_scan, &self.last_truth) {
            let raw: Vec<Point3<f64>> = scan.points_w.iter().map(|p| Point3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect();
            let [w, x, y, z] = truth.q_base_w;
            let robot = RobotPose {
                p_w: Point3::from(truth.p_base_w),
                q_w: UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
            };
            match pipeline::run(&raw, &robot, &PipelineConfig::default()) {
                Ok(run) => {
                    let snap = PerceptionSnapshot::from_run(&run, "world");
                    self.metrics = std::mem::take(&mut self.metrics).with_perception(&snap);
                    if let Some(h) = &self.handle {
                        h.record(truth.time_s, Sample::Perception(Box::new(snap)));
                    }
                }
                Err(e) => tracing::warn!(error = %e, "perception on the last cloud failed; no scene recorded"),
            }
        }
        close_and_index(&self.dir, self.recorder.take(), self.start_error.take(), self.metrics)
    }
}

/// Starts a recorder into `dir` (file `<stem>_<n>.mcap`, or `<scenario>_seed<seed>_<n>.mcap`), or
/// says why it could not start (the run then goes on unrecorded).
pub fn start_recorder(dir: &Path, stem: Option<&str>, meta: TrialMeta, opts: RecorderOptions) -> Result<Recorder, RecordError> {
    let r = match stem {
        Some(stem) => Recorder::start_named(dir, stem, meta, opts),
        None => Recorder::start(dir, meta, opts),
    };
    r.inspect_err(|e| tracing::error!(error = %e, "recorder did not start; the run goes on unrecorded"))
}

/// Writes `/trial/metrics`, closes the file and appends the trial's row to `DIR/trials.csv`
/// (`recorder` absent: the row says why with `start_error`).
pub fn close_and_index(dir: &Path, recorder: Option<Recorder>, start_error: Option<String>, metrics: TrialMetrics) -> RecordSummary {
    let report = recorder.map(|r| r.finish(Some(metrics.clone())));
    let (recorded, unrecorded_reason) = match (&report, start_error) {
        (Some(r), _) => match &r.status {
            crate::record::RecordingStatus::Recorded => (true, None),
            crate::record::RecordingStatus::Unrecorded { reason } => (false, Some(reason.clone())),
        },
        (None, e) => (false, e),
    };
    let file = report.as_ref().map(|r| r.path.clone());
    let row = TrialRow {
        file: file.as_ref().and_then(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        recorded,
        dropped: report.as_ref().map_or(0, |r| r.dropped),
        unrecorded_reason: unrecorded_reason.clone(),
        metrics: metrics.clone(),
    };
    let index = TrialIndex::in_dir(dir);
    let indexed = match index.append(&row) {
        Ok(()) => true,
        Err(e) => {
            tracing::error!(error = %e, "trial index not written");
            false
        }
    };
    RecordSummary { file, index: index.path().to_path_buf(), indexed, recorded, unrecorded_reason, report, metrics }
}

/// Where and how a mission is recorded.
#[derive(Debug, Clone)]
pub struct MissionRecordTo {
    /// The folder (files and `trials.csv`).
    pub dir: PathBuf,
    /// File stem (default `<scenario>_seed<seed>`).
    pub stem: Option<String>,
    /// The command (`felis mission`, `felis experiment trials`).
    pub command: String,
    /// More `felis.trial` metadata (experiment group, …).
    pub extra: BTreeMap<String, String>,
}

/// The `felis.trial` metadata of a mission.
pub fn mission_meta(m: &Mission, scenario: &str, seed: u64, to: &MissionRecordTo) -> TrialMeta {
    let r = m.report();
    let mut extra = to.extra.clone();
    extra.insert("run".into(), "mission (perceive, plan, navigate, pedipulate, push)".into());
    extra.insert("strategy".into(), r.strategy.name().to_string());
    extra.insert("navigation".into(), serde_json::to_value(r.navigation).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default());
    extra.insert("auto_confirm".into(), r.auto.to_string());
    for (policy, status) in &r.policies {
        extra.insert(format!("policy.{policy}"), status.clone());
    }
    TrialMeta { scenario: scenario.into(), seed, source: "sim".into(), command: to.command.clone(), slope_deg: Some(r.slope_true_deg), extra }
}

/// Runs `m` to its end, recording it (a simulated clock: `Overflow::Block`, nothing dropped, the
/// same seed gives the same file), then indexes it. `m` must not have ticked yet.
pub fn record_mission(m: &mut Mission, scenario: &str, seed: u64, to: &MissionRecordTo) -> (MissionReport, RecordSummary) {
    let meta = mission_meta(m, scenario, seed, to);
    let (recorder, start_error) = match start_recorder(&to.dir, to.stem.as_deref(), meta, RecorderOptions::blocking()) {
        Ok(r) => (Some(r), None),
        Err(e) => (None, Some(e.to_string())),
    };
    if let Some(r) = &recorder {
        m.record_to(r.handle());
    }
    let report = m.run();
    let summary = close_and_index(&to.dir, recorder, start_error, m.trial_metrics());
    (report, summary)
}

impl StandObserver for SimRecording {
    fn tick(&mut self, truth: &Truth, cmd: &LowCmd) {
        match &self.handle {
            Some(h) => self.tap.tick(h, truth, Some(cmd), &self.control),
            None => self.tap.tick(&NullSink, truth, Some(cmd), &self.control),
        }
        self.last_truth = Some(truth.clone());
    }

    fn scan(&mut self, scan: &LidarScan) {
        if let Some(h) = &self.handle {
            self.tap.lidar(h, scan);
        }
        self.last_scan = Some(scan.clone());
    }
}

/// The one-line text of a summary.
pub fn describe(s: &RecordSummary) -> String {
    match (&s.report, s.recorded) {
        (Some(r), true) => format!(
            "recorded {} ({} messages, {:.1} MB, {} dropped); index {}",
            r.path.display(),
            r.messages,
            r.file_bytes as f64 / 1e6,
            r.dropped,
            s.index.display()
        ),
        _ => format!(
            "UNRECORDED: {}; index {}{}",
            s.unrecorded_reason.as_deref().unwrap_or("unknown reason"),
            s.index.display(),
            if s.indexed { "" } else { " (not written either)" }
        ),
    }
}
