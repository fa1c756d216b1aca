//! The mission's vocabulary, one definition for the server, the recorder, the replay and the
//! console (paper IV "Testing", V "Sim-to-Real"): the phases a trial goes through, the
//! contact-point strategies of Figure 5, and the stage the console shows.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Where a mission stands. Serialized snake_case (`plan_base`, `return_home`): the spelling of
/// reports, CSVs and the `/mission/phase` recording topic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Standing up and scanning: LiDAR cloud → target object and its local slope.
    Perceive,
    /// Algorithm 1: the afforded base pose; waits for the navigation to be armed.
    PlanBase,
    /// Navigation policy over the locomotion policy, re-perceiving on the way, until within the
    /// reach thresholds.
    Navigate,
    /// Zero velocity command until the base is still; the contact point from the goal pose.
    Settle,
    /// The FSM in Pedipulation, the foot held at home; waits for the push trigger.
    Pedipulate,
    /// The foot follows the Algorithm-2 spline.
    Push,
    /// The foot held at home, then back to Standing.
    ReturnHome,
    /// The trial ran to its end.
    Done,
    /// The trial stopped early; see the failure.
    Failed,
}

impl Phase {
    /// The phases a successful mission goes through, in order.
    pub const SEQUENCE: [Phase; 8] =
        [Phase::Perceive, Phase::PlanBase, Phase::Navigate, Phase::Settle, Phase::Pedipulate, Phase::Push, Phase::ReturnHome, Phase::Done];

    /// Every phase, the terminal ones last.
    pub const ALL: [Phase; 9] = [
        Phase::Perceive,
        Phase::PlanBase,
        Phase::Navigate,
        Phase::Settle,
        Phase::Pedipulate,
        Phase::Push,
        Phase::ReturnHome,
        Phase::Done,
        Phase::Failed,
    ];

    /// Done or Failed.
    pub fn is_terminal(self) -> bool {
        matches!(self, Phase::Done | Phase::Failed)
    }

    /// The snake_case name of reports and recordings.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Perceive => "perceive",
            Phase::PlanBase => "plan_base",
            Phase::Navigate => "navigate",
            Phase::Settle => "settle",
            Phase::Pedipulate => "pedipulate",
            Phase::Push => "push",
            Phase::ReturnHome => "return_home",
            Phase::Done => "done",
            Phase::Failed => "failed",
        }
    }

    /// Upper-case label for the console.
    pub fn label(self) -> &'static str {
        match self {
            Phase::Perceive => "PERCEIVING",
            Phase::PlanBase => "GOAL PLANNED",
            Phase::Navigate => "NAVIGATING",
            Phase::Settle => "SETTLING",
            Phase::Pedipulate => "PEDIPULATING",
            Phase::Push => "PUSHING",
            Phase::ReturnHome => "RETURNING",
            Phase::Done => "DONE",
            Phase::Failed => "FAILED",
        }
    }
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no phase.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown mission phase `{0}`")]
pub struct UnknownPhase(pub String);

impl FromStr for Phase {
    type Err = UnknownPhase;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL.into_iter().find(|p| p.name() == s).ok_or_else(|| UnknownPhase(s.to_string()))
    }
}

/// What the console shows of the mission: none can run here, none runs, or one is (or was last)
/// in a phase. An operator's abort is a failure of its own kind, shown apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum MissionStage {
    /// No mission orchestrator here (a replay without mission topics).
    Unavailable,
    /// Ready to start (no mission running).
    Idle,
    /// A mission in this phase (a terminal one: how the last mission ended).
    At(Phase),
    /// The last mission was stopped by the operator.
    Aborted,
}

impl MissionStage {
    /// Upper-case label for the console.
    pub fn label(self) -> &'static str {
        match self {
            Self::Unavailable => "NO MISSION",
            Self::Idle => "READY",
            Self::At(p) => p.label(),
            Self::Aborted => "ABORTED",
        }
    }

    /// The mission phase, when a mission runs or ran.
    pub fn phase(self) -> Option<Phase> {
        match self {
            Self::At(p) => Some(p),
            Self::Aborted => Some(Phase::Failed),
            Self::Unavailable | Self::Idle => None,
        }
    }

    /// True while a mission runs (a phase that is not terminal).
    pub fn is_running(self) -> bool {
        matches!(self, Self::At(p) if !p.is_terminal())
    }
}

/// How the contact point on the object is chosen (paper IV, Figure 5). Serialized kebab-case, as
/// in configs, on the command line and in recordings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Strategy {
    /// The surface point closest to the base at the goal pose (paper V, real-world runs).
    #[default]
    ClosestToBase,
    /// The surface point closest to the front-right foot at its home position (paper IV: the most
    /// efficient in Figure 5).
    ClosestToFoot,
    /// The object centroid, no surface point (Figure 5's "Base-No" baseline).
    Centre,
}

impl Strategy {
    /// All strategies, in the order they are reported.
    pub const ALL: [Self; 3] = [Self::ClosestToBase, Self::ClosestToFoot, Self::Centre];

    /// The name used in configs, on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::ClosestToBase => "closest-to-base",
            Self::ClosestToFoot => "closest-to-foot",
            Self::Centre => "centre",
        }
    }
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown strategy name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown contact strategy `{0}` (expected closest-to-base, closest-to-foot or centre)")]
pub struct UnknownStrategy(pub String);

impl FromStr for Strategy {
    type Err = UnknownStrategy;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL.into_iter().find(|k| k.name() == s).ok_or_else(|| UnknownStrategy(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_serde_spelling_and_parse_back() {
        for p in Phase::ALL {
            assert_eq!(serde_json::to_value(p).unwrap(), p.name());
            assert_eq!(p.name().parse::<Phase>(), Ok(p));
        }
        assert_eq!(Phase::PlanBase.name(), "plan_base");
        assert!("Pushing".parse::<Phase>().is_err());
        for s in Strategy::ALL {
            assert_eq!(serde_json::to_value(s).unwrap(), s.name());
            assert_eq!(s.name().parse::<Strategy>(), Ok(s));
        }
        assert_eq!("sideways".parse::<Strategy>(), Err(UnknownStrategy("sideways".into())));
    }

    #[test]
    fn the_stage_labels_and_running() {
        assert_eq!(MissionStage::At(Phase::PlanBase).label(), "GOAL PLANNED");
        assert_eq!(MissionStage::Idle.label(), "READY");
        assert!(MissionStage::At(Phase::Push).is_running());
        assert!(!MissionStage::At(Phase::Done).is_running() && !MissionStage::Aborted.is_running() && !MissionStage::Idle.is_running());
        assert_eq!(MissionStage::Aborted.phase(), Some(Phase::Failed));
    }
}
