//! The per-tick sampling of a simulated robot at the rates the topic table documents (paper IV
//! dataset: joint positions, contact forces, base odometry): every physics tick (200 Hz) joint
//! states, foot forces, truth odometry and twist; every 4th tick (50 Hz) the transform tree; the
//! control state on change and once a second; LiDAR clouds as they are published. It also keeps
//! the trial's measured figures (largest FR-leg/rock force, rock displacement) for the index.

use super::samples::{hit_label, BaseTwist, Cloud, ControlState, EstimateState, FootForces, Frames, JointStates, OdomSource, Sample, TrialMetrics, WorldPose};
use crate::robot::{BaseState, EstimateHealth};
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
        if k.is_multiple_of(self.rates.state_every.max(1)) {
            rec.put(t, Sample::Joints(JointStates::from_truth(truth, cmd)));
            rec.put(t, Sample::Feet(FootForces::from_truth(truth)));
            rec.put(t, Sample::Odometry(OdomSource::Truth, WorldPose { p_w: truth.p_base_w, q_wxyz: truth.q_base_w }));
            rec.put(t, Sample::Twist(BaseTwist::from_truth(truth)));
        }
        if k.is_multiple_of(self.rates.tf_every.max(1)) {
            rec.put(t, Sample::Frames(Frames::from_truth(truth)));
        }
        // A change counts as recorded only once the sink took it: a change refused (a full queue,
        // or no file open yet) is offered again next tick, so a mode never goes missing.
        let changed = self.last_control.as_ref() != Some(control);
        if changed || k.is_multiple_of(self.rates.control_every.max(1)) {
            let taken = rec.put(t, Sample::Control(control.clone()));
            if changed && taken {
                self.last_control = Some(control.clone());
            }
        }
    }

    /// Records the state estimate of the tick `tick` last recorded, at the state rate: its pose on
    /// `/odom/estimate`, its velocity, ground and the contact probabilities on `/odom/estimate/state`.
    pub fn estimate(&mut self, rec: &impl SampleSink, state: &BaseState, diag: &EstimateHealth) {
        if self.tick == 0 || !(self.tick - 1).is_multiple_of(self.rates.state_every.max(1)) {
            return;
        }
        let t = self.t_now;
        rec.put(t, Sample::Odometry(OdomSource::Estimate, WorldPose { p_w: state.p_base_w, q_wxyz: state.q_base_w }));
        rec.put(t, Sample::Estimate(EstimateState::new(state, diag)));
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::{Cell, RefCell};

    /// Refuses the first `refuse` samples (a full queue, a file not yet open), then keeps them.
    struct Busy {
        refuse: Cell<usize>,
        kept: RefCell<Vec<(f64, Sample)>>,
    }

    impl SampleSink for Busy {
        fn put(&self, t_s: f64, sample: Sample) -> bool {
            if self.refuse.get() > 0 {
                self.refuse.set(self.refuse.get() - 1);
                return false;
            }
            self.kept.borrow_mut().push((t_s, sample));
            true
        }
    }

    fn modes(kept: &[(f64, Sample)]) -> Vec<(f64, Mode)> {
        kept.iter().filter_map(|(t, s)| if let Sample::Control(c) = s { Some((*t, c.mode)) } else { None }).collect()
    }

    use felis_shared::modes::Mode;

    /// A robot at rest at the origin, at time `t_s`.
    fn at_rest(t_s: f64) -> Truth {
        Truth {
            time_s: t_s,
            p_base_w: [0.0, 0.0, 0.3],
            q_base_w: [1.0, 0.0, 0.0, 0.0],
            v_base_w: [0.0; 3],
            v_base_b: [0.0; 3],
            w_base_b: [0.0; 3],
            g_proj_b: [0.0, 0.0, -1.0],
            q: [0.0; crate::go2::NUM_JOINTS],
            dq: [0.0; crate::go2::NUM_JOINTS],
            tau: [0.0; crate::go2::NUM_JOINTS],
            p_feet_w: [[0.0; 3]; 4],
            foot_force: [0.0; 4],
            foot_force_w: [[0.0; 3]; 4],
            fr_rock_force_n: 0.0,
            fr_rock_force_w: [0.0; 3],
            p_rock_w: None,
            q_rock_w: None,
            body_on_rock: false,
            body_on_terrain: false,
        }
    }

    #[test]
    fn a_refused_mode_change_is_offered_again_until_taken() {
        // Heartbeat far away, so only changes write the control state.
        let mut tap = SimTap::new(TapRates { state_every: 1000, tf_every: 1000, control_every: 1000 });
        // Tick 0 writes joints, feet, odometry, twist, tf (5) and the control state: refuse all
        // six and the next tick's control state too.
        let sink = Busy { refuse: Cell::new(7), kept: RefCell::new(Vec::new()) };
        let idle = ControlState::fixed(Mode::Idle);
        for k in 0..4 {
            tap.tick(&sink, &at_rest(k as f64 * 0.005), None, &idle);
        }
        // Taken at tick 2 (0.010 s), once: not repeated after it was taken.
        assert_eq!(modes(&sink.kept.borrow()), vec![(0.010, Mode::Idle)]);
        let standing = ControlState::fixed(Mode::Standing);
        tap.tick(&sink, &at_rest(0.020), None, &standing);
        assert_eq!(modes(&sink.kept.borrow()).last(), Some(&(0.020, Mode::Standing)));
    }

    #[test]
    fn an_unrecorded_stretch_does_not_hide_the_mode_from_a_file_opened_later() {
        // The session ticks into NullSink until its file opens; the first recorded tick must
        // still carry the control state, not wait for the 1 Hz heartbeat.
        let mut tap = SimTap::default();
        let standing = ControlState::fixed(Mode::Standing);
        for k in 0..50 {
            tap.tick(&NullSink, &at_rest(k as f64 * 0.005), None, &standing);
        }
        let kept = RefCell::new(Vec::new());
        tap.tick(&kept, &at_rest(0.250), None, &standing);
        assert_eq!(modes(&kept.borrow()), vec![(0.250, Mode::Standing)]);
    }
}
