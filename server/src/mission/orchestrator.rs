//! The mission orchestrator (paper IV "Testing", V "Sim-to-Real"): one whole trial on the simulated
//! Go2 through the same pieces the real robot uses — `SimRobot` behind the `Robot` trait, the
//! 200 Hz `ControlLoop` with its FSM and supervisor, the perception + affordance pipeline on the
//! LiDAR cloud, the navigation policy (12.5 Hz) over the locomotion policy (50 Hz), then the
//! pedipulation policy (50 Hz) on the Algorithm-2 spline.
//!
//! Perceive → PlanBase → Navigate → Settle → Pedipulate → Push → ReturnHome → Done, or Failed with a
//! [`Failure`]. The mission drives the FSM only through autonomy requests (Stand, Start, Pedipulate,
//! Push), so every refusal and every supervisor fault of the controller applies to it; a fault
//! ends the mission in the safe mode the supervisor chose, a fall or a timeout while walking ends it
//! with a SoftAbort (Damping) or a Stand. The three steps the real robot takes only on an operator's
//! press (arm navigation, enter pedipulation, trigger the push) wait for [`Mission::confirm`], or go
//! at once with `auto_confirm`.
//!
//! Policies are ONNX actors through [`Actor`], so a missing or untrained file makes the mission fail
//! with the loader's reason at the step that needs it, never earlier and never silently; tests plug
//! scripted actors in. Policy observations come from ground truth (the estimator's stand-in, as in
//! training). [`NavigationMode::Teleport`] replaces walking by placing the base at the goal, for
//! experiments that isolate the push from navigation (the report says so).
//!
//! [`Mission::record_to`] records the trial (issue 9) through `mission::record`: a side channel
//! that never feeds back into the mission.

use std::sync::Arc;

use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};
use serde::Serialize;

use super::approach::{self, Waypoint};
use super::config::{MissionConfig, PushFrame};
use super::record::MissionTap;
use super::metrics::{self, TableRow, Targets, TraceSample};
use super::phase::{Confirmation, Failure, Phase, PhaseLog};
use crate::affordance::pipeline::{self, PipelineRun};
use crate::affordance::spline::{self, PushSpline};
use crate::affordance::{Plan, RobotPose};
use crate::control::actions::{Action, ActionError, ActionSource};
use crate::control::control_loop::ControlLoop;
use crate::control::controller::TickReport;
use crate::go2::{self, NUM_JOINTS, POLICY_DECIMATION};
use crate::policy::action;
use crate::policy::foot_target::{self, FootTargetInput, COMMAND_BOX, IDENTITY_QUAT};
use crate::policy::observation;
use crate::policy::onnx::OnnxPolicy;
use crate::record::samples::PerceptionSnapshot;
use crate::robot::LowState;
use crate::sim::lidar::LidarScan;
use crate::sim::scenario::wrap_angle;
use crate::sim::{Scenario, SimRobot, Truth};
use crate::policy::driver::Walker;
use crate::policy::navigation;
use felis_shared::modes::{Mode, Request, RequestSource};

/// A policy: observation in, raw action out.
pub trait Actor: Send + Sync {
    /// Runs the policy on one observation.
    fn act(&self, obs: &[f32]) -> Result<Vec<f32>, String>;
}

impl Actor for OnnxPolicy {
    fn act(&self, obs: &[f32]) -> Result<Vec<f32>, String> {
        self.run(obs).map_err(|e| e.to_string())
    }
}

/// A policy, or why there is none.
pub type Slot = Result<Arc<dyn Actor>, String>;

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
            OnnxPolicy::load(path, obs, act).map(|p| Arc::new(p) as Arc<dyn Actor>).map_err(|e| e.to_string())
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
            Err(e) => e.clone(),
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
struct Prepared(Option<Result<Action, ActionError>>);

impl ActionSource for Prepared {
    fn poll(&mut self, _now_s: f64, _state: &LowState) -> Result<Option<Action>, ActionError> {
        self.0.take().transpose()
    }
}

/// The goal the base is sent to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Goal {
    /// World x, m.
    pub x_m: f64,
    /// World y, m.
    pub y_m: f64,
    /// World yaw, degrees.
    pub yaw_deg: f64,
    /// Distance from the base when planned, m.
    pub distance_m: f64,
}

/// One trial's outcome: Table III's columns and how the mission went.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionReport {
    /// Scenario name.
    pub scenario: String,
    /// World seed.
    pub seed: u64,
    /// Contact strategy.
    pub strategy: crate::affordance::Strategy,
    /// The mission preset the settings started from (`mission::preset`).
    pub preset: super::preset::Preset,
    /// Confirmations automatic.
    pub auto: bool,
    /// How the base reached the goal.
    pub navigation: NavigationMode,
    /// Terrain slope at the object as perceived, degrees.
    pub slope_deg: Option<f64>,
    /// The world's slope, degrees (sim truth).
    pub slope_true_deg: f64,
    /// Table III's trace columns.
    #[serde(flatten)]
    pub table: TableRow,
    /// The phases with their start and duration, sim s.
    pub phases: Vec<super::phase::PhaseRecord>,
    /// Null, or why the trial stopped.
    pub failure: Option<FailureReport>,
    /// Controller mode at the end (go2_rl_ws label).
    pub final_mode: String,
    /// Sim time at the end, s.
    pub sim_s: f64,
    /// The base-pose goal.
    pub goal: Option<Goal>,
    /// The push point given to the spline (clamped), command frame, m.
    pub push_point_c: Option<[f64; 3]>,
    /// Perception runs.
    pub perceptions: usize,
    /// Goal changes after re-perceiving.
    pub replans: usize,
    /// The phase in which the trunk, a hip or a thigh first touched the rock (no fall: the robot
    /// stood on; `None` when it never did).
    pub body_on_rock_in: Option<Phase>,
    /// The rock as simulated (mass, size, friction, the force that slides it); `None` without one.
    pub rock: Option<metrics::RockFacts>,
    /// Intermediate navigation goals of the last route planned (`mission::approach`).
    pub route_waypoints: usize,
    /// Policy status ("ok" or the reason).
    pub policies: std::collections::BTreeMap<String, String>,
}

/// Why and where.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureReport {
    /// Phase it failed in.
    pub phase: Phase,
    /// One line.
    pub reason: String,
    /// The failure, machine-readable.
    pub detail: Failure,
}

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

/// Objects in view: the clusters, counting those whose centroid lies within `same_object_within_m`
/// of the target's as part of it (DBSCAN splits a sparsely hit rock into fragments; seen on the
/// simulator's LiDAR, e.g. scenario `flat` seed 4: 31 + 10 points of one rock).
pub fn objects_in_view(run: &PipelineRun, same_object_within_m: f64) -> usize {
    let clusters = &run.perception.clusters;
    let Some(target) = run.perception.target_cluster() else { return clusters.len() };
    let c = target.features.centroid.xy();
    1 + clusters.iter().filter(|k| (k.features.centroid.xy() - c).norm() > same_object_within_m).count()
}

/// What one perception run means for the mission: a plan, nothing yet (keep scanning), or a
/// failure (several objects when exactly one is required, an object without a contact point).
pub fn decide_target(run: &PipelineRun, require_single_object: bool, same_object_within_m: f64) -> Result<Option<Plan>, Failure> {
    let count = objects_in_view(run, same_object_within_m);
    if count > 1 && require_single_object {
        return Err(Failure::SeveralObjects { count });
    }
    match (&run.plan, run.perception.target) {
        (Some(plan), _) => Ok(Some(plan.clone())),
        (None, Some(_)) => Err(Failure::NoPlan { reason: "the object has no contact point for the strategy".into() }),
        (None, None) => Ok(None),
    }
}

/// The plan of `plan::plan` for the same target with the pushing heading forced to `psi` (world,
/// rad): Algorithm 1 for ψ, the contact points at that goal, the spline of the chosen one.
pub fn plan_with_heading(run: &PipelineRun, robot: &RobotPose, cfg: &crate::affordance::AffordanceConfig, psi: f64) -> Option<Plan> {
    let base = run.plan.as_ref()?;
    let cluster = &run.perception.clusters[base.target];
    let points = cluster.points(&run.perception.cloud.points);
    let o_w = cluster.centre;
    let psi = wrap_angle(psi);
    let goal = crate::affordance::base_pose_goal(psi, &robot.p_w, &robot.q_w, &o_w, &cfg.base_pose.p_ee_d_for(&points, &o_w, psi), &cfg.base_pose.q_ee());
    crate::affordance::plan::plan_at_goal(&run.perception, base.target, psi, base.heading_source, goal, cfg).ok().flatten()
}

/// A running mission.
pub struct Mission {
    cfg: MissionConfig,
    policies: Policies,
    nav_mode: NavigationMode,
    scenario_name: String,
    seed: u64,
    robot: SimRobot,
    ctl: ControlLoop,
    tick: u64,
    walk_src: Prepared,
    pedi_src: Prepared,
    walker: Walker,
    pedi_last: [f32; NUM_JOINTS],
    foot: FootTargetInput,
    log: PhaseLog,
    phase: Phase,
    phase_start_s: f64,
    awaiting: Option<(Confirmation, f64)>,
    /// The docking command is steering the base back to the goal while the mission waits for
    /// Pedipulate (`update_goal_hold`).
    correcting: bool,
    /// Since when the base has been within the reach thresholds while navigating (docking since).
    reached_since_s: Option<f64>,
    /// Intermediate navigation goals still ahead of the base-pose goal (`mission::approach`).
    route: Vec<Waypoint>,
    /// How many the last planned route had.
    route_planned: usize,
    confirmed: Option<Confirmation>,
    requested: Option<Request>,
    scan: Option<LidarScan>,
    lidar_every: u64,
    last_perception_s: f64,
    perceptions: usize,
    replans: usize,
    /// The phase in which the trunk or a thigh first touched the rock (not a fall).
    body_on_rock_in: Option<Phase>,
    /// The FR-leg/rock force after the last control tick, and the largest since the last trace
    /// sample, N.
    fr_rock_n: f64,
    fr_rock_peak_n: f64,
    /// The largest FR foot-sensor reading and FR-foot/rock force since the last trace sample, N.
    fr_foot_sensor_peak_n: f64,
    fr_foot_rock_peak_n: f64,
    /// When navigation first reported the goal reached (inside the reach thresholds, the route
    /// behind it), sim s.
    nav_arrival_s: Option<f64>,
    plan: Option<Plan>,
    p_goal_w: Option<[f64; 3]>,
    goal_yaw_w: f64,
    goal: Option<Goal>,
    slope_rad: Option<f64>,
    contact_w: Option<Point3<f64>>,
    push_z_m: f64,
    push_point_c: Option<[f64; 3]>,
    spline: Option<PushSpline>,
    /// The front-right foot where Pedipulate began (command frame), the start of `home_ramp_s`.
    foot_at_entry_c: Option<[f64; 3]>,
    waypoints_c: Option<[[f64; 3]; 4]>,
    t_push_s: f64,
    /// Base position, heading and ground height under the base at the trigger (the spline's frame).
    push_anchor: Option<foot_target::CommandPose>,
    vel_cmd: [f64; 3],
    injected: Option<InjectedFault>,
    trace: Vec<TraceSample>,
    failure: Option<(Phase, Failure)>,
    wind_down: u32,
    stood_since_s: Option<f64>,
    rec: Option<MissionTap>,
    last_run: Option<PipelineRun>,
    last_report: Option<TickReport>,
}

/// Ticks run after a failure so the safe request is applied.
const WIND_DOWN_TICKS: u32 = 4;
/// The stand ramp (1.75 s) must have ended in a good stand by then, s.
const STAND_TIMEOUT_S: f64 = 6.0;

fn seconds(ticks: u64) -> f64 {
    ticks as f64 * go2::PHYSICS_DT
}

impl Mission {
    /// A mission in the world of `scenario` drawn with `seed`.
    pub fn new(scenario: &Scenario, scenario_name: &str, seed: u64, cfg: MissionConfig, policies: Policies, nav_mode: NavigationMode) -> Result<Self, MissionError> {
        cfg.validate()?;
        let robot = SimRobot::from_scenario(scenario, seed)?;
        let mut ctl = ControlLoop::simulated(&robot);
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
            walk_src: Prepared::default(),
            pedi_src: Prepared::default(),
            walker: Walker::default(),
            pedi_last: [0.0; NUM_JOINTS],
            foot: FootTargetInput::default(),
            log: PhaseLog::default(),
            phase: Phase::Perceive,
            phase_start_s: 0.0,
            awaiting: None,
            correcting: false,
            reached_since_s: None,
            route: Vec::new(),
            route_planned: 0,
            confirmed: None,
            requested: None,
            scan: None,
            lidar_every,
            last_perception_s: f64::NEG_INFINITY,
            perceptions: 0,
            replans: 0,
            body_on_rock_in: None,
            fr_rock_n: 0.0,
            fr_rock_peak_n: 0.0,
            fr_foot_sensor_peak_n: 0.0,
            fr_foot_rock_peak_n: 0.0,
            nav_arrival_s: None,
            plan: None,
            p_goal_w: None,
            goal_yaw_w: 0.0,
            goal: None,
            slope_rad: None,
            contact_w: None,
            push_z_m: 0.0,
            push_point_c: None,
            spline: None,
            foot_at_entry_c: None,
            waypoints_c: None,
            t_push_s: 0.0,
            push_anchor: None,
            vel_cmd: [0.0; 3],
            injected: None,
            trace: Vec::new(),
            failure: None,
            wind_down: 0,
            stood_since_s: None,
            rec: None,
            last_run: None,
            last_report: None,
        };
        m.log.enter(Phase::Perceive, 0.0);
        m.request(Request::Stand);
        Ok(m)
    }

    /// The phase now.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The confirmation the mission waits for, if any.
    pub fn awaiting(&self) -> Option<Confirmation> {
        self.awaiting.map(|(c, _)| c)
    }

    /// Gives a confirmation (the console's button); one not awaited now is kept for when it is.
    pub fn confirm(&mut self, c: Confirmation) {
        self.confirmed = Some(c);
    }

    /// The operator stops the mission: SoftAbort (Damping).
    pub fn abort(&mut self, why: &str) {
        if !self.phase.is_terminal() {
            self.request(Request::SoftAbort);
            self.fail(Failure::Aborted(why.to_string()));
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
        let contact = self.contact_w.map(|c| [c.x, c.y, c.z]);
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

    /// Sim time, s.
    pub fn now_s(&self) -> f64 {
        seconds(self.tick)
    }

    /// The simulated robot (truth for rendering and tests).
    pub fn robot(&self) -> &SimRobot {
        &self.robot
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

    /// The rock's force on the front-right lower leg after the last tick, N.
    pub fn fr_rock_force_n(&self) -> f64 {
        self.fr_rock_n
    }

    /// The controller's report of the last tick (`None` before the first).
    pub fn last_report(&self) -> Option<&TickReport> {
        self.last_report.as_ref()
    }

    /// The controller (mode, last fault).
    pub fn controller(&self) -> &crate::control::controller::Controller {
        &self.ctl.controller
    }

    /// The latest perception run and the number of runs so far.
    pub fn last_perception(&self) -> (Option<&PipelineRun>, usize) {
        (self.last_run.as_ref(), self.perceptions)
    }

    /// The mission's settings.
    pub fn config(&self) -> &MissionConfig {
        &self.cfg
    }

    /// The plan the mission follows (Algorithm 1's goal, the contact points, Algorithm 2's spline).
    pub fn plan(&self) -> Option<&Plan> {
        self.plan.as_ref()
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
        let t = self.robot.truth();
        let ground = self.ground_under_base(&t);
        Some(foot_target::command_to_world(&self.foot.command(self.now_s()).0, &t.p_base_w, self.yaw(), ground))
    }

    /// The robot and the controller, for the caller to go on with after the mission.
    pub fn into_parts(self) -> (SimRobot, crate::control::controller::Controller) {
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

    /// Fails and brings the robot to a stop fitting the phase: SoftAbort while walking or
    /// pedipulating (the policies' commands end at once), nothing otherwise.
    fn fail_stop(&mut self, f: Failure) {
        if self.mode().is_policy_driven() {
            self.request(Request::SoftAbort);
        }
        self.fail(f);
    }

    fn enter(&mut self, p: Phase) {
        let now = self.now_s();
        tracing::info!(from = ?self.phase, to = ?p, t = now, "mission phase");
        if let Some(rec) = &mut self.rec {
            let detail = match (p, &self.failure, &self.goal) {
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

    fn yaw(&self) -> f64 {
        self.robot.world().base_rotation().euler_angles().2
    }

    /// The front-right foot in the command frame of the base pose now.
    fn fr_foot_c(&self, t: &Truth) -> [f64; 3] {
        foot_target::world_to_command(&t.p_feet_w[go2::FR_FOOT], &t.p_base_w, self.yaw(), self.ground_under_base(t))
    }

    fn ground_under_base(&self, t: &Truth) -> f64 {
        self.robot.world().spec.ground_height(t.p_base_w[0], t.p_base_w[1])
    }

    /// Waits for `c`; true once given (at once with `auto_confirm`). Fails on a timeout.
    fn confirmation(&mut self, c: Confirmation) -> bool {
        let now = self.now_s();
        match self.awaiting {
            Some((w, _)) if w == c => {}
            _ => self.awaiting = Some((c, now)),
        }
        if self.cfg.auto_confirm || self.confirmed == Some(c) {
            self.awaiting = None;
            self.confirmed = None;
            return true;
        }
        let since = self.awaiting.map_or(now, |(_, s)| s);
        if now - since > self.cfg.confirm_timeout_s {
            self.awaiting = None;
            self.fail(Failure::ConfirmationTimeout { what: c, waited_s: now - since });
        }
        false
    }

    /// One 5 ms control tick.
    pub fn tick(&mut self) {
        if self.finished() {
            return;
        }
        let now = self.now_s();
        if self.tick.is_multiple_of(POLICY_DECIMATION as u64) {
            self.prepare_actions(now);
        }
        let report = match self.ctl.tick(&mut self.robot, &mut self.walk_src, &mut self.pedi_src) {
            Ok(r) => r,
            Err(e) => {
                self.fail(Failure::Simulation(e.to_string()));
                self.wind_down = WIND_DOWN_TICKS;
                return;
            }
        };
        self.tick += 1;
        let contacts = self.robot.world().contact_forces();
        self.fr_rock_n = contacts.fr_rock_n();
        self.fr_rock_peak_n = self.fr_rock_peak_n.max(self.fr_rock_n);
        self.fr_foot_sensor_peak_n = self.fr_foot_sensor_peak_n.max(contacts.fr_foot_sensor_n());
        self.fr_foot_rock_peak_n = self.fr_foot_rock_peak_n.max(contacts.fr_foot_rock_n());
        if let Some(rec) = &mut self.rec {
            rec.tick(&self.robot.truth(), &report, self.ctl.controller.last_fault());
        }
        self.last_report = Some(report.clone());
        if self.phase.is_terminal() {
            self.wind_down += 1;
            self.log.touch(self.now_s());
            return;
        }
        let scanning = matches!(self.phase, Phase::Perceive | Phase::PlanBase | Phase::Navigate | Phase::Settle);
        if scanning && self.tick.is_multiple_of(self.lidar_every) {
            let scan = self.robot.lidar_scan();
            if let Some(rec) = &mut self.rec {
                rec.lidar(&scan);
            }
            self.scan = Some(scan);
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
            self.fail_stop(Failure::TimeLimit(limit));
        }
        self.log.touch(self.now_s());
    }

    /// Faults, refusals and falls seen in this tick's report.
    fn check_controller(&mut self, r: &TickReport) {
        if let Some(f) = &r.fault
            && matches!(f.to, Mode::Damping | Mode::EmergencySitting | Mode::Killed)
        {
            let failure = match f.cause {
                crate::control::supervisor::FaultCause::Kill(_) => Failure::Aborted(f.cause.to_string()),
                _ => Failure::Fault { phase: self.phase, cause: f.cause.to_string(), mode: f.to.label().to_string() },
            };
            self.fail(failure);
            return;
        }
        if let Some(req) = self.requested {
            if let Some((_, why)) = r.decision.refused.iter().find(|(s, _)| s.request == req && s.source == RequestSource::Autonomy) {
                self.requested = None;
                self.fail_stop(Failure::Refused { request: format!("{req:?}"), reason: why.to_string() });
                return;
            }
            if r.decision.applied.is_some_and(|a| a.request == req) {
                self.requested = None;
            }
        }
        // An operator request that takes the robot out of the mission's mode ends the mission.
        if let Some(a) = r.decision.applied.filter(|a| a.source == RequestSource::Operator) {
            self.fail(Failure::Aborted(format!("operator requested {:?}", a.request)));
            return;
        }
        let moving = matches!(self.phase, Phase::Navigate | Phase::Settle | Phase::Pedipulate | Phase::Push | Phase::ReturnHome);
        if moving && self.tick.is_multiple_of(POLICY_DECIMATION as u64) {
            let t = self.robot.truth();
            if t.body_on_rock && self.body_on_rock_in.is_none() {
                // No fall: the robot stands, and the real robot's controller would go on.
                self.body_on_rock_in = Some(self.phase);
                tracing::info!(phase = ?self.phase, "the trunk or a thigh touched the rock");
            }
            if let Some(why) = crate::sim::fall::fall_reason(self.robot.world(), &t) {
                let phase = self.phase;
                self.fail_stop(Failure::Fell { phase, why });
            }
        }
    }

    /// The policies' actions for the coming tick (every 4th tick, 50 Hz).
    fn prepare_actions(&mut self, now: f64) {
        let truth = self.robot.truth();
        let walking_needed = self.nav_mode == NavigationMode::Policy
            && matches!(self.phase, Phase::Perceive | Phase::PlanBase | Phase::Navigate | Phase::Settle)
            && matches!(self.mode(), Mode::Standing | Mode::Walking);
        let docking = self.cfg.dock.enabled && ((self.phase == Phase::Navigate && self.reached_since_s.is_some()) || self.correcting);
        if docking && self.mode() == Mode::Walking {
            self.vel_cmd = self.dock_command();
        } else if self.phase == Phase::Navigate && self.mode() == Mode::Walking {
            let k = self.tick / POLICY_DECIMATION as u64;
            if k.is_multiple_of(self.cfg.nav_decimation as u64) {
                self.navigation_step(&truth);
            }
        }
        if walking_needed && self.injected != Some(InjectedFault::LocomotionSilent)
            && let Ok(loco) = &self.policies.locomotion
        {
            let obs = self.walker.observation(self.robot.world(), &truth, &self.vel_cmd);
            let raw = loco.act(&obs);
            if let Some(rec) = &mut self.rec {
                rec.policy(now, "locomotion", &obs, raw.as_deref().ok());
            }
            let out = raw.map_err(ActionError::Inference).and_then(|raw| {
                self.walker.targets(&raw).ok_or_else(|| ActionError::Inference("locomotion action refused (non-finite or out of range)".into()))
            });
            self.walk_src.0 = Some(out.map(|t| Action { time_s: now, targets: t.to_vec() }));
        }
        let pedi_needed = matches!(self.phase, Phase::Settle | Phase::Pedipulate | Phase::Push | Phase::ReturnHome);
        if pedi_needed && self.injected != Some(InjectedFault::PedipulationSilent)
            && let Ok(pedi) = &self.policies.pedipulation
        {
            let (target, _) = self.foot.command(now);
            let p = crate::policy::driver::proprio_from_truth(self.robot.world(), &truth, self.pedi_last);
            let obs = observation::pedipulation(&p, &target, &IDENTITY_QUAT);
            let raw = pedi.act(&obs);
            if let Some(rec) = &mut self.rec {
                rec.policy(now, "pedipulation", &obs, raw.as_deref().ok());
            }
            let out = raw.map_err(ActionError::Inference).and_then(|raw| match action::joint_targets(&raw, &go2::PEDIPULATION_DEFAULT_POS) {
                Ok(t) => {
                    self.pedi_last = std::array::from_fn(|i| raw[i]);
                    Ok(t)
                }
                Err(e) => Err(ActionError::Inference(e.to_string())),
            });
            self.pedi_src.0 = Some(out.map(|t| Action { time_s: now, targets: t.to_vec() }));
        }
    }

    /// Settled at the goal and waiting for the operator's Pedipulate: the docking command keeps
    /// the base at the goal meanwhile, since the locomotion policy at a zero command creeps (in
    /// `felis serve` the base had drifted 0.5 m from the goal during a 23 s wait).
    fn holding_goal(&self) -> bool {
        self.phase == Phase::Settle
            && self.cfg.dock.enabled
            && self.nav_mode == NavigationMode::Policy
            && matches!(self.awaiting, Some((Confirmation::EnterPedipulation, _)))
    }

    /// While holding the goal, the docking command steps in once the base is half the reach
    /// threshold off (position or yaw) and stands down again within a quarter of it; in between
    /// the command is zero, so a base that stays put is not walked about.
    fn update_goal_hold(&mut self) {
        if !self.holding_goal() {
            self.correcting = false;
            return;
        }
        let (d, yaw) = self.goal_error();
        let (d_max, yaw_max) = (self.cfg.reach_position_m, self.cfg.reach_yaw_deg.to_radians());
        let k = if self.correcting { 0.25 } else { 0.5 };
        self.correcting = d > k * d_max || yaw.abs() > k * yaw_max;
    }

    /// `dock::command` toward the goal from the base pose now.
    fn dock_command(&self) -> [f64; 3] {
        let Some(g) = self.p_goal_w else { return [0.0; 3] };
        let t = self.robot.truth();
        let (d, yaw_err) = self.goal_error();
        if !d.is_finite() {
            return [0.0; 3];
        }
        let (s, c) = self.yaw().sin_cos();
        let (dx, dy) = (g[0] - t.p_base_w[0], g[1] - t.p_base_w[1]);
        crate::mission::dock::command([c * dx + s * dy, -s * dx + c * dy], yaw_err, &self.cfg.dock)
    }

    fn navigation_step(&mut self, truth: &Truth) {
        let (Some(p_goal_w), Ok(nav)) = (self.p_goal_w, &self.policies.navigation) else { return };
        // The next intermediate goal of the route, else the base-pose goal.
        let (goal, yaw_goal_w) = match self.route.first() {
            Some(w) => ([w.p_w[0], w.p_w[1], self.robot.world().spec.ground_height(w.p_w[0], w.p_w[1]) + navigation::NOMINAL_HEIGHT_M], w.yaw_w),
            None => (p_goal_w, self.goal_yaw_w),
        };
        let obs = navigation::observe(&truth.v_base_b, &truth.g_proj_b, &truth.p_base_w, self.yaw(), &goal, yaw_goal_w);
        let raw = nav.act(&obs);
        let now = self.now_s();
        if let Some(rec) = &mut self.rec {
            rec.policy(now, "navigation", &obs, raw.as_deref().ok());
        }
        match raw {
            Ok(raw) => self.vel_cmd = navigation::velocity_command(&raw, navigation::OUTPUT_SCALE, self.cfg.navigation_clip),
            Err(e) => {
                self.vel_cmd = [0.0; 3];
                self.fail_stop(Failure::PolicyUnavailable { policy: "navigation".into(), reason: e });
            }
        }
    }

    fn record(&mut self) {
        let t = self.robot.truth();
        let yaw = self.yaw();
        let foot_c = self.fr_foot_c(&t);
        let foot_cmd_c = matches!(self.phase, Phase::Pedipulate | Phase::Push | Phase::ReturnHome).then(|| self.foot.command(self.now_s()).0);
        self.trace.push(TraceSample {
            t_s: self.now_s(),
            phase: self.phase,
            p_base_w: t.p_base_w,
            yaw,
            foot_c,
            foot_cmd_c,
            fr_foot_sensor_n: t.foot_force[go2::FR_FOOT],
            fr_foot_sensor_peak_n: self.fr_foot_sensor_peak_n.max(t.foot_force[go2::FR_FOOT]),
            fr_foot_rock_peak_n: self.fr_foot_rock_peak_n,
            fr_rock_force_n: t.fr_rock_force_n,
            fr_rock_peak_n: self.fr_rock_peak_n.max(t.fr_rock_force_n),
            p_rock_w: t.p_rock_w,
        });
        self.fr_rock_peak_n = 0.0;
        self.fr_foot_sensor_peak_n = 0.0;
        self.fr_foot_rock_peak_n = 0.0;
    }

    /// Runs the pipeline on the latest cloud from the current base pose.
    fn perceive(&mut self) -> Option<Result<PipelineRun, String>> {
        let scan = self.scan.as_ref()?;
        let raw: Vec<Point3<f64>> = scan.points_w.iter().map(|p| Point3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect();
        let t = self.robot.truth();
        let q = t.q_base_w;
        let robot = RobotPose { p_w: Point3::from(t.p_base_w), q_w: UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])) };
        self.perceptions += 1;
        self.last_perception_s = self.now_s();
        let run = pipeline::run(&raw, &robot, &self.cfg.pipeline).map_err(|e| e.to_string());
        let now = self.now_s();
        if let (Some(rec), Ok(run)) = (&mut self.rec, &run) {
            // What the mission adopts: with a forced pushing heading, Algorithm 1 for that heading.
            let snap = match (self.cfg.push_heading_deg, &run.plan) {
                (Some(deg), Some(_)) => {
                    let mut forced = run.clone();
                    forced.plan = plan_with_heading(run, &robot, &self.cfg.pipeline.affordance, deg.to_radians()).or(forced.plan);
                    PerceptionSnapshot::from_run(&forced, "world")
                }
                _ => PerceptionSnapshot::from_run(run, "world"),
            };
            rec.perception(now, snap);
        }
        if let Ok(run) = &run {
            self.last_run = Some(run.clone());
        }
        Some(run)
    }

    /// The goal of `plan`, and its distance from the base.
    fn adopt_plan(&mut self, plan: Plan, run: &PipelineRun) {
        let plan = match self.cfg.push_heading_deg {
            Some(deg) => {
                let t = self.robot.truth();
                let q = t.q_base_w;
                let robot = RobotPose { p_w: Point3::from(t.p_base_w), q_w: UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])) };
                plan_with_heading(run, &robot, &self.cfg.pipeline.affordance, deg.to_radians()).unwrap_or(plan)
            }
            None => plan,
        };
        let g = plan.goal;
        let t = self.robot.truth();
        let z = self.robot.world().spec.ground_height(g.p_goal_w.x, g.p_goal_w.y) + navigation::NOMINAL_HEIGHT_M;
        self.p_goal_w = Some([g.p_goal_w.x, g.p_goal_w.y, z]);
        self.goal_yaw_w = g.yaw_goal_w;
        let distance_m = (g.p_goal_w.x - t.p_base_w[0]).hypot(g.p_goal_w.y - t.p_base_w[1]);
        self.goal = Some(Goal { x_m: g.p_goal_w.x, y_m: g.p_goal_w.y, yaw_deg: g.yaw_goal_w.to_degrees(), distance_m });
        let cluster = &run.perception.clusters[plan.target];
        let b = &cluster.features.aabb;
        let r_obj = approach::footprint_radius([(b.max.x - b.min.x) / 2.0, (b.max.y - b.min.y) / 2.0]);
        self.route = approach::route([t.p_base_w[0], t.p_base_w[1]], [g.p_goal_w.x, g.p_goal_w.y], g.yaw_goal_w, [cluster.centre.x, cluster.centre.y], r_obj, &self.cfg.approach);
        self.route_planned = self.route.len();
        tracing::debug!(base = ?[t.p_base_w[0], t.p_base_w[1]], goal = ?[g.p_goal_w.x, g.p_goal_w.y], yaw_goal = g.yaw_goal_w, object = ?[cluster.centre.x, cluster.centre.y], r_obj, route = ?self.route, "route to the goal");
        self.slope_rad = cluster.ground.map(|gr| gr.slope_rad());
        self.contact_w = plan.contact(plan.strategy);
        self.push_z_m = plan.p_push_b.z;
        self.plan = Some(plan);
    }

    /// The phase logic after this tick.
    fn advance(&mut self, r: &TickReport) {
        let now = self.now_s();
        match self.phase {
            Phase::Perceive => {
                // The report's status is the previous mode's: the first Standing tick still carries Idle's.
                let stood = r.prev_mode == Mode::Standing && r.mode == Mode::Standing && r.status.ramp_done && r.status.good_stand;
                if stood && self.stood_since_s.is_none() {
                    self.stood_since_s = Some(now);
                }
                let Some(stood_since) = self.stood_since_s else {
                    if now > STAND_TIMEOUT_S {
                        self.fail(Failure::Refused { request: "Stand".into(), reason: format!("no good stand after {STAND_TIMEOUT_S} s") });
                    }
                    return;
                };
                if now < self.cfg.perceive_after_s || now - self.last_perception_s < 0.5 {
                    return;
                }
                match self.perceive() {
                    None => {}
                    Some(Err(e)) => self.fail(Failure::NoPlan { reason: e }),
                    Some(Ok(run)) => match decide_target(&run, self.cfg.require_single_object, self.cfg.same_object_within_m) {
                        Ok(Some(plan)) => {
                            self.adopt_plan(plan, &run);
                            self.enter(Phase::PlanBase);
                        }
                        Ok(None) if now - stood_since > self.cfg.perceive_timeout_s => self.fail(Failure::NoObject { waited_s: now - stood_since }),
                        Ok(None) => {}
                        Err(f) => self.fail(f),
                    },
                }
            }
            Phase::PlanBase => {
                let distance = self.goal.map_or(f64::INFINITY, |g| g.distance_m);
                if distance > self.cfg.max_goal_distance_m {
                    self.fail(Failure::OutOfReach { distance_m: distance, limit_m: self.cfg.max_goal_distance_m });
                    return;
                }
                if !self.confirmation(Confirmation::ArmNavigation) {
                    return;
                }
                match self.nav_mode {
                    NavigationMode::Teleport => {
                        self.teleport_to_goal();
                        self.enter(Phase::Settle);
                    }
                    NavigationMode::Policy => {
                        let missing = [("locomotion", &self.policies.locomotion), ("navigation", &self.policies.navigation)]
                            .into_iter()
                            .find_map(|(name, slot)| slot.as_ref().err().map(|e| (name, e.clone())));
                        if let Some((name, reason)) = missing {
                            self.fail(Failure::PolicyUnavailable { policy: name.into(), reason });
                            return;
                        }
                        self.walker.reset();
                        self.vel_cmd = [0.0; 3];
                        self.request(Request::Start);
                        self.enter(Phase::Navigate);
                    }
                }
            }
            Phase::Navigate => {
                if r.mode != Mode::Walking {
                    return; // Start is applied on the next tick.
                }
                if now - self.last_perception_s >= self.cfg.reperceive_every_s {
                    self.reperceive();
                    if self.phase.is_terminal() {
                        return;
                    }
                }
                let t = self.robot.truth();
                if let Some(w) = self.route.first()
                    && (w.p_w[0] - t.p_base_w[0]).hypot(w.p_w[1] - t.p_base_w[1]) <= self.cfg.approach.via_reach_m
                {
                    self.route.remove(0);
                }
                let (d, yaw) = self.goal_error();
                let within = |d_max: f64, yaw_max_deg: f64| d <= d_max && yaw.abs() <= yaw_max_deg.to_radians();
                // The goal counts once the route's intermediate goals are behind.
                let reached = self.route.is_empty() && within(self.cfg.reach_position_m, self.cfg.reach_yaw_deg);
                if reached && self.nav_arrival_s.is_none() {
                    self.nav_arrival_s = Some(now);
                }
                let since = if reached { *self.reached_since_s.get_or_insert(now) } else { now };
                if !reached {
                    self.reached_since_s = None;
                }
                if reached && (within(self.cfg.fine_position_m, self.cfg.fine_yaw_deg) || now - since >= self.cfg.converge_s) {
                    self.vel_cmd = [0.0; 3];
                    self.enter(Phase::Settle);
                } else if self.in_phase_s() > self.cfg.navigate_timeout_s {
                    self.vel_cmd = [0.0; 3];
                    let f = Failure::NavigationTimeout { timeout_s: self.cfg.navigate_timeout_s, distance_m: d, yaw_deg: yaw.to_degrees() };
                    self.request(Request::Stand);
                    self.fail(f);
                }
            }
            Phase::Settle => {
                self.update_goal_hold();
                if !self.correcting {
                    self.vel_cmd = [0.0; 3];
                }
                let t = self.robot.truth();
                let speed = t.v_base_b[0].hypot(t.v_base_b[1]);
                if self.in_phase_s() < self.cfg.settle_s {
                    return;
                }
                // Pedipulate from Standing needs a good stand (FSM); from Walking, a still base. Once
                // settled, the wait for the operator holds the goal instead (`holding_goal`).
                let steady = r.mode != Mode::Standing || (r.status.good_stand && r.status.ramp_done);
                if !self.holding_goal() && (speed > self.cfg.settled_speed_mps || !steady) {
                    if self.in_phase_s() > self.cfg.settle_timeout_s {
                        self.fail_stop(Failure::NotSettled { timeout_s: self.cfg.settle_timeout_s, speed_mps: speed, good_stand: r.status.good_stand });
                    }
                    return;
                }
                if self.awaiting.is_none() && self.last_perception_s < self.phase_start_s {
                    // The contact point from the goal pose: the cloud seen from here.
                    if let Some(Ok(run)) = self.perceive()
                        && self.cfg.push_heading_deg.is_none()
                        && let Some(plan) = &run.plan
                        && let Some(c) = plan.contact(plan.strategy)
                    {
                        tracing::debug!(contact = ?c, push_b = ?plan.p_push_b, points = run.perception.clusters[plan.target].indices.len(), centre = ?run.perception.clusters[plan.target].centre, goal = ?plan.goal.p_goal_w, "contact point from the goal pose");
                        self.contact_w = Some(c);
                        self.push_z_m = plan.p_push_b.z;
                    }
                }
                if !self.confirmation(Confirmation::EnterPedipulation) {
                    return;
                }
                if let Err(e) = &self.policies.pedipulation {
                    let f = Failure::PolicyUnavailable { policy: "pedipulation".into(), reason: e.clone() };
                    self.request(Request::Stand);
                    self.fail(f);
                    return;
                }
                self.vel_cmd = [0.0; 3];
                self.correcting = false;
                let foot_c = self.fr_foot_c(&self.robot.truth());
                self.foot_at_entry_c = Some(foot_c);
                let home = self.cfg.pipeline.affordance.spline.home;
                self.foot.set(foot_target::ramp(&foot_c, &home, 0.0, self.cfg.home_ramp_s), now);
                self.request(Request::Pedipulate);
                self.enter(Phase::Pedipulate);
            }
            Phase::Pedipulate => {
                let home = self.cfg.pipeline.affordance.spline.home;
                let from = self.foot_at_entry_c.unwrap_or(home);
                self.foot.set(foot_target::ramp(&from, &home, self.in_phase_s(), self.cfg.home_ramp_s), now);
                if r.mode != Mode::Pedipulation || self.in_phase_s() < self.cfg.pedipulate_hold_s {
                    return;
                }
                if self.spline.is_none()
                    && let Err(f) = self.build_spline()
                {
                    self.fail_stop(f);
                    return;
                }
                if !self.confirmation(Confirmation::TriggerPush) {
                    return;
                }
                self.request(Request::Push);
                self.t_push_s = now;
                let t = self.robot.truth();
                self.push_anchor = Some((t.p_base_w, self.yaw(), self.ground_under_base(&t)));
                self.enter(Phase::Push);
            }
            Phase::Push => {
                let Some(s) = &self.spline else { return };
                let p: [f64; 3] = s.sample(now, self.t_push_s).into();
                let duration = s.duration_s();
                let p = match (self.cfg.push_frame, self.push_anchor) {
                    (PushFrame::World, Some(anchor)) => {
                        let t = self.robot.truth();
                        let now_pose = (t.p_base_w, self.yaw(), self.ground_under_base(&t));
                        foot_target::rebase_bounded(&p, &anchor, &now_pose, self.cfg.push_max_shift_m)
                    }
                    _ => p,
                };
                self.foot.set(p, now);
                if now - self.t_push_s >= duration {
                    self.enter(Phase::ReturnHome);
                }
            }
            Phase::ReturnHome => {
                if self.in_phase_s() < self.cfg.return_hold_s {
                    self.foot.set(self.cfg.pipeline.affordance.spline.home, now);
                    return;
                }
                if r.mode == Mode::Pedipulation && self.requested.is_none() {
                    self.request(Request::Stand);
                } else if r.mode == Mode::Standing {
                    self.enter(Phase::Done);
                }
            }
            Phase::Done | Phase::Failed => {}
        }
    }

    fn goal_error(&self) -> (f64, f64) {
        let t = self.robot.truth();
        let Some(g) = self.p_goal_w else { return (f64::INFINITY, std::f64::consts::PI) };
        ((g[0] - t.p_base_w[0]).hypot(g[1] - t.p_base_w[1]), wrap_angle(self.goal_yaw_w - self.yaw()))
    }

    /// Re-perceives on the way; a single object whose centre moved more than `replan_shift_m` from
    /// the plan's, seen from at least `replan_min_range_m`, gets a new goal (Algorithm 1 again from
    /// here).
    fn reperceive(&mut self) {
        let Some(Ok(run)) = self.perceive() else { return };
        let Some(new) = run.plan.clone() else { return };
        if objects_in_view(&run, self.cfg.same_object_within_m) > 1 && self.cfg.require_single_object {
            return; // A spurious second cluster in a moving cloud does not stop a planned approach.
        }
        let Some(old) = &self.plan else { return };
        let c_old = self.plan_centre(old);
        let c_new = run.perception.clusters[new.target].centre;
        let shift = c_old.map_or(f64::INFINITY, |c| (c.xy() - c_new.xy()).norm());
        let t = self.robot.truth();
        let range = (c_new.x - t.p_base_w[0]).hypot(c_new.y - t.p_base_w[1]);
        tracing::debug!(shift, centre = ?[c_new.x, c_new.y], rock_truth = ?t.p_rock_w, range, "re-perceived");
        if shift > self.cfg.replan_shift_m && range >= self.cfg.replan_min_range_m {
            tracing::info!(shift, "object moved; new base-pose goal");
            self.replans += 1;
            let keep_distance = self.goal.map(|g| g.distance_m);
            self.adopt_plan(new, &run);
            if let (Some(g), Some(d)) = (self.goal.as_mut(), keep_distance) {
                g.distance_m = d;
            }
        }
    }

    fn plan_centre(&self, plan: &Plan) -> Option<Point3<f64>> {
        plan.contact(crate::affordance::Strategy::Centre)
    }

    /// Algorithm 2 from the contact point and the base pose now (x, y in the base's heading frame,
    /// z above the ground), clamped into the executor's ranges.
    fn build_spline(&mut self) -> Result<(), Failure> {
        let Some(c) = self.contact_w else { return Err(Failure::NoPlan { reason: "no contact point".into() }) };
        let t = self.robot.truth();
        let ground = self.ground_under_base(&t);
        let p_c = foot_target::world_to_command(&[c.x, c.y, c.z], &t.p_base_w, self.yaw(), ground);
        let cfg = &self.cfg.pipeline.affordance.spline;
        let p = spline::clamp_push_point(&Vector3::new(p_c[0], p_c[1], self.push_z_m), cfg);
        let s = PushSpline::from_config(&p, cfg).map_err(|e| Failure::NoPlan { reason: e.to_string() })?;
        self.waypoints_c = Some(s.waypoints().map(|w| COMMAND_BOX.clamp(&w.into()).0));
        self.push_point_c = Some(p.into());
        self.spline = Some(s);
        Ok(())
    }

    /// Places the base at the goal pose, keeping its height above the terrain, joints and the rock
    /// as they are (`NavigationMode::Teleport`).
    fn teleport_to_goal(&mut self) {
        let Some(g) = self.p_goal_w else { return };
        let t = self.robot.truth();
        let h = t.p_base_w[2] - self.ground_under_base(&t);
        let z = self.robot.world().spec.ground_height(g[0], g[1]) + h;
        let yaw = self.goal_yaw_w;
        let world = self.robot.world_mut();
        let ids = world.ids().clone();
        let data = world.data_mut();
        let qpos = data.qpos_mut();
        qpos[ids.base_qpos..ids.base_qpos + 3].copy_from_slice(&[g[0], g[1], z]);
        let (s, c) = (0.5 * yaw).sin_cos();
        qpos[ids.base_qpos + 3..ids.base_qpos + 7].copy_from_slice(&[c, 0.0, 0.0, s]);
        data.qvel_mut()[ids.base_dof..ids.base_dof + 6].fill(0.0);
        data.forward();
    }

    /// The report so far (final once finished).
    pub fn report(&self) -> MissionReport {
        let targets = Targets { goal_w: self.p_goal_w.map(|g| ([g[0], g[1]], self.goal_yaw_w)), waypoints_c: self.waypoints_c, nav_arrival_t_s: self.nav_arrival_s };
        MissionReport {
            scenario: self.scenario_name.clone(),
            seed: self.seed,
            strategy: self.cfg.strategy(),
            preset: self.cfg.preset,
            auto: self.cfg.auto_confirm,
            navigation: self.nav_mode,
            slope_deg: self.slope_rad.map(f64::to_degrees),
            slope_true_deg: self.robot.world().spec.slope_rad.to_degrees(),
            table: metrics::table_row(&self.trace, &targets),
            phases: self.log.records.clone(),
            failure: self.failure.as_ref().map(|(phase, f)| FailureReport { phase: *phase, reason: f.to_string(), detail: f.clone() }),
            final_mode: self.mode().label().to_string(),
            sim_s: self.now_s(),
            goal: self.goal,
            push_point_c: self.push_point_c,
            perceptions: self.perceptions,
            replans: self.replans,
            body_on_rock_in: self.body_on_rock_in,
            rock: metrics::RockFacts::of(&self.robot.world().spec),
            route_waypoints: self.route_planned,
            policies: self.policies.status().into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
        }
    }
}

/// A hand-made report of a done trial (or of one that failed with `failure`), for the tests of
/// what reads reports (the index row, the experiments' summaries).
#[cfg(test)]
pub(crate) mod test_support {
    use super::*;
    use crate::mission::metrics::TableRow;

    pub(crate) fn report(failure: Option<FailureReport>) -> MissionReport {
        MissionReport {
            scenario: "flat".into(),
            seed: 7,
            strategy: crate::affordance::Strategy::ClosestToFoot,
            preset: crate::mission::Preset::Felis,
            auto: true,
            navigation: NavigationMode::Teleport,
            slope_deg: Some(0.4),
            slope_true_deg: 0.0,
            table: TableRow {
                position_error_m: Some(0.02),
                yaw_error_deg: Some(1.0),
                position_error_nav_m: Some(0.06),
                yaw_error_nav_deg: Some(4.0),
                touch: true,
                waypoint_errors_m: Some([0.01, 0.02, 0.03, 0.04]),
                waypoint_errors_xy_m: Some([0.01, 0.01, 0.02, 0.04]),
                max_force_n: Some(40.0),
                foot_idle_n: Some(2.0),
                leg_rock_force_max_n: Some(45.0),
                foot_rock_force_max_n: Some(41.0),
                displacement_m: Some(0.2),
                efficiency: Some(0.5),
                rock_moved_before_push_m: Some(0.0),
            },
            phases: Vec::new(),
            failure,
            final_mode: "STANDING".into(),
            sim_s: 12.5,
            goal: Some(Goal { x_m: 1.0, y_m: -0.5, yaw_deg: 90.0, distance_m: 1.2 }),
            push_point_c: None,
            perceptions: 3,
            replans: 0,
            body_on_rock_in: None,
            rock: Some(metrics::RockFacts { mass_kg: 1.5, size_m: 0.25, height_m: 0.15, friction: 0.8, slide_force_n: 11.8 }),
            route_waypoints: 0,
            policies: Default::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::affordance::PipelineConfig;
    use crate::perception::synthetic::{self, Obstacle, SceneSpec, Shape};
    use nalgebra::Vector2;

    fn run_on(spec: &SceneSpec) -> PipelineRun {
        pipeline::run(&synthetic::generate(spec).points, &RobotPose::default(), &PipelineConfig::default()).unwrap()
    }

    #[test]
    fn one_rock_plans_two_rocks_fail_none_keeps_scanning() {
        let one = SceneSpec::rock_on_slope(12_000, 3);
        assert!(matches!(decide_target(&run_on(&one), true, 0.4), Ok(Some(_))));
        let mut two = one.clone();
        two.obstacles.push(Obstacle { centre_xy: Vector2::new(2.4, -0.9), shape: Shape::Ellipsoid { semi_axes: Vector3::new(0.2, 0.15, 0.12) }, yaw_rad: 0.0 });
        let run = run_on(&two);
        assert_eq!(run.perception.clusters.len(), 2, "the synthetic scene has two rocks");
        assert_eq!(decide_target(&run, true, 0.4), Err(Failure::SeveralObjects { count: 2 }));
        // Fragments within the merge radius count as one object.
        assert_eq!(objects_in_view(&run, 2.0), 1);
        // Without the executor's rule the nearest one is planned for.
        assert!(matches!(decide_target(&run, false, 0.4), Ok(Some(_))));
        // Forcing the pushing heading: the plan's own ψ gives the plan back; another ψ moves the goal
        // around the object at the same distance from its centre.
        let run = run_on(&one);
        let plan = run.plan.clone().unwrap();
        let cfg = crate::affordance::AffordanceConfig::default();
        let same = plan_with_heading(&run, &RobotPose::default(), &cfg, plan.push_heading_w).unwrap();
        assert!((same.goal.p_goal_w - plan.goal.p_goal_w).norm() < 1e-9 && same.p_push_b == plan.p_push_b);
        let turned = plan_with_heading(&run, &RobotPose::default(), &cfg, plan.push_heading_w + 1.0).unwrap();
        let o = run.perception.clusters[plan.target].centre.coords.xy();
        let r = |g: &crate::affordance::BasePoseGoal| (g.p_goal_w.xy() - o).norm();
        assert!((r(&turned.goal) - r(&plan.goal)).abs() < 1e-9 && (turned.goal.p_goal_w - plan.goal.p_goal_w).norm() > 0.2);
        assert!((wrap_angle(turned.goal.yaw_goal_w - plan.goal.yaw_goal_w) - 1.0).abs() < 1e-9);
        let mut none = one.clone();
        none.obstacles.clear();
        assert_eq!(decide_target(&run_on(&none), true, 0.4), Ok(None));
    }
}
