//! The real-time thread of `felis serve`: the simulated Go2, the controller and the LiDAR on a 5 ms
//! wall clock (paper V "Sim-to-Real": 200 Hz control, the 8-mode FSM; go2-facts.md §1.3).
//!
//! Each tick: drain console commands (FSM requests are submitted as operator requests and judged by
//! the same `fsm::check` as any other; their verdict is read from the tick's `Decision`), run the
//! locomotion policy every 4th tick when one is loaded, run the controller tick, send the `LowCmd`,
//! step the world; every 4th tick publish telemetry, every LiDAR period hand the cloud to the scene
//! thread with `try_send`. Nothing here waits on a client or on perception.
//!
//! Start mission (issue 7 + 8): a mission (`live_mission`) is built off this thread in a fresh copy
//! of the world (a new world revision on the console); once adopted, each tick is one mission tick
//! instead, the console's Start / Pedipulate / Push are its confirmations, the other mode buttons
//! go to its FSM as operator requests (applied, they end it), and its perception runs, plan
//! (goal, contact points, spline), phase, awaited button and failure reason are streamed. When it
//! ends, the loop goes on with the mission's robot and controller (controller time continuous).
//!
//! The operator link (issue 33): each tick first takes the hub's kill lane (a flag no queue can
//! hold back) and answers those kills from that tick's verdict; the deadman stops an active robot
//! (Walking, Pedipulation, a mission) when the lease holder's heartbeats stop for `DEADMAN_S` of
//! controller time (zero velocity and Standing; a mission stops with the robot standing) and
//! damps it when they are not back within `DEADMAN_DAMPING_S`; a tick that wakes more than
//! `stall_ms` late damps the robot and marks the server unhealthy; world resets are built on a
//! thread of their own (as missions are) and limited to one a `reset_min_interval_s`; when the
//! server stops, the robot is damped before the loop ends (and the recorder closes its file).

use std::sync::mpsc::{Receiver, SyncSender, TrySendError};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{Context, Result};
use felis_shared::modes::{Mode, Request, RequestSource};
use felis_shared::protocol::{
    self, Command, ControlStatus, FaultInfo, Hello, MissionMetrics, MissionStage, Outcome, Pose, Rates, Reply, RobotState, ServerMsg,
    Telemetry, TraceSample, Traces,
};

use super::hub::{self, ApiPose, ApiState, ApiVerdict, Hub, LoopStats, PendingCommand, lock};
use felis_shared::protocol::LinkLost;
use super::live_mission::{self, Pending, Route};
use crate::mission::Mission;
use super::model::{self, DrawModel};
use super::ServeConfig;
use super::scene::CloudJob;
use crate::control::actions::{Action, ActionError, NoPolicy};
use crate::mission::policies::Prepared;
use crate::control::control_loop::{Clock, jitter_summary};
use crate::control::controller::{Controller, TickReport};
use crate::control::fsm;
use crate::go2::{self, POLICY_DECIMATION};
use crate::policy::driver::{LocomotionDriver, LocomotionLayout};
use crate::policy::onnx::OnnxPolicy;
use crate::robot::MissionRobot;
use crate::sim::{Scenario, SimRobot};

/// Telemetry every this many ticks (200 Hz / 4 = 50 Hz).
pub const TELEMETRY_DECIMATION: u64 = 4;
/// An operator velocity command lapses after this long without a new one, s (go2_rl_ws' mux).
pub const VELOCITY_TIMEOUT_S: f64 = 0.5;
/// Reason given for replay controls on a live server.
pub const NOT_A_REPLAY: &str = "this server runs live (felis serve): replay controls need `felis replay FILE.mcap --bind ADDR`";
/// Ticks at start-up before the loop's watchdog judges lateness (1 s, the robot Idle).
pub const WATCHDOG_GRACE_START: u32 = 200;
/// Ticks after a world or robot swap (reset, mission start or end) before it judges again.
pub const WATCHDOG_GRACE_SWAP: u32 = 10;
/// Ticks the loop runs after the server stops, for the damping to take and be streamed (40 ms).
pub const EXIT_TICKS: u32 = 8;
/// Reason given for Abort mission when none runs.
pub const NO_MISSION: &str = "no mission is running";

/// Kills waiting for the verdict of their tick (id, reply queue).
type Kills = Vec<(u32, tokio::sync::mpsc::Sender<axum::body::Bytes>)>;

/// Why a world for a reset could not be built.
#[derive(Debug, thiserror::Error)]
enum WorldBuildError {
    /// The builder thread could not start.
    #[error("could not start the world builder thread: {0}")]
    Thread(#[from] std::io::Error),
    /// The world could not be made.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// The builder thread ended without answering.
    #[error("the world builder thread ended without a world")]
    Vanished,
}

/// A world being built off the loop's thread for a reset, and who asked.
struct PendingWorld {
    rx: Receiver<Result<SimRobot, crate::sim::SimError>>,
    seed: u64,
    id: u32,
    reply: tokio::sync::mpsc::Sender<axum::body::Bytes>,
}

impl PendingWorld {
    fn spawn(scenario: Scenario, seed: u64, id: u32, reply: tokio::sync::mpsc::Sender<axum::body::Bytes>) -> Result<Self, WorldBuildError> {
        let (tx, rx) = std::sync::mpsc::sync_channel(1);
        std::thread::Builder::new()
            .name("felis-world-build".into())
            .spawn(move || {
                tx.send(SimRobot::from_scenario(&scenario, seed)).ok();
            })
            .map(|_| Self { rx, seed, id, reply })
            .map_err(WorldBuildError::Thread)
    }
}

/// The deadman's state: the heartbeat count last seen and when (controller time), the trip.
#[derive(Debug, Default)]
struct Deadman {
    seen: u64,
    last_s: f64,
    tripped_s: Option<f64>,
    damped: bool,
}

/// A request waiting for the verdict of its tick.
struct Waiting {
    id: u32,
    request: Request,
    reply: tokio::sync::mpsc::Sender<axum::body::Bytes>,
}

/// The simulation thread's state.
pub struct SimLoop {
    hub: Arc<Hub>,
    scenario: Scenario,
    seed: u64,
    /// The robot: the simulated Go2 (what only a simulation has, the console's truth overlay and
    /// the rock's measures, is read through `MissionRobot::sim`).
    robot: Box<dyn MissionRobot>,
    controller: Controller,
    draw: DrawModel,
    policy: Option<OnnxPolicy>,
    commands: Receiver<PendingCommand>,
    clouds: SyncSender<CloudJob>,
    world_revision: u32,
    tick: u64,
    cmd_vel: [f64; 3],
    cmd_vel_until_s: f64,
    last_scan_s: f64,
    rock_start_w: Option<[f64; 3]>,
    peak_fr_force_n: f64,
    record: Option<super::session_record::SessionRecorder>,
    /// The mission being ticked.
    mission: Option<Mission>,
    /// A mission being built, and who asked for it.
    pending: Option<(Pending, u32, tokio::sync::mpsc::Sender<axum::body::Bytes>)>,
    /// How the last mission ended (phase, reason), shown until the next one or a reset.
    ended: Option<(MissionStage, Option<String>)>,
    /// Perception runs of the mission already streamed.
    mission_perceptions: usize,
    /// Scene revisions streamed from missions.
    mission_scene_revision: u32,
    /// Controller time minus wall-clock time, s (continuous controller time after a mission).
    time_offset_s: f64,
    /// Set when the robot was swapped (mission start or end): the policy driver starts over.
    robot_swapped: bool,
    /// A world being built for a reset.
    pending_world: Option<PendingWorld>,
    /// When the last reset was started (wall clock).
    last_reset: Option<Instant>,
    deadman: Deadman,
    /// Ticks left before the loop's watchdog judges lateness (start-up, a swapped world: one-off
    /// work in the robot's Idle or a fresh world's first ticks).
    watchdog_grace: u32,
}

/// `/api/state`'s `robot` for the embedded simulator: always connected, a state every tick.
fn in_process_link() -> crate::robot::LinkHealth {
    crate::robot::LinkHealth { kind: "sim", connected: true, lowstate_hz: 1.0 / go2::PHYSICS_DT, ..Default::default() }
}

impl SimLoop {
    /// Builds the world of `scenario` with `cfg.seed` and loads the policy when there is one.
    pub fn new(cfg: &ServeConfig, scenario: Scenario, hub: Arc<Hub>, clouds: SyncSender<CloudJob>) -> Result<Self> {
        let robot: Box<dyn MissionRobot> = match &cfg.robot {
            None => {
                let sim = SimRobot::from_scenario(&scenario, cfg.seed).context("building the world")?;
                crate::estimation::mission_robot(sim, cfg.state, &cfg.estimator)
            }
            Some(bridge) => {
                let go2 = crate::dds::Go2Robot::connect(bridge.clone()).with_context(|| format!("connecting to the Go2 on DDS domain {} over {}", bridge.dds.domain, bridge.dds.iface))?;
                Box::new(crate::estimation::Estimated::new(go2, cfg.estimator.clone()))
            }
        };
        let policy = cfg.policy.as_ref().and_then(|p| match OnnxPolicy::load(p, LocomotionLayout::Locomotion.obs_dim(), 12) {
            Ok(pol) => {
                tracing::info!(path = %p.display(), "locomotion policy loaded");
                Some(pol)
            }
            Err(e) => {
                tracing::warn!(path = %p.display(), error = %e, "locomotion policy not loaded; Start stays unavailable");
                None
            }
        });
        let commands = hub.take_commands().context("the command queue was already taken")?;
        let draw = model::draw_model(&*robot);
        let record = cfg.record.as_ref().and_then(|dir| match super::session_record::SessionRecorder::start(hub.clone(), dir, &cfg.scenario, cfg.seed) {
            Ok(r) => Some(r),
            Err(e) => {
                tracing::error!(error = %e, "session recorder thread did not start; the session goes on unrecorded");
                None
            }
        });
        let s = Self {
            hub,
            scenario,
            seed: cfg.seed,
            rock_start_w: model::rock_w(&*robot),
            robot,
            controller: Controller::new(),
            draw,
            policy,
            commands,
            clouds,
            world_revision: 0,
            tick: 0,
            cmd_vel: [0.0; 3],
            cmd_vel_until_s: 0.0,
            last_scan_s: f64::NEG_INFINITY,
            peak_fr_force_n: 0.0,
            record,
            mission: None,
            pending: None,
            ended: None,
            mission_perceptions: 0,
            mission_scene_revision: 0,
            time_offset_s: 0.0,
            robot_swapped: false,
            pending_world: None,
            last_reset: None,
            deadman: Deadman::default(),
            watchdog_grace: WATCHDOG_GRACE_START,
        };
        s.publish_hello();
        Ok(s)
    }

    fn capabilities(&self) -> Vec<String> {
        let robot = match &self.hub.cfg.robot {
            None => "simulator: MuJoCo 3.17".to_string(),
            Some(b) => format!("robot: Go2 over DDS, domain {} on {}{} (state estimate; link health in /api/state)", b.dds.domain, b.dds.iface, if b.listen_only { ", listen only" } else { "" }),
        };
        let mut c = vec![robot, "control: 200 Hz FSM + supervisor".to_string()];
        c.push(match &self.policy {
            Some(p) => format!("locomotion policy: {}", p.path().display()),
            None => "locomotion policy: none (Start unavailable)".to_string(),
        });
        c.push("mission orchestrator: Start mission runs one trial (policies from assets/policies; a missing one fails the mission with the loader's reason)".to_string());
        c.push(format!("perception: {} Hz on the live cloud", self.hub.cfg.perception_hz));
        if let Some(r) = &self.record {
            c.push(format!("recording to {} (state in /api/state)", r.dir().display()));
        }
        c
    }

    fn publish_hello(&self) {
        let lidar_hz = 1.0 / self.robot.lidar_period_s();
        let hello = Hello {
            server_version: env!("CARGO_PKG_VERSION").to_string(),
            scenario: self.hub.cfg.scenario.clone(),
            seed: self.seed,
            world_revision: self.world_revision,
            terrain: model::terrain(&*self.robot),
            geoms: self.draw.geoms.clone(),
            rates: Rates {
                control_hz: (1.0 / go2::PHYSICS_DT) as f32,
                telemetry_hz: (1.0 / (go2::PHYSICS_DT * TELEMETRY_DECIMATION as f64)) as f32,
                cloud_hz: lidar_hz as f32,
                perception_hz: self.hub.cfg.perception_hz as f32,
            },
            capabilities: self.capabilities(),
        };
        if let Some(frame) = hub::encode(&ServerMsg::Hello(hello)) {
            self.hub.hello.send_replace(Some(frame));
        }
    }

    /// Rebuilds the world (same scenario) with `seed` on this thread (after a simulation failure;
    /// the console's resets are built off it, `PendingWorld`).
    fn reset(&mut self, seed: u64) -> Result<(), crate::sim::SimError> {
        let robot = SimRobot::from_scenario(&self.scenario, seed)?;
        self.install_world(robot, seed);
        Ok(())
    }

    /// Installs a freshly built world of `seed` behind the base state `--state` names: a new world
    /// revision, Idle, no mission; the watchdog's fault is cleared with the old world.
    fn install_world(&mut self, sim: SimRobot, seed: u64) {
        let robot = crate::estimation::mission_robot(sim, self.hub.cfg.state, &self.hub.cfg.estimator);
        if self.mission.take().is_some() {
            tracing::info!("world reset: the running mission is dropped");
        }
        self.pending = None;
        self.ended = None;
        self.robot = robot;
        self.seed = seed;
        self.controller = Controller::new();
        self.draw = model::draw_model(&*self.robot);
        self.world_revision = self.world_revision.wrapping_add(1);
        self.tick = 0;
        self.last_scan_s = f64::NEG_INFINITY;
        self.rock_start_w = model::rock_w(&*self.robot);
        self.peak_fr_force_n = 0.0;
        if let Some(r) = &mut self.record {
            r.rotate(&self.hub.cfg.scenario, seed, self.world_revision);
        }
        lock(&self.hub.traces).clear();
        *lock(&self.hub.goal) = None;
        self.hub.scene.send_replace(None);
        self.publish_hello();
        // Late clients get the (now empty) history; connected ones clear on the new revision.
        self.hub.publish_msg(&ServerMsg::Traces(Traces { samples: Vec::new() }));
        if lock(&self.hub.health_fault).take().is_some() {
            tracing::info!("world reset: the watchdog's fault is cleared");
        }
        tracing::info!(seed, revision = self.world_revision, "world reset");
    }

    /// Adopts the world being built for a reset once it is ready.
    fn adopt_world(&mut self) {
        let Some(p) = &self.pending_world else { return };
        let built = match p.rx.try_recv() {
            Ok(r) => r.map_err(WorldBuildError::Sim),
            Err(std::sync::mpsc::TryRecvError::Empty) => return,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => Err(WorldBuildError::Vanished),
        };
        let Some(p) = self.pending_world.take() else { return };
        let outcome = match built {
            Ok(robot) => {
                self.install_world(robot, p.seed);
                Outcome::Accepted(self.controller.mode())
            }
            Err(e) => Outcome::Refused(format!("reset failed: {e}")),
        };
        Self::reply(&p.reply, p.id, outcome);
    }

    /// The mode now (the mission's while one runs).
    fn mode(&self) -> Mode {
        self.mission.as_ref().map_or_else(|| self.controller.mode(), Mission::mode)
    }

    /// An operator request to whichever controller is in command.
    fn operator_request(&mut self, r: Request) {
        match &mut self.mission {
            Some(m) => m.operator_request(r),
            None => self.controller.submit(r, RequestSource::Operator),
        }
    }

    /// Damps the robot (SoftAbort; a mission aborts) unless it is at rest already.
    fn damp(&mut self, why: &str) {
        if matches!(self.mode(), Mode::Idle | Mode::Killed | Mode::Damping) {
            return;
        }
        tracing::warn!(reason = why, mode = ?self.mode(), "damping the robot");
        self.cmd_vel_until_s = f64::NEG_INFINITY;
        match &mut self.mission {
            Some(m) => m.abort(why),
            None => self.controller.submit(Request::SoftAbort, RequestSource::Operator),
        }
    }

    /// The kill lane: the kills since the last tick go to the controller before anything else.
    fn take_kills(&mut self) -> Kills {
        let Some(kills) = self.hub.take_kills() else { return Vec::new() };
        self.operator_request(Request::Kill);
        self.cmd_vel_until_s = f64::NEG_INFINITY;
        // A kill also cancels the worlds being built: none may replace the killed robot later.
        if let Some(p) = self.pending_world.take() {
            Self::reply(&p.reply, p.id, Outcome::Refused("reset cancelled by a kill".into()));
        }
        if let Some((_, id, reply)) = self.pending.take() {
            Self::reply(&reply, id, Outcome::Refused("mission start cancelled by a kill".into()));
        }
        kills
    }

    /// Answers this tick's kills from its verdict.
    fn answer_kills(kills: Kills, report: &TickReport) {
        if kills.is_empty() {
            return;
        }
        let outcome = if report.decision.applied.is_some_and(|a| a.request == Request::Kill) {
            Outcome::Accepted(report.mode)
        } else {
            match report.decision.refused.iter().find(|(s, _)| s.request == Request::Kill) {
                Some((_, why)) => Outcome::Refused(why.to_string()),
                None => Outcome::Refused("no verdict for this kill".into()),
            }
        };
        for (id, reply) in kills {
            Self::reply(&reply, id, outcome.clone());
        }
    }

    /// The deadman: heartbeats of the lease holder (any holder's: a console that takes over or
    /// comes back carries on) seen by this tick, and what their silence does.
    fn deadman(&mut self, now_s: f64) {
        let hb = self.hub.heartbeats.load(Ordering::Relaxed);
        if hb != self.deadman.seen {
            self.deadman.seen = hb;
            self.deadman.last_s = now_s;
            if let Some(t) = self.deadman.tripped_s.take() {
                tracing::info!(after_s = now_s - t, "operator link back");
            }
        }
        let link = &self.hub.cfg.link;
        let mode = self.mode();
        let active = self.mission.as_ref().is_some_and(|m| !m.phase().is_terminal()) || matches!(mode, Mode::Walking | Mode::Pedipulation);
        let silent_s = now_s - self.deadman.last_s;
        match self.deadman.tripped_s {
            None if active && silent_s > link.deadman_s => {
                let holder = self.hub.lease_status().holder.map_or_else(|| "nobody holds control (the operator's console left)".to_string(), |h| format!("{} went silent", h.label()));
                let why = format!("link lost: no heartbeat for {silent_s:.2} s in {}; {holder}", mode.label());
                let did = match &mut self.mission {
                    Some(m) => {
                        m.stop_standing(&why);
                        "the mission stopped, the robot stands"
                    }
                    None => {
                        self.controller.submit(Request::Stand, RequestSource::Operator);
                        "zero velocity, Standing"
                    }
                };
                self.cmd_vel_until_s = f64::NEG_INFINITY;
                self.deadman.tripped_s = Some(now_s);
                self.deadman.damped = false;
                let message = format!("{why}: {did}; Damping unless the link is back within {} s", link.deadman_damping_s);
                self.hub.note_link_lost(LinkLost { count: 0, last_heartbeat_s: self.deadman.last_s, tripped_s: now_s, message });
            }
            Some(t) if !self.deadman.damped && now_s - t > link.deadman_damping_s => {
                self.deadman.damped = true;
                let why = format!("link lost: not back within {} s", link.deadman_damping_s);
                self.damp(&why);
                self.hub.note_link_lost(LinkLost { count: 0, last_heartbeat_s: self.deadman.last_s, tripped_s: t, message: format!("{why}: Damping") });
            }
            _ => {}
        }
    }

    /// The loop's watchdog: a tick `late_s` late (beyond `stall_ms`) damps the robot and fails
    /// `/api/health`.
    fn stalled(&mut self, late_s: f64) {
        let why = format!("control loop stalled: tick {} woke {:.1} ms late (limit {} ms)", self.tick, late_s * 1e3, self.hub.cfg.link.stall_ms);
        self.hub.fault(why.clone());
        self.damp(&why);
    }

    fn reply(to: &tokio::sync::mpsc::Sender<axum::body::Bytes>, id: u32, outcome: Outcome) {
        if let Some(frame) = hub::encode(&ServerMsg::Reply(Reply { id, outcome })) {
            // A client whose reply queue is full or gone loses the reply, never the loop's time.
            to.try_send(frame).ok();
        }
    }

    /// Takes the queued commands: requests go to the controller, the rest are handled here.
    fn drain_commands(&mut self, now_s: f64) -> Vec<Waiting> {
        let mut waiting = Vec::new();
        while let Ok(PendingCommand { id, cmd, reply }) = self.commands.try_recv() {
            match cmd {
                Command::Request(request) => match &mut self.mission {
                    Some(m) => match live_mission::route(request, m.phase(), m.awaiting()) {
                        Route::Confirm(c) => {
                            m.confirm(c);
                            tracing::info!(confirmation = ?c, "mission confirmation from the console");
                            Self::reply(&reply, id, Outcome::Accepted(m.mode()));
                        }
                        Route::Operator(r) => {
                            m.operator_request(r);
                            waiting.push(Waiting { id, request: r, reply });
                        }
                        Route::Refuse(why) => Self::reply(&reply, id, Outcome::Refused(why)),
                    },
                    None => {
                        self.controller.submit(request, RequestSource::Operator);
                        waiting.push(Waiting { id, request, reply });
                    }
                },
                Command::MissionStart => {
                    if self.mission.is_some() || self.pending.is_some() {
                        Self::reply(&reply, id, Outcome::Refused("a mission is already running (Abort mission first)".into()));
                        continue;
                    }
                    let cfg = live_mission::live_config(&self.hub.cfg.mission, self.hub.cfg.mission_locomotion.as_deref());
                    let state = (self.hub.cfg.state, self.hub.cfg.estimator.clone());
                    match Pending::spawn(self.scenario.clone(), self.hub.cfg.scenario.clone(), self.seed, cfg, state) {
                        // Answered once the mission is built (see `adopt_mission`).
                        Ok(p) => self.pending = Some((p, id, reply)),
                        Err(why) => Self::reply(&reply, id, Outcome::Refused(why.to_string())),
                    }
                }
                Command::MissionAbort => match &mut self.mission {
                    Some(m) => {
                        m.abort("operator aborted the mission from the console");
                        Self::reply(&reply, id, Outcome::Accepted(m.mode()));
                    }
                    None => Self::reply(&reply, id, Outcome::Refused(NO_MISSION.into())),
                },
                Command::ResetScenario { seed } => {
                    let min_s = self.hub.cfg.link.reset_min_interval_s;
                    if self.robot.sim().is_none() {
                        Self::reply(&reply, id, Outcome::Refused("a real robot has no world to reset".into()));
                    } else if self.pending_world.is_some() {
                        Self::reply(&reply, id, Outcome::Refused("a reset is already being built".into()));
                    } else if self.last_reset.is_some_and(|t| t.elapsed().as_secs_f64() < min_s) {
                        Self::reply(&reply, id, Outcome::Refused(format!("world resets are limited to one every {min_s} s")));
                    } else {
                        // Answered once the world is built (see `adopt_world`).
                        match PendingWorld::spawn(self.scenario.clone(), seed.unwrap_or(self.seed), id, reply.clone()) {
                            Ok(p) => {
                                self.pending_world = Some(p);
                                self.last_reset = Some(Instant::now());
                            }
                            Err(why) => Self::reply(&reply, id, Outcome::Refused(why.to_string())),
                        }
                    }
                }
                Command::TakeControl | Command::ReleaseControl | Command::AnswerTakeover { .. } => {
                    Self::reply(&reply, id, Outcome::Refused("the lease is the connection's, not the loop's".into()));
                }
                Command::Velocity { .. } if self.mission.is_some() => {
                    Self::reply(&reply, id, Outcome::Refused("a mission is running: its navigation policy commands the velocity".into()));
                }
                Command::Velocity { vx, vy, wz } => {
                    // The same bounds and mode check the console shows (felis_shared::protocol).
                    let mode = self.controller.mode();
                    match protocol::velocity_refusal(mode, [vx, vy, wz]) {
                        Some(why) => Self::reply(&reply, id, Outcome::Refused(why)),
                        None => {
                            self.cmd_vel = [vx as f64, vy as f64, wz as f64];
                            self.cmd_vel_until_s = now_s + VELOCITY_TIMEOUT_S;
                            Self::reply(&reply, id, Outcome::Accepted(mode));
                        }
                    }
                }
                Command::Replay(_) => Self::reply(&reply, id, Outcome::Refused(NOT_A_REPLAY.into())),
            }
        }
        waiting
    }

    /// Answers the requests of this tick from its decision (`refused` is in submission order).
    fn answer(waiting: Vec<Waiting>, report: &TickReport) {
        let mut applied = report.decision.applied;
        let mut refused = report.decision.refused.iter();
        for w in waiting {
            let outcome = if applied.is_some_and(|a| a.request == w.request) {
                applied = None;
                Outcome::Accepted(report.mode)
            } else {
                match refused.next() {
                    Some((_, why)) => Outcome::Refused(why.to_string()),
                    None => Outcome::Refused("no verdict for this request".into()),
                }
            };
            Self::reply(&w.reply, w.id, outcome);
        }
    }

    /// The policy's action for this tick (every 4th tick, when a policy is loaded).
    fn policy_step(&mut self, now_s: f64, source: &mut Prepared, driver: &mut Option<(OnnxPolicy, LocomotionDriver)>) {
        let Some((policy, driver)) = driver.as_mut() else { return };
        if !self.tick.is_multiple_of(POLICY_DECIMATION as u64) {
            return;
        }
        let cmd = if now_s <= self.cmd_vel_until_s { self.cmd_vel } else { [0.0; 3] };
        source.0 = Some(
            driver
                .act(policy, &self.robot.base_state(), &cmd)
                .map(|c| Action { time_s: now_s, targets: c.q.to_vec() })
                .map_err(|e| ActionError::Inference(e.to_string())),
        );
    }

    /// Runs until the hub says stop.
    pub fn run(mut self) {
        let mut driver = self.policy.take().map(|p| (p, LocomotionDriver::new(LocomotionLayout::Locomotion)));
        let mut source = Prepared::default();
        let mut clock = Clock::wall(go2::PHYSICS_DT);
        let mut lateness: Vec<f64> = Vec::with_capacity(256);
        let mut busy_max = Duration::ZERO;
        let mut stats = LoopStats::default();
        let mut last_revision = self.world_revision;
        // Ticks left once the server stops (the robot is damped first).
        let mut exit_ticks: Option<u32> = None;
        loop {
            if self.hub.stopping() {
                match exit_ticks {
                    None => {
                        self.damp("the server is stopping");
                        exit_ticks = Some(EXIT_TICKS);
                    }
                    Some(0) => break,
                    Some(n) => exit_ticks = Some(n - 1),
                }
            }
            let started = Instant::now();
            let stall_ms = self.hub.inject_stall_ms.swap(0, Ordering::Relaxed);
            if stall_ms > 0 {
                std::thread::sleep(Duration::from_millis(stall_ms));
            }
            let wall_s = clock.now_s();
            let now_s = wall_s + self.time_offset_s;
            let kills = self.take_kills();
            let waiting = self.drain_commands(now_s);
            self.adopt_mission();
            self.adopt_world();
            self.deadman(now_s);
            if self.world_revision != last_revision || self.robot_swapped {
                self.watchdog_grace = self.watchdog_grace.max(WATCHDOG_GRACE_SWAP);
                last_revision = self.world_revision;
                self.robot_swapped = false;
                if let Some((_, d)) = driver.as_mut() {
                    d.reset();
                }
            }
            if self.mission.is_some() {
                self.mission_tick(waiting, kills, wall_s);
            } else {
                self.policy_step(now_s, &mut source, &mut driver);
                let report = self.controller.step(now_s, self.robot.low_state(), &mut source, &mut NoPolicy);
                Self::answer(waiting, &report);
                Self::answer_kills(kills, &report);
                if report.mode != Mode::Walking {
                    // A velocity command never outlives Walking (it would start the next walk moving).
                    self.cmd_vel_until_s = f64::NEG_INFINITY;
                }
                if let Err(e) = self.robot.send(&report.cmd) {
                    tracing::error!(error = %e, mode = ?report.mode, "LowCmd refused by the robot");
                }
                if let Err(e) = self.robot.advance() {
                    if self.robot.sim().is_none() {
                        // The bridge damps the robot itself; the controller follows it into Damping.
                        self.damp(&e.to_string());
                        continue;
                    }
                    tracing::error!(error = %e, "simulation failed; resetting the world");
                    if let Err(e) = self.reset(self.seed) {
                        tracing::error!(error = %e, "reset failed; stopping the simulation");
                        return;
                    }
                    continue;
                }
                if let (Some(r), Some(sim)) = (&mut self.record, self.robot.sim()) {
                    r.tick(&sim.truth(), &report, self.controller.last_fault());
                }
                self.note_rock_force();
                if self.tick.is_multiple_of(TELEMETRY_DECIMATION) {
                    self.publish_telemetry(&report, now_s);
                }
                self.maybe_scan();
            }
            self.tick += 1;
            stats.ticks += 1;
            busy_max = busy_max.max(started.elapsed());
            if let Some(late) = clock.wait_next() {
                if late > go2::PHYSICS_DT {
                    stats.overruns += 1;
                }
                if self.watchdog_grace > 0 {
                    self.watchdog_grace -= 1;
                } else if late * 1e3 > self.hub.cfg.link.stall_ms {
                    self.stalled(late);
                }
                lateness.push(late);
            }
            if lateness.len() >= 200 {
                if let Some(j) = jitter_summary(&lateness) {
                    stats.lateness_p50_us = j.p50_us as f32;
                    stats.lateness_p99_us = j.p99_us as f32;
                }
                stats.busy_max_us = busy_max.as_secs_f64() as f32 * 1e6;
                busy_max = Duration::ZERO;
                lateness.clear();
                *lock(&self.hub.loop_stats) = stats;
            } else {
                lock(&self.hub.loop_stats).ticks = stats.ticks;
            }
        }
        tracing::info!(ticks = stats.ticks, "simulation thread stopped");
        self.hub.loop_finished.store(true, Ordering::SeqCst);
    }

    /// Adopts the mission being built once it is ready (a new world revision on the console), or
    /// answers why it could not be built.
    fn adopt_mission(&mut self) {
        let Some(built) = self.pending.as_ref().and_then(|(p, _, _)| p.poll()) else { return };
        let Some((_, id, reply)) = self.pending.take() else { return };
        let m = match built {
            Ok(m) => m,
            Err(why) => {
                tracing::warn!(reason = %why, "mission not started");
                Self::reply(&reply, id, Outcome::Refused(format!("mission not started: {why}")));
                return;
            }
        };
        self.draw = model::draw_model(m.robot());
        self.rock_start_w = model::rock_w(m.robot());
        self.peak_fr_force_n = 0.0;
        self.world_revision = self.world_revision.wrapping_add(1);
        self.cmd_vel_until_s = f64::NEG_INFINITY;
        self.ended = None;
        self.mission_perceptions = 0;
        if let Some(r) = &mut self.record {
            r.rotate(&self.hub.cfg.scenario, self.seed, self.world_revision);
        }
        lock(&self.hub.traces).clear();
        *lock(&self.hub.goal) = None;
        self.hub.scene.send_replace(None);
        let mode = m.mode();
        self.mission = Some(m);
        self.robot_swapped = true;
        self.publish_hello();
        self.hub.publish_msg(&ServerMsg::Traces(Traces { samples: Vec::new() }));
        tracing::info!(revision = self.world_revision, "mission started");
        Self::reply(&reply, id, Outcome::Accepted(mode));
    }

    /// One mission tick: the mission steps its world and FSM; its requests' verdicts, telemetry,
    /// perception and plan go out; at its end the loop takes its robot and controller over.
    fn mission_tick(&mut self, waiting: Vec<Waiting>, kills: Kills, wall_s: f64) {
        let Some(m) = self.mission.as_mut() else { return };
        if !m.is_recording()
            && let Some(h) = self.record.as_mut().and_then(|r| r.handle_for(self.world_revision))
        {
            m.record_events_to(h);
        }
        m.tick();
        let report = m.last_report().cloned();
        if let Some(report) = &report {
            Self::answer(waiting, report);
            Self::answer_kills(kills, report);
            if let (Some(r), Some(sim)) = (&mut self.record, m.sim()) {
                r.tick(&sim.truth(), report, m.controller().last_fault());
            }
        }
        let now_s = m.now_s();
        self.note_rock_force();
        self.stream_mission_perception();
        if let Some(report) = &report
            && self.tick.is_multiple_of(TELEMETRY_DECIMATION)
        {
            self.publish_telemetry(report, now_s);
        }
        if self.mission.as_ref().is_some_and(Mission::finished)
            && let Some(m) = self.mission.take()
        {
            let phase = live_mission::stage(m.phase(), m.failure());
            let why = m.failure().map(|f| f.to_string());
            tracing::info!(?phase, reason = why.as_deref().unwrap_or(""), "mission ended; the loop goes on with its robot");
            if let Some(r) = &mut self.record {
                r.mission_ended(m.trial_metrics());
            }
            self.ended = Some((phase, why));
            // Controller time goes on from the mission's.
            self.time_offset_s = m.now_s() - wall_s;
            let (robot, controller) = m.into_parts();
            self.robot = robot;
            self.controller = controller;
            self.robot_swapped = true;
            self.last_scan_s = f64::NEG_INFINITY;
        }
    }

    /// Streams the mission's newest perception run: the labelled cloud and the scene of the plan
    /// the mission follows (goal, contact points, spline).
    fn stream_mission_perception(&mut self) {
        let Some(m) = &self.mission else { return };
        let (run, n) = m.last_perception();
        if n == self.mission_perceptions {
            return;
        }
        self.mission_perceptions = n;
        let Some(run) = run else { return };
        self.mission_scene_revision = self.mission_scene_revision.wrapping_add(1);
        // The mission's own pipeline settings: the goal sphere's height and the spline's samples
        // follow a `--config` as the plan does.
        let scene = super::scene::scene_for(run, m.plan(), &m.config().pipeline, self.mission_scene_revision, m.now_s(), 0.0);
        let labels = super::scene::labels_of(run);
        let points: Vec<[f32; 3]> = run.perception.cloud.points.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect();
        let origin = m.robot().base_state().p_base_w.map(|v| v as f32);
        self.hub.publish_msg(&ServerMsg::Cloud(protocol::PointCloud::quantise(m.now_s(), origin, &points, &labels, protocol::LabelSource::Perceived)));
        *lock(&self.hub.goal) = scene.goal;
        if let Some(frame) = hub::encode(&ServerMsg::Scene(scene)) {
            self.hub.scene.send_replace(Some(frame));
        }
    }

    /// The mission's phase, awaited button, failure and FR-foot target for the console.
    fn mission_view(&self) -> (MissionStage, Option<Request>, Option<String>, Option<[f64; 3]>) {
        match (&self.mission, &self.ended) {
            (Some(m), _) => (
                live_mission::stage(m.phase(), m.failure()),
                m.awaiting().map(live_mission::request_of),
                m.failure().map(|f| f.to_string()),
                m.foot_target_w(),
            ),
            (None, Some((phase, why))) => (*phase, None, why.clone(), None),
            (None, None) => (MissionStage::Idle, None, None, None),
        }
    }

    fn maybe_scan(&mut self) {
        let t = self.robot.low_state().time_s;
        if t - self.last_scan_s < self.robot.lidar_period_s() - 1e-9 {
            return;
        }
        self.last_scan_s = t;
        let scan = self.robot.lidar_scan();
        if let Some(r) = &mut self.record {
            r.lidar(&scan);
        }
        let state = self.robot.base_state();
        let job = CloudJob {
            time_s: scan.time_s,
            points_w: scan.points_w,
            p_base_w: state.p_base_w,
            q_base_w: state.q_base_w,
            world_revision: self.world_revision,
        };
        match self.clouds.try_send(job) {
            Ok(()) => {}
            Err(TrySendError::Full(_)) => {
                self.hub.clouds_skipped.fetch_add(1, Ordering::Relaxed);
            }
            Err(TrySendError::Disconnected(_)) => {}
        }
    }

    /// The FR-leg/rock force of this tick into the streamed peak: every 5 ms tick, as the mission's
    /// report takes it, not only the telemetry ticks.
    fn note_rock_force(&mut self) {
        let now_n = match &self.mission {
            Some(m) => m.fr_rock_force_n(),
            None => self.robot.sim().map_or(0.0, |s| s.world().contact_forces().fr_rock_n()),
        };
        self.peak_fr_force_n = self.peak_fr_force_n.max(now_n);
    }

    fn publish_telemetry(&mut self, report: &TickReport, now_s: f64) {
        let (phase, awaiting, failure, foot_target_w) = self.mission_view();
        let (robot, last_fault) = match &self.mission {
            Some(m) => (m.robot(), m.controller().last_fault()),
            None => (&*self.robot, self.controller.last_fault()),
        };
        // The base as the robot reports it; the rock's force, its position and the bodies' poses
        // for drawing are the simulator's (sim-only: none on a real robot).
        let base_state = robot.base_state();
        let truth = robot.sim().map(SimRobot::truth);
        let fr_rock_force_n = truth.as_ref().map_or(0.0, |t| t.fr_rock_force_n);
        let p_rock_w = truth.as_ref().and_then(|t| t.p_rock_w);
        let state = robot.low_state();
        let arr3 = |a: &[f64; 3]| a.map(|v| v as f32);
        let cmd_vel = if now_s <= self.cmd_vel_until_s { self.cmd_vel } else { [0.0; 3] };
        self.peak_fr_force_n = self.peak_fr_force_n.max(fr_rock_force_n);
        let base = Pose { p: arr3(&base_state.p_base_w), q_wxyz: base_state.q_base_w.map(|v| v as f32) };
        let robot = RobotState {
            base,
            v_base_b: arr3(&base_state.v_base_b),
            w_base_b: arr3(&base_state.w_base_b),
            cmd_vel: arr3(&cmd_vel),
            q: state.q.map(|v| v as f32),
            dq: state.dq.map(|v| v as f32),
            foot_force: state.foot_force.map(|v| v as f32),
            fr_foot_force_n: fr_rock_force_n as f32,
            feet_w: base_state.p_feet_w.map(|p| arr3(&p)),
            fr_foot_target_w: foot_target_w.map(|p| arr3(&p)),
            geom_poses: robot.sim().map_or_else(Vec::new, |sim| self.draw.poses(sim.world())),
        };
        let allowed = fsm::allowed_requests(report.mode, &report.status, RequestSource::Operator);
        let last_fault = last_fault.map(FaultInfo::from);
        let control = ControlStatus {
            mode: report.mode,
            allowed: allowed.clone(),
            last_fault: last_fault.clone(),
            good_stand: report.status.good_stand,
            walking_ready: report.status.walking_ready,
            pedipulation_ready: report.status.pedipulation_ready,
            autonomy_armed: report.status.autonomy_armed,
        };
        let goal = *lock(&self.hub.goal);
        let yaw = base_state.yaw_rad;
        let fr = base_state.p_feet_w[go2::FR_FOOT];
        let foot_target_err = foot_target_w.map(|t| ((t[0] - fr[0]).powi(2) + (t[1] - fr[1]).powi(2) + (t[2] - fr[2]).powi(2)).sqrt() as f32);
        let metrics = MissionMetrics {
            goal_distance_m: goal.map(|g| ((g.p_w[0] as f64 - base_state.p_base_w[0]).hypot(g.p_w[1] as f64 - base_state.p_base_w[1])) as f32),
            goal_heading_err_rad: goal.map(|g| crate::sim::scenario::wrap_angle(g.yaw_w as f64 - yaw) as f32),
            rock_displacement_m: match (self.rock_start_w, p_rock_w) {
                (Some(a), Some(b)) => Some((a[0] - b[0]).hypot(a[1] - b[1]) as f32),
                _ => None,
            },
            peak_fr_force_n: self.peak_fr_force_n as f32,
            foot_target_err_m: foot_target_err,
            awaiting,
            failure,
        };
        let sent_unix_us = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_micros() as u64);
        let telemetry = Telemetry {
            tick: report.tick,
            time_s: now_s,
            sent_unix_us,
            robot,
            control,
            mission_stage: phase,
            metrics,
        };
        let mission = telemetry.metrics.clone();
        let trace = TraceSample {
            time_s: now_s,
            fr_foot_w: arr3(&fr),
            fr_force_n: fr_rock_force_n as f32,
            foot_target_err_m: foot_target_err,
            vx: [base_state.v_base_b[0] as f32, cmd_vel[0] as f32],
        };
        let api = ApiState {
            scenario: self.hub.cfg.scenario.clone(),
            seed: self.seed,
            world_revision: self.world_revision,
            tick: report.tick,
            time_s: now_s,
            mode: report.mode,
            allowed_requests: allowed
                .iter()
                .map(|v| ApiVerdict { request: v.request, allowed: v.is_allowed(), reason: v.refusal.as_ref().map(|r| r.to_string()) })
                .collect(),
            mission_phase: phase.phase(),
            mission_stage: phase.label(),
            mission,
            mission_preset: Some(self.hub.cfg.mission.preset),
            robot_pose: ApiPose { p: base.p, q_wxyz: base.q_wxyz, yaw_rad: yaw as f32 },
            last_fault,
            control_loop: *lock(&self.hub.loop_stats),
            clients: self.hub.client_count() as u32,
            lease: self.hub.lease_status(),
            replay: None,
            recording: lock(&self.hub.recording).clone(),
            robot: self.robot.link().unwrap_or_else(in_process_link),
        };
        // The state is in place before the frame goes out: a client that saw tick N finds at least N in
        // `/api/state`.
        *lock(&self.hub.api_state) = Some(api);
        self.hub.publish_msg(&ServerMsg::Telemetry(telemetry));
        self.hub.push_trace(trace);
        if report.mode != report.prev_mode && report.mode == Mode::Killed {
            tracing::warn!("robot killed from the console");
        }
    }
}
