//! The per-tick sampling of a simulated robot at the rates the topic table documents (paper IV
//! dataset: joint positions, contact forces, base odometry): every physics tick (200 Hz) joint
//! states, foot forces, truth odometry and twist; every 4th tick (50 Hz) the transform tree; the
//! control state on change and once a second; LiDAR clouds as they are published. It also keeps
//! the trial's measured figures (largest FR-leg/rock force, rock displacement) for the index.

use super::samples::{hit_label, BaseTwist, Cloud, ControlState, FootForces, Frames, JointStates, OdomSource, Sample, TrialMetrics, WorldPose};
use super::writer::RecordHandle;
use crate::robot::LowCmd;
use crate::sim::Truth;
use crate::sim::lidar::LidarScan;

/// Where a tap's samples go: a recorder, or a plain list (benchmarks, tests).
pub trait SampleSink {
    /// Takes one sample; false when it was not taken.
    fn put(&self, t_s: f64, sample: Sample) -> bool;
}

impl SampleSink for RecordHandle {
    fn put(&self, t_s: f64, sample: Sample) -> bool {
        self.record(t_s, sample)
    }
}

impl SampleSink for std::cell::RefCell<Vec<(f64, Sample)>> {
    fn put(&self, t_s: f64, sample: Sample) -> bool {
        self.borrow_mut().push((t_s, sample));
        true
    }
}

/// Takes nothing: a tap that only measures (an unrecorded run still gets its figures).
pub struct NullSink;

impl SampleSink for NullSink {
    fn put(&self, _t_s: f64, _sample: Sample) -> bool {
        false
    }
}

/// Decimations, in physics ticks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TapRates {
    /// Joint states, foot forces, odometry, twist.
    pub state_every: u64,
    /// `/tf`.
    pub tf_every: u64,
    /// `/control/state` heartbeat (changes are recorded at once).
    pub control_every: u64,
}

impl Default for TapRates {
    fn default() -> Self {
        Self { state_every: 1, tf_every: 4, control_every: 200 }
    }
}

/// Samples a simulated run into a recorder.
#[derive(Debug, Clone)]
pub struct SimTap {
    rates: TapRates,
    tick: u64,
    last_control: Option<ControlState>,
    max_fr_rock_n: f64,
    rock_start: Option<[f64; 3]>,
    rock_now: Option<[f64; 3]>,
    t_start: Option<f64>,
    t_now: f64,
}

impl Default for SimTap {
    fn default() -> Self {
        Self::new(TapRates::default())
    }
}

impl SimTap {
    /// A tap with these rates.
    pub fn new(rates: TapRates) -> Self {
        Self { rates, tick: 0, last_control: None, max_fr_rock_n: 0.0, rock_start: None, rock_now: None, t_start: None, t_now: 0.0 }
    }

    /// Records one physics tick: `truth` after the step, the command in force, the control state.
    pub fn tick(&mut self, rec: &impl SampleSink, truth: &Truth, cmd: Option<&LowCmd>, control: &ControlState) {
        let t = truth.time_s;
        let k = self.tick;
        self.tick += 1;
        self.t_start.get_or_insert(t);
        self.t_now = t;
        self.max_fr_rock_n = self.max_fr_rock_n.max(truth.fr_rock_force_n);
        if let Some(p) = truth.p_rock_w {
            self.rock_start.get_or_insert(p);
            self.rock_now = Some(p);
        }
        if k % self.rates.state_every.max(1) == 0 {
            rec.put(t, Sample::Joints(JointStates::from_truth(truth, cmd)));
            rec.put(t, Sample::Feet(FootForces::from_truth(truth)));
            rec.put(t, Sample::Odometry(OdomSource::Truth, WorldPose { p_w: truth.p_base_w, q_wxyz: truth.q_base_w }));
            rec.put(t, Sample::Twist(BaseTwist::from_truth(truth)));
        }
        if k % self.rates.tf_every.max(1) == 0 {
            rec.put(t, Sample::Frames(Frames::from_truth(truth)));
        }
        let changed = self.last_control.as_ref() != Some(control);
        if changed || k % self.rates.control_every.max(1) == 0 {
            rec.put(t, Sample::Control(control.clone()));
            if changed {
                self.last_control = Some(control.clone());
            }
        }
    }

    /// Records a published LiDAR cloud (world frame, truth hit labels).
    pub fn lidar(&mut self, rec: &impl SampleSink, scan: &LidarScan) {
        rec.put(scan.time_s, Sample::Lidar(Cloud::world_from_scan(scan)));
    }

    /// Records a published cloud the caller no longer needs (moved, not copied).
    pub fn lidar_owned(&mut self, rec: &impl SampleSink, scan: LidarScan) {
        let hits = scan.hits.iter().map(|h| hit_label(*h)).collect();
        rec.put(scan.time_s, Sample::Lidar(Cloud { frame: "world".into(), points: scan.points_w, hits }));
    }

    /// Fills what the tap measured: duration, largest FR-leg/rock force, rock displacement.
    pub fn fill(&self, m: &mut TrialMetrics) {
        if let Some(t0) = self.t_start {
            m.duration_s = Some(self.t_now - t0);
            m.max_force_n = Some(self.max_fr_rock_n);
        }
        if let (Some(a), Some(b)) = (self.rock_start, self.rock_now) {
            m.displacement_m = Some(((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt());
        }
    }
}
