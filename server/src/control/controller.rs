//! One controller tick without I/O: sensor frame and requests in, mode and `LowCmd` out (paper V
//! "Sim-to-Real"; go2-facts.md §1.3 controller node). `control_loop` wraps it with a clock and a
//! `Robot`.
//!
//! Order inside a tick: sensor freshness → policies polled (every 4th tick, 50 Hz) → posture and
//! joint limits → [`Status`] → FSM on this tick's requests → supervisor override (faults, joint-limit
//! guard) → mode entry bookkeeping → command. A fault detected in a tick therefore shapes the command
//! sent in that same tick.

use felis_shared::modes::{Mode, Request, RequestSource};

use super::actions::{ActionSlot, ActionSource};
use super::fsm::{self, Decision, Status, Submitted};
use super::lowcmd::{self, ModeEntry};
use super::posture::{self, JointLimitGuard, LimitCheck};
use super::supervisor::{self, Fault, FaultCause, Supervisor};
use crate::go2::{NUM_JOINTS, POLICY_DECIMATION, SIT_POS};
use crate::robot::{LowCmd, LowState};

/// What one tick did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TickReport {
    /// Tick index, from 0.
    pub tick: u64,
    /// Controller time, s.
    pub now_s: f64,
    /// Mode after this tick (the one `cmd` belongs to).
    pub mode: Mode,
    /// Mode before this tick.
    pub prev_mode: Mode,
    /// The command to send.
    pub cmd: LowCmd,
    /// The FSM's decision on this tick's requests (before any fault override).
    pub decision: Decision,
    /// The status the FSM saw (of `prev_mode`: e.g. `ramp_done` is the previous mode's ramp).
    pub status: Status,
    /// The fault that switched the mode this tick, if any.
    pub fault: Option<Fault>,
    /// Pedipulation's push was triggered (F1) this tick.
    pub push: bool,
    /// Pedipulation was left this tick: cancel a running push.
    pub cancel_push: bool,
}

/// The controller state between ticks.
#[derive(Debug, Clone)]
pub struct Controller {
    mode: Mode,
    entry: ModeEntry,
    guard: JointLimitGuard,
    supervisor: Supervisor,
    walking: ActionSlot,
    pedipulation: ActionSlot,
    pending: Vec<Submitted>,
    autonomy_armed: bool,
    /// Stamp of the last new sensor frame and the controller time it arrived.
    last_frame: Option<(f64, f64)>,
    /// Last finite, clamped joint positions (the stand-in for a NaN reading).
    last_good_q: [f64; NUM_JOINTS],
    tick: u64,
}

impl Default for Controller {
    fn default() -> Self {
        Self::new()
    }
}

impl Controller {
    /// Idle, autonomy disarmed, no policy action yet.
    pub fn new() -> Self {
        let q = lowcmd::clamp_to_range(&SIT_POS, &SIT_POS);
        Self {
            mode: Mode::Idle,
            entry: ModeEntry { time_s: 0.0, q },
            guard: JointLimitGuard::default(),
            supervisor: Supervisor::default(),
            walking: ActionSlot::default(),
            pedipulation: ActionSlot::default(),
            pending: Vec::new(),
            autonomy_armed: false,
            last_frame: None,
            last_good_q: q,
            tick: 0,
        }
    }

    /// Current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The most recent fault (time, cause, modes), for the console.
    pub fn last_fault(&self) -> Option<&Fault> {
        self.supervisor.last_fault()
    }

    /// True while the joint-limit guard is latched.
    pub fn joint_guard_tripped(&self) -> bool {
        self.guard.tripped()
    }

    /// Queues a request for the next tick.
    pub fn submit(&mut self, request: Request, source: RequestSource) {
        self.pending.push(Submitted { request, source });
    }

    /// Arms or disarms autonomy; disarmed, autonomy requests are refused.
    pub fn set_autonomy_armed(&mut self, armed: bool) {
        if armed != self.autonomy_armed {
            tracing::info!(armed, "autonomy switch");
        }
        self.autonomy_armed = armed;
    }

    /// The locomotion policy's slot.
    pub fn walking_slot(&self) -> &ActionSlot {
        &self.walking
    }

    /// Runs one tick at controller time `now_s` on sensor frame `state`.
    pub fn step(
        &mut self,
        now_s: f64,
        state: &LowState,
        walking: &mut dyn ActionSource,
        pedipulation: &mut dyn ActionSource,
    ) -> TickReport {
        let tick = self.tick;
        self.tick += 1;
        let sensor_age = self.sensor_age(now_s, state);
        self.last_good_q = lowcmd::clamp_to_range(&state.q, &self.last_good_q);
        let q_now = self.last_good_q;

        if tick.is_multiple_of(POLICY_DECIMATION as u64) {
            self.walking.poll(walking, now_s, state);
            self.pedipulation.poll(pedipulation, now_s, state);
        }

        let limits = posture::check_joint_limits(&state.q, &state.dq);
        let condition = supervisor::sensor_condition(state, sensor_age);
        let status = Status {
            good_stand: posture::good_stand(&state.q),
            good_sit: posture::good_sit(&state.q),
            ramp_done: lowcmd::ramp_done(self.mode, now_s - self.entry.time_s),
            walking_ready: self.walking.usable(now_s).is_ok(),
            pedipulation_ready: self.pedipulation.usable(now_s).is_ok(),
            autonomy_armed: self.autonomy_armed,
            fault: condition.as_ref().map(|c| c.to_string()),
        };

        let requests = std::mem::take(&mut self.pending);
        let decision = fsm::next_mode(self.mode, &requests, &status);
        for (s, why) in &decision.refused {
            tracing::debug!(request = ?s.request, source = ?s.source, reason = %why, "request refused");
        }
        let mut mode = decision.mode;
        let mut fault = None;
        if let Some(a) = decision.applied.filter(|a| a.request == Request::Kill && self.mode != Mode::Killed) {
            fault = Some(Fault { time_s: now_s, cause: FaultCause::Kill(a.source), from: self.mode, to: Mode::Killed });
        }
        if let Some(cause) = self.override_for(mode, now_s, condition.as_ref(), &limits) {
            let to = cause.safe_mode();
            fault = Some(Fault { time_s: now_s, cause, from: mode, to });
            mode = to;
        }
        let forced = fault.as_ref().is_some_and(|f| !matches!(f.cause, FaultCause::Kill(_)));
        self.supervisor.observe_sensor(now_s, mode, condition.as_ref(), forced);
        if let Some(f) = &fault {
            self.supervisor.record(f.clone());
        }
        self.guard.maybe_reset(mode, &limits);

        let prev_mode = self.mode;
        if mode != prev_mode {
            tracing::info!(from = ?prev_mode, to = ?mode, "mode change");
            self.entry = ModeEntry { time_s: now_s, q: q_now };
            self.mode = mode;
        }
        let targets = match mode {
            Mode::Walking => self.walking.usable(now_s).ok(),
            Mode::Pedipulation => self.pedipulation.usable(now_s).ok(),
            _ => None,
        };
        let cmd = lowcmd::build(mode, &self.entry, now_s, targets.map(|t| &t[..]));
        TickReport {
            tick,
            now_s,
            mode,
            prev_mode,
            cmd,
            push: decision.push && mode == Mode::Pedipulation,
            cancel_push: prev_mode == Mode::Pedipulation && mode != Mode::Pedipulation,
            decision,
            status,
            fault,
        }
    }

    /// Time since the last new sensor frame (one whose stamp differs from the previous one).
    fn sensor_age(&mut self, now_s: f64, state: &LowState) -> f64 {
        let is_new = self.last_frame.is_none_or(|(stamp, _)| stamp != state.time_s);
        if is_new && state.time_s.is_finite() {
            self.last_frame = Some((state.time_s, now_s));
        }
        self.last_frame.map_or(f64::INFINITY, |(_, arrived)| now_s - arrived)
    }

    /// The fault overriding `mode` this tick, if any (the guard is updated on the way).
    fn override_for(
        &mut self,
        mode: Mode,
        now_s: f64,
        condition: Option<&FaultCause>,
        limits: &LimitCheck,
    ) -> Option<FaultCause> {
        let action = match mode {
            Mode::Walking => self.walking.usable(now_s).err(),
            Mode::Pedipulation => self.pedipulation.usable(now_s).err(),
            _ => None,
        };
        let joint = self.guard.check(mode, limits);
        supervisor::overriding_fault(mode, condition, action, joint)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::actions::{Action, ActionError, NoPolicy};
    use crate::control::injection::{ActionFault, ScriptedPolicy, StateField};
    use crate::control::fsm::Refusal;
    use crate::control::kinematic::KinematicRobot;
    use crate::go2::{GAINS_DAMPING, LOCOMOTION_DEFAULT_POS, PEDIPULATION_DEFAULT_POS, PHYSICS_DT, STAND_POS};
    use crate::robot::Robot;
    use proptest::prelude::*;

    /// A controller and a kinematic robot, stepped by hand on tick × 5 ms.
    struct Rig {
        c: Controller,
        robot: KinematicRobot,
        walking: ScriptedPolicy,
        pedi: ScriptedPolicy,
        tick: u64,
    }

    impl Rig {
        fn new() -> Self {
            Self {
                c: Controller::new(),
                robot: KinematicRobot::sitting(),
                walking: ScriptedPolicy::holding(LOCOMOTION_DEFAULT_POS),
                pedi: ScriptedPolicy::holding(PEDIPULATION_DEFAULT_POS),
                tick: 0,
            }
        }

        fn step(&mut self) -> TickReport {
            let now = self.tick as f64 * PHYSICS_DT;
            self.tick += 1;
            let r = self.c.step(now, self.robot.low_state(), &mut self.walking, &mut self.pedi);
            self.robot.send(&r.cmd).unwrap();
            self.robot.advance().unwrap();
            r
        }

        fn steps(&mut self, n: usize) -> TickReport {
            (0..n).map(|_| self.step()).last().unwrap()
        }

        fn op(&mut self, r: Request) -> TickReport {
            self.c.submit(r, RequestSource::Operator);
            self.step()
        }

        fn standing(&mut self) {
            assert_eq!(self.op(Request::Stand).mode, Mode::Standing);
            self.steps(360);
        }
    }

    #[test]
    fn starts_idle_with_motors_off() {
        let mut rig = Rig::new();
        let r = rig.step();
        assert_eq!(r.mode, Mode::Idle);
        assert_eq!(r.cmd, LowCmd::off());
    }

    #[test]
    fn stand_ramps_from_the_measured_pose() {
        let mut rig = Rig::new();
        let q0 = rig.robot.low_state().q;
        let r = rig.op(Request::Stand);
        assert_eq!(r.cmd.q, q0);
        let r = rig.steps(49); // t = 0.245 s: still holding
        assert_eq!(r.cmd.q, q0);
        assert!(!r.status.ramp_done);
        let r = rig.steps(302); // t = 1.755 s: at StandPos
        assert!(r.cmd.q.iter().zip(STAND_POS).all(|(q, s)| (q - s).abs() < 1e-9));
        let r = rig.step();
        assert!(r.status.ramp_done && r.status.good_stand);
    }

    #[test]
    fn sit_ends_in_idle_after_the_ramp() {
        let mut rig = Rig::new();
        rig.standing();
        assert_eq!(rig.op(Request::Sit).mode, Mode::Sitting);
        let r = rig.steps(340);
        assert_eq!(r.mode, Mode::Sitting, "the ramp is still running at 1.7 s");
        let r = rig.steps(20);
        assert_eq!(r.mode, Mode::Idle);
        assert_eq!(r.cmd, LowCmd::off());
    }

    #[test]
    fn walk_pedipulate_push_and_back() {
        let mut rig = Rig::new();
        rig.standing();
        let r = rig.op(Request::Start);
        assert_eq!(r.mode, Mode::Walking);
        assert_eq!(r.cmd.q, LOCOMOTION_DEFAULT_POS);
        let r = rig.op(Request::Pedipulate);
        assert_eq!(r.mode, Mode::Pedipulation);
        assert_eq!(r.cmd.q, PEDIPULATION_DEFAULT_POS);
        assert!(rig.op(Request::Push).push);
        let r = rig.op(Request::Start);
        assert_eq!(r.mode, Mode::Walking);
        assert!(r.cancel_push);
    }

    #[test]
    fn start_is_refused_without_a_policy() {
        let mut rig = Rig::new();
        rig.walking.fault = Some(ActionFault::Silent);
        rig.standing();
        let r = rig.op(Request::Start);
        assert_eq!(r.mode, Mode::Standing);
        assert_eq!(r.decision.refused[0].1, Refusal::PolicyNotReady(Mode::Walking));
    }

    #[test]
    fn damping_holds_the_pose_measured_at_entry() {
        let mut rig = Rig::new();
        rig.standing();
        let q = rig.robot.low_state().q;
        let r = rig.op(Request::SoftAbort);
        assert_eq!(r.mode, Mode::Damping);
        assert_eq!(r.cmd.q, q);
        assert_eq!(r.cmd.kp[0], GAINS_DAMPING.kp);
        assert_eq!(rig.steps(100).cmd.q, q);
    }

    #[test]
    fn killed_then_stand_again() {
        let mut rig = Rig::new();
        rig.standing();
        let r = rig.op(Request::Kill);
        assert_eq!(r.mode, Mode::Killed);
        assert_eq!(r.cmd, LowCmd::off());
        assert!(matches!(rig.c.last_fault().map(|f| &f.cause), Some(FaultCause::Kill(RequestSource::Operator))));
        assert_eq!(rig.op(Request::SoftAbort).mode, Mode::Killed);
        assert_eq!(rig.op(Request::Stand).mode, Mode::Standing);
    }

    #[test]
    fn autonomy_is_refused_when_disarmed_and_loses_to_the_operator() {
        let mut rig = Rig::new();
        rig.standing();
        rig.c.submit(Request::Start, RequestSource::Autonomy);
        let r = rig.step();
        assert_eq!(r.mode, Mode::Standing);
        assert_eq!(r.decision.refused[0].1, Refusal::AutonomyDisarmed);
        rig.c.set_autonomy_armed(true);
        rig.c.submit(Request::Start, RequestSource::Autonomy);
        rig.c.submit(Request::Sit, RequestSource::Operator);
        assert_eq!(rig.step().mode, Mode::Sitting);
        rig.steps(400);
        rig.c.submit(Request::Stand, RequestSource::Autonomy);
        assert_eq!(rig.step().mode, Mode::Standing);
    }

    #[test]
    fn a_stale_sensor_in_idle_is_recorded_but_switches_nothing() {
        let mut c = Controller::new();
        let state = KinematicRobot::sitting().low_state().clone();
        for i in 0..30 {
            let r = c.step(i as f64 * PHYSICS_DT, &state, &mut NoPolicy, &mut NoPolicy);
            assert_eq!(r.mode, Mode::Idle);
        }
        assert!(matches!(c.last_fault().map(|f| &f.cause), Some(FaultCause::SensorStale { .. })));
        c.submit(Request::Stand, RequestSource::Operator);
        let r = c.step(30.0 * PHYSICS_DT, &state, &mut NoPolicy, &mut NoPolicy);
        assert_eq!(r.mode, Mode::Idle);
        assert!(matches!(r.decision.refused[0].1, Refusal::FaultActive(_)));
    }

    #[test]
    fn joint_guard_resets_in_idle_after_an_emergency_sit() {
        let mut rig = Rig::new();
        rig.standing();
        rig.op(Request::Start);
        let mut bad = rig.robot.low_state().clone();
        bad.q[1] = -0.5;
        let now = rig.tick as f64 * PHYSICS_DT;
        let r = rig.c.step(now, &bad, &mut rig.walking, &mut rig.pedi);
        rig.tick += 1;
        assert_eq!(r.mode, Mode::EmergencySitting);
        assert!(rig.c.joint_guard_tripped());
        // Back to real sensors: sits, reaches Idle, and the guard resets there (all in the soft zone).
        let r = rig.steps(400);
        assert_eq!(r.mode, Mode::Idle);
        assert!(!rig.c.joint_guard_tripped());
    }

    /// What a property-test step feeds the controller.
    #[derive(Debug, Clone)]
    enum Sensor {
        Follow,
        Frozen,
        NonFinite(StateField, f64),
        JointAt(usize, f64),
        Quat([f64; 4]),
        NanQuat,
    }

    #[derive(Debug, Clone)]
    enum Answer {
        Good,
        Nan,
        Len(usize),
        Nothing,
        Error,
    }

    struct Feed(Answer);

    impl ActionSource for Feed {
        fn poll(&mut self, now_s: f64, _: &LowState) -> Result<Option<Action>, ActionError> {
            let mut t = STAND_POS.to_vec();
            match self.0 {
                Answer::Good => {}
                Answer::Nan => t[7] = f64::NAN,
                Answer::Len(n) => t.resize(n, 0.1),
                Answer::Nothing => return Ok(None),
                Answer::Error => return Err(ActionError::Inference("prop".into())),
            }
            Ok(Some(Action { time_s: now_s, targets: t }))
        }
    }

    fn sensor() -> impl Strategy<Value = Sensor> {
        prop_oneof![
            6 => Just(Sensor::Follow),
            1 => Just(Sensor::Frozen),
            1 => (prop::sample::select(StateField::ALL.to_vec()), prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]))
                .prop_map(|(f, v)| Sensor::NonFinite(f, v)),
            1 => (0..NUM_JOINTS, -5.0..5.0f64).prop_map(|(j, q)| Sensor::JointAt(j, q)),
            1 => prop::array::uniform4(-1.0..1.0f64).prop_map(Sensor::Quat),
            1 => Just(Sensor::NanQuat),
        ]
    }

    fn answer() -> impl Strategy<Value = Answer> {
        prop_oneof![
            6 => Just(Answer::Good),
            1 => Just(Answer::Nan),
            1 => (0usize..20).prop_map(Answer::Len),
            2 => Just(Answer::Nothing),
            1 => Just(Answer::Error),
        ]
    }

    fn request() -> impl Strategy<Value = (Request, RequestSource)> {
        let r = prop::sample::select(Request::BY_PRIORITY.to_vec());
        let s = prop::sample::select(vec![RequestSource::Operator, RequestSource::Autonomy]);
        (r, s)
    }

    fn tick_input() -> impl Strategy<Value = (Vec<(Request, RequestSource)>, Sensor, Answer, Answer, bool)> {
        (prop::collection::vec(request(), 0..3), sensor(), answer(), answer(), prop::bool::weighted(0.02))
    }

    fn assert_safe_reachable(c: &Controller, now: f64, state: &LowState) {
        let mut k = c.clone();
        k.submit(Request::Kill, RequestSource::Operator);
        assert_eq!(k.step(now, state, &mut NoPolicy, &mut NoPolicy).mode, Mode::Killed);
        if c.mode() != Mode::Killed {
            let mut a = c.clone();
            a.submit(Request::SoftAbort, RequestSource::Operator);
            assert_eq!(a.step(now, state, &mut NoPolicy, &mut NoPolicy).mode, Mode::Damping);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

        /// Random requests, sensors (NaN, frozen, out of range, tilted) and actions (NaN, wrong length,
        /// missing, failing): every command is finite and bounded, Kill always works, SoftAbort
        /// reaches Damping from anywhere but Killed.
        #[test]
        fn commands_stay_bounded_and_a_safe_mode_is_always_reachable(
            ticks in prop::collection::vec(tick_input(), 1..400)
        ) {
            let mut c = Controller::new();
            let mut robot = KinematicRobot::sitting();
            let mut last = robot.low_state().clone();
            for (i, (reqs, sensor, walk, pedi, toggle)) in ticks.into_iter().enumerate() {
                let now = i as f64 * PHYSICS_DT;
                if toggle {
                    let armed = !c.autonomy_armed;
                    c.set_autonomy_armed(armed);
                }
                let mut state = robot.low_state().clone();
                match sensor {
                    Sensor::Follow => {}
                    Sensor::Frozen => state = last.clone(),
                    Sensor::NonFinite(f, v) => f.set(&mut state, v),
                    Sensor::JointAt(j, q) => state.q[j] = q,
                    Sensor::Quat(q) => state.imu.quat_wxyz = q,
                    Sensor::NanQuat => state.imu.quat_wxyz[2] = f64::NAN,
                }
                if i % 10 == 0 {
                    assert_safe_reachable(&c, now, &state);
                }
                for (r, s) in reqs {
                    c.submit(r, s);
                }
                let r = c.step(now, &state, &mut Feed(walk), &mut Feed(pedi));
                prop_assert!(lowcmd::is_bounded(&r.cmd), "unbounded command in {:?}: {:?}", r.mode, r.cmd);
                if matches!(r.mode, Mode::Idle | Mode::Killed) {
                    prop_assert!(r.cmd.enabled.iter().all(|e| !e));
                }
                robot.send(&r.cmd).expect("a bounded command is accepted");
                robot.advance().expect("kinematic robot advances");
                last = state;
            }
            let now = 1000.0;
            assert_safe_reachable(&c, now, robot.low_state());
        }
    }
}
