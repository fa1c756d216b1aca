//! The `felis` command line: one module per subcommand (`felis serve`'s is `crate::serve`), one per
//! benchmark (`bench_*`) and the `--record` of `sim`, `mission` and `experiment` (`record`);
//! `main.rs` only parses and dispatches.

pub mod bench;
pub mod bench_console;
pub mod bench_control;
pub mod bench_dds;
pub mod bench_perceive;
pub mod bench_record;
pub mod bench_sim;
pub mod bench_train;
pub mod ctl;
pub mod eval;
pub mod experiment;
pub mod export_rrd;
pub mod faults;
pub mod go2_sim;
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

/// Where a DDS participant lives (`felis go2-sim`, `--robot dds`). Loopback unless `--iface`
/// names another interface: DDS discovery multicasts on the interface it is given.
#[derive(clap::Args, Clone, Debug)]
pub struct DdsArgs {
    /// DDS domain (a real Go2's is 0; unitree_mujoco's is 1).
    #[arg(long, default_value_t = 0)]
    pub domain: u16,
    /// Network interface for DDS (the robot's Ethernet, e.g. `enp1s0`, for a real Go2).
    #[arg(long, default_value = crate::dds::participant::DEFAULT_IFACE)]
    pub iface: String,
}

impl DdsArgs {
    /// The participant's configuration.
    pub fn config(&self) -> crate::dds::DdsConfig {
        crate::dds::DdsConfig { domain: self.domain, iface: self.iface.clone() }
    }
}

/// Which robot a run drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum RobotKind {
    /// The embedded MuJoCo simulator.
    #[default]
    Sim,
    /// A Go2 over DDS (a real one, or `felis go2-sim`).
    Dds,
}

/// The robot a run drives (`felis mission`).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct RobotArgs {
    /// The embedded simulator, or a Go2 over DDS (the pipeline then runs on the state estimate).
    #[arg(long, value_enum, default_value = "sim")]
    pub robot: RobotKind,
    /// DDS domain for `--robot dds` (a real Go2's is 0).
    #[arg(long, default_value_t = 0)]
    pub domain: u16,
    /// Network interface for `--robot dds`; loopback unless named.
    #[arg(long, default_value = crate::dds::participant::DEFAULT_IFACE)]
    pub iface: String,
    /// With `--robot dds`: subscribe and show everything, publish nothing (a first run on a robot).
    #[arg(long)]
    pub listen_only: bool,
    /// With `--robot dds`: when sport mode is on, lay the robot down (sport StandDown) and release
    /// sport mode (motion switcher ReleaseMode) before taking over.
    #[arg(long)]
    pub release_sport: bool,
    /// With `--robot dds`: a `LowState` older than this damps the robot and fails the run, ms.
    #[arg(long, default_value_t = 50)]
    pub stale_ms: u64,
}

impl RobotArgs {
    /// The bridge's configuration.
    pub fn bridge(&self) -> crate::dds::BridgeConfig {
        crate::dds::BridgeConfig { dds: crate::dds::DdsConfig { domain: self.domain, iface: self.iface.clone() }, listen_only: self.listen_only, stale_after: std::time::Duration::from_millis(self.stale_ms), release_sport: self.release_sport, ..Default::default() }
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
