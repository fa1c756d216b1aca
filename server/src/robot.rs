//! The `Robot` trait: what the pipeline sees of a robot, simulated or real (paper V, go2-facts.md §4.2).
//!
//! It mirrors the Unitree low-level interface: a `LowState` of sensors comes in, a `LowCmd` of
//! per-motor PD targets goes out, both in SDK motor order. The simulator (`sim::SimRobot`) implements
//! it now, the DDS bridge to the real Go2 later; nothing above this trait knows which one it drives.

use crate::go2::{NUM_FEET, NUM_JOINTS};

/// Errors a robot backend reports.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// A command carried a non-finite value; it was not applied.
    #[error("command rejected: {0}")]
    BadCommand(String),
    /// The backend failed (simulator instability, lost connection).
    #[error("robot backend failed: {0}")]
    Backend(String),
}

/// IMU reading, as `IMUState_` carries it.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Imu {
    /// Orientation of the base in the world, quaternion (w, x, y, z).
    pub quat_wxyz: [f64; 4],
    /// Angular velocity, base frame, rad/s.
    pub gyro_b: [f64; 3],
    /// Specific force (proper acceleration), base frame, m/s² (≈ +9.81 z at rest).
    pub acc_b: [f64; 3],
}

/// One sensor frame, SDK motor order (the fields of `LowState_` the pipeline uses).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct LowState {
    /// Robot clock, s.
    pub time_s: f64,
    /// IMU.
    pub imu: Imu,
    /// Joint positions, rad.
    pub q: [f64; NUM_JOINTS],
    /// Joint velocities, rad/s.
    pub dq: [f64; NUM_JOINTS],
    /// Estimated joint torques, N·m.
    pub tau_est: [f64; NUM_JOINTS],
    /// Normal contact force per foot (FR, FL, RR, RL), N.
    pub foot_force: [f64; NUM_FEET],
}

/// Per-motor command, SDK motor order (`MotorCmd_`): `τ = τ_ff + kp (q − q_meas) + kd (dq − dq_meas)`,
/// clipped to the motor's torque/speed envelope by the backend.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LowCmd {
    /// Motor enabled (mode 0x01) or off (0x00), per motor.
    pub enabled: [bool; NUM_JOINTS],
    /// Position targets, rad.
    pub q: [f64; NUM_JOINTS],
    /// Velocity targets, rad/s.
    pub dq: [f64; NUM_JOINTS],
    /// Stiffness, N·m/rad.
    pub kp: [f64; NUM_JOINTS],
    /// Damping, N·m·s/rad.
    pub kd: [f64; NUM_JOINTS],
    /// Feed-forward torque, N·m.
    pub tau: [f64; NUM_JOINTS],
}

impl LowCmd {
    /// All motors off (Idle / Killed).
    pub fn off() -> Self {
        Self {
            enabled: [false; NUM_JOINTS],
            q: [0.0; NUM_JOINTS],
            dq: [0.0; NUM_JOINTS],
            kp: [0.0; NUM_JOINTS],
            kd: [0.0; NUM_JOINTS],
            tau: [0.0; NUM_JOINTS],
        }
    }

    /// PD hold of `q` with one gain pair on every motor.
    pub fn pd(q: [f64; NUM_JOINTS], gains: crate::go2::Gains) -> Self {
        Self {
            enabled: [true; NUM_JOINTS],
            q,
            dq: [0.0; NUM_JOINTS],
            kp: [gains.kp; NUM_JOINTS],
            kd: [gains.kd; NUM_JOINTS],
            tau: [0.0; NUM_JOINTS],
        }
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        [&self.q, &self.dq, &self.kp, &self.kd, &self.tau].iter().all(|a| a.iter().all(|v| v.is_finite()))
    }
}

/// A robot the pipeline can drive.
pub trait Robot {
    /// The latest sensor frame.
    fn low_state(&self) -> &LowState;
    /// Sets the motor command applied from now on; a non-finite command is refused and the previous
    /// one stays in force.
    fn send(&mut self, cmd: &LowCmd) -> Result<(), RobotError>;
    /// Advances by one control tick (5 ms): the simulator steps physics, the real robot waits for the
    /// next `LowState`.
    fn advance(&mut self) -> Result<(), RobotError>;
    /// Control tick, s.
    fn dt(&self) -> f64 {
        crate::go2::PHYSICS_DT
    }
}
