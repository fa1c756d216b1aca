//! The Go2's DDS interface against CycloneDDS (issue 32): a CycloneDDS program
//! (`tests/dds/unitree_peer.py`, the PyPI `cyclonedds` 11.0.1 binding that
//! `scripts/setup-dds-peer.sh` installs) plays an SDK2 low-level client against `felis go2-sim`'s
//! `Go2Sim`, and a Go2's firmware against the bridge `Go2Robot`. Everything on the loopback
//! interface, each test in its own domain.

use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use felis_server::dds::{BridgeConfig, DdsConfig, Go2Robot, Go2Sim};
use felis_server::go2;
use felis_server::robot::{LowCmd, Robot};
use felis_server::sim::{Scenario, SimRobot};

/// One test at a time: each runs a simulator or a peer in real time, and a 2-core machine running
/// several at once would miss the deadlines these tests are not about.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn peer(args: &[&str]) -> Child {
    let python = root().join("third_party/cyclonedds-venv/bin/python");
    assert!(python.exists(), "{} is missing: run scripts/setup-dds-peer.sh (scripts/test does)", python.display());
    Command::new(python).arg(root().join("tests/dds/unitree_peer.py")).args(args).stdout(Stdio::piped()).stderr(Stdio::inherit()).spawn().expect("starting the CycloneDDS peer")
}

fn report(child: Child) -> serde_json::Value {
    let out = child.wait_with_output().expect("the peer ran");
    assert!(out.status.success(), "peer failed: {}", String::from_utf8_lossy(&out.stdout));
    let line = String::from_utf8_lossy(&out.stdout).lines().last().unwrap_or_default().to_string();
    serde_json::from_str(&line).unwrap_or_else(|e| panic!("peer printed {line:?}: {e}"))
}

fn lo(domain: u16) -> DdsConfig {
    DdsConfig { domain, iface: "lo".into() }
}

/// A `Go2Sim` of the default scenario running in real time on its own thread until the returned
/// flag is set; its report comes back through the handle.
fn go2_sim(domain: u16) -> (Arc<AtomicBool>, std::thread::JoinHandle<felis_server::dds::go2_sim::Go2SimReport>) {
    go2_sim_with(domain, false)
}

/// [`go2_sim`], in sport mode when `sport` (the shipped locomotion policy as its gait).
fn go2_sim_with(domain: u16, sport: bool) -> (Arc<AtomicBool>, std::thread::JoinHandle<felis_server::dds::go2_sim::Go2SimReport>) {
    let scenario = Scenario::load("flat").unwrap();
    let sim = SimRobot::from_scenario(&scenario, 0).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let handle = std::thread::spawn(move || {
        let mut g = Go2Sim::new(sim, &lo(domain)).unwrap();
        if sport {
            let path = root().join("assets/policies/locomotion.onnx");
            let policy = felis_server::policy::onnx::OnnxPolicy::load(&path, 49, 12).unwrap();
            g = g.with_sport(Some(policy)).unwrap();
        }
        g.run(&Default::default(), &flag).unwrap()
    });
    (stop, handle)
}

#[test]
fn a_cyclonedds_low_level_client_commands_the_simulated_go2() {
    let _one = serial();
    let (stop, sim) = go2_sim(21);
    let client = peer(&["lowlevel-client", "--domain", "21", "--joint", "1", "--target", "0.5", "--kp", "40", "--kd", "1", "--hold", "2.5", "--timeout", "30"]);
    let r = report(client);
    stop.store(true, Ordering::Relaxed);
    let s = sim.join().unwrap();
    assert!(r["states"].as_u64().unwrap() > 50, "the client saw too few lowstates: {r}");
    assert_eq!(r["bad_crc"], 0, "every lowstate carries the SDK's CRC: {r}");
    let (q0, q1) = (r["q_first"].as_f64().unwrap(), r["q_last"].as_f64().unwrap());
    assert!((q0 - 0.5).abs() > 0.3, "the lying robot's FR thigh starts away from the target: {q0}");
    assert!((q1 - 0.5).abs() < 0.1, "the FR thigh followed the client's PD target 0.5 rad: {q0} → {q1}");
    assert!(s.lowcmds > 50 && s.lowcmds_refused == 0, "the simulator applied the client's sealed commands: {s:?}");
}

#[test]
fn the_simulated_go2_ignores_a_command_whose_crc_is_wrong() {
    let _one = serial();
    let (stop, sim) = go2_sim(22);
    let client = peer(&["lowlevel-client", "--domain", "22", "--joint", "1", "--target", "0.5", "--corrupt", "--hold", "1.5", "--timeout", "30"]);
    let r = report(client);
    stop.store(true, Ordering::Relaxed);
    let s = sim.join().unwrap();
    assert!(s.lowcmds_refused > 20 && s.lowcmds == 0, "{s:?}");
    assert!(s.last_refusal.as_deref().is_some_and(|w| w.contains("crc")), "{s:?}");
    let (q0, q1) = (r["q_first"].as_f64().unwrap(), r["q_last"].as_f64().unwrap());
    assert!((q1 - q0).abs() < 0.05, "the passive joint stayed where it lay: {q0} → {q1}");
}

#[test]
fn the_bridge_reads_a_cyclonedds_go2_and_commands_it_at_200_hz() {
    let _one = serial();
    let robot = peer(&["robot", "--domain", "23", "--seconds", "6", "--bad-crc-every", "10", "--keys", "4", "--stick-ly", "0.5"]);
    // Staleness is not what this test is about (a_lowstate_gap_... is): a loaded machine may
    // deschedule the Python peer for longer than the robot's 50 ms.
    let cfg = BridgeConfig { dds: lo(23), connect_timeout: Duration::from_secs(20), stale_after: Duration::from_millis(500), ..Default::default() };
    let mut go2 = Go2Robot::connect(cfg).expect("the bridge receives the peer's lowstate");
    assert!((go2.low_state().q[5] - 0.5).abs() < 1e-6, "joint 5 reads 0.1·5 rad: {:?}", go2.low_state().q);
    assert_eq!(go2.low_state().foot_force, [30.0, 31.0, 32.0, 33.0]);
    let cmd = LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND);
    let start = Instant::now();
    let mut ticks = 0;
    while start.elapsed() < Duration::from_secs(2) {
        go2.send(&cmd).unwrap();
        go2.advance().expect("the link stays fresh");
        ticks += 1;
    }
    let stats = go2.stats();
    let wireless = go2.wireless().expect("the wireless controller came through");
    drop(go2);
    let r = report(robot);
    assert!((350..=420).contains(&ticks), "200 Hz for 2 s: {ticks} ticks");
    assert!(stats.crc_errors > 20, "every tenth lowstate carries a bad CRC and is dropped: {stats:?}");
    assert!(stats.lowstate_hz > 300.0, "the peer's 500 Hz less the bad CRCs: {stats:?}");
    assert_eq!((wireless.msg.keys, wireless.msg.ly), (4, 0.5));
    let good = r["lowcmd_good"].as_u64().unwrap();
    assert!(good >= 300, "the firmware saw our sealed commands: {r}");
    assert_eq!(r["lowcmd_bad"], 0, "{r}");
    assert_eq!(r["last_kp"], 50.0, "{r}");
}

#[test]
fn a_lowstate_gap_damps_the_robot_and_fails_the_tick() {
    let _one = serial();
    let robot = peer(&["robot", "--domain", "24", "--seconds", "3"]);
    let cfg = BridgeConfig { dds: lo(24), connect_timeout: Duration::from_secs(20), ..Default::default() };
    let mut go2 = Go2Robot::connect(cfg).unwrap();
    let cmd = LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND);
    let failed = loop {
        go2.send(&cmd).unwrap();
        if let Err(e) = go2.advance() {
            break e.to_string();
        }
    };
    let _ = report(robot);
    assert!(failed.contains("rt/lowstate is") && failed.contains("damped"), "{failed}");
    let stats = go2.stats();
    assert!(stats.stale && stats.lowstate_age_ms >= 50.0, "{stats:?}");
}

#[test]
fn a_second_program_on_rt_lowcmd_is_a_fault() {
    let _one = serial();
    let (stop, sim) = go2_sim(25);
    let cfg = BridgeConfig { dds: lo(25), connect_timeout: Duration::from_secs(20), stale_after: Duration::from_millis(500), ..Default::default() };
    let mut go2 = Go2Robot::connect(cfg).unwrap();
    let intruder = peer(&["lowlevel-client", "--domain", "25", "--hold", "3", "--timeout", "30"]);
    let cmd = LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND);
    let start = Instant::now();
    let failed = loop {
        go2.send(&cmd).unwrap();
        match go2.advance() {
            Err(e) => break Some(e.to_string()),
            Ok(()) if start.elapsed() > Duration::from_secs(20) => break None,
            Ok(()) => {}
        }
    };
    let _ = report(intruder);
    stop.store(true, Ordering::Relaxed);
    sim.join().unwrap();
    let failed = failed.expect("the other writer was noticed");
    assert!(failed.contains("another program publishes on rt/lowcmd"), "{failed}");
    assert!(go2.stats().foreign_lowcmd_writer.is_some());
}

#[test]
fn the_bridge_refuses_to_command_a_robot_in_sport_mode() {
    let _one = serial();
    let robot = peer(&["robot", "--domain", "26", "--seconds", "4", "--sport"]);
    let cfg = BridgeConfig { dds: lo(26), connect_timeout: Duration::from_secs(20), ..Default::default() };
    let refused = Go2Robot::connect(cfg).err().expect("sport mode on: no low-level control").to_string();
    let r = report(robot);
    assert!(refused.contains("sport mode is on"), "{refused}");
    assert_eq!(r["lowcmd_good"], 0, "nothing was published: {r}");
    assert_eq!(r["lowcmd_bad"], 0, "{r}");
}

#[test]
fn an_sdk_sport_client_walks_the_simulated_go2_in_sport_mode() {
    let _one = serial();
    let (stop, sim) = go2_sim_with(27, true);
    let r = report(peer(&["sport-client", "--domain", "27", "--hold", "3", "--vx", "0.4", "--timeout", "40"]));
    stop.store(true, Ordering::Relaxed);
    let s = sim.join().unwrap();
    assert_eq!(r["codes"]["1004"], 0, "StandUp answered: {r}");
    assert_eq!(r["codes"]["1008"], 0, "Move answered: {r}");
    assert!(r["stood_height"].as_f64().unwrap() > 0.25, "stood up: {r}");
    assert!(r["walked_m"].as_f64().unwrap() > 0.5, "Move(0.4) for 3 s walked the robot: {r}");
    assert_eq!(s.lowcmds, 0, "no low-level command in sport mode: {s:?}");
}

#[test]
fn the_bridge_releases_sport_mode_before_taking_over() {
    let _one = serial();
    let (stop, sim) = go2_sim_with(28, true);
    let refused = Go2Robot::connect(BridgeConfig { dds: lo(28), connect_timeout: Duration::from_secs(20), ..Default::default() }).err().expect("sport mode on, no --release-sport");
    assert!(refused.to_string().contains("--release-sport"), "{refused}");
    let cfg = BridgeConfig { dds: lo(28), connect_timeout: Duration::from_secs(20), release_sport: true, stale_after: Duration::from_millis(500), ..Default::default() };
    let mut go2 = Go2Robot::connect(cfg).expect("laid down, released, taken over");
    assert!(!go2.sport_mode_on());
    let cmd = LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND);
    for _ in 0..200 {
        go2.send(&cmd).unwrap();
        go2.advance().expect("low-level control after the release");
    }
    drop(go2);
    stop.store(true, Ordering::Relaxed);
    let s = sim.join().unwrap();
    assert!(s.lowcmds > 100 && s.lowcmds_refused == 0, "the released robot obeys rt/lowcmd: {s:?}");
}
