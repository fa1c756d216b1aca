//! Console stream figures (issue 7 "Benchmarks"), run on demand:
//! `cargo test -p felis-server --release --test serve_measure -- --ignored --nocapture`.
//! For 1 and 10 consoles over 5 s each: telemetry latency (server stamp → client decode, same
//! machine clock) p50/p99, bytes/s and frames/s per console, loop tick lateness p99 and overruns,
//! and CPU of this process (server and clients together) per wall second.

mod serve_common;

use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use felis_shared::protocol::{self, ServerMsg};
use futures_util::StreamExt;
use serve_common::{Console, TestServer};
use tokio_tungstenite::tungstenite::Message;

fn cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat.rsplit(')').next().unwrap_or("").split_whitespace().collect();
    let ticks: f64 = fields.get(11).and_then(|v| v.parse().ok()).unwrap_or(0.0) + fields.get(12).and_then(|v| v.parse().ok()).unwrap_or(0.0);
    ticks / 100.0
}

#[derive(Default)]
struct Tally {
    bytes: u64,
    frames: u64,
    latencies_us: Vec<f64>,
}

async fn listen(mut c: Console, window: Duration) -> Tally {
    let mut t = Tally::default();
    let start = Instant::now();
    while start.elapsed() < window {
        let Ok(Some(Ok(Message::Binary(b)))) = tokio::time::timeout(Duration::from_millis(200), c.inner.next()).await else { continue };
        t.bytes += b.len() as u64;
        t.frames += 1;
        if let Ok(ServerMsg::Telemetry(tel)) = protocol::decode_server(&b) {
            let now = SystemTime::now().duration_since(UNIX_EPOCH).unwrap().as_micros() as f64;
            t.latencies_us.push(now - tel.sent_unix_us as f64);
        }
    }
    t
}

fn pct(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(((v.len().saturating_sub(1)) as f64 * p).round() as usize).copied().unwrap_or(f64::NAN)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "measurement, prints figures"]
async fn console_stream_figures() {
    let server = TestServer::start(16).await;
    tokio::time::sleep(Duration::from_secs(2)).await;
    for n in [1usize, 10] {
        let mut consoles = Vec::new();
        for _ in 0..n {
            consoles.push(Console::connect(server.addr).await);
        }
        let window = Duration::from_secs(5);
        let (cpu0, t0) = (cpu_s(), Instant::now());
        let tallies = futures_util::future::join_all(consoles.into_iter().map(|c| listen(c, window))).await;
        let (cpu, wall) = (cpu_s() - cpu0, t0.elapsed().as_secs_f64());
        let mut lat: Vec<f64> = tallies.iter().flat_map(|t| t.latencies_us.iter().copied()).collect();
        let bytes = tallies.iter().map(|t| t.bytes).sum::<u64>() as f64 / n as f64 / wall;
        let frames = tallies.iter().map(|t| t.frames).sum::<u64>() as f64 / n as f64 / wall;
        let stats = *server.server.hub.loop_stats.lock().unwrap();
        println!(
            "{n:2} consoles: telemetry latency p50 {:.2} ms p99 {:.2} ms; per console {:.0} kB/s, {:.1} frames/s; loop lateness p99 {:.0} µs, overruns {} of {} ticks; CPU {:.2} s per wall s",
            pct(&mut lat, 0.5) / 1e3,
            pct(&mut lat, 0.99) / 1e3,
            bytes / 1e3,
            frames,
            stats.lateness_p99_us,
            stats.overruns,
            stats.ticks,
            cpu / wall
        );
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
    server.stop();
}
