//! `felis serve --record DIR` (issue 9): a live console session is recorded as MCAP, one file per
//! world (a reset starts the next) with one `trials.csv` row each; the file holds the FSM's real
//! modes (the operator's Stand), the 200 Hz state and the LiDAR; an unwritable folder is reported
//! in `/api/state` and the session goes on unrecorded.
//!
//! What the files hold, counted, is checked on the session recorder driven tick by tick as the sim
//! loop drives it (no wall clock: every tick is recorded, so the counts are exact). The tests over
//! a running server wait for events (the file open, the telemetry moving on) with generous timeouts
//! and check what the session recorded, not how much of it a wall-clock window held.

mod serve_common;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use felis_server::control::actions::NoPolicy;
use felis_server::control::controller::Controller;
use felis_server::record::reader::Recording;
use felis_server::robot::Robot;
use felis_server::serve::session_record::SessionRecorder;
use felis_server::sim::{Scenario, SimRobot};
use felis_shared::modes::{Mode, Request, RequestSource};
use felis_shared::protocol::{ClientMsg, Command, Outcome, ServerMsg};
use serve_common::{Console, TestServer, http_get};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("felis-serve-record-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Generous wait for an event on a running server (a loaded machine is slow, never this slow).
const LIMIT: Duration = Duration::from_secs(60);

/// Waits until `/api/state` says the session records into a file named `name`.
async fn recording_to(addr: std::net::SocketAddr, name: &str) {
    let deadline = std::time::Instant::now() + LIMIT;
    loop {
        let (_, body) = http_get(addr, "/api/state").await;
        let v: serde_json::Value = serde_json::from_str(&body).unwrap();
        if v["recording"]["recording"] == true && v["recording"]["file"].as_str().is_some_and(|f| f.ends_with(name)) {
            return;
        }
        assert!(std::time::Instant::now() < deadline, "{name} not open after {LIMIT:?}: {body}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

/// Telemetry until its time passes `t_s` (the loop ran, and recorded, the ticks up to it).
async fn telemetry_past(ws: &mut Console, t_s: f64) -> felis_shared::protocol::Telemetry {
    let deadline = std::time::Instant::now() + LIMIT;
    loop {
        let ServerMsg::Telemetry(t) = ws.next_where_for(LIMIT, |m| matches!(m, ServerMsg::Telemetry(_))).await else { unreachable!() };
        if t.time_s > t_s {
            return t;
        }
        assert!(std::time::Instant::now() < deadline, "telemetry did not pass {t_s} s within {LIMIT:?}");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_live_session_is_recorded_one_file_per_world() {
    let dir = temp_dir("session");
    let mut cfg = TestServer::config(16);
    cfg.record = Some(dir.clone());
    cfg.perception_hz = 2.0;
    let server = TestServer::start_with(cfg).await;
    let mut ws = server.operator().await;
    ws.telemetry().await;
    // The operator stands the robot once the file is open (a loaded machine may open it late).
    recording_to(server.addr, "default_seed1_001.mcap").await;
    assert_eq!(ws.command(1, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    // Half a second of sim time Standing (a few clouds) is in the file.
    let t = ws.telemetry().await;
    telemetry_past(&mut ws, t.time_s + 0.5).await;

    // Reset: the first file closes, the next opens and records the new world.
    ws.send(&ClientMsg::Command { id: 2, cmd: Command::ResetScenario { seed: Some(2) } }).await;
    ws.next_where_for(LIMIT, |m| matches!(m, ServerMsg::Hello(h) if h.world_revision == 1)).await;
    recording_to(server.addr, "default_seed2_001.mcap").await;
    let t = ws.telemetry().await;
    telemetry_past(&mut ws, t.time_s + 0.2).await;
    ws.close().await;
    server.stop();

    let first = dir.join("default_seed1_001.mcap");
    let second = dir.join("default_seed2_001.mcap");
    for f in [&first, &second] {
        assert!(f.exists(), "{} missing; dir has {:?}", f.display(), std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name()).collect::<Vec<_>>());
    }
    let rec = Recording::open(&first).unwrap();
    let scan = rec.scan(true);
    let s = &scan.summary;
    assert!(s.complete, "{:?}", s.warnings);
    assert_eq!(s.metadata["felis.trial"]["command"], "felis serve");
    assert_eq!(s.metadata["felis.trial"]["seed"], "1");
    // The live recorder may drop samples on a loaded machine (its queue is bounded); the exact
    // counts are checked tick by tick in `the_session_recorder_writes_every_tick_of_each_world_to_its_own_file`.
    assert!(s.count("/joint_states") > 0, "state recorded: {}", s.count("/joint_states"));
    assert!(s.count("/lidar/points") >= 1, "clouds: {}", s.count("/lidar/points"));
    let modes = modes_of(&scan.messages);
    assert_eq!(modes.first().map(String::as_str), Some("Idle"), "{modes:?}");
    assert!(modes.iter().any(|m| m == "Standing"), "the operator's Stand is in the file: {modes:?}");
    let ctl: serde_json::Value = serde_json::from_slice(&scan.messages.iter().find(|m| m.topic_name == "/control/state").unwrap().data).unwrap();
    assert_eq!(ctl["driver"], "controller");
    let s2 = Recording::open(&second).unwrap().summary();
    assert!(s2.complete && s2.count("/joint_states") > 0, "{:?}", s2.warnings);
    assert_eq!(s2.metadata["felis.trial"]["seed"], "2");

    // One index row per file.
    let csv = std::fs::read_to_string(dir.join("trials.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(rows[0].starts_with("default_seed1_001.mcap,true,") && rows[1].starts_with("default_seed2_001.mcap,true,"), "{csv}");
    std::fs::remove_dir_all(&dir).ok();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_unwritable_folder_is_reported_and_the_session_goes_on() {
    let base = temp_dir("unwritable");
    std::fs::create_dir_all(&base).unwrap();
    let blocker = base.join("a-file");
    std::fs::write(&blocker, b"not a folder").unwrap();
    let mut cfg = TestServer::config(16);
    cfg.record = Some(blocker.join("rec"));
    let server = TestServer::start_with(cfg).await;
    let mut ws = server.operator().await;
    ws.telemetry().await;
    // The loop runs on: a second later the ticks went on.
    let tick = |body: &str| {
        let v: serde_json::Value = serde_json::from_str(body).unwrap_or_else(|e| panic!("/api/state is not JSON ({e}): {body}"));
        v["tick"].as_u64().unwrap()
    };
    let t0 = tick(&http_get(server.addr, "/api/state").await.1);
    let deadline = std::time::Instant::now() + LIMIT;
    let body = loop {
        let (_, body) = http_get(server.addr, "/api/state").await;
        if tick(&body) > t0 + 100 {
            break body;
        }
        assert!(std::time::Instant::now() < deadline, "ticks {t0} → {} in {LIMIT:?}", tick(&body));
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["recording"]["recording"], false, "{body}");
    let reason = v["recording"]["reason"].as_str().unwrap_or("");
    assert!(reason.contains("cannot record"), "{body}");
    server.stop();
    std::fs::remove_dir_all(&base).ok();
}

/// The FSM modes of a file's `/control/state` messages, in order.
fn modes_of(messages: &[felis_server::record::reader::RecordedMessage]) -> Vec<String> {
    messages
        .iter()
        .filter(|m| m.topic_name == "/control/state")
        .map(|m| serde_json::from_slice::<serde_json::Value>(&m.data).unwrap()["mode"].as_str().unwrap().to_string())
        .collect()
}

/// Ticks of a world: the controller on the simulated robot, recorded as the sim loop records them
/// (a cloud every 20th tick, 10 Hz); the operator's Stand at tick `stand_at`. Returns the clouds.
fn run_world(rec: &mut SessionRecorder, robot: &mut SimRobot, ticks: u64, stand_at: Option<u64>) -> u64 {
    let mut controller = Controller::new();
    let mut clouds = 0;
    for k in 0..ticks {
        if Some(k) == stand_at {
            controller.submit(Request::Stand, RequestSource::Operator);
        }
        let report = controller.step(k as f64 * felis_server::go2::PHYSICS_DT, robot.low_state(), &mut NoPolicy, &mut NoPolicy);
        robot.send(&report.cmd).unwrap();
        robot.advance().unwrap();
        rec.tick(&robot.truth(), &report, controller.last_fault());
        if k % 20 == 0 {
            rec.lidar(&robot.lidar_scan());
            clouds += 1;
        }
    }
    clouds
}

/// Waits until the recorder's file for world `revision` is open (the manager thread opens it).
fn wait_open(rec: &mut SessionRecorder, revision: u32) {
    let deadline = std::time::Instant::now() + LIMIT;
    while rec.handle_for(revision).is_none() {
        assert!(std::time::Instant::now() < deadline, "the file of world {revision} did not open in {LIMIT:?}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn summary(path: &Path) -> (felis_server::record::reader::RecordingSummary, Vec<String>) {
    let scan = Recording::open(path).unwrap().scan(true);
    let modes = modes_of(&scan.messages);
    (scan.summary, modes)
}

#[test]
fn the_session_recorder_writes_every_tick_of_each_world_to_its_own_file() {
    let dir = temp_dir("ticks");
    let scenario = Scenario::load("default").unwrap();
    let hub = Arc::new(felis_server::serve::Hub::new(TestServer::config(16)));
    let mut rec = SessionRecorder::start(hub.clone(), &dir, "default", 1).unwrap();
    wait_open(&mut rec, 0);
    // Fewer samples per world than the recorder's channel holds: none can be dropped, however slow
    // the writer, so every count is exact.
    let mut robot = SimRobot::from_scenario(&scenario, 1).unwrap();
    let clouds0 = run_world(&mut rec, &mut robot, 402, Some(20));
    rec.rotate("default", 2, 1);
    wait_open(&mut rec, 1);
    let mut robot = SimRobot::from_scenario(&scenario, 2).unwrap();
    let clouds1 = run_world(&mut rec, &mut robot, 201, None);
    drop(rec);
    let state = hub.recording.lock().unwrap().clone().unwrap();
    assert_eq!(state.files_done, 2);

    let (s, modes) = summary(&dir.join("default_seed1_001.mcap"));
    assert!(s.complete, "{:?}", s.warnings);
    assert_eq!(s.metadata["felis.trial"]["command"], "felis serve");
    assert_eq!(s.metadata["felis.trial"]["seed"], "1");
    assert_eq!(s.metadata["felis.trial"]["world_revision"], "0");
    assert_eq!(s.count("/joint_states"), 402, "the state of every tick");
    assert_eq!(s.count("/tf"), 101, "/tf every 4th tick, from the first");
    assert_eq!(s.count("/lidar/points"), clouds0);
    assert_eq!(modes.first().map(String::as_str), Some("Idle"), "{modes:?}");
    assert!(modes.iter().any(|m| m == "Standing"), "the operator's Stand is in the file: {modes:?}");

    let (s, modes) = summary(&dir.join("default_seed2_001.mcap"));
    assert!(s.complete, "{:?}", s.warnings);
    assert_eq!(s.metadata["felis.trial"]["seed"], "2");
    assert_eq!(s.metadata["felis.trial"]["world_revision"], "1");
    assert_eq!(s.count("/joint_states"), 201, "the new world's ticks, and only those");
    assert_eq!(s.count("/tf"), 51, "every 4th tick counted from the new file's first");
    assert_eq!(s.count("/lidar/points"), clouds1);
    assert!(modes.iter().all(|m| m == "Idle"), "{modes:?}");

    let csv = std::fs::read_to_string(dir.join("trials.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(rows[0].starts_with("default_seed1_001.mcap,true,") && rows[1].starts_with("default_seed2_001.mcap,true,"), "{csv}");
    std::fs::remove_dir_all(&dir).ok();
}
