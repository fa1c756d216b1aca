//! The `Robot` trait: what the pipeline sees of a robot, simulated or real (paper V, go2-facts.md §4.2).
//!
//! It mirrors the Unitree low-level interface: a `LowState` of sensors comes in, a `LowCmd` of
//! per-motor PD targets goes out, both in SDK motor order. The simulator (`sim::SimRobot`) implements
//! it now, the DDS bridge to the real Go2 later; nothing above this trait knows which one it drives.
//!
//! [`MissionRobot`] adds what a mission and the console need beyond the motors: the base's state
//! ([`BaseState`], an estimator's output on the real robot), the LiDAR and the terrain height. The
//! simulator's ground truth reaches the caller only through [`MissionRobot::sim`], which is `None`
//! on a real robot: what reads it (metrics, the console's truth overlay) is sim-only by type.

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

/// The base's state as the policies and the mission read it: pose and velocity, the joints, the
/// feet and the terrain under the base. On the real robot a state estimator produces it from
/// `LowState` (paper V); the simulator reports its truth in its place, as in training.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BaseState {
    /// Time of the state, s.
    pub time_s: f64,
    /// Base position, world frame, m.
    pub p_base_w: [f64; 3],
    /// Base orientation, world frame, quaternion (w, x, y, z).
    pub q_base_w: [f64; 4],
    /// Heading: the yaw of `q_base_w`, rad.
    pub yaw_rad: f64,
    /// Base linear velocity, base frame, m/s.
    pub v_base_b: [f64; 3],
    /// Base angular velocity, base frame, rad/s.
    pub w_base_b: [f64; 3],
    /// Gravity direction in the base frame (unit vector; (0, 0, −1) when level).
    pub g_proj_b: [f64; 3],
    /// Joint positions, SDK order, rad.
    pub q: [f64; NUM_JOINTS],
    /// Joint velocities, SDK order, rad/s.
    pub dq: [f64; NUM_JOINTS],
    /// Foot centres, world frame, m.
    pub p_feet_w: [[f64; 3]; NUM_FEET],
    /// Normal contact force per foot (FR, FL, RR, RL), N.
    pub foot_force: [f64; NUM_FEET],
    /// Terrain height under the base, world z, m.
    pub ground_z_m: f64,
}

impl BaseState {
    /// The base pose, world frame.
    pub fn pose_w(&self) -> (nalgebra::Point3<f64>, nalgebra::UnitQuaternion<f64>) {
        let [w, x, y, z] = self.q_base_w;
        (nalgebra::Point3::from(self.p_base_w), nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)))
    }

    /// Base height over the terrain under it, m.
    pub fn height_m(&self) -> f64 {
        self.p_base_w[2] - self.ground_z_m
    }
}

/// What a state estimator reports beside its base state: each foot's contact and the estimate's
/// uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EstimateHealth {
    /// Contact probability per foot (FR, FL, RR, RL).
    pub contact_probability: [f64; NUM_FEET],
    /// Stance decision per foot.
    pub stance: [bool; NUM_FEET],
    /// Standard deviations of the position and velocity errors (largest axis), m and m/s.
    pub position_std_m: f64,
    pub velocity_std_mps: f64,
}

/// The health of the link to a robot outside this process (a Go2 over DDS).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct LinkHealth {
    /// Which link (`dds`).
    pub kind: &'static str,
    /// Fresh `LowState` is arriving.
    pub connected: bool,
    /// `LowState` frames accepted per second over the last second, Hz.
    pub lowstate_hz: f64,
    /// Age of the newest `LowState`, ms.
    pub lowstate_age_ms: f64,
    /// Frames dropped for a CRC mismatch.
    pub crc_errors: u64,
    /// Publishing nothing (a dry run).
    pub listen_only: bool,
    /// Why the robot is being damped by the link itself, if it is.
    pub fault: Option<String>,
}

/// The robot's own remote (the Go2's wireless controller, `WirelessController_`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Remote {
    /// Key bits (go2-facts.md §1.2: R1 0, L1 1, START 2, SELECT 3, R2 4, L2 5, F1 6, F2 7, A 8,
    /// B 9, X 10, Y 11, UP 12, RIGHT 13, DOWN 14, LEFT 15).
    pub keys: u16,
    /// Sticks (lx, ly, rx, ry), each in [−1, 1].
    pub sticks: [f64; 4],
    /// Seconds since the sample arrived.
    pub age_s: f64,
}

/// A robot a mission can run on: the motors of [`Robot`], the base's state, the LiDAR and the
/// terrain (the simulated Go2 now, the real one over DDS).
pub trait MissionRobot: Robot + Send {
    /// The base's state now (the estimate; the simulator's truth in its place).
    fn base_state(&self) -> BaseState;
    /// Terrain height at world (x, y), m (the simulator's terrain; the perceived ground on the
    /// real robot).
    fn terrain_height_w(&self, x: f64, y: f64) -> f64;
    /// Seconds between LiDAR clouds.
    fn lidar_period_s(&self) -> f64;
    /// The LiDAR cloud now.
    fn lidar_scan(&mut self) -> crate::sim::lidar::LidarScan;
    /// The simulator behind this robot, for what only a simulation has (ground truth for metrics
    /// and the console's truth overlay, contact-based falls, teleporting); `None` on a real robot.
    fn sim(&self) -> Option<&crate::sim::SimRobot> {
        None
    }
    /// The simulator, mutably (teleporting the base in experiments); `None` on a real robot.
    fn sim_mut(&mut self) -> Option<&mut crate::sim::SimRobot> {
        None
    }
    /// The state estimator's view after the last tick (contact probabilities, uncertainty) when
    /// `base_state` is an estimate; `None` when the robot reports its state itself.
    fn estimation(&self) -> Option<EstimateHealth> {
        None
    }
    /// The link to the robot, when it is outside this process.
    fn link(&self) -> Option<LinkHealth> {
        None
    }
    /// The newest sample of the robot's own remote, when it has one.
    fn remote(&self) -> Option<Remote> {
        None
    }
}
