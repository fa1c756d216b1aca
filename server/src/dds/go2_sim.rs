//! `felis go2-sim`: the simulated Go2 as a DDS peer (issue 32). Today's MuJoCo world behind the
//! topics a real Go2 serves in low-level mode (go2-facts.md §4.1), in real time: `rt/lowstate`
//! every physics step with the SDK's CRC, `rt/utlidar/cloud` in the L1's frame at the LiDAR's
//! rate, and `rt/lowcmd` obeyed only when its CRC and head are right, through the PD law of
//! unitree_mujoco (τ = τ_ff + kp (q − q_meas) + kd (dq − dq_meas), the simulator's motor model).
//! It starts lying down with the motors passive, as a Go2 whose sport mode has been released.
//!
//! Simulator truth (base and rock pose, the FR foot's contact forces) goes on `felis/truth`, a
//! topic a real robot does not have: only metrics read it.
//!
//! With `--sport` it also plays the firmware's sport mode (`dds::sport`): on from the start,
//! `rt/sportmodestate`, the sport API and the motion switcher, `rt/lowcmd` ignored until
//! ReleaseMode.
//!
//! Any Unitree SDK2 program (C++, Python, Felis' own bridge) can practise against it.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::convert::{self, FrameError};
use super::idl;
use super::sport::SportFirmware;
use super::participant::{self, DdsConfig, Reader, Writer};
use super::DdsError;
use crate::go2;
use crate::robot::{LowCmd, Robot};
use crate::sim::SimRobot;

/// The `felis/truth` sample: what only the simulator knows.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Truth {
    /// Simulation time, s.
    pub time_s: f64,
    /// Base position, world frame, m.
    pub p_base_w: [f64; 3],
    /// Base orientation, world frame, (w, x, y, z).
    pub q_base_w: [f64; 4],
    /// Whether the world has a rock (the rock fields are zero otherwise).
    pub has_rock: bool,
    /// Rock centroid, world frame, m.
    pub p_rock_w: [f64; 3],
    /// Rock orientation, world frame, (w, x, y, z).
    pub q_rock_w: [f64; 4],
    /// The FR foot's force sensor, N (the normal contact force on the foot geom).
    pub fr_foot_sensor_n: f64,
    /// The rock's force on the FR lower leg, N.
    pub fr_rock_n: f64,
    /// The rock's force on the FR foot geom alone, N.
    pub fr_foot_rock_n: f64,
    /// The training's fall rule holds now.
    pub fallen: bool,
}

/// `felis/truth`'s DDS type name.
pub const TRUTH_TYPE: &str = "felis::msg::dds_::Truth_";

impl Truth {
    /// The truth of `sim` now.
    pub fn of(sim: &SimRobot) -> Self {
        let t = sim.truth();
        let c = sim.world().contact_forces();
        Self {
            time_s: t.time_s,
            p_base_w: t.p_base_w,
            q_base_w: t.q_base_w,
            has_rock: t.p_rock_w.is_some(),
            p_rock_w: t.p_rock_w.unwrap_or_default(),
            q_rock_w: t.q_rock_w.unwrap_or([1.0, 0.0, 0.0, 0.0]),
            fr_foot_sensor_n: c.fr_foot_sensor_n(),
            fr_rock_n: c.fr_rock_n(),
            fr_foot_rock_n: c.fr_foot_rock_n(),
            fallen: crate::sim::fall::fall_reason(sim.world(), &t).is_some(),
        }
    }
}

/// Counters of a run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Go2SimReport {
    /// Physics steps run.
    pub steps: u64,
    /// `rt/lowstate` samples published.
    pub lowstates: u64,
    /// `rt/utlidar/cloud` samples published.
    pub clouds: u64,
    /// Valid `rt/lowcmd` samples applied.
    pub lowcmds: u64,
    /// `rt/lowcmd` samples refused (CRC, head, non-finite), with the last reason.
    pub lowcmds_refused: u64,
    /// Why the last refused command was refused.
    pub last_refusal: Option<String>,
    /// Malformed samples dropped by the deserializer.
    pub malformed: u64,
    /// Steps that started more than one physics step late.
    pub late_steps: u64,
    /// Simulated seconds.
    pub sim_s: f64,
    /// The longest step (physics, sensors, LiDAR, publishing), ms.
    pub max_step_ms: f64,
    /// The longest LiDAR cast, ms.
    pub max_lidar_ms: f64,
    /// Sim-only: the rock's centroid when the run began, world frame, m.
    pub rock_start_w: Option<[f64; 3]>,
    /// Sim-only: the rock's centroid now, world frame, m.
    pub rock_now_w: Option<[f64; 3]>,
    /// Sim-only: how far the rock moved over the ground, m.
    pub rock_displacement_m: Option<f64>,
    /// Sim-only: the largest force of the rock on the FR lower leg, N.
    pub fr_rock_peak_n: f64,
}

/// How [`Go2Sim::run`] runs.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Stop after this many simulated seconds.
    pub seconds: Option<f64>,
    /// One physics step per command once a controller commands.
    pub lockstep: bool,
    /// Stop once commands have come and then none for this long (the controller is done).
    pub until_idle: Option<Duration>,
}

/// The simulated Go2 on DDS.
pub struct Go2Sim {
    sim: SimRobot,
    lowstate_w: Writer<idl::LowState>,
    cloud_w: Writer<idl::PointCloud2>,
    truth_w: Writer<Truth>,
    lowcmd_r: Reader<idl::LowCmd>,
    pending: Option<LowCmd>,
    sport: Option<SportLink>,
    lidar_every: u64,
    report: Go2SimReport,
    _dp: rustdds::DomainParticipant,
}

/// In lockstep, how long a step waits for a command before running on in real time.
pub const LOCKSTEP_WAIT: Duration = Duration::from_secs(1);

/// The sport firmware and its topics (`--sport`).
struct SportLink {
    fw: SportFirmware,
    state_w: Writer<idl::SportModeState>,
    sport_r: Reader<idl::Request>,
    sport_w: Writer<idl::Response>,
    switcher_r: Reader<idl::Request>,
    switcher_w: Writer<idl::Response>,
}

/// Base height over the ground when lying, m.
const LYING_HEIGHT_M: f64 = 0.12;
/// Seconds the passive robot settles onto the ground before the first `LowState`.
const SETTLE_S: f64 = 1.0;

impl Go2Sim {
    /// `sim` on DDS as `cfg` says, laid down with the motors off.
    pub fn new(mut sim: SimRobot, cfg: &DdsConfig) -> Result<Self, DdsError> {
        lie_down(&mut sim);
        let dp = participant::participant(cfg)?;
        let lidar_every = (sim.lidar_period_s() / go2::PHYSICS_DT).round().max(1.0) as u64;
        Ok(Self {
            lowstate_w: participant::writer(&dp, participant::TOPIC_LOW_STATE, idl::LOW_STATE)?,
            cloud_w: participant::writer(&dp, participant::TOPIC_LIDAR_CLOUD, idl::POINT_CLOUD2)?,
            truth_w: participant::writer(&dp, participant::TOPIC_TRUTH, TRUTH_TYPE)?,
            lowcmd_r: participant::reader(&dp, participant::TOPIC_LOW_CMD, idl::LOW_CMD, 4)?,
            pending: None,
            sport: None,
            sim,
            lidar_every,
            report: Go2SimReport::default(),
            _dp: dp,
        })
    }

    /// Serves sport mode too, on from the start (`felis go2-sim --sport`): the sport API and the
    /// motion switcher on `rt/api/.../request`, `rt/sportmodestate`; `policy` is the gait.
    pub fn with_sport(mut self, policy: Option<crate::policy::onnx::OnnxPolicy>) -> Result<Self, DdsError> {
        let dp = &self._dp;
        self.sport = Some(SportLink {
            fw: SportFirmware::new(policy),
            state_w: participant::writer(dp, participant::TOPIC_SPORT_MODE_STATE, idl::SPORT_MODE_STATE)?,
            sport_r: participant::reader(dp, participant::TOPIC_SPORT_REQUEST, idl::REQUEST, 16)?,
            sport_w: participant::writer(dp, participant::TOPIC_SPORT_RESPONSE, idl::RESPONSE)?,
            switcher_r: participant::reader(dp, participant::TOPIC_MOTION_SWITCHER_REQUEST, idl::REQUEST, 16)?,
            switcher_w: participant::writer(dp, participant::TOPIC_MOTION_SWITCHER_RESPONSE, idl::RESPONSE)?,
        });
        Ok(self)
    }

    /// Whether sport mode is on (never without `--sport`).
    pub fn sport_mode_on(&self) -> bool {
        self.sport.as_ref().is_some_and(|s| s.fw.on)
    }

    /// Answers the sport and motion-switcher requests waiting, and gives sport mode's command for
    /// this step when it is on.
    fn serve_sport(&mut self) -> Option<LowCmd> {
        let link = self.sport.as_mut()?;
        let now_s = self.sim.world().time();
        let mut requests = Vec::new();
        participant::drain(&mut link.switcher_r, |r| requests.push(r));
        for r in requests.drain(..) {
            let (code, data) = link.fw.switcher_request(&r);
            tracing::info!(api = r.header.identity.api_id, code, "go2-sim: motion switcher");
            let _ = link.switcher_w.write(response(&r, code, data), None);
        }
        participant::drain(&mut link.sport_r, |r| requests.push(r));
        for r in requests {
            let code = link.fw.sport_request(&r, &self.sim, now_s);
            let _ = link.sport_w.write(response(&r, code, String::new()), None);
        }
        if !link.fw.on {
            return None;
        }
        if self.report.steps.is_multiple_of(2) {
            let _ = link.state_w.write(link.fw.state(&self.sim, now_s), None);
        }
        Some(link.fw.command(&self.sim, now_s))
    }

    /// The simulated robot.
    pub fn sim(&self) -> &SimRobot {
        &self.sim
    }

    /// Takes the commands waiting on `rt/lowcmd`, keeping the newest valid one for the next step.
    fn poll_commands(&mut self) {
        let report = &mut self.report;
        let pending = &mut self.pending;
        report.malformed += participant::drain(&mut self.lowcmd_r, |m| match convert::low_cmd_from_idl(&m) {
            Ok(cmd) => {
                report.lowcmds += 1;
                *pending = Some(cmd);
            }
            Err(e) => refuse(report, &e),
        }) as u64;
    }

    /// One physics step: apply the newest valid command, step, publish.
    pub fn step(&mut self) -> Result<(), DdsError> {
        let began = Instant::now();
        self.poll_commands();
        if let Some(sport_cmd) = self.serve_sport() {
            if self.pending.take().is_some() {
                refuse(&mut self.report, &FrameError::SportMode);
            }
            self.pending = Some(sport_cmd);
        }
        if let Some(cmd) = self.pending.take()
            && let Err(e) = self.sim.send(&cmd)
        {
            refuse(&mut self.report, &FrameError::NonFinite("motor command"));
            tracing::warn!("go2-sim: command refused by the simulator: {e}");
        }
        self.sim.advance().map_err(|e| DdsError::Write { topic: "simulator", reason: e.to_string() })?;
        self.report.steps += 1;
        let time_s = self.sim.world().time();
        let tick = (time_s * 1000.0).round() as u32;
        let ls = convert::low_state_to_idl(self.sim.low_state(), tick);
        write(&self.lowstate_w, ls, participant::TOPIC_LOW_STATE)?;
        self.report.lowstates += 1;
        let truth = Truth::of(&self.sim);
        if truth.has_rock {
            let start = *self.report.rock_start_w.get_or_insert(truth.p_rock_w);
            self.report.rock_now_w = Some(truth.p_rock_w);
            self.report.rock_displacement_m = Some((truth.p_rock_w[0] - start[0]).hypot(truth.p_rock_w[1] - start[1]));
        }
        self.report.fr_rock_peak_n = self.report.fr_rock_peak_n.max(truth.fr_rock_n);
        write(&self.truth_w, truth, participant::TOPIC_TRUTH)?;
        if self.report.steps.is_multiple_of(self.lidar_every) {
            let scan = self.sim.lidar_scan();
            self.report.max_lidar_ms = self.report.max_lidar_ms.max(scan.cast_wall_s * 1e3);
            write(&self.cloud_w, convert::cloud_to_idl(&scan.points_b, time_s), participant::TOPIC_LIDAR_CLOUD)?;
            self.report.clouds += 1;
        }
        self.report.sim_s = time_s;
        self.report.max_step_ms = self.report.max_step_ms.max(began.elapsed().as_secs_f64() * 1e3);
        Ok(())
    }

    /// Runs until `stop` is set or `opts` says: in real time, or with `opts.lockstep` one physics
    /// step per `rt/lowcmd` once a controller commands (free-running in real time again when none
    /// has come for [`LOCKSTEP_WAIT`]), so a controller slower than real time, on a loaded machine
    /// or in a debugger, still sees the dynamics it would at speed.
    pub fn run(&mut self, opts: &RunOptions, stop: &AtomicBool) -> Result<Go2SimReport, DdsError> {
        let dt = Duration::from_secs_f64(go2::PHYSICS_DT);
        let start = Instant::now();
        let t0 = self.sim.world().time();
        let mut next = start;
        let mut last_cmd = (self.report.lowcmds, Instant::now());
        while !stop.load(Ordering::Relaxed) && opts.seconds.is_none_or(|s| self.sim.world().time() - t0 < s) {
            if opts.lockstep && self.report.lowcmds > 0 {
                let waited = Instant::now();
                while !self.lowcmd_waiting() && waited.elapsed() < LOCKSTEP_WAIT {
                    std::thread::sleep(Duration::from_micros(100));
                }
                next = Instant::now();
            }
            self.step()?;
            if self.report.lowcmds != last_cmd.0 {
                last_cmd = (self.report.lowcmds, Instant::now());
            } else if let Some(idle) = opts.until_idle
                && self.report.lowcmds > 0
                && last_cmd.1.elapsed() > idle
            {
                break;
            }
            next += dt;
            let now = Instant::now();
            if now > next + dt {
                self.report.late_steps += 1;
                next = now;
            } else if next > now {
                std::thread::sleep(next - now);
            }
        }
        Ok(self.report.clone())
    }

    /// A command is waiting on `rt/lowcmd`.
    fn lowcmd_waiting(&mut self) -> bool {
        self.poll_commands();
        self.pending.is_some()
    }

    /// The counters so far.
    pub fn report(&self) -> &Go2SimReport {
        &self.report
    }
}

fn response(req: &idl::Request, code: i32, data: String) -> idl::Response {
    idl::Response { header: idl::ResponseHeader { identity: req.header.identity, status: idl::ResponseStatus { code } }, data, binary: Vec::new() }
}

fn refuse(report: &mut Go2SimReport, e: &FrameError) {
    report.lowcmds_refused += 1;
    if report.last_refusal.is_none() {
        tracing::warn!("go2-sim: rt/lowcmd refused: {e}");
    }
    report.last_refusal = Some(e.to_string());
}

fn write<T: Serialize + std::fmt::Debug>(w: &Writer<T>, sample: T, topic: &'static str) -> Result<(), DdsError> {
    w.write(sample, None).map_err(|e| DdsError::Write { topic, reason: format!("{e:?}") })
}

/// Lays the robot down where it stands, folded as it sits, motors off, and lets it settle.
fn lie_down(sim: &mut SimRobot) {
    let p = sim.truth().p_base_w;
    let yaw = sim.world().base_rotation().euler_angles().2;
    let ground = sim.world().spec.ground_height(p[0], p[1]);
    sim.world_mut().reset_to(&[p[0], p[1], ground + LYING_HEIGHT_M], yaw, &go2::SIT_POS);
    let _ = sim.send(&LowCmd::off());
    for _ in 0..(SETTLE_S / go2::PHYSICS_DT) as usize {
        if sim.advance().is_err() {
            break;
        }
    }
}
