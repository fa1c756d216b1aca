//! The `felis` command line: one module per subcommand (`felis serve`'s is `crate::serve`), one per
//! benchmark (`bench_*`) and the `--record` of `sim`, `mission` and `experiment` (`record`);
//! `main.rs` only parses and dispatches.

pub mod bench;
pub mod bench_console;
pub mod bench_control;
pub mod bench_perceive;
pub mod bench_record;
pub mod bench_sim;
pub mod bench_train;
pub mod ctl;
pub mod eval;
pub mod experiment;
pub mod export_rrd;
pub mod faults;
pub mod mission;
pub mod run_policy;
pub mod perceive;
pub mod record;
pub mod replay;
pub mod plot;
pub mod sim;
pub mod train;

/// The world a single run stands in (`felis sim`, `felis mission`).
#[derive(clap::Args, Clone, Debug)]
pub struct WorldArgs {
    /// Scenario name (assets/scenarios/NAME.toml) or path to a .toml file.
    #[arg(long, default_value = "default")]
    pub scenario: String,
    /// Seed of every random draw of the world.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}
