//! Recording a mission (issue 9 "`felis mission ... --record DIR` records the whole trial"; paper I
//! contribution 4 and IV, the dataset of open-world pedipulation): what the orchestrator hands the
//! recorder — each control tick the robot's state at the documented rates (`record::tap::SimTap`:
//! 200 Hz joints, feet, odometry, and on the estimate `/odom/estimate` with its state; 50 Hz `/tf`;
//! the FSM state on change and at 1 Hz), each LiDAR
//! cloud the mission takes, each perception run with the plan the mission adopts, each phase
//! change, every policy's observation and raw action at its rate — and the trial's index row from
//! the mission's report ([`trial_metrics`], a pure function).
//!
//! Recording is a side channel: nothing here feeds back into the mission, so a recorded and an
//! unrecorded trial of the same seed run the same ticks.

use super::metrics::TraceSample;
use super::report::MissionReport;
use super::phase::Phase;
use crate::control::TickReport;
use crate::control::supervisor::Fault;
use crate::record::RecordHandle;
use crate::record::samples::{ControlState, ObjectFeatures, PhaseChange, PerceptionSnapshot, PolicyVector, Sample, TrialMetrics};
use crate::record::tap::SimTap;
use crate::sim::Truth;
use crate::sim::lidar::LidarScan;

/// A mission's recorder side: the sampling tap, and the last perceived object for the index row.
pub struct MissionTap {
    handle: RecordHandle,
    tap: SimTap,
    object: Option<ObjectFeatures>,
    /// Whether `tick` records the robot state (false when the caller records it: `felis serve`).
    ticks: bool,
}

impl MissionTap {
    /// Records into `handle`.
    pub fn new(handle: RecordHandle) -> Self {
        Self { handle, tap: SimTap::default(), object: None, ticks: true }
    }

    /// Records into `handle` all but the per-tick robot state, which the caller records itself
    /// (the live session's recorder in `felis serve`): clouds, perception, phases, policy vectors.
    pub fn events_only(handle: RecordHandle) -> Self {
        Self { ticks: false, ..Self::new(handle) }
    }

    /// One control tick: `truth` after the step, the tick's report (command, FSM state, fault).
    pub fn tick(&mut self, truth: &Truth, report: &TickReport, last_fault: Option<&Fault>) {
        if !self.ticks {
            return;
        }
        let control = ControlState::from_tick(report, last_fault);
        self.tap.tick(&self.handle, truth, Some(&report.cmd), &control);
    }

    /// The tick's state estimate, when the mission runs on one (after [`MissionTap::tick`]).
    pub fn estimate(&mut self, state: &crate::robot::BaseState, diag: &crate::robot::EstimateHealth) {
        if self.ticks {
            self.tap.estimate(&self.handle, state, diag);
        }
    }

    /// A LiDAR cloud the mission took.
    pub fn lidar(&mut self, scan: &LidarScan) {
        self.tap.lidar(&self.handle, scan);
    }

    /// A perception run (with the plan the mission adopts from it).
    pub fn perception(&mut self, t_s: f64, snap: PerceptionSnapshot) {
        if snap.object.is_some() {
            self.object.clone_from(&snap.object);
        }
        self.handle.record(t_s, Sample::Perception(Box::new(snap)));
    }

    /// A phase change.
    pub fn phase(&mut self, t_s: f64, phase: Phase, detail: String) {
        self.handle.record(t_s, Sample::Mission(PhaseChange { phase, detail }));
    }

    /// A policy step: the observation it saw and the raw action it gave (`None`: inference failed).
    pub fn policy(&mut self, t_s: f64, policy: &str, obs: &[f32], action: Option<&[f32]>) {
        self.handle.record(t_s, Sample::Observation(PolicyVector::new(policy, obs)));
        if let Some(a) = action {
            self.handle.record(t_s, Sample::Action(PolicyVector::new(policy, a)));
        }
    }

    /// The target object of the latest perception run that found one.
    pub fn object(&self) -> Option<&ObjectFeatures> {
        self.object.as_ref()
    }
}

/// The trial's index row (everything but the file) from the mission's report: the world's slope,
/// the perceived object, the base-pose goal and the pose reached (the `arrival` sample: the end of
/// Settle, else of Navigate, as Table III measures it), the strategy and the contact point the
/// spline was built from, Table III's waypoint errors, peak force, displacement and efficiency,
/// and the outcome. A column the trial did not reach stays `None`.
pub fn trial_metrics(report: &MissionReport, arrival: Option<&TraceSample>, object: Option<&ObjectFeatures>, contact_w: Option<[f64; 3]>) -> TrialMetrics {
    let t = &report.table;
    TrialMetrics {
        scenario: report.scenario.clone(),
        seed: report.seed,
        duration_s: Some(report.sim_s),
        slope_deg: Some(report.slope_true_deg),
        perceived_slope_deg: report.slope_deg,
        object_extent_m: object.map(|o| o.extent_m),
        object_centroid_w: object.map(|o| o.centroid_w),
        object_points: object.map(|o| o.points),
        target_base_pose: report.goal.map(|g| [g.x_m, g.y_m, g.yaw_deg.to_radians()]),
        achieved_base_pose: arrival.map(|s| [s.p_base_w[0], s.p_base_w[1], s.yaw]),
        strategy: Some(report.strategy.name().to_string()),
        contact_point_w: contact_w,
        waypoint_errors_m: t.waypoint_errors_m,
        max_force_n: t.max_force_n,
        displacement_m: t.displacement_m,
        efficiency: t.efficiency,
        outcome: Some(if report.failure.is_some() { "failed" } else { "done" }.into()),
        failure: report.failure.as_ref().map(|f| format!("{}: {}", f.phase.name(), f.reason)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::report::test_support::report;
    use crate::mission::report::FailureReport;
    use crate::mission::phase::Failure;

    #[test]
    fn the_index_row_of_a_done_and_of_a_failed_trial() {
        let arrival = TraceSample {
            t_s: 4.0,
            phase: Phase::Settle,
            p_base_w: [1.01, -0.49, 0.3],
            yaw: 1.5,
            foot_c: [0.0; 3],
            foot_cmd_c: None,
            fr_foot_sensor_n: 0.0,
            fr_foot_sensor_peak_n: 0.0,
            fr_foot_rock_peak_n: 0.0,
            fr_rock_force_n: 0.0,
            fr_rock_peak_n: 0.0,
            p_rock_w: None,
            estimate: None,
        };
        let m = trial_metrics(&report(None), Some(&arrival), None, Some([1.4, -0.5, 0.1]));
        assert_eq!((m.scenario.as_str(), m.seed, m.duration_s, m.slope_deg), ("flat", 7, Some(12.5), Some(0.0)));
        let g = m.target_base_pose.unwrap();
        assert!((g[0] - 1.0).abs() < 1e-12 && (g[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-12, "yaw in rad: {g:?}");
        assert_eq!(m.achieved_base_pose, Some([1.01, -0.49, 1.5]));
        assert_eq!((m.max_force_n, m.efficiency, m.waypoint_errors_m.map(|w| w[3])), (Some(40.0), Some(0.5), Some(0.04)));
        assert_eq!((m.outcome.as_deref(), m.failure.as_deref()), (Some("done"), None));
        assert_eq!((m.object_points, m.contact_point_w), (None, Some([1.4, -0.5, 0.1])));

        let f = Failure::PolicyUnavailable { policy: "navigation".into(), reason: "no file".into() };
        let failed = report(Some(FailureReport { phase: Phase::PlanBase, reason: f.to_string(), detail: f }));
        let m = trial_metrics(&failed, None, None, None);
        assert_eq!(m.outcome.as_deref(), Some("failed"));
        let why = m.failure.unwrap();
        assert!(why.starts_with("plan_base: ") && why.contains("navigation"), "{why}");
        assert_eq!(m.achieved_base_pose, None);
    }
}
