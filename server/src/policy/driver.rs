//! Drives a simulated Go2 with an ONNX locomotion policy at 50 Hz (paper III-A; sim-to-sim of Isaac
//! Lab exports): builds the observation of the policy's layout, runs it, turns the action into a
//! walking `LowCmd` (loco gains 25 / 0.5). Used by `felis run-policy`, `felis eval locomotion`, and
//! the navigation / mission code that commands velocities.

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

/// A paper-layout (49-D) locomotion policy's memory between its steps, the last action: the
/// observation for a velocity command in, joint targets out. The policy itself runs outside it (the
/// mission's `Actor`, training's frozen ONNX file), so training and the missions drive it alike.
#[derive(Debug, Clone)]
pub struct Walker {
    last_action: [f32; NUM_JOINTS],
}

impl Default for Walker {
    fn default() -> Self {
        Self { last_action: [0.0; NUM_JOINTS] }
    }
}

impl Walker {
    /// Forgets the last action (new episode).
    pub fn reset(&mut self) {
        self.last_action = [0.0; NUM_JOINTS];
    }

    /// The 49-D observation of the base's state for velocity command `cmd`.
    pub fn observe(&self, state: &BaseState, cmd: &[f64; 3]) -> Vec<f32> {
        observation::locomotion(&proprio(state, self.last_action), cmd)
    }

    /// The 49-D observation from ground truth for velocity command `cmd` (noise-free; training).
    pub fn observation(&self, world: &World, truth: &Truth, cmd: &[f64; 3]) -> Vec<f32> {
        observation::locomotion(&proprio_from_truth(world, truth, self.last_action), cmd)
    }

    /// Joint targets (SDK order) for a raw locomotion action, remembering it; `None` for an action
    /// the checks refuse (non-finite, wrong length, absurd).
    pub fn targets(&mut self, raw: &[f32]) -> Option<[f64; NUM_JOINTS]> {
        let targets = action::joint_targets(raw, &go2::LOCOMOTION_DEFAULT_POS).ok()?;
        self.last_action = std::array::from_fn(|i| raw[i]);
        Some(targets)
    }
}

/// A locomotion policy and its memory (the last action).
pub struct LocomotionDriver<'p> {
    policy: &'p OnnxPolicy,
    /// Its layout.
    pub layout: LocomotionLayout,
    last_action: Option<[f32; NUM_JOINTS]>,
}

impl<'p> LocomotionDriver<'p> {
    /// Wraps a loaded policy (its width must match the layout).
    pub fn new(policy: &'p OnnxPolicy, layout: LocomotionLayout) -> Self {
        Self { policy, layout, last_action: None }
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

    /// One 50 Hz policy step: the walking command to apply for the next 20 ms.
    pub fn act(&mut self, s: &BaseState, cmd: &[f64; 3]) -> Result<LowCmd, DriverError> {
        let obs = self.observe(s, cmd);
        let raw = self.policy.run(&obs)?;
        let targets = action::joint_targets(&raw, &self.layout.default_pos())?;
        self.last_action = Some(std::array::from_fn(|i| raw[i]));
        Ok(LowCmd::pd(targets, go2::GAINS_LOCO))
    }
}
