//! `felis bench record` (issue 9): what the recorder sustains — MB/s and messages/s written, bytes
//! per trial-second — on the samples of a real stand run (200 Hz state, 50 Hz transforms, LiDAR
//! clouds), with and without the clouds; and the 200 Hz control loop's tick lateness on the wall
//! clock standing the simulated Go2 up, without and with recording, beside a bare wait loop
//! (paper V "Sim-to-Real": the recorder must not disturb the 5 ms loop).

use std::cell::RefCell;
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;

use crate::control::control_loop::{Clock, ControlLoop, JitterSummary, jitter_summary};
use crate::control::injection::ScriptedPolicy;
use crate::control::fsm::{Request, RequestSource};
use crate::go2::{self, LOCOMOTION_DEFAULT_POS, PEDIPULATION_DEFAULT_POS, PHYSICS_DT};
use crate::record::samples::ControlState;
use crate::record::tap::SimTap;
use crate::record::{Overflow, Recorder, RecorderOptions, Sample, TrialMeta};
use crate::robot::{LowCmd, Robot};
use crate::sim::{Scenario, SimRobot};

/// Arguments of `felis bench record`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario of the stand run whose samples are recorded.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Simulated seconds of samples for the throughput figures.
    #[arg(long, default_value_t = 20.0)]
    pub trial_seconds: f64,
    /// Wall-clock seconds of each jitter measurement (bare wait, loop without, loop with recording;
    /// taking turns in 1 s blocks).
    #[arg(long, default_value_t = 5.0)]
    pub seconds: f64,
    /// Folder for the benchmark's files (deleted afterwards).
    #[arg(long)]
    pub dir: Option<std::path::PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Throughput of one sample stream.
#[derive(Debug, Serialize)]
struct Throughput {
    stream: &'static str,
    samples: usize,
    messages: u64,
    payload_mb: f64,
    file_mb: f64,
    wall_s: f64,
    file_mb_per_s: f64,
    payload_mb_per_s: f64,
    messages_per_s: f64,
    bytes_per_trial_second: f64,
    faster_than_real_time: f64,
}

/// The loop with recording.
#[derive(Debug, Serialize)]
struct LoopRun {
    jitter: Option<JitterSummary>,
    /// Record calls of a tick without a cloud (joint states, foot forces, odometry, twist, 1 in 4 /tf).
    record_state_tick: Option<JitterSummary>,
    /// Record calls of a tick that also hands over a LiDAR cloud (1 tick in 20).
    record_cloud_tick: Option<JitterSummary>,
    dropped: u64,
    messages: u64,
}

#[derive(Debug, Serialize)]
struct Report {
    throughput: Vec<Throughput>,
    loop_without_recording: Option<JitterSummary>,
    loop_with_recording: LoopRun,
    bare_wait: Option<JitterSummary>,
    loop_ticks: usize,
}

/// The samples of `seconds` of a stand run, at the tap's rates.
fn stand_samples(scenario: &str, seconds: f64) -> Result<Vec<(f64, Sample)>> {
    let sc = Scenario::load(scenario)?;
    let mut robot = SimRobot::from_scenario(&sc, 1).context("building the bench world")?;
    let hold = LowCmd::pd(go2::STAND_POS, go2::GAINS_STAND);
    robot.send(&hold)?;
    let lidar_every = (robot.lidar_period_s() / PHYSICS_DT).round().max(1.0) as usize;
    let sink = RefCell::new(Vec::new());
    let mut tap = SimTap::default();
    let control = ControlState::fixed(felis_shared::modes::Mode::Standing);
    for tick in 0..(seconds / PHYSICS_DT).round() as usize {
        robot.advance()?;
        tap.tick(&sink, &robot.truth(), Some(&hold), &control);
        if (tick + 1) % lidar_every == 0 {
            let scan = robot.lidar_scan();
            tap.lidar(&sink, &scan);
        }
    }
    Ok(sink.into_inner())
}

fn meta() -> TrialMeta {
    TrialMeta { scenario: "bench".into(), seed: 1, source: "bench".into(), command: "felis bench record".into(), ..TrialMeta::default() }
}

fn throughput(stream: &'static str, samples: &[(f64, Sample)], trial_s: f64, dir: &std::path::Path) -> Result<Throughput> {
    let copies: Vec<(f64, Sample)> = samples.to_vec();
    let t0 = Instant::now();
    let rec = Recorder::start(dir, meta(), RecorderOptions::blocking())?;
    for (t, s) in copies {
        rec.record(t, s);
    }
    let r = rec.finish(None);
    let wall_s = t0.elapsed().as_secs_f64();
    anyhow::ensure!(r.is_recorded(), "bench recording failed: {:?}", r.status);
    let _ = std::fs::remove_file(&r.path);
    let mb = |b: u64| b as f64 / 1e6;
    Ok(Throughput {
        stream,
        samples: samples.len(),
        messages: r.messages,
        payload_mb: mb(r.payload_bytes),
        file_mb: mb(r.file_bytes),
        wall_s,
        file_mb_per_s: mb(r.file_bytes) / wall_s,
        payload_mb_per_s: mb(r.payload_bytes) / wall_s,
        messages_per_s: r.messages as f64 / wall_s,
        bytes_per_trial_second: r.file_bytes as f64 / trial_s,
        faster_than_real_time: trial_s / wall_s,
    })
}

/// What one interleaved jitter run measured.
struct Interleaved {
    without: Option<JitterSummary>,
    with: LoopRun,
    bare: Option<JitterSummary>,
}

/// The 200 Hz loop standing the simulated robot up on the wall clock, in 1 s blocks that take
/// turns: a bare wait (no work), the loop without recording, the loop recording every tick. Taking
/// turns within one run keeps the machine's load the same for the three (a shared machine's load
/// drifts over seconds).
fn interleaved_loop(scenario: &str, ticks_each: usize, dir: &std::path::Path) -> Result<Interleaved> {
    const BLOCK: usize = 200;
    let sc = Scenario::load(scenario)?;
    let mut robot = SimRobot::from_scenario(&sc, 1)?;
    let lidar_every = (robot.lidar_period_s() / PHYSICS_DT).round().max(1.0) as usize;
    let mut walking = ScriptedPolicy::holding(LOCOMOTION_DEFAULT_POS);
    let mut pedi = ScriptedPolicy::holding(PEDIPULATION_DEFAULT_POS);
    // The controller on a simulated clock; the pacing (sleep to each 5 ms deadline) is done here so
    // each tick's lateness can be attributed to its block.
    let mut lp = ControlLoop::simulated(&robot);
    lp.controller.submit(Request::Stand, RequestSource::Operator);
    let rec = Recorder::start(dir, meta(), RecorderOptions { overflow: Overflow::Drop, ..RecorderOptions::default() })?;
    let handle = rec.handle();
    let mut tap = SimTap::default();
    let (mut bare, mut without, mut with) = (Vec::new(), Vec::new(), Vec::new());
    let (mut state_calls, mut cloud_calls) = (Vec::new(), Vec::new());
    let mut clock = Clock::wall(PHYSICS_DT);
    let mut sim_tick = 0usize;
    for k in 0..3 * ticks_each {
        let block = (k / BLOCK) % 3;
        if block > 0 {
            let report = lp.tick(&mut robot, &mut walking, &mut pedi)?;
            sim_tick += 1;
            let scan = sim_tick.is_multiple_of(lidar_every).then(|| robot.lidar_scan());
            if block == 2 {
                // The truth is the simulator's to compute (the real robot has none): only the
                // record calls are timed.
                let truth = robot.truth();
                let t = Instant::now();
                let control = ControlState::from_tick(&report, lp.controller.last_fault());
                tap.tick(&handle, &truth, Some(&report.cmd), &control);
                match scan {
                    Some(s) => {
                        tap.lidar_owned(&handle, s);
                        cloud_calls.push(t.elapsed().as_secs_f64());
                    }
                    None => state_calls.push(t.elapsed().as_secs_f64()),
                }
            }
        }
        let late = clock.wait_next().unwrap_or(0.0);
        // The first tick of a block pays for the previous block's last one: skip it.
        if k % BLOCK != 0 {
            [&mut bare, &mut without, &mut with][block].push(late);
        }
    }
    let r = rec.finish(None);
    let _ = std::fs::remove_file(&r.path);
    Ok(Interleaved {
        without: jitter_summary(&without),
        with: LoopRun {
            jitter: jitter_summary(&with),
            record_state_tick: jitter_summary(&state_calls),
            record_cloud_tick: jitter_summary(&cloud_calls),
            dropped: r.dropped,
            messages: r.messages,
        },
        bare: jitter_summary(&bare),
    })
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<()> {
    anyhow::ensure!(args.trial_seconds > 0.0 && args.seconds > 0.0, "--trial-seconds and --seconds must be positive");
    let dir = args.dir.clone().unwrap_or_else(|| std::env::temp_dir().join(format!("felis-bench-record-{}", std::process::id())));
    let samples = stand_samples(&args.scenario, args.trial_seconds)?;
    let no_clouds: Vec<(f64, Sample)> = samples.iter().filter(|(_, s)| !matches!(s, Sample::Lidar(_))).cloned().collect();
    let throughput = vec![
        throughput("stand run, all topics", &samples, args.trial_seconds, &dir)?,
        throughput("stand run, without LiDAR clouds", &no_clouds, args.trial_seconds, &dir)?,
    ];
    let ticks = (args.seconds / PHYSICS_DT).round().max(1.0) as usize;
    let loops = interleaved_loop(&args.scenario, ticks, &dir)?;
    let _ = std::fs::remove_dir(&dir);
    let report = Report {
        throughput,
        loop_without_recording: loops.without,
        loop_with_recording: loops.with,
        bare_wait: loops.bare,
        loop_ticks: ticks,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(())
}

fn print_report(r: &Report) {
    for t in &r.throughput {
        println!(
            "{:<34} {:>7} msgs  {:>7.1} MB payload → {:>6.1} MB file in {:.2} s: {:>6.1} MB/s file, {:>6.1} MB/s payload, {:>8.0} msgs/s, {:>9.0} B per trial-second ({:.0}× real time)",
            t.stream, t.messages, t.payload_mb, t.file_mb, t.wall_s, t.file_mb_per_s, t.payload_mb_per_s, t.messages_per_s, t.bytes_per_trial_second, t.faster_than_real_time
        );
    }
    let line = |name: &str, j: &Option<JitterSummary>| match j {
        Some(j) => println!("{name:<44} p50 {:>7.1} µs  p99 {:>7.1} µs  max {:>8.1} µs  ({} ticks)", j.p50_us, j.p99_us, j.max_us, j.ticks),
        None => println!("{name:<44} no samples"),
    };
    line("200 Hz loop lateness, not recording:", &r.loop_without_recording);
    line("200 Hz loop lateness, recording:", &r.loop_with_recording.jitter);
    line("200 Hz bare wait lateness (baseline):", &r.bare_wait);
    let w = &r.loop_with_recording;
    line("record calls, tick without a cloud:", &w.record_state_tick);
    line("record calls, tick with a LiDAR cloud:", &w.record_cloud_tick);
    println!("recorded loop: {} messages written, {} samples dropped", w.messages, w.dropped);
}
