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
    /// Benchmarks, each printed beside a baseline measured in the same run.
    Bench {
        #[command(subcommand)]
        target: cli::bench::BenchTarget,
    },
}

fn main() -> Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "warn".into()))
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    match cli.command {
        Command::Sim(args) => cli::sim::run(args),
        Command::Bench { target } => cli::bench::run(target),
    }
}
