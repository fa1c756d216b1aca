//! `felis bench dds` (issue 32): the Go2's DDS link on the loopback interface, each figure beside
//! a baseline measured in the same run:
//! - `LowCmd` → `LowState` round trip (an echo participant answers each sealed command with a
//!   sealed state carrying its sequence number), p50/p99, beside the same exchange over an
//!   in-process channel;
//! - `rt/lowstate` at 500 Hz: arrival-interval jitter at the subscriber beside the publisher's
//!   own send-interval jitter, and the bytes/s loopback carried meanwhile;
//! - the 200 Hz control loop's tick lateness driving `felis go2-sim` over DDS (`Go2Robot`) beside
//!   driving the in-process simulator at the same pace.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};

use crate::control::control_loop::{JitterSummary, jitter_summary};
use crate::dds::participant::{self, DdsConfig};
use crate::dds::{convert, crc, idl, BridgeConfig, Go2Robot, Go2Sim};
use crate::go2;
use crate::robot::{LowCmd, Robot};
use crate::sim::{Scenario, SimRobot};

/// Arguments of `felis bench dds`.
#[derive(clap::Args)]
pub struct Args {
    /// Round trips to time.
    #[arg(long, default_value_t = 2000)]
    pub round_trips: usize,
    /// Seconds of 500 Hz `rt/lowstate`, and of each 200 Hz loop.
    #[arg(long, default_value_t = 3.0)]
    pub seconds: f64,
    /// DDS domain (on `lo`).
    #[arg(long, default_value_t = 42)]
    pub domain: u16,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The figures.
#[derive(Debug, serde::Serialize)]
struct Report {
    round_trip_dds: Option<JitterSummary>,
    round_trip_channel: Option<JitterSummary>,
    lowstate_500hz_arrival_jitter: Option<JitterSummary>,
    lowstate_500hz_send_jitter: Option<JitterSummary>,
    lowstate_received: usize,
    lowstate_sent: usize,
    loopback_bytes_per_s: f64,
    loop_lateness_dds: Option<JitterSummary>,
    loop_lateness_in_process: Option<JitterSummary>,
}

fn lo(domain: u16) -> DdsConfig {
    DdsConfig { domain, iface: "lo".into() }
}

/// Answers every `rt/lowcmd` with a sealed `rt/lowstate` whose `tick` is the command's `reserve`.
fn echo(domain: u16, stop: Arc<AtomicBool>) -> Result<std::thread::JoinHandle<()>> {
    let dp = participant::participant(&lo(domain))?;
    let mut r = participant::reader::<idl::LowCmd>(&dp, participant::TOPIC_LOW_CMD, idl::LOW_CMD, 16)?;
    let w = participant::writer::<idl::LowState>(&dp, participant::TOPIC_LOW_STATE, idl::LOW_STATE)?;
    Ok(std::thread::spawn(move || {
        let _dp = dp;
        while !stop.load(Ordering::Relaxed) {
            let mut any = false;
            participant::drain(&mut r, |c| {
                any = true;
                let mut s = idl::LowState { head: convert::HEAD, tick: c.reserve, ..Default::default() };
                crc::seal_low_state(&mut s);
                let _ = w.write(s, None);
            });
            if !any {
                std::thread::sleep(Duration::from_micros(20));
            }
        }
    }))
}

fn round_trips_dds(domain: u16, n: usize) -> Result<Vec<f64>> {
    let stop = Arc::new(AtomicBool::new(false));
    let echo = echo(domain, stop.clone())?;
    let dp = participant::participant(&lo(domain))?;
    let w = participant::writer::<idl::LowCmd>(&dp, participant::TOPIC_LOW_CMD, idl::LOW_CMD)?;
    let mut r = participant::reader::<idl::LowState>(&dp, participant::TOPIC_LOW_STATE, idl::LOW_STATE, 16)?;
    let mut out = Vec::with_capacity(n);
    let base = convert::low_cmd_to_idl(&LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND));
    let discovery = Instant::now() + Duration::from_secs(15);
    let mut seq = 0u32;
    while out.len() < n {
        seq += 1;
        let mut cmd = base.clone();
        cmd.reserve = seq;
        crc::seal_low_cmd(&mut cmd);
        let sent = Instant::now();
        w.write(cmd, None).map_err(|e| anyhow::anyhow!("rt/lowcmd write: {e:?}"))?;
        let mut answered = false;
        while sent.elapsed() < Duration::from_millis(100) {
            let mut got = false;
            participant::drain(&mut r, |s| got |= s.tick == seq && crc::low_state_crc(&s) == s.crc);
            if got {
                answered = true;
                break;
            }
            std::hint::spin_loop();
        }
        if answered {
            out.push(sent.elapsed().as_secs_f64());
        } else if out.is_empty() && Instant::now() > discovery {
            anyhow::bail!("the echo participant never answered on domain {domain} over lo");
        }
    }
    stop.store(true, Ordering::Relaxed);
    echo.join().ok();
    Ok(out)
}

fn round_trips_channel(n: usize) -> Vec<f64> {
    let (to_echo, echo_rx) = mpsc::channel::<idl::LowCmd>();
    let (to_main, main_rx) = mpsc::channel::<idl::LowState>();
    let echo = std::thread::spawn(move || {
        while let Ok(c) = echo_rx.recv() {
            let mut s = idl::LowState { head: convert::HEAD, tick: c.reserve, ..Default::default() };
            crc::seal_low_state(&mut s);
            if to_main.send(s).is_err() {
                break;
            }
        }
    });
    let base = convert::low_cmd_to_idl(&LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND));
    let out = (1..=n as u32)
        .filter_map(|seq| {
            let mut cmd = base.clone();
            cmd.reserve = seq;
            crc::seal_low_cmd(&mut cmd);
            let sent = Instant::now();
            to_echo.send(cmd).ok()?;
            main_rx.recv().ok().filter(|s| s.tick == seq).map(|_| sent.elapsed().as_secs_f64())
        })
        .collect();
    drop(to_echo);
    echo.join().ok();
    out
}

fn loopback_bytes() -> u64 {
    std::fs::read_to_string("/sys/class/net/lo/statistics/tx_bytes").ok().and_then(|s| s.trim().parse().ok()).unwrap_or(0)
}

/// 500 Hz `rt/lowstate`: (arrival intervals' lateness, send intervals' lateness, received, sent, bytes/s).
fn lowstate_stream(domain: u16, seconds: f64) -> Result<(Vec<f64>, Vec<f64>, usize, f64)> {
    let dp = participant::participant(&lo(domain))?;
    let mut r = participant::reader::<idl::LowState>(&dp, participant::TOPIC_LOW_STATE, idl::LOW_STATE, 64)?;
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let pub_dp = participant::participant(&lo(domain))?;
    let w = participant::writer::<idl::LowState>(&pub_dp, participant::TOPIC_LOW_STATE, idl::LOW_STATE)?;
    std::thread::sleep(Duration::from_secs(2)); // discovery
    let period = Duration::from_millis(2);
    let publisher = std::thread::spawn(move || {
        let _dp = pub_dp;
        let mut send_late = Vec::new();
        let mut next = Instant::now();
        let mut tick = 0u32;
        while !flag.load(Ordering::Relaxed) {
            let now = Instant::now();
            if now >= next {
                send_late.push((now - next).as_secs_f64());
                let mut s = idl::LowState { head: convert::HEAD, tick, ..Default::default() };
                crc::seal_low_state(&mut s);
                let _ = w.write(s, None);
                tick += 1;
                next += period;
            } else {
                std::thread::sleep((next - now).min(Duration::from_micros(200)));
            }
        }
        send_late
    });
    let bytes0 = loopback_bytes();
    let start = Instant::now();
    let mut arrivals = Vec::new();
    while start.elapsed().as_secs_f64() < seconds {
        let mut n = 0;
        participant::drain(&mut r, |_| n += 1);
        let now = Instant::now();
        arrivals.extend(std::iter::repeat_n(now, n));
        std::thread::sleep(Duration::from_micros(50));
    }
    let bytes = loopback_bytes().saturating_sub(bytes0) as f64 / start.elapsed().as_secs_f64();
    stop.store(true, Ordering::Relaxed);
    let send_late = publisher.join().map_err(|_| anyhow::anyhow!("the publisher thread panicked"))?;
    let arrival_late: Vec<f64> = arrivals.windows(2).map(|w| ((w[1] - w[0]).as_secs_f64() - 0.002).abs()).collect();
    Ok((arrival_late, send_late, arrivals.len(), bytes))
}

/// Tick lateness of a 200 Hz loop holding a stand on `robot` for `seconds`, paced by `pace`.
fn loop_lateness(robot: &mut dyn Robot, seconds: f64, pace: bool) -> Vec<f64> {
    let cmd = LowCmd::pd(robot.low_state().q, go2::GAINS_STAND);
    let dt = Duration::from_secs_f64(go2::PHYSICS_DT);
    let start = Instant::now();
    let mut deadline = start + dt;
    let mut late = Vec::new();
    while start.elapsed().as_secs_f64() < seconds {
        let _ = robot.send(&cmd);
        if robot.advance().is_err() {
            break;
        }
        if pace && Instant::now() < deadline {
            std::thread::sleep(deadline - Instant::now());
        }
        late.push(Instant::now().saturating_duration_since(deadline).as_secs_f64());
        deadline += dt;
    }
    late
}

fn loops(domain: u16, seconds: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    let scenario = Scenario::load("default")?;
    let mut in_process = SimRobot::from_scenario(&scenario, 0)?;
    let local = loop_lateness(&mut in_process, seconds, true);
    let sim = SimRobot::from_scenario(&scenario, 0)?;
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let sim_thread = std::thread::spawn(move || -> Result<()> {
        let mut g = Go2Sim::new(sim, &lo(domain))?;
        g.run(None, false, &flag)?;
        Ok(())
    });
    let mut go2 = Go2Robot::connect(BridgeConfig { dds: lo(domain), ..Default::default() }).context("connecting to the go2-sim thread")?;
    let over_dds = loop_lateness(&mut go2, seconds, false);
    drop(go2);
    stop.store(true, Ordering::Relaxed);
    sim_thread.join().map_err(|_| anyhow::anyhow!("the go2-sim thread panicked"))??;
    Ok((over_dds, local))
}

fn line(name: &str, s: &Option<JitterSummary>) -> String {
    match s {
        Some(s) => format!("  {name:<46} p50 {:>8.1} µs  p99 {:>8.1} µs  max {:>9.1} µs  ({} samples)", s.p50_us, s.p99_us, s.max_us, s.ticks),
        None => format!("  {name:<46} no samples"),
    }
}

/// Runs `felis bench dds`.
pub fn run(args: Args) -> Result<()> {
    let rt_dds = round_trips_dds(args.domain, args.round_trips)?;
    let rt_chan = round_trips_channel(args.round_trips);
    let (arrive, send, received, bytes) = lowstate_stream(args.domain + 1, args.seconds)?;
    let (over_dds, local) = loops(args.domain + 2, args.seconds)?;
    let report = Report {
        round_trip_dds: jitter_summary(&rt_dds),
        round_trip_channel: jitter_summary(&rt_chan),
        lowstate_500hz_arrival_jitter: jitter_summary(&arrive),
        lowstate_500hz_send_jitter: jitter_summary(&send),
        lowstate_received: received,
        lowstate_sent: send.len(),
        loopback_bytes_per_s: bytes,
        loop_lateness_dds: jitter_summary(&over_dds),
        loop_lateness_in_process: jitter_summary(&local),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!("felis bench dds (loopback, domain {}..{}):", args.domain, args.domain + 2);
    println!("{}", line("LowCmd → LowState round trip over DDS", &report.round_trip_dds));
    println!("{}", line("  baseline: the same over an in-process channel", &report.round_trip_channel));
    println!("{}", line("rt/lowstate 500 Hz: arrival-interval jitter", &report.lowstate_500hz_arrival_jitter));
    println!("{}", line("  baseline: the publisher's send jitter", &report.lowstate_500hz_send_jitter));
    println!("  {:<46} {} of {} sent, loopback carried {:.0} kB/s", "rt/lowstate received", report.lowstate_received, report.lowstate_sent, report.loopback_bytes_per_s / 1e3);
    println!("{}", line("200 Hz loop lateness, go2-sim over DDS", &report.loop_lateness_dds));
    println!("{}", line("  baseline: the in-process simulator", &report.loop_lateness_in_process));
    Ok(())
}
