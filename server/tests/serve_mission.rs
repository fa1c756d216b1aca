//! The mission orchestrator live in `felis serve` (issues 7 and 8): Start mission builds a trial in
//! a fresh copy of the world (a new hello), the phase goes Perceiving → Planned with Algorithm 1's
//! goal and the push spline in the scene, the mission waits for Start (a Push is refused naming
//! what it waits for), Start arms the navigation — which runs, or, without a navigation policy,
//! fails with the loader's reason — and Abort mission ends it in Damping while the stream goes on.
//! Recorded (`--record`): the mission's world is its own file, holding its phases, its perception
//! runs and its policies' observations and actions, and its index row is the mission's.
//! Real time: about 10 s.

mod serve_common;

use std::time::Duration;

use felis_shared::modes::{Mode, Request};
use felis_shared::protocol::{Command, MissionStage, Outcome, Phase, ServerMsg};
use felis_server::record::reader::Recording;
use serve_common::{TestServer, http_get};

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn live_mission_plans_waits_for_start_and_aborts() {
    let dir = std::env::temp_dir().join(format!("felis-serve-mission-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut cfg = TestServer::config(64);
    cfg.record = Some(dir.clone());
    let server = TestServer::start_with(cfg).await;
    let mut ws = server.operator().await;
    let t = ws.telemetry().await;
    assert_eq!(t.mission_stage, MissionStage::Idle);

    // Start mission: accepted once built, with a new world revision.
    ws.send(&felis_shared::protocol::ClientMsg::Command { id: 1, cmd: Command::MissionStart }).await;
    let (mut reply, mut hello) = (None, None);
    while reply.is_none() || hello.is_none() {
        match ws.next_where_for(Duration::from_secs(30), |m| matches!(m, ServerMsg::Reply(r) if r.id == 1) || matches!(m, ServerMsg::Hello(h) if h.world_revision == 1)).await {
            ServerMsg::Reply(r) => reply = Some(r.outcome),
            ServerMsg::Hello(h) => hello = Some(h),
            _ => unreachable!(),
        }
    }
    assert!(matches!(reply, Some(Outcome::Accepted(_))), "{reply:?}");
    let Outcome::Refused(why) = ws.command(2, Command::MissionStart).await else { panic!("a second mission was accepted") };
    assert!(why.contains("already running"), "{why}");
    let t = ws.telemetry().await;
    assert!(t.mission_stage.is_running(), "{:?}", t.mission_stage);
    let Outcome::Refused(why) = ws.command(3, Command::Velocity { vx: 0.2, vy: 0.0, wz: 0.0 }).await else { panic!() };
    assert!(why.contains("mission"), "{why}");

    // The mission stands, perceives and plans: it waits for Start with a goal and a spline (the
    // scene may come before or after the telemetry that shows the phase).
    let (mut planned, mut scene) = (None, None);
    while planned.is_none() || scene.is_none() {
        let m = ws
            .next_where_for(Duration::from_secs(30), |m| {
                // The tick that plans comes before the one that starts waiting for Start: a frame
                // may show Planned without the awaited button yet.
                matches!(m, ServerMsg::Telemetry(t) if t.mission_stage != MissionStage::At(Phase::Perceive) && (t.mission_stage != MissionStage::At(Phase::PlanBase) || t.metrics.awaiting.is_some()))
                    || matches!(m, ServerMsg::Scene(s) if s.goal.is_some())
            })
            .await;
        match m {
            ServerMsg::Telemetry(t) => {
                assert_eq!(t.mission_stage, MissionStage::At(Phase::PlanBase), "failure: {:?}", t.metrics.failure);
                planned.get_or_insert(t);
            }
            ServerMsg::Scene(s) => scene = Some(s),
            _ => unreachable!(),
        }
    }
    let (t, scene) = (planned.unwrap(), scene.unwrap());
    assert_eq!(t.metrics.awaiting, Some(Request::Start));
    assert_eq!(t.control.mode, Mode::Standing);
    assert!(scene.spline.as_ref().is_some_and(|s| s.samples_w.len() >= 2), "{scene:?}");
    assert!(scene.chosen.is_some() && !scene.contacts.is_empty());
    let t = ws.telemetry().await;
    assert!(t.metrics.goal_distance_m.is_some_and(|d| d > 0.0 && d < 3.0), "{:?}", t.metrics.goal_distance_m);

    // Push now: refused, naming what the mission waits for. Start: the confirmation.
    let Outcome::Refused(why) = ws.command(4, Command::Request(Request::Push)).await else { panic!("push accepted before start") };
    assert!(why.contains("Start"), "{why}");
    assert!(matches!(ws.command(5, Command::Request(Request::Start)).await, Outcome::Accepted(_)));
    let t = ws
        .next_where_for(Duration::from_secs(10), |m| matches!(m, ServerMsg::Telemetry(t) if t.mission_stage != MissionStage::At(Phase::PlanBase)))
        .await;
    let ServerMsg::Telemetry(t) = t else { unreachable!() };
    match t.mission_stage {
        MissionStage::At(Phase::Navigate) => {
            // A navigation policy is installed: abort the walk from the console.
            assert!(matches!(ws.command(6, Command::MissionAbort).await, Outcome::Accepted(_)));
            let t = ws.next_where_for(Duration::from_secs(5), |m| matches!(m, ServerMsg::Telemetry(t) if t.mission_stage == MissionStage::Aborted)).await;
            let ServerMsg::Telemetry(t) = t else { unreachable!() };
            assert!(t.metrics.failure.as_deref().is_some_and(|f| f.contains("console")), "{:?}", t.metrics.failure);
            let t = ws.next_where_for(Duration::from_secs(5), |m| matches!(m, ServerMsg::Telemetry(t) if t.control.mode == Mode::Damping)).await;
            assert!(matches!(t, ServerMsg::Telemetry(_)));
        }
        MissionStage::At(Phase::Failed) => {
            // No navigation policy: the loader's reason, and the robot stops safely.
            let why = t.metrics.failure.clone().unwrap_or_default();
            assert!(why.contains("navigation"), "{why}");
        }
        other => panic!("after Start: {other:?}, failure {:?}", t.metrics.failure),
    }
    // The mission ended; the stream goes on and the phase stays readable in /api/state.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let t = ws.telemetry().await;
    assert!(!t.mission_stage.is_running(), "{:?}", t.mission_stage);
    let (status, body) = http_get(server.addr, "/api/state").await;
    assert_eq!(status, 200);
    assert!(body.contains("\"mission_stage\":\"ABORTED\"") || body.contains("\"mission_stage\":\"FAILED\""), "{body}");
    assert!(body.contains("\"mission_preset\":\"felis\""), "the live missions' preset: {body}");
    ws.close().await;
    server.stop();

    // The mission's world (revision 1) is the second file: state, phases, perception, policies.
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|e| e == "mcap")).collect();
    files.sort();
    assert_eq!(files.len(), 2, "{files:?}");
    let rec = Recording::open(&files[1]).unwrap();
    let scan = rec.scan(true);
    assert!(scan.summary.complete, "{:?}", scan.summary.warnings);
    let phases: Vec<String> = scan
        .messages
        .iter()
        .filter(|m| m.topic_name == "/mission/phase")
        .map(|m| serde_json::from_slice::<serde_json::Value>(&m.data).unwrap()["phase"].as_str().unwrap().to_string())
        .collect();
    for p in ["perceive", "plan_base", "failed"] {
        assert!(phases.iter().any(|x| x == p), "{p} not in {phases:?}");
    }
    assert!(scan.summary.count("/perception/scene") >= 1, "the mission's perception runs are in the file");
    assert!(scan.summary.count("/lidar/points") >= 3, "the clouds the mission took");
    // Walking ran the locomotion and navigation policies.
    if phases.iter().any(|x| x == "navigate") {
        assert!(scan.summary.count("/policy/observation") > 0 && scan.summary.count("/policy/action") > 0, "{phases:?}");
    }
    let joints = scan.summary.count("/joint_states");
    assert!(joints > 200, "the session recorder's 200 Hz state: {joints}");
    let csv = std::fs::read_to_string(dir.join("trials.csv")).unwrap();
    let row = csv.lines().nth(2).unwrap_or_default();
    assert!(row.contains("failed"), "the mission's outcome in its row: {csv}");
    std::fs::remove_dir_all(&dir).ok();
}
