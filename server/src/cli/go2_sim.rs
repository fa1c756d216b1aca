//! `felis go2-sim`: the simulated Go2 as a DDS peer (issue 32, `dds::go2_sim`): a scenario's world
//! in real time behind `rt/lowstate`, `rt/lowcmd`, `rt/utlidar/cloud` and `felis/truth`, on the
//! loopback interface unless `--iface` names another.

use std::sync::atomic::AtomicBool;

use anyhow::{Context, Result};

use crate::dds::Go2Sim;
use crate::sim::{Scenario, SimRobot};

/// Arguments of `felis go2-sim`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario and its seed.
    #[command(flatten)]
    pub world: super::WorldArgs,
    /// Domain and interface.
    #[command(flatten)]
    pub dds: super::DdsArgs,
    /// Stop after this many simulated seconds and print the counters (default: run until killed).
    #[arg(long)]
    pub seconds: Option<f64>,
    /// One physics step per `rt/lowcmd` once a controller commands, instead of real time (for a
    /// controller slower than real time: a loaded machine, a debugger, CI).
    #[arg(long)]
    pub lockstep: bool,
    /// Exit once a controller has commanded and then stopped for this many seconds (the mission
    /// is over), printing the counters and the rock's displacement.
    #[arg(long, value_name = "S")]
    pub until_idle: Option<f64>,
    /// Start in sport mode: `rt/sportmodestate`, the sport API (Damp, BalanceStand, StopMove,
    /// StandUp, StandDown, RecoveryStand, Move with our locomotion policy as the gait) and the
    /// motion switcher; `rt/lowcmd` is ignored until ReleaseMode.
    #[arg(long)]
    pub sport: bool,
    /// Print the counters as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `felis go2-sim`.
pub fn run(args: Args) -> Result<()> {
    let scenario = Scenario::load(&args.world.scenario)?;
    let sim = SimRobot::from_scenario(&scenario, args.world.seed).with_context(|| format!("building scenario {} seed {}", args.world.scenario, args.world.seed))?;
    let cfg = args.dds.config();
    let mut go2 = Go2Sim::new(sim, &cfg).with_context(|| format!("joining DDS domain {} on {}", cfg.domain, cfg.iface))?;
    if args.sport {
        let path = crate::sim::scenario::assets_dir().join("policies/locomotion.onnx");
        let policy = crate::policy::onnx::OnnxPolicy::load(&path, crate::policy::driver::LocomotionLayout::Locomotion.obs_dim(), 12)
            .map_err(|e| tracing::warn!("go2-sim --sport: no gait ({}: {e}); Move is refused", path.display()))
            .ok();
        go2 = go2.with_sport(policy)?;
    }
    eprintln!("go2-sim: scenario {} seed {} on DDS domain {} over {}: rt/lowstate, rt/utlidar/cloud, felis/truth out; rt/lowcmd in", args.world.scenario, args.world.seed, cfg.domain, cfg.iface);
    let stop = AtomicBool::new(false);
    let report = go2.run(&crate::dds::RunOptions { seconds: args.seconds, lockstep: args.lockstep, until_idle: args.until_idle.map(std::time::Duration::from_secs_f64) }, &stop)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "go2-sim: {:.1} s simulated, {} lowstates, {} clouds, {} lowcmds applied, {} refused{}, {} late steps, longest step {:.1} ms (LiDAR {:.1} ms)",
            report.sim_s,
            report.lowstates,
            report.clouds,
            report.lowcmds,
            report.lowcmds_refused,
            report.last_refusal.as_ref().map_or(String::new(), |r| format!(" (last: {r})")),
            report.late_steps,
            report.max_step_ms,
            report.max_lidar_ms
        );
    }
    Ok(())
}
