//! The doubles fault runs inject through (issue 6, issue 33): [`FaultInjector`], a `Robot` wrapper
//! that reports a corrupted or frozen `LowState` once told to, and [`ScriptedPolicy`], a stand-in
//! policy that holds a pose until told to misbehave. `fault_cases` runs the cases with them; the
//! controller's and supervisor's own tests use them too, so they live apart from the runs.

use super::actions::{Action, ActionError, ActionSource};
use crate::go2::NUM_JOINTS;
use crate::robot::{LowCmd, LowState, Robot, RobotError};

/// A field of the sensor frame, for the non-finite cases (every number `LowState` carries).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateField {
    /// The robot clock.
    Time,
    /// The IMU quaternion.
    Quaternion,
    /// The gyro.
    Gyro,
    /// The accelerometer.
    Accelerometer,
    /// A joint position.
    JointPosition,
    /// A joint velocity.
    JointVelocity,
    /// A joint torque estimate.
    JointTorque,
    /// A foot contact force.
    FootForce,
}

impl StateField {
    /// Every field.
    pub const ALL: [StateField; 8] = [
        StateField::Time,
        StateField::Quaternion,
        StateField::Gyro,
        StateField::Accelerometer,
        StateField::JointPosition,
        StateField::JointVelocity,
        StateField::JointTorque,
        StateField::FootForce,
    ];

    /// Name in case names.
    pub fn name(self) -> &'static str {
        match self {
            StateField::Time => "time",
            StateField::Quaternion => "quat",
            StateField::Gyro => "gyro",
            StateField::Accelerometer => "acc",
            StateField::JointPosition => "q",
            StateField::JointVelocity => "dq",
            StateField::JointTorque => "tau_est",
            StateField::FootForce => "foot_force",
        }
    }

    /// Sets one element of this field of `s` to `v` (an inner one: the second axis, joint 4, foot 2).
    pub fn set(self, s: &mut LowState, v: f64) {
        match self {
            StateField::Time => s.time_s = v,
            StateField::Quaternion => s.imu.quat_wxyz[2] = v,
            StateField::Gyro => s.imu.gyro_b[1] = v,
            StateField::Accelerometer => s.imu.acc_b[1] = v,
            StateField::JointPosition => s.q[4] = v,
            StateField::JointVelocity => s.dq[4] = v,
            StateField::JointTorque => s.tau_est[4] = v,
            StateField::FootForce => s.foot_force[2] = v,
        }
    }
}

/// A corruption of the sensor frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensorFault {
    /// The frame reported at injection is reported from then on (same stamp, same values).
    Freeze,
    /// Field `0` reads `1` (NaN or ±∞).
    NonFinite(StateField, f64),
    /// Joint `0` reads position `1`, rad.
    JointAt(usize, f64),
    /// The IMU reports this orientation (w, x, y, z).
    Orientation([f64; 4]),
}

/// A `Robot` wrapper that reports a corrupted `LowState` once a fault is injected.
#[derive(Debug)]
pub struct FaultInjector<R> {
    inner: R,
    fault: Option<SensorFault>,
    view: LowState,
}

impl<R: Robot> FaultInjector<R> {
    /// Wraps `inner`, reporting its state unchanged.
    pub fn new(inner: R) -> Self {
        let view = inner.low_state().clone();
        Self { inner, fault: None, view }
    }

    /// From now on reports the state corrupted by `fault` (Freeze keeps the frame reported now).
    pub fn inject(&mut self, fault: SensorFault) {
        self.fault = Some(fault);
        self.refresh();
    }

    /// The wrapped robot.
    pub fn inner(&self) -> &R {
        &self.inner
    }

    fn refresh(&mut self) {
        if self.fault == Some(SensorFault::Freeze) {
            return;
        }
        let mut s = self.inner.low_state().clone();
        match self.fault {
            None | Some(SensorFault::Freeze) => {}
            Some(SensorFault::NonFinite(field, v)) => field.set(&mut s, v),
            Some(SensorFault::JointAt(j, q)) => s.q[j] = q,
            Some(SensorFault::Orientation(quat)) => s.imu.quat_wxyz = quat,
        }
        self.view = s;
    }
}
impl<R: Robot> Robot for FaultInjector<R> {
    fn low_state(&self) -> &LowState {
        &self.view
    }

    fn send(&mut self, cmd: &LowCmd) -> Result<(), RobotError> {
        self.inner.send(cmd)
    }

    fn advance(&mut self) -> Result<(), RobotError> {
        self.inner.advance()?;
        self.refresh();
        Ok(())
    }

    fn dt(&self) -> f64 {
        self.inner.dt()
    }
}

/// How a [`ScriptedPolicy`] misbehaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActionFault {
    /// Target 0 is NaN.
    Nan,
    /// Target 0 is +∞.
    Inf,
    /// This many targets instead of 12.
    WrongLength(usize),
    /// No new actions: the last one ages.
    Silent,
    /// Inference fails.
    InferenceError,
}

/// A stand-in policy: holds `targets` (a zero raw action = the default pose) until a fault is set.
#[derive(Debug, Clone)]
pub struct ScriptedPolicy {
    targets: [f64; NUM_JOINTS],
    /// The misbehaviour from now on.
    pub fault: Option<ActionFault>,
    /// Controller time of the last good action, s.
    pub last_good_s: Option<f64>,
    /// Controller time of the first faulty answer, s.
    pub first_fault_s: Option<f64>,
}

impl ScriptedPolicy {
    /// A policy that always answers `targets`.
    pub fn holding(targets: [f64; NUM_JOINTS]) -> Self {
        Self { targets, fault: None, last_good_s: None, first_fault_s: None }
    }
}

impl ActionSource for ScriptedPolicy {
    fn poll(&mut self, now_s: f64, _state: &LowState) -> Result<Option<Action>, ActionError> {
        let Some(fault) = self.fault else {
            self.last_good_s = Some(now_s);
            return Ok(Some(Action { time_s: now_s, targets: self.targets.to_vec() }));
        };
        if fault != ActionFault::Silent {
            self.first_fault_s.get_or_insert(now_s);
        }
        let mut targets = self.targets.to_vec();
        match fault {
            ActionFault::Nan => targets[0] = f64::NAN,
            ActionFault::Inf => targets[0] = f64::INFINITY,
            ActionFault::WrongLength(n) => targets.resize(n, 0.0),
            ActionFault::Silent => return Ok(None),
            ActionFault::InferenceError => return Err(ActionError::Inference("scripted inference failure".into())),
        }
        Ok(Some(Action { time_s: now_s, targets }))
    }
}

