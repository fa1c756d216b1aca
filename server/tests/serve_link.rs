//! Operator link safety (issue 33), each test attacking one item: a cross-origin page cannot open
//! `/ws`; without the token nothing commands and off loopback nothing streams; a spectator's Stand
//! is refused naming the holder, a takeover asks the holder; a spectator's Kill is accepted at
//! once; a console dropped while walking leaves the robot Standing within the deadman's 0.5 s of
//! controller time (Damping 5 s later), a silent one stops a mission; a flood of resets does not
//! hold back a Kill; a stalled loop damps the robot and fails `/api/health`; SIGTERM damps and
//! closes the recording; `felis ctl` speaks the protocol with the token; consoles beyond the limit
//! get 503. Waits are for events with generous timeouts; durations are measured in
//! controller time from the server's own stamps, never by counting frames in wall-clock windows.

mod serve_common;

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use felis_server::serve::Hub;
use felis_shared::modes::{Mode, Request};
use felis_shared::protocol::{self, ClientMsg, Command, LeaseStatus, MissionStage, Outcome, ServerMsg};
use serve_common::channel::{ChannelConsole, hub};
use serve_common::{Console, TestServer, http_get, http_get_with};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio_tungstenite::tungstenite;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;

/// The upgrade's HTTP status for `/ws` with this `Origin`.
async fn ws_status(addr: std::net::SocketAddr, origin: &str) -> u16 {
    let mut req = format!("ws://{addr}/ws").into_client_request().unwrap();
    req.headers_mut().insert("Origin", origin.parse().unwrap());
    match tokio_tungstenite::connect_async(req).await {
        Ok((_, resp)) => resp.status().as_u16(),
        Err(tungstenite::Error::Http(resp)) => resp.status().as_u16(),
        Err(e) => panic!("{e}"),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_cross_origin_page_cannot_open_the_stream() {
    let mut cfg = TestServer::config(16);
    cfg.link.allowed_origins = vec!["http://dev.example:3000".into()];
    let server = TestServer::start_with(cfg).await;
    let addr = server.addr;
    assert_eq!(ws_status(addr, "http://evil.example").await, 403, "a foreign page");
    assert_eq!(ws_status(addr, &format!("http://127.0.0.1:{}", addr.port() + 1)).await, 403, "another port is another origin");
    assert_eq!(ws_status(addr, &format!("http://{addr}")).await, 101, "the server's own page");
    assert_eq!(ws_status(addr, "http://dev.example:3000").await, 101, "--allow-origin");
    // DNS rebinding: a page of the attacker's name resolved to 127.0.0.1 names it as Host.
    let mut s = tokio::net::TcpStream::connect(addr).await.unwrap();
    s.write_all(b"GET /api/state HTTP/1.1\r\nHost: evil.example:8480\r\nConnection: close\r\n\r\n").await.unwrap();
    let mut buf = Vec::new();
    tokio::time::timeout(Duration::from_secs(10), s.read_to_end(&mut buf)).await.unwrap().unwrap();
    assert!(String::from_utf8_lossy(&buf).starts_with("HTTP/1.1 403"), "{}", String::from_utf8_lossy(&buf));
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn without_the_token_nothing_commands() {
    let server = TestServer::start(16).await;
    let mut ws = Console::connect(server.addr).await;
    // Unauthenticated on loopback: it watches, but commands are refused with the reason.
    assert_eq!(ws.telemetry().await.control.mode, Mode::Idle);
    let Outcome::Refused(why) = ws.command(1, Command::Request(Request::Stand)).await else { panic!("Stand without the token") };
    assert!(why.contains("not authenticated"), "{why}");
    let Outcome::Refused(why) = ws.command(2, Command::Request(Request::Kill)).await else { panic!("Kill without the token") };
    assert!(why.contains("not authenticated"), "{why}");
    let Outcome::Refused(why) = ws.command(3, Command::TakeControl).await else { panic!() };
    assert!(why.contains("not authenticated"), "{why}");
    // A wrong token: refused, and after three the connection closes.
    assert!(!ws.try_authenticate("0123456789abcdef-wrong").await);
    assert!(!ws.try_authenticate(&server.token()[..20]).await, "a prefix of the token");
    ws.send(&ClientMsg::Auth { token: "wrong-again-0123456789".into(), name: "x".into() }).await;
    let closed = tokio::time::timeout(Duration::from_secs(10), async {
        use futures_util::StreamExt;
        loop {
            match ws.inner.next().await {
                None | Some(Err(_)) | Some(Ok(tungstenite::Message::Close(_))) => return,
                Some(Ok(_)) => {}
            }
        }
    })
    .await;
    assert!(closed.is_ok(), "the connection closes after three wrong tokens");
    assert_eq!(server.server.hub.mode(), Mode::Idle, "nothing was commanded");
    // /api: a wrong bearer token is refused, the right one (or none, on loopback) answered.
    assert_eq!(http_get_with(server.addr, "/api/state", "Authorization: Bearer nope\r\n").await.0, 401);
    let auth = format!("Authorization: Bearer {}\r\n", server.token());
    assert_eq!(http_get_with(server.addr, "/api/state", &auth).await.0, 200);
    server.stop();

    // Bound off loopback: the stream and the API need the token.
    let mut cfg = TestServer::config(16);
    cfg.link.loopback = false;
    let server = TestServer::start_with(cfg).await;
    assert_eq!(http_get(server.addr, "/api/health").await.0, 401);
    assert_eq!(http_get_with(server.addr, "/api/health", &format!("Authorization: Bearer {}\r\n", server.token())).await.0, 200);
    let mut ws = Console::connect(server.addr).await;
    ws.send(&ClientMsg::Ping { client_ms: 1.0 }).await;
    let first = ws.next_where(|_| true).await;
    assert!(matches!(&first, ServerMsg::Error { message } if message.contains("Auth")), "no stream before the token: {first:?}");
    let mut ws = Console::connect(server.addr).await;
    ws.send(&ClientMsg::Auth { token: server.token(), name: "ctl".into() }).await;
    let first = ws.next_where(|_| true).await;
    assert!(matches!(&first, ServerMsg::Session(s) if s.authenticated), "{first:?}");
    ws.next_where(|m| matches!(m, ServerMsg::Hello(_))).await;
    server.stop();
}

/// The reply to command `id` among `msgs`.
fn reply_of(msgs: &[ServerMsg], id: u32) -> Option<Outcome> {
    msgs.iter().find_map(|m| match m {
        ServerMsg::Reply(r) if r.id == id => Some(r.outcome.clone()),
        _ => None,
    })
}

fn last_lease(msgs: &[ServerMsg]) -> Option<LeaseStatus> {
    msgs.iter().rev().find_map(|m| if let ServerMsg::Lease(l) = m { Some(l.clone()) } else { None })
}

async fn authenticated(hub: &Arc<Hub>, name: &str) -> ChannelConsole {
    let mut c = ChannelConsole::connect(hub, false, 1024);
    c.send(&ClientMsg::Auth { token: hub.cfg.link.token.expose().into(), name: name.into() }).await;
    assert!(c.take().iter().any(|m| matches!(m, ServerMsg::Session(s) if s.authenticated)));
    c
}

#[tokio::test(start_paused = true)]
async fn a_spectator_is_refused_with_the_holder_and_a_takeover_asks_the_holder() {
    let hub = hub(64);
    let mut a = authenticated(&hub, "console A").await;
    let mut b = authenticated(&hub, "console B").await;
    a.send(&ClientMsg::Command { id: 1, cmd: Command::TakeControl }).await;
    assert!(matches!(reply_of(&a.take(), 1), Some(Outcome::Accepted(_))), "nobody held it: granted at once");
    let lease = last_lease(&b.take()).expect("the spectator is told");
    assert_eq!(lease.holder.as_ref().map(|h| h.client), Some(a.id));

    // The spectator's Stand: refused, naming who holds control.
    b.send(&ClientMsg::Command { id: 2, cmd: Command::Request(Request::Stand) }).await;
    let Some(Outcome::Refused(why)) = reply_of(&b.take(), 2) else { panic!("a spectator's Stand was not refused") };
    assert!(why.contains("spectator") && why.contains(&format!("console {}", a.id)) && why.contains("console A"), "{why}");

    // B asks; A sees the takeover and refuses: B is told, A keeps control.
    b.send(&ClientMsg::Command { id: 3, cmd: Command::TakeControl }).await;
    let lease = last_lease(&a.take()).unwrap();
    assert_eq!(lease.takeover.map(|t| t.client), Some(b.id), "the holder is asked");
    a.send(&ClientMsg::Command { id: 4, cmd: Command::AnswerTakeover { allow: false } }).await;
    assert!(matches!(reply_of(&a.take(), 4), Some(Outcome::Accepted(_))));
    let got = b.take();
    let Some(Outcome::Refused(why)) = reply_of(&got, 3) else { panic!("{got:?}") };
    assert!(why.contains("refused"), "{why}");
    assert_eq!(hub.lease_status().holder.map(|h| h.client), Some(a.id));

    // B asks again and A does not answer: granted after TAKEOVER_WAIT_S.
    b.send(&ClientMsg::Command { id: 5, cmd: Command::TakeControl }).await;
    assert_eq!(reply_of(&b.take(), 5), None, "waits for the holder");
    tokio::time::sleep(Duration::from_secs_f64(protocol::TAKEOVER_WAIT_S - 0.5)).await;
    assert_eq!(reply_of(&b.take(), 5), None, "still within the holder's time");
    tokio::time::sleep(Duration::from_secs(1)).await;
    assert!(matches!(reply_of(&b.take(), 5), Some(Outcome::Accepted(_))), "granted once the wait ran out");
    assert_eq!(hub.lease_status().holder.map(|h| h.client), Some(b.id));
    a.send(&ClientMsg::Command { id: 6, cmd: Command::Request(Request::Stand) }).await;
    assert!(matches!(reply_of(&a.take(), 6), Some(Outcome::Refused(_))), "the old holder is a spectator now");

    // The holder leaves: control is free.
    b.vanish().await.ok();
    assert_eq!(hub.lease_status().holder, None);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_spectators_kill_is_accepted_at_once() {
    let server = TestServer::start(64).await;
    let mut op = server.operator().await;
    assert_eq!(op.command(1, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    let mut spectator = server.spectator().await;
    let Outcome::Refused(why) = spectator.command(2, Command::Request(Request::Sit)).await else { panic!() };
    assert!(why.contains("spectator"), "{why}");
    // Kill: the reply carries the verdict of the tick that took it, Killed.
    assert_eq!(spectator.command(3, Command::Request(Request::Kill)).await, Outcome::Accepted(Mode::Killed));
    op.next_where(|m| matches!(m, ServerMsg::Telemetry(t) if t.control.mode == Mode::Killed)).await;
    let (_, body) = http_get(server.addr, "/api/state").await;
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["lease"]["holder"]["client"], serde_json::json!(server.server.hub.lease_status().holder.unwrap().client), "{body}");
    server.stop();
}

/// A server with the shipped locomotion policy, so the robot can walk.
async fn walking_server() -> TestServer {
    let mut cfg = TestServer::config(64);
    cfg.policy = felis_server::serve::ServeConfig::new("default", 1).policy;
    assert!(cfg.policy.is_some(), "assets/policies/locomotion.onnx is shipped");
    TestServer::start_with(cfg).await
}

/// Stands the robot and starts walking (Start waits for a good stand).
async fn walk(op: &mut Console) {
    assert_eq!(op.command(10, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    op.next_where_for(Duration::from_secs(30), |m| matches!(m, ServerMsg::Telemetry(t) if t.control.verdict(Request::Start).is_some_and(|v| v.is_allowed())))
        .await;
    assert_eq!(op.command(11, Command::Request(Request::Start)).await, Outcome::Accepted(Mode::Walking));
    assert_eq!(op.command(12, Command::Velocity { vx: 0.3, vy: 0.0, wz: 0.0 }).await, Outcome::Accepted(Mode::Walking));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_console_dropped_while_walking_leaves_the_robot_standing_within_the_deadman() {
    let server = walking_server().await;
    let mut op = server.operator().await;
    let mut watcher = server.spectator().await;
    walk(&mut op).await;
    op.close().await;

    // The deadman's report (controller time): the trip came DEADMAN_S after the last heartbeat.
    let ServerMsg::Lease(lease) = watcher.next_where_for(Duration::from_secs(20), |m| matches!(m, ServerMsg::Lease(l) if l.link_lost.is_some())).await else {
        unreachable!()
    };
    let lost = lease.link_lost.unwrap();
    assert!(lease.holder.is_none(), "the dropped console's lease ended");
    let silent = lost.tripped_s - lost.last_heartbeat_s;
    // Never early. Late by one 5 ms tick on an idle machine; controller time follows the wall
    // clock, so a loop thread descheduled on a loaded 2-core machine adds its stall (the watchdog's
    // concern, not the deadman's): LATE_S allows for that.
    const LATE_S: f64 = 0.25;
    assert!((protocol::DEADMAN_S..protocol::DEADMAN_S + LATE_S).contains(&silent), "tripped after {silent:.3} s of silence: {lost:?}");
    assert!(lost.message.contains("WALKING") && lost.message.contains("Standing"), "{}", lost.message);
    // Standing, with no velocity command, within the deadman's time of the last heartbeat.
    let ServerMsg::Telemetry(t) = watcher.next_where_for(Duration::from_secs(10), |m| matches!(m, ServerMsg::Telemetry(t) if t.control.mode != Mode::Walking)).await else {
        unreachable!()
    };
    assert_eq!(t.control.mode, Mode::Standing);
    assert_eq!(t.robot.cmd_vel, [0.0; 3]);
    assert!(t.time_s - lost.last_heartbeat_s <= protocol::DEADMAN_S + LATE_S, "Standing at {:.3} s, last heartbeat {:.3} s", t.time_s, lost.last_heartbeat_s);

    // A console that comes back is shown the loss.
    let mut back = Console::connect(server.addr).await;
    let ServerMsg::Lease(l) = back.next_where(|m| matches!(m, ServerMsg::Lease(_))).await else { unreachable!() };
    assert_eq!(l.link_lost.map(|x| x.count), Some(1));

    // Not back within DEADMAN_DAMPING_S: Damping.
    let ServerMsg::Telemetry(d) = watcher.next_where_for(Duration::from_secs(30), |m| matches!(m, ServerMsg::Telemetry(t) if t.control.mode == Mode::Damping)).await else {
        unreachable!()
    };
    assert!(d.time_s - lost.tripped_s >= protocol::DEADMAN_DAMPING_S, "damped {:.2} s after the trip", d.time_s - lost.tripped_s);
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_silent_console_stops_the_mission() {
    let server = TestServer::start(64).await;
    let mut op = server.operator().await;
    op.send(&ClientMsg::Command { id: 1, cmd: Command::MissionStart }).await;
    op.next_where_for(Duration::from_secs(60), |m| matches!(m, ServerMsg::Telemetry(t) if t.mission_stage.is_running())).await;
    // The page hangs: the connection stays, the heartbeats stop.
    op.stop_heartbeats();
    let ServerMsg::Telemetry(t) = op.next_where_for(Duration::from_secs(20), |m| matches!(m, ServerMsg::Telemetry(t) if !t.mission_stage.is_running())).await else {
        unreachable!()
    };
    assert_eq!(t.mission_stage, MissionStage::Aborted);
    assert!(t.metrics.failure.as_deref().is_some_and(|f| f.contains("link lost")), "{:?}", t.metrics.failure);
    assert_ne!(t.control.mode, Mode::Damping, "the mission stops with the robot standing, not damped at once");
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_flood_of_resets_does_not_hold_back_a_kill() {
    let server = TestServer::start(64).await;
    let mut flooder = server.operator().await;
    assert_eq!(flooder.command(1, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    let mut other = server.spectator().await;
    for i in 0..500 {
        flooder.send(&ClientMsg::Command { id: 100 + i, cmd: Command::ResetScenario { seed: Some(u64::from(i)) } }).await;
    }
    let sent = Instant::now();
    other.send(&ClientMsg::Command { id: 2, cmd: Command::Request(Request::Kill) }).await;
    let ServerMsg::Reply(kill) = other.next_where_for(Duration::from_secs(30), |m| matches!(m, ServerMsg::Reply(r) if r.id == 2)).await else { unreachable!() };
    let took = sent.elapsed();
    // The reply carries the mode after the tick that took the kill.
    assert_eq!(kill.outcome, Outcome::Accepted(Mode::Killed));
    // Generous for a loaded 2-core machine; the loop takes the kill lane at its next tick.
    assert!(took < Duration::from_secs(3), "the kill took {took:?}");
    // The flood itself was limited (resets that get through later may rebuild the world: the
    // kill cancels only those already being built).
    let ServerMsg::Reply(r) = flooder
        .next_where_for(Duration::from_secs(30), |m| matches!(m, ServerMsg::Reply(r) if matches!(&r.outcome, Outcome::Refused(w) if w.contains("rate limited"))))
        .await
    else {
        unreachable!()
    };
    assert!(r.id >= 100);
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_stalled_loop_damps_the_robot_and_fails_health() {
    let mut cfg = TestServer::config(64);
    cfg.link.stall_ms = 100.0;
    let server = TestServer::start_with(cfg).await;
    let mut op = server.operator().await;
    assert_eq!(op.command(1, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    // Past the watchdog's start-up grace (WATCHDOG_GRACE_START ticks).
    let grace = u64::from(felis_server::serve::sim_loop::WATCHDOG_GRACE_START);
    op.next_where(|m| matches!(m, ServerMsg::Telemetry(t) if t.tick > 2 * grace)).await;
    server.server.hub.inject_stall_ms.store(400, Ordering::Relaxed);
    op.next_where_for(Duration::from_secs(20), |m| matches!(m, ServerMsg::Telemetry(t) if t.control.mode == Mode::Damping)).await;
    let (status, body) = http_get(server.addr, "/api/health").await;
    assert_eq!(status, 503, "{body}");
    let v: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(v["status"], "fault");
    assert!(v["reason"].as_str().is_some_and(|r| r.contains("stalled") && r.contains("late")), "{body}");
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_damps_the_robot_and_closes_the_recording() {
    use std::io::BufRead;
    let dir = std::env::temp_dir().join(format!("felis-serve-sigterm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_felis"))
        .args(["serve", "--bind", "127.0.0.1:0", "--perception-hz", "0", "--stall-ms", "60000", "--record"])
        .arg(&dir)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("felis serve starts");
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    // The printed URL carries the token in its fragment.
    let mut line = String::new();
    let url = loop {
        line.clear();
        assert!(stderr.read_line(&mut line).unwrap() > 0, "felis serve ended before printing its URL");
        if let Some(u) = line.split_whitespace().find(|w| w.starts_with("http://")) {
            break u.to_string();
        }
    };
    let token = protocol::token_from_url(&url).expect("#token= in the printed URL");
    assert!(!url.contains('?'), "the token is not in the query: {url}");
    let addr: std::net::SocketAddr = url.trim_start_matches("http://").split('/').next().unwrap().parse().unwrap();
    let mut op = Console::connect(addr).await;
    op.take_control(&token).await;
    assert_eq!(op.command(1, Command::Request(Request::Stand)).await, Outcome::Accepted(Mode::Standing));
    op.next_where(|m| matches!(m, ServerMsg::Telemetry(t) if t.control.mode == Mode::Standing)).await;
    // SAFETY: sending a signal to the child this test started.
    unsafe {
        libc::kill(child.id() as i32, libc::SIGTERM);
    }
    let ServerMsg::Telemetry(t) = op.next_where(|m| matches!(m, ServerMsg::Telemetry(t) if t.control.mode != Mode::Standing)).await else { unreachable!() };
    assert_eq!(t.control.mode, Mode::Damping, "damped before the server stops");
    let deadline = Instant::now() + Duration::from_secs(30);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(Instant::now() < deadline, "felis serve did not exit after SIGTERM");
        tokio::time::sleep(Duration::from_millis(100)).await;
    };
    assert!(status.success(), "{status:?}");
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut stderr, &mut rest).ok();
    assert!(rest.contains("SIGTERM"), "{rest}");
    let file = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()).find(|p| p.extension().is_some_and(|e| e == "mcap")).expect("a recording");
    let rec = felis_server::record::reader::Recording::open(&file).unwrap();
    assert!(rec.scan(false).summary.complete, "the recording was closed properly");
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs `felis ctl ARGS` against `addr` off the runtime's threads: (success, stdout, stderr).
async fn ctl(addr: std::net::SocketAddr, args: &[&str]) -> (bool, String, String) {
    let mut all = vec!["ctl".to_string(), "--url".into(), format!("http://{addr}")];
    all.extend(args.iter().map(|a| a.to_string()));
    let out = tokio::task::spawn_blocking(move || std::process::Command::new(env!("CARGO_BIN_EXE_felis")).args(&all).output().expect("felis ctl runs"))
        .await
        .unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn felis_ctl_speaks_the_protocol_with_the_token() {
    let server = TestServer::start(64).await;
    let (addr, token) = (server.addr, server.token());
    let (ok, out, err) = ctl(addr, &["--token", &token, "request", "stand"]).await;
    assert!(ok && out.contains("accepted"), "{out}{err}");
    // /api/state follows at the next telemetry tick.
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let (ok, out, err) = ctl(addr, &["--token", &token, "state"]).await;
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
        if v["mode"] == "Standing" {
            break;
        }
        assert!(Instant::now() < deadline, "{v}");
    }
    let (ok, _, err) = ctl(addr, &["--token", "0123456789abcdef-wrong", "request", "sit"]).await;
    assert!(!ok && err.contains("wrong token"), "{err}");
    let (ok, _, err) = ctl(addr, &["mission", "start"]).await;
    assert!(!ok && err.contains("token"), "no token, no command: {err}");

    // `hold` keeps the lease: a console is a spectator meanwhile, and is told who holds it.
    let hold = tokio::spawn(async move { ctl(addr, &["--token", &token, "hold", "--seconds", "3"]).await });
    let mut watcher = server.spectator().await;
    watcher.next_where(|m| matches!(m, ServerMsg::Lease(l) if l.holder.as_ref().is_some_and(|h| h.name == "felis ctl"))).await;
    let Outcome::Refused(why) = watcher.command(1, Command::Request(Request::Sit)).await else { panic!("a spectator's Sit accepted") };
    assert!(why.contains("felis ctl"), "{why}");
    let (ok, _, err) = hold.await.unwrap();
    assert!(ok && err.contains("released"), "{err}");
    assert_eq!(server.server.hub.lease_status().holder, None);
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn consoles_beyond_the_limit_are_turned_away() {
    let mut cfg = TestServer::config(16);
    cfg.link.max_clients = 2;
    let server = TestServer::start_with(cfg).await;
    let own = format!("http://{}", server.addr);
    let mut a = Console::connect(server.addr).await;
    let mut b = Console::connect(server.addr).await;
    a.telemetry().await;
    b.telemetry().await;
    assert_eq!(ws_status(server.addr, &own).await, 503, "a third console");
    a.close().await;
    // Once the first is gone (unregistered), there is room again.
    let deadline = Instant::now() + Duration::from_secs(20);
    while ws_status(server.addr, &own).await != 101 {
        assert!(Instant::now() < deadline, "room again after a console left");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    server.stop();
}
