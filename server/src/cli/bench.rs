//! `felis bench ...`: speed and memory figures, each printed beside a baseline measured in the same run.

use anyhow::Result;
use clap::Subcommand;

/// What to benchmark.
#[derive(Subcommand)]
pub enum BenchTarget {
    /// Physics steps/s of the env (1 world, N worlds) beside bare `mj_step`, and the LiDAR scan time.
    Sim(super::bench_sim::Args),
    /// Perception and affordance ms per stage for 5k, 20k and 80k points, beside the bare k-NN floor.
    Perceive(super::bench_perceive::Args),
    /// Trainer throughput: env steps/s, PPO update time, samples/s, beside bare `mj_step`.
    Train(super::bench_train::Args),
    /// FSM update and controller tick cost (ns), and 200 Hz loop jitter beside a bare wait loop.
    Control(super::bench_control::Args),
    /// Recorder MB/s, messages/s and bytes per trial-second, and 200 Hz loop jitter with and without recording.
    Record(super::bench_record::Args),
    /// Console stream: telemetry latency p50/p99, bytes/s per console, frames dropped for a slow
    /// console, server CPU with 1 and 10 consoles, beside the server with none.
    Console(super::bench_console::Args),
    /// The Go2's DDS link on loopback: LowCmd → LowState round trip, 500 Hz lowstate jitter and
    /// bytes/s, the 200 Hz loop's lateness over DDS, beside in-process baselines.
    Dds(super::bench_dds::Args),
}

/// Runs one benchmark.
pub fn run(target: BenchTarget) -> Result<()> {
    match target {
        BenchTarget::Sim(args) => super::bench_sim::run(args),
        BenchTarget::Train(args) => super::bench_train::run(args),
        BenchTarget::Perceive(args) => super::bench_perceive::run(args),
        BenchTarget::Control(args) => super::bench_control::run(args),
        BenchTarget::Record(args) => super::bench_record::run(args),
        BenchTarget::Console(args) => super::bench_console::run(args),
        BenchTarget::Dds(args) => super::bench_dds::run(args),
    }
}
