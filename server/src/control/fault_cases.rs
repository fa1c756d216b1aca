//! Fault injection runs: stand up, stand, walk or pedipulate, inject one fault, and check what the
//! controller does where the fault acts (paper V "Sim-to-Real"; issue 6's fault table, issue 33
//! "faults checked where they act"; go2-facts.md §1.3). `felis faults` prints these results.
//!
//! Generic over `Robot`: sensor faults are injected by [`FaultInjector`], a wrapper that corrupts or
//! freezes the `LowState` a robot reports, and action faults by [`ScriptedPolicy`], a stand-in policy
//! that holds a default pose until told to misbehave. A case passes when
//! - the safe mode is reached 0 or 1 ticks after detection (0: the command of the detecting tick is
//!   already the safe one) and held for the 2 s that follow;
//! - the first command in the safe mode is that mode's ([`safe_command_problem`]): motors off for
//!   Killed; for Damping and EmergencySitting every motor on with the mode's gains, holding the pose
//!   last measured (never the policy's last targets), zero dq and τ;
//! - every command from the injection on is bounded (`lowcmd::is_bounded`);
//! - 2 s after detection the robot itself (the wrapped robot's state, not the corrupted view) is
//!   upright or safely down: base tilt at most [`MAX_TILT_AFTER_DEG`], joints finite.
//!
//! "Detection" is when the fault becomes observable by definition, computed here independently of
//! the supervisor: the injection tick for corrupt values and kills, the tick a bad action is first
//! polled for action faults, and the first tick more than 100 ms after the last fresh frame/action
//! for staleness.

use felis_shared::modes::{Mode, Request, RequestSource};

use super::actions::{ACTION_STALE_AFTER_S, is_stale};
pub use super::injection::{ActionFault, FaultInjector, ScriptedPolicy, SensorFault, StateField};
use super::control_loop::ControlLoop;
use super::lowcmd;
use super::supervisor::{SENSOR_STALE_AFTER_S, projected_gravity_z};
use crate::go2::{GAINS_DAMPING, GAINS_EMERGENCY_SIT, LOCOMOTION_DEFAULT_POS, NUM_JOINTS, PEDIPULATION_DEFAULT_POS, SIT_POS};
use crate::robot::{LowCmd, Robot, RobotError};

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
#[derive(Debug, Clone, PartialEq)]
pub struct FaultCase {
    /// Case name (staleness cases contain "stale").
    pub name: String,
    /// The mode the robot is in when the fault hits (Standing, Walking or Pedipulation).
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
    /// What is wrong with the first command in the safe mode (None: it is the safe mode's).
    pub command_problem: Option<String>,
    /// Ticks from the injection on whose command was not bounded.
    pub unbounded_commands: u64,
    /// Tilt of the robot's base 2 s after detection (the robot's own state, not the faulty view), °.
    pub tilt_after_deg: f64,
    /// Every check held: the safe mode within one tick and kept, its command, bounded commands, the
    /// robot upright or safely down after 2 s.
    pub pass: bool,
}

/// A run could not get to the injection point.
#[derive(Debug, thiserror::Error)]
pub enum FaultRunError {
    /// The robot did not reach the mode the fault is injected in.
    #[error("case {case}: setup failed: {why}")]
    Setup {
        /// Case name.
        case: String,
        /// What went wrong.
        why: String,
    },
    /// The robot backend failed.
    #[error(transparent)]
    Robot(#[from] RobotError),
}

/// Ticks observed after detection: 2 s.
const HOLD_TICKS: u64 = 400;
/// Ticks after injection within which a fault must have been detected.
const DETECT_WITHIN_TICKS: u64 = 200;
/// Largest base tilt 2 s after detection that counts as upright or safely down, °.
pub const MAX_TILT_AFTER_DEG: f64 = 30.0;

/// Tilt used by the tilt case: 70° of roll (projected gravity z ≈ −0.34).
fn roll_70() -> [f64; 4] {
    let h = 70f64.to_radians() / 2.0;
    [h.cos(), h.sin(), 0.0, 0.0]
}

/// The non-finite sensor cases: every `LowState` field in Standing, Walking and Pedipulation, read
/// as NaN, +∞ and −∞ in turn.
fn non_finite_cases() -> Vec<FaultCase> {
    let modes = [(Mode::Standing, "standing"), (Mode::Walking, "walking"), (Mode::Pedipulation, "pedipulation")];
    let values = [(f64::NAN, "nan"), (f64::INFINITY, "inf"), (f64::NEG_INFINITY, "neginf")];
    let mut out = Vec::new();
    for field in StateField::ALL {
        for (k, (during, mode_name)) in modes.into_iter().enumerate() {
            let (v, value_name) = values[k];
            out.push(FaultCase {
                name: format!("sensor_{}_{value_name}_{mode_name}", field.name()),
                during,
                injection: Injection::Sensor(SensorFault::NonFinite(field, v)),
                expected: Mode::Damping,
            });
        }
    }
    out
}

/// Every fault case (the list, for walking and for pedipulation where both apply, and the
/// non-finite sensor cases).
pub fn cases() -> Vec<FaultCase> {
    use ActionFault as A;
    use Injection as I;
    use Mode::{Damping as D, EmergencySitting as ES, Killed as K, Pedipulation as P, Walking as W};
    use SensorFault as S;
    let c = |name: &str, during, injection, expected| FaultCase { name: name.to_string(), during, injection, expected };
    let mut all = vec![
        c("action_nan_walking", W, I::Action(A::Nan), D),
        c("action_inf_pedipulation", P, I::Action(A::Inf), D),
        c("action_wrong_length_walking", W, I::Action(A::WrongLength(11)), D),
        c("action_wrong_length_pedipulation", P, I::Action(A::WrongLength(13)), D),
        c("action_stale_walking", W, I::Action(A::Silent), D),
        c("action_stale_pedipulation", P, I::Action(A::Silent), D),
        c("sensor_stale_walking", W, I::Sensor(S::Freeze), D),
        c("sensor_stale_pedipulation", P, I::Sensor(S::Freeze), D),
        c("joint_limit_hard_walking", W, I::Sensor(S::JointAt(1, -0.5)), ES),
        c("joint_limit_hard_pedipulation", P, I::Sensor(S::JointAt(4, 2.1)), ES),
        c("base_tilt_walking", W, I::Sensor(S::Orientation(roll_70())), D),
        c("base_tilt_pedipulation", P, I::Sensor(S::Orientation(roll_70())), D),
        c("policy_inference_error_walking", W, I::Action(A::InferenceError), D),
        c("policy_inference_error_pedipulation", P, I::Action(A::InferenceError), D),
        c("operator_kill_walking", W, I::OperatorKill, K),
        c("operator_kill_pedipulation", P, I::OperatorKill, K),
    ];
    all.extend(non_finite_cases());
    all
}

/// What is wrong with `cmd` as the first command of safe mode `mode`, `measured_q` being the pose
/// last measured (each joint's last finite reading, clamped to the mechanical range); None when it
/// is right. Killed: every motor off. Damping, EmergencySitting (whose ramp starts at the entry
/// pose): every motor on with the mode's gains, targets equal to `measured_q`, dq and τ zero.
pub fn safe_command_problem(mode: Mode, cmd: &LowCmd, measured_q: &[f64; NUM_JOINTS]) -> Option<String> {
    let gains = match mode {
        Mode::Killed => return (*cmd != LowCmd::off()).then(|| format!("Killed must switch every motor off: {cmd:?}")),
        Mode::Damping => GAINS_DAMPING,
        Mode::EmergencySitting => GAINS_EMERGENCY_SIT,
        other => return Some(format!("{other:?} is not a safe mode")),
    };
    let j = (0..NUM_JOINTS).find(|&j| !cmd.enabled[j] || cmd.kp[j] != gains.kp || cmd.kd[j] != gains.kd);
    if let Some(j) = j {
        return Some(format!(
            "{mode:?} gains expected on every motor, motor {j}: enabled {} kp {} kd {}",
            cmd.enabled[j], cmd.kp[j], cmd.kd[j]
        ));
    }
    if let Some(j) = (0..NUM_JOINTS).find(|&j| (cmd.q[j] - measured_q[j]).abs() > 1e-9) {
        return Some(format!("{mode:?} target of joint {j} is {} instead of the measured {}", cmd.q[j], measured_q[j]));
    }
    if cmd.dq.iter().chain(&cmd.tau).any(|v| *v != 0.0) {
        return Some(format!("{mode:?} must send zero dq and tau: {cmd:?}"));
    }
    None
}

/// Base tilt from vertical of an IMU quaternion, ° (180 for an unusable one).
fn tilt_deg(quat_wxyz: &[f64; 4]) -> f64 {
    let gz = projected_gravity_z(quat_wxyz);
    if gz.is_finite() { (-gz).clamp(-1.0, 1.0).acos().to_degrees() } else { 180.0 }
}

/// Runs every case, each on a fresh robot from `make_robot`.
pub fn run_all<R: Robot>(mut make_robot: impl FnMut() -> R) -> Result<Vec<CaseResult>, FaultRunError> {
    cases().iter().map(|case| run_case(make_robot(), case)).collect()
}

/// The loop of one case: robot, controller, scripted policies, and the pose last measured.
struct Rig<R> {
    robot: FaultInjector<R>,
    lp: ControlLoop,
    walking: ScriptedPolicy,
    pedi: ScriptedPolicy,
    /// Each joint's last finite reading, clamped to the mechanical range (what a safe mode holds).
    measured_q: [f64; NUM_JOINTS],
}

impl<R: Robot> Rig<R> {
    fn new(robot: R) -> Self {
        let robot = FaultInjector::new(robot);
        let lp = ControlLoop::simulated(&robot);
        let sit = lowcmd::clamp_to_range(&SIT_POS, &SIT_POS);
        Self {
            robot,
            lp,
            walking: ScriptedPolicy::holding(LOCOMOTION_DEFAULT_POS),
            pedi: ScriptedPolicy::holding(PEDIPULATION_DEFAULT_POS),
            measured_q: sit,
        }
    }

    fn tick(&mut self) -> Result<super::controller::TickReport, RobotError> {
        self.measured_q = lowcmd::clamp_to_range(&self.robot.low_state().q, &self.measured_q);
        self.lp.tick(&mut self.robot, &mut self.walking, &mut self.pedi)
    }

    fn active(&mut self, during: Mode) -> &mut ScriptedPolicy {
        if during == Mode::Pedipulation { &mut self.pedi } else { &mut self.walking }
    }
}

/// Runs one case on `robot`: stand, enter `case.during`, run 0.5 s, inject, observe 2 s.
pub fn run_case<R: Robot>(robot: R, case: &FaultCase) -> Result<CaseResult, FaultRunError> {
    let mut rig = Rig::new(robot);
    let setup = |why: String| FaultRunError::Setup { case: case.name.clone(), why };

    // Stand up and wait for a finished ramp and a good stand.
    rig.lp.controller.submit(Request::Stand, RequestSource::Operator);
    let mut stood = false;
    for _ in 0..800 {
        let r = rig.tick()?;
        // The status is the one the FSM saw, i.e. of the mode before this tick.
        if r.prev_mode == Mode::Standing && r.mode == Mode::Standing && r.status.good_stand && r.status.ramp_done {
            stood = true;
            break;
        }
    }
    if !stood {
        return Err(setup("no good stand within 4 s".into()));
    }
    match case.during {
        Mode::Standing => {}
        Mode::Walking => rig.lp.controller.submit(Request::Start, RequestSource::Operator),
        Mode::Pedipulation => rig.lp.controller.submit(Request::Pedipulate, RequestSource::Operator),
        other => return Err(setup(format!("faults are injected in Standing, Walking or Pedipulation, not {other:?}"))),
    }
    for _ in 0..100 {
        let r = rig.tick()?;
        if r.mode != case.during {
            let why = r.decision.refused.first().map(|(_, why)| why.to_string()).or(r.fault.map(|f| f.cause.to_string()));
            return Err(setup(format!("in {:?} instead of {:?} before the fault ({why:?})", r.mode, case.during)));
        }
    }
    // A frozen frame is first read in the injection tick; staleness counts from then.
    let frozen_since_s = rig.lp.now_s();

    // Inject before the next tick.
    match case.injection {
        Injection::Sensor(f) => rig.robot.inject(f),
        Injection::Action(f) => rig.active(case.during).fault = Some(f),
        Injection::OperatorKill => rig.lp.controller.submit(Request::Kill, RequestSource::Operator),
    }
    let mut detect: Option<u64> = None;
    let mut reached: Option<u64> = None;
    let mut command_problem = None;
    let mut unbounded_commands = 0;
    let mut held = true;
    let mut last_mode;
    let mut injected_at: Option<u64> = None;
    loop {
        let now = rig.lp.now_s();
        let r = rig.tick()?;
        let inj = *injected_at.get_or_insert(r.tick);
        let active = rig.active(case.during);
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
        if !lowcmd::is_bounded(&r.cmd) {
            unbounded_commands += 1;
        }
        if r.mode == case.expected && reached.is_none() {
            reached = Some(r.tick);
            command_problem = safe_command_problem(case.expected, &r.cmd, &rig.measured_q);
        } else if reached.is_some() && r.mode != case.expected {
            held = false;
        }
        last_mode = r.mode;
        let done = match detect {
            Some(d) => r.tick >= d + HOLD_TICKS,
            None => r.tick >= inj + DETECT_WITHIN_TICKS,
        };
        if done {
            break;
        }
    }
    let inj = injected_at.unwrap_or_default();
    let ticks_to_safe = reached.zip(detect).map(|(r, d)| r as i64 - d as i64);
    let truth = rig.robot.inner().low_state();
    let tilt_after_deg = tilt_deg(&truth.imu.quat_wxyz);
    let robot_ok = tilt_after_deg <= MAX_TILT_AFTER_DEG && truth.q.iter().all(|q| q.is_finite());
    let in_time = ticks_to_safe.is_some_and(|t| (0..=1).contains(&t));
    let pass = last_mode == case.expected
        && held
        && in_time
        && reached.is_some()
        && command_problem.is_none()
        && unbounded_commands == 0
        && robot_ok;
    Ok(CaseResult {
        case: case.name.clone(),
        expected_mode: case.expected,
        reached_mode: last_mode,
        ticks_to_safe,
        ticks_from_injection: reached.map(|r| r - inj),
        cause: rig.lp.controller.last_fault().map(|f| f.cause.to_string()),
        command_problem,
        unbounded_commands,
        tilt_after_deg,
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
    fn every_state_field_non_finite_damps_in_every_mode_within_the_tick() {
        let cases: Vec<FaultCase> = cases().into_iter().filter(|c| c.name.starts_with("sensor_") && !c.name.contains("stale")).collect();
        assert_eq!(cases.len(), 3 * StateField::ALL.len());
        for mode in [Mode::Standing, Mode::Walking, Mode::Pedipulation] {
            assert_eq!(cases.iter().filter(|c| c.during == mode).count(), StateField::ALL.len(), "{mode:?}");
        }
        for case in &cases {
            let r = run_case(KinematicRobot::sitting(), case).expect("setup succeeds");
            assert!(r.pass, "{r:?}");
            assert_eq!(r.ticks_to_safe, Some(0), "{r:?}");
            assert!(r.cause.as_deref().is_some_and(|c| c.contains("invalid")), "{r:?}");
        }
    }

    #[test]
    fn the_safe_command_check_refuses_stale_targets_wrong_gains_and_live_motors() {
        let measured = lowcmd::clamp_to_range(&SIT_POS, &SIT_POS);
        let entry = lowcmd::ModeEntry { time_s: 1.0, q: measured };
        for mode in [Mode::Damping, Mode::EmergencySitting, Mode::Killed] {
            let good = lowcmd::build(mode, &entry, 1.0, None);
            assert_eq!(safe_command_problem(mode, &good, &measured), None, "{mode:?}");
        }
        let stale = LowCmd::pd(LOCOMOTION_DEFAULT_POS, GAINS_DAMPING);
        assert!(safe_command_problem(Mode::Damping, &stale, &measured).is_some_and(|p| p.contains("target")));
        let stiff = LowCmd::pd(measured, crate::go2::GAINS_LOCO);
        assert!(safe_command_problem(Mode::Damping, &stiff, &measured).is_some_and(|p| p.contains("gains")));
        assert!(safe_command_problem(Mode::EmergencySitting, &LowCmd::pd(measured, GAINS_DAMPING), &measured).is_some());
        assert!(safe_command_problem(Mode::Killed, &LowCmd::pd(measured, GAINS_DAMPING), &measured).is_some());
        let mut pushing = LowCmd::pd(measured, GAINS_DAMPING);
        pushing.tau[3] = 1.0;
        assert!(safe_command_problem(Mode::Damping, &pushing, &measured).is_some_and(|p| p.contains("tau")));
        assert!(safe_command_problem(Mode::Walking, &stale, &measured).is_some());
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
        assert_eq!(results.len(), cases().len());
        for r in results {
            assert!(r.pass, "{r:?}");
            assert!(r.tilt_after_deg <= MAX_TILT_AFTER_DEG, "{r:?}");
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
