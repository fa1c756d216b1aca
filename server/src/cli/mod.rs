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

/// The base state a run's policies read (`felis mission`, `felis experiment`, `felis serve`).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct StateArgs {
    /// The base state the policies and the mission read: `truth` (the simulator's, as in
    /// training) or `estimate` (paper V's estimator on LowState, `estimation::Estimated`).
    #[arg(long, value_enum, default_value = "truth")]
    pub state: crate::estimation::StateSource,
    /// Estimator settings as TOML (`estimation::EstimatorConfig`) for `--state estimate`.
    #[arg(long, value_name = "FILE.toml")]
    pub estimator_config: Option<std::path::PathBuf>,
}

impl StateArgs {
    /// The estimator settings: the `--estimator-config` file over the defaults.
    pub fn estimator(&self) -> anyhow::Result<crate::estimation::EstimatorConfig> {
        Ok(match &self.estimator_config {
            Some(p) => crate::estimation::EstimatorConfig::load(p)?,
            None => crate::estimation::EstimatorConfig::default(),
        })
    }
}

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
