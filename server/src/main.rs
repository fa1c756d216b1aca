//! `felis`: the command line of the Felis server (see README.md).
use anyhow::Result;
use clap::{Parser, Subcommand};
use felis_server::cli;

#[derive(Parser)]
#[command(name = "felis", version, about = "Affordance-based pedipulation for the Unitree Go2")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Stand the simulated robot in a scenario's world and report what its sensors saw.
    Sim(cli::sim::Args),
    /// Train a policy with PPO on the simulator.
    Train {
        #[command(subcommand)]
        target: cli::train::TrainTarget,
    },
    /// Find the object in a LiDAR cloud (PCD/PLY) and plan the push: base-pose goal, contact point, spline.
    Perceive(cli::perceive::Args),
    /// Inject each controller fault into a run and check it ends in its safe mode within one tick.
    Faults(cli::faults::Args),
    /// Evaluate a policy on the simulator.
    Eval {
        #[command(subcommand)]
        target: cli::eval::EvalTarget,
    },
    /// Run one whole trial in simulation (perceive, navigate, pedipulate, push) and print Table III's columns.
    Mission(cli::mission::Args),
    /// Run many missions (Table III trials, Table I approach headings, Figure 5 contact points): CSV, Markdown, PNG.
    Experiment {
        #[command(subcommand)]
        target: cli::experiment::ExperimentTarget,
    },
    /// Plot columns of a training log (learning curves for the policy cards).
    Plot(cli::plot::Args),
    /// Drive the simulated Go2 with any Isaac Lab Go2 locomotion export (sim-to-sim).
    RunPolicy(cli::run_policy::Args),
    /// Read a recording back: channels, counts, time range and warnings, or one topic's messages.
    Replay(cli::replay::Args),
    /// Export a recording as a Rerun file (.rrd) with the same entities (needs the `rerun` feature).
    ExportRrd(cli::export_rrd::Args),
    /// Serve the operator console: simulator, control loop and pipeline live over HTTP + WebSocket.
    Serve(felis_server::serve::Args),
    /// The simulated Go2 as a DDS peer: rt/lowstate, rt/lowcmd, rt/utlidar/cloud, as a real Go2 in low-level mode.
    Go2Sim(cli::go2_sim::Args),
    /// Operate a running `felis serve` from the command line (same protocol and token as the console).
    Ctl(cli::ctl::Args),
    /// Benchmarks, each printed beside a baseline measured in the same run.
    Bench {
        #[command(subcommand)]
        target: cli::bench::BenchTarget,
    },
}

/// Prints an error as one line (`error: what: why`) and exits non-zero: no backtrace, no panic.
fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// A one-shot command whose reader goes away (`felis mission --json | head`) ends quietly, as Unix
/// tools do, instead of panicking in `println!`: SIGPIPE back to its default action. Not for
/// `serve`, whose sockets must outlive a vanished console.
fn quiet_on_closed_stdout() {
    // SAFETY: called once at start-up, before any thread is spawned; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn run() -> Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "warn,rustdds=off".into()))
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    if !matches!(cli.command, Command::Serve(_) | Command::Ctl(_)) {
        quiet_on_closed_stdout();
    }
    match cli.command {
        Command::Sim(args) => cli::sim::run(args),
        Command::Bench { target } => cli::bench::run(target),
        Command::Faults(args) => cli::faults::run(args),
        Command::Perceive(args) => cli::perceive::run(args),
        Command::Train { target } => cli::train::run(target),
        Command::Eval { target } => cli::eval::run(target),
        Command::RunPolicy(args) => cli::run_policy::run(args),
        Command::Serve(args) => felis_server::serve::run(args),
        Command::Ctl(args) => cli::ctl::run(args),
        Command::Go2Sim(args) => cli::go2_sim::run(args),
        Command::Replay(args) => cli::replay::run(args),
        Command::ExportRrd(args) => cli::export_rrd::run(args),
        Command::Plot(args) => cli::plot::run(args),
        Command::Mission(args) => cli::mission::run(args),
        Command::Experiment { target } => cli::experiment::run(target),
    }
}
