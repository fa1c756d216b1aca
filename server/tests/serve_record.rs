//! `felis serve --record DIR` (issue 9): a live console session is recorded as MCAP, one file per
//! world (a reset starts the next) with one `trials.csv` row each; the file holds the FSM's real
//! modes (the operator's Stand), the 200 Hz state and the LiDAR; an unwritable folder is reported
//! in `/api/state` and the session goes on unrecorded.

mod serve_common;

use std::path::PathBuf;
use std::time::Duration;

use felis_server::record::reader::Recording;
use felis_shared::modes::{Mode, Request};
use felis_shared::protocol::{ClientMsg, Command, Outcome, ServerMsg};
use serve_common::{Console, TestServer, http_get};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("felis-serve-record-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Waits (at most 20 s) until `/api/state` says the session records into a file named `name`.
async fn recording_to(addr: std::net::SocketAddr, name: &str) {
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    loop {
        let (_, body) = http_get(addr, "/api/state").await;
        let v: serde_json::Value = serde_json::from_str(&body).unwrap();
        if v["recording"]["recording"] == true && v["recording"]["file"].as_str().is_some_and(|f| f.ends_with(name)) {
            return;
        }
        assert!(std::time::Instant::now() < deadline, "{name} not open after 20 s: {body}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_live_session_is_recorded_one_file_per_world() {
    let dir = temp_dir("session");
    let mut cfg = TestServer::config(16);
    cfg.record = Some(dir.clone());
    cfg.perception_hz = 2.0;
    let server = TestServer::start_with(cfg).await;
    let mut ws = Console::connect(server.addr).await;
    ws.telemetry().await;
    // The operator stands the robot once the file is open (a loaded machine may open it late).
    recording_to(server.addr, "default_seed1_001.mcap").await;
    assert_eq!(ws.command(1, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    // A second and a half of world 0, perception included.
    let until = std::time::Instant::now() + Duration::from_millis(1500);
    while std::time::Instant::now() < until {
        ws.telemetry().await;
    }
    let (_, body) = http_get(server.addr, "/api/state").await;
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["recording"]["recording"], true, "{body}");
    assert!(v["recording"]["file"].as_str().unwrap().ends_with("default_seed1_001.mcap"), "{body}");

    // Reset: the first file closes, the next opens.
    ws.send(&ClientMsg::Command { id: 2, cmd: Command::ResetScenario { seed: Some(2) } }).await;
    ws.next_where(|m| matches!(m, ServerMsg::Hello(h) if h.world_revision == 1)).await;
    recording_to(server.addr, "default_seed2_001.mcap").await;
    let until = std::time::Instant::now() + Duration::from_millis(700);
    while std::time::Instant::now() < until {
        ws.telemetry().await;
    }
    ws.inner.close(None).await.ok();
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
    // 1.5 s at 200 Hz on a wall clock (a loaded machine may lose some ticks, none are invented).
    let joints = s.count("/joint_states");
    assert!((150..=800).contains(&joints), "joint states: {joints}");
    assert!(s.count("/lidar/points") >= 5, "clouds: {}", s.count("/lidar/points"));
    assert!(s.count("/tf") * 3 < joints && s.count("/tf") * 5 > joints, "tf at a quarter of the state rate");
    let modes: Vec<String> = scan
        .messages
        .iter()
        .filter(|m| m.topic_name == "/control/state")
        .map(|m| serde_json::from_slice::<serde_json::Value>(&m.data).unwrap()["mode"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(modes.first().map(String::as_str), Some("Idle"), "{modes:?}");
    assert!(modes.iter().any(|m| m == "Standing"), "the operator's Stand is in the file: {modes:?}");
    let ctl: serde_json::Value = serde_json::from_slice(&scan.messages.iter().find(|m| m.topic_name == "/control/state").unwrap().data).unwrap();
    assert_eq!(ctl["driver"], "controller");
    let s2 = Recording::open(&second).unwrap().summary();
    assert!(s2.complete && s2.count("/joint_states") > 50, "{:?}", s2.warnings);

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
    let mut ws = Console::connect(server.addr).await;
    ws.telemetry().await;
    // The loop runs on: a second later the ticks went on.
    let tick = |body: &str| {
        let v: serde_json::Value = serde_json::from_str(body).unwrap_or_else(|e| panic!("/api/state is not JSON ({e}): {body}"));
        v["tick"].as_u64().unwrap()
    };
    let t0 = tick(&http_get(server.addr, "/api/state").await.1);
    tokio::time::sleep(Duration::from_millis(1000)).await;
    let (_, body) = http_get(server.addr, "/api/state").await;
    assert!(tick(&body) > t0 + 100, "ticks {t0} → {}", tick(&body));
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["recording"]["recording"], false, "{body}");
    let reason = v["recording"]["reason"].as_str().unwrap_or("");
    assert!(reason.contains("cannot record"), "{body}");
    server.stop();
    std::fs::remove_dir_all(&base).ok();
}
