//! `felis bench console` (issue 7 "Benchmarks"): what the console stream costs and delivers. A real
//! `felis serve` (default scenario, perception at 1 Hz, no policy) runs in this process on port 0;
//! in turn, for `--seconds` each: no console (the baseline: the loop and the server alone), 1
//! console, 10 consoles, and 1 healthy console beside one that never reads. Per phase: telemetry
//! latency (the server's `sent_unix_us` stamp → the client's decode, same machine clock) p50/p99,
//! bytes/s and frames/s per console, frames dropped for the slow console, the 200 Hz loop's
//! lateness p99 (the server's own per-second figure, worst second) and overruns, and the CPU of
//! the server's threads (the clients' threads, named `bench-client`, are counted apart).
//!
//! The clients are a minimal hand-written WebSocket client (upgrade request, unmasked server
//! frames, masked client frames), so the benchmark needs no client crate.
//!
//! The ui's native frame time is measured by the console itself: `scripts/bench-ui.sh` runs
//! `felis-ui --bench-frames N` (`ui/src/framebench.rs`) under Xvfb against a live `felis serve`.
//! The clients here do not acknowledge frames (plain `/ws`), so the figures are the stream's
//! without the console's flow control.

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{Context, Result, bail};
use felis_shared::protocol::{self, ServerMsg};
use serde::Serialize;
use tokio::io::{AsyncBufReadExt, AsyncReadExt, AsyncWriteExt, BufReader};
use tokio::net::TcpStream;

use crate::serve::{Server, ServeConfig};

/// Arguments of `felis bench console`.
#[derive(clap::Args)]
pub struct Args {
    /// Wall seconds of each phase (0, 1, 10 consoles, slow console).
    #[arg(long, default_value_t = 4.0)]
    pub seconds: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

fn unix_us() -> f64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_micros() as f64)
}

/// CPU seconds per thread name (Linux `/proc/self/task`; empty elsewhere).
fn cpu_by_thread() -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else { return out };
    for t in tasks.flatten() {
        let Ok(stat) = std::fs::read_to_string(t.path().join("stat")) else { continue };
        let (Some(open), Some(close)) = (stat.find('('), stat.rfind(')')) else { continue };
        let name = stat[open + 1..close].to_string();
        let fields: Vec<&str> = stat[close + 1..].split_whitespace().collect();
        let ticks = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
        *out.entry(name).or_insert(0.0) += (ticks(11) + ticks(12)) / 100.0;
    }
    out
}

/// (server threads, client threads) CPU seconds.
fn cpu_split() -> (f64, f64) {
    let mut server = 0.0;
    let mut clients = 0.0;
    for (name, s) in cpu_by_thread() {
        if name.starts_with("bench-client") { clients += s } else { server += s }
    }
    (server, clients)
}

/// A console connection over a raw socket.
struct WsClient {
    reader: BufReader<TcpStream>,
}

impl WsClient {
    async fn connect(addr: SocketAddr, recv_buffer: Option<u32>) -> Result<Self> {
        let tcp = match recv_buffer {
            Some(n) => {
                let sock = tokio::net::TcpSocket::new_v4()?;
                sock.set_recv_buffer_size(n)?;
                sock.connect(addr).await?
            }
            None => TcpStream::connect(addr).await?,
        };
        tcp.set_nodelay(true).ok();
        let mut reader = BufReader::new(tcp);
        let req = format!(
            "GET /ws HTTP/1.1\r\nHost: {addr}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: ZmVsaXMtYmVuY2gtY29uc29sZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n"
        );
        reader.get_mut().write_all(req.as_bytes()).await?;
        let mut status = String::new();
        reader.read_line(&mut status).await?;
        if !status.contains(" 101 ") {
            bail!("WebSocket upgrade refused: {}", status.trim());
        }
        loop {
            let mut line = String::new();
            if reader.read_line(&mut line).await? == 0 || line == "\r\n" {
                break;
            }
        }
        Ok(Self { reader })
    }

    /// The next data frame's payload (opcode, bytes); control frames are returned too.
    async fn frame(&mut self) -> Result<(u8, Vec<u8>)> {
        let mut h = [0u8; 2];
        self.reader.read_exact(&mut h).await?;
        let mut len = (h[1] & 0x7f) as u64;
        if len == 126 {
            len = self.reader.read_u16().await? as u64;
        } else if len == 127 {
            len = self.reader.read_u64().await?;
        }
        if len > protocol::MAX_SERVER_FRAME_BYTES as u64 * 2 {
            bail!("frame of {len} bytes");
        }
        if h[1] & 0x80 != 0 {
            let mut mask = [0u8; 4];
            self.reader.read_exact(&mut mask).await?;
        }
        let mut buf = vec![0u8; len as usize];
        self.reader.read_exact(&mut buf).await?;
        Ok((h[0] & 0x0f, buf))
    }
}

#[derive(Debug, Default, Clone, Serialize)]
struct ClientTally {
    bytes: u64,
    frames: u64,
    telemetry: u64,
    #[serde(skip)]
    latencies_us: Vec<f64>,
}

async fn listen(mut c: WsClient, stop: Arc<AtomicBool>) -> ClientTally {
    let mut t = ClientTally::default();
    while !stop.load(Ordering::Relaxed) {
        let Ok(Ok((op, b))) = tokio::time::timeout(Duration::from_millis(100), c.frame()).await else { continue };
        if op == 0x8 {
            break;
        }
        t.bytes += b.len() as u64 + 2;
        t.frames += 1;
        if let Ok(ServerMsg::Telemetry(tel)) = protocol::decode_server(&b) {
            t.telemetry += 1;
            t.latencies_us.push(unix_us() - tel.sent_unix_us as f64);
        }
    }
    t
}

fn pct(v: &mut [f64], p: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[((v.len() - 1) as f64 * p).round() as usize])
}

/// One phase's figures.
#[derive(Debug, Serialize)]
struct Phase {
    name: String,
    consoles: usize,
    wall_s: f64,
    latency_p50_ms: Option<f64>,
    latency_p99_ms: Option<f64>,
    bytes_per_s_per_console: f64,
    frames_per_s_per_console: f64,
    telemetry_hz_per_console: f64,
    slow_console_dropped: Option<u64>,
    loop_ticks_per_s: f64,
    loop_lateness_p99_us_worst_second: f32,
    loop_overruns: u64,
    server_cpu_pct: f64,
    client_cpu_pct: f64,
}

#[derive(Debug, Serialize)]
struct Report {
    phases: Vec<Phase>,
}

async fn phase(server: &Server, addr: SocketAddr, name: &str, consoles: usize, slow: bool, seconds: f64, clients_rt: &tokio::runtime::Handle) -> Result<Phase> {
    let stop = Arc::new(AtomicBool::new(false));
    let mut tasks = Vec::new();
    for _ in 0..consoles {
        let c = WsClient::connect(addr, None).await.context("connecting a console")?;
        tasks.push(clients_rt.spawn(listen(c, stop.clone())));
    }
    let before_ids: Vec<u64> = server.hub.dropped_per_client().iter().map(|d| d.0).collect();
    let slow_conn = if slow { Some(WsClient::connect(addr, Some(4096)).await.context("connecting the slow console")?) } else { None };
    let slow_id = if slow {
        tokio::time::sleep(Duration::from_millis(50)).await;
        server.hub.dropped_per_client().iter().map(|d| d.0).find(|id| !before_ids.contains(id))
    } else {
        None
    };
    let hub = &server.hub;
    let stats0 = *hub.loop_stats.lock().unwrap_or_else(|e| e.into_inner());
    let (cpu_s0, cpu_c0) = cpu_split();
    let t0 = Instant::now();
    let mut worst_p99 = 0f32;
    while t0.elapsed().as_secs_f64() < seconds {
        tokio::time::sleep(Duration::from_millis(250)).await;
        worst_p99 = worst_p99.max(hub.loop_stats.lock().unwrap_or_else(|e| e.into_inner()).lateness_p99_us);
    }
    let wall_s = t0.elapsed().as_secs_f64();
    let stats1 = *hub.loop_stats.lock().unwrap_or_else(|e| e.into_inner());
    let (cpu_s1, cpu_c1) = cpu_split();
    let slow_dropped = slow_id.and_then(|id| hub.dropped_per_client().iter().find(|d| d.0 == id).map(|d| d.1));
    stop.store(true, Ordering::Relaxed);
    let mut tallies = Vec::new();
    for t in tasks {
        tallies.push(t.await.unwrap_or_default());
    }
    drop(slow_conn);
    let mut lat: Vec<f64> = tallies.iter().flat_map(|t| t.latencies_us.iter().copied()).collect();
    // Per-console figures of the baseline (no console) are 0, not −0 (an empty f64 sum).
    let n = consoles.max(1) as f64;
    let per = |f: &dyn Fn(&ClientTally) -> f64| if consoles == 0 { 0.0 } else { tallies.iter().map(f).sum::<f64>() / n / wall_s };
    Ok(Phase {
        name: name.into(),
        consoles,
        wall_s,
        latency_p50_ms: pct(&mut lat, 0.5).map(|v| v / 1e3),
        latency_p99_ms: pct(&mut lat, 0.99).map(|v| v / 1e3),
        bytes_per_s_per_console: per(&|t| t.bytes as f64),
        frames_per_s_per_console: per(&|t| t.frames as f64),
        telemetry_hz_per_console: per(&|t| t.telemetry as f64),
        slow_console_dropped: slow_dropped,
        loop_ticks_per_s: (stats1.ticks - stats0.ticks) as f64 / wall_s,
        loop_lateness_p99_us_worst_second: worst_p99,
        loop_overruns: stats1.overruns - stats0.overruns,
        server_cpu_pct: 100.0 * (cpu_s1 - cpu_s0) / wall_s,
        client_cpu_pct: 100.0 * (cpu_c1 - cpu_c0) / wall_s,
    })
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<()> {
    anyhow::ensure!(args.seconds.is_finite() && args.seconds > 0.0, "--seconds must be positive");
    let mut cfg = ServeConfig::new("default", 1);
    cfg.policy = None;
    cfg.perception_hz = 1.0;
    let server = Server::start(cfg)?;
    let server_rt = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().thread_name("felis-http").build()?;
    let clients_rt = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().thread_name("bench-client").build()?;
    let listener = server_rt.block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))?;
    let addr = listener.local_addr()?;
    let router = server.router();
    server_rt.spawn(async move {
        crate::serve::serve_on(listener, router).await.ok();
    });
    let handle = clients_rt.handle().clone();
    let phases = clients_rt.block_on(async {
        // Let the loop and the first perception run settle.
        tokio::time::sleep(Duration::from_millis(1500)).await;
        let mut out = Vec::new();
        for (name, n, slow) in [("no console (baseline)", 0, false), ("1 console", 1, false), ("10 consoles", 10, false), ("1 console + 1 that never reads", 1, true)] {
            out.push(phase(&server, addr, name, n, slow, args.seconds, &handle).await?);
        }
        anyhow::Ok(out)
    })?;
    drop(server_rt);
    server.stop();
    let report = Report { phases };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "{:<32} {:>9} {:>9} {:>11} {:>8} {:>7} {:>8} {:>9} {:>10} {:>9} {:>8} {:>8}",
        "phase", "lat p50", "lat p99", "kB/s/cons", "fr/s", "telem", "dropped", "ticks/s", "late p99", "overruns", "srv CPU", "cli CPU"
    );
    let ms = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.2} ms"));
    for p in &report.phases {
        println!(
            "{:<32} {:>9} {:>9} {:>11.1} {:>8.1} {:>7.1} {:>8} {:>9.1} {:>7.0} µs {:>9} {:>7.1}% {:>7.1}%",
            p.name,
            ms(p.latency_p50_ms),
            ms(p.latency_p99_ms),
            p.bytes_per_s_per_console / 1e3,
            p.frames_per_s_per_console,
            p.telemetry_hz_per_console,
            p.slow_console_dropped.map_or("—".into(), |d| d.to_string()),
            p.loop_ticks_per_s,
            p.loop_lateness_p99_us_worst_second,
            p.loop_overruns,
            p.server_cpu_pct,
            p.client_cpu_pct
        );
    }
    println!("(baseline: the first row, the server with no console; CPU in % of one core; latency = server stamp → client decode, same clock)");
    Ok(())
}
