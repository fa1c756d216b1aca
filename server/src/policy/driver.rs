//! The deployed policies' drivers (paper III-A; sim-to-sim of Isaac Lab exports), one per policy
//! kind: each builds its policy's observation from the robot's `BaseState`, keeps the last action
//! the observation carries, and turns a raw action into joint targets (a walking `LowCmd` with the
//! loco gains 25 / 0.5 for locomotion). Training, evaluations, the console's walk and the missions
//! all drive policies through them; the navigation policy's is `policy::navigation`.

use super::action::{self, ActionError};
use super::observation::{self, Proprio};
use super::onnx::{OnnxPolicy, PolicyError};
use crate::go2::{self, NUM_JOINTS};
use crate::robot::{BaseState, LowCmd};
use crate::sim::{Truth, World};

/// Observation layout of a locomotion policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LocomotionLayout {
    /// The paper's 49-D layout (Felis' own policies).
    Locomotion,
    /// 45-D `flat_policy_v5`.
    Legacy45,
    /// 49-D with foot contacts: `flat_policy_v7`, `rough_policy_v1`.
    Legacy49Contacts,
}

impl LocomotionLayout {
    /// Observation width.
    pub fn obs_dim(self) -> usize {
        match self {
            Self::Locomotion => observation::LOCOMOTION_DIM,
            Self::Legacy45 => observation::LEGACY45_DIM,
            Self::Legacy49Contacts => observation::LEGACY49_CONTACTS_DIM,
        }
    }

    /// Default joint pose (SDK order) the actions are offsets from.
    pub fn default_pos(self) -> [f64; NUM_JOINTS] {
        match self {
            Self::Locomotion => go2::LOCOMOTION_DEFAULT_POS,
            Self::Legacy45 | Self::Legacy49Contacts => observation::LEGACY_DEFAULT_POS,
        }
    }
}

/// Why a policy step produced no command.
#[derive(Debug, thiserror::Error)]
pub enum DriverError {
    /// Inference failed.
    #[error(transparent)]
    Policy(#[from] PolicyError),
    /// The action was refused.
    #[error(transparent)]
    Action(#[from] ActionError),
}

/// Proprioception of the base's state (an estimate on the real robot, truth in simulation).
pub fn proprio(s: &BaseState, last_action: [f32; NUM_JOINTS]) -> Proprio {
    Proprio { v_base_b: s.v_base_b, w_base_b: s.w_base_b, base_height: s.height_m(), g_proj_b: s.g_proj_b, q: s.q, dq: s.dq, last_action }
}

/// Proprioception from ground truth (training and evaluation).
pub fn proprio_from_truth(world: &World, truth: &Truth, last_action: [f32; NUM_JOINTS]) -> Proprio {
    proprio(&crate::sim::robot::base_state(world, truth), last_action)
}

/// A locomotion policy's memory between its 50 Hz steps (the last action) and its layout: the
/// observation of a base state for a velocity command in, joint targets out. The policy runs
/// outside it (an ONNX file, the mission's `Actor`), so training, evaluations, the console's walk
/// and the missions drive it alike.
#[derive(Debug, Clone)]
pub struct LocomotionDriver {
    /// Its layout.
    pub layout: LocomotionLayout,
    last_action: Option<[f32; NUM_JOINTS]>,
}

impl Default for LocomotionDriver {
    /// The paper's 49-D layout (Felis' own policies).
    fn default() -> Self {
        Self::new(LocomotionLayout::Locomotion)
    }
}

impl LocomotionDriver {
    /// A driver for a policy of `layout`.
    pub fn new(layout: LocomotionLayout) -> Self {
        Self { layout, last_action: None }
    }

    /// Forgets the last action (new episode).
    pub fn reset(&mut self) {
        self.last_action = None;
    }

    /// The observation for a velocity command `(v_x, v_y, ω_z)` in the base frame.
    pub fn observe(&self, s: &BaseState, cmd: &[f64; 3]) -> Vec<f32> {
        let default = self.layout.default_pos();
        // go2_rl_ws' legacy nodes start from (q − default)/0.25 as the "last action"; ours from zero.
        let last = self.last_action.unwrap_or_else(|| match self.layout {
            LocomotionLayout::Locomotion => [0.0; NUM_JOINTS],
            _ => {
                let rel: [f64; NUM_JOINTS] = std::array::from_fn(|j| (s.q[j] - default[j]) / go2::ACTION_SCALE);
                go2::sdk_to_isaac(&rel).map(|v| v as f32)
            }
        });
        let p = proprio(s, last);
        match self.layout {
            LocomotionLayout::Locomotion => observation::locomotion(&p, cmd),
            LocomotionLayout::Legacy45 => observation::legacy45(&p, cmd),
            LocomotionLayout::Legacy49Contacts => observation::legacy49_contacts(&p, cmd, &s.foot_force),
        }
    }

    /// The observation from ground truth (training).
    pub fn observation(&self, world: &World, truth: &Truth, cmd: &[f64; 3]) -> Vec<f32> {
        self.observe(&crate::sim::robot::base_state(world, truth), cmd)
    }

    /// Joint targets (SDK order) for a raw action, remembering it; an action the checks refuse
    /// (non-finite, wrong length, absurd) is not remembered.
    pub fn targets(&mut self, raw: &[f32]) -> Result<[f64; NUM_JOINTS], ActionError> {
        let targets = action::joint_targets(raw, &self.layout.default_pos())?;
        self.last_action = Some(std::array::from_fn(|i| raw[i]));
        Ok(targets)
    }

    /// One 50 Hz step of `policy`: the walking command to apply for the next 20 ms.
    pub fn act(&mut self, policy: &OnnxPolicy, s: &BaseState, cmd: &[f64; 3]) -> Result<LowCmd, DriverError> {
        let raw = policy.run(&self.observe(s, cmd))?;
        Ok(LowCmd::pd(self.targets(&raw)?, go2::GAINS_LOCO))
    }
}

/// The pedipulation policy's memory between its 50 Hz steps (the last action): the 53-D
/// observation of a base state for a foot target in, joint targets out (paper III-A).
#[derive(Debug, Clone, Default)]
pub struct PedipulationDriver {
    last_action: [f32; NUM_JOINTS],
}

impl PedipulationDriver {
    /// The observation for the FR-foot target `p_target_c` (command frame) and the target foot
    /// orientation `q_target`.
    pub fn observe(&self, s: &BaseState, p_target_c: &[f64; 3], q_target: &[f64; 4]) -> Vec<f32> {
        observation::pedipulation(&proprio(s, self.last_action), p_target_c, q_target)
    }

    /// Joint targets (SDK order) for a raw action around the pedipulation pose, remembering it.
    pub fn targets(&mut self, raw: &[f32]) -> Result<[f64; NUM_JOINTS], ActionError> {
        let targets = action::joint_targets(raw, &go2::PEDIPULATION_DEFAULT_POS)?;
        self.last_action = std::array::from_fn(|i| raw[i]);
        Ok(targets)
    }
}
