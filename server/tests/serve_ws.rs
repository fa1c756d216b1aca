//! `felis serve` over a real socket (issue 7): a console connects to `/ws`, receives the hello and
//! 50 Hz telemetry, sends Stand and sees the mode change, sends garbage and a wrong-version frame and
//! stays connected, and the HTTP routes answer. Port 0, so tests never collide.

mod serve_common;

use std::time::Duration;

use felis_shared::modes::{Mode, Request};
use felis_shared::protocol::{self, ClientMsg, Command, Outcome, ServerMsg};
use serve_common::{Console, TestServer, http_get};
use tokio_tungstenite::tungstenite::Message;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn console_session_stand_garbage_and_http() {
    let server = TestServer::start(16).await;
    let mut ws = Console::connect(server.addr).await;

    // Hello first, then the stream.
    let hello = ws.next_where(|m| matches!(m, ServerMsg::Hello(_))).await;
    let ServerMsg::Hello(hello) = hello else { unreachable!() };
    assert_eq!(hello.scenario, "default");
    assert!(hello.geoms.len() >= 20, "robot geoms: {}", hello.geoms.len());
    let t = ws.telemetry().await;
    assert_eq!(t.control.mode, Mode::Idle);
    assert_eq!(t.robot.geom_poses.len(), hello.geoms.len());
    let stand = t.control.verdict(Request::Stand).unwrap();
    assert!(stand.is_allowed(), "{stand:?}");
    ws.take_control(&server.token()).await;

    // A refused request is answered with its reason.
    let outcome = ws.command(1, Command::Request(Request::Start)).await;
    let Outcome::Refused(why) = outcome else { panic!("start from idle accepted: {outcome:?}") };
    assert!(why.contains("start needs"), "{why}");
    // Abort mission with none running is refused with the reason (missions: serve_mission.rs).
    let Outcome::Refused(why) = ws.command(2, Command::MissionAbort).await else { panic!() };
    assert!(why.contains("no mission is running"), "{why}");

    // Stand: accepted, and the stream shows Standing.
    assert_eq!(ws.command(3, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    let t = ws.telemetry().await;
    assert_eq!(t.control.mode, Mode::Standing);
    assert!(!t.control.verdict(Request::Stand).unwrap().is_allowed(), "Stand while standing must be refused (AlreadyIn)");

    // Velocity commands go through the same check as the console's pad: Walking only, bounded;
    // replay controls are refused on a live server.
    let Outcome::Refused(why) = ws.command(30, Command::Velocity { vx: 0.3, vy: 0.0, wz: 0.0 }).await else { panic!("velocity accepted in Standing") };
    assert!(why.contains("Walking only"), "{why}");
    let Outcome::Refused(why) = ws.command(31, Command::Velocity { vx: 3.0, vy: 0.0, wz: 0.0 }).await else { panic!("vx = 3 m/s accepted") };
    assert!(why.contains("beyond"), "{why}");
    let Outcome::Refused(why) = ws.command(32, Command::Replay(felis_shared::protocol::ReplayControl::Pause)).await else { panic!() };
    assert!(why.contains("live"), "{why}");
    assert_eq!(ws.telemetry().await.robot.cmd_vel, [0.0; 3], "a refused velocity command is not in force");

    // Garbage, text, a wrong version, an oversized-for-the-protocol frame: each answered with an
    // error, the connection stays.
    ws.send_raw(Message::Binary(b"garbage".to_vec().into())).await;
    let e = ws.error().await;
    assert!(e.contains("not a Felis frame"), "{e}");
    ws.send_raw(Message::Text("stand".into())).await;
    ws.error().await;
    let mut frame = protocol::encode_client(&ClientMsg::Ping { client_ms: 1.0 }).unwrap();
    frame[2] = 9;
    ws.send_raw(Message::Binary(frame.into())).await;
    let e = ws.error().await;
    assert!(e.contains("version mismatch"), "{e}");
    ws.send_raw(Message::Binary(vec![b'F'; 4000].into())).await;
    let e = ws.error().await;
    assert!(e.contains("exceeds"), "{e}");
    // Still connected: ping, and the stream goes on.
    ws.send(&ClientMsg::Ping { client_ms: 42.0 }).await;
    ws.next_where(|m| matches!(m, ServerMsg::Pong { client_ms } if *client_ms == 42.0)).await;
    assert_eq!(ws.telemetry().await.control.mode, Mode::Standing);

    // The server is unaffected: a second console gets the same state.
    let mut ws2 = Console::connect(server.addr).await;
    assert_eq!(ws2.telemetry().await.control.mode, Mode::Standing);

    // HTTP.
    let (status, body) = http_get(server.addr, "/api/health").await;
    assert_eq!(status, 200, "{body}");
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["status"], "ok");
    assert_eq!(v["version"], env!("CARGO_PKG_VERSION"));
    let (status, body) = http_get(server.addr, "/api/state").await;
    assert_eq!(status, 200, "{body}");
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["mode"], "Standing");
    assert_eq!(v["mission_phase"], serde_json::Value::Null);
    assert_eq!(v["mission_stage"], "READY");
    assert_eq!(v["allowed_requests"].as_array().unwrap().len(), 8);
    assert!(v["robot_pose"]["p"].as_array().unwrap().len() == 3);
    assert!(v.get("last_fault").is_some());
    let (status, body) = http_get(server.addr, "/").await;
    assert_eq!(status, 200);
    assert!(body.contains("Felis"), "{body}");
    let (status, _) = http_get(server.addr, "/../Cargo.toml").await;
    assert_ne!(status, 200);

    // Kill from the console, then the soft abort is refused with the reason.
    assert_eq!(ws.command(4, Command::Request(Request::Kill)).await, Outcome::Accepted(Mode::Killed));
    let Outcome::Refused(why) = ws.command(5, Command::Request(Request::SoftAbort)).await else { panic!() };
    assert!(why.contains("killed"), "{why}");

    // Reset: a new hello with the next world revision, back in Idle.
    // (The new hello may come before or after the reply.)
    ws.send(&ClientMsg::Command { id: 6, cmd: Command::ResetScenario { seed: Some(2) } }).await;
    let (mut reply, mut hello) = (None, None);
    while reply.is_none() || hello.is_none() {
        match ws.next_where(|m| matches!(m, ServerMsg::Reply(r) if r.id == 6) || matches!(m, ServerMsg::Hello(h) if h.world_revision == 1)).await {
            ServerMsg::Reply(r) => reply = Some(r.outcome),
            ServerMsg::Hello(h) => hello = Some(h),
            _ => unreachable!(),
        }
    }
    assert_eq!(reply, Some(Outcome::Accepted(Mode::Idle)));
    assert_eq!(hello.unwrap().seed, 2);
    assert_eq!(ws.telemetry().await.control.mode, Mode::Idle);

    ws.close().await;
    drop(ws2);
    tokio::time::sleep(Duration::from_millis(300)).await;
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn clouds_and_scene_arrive() {
    let server = TestServer::start(16).await;
    let mut ws = Console::connect(server.addr).await;
    let cloud = ws.next_where(|m| matches!(m, ServerMsg::Cloud(c) if !c.points_mm.is_empty())).await;
    let ServerMsg::Cloud(c) = cloud else { unreachable!() };
    assert_eq!(c.points_mm.len(), c.labels.len());
    // Perception runs at 1 Hz here; on a loaded machine it may take a few seconds.
    let scene = ws.next_where_for(Duration::from_secs(60), |m| matches!(m, ServerMsg::Scene(_))).await;
    let ServerMsg::Scene(s) = scene else { unreachable!() };
    assert!(s.cloud_points > 1000, "{}", s.cloud_points);
    assert!(!s.clusters.is_empty(), "the rock is found in the default scenario");
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_live_missions_preset_is_the_servers() {
    // `felis serve --preset paper`: live missions start from the paper's settings, and /api/state says so.
    let mut cfg = TestServer::config(16);
    cfg.mission = felis_server::mission::Preset::Paper.config();
    let server = TestServer::start_with(cfg).await;
    let mut ws = Console::connect(server.addr).await;
    ws.telemetry().await;
    let (status, body) = http_get(server.addr, "/api/state").await;
    assert_eq!(status, 200);
    assert!(body.contains("\"mission_preset\":\"paper\""), "{body}");
    server.stop();
}
