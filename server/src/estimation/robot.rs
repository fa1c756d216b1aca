//! `Estimated`: any [`MissionRobot`] whose base state is the estimator's (paper V) instead of what
//! the inner robot reports. Each `advance()` feeds the inner robot's new `LowState` to the
//! estimator; `base_state()` returns the estimate, its ground height from the stance feet; the
//! LiDAR cloud's world points are placed with the estimated pose, as on the real robot. The
//! terrain (`terrain_height_w`, the navigation goal's height) is the estimator's ground plane
//! through the stance feet, extended to (x, y): it lies in the estimate's frame, vertical drift
//! included, as the base height the policies read does; the simulator's terrain would not. The
//! simulator (`sim()`, for sim-only metrics and truth overlays) passes through. A diverged
//! estimate fails the tick with the estimator's reason, so no non-finite state reaches a policy.
//!
//! The odometry frame is anchored at the pose the inner robot reports when it is wrapped (the
//! world frame of the trial); a sim-only teleport (`sim_mut`) re-anchors it at the new pose. Apart
//! from these two anchors the estimator reads `LowState` alone.

use nalgebra::{Point3, UnitQuaternion};

use super::config::EstimatorConfig;
use super::estimator::{Diagnostics, Estimator};
use crate::robot::{BaseState, EstimateHealth, LowCmd, LowState, MissionRobot, Robot, RobotError};
use crate::sim::lidar::LidarScan;
use crate::sim::SimRobot;

/// A robot whose base state is estimated from its `LowState`.
pub struct Estimated<R> {
    inner: R,
    est: Estimator,
    reanchor: bool,
}

impl<R: MissionRobot> Estimated<R> {
    /// Wraps `inner`, initialising the estimator from its standing state now.
    pub fn new(inner: R, cfg: EstimatorConfig) -> Self {
        let est = Estimator::standing(cfg, inner.low_state(), inner.base_state().p_base_w);
        Self { inner, est, reanchor: false }
    }

    /// The estimator.
    pub fn estimator(&self) -> &Estimator {
        &self.est
    }

    /// The filter's health after the last tick.
    pub fn diagnostics(&self) -> &Diagnostics {
        self.est.diagnostics()
    }

    /// The wrapped robot.
    pub fn inner(&self) -> &R {
        &self.inner
    }
}

impl<R: MissionRobot> Robot for Estimated<R> {
    fn low_state(&self) -> &LowState {
        self.inner.low_state()
    }

    fn send(&mut self, cmd: &LowCmd) -> Result<(), RobotError> {
        self.inner.send(cmd)
    }

    fn advance(&mut self) -> Result<(), RobotError> {
        self.inner.advance()?;
        if std::mem::take(&mut self.reanchor) {
            let p = self.inner.base_state().p_base_w;
            self.est.reanchor(self.inner.low_state(), p);
            return Ok(());
        }
        self.est.update(self.inner.low_state()).map_err(|e| RobotError::Backend(e.to_string()))
    }

    fn dt(&self) -> f64 {
        self.inner.dt()
    }
}

impl<R: MissionRobot> MissionRobot for Estimated<R> {
    fn base_state(&self) -> BaseState {
        self.est.state().clone()
    }

    /// The estimator's stance plane, in the estimate's frame (the simulator's terrain is not).
    fn terrain_height_w(&self, x: f64, y: f64) -> f64 {
        self.est.ground_height(x, y)
    }

    fn lidar_period_s(&self) -> f64 {
        self.inner.lidar_period_s()
    }

    fn lidar_scan(&mut self) -> LidarScan {
        let mut scan = self.inner.lidar_scan();
        let s = self.est.state();
        let [w, x, y, z] = s.q_base_w;
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        let p = Point3::from(s.p_base_w);
        scan.points_w = scan
            .points_b
            .iter()
            .map(|b| {
                let pw = p + q * nalgebra::Vector3::new(b[0] as f64, b[1] as f64, b[2] as f64);
                [pw.x as f32, pw.y as f32, pw.z as f32]
            })
            .collect();
        scan
    }

    fn sim(&self) -> Option<&SimRobot> {
        self.inner.sim()
    }

    fn sim_mut(&mut self) -> Option<&mut SimRobot> {
        self.reanchor = true;
        self.inner.sim_mut()
    }

    fn estimation(&self) -> Option<EstimateHealth> {
        let d = self.est.diagnostics();
        Some(EstimateHealth { contact_probability: d.contact_probability, stance: d.stance, position_std_m: d.position_std_m, velocity_std_mps: d.velocity_std_mps })
    }

    fn link(&self) -> Option<crate::robot::LinkHealth> {
        self.inner.link()
    }

    fn remote(&self) -> Option<crate::robot::Remote> {
        self.inner.remote()
    }
}
