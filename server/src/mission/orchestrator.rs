//! The mission orchestrator (paper IV "Testing", V "Sim-to-Real"): one whole trial on a robot
//! behind [`MissionRobot`] through the same pieces the real robot uses — the 200 Hz `ControlLoop`
//! with its FSM and supervisor, the perception + affordance pipeline on the LiDAR cloud, the
//! navigation policy (12.5 Hz) over the locomotion policy (50 Hz), then the pedipulation policy
//! (50 Hz) on the Algorithm-2 spline.
//!
//! Each tick: the controller tick, the sim-only measures, the LiDAR, the controller's verdicts, the
//! phase's activities (perception, the route, the foot target), then [`transition::next`] decides
//! and [`Mission::apply`] carries it out. The mission drives the FSM only through autonomy requests
//! (Stand, Start, Pedipulate, Push), so every refusal and supervisor fault of the controller applies
//! to it. The three steps the real robot takes only on an operator's press wait for
//! [`Mission::confirm`], or go at once with `auto_confirm`.
//!
//! Policies read the robot's [`BaseState`] (the simulator's truth stands in for the estimate, as in
//! training). What only a simulation has — contact forces on the rock, falls by contact, the rock's
//! position, teleporting — is read through [`MissionRobot::sim`] and is absent on a real robot.
//! [`Mission::record_to`] records the trial through `mission::record`, a side channel.

use nalgebra::{Point3, Vector3};

use super::approach::{self, Waypoint};
use super::config::{MissionConfig, PushFrame};
use super::metrics::{self, Targets, TraceSample};
use super::phase::{Confirmation, Failure, Phase, PhaseLog};
use super::policies::{InjectedFault, NavigationMode, Policies, Prepared};
use super::record::MissionTap;
use super::report::{FailureReport, Goal, MissionReport};
use super::target;
use super::transition::{self, Perceived, Stop, Tick, Transition};
use crate::affordance::pipeline::{self, PipelineRun};
use crate::affordance::spline::{self, PushSpline};
use crate::affordance::{Plan, RobotPose, Strategy};
use crate::control::actions::{Action, ActionError};
use crate::control::control_loop::ControlLoop;
use crate::control::controller::{Controller, TickReport};
use crate::go2::{self, POLICY_DECIMATION};
use crate::policy::driver::{LocomotionDriver, PedipulationDriver};
use crate::policy::foot_target::{self, CommandPose, FootTargetInput, COMMAND_BOX, IDENTITY_QUAT};
use crate::policy::navigation;
use crate::record::samples::PerceptionSnapshot;
use crate::robot::{BaseState, MissionRobot};
use crate::sim::lidar::LidarScan;
use crate::sim::scenario::wrap_angle;
use crate::sim::{Scenario, SimRobot};
use felis_shared::modes::{Mode, Request, RequestSource};

/// Errors that stop a mission before it starts.
#[derive(Debug, thiserror::Error)]
pub enum MissionError {
    /// The world could not be built.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// A setting is unusable.
    #[error(transparent)]
    Config(#[from] super::config::MissionConfigError),
}

/// The LiDAR and the pipeline's runs.
struct Perception {
    scan: Option<LidarScan>,
    lidar_every: u64,
    last_s: f64,
    runs: usize,
    replans: usize,
    last_run: Option<PipelineRun>,
}

/// The plan adopted and the way to its goal.
#[derive(Default)]
struct Route {
    plan: Option<Plan>,
    p_goal_w: Option<[f64; 3]>,
    goal_yaw_w: f64,
    goal: Option<Goal>,
    slope_rad: Option<f64>,
    /// Intermediate navigation goals still ahead of the base-pose goal (`mission::approach`), and
    /// how many the last planned route had.
    waypoints: Vec<Waypoint>,
    planned: usize,
    /// Since when the base has been within the reach thresholds while navigating (docking since).
    reached_since_s: Option<f64>,
    /// When navigation first reported the goal reached, sim s.
    nav_arrival_s: Option<f64>,
    /// The docking command is steering the base back to the goal while the mission waits for
    /// Pedipulate (`update_goal_hold`).
    correcting: bool,
    vel_cmd: [f64; 3],
}

/// The push: contact point, Algorithm 2's spline re-anchored at the base, the foot target.
#[derive(Default)]
struct Push {
    contact_w: Option<Point3<f64>>,
    push_z_m: f64,
    push_point_c: Option<[f64; 3]>,
    spline: Option<PushSpline>,
    /// The front-right foot where Pedipulate began (command frame), the start of `home_ramp_s`.
    foot_at_entry_c: Option<[f64; 3]>,
    waypoints_c: Option<[[f64; 3]; 4]>,
    t_push_s: f64,
    /// Base position, heading and ground height under the base at the trigger (the spline's frame).
    anchor: Option<CommandPose>,
    foot: FootTargetInput,
}

/// The operator's confirmations: the one awaited since when, and one given ahead of time.
#[derive(Default)]
struct Gate {
    awaiting: Option<(Confirmation, f64)>,
    confirmed: Option<Confirmation>,
}

/// The policies' drivers between their steps.
#[derive(Default)]
struct Drivers {
    walk_src: Prepared,
    pedi_src: Prepared,
    walker: LocomotionDriver,
    pedipulator: PedipulationDriver,
}

/// Sim-only measures: forces on the rock and where the body first touched it.
#[derive(Default)]
struct SimMeasures {
    /// The FR-leg/rock force after the last control tick, and the largest since the last trace
    /// sample, N; the largest FR foot-sensor reading and FR-foot/rock force since then, N.
    fr_rock_n: f64,
    fr_rock_peak_n: f64,
    fr_foot_sensor_peak_n: f64,
    fr_foot_rock_peak_n: f64,
    /// The phase in which the trunk or a thigh first touched the rock (not a fall).
    body_on_rock_in: Option<Phase>,
}

/// A running mission.
pub struct Mission {
    cfg: MissionConfig,
    policies: Policies,
    nav_mode: NavigationMode,
    scenario_name: String,
    seed: u64,
    robot: Box<dyn MissionRobot>,
    ctl: ControlLoop,
    tick: u64,
    phase: Phase,
    phase_start_s: f64,
    log: PhaseLog,
    requested: Option<Request>,
    stood_since_s: Option<f64>,
    perception: Perception,
    route: Route,
    push: Push,
    gate: Gate,
    drivers: Drivers,
    measures: SimMeasures,
    injected: Option<InjectedFault>,
    trace: Vec<TraceSample>,
    failure: Option<(Phase, Failure)>,
    wind_down: u32,
    rec: Option<MissionTap>,
    last_report: Option<TickReport>,
    remote: super::remote::RemoteOperator,
}

/// Ticks run after a failure so the safe request is applied.
const WIND_DOWN_TICKS: u32 = 4;

fn seconds(ticks: u64) -> f64 {
    ticks as f64 * go2::PHYSICS_DT
}

impl Mission {
    /// A mission in the simulated world of `scenario` drawn with `seed`.
    pub fn new(scenario: &Scenario, scenario_name: &str, seed: u64, cfg: MissionConfig, policies: Policies, nav_mode: NavigationMode) -> Result<Self, MissionError> {
        cfg.validate()?;
        let robot = SimRobot::from_scenario(scenario, seed)?;
        Ok(Self::on(Box::new(robot), scenario_name, seed, cfg, policies, nav_mode))
    }

    /// A mission in the simulated world of `scenario` drawn with `seed`, the policies and the
    /// mission reading the base state `state` names: the simulator's truth, or the estimate of
    /// paper V's estimator (`estimation::Estimated`, configured by `estimator`).
    #[allow(clippy::too_many_arguments)]
    pub fn with_state(scenario: &Scenario, scenario_name: &str, seed: u64, cfg: MissionConfig, policies: Policies, nav_mode: NavigationMode, state: crate::estimation::StateSource, estimator: &crate::estimation::EstimatorConfig) -> Result<Self, MissionError> {
        cfg.validate()?;
        let robot = SimRobot::from_scenario(scenario, seed)?;
        Ok(Self::on(crate::estimation::mission_robot(robot, state, estimator), scenario_name, seed, cfg, policies, nav_mode))
    }

    /// A mission on `robot` (`scenario_name` and `seed` name the world in the report).
    pub fn on(robot: Box<dyn MissionRobot>, scenario_name: &str, seed: u64, cfg: MissionConfig, policies: Policies, nav_mode: NavigationMode) -> Self {
        let mut ctl = ControlLoop::simulated(&*robot);
        ctl.controller.set_autonomy_armed(true);
        let lidar_every = (robot.lidar_period_s() / go2::PHYSICS_DT).round().max(1.0) as u64;
        let mut m = Self {
            cfg,
            policies,
            nav_mode,
            scenario_name: scenario_name.to_string(),
            seed,
            robot,
            ctl,
            tick: 0,
            phase: Phase::Perceive,
            phase_start_s: 0.0,
            log: PhaseLog::default(),
            requested: None,
            stood_since_s: None,
            perception: Perception { scan: None, lidar_every, last_s: f64::NEG_INFINITY, runs: 0, replans: 0, last_run: None },
            route: Route::default(),
            push: Push::default(),
            gate: Gate::default(),
            drivers: Drivers::default(),
            measures: SimMeasures::default(),
            injected: None,
            trace: Vec::new(),
            failure: None,
            wind_down: 0,
            rec: None,
            last_report: None,
            remote: Default::default(),
        };
        m.log.enter(Phase::Perceive, 0.0);
        m.request(Request::Stand);
        m
    }

    /// The phase now.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The confirmation the mission waits for, if any.
    pub fn awaiting(&self) -> Option<Confirmation> {
        self.gate.awaiting.map(|(c, _)| c)
    }

    /// Gives a confirmation (the console's button); one not awaited now is kept for when it is.
    pub fn confirm(&mut self, c: Confirmation) {
        self.gate.confirmed = Some(c);
    }

    /// The operator stops the mission: SoftAbort (Damping).
    pub fn abort(&mut self, why: &str) {
        if !self.phase.is_terminal() {
            self.request(Request::SoftAbort);
            self.fail(Failure::Aborted { reason: why.to_string() });
        }
    }

    /// The mission stops with the robot standing (the operator link was lost, `felis serve`'s
    /// deadman): a walk or a push ends in Standing instead of the abort's Damping.
    pub fn stop_standing(&mut self, why: &str) {
        if !self.phase.is_terminal() {
            self.fail_with(Failure::Aborted { reason: why.to_string() }, Stop::Stand);
        }
    }

    /// Records the rest of the trial into `handle` (from now: call it before the first tick to
    /// record the whole trial). The current phase is recorded at once.
    pub fn record_to(&mut self, handle: crate::record::RecordHandle) {
        self.attach(MissionTap::new(handle));
    }

    /// As `record_to`, but without the per-tick robot state, which the caller records (`felis
    /// serve`'s session recorder): the clouds the mission takes, its perception runs, phases and
    /// every policy's observation and action.
    pub fn record_events_to(&mut self, handle: crate::record::RecordHandle) {
        self.attach(MissionTap::events_only(handle));
    }

    /// Whether a recorder is attached.
    pub fn is_recording(&self) -> bool {
        self.rec.is_some()
    }

    fn attach(&mut self, mut tap: MissionTap) {
        tap.phase(self.now_s(), self.phase, String::new());
        self.rec = Some(tap);
    }

    /// The trial's index row so far (final once finished): the report's columns, the pose reached,
    /// the contact point the spline was built from, the last perceived object (when recorded).
    pub fn trial_metrics(&self) -> crate::record::TrialMetrics {
        let contact = self.push.contact_w.map(|c| [c.x, c.y, c.z]);
        let object = self.rec.as_ref().and_then(MissionTap::object);
        super::record::trial_metrics(&self.report(), metrics::arrival_sample(&self.trace), object, contact)
    }

    /// Injects a fault (tests).
    pub fn inject(&mut self, fault: InjectedFault) {
        self.injected = Some(fault);
    }

    /// Controller mode now.
    pub fn mode(&self) -> Mode {
        self.ctl.controller.mode()
    }

    /// Mission time, s.
    pub fn now_s(&self) -> f64 {
        seconds(self.tick)
    }

    /// The robot.
    pub fn robot(&self) -> &dyn MissionRobot {
        &*self.robot
    }

    /// The simulator behind the robot (truth for rendering and tests); `None` on a real robot.
    pub fn sim(&self) -> Option<&SimRobot> {
        self.robot.sim()
    }

    /// The recorded trace.
    pub fn trace(&self) -> &[TraceSample] {
        &self.trace
    }

    /// An operator's request (the console's mode buttons while a mission runs), judged by the
    /// same FSM checks; one the FSM applies ends the mission (`check_controller`).
    pub fn operator_request(&mut self, r: Request) {
        self.ctl.controller.submit(r, RequestSource::Operator);
    }

    /// The rock's force on the front-right lower leg after the last tick, N (sim-only; 0 on a
    /// real robot).
    pub fn fr_rock_force_n(&self) -> f64 {
        self.measures.fr_rock_n
    }

    /// The controller's report of the last tick (`None` before the first).
    pub fn last_report(&self) -> Option<&TickReport> {
        self.last_report.as_ref()
    }

    /// The controller (mode, last fault).
    pub fn controller(&self) -> &Controller {
        &self.ctl.controller
    }

    /// The latest perception run and the number of runs so far.
    pub fn last_perception(&self) -> (Option<&PipelineRun>, usize) {
        (self.perception.last_run.as_ref(), self.perception.runs)
    }

    /// The mission's settings.
    pub fn config(&self) -> &MissionConfig {
        &self.cfg
    }

    /// The plan the mission follows (Algorithm 1's goal, the contact points, Algorithm 2's spline).
    pub fn plan(&self) -> Option<&Plan> {
        self.route.plan.as_ref()
    }

    /// Why the mission failed, when it did.
    pub fn failure(&self) -> Option<&Failure> {
        self.failure.as_ref().map(|(_, f)| f)
    }

    /// The FR-foot target commanded now, world frame (pedipulation phases only).
    pub fn foot_target_w(&self) -> Option<[f64; 3]> {
        if !matches!(self.phase, Phase::Pedipulate | Phase::Push | Phase::ReturnHome) {
            return None;
        }
        let s = self.robot.base_state();
        Some(foot_target::command_to_world(&self.push.foot.command(self.now_s()).0, &s.p_base_w, s.yaw_rad, s.ground_z_m))
    }

    /// The robot and the controller, for the caller to go on with after the mission.
    pub fn into_parts(self) -> (Box<dyn MissionRobot>, Controller) {
        (self.robot, self.ctl.controller)
    }

    /// True once the mission ended and its safe request has been applied.
    pub fn finished(&self) -> bool {
        self.phase.is_terminal() && (self.phase == Phase::Done || self.wind_down >= WIND_DOWN_TICKS)
    }

    /// Runs until finished (or the overall time limit).
    pub fn run(&mut self) -> MissionReport {
        while !self.finished() {
            self.tick();
        }
        self.report()
    }

    fn request(&mut self, r: Request) {
        self.ctl.controller.submit(r, RequestSource::Autonomy);
        self.requested = Some(r);
    }

    fn fail(&mut self, f: Failure) {
        if self.phase.is_terminal() {
            return;
        }
        tracing::warn!(phase = ?self.phase, reason = %f, "mission failed");
        self.failure = Some((self.phase, f));
        self.enter(Phase::Failed);
    }

    /// Fails and brings the robot to rest as `stop` says.
    fn fail_with(&mut self, f: Failure, stop: Stop) {
        match stop {
            Stop::None => {}
            Stop::PolicyDriven if self.mode().is_policy_driven() => self.request(Request::SoftAbort),
            Stop::PolicyDriven => {}
            Stop::Stand => self.request(Request::Stand),
        }
        self.fail(f);
    }

    fn enter(&mut self, p: Phase) {
        let now = self.now_s();
        tracing::info!(from = ?self.phase, to = ?p, t = now, "mission phase");
        if let Some(rec) = &mut self.rec {
            let detail = match (p, &self.failure, &self.route.goal) {
                (Phase::Failed, Some((_, f)), _) => f.to_string(),
                (Phase::PlanBase, _, Some(g)) => format!("goal x {:.3} m, y {:.3} m, yaw {:.1}°, {:.2} m away", g.x_m, g.y_m, g.yaw_deg, g.distance_m),
                _ => String::new(),
            };
            rec.phase(now, p, detail);
        }
        self.phase = p;
        self.phase_start_s = now;
        self.log.enter(p, now);
    }

    fn in_phase_s(&self) -> f64 {
        self.now_s() - self.phase_start_s
    }

    /// The front-right foot in the command frame of the base pose now.
    fn fr_foot_c(s: &BaseState) -> [f64; 3] {
        foot_target::world_to_command(&s.p_feet_w[go2::FR_FOOT], &s.p_base_w, s.yaw_rad, s.ground_z_m)
    }

    /// One 5 ms control tick.
    pub fn tick(&mut self) {
        if self.finished() {
            return;
        }
        self.operate_remote();
        let now = self.now_s();
        if self.tick.is_multiple_of(POLICY_DECIMATION as u64) {
            self.prepare_actions(now);
        }
        let report = match self.ctl.tick(&mut *self.robot, &mut self.drivers.walk_src, &mut self.drivers.pedi_src) {
            Ok(r) => r,
            Err(e) => {
                self.fail(Failure::Simulation { reason: e.to_string() });
                self.wind_down = WIND_DOWN_TICKS;
                return;
            }
        };
        self.tick += 1;
        self.measure();
        if let Some(rec) = &mut self.rec
            && let Some(sim) = self.robot.sim()
        {
            rec.tick(&sim.truth(), &report, self.ctl.controller.last_fault());
            if let Some(d) = self.robot.estimation() {
                rec.estimate(&self.robot.base_state(), &d);
            }
        }
        self.last_report = Some(report.clone());
        if self.phase.is_terminal() {
            self.wind_down += 1;
            self.log.touch(self.now_s());
            return;
        }
        let scanning = matches!(self.phase, Phase::Perceive | Phase::PlanBase | Phase::Navigate | Phase::Settle);
        if scanning && self.tick.is_multiple_of(self.perception.lidar_every) {
            let scan = self.robot.lidar_scan();
            if let Some(rec) = &mut self.rec {
                rec.lidar(&scan);
            }
            self.perception.scan = Some(scan);
        }
        self.check_controller(&report);
        if !self.phase.is_terminal() {
            self.advance(&report);
        }
        if self.tick.is_multiple_of(POLICY_DECIMATION as u64) {
            self.record();
        }
        if !self.phase.is_terminal() && self.now_s() >= self.cfg.max_mission_s {
            let limit = self.cfg.max_mission_s;
            self.fail_with(Failure::TimeLimit { limit_s: limit }, Stop::PolicyDriven);
        }
        self.log.touch(self.now_s());
    }

    /// The robot's own remote, if it has one, confirms steps and requests modes as the console's
    /// buttons do (`mission::remote`).
    fn operate_remote(&mut self) {
        let Some(remote) = self.robot.remote() else { return };
        for r in self.remote.presses(&remote) {
            tracing::info!(request = ?r, "wireless controller");
            match super::remote::confirmation_of(r) {
                Some(c) => self.confirm(c),
                None => self.operator_request(r),
            }
        }
    }

    /// The forces on the rock after this tick (sim-only), the FR foot sensor's peak (any robot).
    fn measure(&mut self) {
        let Some(sim) = self.robot.sim() else {
            // A real robot: the FR foot's force sensor as its LowState reads it, every tick, so
            // the touch's peak is not only the policy steps' samples of it.
            let f = self.robot.low_state().foot_force[go2::FR_FOOT];
            self.measures.fr_foot_sensor_peak_n = self.measures.fr_foot_sensor_peak_n.max(f);
            return;
        };
        let contacts = sim.world().contact_forces();
        let m = &mut self.measures;
        m.fr_rock_n = contacts.fr_rock_n();
        m.fr_rock_peak_n = m.fr_rock_peak_n.max(m.fr_rock_n);
        m.fr_foot_sensor_peak_n = m.fr_foot_sensor_peak_n.max(contacts.fr_foot_sensor_n());
        m.fr_foot_rock_peak_n = m.fr_foot_rock_peak_n.max(contacts.fr_foot_rock_n());
    }

    /// Faults, refusals and falls seen in this tick's report.
    fn check_controller(&mut self, r: &TickReport) {
        if let Some(f) = &r.fault
            && matches!(f.to, Mode::Damping | Mode::EmergencySitting | Mode::Killed)
        {
            let failure = match f.cause {
                crate::control::supervisor::FaultCause::Kill(_) => Failure::Aborted { reason: f.cause.to_string() },
                _ => Failure::Fault { phase: self.phase, cause: f.cause.to_string(), mode: f.to.label().to_string() },
            };
            self.fail(failure);
            return;
        }
        if let Some(req) = self.requested {
            if let Some((_, why)) = r.decision.refused.iter().find(|(s, _)| s.request == req && s.source == RequestSource::Autonomy) {
                self.requested = None;
                self.fail_with(Failure::Refused { request: format!("{req:?}"), reason: why.to_string() }, Stop::PolicyDriven);
                return;
            }
            if r.decision.applied.is_some_and(|a| a.request == req) {
                self.requested = None;
            }
        }
        // An operator request that takes the robot out of the mission's mode ends the mission.
        if let Some(a) = r.decision.applied.filter(|a| a.source == RequestSource::Operator) {
            self.fail(Failure::Aborted { reason: format!("operator requested {:?}", a.request) });
            return;
        }
        let moving = matches!(self.phase, Phase::Navigate | Phase::Settle | Phase::Pedipulate | Phase::Push | Phase::ReturnHome);
        if moving && self.tick.is_multiple_of(POLICY_DECIMATION as u64) {
            self.check_fall();
        }
    }

    /// Sim-only: a fall by the training's rules ends the mission; the trunk or a thigh touching
    /// the rock does not (the robot stands, and the real robot's controller would go on). On the
    /// real robot the supervisor's posture monitor catches falls.
    fn check_fall(&mut self) {
        let Some(sim) = self.robot.sim() else { return };
        let t = sim.truth();
        if t.body_on_rock && self.measures.body_on_rock_in.is_none() {
            self.measures.body_on_rock_in = Some(self.phase);
            tracing::info!(phase = ?self.phase, "the trunk or a thigh touched the rock");
        }
        if let Some(why) = crate::sim::fall::fall_reason(sim.world(), &t) {
            let phase = self.phase;
            self.fail_with(Failure::Fell { phase, why }, Stop::PolicyDriven);
        }
    }
}

mod steps;
