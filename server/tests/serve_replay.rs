//! `felis replay FILE --bind` drives the console protocol (issue 9 "replay drives the console
//! protocol"): a short recorded stand run is served over a real socket; the console receives the
//! hello (the world rebuilt from scenario + seed), the replay status, telemetry and truth-labelled
//! clouds; pause holds the playhead, seek moves it (and the recorded state with it), speed scales
//! it; every robot command is refused with the reason; bad recordings give a clear error or a
//! partial replay with a warning.

mod serve_common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

use felis_server::cli::record::SimRecording;
use felis_server::cli::sim::stand_observed;
use felis_server::record::RecorderOptions;
use felis_server::serve::replay::{ReplayError, ReplayOptions, ReplaySource};
use felis_server::serve::Server;
use felis_shared::modes::{Mode, Refusal, Request};
use felis_shared::protocol::{Command, LabelSource, Outcome, ReplayControl, ReplayStatus, ServerMsg, Telemetry};
use serve_common::{Console, TestServer, http_get};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("felis-replay-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A 2 s recorded stand run of the default scenario, seed 3.
fn recorded(dir: &Path) -> PathBuf {
    let mut rec = SimRecording::start(dir, "default", 3, RecorderOptions::blocking());
    stand_observed("default", 3, 2.0, Some(&mut rec)).expect("stand run");
    let s = rec.finish();
    assert!(s.recorded, "{:?}", s.unrecorded_reason);
    s.file.expect("a file")
}

async fn serve(src: ReplaySource, opts: ReplayOptions) -> TestServer {
    TestServer::serve(Server::replay(src, opts, None, 16).expect("replay server starts")).await
}

async fn status(ws: &mut Console, pred: impl Fn(&ReplayStatus) -> bool) -> ReplayStatus {
    match ws.next_where(|m| matches!(m, ServerMsg::Replay(r) if pred(r))).await {
        ServerMsg::Replay(r) => r,
        _ => unreachable!(),
    }
}

fn unix_us() -> u64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_micros() as u64
}

/// The first telemetry made at least `after_ms` from now (frames already in flight are skipped).
async fn fresh_telemetry(ws: &mut Console, after_ms: u64) -> Telemetry {
    let after = unix_us() + after_ms * 1000;
    match ws.next_where(|m| matches!(m, ServerMsg::Telemetry(t) if t.sent_unix_us >= after)).await {
        ServerMsg::Telemetry(t) => t,
        _ => unreachable!(),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_replay_drives_the_console_protocol() {
    let dir = temp_dir("drive");
    let file = recorded(&dir);
    let src = ReplaySource::load(&file).expect("a complete recording loads");
    assert!(src.complete && src.world.is_some(), "{:?}", src.warnings);
    let server = serve(src, ReplayOptions { play: true, speed: 1.0, repeat: false }).await;
    let mut ws = Console::connect(server.addr).await;

    // Hello with the rebuilt world's geoms, then the replay status.
    let ServerMsg::Hello(hello) = ws.next_where(|m| matches!(m, ServerMsg::Hello(_))).await else { unreachable!() };
    assert_eq!((hello.scenario.as_str(), hello.seed), ("default", 3));
    assert!(hello.geoms.len() >= 20, "robot geoms: {}", hello.geoms.len());
    assert!(hello.capabilities.iter().any(|c| c.starts_with("REPLAY")), "{:?}", hello.capabilities);
    let st = status(&mut ws, |_| true).await;
    assert_eq!(st.file, file.file_name().unwrap().to_string_lossy());
    assert!(st.end_s > 1.9 && st.start_s < 0.1, "{st:?}");
    assert!(st.complete);

    // Telemetry arrives, the recorded mode, every request refused because this is a replay.
    let t = ws.telemetry().await;
    assert_eq!(t.robot.geom_poses.len(), hello.geoms.len());
    assert_eq!(t.control.mode, Mode::Standing, "the stand run records Standing");
    assert!(t.control.allowed.iter().all(|v| v.refusal == Some(Refusal::Replay)), "{:?}", t.control.allowed);
    assert!(t.robot.base.p[2] > 0.15, "base height {:?}", t.robot.base.p);
    let cloud = ws.next_where(|m| matches!(m, ServerMsg::Cloud(_))).await;
    let ServerMsg::Cloud(cloud) = cloud else { unreachable!() };
    assert_eq!(cloud.label_source, LabelSource::Truth);
    assert!(cloud.points_mm.len() > 1000, "{} points", cloud.points_mm.len());

    // Robot commands (from the lease holder) are refused with the reason.
    ws.take_control(&server.token()).await;
    for (id, cmd) in [
        (1, Command::Request(Request::Stand)),
        (2, Command::Request(Request::Kill)),
        (3, Command::Velocity { vx: 0.2, vy: 0.0, wz: 0.0 }),
        (4, Command::ResetScenario { seed: None }),
        (5, Command::MissionStart),
    ] {
        match ws.command(id, cmd).await {
            Outcome::Refused(why) => assert!(why.contains("replay"), "{cmd:?}: {why}"),
            o => panic!("{cmd:?} accepted in a replay: {o:?}"),
        }
    }

    // Pause: the playhead holds.
    assert!(matches!(ws.command(10, Command::Replay(ReplayControl::Pause)).await, Outcome::Accepted(_)));
    status(&mut ws, |s| !s.playing).await;
    let a = fresh_telemetry(&mut ws, 50).await;
    let b = fresh_telemetry(&mut ws, 600).await;
    assert_eq!(a.time_s, b.time_s, "paused, yet time moved");

    // Seek: the playhead and the state follow.
    assert!(matches!(ws.command(11, Command::Replay(ReplayControl::Seek { t_s: 0.5 })).await, Outcome::Accepted(_)));
    let st = status(&mut ws, |s| (s.position_s - 0.5).abs() < 1e-6).await;
    assert!(!st.playing);
    let t = fresh_telemetry(&mut ws, 50).await;
    assert!((t.time_s - 0.5).abs() < 1e-6, "after seek: {}", t.time_s);

    // Speed: bounded; 4× moves the playhead about four times as fast as the wall clock.
    match ws.command(12, Command::Replay(ReplayControl::Speed { x: 100.0 })).await {
        Outcome::Refused(why) => assert!(why.contains("outside"), "{why}"),
        o => panic!("speed 100 accepted: {o:?}"),
    }
    assert!(matches!(ws.command(13, Command::Replay(ReplayControl::Speed { x: 4.0 })).await, Outcome::Accepted(_)));
    let wall_us = unix_us();
    assert!(matches!(ws.command(14, Command::Replay(ReplayControl::Play)).await, Outcome::Accepted(_)));
    let t = fresh_telemetry(&mut ws, 250).await;
    let dt_wall = (t.sent_unix_us - wall_us) as f64 * 1e-6;
    let advanced = t.time_s - 0.5;
    assert!(advanced > 1.5 * dt_wall && advanced < 4.5 * dt_wall + 0.1, "advanced {advanced:.3} s of recording in {dt_wall:.3} s of wall time at 4×");

    // At the end it stops by itself, with the perception scene recorded at the end of the run.
    let st = status(&mut ws, |s| !s.playing).await;
    assert!((st.position_s - st.end_s).abs() < 1e-6, "{st:?}");
    // (A new console gets the latest scene on connect; the first one may have seen it go by already.)
    let mut ws2 = Console::connect(server.addr).await;
    let scene = ws2.next_where_for(Duration::from_secs(5), |m| matches!(m, ServerMsg::Scene(_))).await;
    let ServerMsg::Scene(scene) = scene else { unreachable!() };
    assert!(!scene.clusters.is_empty(), "the stand run's last cloud shows the rock: {scene:?}");
    // The slope arrow from the recorded object's local ground: seed 3 of `default` is a 4–10° plane.
    let slope = scene.slope.expect("the replayed scene has the slope arrow");
    assert!(slope.slope_rad > 3f32.to_radians() && slope.slope_rad < 11f32.to_radians() && slope.ascent_dir_xy.is_some(), "{slope:?}");

    // /api/state says it is a replay.
    let (code, body) = http_get(server.addr, "/api/state").await;
    assert_eq!(code, 200, "{body}");
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["replay"]["file"], st.file);
    assert_eq!(v["allowed_requests"][0]["allowed"], false);

    server.stop();
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_recordings_are_clear_errors_or_partial_replays() {
    let dir = temp_dir("bad");
    std::fs::create_dir_all(&dir).unwrap();

    let empty = dir.join("empty.mcap");
    std::fs::write(&empty, b"").unwrap();
    let e = ReplaySource::load(&empty).err().expect("empty refused");
    assert!(matches!(e, ReplayError::Read(_)) && e.to_string().contains("empty"), "{e}");

    let text = dir.join("text.mcap");
    std::fs::write(&text, b"ply\nformat ascii 1.0\n").unwrap();
    assert!(ReplaySource::load(&text).err().unwrap().to_string().contains("not an MCAP file"));

    // A foreign MCAP: nothing to show, said so.
    let foreign = dir.join("foreign.mcap");
    let mut w = mcap::Writer::new(std::io::BufWriter::new(std::fs::File::create(&foreign).unwrap())).unwrap();
    let sid = w.add_schema("sensor_msgs/Image", "jsonschema", b"{}").unwrap();
    let cid = w.add_channel(sid, "/camera/image", "json", &BTreeMap::new()).unwrap();
    let h = mcap::records::MessageHeader { channel_id: cid, sequence: 0, log_time: 1, publish_time: 1 };
    w.write_to_known_channel(&h, b"{}").unwrap();
    w.finish().unwrap();
    let e = ReplaySource::load(&foreign).err().expect("foreign refused");
    assert!(e.to_string().contains("foreign MCAP"), "{e}");

    // A recording cut in the middle: replayed up to the cut, with a warning.
    let file = recorded(&dir);
    let bytes = std::fs::read(&file).unwrap();
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 6 / 10]).unwrap();
    let src = ReplaySource::load(&cut).expect("a cut recording replays up to the cut");
    assert!(!src.complete);
    assert!(src.warnings.iter().any(|w| w.contains("not closed properly")), "{:?}", src.warnings);
    assert!(src.messages.len() > 100);

    std::fs::remove_dir_all(&dir).ok();
}
