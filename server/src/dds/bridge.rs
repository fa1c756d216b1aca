//! `Go2Robot`: a Go2 over DDS behind the [`Robot`] / [`MissionRobot`] seam (issue 32; go2-facts.md
//! §1.4, §4). It reads `rt/lowstate` (CRC checked: a bad frame is dropped and counted),
//! `rt/utlidar/cloud` (from `utlidar_lidar` into the base frame) and `rt/wirelesscontroller`, and
//! publishes the command in force on `rt/lowcmd` once per control tick (200 Hz), sealed with the
//! SDK's CRC.
//!
//! Safety at this edge, whatever the controller above asks:
//! - nothing is published before the first valid `LowState` (as go2_rl_ws does);
//! - a `LowState` older than [`STALE_AFTER`] (50 ms, configurable) fails the tick and the bridge itself sends damping
//!   (kp 0, kd of Damping, no position or velocity target) until fresh state returns and the
//!   controller commands again;
//! - another program publishing on `rt/lowcmd` (a second writer's samples seen on the topic) is a
//!   fault: the bridge damps the robot, stops commanding and says which writer;
//! - while the robot publishes `rt/sportmodestate` (sport mode on) it refuses to connect (with
//!   `--release-sport` it lays the robot down and releases sport mode first), and damps if sport
//!   mode comes back;
//! - `--listen-only` subscribes and reports everything and publishes nothing.
//!
//! The base state it reports is what `LowState` alone gives (attitude, rates, joints, feet; the
//! base at the origin at its kinematic height): missions wrap it in the estimator
//! (`estimation::Estimated`), which is the robot's only source of position and velocity.

use std::time::{Duration, Instant};

use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

use super::convert;
use super::go2_sim::{Truth, TRUTH_TYPE};
use super::idl;
use super::participant::{self, DdsConfig, Reader, Writer};
use super::DdsError;
use crate::go2::{self, NUM_FEET, NUM_JOINTS};
use crate::robot::{BaseState, LowCmd, LowState, MissionRobot, Robot, RobotError};
use crate::sim::lidar::{HitObject, LidarScan};

/// A `LowState` older than this fails the tick and damps the robot.
pub const STALE_AFTER: Duration = Duration::from_millis(50);
/// How long the bridge listens for `rt/sportmodestate` before commanding, and how recent a sample
/// must be to count as sport mode on.
pub const SPORT_MODE_LISTEN: Duration = Duration::from_millis(500);
/// Sport mode's body height below which the robot counts as lying down, m.
pub const LYING_BODY_HEIGHT_M: f32 = 0.18;
/// How long [`Go2Robot::connect`] waits for the first `LowState` by default.
pub const CONNECT_TIMEOUT: Duration = Duration::from_secs(10);

/// How the bridge runs.
#[derive(Debug, Clone)]
pub struct BridgeConfig {
    /// Domain and interface.
    pub dds: DdsConfig,
    /// Subscribe and report, never publish.
    pub listen_only: bool,
    /// Wait this long for the first `LowState`.
    pub connect_timeout: Duration,
    /// A `LowState` older than this fails the tick and damps the robot ([`STALE_AFTER`] by default).
    pub stale_after: Duration,
    /// When sport mode is on: lay the robot down (sport StandDown), release sport mode (motion
    /// switcher ReleaseMode) and take over, as go2_rl_ws' motion prep does.
    pub release_sport: bool,
}

impl Default for BridgeConfig {
    fn default() -> Self {
        Self { dds: DdsConfig::default(), listen_only: false, connect_timeout: CONNECT_TIMEOUT, stale_after: STALE_AFTER, release_sport: false }
    }
}

/// The link's health, as `/api/state`'s `robot` reports it.
#[derive(Debug, Clone, Default, Serialize)]
pub struct LinkStats {
    /// `LowState` frames accepted.
    pub lowstates: u64,
    /// Accepted `LowState` frames per second over the last second, Hz.
    pub lowstate_hz: f64,
    /// Age of the newest `LowState`, ms.
    pub lowstate_age_ms: f64,
    /// Frames dropped for a CRC mismatch.
    pub crc_errors: u64,
    /// Frames dropped for other reasons (head, non-finite readings, undecodable samples).
    pub rejected: u64,
    /// `LowCmd` samples published.
    pub lowcmds_sent: u64,
    /// Clouds received.
    pub clouds: u64,
    /// Clouds refused as malformed.
    pub clouds_rejected: u64,
    /// The link is stale now (the robot is being damped by the bridge).
    pub stale: bool,
    /// Another program's writer on `rt/lowcmd`, if one was seen.
    pub foreign_lowcmd_writer: Option<String>,
    /// Publishing nothing (`--listen-only`).
    pub listen_only: bool,
}

/// The newest wireless-controller sample and when it came.
#[derive(Debug, Clone, Copy)]
pub struct Wireless {
    /// The sample.
    pub msg: idl::WirelessController,
    /// When it arrived.
    pub at: Instant,
}

/// A Go2 on DDS.
pub struct Go2Robot {
    cfg: BridgeConfig,
    start: Instant,
    state: LowState,
    last_rx: Instant,
    fresh: bool,
    cmd: LowCmd,
    commanded_since_stale: bool,
    next_tick: Instant,
    lowstate_r: Reader<idl::LowState>,
    cloud_r: Reader<idl::PointCloud2>,
    wireless_r: Reader<idl::WirelessController>,
    truth_r: Reader<Truth>,
    sport_r: Reader<idl::SportModeState>,
    sport_seen: Option<Instant>,
    sport_state: Option<idl::SportModeState>,
    lowcmd_spy: Reader<idl::LowCmd>,
    lowcmd_w: Option<Writer<idl::LowCmd>>,
    own_writer: Option<rustdds::GUID>,
    cloud: Option<(Vec<[f32; 3]>, f64)>,
    cloud_period_s: f64,
    last_cloud_s: Option<f64>,
    wireless: Option<Wireless>,
    truth: Option<Truth>,
    stats: LinkStats,
    rx_times: std::collections::VecDeque<Instant>,
    clock: RobotClock,
    _dp: rustdds::DomainParticipant,
}

impl Go2Robot {
    /// Joins the robot's topics and waits for its first valid `LowState`.
    pub fn connect(cfg: BridgeConfig) -> Result<Self, DdsError> {
        let dp = participant::participant(&cfg.dds)?;
        let lowcmd_w: Option<Writer<idl::LowCmd>> = if cfg.listen_only { None } else { Some(participant::writer(&dp, participant::TOPIC_LOW_CMD, idl::LOW_CMD)?) };
        let own_writer = lowcmd_w.as_ref().map(rustdds::RTPSEntity::guid);
        let now = Instant::now();
        let mut robot = Self {
            start: now,
            state: LowState::default(),
            last_rx: now,
            fresh: false,
            cmd: LowCmd::off(),
            commanded_since_stale: false,
            next_tick: now,
            lowstate_r: participant::reader(&dp, participant::TOPIC_LOW_STATE, idl::LOW_STATE, 8)?,
            cloud_r: participant::reader(&dp, participant::TOPIC_LIDAR_CLOUD, idl::POINT_CLOUD2, 2)?,
            wireless_r: participant::reader(&dp, participant::TOPIC_WIRELESS_CONTROLLER, idl::WIRELESS_CONTROLLER, 4)?,
            truth_r: participant::reader(&dp, participant::TOPIC_TRUTH, TRUTH_TYPE, 2)?,
            sport_r: participant::reader(&dp, participant::TOPIC_SPORT_MODE_STATE, idl::SPORT_MODE_STATE, 1)?,
            sport_seen: None,
            sport_state: None,
            lowcmd_spy: participant::reader(&dp, participant::TOPIC_LOW_CMD, idl::LOW_CMD, 16)?,
            lowcmd_w,
            own_writer,
            cloud: None,
            cloud_period_s: 0.1,
            last_cloud_s: None,
            wireless: None,
            truth: None,
            stats: LinkStats { listen_only: cfg.listen_only, ..Default::default() },
            rx_times: Default::default(),
            clock: RobotClock::default(),
            cfg,
            _dp: dp,
        };
        let deadline = now + robot.cfg.connect_timeout;
        while robot.stats.lowstates == 0 {
            if Instant::now() > deadline {
                return Err(DdsError::Participant(format!(
                    "no valid rt/lowstate on domain {} over {} within {:.0} s ({} CRC errors, {} rejected): is the robot on, in low-level mode, on this interface and domain?",
                    robot.cfg.dds.domain,
                    robot.cfg.dds.iface,
                    robot.cfg.connect_timeout.as_secs_f64(),
                    robot.stats.crc_errors,
                    robot.stats.rejected
                )));
            }
            std::thread::sleep(Duration::from_millis(2));
            robot.receive();
        }
        // Sport mode publishes rt/sportmodestate; low-level commands would fight its controller.
        let listen = Instant::now();
        while listen.elapsed() < SPORT_MODE_LISTEN {
            std::thread::sleep(Duration::from_millis(5));
            robot.receive();
        }
        if robot.sport_mode_on() && robot.cfg.release_sport && !robot.cfg.listen_only {
            let dp = robot._dp.clone();
            robot.release_sport(&dp)?;
        }
        if robot.sport_mode_on() && !robot.cfg.listen_only {
            return Err(DdsError::Participant(
                "the robot publishes rt/sportmodestate: sport mode is on. Pass --release-sport (lays it down, then the motion switcher's ReleaseMode), or release it in the Unitree app; --listen-only watches without commanding".into(),
            ));
        }
        robot.cmd = LowCmd::off();
        robot.next_tick = Instant::now();
        Ok(robot)
    }

    /// The link's health now.
    pub fn stats(&self) -> LinkStats {
        let mut s = self.stats.clone();
        s.lowstate_age_ms = self.last_rx.elapsed().as_secs_f64() * 1e3;
        s
    }

    /// Lays the robot down with sport StandDown, waits until `rt/sportmodestate` shows it down,
    /// then calls the motion switcher's ReleaseMode and waits for sport mode to go quiet.
    fn release_sport(&mut self, dp: &rustdds::DomainParticipant) -> Result<(), DdsError> {
        let sport_w = participant::writer::<idl::Request>(dp, participant::TOPIC_SPORT_REQUEST, idl::REQUEST)?;
        let switcher_w = participant::writer::<idl::Request>(dp, participant::TOPIC_MOTION_SWITCHER_REQUEST, idl::REQUEST)?;
        let request = |api_id: i64, id: i64| idl::Request { header: idl::RequestHeader { identity: idl::RequestIdentity { id, api_id }, ..Default::default() }, parameter: String::new(), binary: Vec::new() };
        let wait = |robot: &mut Self, limit: Duration, done: &dyn Fn(&Self) -> bool| -> bool {
            let t0 = Instant::now();
            while t0.elapsed() < limit {
                robot.receive();
                if done(robot) {
                    return true;
                }
                std::thread::sleep(Duration::from_millis(10));
            }
            false
        };
        tracing::warn!("sport mode is on: laying the robot down (StandDown), then ReleaseMode");
        // Discovery of the new writers by the robot's readers takes a moment: repeat the request.
        let lying = |r: &Self| r.sport_state.as_ref().is_some_and(|s| s.body_height < LYING_BODY_HEIGHT_M);
        let mut down = false;
        for k in 0..10 {
            sport_w.write(request(super::sport::api::STAND_DOWN, k), None).map_err(|e| DdsError::Write { topic: participant::TOPIC_SPORT_REQUEST, reason: format!("{e:?}") })?;
            if wait(self, Duration::from_millis(600), &lying) {
                down = true;
                break;
            }
        }
        if !down {
            return Err(DdsError::Participant(format!("sport StandDown: the robot is not down after 6 s (body height {:?} m)", self.sport_state.as_ref().map(|s| s.body_height))));
        }
        for k in 0..10 {
            switcher_w.write(request(super::sport::api::RELEASE_MODE, 100 + k), None).map_err(|e| DdsError::Write { topic: participant::TOPIC_MOTION_SWITCHER_REQUEST, reason: format!("{e:?}") })?;
            if wait(self, SPORT_MODE_LISTEN + Duration::from_millis(300), &|r: &Self| !r.sport_mode_on()) {
                tracing::warn!("sport mode released: low-level control");
                return Ok(());
            }
        }
        Err(DdsError::Participant("motion switcher ReleaseMode: rt/sportmodestate still comes after 8 s".into()))
    }

    /// `rt/sportmodestate` came within the last [`SPORT_MODE_LISTEN`]: the robot's own
    /// locomotion controller is running.
    pub fn sport_mode_on(&self) -> bool {
        self.sport_seen.is_some_and(|t| t.elapsed() < SPORT_MODE_LISTEN)
    }

    /// The newest wireless-controller sample.
    pub fn wireless(&self) -> Option<Wireless> {
        self.wireless
    }

    /// The newest `felis/truth` sample (a simulated Go2 only).
    pub fn truth(&self) -> Option<&Truth> {
        self.truth.as_ref()
    }

    fn now_s(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Takes everything waiting on the subscribed topics.
    fn receive(&mut self) {
        let now_s = self.now_s();
        let mut newest: Option<LowState> = None;
        let mut valid = 0usize;
        let stats = &mut self.stats;
        let clock = &mut self.clock;
        stats.rejected += participant::drain(&mut self.lowstate_r, |m| match convert::low_state_from_idl(&m, 0.0) {
            Ok(mut s) => {
                s.time_s = clock.stamp(m.tick, now_s);
                valid += 1;
                newest = Some(s);
            }
            Err(convert::FrameError::Crc { .. }) => stats.crc_errors += 1,
            Err(e) => {
                stats.rejected += 1;
                tracing::warn!("rt/lowstate dropped: {e}");
            }
        }) as u64;
        if let Some(s) = newest {
            let now = Instant::now();
            self.state = s;
            self.last_rx = now;
            self.fresh = true;
            self.stats.lowstates += valid as u64;
            self.rx_times.extend(std::iter::repeat_n(now, valid));
            while self.rx_times.front().is_some_and(|t| now.duration_since(*t) > Duration::from_secs(1)) {
                self.rx_times.pop_front();
            }
            self.stats.lowstate_hz = self.rx_times.len() as f64 / now.duration_since(self.start).as_secs_f64().clamp(1e-3, 1.0);
        }
        let mut cloud = None;
        let stats = &mut self.stats;
        stats.clouds_rejected += participant::drain(&mut self.cloud_r, |c| match convert::cloud_from_idl(&c) {
            Ok(points) => cloud = Some(points),
            Err(e) => {
                stats.clouds_rejected += 1;
                tracing::warn!("rt/utlidar/cloud dropped: {e}");
            }
        }) as u64;
        if let Some(points) = cloud {
            self.stats.clouds += 1;
            if let Some(last) = self.last_cloud_s {
                self.cloud_period_s = 0.8 * self.cloud_period_s + 0.2 * (now_s - last).clamp(0.01, 2.0);
            }
            self.last_cloud_s = Some(now_s);
            // Stamped on the robot's clock, as the state it arrived with.
            self.cloud = Some((points, self.state.time_s));
        }
        let mut wireless = None;
        participant::drain(&mut self.wireless_r, |w| wireless = Some(w));
        if let Some(msg) = wireless.filter(|w: &idl::WirelessController| [w.lx, w.ly, w.rx, w.ry].iter().all(|v| v.is_finite())) {
            self.wireless = Some(Wireless { msg, at: Instant::now() });
        }
        let mut sport = None;
        participant::drain(&mut self.sport_r, |s| sport = Some(s));
        if sport.is_some() {
            self.sport_seen = Some(Instant::now());
            self.sport_state = sport;
        }
        let mut truth = None;
        participant::drain(&mut self.truth_r, |t| truth = Some(t));
        if truth.is_some() {
            self.truth = truth;
        }
        self.watch_lowcmd_writers();
    }

    /// A sample on `rt/lowcmd` from a writer that is not ours means another program commands the
    /// robot.
    fn watch_lowcmd_writers(&mut self) {
        loop {
            match self.lowcmd_spy.take_next_sample() {
                Ok(Some(sample)) => {
                    let writer = sample.sample_info().writer_guid();
                    if Some(writer) != self.own_writer && self.stats.foreign_lowcmd_writer.is_none() {
                        tracing::error!("another program publishes on rt/lowcmd (writer {writer:?}): damping the robot and commanding no more");
                        self.stats.foreign_lowcmd_writer = Some(format!("{writer:?}"));
                    }
                }
                Ok(None) => break,
                Err(_) => self.stats.rejected += 1,
            }
        }
    }

    /// The command the bridge publishes: the controller's, or damping when the link is stale or
    /// another writer commands the robot.
    fn effective_command(&self) -> LowCmd {
        if self.stats.stale || !self.commanded_since_stale || self.stats.foreign_lowcmd_writer.is_some() || self.sport_mode_on() {
            damping(&self.state)
        } else {
            self.cmd.clone()
        }
    }

    fn publish(&mut self) -> Result<(), RobotError> {
        let cmd = self.effective_command();
        let Some(w) = &self.lowcmd_w else { return Ok(()) };
        w.write(convert::low_cmd_to_idl(&cmd), None).map_err(|e| RobotError::Backend(format!("rt/lowcmd write: {e:?}")))?;
        self.stats.lowcmds_sent += 1;
        Ok(())
    }
}

/// The robot's clock from `LowState::tick`, read as the firmware's millisecond counter: the
/// estimator integrates the IMU over the robot's time, not over when frames happened to arrive
/// (a `felis go2-sim --lockstep` runs faster or slower than the wall clock). A tick that does not
/// move forward by 1 ms to 1 s (a firmware that leaves it at zero, a wrap, a restart) falls back
/// to the receiver's clock for that frame.
#[derive(Debug, Default, Clone, Copy)]
pub struct RobotClock {
    last: Option<(u32, f64, f64)>,
}

impl RobotClock {
    /// The time of a frame carrying `tick` that arrived at receiver time `now_s`, s.
    pub fn stamp(&mut self, tick: u32, now_s: f64) -> f64 {
        let t = match self.last {
            None => now_s,
            Some((t0, s0, rx0)) => {
                let d = tick.wrapping_sub(t0);
                if (1..=1000).contains(&d) { s0 + d as f64 * 1e-3 } else { s0 + (now_s - rx0).max(0.0) }
            }
        };
        self.last = Some((tick, t, now_s));
        t
    }
}

/// Damping as the bridge applies it on a lost link: no stiffness, the Damping mode's damping, no
/// targets (go2_rl_ws' Damping with kp = 0).
pub fn damping(state: &LowState) -> LowCmd {
    LowCmd { enabled: [true; NUM_JOINTS], q: state.q, dq: [0.0; NUM_JOINTS], kp: [0.0; NUM_JOINTS], kd: [go2::GAINS_DAMPING.kd; NUM_JOINTS], tau: [0.0; NUM_JOINTS] }
}

impl Robot for Go2Robot {
    fn low_state(&self) -> &LowState {
        &self.state
    }

    fn send(&mut self, cmd: &LowCmd) -> Result<(), RobotError> {
        if !cmd.is_finite() {
            return Err(RobotError::BadCommand("non-finite value in LowCmd".into()));
        }
        self.cmd = cmd.clone();
        if !self.stats.stale {
            self.commanded_since_stale = true;
        }
        Ok(())
    }

    /// Publishes the command in force, then waits for the next control tick and a `LowState`
    /// newer than the last one (a robot that answers each command, like `felis go2-sim
    /// --lockstep`, sets the pace when it is slower than real time).
    fn advance(&mut self) -> Result<(), RobotError> {
        self.publish()?;
        self.fresh = false;
        self.next_tick += Duration::from_secs_f64(go2::PHYSICS_DT);
        let now = Instant::now();
        if self.next_tick > now {
            std::thread::sleep(self.next_tick - now);
        } else if now - self.next_tick > Duration::from_secs_f64(4.0 * go2::PHYSICS_DT) {
            self.next_tick = now;
        }
        loop {
            self.receive();
            if self.fresh || self.last_rx.elapsed() > self.cfg.stale_after {
                break;
            }
            std::thread::sleep(Duration::from_micros(100));
        }
        let age = self.last_rx.elapsed();
        let was_stale = self.stats.stale;
        self.stats.stale = age > self.cfg.stale_after;
        if self.stats.stale && !was_stale {
            self.commanded_since_stale = false;
            tracing::error!(age_ms = age.as_secs_f64() * 1e3, "rt/lowstate is stale: damping the robot");
            self.publish()?;
        }
        if self.stats.stale {
            return Err(RobotError::Backend(format!("rt/lowstate is {:.0} ms old (limit {} ms): the robot is damped", age.as_secs_f64() * 1e3, self.cfg.stale_after.as_millis())));
        }
        if self.sport_mode_on() {
            return Err(RobotError::Backend("the robot publishes rt/sportmodestate again: sport mode is on; the bridge only damps".into()));
        }
        if let Some(w) = &self.stats.foreign_lowcmd_writer {
            return Err(RobotError::Backend(format!("another program publishes on rt/lowcmd ({w}): the robot is damped")));
        }
        Ok(())
    }
}

impl MissionRobot for Go2Robot {
    fn base_state(&self) -> BaseState {
        let s = &self.state;
        let [w, x, y, z] = s.imu.quat_wxyz;
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        let feet_b = crate::estimation::kinematics::legs(&s.q).map(|k| k.p_foot_b);
        let height = -feet_b.iter().map(|p| (q * p).z).sum::<f64>() / NUM_FEET as f64;
        let p_base_w = [0.0, 0.0, height];
        let g = q.inverse() * Vector3::new(0.0, 0.0, -1.0);
        BaseState {
            time_s: s.time_s,
            p_base_w,
            q_base_w: s.imu.quat_wxyz,
            yaw_rad: q.euler_angles().2,
            v_base_b: [0.0; 3],
            w_base_b: s.imu.gyro_b,
            g_proj_b: [g.x, g.y, g.z],
            q: s.q,
            dq: s.dq,
            p_feet_w: feet_b.map(|p| {
                let pw = q * p + Vector3::from(p_base_w);
                [pw.x, pw.y, pw.z]
            }),
            foot_force: s.foot_force,
            ground_z_m: 0.0,
        }
    }

    /// The ground where the feet stand: the robot has no terrain map of its own (the estimator's
    /// stance plane replaces this when wrapped).
    fn terrain_height_w(&self, _x: f64, _y: f64) -> f64 {
        0.0
    }

    fn lidar_period_s(&self) -> f64 {
        self.cloud_period_s
    }

    fn link(&self) -> Option<crate::robot::LinkHealth> {
        let s = self.stats();
        let fault = match (&s.foreign_lowcmd_writer, s.stale) {
            (Some(w), _) => Some(format!("another program publishes on rt/lowcmd ({w})")),
            (None, true) => Some(format!("rt/lowstate is {:.0} ms old", s.lowstate_age_ms)),
            (None, false) => None,
        };
        Some(crate::robot::LinkHealth {
            kind: "dds",
            connected: !s.stale,
            lowstate_hz: s.lowstate_hz,
            lowstate_age_ms: s.lowstate_age_ms,
            crc_errors: s.crc_errors,
            listen_only: s.listen_only,
            fault,
        })
    }

    fn remote(&self) -> Option<crate::robot::Remote> {
        self.wireless.map(|w| crate::robot::Remote {
            keys: w.msg.keys,
            sticks: [w.msg.lx, w.msg.ly, w.msg.rx, w.msg.ry].map(|v| (v as f64).clamp(-1.0, 1.0)),
            age_s: w.at.elapsed().as_secs_f64(),
        })
    }

    fn lidar_scan(&mut self) -> LidarScan {
        let Some((points_b, time_s)) = self.cloud.clone() else { return LidarScan::default() };
        let n = points_b.len();
        LidarScan { time_s, points_w: points_b.clone(), points_b, hits: vec![HitObject::Other; n], rays_cast: n, cast_wall_s: 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_clock_follows_the_tick_and_falls_back_to_arrival() {
        let mut c = RobotClock::default();
        assert_eq!(c.stamp(1000, 10.0), 10.0);
        assert!((c.stamp(1005, 10.001) - 10.005).abs() < 1e-12, "5 ms of robot time whenever it arrives");
        assert!((c.stamp(1010, 10.2) - 10.010).abs() < 1e-12);
        // A tick left at its value: the receiver's 4 ms since the last frame.
        assert!((c.stamp(1010, 10.204) - 10.014).abs() < 1e-9);
        // A wrap of the u32 counter still counts forward.
        let mut w = RobotClock::default();
        w.stamp(u32::MAX - 1, 0.0);
        assert!((w.stamp(3, 0.0) - 0.005).abs() < 1e-12);
    }
}
