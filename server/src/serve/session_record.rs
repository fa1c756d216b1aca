//! `felis serve --record DIR` (issue 9 "`felis serve --record DIR` record"): the live session
//! recorded as MCAP, one file per world (a scenario reset closes the file and starts the next one:
//! one trial each), with one `trials.csv` row per file. Same topics and rates as `felis sim
//! --record` (`record::tap::SimTap`: 200 Hz state, 50 Hz `/tf`, the FSM state on change and at
//! 1 Hz, 10 Hz LiDAR), the FSM's real state (`driver: controller`) and every live perception run
//! (`/perception/*`, `/affordance/*`, from the scene thread). A live mission gets its own file (it
//! is a new world) and records into it what the session recorder does not see: the clouds it
//! takes, its perception runs, its phases and every policy's observation and action
//! (`Mission::record_events_to`); its file's index row is the mission's (`Mission::trial_metrics`).
//!
//! The control loop never waits on it: samples go through the recorder's bounded channel with
//! `Overflow::Drop` (dropped samples are counted in the file, the row and `/api/state`), and the
//! slow parts — creating a file, closing one (which drains the writer), appending the index row —
//! happen on a manager thread the loop only sends `try_send` messages to; the new file's handle
//! comes back on a channel the loop polls. Samples between closing one file and opening the next
//! (a few milliseconds after a reset) are not recorded. An unwritable folder or a disk that fills
//! up is logged and shown in `/api/state` (`recording.recording = false`, with the reason); the
//! session goes on unrecorded.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{self, Receiver, SyncSender, TrySendError};
use std::thread::JoinHandle;

use super::hub::{Hub, RecordingState, lock};
use crate::control::TickReport;
use crate::control::supervisor::Fault;
use crate::record::samples::ControlState;
use crate::record::tap::{NullSink, SimTap};
use crate::record::{RecordError, RecordHandle, Recorder, RecorderOptions, RecordingStatus, TrialIndex, TrialMeta, TrialMetrics, TrialRow};
use crate::sim::Truth;
use crate::sim::lidar::LidarScan;

/// One world's worth of recording, as the manager sees it.
enum Ctl {
    /// Close the current file (with these metrics) and, when `next` is set, open the next one.
    Rotate { metrics: Option<Box<TrialMetrics>>, next: Option<TrialMeta> },
}

/// What the manager hands back after opening a file.
type Opened = Result<(RecordHandle, PathBuf), RecordError>;

/// The loop's side of the session recording.
pub struct SessionRecorder {
    hub: Arc<Hub>,
    dir: PathBuf,
    ctl: Option<SyncSender<Ctl>>,
    opened: Receiver<Opened>,
    manager: Option<JoinHandle<()>>,
    handle: Option<RecordHandle>,
    tap: SimTap,
    metrics: TrialMetrics,
    revision: u32,
    file: Option<String>,
    files_done: u32,
    last_reason: Option<String>,
    /// The index row of the live mission of this world, once it ended (replaces the tap's).
    mission_metrics: Option<TrialMetrics>,
}

fn meta(scenario: &str, seed: u64, revision: u32) -> (TrialMeta, TrialMetrics) {
    let slope_deg = crate::sim::Scenario::load(scenario).ok().map(|s| s.draw(seed).slope_rad.to_degrees());
    let meta = TrialMeta {
        scenario: scenario.into(),
        seed,
        source: "sim".into(),
        command: "felis serve".into(),
        slope_deg,
        extra: [
            ("run".to_string(), "live console session (operator commands through the FSM)".to_string()),
            ("world_revision".to_string(), revision.to_string()),
        ]
        .into(),
    };
    let metrics = TrialMetrics { scenario: scenario.into(), seed, slope_deg, ..TrialMetrics::default() };
    (meta, metrics)
}

fn manager(dir: PathBuf, ctl: Receiver<Ctl>, opened: SyncSender<Opened>) {
    let mut current: Option<Recorder> = None;
    while let Ok(Ctl::Rotate { metrics, next }) = ctl.recv() {
        if let Some(rec) = current.take() {
            let report = rec.finish(metrics.as_deref().cloned());
            let (recorded, reason) = match &report.status {
                RecordingStatus::Recorded => (true, None),
                RecordingStatus::Unrecorded { reason } => (false, Some(reason.clone())),
            };
            tracing::info!(file = %report.path.display(), messages = report.messages, dropped = report.dropped, recorded, "session recording closed");
            let row = TrialRow {
                file: report.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
                recorded,
                dropped: report.dropped,
                unrecorded_reason: reason,
                metrics: metrics.map(|m| *m).unwrap_or_default(),
            };
            if let Err(e) = TrialIndex::in_dir(&dir).append(&row) {
                tracing::error!(error = %e, "trial index row not written");
            }
        }
        if let Some(meta) = next {
            let answer = match Recorder::start(&dir, meta, RecorderOptions::default()) {
                Ok(rec) => {
                    let out = Ok((rec.handle(), rec.path().to_path_buf()));
                    current = Some(rec);
                    out
                }
                Err(e) => {
                    tracing::error!(error = %e, "session recorder did not start; the session goes on unrecorded");
                    Err(e)
                }
            };
            if opened.send(answer).is_err() {
                break;
            }
        }
    }
    // The loop is gone: close whatever is open.
    if let Some(rec) = current.take() {
        rec.finish(None);
    }
}

impl SessionRecorder {
    /// Starts recording world 0 of `scenario` / `seed` into `dir` (the file opens on the manager
    /// thread; until then samples are not recorded).
    pub fn start(hub: Arc<Hub>, dir: &Path, scenario: &str, seed: u64) -> std::io::Result<Self> {
        let (ctl_tx, ctl_rx) = mpsc::sync_channel(8);
        let (opened_tx, opened_rx) = mpsc::sync_channel(8);
        let d = dir.to_path_buf();
        let manager = std::thread::Builder::new().name("felis-session-rec".into()).spawn(move || manager(d, ctl_rx, opened_tx))?;
        let (m, metrics) = meta(scenario, seed, 0);
        let mut s = Self {
            hub,
            dir: dir.to_path_buf(),
            ctl: Some(ctl_tx),
            opened: opened_rx,
            manager: Some(manager),
            handle: None,
            tap: SimTap::default(),
            metrics,
            revision: 0,
            file: None,
            files_done: 0,
            last_reason: None,
            mission_metrics: None,
        };
        s.send(Ctl::Rotate { metrics: None, next: Some(m) });
        // The loop has not started yet: wait for the first file, so the session is recorded from
        // its first tick (later rotations never wait).
        match s.opened.recv_timeout(std::time::Duration::from_secs(5)) {
            Ok(o) => s.take_opened(o),
            Err(_) => tracing::warn!("the first session file is slow to open; recording starts when it is ready"),
        }
        s.publish_state();
        Ok(s)
    }

    fn send(&mut self, c: Ctl) {
        if let Some(tx) = &self.ctl {
            match tx.try_send(c) {
                Ok(()) => {}
                Err(TrySendError::Full(_)) => tracing::warn!("session recorder busy: a rotation was skipped"),
                Err(TrySendError::Disconnected(_)) => tracing::error!("session recorder thread is gone"),
            }
        }
    }

    fn publish_state(&self) {
        let healthy = self.handle.as_ref().is_some_and(|h| h.is_healthy());
        let reason = match (&self.handle, &self.last_reason) {
            (Some(h), _) if !h.is_healthy() => Some("the writer failed (disk full?): see the server log".to_string()),
            (None, Some(r)) => Some(r.clone()),
            _ => None,
        };
        *lock(&self.hub.recording) = Some(RecordingState {
            file: self.file.clone(),
            recording: healthy,
            reason,
            dropped: self.handle.as_ref().map_or(0, |h| h.dropped()),
            files_done: self.files_done,
        });
    }

    /// Picks up a newly opened file, if the manager has one ready.
    fn poll_opened(&mut self) {
        while let Ok(o) = self.opened.try_recv() {
            self.take_opened(o);
        }
    }

    fn take_opened(&mut self, o: Opened) {
        match o {
            Ok((h, path)) => {
                tracing::info!(file = %path.display(), "recording the session");
                lock(&self.hub.perception_tap).handle = Some((self.revision, h.clone()));
                self.handle = Some(h);
                self.file = Some(path.display().to_string());
                self.last_reason = None;
            }
            Err(e) => {
                self.handle = None;
                self.file = None;
                self.last_reason = Some(e.to_string());
            }
        }
        self.publish_state();
    }

    /// Records one control tick (truth after the step, the command sent, the FSM state).
    pub fn tick(&mut self, truth: &Truth, report: &TickReport, last_fault: Option<&Fault>) {
        self.poll_opened();
        let control = ControlState::from_tick(report, last_fault);
        match &self.handle {
            Some(h) => self.tap.tick(h, truth, Some(&report.cmd), &control),
            None => self.tap.tick(&NullSink, truth, Some(&report.cmd), &control),
        }
        if report.tick.is_multiple_of(200) {
            self.publish_state();
        }
    }

    /// Records a LiDAR scan.
    pub fn lidar(&mut self, scan: &LidarScan) {
        if let Some(h) = &self.handle {
            self.tap.lidar(h, scan);
        }
    }

    /// The current file's handle when it records world `revision` (a live mission records its
    /// clouds, perception, phases and policy vectors into it: `Mission::record_events_to`).
    pub fn handle_for(&mut self, revision: u32) -> Option<RecordHandle> {
        self.poll_opened();
        (self.revision == revision).then(|| self.handle.clone()).flatten()
    }

    /// The live mission of this world ended: its metrics become the file's index row.
    pub fn mission_ended(&mut self, metrics: TrialMetrics) {
        self.mission_metrics = Some(metrics);
    }

    fn metrics_now(&mut self) -> TrialMetrics {
        if let Some(m) = self.mission_metrics.take() {
            lock(&self.hub.perception_tap).latest = None;
            return m;
        }
        let mut m = self.metrics.clone();
        self.tap.fill(&mut m);
        if let Some(s) = lock(&self.hub.perception_tap).latest.take() {
            m = m.with_perception(&s);
        }
        m
    }

    /// A new world (scenario reset): closes this file, opens the next.
    pub fn rotate(&mut self, scenario: &str, seed: u64, revision: u32) {
        let metrics = self.metrics_now();
        {
            let mut p = lock(&self.hub.perception_tap);
            p.handle = None;
            p.latest = None;
        }
        if self.handle.take().is_some() {
            self.files_done += 1;
        }
        self.file = None;
        let (m, metrics_next) = meta(scenario, seed, revision);
        self.send(Ctl::Rotate { metrics: Some(Box::new(metrics)), next: Some(m) });
        self.tap = SimTap::default();
        self.metrics = metrics_next;
        self.revision = revision;
        self.publish_state();
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

impl Drop for SessionRecorder {
    /// Closes the last file with its metrics and waits for the manager (the loop has stopped).
    fn drop(&mut self) {
        let metrics = self.metrics_now();
        lock(&self.hub.perception_tap).handle = None;
        if self.handle.take().is_some() {
            self.files_done += 1;
        }
        if let Some(tx) = self.ctl.take() {
            let _ = tx.send(Ctl::Rotate { metrics: Some(Box::new(metrics)), next: None });
        }
        if let Some(m) = self.manager.take()
            && m.join().is_err()
        {
            tracing::error!("the session recorder thread panicked");
        }
        self.publish_state();
    }
}
