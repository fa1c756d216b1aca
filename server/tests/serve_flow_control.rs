//! Flow control (issue 7, a console that draws slowly): a console on `/ws?ack` that acknowledges
//! the frames it has processed (`ClientMsg::Ack`) gets at most `ACK_WINDOW_FRAMES` frames ahead of
//! its acknowledgement; the stream frames beyond are dropped and counted, so when it catches up it
//! sees the state of now, not a backlog. Hello and replies bypass the window; stats wait behind it.
//!
//! The counting is checked on channel-driven connections (`serve_common::channel`) on a paused
//! clock, where the test publishes every frame itself: exact counts, no wall clock. Two thin tests
//! over real TCP against a running server wait for events with generous timeouts.

mod serve_common;

use std::time::Duration;

use felis_shared::protocol::{ACK_WINDOW_FRAMES, ClientMsg, ServerMsg, decode_server};
use futures_util::StreamExt;
use serve_common::channel::{ChannelConsole, frame, hub, seqs, stats};
use serve_common::{Console, TestServer};
use tokio::time::Instant;
use tokio_tungstenite::tungstenite::Message;

const W: u64 = ACK_WINDOW_FRAMES;

/// A console on `/ws?ack` that has acknowledged its first frames (traces, the first stats).
async fn acking_console(hub: &std::sync::Arc<felis_server::serve::Hub>) -> ChannelConsole {
    let mut c = ChannelConsole::connect(hub, true, 1024);
    let first = c.settled().await;
    assert!(first.iter().any(|m| matches!(m, ServerMsg::Traces(_))), "the trace history comes first: {first:?}");
    c.ack().await;
    c
}

#[tokio::test(start_paused = true)]
async fn an_acknowledging_console_that_keeps_up_gets_every_stream_frame() {
    let hub = hub(64);
    let mut c = acking_console(&hub).await;
    for i in 0..200 {
        hub.publish_msg(&frame(i));
        assert_eq!(seqs(&c.settled().await), vec![i], "frame {i}");
        c.ack().await;
    }
    assert_eq!(c.dropped(), 0);
}

#[tokio::test(start_paused = true)]
async fn a_console_behind_its_window_has_stream_frames_dropped_and_then_gets_the_newest() {
    let hub = hub(64);
    let mut c = acking_console(&hub).await;
    // The console stops acknowledging (busy drawing) while 40 stream frames come, and for 5 s
    // after: stats come due meanwhile, and wait behind the window too.
    for i in 0..40 {
        hub.publish_msg(&frame(i));
    }
    tokio::time::sleep(Duration::from_secs(5)).await;
    let stalled = c.take();
    assert_eq!(seqs(&stalled), (0..W as u32).collect::<Vec<_>>(), "exactly a window of frames past the acknowledgement: {stalled:?}");
    assert_eq!(stalled.len() as u64, W, "nothing else either: {stalled:?}");
    assert_eq!(c.dropped(), 40 - W, "the frames beyond the window are dropped and counted");
    assert_eq!(c.queued(), 40, "the hub queued every frame: the window dropped them, not the queue");

    // It catches up: the waiting stats go first (counting the drops), then the newest frame; none
    // of the stall's frames come late.
    c.ack().await;
    hub.publish_msg(&frame(100));
    let resumed = c.settled().await;
    assert_eq!(seqs(&resumed), vec![100], "{resumed:?}");
    let s = stats(&resumed);
    assert_eq!(s.len(), 1, "the deferred stats frame, once: {resumed:?}");
    assert_eq!(s[0].frames_dropped, 40 - W);
    c.ack().await;
    for i in 101..120 {
        hub.publish_msg(&frame(i));
        assert_eq!(seqs(&c.settled().await), vec![i]);
        c.ack().await;
    }
    assert_eq!(c.dropped(), 40 - W, "nothing dropped once it keeps up");
}

#[tokio::test(start_paused = true)]
async fn replies_bypass_a_full_window() {
    let hub = hub(64);
    let mut c = acking_console(&hub).await;
    for i in 0..10 {
        hub.publish_msg(&frame(i));
    }
    assert_eq!(c.settled().await.len() as u64, W, "the window is full");
    c.send(&ClientMsg::Ping { client_ms: 5.0 }).await;
    let got = c.settled().await;
    assert_eq!(got, vec![ServerMsg::Pong { client_ms: 5.0 }], "the pong goes out past the window");
    // A bad frame's error too.
    c.send_bytes(b"garbage".to_vec()).await;
    let got = c.settled().await;
    assert!(matches!(got.as_slice(), [ServerMsg::Error { message }] if message.contains("magic")), "{got:?}");
}

#[tokio::test(start_paused = true)]
async fn stats_in_a_crowded_window_wait_at_most_stats_max_wait_s_on_the_connections_clock() {
    let hub = hub(64);
    let t0 = Instant::now();
    let mut c = acking_console(&hub).await;
    // Three stream frames in flight of the window of four: a deferred frame would leave it more
    // than half full, so the stats due at 1 s wait (up to STATS_MAX_WAIT_S) for a free slot.
    for i in 0..3 {
        hub.publish_msg(&frame(i));
    }
    assert_eq!(seqs(&c.settled().await), vec![0, 1, 2]);
    let wait = felis_server::serve::ws::STATS_MAX_WAIT_S;
    // Due at the 1 s tick; the tick after 1 + wait s sends it.
    tokio::time::sleep_until(t0 + Duration::from_secs_f64(1.0 + wait - 0.5)).await;
    assert_eq!(c.take(), vec![], "the stats wait");
    tokio::time::sleep_until(t0 + Duration::from_secs_f64(1.0 + wait + 0.5)).await;
    let got = c.take();
    assert!(matches!(got.as_slice(), [ServerMsg::Stats(_)]), "after {wait} s the stats take the free slot: {got:?}");
}

#[tokio::test(start_paused = true)]
async fn a_console_that_never_acknowledges_is_limited_by_its_queue_alone() {
    let hub = hub(64);
    let mut c = ChannelConsole::connect(&hub, false, 1024);
    c.settled().await;
    // Bursts within the queue all arrive.
    for burst in 0..5 {
        for i in 0..50 {
            hub.publish_msg(&frame(burst * 50 + i));
        }
        assert_eq!(seqs(&c.settled().await), (burst * 50..burst * 50 + 50).collect::<Vec<_>>());
    }
    assert_eq!(c.dropped(), 0);
    // A burst beyond it: the queue's 64 frames arrive, the rest is dropped for this console.
    for i in 1000..1100 {
        hub.publish_msg(&frame(i));
    }
    assert_eq!(seqs(&c.settled().await), (1000..1064).collect::<Vec<_>>());
    assert_eq!(c.dropped(), 36);
}

/// Over TCP, against a running server: a console on `/ws?ack` that never acknowledges gets no
/// more than a window of frames while its stream frames are dropped, and the stream resumes once
/// it acknowledges.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn over_tcp_an_unacknowledging_console_stops_at_its_window_and_resumes_on_acknowledging() {
    let server = TestServer::start(64).await;
    let mut c = Console::connect_to(server.addr, "/ws?ack").await;
    // Read whatever comes until the server reports frames dropped for this console (at 50 Hz
    // that takes a tick or two; generous for a loaded machine).
    let mut frames = 0u64;
    let mut last_time = f64::NEG_INFINITY;
    let deadline = Instant::now() + Duration::from_secs(60);
    while server.server.hub.dropped_per_client().iter().all(|&(_, d)| d == 0) {
        assert!(Instant::now() < deadline, "no frame dropped for a console that never acknowledges");
        if let Ok(Some(Ok(Message::Binary(b)))) = tokio::time::timeout(Duration::from_millis(50), c.inner.next()).await {
            frames += 1;
            if let Ok(ServerMsg::Telemetry(t)) = decode_server(&b) {
                last_time = t.time_s;
            }
        }
    }
    // Frames still on their way arrive now; more than the window would be a bug, whatever the
    // machine's speed (a slow one only sends fewer).
    while let Ok(Some(Ok(m))) = tokio::time::timeout(Duration::from_millis(300), c.inner.next()).await {
        if let Message::Binary(b) = m {
            frames += 1;
            if let Ok(ServerMsg::Telemetry(t)) = decode_server(&b) {
                last_time = t.time_s;
            }
        }
    }
    assert!(frames <= W, "{frames} frames arrived without an acknowledgement (window {W})");
    c.send(&ClientMsg::Ack { frames }).await;
    let ServerMsg::Telemetry(t) = c.next_where_for(Duration::from_secs(60), |m| matches!(m, ServerMsg::Telemetry(_))).await else { unreachable!() };
    assert!(t.time_s > last_time, "the stream resumed with newer state ({} after {last_time})", t.time_s);
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn client_frames_as_hex_text_are_understood() {
    // What the browser console sends (protocol::client_frame_to_text): a command as hex text.
    let server = TestServer::start(64).await;
    let mut c = Console::connect_to(server.addr, "/ws?ack").await;
    c.take_control(&server.token()).await;
    let frame = felis_shared::protocol::encode_client(&ClientMsg::Command { id: 7, cmd: felis_shared::protocol::Command::Request(felis_shared::modes::Request::Stand) }).unwrap();
    c.send_raw(Message::Text(felis_shared::protocol::client_frame_to_text(&frame).into())).await;
    let reply = c.next_where(|m| matches!(m, ServerMsg::Reply(r) if r.id == 7)).await;
    let ServerMsg::Reply(r) = reply else { unreachable!() };
    assert_eq!(r.outcome, felis_shared::protocol::Outcome::Accepted(felis_shared::modes::Mode::Standing));
    // Text that is not a frame is refused with the reason, the connection stays.
    c.send_raw(Message::Text("not a frame".into())).await;
    assert!(c.error().await.contains("magic"), "a clear reason");
    server.stop();
}
