//! The mission's phases, the operator confirmations it waits for, and why a mission fails (paper
//! IV "Testing" and V "Sim-to-Real": perceive → base-pose goal → navigate → pedipulate → push,
//! with the wireless controller's presses as confirmations). Pure data, no simulator.

use serde::Serialize;

pub use felis_shared::mission::Phase;

/// A step the real robot takes only on an operator's press (go2_rl_ws: START, SELECT, F1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Confirmation {
    /// Start walking to the base-pose goal (START).
    ArmNavigation,
    /// Switch the FSM to Pedipulation at the goal (SELECT).
    EnterPedipulation,
    /// Run the push spline (F1).
    TriggerPush,
}

/// Why a mission failed. Every variant says what to do about it.
#[derive(Debug, Clone, PartialEq, Serialize, thiserror::Error)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Failure {
    /// No object in the cloud.
    #[error("no object found in the LiDAR cloud after {waited_s:.1} s of scanning")]
    NoObject {
        /// Scanning time, s.
        waited_s: f64,
    },
    /// More than one object: the push executor acts only on exactly one (go2-facts §1.7).
    #[error("{count} objects in view; the push needs exactly one (clear the scene or disable require_single_object)")]
    SeveralObjects {
        /// Objects found.
        count: usize,
    },
    /// The base-pose goal is beyond what the navigation policy was trained for.
    #[error("base-pose goal {distance_m:.2} m away is out of reach (navigation is trained to {limit_m:.1} m)")]
    OutOfReach {
        /// Distance to the goal, m.
        distance_m: f64,
        /// Limit, m.
        limit_m: f64,
    },
    /// The affordance plan could not be made (e.g. no contact point).
    #[error("no push plan: {reason}")]
    NoPlan {
        /// Why.
        reason: String,
    },
    /// A policy file is missing or unusable.
    #[error("{policy} policy unavailable: {reason}")]
    PolicyUnavailable {
        /// Which policy.
        policy: String,
        /// The loader's message.
        reason: String,
    },
    /// A confirmation did not come.
    #[error("no {what:?} confirmation within {waited_s:.0} s (pass --auto, or confirm from the console)")]
    ConfirmationTimeout {
        /// The confirmation waited for.
        what: Confirmation,
        /// Waited, s.
        waited_s: f64,
    },
    /// The FSM refused a mode request the mission needed.
    #[error("the FSM refused {request}: {reason}")]
    Refused {
        /// The request.
        request: String,
        /// The FSM's reason.
        reason: String,
    },
    /// The goal was not reached in time (an untrained or weak navigation policy).
    #[error("goal not reached within {timeout_s:.0} s: {distance_m:.2} m and {yaw_deg:.1}° away at the end")]
    NavigationTimeout {
        /// Time allowed, s.
        timeout_s: f64,
        /// Distance left, m.
        distance_m: f64,
        /// Heading error left, degrees.
        yaw_deg: f64,
    },
    /// The base did not come to rest at the goal.
    #[error("the base did not settle within {timeout_s:.1} s (speed {speed_mps:.2} m/s, good stand {good_stand})")]
    NotSettled {
        /// Time allowed, s.
        timeout_s: f64,
        /// Planar speed at the end, m/s.
        speed_mps: f64,
        /// Every joint within 0.3 rad of the stand pose (needed to pedipulate from Standing).
        good_stand: bool,
    },
    /// The robot fell.
    #[error("the robot fell in {phase:?}: {why}")]
    Fell {
        /// Phase it fell in.
        phase: Phase,
        /// What made it a fall (`sim::fall::fall_reason`).
        why: String,
    },
    /// The controller's supervisor forced a safe mode.
    #[error("fault in {phase:?}: {cause} (controller went to {mode})")]
    Fault {
        /// Phase of the fault.
        phase: Phase,
        /// The supervisor's cause.
        cause: String,
        /// The safe mode, go2_rl_ws label.
        mode: String,
    },
    /// The simulator (or the link to the robot) failed.
    #[error("simulation failed: {reason}")]
    Simulation {
        /// The robot backend's message.
        reason: String,
    },
    /// The operator aborted.
    #[error("aborted: {reason}")]
    Aborted {
        /// Who or what aborted it.
        reason: String,
    },
    /// The mission ran past its overall time limit.
    #[error("mission time limit of {limit_s:.0} s reached")]
    TimeLimit {
        /// The limit, s.
        limit_s: f64,
    },
}

/// One phase as it happened.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseRecord {
    /// The phase.
    pub phase: Phase,
    /// Sim time it began, s.
    pub start_s: f64,
    /// How long it lasted, s (up to now for the running one).
    pub duration_s: f64,
}

/// The phase history: appends on each change, closes the previous record.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PhaseLog {
    /// Records in order.
    pub records: Vec<PhaseRecord>,
}

impl PhaseLog {
    /// Enters `phase` at `now_s`; re-entering the running phase does nothing.
    pub fn enter(&mut self, phase: Phase, now_s: f64) {
        if self.current() == Some(phase) {
            return;
        }
        if let Some(last) = self.records.last_mut() {
            last.duration_s = now_s - last.start_s;
        }
        self.records.push(PhaseRecord { phase, start_s: now_s, duration_s: 0.0 });
    }

    /// Updates the running phase's duration to `now_s`.
    pub fn touch(&mut self, now_s: f64) {
        if let Some(last) = self.records.last_mut() {
            last.duration_s = now_s - last.start_s;
        }
    }

    /// The running phase.
    pub fn current(&self) -> Option<Phase> {
        self.records.last().map(|r| r.phase)
    }

    /// The phases entered, in order.
    pub fn phases(&self) -> Vec<Phase> {
        self.records.iter().map(|r| r.phase).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_failure_serialises_with_its_kind() {
        // Internally tagged: a newtype variant holding a string could not be written at all.
        let all = [
            Failure::NoObject { waited_s: 1.0 },
            Failure::SeveralObjects { count: 2 },
            Failure::OutOfReach { distance_m: 3.0, limit_m: 2.0 },
            Failure::NoPlan { reason: "r".into() },
            Failure::PolicyUnavailable { policy: "p".into(), reason: "r".into() },
            Failure::ConfirmationTimeout { what: Confirmation::TriggerPush, waited_s: 1.0 },
            Failure::Refused { request: "Start".into(), reason: "r".into() },
            Failure::Fault { phase: Phase::Push, cause: "c".into(), mode: "DAMPING".into() },
            Failure::Simulation { reason: "rt/lowstate is 60 ms old".into() },
            Failure::Aborted { reason: "operator".into() },
            Failure::TimeLimit { limit_s: 90.0 },
        ];
        for f in all {
            let json = serde_json::to_value(&f).unwrap_or_else(|e| panic!("{f:?}: {e}"));
            assert!(json["kind"].is_string(), "{json}");
        }
    }

    #[test]
    fn the_log_closes_each_phase_when_the_next_begins() {
        let mut log = PhaseLog::default();
        log.enter(Phase::Perceive, 0.0);
        log.enter(Phase::Perceive, 1.0);
        log.enter(Phase::PlanBase, 2.5);
        log.touch(3.0);
        assert_eq!(log.phases(), vec![Phase::Perceive, Phase::PlanBase]);
        assert_eq!(log.records[0].duration_s, 2.5);
        assert_eq!(log.records[1].duration_s, 0.5);
    }

    #[test]
    fn failures_read_as_one_line_with_their_numbers() {
        let f = Failure::OutOfReach { distance_m: 4.123, limit_m: 3.0 };
        assert_eq!(f.to_string(), "base-pose goal 4.12 m away is out of reach (navigation is trained to 3.0 m)");
        let j = serde_json::to_value(&f).unwrap();
        assert_eq!(j["kind"], "out_of_reach");
        assert!(Failure::SeveralObjects { count: 2 }.to_string().starts_with("2 objects"));
    }
}
