//! Unitree Go2 names, joint orders and constants in one place (go2-facts.md §1.5, §2.3, §3.1).
//!
//! Felis uses the **Unitree SDK motor order** (FR, FL, RR, RL; hip, thigh, calf per leg) everywhere
//! inside the server: the MuJoCo model's joints and actuators, `LowCmd`/`LowState`, the FSM. Policies
//! speak the **Isaac Lab order** (all hips FL, FR, RL, RR, then all thighs, then all calves); the two
//! maps below convert between them and nothing else does.

pub mod reach;

/// Number of actuated joints.
pub const NUM_JOINTS: usize = 12;
/// Number of feet.
pub const NUM_FEET: usize = 4;

/// Joint names in SDK order (motor index 0..11), as the MuJoCo model names them.
pub const JOINT_NAMES_SDK: [&str; NUM_JOINTS] = [
    "FR_hip_joint",
    "FR_thigh_joint",
    "FR_calf_joint",
    "FL_hip_joint",
    "FL_thigh_joint",
    "FL_calf_joint",
    "RR_hip_joint",
    "RR_thigh_joint",
    "RR_calf_joint",
    "RL_hip_joint",
    "RL_thigh_joint",
    "RL_calf_joint",
];

/// Joint names in Isaac Lab order (policy observation and action index 0..11).
pub const JOINT_NAMES_ISAAC: [&str; NUM_JOINTS] = [
    "FL_hip_joint",
    "FR_hip_joint",
    "RL_hip_joint",
    "RR_hip_joint",
    "FL_thigh_joint",
    "FR_thigh_joint",
    "RL_thigh_joint",
    "RR_thigh_joint",
    "FL_calf_joint",
    "FR_calf_joint",
    "RL_calf_joint",
    "RR_calf_joint",
];

/// `isaac[i] = sdk[SDK_OF_ISAAC[i]]` (go2-facts.md §2.3).
pub const SDK_OF_ISAAC: [usize; NUM_JOINTS] = [3, 0, 9, 6, 4, 1, 10, 7, 5, 2, 11, 8];
/// `sdk[j] = isaac[ISAAC_OF_SDK[j]]` (go2-facts.md §2.3).
pub const ISAAC_OF_SDK: [usize; NUM_JOINTS] = [1, 5, 9, 0, 4, 8, 3, 7, 11, 2, 6, 10];

/// Feet in SDK leg order, as the model names the foot geoms (and `LowState.foot_force` orders them).
pub const FOOT_NAMES: [&str; NUM_FEET] = ["FR_foot", "FL_foot", "RR_foot", "RL_foot"];
/// Index of the front-right foot (the pedipulation end effector) in [`FOOT_NAMES`].
pub const FR_FOOT: usize = 0;
/// Name of the trunk body.
pub const BASE_BODY: &str = "base";

/// Reorders a 12-vector from SDK order to Isaac order.
pub fn sdk_to_isaac<T: Copy>(sdk: &[T; NUM_JOINTS]) -> [T; NUM_JOINTS] {
    std::array::from_fn(|i| sdk[SDK_OF_ISAAC[i]])
}

/// Reorders a 12-vector from Isaac order to SDK order.
pub fn isaac_to_sdk<T: Copy>(isaac: &[T; NUM_JOINTS]) -> [T; NUM_JOINTS] {
    std::array::from_fn(|j| isaac[ISAAC_OF_SDK[j]])
}

/// Per-leg triple (hip, thigh, calf) repeated for the four legs in SDK order.
const fn per_leg(fr: [f64; 3], fl: [f64; 3], rr: [f64; 3], rl: [f64; 3]) -> [f64; NUM_JOINTS] {
    [
        fr[0], fr[1], fr[2], fl[0], fl[1], fl[2], rr[0], rr[1], rr[2], rl[0], rl[1], rl[2],
    ]
}

/// Standing pose, SDK order, rad (go2_rl_ws constants.hpp @04eabafb; equals Isaac Lab's defaults).
pub const STAND_POS: [f64; NUM_JOINTS] =
    per_leg([-0.1, 0.8, -1.5], [0.1, 0.8, -1.5], [-0.1, 1.0, -1.5], [0.1, 1.0, -1.5]);

/// Sitting pose, SDK order, rad (go2_rl_ws constants.hpp @04eabafb, measured on the robot).
pub const SIT_POS: [f64; NUM_JOINTS] = per_leg(
    [-0.046, 1.262, -2.784],
    [0.048, 1.257, -2.794],
    [-0.341, 1.278, -2.810],
    [0.317, 1.265, -2.788],
);

/// Locomotion policy default joint pose, SDK order, rad (Isaac Lab `UNITREE_GO2_CFG`).
pub const LOCOMOTION_DEFAULT_POS: [f64; NUM_JOINTS] = STAND_POS;

/// Pedipulation policy default joint pose, SDK order, rad (go2_rl_ws reach node: hip 0, thigh 0.8, calf −1.5).
pub const PEDIPULATION_DEFAULT_POS: [f64; NUM_JOINTS] =
    per_leg([0.0, 0.8, -1.5], [0.0, 0.8, -1.5], [0.0, 0.8, -1.5], [0.0, 0.8, -1.5]);

/// Controller joint limits used by the posture monitor, SDK order, rad (go2_rl_ws @04eabafb:
/// hip ±1.047, thigh [−0.35, 2.0], calf [−2.90, −0.84]; tighter than the mechanical range).
pub const MONITOR_JOINT_MIN: [f64; NUM_JOINTS] =
    per_leg([-1.047, -0.35, -2.90], [-1.047, -0.35, -2.90], [-1.047, -0.35, -2.90], [-1.047, -0.35, -2.90]);
/// See [`MONITOR_JOINT_MIN`].
pub const MONITOR_JOINT_MAX: [f64; NUM_JOINTS] =
    per_leg([1.047, 2.0, -0.84], [1.047, 2.0, -0.84], [1.047, 2.0, -0.84], [1.047, 2.0, -0.84]);
/// Soft zone width inside the monitor limits, rad (go2_rl_ws `soft_margin`).
pub const MONITOR_SOFT_MARGIN: f64 = 0.10;
/// Posture tolerance for good_stand / good_sit, rad (go2_rl_ws `position_tolerance`).
pub const POSTURE_TOLERANCE: f64 = 0.3;

/// Mechanical joint ranges of the model, SDK order, rad (Unitree MJCF), digit for digit as the
/// MJCF prints them (which is why they are not `FRAC_PI_3` and friends).
#[allow(clippy::approx_constant)]
pub const JOINT_RANGE_MIN: [f64; NUM_JOINTS] =
    per_leg([-1.0472, -1.5708, -2.7227], [-1.0472, -1.5708, -2.7227], [-1.0472, -0.5236, -2.7227], [-1.0472, -0.5236, -2.7227]);
/// See [`JOINT_RANGE_MIN`].
#[allow(clippy::approx_constant)]
pub const JOINT_RANGE_MAX: [f64; NUM_JOINTS] =
    per_leg([1.0472, 3.4907, -0.83776], [1.0472, 3.4907, -0.83776], [1.0472, 4.5379, -0.83776], [1.0472, 4.5379, -0.83776]);

/// Peak motor torque, SDK order, N·m (Unitree MJCF ctrlrange: hip/thigh 23.7, calf 45.43).
pub const TORQUE_LIMIT: [f64; NUM_JOINTS] =
    per_leg([23.7, 23.7, 45.43], [23.7, 23.7, 45.43], [23.7, 23.7, 45.43], [23.7, 23.7, 45.43]);
/// No-load motor speed, SDK order, rad/s (Unitree URDF xacro: hip/thigh 30.1, calf 20.06).
pub const VELOCITY_LIMIT: [f64; NUM_JOINTS] =
    per_leg([30.1, 30.1, 20.06], [30.1, 30.1, 20.06], [30.1, 30.1, 20.06], [30.1, 30.1, 20.06]);

/// PD gains (kp in N·m/rad, kd in N·m·s/rad) per controller mode (go2_rl_ws constants.hpp @04eabafb).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Stiffness, N·m/rad.
    pub kp: f64,
    /// Damping, N·m·s/rad.
    pub kd: f64,
}

/// Standing: 50 / 5.
pub const GAINS_STAND: Gains = Gains { kp: 50.0, kd: 5.0 };
/// Sitting: 30 / 10.
pub const GAINS_SIT: Gains = Gains { kp: 30.0, kd: 10.0 };
/// Walking and pedipulation policies: 25 / 0.5 (also Isaac Lab's Go2 actuator).
pub const GAINS_LOCO: Gains = Gains { kp: 25.0, kd: 0.5 };
/// Damping: hold the measured pose softly, 5 / 6.
pub const GAINS_DAMPING: Gains = Gains { kp: 5.0, kd: 6.0 };
/// Emergency sitting: slow and soft, 10 / 10.
pub const GAINS_EMERGENCY_SIT: Gains = Gains { kp: 10.0, kd: 10.0 };
/// Killed: motors off.
pub const GAINS_KILLED: Gains = Gains { kp: 0.0, kd: 0.0 };

/// Policy action scale: `q_target = default + ACTION_SCALE · action` (Isaac Lab Go2, go2_rl_ws).
pub const ACTION_SCALE: f64 = 0.25;
/// Physics step, s (200 Hz).
pub const PHYSICS_DT: f64 = 0.005;
/// Physics steps per policy step (50 Hz policies).
pub const POLICY_DECIMATION: usize = 4;
/// Policy step, s.
pub const POLICY_DT: f64 = PHYSICS_DT * POLICY_DECIMATION as f64;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_order_maps_are_inverse_and_match_names() {
        for i in 0..NUM_JOINTS {
            assert_eq!(ISAAC_OF_SDK[SDK_OF_ISAAC[i]], i);
            assert_eq!(JOINT_NAMES_ISAAC[i], JOINT_NAMES_SDK[SDK_OF_ISAAC[i]]);
        }
    }

    #[test]
    fn reorder_round_trip() {
        let sdk: [f64; NUM_JOINTS] = std::array::from_fn(|j| j as f64);
        let isaac = sdk_to_isaac(&sdk);
        // Isaac index 0 is FL_hip, SDK motor 3.
        assert_eq!(isaac[0], 3.0);
        // Isaac index 9 is FR_calf, SDK motor 2.
        assert_eq!(isaac[9], 2.0);
        assert_eq!(isaac_to_sdk(&isaac), sdk);
    }

    #[test]
    fn stand_pos_in_isaac_order_is_isaac_lab_default() {
        let isaac = sdk_to_isaac(&STAND_POS);
        assert_eq!(isaac, [0.1, -0.1, 0.1, -0.1, 0.8, 0.8, 1.0, 1.0, -1.5, -1.5, -1.5, -1.5]);
    }
}
