//! Faults → safe modes: the checks that override the FSM within the tick a fault is detected (paper V
//! "Sim-to-Real": the posture monitor "overriding the FSM in emergency conditions"; go2-facts.md §1.3,
//! where go2_rl_ws only warns on bad or stale actions).
//!
//! | Fault | Safe mode | Checked in |
//! |---|---|---|
//! | sensor frame (LowState) non-finite (any field: time, IMU, joints, torques, foot forces) or > 100 ms old | Damping | every mode but Idle (motors off) |
//! | base tilt: projected gravity z > −0.5 | Damping | every mode but Idle |
//! | policy inference error, action NaN/Inf, wrong length, missing or > 100 ms old | Damping | Walking, Pedipulation (the active policy) |
//! | hard joint-limit violation | EmergencySitting | as the joint-limit guard (`posture`) |
//! | kill request | Killed | the FSM (recorded here) |
//!
//! Damping and Killed are never overridden (both are safer than anything a fault would choose), and
//! Damping outranks EmergencySitting when both are due. Every fault is logged with its cause and
//! kept as [`Supervisor::last_fault`].

use felis_shared::modes::{Mode, RequestSource};

use super::actions::{ActionProblem, is_stale};
use crate::go2::JOINT_NAMES_SDK;
use crate::robot::LowState;

/// Sensor frames older than this are stale, s.
pub const SENSOR_STALE_AFTER_S: f64 = 0.1;
/// Largest allowed z of gravity projected in the base frame (−1 upright; −0.5 is 60° of tilt).
pub const TILT_GRAVITY_Z_MAX: f64 = -0.5;

/// Why a safe mode was entered.
#[derive(Debug, Clone, PartialEq, serde::Serialize, thiserror::Error)]
pub enum FaultCause {
    /// A kill request.
    #[error("kill requested by {0:?}")]
    Kill(RequestSource),
    /// A sensor value is NaN or infinite, or the IMU quaternion is zero.
    #[error("sensor frame invalid: {0}")]
    SensorNonFinite(&'static str),
    /// No new sensor frame for longer than [`SENSOR_STALE_AFTER_S`].
    #[error("sensor frame stale: {age_s:.3} s old")]
    SensorStale {
        /// Time since the last new frame, s.
        age_s: f64,
    },
    /// The base is tilted beyond [`TILT_GRAVITY_Z_MAX`].
    #[error("base tilt: projected gravity z = {gravity_z:.3} > {TILT_GRAVITY_Z_MAX}")]
    BaseTilt {
        /// Gravity direction's z in the base frame.
        gravity_z: f64,
    },
    /// The active policy's inference failed.
    #[error("policy inference failed: {0}")]
    PolicyInference(String),
    /// The active policy has produced no action.
    #[error("policy action missing")]
    ActionMissing,
    /// The active policy's action holds NaN or infinity.
    #[error("policy action non-finite at index {0}")]
    ActionNonFinite(usize),
    /// The active policy's action does not have 12 targets.
    #[error("policy action has {0} targets, expected 12")]
    ActionWrongLength(usize),
    /// The active policy's action is older than 100 ms.
    #[error("policy action stale: {age_s:.3} s old")]
    ActionStale {
        /// Age of the latest action, s.
        age_s: f64,
    },
    /// A joint is beyond its hard monitor limit.
    #[error("joint limit violation: {name} at {q:.3} rad")]
    JointLimit {
        /// Joint index, SDK order.
        joint: usize,
        /// Joint name.
        name: &'static str,
        /// Measured position, rad.
        q: f64,
    },
}

impl FaultCause {
    /// The safe mode this fault leads to.
    pub fn safe_mode(&self) -> Mode {
        match self {
            FaultCause::Kill(_) => Mode::Killed,
            FaultCause::JointLimit { .. } => Mode::EmergencySitting,
            _ => Mode::Damping,
        }
    }

    /// A joint-limit fault for SDK joint `joint` at `q`.
    pub fn joint_limit(joint: usize, q: f64) -> Self {
        FaultCause::JointLimit { joint, name: JOINT_NAMES_SDK[joint], q }
    }
}

impl From<ActionProblem> for FaultCause {
    fn from(p: ActionProblem) -> Self {
        match p {
            ActionProblem::Inference(e) => FaultCause::PolicyInference(e),
            ActionProblem::Missing => FaultCause::ActionMissing,
            ActionProblem::NonFinite(i) => FaultCause::ActionNonFinite(i),
            ActionProblem::WrongLength(n) => FaultCause::ActionWrongLength(n),
            ActionProblem::Stale(age_s) => FaultCause::ActionStale { age_s },
        }
    }
}

/// A recorded fault, for the log and the console.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fault {
    /// Controller time of detection, s.
    pub time_s: f64,
    /// What happened.
    pub cause: FaultCause,
    /// Mode the FSM wanted this tick.
    pub from: Mode,
    /// Mode entered (equal to `from` when no switch was needed, e.g. a stale sensor in Idle).
    pub to: Mode,
}

/// z of the gravity direction in the base frame, `R(q)ᵀ·[0, 0, −1]`, for an IMU quaternion (w, x, y, z)
/// of any non-zero norm (NaN for a zero or non-finite one).
pub fn projected_gravity_z(quat_wxyz: &[f64; 4]) -> f64 {
    let [w, x, y, z] = *quat_wxyz;
    let n2 = w * w + x * x + y * y + z * z;
    if n2 > 0.0 { -(w * w - x * x - y * y + z * z) / n2 } else { f64::NAN }
}

/// The sensor-side condition that forces Damping, if any: invalid values first, then staleness
/// (`age_s` since the last new frame), then tilt.
pub fn sensor_condition(state: &LowState, age_s: f64) -> Option<FaultCause> {
    let finite = |a: &[f64]| a.iter().all(|v| v.is_finite());
    let invalid = if !state.time_s.is_finite() {
        Some("time")
    } else if !finite(&state.q) {
        Some("joint positions")
    } else if !finite(&state.dq) {
        Some("joint velocities")
    } else if !finite(&state.tau_est) {
        Some("joint torques")
    } else if !finite(&state.imu.gyro_b) {
        Some("gyro")
    } else if !finite(&state.imu.acc_b) {
        Some("accelerometer")
    } else if !finite(&state.foot_force) {
        Some("foot forces")
    } else if !finite(&state.imu.quat_wxyz) || !projected_gravity_z(&state.imu.quat_wxyz).is_finite() {
        Some("IMU quaternion")
    } else {
        None
    };
    if let Some(field) = invalid {
        return Some(FaultCause::SensorNonFinite(field));
    }
    if is_stale(age_s, SENSOR_STALE_AFTER_S) {
        return Some(FaultCause::SensorStale { age_s });
    }
    let gravity_z = projected_gravity_z(&state.imu.quat_wxyz);
    (gravity_z > TILT_GRAVITY_Z_MAX).then_some(FaultCause::BaseTilt { gravity_z })
}

/// The fault that overrides `mode` this tick, highest first: a sensor condition (not in Idle, where
/// the motors are off), the active policy's action problem (Walking, Pedipulation), a joint-limit
/// violation the guard reports. None in Damping and Killed.
pub fn overriding_fault(
    mode: Mode,
    sensor: Option<&FaultCause>,
    action: Option<ActionProblem>,
    joint_violation: Option<(usize, f64)>,
) -> Option<FaultCause> {
    if matches!(mode, Mode::Damping | Mode::Killed) {
        return None;
    }
    if let Some(s) = sensor.filter(|_| mode != Mode::Idle) {
        return Some(s.clone());
    }
    if let Some(p) = action.filter(|_| mode.is_policy_driven()) {
        return Some(p.into());
    }
    joint_violation.map(|(j, q)| FaultCause::joint_limit(j, q))
}

/// Keeps and logs faults.
#[derive(Debug, Clone, Default)]
pub struct Supervisor {
    last_fault: Option<Fault>,
    /// The sensor condition of the previous tick, so a lasting one is logged once.
    present: Option<FaultCause>,
}

impl Supervisor {
    /// The most recent fault.
    pub fn last_fault(&self) -> Option<&Fault> {
        self.last_fault.as_ref()
    }

    /// Logs and keeps a fault that switched (or would have switched) the mode.
    pub fn record(&mut self, fault: Fault) {
        match &fault.cause {
            FaultCause::JointLimit { .. } => tracing::error!(
                cause = %fault.cause, from = ?fault.from, "Joint limit violation! Transitioning to EMERGENCY_SITTING"
            ),
            FaultCause::Kill(_) => tracing::warn!(cause = %fault.cause, from = ?fault.from, "kill: motors off"),
            _ => tracing::warn!(cause = %fault.cause, from = ?fault.from, to = ?fault.to, "fault: entering safe mode"),
        }
        self.last_fault = Some(fault);
    }

    /// Notes this tick's sensor condition; a new one that forced nothing (Idle, Damping, Killed) is
    /// still logged and kept once. Returns true when `condition` is new (different kind from last tick).
    pub fn observe_sensor(&mut self, time_s: f64, mode: Mode, condition: Option<&FaultCause>, forced: bool) -> bool {
        let is_new = match (condition, &self.present) {
            (Some(c), Some(p)) => std::mem::discriminant(c) != std::mem::discriminant(p),
            (Some(_), None) => true,
            _ => false,
        };
        if let Some(c) = condition.filter(|_| is_new && !forced) {
            self.record(Fault { time_s, cause: c.clone(), from: mode, to: mode });
        }
        self.present = condition.cloned();
        is_new
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::go2::STAND_POS;

    fn upright() -> LowState {
        let mut s = LowState { q: STAND_POS, ..LowState::default() };
        s.imu.quat_wxyz = [1.0, 0.0, 0.0, 0.0];
        s
    }

    #[test]
    fn gravity_projection() {
        assert!((projected_gravity_z(&[1.0, 0.0, 0.0, 0.0]) + 1.0).abs() < 1e-12);
        // Unnormalised is fine.
        assert!((projected_gravity_z(&[2.0, 0.0, 0.0, 0.0]) + 1.0).abs() < 1e-12);
        // 90° roll: gravity in the base's y–z plane has z = 0.
        let h = std::f64::consts::FRAC_PI_4;
        assert!(projected_gravity_z(&[h.cos(), h.sin(), 0.0, 0.0]).abs() < 1e-12);
        // Pure yaw changes nothing.
        assert!((projected_gravity_z(&[h.cos(), 0.0, 0.0, h.sin()]) + 1.0).abs() < 1e-12);
        assert!(projected_gravity_z(&[0.0; 4]).is_nan());
    }

    #[test]
    fn sensor_conditions_in_order() {
        assert_eq!(sensor_condition(&upright(), 0.0), None);
        assert_eq!(sensor_condition(&upright(), 0.1), None);
        assert!(matches!(sensor_condition(&upright(), 0.105), Some(FaultCause::SensorStale { .. })));
        let mut s = upright();
        s.q[5] = f64::NAN;
        assert_eq!(sensor_condition(&s, 1.0), Some(FaultCause::SensorNonFinite("joint positions")));
        let mut s = upright();
        s.imu.quat_wxyz = [0.0; 4];
        assert_eq!(sensor_condition(&s, 0.0), Some(FaultCause::SensorNonFinite("IMU quaternion")));
        // 70° roll: z = −cos 70° ≈ −0.34 > −0.5.
        let a = 70f64.to_radians() / 2.0;
        let mut s = upright();
        s.imu.quat_wxyz = [a.cos(), a.sin(), 0.0, 0.0];
        assert!(matches!(sensor_condition(&s, 0.0), Some(FaultCause::BaseTilt { gravity_z }) if (gravity_z + 0.342).abs() < 1e-3));
        // 50° pitch is still fine.
        let a = 50f64.to_radians() / 2.0;
        s.imu.quat_wxyz = [a.cos(), 0.0, a.sin(), 0.0];
        assert_eq!(sensor_condition(&s, 0.0), None);
    }

    #[test]
    fn every_non_finite_field_is_invalid() {
        use crate::control::injection::StateField;
        for field in StateField::ALL {
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut s = upright();
                field.set(&mut s, v);
                assert!(matches!(sensor_condition(&s, 0.0), Some(FaultCause::SensorNonFinite(_))), "{field:?} = {v}");
            }
        }
    }

    #[test]
    fn safe_modes_per_cause() {
        assert_eq!(FaultCause::Kill(RequestSource::Operator).safe_mode(), Mode::Killed);
        assert_eq!(FaultCause::joint_limit(1, -0.5).safe_mode(), Mode::EmergencySitting);
        for c in [
            FaultCause::SensorStale { age_s: 0.2 },
            FaultCause::SensorNonFinite("gyro"),
            FaultCause::BaseTilt { gravity_z: 0.0 },
            FaultCause::PolicyInference("x".into()),
            FaultCause::ActionMissing,
            FaultCause::ActionNonFinite(0),
            FaultCause::ActionWrongLength(11),
            FaultCause::ActionStale { age_s: 0.2 },
        ] {
            assert_eq!(c.safe_mode(), Mode::Damping, "{c}");
        }
    }

    #[test]
    fn overrides_by_mode_and_priority() {
        let stale = FaultCause::SensorStale { age_s: 0.2 };
        let nan = Some(ActionProblem::NonFinite(2));
        let joint = Some((1, -0.5));
        // Sensor beats action beats joint limit.
        assert_eq!(overriding_fault(Mode::Walking, Some(&stale), nan.clone(), joint), Some(stale.clone()));
        assert_eq!(overriding_fault(Mode::Walking, None, nan.clone(), joint), Some(FaultCause::ActionNonFinite(2)));
        assert_eq!(overriding_fault(Mode::Pedipulation, None, None, joint), Some(FaultCause::joint_limit(1, -0.5)));
        // Action problems matter only while a policy drives.
        assert_eq!(overriding_fault(Mode::Standing, None, nan.clone(), None), None);
        // Sensors do not switch the motors on from Idle.
        assert_eq!(overriding_fault(Mode::Idle, Some(&stale), None, None), None);
        assert_eq!(overriding_fault(Mode::Standing, Some(&stale), None, None), Some(stale.clone()));
        // Damping and Killed are never overridden.
        for m in [Mode::Damping, Mode::Killed] {
            assert_eq!(overriding_fault(m, Some(&stale), nan.clone(), joint), None);
        }
    }

    #[test]
    fn a_lasting_condition_is_recorded_once() {
        let mut sup = Supervisor::default();
        let stale = FaultCause::SensorStale { age_s: 0.2 };
        assert!(sup.observe_sensor(1.0, Mode::Idle, Some(&stale), false));
        assert_eq!(sup.last_fault().map(|f| (f.time_s, f.to)), Some((1.0, Mode::Idle)));
        assert!(!sup.observe_sensor(1.005, Mode::Idle, Some(&FaultCause::SensorStale { age_s: 0.3 }), false));
        assert_eq!(sup.last_fault().map(|f| f.time_s), Some(1.0));
        assert!(!sup.observe_sensor(1.01, Mode::Idle, None, false));
        assert!(sup.observe_sensor(1.015, Mode::Idle, Some(&stale), false));
        assert_eq!(sup.last_fault().map(|f| f.time_s), Some(1.015));
    }
}
