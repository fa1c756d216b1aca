//! The mission's three policies (paper III: locomotion 49 → 12, navigation 10 → 3, pedipulation
//! 53 → 12) behind [`Actor`], each loaded from its ONNX file or kept as the reason it is missing,
//! so a mission fails with the loader's words at the step that needs it; how the base reaches the
//! goal; the faults tests inject; the action a policy prepared for the controller's next tick.

use std::sync::Arc;

use serde::Serialize;

use super::config::MissionConfig;
use crate::control::actions::{Action, ActionError, ActionSource};
use crate::go2::NUM_JOINTS;
use crate::policy::navigation;
use crate::policy::observation;
use crate::policy::onnx::{OnnxPolicy, PolicyError};
use crate::robot::LowState;

/// A policy: observation in, raw action out.
pub trait Actor: Send + Sync {
    /// Runs the policy on one observation.
    fn act(&self, obs: &[f32]) -> Result<Vec<f32>, PolicyError>;
}

impl Actor for OnnxPolicy {
    fn act(&self, obs: &[f32]) -> Result<Vec<f32>, PolicyError> {
        self.run(obs)
    }
}

/// A policy, or why there is none.
pub type Slot = Result<Arc<dyn Actor>, Arc<PolicyError>>;

/// The three policies of a mission.
#[derive(Clone)]
pub struct Policies {
    /// Locomotion (49 → 12).
    pub locomotion: Slot,
    /// Navigation (10 → 3).
    pub navigation: Slot,
    /// Pedipulation (53 → 12).
    pub pedipulation: Slot,
}

impl Policies {
    /// Loads the files named in `cfg`; each failure is kept as its reason.
    pub fn load(cfg: &MissionConfig) -> Self {
        let load = |path: &std::path::Path, obs: usize, act: usize| -> Slot {
            OnnxPolicy::load(path, obs, act).map(|p| Arc::new(p) as Arc<dyn Actor>).map_err(Arc::new)
        };
        Self {
            locomotion: load(&cfg.locomotion_onnx, observation::LOCOMOTION_DIM, NUM_JOINTS),
            navigation: load(&cfg.navigation_onnx, observation::NAVIGATION_DIM, navigation::ACT_DIM),
            pedipulation: load(&cfg.pedipulation_onnx, observation::PEDIPULATION_DIM, NUM_JOINTS),
        }
    }

    /// "ok" or the reason, per policy (for the report).
    pub fn status(&self) -> [(&'static str, String); 3] {
        let s = |p: &Slot| match p {
            Ok(_) => "ok".to_string(),
            Err(e) => e.to_string(),
        };
        [("locomotion", s(&self.locomotion)), ("navigation", s(&self.navigation)), ("pedipulation", s(&self.pedipulation))]
    }
}

/// How the base gets to the goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum NavigationMode {
    /// The navigation policy over the locomotion policy (the paper's pipeline).
    #[default]
    Policy,
    /// The base is placed at the goal pose (experiments on the push alone; not a navigation result).
    Teleport,
}

/// A fault a test injects into a running mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InjectedFault {
    /// The pedipulation policy stops answering (its action goes stale after 0.1 s).
    PedipulationSilent,
    /// The locomotion policy stops answering.
    LocomotionSilent,
}

/// The action a policy prepared for the coming controller tick.
#[derive(Default)]
pub struct Prepared(pub Option<Result<Action, ActionError>>);

impl ActionSource for Prepared {
    fn poll(&mut self, _now_s: f64, _state: &LowState) -> Result<Option<Action>, ActionError> {
        self.0.take().transpose()
    }
}

