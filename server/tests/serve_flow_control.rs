//! Flow control (issue 7, a console that draws slowly): a console on `/ws?ack` that acknowledges
//! the frames it has processed (`ClientMsg::Ack`) gets at most `ACK_WINDOW_FRAMES` frames ahead of its
//! acknowledgement; the stream frames beyond are dropped and counted, so when it catches up it
//! sees the state of now, not a backlog. Real time: about 4 s.

mod serve_common;

use std::time::{Duration, Instant};

use felis_shared::protocol::{ACK_WINDOW_FRAMES, ClientMsg, ServerMsg, decode_server};
use futures_util::StreamExt;
use serve_common::{Console, TestServer};
use tokio_tungstenite::tungstenite::Message;

/// Reads for `d`, returning every decoded frame.
async fn read_for(c: &mut Console, d: Duration) -> Vec<ServerMsg> {
    let until = Instant::now() + d;
    let mut out = Vec::new();
    while let Ok(Some(Ok(m))) = tokio::time::timeout_at(until.into(), c.inner.next()).await {
        if let Message::Binary(b) = m {
            out.push(decode_server(&b).expect("server frames decode"));
        }
    }
    out
}

fn telemetry_times(msgs: &[ServerMsg]) -> Vec<f64> {
    msgs.iter().filter_map(|m| if let ServerMsg::Telemetry(t) = m { Some(t.time_s) } else { None }).collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_console_behind_its_acknowledgements_gets_the_newest_state_not_a_backlog() {
    let server = TestServer::start(64).await;
    let mut c = Console::connect_to(server.addr, "/ws?ack").await;
    // Acknowledge everything for half a second: the stream flows at its 50 Hz.
    let mut seen: u64 = 0;
    let mut flowing = Vec::new();
    let until = Instant::now() + Duration::from_millis(500);
    while Instant::now() < until {
        let msgs = read_for(&mut c, Duration::from_millis(40)).await;
        seen += msgs.len() as u64;
        c.send(&ClientMsg::Ack { frames: seen }).await;
        flowing.extend(telemetry_times(&msgs));
    }
    // (25 at 50 Hz; a loaded machine's loop may fall behind real time.)
    assert!(flowing.len() >= 10, "acknowledging console: {} telemetry frames in 0.5 s", flowing.len());

    // Stop acknowledging (a console busy drawing) but keep reading: the server stops at the window.
    // Over the 2.5 s, stats come due (1 Hz) and wait too: only hello and replies (none here) bypass it.
    let stalled = read_for(&mut c, Duration::from_millis(2500)).await;
    let stalled_telemetry = telemetry_times(&stalled).len() as u64;
    let most = ACK_WINDOW_FRAMES;
    assert!(
        stalled.len() as u64 <= most,
        "{} frames ({stalled_telemetry} telemetry) arrived in the 2.5 s past the last acknowledgement (at most {most} expected)",
        stalled.len()
    );
    seen += stalled.len() as u64;
    let last_before = telemetry_times(&stalled).last().copied().or(flowing.last().copied()).unwrap();

    // Catch up: the stream resumes with the state of now (the frames of the stall were dropped).
    c.send(&ClientMsg::Ack { frames: seen }).await;
    let mut resumed = Vec::new();
    let mut dropped = 0;
    let until = Instant::now() + Duration::from_millis(600);
    while Instant::now() < until {
        let msgs = read_for(&mut c, Duration::from_millis(40)).await;
        seen += msgs.len() as u64;
        c.send(&ClientMsg::Ack { frames: seen }).await;
        for m in &msgs {
            if let ServerMsg::Stats(s) = m {
                dropped = dropped.max(s.frames_dropped);
            }
        }
        resumed.extend(telemetry_times(&msgs));
    }
    assert!(resumed.len() >= 10, "after catching up: {} telemetry frames in 0.6 s", resumed.len());
    assert!(resumed[0] - last_before > 1.0, "the first frame after the stall is {:.2} s newer than the last before it: a backlog", resumed[0] - last_before);
    // The stats frame of the second after the stall counts what was dropped (one a second).
    if dropped == 0 {
        let more = read_for(&mut c, Duration::from_millis(1100)).await;
        dropped = more.iter().filter_map(|m| if let ServerMsg::Stats(s) = m { Some(s.frames_dropped) } else { None }).max().unwrap_or(0);
    }
    assert!(dropped >= 40, "dropped for the stalled console: {dropped}");

    // A console on plain /ws that never acknowledges gets the whole stream.
    let mut plain = Console::connect(server.addr).await;
    let n = telemetry_times(&read_for(&mut plain, Duration::from_millis(1000)).await).len();
    assert!(n >= 25, "plain /ws: {n} telemetry frames in 1 s");
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn client_frames_as_hex_text_are_understood() {
    // What the browser console sends (protocol::client_frame_to_text): a command as hex text.
    let server = TestServer::start(64).await;
    let mut c = Console::connect_to(server.addr, "/ws?ack").await;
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
