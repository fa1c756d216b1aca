//! A console that never reads must not slow the 200 Hz loop (issue 7): publishing never waits on a
//! client, its queue fills and its frames are dropped and counted, a healthy console beside it
//! keeps its whole stream, it still ends up with the newest scene, and once it vanishes it is
//! removed and costs nothing.
//!
//! The logic is checked on channel-driven connections (`serve_common::channel`) on a paused clock,
//! the test publishing into the hub as the sim loop does: exact counts, no wall clock. A thin test
//! over real TCP against a running server waits for events with generous timeouts.

mod serve_common;

use std::sync::Arc;
use std::time::{Duration, Instant};

use felis_server::serve::{Hub, hub::encode};
use felis_shared::protocol::{Scene, ServerMsg};
use futures_util::StreamExt;
use serve_common::channel::{ChannelConsole, frame, hub, seqs, settle};
use serve_common::{Console, TestServer};

const QUEUE: usize = 4;

fn scene(revision: u32) -> axum::body::Bytes {
    let s = Scene {
        revision,
        cloud_time_s: f64::from(revision),
        cloud_points: 0,
        clusters: Vec::new(),
        slope: None,
        goal: None,
        contacts: Vec::new(),
        chosen: None,
        spline: None,
        perception_ms: 0.0,
        note: None,
    };
    encode(&ServerMsg::Scene(s)).unwrap()
}

/// Publishes `frames` from a thread of its own, as the sim loop does, while this runtime runs
/// nothing: it must finish though no console reads.
fn publish_from_a_loop_thread(hub: &Arc<Hub>, frames: std::ops::Range<u32>) {
    let hub = hub.clone();
    let (done_tx, done_rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for i in frames {
            hub.publish_msg(&frame(i));
        }
        done_tx.send(()).ok();
    });
    done_rx.recv_timeout(Duration::from_secs(60)).expect("publishing waited for a console");
}

#[tokio::test(start_paused = true)]
async fn publishing_never_waits_for_consoles() {
    let hub = hub(QUEUE);
    let mut a = ChannelConsole::connect(&hub, false, 1);
    let mut b = ChannelConsole::connect(&hub, true, 1);
    a.settled().await;
    b.settled().await;
    // Nobody reads while the loop publishes 1000 frames: each console's queue takes its first
    // frames, the rest are dropped for it and counted.
    publish_from_a_loop_thread(&hub, 0..1000);
    for c in [&a, &b] {
        assert_eq!(c.queued(), QUEUE as u64);
        assert_eq!(c.dropped(), 1000 - QUEUE as u64);
    }
    assert_eq!(hub.client_count(), 2);
}

#[tokio::test(start_paused = true)]
async fn a_console_that_stopped_reading_costs_a_healthy_one_nothing_and_gets_the_newest_scene() {
    let hub = hub(QUEUE);
    // The slow console's transport holds one frame, and it reads nothing until told.
    let mut slow = ChannelConsole::connect(&hub, false, 1);
    let mut healthy = ChannelConsole::connect(&hub, false, 1024);
    healthy.settled().await;
    // 400 frames in bursts the healthy console's queue holds, the scene changing meanwhile.
    let mut got = Vec::new();
    for burst in 0..100 {
        for k in 0..QUEUE as u32 {
            hub.publish_msg(&frame(burst * QUEUE as u32 + k));
        }
        if burst % 10 == 0 {
            hub.scene.send_replace(Some(scene(burst / 10 + 1)));
        }
        got.extend(healthy.settled().await);
    }
    assert_eq!(seqs(&got), (0..400).collect::<Vec<_>>(), "the healthy console gets every frame in order");
    assert_eq!(healthy.dropped(), 0);
    assert_eq!(slow.queued() + slow.dropped(), 400, "every frame offered to the slow console");
    assert!(slow.dropped() >= 400 - QUEUE as u64 - 2, "the slow console's frames are dropped: {}", slow.dropped());
    assert_eq!(hub.client_count(), 2, "a slow console stays connected");

    // It reads again: what it gets is its queue's few old frames and the newest scene, once.
    let late = slow.drain().await;
    let scenes: Vec<u32> = late.iter().filter_map(|m| if let ServerMsg::Scene(s) = m { Some(s.revision) } else { None }).collect();
    assert_eq!(scenes, vec![10], "only the newest scene: {late:?}");
    assert!(seqs(&late).len() <= QUEUE + 2, "no backlog: {:?}", seqs(&late));

    // It vanishes while stalled again: the connection ends and the client is removed.
    for i in 1000..1000 + QUEUE as u32 {
        hub.publish_msg(&frame(i));
    }
    assert_eq!(seqs(&healthy.settled().await), (1000..1000 + QUEUE as u32).collect::<Vec<_>>());
    let slow_id = slow.id;
    let task = slow.vanish();
    settle().await;
    assert!(task.is_finished(), "the connection ended");
    assert_eq!(hub.client_count(), 1, "a vanished console is removed");
    assert!(hub.dropped_per_client().iter().all(|&(id, _)| id != slow_id));
    hub.publish_msg(&frame(2000));
    assert_eq!(seqs(&healthy.settled().await), vec![2000], "the healthy console goes on");
}

fn ticks(server: &TestServer) -> u64 {
    server.server.hub.loop_stats.lock().unwrap().ticks
}

/// Over TCP, against a running server: a client that never reads (a tiny receive buffer) has
/// frames dropped while a healthy console keeps receiving and the loop keeps ticking; once it
/// vanishes it is removed. Each step waits for its event with a generous timeout.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn over_tcp_a_client_that_never_reads_is_dropped_from_not_waited_for() {
    let server = TestServer::start(QUEUE).await;
    let sock = tokio::net::TcpSocket::new_v4().unwrap();
    sock.set_recv_buffer_size(4096).unwrap();
    let stream = sock.connect(server.addr).await.unwrap();
    let (slow, _) = tokio_tungstenite::client_async(format!("ws://{}/ws", server.addr), stream).await.unwrap();
    let limit = Duration::from_secs(60);
    let t = Instant::now();
    while server.server.hub.client_count() < 1 {
        assert!(t.elapsed() < limit, "the slow client never registered");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let mut healthy = Console::connect(server.addr).await;
    let slow_dropped = || server.server.hub.dropped_per_client().iter().min_by_key(|&&(id, _)| id).map_or(0, |&(_, d)| d);

    // The healthy console keeps receiving while the slow one's frames are dropped.
    let (t0, ticks0) = (Instant::now(), ticks(&server));
    let mut telemetry = Vec::new();
    // (The slow client registered first: the lower id.)
    while slow_dropped() == 0 || telemetry.len() < 100 {
        assert!(t0.elapsed() < limit, "after {limit:?}: {} telemetry frames, dropped per client {:?}", telemetry.len(), server.server.hub.dropped_per_client());
        if let Ok(Some(Ok(tokio_tungstenite::tungstenite::Message::Binary(b)))) = tokio::time::timeout(Duration::from_millis(200), healthy.inner.next()).await
            && let Ok(ServerMsg::Telemetry(t)) = felis_shared::protocol::decode_server(&b)
        {
            telemetry.push(t.time_s);
        }
    }
    assert!(telemetry.windows(2).all(|w| w[1] > w[0]), "the healthy console's telemetry goes forward");
    assert!(ticks(&server) > ticks0, "the loop ticks on");
    assert_eq!(server.server.hub.client_count(), 2);

    // The slow client vanishes: it is removed, and the loop goes on.
    drop(slow);
    let t1 = Instant::now();
    while server.server.hub.client_count() > 1 {
        assert!(t1.elapsed() < limit, "a vanished client is still registered after {limit:?}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let ticks1 = ticks(&server);
    let t2 = Instant::now();
    while ticks(&server) <= ticks1 + 200 {
        assert!(t2.elapsed() < limit, "the loop stalled after the slow client left");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    healthy.telemetry().await;
    server.stop();
}
