//! A console that never reads must not slow the 200 Hz loop (issue 7): its queue fills, its frames
//! are dropped and counted, a healthy console beside it keeps its 50 Hz stream, and once it
//! vanishes it costs nothing.

mod serve_common;

use std::time::{Duration, Instant};

use felis_shared::protocol::ServerMsg;
use futures_util::StreamExt;
use serve_common::{Console, TestServer};
use tokio_tungstenite::tungstenite::Message;

fn ticks(server: &TestServer) -> u64 {
    server.server.hub.loop_stats.lock().unwrap().ticks
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_never_reads_does_not_slow_the_loop() {
    let server = TestServer::start(4).await;
    // The slow client: a tiny receive buffer, and it never reads.
    let sock = tokio::net::TcpSocket::new_v4().unwrap();
    sock.set_recv_buffer_size(4096).unwrap();
    let stream = sock.connect(server.addr).await.unwrap();
    let (slow, _) = tokio_tungstenite::client_async(format!("ws://{}/ws", server.addr), stream).await.unwrap();
    let mut healthy = Console::connect(server.addr).await;
    healthy.telemetry().await;

    let window = Duration::from_secs(4);
    let (t0, ticks0) = (Instant::now(), ticks(&server));
    let mut telemetry = 0;
    while t0.elapsed() < window {
        if let Ok(Some(Ok(Message::Binary(b)))) = tokio::time::timeout(Duration::from_millis(200), healthy.inner.next()).await
            && matches!(felis_shared::protocol::decode_server(&b), Ok(ServerMsg::Telemetry(_)))
        {
            telemetry += 1;
        }
    }
    let elapsed = t0.elapsed().as_secs_f64();
    let ran = ticks(&server) - ticks0;
    let rate = ran as f64 / elapsed;
    let dropped = server.server.hub.dropped_per_client();
    eprintln!("loop {rate:.1} ticks/s, healthy console got {telemetry} telemetry frames in {elapsed:.2} s, dropped per client {dropped:?}");
    // Real time is 200 ticks/s; allow a loaded CI machine some slack, never a stall.
    assert!(rate > 150.0, "control loop slowed to {rate:.1} ticks/s");
    assert!(telemetry as f64 > 30.0 * elapsed, "healthy console starved: {telemetry} frames");
    let max_dropped = dropped.iter().map(|d| d.1).max().unwrap_or(0);
    assert!(max_dropped > 0, "the slow client never dropped a frame: {dropped:?}");
    assert_eq!(server.server.hub.client_count(), 2);

    // The slow client vanishes: it is removed and the loop goes on.
    drop(slow);
    let t1 = Instant::now();
    while server.server.hub.client_count() > 1 && t1.elapsed() < Duration::from_secs(5) {
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert_eq!(server.server.hub.client_count(), 1, "a vanished client is still registered");
    // The loop goes on: 150 more ticks (0.75 s of a 200 Hz loop) come, within a wait long enough
    // that a loaded machine's scheduler (another build on the same core) cannot make it miss them.
    let (ticks1, t2) = (ticks(&server), Instant::now());
    while ticks(&server) - ticks1 <= 150 && t2.elapsed() < Duration::from_secs(10) {
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert!(ticks(&server) - ticks1 > 150, "the loop stalled after the slow client left: {} ticks in {:.1} s", ticks(&server) - ticks1, t2.elapsed().as_secs_f64());
    server.stop();
}
