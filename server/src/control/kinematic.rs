//! A kinematic stand-in `Robot` for controller tests and fault runs: each enabled joint follows its
//! commanded target with a first-order lag, the base stays upright (paper V; go2-facts.md §1.3's
//! `/lowcmd` → `/lowstate` loop without physics). `sim::SimRobot` replaces it wherever physics matters.

use crate::go2::{NUM_JOINTS, PHYSICS_DT, SIT_POS};
use crate::robot::{LowCmd, LowState, Robot, RobotError};

/// Time constant of the joints' response to a PD target, s.
pub const FOLLOW_TAU_S: f64 = 0.04;

/// A robot whose joints follow the command, without dynamics.
#[derive(Debug, Clone)]
pub struct KinematicRobot {
    state: LowState,
    cmd: LowCmd,
}

impl KinematicRobot {
    /// Upright at joint positions `q`, time 0, motors off.
    pub fn new(q: [f64; NUM_JOINTS]) -> Self {
        let mut state = LowState { q, foot_force: [37.0; 4], ..LowState::default() };
        state.imu.quat_wxyz = [1.0, 0.0, 0.0, 0.0];
        state.imu.acc_b = [0.0, 0.0, 9.81];
        Self { state, cmd: LowCmd::off() }
    }

    /// Sitting (SitPos, within the mechanical range), as a robot waits on the ground.
    pub fn sitting() -> Self {
        Self::new(super::lowcmd::clamp_to_range(&SIT_POS, &SIT_POS))
    }
}

impl Robot for KinematicRobot {
    fn low_state(&self) -> &LowState {
        &self.state
    }

    fn send(&mut self, cmd: &LowCmd) -> Result<(), RobotError> {
        if !cmd.is_finite() {
            return Err(RobotError::BadCommand("non-finite LowCmd".into()));
        }
        self.cmd = cmd.clone();
        Ok(())
    }

    fn advance(&mut self) -> Result<(), RobotError> {
        let dt = self.dt();
        let a = (dt / FOLLOW_TAU_S).min(1.0);
        for j in 0..NUM_JOINTS {
            let driven = self.cmd.enabled[j] && self.cmd.kp[j] > 0.0;
            let dq = if driven { (self.cmd.q[j] - self.state.q[j]) * a / dt } else { 0.0 };
            self.state.q[j] += dq * dt;
            self.state.dq[j] = dq;
        }
        self.state.time_s += dt;
        Ok(())
    }

    fn dt(&self) -> f64 {
        PHYSICS_DT
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::go2::{GAINS_STAND, STAND_POS};

    #[test]
    fn follows_enabled_targets_and_ignores_off_motors() {
        let mut r = KinematicRobot::sitting();
        r.send(&LowCmd::pd(STAND_POS, GAINS_STAND)).unwrap();
        for _ in 0..200 {
            r.advance().unwrap();
        }
        assert!(r.low_state().q.iter().zip(STAND_POS).all(|(q, t)| (q - t).abs() < 1e-6));
        assert!((r.low_state().time_s - 1.0).abs() < 1e-9);
        r.send(&LowCmd::off()).unwrap();
        let q = r.low_state().q;
        r.advance().unwrap();
        assert_eq!(r.low_state().q, q);
        let mut bad = LowCmd::pd(STAND_POS, GAINS_STAND);
        bad.q[0] = f64::NAN;
        assert!(r.send(&bad).is_err());
    }
}
