//! The simulated Go2's sport mode, for `felis go2-sim --sport` (issue 32; go2-facts.md §4.4): the
//! firmware's high-level controller behind the SDK's sport API (service "sport": Damp 1001,
//! BalanceStand 1002, StopMove 1003, StandUp 1004, StandDown 1005, RecoveryStand 1006, Move 1008)
//! and the motion switcher (CheckMode 1001, SelectMode 1002, ReleaseMode 1003), with our
//! locomotion policy as its walking gait.
//!
//! While sport mode is on the robot publishes `rt/sportmodestate` and ignores `rt/lowcmd`, as a
//! Go2 does; ReleaseMode turns it off (motors passive) and low-level control may begin. The gait
//! reads the simulator's truth for its base state: it stands in for the firmware's own estimator.
//! `Move` must be repeated (a Go2 stops after about a second without one).

use serde::Deserialize;

use super::idl;
use crate::go2;
use crate::policy::driver::{LocomotionDriver, LocomotionLayout};
use crate::policy::onnx::OnnxPolicy;
use crate::robot::{LowCmd, Robot};
use crate::sim::SimRobot;

/// Sport API ids (go2-facts.md §4.4).
pub mod api {
    /// Damp.
    pub const DAMP: i64 = 1001;
    /// BalanceStand.
    pub const BALANCE_STAND: i64 = 1002;
    /// StopMove.
    pub const STOP_MOVE: i64 = 1003;
    /// StandUp.
    pub const STAND_UP: i64 = 1004;
    /// StandDown.
    pub const STAND_DOWN: i64 = 1005;
    /// RecoveryStand.
    pub const RECOVERY_STAND: i64 = 1006;
    /// Move (vx, vy, vyaw) as JSON {"x", "y", "z"}.
    pub const MOVE: i64 = 1008;
    /// Motion switcher CheckMode.
    pub const CHECK_MODE: i64 = 1001;
    /// Motion switcher SelectMode.
    pub const SELECT_MODE: i64 = 1002;
    /// Motion switcher ReleaseMode.
    pub const RELEASE_MODE: i64 = 1003;
}

/// The SDK's "unknown api" status code.
pub const STATUS_UNKNOWN_API: i32 = 3203;
/// A `Move` holds this long, s.
pub const MOVE_HOLD_S: f64 = 1.0;
/// Stand-up and stand-down ramps, s.
pub const RAMP_S: f64 = 1.5;

/// What the firmware is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gait {
    /// Damping on every joint.
    Damp,
    /// Ramping from `from` to the stand pose (or the sit pose when `down`), started at `t0`.
    Ramp { from: [f64; go2::NUM_JOINTS], down: bool, t0: f64 },
    /// Walking at a velocity command until `until_s`.
    Walk { cmd: [f64; 3], until_s: f64 },
}

#[derive(Deserialize)]
struct MoveParams {
    x: f64,
    y: f64,
    z: f64,
}

/// The sport firmware of one simulated robot.
pub struct SportFirmware {
    /// Whether sport mode is on.
    pub on: bool,
    gait: Gait,
    driver: LocomotionDriver,
    policy: Option<OnnxPolicy>,
    last_act: Option<LowCmd>,
    steps: u64,
}

impl SportFirmware {
    /// Sport mode on, damping the lying robot; `policy` walks it (without one, Move answers an error).
    pub fn new(policy: Option<OnnxPolicy>) -> Self {
        Self { on: true, gait: Gait::Damp, driver: LocomotionDriver::new(LocomotionLayout::Locomotion), policy, last_act: None, steps: 0 }
    }

    /// Handles one sport request at sim time `now_s`; the status code of the reply.
    pub fn sport_request(&mut self, req: &idl::Request, sim: &SimRobot, now_s: f64) -> i32 {
        if !self.on {
            return STATUS_UNKNOWN_API;
        }
        let q = sim.low_state().q;
        match req.header.identity.api_id {
            api::DAMP => self.gait = Gait::Damp,
            api::STAND_UP | api::RECOVERY_STAND | api::BALANCE_STAND => {
                if !matches!(self.gait, Gait::Walk { .. }) {
                    self.gait = Gait::Ramp { from: q, down: false, t0: now_s };
                } else {
                    self.gait = Gait::Walk { cmd: [0.0; 3], until_s: now_s + MOVE_HOLD_S };
                }
            }
            api::STAND_DOWN => self.gait = Gait::Ramp { from: q, down: true, t0: now_s },
            api::STOP_MOVE => {
                if let Gait::Walk { .. } = self.gait {
                    self.gait = Gait::Walk { cmd: [0.0; 3], until_s: now_s + MOVE_HOLD_S };
                }
            }
            api::MOVE => {
                let Ok(p) = serde_json::from_str::<MoveParams>(&req.parameter) else { return 4001 };
                if self.policy.is_none() || ![p.x, p.y, p.z].iter().all(|v| v.is_finite()) {
                    return 4002;
                }
                let cmd = [p.x.clamp(-1.0, 1.0), p.y.clamp(-1.0, 1.0), p.z.clamp(-1.0, 1.0)];
                if !matches!(self.gait, Gait::Walk { .. }) {
                    self.driver.reset();
                }
                self.gait = Gait::Walk { cmd, until_s: now_s + MOVE_HOLD_S };
            }
            _ => return STATUS_UNKNOWN_API,
        }
        0
    }

    /// Handles one motion-switcher request; (status, reply data).
    pub fn switcher_request(&mut self, req: &idl::Request) -> (i32, String) {
        match req.header.identity.api_id {
            api::CHECK_MODE => (0, format!(r#"{{"name":"{}"}}"#, if self.on { "normal" } else { "" })),
            api::RELEASE_MODE => {
                self.on = false;
                (0, String::new())
            }
            api::SELECT_MODE => {
                self.on = true;
                self.gait = Gait::Damp;
                (0, String::new())
            }
            _ => (STATUS_UNKNOWN_API, String::new()),
        }
    }

    /// The motor command for this physics step at sim time `now_s`.
    pub fn command(&mut self, sim: &SimRobot, now_s: f64) -> LowCmd {
        self.steps += 1;
        let q = sim.low_state().q;
        match self.gait {
            Gait::Damp => LowCmd { kp: [0.0; go2::NUM_JOINTS], ..LowCmd::pd(q, go2::GAINS_DAMPING) },
            Gait::Ramp { from, down, t0 } => {
                let a = ((now_s - t0) / RAMP_S).clamp(0.0, 1.0);
                let to = if down { go2::SIT_POS } else { go2::STAND_POS };
                LowCmd::pd(std::array::from_fn(|j| from[j] * (1.0 - a) + to[j] * a), go2::GAINS_STAND)
            }
            Gait::Walk { cmd, until_s } => {
                let cmd = if now_s > until_s { [0.0; 3] } else { cmd };
                let due = self.steps.is_multiple_of(go2::POLICY_DECIMATION as u64) || self.last_act.is_none();
                if due && let Some(policy) = &self.policy {
                    let state = sim.base_state_of(&sim.truth());
                    match self.driver.act(policy, &state, &cmd) {
                        Ok(low) => self.last_act = Some(low),
                        Err(e) => {
                            tracing::warn!("go2-sim sport gait: {e}; damping");
                            self.gait = Gait::Damp;
                        }
                    }
                }
                self.last_act.clone().unwrap_or_else(|| LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND))
            }
        }
    }

    /// `rt/sportmodestate` now.
    pub fn state(&self, sim: &SimRobot, now_s: f64) -> idl::SportModeState {
        let t = sim.truth();
        let low = sim.low_state();
        let mode = match self.gait {
            Gait::Damp => 0,
            Gait::Ramp { down: true, .. } => 5,
            Gait::Ramp { .. } => 1,
            Gait::Walk { .. } => 3,
        };
        let ground = sim.world().spec.ground_height(t.p_base_w[0], t.p_base_w[1]);
        idl::SportModeState {
            stamp: idl::TimeSpec { sec: now_s.floor() as i32, nanosec: (now_s.fract() * 1e9) as u32 },
            imu_state: idl::ImuState { quaternion: low.imu.quat_wxyz.map(|v| v as f32), gyroscope: low.imu.gyro_b.map(|v| v as f32), accelerometer: low.imu.acc_b.map(|v| v as f32), ..Default::default() },
            mode,
            position: t.p_base_w.map(|v| v as f32),
            body_height: (t.p_base_w[2] - ground) as f32,
            velocity: t.v_base_w.map(|v| v as f32),
            yaw_speed: t.w_base_b[2] as f32,
            foot_force: low.foot_force.map(|f| f.round().clamp(i16::MIN as f64, i16::MAX as f64) as i16),
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request(api_id: i64, parameter: &str) -> idl::Request {
        idl::Request { header: idl::RequestHeader { identity: idl::RequestIdentity { id: 1, api_id }, ..Default::default() }, parameter: parameter.into(), binary: vec![] }
    }

    #[test]
    fn release_mode_turns_sport_off_and_the_sport_api_with_it() {
        let mut fw = SportFirmware::new(None);
        assert_eq!(fw.switcher_request(&request(api::CHECK_MODE, "")), (0, r#"{"name":"normal"}"#.to_string()));
        assert_eq!(fw.switcher_request(&request(api::RELEASE_MODE, "")).0, 0);
        assert!(!fw.on);
        assert_eq!(fw.switcher_request(&request(api::CHECK_MODE, "")), (0, r#"{"name":""}"#.to_string()));
        assert_eq!(fw.switcher_request(&request(2099, "")).0, STATUS_UNKNOWN_API);
    }
}
