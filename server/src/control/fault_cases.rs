//! Fault injection runs: stand up, walk or pedipulate, inject one fault, and measure how many ticks
//! after its detection the controller is in the named safe mode (paper V "Sim-to-Real"; issue 6's
//! fault table; go2-facts.md §1.3). `felis faults` prints these results.
//!
//! Generic over `Robot`: sensor faults are injected by [`FaultInjector`], a wrapper that corrupts or
//! freezes the `LowState` a robot reports, and action faults by [`ScriptedPolicy`], a stand-in policy
//! that holds a default pose until told to misbehave. A case passes when the safe mode is reached
//! 0 or 1 ticks after detection (0: the command of the detecting tick is already the safe one) and
//! held for the rest of the run.
//!
//! "Detection" is when the fault becomes observable by definition, computed here independently of
//! the supervisor: the injection tick for corrupt values and kills, the tick a bad action is first
//! polled for action faults, and the first tick more than 100 ms after the last fresh frame/action
//! for staleness.

use felis_shared::modes::{Mode, Request, RequestSource};

use super::actions::{ACTION_STALE_AFTER_S, Action, ActionError, ActionSource, is_stale};
use super::control_loop::ControlLoop;
use super::supervisor::SENSOR_STALE_AFTER_S;
use crate::go2::{LOCOMOTION_DEFAULT_POS, NUM_JOINTS, PEDIPULATION_DEFAULT_POS};
use crate::robot::{LowCmd, LowState, Robot, RobotError};

/// A corruption of the sensor frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SensorFault {
    /// The frame reported at injection is reported from then on (same stamp, same values).
    Freeze,
    /// Joint `0` reads NaN.
    NanJoint(usize),
    /// Joint `0` reads position `1`, rad.
    JointAt(usize, f64),
    /// The IMU reports this orientation (w, x, y, z).
    Orientation([f64; 4]),
}

/// A `Robot` wrapper that reports a corrupted `LowState` once a fault is injected.
#[derive(Debug)]
pub struct FaultInjector<R> {
    inner: R,
    fault: Option<SensorFault>,
    view: LowState,
}

impl<R: Robot> FaultInjector<R> {
    /// Wraps `inner`, reporting its state unchanged.
    pub fn new(inner: R) -> Self {
        let view = inner.low_state().clone();
        Self { inner, fault: None, view }
    }

    /// From now on reports the state corrupted by `fault` (Freeze keeps the frame reported now).
    pub fn inject(&mut self, fault: SensorFault) {
        self.fault = Some(fault);
        self.refresh();
    }

    /// The wrapped robot.
    pub fn inner(&self) -> &R {
        &self.inner
    }

    fn refresh(&mut self) {
        let fresh = || self.inner.low_state().clone();
        self.view = match self.fault {
            None => fresh(),
            Some(SensorFault::Freeze) => return,
            Some(SensorFault::NanJoint(j)) => {
                let mut s = fresh();
                s.q[j] = f64::NAN;
                s
            }
            Some(SensorFault::JointAt(j, q)) => {
                let mut s = fresh();
                s.q[j] = q;
                s
            }
            Some(SensorFault::Orientation(quat)) => {
                let mut s = fresh();
                s.imu.quat_wxyz = quat;
                s
            }
        };
    }
}

impl<R: Robot> Robot for FaultInjector<R> {
    fn low_state(&self) -> &LowState {
        &self.view
    }

    fn send(&mut self, cmd: &LowCmd) -> Result<(), RobotError> {
        self.inner.send(cmd)
    }

    fn advance(&mut self) -> Result<(), RobotError> {
        self.inner.advance()?;
        self.refresh();
        Ok(())
    }

    fn dt(&self) -> f64 {
        self.inner.dt()
    }
}

/// How a [`ScriptedPolicy`] misbehaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActionFault {
    /// Target 0 is NaN.
    Nan,
    /// Target 0 is +∞.
    Inf,
    /// This many targets instead of 12.
    WrongLength(usize),
    /// No new actions: the last one ages.
    Silent,
    /// Inference fails.
    InferenceError,
}

/// A stand-in policy: holds `targets` (a zero raw action = the default pose) until a fault is set.
#[derive(Debug, Clone)]
pub struct ScriptedPolicy {
    targets: [f64; NUM_JOINTS],
    /// The misbehaviour from now on.
    pub fault: Option<ActionFault>,
    /// Controller time of the last good action, s.
    pub last_good_s: Option<f64>,
    /// Controller time of the first faulty answer, s.
    pub first_fault_s: Option<f64>,
}

impl ScriptedPolicy {
    /// A policy that always answers `targets`.
    pub fn holding(targets: [f64; NUM_JOINTS]) -> Self {
        Self { targets, fault: None, last_good_s: None, first_fault_s: None }
    }
}

impl ActionSource for ScriptedPolicy {
    fn poll(&mut self, now_s: f64, _state: &LowState) -> Result<Option<Action>, ActionError> {
        let Some(fault) = self.fault else {
            self.last_good_s = Some(now_s);
            return Ok(Some(Action { time_s: now_s, targets: self.targets.to_vec() }));
        };
        if fault != ActionFault::Silent {
            self.first_fault_s.get_or_insert(now_s);
        }
        let mut targets = self.targets.to_vec();
        match fault {
            ActionFault::Nan => targets[0] = f64::NAN,
            ActionFault::Inf => targets[0] = f64::INFINITY,
            ActionFault::WrongLength(n) => targets.resize(n, 0.0),
            ActionFault::Silent => return Ok(None),
            ActionFault::InferenceError => return Err(ActionError::Inference("scripted inference failure".into())),
        }
        Ok(Some(Action { time_s: now_s, targets }))
    }
}

/// What a case injects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Injection {
    /// Into the sensor frame.
    Sensor(SensorFault),
    /// Into the active policy.
    Action(ActionFault),
    /// An operator kill request.
    OperatorKill,
}

/// One fault case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultCase {
    /// Case name (staleness cases contain "stale").
    pub name: &'static str,
    /// The mode the robot is in when the fault hits (Walking or Pedipulation).
    pub during: Mode,
    /// The fault.
    pub injection: Injection,
    /// The safe mode it must end in.
    pub expected: Mode,
}

/// The result of one case (`felis faults --json` prints a list of these).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CaseResult {
    /// Case name.
    pub case: String,
    /// Safe mode required.
    pub expected_mode: Mode,
    /// Mode at the end of the run.
    pub reached_mode: Mode,
    /// Ticks from detection to the first tick in the expected mode (None: never reached).
    pub ticks_to_safe: Option<i64>,
    /// Ticks from injection to the first tick in the expected mode.
    pub ticks_from_injection: Option<u64>,
    /// The fault the controller recorded.
    pub cause: Option<String>,
    /// Reached within one tick of detection and held.
    pub pass: bool,
}

/// A run could not get to the injection point.
#[derive(Debug, thiserror::Error)]
pub enum FaultRunError {
    /// The robot did not reach the mode the fault is injected in.
    #[error("case {case}: setup failed: {why}")]
    Setup {
        /// Case name.
        case: &'static str,
        /// What went wrong.
        why: String,
    },
    /// The robot backend failed.
    #[error(transparent)]
    Robot(#[from] RobotError),
}

/// Ticks to observe after detection.
const HOLD_TICKS: u64 = 40;

/// Tilt used by the tilt case: 70° of roll (projected gravity z ≈ −0.34).
fn roll_70() -> [f64; 4] {
    let h = 70f64.to_radians() / 2.0;
    [h.cos(), h.sin(), 0.0, 0.0]
}

/// Every fault case (the list, for walking and for pedipulation where both apply).
pub fn cases() -> Vec<FaultCase> {
    use ActionFault as A;
    use Injection as I;
    use Mode::{Damping as D, EmergencySitting as ES, Killed as K, Pedipulation as P, Walking as W};
    use SensorFault as S;
    let c = |name, during, injection, expected| FaultCase { name, during, injection, expected };
    vec![
        c("action_nan_walking", W, I::Action(A::Nan), D),
        c("action_inf_pedipulation", P, I::Action(A::Inf), D),
        c("action_wrong_length_walking", W, I::Action(A::WrongLength(11)), D),
        c("action_wrong_length_pedipulation", P, I::Action(A::WrongLength(13)), D),
        c("action_stale_walking", W, I::Action(A::Silent), D),
        c("action_stale_pedipulation", P, I::Action(A::Silent), D),
        c("sensor_stale_walking", W, I::Sensor(S::Freeze), D),
        c("sensor_stale_pedipulation", P, I::Sensor(S::Freeze), D),
        c("sensor_nan_walking", W, I::Sensor(S::NanJoint(4)), D),
        c("joint_limit_hard_walking", W, I::Sensor(S::JointAt(1, -0.5)), ES),
        c("joint_limit_hard_pedipulation", P, I::Sensor(S::JointAt(4, 2.1)), ES),
        c("base_tilt_walking", W, I::Sensor(S::Orientation(roll_70())), D),
        c("base_tilt_pedipulation", P, I::Sensor(S::Orientation(roll_70())), D),
        c("policy_inference_error_walking", W, I::Action(A::InferenceError), D),
        c("policy_inference_error_pedipulation", P, I::Action(A::InferenceError), D),
        c("operator_kill_walking", W, I::OperatorKill, K),
        c("operator_kill_pedipulation", P, I::OperatorKill, K),
    ]
}

/// Runs every case, each on a fresh robot from `make_robot`.
pub fn run_all<R: Robot>(mut make_robot: impl FnMut() -> R) -> Result<Vec<CaseResult>, FaultRunError> {
    cases().iter().map(|case| run_case(make_robot(), case)).collect()
}

/// Runs one case on `robot`: stand, enter `case.during`, run 0.5 s, inject, observe.
pub fn run_case<R: Robot>(robot: R, case: &FaultCase) -> Result<CaseResult, FaultRunError> {
    let mut robot = FaultInjector::new(robot);
    let mut lp = ControlLoop::simulated(&robot);
    let mut walking = ScriptedPolicy::holding(LOCOMOTION_DEFAULT_POS);
    let mut pedi = ScriptedPolicy::holding(PEDIPULATION_DEFAULT_POS);
    let setup = |why: String| FaultRunError::Setup { case: case.name, why };

    // Stand up and wait for a finished ramp and a good stand.
    lp.controller.submit(Request::Stand, RequestSource::Operator);
    let mut stood = false;
    for _ in 0..800 {
        let r = lp.tick(&mut robot, &mut walking, &mut pedi)?;
        // The status is the one the FSM saw, i.e. of the mode before this tick.
        if r.prev_mode == Mode::Standing && r.mode == Mode::Standing && r.status.good_stand && r.status.ramp_done {
            stood = true;
            break;
        }
    }
    if !stood {
        return Err(setup("no good stand within 4 s".into()));
    }
    let enter = if case.during == Mode::Walking { Request::Start } else { Request::Pedipulate };
    lp.controller.submit(enter, RequestSource::Operator);
    for _ in 0..100 {
        let r = lp.tick(&mut robot, &mut walking, &mut pedi)?;
        if r.mode != case.during {
            let why = r.decision.refused.first().map(|(_, why)| why.to_string()).or(r.fault.map(|f| f.cause.to_string()));
            return Err(setup(format!("in {:?} instead of {:?} before the fault ({why:?})", r.mode, case.during)));
        }
    }
    // A frozen frame is first read in the injection tick; staleness counts from then.
    let frozen_since_s = lp.now_s();

    // Inject before the next tick.
    match case.injection {
        Injection::Sensor(f) => robot.inject(f),
        Injection::Action(f) => {
            let active = if case.during == Mode::Walking { &mut walking } else { &mut pedi };
            active.fault = Some(f);
        }
        Injection::OperatorKill => lp.controller.submit(Request::Kill, RequestSource::Operator),
    }
    let mut detect: Option<u64> = None;
    let mut reached: Option<u64> = None;
    let mut held = true;
    let mut last_mode = case.during;
    let mut injected_at: Option<u64> = None;
    for _ in 0..400 {
        let now = lp.now_s();
        let r = lp.tick(&mut robot, &mut walking, &mut pedi)?;
        injected_at.get_or_insert(r.tick);
        let active = if case.during == Mode::Walking { &walking } else { &pedi };
        let detected_now = match case.injection {
            Injection::Sensor(SensorFault::Freeze) => is_stale(now - frozen_since_s, SENSOR_STALE_AFTER_S),
            Injection::Action(ActionFault::Silent) => {
                active.last_good_s.is_some_and(|t| is_stale(now - t, ACTION_STALE_AFTER_S))
            }
            Injection::Action(_) => active.first_fault_s.is_some(),
            Injection::Sensor(_) | Injection::OperatorKill => true,
        };
        if detected_now && detect.is_none() {
            detect = Some(r.tick);
        }
        if r.mode == case.expected && reached.is_none() {
            reached = Some(r.tick);
        } else if reached.is_some() && r.mode != case.expected {
            held = false;
        }
        last_mode = r.mode;
        if detect.is_some_and(|d| r.tick >= d + HOLD_TICKS) {
            break;
        }
    }
    let inj = injected_at.unwrap_or_default();
    let ticks_to_safe = reached.zip(detect).map(|(r, d)| r as i64 - d as i64);
    let pass = last_mode == case.expected && held && ticks_to_safe.is_some_and(|t| (0..=1).contains(&t));
    Ok(CaseResult {
        case: case.name.to_string(),
        expected_mode: case.expected,
        reached_mode: last_mode,
        ticks_to_safe,
        ticks_from_injection: reached.map(|r| r - inj),
        cause: lp.controller.last_fault().map(|f| f.cause.to_string()),
        pass,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::kinematic::KinematicRobot;

    fn run(name: &str) -> CaseResult {
        let case = cases().into_iter().find(|c| c.name == name).expect("case exists");
        run_case(KinematicRobot::sitting(), &case).expect("setup succeeds")
    }

    #[test]
    fn there_are_enough_cases_and_stale_ones_say_so() {
        let all = cases();
        assert!(all.len() >= 8);
        for c in &all {
            let stale = matches!(c.injection, Injection::Sensor(SensorFault::Freeze) | Injection::Action(ActionFault::Silent));
            assert_eq!(stale, c.name.contains("stale"), "{}", c.name);
        }
    }

    #[test]
    fn action_nan_walking() {
        let r = run("action_nan_walking");
        assert!(r.pass, "{r:?}");
        assert_eq!(r.ticks_to_safe, Some(0));
    }

    #[test]
    fn action_inf_pedipulation() {
        assert!(run("action_inf_pedipulation").pass);
    }

    #[test]
    fn action_wrong_length() {
        assert!(run("action_wrong_length_walking").pass);
        assert!(run("action_wrong_length_pedipulation").pass);
    }

    #[test]
    fn action_stale_holds_the_last_action_for_100_ms() {
        for name in ["action_stale_walking", "action_stale_pedipulation"] {
            let r = run(name);
            assert!(r.pass, "{r:?}");
            // Silent from the next poll (0–3 ticks on), stale 21 ticks after the last action (4 before that poll).
            assert!((17..=20).contains(&r.ticks_from_injection.unwrap()), "{r:?}");
        }
    }

    #[test]
    fn sensor_stale() {
        for name in ["sensor_stale_walking", "sensor_stale_pedipulation"] {
            let r = run(name);
            assert!(r.pass, "{r:?}");
            assert_eq!(r.ticks_from_injection, Some(21), "{r:?}");
            assert!(r.cause.unwrap().contains("stale"));
        }
    }

    #[test]
    fn sensor_nan() {
        assert!(run("sensor_nan_walking").pass);
    }

    #[test]
    fn joint_limit_hard_violation_sits_down() {
        for name in ["joint_limit_hard_walking", "joint_limit_hard_pedipulation"] {
            let r = run(name);
            assert!(r.pass, "{r:?}");
            assert_eq!(r.ticks_to_safe, Some(0));
            assert!(r.cause.unwrap().contains("joint limit"));
        }
    }

    #[test]
    fn base_tilt() {
        assert!(run("base_tilt_walking").pass);
        assert!(run("base_tilt_pedipulation").pass);
    }

    #[test]
    fn policy_inference_error() {
        assert!(run("policy_inference_error_walking").pass);
        assert!(run("policy_inference_error_pedipulation").pass);
    }

    #[test]
    fn every_case_passes_on_the_mujoco_robot() {
        let scenario = crate::sim::Scenario::load("default").expect("default scenario");
        let results =
            run_all(|| crate::sim::SimRobot::flat_ideal(&scenario).expect("flat world builds")).expect("setup succeeds");
        assert!(results.len() >= 8);
        for r in results {
            assert!(r.pass, "{r:?}");
        }
    }

    #[test]
    fn operator_kill() {
        for name in ["operator_kill_walking", "operator_kill_pedipulation"] {
            let r = run(name);
            assert!(r.pass, "{r:?}");
            assert_eq!(r.ticks_to_safe, Some(0));
        }
    }
}
