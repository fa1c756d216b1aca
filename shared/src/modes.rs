//! Controller modes and mode requests, shared by the server's FSM and the console (paper V
//! "Sim-to-Real"; go2-facts.md §1.1 modes, §1.2 buttons).
//!
//! The eight modes and eight requests are go2_rl_ws's `Mode` and `ButtonState`; the console's buttons
//! replace the wireless controller's (UP = stand, DOWN = sit, START = start, SELECT = pedipulate,
//! F1 = push, A = soft abort, B = kill). The server decides; the console only shows
//! [`RequestVerdict`]s and enables the buttons whose request is allowed.

use serde::{Deserialize, Serialize};

/// Controller mode (go2_rl_ws `types.hpp`, enum order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Mode {
    /// Motors off, waiting for a request (start-up mode).
    Idle,
    /// Ramping to and holding StandPos with the stand gains.
    Standing,
    /// Ramping to SitPos with the sit gains; ends in Idle once sat.
    Sitting,
    /// Slow, soft sit for safety recovery (joint-limit violation); ends in Idle once sat.
    EmergencySitting,
    /// Locomotion policy in command.
    Walking,
    /// Pedipulation policy in command; F1 (push) triggers the push.
    Pedipulation,
    /// Soft hold of the pose measured at entry (damping gains): the safe stop.
    Damping,
    /// Motors off, zero gains: the robot collapses. Left only by an operator's Stand or Sit.
    Killed,
}

impl Mode {
    /// All modes, enum order.
    pub const ALL: [Mode; 8] = [
        Mode::Idle,
        Mode::Standing,
        Mode::Sitting,
        Mode::EmergencySitting,
        Mode::Walking,
        Mode::Pedipulation,
        Mode::Damping,
        Mode::Killed,
    ];

    /// The go2_rl_ws `controller_mode` string ("IDLE", "EMERGENCY_SITTING", ...).
    pub fn label(self) -> &'static str {
        match self {
            Mode::Idle => "IDLE",
            Mode::Standing => "STANDING",
            Mode::Sitting => "SITTING",
            Mode::EmergencySitting => "EMERGENCY_SITTING",
            Mode::Walking => "WALKING",
            Mode::Pedipulation => "PEDIPULATION",
            Mode::Damping => "DAMPING",
            Mode::Killed => "KILLED",
        }
    }

    /// True for the modes a policy drives (Walking, Pedipulation).
    pub fn is_policy_driven(self) -> bool {
        matches!(self, Mode::Walking | Mode::Pedipulation)
    }
}

/// A mode request: one controller button (go2_rl_ws `ButtonState`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Request {
    /// UP: stand up (ramp to StandPos).
    Stand,
    /// DOWN: sit down (ramp to SitPos), then Idle.
    Sit,
    /// Emergency sit: slow, soft sit.
    EmergencySit,
    /// START: walk (from a good stand), or leave pedipulation back to walking.
    Start,
    /// SELECT: enter pedipulation (from Standing or Walking).
    Pedipulate,
    /// F1: trigger the push while in pedipulation (no mode change).
    Push,
    /// A: soft abort to Damping.
    SoftAbort,
    /// B: kill, motors off.
    Kill,
}

impl Request {
    /// All requests, highest priority first (go2_rl_ws `update()` order; Push, which is not part
    /// of the FSM update there, comes last).
    pub const BY_PRIORITY: [Request; 8] = [
        Request::Kill,
        Request::SoftAbort,
        Request::EmergencySit,
        Request::Stand,
        Request::Sit,
        Request::Pedipulate,
        Request::Start,
        Request::Push,
    ];

    /// Priority rank, 0 = highest.
    pub fn rank(self) -> usize {
        match self {
            Request::Kill => 0,
            Request::SoftAbort => 1,
            Request::EmergencySit => 2,
            Request::Stand => 3,
            Request::Sit => 4,
            Request::Pedipulate => 5,
            Request::Start => 6,
            Request::Push => 7,
        }
    }
}

/// Who sent a request.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RequestSource {
    /// A person: the console or the wireless controller. Always wins over autonomy.
    Operator,
    /// The mission (autonomous triggers); refused while autonomy is disarmed.
    Autonomy,
}

/// Why a request is refused now.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
pub enum Refusal {
    /// Autonomy is disarmed.
    #[error("autonomy is disarmed")]
    AutonomyDisarmed,
    /// An operator request in the same tick took precedence over this autonomy request.
    #[error("an operator request took precedence this tick")]
    OperatorPrecedence,
    /// A higher-priority request of the same tick decided.
    #[error("outranked by {0:?} in the same tick")]
    Outranked(Request),
    /// Already in the mode this request leads to.
    #[error("already in {0:?}")]
    AlreadyIn(Mode),
    /// Killed: only Kill, or an operator's Stand or Sit, is accepted.
    #[error("killed: only an operator's Stand or Sit re-engages the motors")]
    Killed,
    /// A fault that forces Damping is still present (stale or invalid sensors, base tilt).
    #[error("a fault is active: {0}")]
    FaultActive(String),
    /// Start needs Standing with a good stand, or Pedipulation.
    #[error("start needs Standing with a good stand, or Pedipulation (now {0:?})")]
    StartNotFromHere(Mode),
    /// Pedipulate needs Standing with a good stand, or Walking.
    #[error("pedipulate needs Standing with a good stand, or Walking (now {0:?})")]
    PedipulateNotFromHere(Mode),
    /// The posture is not a good stand (some joint more than 0.3 rad from StandPos, or the stand ramp is running).
    #[error("not a good stand yet")]
    NotGoodStand,
    /// The policy for the requested mode has no fresh, valid action (12 finite targets, ≤ 100 ms old).
    #[error("no fresh valid {0:?} policy action")]
    PolicyNotReady(Mode),
    /// Push (F1) only acts in Pedipulation.
    #[error("push only acts in Pedipulation (now {0:?})")]
    PushOnlyInPedipulation(Mode),
    /// The server replays a recording (`felis replay FILE --bind`): there is no robot to command.
    #[error("replay of a recording: robot commands are disabled")]
    Replay,
}

/// Whether a request is allowed now, and if not, why (the console enables buttons from this).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RequestVerdict {
    /// The request.
    pub request: Request,
    /// `None` when allowed, else the reason it is refused.
    pub refusal: Option<Refusal>,
}

impl RequestVerdict {
    /// True when the request is allowed.
    pub fn is_allowed(&self) -> bool {
        self.refusal.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn priority_order_and_rank_agree() {
        for (i, r) in Request::BY_PRIORITY.iter().enumerate() {
            assert_eq!(r.rank(), i);
        }
    }

    #[test]
    fn serde_round_trip() {
        let v = RequestVerdict { request: Request::Start, refusal: Some(Refusal::StartNotFromHere(Mode::Idle)) };
        let json = serde_json::to_string(&v).unwrap();
        assert_eq!(serde_json::from_str::<RequestVerdict>(&json).unwrap(), v);
        for m in Mode::ALL {
            let json = serde_json::to_string(&m).unwrap();
            assert_eq!(serde_json::from_str::<Mode>(&json).unwrap(), m);
        }
        assert_eq!(serde_json::to_string(&Mode::EmergencySitting).unwrap(), "\"EmergencySitting\"");
    }

    #[test]
    fn labels_are_go2_rl_ws_strings() {
        assert_eq!(Mode::EmergencySitting.label(), "EMERGENCY_SITTING");
        assert_eq!(Mode::Killed.label(), "KILLED");
    }
}
