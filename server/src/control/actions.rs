//! How policy actions reach the controller: the [`ActionSource`] interface and the per-policy slot
//! that keeps the latest action and judges it (paper V "Sim-to-Real"; go2-facts.md §1.3 action
//! validation, pedipulation entry gate).
//!
//! The control loop polls each policy at 50 Hz; a policy answers with joint targets (SDK order, rad,
//! `default + 0.25·raw` already applied) stamped with the controller time they were computed for, or
//! with nothing new, or with an inference error. Staleness is measured from that stamp, so a policy
//! running elsewhere (a thread, another machine) that stops answering goes stale.

use crate::go2::NUM_JOINTS;
use crate::robot::LowState;

/// Age beyond which an action is stale, s (go2_rl_ws's 100 ms warning, here a fault).
pub const ACTION_STALE_AFTER_S: f64 = 0.1;

/// Slack on the staleness comparisons, s: ages are differences of tick times (multiples of 5 ms in
/// floating point), and 0.1 s must not turn stale one tick early through rounding.
pub const TIME_EPS_S: f64 = 1e-9;

/// True when something `age_s` old is stale (older than `limit_s`). A non-finite age is stale.
pub fn is_stale(age_s: f64, limit_s: f64) -> bool {
    age_s.is_nan() || age_s > limit_s + TIME_EPS_S
}

/// One policy output.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Action {
    /// Controller time the action was computed for, s.
    pub time_s: f64,
    /// Joint position targets, SDK order, rad (12 expected).
    pub targets: Vec<f64>,
}

/// A policy failed to produce an action.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ActionError {
    /// Inference (ONNX run, observation build) failed.
    #[error("policy inference failed: {0}")]
    Inference(String),
}

/// Something that produces policy actions: an ONNX policy, a channel from a policy thread, a script.
pub trait ActionSource {
    /// Called once per policy step (50 Hz) with the controller time and the latest sensor frame.
    /// `Ok(None)` means no new action this step (the previous one ages).
    fn poll(&mut self, now_s: f64, state: &LowState) -> Result<Option<Action>, ActionError>;
}

/// A source that never produces anything (no policy loaded).
#[derive(Debug, Default, Clone, Copy)]
pub struct NoPolicy;

impl ActionSource for NoPolicy {
    fn poll(&mut self, _now_s: f64, _state: &LowState) -> Result<Option<Action>, ActionError> {
        Ok(None)
    }
}

/// Why the latest action of a policy cannot be used now.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum ActionProblem {
    /// The last poll failed.
    Inference(String),
    /// No action has arrived yet.
    Missing,
    /// A target is NaN or infinite (first such index).
    NonFinite(usize),
    /// Not 12 targets.
    WrongLength(usize),
    /// Older than [`ACTION_STALE_AFTER_S`] (age, s).
    Stale(f64),
}

/// The latest action of one policy, and the error of its last poll.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ActionSlot {
    latest: Option<Action>,
    error: Option<String>,
}

impl ActionSlot {
    /// Polls `source` and keeps what it answers: a new action replaces the old one and clears an
    /// earlier error; an error is kept until the next action arrives.
    pub fn poll(&mut self, source: &mut dyn ActionSource, now_s: f64, state: &LowState) {
        match source.poll(now_s, state) {
            Ok(Some(action)) => {
                self.latest = Some(action);
                self.error = None;
            }
            Ok(None) => {}
            Err(ActionError::Inference(why)) => self.error = Some(why),
        }
    }

    /// The latest action, as received.
    pub fn latest(&self) -> Option<&Action> {
        self.latest.as_ref()
    }

    /// The 12 targets to use at `now_s`, or what is wrong with them. Until it goes stale the last
    /// action is held.
    pub fn usable(&self, now_s: f64) -> Result<&[f64; NUM_JOINTS], ActionProblem> {
        if let Some(e) = &self.error {
            return Err(ActionProblem::Inference(e.clone()));
        }
        let action = self.latest.as_ref().ok_or(ActionProblem::Missing)?;
        if let Some(i) = action.targets.iter().position(|v| !v.is_finite()) {
            return Err(ActionProblem::NonFinite(i));
        }
        let targets: &[f64; NUM_JOINTS] =
            action.targets.as_slice().try_into().map_err(|_| ActionProblem::WrongLength(action.targets.len()))?;
        let age = now_s - action.time_s;
        if is_stale(age, ACTION_STALE_AFTER_S) {
            return Err(ActionProblem::Stale(age));
        }
        Ok(targets)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::go2::STAND_POS;

    struct Once(Option<Result<Option<Action>, ActionError>>);

    impl ActionSource for Once {
        fn poll(&mut self, _now_s: f64, _state: &LowState) -> Result<Option<Action>, ActionError> {
            self.0.take().unwrap_or(Ok(None))
        }
    }

    fn feed(slot: &mut ActionSlot, answer: Result<Option<Action>, ActionError>) {
        slot.poll(&mut Once(Some(answer)), 0.0, &LowState::default());
    }

    fn action(t: f64, targets: Vec<f64>) -> Result<Option<Action>, ActionError> {
        Ok(Some(Action { time_s: t, targets }))
    }

    #[test]
    fn fresh_action_is_held_until_stale() {
        let mut slot = ActionSlot::default();
        assert_eq!(slot.usable(0.0), Err(ActionProblem::Missing));
        feed(&mut slot, action(1.0, STAND_POS.to_vec()));
        feed(&mut slot, Ok(None));
        assert_eq!(slot.usable(1.0), Ok(&STAND_POS));
        assert_eq!(slot.usable(1.1), Ok(&STAND_POS));
        assert!(matches!(slot.usable(1.105), Err(ActionProblem::Stale(_))));
    }

    #[test]
    fn staleness_is_exact_on_tick_multiples() {
        // 20 ticks of 5 ms is not stale, 21 is, despite floating-point sums.
        let t0 = 3.0 * 0.005;
        assert!(!is_stale((t0 + 20.0 * 0.005) - t0, ACTION_STALE_AFTER_S));
        assert!(is_stale((t0 + 21.0 * 0.005) - t0, ACTION_STALE_AFTER_S));
        assert!(is_stale(f64::NAN, ACTION_STALE_AFTER_S));
    }

    #[test]
    fn bad_actions_are_named() {
        let mut slot = ActionSlot::default();
        let mut t = STAND_POS.to_vec();
        t[3] = f64::INFINITY;
        feed(&mut slot, action(0.0, t));
        assert_eq!(slot.usable(0.0), Err(ActionProblem::NonFinite(3)));
        feed(&mut slot, action(0.0, vec![0.0; 13]));
        assert_eq!(slot.usable(0.0), Err(ActionProblem::WrongLength(13)));
    }

    #[test]
    fn an_inference_error_lasts_until_the_next_action() {
        let mut slot = ActionSlot::default();
        feed(&mut slot, action(0.0, STAND_POS.to_vec()));
        feed(&mut slot, Err(ActionError::Inference("onnx".into())));
        assert!(matches!(slot.usable(0.0), Err(ActionProblem::Inference(_))));
        feed(&mut slot, Ok(None));
        assert!(matches!(slot.usable(0.0), Err(ActionProblem::Inference(_))));
        feed(&mut slot, action(0.0, STAND_POS.to_vec()));
        assert!(slot.usable(0.0).is_ok());
    }
}
